"""Parameter sweeps: the grid of configurations, the plan of tasks, the result schema.

Physics-free.  A sweep varies 1 to 3 numeric configuration values (key paths
accepted by :func:`gearrotor.io.config.override`, e.g. ``"operating.speed"``,
``"lubricant.viscosity"``, ``"rotor1.bearings[0].kxx"``) over the outer product
of their values, and computes one *point* per grid node with a per-point
function::

    point_fn(config, coords, initial_state) -> (result, final_state)

``config`` is the base configuration with the point's values applied,
``coords`` maps each axis name to its SI value, ``initial_state`` is ``None``
or the final state of the previous point of a continuation chain; ``result``
maps the names declared in a :class:`ResultSchema` to scalars or fixed-shape
arrays, ``final_state`` is a float vector of ``schema.state_size`` values (or
``None`` when that is 0).  The function must be deterministic in its three
arguments: a point computed twice (a retried task, a resumed sweep) must give
the same bits.

A :class:`SweepPlan` says how the points become tasks:

- ``mode="independent"``: every point starts from the function's own initial
  condition; each point is one task.
- ``mode="continuation"``: along ``continuation_axis`` (in increasing values for
  ``direction="up"``, decreasing for ``"down"``, both for ``"both"``) the final
  state of one point is the initial state of the next, for each fixed value of
  the other axes.  Such a sequence is a *chain*; the store then has a leading
  ``direction`` dimension (``"up"``, ``"down"``) so that the two branches of a
  hysteresis are both kept.

Values are SI floats.  :func:`parse_axis` and :func:`sweep_axis` accept other
units (``"rpm"``, ``"cP"``, ``"N m"``, ``"degC"``) and convert them once with
:func:`gearrotor.io.units.parse_quantity`; the axes and their grammar are in
:mod:`gearrotor.analysis.sweep_axes`, the plan here.  Execution is in
:mod:`gearrotor.parallel.executor`, the result store in :mod:`gearrotor.io.store`;
docs/sweeps.md describes both.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import asdict, dataclass, replace
from typing import Any, Protocol

import numpy as np

from gearrotor.analysis.sweep_axes import SweepAxis, parse_axes, parse_axis, sweep_axis
from gearrotor.io.config import Config, override
from gearrotor.io.results import (  # the result schema lives below analysis (io.store reads it)
    ResultSchema,
    ResultVariable,
    SweepError,
    _setter,
)
from gearrotor.io.units import describe_value

__all__ = [
    "DIRECTIONS",
    "MODES",
    "PointFunction",
    "ResultSchema",
    "ResultVariable",
    "SweepAxis",
    "SweepError",
    "SweepPlan",
    "check_axes",
    "options_code_version",
    "parse_axes",
    "parse_axis",
    "result_variables",
    "sweep_axis",
]

MODES = ("independent", "continuation")
DIRECTIONS = ("up", "down", "both")
MAX_AXES = 3


class PointFunction(Protocol):
    """The per-point computation (see the module docstring)."""

    def __call__(self, config: Config, coords: Mapping[str, float],
                 initial_state: np.ndarray | None) -> tuple[Mapping[str, Any], Any]: ...


def result_variables(rows: Iterable[tuple[str, str, str, str]], **common: Any
                     ) -> list[ResultVariable]:
    """One :class:`ResultVariable` per row ``(name, dtype, unit, description)`` of a table,
    each with the keyword arguments ``common`` (e.g. ``shape`` and ``dims``).

    >>> [(v.name, v.dtype, v.unit) for v in result_variables(
    ...     [("runs", "int32", "1", "runs made"), ("safe", "bool", "", "no run chaotic")])]
    [('runs', 'int32', '1'), ('safe', 'bool', '')]
    """
    return [ResultVariable(name, dtype=dtype, unit=unit, description=description, **common)
            for name, dtype, unit, description in rows]


def options_code_version(version: str, options, *, leave_out: tuple[str, ...] = ()) -> str:
    """``version`` and every field of the dataclass ``options`` but ``leave_out``, sorted.

    The ``code_version`` of a sweep's identity (``run_sweep(code_version=...)``): a store
    made by another version of the point function, or with other options, is not resumed.

    >>> @dataclass
    ... class Options:
    ...     record: int = 200
    ...     method: str = "kernel"
    >>> options_code_version("demo-1", Options())
    'demo-1;method=kernel;record=200'
    """
    fields = ";".join(f"{k}={v}" for k, v in sorted(asdict(options).items()) if k not in leave_out)
    return f"{version};{fields}"


# ------------------------------------------------------------------ plan
@dataclass(frozen=True)
class SweepPlan:
    """The grid (outer product of the axes) and how its points become tasks.

    Parameters
    ----------
    axes : sequence of SweepAxis
        1 to 3 axes with distinct paths and names; the store's grid dimensions
        follow their order.
    mode : {"independent", "continuation"}
    continuation_axis : str, optional
        Name or path of the axis chains run along (continuation only; the only
        axis if there is one).
    direction : {"up", "down", "both"}
        Continuation in increasing values, decreasing values, or both (two
        chains per fixed value of the other axes).
    """

    axes: tuple[SweepAxis, ...]
    mode: str = "independent"
    continuation_axis: str | None = None
    direction: str = "up"

    def __post_init__(self) -> None:
        put = _setter(self)
        axes = (self.axes,) if isinstance(self.axes, SweepAxis) else tuple(self.axes)
        if not 1 <= len(axes) <= MAX_AXES:
            raise SweepError(f"a sweep has 1 to {MAX_AXES} axes, got {len(axes)}")
        for ax in axes:
            if not isinstance(ax, SweepAxis):
                raise SweepError(f"axes must be SweepAxis objects (see parse_axis), got "
                                 f"{describe_value(ax)}")
        for attr in ("path", "name"):
            seen = [getattr(a, attr) for a in axes]
            twice = sorted({s for s in seen if seen.count(s) > 1})
            if twice:
                hint = " (give one of them another name=)" if attr == "name" else ""
                raise SweepError(f"duplicate sweep axis {attr} {', '.join(twice)}: each "
                                 f"configuration value can be swept once{hint}")
        keys = [k for a in axes for k in a.keys]
        twice = sorted({k for k in keys if keys.count(k) > 1})
        if twice:
            raise SweepError(f"the sweep axes {', '.join(a.path for a in axes)} all set "
                             f"{', '.join(twice)}: each configuration value can be swept by one "
                             "axis only (narrow a wildcard, or drop an axis)")
        put("axes", axes)
        if self.mode not in MODES:
            raise SweepError(f"mode must be one of {', '.join(MODES)}, got {self.mode!r}")
        if self.direction not in DIRECTIONS:
            raise SweepError(f"direction must be one of {', '.join(DIRECTIONS)}, got "
                             f"{self.direction!r}")
        names = [a.name for a in axes]
        if self.mode == "independent":
            if self.continuation_axis is not None or self.direction != "up":
                raise SweepError("continuation_axis and direction apply to mode='continuation', "
                                 f"got mode='independent' with continuation_axis="
                                 f"{self.continuation_axis!r}, direction={self.direction!r}")
            return
        chosen = self.continuation_axis
        if chosen is None and len(axes) == 1:
            chosen = names[0]
        matches = [i for i, a in enumerate(axes) if chosen in (a.name, a.path)]
        if not matches:
            raise SweepError(f"continuation_axis must name one of the axes ({', '.join(names)}), "
                             f"got {chosen!r}")
        put("continuation_axis", names[matches[0]])

    # -- the grid
    @property
    def names(self) -> tuple[str, ...]:
        """Grid dimension names (axis names), in order."""
        return tuple(a.name for a in self.axes)

    @property
    def directions(self) -> tuple[str, ...]:
        """Continuation directions in store order: () for independent sweeps."""
        if self.mode == "independent":
            return ()
        return ("up", "down") if self.direction == "both" else (self.direction,)

    @property
    def dims(self) -> tuple[str, ...]:
        """Dimensions of the store's point arrays: [direction,] axis names."""
        return (("direction",) if self.directions else ()) + self.names

    @property
    def shape(self) -> tuple[int, ...]:
        return ((len(self.directions),) if self.directions else ()) + tuple(
            len(a) for a in self.axes)

    @property
    def n_points(self) -> int:
        return math.prod(self.shape)

    def indices(self) -> Iterator[tuple[int, ...]]:
        """Every point's index into the store arrays, in C order."""
        return itertools.product(*(range(n) for n in self.shape))

    def _grid_index(self, index: tuple[int, ...]) -> tuple[int, ...]:
        return tuple(index[1:]) if self.directions else tuple(index)

    def coords(self, index: tuple[int, ...]) -> dict[str, float]:
        """Axis name -> SI value at a point."""
        return {a.name: a.values[i] for a, i in zip(self.axes, self._grid_index(index),
                                                      strict=True)}

    def overrides(self, index: tuple[int, ...]) -> dict[str, float]:
        """Concrete configuration path -> SI value at a point (for ``override``).

        Every key each axis resolved to (:meth:`resolve`), with its value at
        the point: a scale factor already multiplied by the key's configured
        value.
        """
        out: dict[str, float] = {}
        for a, i in zip(self.axes, self._grid_index(index), strict=True):
            out.update(a.settings(i))
        return out

    @property
    def resolved(self) -> bool:
        """True when every axis knows its concrete keys (see :meth:`resolve`)."""
        return all(a.resolved for a in self.axes)

    def resolve(self, config: Config) -> SweepPlan:
        """This plan with every axis resolved against ``config`` (:meth:`SweepAxis.resolve`)."""
        if self.resolved:
            return self
        return replace(self, axes=tuple(a.resolve(config) for a in self.axes))

    def describe(self, index: tuple[int, ...]) -> str:
        """A point for messages: ``speed = 104.7 rad/s, torque = 5000 N m (up)``."""
        text = ", ".join(f"{a.name} = {a.values[i]:.6g}{' ' + a.unit if a.unit else ''}"
                         for a, i in zip(self.axes, self._grid_index(index), strict=True))
        return f"{text} ({self.directions[index[0]]})" if self.directions else text

    def chains(self) -> tuple[tuple[tuple[int, ...], ...], ...]:
        """The task sequences: points in the order each task computes them.

        Independent: one point per chain.  Continuation: for each direction and
        each combination of the other axes, the points along the continuation
        axis in increasing (up) or decreasing (down) values.
        """
        if self.mode == "independent":
            return tuple((index,) for index in self.indices())
        k = self.names.index(self.continuation_axis)
        order = list(np.argsort(self.axes[k].array, kind="stable"))
        others = [range(len(a)) for j, a in enumerate(self.axes) if j != k]
        chains = []
        for d, direction in enumerate(self.directions):
            along = order if direction == "up" else order[::-1]
            for rest in itertools.product(*others):
                chain = []
                for i in along:
                    grid = list(rest)
                    grid.insert(k, int(i))
                    chain.append((d, *grid))
                chains.append(tuple(chain))
        return tuple(chains)

    def to_dict(self) -> dict[str, Any]:
        return {"axes": [a.to_dict() for a in self.axes], "mode": self.mode,
                "continuation_axis": self.continuation_axis, "direction": self.direction}


def check_axes(config: Config, plan: SweepPlan) -> SweepPlan:
    """The plan resolved against ``config``; refuses axes it cannot take, before any point runs.

    Resolves the axes (:meth:`SweepPlan.resolve`: wildcards expanded, scale
    factors multiplied), then overrides each axis at its smallest and largest
    value (other values as in ``config``), with the SI unit of the axis, so
    that an unknown path (with a close match), an index past the end of a list,
    wildcards matching nothing, a unit of the wrong dimension or a value out of
    range raise :class:`~gearrotor.io.units.ConfigError` now rather than in a
    task.

    Returns
    -------
    SweepPlan
        The resolved plan (the one to run and store).
    """
    plan = plan.resolve(config)
    for ax in plan.axes:
        for i in (int(np.argmin(ax.array)), int(np.argmax(ax.array))):
            settings = ax.settings(i)
            if ax.unit not in ("", "1"):
                settings = {k: f"{v!r} {ax.unit}" for k, v in settings.items()}
            override(config, settings)
    return plan


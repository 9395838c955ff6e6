"""Critical parameter maps: the boundary of chaotic motion in viscosity or torque, per speed.

The paper's Figs. 10 and 13 (Sect. 4.2-4.3) give, for each speed of rotor 1,

- the **critical viscosity** η_c: the lowest oil viscosity above which the response is
  not chaotic (chaos lies below, ``chaotic_side = "below"``);
- the **critical torque** M_c: the highest torque below which the response is not
  chaotic (chaos lies above, ``chaotic_side = "above"``), shown divided by the rated
  torque.

:func:`bisect_boundary` finds such a boundary in a bracket [low, high] by bisection
(geometric midpoints, ``scale = "log"``, or arithmetic, ``"linear"``) of a predicate
"chaotic at x" until the bracket is narrower than the relative tolerance.  It assumes
one crossing in the bracket (chaos on one side only), as the paper's definition does;
a map whose chaotic set is not one interval gets one crossing of it, and every
evaluation is kept so that the user can see what was tested.

:func:`critical_point` is the point function of a sweep over the speed (the
point-function protocol of :mod:`gearrotor.analysis.sweep`): at the point's speed it
runs :func:`gearrotor.analysis.gear_sweep.gear_rotor_point` with the largest Lyapunov
exponent on, at each value the bisection asks for, each from the static equilibrium
(so the points are independent tasks and the result does not depend on the order).
A point is *chaotic* when the classifier says "chaotic"; a run that diverges counts
as chaotic too (it is not a safe operating point either).

Outcomes (``status``):

- ``bracketed``: chaotic at one end, not at the other; ``critical`` is the midpoint of
  the final bracket [``bracket_low``, ``bracket_high``];
- ``never_chaotic``: not chaotic at either end: every value of the range is safe,
  ``critical`` is NaN and the bracket is the searched range;
- ``always_chaotic``: chaotic at both ends; ``critical`` NaN.

``safe_limit`` is the end of the final bracket on the safe side (the value a user may
run at): ``bracket_high`` for chaos below, ``bracket_low`` for chaos above; for
``never_chaotic`` it is the range end on the chaotic side (``low`` for the viscosity:
"every viscosity from ``low`` up is safe"), for ``always_chaotic`` NaN.

References
----------
.. [1] Wang et al., Mech. Sci. 12, 677-688, 2021, Sect. 4.2-4.3, Figs. 10 and 13.
.. [2] MODEL.md §17.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from gearrotor.analysis.gear_sweep import LABELS, GearSweepOptions, gear_rotor_point
from gearrotor.analysis.gear_sweep import code_version as gear_sweep_code_version
from gearrotor.analysis.sweep import ResultSchema, ResultVariable, SweepError
from gearrotor.io.config import Config, override

__all__ = [
    "CODE_VERSION",
    "STATUSES",
    "BoundarySearch",
    "CriticalOptions",
    "bisect_boundary",
    "code_version",
    "critical_point",
    "critical_schema",
    "point_function",
]

CODE_VERSION = "critical-1"

#: Codes of the ``status`` variable (index = code).
STATUSES = ("bracketed", "never_chaotic", "always_chaotic")

_SIDES = ("below", "above")
_SCALES = ("log", "linear")


@dataclass(frozen=True)
class BoundarySearch:
    """Result of :func:`bisect_boundary`.

    Attributes
    ----------
    status : str
        One of :data:`STATUSES`.
    critical : float
        Midpoint of the final bracket (``bracketed``), else NaN [unit of x].
    bracket_low, bracket_high : float
        The final bracket [unit of x].
    safe_limit : float
        See the module docstring [unit of x].
    values : tuple of float
        Every value evaluated, in order [unit of x].
    chaotic : tuple of bool
        The predicate at each value.
    """

    status: str
    critical: float
    bracket_low: float
    bracket_high: float
    safe_limit: float
    values: tuple[float, ...]
    chaotic: tuple[bool, ...]


def _midpoint(a: float, b: float, scale: str) -> float:
    return math.sqrt(a * b) if scale == "log" else 0.5 * (a + b)


def _width(a: float, b: float, scale: str) -> float:
    """Relative width of [a, b]: b/a - 1 (log) or (b - a)/|b| (linear) [-]."""
    return b / a - 1.0 if scale == "log" else (b - a) / max(abs(a), abs(b))


def bisect_boundary(is_chaotic: Callable[[float], bool], low: float, high: float, *,
                    chaotic_side: str, relative_tolerance: float, scale: str = "log",
                    max_evaluations: int = 32) -> BoundarySearch:
    """Bisect the boundary between chaotic and non-chaotic values of x in [low, high].

    Parameters
    ----------
    is_chaotic : callable
        x -> bool.
    low, high : float
        The bracket, low < high (both > 0 for ``scale = "log"``) [unit of x].
    chaotic_side : {"below", "above"}
        Where chaos is expected: below the boundary (viscosity) or above (torque).
    relative_tolerance : float
        Stop when the bracket's relative width (``b/a - 1`` for log, ``(b - a)/b``
        for linear) is at most this [-].
    scale : {"log", "linear"}
        Geometric or arithmetic midpoints.
    max_evaluations : int
        Upper bound on the evaluations, ends included [-].

    Returns
    -------
    BoundarySearch

    Examples
    --------
    >>> r = bisect_boundary(lambda x: x < 42.0, 10.0, 100.0, chaotic_side="below",
    ...                     relative_tolerance=1e-3)
    >>> r.status, r.bracket_low < 42.0 <= r.bracket_high, round(r.critical, 1)
    ('bracketed', True, 42.0)
    """
    if chaotic_side not in _SIDES:
        raise ValueError(f"chaotic_side must be one of {_SIDES}, got {chaotic_side!r}")
    if scale not in _SCALES:
        raise ValueError(f"scale must be one of {_SCALES}, got {scale!r}")
    if not (math.isfinite(low) and math.isfinite(high) and low < high) \
            or (scale == "log" and low <= 0.0):
        raise ValueError(f"need finite low < high{' and low > 0' if scale == 'log' else ''}, "
                         f"got {low!r}, {high!r}")
    if not relative_tolerance > 0.0:
        raise ValueError(f"relative_tolerance must be > 0, got {relative_tolerance!r}")
    values: list[float] = []
    flags: list[bool] = []

    def evaluate(x: float) -> bool:
        flag = bool(is_chaotic(x))
        values.append(x)
        flags.append(flag)
        return flag

    chaos_below = chaotic_side == "below"
    at_low, at_high = evaluate(low), evaluate(high)
    if not at_low and not at_high:
        safe = low if chaos_below else high
        return BoundarySearch("never_chaotic", math.nan, low, high, safe, tuple(values),
                              tuple(flags))
    if at_low and at_high:
        return BoundarySearch("always_chaotic", math.nan, low, high, math.nan, tuple(values),
                              tuple(flags))
    # The chaotic end is the one the side names; the other order means the chaos lies on
    # the unexpected side: still one crossing, reported as bracketed with the evaluations.
    a, b, chaotic_at_a = low, high, at_low
    while _width(a, b, scale) > relative_tolerance and len(values) < max_evaluations:
        m = _midpoint(a, b, scale)
        if evaluate(m) == chaotic_at_a:
            a = m
        else:
            b = m
    safe = b if chaotic_at_a else a
    return BoundarySearch("bracketed", _midpoint(a, b, scale), a, b, safe, tuple(values),
                          tuple(flags))


@dataclass(frozen=True)
class CriticalOptions:
    """Options of :func:`critical_point`, the same for every speed.

    Parameters
    ----------
    parameter : str
        Configuration path searched, e.g. ``"lubricant.viscosity"`` [SI unit of it].
    low, high : float
        The search range [SI].
    chaotic_side : {"below", "above"}
        See :func:`bisect_boundary`.
    relative_tolerance : float
        Bracket width at which the bisection stops [-]. Default 0.05.
    scale : {"log", "linear"}
        Default "log".
    max_evaluations : int
        Default 16.
    point : GearSweepOptions
        The runs; ``with_lyapunov`` is forced on (chaos needs both indicators).
    unit : str
        SI unit of ``parameter`` for the store (e.g. "Pa s", "N m"). Default "".
    """

    parameter: str
    low: float
    high: float
    chaotic_side: str
    point: GearSweepOptions
    relative_tolerance: float = 0.05
    scale: str = "log"
    max_evaluations: int = 16
    unit: str = ""

    def __post_init__(self) -> None:
        if self.chaotic_side not in _SIDES:
            raise SweepError(f"chaotic_side must be one of {', '.join(_SIDES)}, got "
                             f"{self.chaotic_side!r}")
        if self.scale not in _SCALES:
            raise SweepError(f"scale must be one of {', '.join(_SCALES)}, got {self.scale!r}")
        low, high = float(self.low), float(self.high)
        if not (math.isfinite(low) and math.isfinite(high) and 0.0 < low < high):
            raise SweepError(f"the range of {self.parameter} must be 0 < LO < HI, got "
                             f"{self.low!r}:{self.high!r}")
        if not (math.isfinite(self.relative_tolerance) and 0.0 < self.relative_tolerance < 1.0):
            raise SweepError(f"the relative tolerance must be in (0, 1), got "
                             f"{self.relative_tolerance!r}")
        if isinstance(self.max_evaluations, bool) or int(self.max_evaluations) < 2:
            raise SweepError(f"max_evaluations must be an integer >= 2, got "
                             f"{self.max_evaluations!r}")
        object.__setattr__(self, "low", low)
        object.__setattr__(self, "high", high)
        object.__setattr__(self, "max_evaluations", int(self.max_evaluations))
        if not self.point.with_lyapunov:
            object.__setattr__(self, "point", GearSweepOptions(
                **(asdict(self.point) | {"with_lyapunov": True})))


def code_version(options: CriticalOptions) -> str:
    """:data:`CODE_VERSION` with the options and the point function's own code version.

    The runs' version (:func:`gearrotor.analysis.gear_sweep.code_version`, with its
    CODE_VERSION) is part of it, so a search made with another point function is not
    resumed.
    """
    fields = ";".join(f"{k}={v}" for k, v in sorted(asdict(options).items()) if k != "point")
    return f"{CODE_VERSION};{fields};point:{gear_sweep_code_version(options.point)}"


def critical_schema(options: CriticalOptions) -> ResultSchema:
    """Result variables of :func:`critical_point` (no continuation state)."""
    n = options.max_evaluations
    tried = ("evaluation",)
    unit = options.unit
    return ResultSchema((
        ResultVariable("critical", unit=unit, description=f"critical {options.parameter}"),
        ResultVariable("bracket_low", unit=unit, description="final bracket, low end"),
        ResultVariable("bracket_high", unit=unit, description="final bracket, high end"),
        ResultVariable("safe_limit", unit=unit,
                       description="end of the final bracket on the non-chaotic side"),
        ResultVariable("relative_tolerance", unit="1", description="bisection tolerance"),
        ResultVariable("status", dtype="int8", labels=STATUSES,
                       description="outcome of the search"),
        ResultVariable("n_evaluations", dtype="int32", unit="1",
                       description="runs made by the search"),
        ResultVariable("evaluated_value", shape=(n,), dims=tried, unit=unit,
                       description=f"{options.parameter} of each run (NaN: unused)"),
        ResultVariable("evaluated_class", shape=(n,), dims=tried, dtype="int8",
                       labels=LABELS, description="classification of each run"),
        ResultVariable("evaluated_lyapunov", shape=(n,), dims=tried, unit="1",
                       description="largest Lyapunov exponent times T_c of each run"),
        ResultVariable("evaluated_zero_one_K", shape=(n,), dims=tried, unit="1",
                       description="0-1 test K of each run"),
    ), state_size=0)


_CHAOTIC_CODES = (LABELS.index("chaotic"), LABELS.index("diverged"))


def critical_point(config: Config, coords: Mapping[str, float], initial_state: Any, *,
                   options: CriticalOptions,
                   run_point: Callable = gear_rotor_point) -> tuple[dict[str, Any], None]:
    """The boundary search at one speed (the point-function protocol; no state).

    ``run_point`` is :func:`gear_rotor_point` (a parameter only so that the bisection
    can be tested against a known boundary).
    """
    runs: list[dict[str, Any]] = []

    def is_chaotic(x: float) -> bool:
        result, _ = run_point(override(config, {options.parameter: x}), coords, None,
                              options=options.point)
        runs.append(result)
        return int(result["classification"]) in _CHAOTIC_CODES

    search = bisect_boundary(is_chaotic, options.low, options.high,
                             chaotic_side=options.chaotic_side,
                             relative_tolerance=options.relative_tolerance,
                             scale=options.scale, max_evaluations=options.max_evaluations)
    n = options.max_evaluations

    def padded(values, fill, dtype):
        out = np.full(n, fill, dtype=dtype)
        out[:len(values)] = values
        return out

    result = {
        "critical": search.critical, "bracket_low": search.bracket_low,
        "bracket_high": search.bracket_high, "safe_limit": search.safe_limit,
        "relative_tolerance": options.relative_tolerance,
        "status": STATUSES.index(search.status), "n_evaluations": len(search.values),
        "evaluated_value": padded(search.values, np.nan, float),
        "evaluated_class": padded([int(r["classification"]) for r in runs], -1, np.int8),
        "evaluated_lyapunov": padded([float(r["lyapunov_per_common_period"]) for r in runs],
                                     np.nan, float),
        "evaluated_zero_one_K": padded([float(r["zero_one_K"]) for r in runs], np.nan, float),
    }
    return result, None


def point_function(options: CriticalOptions, run_point: Callable = gear_rotor_point
                   ) -> functools.partial:
    """:func:`critical_point` with ``options`` bound (picklable)."""
    return functools.partial(critical_point, options=options, run_point=run_point)

"""Critical parameter maps: the boundary of chaotic motion in viscosity or torque, per speed.

The paper's Figs. 10 and 13 (Sect. 4.2-4.3) give, for each speed of rotor 1,

- the **critical viscosity** η_c: the lowest oil viscosity above which the response is
  not chaotic (the paper finds chaos below it);
- the **critical torque** M_c: the highest torque below which the response is not
  chaotic (the paper finds chaos above it), shown divided by the rated torque.

The paper's side is an *expectation*, not a rule: a model can be chaotic on the other
side, on both sides, or in an island.  So the side is found from the runs, per speed.

:func:`search_boundaries` maps the outcome of the runs over a bracket [low, high]:

1. a coarse scan of ``scan_points`` values (ends included, geometric spacing for
   ``scale = "log"``, arithmetic for ``"linear"``);
2. every pair of neighbouring values whose outcomes differ is a *class change*; the
   widest change not yet narrower than ``relative_tolerance`` is bisected (a midpoint
   of a third outcome splits it in two), until every change is within the tolerance or
   ``max_evaluations`` runs are spent.

The outcome of a run is one of :data:`OUTCOMES`: ``chaotic``, ``not_chaotic`` or
``undetermined`` (the classifier could not tell).  Undetermined is its own outcome and is
never counted as safe.  Along the bracket the outcomes form segments; the result is
*monotone* when the segments run once from chaotic through undetermined to not chaotic
(or back): ranks 0, 1, 2 strictly increasing or strictly decreasing.

Outcome of the search (``status``, :data:`STATUSES`):

- ``bracketed``: chaotic and not-chaotic runs only, one change; ``critical`` is the
  midpoint of that change's final interval [``bracket_low``, ``bracket_high``];
- ``never_chaotic``: every run not chaotic (chaos narrower than the scan spacing can be
  missed); ``critical`` NaN, the bracket is the searched range;
- ``always_chaotic``: every run chaotic; ``critical`` NaN, the bracket is the range;
- ``undetermined``: monotone, with undetermined runs (or only those);
- ``non_monotone``: not monotone, e.g. chaos at both ends, a chaotic island, or
  not-chaotic runs between chaotic and undetermined ones.

``chaotic_side`` (:data:`CHAOTIC_SIDES`) says where the chaotic runs lie against the
others (not chaotic or undetermined): ``below``/``above`` (one change), ``both`` (chaotic
at both ends, something else between), ``interior`` (chaos inside only), ``mixed`` (more
changes, chaotic at one end), ``all``, ``none`` (no chaotic and no undetermined run) or
``unknown`` (no chaotic run but undetermined ones).

``safe_limit`` is the value a user may run at: when the runs are monotone and the
not-chaotic segment is at one end, the end of its change nearest to it (past it every
run is not chaotic); for ``never_chaotic`` the range end on the ``expected_side`` (the
paper's side: ``low`` for the viscosity, "every viscosity from ``low`` up is safe");
else NaN.  ``bracket_low``/``bracket_high`` hold the interval known to contain the
chaotic-to-not-chaotic transition when both are seen and the runs are monotone (for
``undetermined`` it spans the undetermined segment), else NaN.

:func:`critical_point` is the point function of a sweep over the speed (the
point-function protocol of :mod:`gearrotor.analysis.sweep`): at the point's speed it
runs :func:`gearrotor.analysis.gear_sweep.gear_rotor_point` with the largest Lyapunov
exponent on, at each value the search asks for, each from the static equilibrium (so
the points are independent tasks and the result does not depend on the order).  A run
is chaotic when the classifier says "chaotic"; a run that diverges counts as chaotic
too (it is not a safe operating point either; its class stays "diverged" in the store).

References
----------
.. [1] Wang et al., Mech. Sci. 12, 677-688, 2021, Sect. 4.2-4.3, Figs. 10 and 13.
.. [2] MODEL.md §17.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np

from gearrotor.analysis import gear_sweep
from gearrotor.analysis.gear_sweep import LABELS, RUN_VARIABLES, GearSweepOptions
from gearrotor.analysis.gear_sweep import code_version as gear_sweep_code_version
from gearrotor.analysis.sweep import ResultSchema, ResultVariable, SweepError, options_code_version
from gearrotor.io.config import Config, override

__all__ = [
    "CHAOTIC_SIDES",
    "CODE_VERSION",
    "OUTCOMES",
    "STATUSES",
    "Boundary",
    "BoundarySearch",
    "CriticalOptions",
    "code_version",
    "critical_point",
    "critical_schema",
    "outcome_of_class",
    "point_function",
    "search_boundaries",
]

CODE_VERSION = "critical-2"

#: Codes of the ``status`` variable (index = code).
STATUSES = ("bracketed", "never_chaotic", "always_chaotic", "undetermined", "non_monotone")

#: Codes of the ``chaotic_side`` variable (index = code).
CHAOTIC_SIDES = ("below", "above", "both", "interior", "mixed", "all", "none", "unknown")

#: Outcomes of one run (index = code of ``boundary_below``/``boundary_above``).
OUTCOMES = ("chaotic", "not_chaotic", "undetermined")

_RANK = {"chaotic": 0, "undetermined": 1, "not_chaotic": 2}
_SIDES = ("below", "above")
_SCALES = ("log", "linear")
#: The results of each run the search stores (``evaluated_<name>``, with the description
#: of the gear-sweep point's variable, :data:`gearrotor.analysis.gear_sweep.RUN_VARIABLES`).
_EVALUATED = {"evaluated_class": "classification",
              "evaluated_lyapunov": "lyapunov_per_common_period",
              "evaluated_zero_one_K": "zero_one_K"}
_CLASS_OUTCOME = {"chaotic": "chaotic", "diverged": "chaotic", "periodic": "not_chaotic",
                  "quasi-periodic": "not_chaotic", "undetermined": "undetermined"}


def outcome_of_class(label: str) -> str:
    """The outcome (:data:`OUTCOMES`) of a run of class ``label`` (:data:`LABELS`).

    >>> [outcome_of_class(c) for c in ("periodic", "diverged", "undetermined")]
    ['not_chaotic', 'chaotic', 'undetermined']
    """
    try:
        return _CLASS_OUTCOME[label]
    except KeyError:
        raise ValueError(f"unknown class {label!r}; the classes are "
                         f"{', '.join(_CLASS_OUTCOME)}") from None


@dataclass(frozen=True)
class Boundary:
    """One class change: the outcome changes between ``low`` and ``high``.

    Attributes
    ----------
    low, high : float
        Neighbouring values evaluated [unit of x].
    below, above : str
        Outcome at ``low`` and at ``high`` (:data:`OUTCOMES`).
    """

    low: float
    high: float
    below: str
    above: str


@dataclass(frozen=True)
class BoundarySearch:
    """Result of :func:`search_boundaries` (see the module docstring).

    Attributes
    ----------
    status : str
        One of :data:`STATUSES`.
    chaotic_side : str
        One of :data:`CHAOTIC_SIDES`.
    monotone : bool
        Whether the outcomes run once from chaotic to not chaotic (or back).
    resolved : bool
        Whether every change is within the tolerance (False: the budget ran out).
    critical, bracket_low, bracket_high, safe_limit : float
        See the module docstring [unit of x].
    boundaries : tuple of Boundary
        Every class change, in increasing x.
    values : tuple of float
        Every value evaluated, in order [unit of x].
    outcomes : tuple of str
        The outcome at each value.
    """

    status: str
    chaotic_side: str
    monotone: bool
    resolved: bool
    critical: float
    bracket_low: float
    bracket_high: float
    safe_limit: float
    boundaries: tuple[Boundary, ...]
    values: tuple[float, ...]
    outcomes: tuple[str, ...]


def _midpoint(a: float, b: float, scale: str) -> float:
    return math.sqrt(a * b) if scale == "log" else 0.5 * (a + b)


def _width(a: float, b: float, scale: str) -> float:
    """Relative width of [a, b]: b/a - 1 (log) or (b - a)/max(|a|, |b|) (linear) [-]."""
    return b / a - 1.0 if scale == "log" else (b - a) / max(abs(a), abs(b))


def _scan(low: float, high: float, n: int, scale: str) -> list[float]:
    grid = np.geomspace(low, high, n) if scale == "log" else np.linspace(low, high, n)
    values = [float(v) for v in grid]
    values[0], values[-1] = low, high  # the ends exactly
    return values


def _segments(outcomes: list[str]) -> list[str]:
    """Consecutive equal outcomes collapsed: ['chaotic', 'chaotic', 'x'] -> ['chaotic', 'x']."""
    return [o for i, o in enumerate(outcomes) if i == 0 or o != outcomes[i - 1]]


def _chaotic_side(segments: list[str]) -> str:
    if "chaotic" not in segments:
        return "unknown" if "undetermined" in segments else "none"
    flags = _segments(["chaotic" if s == "chaotic" else "other" for s in segments])
    if flags == ["chaotic"]:
        return "all"
    if len(flags) == 2:
        return "below" if flags[0] == "chaotic" else "above"
    if flags[0] == flags[-1]:
        return "both" if flags[0] == "chaotic" else "interior"
    return "mixed"


def search_boundaries(outcome_of: Callable[[float], str], low: float, high: float, *,
                      relative_tolerance: float, scan_points: int = 5, scale: str = "log",
                      max_evaluations: int = 24,
                      expected_side: str = "below") -> BoundarySearch:
    """Find every change of the outcome of ``outcome_of`` in [low, high], each to tolerance.

    Parameters
    ----------
    outcome_of : callable
        x -> one of :data:`OUTCOMES`.
    low, high : float
        The bracket, low < high (both > 0 for ``scale = "log"``) [unit of x].
    relative_tolerance : float
        A change is narrow enough when its interval's relative width (``b/a - 1`` for
        log, ``(b - a)/b`` for linear) is at most this [-].
    scan_points : int
        Values of the first scan, ends included, >= 2 [-].
    scale : {"log", "linear"}
        Geometric or arithmetic scan and midpoints.
    max_evaluations : int
        Upper bound on the evaluations, scan included, >= ``scan_points`` [-].
    expected_side : {"below", "above"}
        Where chaos is expected (the paper's side); used only for ``safe_limit`` when
        no run is chaotic.

    Returns
    -------
    BoundarySearch

    Examples
    --------
    Chaos *above* 42 although a caller might expect it below: the runs say so.

    >>> r = search_boundaries(lambda x: "chaotic" if x > 42.0 else "not_chaotic",
    ...                       10.0, 100.0, relative_tolerance=1e-3)
    >>> r.status, r.chaotic_side, r.bracket_low < 42.0 <= r.bracket_high
    ('bracketed', 'above', True)
    >>> round(r.critical, 1), r.safe_limit == r.bracket_low
    (42.0, True)
    """
    if expected_side not in _SIDES:
        raise ValueError(f"expected_side must be one of {_SIDES}, got {expected_side!r}")
    if scale not in _SCALES:
        raise ValueError(f"scale must be one of {_SCALES}, got {scale!r}")
    if not (math.isfinite(low) and math.isfinite(high) and low < high) \
            or (scale == "log" and low <= 0.0):
        raise ValueError(f"need finite low < high{' and low > 0' if scale == 'log' else ''}, "
                         f"got {low!r}, {high!r}")
    if not relative_tolerance > 0.0:
        raise ValueError(f"relative_tolerance must be > 0, got {relative_tolerance!r}")
    if isinstance(scan_points, bool) or not 2 <= int(scan_points) <= int(max_evaluations):
        raise ValueError(f"need 2 <= scan_points <= max_evaluations, got scan_points="
                         f"{scan_points!r}, max_evaluations={max_evaluations!r}")
    values: list[float] = []
    outcomes: list[str] = []
    seen: dict[float, str] = {}

    def evaluate(x: float) -> None:
        outcome = outcome_of(x)
        if outcome not in OUTCOMES:
            raise ValueError(f"outcome_of({x!r}) must return one of {OUTCOMES}, got "
                             f"{outcome!r}")
        values.append(x)
        outcomes.append(outcome)
        seen[x] = outcome

    def changes() -> list[tuple[float, float]]:
        xs = sorted(seen)
        return [(a, b) for a, b in zip(xs, xs[1:], strict=False) if seen[a] != seen[b]]

    for x in _scan(low, high, int(scan_points), scale):
        evaluate(x)
    while len(values) < max_evaluations:
        wide = [(a, b) for a, b in changes() if _width(a, b, scale) > relative_tolerance]
        if not wide:
            break
        # The widest first (ties: the lowest), so that a small budget is shared.
        a, b = max(wide, key=lambda ab: (_width(*ab, scale), -ab[0]))
        m = _midpoint(a, b, scale)
        if not a < m < b:  # floating point cannot split it further
            break
        evaluate(m)
    boundaries = tuple(Boundary(a, b, seen[a], seen[b]) for a, b in changes())
    resolved = all(_width(c.low, c.high, scale) <= relative_tolerance for c in boundaries)
    segments = _segments([seen[x] for x in sorted(seen)])
    ranks = [_RANK[s] for s in segments]
    steps = np.diff(ranks)
    monotone = bool(np.all(steps > 0) or np.all(steps < 0))
    side = _chaotic_side(segments)
    nan = math.nan
    critical, bracket, safe = nan, (nan, nan), nan
    if len(segments) == 1:
        status = {"chaotic": "always_chaotic", "not_chaotic": "never_chaotic",
                  "undetermined": "undetermined"}[segments[0]]
        if status != "undetermined":
            bracket = (low, high)
        if status == "never_chaotic":
            safe = low if expected_side == "below" else high
    elif not monotone:
        status = "non_monotone"
    else:
        status = "bracketed" if set(segments) == {"chaotic", "not_chaotic"} else "undetermined"
        if segments[-1] == "not_chaotic":
            safe = boundaries[-1].high
        elif segments[0] == "not_chaotic":
            safe = boundaries[0].low
        if {"chaotic", "not_chaotic"} <= set(segments):
            bracket = (boundaries[0].low, boundaries[-1].high)
        if status == "bracketed":
            critical = _midpoint(*bracket, scale)
    return BoundarySearch(status, side, monotone, resolved, critical, bracket[0], bracket[1],
                          safe, boundaries, tuple(values), tuple(outcomes))


@dataclass(frozen=True)
class CriticalOptions:
    """Options of :func:`critical_point`, the same for every speed.

    Parameters
    ----------
    parameter : str
        Configuration path searched, e.g. ``"lubricant.viscosity"`` [SI unit of it].
    low, high : float
        The search range [SI].
    expected_side : {"below", "above"}
        The paper's side of the chaos (see :func:`search_boundaries`); the side
        reported is found from the runs.
    point : GearSweepOptions
        The runs; ``with_lyapunov`` is forced on (chaos needs both indicators).
    relative_tolerance : float
        Width at which a change's interval is narrow enough [-]. Default 0.05.
    scan_points : int
        Values of the first scan, ends included [-].  Default 5: over the CLI's
        5-100 cP or 250-10000 N m ranges a monotone bracket then costs 9 or 10 runs at
        the default tolerance, one more than a bisection from the ends alone (8 or 9),
        and a chaotic (or safe) island wider than a quarter of the range in log
        scale is found instead of missed.
    scale : {"log", "linear"}
        Default "log".
    max_evaluations : int
        Runs per speed at most, scan included [-].  Default 24: the 5 scan runs and
        three or four changes of 4-5 midpoints each at the default tolerance.
    unit : str
        SI unit of ``parameter`` for the store (e.g. "Pa s", "N m"). Default "".
    """

    parameter: str
    low: float
    high: float
    expected_side: str
    point: GearSweepOptions
    relative_tolerance: float = 0.05
    scan_points: int = 5
    scale: str = "log"
    max_evaluations: int = 24
    unit: str = ""

    def __post_init__(self) -> None:
        if self.expected_side not in _SIDES:
            raise SweepError(f"expected_side must be one of {', '.join(_SIDES)}, got "
                             f"{self.expected_side!r}")
        if self.scale not in _SCALES:
            raise SweepError(f"scale must be one of {', '.join(_SCALES)}, got {self.scale!r}")
        low, high = float(self.low), float(self.high)
        if not (math.isfinite(low) and math.isfinite(high) and 0.0 < low < high):
            raise SweepError(f"the range of {self.parameter} must be 0 < LO < HI, got "
                             f"{self.low!r}:{self.high!r}")
        if not (math.isfinite(self.relative_tolerance) and 0.0 < self.relative_tolerance < 1.0):
            raise SweepError(f"the relative tolerance must be in (0, 1), got "
                             f"{self.relative_tolerance!r}")
        for name in ("scan_points", "max_evaluations"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 2:
                raise SweepError(f"{name} must be an integer >= 2, got {value!r}")
        if self.scan_points > self.max_evaluations:
            raise SweepError(f"scan_points ({self.scan_points}) must not exceed "
                             f"max_evaluations ({self.max_evaluations}): raise the runs per "
                             f"speed or scan fewer values")
        object.__setattr__(self, "low", low)
        object.__setattr__(self, "high", high)
        object.__setattr__(self, "scan_points", int(self.scan_points))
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
    own = options_code_version(CODE_VERSION, options, leave_out=("point",))
    return f"{own};point:{gear_sweep_code_version(options.point)}"


def critical_schema(options: CriticalOptions) -> ResultSchema:
    """Result variables of :func:`critical_point` (no continuation state)."""
    n = options.max_evaluations
    tried, changes = ("evaluation",), ("boundary",)
    unit = options.unit
    return ResultSchema((
        ResultVariable("critical", unit=unit, description=f"critical {options.parameter}"),
        ResultVariable("bracket_low", unit=unit,
                       description="interval of the chaotic/not-chaotic change, low end"),
        ResultVariable("bracket_high", unit=unit,
                       description="interval of the chaotic/not-chaotic change, high end"),
        ResultVariable("safe_limit", unit=unit,
                       description="value past which every run was not chaotic"),
        ResultVariable("relative_tolerance", unit="1", description="bisection tolerance"),
        ResultVariable("status", dtype="int8", labels=STATUSES,
                       description="outcome of the search"),
        ResultVariable("chaotic_side", dtype="int8", labels=CHAOTIC_SIDES,
                       description="where the chaotic runs lie, from the runs"),
        ResultVariable("monotone", dtype="bool",
                       description="outcomes change once from chaotic to not chaotic"),
        ResultVariable("resolved", dtype="bool",
                       description="every class change within the tolerance"),
        ResultVariable("n_evaluations", dtype="int32", unit="1",
                       description="runs made by the search"),
        ResultVariable("n_undetermined", dtype="int32", unit="1",
                       description="runs the classifier could not tell"),
        ResultVariable("n_boundaries", dtype="int32", unit="1",
                       description="class changes found"),
        ResultVariable("boundary_low", shape=(n - 1,), dims=changes, unit=unit,
                       description="each class change, low end (NaN: unused)"),
        ResultVariable("boundary_high", shape=(n - 1,), dims=changes, unit=unit,
                       description="each class change, high end (NaN: unused)"),
        ResultVariable("boundary_below", shape=(n - 1,), dims=changes, dtype="int8",
                       labels=OUTCOMES, description="outcome at the low end"),
        ResultVariable("boundary_above", shape=(n - 1,), dims=changes, dtype="int8",
                       labels=OUTCOMES, description="outcome at the high end"),
        ResultVariable("evaluated_value", shape=(n,), dims=tried, unit=unit,
                       description=f"{options.parameter} of each run (NaN: unused)"),
        *(replace(RUN_VARIABLES[run], name=name, shape=(n,), dims=tried,
                  description=f"{RUN_VARIABLES[run].description}, each run")
          for name, run in _EVALUATED.items()),
    ), state_size=0)


def critical_point(config: Config, coords: Mapping[str, float], initial_state: Any, *,
                   options: CriticalOptions,
                   run_point: Callable | None = None) -> tuple[dict[str, Any], None]:
    """The boundary search at one speed (the point-function protocol; no state).

    ``run_point`` is :func:`gearrotor.analysis.gear_sweep.gear_rotor_point` when None
    (looked up at the call, so that the search can be tested against a known boundary).
    """
    run = run_point if run_point is not None else gear_sweep.gear_rotor_point
    runs: list[dict[str, Any]] = []

    def outcome_of(x: float) -> str:
        result, _ = run(override(config, {options.parameter: x}), coords, None,
                        options=options.point)
        runs.append(result)
        return outcome_of_class(LABELS[int(result["classification"])])

    search = search_boundaries(outcome_of, options.low, options.high,
                               relative_tolerance=options.relative_tolerance,
                               scan_points=options.scan_points, scale=options.scale,
                               max_evaluations=options.max_evaluations,
                               expected_side=options.expected_side)
    n = options.max_evaluations

    def padded(values, fill, dtype, size=n):
        out = np.full(size, fill, dtype=dtype)
        out[:len(values)] = values
        return out

    changes = search.boundaries
    result = {
        "critical": search.critical, "bracket_low": search.bracket_low,
        "bracket_high": search.bracket_high, "safe_limit": search.safe_limit,
        "relative_tolerance": options.relative_tolerance,
        "status": STATUSES.index(search.status),
        "chaotic_side": CHAOTIC_SIDES.index(search.chaotic_side),
        "monotone": search.monotone, "resolved": search.resolved,
        "n_evaluations": len(search.values),
        "n_undetermined": search.outcomes.count("undetermined"),
        "n_boundaries": len(changes),
        "boundary_low": padded([c.low for c in changes], np.nan, float, n - 1),
        "boundary_high": padded([c.high for c in changes], np.nan, float, n - 1),
        "boundary_below": padded([OUTCOMES.index(c.below) for c in changes], -1, np.int8,
                                 n - 1),
        "boundary_above": padded([OUTCOMES.index(c.above) for c in changes], -1, np.int8,
                                 n - 1),
        "evaluated_value": padded(search.values, np.nan, float),
    }
    for name, run_name in _EVALUATED.items():
        dtype = RUN_VARIABLES[run_name].dtype  # int8 (the class, -1 unused) or float64
        result[name] = padded([r[run_name] for r in runs], -1 if dtype == "int8" else np.nan,
                              dtype)
    return result, None


def point_function(options: CriticalOptions, run_point: Callable | None = None
                   ) -> functools.partial:
    """:func:`critical_point` with ``options`` bound (picklable)."""
    return functools.partial(critical_point, options=options, run_point=run_point)

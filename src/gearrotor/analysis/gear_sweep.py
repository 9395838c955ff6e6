"""The gear-rotor point function of a sweep: one operating point of a bifurcation diagram.

:func:`gear_rotor_point` follows the point-function protocol of
:mod:`gearrotor.analysis.sweep`::

    point_fn(config, coords, initial_state) -> (result, final_state)

It runs ``transient`` + ``record`` mesh periods of the gear-rotor of ``config``
(the swept values, e.g. ``operating.speed``, ``operating.torque``,
``lubricant.viscosity``, are already applied to ``config`` by
:func:`gearrotor.parallel.executor.run_sweep`; ``coords`` is only used in
messages), and reduces the recorded window to a fixed-shape result: the
Poincaré samples of the pinion y displacement and of the mesh deflection, the
min/mean/max of every mesh channel (the seven of the paper's Fig. 7 first), the
0-1 test K, the largest Lyapunov exponent with its standard error, and the
classification of
:func:`gearrotor.analysis.classify.classify_response`.

The options are a frozen :class:`GearSweepOptions`, bound with
:func:`point_function` (a ``functools.partial``, picklable for the Dask
executors); :func:`gear_sweep_schema` declares the result for the store and
:func:`code_version` names the options in the sweep's identity, so a store
made with other options is not resumed.

Continuation state.  The final state is ``MeshState.to_vector()`` followed by
one more entry: the absolute step of the state modulo the common period of the
problem's phase tables and harmonics (``problem.period_steps`` = T_c in steps;
an integer below 2^53, exact in a float).  The next point rebuilds its
MeshState with :func:`gearrotor.integrate.state.state_from_vector` at that
step, so the mesh-stiffness phase and the phase of every unbalance and torque
harmonic continue where the previous point stopped.  This is consistent across
points because all points of a sweep use the same steps per mesh period N: the
step counter is the phase on the same grid (mesh phase = step mod N, pinion
angle = 2 pi step / (z1 N)), only the time step dt changes with the speed.
Every point runs whole mesh periods, so a chain started from the static
equilibrium (step 0) always starts a point on a mesh-period boundary.  A
previous point that diverged returns a NaN state; the next point then starts
from the static equilibrium again.

References
----------
.. [1] Wang et al., Mech. Sci. 12, 677-688, 2021, Sect. 4, Figs. 6-7.
.. [2] MODEL.md §16 (commensurate periods, Poincaré sections), §17 (sweeps),
       §19 (chaos indicators).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np

from gearrotor.analysis.chaos import (
    ConvergedLyapunov,
    largest_lyapunov_converged,
    zero_one_test_decorrelated,
)
from gearrotor.analysis.classify import REASONS, Classification, classify_response
from gearrotor.analysis.classify import RUN_CLASSES as LABELS
from gearrotor.analysis.poincare import commensurate_period
from gearrotor.analysis.simulate import (
    SECTIONS,
    GearRotorProblem,
    gear_rotor_problem,
    mesh_channels_dataset,
    noting_xu_extrapolation,
    result_dataset,
    run_problem,
)
from gearrotor.analysis.sweep import (
    ResultSchema,
    ResultVariable,
    SweepError,
    options_code_version,
    result_variables,
)
from gearrotor.gearmesh.force import CHANNEL_UNITS
from gearrotor.integrate import SimulationError, prepare, static_equilibrium
from gearrotor.integrate.engine import make_advance
from gearrotor.integrate.state import state_from_vector, state_layout
from gearrotor.io.config import Config
from gearrotor.system.model import GearRotorSystem, build_system

__all__ = [
    "ALL_CHANNELS",
    "CHANNELS",
    "CODE_VERSION",
    "LABELS",
    "RUN_VARIABLES",
    "GearSweepOptions",
    "channel_statistics",
    "channel_statistics_variables",
    "classify_section",
    "code_version",
    "gear_rotor_point",
    "gear_sweep_schema",
    "lyapunov_metric",
    "lyapunov_values",
    "point_function",
    "section_length",
]

#: Version of the point function; part of every sweep's identity (see code_version).
CODE_VERSION = "gear_sweep-6"

#: The seven channels of the paper's Fig. 7 and their SI units (the response panels).
CHANNELS: dict[str, str] = {
    "film_thickness": "m",
    "mesh_force": "N",
    "friction_coefficient": "1",
    "tooth_force": "N",
    "friction_force": "N",
    "flash_temperature": "K",
    "thermal_force": "N",
}

#: Every numeric mesh channel (``gearrotor.gearmesh.force.CHANNEL_UNITS``) whose
#: min/mean/max a point stores: the seven of Fig. 7 first, then the others; the flags
#: ``in_contact``/``contact_side`` are summarised by ``contact_fraction``, and the
#: iteration count is not a physical quantity.
ALL_CHANNELS: dict[str, str] = CHANNELS | {
    name: unit for name, unit in CHANNEL_UNITS.items()
    if name not in CHANNELS and name not in ("in_contact", "contact_side", "iterations")}

#: The statistics of each channel of ALL_CHANNELS a point stores as ``<channel>_<stat>``.
_STATISTICS = ("min", "mean", "max")

_METHODS = ("kernel", "reference")

#: The scalar results of a point after its section samples and channel statistics, in
#: the order of the schema, each declared once: the operating map stores some of them
#: (:func:`gearrotor.analysis.operating_map.operating_map_schema`) and the critical
#: search three of them per run (:func:`gearrotor.analysis.critical.critical_schema`).
RUN_VARIABLES: Mapping[str, ResultVariable] = MappingProxyType({v.name: v for v in [
    *result_variables([
        ("contact_fraction", "float64", "1", "share of recorded steps in tooth contact"),
        ("zero_one_K", "float64", "1", "0-1 test K, pinion y section"),
        ("lyapunov_exponent", "float64", "1/s",
         "largest Lyapunov exponent (two trajectories, run to its standard error)"),
        ("lyapunov_standard_error", "float64", "1/s",
         "batch-means standard error of lyapunov_exponent"),
        ("lyapunov_per_common_period", "float64", "1", "largest Lyapunov exponent times T_c"),
        ("lyapunov_intervals", "int32", "1",
         "renormalisation intervals run by the Lyapunov estimate (-1: not run)"),
        ("lyapunov_converged", "bool", "",
         "the Lyapunov standard error met its tolerance before lyapunov_max_intervals"),
    ]),
    ResultVariable("classification", dtype="int8", labels=LABELS,
                   description="class of the response"),
    ResultVariable("reason", dtype="int8", labels=REASONS,
                   description="the rule of the classifier that decided"),
    *result_variables([
        ("period", "int32", "1", "period in section samples (-1: not periodic, or periodic "
                                 "with a period the record does not resolve)"),
        ("record_common_periods", "float64", "1",
         "length of the section record in common periods T_c"),
        ("xu_extrapolated", "bool", "", "the entrainment velocity left the 40 m/s range of the "
                                        "Xu et al. friction regression (mu_EHL extrapolated)"),
    ]),
]})


@dataclass(frozen=True)
class GearSweepOptions:
    """Options of :func:`gear_rotor_point`, the same for every point of a sweep.

    Parameters
    ----------
    steps_per_mesh_period : int
        Time steps per mesh period N [-]; the same for all points (the
        continuation state's step is a phase on this grid).
    transient : int
        Mesh periods run before recording [-].
    record : int
        Mesh periods recorded [-]: every step for the channel statistics, the
        section samples for the Poincaré map and the indicators.
    section : {"mesh_period", "pinion_revolution", "common_period"}
        The Poincaré section (MODEL.md §16). ``record`` mesh periods give
        ``record // (mesh periods per section period)`` samples.
    with_lyapunov : bool
        Estimate the largest Lyapunov exponent (default True): two trajectories
        from the final state, renormalised every ``lyapunov_interval_periods``
        mesh periods until the batch-means standard error of the mean over the
        last half of the intervals is at most
        ``max(lyapunov_rtol |λ|, lyapunov_atol_per_common_period / T_c)``, or
        ``lyapunov_max_intervals`` intervals ran
        (:func:`gearrotor.analysis.chaos.largest_lyapunov_converged`; the
        separation is measured in the energy norm of the linear part,
        :func:`lyapunov_metric`). False (``--fast``) saves those runs and gives up
        the verdict of every point whose record does not repeat.
    lyapunov_interval_periods : int
        Renormalisation interval [mesh periods]. Default 20: the separation stays
        in its linear range (e^(λ 20 T_m) within 1e-3 .. 1e3 for |λ T_c| < 1300), and
        one short run per interval costs more in set-up than in steps.
    lyapunov_min_intervals, lyapunov_max_intervals : int
        Intervals before the first convergence check, and the cap [-]. Defaults 40
        and 400 (800 and 8000 mesh periods per trajectory).
    lyapunov_rtol : float
        Relative tolerance on the standard error [-]. Default 0.02.
    lyapunov_atol_per_common_period : float
        Absolute floor of that tolerance, times T_c [-]. Default 0.05, half the
        classifier's zero band ``lyapunov_threshold`` = 0.1 per T_c.
    tolerance : float
        Relative tolerance of the period detection of the classifier [-]
        (see :func:`gearrotor.analysis.classify.classify_response`). Default 1e-6.
    method : {"kernel", "reference"}
        Integrator implementation (``"kernel"``: compiled).
    """

    steps_per_mesh_period: int
    transient: int = 300
    record: int = 200
    section: str = "mesh_period"
    with_lyapunov: bool = True
    lyapunov_interval_periods: int = 20
    lyapunov_min_intervals: int = 40
    lyapunov_max_intervals: int = 400
    lyapunov_rtol: float = 0.02
    lyapunov_atol_per_common_period: float = 0.05
    tolerance: float = 1e-6
    method: str = "kernel"

    def __post_init__(self) -> None:
        for name, minimum in (("steps_per_mesh_period", 4), ("transient", 0), ("record", 1),
                              ("lyapunov_interval_periods", 1), ("lyapunov_min_intervals", 20),
                              ("lyapunov_max_intervals", 20)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | np.integer) \
                    or value < minimum:
                raise SweepError(f"{name} must be an integer >= {minimum}, got {value!r}")
            object.__setattr__(self, name, int(value))
        if self.section not in SECTIONS:
            raise SweepError(f"section must be one of {', '.join(SECTIONS)}, got "
                             f"{self.section!r}")
        if self.method not in _METHODS:
            raise SweepError(f"method must be one of {', '.join(_METHODS)}, got {self.method!r}")
        if not isinstance(self.with_lyapunov, bool):
            raise SweepError(f"with_lyapunov must be True or False, got {self.with_lyapunov!r}")
        if not (np.isfinite(self.tolerance) and self.tolerance > 0):
            raise SweepError(f"tolerance must be a number > 0, got {self.tolerance!r}")
        if self.lyapunov_max_intervals < self.lyapunov_min_intervals:
            raise SweepError(f"lyapunov_max_intervals must be >= lyapunov_min_intervals = "
                             f"{self.lyapunov_min_intervals}, got {self.lyapunov_max_intervals}")
        for name in ("lyapunov_rtol", "lyapunov_atol_per_common_period"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float) \
                    or not (np.isfinite(value) and value > 0):
                raise SweepError(f"{name} must be a number > 0, got {value!r}")
            object.__setattr__(self, name, float(value))


def _mesh_periods_per_section(teeth: tuple[int, int], section: str) -> int:
    z1, z2 = teeth
    return {"mesh_period": 1, "pinion_revolution": z1,
            "common_period": z1 * z2 // math.gcd(z1, z2)}[section]


def section_length(teeth: tuple[int, int], options: GearSweepOptions) -> int:
    """Section samples per point: whole section periods in ``record`` mesh periods [-].

    Raises
    ------
    SweepError
        If the record holds no full section period.
    """
    per = _mesh_periods_per_section(teeth, options.section)
    n = options.record // per
    if n < 1:
        raise SweepError(f"record = {options.record} mesh periods holds no sample of the "
                         f"section {options.section!r} (one every {per} mesh periods): record "
                         f"at least {per} mesh periods or use section 'mesh_period'")
    return n


def code_version(options: GearSweepOptions) -> str:
    """:data:`CODE_VERSION` with the options, for ``run_sweep(code_version=...)``.

    >>> code_version(GearSweepOptions(steps_per_mesh_period=64)).split(";")[:3]
    ['gear_sweep-6', 'lyapunov_atol_per_common_period=0.05', 'lyapunov_interval_periods=20']
    """
    return options_code_version(CODE_VERSION, options)


def point_function(options: GearSweepOptions) -> functools.partial:
    """The point function of a sweep with ``options`` bound (picklable)."""
    return functools.partial(gear_rotor_point, options=options)


def gear_sweep_schema(config: Config, options: GearSweepOptions,
                      system: GearRotorSystem | None = None) -> ResultSchema:
    """The :class:`ResultSchema` of :func:`gear_rotor_point` for ``config``.

    Variables (``section_sample`` has :func:`section_length` entries):

    - ``poincare_pinion_y`` [m], ``poincare_mesh_deflection`` [m]: section samples;
    - ``<channel>_min``, ``<channel>_mean``, ``<channel>_max`` for each of
      :data:`ALL_CHANNELS` (every numeric mesh channel), over the recorded steps where
      the channel is finite;
    - ``contact_fraction`` [-]: share of recorded steps with the teeth in contact;
    - ``zero_one_K`` [-] of the pinion y section samples sub-sampled to their
      correlation time (NaN where the test abstains: fewer than 1000 such samples,
      or a correlation that does not decay;
      :func:`gearrotor.analysis.chaos.zero_one_test_decorrelated`);
    - ``lyapunov_exponent`` [1/s], ``lyapunov_standard_error`` [1/s],
      ``lyapunov_per_common_period`` [-], ``lyapunov_intervals`` [-] (intervals
      run), ``lyapunov_converged`` (NaN, -1, False unless ``with_lyapunov``);
    - ``classification`` (code of :data:`LABELS`), ``reason`` (code of
      :data:`gearrotor.analysis.classify.REASONS`: the rule that decided),
      ``period`` [section samples] (-1 unless periodic with a resolved period),
      ``record_common_periods`` [T_c];

    and the state of the module docstring (``state_size`` = MeshState vector + 1).
    """
    system = build_system(config) if system is None else system
    n = section_length(system.geometry.teeth, options)
    gp = gear_rotor_problem(config, system, steps_per_mesh_period=options.steps_per_mesh_period)
    state_size = state_layout(gp.problem)["size"] + 1
    sample = ("section_sample",)
    variables = [
        ResultVariable("poincare_pinion_y", shape=(n,), dims=sample, unit="m",
                       description=f"pinion y displacement, {options.section} section"),
        ResultVariable("poincare_mesh_deflection", shape=(n,), dims=sample, unit="m",
                       description=f"mesh deflection, {options.section} section"),
    ]
    variables += channel_statistics_variables("the record")
    variables += RUN_VARIABLES.values()
    return ResultSchema(tuple(variables), state_size=state_size)


def classify_section(samples: np.ndarray, *, teeth: tuple[int, int], section: str,
                     zero_one_K: float | None, lyapunov_exponent: float | None,
                     common_period_duration: float, tolerance: float,
                     lyapunov_standard_error: float | None = None) -> Classification:
    """Classify section samples of length N: the record is N / (samples per T_c) T_c long.

    The record length in common periods is computed from the sample count, so a
    record shorter than 2 T_c (a T_c-periodic response cannot be excluded) is never
    called "quasi-periodic".
    """
    per_tc = commensurate_period(teeth[0], teeth[1], section)
    return classify_response(
        section_samples=samples, section=section,
        record_length_in_common_periods=samples.shape[0] / per_tc,
        lyapunov_exponent=lyapunov_exponent,
        lyapunov_standard_error=lyapunov_standard_error if lyapunov_exponent is not None
        else None,
        common_period_duration=common_period_duration if lyapunov_exponent is not None else None,
        zero_one_K=zero_one_K, teeth=teeth, tolerance=tolerance)


def _initial_state(gp: GearRotorProblem, initial_state: np.ndarray | None):
    """The MeshState to start from: the continuation vector, else the static equilibrium."""
    if initial_state is None or not np.all(np.isfinite(initial_state)):
        return static_equilibrium(gp.problem)
    vector = np.asarray(initial_state, dtype=float)
    size = state_layout(gp.problem)["size"]
    if vector.shape != (size + 1,):
        raise SweepError(f"the continuation state has {vector.shape} entries, this problem "
                         f"needs {size + 1} (MeshState vector + step)")
    step = int(vector[-1])
    return state_from_vector(gp.problem, vector[:-1], step=step)


def channel_statistics_variables(over: str) -> list[ResultVariable]:
    """The variables ``<channel>_min``, ``_mean``, ``_max`` of every channel of
    :data:`ALL_CHANNELS` [its unit], described as taken ``over`` (which part of the record)."""
    return [ResultVariable(f"{name}_{stat}", unit=unit, description=f"{stat} of {name} over {over}")
            for name, unit in ALL_CHANNELS.items() for stat in _STATISTICS]


def channel_statistics(ds) -> dict[str, float]:
    """The values of :func:`channel_statistics_variables` from the channels of the dataset ``ds``.

    Each is taken over the channel's finite values (NaN if it has none); all are NaN when
    ``ds`` is None (a diverged run).
    """
    result = {}
    for name in ALL_CHANNELS:
        values = np.zeros(0) if ds is None else np.asarray(ds[name].values, dtype=float)
        finite = values[np.isfinite(values)]
        stats = ((float(finite.min()), float(finite.mean()), float(finite.max())) if finite.size
                 else (math.nan, math.nan, math.nan))
        result |= {f"{name}_{stat}": v for stat, v in zip(_STATISTICS, stats, strict=True)}
    return result


def lyapunov_metric(problem) -> np.ndarray:
    """The metric of the separation of the Lyapunov estimate: the energy norm.

    Returns G with ``δᵀ G δ = δqᵀ K_s δq + δvᵀ M δv`` on the displacement and
    velocity of the state vector (``state_layout``), zero on the tooth force, the
    coupling values and the hook state (they follow from q within a step, and are
    neither perturbed nor measured); K_s is the symmetric part of the linear
    stiffness (with k_ref w wᵀ) [N/m, kg in the unit of each DOF].

    Twice the energy of the linear part is nearly constant over a cycle of a
    lightly damped mode, so the log growth of one interval is λ τ plus a small
    ripple, where a norm of q and q'/ω_m swings by ln(ω_m/ω) every half cycle
    (docs/numerics.md §10 measures the difference). When K_s is not positive
    definite (a free rigid-body mode), ``K_s + 1e-6 (max|K_s| / max|M|) M`` is used
    instead, so that a rigid displacement is measured too.
    """
    layout = state_layout(problem)
    stiffness = 0.5 * (problem.stiffness + problem.stiffness.T)
    mass = 0.5 * (problem.mass + problem.mass.T)
    if np.linalg.eigvalsh(stiffness).min() <= 0.0:
        stiffness = stiffness + 1e-6 * (np.abs(stiffness).max() / np.abs(mass).max()) * mass
    metric = np.zeros((layout["size"], layout["size"]))
    d, v = layout["displacement"], layout["velocity"]
    metric[d, d] = stiffness
    metric[v, v] = mass
    return metric


def _lyapunov(gp: GearRotorProblem, prepared, state,
              options: GearSweepOptions) -> ConvergedLyapunov:
    """Largest Lyapunov exponent [1/s] from ``state``, run to its standard error.

    Intervals of ``options.lyapunov_interval_periods`` mesh periods, the energy
    norm of :func:`lyapunov_metric`, the tolerances of ``options``
    (``prepared``: the step data of ``gp.problem``).
    """
    problem = gp.problem
    mesh_period = options.steps_per_mesh_period * problem.time_step
    common_period = gp.strides["common_period"] * problem.time_step
    return largest_lyapunov_converged(
        make_advance(prepared, method=options.method), state,
        interval=mesh_period * options.lyapunov_interval_periods,
        rtol=options.lyapunov_rtol,
        atol=options.lyapunov_atol_per_common_period / common_period,
        min_intervals=options.lyapunov_min_intervals,
        max_intervals=options.lyapunov_max_intervals,
        metric=lyapunov_metric(problem))


def lyapunov_values(lyap: ConvergedLyapunov | None) -> dict[str, Any]:
    """``lyapunov_exponent``, ``_standard_error``, ``_intervals`` and ``_converged`` of
    :data:`RUN_VARIABLES` from ``lyap`` (NaN, NaN, -1, False when None: not run)."""
    if lyap is None:
        return {"lyapunov_exponent": math.nan, "lyapunov_standard_error": math.nan,
                "lyapunov_intervals": -1, "lyapunov_converged": False}
    return {"lyapunov_exponent": lyap.exponent, "lyapunov_standard_error": lyap.standard_error,
            "lyapunov_intervals": int(lyap.n_intervals),
            "lyapunov_converged": bool(lyap.converged)}


def _diverged(n: int, state_size: int) -> tuple[dict[str, Any], np.ndarray]:
    result: dict[str, Any] = {"poincare_pinion_y": np.full(n, np.nan),
                              "poincare_mesh_deflection": np.full(n, np.nan)}
    result |= channel_statistics(None)
    result |= lyapunov_values(None)
    result |= {"contact_fraction": math.nan, "zero_one_K": math.nan,
               "lyapunov_per_common_period": math.nan,
               "classification": LABELS.index("diverged"),
               "reason": REASONS.index("diverged"), "period": -1,
               "record_common_periods": math.nan, "xu_extrapolated": False}
    return result, np.full(state_size, np.nan)


def gear_rotor_point(config: Config, coords: Mapping[str, float],
                     initial_state: np.ndarray | None, *,
                     options: GearSweepOptions) -> tuple[dict[str, Any], np.ndarray]:
    """One operating point of a gear-rotor sweep (the point-function protocol).

    Parameters
    ----------
    config : Config
        The configuration with the point's swept values applied; speed, torque
        and viscosity are read from it (``operating.speed`` [rad/s],
        ``operating.torque`` [N m], ``lubricant.viscosity`` [Pa s]).
    coords : mapping
        Axis name -> SI value (not used for the computation).
    initial_state : numpy.ndarray or None
        The final state of the previous point of a continuation chain (module
        docstring), or None (or non-finite) for the static equilibrium.
    options : GearSweepOptions
        Bound with :func:`point_function`.

    Returns
    -------
    (dict, numpy.ndarray)
        The result of :func:`gear_sweep_schema` and the final state (the state
        after the recorded window, not after the Lyapunov trajectories).

    Notes
    -----
    A :class:`~gearrotor.integrate.SimulationError` (divergence, NaN) is a
    result, not an error: classification "diverged", NaN values and a NaN
    state. Deterministic in its arguments (fixed seeds in the indicators).
    The :class:`~gearrotor.tribology.friction.XuExtrapolationWarning` of the
    point is not printed (a sweep would print it at every point) but stored
    as ``xu_extrapolated``.
    """
    (result, state), extrapolated = noting_xu_extrapolation(
        functools.partial(_gear_rotor_point, config, initial_state, options))
    result["xu_extrapolated"] = extrapolated
    return result, state


def _gear_rotor_point(config: Config, initial_state: np.ndarray | None,
                      options: GearSweepOptions) -> tuple[dict[str, Any], np.ndarray]:
    system = build_system(config)
    teeth = system.geometry.teeth
    n_section = section_length(teeth, options)
    N = options.steps_per_mesh_period
    gp = gear_rotor_problem(config, system, steps_per_mesh_period=N)
    period_steps = gp.problem.period_steps
    state_size = state_layout(gp.problem)["size"] + 1
    start = _initial_state(gp, initial_state)
    dofs = {"pinion_y": system.dofmap.index(system.pinion_node, "y")}
    stride = gp.strides[options.section]
    # One seed step before the window: mesh_channels_dataset drops the first sample.
    skip = max(options.transient * N - 1, 0)
    prepared = prepare(gp.problem, method=options.method)  # once for the run and Lyapunov
    try:
        run = run_problem(gp, initial_state=start, n_steps=(options.transient + options.record) * N,
                          skip_steps=skip, dofs=dofs, method=options.method, prepared=prepared)
    except SimulationError:
        return _diverged(n_section, state_size)
    ds = mesh_channels_dataset(gp, result_dataset(gp, run, dofs))
    section = run.poincare[stride]
    y = section.displacement[-n_section:, 0]
    deflection = section.deflection[-n_section:]
    result: dict[str, Any] = {"poincare_pinion_y": y, "poincare_mesh_deflection": deflection}
    result |= channel_statistics(ds)
    result["contact_fraction"] = float(np.mean(ds["contact_regime"].values != 0))
    zero_one = zero_one_test_decorrelated(y)
    k_value = None if zero_one is None else float(zero_one.K)
    common_period = gp.strides["common_period"] * gp.problem.time_step
    try:
        lyap = (_lyapunov(gp, prepared, run.final_state, options) if options.with_lyapunov
                else None)
    except SimulationError:
        return _diverged(n_section, state_size)
    verdict = classify_section(np.column_stack([y, deflection]), teeth=teeth,
                               section=options.section, zero_one_K=k_value,
                               lyapunov_exponent=None if lyap is None else lyap.exponent,
                               lyapunov_standard_error=None if lyap is None
                               else lyap.standard_error,
                               common_period_duration=common_period,
                               tolerance=options.tolerance)
    result |= lyapunov_values(lyap)
    result |= {
        "zero_one_K": math.nan if k_value is None else k_value,
        "lyapunov_per_common_period": math.nan if lyap is None
        else lyap.exponent * common_period,
        "classification": LABELS.index(verdict.label),
        "reason": REASONS.index(verdict.rule),
        "period": -1 if verdict.period is None else verdict.period,
        "record_common_periods": verdict.indicators.record_length_in_common_periods,
    }
    final = run.final_state
    state = np.concatenate([final.to_vector(), [float(final.step % period_steps)]])
    return result, state

"""Operating-risk maps: every criterion's margin over speed x torque x viscosity.

:func:`operating_map_point` is the point function of the map's sweep (the
protocol of :mod:`gearrotor.analysis.sweep`): it runs one operating point as a
gear-sweep point does (:mod:`gearrotor.analysis.gear_sweep`: static equilibrium,
``transient`` then ``record`` mesh periods, the converged largest Lyapunov
exponent from the final state, the classification of the section samples),
with the x and y displacements of every bearing node recorded, and evaluates
the criteria of :mod:`gearrotor.analysis.criteria` on the record
(:func:`~gearrotor.analysis.criteria.criteria_from_record`).  Its result holds
each criterion's margin and value, the envelope and its governing criterion,
the dynamic factor K_dyn beside the ISO 6336-1 K_v, the min/mean/max of every
mesh channel, the back-flank share, the impacts per revolution, the share of
the steps in contact with the film ratio below its limit, the largest flash
temperature with the standard's friction, the x and y peak to peak of each
bearing node, λ with its standard error, and the cost of the point in five
parts (eigenproblem, run, Lyapunov, replay, criteria).  Every statistic reads
the record from its second mesh period on (the replay's first mesh period
relaxes from the hook's initial state; docs/operating-maps.md).

Every point starts from the static equilibrium (an independent sweep, as
:func:`~gearrotor.analysis.criteria.evaluate_operating_point` does): a map
compares operating points, each reached from rest under its own load.

The reductions of a finished map (the critical curves, the envelope's intervals,
the summary of ``gearrotor operating-map``) are in
:mod:`gearrotor.analysis.operating_map_summary`.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from gearrotor.analysis.chaos import zero_one_test_decorrelated
from gearrotor.analysis.criteria import criteria_from_record
from gearrotor.analysis.criteria_record import (
    bearing_nodes,
    bode_critical_speeds,
    criteria_channels,
    criteria_record_dofs,
    criteria_run,
    criteria_section,
    flash_temperature_with_friction,
    iso_dynamic_factor,
    mean_friction_iso6336_20,
)
from gearrotor.analysis.gear_sweep import (
    LABELS,
    RUN_VARIABLES,
    GearSweepOptions,
    _lyapunov,
    channel_statistics,
    channel_statistics_variables,
    classify_section,
    lyapunov_values,
)
from gearrotor.analysis.simulate import (
    gear_rotor_problem,
    noting_xu_extrapolation,
)
from gearrotor.analysis.sweep import (
    ResultSchema,
    ResultVariable,
    options_code_version,
    result_variables,
)
from gearrotor.integrate import SimulationError, prepare
from gearrotor.io.config import Config
from gearrotor.system.model import GearRotorSystem, build_system

__all__ = [
    "CODE_VERSION",
    "COST_PARTS",
    "CRITERIA",
    "CriterionInfo",
    "OperatingMapOptions",
    "code_version",
    "envelope_criteria",
    "operating_map_point",
    "operating_map_schema",
    "point_function",
]

#: Version of the point function; part of every map's identity.
CODE_VERSION = "operating_map-2"

#: The parts of a point's cost, in seconds, stored as ``time_<part>_s``.
COST_PARTS = ("eigenproblem", "run", "lyapunov", "replay", "criteria")

#: The results of the run a map point stores, as a gear-sweep point declares them
#: (:data:`gearrotor.analysis.gear_sweep.RUN_VARIABLES`).
_RUN_RESULTS = ("lyapunov_exponent", "lyapunov_standard_error", "lyapunov_converged",
                "lyapunov_intervals", "classification", "xu_extrapolated")


@dataclass(frozen=True)
class CriterionInfo:
    """What a map says of a criterion: ``name``, ``unit`` of its value, ``source`` of its
    limit (as :mod:`gearrotor.analysis.criteria` gives them; a test compares), and
    whether it enters the envelope (``in_envelope``)."""

    name: str
    unit: str
    source: str
    in_envelope: bool = True


_POLICY = "policy (rating.permissible_*; no standard limits it)"
_API_SEPARATION = ("API 617 7th ed. 2.6.2.10 (AF by the half-power method; SM = 17 (1 - 1/(AF - "
                   "1.5)) % below, 10 + 17 (1 - 1/(AF - 1.5)) % above; none for AF < 2.5)")
_API_LIMIT = "API 617 7th ed. 2.6.2.11: A1 = 25.4 sqrt(12000/N_mc) um, <= 25.4 um"
_SCUFFING = "ISO/TS 6336-20:2017 flash-temperature method (S_B >= rating.minimum_scuffing_safety)"

#: The criteria of :func:`~gearrotor.analysis.criteria.evaluate_operating_point`, in its order,
#: with the sources of their default limits.
CRITERIA: tuple[CriterionInfo, ...] = (
    CriterionInfo("dynamic_stability", "1", "classifier threshold lambda T_c = 0.1 "
                  "(gearrotor.analysis.classify; MODEL.md section 19)"),
    CriterionInfo("contact_loss", "1", _POLICY),
    CriterionInfo("back_flank_contact", "1", _POLICY),
    CriterionInfo("impacts", "1/rev", _POLICY),
    CriterionInfo("dynamic_factor", "1", "ISO 6336-1:2006 Method B K_v (Eqs. 6, 9, 11-22)"),
    CriterionInfo("scuffing_model_friction", "1", _SCUFFING),
    CriterionInfo("scuffing_iso_friction", "1", _SCUFFING),
    CriterionInfo("film_ratio", "1",
                  "policy (rating.minimum_film_ratio); lambda = h_min / S, paper Eq. 12"),
    CriterionInfo("micropitting", "1",
                  "ISO/TS 6336-22:2018 (lambda_GF = h / Ra, Ra = (Ra1 + Ra2)/2)"),
    CriterionInfo("vibration_unbalance", "m", _API_LIMIT),
    CriterionInfo("vibration_time_response", "m", _API_LIMIT),
    CriterionInfo("separation_operating_speed", "1", _API_SEPARATION),
    CriterionInfo("separation_speed_range", "1", _API_SEPARATION, in_envelope=False),
)


def envelope_criteria() -> tuple[str, ...]:
    """Names of the criteria in the envelope (the codes of ``governing``)."""
    return tuple(c.name for c in CRITERIA if c.in_envelope)


@dataclass(frozen=True)
class OperatingMapOptions:
    """Options of :func:`operating_map_point`: the run of a gear-sweep point (``run``) and
    the critical speeds of the machine (``criticals``, from
    :func:`~gearrotor.analysis.criteria_record.bode_critical_speeds`, computed once per
    map: they depend on the linear model only, not on the operating point)."""

    run: GearSweepOptions
    criticals: tuple = ()

    def __post_init__(self) -> None:
        if not isinstance(self.run, GearSweepOptions):
            raise TypeError(f"run must be GearSweepOptions, got {type(self.run).__name__}")
        object.__setattr__(self, "criticals", tuple(self.criticals))


def code_version(options: GearSweepOptions) -> str:
    """:data:`CODE_VERSION` with the run options, for ``run_sweep(code_version=...)``."""
    return options_code_version(CODE_VERSION, options)


def point_function(config: Config, options: GearSweepOptions,
                   system: GearRotorSystem | None = None) -> functools.partial:
    """The map's point function with ``options`` and the machine's critical speeds bound
    (picklable)."""
    system = build_system(config) if system is None else system
    criticals = tuple(bode_critical_speeds(system, config))
    return functools.partial(operating_map_point,
                             options=OperatingMapOptions(options, criticals))


def operating_map_schema(config: Config, system: GearRotorSystem | None = None) -> ResultSchema:
    """The :class:`ResultSchema` of :func:`operating_map_point` for ``config``.

    Variables: ``margin_<criterion>`` [-] and ``value_<criterion>`` [its unit] of
    every entry of :data:`CRITERIA`; ``envelope_margin`` [-] and ``governing``
    (code of :func:`envelope_criteria`, -1 if none was evaluated);
    ``iso_dynamic_factor`` [-] (K_v; the response's K_dyn is ``value_dynamic_factor``),
    ``iso_resonance_speed`` [rad/s], ``iso_main_resonance_lower`` N_S [-];
    ``<channel>_min/_mean/_max`` of every numeric mesh channel; ``film_ratio_share_below``
    [-]; ``flash_temperature_iso_friction_max`` [K]; ``bearing_peak_to_peak`` [m]
    (``bearing_node`` x ``direction`` (x, y)); ``lyapunov_exponent``,
    ``lyapunov_standard_error`` [1/s], ``lyapunov_converged``, ``lyapunov_intervals``;
    ``classification``, ``xu_extrapolated``;
    ``time_<part>_s`` [s] for :data:`COST_PARTS`.  No state (independent points).
    """
    system = build_system(config) if system is None else system
    units = {c.name: c.unit for c in CRITERIA}
    variables = []
    for c in CRITERIA:
        variables += [ResultVariable(f"margin_{c.name}", unit="1",
                                     description=f"margin of {c.name} (>= 1 acceptable); "
                                                 f"limit: {c.source}"),
                      ResultVariable(f"value_{c.name}", unit=units[c.name],
                                     description=f"value compared by {c.name}")]
    variables += [
        ResultVariable("envelope_margin", unit="1",
                       description="smallest margin of the criteria in the envelope"),
        ResultVariable("governing", dtype="int8", labels=envelope_criteria(),
                       description="criterion with the smallest margin"),
    ]
    variables += result_variables([
        ("iso_dynamic_factor", "float64", "1", "ISO 6336-1 Method B K_v of the pair"),
        ("iso_resonance_speed", "float64", "rad/s", "ISO 6336-1 resonance speed n_E1 (Eq. 6)"),
        ("iso_main_resonance_lower", "float64", "1",
         "ISO 6336-1 N_S, lower limit of the main resonance range"),
    ])
    variables += channel_statistics_variables("the record from its second mesh period")
    variables += result_variables([
        ("film_ratio_share_below", "float64", "1",
         "share of the steps in contact with the film ratio below rating.minimum_film_ratio"),
        ("flash_temperature_iso_friction_max", "float64", "K",
         "largest flash temperature with the ISO/TS 6336-20 mean friction coefficient"),
    ])
    nodes = len(bearing_nodes(system))
    variables += [
        ResultVariable("bearing_peak_to_peak", shape=(nodes, 2),
                       dims=("bearing_node", "direction"), unit="m",
                       description="max - min of the x and y displacement of each bearing node"),
    ]
    variables += [RUN_VARIABLES[name] for name in _RUN_RESULTS]
    variables += [ResultVariable(f"time_{part}_s", unit="s",
                                 description=f"wall time of the point's {part}")
                  for part in COST_PARTS]
    return ResultSchema(tuple(variables), state_size=0)


def operating_map_point(config: Config, coords: Mapping[str, float],
                        initial_state: np.ndarray | None, *,
                        options: OperatingMapOptions) -> tuple[dict[str, Any], None]:
    """One point of an operating map (the point-function protocol; no state).

    Parameters
    ----------
    config : Config
        The configuration with the point's values applied (``operating.speed``
        [rad/s], ``operating.torque`` [N m], ``lubricant.viscosity`` [Pa s]).
    coords : mapping
        Axis name -> SI value (not used for the computation).
    initial_state : None
        Not used: every point starts from the static equilibrium.
    options : OperatingMapOptions
        Bound by :func:`point_function`.

    Returns
    -------
    (dict, None)
        The result of :func:`operating_map_schema`.

    Notes
    -----
    A diverged run gives ``dynamic_stability`` margin 0, class "diverged" and NaN
    elsewhere.  The XuExtrapolationWarning of the point is kept as ``xu_extrapolated``.
    """
    result, extrapolated = noting_xu_extrapolation(functools.partial(_point, config, options))
    result["xu_extrapolated"] = extrapolated
    return result, None


def _empty(system: GearRotorSystem) -> dict[str, Any]:
    result: dict[str, Any] = {}
    for c in CRITERIA:
        result[f"margin_{c.name}"] = math.nan
        result[f"value_{c.name}"] = math.nan
    result |= channel_statistics(None)
    result |= {"envelope_margin": math.nan, "governing": -1, "film_ratio_share_below": math.nan,
               "flash_temperature_iso_friction_max": math.nan,
               "bearing_peak_to_peak": np.full((len(bearing_nodes(system)), 2), math.nan),
               "classification": LABELS.index("diverged")}
    return result | lyapunov_values(None)


def _point(config: Config, options: OperatingMapOptions) -> dict[str, Any]:
    run_options = options.run
    clock = {part: 0.0 for part in COST_PARTS}
    tick = time.perf_counter()

    def lap(part: str) -> None:
        nonlocal tick
        now = time.perf_counter()
        clock[part] += now - tick
        tick = now

    system = build_system(config)
    teeth = system.geometry.teeth
    n = run_options.steps_per_mesh_period
    gp = gear_rotor_problem(config, system, steps_per_mesh_period=n)
    kv = iso_dynamic_factor(config, system, speed=gp.speed, torque=gp.torque)
    dofs = criteria_record_dofs(system)
    nodes = bearing_nodes(system)
    prepared = prepare(gp.problem, method=run_options.method)
    lap("eigenproblem")
    result = _empty(system)
    result |= {"iso_dynamic_factor": kv.dynamic_factor,
               "iso_resonance_speed": kv.resonance_speed,
               "iso_main_resonance_lower": kv.lower_limit}
    common_period = gp.strides["common_period"] * gp.problem.time_step
    try:
        run = criteria_run(gp, run_options, prepared, dofs)
        lap("run")
        lyap = (_lyapunov(gp, prepared, run.final_state, run_options)
                if run_options.with_lyapunov else None)
        lap("lyapunov")
    except SimulationError:
        lap("run")
        result["margin_dynamic_stability"] = 0.0
        result["envelope_margin"] = 0.0
        result["governing"] = envelope_criteria().index("dynamic_stability")
        return result | {f"time_{p}_s": clock[p] for p in COST_PARTS}
    ds = criteria_channels(gp, run, dofs)
    lap("replay")
    exponent = math.nan if lyap is None else lyap.exponent
    error = math.nan if lyap is None else lyap.standard_error
    samples = criteria_section(gp, run, dofs, run_options, teeth)
    zero_one = zero_one_test_decorrelated(samples[:, 0])
    verdict = classify_section(samples, teeth=teeth, section=run_options.section,
                               zero_one_K=None if zero_one is None else float(zero_one.K),
                               lyapunov_exponent=None if lyap is None else exponent,
                               lyapunov_standard_error=None if lyap is None else error,
                               common_period_duration=common_period,
                               tolerance=run_options.tolerance)
    criteria = criteria_from_record(config, system, gp, ds, verdict=verdict,
                                    lyapunov=(exponent, error), kv=kv,
                                    criticals=list(options.criticals))
    for c in criteria:
        result[f"margin_{c.name}"] = c.margin
        result[f"value_{c.name}"] = c.value
    inside = [c for c in criteria if c.in_envelope and not math.isnan(c.margin)]
    if inside:
        worst = min(inside, key=lambda c: c.margin)
        result["envelope_margin"] = worst.margin
        result["governing"] = envelope_criteria().index(worst.name)
    result |= channel_statistics(ds)
    contact = np.asarray(ds["contact_regime"].values) != 0
    ratio = np.asarray(ds["film_thickness_ratio"].values, dtype=float)[contact]
    result["film_ratio_share_below"] = (float(np.mean(ratio < config.rating.minimum_film_ratio))
                                        if ratio.size else 0.0)
    mu_m = mean_friction_iso6336_20(system, config, speed=gp.speed, torque=gp.torque,
                                    dynamic_factor=result["value_dynamic_factor"])
    result["flash_temperature_iso_friction_max"] = float(np.nanmax(
        flash_temperature_with_friction(gp, ds, mu_m)))
    result["bearing_peak_to_peak"] = np.array(
        [[float(np.ptp(ds[f"node{k}_{d}"].values)) for d in ("x", "y")] for k in nodes])
    result |= lyapunov_values(lyap)
    result["classification"] = LABELS.index(verdict.label)
    lap("criteria")
    return result | {f"time_{p}_s": clock[p] for p in COST_PARTS}

"""Operating-risk criteria at one operating point: sourced margins from a time response.

:func:`evaluate_operating_point` runs the gear-rotor at (speed, torque, viscosity)
the way a gear-sweep point does (:mod:`gearrotor.analysis.gear_sweep`: static
equilibrium, transient, record, optional Lyapunov exponent), also recording the
lateral displacements of every bearing node, and turns the record into one
:class:`Criterion` per check, each a dimensionless margin (>= 1 acceptable,
NaN: not evaluated, with the reason in ``detail``):

- dynamic stability: class of the response and the largest Lyapunov exponent
  with its error;
- tooth contact: contact-loss share, back-flank share, impacts per pinion
  revolution;
- dynamic load: the dynamic factor of the response against the ISO 6336-1
  Method B K_v of the pair;
- scuffing: the ISO/TS 6336-20 safety factor S_B with the model's flash
  temperature, and with the standard's mean friction coefficient;
- film: the minimum film ratio lambda = h_min/S and its share of the mesh cycle
  below the limit; the ISO/TS 6336-22 micropitting safety when configured;
- lateral vibration: peak-to-peak vibration at the bearing nodes against the
  API 617 limit (linear unbalance response and time response), and the API
  617/684 separation margin of rotor 1's critical speeds.

The definitions, equations and sources are in docs/operating-maps.md; the
formulas themselves are the pure functions of :mod:`gearrotor.rating`, and the
per-record reductions live in :mod:`gearrotor.analysis.criteria_record`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from gearrotor.analysis.chaos import zero_one_test
from gearrotor.analysis.criteria_record import (
    IsoDynamicFactor,
    bearing_nodes,
    bearing_peak_to_peak,
    bode_critical_speeds,
    contact_statistics,
    criteria_channels,
    criteria_record_dofs,
    criteria_run,
    criteria_section,
    critical_speed_margins,
    film_ratio_along_path,
    flash_temperature_with_friction,
    iso_dynamic_factor,
    lyapunov_with_error,
    mean_friction_iso6336_20,
    pitch_roughness_ra,
)
from gearrotor.analysis.gear_sweep import GearSweepOptions, classify_section
from gearrotor.analysis.simulate import (
    gear_rotor_problem,
    noting_xu_extrapolation,
)
from gearrotor.integrate import SimulationError, prepare
from gearrotor.io.config import Config
from gearrotor.rating.api_vibration import vibration_limit_api617
from gearrotor.rating.iso6336_scuffing import (
    scuffing_safety_factor_flash,
    scuffing_temperature_fzg,
)
from gearrotor.rating.micropitting import (
    micropitting_safety_factor,
    specific_film_thickness_iso6336_22,
)
from gearrotor.system.model import GearRotorSystem, build_system

__all__ = [
    "Criterion",
    "OperatingPointCriteria",
    "criteria_from_record",
    "criteria_options",
    "evaluate_operating_point",
    "ratio_margin",
]

#: The classifier's threshold on lambda T_c above which a response is chaotic
#: (``gearrotor.analysis.classify.classify_response``, ``lyapunov_threshold``).
LYAPUNOV_THRESHOLD = 0.1


def ratio_margin(limit, value):
    """Margin of a quantity that must not exceed a limit: limit / value [-].

    ``value <= 0`` gives +inf (nothing to limit; inclusive), NaN in either gives NaN;
    a limit of 0 with a positive value gives 0.

    >>> ratio_margin(2.0, 1.0), ratio_margin(0.0, 0.0), ratio_margin(0.0, 0.5)
    (2.0, inf, 0.0)
    """
    limit, value = float(limit), float(value)
    if math.isnan(limit) or math.isnan(value):
        return math.nan
    return math.inf if value <= 0.0 else limit / value


@dataclass(frozen=True)
class Criterion:
    """One criterion at an operating point.

    Attributes
    ----------
    name : str
        Identifier (``"scuffing_model_friction"``, ...).
    group : str
        The family of docs/operating-maps.md (``"scuffing"``, ...).
    margin : float
        Dimensionless margin, >= 1 acceptable; NaN when not evaluated [-].
    value, limit : float
        The compared quantity and its limit, in ``unit`` (for a margin that is a
        safety factor, value is the factor and limit its minimum).
    unit : str
        Unit of value and limit.
    definition : str
        How the margin follows from value and limit.
    source : str
        The standard's clause or the project's policy the limit comes from.
    detail : str
        The governing detail (node, critical speed, range...) or why it is NaN.
    in_envelope : bool
        Whether the criterion enters the envelope of the operating point (False for
        a machine-level check that does not depend on the point).
    """

    name: str
    group: str
    margin: float
    value: float
    limit: float
    unit: str
    definition: str
    source: str
    detail: str
    in_envelope: bool = True


@dataclass(frozen=True)
class OperatingPointCriteria:
    """Every criterion at one operating point, and their envelope.

    Attributes: ``speed`` [rad/s], ``torque`` [N m], ``viscosity`` [Pa s],
    ``criteria`` (tuple of :class:`Criterion`), ``iso_dynamic_factor``
    (:class:`~gearrotor.analysis.criteria_record.IsoDynamicFactor`),
    ``xu_extrapolated`` (the entrainment velocity left the 40 m/s range of the Xu et al.
    friction regression during the run: the model's friction, hence its flash
    temperature, is extrapolated; the warning is not printed but kept here).
    """

    speed: float
    torque: float
    viscosity: float
    criteria: tuple[Criterion, ...]
    iso_dynamic_factor: IsoDynamicFactor
    xu_extrapolated: bool = False

    def criterion(self, name: str) -> Criterion:
        """The criterion called ``name``."""
        for c in self.criteria:
            if c.name == name:
                return c
        raise KeyError(f"no criterion {name!r}; criteria: {[c.name for c in self.criteria]}")

    @property
    def envelope_margin(self) -> float:
        """Smallest margin of the criteria in the envelope (NaN ones left out) [-]."""
        margins = [c.margin for c in self.criteria if c.in_envelope and not math.isnan(c.margin)]
        return min(margins) if margins else math.nan

    @property
    def governing(self) -> str:
        """Name of the criterion with the smallest margin ("" if none was evaluated)."""
        best = [c for c in self.criteria if c.in_envelope and not math.isnan(c.margin)]
        return min(best, key=lambda c: c.margin).name if best else ""

    def to_dataset(self) -> xr.Dataset:
        """The criteria as an xarray Dataset along ``criterion``, the envelope in attrs."""
        names = [c.name for c in self.criteria]

        def column(attr):
            return ("criterion", [getattr(c, attr) for c in self.criteria])

        return xr.Dataset(
            {"margin": ("criterion", [c.margin for c in self.criteria], {"units": "1"}),
             "value": column("value"), "limit": column("limit")},
            coords={"criterion": names, "group": column("group"), "unit": column("unit"),
                    "definition": column("definition"), "source": column("source"),
                    "detail": column("detail"), "in_envelope": column("in_envelope")},
            attrs={"speed_rad_s": self.speed, "speed_rpm": self.speed * 30 / math.pi,
                   "torque_N_m": self.torque, "viscosity_Pa_s": self.viscosity,
                   "envelope_margin": self.envelope_margin, "governing": self.governing,
                   "xu_extrapolated": int(self.xu_extrapolated)})


def criteria_options(config: Config, **changes) -> GearSweepOptions:
    """Run options of :func:`evaluate_operating_point`: the gear-sweep point's, with the
    Lyapunov exponent on and ``solver.steps_per_mesh_period``; ``changes`` override."""
    values = {"steps_per_mesh_period": config.solver.steps_per_mesh_period,
              "with_lyapunov": True} | changes
    return GearSweepOptions(**values)


def _criterion(name, group, margin, value, limit, unit, definition, source, detail,
               in_envelope=True) -> Criterion:
    return Criterion(name, group, float(margin), float(value), float(limit), unit, definition,
                     source, detail, in_envelope)


_RATIO = "limit / value"
_NAN = math.nan


def _stability(verdict, lyap, common_period) -> Criterion:
    exponent, error = lyap
    value = exponent * common_period if np.isfinite(exponent) else _NAN
    label = verdict.label if verdict is not None else "diverged"
    if label in ("chaotic", "diverged"):
        margin = 0.0
    elif label == "undetermined":
        margin = _NAN
    elif np.isfinite(value):
        margin = ratio_margin(LYAPUNOV_THRESHOLD, value)
    else:
        margin = _NAN
    reason = verdict.reason if verdict is not None else "the integration diverged"
    significant = ("" if not np.isfinite(error) else
                   "; lambda differs from 0 by more than two standard errors"
                   if abs(exponent) > 2 * error else
                   "; lambda is within two standard errors of 0 (the sign is not resolved)")
    detail = (f"class {label}; lambda = {exponent:.4g} +- {error:.2g} 1/s (standard error), "
              f"T_c = {common_period:.4g} s{significant}; {reason}")
    return _criterion("dynamic_stability", "dynamic stability", margin, value,
                      LYAPUNOV_THRESHOLD, "1",
                      "0 if chaotic or diverged, NaN if undetermined, else 0.1 / (lambda T_c) "
                      "(inf for lambda <= 0, a contracting response)",
                      "classifier threshold lambda T_c = 0.1 (gearrotor.analysis.classify; "
                      "MODEL.md section 19)", detail)


def _contact(stats, rating) -> list[Criterion]:
    source = "policy (rating.permissible_*; no standard limits it)"
    return [
        _criterion("contact_loss", "tooth contact",
                   ratio_margin(rating.permissible_contact_loss, stats["loss"]), stats["loss"],
                   rating.permissible_contact_loss, "1", _RATIO, source,
                   "share of the recorded steps with the teeth apart"),
        _criterion("back_flank_contact", "tooth contact",
                   ratio_margin(rating.permissible_back_flank_contact, stats["back"]),
                   stats["back"], rating.permissible_back_flank_contact, "1", _RATIO, source,
                   "share of the recorded steps in back-flank contact"),
        _criterion("impacts", "tooth contact",
                   ratio_margin(rating.permissible_impacts_per_revolution, stats["impacts"]),
                   stats["impacts"], rating.permissible_impacts_per_revolution,
                   "1/rev", _RATIO, source,
                   "re-engagements (separation -> contact) per pinion revolution"),
    ]


def _dynamic_load(ds, static_force, kv: IsoDynamicFactor, rating) -> Criterion:
    factor = float(np.nanmax(ds["tooth_force"].values)) / static_force
    limit = rating.permissible_dynamic_factor or kv.dynamic_factor
    source = ("rating.permissible_dynamic_factor" if rating.permissible_dynamic_factor else
              "ISO 6336-1:2006 Method B K_v (Eqs. 6, 9, 11-22)")
    detail = (f"K_dyn = max P / (T / r_b1) = {factor:.4f}; ISO K_v = {kv.dynamic_factor:.4f} "
              f"({kv.speed_range}, N = {kv.resonance_ratio:.3f}, n_E1 = "
              f"{kv.resonance_speed * 30 / math.pi:.0f} rpm, N_S = {kv.lower_limit:.3f})")
    return _criterion("dynamic_factor", "dynamic load", ratio_margin(limit, factor), factor,
                      limit, "1", _RATIO, source, detail)


def _scuffing(gp, ds, config, system, dynamic_factor) -> list[Criterion]:
    rating, stage = config.rating, config.lubricant.fzg_load_stage
    bulk = config.thermal.gear_bulk_temperature
    oil = rating.oil_temperature if rating.oil_temperature is not None else bulk
    source = "ISO/TS 6336-20:2017 flash-temperature method (S_B >= rating.minimum_scuffing_safety)"
    definition = "S_B / S_B,min, S_B = (theta_S - theta_oil) / (theta_B,max - theta_oil)"
    if stage is None:
        why = "not evaluated: give lubricant.fzg_load_stage (the oil's FZG A/8.3/90 stage)"
        return [_criterion(n, "scuffing", _NAN, _NAN, rating.minimum_scuffing_safety, "1",
                           definition, source, why)
                for n in ("scuffing_model_friction", "scuffing_iso_friction")]
    theta_s = float(scuffing_temperature_fzg(stage, structural_factor=rating.structural_factor,
                                             lubricant_factor=rating.lubricant_factor))
    mu_m = mean_friction_iso6336_20(system, config, speed=gp.speed, torque=gp.torque,
                                    dynamic_factor=dynamic_factor)
    flashes = {"scuffing_model_friction": float(np.nanmax(ds["flash_temperature"].values)),
               "scuffing_iso_friction": float(np.nanmax(flash_temperature_with_friction(
                   gp, ds, mu_m)))}
    out = []
    for name, flash in flashes.items():
        s_b = float(scuffing_safety_factor_flash(scuffing_temperature=theta_s,
                                                 max_contact_temperature=bulk + flash,
                                                 oil_temperature=oil))
        friction = ("the model's friction (Eq. 15)" if name == "scuffing_model_friction"
                    else f"the standard's mean friction mu_m = {mu_m:.4f}")
        detail = (f"{friction}: theta_fl,max = {flash:.2f} K, theta_B,max = "
                  f"{bulk + flash - 273.15:.1f} degC, theta_S = {theta_s - 273.15:.1f} degC "
                  f"(FZG stage {stage:g}), theta_oil = {oil - 273.15:.1f} degC")
        out.append(_criterion(name, "scuffing", s_b / rating.minimum_scuffing_safety, s_b,
                              rating.minimum_scuffing_safety, "1", definition, source, detail))
    return out


def _film(gp, ds, config, system) -> list[Criterion]:
    rating = config.rating
    contact = np.asarray(ds["contact_regime"].values) != 0
    lam = np.asarray(ds["film_thickness_ratio"].values, dtype=float)[contact]
    h = np.asarray(ds["film_thickness"].values, dtype=float)[contact]
    lam_min = float(np.min(lam)) if lam.size else math.inf
    below = float(np.mean(lam < rating.minimum_film_ratio)) if lam.size else 0.0
    s = system.config.gear
    composite = math.hypot(s.pinion.roughness_rq, s.wheel.roughness_rq)
    mean_force = float(np.mean(ds["tooth_force"].values[contact])) if contact.any() else 0.0
    path = ""
    if mean_force > 0:
        position, ratio = film_ratio_along_path(gp, mean_force)
        k = int(np.argmin(ratio))
        path = (f"; along the path of contact at the mean P = {mean_force / 1e3:.2f} kN: "
                f"lambda {ratio.min():.3f} to {ratio.max():.3f}, smallest at s = "
                f"{position[k] * 1e3:.2f} mm from T1 (path {position[0] * 1e3:.2f} to "
                f"{position[-1] * 1e3:.2f} mm)")
    out = [_criterion(
        "film_ratio", "film", lam_min / rating.minimum_film_ratio, lam_min,
        rating.minimum_film_ratio, "1", "lambda_min / lambda_limit",
        "policy (rating.minimum_film_ratio); lambda = h_min / S, paper Eq. 12",
        f"lambda = h_min / S with S = sqrt(Rq1^2 + Rq2^2) = {composite * 1e6:.2f} um "
        f"(minimum over the contact at each step, then over the record); "
        f"{below:.1%} of the steps in contact below {rating.minimum_film_ratio:g}{path}")]
    ra = pitch_roughness_ra(config)
    gf_min = float(specific_film_thickness_iso6336_22(np.min(h), ra, ra)) if h.size else math.inf
    permissible = rating.permissible_specific_film_thickness
    definition = "S_lambda / S_lambda,min, S_lambda = lambda_GF,min / lambda_GFP"
    source = "ISO/TS 6336-22:2018 (lambda_GF = h / Ra, Ra = (Ra1 + Ra2)/2)"
    if permissible is None:
        out.append(_criterion("micropitting", "film", _NAN, gf_min,
                              rating.minimum_micropitting_safety, "1", definition, source,
                              f"not evaluated: give rating.permissible_specific_film_thickness "
                              f"(lambda_GFP of the oil); lambda_GF,min = {gf_min:.3f} with "
                              f"Ra = {ra * 1e6:.3f} um"))
    else:
        s_lam = float(micropitting_safety_factor(gf_min, permissible))
        out.append(_criterion("micropitting", "film",
                              s_lam / rating.minimum_micropitting_safety, s_lam,
                              rating.minimum_micropitting_safety, "1", definition, source,
                              f"lambda_GF,min = {gf_min:.3f}, lambda_GFP = {permissible:g}, "
                              f"Ra = {ra * 1e6:.3f} um"))
    return out


def _lateral(ds, config, system, speed, criticals=None) -> list[Criterion]:
    rating = config.rating
    nodes = bearing_nodes(system)
    limit = rating.vibration_limit
    if limit is None and rating.maximum_continuous_speed is not None:
        limit = float(vibration_limit_api617(rating.maximum_continuous_speed))
    source = ("rating.vibration_limit" if rating.vibration_limit is not None else
              "API 617 7th ed. 2.6.2.11: A1 = 25.4 sqrt(12000/N_mc) um, <= 25.4 um")
    why = ("" if limit is not None else
           "not evaluated: give rating.maximum_continuous_speed (or rating.vibration_limit)")
    limit = _NAN if limit is None else limit
    out = []
    linear, time_pp = bearing_peak_to_peak(system, ds, nodes, speed)
    for name, values, what in (("vibration_unbalance", linear,
                                "linear unbalance response at the operating speed (2 x the sum "
                                "of both rotors' orbit semi-axes)"),
                               ("vibration_time_response", time_pp,
                                "time response (max of x and y peak to peak over the record)")):
        node = max(values, key=values.get)
        pp = values[node]
        detail = why or (f"{what}; largest at node {node}: {pp * 1e6:.3f} um; limit "
                         f"{limit * 1e6:.2f} um")
        out.append(_criterion(name, "lateral vibration", ratio_margin(limit, pp), pp, limit, "m",
                              _RATIO, source, detail))
    sm_source = ("API 617 7th ed. 2.6.2.10 (AF by the half-power method; SM = 17 (1 - 1/(AF - "
                 "1.5)) % below, 10 + 17 (1 - 1/(AF - 1.5)) % above; none for AF < 2.5)")
    sm_def = "actual separation / required separation (0 inside, inf if none is required)"
    criticals = bode_critical_speeds(system, config) if criticals is None else criticals
    here = critical_speed_margins(criticals, low=speed, high=speed)
    out.append(_criterion("separation_operating_speed", "lateral vibration", here.margin,
                          here.actual, here.required, "1", sm_def, sm_source, here.detail))
    if rating.minimum_operating_speed is None or rating.maximum_continuous_speed is None:
        out.append(_criterion("separation_speed_range", "lateral vibration", _NAN, _NAN, _NAN,
                              "1", sm_def, sm_source, "not evaluated: give "
                              "rating.minimum_operating_speed and maximum_continuous_speed",
                              in_envelope=False))
    else:
        rng = critical_speed_margins(criticals, low=rating.minimum_operating_speed,
                                     high=rating.maximum_continuous_speed)
        out.append(_criterion("separation_speed_range", "lateral vibration", rng.margin,
                              rng.actual, rng.required, "1", sm_def, sm_source, rng.detail,
                              in_envelope=False))
    return out


def evaluate_operating_point(config: Config, *, speed: float, torque: float, viscosity: float,
                             system: GearRotorSystem | None = None,
                             options: GearSweepOptions | None = None) -> OperatingPointCriteria:
    """Evaluate every criterion at one operating point of ``config``.

    Parameters
    ----------
    config : Config
        The machine, with its ``[rating]`` table and ``lubricant.fzg_load_stage``.
    speed : float
        Pinion speed Omega1 [rad/s].
    torque : float
        Mean pinion torque [N m], > 0.
    viscosity : float
        Oil viscosity [Pa s].
    system : GearRotorSystem, optional
        ``build_system(config)`` if not given.
    options : GearSweepOptions, optional
        Steps per mesh period, transient and record [mesh periods], section and
        Lyapunov settings; default :func:`criteria_options`.

    Returns
    -------
    OperatingPointCriteria
        Every :class:`Criterion` and the envelope (``envelope_margin``, ``governing``).

    Notes
    -----
    The run is that of a gear-sweep point (static equilibrium, ``transient`` then
    ``record`` mesh periods, classification of the ``section`` samples, the
    Lyapunov exponent from the final state), with the bearing nodes' x and y also
    recorded; the mesh channels are read from the second recorded mesh period on
    (the first is the relaxation of their replay).  A diverged run gives dynamic
    stability 0 and no other criterion.  The XuExtrapolationWarning of the run is
    not printed but kept as ``xu_extrapolated`` (as the gear-sweep point does).
    """
    if not torque > 0:
        raise ValueError(f"torque must be > 0 N m for the criteria (they compare with the "
                         f"static tooth force T / r_b1), got {torque!r}")
    system = build_system(config) if system is None else system
    options = criteria_options(config) if options is None else options
    (criteria, kv), extrapolated = noting_xu_extrapolation(
        lambda: _evaluate(config, system, options, speed, torque, viscosity))
    return OperatingPointCriteria(speed, torque, viscosity, criteria, kv, extrapolated)


def _evaluate(config, system, options, speed, torque, viscosity):
    """The body of :func:`evaluate_operating_point`: (criteria, ISO K_v)."""
    teeth = system.geometry.teeth
    n = options.steps_per_mesh_period
    gp = gear_rotor_problem(config, system, speed=speed, torque=torque, viscosity=viscosity,
                            steps_per_mesh_period=n)
    kv = iso_dynamic_factor(config, system, speed=speed, torque=torque)
    dofs = criteria_record_dofs(system)
    prepared = prepare(gp.problem, method=options.method)
    common_period = gp.strides["common_period"] * gp.problem.time_step
    try:
        run = criteria_run(gp, options, prepared, dofs)
    except SimulationError:
        return (_stability(None, (_NAN, _NAN), common_period),), kv
    ds = criteria_channels(gp, run, dofs)
    lyap = (lyapunov_with_error(gp, prepared, run.final_state, options)
            if options.with_lyapunov else (_NAN, _NAN))
    samples = criteria_section(gp, run, dofs, options, teeth)
    k_value = float(zero_one_test(samples[:, 0]).K) if len(samples) >= 30 else None
    verdict = classify_section(samples, teeth=teeth, section=options.section,
                               zero_one_K=k_value,
                               lyapunov_exponent=lyap[0] if np.isfinite(lyap[0]) else None,
                               lyapunov_standard_error=lyap[1] if np.isfinite(lyap[0])
                               else None,
                               common_period_duration=common_period,
                               tolerance=options.tolerance)
    criteria = criteria_from_record(config, system, gp, ds, verdict=verdict, lyapunov=lyap,
                                    kv=kv)
    return criteria, kv


def criteria_from_record(config: Config, system: GearRotorSystem, gp, ds: xr.Dataset, *,
                         verdict, lyapunov: tuple[float, float], kv: IsoDynamicFactor,
                         criticals=None) -> tuple[Criterion, ...]:
    """Every criterion of a finished run, in the order of :func:`evaluate_operating_point`.

    Parameters
    ----------
    config, system
        The machine.
    gp : GearRotorProblem
        The problem that was run (speed [rad/s], torque [N m], viscosity [Pa s]).
    ds : xarray.Dataset
        The mesh channels of the record (from its second mesh period on) and the
        bearing nodes' ``node<k>_x``, ``node<k>_y`` [m].
    verdict : Classification or None
        The class of the response (None: the run diverged).
    lyapunov : (float, float)
        Largest Lyapunov exponent and its standard error [1/s] (NaN if not run).
    kv : IsoDynamicFactor
        The ISO 6336-1 K_v at the point.
    criticals : list, optional
        :func:`~gearrotor.analysis.criteria_record.bode_critical_speeds` of ``system``
        (a property of the machine: a map computes it once); computed if not given.
    """
    n = gp.steps_per_mesh_period
    common_period = gp.strides["common_period"] * gp.problem.time_step
    static_force = gp.torque / system.geometry.base_radius[0]
    stats = contact_statistics(ds["contact_regime"].values,
                               pinion_teeth=system.geometry.teeth[0], steps_per_mesh_period=n)
    dynamic = _dynamic_load(ds, static_force, kv, config.rating)
    criteria = [_stability(verdict, lyapunov, common_period), *_contact(stats, config.rating),
                dynamic, *_scuffing(gp, ds, config, system, dynamic.value),
                *_film(gp, ds, config, system),
                *_lateral(ds, config, system, gp.speed, criticals)]
    return tuple(criteria)


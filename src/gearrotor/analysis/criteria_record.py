"""Reductions of a gear-rotor record and of the linear model that the criteria need.

Each function turns what a run records (the channels of
:func:`gearrotor.analysis.simulate.mesh_channels_dataset`, the recorded DOFs) or
the linear model into the inputs of the rating formulas of
:mod:`gearrotor.analysis.criteria` and :mod:`gearrotor.rating`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import xarray as xr

from gearrotor.analysis.gear_sweep import section_length
from gearrotor.analysis.response import unbalance_response
from gearrotor.analysis.simulate import (
    default_record_dofs,
    mesh_channels_dataset,
    result_dataset,
    run_problem,
)
from gearrotor.gearmesh.force import contact_point_values
from gearrotor.gearmesh.stiffness import single_tooth_stiffness_iso6336, virtual_teeth_iso6336
from gearrotor.geometry.kinematics import normal_relative_radius
from gearrotor.io.config import Config
from gearrotor.kernels.layout import REGIME_BACK_CONTACT, REGIME_BACK_GRAZING, REGIME_SEPARATED
from gearrotor.rating.api_vibration import (
    amplification_factor_half_power,
    required_separation_margin_api617,
    response_peaks,
    separation_margin,
)
from gearrotor.rating.iso6336_dynamic import (
    SPEED_RANGES,
    dynamic_factor_iso6336_method_b,
    main_resonance_lower_limit_iso6336,
    pitch_deviation_iso1328,
    profile_form_deviation_iso1328,
    resonance_speed_iso6336,
    running_in_allowance_case_hardened_iso6336,
    running_in_tip_relief_iso6336,
    speed_range_iso6336,
)
from gearrotor.rating.iso6336_scuffing import mean_friction_coefficient_iso6336_20
from gearrotor.rating.micropitting import arithmetic_roughness_gaussian
from gearrotor.system.model import GearRotorSystem

__all__ = [
    "CriticalSpeedMargin",
    "IsoDynamicFactor",
    "bearing_nodes",
    "bearing_peak_to_peak",
    "bode_critical_speeds",
    "contact_statistics",
    "critical_speed_margins",
    "criteria_channels",
    "criteria_record_dofs",
    "criteria_run",
    "criteria_section",
    "film_ratio_along_path",
    "flash_temperature_with_friction",
    "iso_dynamic_factor",
    "lyapunov_with_error",
    "mean_friction_iso6336_20",
    "pitch_roughness_ra",
]


# ------------------------------------------------------------------ tooth contact
def contact_statistics(regime, *, pinion_teeth: int, steps_per_mesh_period: int) -> dict:
    """Contact-loss share, back-flank share and impacts per pinion revolution of a record.

    Parameters
    ----------
    regime : array_like of int, shape (n,)
        ``contact_regime`` of consecutive steps (codes of ``gearrotor.kernels.layout``).
    pinion_teeth, steps_per_mesh_period : int
        z1 and N: a pinion revolution is z1 N steps.

    Returns
    -------
    dict
        ``loss``: share of steps with the teeth apart (regime 0) [-]; ``back``: share
        in back-flank contact or grazing (2, 4) [-]; ``impacts``: transitions from
        apart to any contact, per pinion revolution [1/rev].

    Examples
    --------
    >>> contact_statistics([1, 1, 0, 0, 1, 2, 0, 1], pinion_teeth=1, steps_per_mesh_period=4)
    {'loss': 0.375, 'back': 0.125, 'impacts': 1.0}
    """
    r = np.asarray(regime, dtype=int)
    apart = r == REGIME_SEPARATED
    back = (r == REGIME_BACK_CONTACT) | (r == REGIME_BACK_GRAZING)
    impacts = int(np.count_nonzero(apart[:-1] & ~apart[1:] & (r[1:] >= 0)))
    revolutions = r.size / (pinion_teeth * steps_per_mesh_period)
    return {"loss": float(np.mean(apart)), "back": float(np.mean(back)),
            "impacts": impacts / revolutions}


# ------------------------------------------------------------------ dynamic load
class IsoDynamicFactor(NamedTuple):
    """ISO 6336-1 Method B K_v of the pair at one operating point, with every input.

    Attributes (SI): ``dynamic_factor`` K_v [-], ``speed_range`` (a name of
    :data:`~gearrotor.rating.iso6336_dynamic.SPEED_RANGES`), ``resonance_speed``
    Omega_E1 [rad/s], ``resonance_ratio`` N [-], ``lower_limit`` N_S [-],
    ``specific_load`` F_t K_A / b [N/m], ``single_stiffness`` c' [N/m^2],
    ``mesh_stiffness_per_width`` c_gamma_alpha [N/m^2], ``reduced_mass_per_width``
    m_red [kg/m], ``pitch_deviation`` f_pb, ``profile_deviation`` f_f_alpha,
    ``running_in_pitch`` y_p, ``running_in_profile`` y_f, ``tip_relief`` C_a [m],
    ``total_contact_ratio`` eps_gamma [-], ``accuracy_grade`` Q [-].
    """

    dynamic_factor: float
    speed_range: str
    resonance_speed: float
    resonance_ratio: float
    lower_limit: float
    specific_load: float
    single_stiffness: float
    mesh_stiffness_per_width: float
    reduced_mass_per_width: float
    pitch_deviation: float
    profile_deviation: float
    running_in_pitch: float
    running_in_profile: float
    tip_relief: float
    total_contact_ratio: float
    accuracy_grade: int


def iso_dynamic_factor(config: Config, system: GearRotorSystem, *, speed: float,
                       torque: float) -> IsoDynamicFactor:
    """The ISO 6336-1 Method B dynamic factor of the configured pair at (speed, torque).

    Notes
    -----
    - c' from :func:`gearrotor.gearmesh.stiffness.single_tooth_stiffness_iso6336`
      (Method B); c_gamma_alpha = k_m / b and m_red = m_e / b from the model (its
      mean mesh stiffness and the equivalent mass of its gear bodies), so n_E1 is the
      resonance of the mesh the model integrates.
    - F_t = T / r_1 at the reference circle; specific load F_t K_A / b.
    - f_pb, f_f_alpha: ``rating.pitch_deviation``, ``rating.profile_deviation`` or
      ISO 1328-1 at ``rating.accuracy_grade`` for the coarser of the two gears (the
      larger value); y_p, y_f: configured or the case-hardened rule; C_a: configured
      or C_ay from ``rating.contact_fatigue_limit``.
    """
    g, rating = system.geometry, config.rating
    b = g.face_width
    zn = [virtual_teeth_iso6336(z, g.helix_angle) for z in g.teeth]
    c_single = float(single_tooth_stiffness_iso6336(
        zn[0], zn[1], g.profile_shift[0], g.profile_shift[1], helix_angle=g.helix_angle,
        normal_pressure_angle=g.normal_pressure_angle,
        basic_rack_dedendum_1=g.dedendum_coefficient[0],
        basic_rack_dedendum_2=g.dedendum_coefficient[1]))
    c_gamma = system.mean_mesh_stiffness / b
    m_red = system.equivalent_mass / b
    diameters = [2.0 * r for r in g.reference_radius]
    f_pb = rating.pitch_deviation if rating.pitch_deviation is not None else max(
        float(pitch_deviation_iso1328(g.normal_module, d, rating.accuracy_grade))
        for d in diameters)
    f_fa = rating.profile_deviation if rating.profile_deviation is not None else max(
        float(profile_form_deviation_iso1328(g.normal_module, d, rating.accuracy_grade))
        for d in diameters)
    y_p = rating.running_in_pitch if rating.running_in_pitch is not None else float(
        running_in_allowance_case_hardened_iso6336(f_pb))
    y_f = rating.running_in_profile if rating.running_in_profile is not None else float(
        running_in_allowance_case_hardened_iso6336(f_fa))
    c_a = rating.tip_relief if rating.tip_relief is not None else float(
        running_in_tip_relief_iso6336(rating.contact_fatigue_limit))
    load = torque / g.reference_radius[0] * rating.application_factor / b
    omega_e = float(resonance_speed_iso6336(mesh_stiffness_per_width=c_gamma,
                                            reduced_mass_per_width=m_red,
                                            pinion_teeth=g.teeth[0]))
    ratio = abs(speed) / omega_e
    n_s = float(main_resonance_lower_limit_iso6336(load))
    eps_gamma = float(g.total_contact_ratio)
    k_v = float(dynamic_factor_iso6336_method_b(
        resonance_ratio=ratio, specific_load=load, single_stiffness=c_single,
        pitch_deviation=max(f_pb - y_p, 0.0), profile_deviation=max(f_fa - y_f, 0.0),
        tip_relief=c_a, total_contact_ratio=eps_gamma))
    return IsoDynamicFactor(
        dynamic_factor=k_v, speed_range=SPEED_RANGES[int(speed_range_iso6336(ratio, n_s))],
        resonance_speed=omega_e, resonance_ratio=ratio, lower_limit=n_s, specific_load=load,
        single_stiffness=c_single, mesh_stiffness_per_width=c_gamma,
        reduced_mass_per_width=m_red, pitch_deviation=f_pb, profile_deviation=f_fa,
        running_in_pitch=y_p, running_in_profile=y_f, tip_relief=c_a,
        total_contact_ratio=eps_gamma, accuracy_grade=rating.accuracy_grade)


# ------------------------------------------------------------------ scuffing and film
def pitch_roughness_ra(config: Config) -> float:
    """Mean arithmetic roughness Ra = (Ra1 + Ra2)/2 [m]: ``rating.roughness_ra``, else
    sqrt(2/pi) times the mean of the flanks' Rq (Gaussian surfaces)."""
    if config.rating.roughness_ra is not None:
        return config.rating.roughness_ra
    rq = 0.5 * (config.gear.pinion.roughness_rq + config.gear.wheel.roughness_rq)
    return float(arithmetic_roughness_gaussian(rq))


def mean_friction_iso6336_20(system: GearRotorSystem, config: Config, *, speed: float,
                             torque: float, dynamic_factor: float) -> float:
    """The ISO/TS 6336-20 mean friction coefficient mu_m at the pitch point.

    w_Bt = F_t K_A K_dyn / b with F_t = T / r_1 and the response's dynamic factor (the
    other load factors 1); v_Sigma,C = 2 Omega1 r_w1 sin(alpha_wt); rho_redC the normal
    relative radius at the pitch point (rho_i = r_wi sin(alpha_wt)); Ra from
    :func:`pitch_roughness_ra`; X_L = ``rating.lubricant_factor``.
    """
    g = system.geometry
    sin_a = math.sin(g.working_pressure_angle)
    rho = [r * sin_a for r in g.working_pitch_radius]
    load = (torque / g.reference_radius[0] * config.rating.application_factor
            * max(dynamic_factor, 1.0) / g.face_width)
    return float(mean_friction_coefficient_iso6336_20(
        load_per_width=load, sum_velocity=2.0 * abs(speed) * g.working_pitch_radius[0] * sin_a,
        relative_radius=float(normal_relative_radius(rho[0], rho[1], g.base_helix_angle)),
        roughness_ra=pitch_roughness_ra(config),
        lubricant_factor=config.rating.lubricant_factor))


def flash_temperature_with_friction(gp, ds: xr.Dataset, friction_coefficient: float):
    """The model's flash temperature of every recorded step with a uniform mu [K].

    Parameters
    ----------
    gp : GearRotorProblem
        The problem the record ``ds`` (tooth force, phase index) comes from.
    ds : xarray.Dataset
        The record.
    friction_coefficient : float
        mu used at every contact point [-].

    Returns
    -------
    numpy.ndarray
        Maximum over the contact of the Blok flash temperature (paper Eq. 18) with mu
        in place of the model's local friction [K]; 0 where P <= 0 (separation and
        back-flank contact: the model's flash temperature is that of the drive flank).

    Notes
    -----
    At a fixed mesh phase the Blok flash temperature of a point is mu times a factor
    times w'^0.75 with w' proportional to P (docs/model.md, the composed mesh force),
    so per phase j the per-unit-mu factor g_j = max_i dT_i / mu_i at a reference load
    P_ref (from :func:`gearrotor.gearmesh.force.contact_point_values`) gives
    dT(step) = mu g_j (P / P_ref)^0.75.  Points with mu_i = 0 (the pitch point, no
    sliding) have dT_i = 0 and are left out.
    """
    p_ref = gp.torque / gp.parameters.base_radius[0] if gp.torque > 0 else 1.0
    n_phase = gp.steps_per_mesh_period
    factor = np.zeros(n_phase)
    for j in range(n_phase):
        values = contact_point_values(phase_index=j, tooth_force=p_ref, tables=gp.tables,
                                      parameters=gp.parameters, options=gp.options,
                                      speed=gp.speed, viscosity=gp.viscosity)
        mu = np.asarray(values.friction_coefficient, dtype=float)
        use = (np.asarray(values.active) > 0) & (mu > 0)
        if np.any(use):
            factor[j] = float(np.max(np.asarray(values.flash_temperature)[use] / mu[use]))
    force = np.asarray(ds["tooth_force"].values, dtype=float)
    phase = np.asarray(ds["phase_index"].values, dtype=int) % n_phase
    loaded = force > 0
    scale = np.where(loaded, np.where(loaded, force, 0.0) / p_ref, 0.0) ** 0.75
    return friction_coefficient * factor[phase] * scale


def film_ratio_along_path(gp, tooth_force: float):
    """Film ratio lambda = h / S at every contact point of a mesh period at one load.

    Parameters
    ----------
    gp : GearRotorProblem
        The problem (tables, parameters, speed, viscosity).
    tooth_force : float
        Transverse tooth force P [N], > 0 (e.g. the mean of a record).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Position s along the line of action from T1 [m] and lambda [-] of the active
        contact points of every phase of the mesh period, sorted by s (the film ratio
        along the path of contact, paper Eqs. 12-13 by
        :func:`gearrotor.gearmesh.force.contact_point_values`).
    """
    positions, ratios = [], []
    for j in range(gp.steps_per_mesh_period):
        values = contact_point_values(phase_index=j, tooth_force=tooth_force, tables=gp.tables,
                                      parameters=gp.parameters, options=gp.options,
                                      speed=gp.speed, viscosity=gp.viscosity)
        active = np.asarray(values.active) > 0
        positions.append(np.asarray(values.position)[active])
        ratios.append(np.asarray(values.film_thickness_ratio)[active])
    s, lam = np.concatenate(positions), np.concatenate(ratios)
    order = np.argsort(s, kind="stable")
    return s[order], lam[order]


# ------------------------------------------------------------------ stability
def lyapunov_with_error(gp, prepared, state, options) -> tuple[float, float]:
    """Largest Lyapunov exponent and its standard error [1/s] from ``state``.

    The measurement of the gear-sweep point (:mod:`gearrotor.analysis.gear_sweep`):
    two trajectories in the energy norm, renormalised every
    ``options.lyapunov_interval_periods`` mesh periods until the batch-means
    standard error meets the tolerances of ``options``
    (:func:`gearrotor.analysis.chaos.largest_lyapunov_converged`).
    """
    from gearrotor.analysis.gear_sweep import _lyapunov

    result = _lyapunov(gp, prepared, state, options)
    return float(result.exponent), float(result.standard_error)


# ------------------------------------------------------------------ lateral vibration
def bearing_nodes(system: GearRotorSystem) -> list[int]:
    """Global node numbers of every bearing, rotor 1 first."""
    cfg = system.config
    n1 = cfg.rotor1.n_nodes
    return [b.node for b in cfg.rotor1.bearings] + [n1 + b.node for b in cfg.rotor2.bearings]


def bearing_peak_to_peak(system: GearRotorSystem, ds: xr.Dataset, nodes, speed: float):
    """Peak-to-peak vibration at bearing nodes [m]: (linear unbalance, time response).

    The linear value is 2 x ``lateral_amplitude_total`` of
    :func:`gearrotor.analysis.response.unbalance_response` at ``speed`` (twice the sum
    of both rotors' orbit major semi-axes: the peak-to-peak bound of the two
    harmonics); the time-response value is the larger of the x and y ranges
    (max - min) over the record of ``ds`` (variables ``node<k>_x``, ``node<k>_y``).
    """
    response = unbalance_response(system, [abs(speed)])
    total = response["lateral_amplitude_total"].isel(speed=0)
    linear = {int(k): 2.0 * float(total.sel(node=k)) for k in nodes}
    timed = {int(k): max(float(np.ptp(ds[f"node{k}_{d}"].values)) for d in ("x", "y"))
             for k in nodes}
    return linear, timed


def bode_critical_speeds(system: GearRotorSystem, config: Config):
    """Response peaks of rotor 1's bearing nodes to its own unbalance, over
    ``analysis.bode_speeds``: a list of (node, HalfPower)."""
    speeds = config.analysis.bode_speeds.values()
    nodes = [b.node for b in config.rotor1.bearings]
    response = unbalance_response(system, speeds)
    out = []
    for node in nodes:
        curve = response["lateral_amplitude"].sel(node=node, excitation="rotor1_1x").values
        out.extend((node, amplification_factor_half_power(speeds, curve, k))
                   for k in response_peaks(curve))
    return out


class CriticalSpeedMargin(NamedTuple):
    """The governing critical speed: ``margin`` [-], ``actual`` and ``required``
    separation [fraction of the speed], ``detail``."""

    margin: float
    actual: float
    required: float
    detail: str


def critical_speed_margins(criticals, *, low: float, high: float) -> CriticalSpeedMargin:
    """API 617 separation margin of every critical speed from [low, high] [rad/s].

    For each (node, HalfPower) of :func:`bode_critical_speeds`: the required separation
    of :func:`~gearrotor.rating.api_vibration.required_separation_margin_api617` (with
    AF -> inf, the largest requirement, when a half-power point is off the grid), the
    actual one of :func:`~gearrotor.rating.api_vibration.separation_margin`, and the
    margin actual / required (inf when none is required, 0 when the critical speed lies
    in the range and a separation is required).  Returns the smallest margin.
    """
    worst = CriticalSpeedMargin(math.inf, math.nan, 0.0, "no response peak on the Bode grid")
    for node, hp in criticals:
        af = hp.amplification_factor if np.isfinite(hp.amplification_factor) else math.inf
        actual = float(separation_margin(hp.critical_speed, minimum_operating_speed=low,
                                         maximum_continuous_speed=high))
        below = hp.critical_speed < low
        if hp.critical_speed < low or hp.critical_speed > high:
            required = float(required_separation_margin_api617(af, below_operating_range=below))
        else:
            required = float(required_separation_margin_api617(af, below_operating_range=False))
        margin = math.inf if required == 0 else max(actual, 0.0) / required
        where = "below" if below else ("above" if hp.critical_speed > high else "inside")
        detail = (f"critical speed {hp.critical_speed * 30 / math.pi:.0f} rpm at node {node} "
                  f"({where} {low * 30 / math.pi:.0f}-{high * 30 / math.pi:.0f} rpm), AF = "
                  f"{hp.amplification_factor:.3g}; separation {actual:.1%}, required "
                  f"{required:.1%}")
        if margin < worst.margin or (math.isinf(worst.margin) and math.isnan(worst.actual)):
            worst = CriticalSpeedMargin(margin, actual, required, detail)
    return worst


# --- the run the criteria read (an operating point, a point of an operating map) -----


def criteria_record_dofs(system: GearRotorSystem) -> dict[str, int]:
    """The DOFs a criteria run records: those of ``default_record_dofs`` and the x and y
    of every bearing node, as ``node<k>_x``, ``node<k>_y`` (the lateral criteria)."""
    dofs = default_record_dofs(system)
    for node in bearing_nodes(system):
        for direction in ("x", "y"):
            dofs[f"node{node}_{direction}"] = system.dofmap.index(node, direction)
    return dofs


def criteria_run(gp, options, prepared, dofs: dict[str, int]):
    """The run of a criteria point: ``options.transient`` then ``options.record`` mesh
    periods from the static equilibrium, recording ``dofs`` over the record (a
    :class:`~gearrotor.integrate.SimulationError` if it diverges)."""
    n = options.steps_per_mesh_period
    return run_problem(gp, initial_state=None, n_steps=(options.transient + options.record) * n,
                       skip_steps=max(options.transient * n - 1, 0), dofs=dofs,
                       method=options.method, prepared=prepared)


def criteria_channels(gp, run, dofs: dict[str, int]) -> xr.Dataset:
    """The mesh channels and the recorded DOFs of ``run``, from its second mesh period on.

    The replay of the mesh channels starts from the hook's initial state, not the
    run's state at the window start (system.coupling.hook_channels): its first steps
    relax to the run's values, so the criteria read the record after one mesh period.
    """
    ds = mesh_channels_dataset(gp, result_dataset(gp, run, dofs))
    return ds.isel(time=slice(gp.steps_per_mesh_period, None))


def criteria_section(gp, run, dofs: dict[str, int], options, teeth) -> np.ndarray:
    """The last ``section_length`` samples of the ``options.section`` Poincaré section of
    ``run``: columns pinion y [m] and mesh deflection [m], shape (N, 2)."""
    n_section = section_length(teeth, options)
    section = run.poincare[gp.strides[options.section]]
    return np.column_stack([section.displacement[-n_section:, list(dofs).index("pinion_y")],
                            section.deflection[-n_section:]])

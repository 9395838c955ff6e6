"""Run-up and coast-down of the gear-rotor through its resonances (issue #12).

`runup_problem` turns the configuration into the engine's non-stationary
:class:`~gearrotor.integrate.runup.RunupProblem` (the stationary problem of
`gear_rotor_problem` at the first speed, with the gyroscopic matrix, the forcing and the
tribology hook's speed parameters made to follow the speed); `simulate_runup` runs it and
returns the time history; `order_tracks` extracts the orders; `runup_summary` gives the
peaks and the passage statistics.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from gearrotor.analysis.modes import major_semi_axis
from gearrotor.analysis.simulate import (
    GearRotorProblem,
    gear_rotor_problem,
    mesh_record_variables,
)
from gearrotor.integrate.profile import SpeedProfile
from gearrotor.integrate.runup import (
    RotorForcing,
    RunupOptions,
    RunupProblem,
    RunupResult,
    run_runup,
)
from gearrotor.io.config import Config
from gearrotor.io.speeds import RAD_S_PER_RPM
from gearrotor.system.coupling import SPEED_HEADER_SLOTS, speed_header
from gearrotor.system.model import GearRotorSystem
from gearrotor.tribology.friction import XuExtrapolationWarning

RPM = RAD_S_PER_RPM
#: order tracks: name, order in pinion revolutions (per rev of rotor 1), of rotor r
ORDER_NAMES = ("rotor1_1x", "rotor2_1x", "mesh", "mesh_2x")


@dataclass(frozen=True)
class RunupSetup:
    """The run-up problem and the stationary problem at its first speed."""

    problem: RunupProblem
    stationary: GearRotorProblem
    teeth: tuple[int, int]


def runup_problem(config: Config, system: GearRotorSystem, profile: SpeedProfile, *,
                  torque: float | None = None, viscosity: float | None = None,
                  steps_per_mesh_period: int | None = None) -> RunupSetup:
    """The non-stationary problem of the gear-rotor for a speed profile of rotor 1.

    Notes
    -----
    - C = structural damping + Omega1(t) G; K, the mesh tables, the mean torques and the
      hook are those of :func:`gearrotor.analysis.simulate.gear_rotor_problem`.
    - Forcing per rotor r (speed ratio rho_r = z1/z_r, angle theta_r = rho_r phi): the
      unbalance U_r (theta_r'^2 - i theta_r'') e^{i theta_r} with U_r = F_r(Omega)/Omega_r^2
      from ``system.unbalance_forcing`` (Eq. 11 with the angular-acceleration term), and the
      torque fluctuation T_r e^{i theta_r} (Eq. 10 following the angle): T_r is the rest of
      the stationary harmonic amplitude at the first speed.
    - The tribology hook's film, friction and flash-temperature scales follow the speed
      (``system.coupling.speed_header``).
    """
    speed0 = float(profile.speeds[0])
    gp = gear_rotor_problem(config, system, speed=speed0, torque=torque, viscosity=viscosity,
                            steps_per_mesh_period=steps_per_mesh_period)
    base = gp.problem
    z1, z2 = system.geometry.teeth
    n_phase = gp.steps_per_mesh_period
    unbalance = system.unbalance_forcing(speed0)
    rotors = []
    for r, (teeth, harmonic) in enumerate(zip((z1, z2), base.harmonics, strict=True)):
        ratio = z1 / teeth
        per_unit = unbalance[r][1] / (ratio * speed0) ** 2
        torque_part = harmonic.amplitude - unbalance[r][1]
        torque_part = np.where(np.abs(torque_part) > 1e-12 * np.abs(harmonic.amplitude).max(),
                               torque_part, 0.0)
        rotors.append(RotorForcing(unbalance=per_unit, torque=torque_part, speed_ratio=ratio,
                                   revolution_steps=teeth * n_phase))
    tribology = base.coupling.name.startswith("tribology")
    eta = gp.viscosity
    problem = RunupProblem(
        **(base.structure_fields() | {"damping": system.structural_damping}),
        gyroscopic=system.gyroscopic, profile=profile, revolution_steps=z1 * n_phase,
        rotors=tuple(rotors), hook_speed_slots=SPEED_HEADER_SLOTS if tribology else (),
        hook_speed_values=(lambda speeds: speed_header(speeds, eta)) if tribology else None,
    )
    return RunupSetup(problem=problem, stationary=gp, teeth=(z1, z2))


def node_dofs(system: GearRotorSystem, nodes) -> dict[str, int]:
    """x and y DOFs of the nodes, named ``node{n}_x``, ``node{n}_y``."""
    return {f"node{node}_{d}": system.dofmap.index(node, d) for node in nodes for d in "xy"}


def simulate_runup(config: Config, system: GearRotorSystem, profile: SpeedProfile, *,
                   nodes, options: RunupOptions | None = None, method: str = "kernel",
                   progress: Callable | None = None, **problem_kw):
    """Run the profile; the time history as a Dataset (dimension ``time``).

    ``options.record_dofs`` is replaced by the x, y DOFs of ``nodes``.
    """
    setup = runup_problem(config, system, profile, **problem_kw)
    dofs = node_dofs(system, nodes)
    options = options or RunupOptions()
    options = dataclasses.replace(options, record_dofs=tuple(dofs.values()))
    start = stationary_start(setup, system, options)
    result = run_runup(setup.problem, options, method=method, progress=progress,
                       initial_state=start)
    return history_dataset(setup, options, result, dofs), setup, result


def stationary_start(setup: RunupSetup, system: GearRotorSystem, options: RunupOptions):
    """Initial state: static equilibrium plus the stationary unbalance response at the
    first speed (the linear model's, :func:`gearrotor.analysis.response.unbalance_response`),
    at phi = 0.

    It removes the start transient of the unbalance response (a run from the bare static
    equilibrium rings down the lightly damped modes first); the mesh-excited part still
    starts from rest.
    """
    from gearrotor.analysis.response import unbalance_response
    from gearrotor.integrate.runup import initial_runup_state

    state = initial_runup_state(setup.problem, options)
    speed0 = float(setup.problem.profile.speeds[0])
    response = unbalance_response(system, [speed0])
    x = response["response"].values[0]  # (excitation, dof)
    omega = response["excitation_frequency"].values[0]
    q = state.displacement + np.real(x.sum(axis=0))
    v = state.velocity + np.real((1j * omega[:, None] * x).sum(axis=0))
    return dataclasses.replace(state, displacement=q, velocity=v)


def history_dataset(setup: RunupSetup, options: RunupOptions, result: RunupResult,
                    dofs: dict[str, int]) -> xr.Dataset:
    """Time history of a run-up (the engine's records) as an xarray Dataset."""
    data = {
        "speed": (("time",), result.speed, {"units": "rad/s", "long_name": "rotor 1 speed"}),
        "acceleration": (("time",), result.acceleration, {"units": "rad/s^2"}),
        "step": (("time",), result.step, {"units": "1"}),
        **mesh_record_variables(result),
    }
    for i, name in enumerate(dofs):
        data[name] = (("time",), result.displacement[:, i], {"units": "m"})
    ds = xr.Dataset(data, coords={"time": ("time", result.time, {"units": "s"})})
    gp = setup.stationary
    z1, z2 = setup.teeth
    static = _static_tooth_force(setup)
    ds.attrs.update(
        profile=setup.problem.profile.name, steps_per_mesh_period=gp.steps_per_mesh_period,
        teeth_pinion=z1, teeth_wheel=z2, record_every=options.record_every,
        segment_steps=options.segment_steps, segment_growth=options.segment_growth,
        segment_tolerance=options.segment_tolerance, band_width_rad_s=options.band_width,
        gyroscopic_update=options.gyroscopic_update,
        torque_N_m=gp.torque, viscosity_Pa_s=gp.viscosity, steps=result.n_steps,
        bands=result.n_bands, seconds=result.seconds, kernel_seconds=result.kernel_seconds,
        steps_per_second=result.steps_per_second, method=result.method,
        coupling=setup.problem.coupling.name, static_tooth_force_N=static,
        separated_steps=result.separated_steps, nodes=" ".join(dofs),
    )
    return ds


def _static_tooth_force(setup: RunupSetup) -> float:
    from gearrotor.integrate import static_equilibrium

    return float(static_equilibrium(setup.stationary.problem).tooth_force)


def _angles(ds: xr.Dataset):
    """Pinion angle phi_n of the records (exact: n steps of 2 pi / (z1 N))."""
    steps_per_rev = ds.attrs["teeth_pinion"] * ds.attrs["steps_per_mesh_period"]
    return 2.0 * math.pi * ds["step"].values / steps_per_rev, steps_per_rev


def order_tracks(ds: xr.Dataset, *, window_revolutions: int = 5,
                 variables: tuple[str, ...] | None = None) -> xr.Dataset:
    """Order tracks of the recorded signals: amplitude of each order against speed.

    Parameters
    ----------
    ds : xarray.Dataset
        From :func:`simulate_runup`.
    window_revolutions : int
        Length of the analysis window in pinion revolutions (hop: one revolution).
    variables : tuple of str, optional
        Signals to track (default every node displacement and the tooth force).

    Returns
    -------
    xarray.Dataset
        Dimensions ``window`` and ``order``; ``speed`` [rad/s] at the window centre and the
        complex ``coefficient`` X of each signal (signal ~ Re(X e^{i k theta})), with its
        ``amplitude`` |X|; ``lateral_<node>`` the major semi-axis of the x-y orbit of
        each order [m].

    Notes
    -----
    Per window, a least-squares fit of a mean and the cos/sin pairs of the four orders
    (rotor 1 once per revolution, rotor 2 once per its revolution = z1/z2 per pinion
    revolution, the mesh order z1 and its first harmonic 2 z1) in the exact pinion angle
    of each sample (steps of constant angle): the orders separate although rotor 2's
    order is not periodic in the window, as long as the window holds more than one
    revolution of rotor 2 (5 pinion revolutions > z2/z1 = 4.45).
    """
    phi, steps_per_rev = _angles(ds)
    z1, z2 = ds.attrs["teeth_pinion"], ds.attrs["teeth_wheel"]
    orders = np.array([1.0, z1 / z2, float(z1), 2.0 * z1])
    if variables is None:
        variables = tuple(ds.attrs["nodes"].split()) + ("tooth_force",)
    signals = np.stack([ds[v].values for v in variables])  # (n_var, n)
    revs = phi / (2.0 * math.pi)
    n_rev = int(np.floor(revs[-1]))
    starts = np.searchsorted(revs, np.arange(0, max(n_rev - window_revolutions + 1, 0)))
    ends = np.searchsorted(revs, np.arange(window_revolutions,
                                           window_revolutions + starts.size), side="left")
    speed = ds["speed"].values
    coef = np.full((starts.size, len(variables), orders.size), np.nan + 0j)
    centre = np.full(starts.size, np.nan)
    first = np.full(starts.size, np.nan)
    last = np.full(starts.size, np.nan)
    for k, (a, b) in enumerate(zip(starts, ends, strict=True)):
        if b - a < 4 * orders.size + 2:
            continue
        ang = phi[a:b, None] * orders[None, :]
        design = np.hstack([np.ones((b - a, 1)), np.cos(ang), np.sin(ang)])
        sol, *_ = np.linalg.lstsq(design, signals[:, a:b].T, rcond=None)
        cos_part = sol[1:1 + orders.size].T
        sin_part = sol[1 + orders.size:].T
        coef[k] = cos_part - 1j * sin_part
        centre[k] = 0.5 * (speed[a] + speed[b - 1])
        first[k], last[k] = speed[a], speed[b - 1]
    data = {
        "coefficient_re": (("window", "variable", "order"), coef.real, {"units": "SI"}),
        "coefficient_im": (("window", "variable", "order"), coef.imag, {"units": "SI"}),
        "amplitude": (("window", "variable", "order"), np.abs(coef),
                      {"units": "m for displacements, N for the tooth force"}),
    }
    nodes = sorted({v.rsplit("_", 1)[0] for v in variables if v.startswith("node")},
                   key=lambda s: int(s[4:]))
    for node in nodes:
        ix, iy = variables.index(f"{node}_x"), variables.index(f"{node}_y")
        data[f"lateral_{node}"] = (("window", "order"),
                                   major_semi_axis(coef[:, ix], coef[:, iy]), {"units": "m"})
    good = np.isfinite(centre)
    out = xr.Dataset(data, coords={
        "window": np.arange(starts.size), "variable": list(variables), "order": list(ORDER_NAMES),
        "order_per_revolution": ("order", orders),
        "speed": ("window", centre, {"units": "rad/s"}),
        "speed_first": ("window", first, {"units": "rad/s"}),
        "speed_last": ("window", last, {"units": "rad/s"}),
    }).isel(window=np.flatnonzero(good))
    out.attrs["window_revolutions"] = window_revolutions
    return out


def _passage(curve):
    """Windows around the peak of ``curve`` where it is >= peak / sqrt(2): (peak, lo, hi)."""
    k = int(np.nanargmax(curve))
    level = curve[k] / math.sqrt(2.0)
    lo = k
    while lo > 0 and curve[lo - 1] >= level:
        lo -= 1
    hi = k
    while hi < curve.size - 1 and curve[hi + 1] >= level:
        hi += 1
    return k, lo, hi


def mesh_channels_at_samples(setup: RunupSetup, ds: xr.Dataset, *,
                             speed_bin: float = 20.0 * RPM) -> xr.Dataset:
    """Dynamic mesh channels (flash temperature, friction, ...) at the recorded samples.

    The records are sub-sampled, so the lagged hook chain of ``hook_channels`` cannot be
    replayed; each sample is evaluated with ``mesh_state`` with its own tooth force as the
    previous load (the tribology of the sample's own state: the fixed point of the lagged
    loop), at the mean speed of its speed bin of ``speed_bin`` [rad/s] (20 rpm).
    """
    gp = setup.stationary
    speed = ds["speed"].values
    force = ds["tooth_force"].values
    delta = ds["mesh_deflection"].values
    rate = ds["mesh_deflection_rate"].values
    j = (ds["step"].values % gp.steps_per_mesh_period).astype(np.int64)
    flash = np.zeros(speed.size)
    mu = np.zeros(speed.size)
    key = np.floor(speed / speed_bin).astype(np.int64)
    edges = np.concatenate([[0], np.flatnonzero(np.diff(key)) + 1, [speed.size]])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", XuExtrapolationWarning)
        _channels_by_bin(gp, edges, delta, rate, force, j, speed, flash, mu)
    extrapolated = [w for w in caught if issubclass(w.category, XuExtrapolationWarning)]
    for w in caught:
        if not issubclass(w.category, XuExtrapolationWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    if extrapolated:
        warnings.warn(f"{len(extrapolated)} of the {edges.size - 1} speed bins extrapolate the "
                      f"Xu et al. (2007) friction regression (entrainment above 40 m/s), the "
                      f"last: {extrapolated[-1].message}", XuExtrapolationWarning, stacklevel=2)
    return ds.assign(
        flash_temperature=(("time",), flash, {"units": "K"}),
        friction_coefficient=(("time",), mu, {"units": "1"}),
        dynamic_factor=(("time",), np.abs(force) / ds.attrs["static_tooth_force_N"],
                        {"units": "1", "long_name": "|P| / P_static"}))


def _channels_by_bin(gp, edges, delta, rate, force, j, speed, flash, mu):
    from gearrotor.gearmesh.force import MeshCoupling, mesh_state

    for a, b in zip(edges[:-1], edges[1:], strict=True):
        ch = mesh_state(deflection=delta[a:b], deflection_rate=rate[a:b], phase_index=j[a:b],
                        tables=gp.tables, parameters=gp.parameters, options=gp.options,
                        speed=float(np.mean(speed[a:b])), viscosity=gp.viscosity,
                        previous=MeshCoupling(np.abs(force[a:b])), integrals="compiled")
        flash[a:b] = ch.flash_temperature
        mu[a:b] = ch.friction_coefficient


def runup_summary(ds: xr.Dataset, tracks: xr.Dataset) -> dict:
    """Peaks of the 1x order of rotor 1 per node and the statistics of each passage.

    Passages (half-power bands, the speeds around the peak where the order amplitude is at
    least 1/sqrt(2) of its peak): ``critical`` of the rotor-1 1x order (largest over the
    nodes), ``mesh`` of the mesh order of the tooth force.  In each: the maximum dynamic
    factor |P|/P_static, the maximum flash temperature (if computed) and the fraction of
    recorded samples with the teeth apart (contact loss).
    """
    speed_w = tracks["speed"].values
    nodes = []
    best = None
    for name in tracks.data_vars:
        if not name.startswith("lateral_node"):
            continue
        curve = tracks[name].sel(order="rotor1_1x").values
        k = int(np.nanargmax(curve))
        row = {"node": int(name[len("lateral_node"):]), "peak_amplitude_m": float(curve[k]),
               "peak_speed_rpm": float(speed_w[k] / RPM)}
        nodes.append(row)
        if best is None or curve[k] > best[1][best[0]]:
            best = (k, curve)
    passages = {}
    mesh_curve = tracks["amplitude"].sel(variable="tooth_force", order="mesh").values
    for label, curve in (("critical", None if best is None else best[1]),
                         ("mesh", mesh_curve)):
        if curve is None:
            continue
        k, lo, hi = _passage(curve)
        bounds = np.concatenate([tracks["speed_first"].values[lo:hi + 1],
                                 tracks["speed_last"].values[lo:hi + 1]])
        low, high = float(bounds.min()), float(bounds.max())
        inside = (ds["speed"].values >= low) & (ds["speed"].values <= high)
        entry = {"peak_speed_rpm": float(speed_w[k] / RPM), "from_rpm": low / RPM,
                 "to_rpm": high / RPM, "at_range_end": bool(k in (0, curve.size - 1)),
                 "max_dynamic_factor": float(np.max(np.abs(ds["tooth_force"].values[inside]))
                                             / ds.attrs["static_tooth_force_N"]),
                 "contact_loss_fraction": float(np.mean(ds["contact_regime"].values[inside]
                                                        == 0)),
                 "contact_lost": bool(np.any(ds["contact_regime"].values[inside] == 0))}
        if "flash_temperature" in ds:
            entry["max_flash_temperature_K"] = float(np.max(ds["flash_temperature"]
                                                            .values[inside]))
        if label == "mesh":
            entry["peak_mesh_order_force_N"] = float(curve[k])
        passages[label] = entry
    summary = {**(nodes[0] if nodes else {}), "nodes": nodes, "passages": passages,
               "steps": int(ds.attrs["steps"]), "seconds": float(ds.attrs["seconds"]),
               "steps_per_second": float(ds.attrs["steps_per_second"]),
               "max_dynamic_factor": float(np.max(ds["dynamic_factor"].values))
               if "dynamic_factor" in ds else None}
    return summary


# ------------------------------------------------------------------ runup-rates sweep
PASSAGES = ("critical", "mesh")
RATES_CODE_VERSION = "runup-rates-2"  # 2: growing segments, band speed weighted by steps


def rates_schema(n_nodes: int):
    """What one rate of ``runup-rates`` stores (one task per rate)."""
    from gearrotor.analysis.sweep import ResultSchema, ResultVariable

    per_node = dict(shape=(n_nodes,), dims=("node",))
    per_passage = dict(shape=(len(PASSAGES),), dims=("passage",))
    return ResultSchema(variables=(
        ResultVariable("peak_amplitude", unit="m", description="peak of the rotor-1 1x "
                       "order (orbit major semi-axis)", **per_node),
        ResultVariable("peak_speed", unit="rad/s", description="rotor-1 speed of that peak",
                       **per_node),
        ResultVariable("passage_peak_speed", unit="rad/s", **per_passage),
        ResultVariable("max_dynamic_factor", unit="1", description="max |P|/P_static in the "
                       "passage", **per_passage),
        ResultVariable("max_flash_temperature", unit="K", **per_passage),
        ResultVariable("contact_loss_fraction", unit="1", **per_passage),
        ResultVariable("steps", dtype="int64", unit="1"),
    ))


def rate_point(config: Config, coords, initial_state, *, nodes: tuple[int, ...],
               steps_per_mesh_period: int | None = None, window_revolutions: int = 5,
               options: RunupOptions | None = None):
    """One ramp of ``runup-rates``: ``runup.start`` -> ``runup.stop`` at ``runup.rate``.

    Deterministic in its arguments (a fixed schedule, no randomness), as the sweep
    machinery requires; returns (result, None).
    """
    from gearrotor.integrate.profile import linear_ramp
    from gearrotor.system.model import build_system

    r = config.runup
    system = build_system(config)
    profile = linear_ramp(start=r.start, end=r.stop, rate=r.rate)
    options = options or RunupOptions(segment_steps=r.segment_steps, band_width=r.band_width,
                                      record_every=r.record_every)
    ds, setup, _ = simulate_runup(config, system, profile, nodes=nodes, options=options,
                                  steps_per_mesh_period=steps_per_mesh_period)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", XuExtrapolationWarning)
        ds = mesh_channels_at_samples(setup, ds)
    tracks = order_tracks(ds, window_revolutions=window_revolutions)
    summary = runup_summary(ds, tracks)
    by_node = {row["node"]: row for row in summary["nodes"]}
    passages = summary["passages"]

    def per_passage(key, scale=1.0):
        return np.array([passages[p][key] * scale if p in passages else np.nan
                         for p in PASSAGES])

    result = {
        "peak_amplitude": np.array([by_node[n]["peak_amplitude_m"] for n in nodes]),
        "peak_speed": np.array([by_node[n]["peak_speed_rpm"] * RPM for n in nodes]),
        "passage_peak_speed": per_passage("peak_speed_rpm", RPM),
        "max_dynamic_factor": per_passage("max_dynamic_factor"),
        "max_flash_temperature": per_passage("max_flash_temperature_K"),
        "contact_loss_fraction": per_passage("contact_loss_fraction"),
        "steps": int(summary["steps"]),
    }
    return result, None


def linearised_mesh(setup: RunupSetup, system: GearRotorSystem) -> RunupSetup:
    """The run-up problem with the mesh of the linear model (``gearrotor bode``'s).

    Constant mesh stiffness k_m and damping c_m (the mean ones of ``system``), no backlash,
    no friction, no thermal deformation: the equations of the stationary unbalance response
    (:mod:`gearrotor.analysis.response`) made non-stationary.
    """
    from gearrotor.integrate.coupling import no_coupling

    p = setup.problem
    n = p.n_phase
    linear = dataclasses.replace(
        p, mesh_stiffness=np.full(n, p.reference_stiffness),
        mesh_damping=np.full(n, system.mean_mesh_damping), half_backlash=0.0,
        coupling=no_coupling(), friction_directions=None, friction_weights=None,
        hook_speed_slots=(), hook_speed_values=None)
    return dataclasses.replace(setup, problem=linear)

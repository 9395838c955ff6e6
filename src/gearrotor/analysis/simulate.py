"""Time response of the gear-rotor at one operating point (paper Eq. 1 with Newmark).

`gear_rotor_problem` turns the assembled system and the mesh tables into the
physics-free engine's `MeshOscillatorProblem`; `simulate` runs it from the
static equilibrium under the mean torque (or a given state) and returns the
time histories, the mesh channels and the Poincaré sections as an xarray
Dataset.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
import xarray as xr

from gearrotor.analysis.spectrum import amplitude_spectrum
from gearrotor.gearmesh.parameters import MeshOptions, MeshParameters
from gearrotor.gearmesh.tables import MeshTables, mesh_tables
from gearrotor.integrate import (
    CouplingHook,
    HarmonicForcing,
    IntegrationResult,
    MeshOscillatorProblem,
    MeshState,
    Recording,
    constant_friction,
    integrate,
    static_equilibrium,
)
from gearrotor.io.config import Config
from gearrotor.system.coupling import engine_friction_weights, hook_channels, tribology_coupling
from gearrotor.system.mesh_parameters import mesh_parameters_from_config
from gearrotor.system.model import GearRotorSystem
from gearrotor.tribology.friction import XuExtrapolationWarning

SECTIONS = ("mesh_period", "pinion_revolution", "common_period")

_T = TypeVar("_T")


def noting_xu_extrapolation(run: Callable[[], _T]) -> tuple[_T, bool]:
    """``run()`` with its XuExtrapolationWarning kept quiet: (its result, whether it warned).

    A sweep or a map would print the warning at every point; its points store it as
    ``xu_extrapolated`` instead.  Any other warning of ``run`` is issued again as it came.

    >>> def run():
    ...     warnings.warn("outside 40 m/s", XuExtrapolationWarning)
    ...     return 3
    >>> noting_xu_extrapolation(run)
    (3, True)
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", XuExtrapolationWarning)
        value = run()
    for item in caught:
        if not issubclass(item.category, XuExtrapolationWarning):
            warnings.warn_explicit(item.message, item.category, item.filename, item.lineno)
    return value, any(issubclass(w.category, XuExtrapolationWarning) for w in caught)


@dataclass(frozen=True)
class GearRotorProblem:
    """The engine problem of the gear-rotor at one operating point, and what built it."""

    problem: MeshOscillatorProblem
    tables: MeshTables
    parameters: MeshParameters
    options: MeshOptions
    speed: float
    torque: float
    viscosity: float
    steps_per_mesh_period: int

    @property
    def strides(self) -> dict[str, int]:
        """Steps between Poincaré samples of each section (MODEL.md section 16)."""
        z1, z2 = self.parameters.teeth
        g = math.gcd(z1, z2)
        n = self.steps_per_mesh_period
        return {
            "mesh_period": n,
            "pinion_revolution": z1 * n,
            "common_period": z1 * z2 // g * n,
        }


def _coupling_for(options: MeshOptions, parameters: MeshParameters, tables: MeshTables,
                  speed: float, viscosity: float) -> CouplingHook:
    """The coupling hook that carries the mesh physics into the engine.

    The compiled tribology hook whenever the lubrication model or the thermal
    deformation is on; the constant-friction hook otherwise.
    """
    if options.friction_model == "lubrication" or options.thermal_deformation:
        return tribology_coupling(tables, parameters, options, speed=speed, viscosity=viscosity)
    return constant_friction(parameters.constant_friction)


def gear_rotor_problem(
    config: Config,
    system: GearRotorSystem,
    *,
    speed: float | None = None,
    torque: float | None = None,
    viscosity: float | None = None,
    steps_per_mesh_period: int | None = None,
    coupling: CouplingHook | Callable | None = None,
) -> GearRotorProblem:
    """Build the engine problem of the gear-rotor at one operating point.

    Parameters
    ----------
    config, system
        The validated configuration and its assembled model.
    speed : float, optional
        Pinion speed Omega1 [rad/s]; default ``operating.speed``.
    torque : float, optional
        Mean pinion torque [N m]; default ``operating.torque``.
    viscosity : float, optional
        Oil viscosity [Pa s]; default ``lubricant.viscosity``.
    steps_per_mesh_period : int, optional
        Time steps per mesh period N; default ``solver.steps_per_mesh_period``.
    coupling : CouplingHook, optional
        Override the coupling hook (default: from the tribology options).

    Notes
    -----
    - C = structural damping + Omega1 G (bearings, Rayleigh, gyroscopic); the mesh
      damping c_j is the engine's element damping.
    - K = structural stiffness + k_m h h^T (the mean mesh stiffness as the
      engine's reference stiffness, removed again in separation).
    - Loads: the driving torque T on the pinion rz, the load torque T z2/z1 on the
      wheel rz (both about +z: the wheel turns about -z), their fluctuation
      (Eq. 10) at each rotor's speed, and the unbalance of every node (Eq. 11) at
      each rotor's speed.  With N steps per mesh period the pinion revolution is
      z1 N steps and the wheel revolution z2 N steps, so all forcing is exactly
      periodic on the step grid.
    """
    omega = config.operating.speed if speed is None else float(speed)
    torque_value = config.operating.torque if torque is None else float(torque)
    eta = config.lubricant.viscosity if viscosity is None else float(viscosity)
    n_phase = config.solver.steps_per_mesh_period if steps_per_mesh_period is None \
        else int(steps_per_mesh_period)
    parameters, options = mesh_parameters_from_config(config, system)
    tables = mesh_tables(system.geometry, parameters, n_phase=n_phase,
                         points_per_line=config.solver.contact_points_per_line)
    z1, z2 = system.geometry.teeth
    h = system.mesh_vector
    damping = system.structural_damping + omega * system.gyroscopic
    stiffness = system.structural_stiffness + system.mean_mesh_stiffness * np.outer(h, h)
    dofmap = system.dofmap
    pinion_rz = dofmap.index(system.pinion_node, "rz")
    wheel_rz = dofmap.index(system.wheel_node, "rz")
    mean_force = np.zeros(system.n_dofs)
    mean_force[pinion_rz] = torque_value
    mean_force[wheel_rz] = torque_value * z2 / z1
    harmonics = []
    forcing = system.unbalance_forcing(omega)
    fluctuation = config.operating.torque_fluctuation
    phase = config.operating.torque_fluctuation_phase
    for (_, amplitude), period, rz, scale in ((forcing[0], z1, pinion_rz, 1.0),
                                             (forcing[1], z2, wheel_rz, z2 / z1)):
        amplitude = amplitude.copy()
        if fluctuation:
            # M_r sin(w t + phi) = Re(-i M_r e^{i phi} e^{i w t})  (Eq. 10)
            amplitude[rz] += -1j * fluctuation * scale * np.exp(1j * phase)
        harmonics.append(HarmonicForcing(amplitude=amplitude, period_steps=period * n_phase))
    directions = system.directions
    hook = coupling if coupling is not None else _coupling_for(options, parameters, tables,
                                                               omega, eta)
    problem = MeshOscillatorProblem(
        mass=system.mass,
        damping=damping,
        stiffness=stiffness,
        mesh_direction=h,
        reference_stiffness=system.mean_mesh_stiffness,
        mesh_stiffness=tables.mesh_stiffness,
        mesh_damping=tables.mesh_damping,
        half_backlash=config.gear.half_backlash,
        damping_mode=config.gear.mesh_damping,
        time_step=2.0 * math.pi / (z1 * omega) / n_phase,
        mean_force=mean_force,
        harmonics=tuple(harmonics),
        friction_directions=np.vstack([directions.friction_translation,
                                       directions.pinion_torsion,
                                       directions.wheel_torsion]),
        friction_weights=engine_friction_weights(tables),
        coupling=hook,
        coupling_mode=config.tribology.coupling,
        newmark_gamma=config.solver.newmark_gamma,
        newmark_beta=config.solver.newmark_beta,
    )
    return GearRotorProblem(problem=problem, tables=tables, parameters=parameters,
                            options=options, speed=omega, torque=torque_value, viscosity=eta,
                            steps_per_mesh_period=n_phase)


def default_record_dofs(system: GearRotorSystem) -> dict[str, int]:
    """DOFs recorded by default: the gears (x, y, rz) and the first wheel of rotor 1."""
    dofmap = system.dofmap
    names = {}
    for label, node in (("pinion", system.pinion_node), ("wheel", system.wheel_node)):
        for direction in ("x", "y", "rz"):
            names[f"{label}_{direction}"] = dofmap.index(node, direction)
    for direction in ("x", "y"):
        names[f"node1_{direction}"] = dofmap.index(1, direction)
    return names


def run_problem(gp: GearRotorProblem, *, initial_state: MeshState | None, n_steps: int,
                skip_steps: int, dofs: dict[str, int], method: str = "kernel",
                progress: Callable | None = None, prepared=None) -> IntegrationResult:
    """Integrate from the static equilibrium (or a given state), record after the transient.

    ``prepared``: the step data of ``gp.problem`` (``gearrotor.integrate.prepare``), when
    the caller integrates the same problem again (default: prepared here).
    """
    state = initial_state if initial_state is not None else static_equilibrium(gp.problem)
    record = Recording(dofs=tuple(dofs.values()), every=1, skip_steps=skip_steps,
                       poincare_strides=tuple(gp.strides.values()))
    return integrate(gp.problem if prepared is None else prepared, initial_state=state,
                     n_steps=n_steps, record=record, method=method, progress=progress)


def mesh_record_variables(record) -> dict[str, tuple]:
    """The mesh variables of a time record as (dims, values, attrs) along ``time``.

    ``record`` has ``deflection`` [m], ``deflection_rate`` [m/s], ``tooth_force`` [N] and
    ``regime`` (contact regime code) arrays: the samples of a run or of a run-up.
    """
    return {
        "mesh_deflection": (("time",), record.deflection, {"units": "m"}),
        "mesh_deflection_rate": (("time",), record.deflection_rate, {"units": "m/s"}),
        "tooth_force": (("time",), record.tooth_force, {"units": "N"}),
        "contact_regime": (("time",), record.regime, {"units": "1"}),
    }


def result_dataset(gp: GearRotorProblem, result: IntegrationResult,
                   dofs: dict[str, int]) -> xr.Dataset:
    """Time histories, Poincaré sections and run facts as an xarray Dataset."""
    s = result.samples
    data = mesh_record_variables(s)
    data["phase_index"] = (("time",), s.phase_index, {"units": "1"})
    for i, name in enumerate(dofs):
        unit = "rad" if name.endswith("rz") else "m"
        data[name] = (("time",), s.displacement[:, i], {"units": unit})
    coords = {"time": ("time", s.time, {"units": "s"})}
    for section, stride in gp.strides.items():
        samples = result.poincare.get(stride)
        dim = f"{section}_sample"
        n = 0 if samples is None else samples.step.shape[0]
        coords[dim] = (dim, np.arange(n))
        if samples is None:
            continue
        data[f"poincare_{section}_time"] = ((dim,), samples.time, {"units": "s"})
        data[f"poincare_{section}_mesh_deflection"] = ((dim,), samples.deflection,
                                                       {"units": "m"})
        for i, name in enumerate(dofs):
            unit = "rad" if name.endswith("rz") else "m"
            data[f"poincare_{section}_{name}"] = ((dim,), samples.displacement[:, i],
                                                  {"units": unit})
            data[f"poincare_{section}_{name}_velocity"] = (
                (dim,), samples.velocity[:, i], {"units": unit + "/s"})
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(
        speed_rad_s=gp.speed, speed_rpm=gp.speed * 30 / math.pi, torque_N_m=gp.torque,
        viscosity_Pa_s=gp.viscosity, steps_per_mesh_period=gp.steps_per_mesh_period,
        time_step_s=gp.problem.time_step, steps=result.n_steps,
        steps_per_second=result.steps_per_second, method=result.method,
        coupling=gp.problem.coupling.name,
    )
    return ds


def mesh_channels_dataset(gp: GearRotorProblem, ds: xr.Dataset, *,
                          integrals: str = "compiled") -> xr.Dataset:
    """Every mesh channel of the recorded steps, as the coupling hook saw them.

    The tribology of step n follows from step n-1 (the ``lagged`` coupling), so
    the recorded window must be contiguous (recorded every step); its first
    sample only seeds the second and is dropped.  ``integrals``: see
    :func:`gearrotor.system.coupling.hook_channels` (default the compiled
    reduction; ``"numpy"`` for the reference).
    """
    from gearrotor.gearmesh.force import CHANNEL_UNITS

    channels = hook_channels(
        tables=gp.tables, parameters=gp.parameters, options=gp.options, speed=gp.speed,
        viscosity=gp.viscosity,
        deflection=ds["mesh_deflection"].values,
        deflection_rate=ds["mesh_deflection_rate"].values,
        tooth_force=ds["tooth_force"].values,
        phase_index=ds["phase_index"].values,
        integrals=integrals,
    )
    data = {name: (("time",), np.asarray(values), {"units": CHANNEL_UNITS[name]})
            for name, values in channels._asdict().items() if name != "iterations"}
    return ds.assign(data).isel(time=slice(1, None))


def simulate_operating_point(config: Config, system: GearRotorSystem, *, speed: float,
                             torque: float, viscosity: float, periods: int, record: int,
                             steps_per_mesh_period: int, progress: Callable | None = None,
                             method: str = "kernel"):
    """Run one operating point from the static equilibrium; dataset and JSON summary.

    Parameters
    ----------
    periods, record : int
        Mesh periods simulated in all and recorded at the end.

    Returns
    -------
    (xarray.Dataset, dict)
        The dataset of `result_dataset` with every mesh channel, and the summary
        (`steps`, `steps_per_second`, `dt_s`, `mesh_contact_fraction`,
        `poincare_points` per section, and the channel statistics with the key
        names of `gearrotor mesh`).
    """
    from gearrotor.analysis.mesh_quasistatic import mesh_summary

    gp = gear_rotor_problem(config, system, speed=speed, torque=torque, viscosity=viscosity,
                            steps_per_mesh_period=steps_per_mesh_period)
    n_steps = periods * steps_per_mesh_period
    skip = max((periods - record) * steps_per_mesh_period - 1, 0)  # one seed step
    dofs = default_record_dofs(system)
    result = run_problem(gp, initial_state=None, n_steps=n_steps, skip_steps=skip, dofs=dofs,
                         method=method, progress=progress)
    ds = mesh_channels_dataset(gp, result_dataset(gp, result, dofs))
    for name in ("mesh_deflection", "pinion_y"):
        spectrum = amplitude_spectrum(ds, name)
        ds[f"{name}_spectrum"] = spectrum.rename(frequency=f"{name}_frequency")
    ds.attrs["mesh_frequency_hz"] = system.geometry.teeth[0] * gp.speed / (2 * math.pi)
    ds.attrs["source"] = str(config.source)
    regime = ds["contact_regime"].values
    summary = {
        "speed_rpm": gp.speed * 30 / math.pi,
        "torque_N_m": gp.torque,
        "viscosity_Pa_s": gp.viscosity,
        "steps": int(result.n_steps),
        "steps_per_second": float(result.steps_per_second),
        "dt_s": gp.problem.time_step,
        "method": result.method,
        "mesh_contact_fraction": float(np.mean(regime != 0)),
        "poincare_points": {section: int(ds.sizes.get(f"{section}_sample", 0))
                            for section in gp.strides},
        "recorded_mesh_periods": record,
        **mesh_summary(ds),
    }
    return ds, summary

"""Static equilibrium at a light load, where the thermal thickening exceeds the elastic deflection.

At 14 000 rpm and 100 N m the flash temperature thickens the teeth by e_T ≈ 0.57 µm, more
than the elastic mesh deflection P/k_m ≈ 0.55 µm.  Every pass from the hook's initial state
(k_T from the bare-mesh force) then jumps between the two sides of the nominal gap b_n and
the plain iteration never settles; the state-carrying fallback of ``static_equilibrium``
must find the steady state of the hook's recursion, and a sweep point must run from it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gearrotor.analysis import gear_sweep
from gearrotor.analysis.simulate import gear_rotor_problem
from gearrotor.integrate import static_equilibrium
from gearrotor.integrate.state import evaluate_hook
from gearrotor.io.config import load_config, override
from gearrotor.system.model import build_system

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "caes_expander.toml"


def _light_load_config():
    return override(load_config(EXAMPLE), {"operating.speed": 14000 * np.pi / 30,
                                           "operating.torque": 100.0})


def test_light_load_static_equilibrium_is_a_steady_state_of_the_hook():
    config = _light_load_config()
    gp = gear_rotor_problem(config, build_system(config), steps_per_mesh_period=64)
    problem = gp.problem
    state = static_equilibrium(problem)
    delta = float(problem.mesh_direction @ state.displacement)
    force = state.tooth_force
    base_radius = gp.parameters.base_radius[0]
    assert abs(force - 100.0 / base_radius) < 0.01 * 100.0 / base_radius  # P ≈ T / r_b1
    # The hook's recursion at (P, Δ) from its own phase-averaged steady state reproduces it.
    hook = problem.coupling.initial_state
    for _ in range(200):
        calls = [evaluate_hook(problem, force, delta, 0.0, j, hook)
                 for j in range(problem.n_phase)]
        hook = np.mean([new for _, new in calls], axis=0)
    coupling = np.mean([out for out, _ in calls], axis=0)
    b_eff, k_factor = coupling[0], coupling[1]
    assert b_eff < problem.half_backlash < delta  # the thermal thickening closes the gap
    k = k_factor * float(np.mean(problem.mesh_stiffness))
    assert 0.2 < k_factor < 0.6  # k_T softens the mesh strongly at this light load
    assert abs(delta - (b_eff + force / k)) < 1e-3 * delta


def test_light_load_sweep_point_runs():
    options = gear_sweep.GearSweepOptions(steps_per_mesh_period=64, transient=50, record=20)
    result, final = gear_sweep.gear_rotor_point(_light_load_config(), {}, None,
                                                options=options)
    assert gear_sweep.LABELS[result["classification"]] != "diverged"
    assert np.all(np.isfinite(final))
    assert result["tooth_force_min"] > 0.0

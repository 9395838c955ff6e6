"""NumPy reference of the run-up engine: dense trapezoidal rule (readable, slow).

The same discrete equations as the compiled kernel of :mod:`gearrotor.integrate.runup`
(steps of constant pinion angle, one step length per segment, one eigenbasis per band,
forcing exact at every step, lagged coupling), written for the state y = (q, q') of all
DOFs: per segment, the trapezoidal rule

    (I - h/2 A_s) y_{n+1} = (I + h/2 A_s) y_n + h/2 (b_n + b_{n+1}) - h Delta_s T y_0,
    A_s = [[0, I], [-M^-1 K, -M^-1 (C + Omega_b G)]] + Delta_s T,

with b = (0, M^-1 F) and Delta_s = Omega_s - Omega_b.  T is the first-order gyroscopic
update of ``integrate.runup_bands.gyroscopic_correction`` (taken from the band's eigenbasis,
the one part shared with the kernel); with ``gyroscopic_update="none"`` T = 0 and the
reference uses no eigen-decomposition (it is then Newmark 1/2, 1/4 with C + Omega_b G).
Called through ``run_runup(..., method="reference")``.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lu_factor, lu_solve

from gearrotor.integrate.errors import SimulationError
from gearrotor.integrate.newmark import solve_mesh_step
from gearrotor.integrate.runup import (
    _bound,
    _finish,
    _hook_table,
    _state_angles,
    forcing_inputs,
    forcing_layout,
)
from gearrotor.integrate.runup_bands import band_plan, gyroscopic_correction
from gearrotor.integrate.state import MeshState
from gearrotor.kernels.layout import REGIME_SEPARATED


def run_reference(problem, options, sched, state, total, progress):
    """Dense trapezoidal rule in NumPy: the same discrete equations as the kernel."""
    dofs = list(options.record_dofs)
    spec, vectors = forcing_layout(problem)
    M, K = problem.mass, problem.stiffness
    n_dof = M.shape[0]
    inverse_mass = np.linalg.inv(M)
    w = problem.mesh_direction
    k_ref = problem.reference_stiffness
    f0 = problem.mean_force
    g = problem.friction_directions
    n_f = problem.n_friction
    tables = problem.friction_weights
    contact_only = problem.damping_mode == "contact_only"
    params = np.array(problem.coupling.params)
    bound = _bound(problem, options, state)
    y = np.concatenate([state.displacement, state.velocity])
    p = float(state.tooth_force)
    delta = float(w @ state.displacement)
    rate = float(w @ state.velocity)
    regime = int(state.regime)
    coupling = np.array(state.coupling, dtype=float)
    hook_state = np.array(state.hook_state, dtype=float)
    hook_new = np.zeros_like(hook_state)
    cpl_new = np.zeros(3 + n_f)

    def external(n, speed, acc):
        return f0 + forcing_inputs(problem, spec, n, float(speed), float(acc)) @ vectors

    def nonlinear(force, dlt, cpl):
        return (force - k_ref * dlt) * w + force * (cpl[3:3 + n_f] @ g)

    def load(force):  # b = (0, M^-1 F)
        return np.concatenate([np.zeros(n_dof), inverse_mass @ force])

    rec_steps, chan = [], []
    separated = 0
    n_bands = 0

    def record(n):
        rec_steps.append(n)
        chan.append([delta, rate, p, regime] + [y[d] for d in dofs])

    record(0)
    n = 0
    _, s_0, a_0 = problem.profile.state_at_angle(0.0)
    force = external(0, s_0, a_0) - nonlinear(p, delta, coupling)  # F at step n
    eye = np.eye(2 * n_dof)
    for first, end, band_speed in sched.bands:
        if n >= total:
            break
        n_bands += 1
        C = problem.damping + band_speed * problem.gyroscopic
        a_band = np.block([[np.zeros((n_dof, n_dof)), np.eye(n_dof)],
                           [-inverse_mass @ K, -inverse_mass @ C]])
        if options.gyroscopic_update == "none":
            update, y_0 = np.zeros_like(a_band), np.zeros(2 * n_dof)
        else:
            bp = band_plan(problem, options, band_speed, float(sched.segment_dt[first]))
            update = gyroscopic_correction(bp)
            y_0 = np.concatenate([bp.mean, np.zeros(n_dof)])
        hook_values, slots = _hook_table(problem, sched, first, end)
        for s in range(first, end):
            if n >= total:
                break
            h = float(sched.segment_dt[s])
            shift = float(sched.segment_speed[s] - band_speed)
            a_seg = a_band + shift * update
            offset = -h * shift * (update @ y_0)
            if slots.size:
                params[slots] = hook_values[s - first]
            lu = lu_factor(eye - 0.5 * h * a_seg)
            explicit = eye + 0.5 * h * a_seg
            s_w = lu_solve(lu, 0.5 * h * load(w))
            s_g = [lu_solve(lu, 0.5 * h * load(g[k])) for k in range(n_f)]
            u = int(sched.segment_start[s + 1] - sched.segment_start[s])
            _, speeds, accs = _state_angles(problem, n, u)
            for local in range(u):
                n1 = n + 1
                j1 = n1 % problem.n_phase
                problem.coupling.function(p, delta, rate, j1, problem.half_backlash, params,
                                          tables, hook_state, hook_new, cpl_new)
                f_ext = external(n1, speeds[local + 1], accs[local + 1])
                y_lin = lu_solve(lu, explicit @ y + 0.5 * h * (load(force) + load(f_ext))
                                 + offset)
                a_k = cpl_new[3:3 + n_f]
                s_f = sum((a_k[k] * s_g[k] for k in range(n_f)), np.zeros(2 * n_dof))
                sol = solve_mesh_step(
                    w @ y_lin[:n_dof], w @ y_lin[n_dof:], compliance=w @ s_w[:n_dof],
                    friction_compliance=w @ s_f[:n_dof], rate_compliance=w @ s_w[n_dof:],
                    friction_rate_compliance=w @ s_f[n_dof:], reference_stiffness=k_ref,
                    stiffness=problem.mesh_stiffness[j1] * cpl_new[1],
                    damping=problem.mesh_damping[j1] * cpl_new[2], half_backlash=cpl_new[0],
                    damping_mode="contact_only" if contact_only else "always",
                    previous_regime=regime)
                if sol is None or not np.isfinite(sol.tooth_force) or abs(sol.deflection) > bound:
                    raise SimulationError(
                        f"run-up reference: no admissible or a divergent step at step {n1} "
                        f"(speed {speeds[local + 1]:.6g} rad/s)")
                p, delta, rate, regime = (sol.tooth_force, sol.deflection,
                                          sol.deflection_rate, sol.regime)
                coupling = cpl_new.copy()
                hook_state = hook_new.copy()
                y = y_lin - (p - k_ref * delta) * s_w - p * s_f
                force = f_ext - nonlinear(p, delta, coupling)
                separated += regime == REGIME_SEPARATED
                n = n1
                if n % options.record_every == 0:
                    record(n)
            if progress is not None:
                progress(n, total)
    final = MeshState(step=n, displacement=y[:n_dof].copy(), velocity=y[n_dof:].copy(),
                      tooth_force=p, coupling=coupling, hook_state=hook_state, regime=regime)
    chan = np.array(chan, dtype=float).T.reshape(4 + len(dofs), -1)
    return _finish(problem, options, np.array(rec_steps, dtype=np.int64), chan, dofs, final,
                   separated, n, n_bands, "reference")

"""Steps/s of the engine on the 135-DOF example: tribology on/off, reference, SciPy RK45.

One process, one core (single-threaded BLAS).  Every row integrates the same
simulated time at the example's operating point (5000 rpm, 5000 N m, 30 cP); the
compiled kernel is also timed on long runs, where call overhead is negligible: the best of
``--repeats`` runs is the rate shown (the machines are shared, and interference from other
processes only ever slows a run down), the range of all runs is printed beside it.
RK45 is solve_ivp(rtol=1e-6) on the first-order form with the same backlash and
time-varying stiffness (the harmonic series the tables sample) and the same
forcing, without tribology.  Ratios are against the NumPy reference and against
RK45, measured in this process (the machines are shared: compare ratios).

    python bench/integrator.py [--steps-per-period 64] [--long-steps 2000000] [--repeats 3]
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from gearrotor.analysis.simulate import gear_rotor_problem
from gearrotor.integrate import Recording, integrate, no_coupling, prepare, static_equilibrium
from gearrotor.io.config import load_config
from gearrotor.system.model import build_system

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "caes_expander.toml"


def kernel_rate(problem, start, *, short_steps, long_steps, repeats):
    """(prepared, steps/s of a short run, steps/s of each of ``repeats`` long runs)."""
    prepared = prepare(problem)
    integrate(prepared, initial_state=start, n_steps=10)  # load or compile the kernel
    short = integrate(prepared, initial_state=start, n_steps=short_steps)
    rates = [integrate(prepared, initial_state=start, n_steps=long_steps,
                       record=Recording(dofs=(0,), every=1000)).steps_per_second
             for _ in range(repeats)]
    return prepared, short.steps_per_second, rates


def rk45_rate(problem, start, simulated_time, system, n_phase):
    """Step-equivalents per second of solve_ivp RK45 (rtol 1e-6) over the same time."""
    n = problem.n_dofs
    minv = np.linalg.inv(problem.mass)
    w = problem.mesh_direction
    k_ref = problem.reference_stiffness
    b = problem.half_backlash
    period = n_phase * problem.time_step
    damping_scale = problem.mesh_damping / np.sqrt(problem.mesh_stiffness)
    periods = [(h.amplitude, h.period_steps * problem.time_step) for h in problem.harmonics]

    k_mean = system.mean_mesh_stiffness
    k_cos = [float(c) for c in system.stiffness_harmonics_cos]
    k_sin = [float(c) for c in system.stiffness_harmonics_sin]
    c_scale = float(damping_scale.mean())
    a_k = minv @ problem.stiffness
    a_c = minv @ problem.damping
    b_w = minv @ w
    f_mean = minv @ problem.mean_force
    forcing = [(minv @ amplitude, 2 * np.pi / t_r) for amplitude, t_r in periods]

    def rhs(t, z):
        q, v = z[:n], z[n:]
        angle = 2 * math.pi * t / period
        k = k_mean
        for order, (kc, ks) in enumerate(zip(k_cos, k_sin, strict=True), start=1):
            k += kc * math.cos(order * angle) + ks * math.sin(order * angle)
        delta, rate = float(w @ q), float(w @ v)
        if delta > b:
            force = k * (delta - b) + c_scale * math.sqrt(k) * rate
        elif delta < -b:
            force = k * (delta + b) + c_scale * math.sqrt(k) * rate
        else:
            force = 0.0
        acc = f_mean - a_c @ v - a_k @ q - (force - k_ref * delta) * b_w
        for amplitude, omega in forcing:
            acc += (amplitude * complex(math.cos(omega * t), math.sin(omega * t))).real
        return np.concatenate([v, acc])

    z0 = np.concatenate([start.displacement, start.velocity])
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, simulated_time), z0, method="RK45", rtol=1e-6)
    elapsed = time.perf_counter() - t0
    return simulated_time / problem.time_step / elapsed, elapsed, sol.t.size - 1


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps-per-period", type=int, default=None)
    parser.add_argument("--mesh-periods", type=int, default=4,
                        help="simulated time of the reference and RK45 rows")
    parser.add_argument("--long-steps", type=int, default=2_000_000)
    parser.add_argument("--repeats", type=int, default=3,
                        help="long runs of each kernel row (the best is shown)")
    args = parser.parse_args()
    config = load_config(EXAMPLE)
    system = build_system(config)
    n_phase = args.steps_per_period or config.solver.steps_per_mesh_period
    tribo = gear_rotor_problem(config, system, steps_per_mesh_period=n_phase)
    off = gear_rotor_problem(config, system, steps_per_mesh_period=n_phase,
                             coupling=no_coupling())
    steps = args.mesh_periods * n_phase
    simulated = steps * off.problem.time_step
    rows = []
    for label, gp in (("kernel, tribology + thermal on", tribo),
                      ("kernel, backlash + time-varying stiffness", off)):
        start = static_equilibrium(gp.problem)
        prepared, short, rates = kernel_rate(gp.problem, start, short_steps=steps,
                                             long_steps=args.long_steps,
                                             repeats=max(args.repeats, 1))
        rows.append((f"{label} ({prepared.method})", max(rates),
                     f"{min(rates):.3g}-{max(rates):.3g}"))
    start = static_equilibrium(off.problem)
    reference = integrate(off.problem, initial_state=start, n_steps=steps,
                          method="reference").steps_per_second
    rows.append(("NumPy reference, backlash + time-varying stiffness", reference, ""))
    rk45, elapsed, accepted = rk45_rate(off.problem, start, simulated, system, n_phase)
    rows.append((f"SciPy solve_ivp RK45 rtol=1e-6 ({accepted} accepted steps)", rk45, ""))
    print(f"135-DOF example, {n_phase} steps per mesh period, dt = "
          f"{off.problem.time_step:.3e} s; kernel rows: best of {max(args.repeats, 1)} runs "
          f"of {args.long_steps} steps; reference and RK45: {steps} steps "
          f"({simulated:.3e} s simulated)")
    print(f"{'method':62s} {'steps/s':>12s} {'x reference':>12s} {'x RK45':>10s} "
          f"{'range of runs':>16s}")
    for name, rate, spread in rows:
        print(f"{name:62s} {rate:12.4g} {rate / reference:12.4g} {rate / rk45:10.4g} "
              f"{spread:>16s}")


if __name__ == "__main__":
    main()

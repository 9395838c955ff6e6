"""Run-up benchmark (issue #12): speed against the stationary kernel, convergence study.

Part 1 (target): the example from 1000 to 20 000 rpm at 500 rpm/s with the full mesh model
(tribology and thermal deformation on) at the default 64 steps per mesh period, against the
stationary modal kernel with the same physics at 5000 rpm, in this process.  Printed: the
stationary steps/s (best of ``--repeats`` runs of 2e6 steps before, one run after), the
run-up's steps/s over ``run_runup`` (schedule, static start, every band's
eigen-decomposition, the kernel: the counterpart of the stationary ``integrate`` call),
over the whole wall time (also building the problem: mesh tables, speed scales) and over
the kernel calls only (the kernel compiled or loaded before), and their ratios.

Part 2 (convergence of the update intervals): a ramp through the first critical speed
(14 500 -> 16 200 rpm at 500 rpm/s, full mesh model) with fixed segments of U steps, band widths
and the eigenvalue update in the band (held, "none", or first order); the 1x peak of node 1
(amplitude, speed) and the maximum tooth force relative to the finest setting (U = 8,
25 rpm bands, held).

Part 3 (the segment length at the default bands): fixed segments of U = 8 ... 1024 steps and
the default (U = 64 growing to 16 U where the step length changes by <= 4e-3 over a
segment) on four ramps: at 500 rpm/s through the first critical speed, through the main
mesh resonance and from the start speed (where the step length changes most within a
segment), and from the start speed at 5000 rpm/s; the 1x peak of node 1, the maximum tooth
force and the peak of the mesh order of the tooth force relative to U = 8.

    python bench/runup.py [--repeats 3] [--skip-full] [--skip-convergence] [--settings 10]
                          [--skip-segments]
"""

from __future__ import annotations

import argparse
import math
import time
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

from gearrotor.analysis.runup import history_dataset, node_dofs, order_tracks, runup_problem
from gearrotor.analysis.simulate import gear_rotor_problem
from gearrotor.integrate import Recording, integrate, prepare, static_equilibrium
from gearrotor.integrate.profile import linear_ramp
from gearrotor.integrate.runup import RunupOptions, run_runup
from gearrotor.io.config import load_config
from gearrotor.system.model import build_system
from gearrotor.tribology.friction import XuExtrapolationWarning

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "caes_expander.toml"
RPM = math.pi / 30.0
STATIONARY_STEPS = 2_000_000
SEGMENTS = (8, 64, 128, 256, 512, 1024)  #: U of part 3 (the first is the reference)


def stationary_rate(cfg, system, repeats):
    """[(steps/s over the wall time, steps/s over the process CPU time)] of each run."""
    gp = gear_rotor_problem(cfg, system, speed=5000 * RPM)
    prepared = prepare(gp.problem)
    start = static_equilibrium(gp.problem)
    integrate(prepared, initial_state=start, n_steps=10)
    rates = []
    for _ in range(repeats):
        cpu = time.process_time()
        run = integrate(prepared, initial_state=start, n_steps=STATIONARY_STEPS,
                        record=Recording(dofs=(0,), every=1000))
        rates.append((run.steps_per_second, STATIONARY_STEPS / (time.process_time() - cpu)))
    return rates


def full_runup(cfg, system, *, start=1000.0, end=20000.0):
    """(result, seconds to build the problem: the mesh tables and the speed scales)."""
    t0 = time.perf_counter()
    profile = linear_ramp(start=start * RPM, end=end * RPM, rate=500 * RPM)
    setup = runup_problem(cfg, system, profile)
    dofs = node_dofs(system, [1, 3])
    options = RunupOptions(record_dofs=tuple(dofs.values()))
    build = time.perf_counter() - t0
    return run_runup(setup.problem, options), build


def peak_of(cfg, system, profile, options):
    """(1x peak of node 1 [m], its speed [rpm], max P [N], mesh-order peak of P [N], result)."""
    setup = runup_problem(cfg, system, profile)
    dofs = node_dofs(system, [1])
    options = replace(options, record_dofs=tuple(dofs.values()))
    result = run_runup(setup.problem, options)
    tracks = order_tracks(history_dataset(setup, options, result, dofs))
    curve = tracks["lateral_node1"].sel(order="rotor1_1x").values
    mesh = tracks["amplitude"].sel(variable="tooth_force", order="mesh").values
    k = int(np.nanargmax(curve))
    return (float(curve[k]), float(tracks["speed"].values[k] / RPM),
            float(np.max(result.tooth_force)), float(np.nanmax(mesh)), result)


def segment_study(cfg, system, name, start, end, rate=500.0):
    """Part 3: fixed segments of U steps and the default (U = 64 growing to 16 U where the
    step length changes by <= 4e-3), at the default bands, relative to U = 8."""
    profile = linear_ramp(start=start * RPM, end=end * RPM, rate=rate * RPM)
    rows = []
    settings = [(f"{u}", RunupOptions(segment_steps=u, segment_growth=1)) for u in SEGMENTS]
    settings.append(("default", RunupOptions()))
    for label, options in settings:
        t0 = time.perf_counter()
        amp, speed, p_max, mesh, result = peak_of(cfg, system, profile, options)
        rows.append((label, amp, speed, p_max, mesh, time.perf_counter() - t0))
    ref = rows[0]
    print(f"segments, {name}: {start:.0f} -> {end:.0f} rpm at {rate:.0f} rpm/s, default bands, "
          "node 1 rotor-1 1x peak, max P and the mesh-order peak of P, relative to U = 8:")
    print("  U [steps]  peak [um]   rel.       at [rpm]  d speed  max P rel.  mesh P rel.  "
          "wall [s]")
    for label, amp, speed, p_max, mesh, wall in rows:
        print(f"  {label:>9s}  {amp * 1e6:9.4f}  {amp / ref[1] - 1:+.2e}  {speed:8.1f}  "
              f"{speed - ref[2]:+7.2f}  {p_max / ref[3] - 1:+.2e}   {mesh / ref[4] - 1:+.2e}  "
              f"{wall:8.1f}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--skip-full", action="store_true")
    parser.add_argument("--skip-convergence", action="store_true")
    parser.add_argument("--settings", type=int, default=10,
                        help="run the first this many settings of the convergence study")
    parser.add_argument("--skip-segments", action="store_true")
    args = parser.parse_args()
    warnings.simplefilter("ignore", XuExtrapolationWarning)
    cfg = load_config(EXAMPLE)
    system = build_system(cfg)
    if not args.skip_full:
        full_runup(cfg, system, start=5000.0, end=5010.0)  # load or compile the kernel
        rates = stationary_rate(cfg, system, args.repeats)
        best = max(r[0] for r in rates)
        t0 = time.perf_counter()
        cpu = time.process_time()
        result, build = full_runup(cfg, system)
        wall = time.perf_counter() - t0
        cpu = time.process_time() - cpu
        after_rates = stationary_rate(cfg, system, 1)
        after = after_rates[0][0]
        total = result.n_steps / wall
        engine = result.steps_per_second
        kernel = result.n_steps / result.kernel_seconds
        print(f"stationary modal kernel, full mesh model, 5000 rpm: best {best:.3e} steps/s "
              f"(runs {', '.join(f'{r[0]:.3e}' for r in rates)}; after the run-up {after:.3e})")
        print(f"run-up 1000 -> 20000 rpm at 500 rpm/s: {result.n_steps} steps, "
              f"{result.n_bands} bands, wall {wall:.1f} s (problem build {build:.1f} s, "
              f"run_runup {result.seconds:.1f} s), kernel {result.kernel_seconds:.1f} s")
        print(f"  steps/s over run_runup     {engine:.3e} = {engine / best:.2f} x stationary best"
              f" ({engine / after:.2f} x after); schedule, static start, every band's "
              "eigen-decomposition and the kernel")
        print(f"  steps/s over the wall time {total:.3e} = {total / best:.2f} x stationary best"
              f" ({total / after:.2f} x after); also the problem build")
        print(f"  steps/s in the kernel      {kernel:.3e} = {kernel / best:.2f} x stationary best"
              f" ({kernel / after:.2f} x after)")
        print(f"  bands (eigen-decompositions, packing, state conversions): "
              f"{result.seconds - result.kernel_seconds:.1f} s")
        # the machine is shared: CPU time of the process (both threads) per step, which a
        # varying load changes less than the wall time
        cpu_best = max(r[1] for r in rates + after_rates)
        cpu_rate = result.n_steps / cpu
        print(f"  steps/s over the process CPU time {cpu_rate:.3e} = {cpu_rate / cpu_best:.2f} x "
              f"the stationary best over CPU time ({cpu_best:.3e}; runs "
              f"{', '.join(f'{r[1]:.3e}' for r in rates + after_rates)})")
    if not args.skip_convergence:
        profile = linear_ramp(start=14500 * RPM, end=16200 * RPM, rate=500 * RPM)
        # (U, band width [rpm], update); the first row is the finest, the reference
        settings = [(8, 25.0, "none"), (64, 25.0, "none"), (512, 25.0, "none"),
                    (64, 100.0, "none"), (64, 400.0, "none"),
                    (8, 25.0, "first_order"), (64, 100.0, "first_order"),
                    (64, 400.0, "first_order"), (64, 1000.0, "first_order"),
                    (64, 2000.0, "first_order")]
        rows = []
        for u, band, update in settings[:args.settings]:
            options = RunupOptions(segment_steps=u, segment_growth=1, band_width=band * RPM,
                                   gyroscopic_update=update)
            t0 = time.perf_counter()
            amp, speed, p_max, _, result = peak_of(cfg, system, profile, options)
            rows.append((u, band, update, amp, speed, p_max, result.n_bands,
                         time.perf_counter() - t0))
        ref = rows[0]
        print("convergence, 14500 -> 16200 rpm at 500 rpm/s, node 1, rotor-1 1x order:")
        print("  U [steps]  band [rpm]  update       bands  peak [um]   rel. to finest  "
              "at [rpm]  d speed [rpm]  max P rel.  wall [s]")
        for u, band, update, amp, speed, p_max, n_bands, wall in rows:
            print(f"  {u:9d}  {band:10.0f}  {update:11s}  {n_bands:5d}  {amp * 1e6:9.4f}  "
                  f"{amp / ref[3] - 1:+.2e}       {speed:8.1f}  {speed - ref[4]:+13.2f}  "
                  f"{p_max / ref[5] - 1:+.2e}  {wall:8.1f}")

    if not args.skip_segments:
        segment_study(cfg, system, "first critical speed", 14500.0, 16200.0)
        segment_study(cfg, system, "mesh resonance", 5000.0, 6500.0)
        segment_study(cfg, system, "start", 1000.0, 2500.0)
        segment_study(cfg, system, "start, fast", 1000.0, 4000.0, rate=5000.0)


if __name__ == "__main__":
    main()

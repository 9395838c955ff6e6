"""Wall time of the example's bifurcation diagram on the local Dask cluster, 1 and 2 workers.

    python bench/sweep.py [--speeds 1000:20000:300] [--transient 300] [--record 200]
                          [--no-lyapunov] [--workers 1,2] [--repeat 3]

The sweep of the sweep issue: 300 speeds from 1000 to 20 000 rpm, 300 transient + 200
recorded mesh periods per point, the default steps per mesh period, the full mesh
physics of examples/caes_expander.toml, and the classification with the largest
Lyapunov exponent (``--no-lyapunov``: the 0-1 test and the section analysis only, which
cannot classify a non-chaotic point from 200 mesh periods).  The points are independent
(each from the static equilibrium) so that they spread over the workers; a continuation
chain would run on one worker.  Each run starts and stops its own local cluster, which is
part of the wall time; the stores go to a temporary directory.

The worker counts run one after the other, ``--repeat`` times (1, 2, 1, 2, ...: this
machine is shared and its speed drifts from minute to minute, so a single pair of runs
can be off by 10 % either way).  Printed: every run's wall time and the speed-up against
the 1-worker run of the same repetition; the median over the repetitions of the wall
time and of the speed-up; the identity of all the stores (the results do not depend on
the worker count); and, per repetition, the machine's own ceiling for a 2-worker
speed-up: the compiled integration alone in one process against two such processes at
once.  Also printed, beside the targets (which are on the wall time): the fixed part of
each run (its wall time less the time between the first and the last point written:
starting and stopping the cluster, the first point of each worker) and the speed-up of
the time between the first and the last point written (with 2 workers the first two
points finish together, which flatters this ratio by about 1/N: 0.3 % at 300 points).
"""

from __future__ import annotations

import argparse
import math
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from gearrotor.analysis import gear_sweep
from gearrotor.analysis.sweep import SweepAxis, SweepPlan
from gearrotor.io.config import load_config
from gearrotor.io.store import open_sweep
from gearrotor.parallel.executor import run_sweep

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "caes_expander.toml"


def run(config, plan, options, workers: int, store: Path) -> tuple[float, float, float]:
    """(wall time, CPU time of this client process: scheduler, writer, progress, and the
    time between the first and the last point written) [s]."""
    started, cpu = time.perf_counter(), time.process_time()
    done = run_sweep(plan, gear_sweep.point_function(options), config,
                     gear_sweep.gear_sweep_schema(config, options), store_path=store,
                     executor="local", workers=workers, progress=True,
                     code_version=gear_sweep.code_version(options))
    return (time.perf_counter() - started, time.process_time() - cpu,
            done.last_written - done.first_written)


_SCALING_JOB = """
import sys, time, warnings
warnings.filterwarnings("ignore")
from gearrotor.analysis.simulate import gear_rotor_problem
from gearrotor.integrate import Recording, integrate, prepare, static_equilibrium
from gearrotor.io.config import load_config
from gearrotor.system.model import build_system
config = load_config(sys.argv[1])
gp = gear_rotor_problem(config, build_system(config), steps_per_mesh_period=64)
prepared, start = prepare(gp.problem), static_equilibrium(gp.problem)
integrate(prepared, initial_state=start, n_steps=1000)
while time.time() < float(sys.argv[2]):  # start together
    time.sleep(0.01)
run = integrate(prepared, initial_state=start, n_steps=int(sys.argv[3]),
                record=Recording(dofs=(0,), every=100000))
print(run.steps_per_second)
"""


def machine_scaling(steps: int = 3_000_000) -> tuple[float, float]:
    """(steps/s of one kernel process alone, of two at once together) on this machine.

    The ceiling of any 2-worker speed-up here: the same compiled integration (the example
    with the full mesh model) in one process, then in two processes started together.
    """
    def together(n: int) -> float:
        start = time.time() + 8.0  # after both have imported and compiled
        procs = [subprocess.Popen([sys.executable, "-c", _SCALING_JOB, str(EXAMPLE),
                                   str(start), str(steps)], stdout=subprocess.PIPE, text=True)
                 for _ in range(n)]
        return sum(float(p.communicate()[0].split()[-1]) for p in procs)

    return together(1), together(2)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", default="1000:20000:300")
    parser.add_argument("--transient", type=int, default=300)
    parser.add_argument("--record", type=int, default=200)
    parser.add_argument("--no-lyapunov", dest="lyapunov", action="store_false")
    parser.add_argument("--workers", default="1,2")
    parser.add_argument("--repeat", type=int, default=3,
                        help="repetitions of the worker counts (default 3; the medians)")
    args = parser.parse_args()
    start, stop, count = args.speeds.split(":")
    speeds = np.linspace(float(start), float(stop), int(count)) * math.pi / 30
    config = load_config(EXAMPLE)
    options = gear_sweep.GearSweepOptions(
        steps_per_mesh_period=config.solver.steps_per_mesh_period, transient=args.transient,
        record=args.record, with_lyapunov=args.lyapunov)
    plan = SweepPlan((SweepAxis("operating.speed", tuple(speeds), unit="rad/s"),))
    counts = [int(w) for w in args.workers.split(",")]
    times: dict[int, list[float]] = {w: [] for w in counts}
    client_cpu: dict[int, list[float]] = {w: [] for w in counts}
    phase: dict[int, list[float]] = {w: [] for w in counts}  # first to last point written
    ceilings, stores = [], []
    with tempfile.TemporaryDirectory() as tmp:
        # Compile or load the kernels once, outside the timed runs.
        gear_sweep.gear_rotor_point(config, {}, None, options=gear_sweep.GearSweepOptions(
            steps_per_mesh_period=options.steps_per_mesh_period, transient=1, record=1))
        for repetition in range(args.repeat):
            for workers in counts:
                store = Path(tmp) / f"r{repetition}-w{workers}.zarr"
                wall, cpu, points = run(config, plan, options, workers, store)
                times[workers].append(wall)
                client_cpu[workers].append(cpu)
                phase[workers].append(points)
                stores.append(open_sweep(store).load())
            single, pair = machine_scaling()
            ceilings.append(pair / single)
        steps = len(speeds) * (args.transient + args.record) * options.steps_per_mesh_period
        print(f"\n{len(speeds)} speeds, {args.transient} + {args.record} mesh periods, "
              f"{options.steps_per_mesh_period} steps per mesh period "
              f"({steps:.3g} steps), Lyapunov {'on' if args.lyapunov else 'off'}")
        print("| repetition | workers | wall [s] | points/s | speed-up vs 1 worker | "
              "client CPU [s] | fixed part [s] | speed-up of the points' phase | "
              "machine ceiling (2 processes / 1) |")
        print("|---|---|---|---|---|---|---|---|---|")
        base, base_phase = times.get(1), phase.get(1)
        for r in range(args.repeat):
            for workers in counts:
                t = times[workers][r]
                ratio = f"{base[r] / t:.2f}x" if base else "-"
                phase_ratio = f"{base_phase[r] / phase[workers][r]:.2f}x" if base else "-"
                print(f"| {r + 1} | {workers} | {t:.1f} | {len(speeds) / t:.2f} | {ratio} | "
                      f"{client_cpu[workers][r]:.1f} | {t - phase[workers][r]:.1f} | "
                      f"{phase_ratio} | {ceilings[r]:.2f}x |")
        print(f"\nmedian of {args.repeat} repetition(s):")
        for workers in counts:
            wall = statistics.median(times[workers])
            line = f"  {workers} worker(s): wall {wall:.1f} s"
            if workers == 2:
                line += f" (target 60 s: {'met' if wall <= 60 else 'not met'})"
            if base and workers != 1:
                speedup = statistics.median(b / t for b, t in zip(base, times[workers],
                                                                   strict=True))
                line += (f", speed-up vs 1 worker {speedup:.2f}x (target 1.8x: "
                         f"{'met' if speedup >= 1.8 else 'not met'})")
                points = statistics.median(b / t for b, t in zip(base_phase, phase[workers],
                                                                 strict=True))
                line += (f"; between the first and the last point written (without the "
                         f"fixed part: cluster start and stop, first point per worker) "
                         f"{points:.2f}x")
            print(line)
        print(f"  machine ceiling: {statistics.median(ceilings):.2f}x (the compiled "
              "integration in two processes at once against one alone: no sweep can scale "
              "better from 1 to 2 workers here)")
        labels = stores[0]["classification"].values
        print("classes: " + ", ".join(f"{name} {int(np.count_nonzero(labels == i))}"
                                      for i, name in enumerate(gear_sweep.LABELS)
                                      if np.any(labels == i)))
        first = stores[0]
        same = all(first[name].values.tobytes() == other[name].values.tobytes()
                   for other in stores[1:] for name in first.data_vars)
        print(f"stores identical across worker counts and repetitions: {same}")


if __name__ == "__main__":
    main()

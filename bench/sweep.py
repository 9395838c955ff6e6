"""Wall time of the example's bifurcation diagram on the local Dask cluster, 1 and 2 workers.

    python bench/sweep.py [--speeds 1000:20000:300] [--transient 300] [--record 200]
                          [--no-lyapunov] [--workers 1,2]

The sweep of the sweep issue: 300 speeds from 1000 to 20 000 rpm, 300 transient + 200
recorded mesh periods per point, the default steps per mesh period, the full mesh
physics of examples/caes_expander.toml, and the classification with the largest
Lyapunov exponent (``--no-lyapunov``: the 0-1 test and the section analysis only, which
cannot classify a non-chaotic point from 200 mesh periods).  The points are independent
(each from the static equilibrium) so that they spread over the workers; a continuation
chain would run on one worker.  Each run starts and stops its own local cluster, which is
part of the wall time; the stores go to a temporary directory.  Prints the wall time per
worker count, the speed-up against one worker measured in the same process, and the
identity of the stores (the results do not depend on the worker count), and the
machine's own ceiling for a 2-worker speed-up: the compiled integration alone in one
process against two such processes at once.
"""

from __future__ import annotations

import argparse
import math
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


def run(config, plan, options, workers: int, store: Path) -> tuple[float, float]:
    """(wall time, CPU time of this client process: scheduler, writer, progress) [s]."""
    started, cpu = time.perf_counter(), time.process_time()
    run_sweep(plan, gear_sweep.point_function(options), config,
              gear_sweep.gear_sweep_schema(config, options), store_path=store,
              executor="local", workers=workers, progress=True,
              code_version=gear_sweep.code_version(options))
    return time.perf_counter() - started, time.process_time() - cpu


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
    args = parser.parse_args()
    start, stop, count = args.speeds.split(":")
    speeds = np.linspace(float(start), float(stop), int(count)) * math.pi / 30
    config = load_config(EXAMPLE)
    options = gear_sweep.GearSweepOptions(
        steps_per_mesh_period=config.solver.steps_per_mesh_period, transient=args.transient,
        record=args.record, with_lyapunov=args.lyapunov)
    plan = SweepPlan((SweepAxis("operating.speed", tuple(speeds), unit="rad/s"),))
    counts = [int(w) for w in args.workers.split(",")]
    times, stores, client_cpu = {}, {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        # Compile or load the kernels once, outside the timed runs.
        gear_sweep.gear_rotor_point(config, {}, None, options=gear_sweep.GearSweepOptions(
            steps_per_mesh_period=options.steps_per_mesh_period, transient=1, record=1))
        for workers in counts:
            store = Path(tmp) / f"w{workers}.zarr"
            times[workers], client_cpu[workers] = run(config, plan, options, workers, store)
            stores[workers] = open_sweep(store).load()
        steps = len(speeds) * (args.transient + args.record) * options.steps_per_mesh_period
        print(f"\n{len(speeds)} speeds, {args.transient} + {args.record} mesh periods, "
              f"{options.steps_per_mesh_period} steps per mesh period "
              f"({steps:.3g} steps), Lyapunov {'on' if args.lyapunov else 'off'}")
        print("| workers | wall [s] | points/s | speed-up vs 1 worker | client CPU [s] | "
              "target 60 s |")
        print("|---|---|---|---|---|---|")
        base = times.get(1)
        for workers in counts:
            t = times[workers]
            ratio = f"{base / t:.2f}x" if base else "-"
            print(f"| {workers} | {t:.1f} | {len(speeds) / t:.2f} | {ratio} | "
                  f"{client_cpu[workers]:.1f} | {'met' if t <= 60 else 'not met'} |")
        labels = stores[counts[0]]["classification"].values
        print("classes: " + ", ".join(f"{name} {int(np.count_nonzero(labels == i))}"
                                      for i, name in enumerate(gear_sweep.LABELS)
                                      if np.any(labels == i)))
        single, pair = machine_scaling()
        print(f"machine ceiling: one kernel process {single:.3g} steps/s, two together "
              f"{pair:.3g} steps/s in all: {pair / single:.2f}x (no sweep can scale better "
              "from 1 to 2 workers here)")
        first = stores[counts[0]]
        same = all(first[name].values.tobytes() == stores[w][name].values.tobytes()
                   for w in counts[1:] for name in first.data_vars)
        print(f"stores identical across worker counts: {same}")


if __name__ == "__main__":
    main()

"""ns per step of the compiled kernels of a base revision and of this tree, in one process.

The kernels of ``--base`` (a git revision; its ``src/gearrotor/kernels`` is copied into a
temporary package ``gearrotor_kernels_base``) and those of the working tree are compiled side
by side and run alternately on the same prepared problems of the example (5000 rpm, 5000 N m,
30 cP): the modal kernel with tribology + thermal on and with backlash + time-varying
stiffness only, and the dense kernel with the same two couplings.  Each pair runs ``--steps``
steps with base and with this tree (the order alternates from pair to pair); the machines are
shared and noisy, so the medians over ``--pairs`` pairs and the median of the per-pair ratios
are printed, and the best (lowest) ns per step of each and their ratio (interference from
other processes only ever slows a run down; ``--clock thread`` counts the CPU time of this
thread, without the time it waits for a core).  Both kernels read the same packed model:
only the kernel code differs.  A base equal to the tree measures the noise of the method (the
ratio should be ~1).

The case ``runup-tribology`` (not in the default ``--cases``) times the run-up kernel
(``kernels.runup``, full mesh model, the example's ramp at 500 rpm/s from
``--runup-start`` over ``--runup-span`` rpm) as ``run_runup`` calls it: ns per step over the
kernel calls only (``RunupResult.kernel_seconds``; with ``--clock thread`` the CPU time of
the whole ``run_runup`` in this thread), the bands prepared by the same code.  The modal and
dense cases record DOF 0 every ``--record-every`` steps.

    python bench/kernel_ab.py --base f920815 [--pairs 15] [--steps 300000] [--dense-steps 30000]
                              [--cases modal-tribology,...,runup-tribology]
                              [--clock wall|thread] [--record-every 1000]
"""

from __future__ import annotations

import argparse
import importlib
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from gearrotor.analysis.runup import node_dofs, runup_problem
from gearrotor.analysis.simulate import gear_rotor_problem
from gearrotor.integrate import (
    Recording,
    engine,
    integrate,
    no_coupling,
    prepare,
    static_equilibrium,
)
from gearrotor.integrate import runup as runup_driver
from gearrotor.integrate.profile import linear_ramp
from gearrotor.io.config import load_config
from gearrotor.system.model import build_system

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "caes_expander.toml"
BASE_PACKAGE = "gearrotor_kernels_base"


def base_kernels(revision: str, directory: Path):
    """Import the kernels package of ``revision`` as ``gearrotor_kernels_base``."""
    listing = subprocess.run(
        ["git", "-C", str(ROOT), "ls-tree", "--name-only", f"{revision}:src/gearrotor/kernels"],
        check=True, capture_output=True, text=True).stdout.split()
    package = directory / BASE_PACKAGE
    package.mkdir(parents=True, exist_ok=True)
    for name in listing:
        if not name.endswith(".py"):
            continue
        text = subprocess.run(
            ["git", "-C", str(ROOT), "show", f"{revision}:src/gearrotor/kernels/{name}"],
            check=True, capture_output=True, text=True).stdout
        # the package's own imports, and a wrapper-module name of its own (specialize.py)
        text = text.replace("gearrotor.kernels", BASE_PACKAGE).replace('"hook_"', '"base_hook_"')
        target = package / name
        if not target.exists() or target.read_text() != text:
            target.write_text(text)
    sys.path.insert(0, str(directory))
    return importlib.import_module(f"{BASE_PACKAGE}.specialize").kernel_set


def base_runup_kernel():
    """The base's run-up kernel module, its cached kernels keyed by the tree's hooks.

    The driver builds the per-band scratch with the tree's ``runup_work``; each base kernel
    gets it as the base's ``RunupWork`` (the same arrays, by field name).
    """
    base = importlib.import_module(f"{BASE_PACKAGE}.runup")
    tree = runup_driver._kernel

    def with_base_work(kernel):
        def run(model, state, work, *rest):
            kernel(model, state, base.RunupWork(*(getattr(work, name)
                                                  for name in base.RunupWork._fields)), *rest)
        return run

    base.KNOWN_HOOKS = tuple((tree_hook, with_base_work(base_kernel))
                             for (tree_hook, _), (_, base_kernel)
                             in zip(tree.KNOWN_HOOKS, base.KNOWN_HOOKS, strict=True))
    return base


def runup_ns_per_step(setup, options, clock):
    """ns per step of one run-up: over the kernel calls (wall) or the main thread's CPU time."""
    t0 = time.thread_time()
    result = runup_driver.run_runup(setup.problem, options)
    seconds = result.kernel_seconds if clock == "wall" else time.thread_time() - t0
    return seconds / result.n_steps * 1e9


def runup_case(config, system, args, base_module, tree_module):
    """(base, tree) ns per step of the run-up kernel over ``args.pairs`` alternating pairs."""
    rpm = math.pi / 30.0
    profile = linear_ramp(start=args.runup_start * rpm,
                          end=(args.runup_start + args.runup_span) * rpm, rate=500 * rpm)
    setup = runup_problem(config, system, profile)
    options = runup_driver.RunupOptions(record_dofs=tuple(node_dofs(system, [1, 3]).values()))
    timings = {"base": [], "tree": []}
    for module in (base_module, tree_module):  # compile or load
        runup_driver._kernel = module
        runup_ns_per_step(setup, options, args.clock)
    for pair in range(args.pairs):
        order = (("base", base_module), ("tree", tree_module))
        for label, module in (order if pair % 2 == 0 else order[::-1]):
            runup_driver._kernel = module
            timings[label].append(runup_ns_per_step(setup, options, args.clock))
    runup_driver._kernel = tree_module
    return timings


def ns_per_step(prepared, start, steps, clock="wall", every=1000):
    timer = time.perf_counter if clock == "wall" else time.thread_time
    t0 = timer()
    integrate(prepared, initial_state=start, n_steps=steps,
              record=Recording(dofs=(0,), every=every))
    return (timer() - t0) / steps * 1e9


def print_row(case, timings):
    ratios = [t / b for t, b in zip(timings["tree"], timings["base"], strict=True)]
    best_base, best_tree = min(timings["base"]), min(timings["tree"])
    print(f"{case:18s} {statistics.median(timings['base']):13.1f} "
          f"{statistics.median(timings['tree']):13.1f} {statistics.median(ratios):10.3f} "
          f"{min(ratios):6.3f}-{max(ratios):.3f} {best_base:10.1f} {best_tree:10.1f} "
          f"{best_tree / best_base:10.3f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", required=True, help="git revision of the base kernels")
    parser.add_argument("--pairs", type=int, default=15)
    parser.add_argument("--steps", type=int, default=300_000, help="per run, modal kernel")
    parser.add_argument("--dense-steps", type=int, default=30_000,
                        help="per run, dense kernel (O(n^2) per step)")
    parser.add_argument("--cases", default="modal-tribology,modal-backlash,dense-tribology,"
                        "dense-backlash")
    parser.add_argument("--clock", choices=("wall", "thread"), default="wall",
                        help="wall time, or the CPU time of this thread (not counting the "
                        "time the thread waits for a core on a loaded machine)")
    parser.add_argument("--record-every", type=int, default=1000,
                        help="record DOF 0 every this many steps (modal and dense cases)")
    parser.add_argument("--runup-start", type=float, default=8000.0,
                        help="start speed of the run-up case [rpm]")
    parser.add_argument("--runup-span", type=float, default=500.0,
                        help="speed span of the run-up case [rpm] (at 500 rpm/s)")
    args = parser.parse_args()
    directory = Path(os.environ.get("GEARROTOR_BENCH_DIR",
                                    Path(tempfile.gettempdir()) / f"gearrotor-ab-{os.getuid()}"))
    base_set = base_kernels(args.base, directory)
    tree_set = engine.kernel_set
    config = load_config(EXAMPLE)
    system = build_system(config)
    n_phase = config.solver.steps_per_mesh_period
    problems = {
        "tribology": gear_rotor_problem(config, system, steps_per_mesh_period=n_phase).problem,
        "backlash": gear_rotor_problem(config, system, steps_per_mesh_period=n_phase,
                                       coupling=no_coupling()).problem,
    }
    print(f"base {args.base} vs working tree: {args.pairs} pairs of {args.steps} (modal) / "
          f"{args.dense_steps} (dense) steps, {n_phase} steps per mesh period")
    print(f"{'case':18s} {'base ns/step':>13s} {'tree ns/step':>13s} {'tree/base':>10s} "
          f"{'ratio range':>14s} {'best base':>10s} {'best tree':>10s} {'best ratio':>10s}")
    for case in args.cases.split(","):
        method, coupling = case.split("-")
        if method == "runup":
            if coupling != "tribology":
                raise SystemExit(f"{case}: the run-up case is runup-tribology")
            timings = runup_case(config, system, args, base_runup_kernel(),
                                 runup_driver._kernel)
            print_row(case, timings)
            continue
        problem = problems[coupling]
        prepared = prepare(problem, method="kernel" if method == "modal" else "dense")
        if prepared.method != method:
            raise SystemExit(f"{case}: prepare gave the {prepared.method} kernel")
        start = static_equilibrium(problem)
        steps = args.steps if method == "modal" else args.dense_steps
        timings = {"base": [], "tree": []}
        for kernels in (base_set, tree_set):  # compile or load
            engine.kernel_set = kernels
            ns_per_step(prepared, start, 1000)
        for pair in range(args.pairs):
            order = (("base", base_set), ("tree", tree_set))
            for label, kernels in (order if pair % 2 == 0 else order[::-1]):
                engine.kernel_set = kernels
                timings[label].append(ns_per_step(prepared, start, steps, args.clock,
                                                  args.record_every))
        engine.kernel_set = tree_set
        print_row(case, timings)


if __name__ == "__main__":
    main()

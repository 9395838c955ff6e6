"""Parts of the run-up kernel on the example's band arrays, against the stationary sweep.

Times, per call, in one process (best of ``--repeats`` loops of ``--calls`` calls, thread
CPU time, the parts in turn within each repeat): the run-up's eight-input sweep over the
modes and the stationary kernel's four-input sweep (the baseline), both
``kernels.modal_update.modal_update`` as the kernels call it, the per-segment coefficients
(``kernels.runup.segment_coefficients``) and one record of the x, y displacements of
nodes 1 and 3 (``kernels.runup._record``).  The band is the example's at
8000 rpm with the default options.  Per step, the segment update costs its time divided by
the segment length and the record its time divided by ``record_every``.

    python bench/runup_parts.py [--repeats 9] [--calls 20000]
"""

from __future__ import annotations

import argparse
import math
import time
import warnings
from pathlib import Path

import numpy as np
from numba import njit

from gearrotor.analysis.runup import node_dofs, runup_problem
from gearrotor.integrate.profile import linear_ramp
from gearrotor.integrate.runup import RunupOptions, schedule
from gearrotor.integrate.runup_bands import band_plan, segment_coefficients
from gearrotor.io.config import load_config
from gearrotor.kernels import modal
from gearrotor.kernels import runup as kernel
from gearrotor.kernels.modal_update import modal_update
from gearrotor.system.model import build_system
from gearrotor.tribology.friction import XuExtrapolationWarning

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "caes_expander.toml"
RPM = math.pi / 30.0


@njit
def _loop_sweep8(calls, modes, zeta, sigma):
    total = 0.0
    for _ in range(calls):
        d, v = modal_update(modes, zeta, (sigma[0], sigma[1], sigma[2], sigma[3], sigma[4],
                                          sigma[5], sigma[6], sigma[7]))
        total += d + v
    return total


@njit
def _loop_stationary(calls, modes, zeta):
    total = 0.0
    for _ in range(calls):
        d, v = modal_update(modes, zeta, (1e-3, 2e-3, 3e-3, 4e-3))
        total += d + v
    return total


@njit
def _loop_segment(calls, h, eigenvalues, slope, psi, outputs, rigid_gain, rigid_out,
                  record_rigid, work):
    for k in range(calls):
        kernel.segment_coefficients(h, 1e-3 * k, eigenvalues, slope, psi, outputs, rigid_gain,
                                    rigid_out, record_rigid, work.amplification, work.gain,
                                    work.gains, work.chi)


@njit
def _loop_record(calls, records, sc, zeta, rigid, sigma, outputs, chi, mean, record_rigid):
    for k in range(calls):
        kernel._record(records, k % records.shape[1], sc, zeta, rigid, sigma, outputs, chi,
                       mean, record_rigid)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--calls", type=int, default=20000)
    args = parser.parse_args()
    warnings.simplefilter("ignore", XuExtrapolationWarning)
    cfg = load_config(EXAMPLE)
    system = build_system(cfg)
    setup = runup_problem(cfg, system, linear_ramp(start=8000 * RPM, end=8500 * RPM,
                                                   rate=500 * RPM))
    options = RunupOptions(record_dofs=tuple(node_dofs(system, [1, 3]).values()))
    sched = schedule(setup.problem, options)
    first, _, speed = sched.bands[0]
    h = float(sched.segment_dt[first])
    bp = band_plan(setup.problem, options, speed, h)
    work = segment_coefficients(bp, h, 0.0, len(options.record_dofs))
    a = bp.model_arrays
    n_modes = bp.basis.weights.size
    rng = np.random.default_rng(0)
    zeta = rng.normal(size=(2, n_modes)) * 1e-6
    sigma = rng.normal(size=bp.inputs.shape[0])
    modes = np.zeros((modal.N_MODE_ROWS, n_modes))
    modes[modal.MODE_A:modal.MODE_A + 2] = work.amplification
    modes[modal.MODE_W:modal.MODE_W + 4] = a["outputs"][:4]
    modes[modal.MODE_G:modal.MODE_G + 8] = work.gains[:8]
    records = np.zeros((kernel.REC_DOF + len(options.record_dofs), 64))
    sc = np.zeros(16)
    rigid = np.zeros((3, a["rigid_out"].size))
    parts = {
        "stationary sweep (4 inputs)": lambda n: _loop_stationary(n, modes, zeta),
        "run-up sweep (8 inputs)": lambda n: _loop_sweep8(n, work.modes, zeta, sigma),
        "segment coefficients": lambda n: _loop_segment(
            n, h, a["eigenvalues"], a["eigenvalue_slope"], a["psi"], a["outputs"],
            a["rigid_gain"], a["rigid_out"], a["record_rigid"], work),
        "record (4 DOFs)": lambda n: _loop_record(n, records, sc, zeta, rigid, sigma,
                                                  a["outputs"], work.chi, a["mean"],
                                                  a["record_rigid"]),
    }
    for run in parts.values():
        run(2)
    best = dict.fromkeys(parts, math.inf)
    for _ in range(args.repeats):  # round robin: a change of the load hits every part
        for name, run in parts.items():
            t0 = time.thread_time()
            run(args.calls)
            best[name] = min(best[name], (time.thread_time() - t0) / args.calls)
    base = best["stationary sweep (4 inputs)"]
    print(f"example band at {speed / RPM:.0f} rpm: {n_modes} modes, {sigma.size} inputs, "
          f"{len(options.record_dofs)} recorded DOFs; best of {args.repeats} x {args.calls} "
          "calls, thread CPU time")
    for name, value in best.items():
        print(f"  {name:28s} {value * 1e9:9.0f} ns per call = {value / base:6.2f} x the "
              "stationary sweep")


if __name__ == "__main__":
    main()

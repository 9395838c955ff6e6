"""Running sweeps: serial, local Dask cluster, existing cluster, killed and resumed.

The point function here is a forced Duffing oscillator
x'' + 2 zeta x' + x + x^3 = F cos(Omega t) integrated by fixed-step RK4 (written
below), with Omega = speed / 1000 and F = torque / 1e4 read from the point's
configuration.  It is cheap (~5 ms), deterministic, and its result depends on
the initial state (the hardening spring has two stable branches between the
jumps), so continuation up and down give different results and a resumed
chain is right only if it restarts from the saved state.  It appends one line
per computation to a log file: the side channel that counts computations.
"""

from __future__ import annotations

import functools
import json
import math
import os
import random
import signal
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

from gearrotor.analysis.sweep import (
    ResultSchema,
    ResultVariable,
    SweepError,
    SweepPlan,
    sweep_axis,
)
from gearrotor.io.config import load_config
from gearrotor.io.store import open_sweep, run_history
from gearrotor.parallel.executor import SweepPointError, run_sweep

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "caes_expander.toml"
TESTS = Path(__file__).resolve().parent
N_SAMPLES = 6
SCHEMA = ResultSchema((
    ResultVariable("poincare", shape=(N_SAMPLES,), dims=("sample",), unit="1",
                   description="x at t = n T after the transient"),
    ResultVariable("amplitude", unit="1", description="max |x| at the sections"),
    ResultVariable("label", dtype="int8", labels=("period-1", "period-2", "other")),
    ResultVariable("branch_high", dtype="bool"),
), state_size=2)


@functools.cache
def base_config():
    return load_config(EXAMPLE)


def _rk4_periods(x: float, v: float, omega: float, force: float, periods: int,
                 steps: int = 24, zeta: float = 0.05) -> tuple[float, float, list[float]]:
    """RK4 over whole forcing periods from t = 0; x at the end of each period."""
    h = 2 * math.pi / omega / steps

    def f(t, x, v):
        return v, force * math.cos(omega * t) - 2 * zeta * v - x - x ** 3

    sections = []
    for _ in range(periods):
        for n in range(steps):
            t = n * h  # phase restarts each period: x(nT) samples the section exactly
            k1x, k1v = f(t, x, v)
            k2x, k2v = f(t + h / 2, x + h / 2 * k1x, v + h / 2 * k1v)
            k3x, k3v = f(t + h / 2, x + h / 2 * k2x, v + h / 2 * k2v)
            k4x, k4v = f(t + h, x + h * k3x, v + h * k3v)
            x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
            v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        sections.append(x)
    return x, v, sections


def state_key(coords, initial_state) -> str:
    """The log line of a computation: coordinates and the exact initial state."""
    start = "none" if initial_state is None else np.asarray(initial_state).tobytes().hex()
    return f"{coords['speed']!r} {coords['torque']!r} {start}"


def duffing_point(config, coords, initial_state, *, log=None, delay=0.0, fail_at=None):
    """The test point function (see the module docstring)."""
    if log is not None:
        with open(log, "a") as f:  # one short append per line: atomic across processes
            f.write(state_key(coords, initial_state) + "\n")
    if fail_at is not None and coords["speed"] == fail_at:
        raise FloatingPointError(f"diverged at speed {fail_at}")
    omega, force = config.operating.speed / 1000.0, config.operating.torque / 1e4
    x, v = (0.0, 0.0) if initial_state is None else map(float, initial_state)
    x, v, sections = _rk4_periods(x, v, omega, force, 12 + N_SAMPLES)
    samples = np.array(sections[-N_SAMPLES:])
    spread = np.ptp(samples)
    two = np.ptp(samples[::2]) + np.ptp(samples[1::2])
    label = 0 if spread < 1e-3 else (1 if two < 1e-3 else 2)
    if delay:
        time.sleep(delay)
    return ({"poincare": samples, "amplitude": float(np.max(np.abs(samples))), "label": label,
             "branch_high": bool(np.max(np.abs(samples)) > 0.5)}, np.array([x, v]))


def make_plan(mode="continuation", direction="both", n_speed=8):
    speed = sweep_axis("operating.speed", np.linspace(600.0, 2200.0, n_speed), unit="rad/s")
    torque = sweep_axis("operating.torque", [2000.0, 4000.0], unit="N m")
    if mode == "independent":
        return SweepPlan((speed, torque))
    return SweepPlan((speed, torque), mode="continuation", continuation_axis="speed",
                     direction=direction)


def assert_identical(a, b):
    """Bitwise equal variables and coordinates, equal attributes (timing lives elsewhere)."""
    a, b = a.load(), b.load()
    assert sorted(a.variables) == sorted(b.variables)
    for name in a.variables:
        x, y = a[name].values, b[name].values
        assert x.dtype == y.dtype and x.shape == y.shape, name
        assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), name
        if x.dtype.kind in "fiub":
            assert x.tobytes() == y.tobytes(), name
        assert a[name].attrs == b[name].attrs, name
    assert a.attrs == b.attrs


def read_log(path: Path) -> list[str]:
    return path.read_text().splitlines() if path.exists() else []


def point_keys(plan, ds) -> dict[tuple, str]:
    """The log line each point's computation writes, from a finished dataset."""
    keys = {}
    for chain in plan.chains():
        previous = None
        for index in chain:
            keys[index] = state_key(plan.coords(index), previous)
            previous = ds["state"].values[index]
    return keys


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The continuation sweep run serially, uninterrupted."""
    path = tmp_path_factory.mktemp("ref") / "ref.zarr"
    log = path.with_suffix(".log")
    run = run_sweep(make_plan(), functools.partial(duffing_point, log=log), base_config(),
                    SCHEMA, store_path=path, executor="serial", progress=False)
    assert run.n_computed == run.n_points == 32
    return path, log


def test_serial_continuation_matches_a_plain_loop(reference):
    """The stored chains equal a hand-written loop over the points, passing the state on.

    Why: continuation is the reason for chains; this pins the order (up in
    increasing speed, down in decreasing), the state hand-over and that up
    and down differ (a jump hysteresis exists in this range, else the test
    would not see a wrong hand-over).
    """
    ds = open_sweep(reference[0]).load()
    config = base_config()
    from gearrotor.io.config import override

    for d, direction in enumerate(("up", "down")):
        for j, torque in enumerate(ds.torque.values):
            order = range(8) if direction == "up" else range(7, -1, -1)
            state = None
            for i in order:
                speed = float(ds.speed.values[i])
                cfg = override(config, {"operating.speed": speed, "operating.torque": torque})
                result, state = duffing_point(cfg, {"speed": speed, "torque": float(torque)},
                                              state)
                assert np.array_equal(ds.poincare.values[d, i, j], result["poincare"])
                assert ds.label.values[d, i, j] == result["label"]
                assert np.array_equal(ds.state.values[d, i, j], state)
    assert ds.done.values.all()
    assert not np.array_equal(ds.amplitude.values[0], ds.amplitude.values[1])
    assert len(set(read_log(reference[1]))) == 32


def test_local_cluster_equals_serial(reference, tmp_path):
    """Two local Dask worker processes give the bitwise-same store as the serial run.

    Why: the tool's default executor must not change results: same task
    function, chains as dependent tasks, one writer.
    """
    path = tmp_path / "local.zarr"
    run = run_sweep(make_plan(), duffing_point, base_config(), SCHEMA, store_path=path,
                    executor="local", workers=2, progress=False)
    assert run.n_computed == 32 and run.workers == 2
    assert_identical(open_sweep(path), open_sweep(reference[0]))
    history = run_history(path)
    assert history[-1]["status"] == "complete" and history[-1]["points_computed"] == 32
    # The times of the first and the last write bracket the points' computation.
    assert 0.0 < run.first_written < run.last_written < run.elapsed
    assert history[-1]["first_written_s"] == round(run.first_written, 3)
    again = run_sweep(make_plan(), duffing_point, base_config(), SCHEMA, store_path=path,
                      executor="local", workers=2, progress=False, resume=True)
    assert again.n_computed == 0 and again.first_written is None and again.last_written is None


class _Unloadable:
    """Pickles, but cannot be unpickled (a point function the workers cannot set up)."""

    def __setstate__(self, state):
        raise RuntimeError("not here")


def test_point_function_the_workers_cannot_load(tmp_path):
    """A point function that fails to unpickle on the workers stops the sweep at once.

    Why: the function, configuration and schema reach the workers as one shared task;
    its failure must say so (SweepPointError), not surface as a Dask internal error.
    """
    unloadable = _Unloadable()
    unloadable.__dict__["x"] = 1  # a state, so that __setstate__ runs on unpickling
    with pytest.raises(SweepPointError, match="could not be set up on the Dask workers"):
        run_sweep(make_plan(), functools.partial(duffing_point, log=unloadable), base_config(),
                  SCHEMA, store_path=tmp_path / "u.zarr", executor="local", workers=2,
                  progress=False)
    assert not open_sweep(tmp_path / "u.zarr").done.values.any()


def _kill_script(store: Path, log: Path, delay: float, resume: bool, executor: str) -> str:
    args = json.dumps({"store": str(store), "log": str(log), "delay": delay, "resume": resume,
                       "executor": executor})
    return f"""
import functools, json, sys
sys.path.insert(0, {str(TESTS)!r})
from test_sweep_execution import SCHEMA, base_config, duffing_point, make_plan
from gearrotor.parallel.executor import run_sweep
a = json.loads({args!r})
workers = 2 if a["executor"] == "local" else None
run_sweep(make_plan(), functools.partial(duffing_point, log=a["log"], delay=a["delay"]),
          base_config(), SCHEMA, store_path=a["store"], executor=a["executor"],
          workers=workers, resume=a["resume"], progress=False)
"""


def _done_count(store: Path) -> int:
    """Points done in a store being written by another process (0 while it is created)."""
    with warnings.catch_warnings():  # files of a store still being created
        warnings.simplefilter("ignore")
        try:
            return int(open_sweep(store)["done"].values.sum())
        except (SweepError, KeyError):
            return 0


def _kill_and_resume(tmp_path: Path, reference, seed: int, executor: str = "serial") -> None:
    """Run in a subprocess, SIGKILL it after a few points, resume, compare."""
    rng = random.Random(seed)
    store, log1, log2 = tmp_path / "k.zarr", tmp_path / "run1.log", tmp_path / "run2.log"
    delay = 0.03
    proc = subprocess.Popen([sys.executable, "-c", _kill_script(store, log1, delay, False,
                                                                 executor)])
    children = []
    import psutil

    try:
        wait_for = rng.randint(3, 12)
        deadline = time.monotonic() + 120
        while _done_count(store) < wait_for:
            assert proc.poll() is None, f"the sweep ended before the kill (seed {seed})"
            assert time.monotonic() < deadline, "the sweep did not start"
            time.sleep(0.005)
        if executor == "local":
            children = psutil.Process(proc.pid).children(recursive=True)
        time.sleep(rng.uniform(0.0, 2 * delay))
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    finally:
        if proc.poll() is None:
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait()
        for child in children:  # worker processes of the killed run's local cluster
            try:
                child.kill()
            except psutil.NoSuchProcess:  # already gone
                pass
    done_before = open_sweep(store).done.values.copy()
    assert 0 < done_before.sum() < 32, f"seed {seed}: kill not mid-sweep"
    subprocess.run([sys.executable, "-c", _kill_script(store, log2, 0.0, True, executor)],
                   check=True, timeout=300)
    ds, ref = open_sweep(store), open_sweep(reference[0])
    assert_identical(ds, ref)
    keys = point_keys(make_plan(), ref.load())
    first, second = read_log(log1), read_log(log2)
    done_keys = {keys[i] for i in zip(*np.nonzero(done_before), strict=True)}
    if executor == "serial":
        assert len(first) == len(set(first)), "a point computed twice before the kill"
        assert len(first) - len(done_keys) <= 1, "more than the point in progress was lost"
    assert done_keys <= set(first)
    assert not done_keys & set(second), f"seed {seed}: a done point was computed again"
    assert len(second) == len(set(second)), f"seed {seed}: a point computed twice on resume"
    assert set(second) == set(keys.values()) - done_keys, f"seed {seed}: a point was lost"
    assert [h["status"] for h in run_history(store)] == ["running", "complete"]


def test_killed_sweep_resumes_bitwise(reference, tmp_path):
    """SIGKILL of a running sweep, then resume: same store as an uninterrupted run.

    Why: long sweeps get killed (queue limits, reboots).  No point finished
    before the kill is computed again (log side channel), none is lost, and
    the chains restart from the saved state (else the continuation values
    would differ from the reference).
    """
    _kill_and_resume(tmp_path, reference, seed=int.from_bytes(os.urandom(4), "little"))


@pytest.mark.slow
@pytest.mark.parametrize("repeat", range(3))
def test_killed_sweep_resumes_bitwise_repeated(reference, tmp_path, repeat):
    """The kill test at three more random moments (the kill point matters: mid-chain,
    between chains, between a point's values and its done flag)."""
    _kill_and_resume(tmp_path, reference, seed=int.from_bytes(os.urandom(4), "little"))


@pytest.mark.slow
def test_killed_parallel_sweep_resumes_bitwise(reference, tmp_path):
    """The kill test with the local 2-worker cluster: the client dies with its cluster."""
    _kill_and_resume(tmp_path, reference, seed=int.from_bytes(os.urandom(4), "little"),
                     executor="local")


def test_killed_worker_does_not_lose_the_sweep(reference, tmp_path):
    """SIGKILL of one Dask worker process mid-sweep: the sweep completes, bitwise equal.

    Why: on a cluster, workers die (out of memory, node loss).  The scheduler
    recomputes the lost tasks (and the chain states the worker held) from
    their inputs; pure tasks make the retry identical.  Also runs sweeps
    through the scheduler-address executor, one whose point function raises
    on a worker (the failure must come back as SweepPointError, by point).
    """
    from distributed import Client, LocalCluster

    log = tmp_path / "w.log"
    killed = {}
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None, host="127.0.0.1") as cluster:

        def kill_one_worker():
            deadline = time.monotonic() + 60
            while len(read_log(log)) < 8 and time.monotonic() < deadline:
                time.sleep(0.01)
            with Client(cluster.scheduler_address) as client:
                pids = client.run(os.getpid)
            pid = sorted(pids.values())[0]
            killed.update(pid=pid, lines=len(read_log(log)))
            os.kill(pid, signal.SIGKILL)

        killer = threading.Thread(target=kill_one_worker)
        killer.start()
        run = run_sweep(make_plan(), functools.partial(duffing_point, log=log, delay=0.05),
                        base_config(), SCHEMA, store_path=tmp_path / "w.zarr",
                        executor=cluster.scheduler_address, progress=False)
        killer.join()
        speeds = make_plan().axes[0].values
        with pytest.raises(SweepPointError, match="speed = 1742.86 rad/s.*diverged"):
            run_sweep(make_plan(), functools.partial(duffing_point, fail_at=speeds[5]),
                      base_config(), SCHEMA, store_path=tmp_path / "f.zarr",
                      executor=cluster.scheduler_address, progress=False)
    assert killed and killed["lines"] < 32, "the worker was killed after the sweep"
    assert run.n_computed == 32
    assert_identical(open_sweep(tmp_path / "w.zarr"), open_sweep(reference[0]))


def test_failing_point_keeps_finished_points_and_resumes(reference, tmp_path):
    """A point function that raises stops the sweep with SweepPointError; resume finishes.

    Why: a failure must report the point and keep the work done; after the
    cause is fixed, --resume computes only the rest (and the result is the
    uninterrupted one).
    """
    path = tmp_path / "f.zarr"
    speeds = make_plan().axes[0].values
    failing = functools.partial(duffing_point, fail_at=speeds[5])
    with pytest.raises(SweepPointError, match="FloatingPointError: diverged") as info:
        run_sweep(make_plan(), failing, base_config(), SCHEMA, store_path=path,
                  executor="serial", progress=False)
    assert "speed = 1742.86 rad/s" in str(info.value) and "--resume" in str(info.value)
    done = open_sweep(path).done.values
    assert done[0, :5, 0].all() and not done[0, 5:, 0].any()
    run = run_sweep(make_plan(), duffing_point, base_config(), SCHEMA, store_path=path,
                    executor="serial", progress=False, resume=True)
    assert run.n_skipped == int(done.sum()) and run.n_computed == 32 - run.n_skipped
    assert_identical(open_sweep(path), open_sweep(reference[0]))
    assert [h["status"] for h in run_history(path)] == ["stopped: SweepPointError", "complete"]


def test_independent_sweep_and_bad_results(tmp_path):
    """Independent points start from None; results off the schema are refused by name.

    Why: the schema is the contract between point function and store; a
    wrong shape or an undeclared name must fail loudly, naming the point.
    """
    path = tmp_path / "i.zarr"
    plan = make_plan("independent", n_speed=3)
    run_sweep(plan, duffing_point, base_config(), SCHEMA, store_path=path, executor="serial",
              progress=False)
    ds = open_sweep(path).load()
    assert ds.done.values.all() and "direction" not in ds.dims

    def wrong_shape(config, coords, state):
        result, final = duffing_point(config, coords, state)
        return result | {"poincare": np.zeros(3)}, final

    with pytest.raises(SweepError, match=r"'poincare' has shape \(3,\), the schema declares"):
        run_sweep(plan, wrong_shape, base_config(), SCHEMA, store_path=tmp_path / "b.zarr",
                  executor="serial", progress=False)


def test_executor_options_are_checked(tmp_path):
    """Typos in the executor, bad worker counts and an unreachable scheduler are SweepErrors.

    Why: these are command-line inputs (exit code 2); an unreachable scheduler
    must fail within the timeout, not hang.
    """
    plan, cfg = make_plan(n_speed=2), base_config()
    with pytest.raises(SweepError, match="executor must be 'local', 'serial' or a Dask"):
        run_sweep(plan, duffing_point, cfg, SCHEMA, store_path=tmp_path / "a.zarr",
                  executor="lcoal")
    with pytest.raises(SweepError, match="workers must be an integer >= 1, got 0"):
        run_sweep(plan, duffing_point, cfg, SCHEMA, store_path=tmp_path / "a.zarr", workers=0)
    with pytest.raises(SweepError, match="cannot reach the Dask scheduler at tcp://127.0.0.1:9"):
        run_sweep(plan, duffing_point, cfg, SCHEMA, store_path=tmp_path / "a.zarr",
                  executor="tcp://127.0.0.1:9", timeout=1.0, progress=False)
    assert not (tmp_path / "a.zarr").exists(), "nothing is created before the cluster answers"

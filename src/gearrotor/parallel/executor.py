"""Running a sweep: in this process, on a local Dask cluster, or on an existing one.

:func:`run_sweep` turns a :class:`~gearrotor.analysis.sweep.SweepPlan` into
tasks, runs them and writes each finished point to the store at once.

Tasks.  Every point is one Dask task.  An independent point has no input but
the shared one (below); in a continuation chain the task of point i+1 takes the
*output of the task of point i* (its final state) as an input, so a chain is
a linear dependency graph: its points run one after the other (usually on one
worker, where the state already is), different chains run in parallel, and
each point reports as soon as it finishes (per-point progress and writes).  A
lost worker loses at most the points it held; the scheduler recomputes them
from their inputs (tasks are pure: same inputs, same bits) and, since the
client only writes what :func:`distributed.as_completed` hands it, every point
is written once.  The shared input, the point function, configuration and
schema, is the result of one more task that every point task depends on:
pickled once by the client, fetched once by each worker, computed again if the
worker holding it dies.

Writes.  The client process is the only writer: results come back as they
complete and :meth:`~gearrotor.io.store.SweepStore.write_point` writes each
one (its record row, then ``done``) before the next is handled.  On resume the
done points are skipped; a chain restarts at its first point not done, from
the saved final state of the point before it.

``executor="serial"`` runs the same task function in this process, without
Dask, in the same order within each chain; results are bitwise the same.
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
import time
import traceback
import uuid
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from gearrotor.analysis.sweep import (
    PointFunction,
    ResultSchema,
    SweepError,
    SweepPlan,
    check_axes,
)
from gearrotor.io.config import Config, config_to_toml_text, override
from gearrotor.io.store import SweepStore, open_store
from gearrotor.io.units import ConfigError

__all__ = ["PointFailure", "PointOutcome", "SweepPointError", "SweepRun", "compute_point",
           "local_cluster", "run_sweep"]

# Set in every worker process before it starts (BLAS pools would fight over the cores).
SINGLE_THREADED = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


# Dask's periodic work that only a dashboard reads (a local cluster has none): the statistical
# profiler samples each worker's stack every 10 ms, the system monitors poll every 0.5 s.
# Each costs CPU on the cores the points run on.
LOCAL_QUIET = {"distributed.worker.profile.enabled": False,
               "distributed.admin.system-monitor.interval": "5s"}


# No dashboard (dashboard_address=None), but the scheduler still serves its HTTP routes
# (health, metrics) on dashboard_address, by default port 8787: a second cluster, or any other
# program on 8787, made Dask warn "Port 8787 is already in use".  Port 0: a free port.  Its
# log warnings (an event loop "unresponsive" while the points fill both cores) are not the
# user's concern either: only errors are shown (silence_logs).
LOCAL_SCHEDULER = {"dashboard": False, "dashboard_address": "127.0.0.1:0"}


class SweepPointError(RuntimeError):
    """A point function failed (CLI exit code 1); finished points stay in the store."""


class PointFailure(Exception):
    """An exception inside a point task, as plain text (picklable across processes).

    ``kind`` is ``"input"`` for a ConfigError or SweepError (bad configuration
    or result: reported as SweepError) and ``"failure"`` for anything else.
    """

    def __init__(self, where: str, kind: str, message: str, details: str) -> None:
        super().__init__(where, kind, message, details)
        self.where, self.kind, self.message, self.details = where, kind, message, details

    def __str__(self) -> str:
        return f"point {self.where}: {self.message}"


@dataclass(frozen=True)
class PointOutcome:
    """One computed point: its store index, normalised values and final state."""

    index: tuple[int, ...]
    values: dict[str, np.ndarray]
    state: np.ndarray


@dataclass(frozen=True)
class SweepRun:
    """What :func:`run_sweep` did.

    Attributes
    ----------
    store_path : Path
        The store (open it with :func:`gearrotor.io.store.open_sweep`).
    n_points : int
        Points in the plan.
    n_computed : int
        Points computed and written by this run.
    n_skipped : int
        Points already done in the store (resume).
    elapsed : float
        Wall time of the run [s].
    executor : str
        ``"serial"``, ``"local"`` or the scheduler address.
    workers : int
        Worker processes used (1 for serial).
    first_written, last_written : float or None
        Time from the start of the run to the first and to the last point written [s]
        (None when no point was computed): ``elapsed - (last_written - first_written)``
        is the time that did not go into computing points one after the other (starting
        and stopping a local cluster, the first point of each worker).
    """

    store_path: Path
    n_points: int
    n_computed: int
    n_skipped: int
    elapsed: float
    executor: str
    workers: int
    first_written: float | None = None
    last_written: float | None = None

    def to_dict(self) -> dict[str, Any]:
        return {"store": str(self.store_path), "points": self.n_points,
                "computed": self.n_computed, "skipped": self.n_skipped,
                "elapsed_s": self.elapsed, "executor": self.executor, "workers": self.workers,
                "first_written_s": self.first_written, "last_written_s": self.last_written}


def compute_point(point_fn: PointFunction, config: Config, schema: ResultSchema,
                  index: tuple[int, ...], coords: Mapping[str, float],
                  overrides: Mapping[str, float], where: str,
                  initial_state: np.ndarray | None = None,
                  previous: PointOutcome | None = None) -> PointOutcome:
    """The task of one point: apply its values, call ``point_fn``, check the result.

    Pure (given a deterministic ``point_fn``).  The initial state is
    ``previous.state`` (continuation: the output of the previous point's
    task), else ``initial_state`` (a resumed chain's saved state, or None);
    ``point_fn`` gets a copy.  Any exception is raised as :class:`PointFailure`.
    """
    start = previous.state if previous is not None else initial_state
    try:
        point_config = override(config, overrides)
        output = point_fn(point_config, dict(coords), None if start is None else start.copy())
        if not isinstance(output, tuple) or len(output) != 2:
            raise SweepError(f"the point function must return (result, final_state), got "
                             f"{type(output).__name__}")
        values, state = schema.normalise(output[0], output[1], where=where)
    except (ConfigError, SweepError) as err:
        raise PointFailure(where, "input", str(err), traceback.format_exc()) from None
    except Exception as err:  # any failure of the point function, reported with its point
        raise PointFailure(where, "failure", f"{type(err).__name__}: {err}",
                           traceback.format_exc()) from None
    return PointOutcome(tuple(index), values, state)


def _pending(plan: SweepPlan, store: SweepStore
             ) -> Iterator[tuple[tuple[tuple[int, ...], ...], np.ndarray | None]]:
    """(points to compute, initial state) per chain, skipping the done points.

    Within a chain the done points are a prefix (point i+1 cannot finish
    before point i is written); the chain restarts at its first point not done.
    """
    done = store.done()
    for chain in plan.chains():
        first = next((i for i, index in enumerate(chain) if not done[index]), None)
        if first is None:
            continue
        start = store.state(chain[first - 1]) if first > 0 else None
        yield chain[first:], start


def _task_args(plan: SweepPlan, index: tuple[int, ...]) -> tuple:
    return index, plan.coords(index), plan.overrides(index), plan.describe(index)


def _raise_failure(failure: PointFailure, store: SweepStore) -> None:
    done = int(store.done().sum())
    keep = (f" ({done} finished points are kept in {store.path}: fix the cause and run again "
            "with --resume)")
    if failure.kind == "input":
        raise SweepError(f"{failure}{keep}")
    err = SweepPointError(f"{failure}{keep}")
    err.add_note(f"traceback of the point:\n{failure.details}")
    raise err from None


class _Progress:
    """Points done / total on stderr (tqdm: rate and ETA), or nothing.

    Shown only when ``enabled`` and stderr is a terminal (tqdm's ``disable=None``):
    a log file or a pipe gets no bar.
    """

    def __init__(self, total: int, initial: int, enabled: bool, label: str,
                 started: float) -> None:
        from tqdm import tqdm

        self.bar = tqdm(total=total, initial=initial, unit="point", desc=label, file=sys.stderr,
                        disable=None if enabled else True, dynamic_ncols=True, smoothing=0.05)
        self.count = 0  # points written by this run
        self.started = started  # time.perf_counter() at the start of the run
        self.first: float | None = None  # seconds from started to the first write
        self.last: float | None = None  # ... and to the last

    def update(self) -> None:
        self.count += 1
        self.last = time.perf_counter() - self.started
        if self.first is None:
            self.first = self.last
        self.bar.update(1)

    def close(self) -> None:
        self.bar.close()


def _run_serial(plan, point_fn, config, schema, store, pending, progress) -> None:
    for chain, start in pending:
        previous = None
        for index in chain:
            try:
                outcome = compute_point(point_fn, config, schema, *_task_args(plan, index),
                                        initial_state=start, previous=previous)
            except PointFailure as failure:
                _raise_failure(failure, store)
            store.write_point(index, outcome.values, outcome.state)
            progress.update()
            previous = outcome


def _shared(point_fn: PointFunction, config: Config, schema: ResultSchema) -> tuple:
    return point_fn, config, schema


def _compute_shared(shared: tuple, *args, **inputs) -> PointOutcome:
    return compute_point(*shared, *args, **inputs)


def _run_dask(client, plan, point_fn, config, schema, store, pending, progress,
              retries: int) -> None:
    from distributed import KilledWorker, as_completed, wait

    token = uuid.uuid4().hex[:10]
    # The point function, configuration and schema reach each worker once, as the result
    # of one task every point depends on (pickled once here; recomputed from the graph
    # if the worker holding it dies), instead of once per point.
    shared = client.submit(_shared, point_fn, config, schema, key=f"gearrotor-shared-{token}",
                           pure=False)
    # On every worker before the points are submitted: the scheduler places a task only on
    # workers that hold its inputs, and the points must spread (a chain head, a short
    # independent sweep).  Still a task's result: a lost copy is fetched or recomputed.
    wait(shared)
    if shared.status != "finished":
        try:
            shared.result()
        except Exception as err:  # e.g. a point function the workers cannot unpickle
            raise SweepPointError(
                f"the point function, configuration and schema could not be set up on the "
                f"Dask workers ({type(err).__name__}: {err}); nothing was computed") from err
    client.replicate([shared])
    completed = as_completed()
    where = {}
    for chain, start in pending:
        previous = None
        for index in chain:
            args = _task_args(plan, index)
            inputs = {"previous": previous} if previous is not None else {"initial_state": start}
            future = client.submit(_compute_shared, shared, *args, **inputs,
                                   key=f"gearrotor-point-{token}-{'-'.join(map(str, index))}",
                                   retries=retries, pure=False)
            where[future.key] = args[-1]
            completed.add(future)
            previous = future
    del previous
    for future in completed:
        try:
            outcome = future.result()
        except PointFailure as failure:
            _raise_failure(failure, store)
        except KilledWorker as err:
            raise SweepPointError(
                f"point {where[future.key]}: the worker processes running it died each time "
                f"(crash or out of memory?) [{err}]; finished points are kept in {store.path}: "
                "run again with --resume") from None
        store.write_point(outcome.index, outcome.values, outcome.state)
        progress.update()


def _local_cluster(n_workers: int):
    import dask
    from distributed import LocalCluster

    environ = {**dask.config.get("distributed.nanny.pre-spawn-environ", {}), **SINGLE_THREADED}
    with dask.config.set({"distributed.nanny.pre-spawn-environ": environ, **LOCAL_QUIET}):
        return LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                            host="127.0.0.1", dashboard_address=None, env=SINGLE_THREADED,
                            scheduler_kwargs=LOCAL_SCHEDULER, silence_logs=logging.ERROR)


def local_cluster(workers: int | None = None):
    """A local cluster as :func:`run_sweep` starts one (single-threaded, quiet worker
    processes; default: one per core), for several sweeps to share: give its
    ``scheduler_address`` as their ``executor``.  Use it as a context manager."""
    return _local_cluster(workers or _available_cores())


def _client(cluster):
    from distributed import Client

    return Client(cluster)


def _connect(address: str, workers: int | None, timeout: float):
    from distributed import Client

    try:
        client = Client(address, timeout=timeout)
    except (OSError, TimeoutError) as err:
        raise SweepError(f"cannot reach the Dask scheduler at {address} within {timeout:g} s "
                         f"({err}): start one with 'dask scheduler' and workers with 'dask worker "
                         f"{address}', or run on a local cluster (no --scheduler)") from None
    try:
        client.wait_for_workers(workers or 1, timeout=timeout)
    except (OSError, TimeoutError):
        have = len(client.nthreads())
        client.close()
        raise SweepError(f"the Dask scheduler at {address} has {have} workers, {workers or 1} "
                         f"wanted within {timeout:g} s: start workers with 'dask worker "
                         f"{address}'") from None
    return client


def _available_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _check_executor(executor: str, workers: int | None, retries: int, timeout: float) -> None:
    if not isinstance(executor, str) or (executor not in ("local", "serial")
                                         and "://" not in executor and ":" not in executor):
        raise SweepError(f"executor must be 'local', 'serial' or a Dask scheduler address such "
                         f"as 'tcp://host:8786', got {executor!r}")
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise SweepError(f"retries must be an integer >= 0, got {retries!r}")
    if not timeout > 0:
        raise SweepError(f"timeout must be > 0 s, got {timeout!r}")
    if workers is not None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise SweepError(f"workers must be an integer >= 1, got {workers!r}")
        if executor == "serial":
            raise SweepError(f"--workers {workers} applies to a local cluster (worker "
                             "processes) or to --scheduler (workers to wait for), not to "
                             "--serial (one process): drop one of them")


def run_sweep(plan: SweepPlan, point_fn: PointFunction, config: Config, schema: ResultSchema,
              *, store_path: str | Path, executor: str = "local", workers: int | None = None,
              resume: bool = False, progress: bool = True, code_version: str | None = None,
              retries: int = 1, timeout: float = 10.0) -> SweepRun:
    """Run a sweep and write every point to a store.

    Parameters
    ----------
    plan : SweepPlan
        The grid and its tasks.
    point_fn : callable
        ``point_fn(config, coords, initial_state) -> (result, final_state)``,
        deterministic and picklable (a module-level function or a
        ``functools.partial`` of one) for the Dask executors.
    config : Config
        The base configuration; each point overrides the swept paths.
    schema : ResultSchema
        What every point returns.
    store_path : str or Path
        The Zarr store to create (or, with ``resume``, to continue).
    executor : str
        ``"local"`` (default): a Dask LocalCluster of ``workers`` single-threaded
        worker processes (default: one per core, never more than there are
        chains to run), started and stopped here.  ``"serial"``: this process,
        no Dask.  An address (``"tcp://host:8786"``): an existing cluster.
    workers : int, optional
        Local worker processes; for an address, the workers to wait for.
    resume : bool
        Continue an existing store of the same sweep: only points not done are
        computed.  Without it an existing ``store_path`` is refused.
    progress : bool
        Show a progress bar (points done / total, rate, ETA) on stderr when it is a
        terminal.
    code_version : str, optional
        Version of the point function, part of the sweep hash (a store made
        by another version is not resumed).
    retries : int
        Dask retries of a task that raised (worker deaths are retried by
        Dask's ``distributed.scheduler.allowed-failures``).
    timeout : float
        Seconds to wait for a scheduler address and its workers [s].

    Returns
    -------
    SweepRun

    Raises
    ------
    ConfigError
        An axis the configuration does not accept (unknown path, wrong unit
        dimension, value out of range).
    SweepError
        Bad executor options, an unreachable scheduler, a store that exists
        (without ``resume``) or holds another sweep, a result that does not
        match the schema.
    SweepPointError
        A point function raised; the points finished before are kept.
    """
    _check_executor(executor, workers, retries, timeout)
    schema.check_plan(plan)
    plan = check_axes(config, plan)  # resolved: wildcards expanded, scale factors applied
    started, clock = datetime.now(UTC), time.perf_counter()
    with contextlib.ExitStack() as stack:
        client = None
        if executor not in ("local", "serial"):  # reach the cluster before touching the store
            client = stack.enter_context(_connect(executor, workers, timeout))
        store = open_store(store_path, plan, schema, config_text=config_to_toml_text(config),
                           code_version=code_version, resume=resume)
        stack.callback(store.close)
        entry: dict[str, Any] = {"started": started.isoformat(timespec="seconds"),
                                 "executor": executor, "resume": resume}
        pending = list(_pending(plan, store))
        skipped = plan.n_points - sum(len(chain) for chain, _ in pending)
        bar = _Progress(plan.n_points, skipped, progress and bool(pending),
                        f"sweep {Path(store_path).parent.name}/{Path(store_path).name}",
                        clock)
        stack.callback(bar.close)
        entry["points_done_before"] = skipped
        store.record_run(entry | {"status": "running"})
        used = 1
        try:
            if pending and executor == "serial":
                _run_serial(plan, point_fn, config, schema, store, pending, bar)
            elif pending:
                if client is None:
                    used = min(workers or _available_cores(), len(pending))
                    cluster = stack.enter_context(_local_cluster(used))
                    client = stack.enter_context(_client(cluster))
                else:
                    used = len(client.nthreads())
                _run_dask(client, plan, point_fn, config, schema, store, pending, bar, retries)
            entry["status"] = "complete"
        except BaseException as err:
            entry["status"] = f"stopped: {type(err).__name__}"
            raise
        finally:
            entry |= {"finished": datetime.now(UTC).isoformat(timespec="seconds"),
                      "elapsed_s": round(time.perf_counter() - clock, 3),
                      "points_computed": bar.count, "workers": used}
            if bar.first is not None:
                entry |= {"first_written_s": round(bar.first, 3),
                          "last_written_s": round(bar.last, 3)}
            store.record_run(entry, replace_last=True)
    return SweepRun(Path(store_path), plan.n_points, bar.count, skipped,
                    time.perf_counter() - clock, executor, used, bar.first, bar.last)

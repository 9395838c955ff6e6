"""Run-up, run-up rates and the paper's report, as methods of a :class:`gearrotor.api.Model`.

- ``runup``: a run-up or coast-down of rotor 1 along a speed profile
  (:func:`gearrotor.integrate.profile.linear_ramp`, ``stepped_profile`` or a
  ``SpeedProfile`` table) with the full mesh model, its order tracks and the
  stationary Bode peaks beside (docs/numerics.md §12);
- ``runup_rates``: one ramp per acceleration as a resumable sweep, the peak response
  through each resonance against the rate;
- ``reproduce``: every figure of the paper the model can make, with the paper's
  statement and a verdict (``DIR/report.html`` and ``DIR/report.md``).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from gearrotor.api.errors import AnalysisError
from gearrotor.api.linear import progress_bar
from gearrotor.api.results import Result
from gearrotor.api.sweeps import run_points
from gearrotor.api.units import RPM, InputError, as_si

__all__ = ["reproduce", "reproduce_presets", "runup", "runup_rates"]


def _nodes(model, nodes: Sequence[int] | None) -> list[int]:
    cfg = model.config
    node_list = list(nodes or cfg.runup.nodes or cfg.analysis.bode_nodes)
    n_total = sum(model.system.n_nodes)
    bad = [n for n in node_list if not 1 <= n <= n_total]
    if bad:
        raise InputError(f"nodes must be global nodes in 1..{n_total}, got {bad[0]}",
                         key="nodes", value=bad[0])
    return node_list


def _stationary_peaks(model, low: float, high: float, nodes: Sequence[int]):
    """The stationary rotor-1 1x response on a 10 rpm grid over [low, high] [rad/s]."""
    grid = np.linspace(low, high, max(int((high - low) / (10 * RPM)) + 1, 2))
    result = model.bode(grid, nodes=list(nodes))
    return result.dataset, result.peaks


def runup(model, profile, *, nodes: Sequence[int] | None = None, options=None,
          steps_per_period: int | None = None, window: int = 5, progress: bool = False,
          with_channels: bool = True) -> Result:
    """A run-up or coast-down along ``profile`` (``gearrotor runup``).

    Parameters
    ----------
    profile : gearrotor.integrate.profile.SpeedProfile
        The speed of rotor 1 against time (``gr.linear_ramp(start=..., end=...,
        rate=...)`` [rad/s, rad/s^2], ``gr.stepped_profile``, ``gr.SpeedProfile``).
    nodes : sequence of int, optional
        Global nodes tracked (default: ``runup.nodes`` or ``analysis.bode_nodes``).
    options : gearrotor.integrate.runup.RunupOptions, optional
        Segment length, gyroscopic band width, recording (default: ``[runup]``).
    steps_per_period : int, optional
        Time steps per mesh period (default: ``solver.steps_per_mesh_period``).
    window : int
        Pinion revolutions per order-tracking window.
    progress : bool
        A progress bar on stderr (when it is a terminal).

    Returns
    -------
    Result
        ``dataset``: the time history (with every mesh channel); ``tracks``: the order
        tracks; the summary of :func:`gearrotor.analysis.runup.runup_summary` with
        ``stationary_bode`` and ``profile``; figures ``waterfall`` and
        ``runup_bode_node<N>``.
    """
    from gearrotor.analysis.runup import (
        mesh_channels_at_samples,
        order_tracks,
        runup_summary,
        simulate_runup,
    )
    from gearrotor.integrate.runup import RunupOptions

    cfg, system = model.config, model.system
    node_list = _nodes(model, nodes)
    if options is None:
        d = cfg.runup
        options = RunupOptions(segment_steps=d.segment_steps, band_width=d.band_width,
                               record_every=d.record_every)
    n_phase = steps_per_period or cfg.solver.steps_per_mesh_period
    total = int(profile.total_angle / (2 * math.pi) * system.geometry.teeth[0] * n_phase)
    bar, update = progress_bar(total, enabled=progress, desc="runup")
    try:
        ds, setup, _ = simulate_runup(cfg, system, profile, nodes=node_list, options=options,
                                      progress=update, steps_per_mesh_period=steps_per_period)
    finally:
        bar.close()
    if with_channels:
        ds = mesh_channels_at_samples(setup, ds)
    else:
        ds = ds.assign(dynamic_factor=(("time",), np.abs(ds["tooth_force"].values)
                                       / ds.attrs["static_tooth_force_N"], {"units": "1"}))
    tracks = order_tracks(ds, window_revolutions=window)
    summary = runup_summary(ds, tracks)
    response, peaks = _stationary_peaks(model, float(np.min(profile.speeds)),
                                        float(np.max(profile.speeds)), node_list)
    summary["stationary_bode"] = [
        {"node": node, "peak_amplitude_m": p.amplitude, "peak_speed_rpm": p.speed_rpm}
        for node, p in peaks.items()]
    summary["profile"] = {"kind": profile.name, "from_rpm": profile.speeds[0] / RPM,
                          "to_rpm": profile.speeds[-1] / RPM, "duration_s": profile.duration}

    def draw():
        from gearrotor.plots.runup import plot_runup_bode, plot_waterfall

        figures = {"waterfall": plot_waterfall(ds, variable=f"node{node_list[0]}_y")}
        figures |= {f"runup_bode_node{node}": plot_runup_bode(tracks, response, node=node)
                    for node in node_list}
        return figures

    return Result("runup", ds, summary, draw, {"tracks": tracks, "response": response})


def runup_rates(model, rates: Sequence[Any], *, start: Any = None, stop: Any = None,
                nodes: Sequence[int] | None = None, steps_per_period: int | None = None,
                store: str | Path | None = None, resume: bool = False,
                executor: str = "serial", workers: int | None = None,
                timeout: float = 10.0, progress: bool = False) -> Result:
    """Peak response through each resonance against the acceleration (``gearrotor runup-rates``).

    Parameters
    ----------
    rates : sequence
        Accelerations [rad/s^2] (or quantities / strings, ``"500 rpm/s"``), distinct.
    start, stop : float, quantity or str, optional
        Speeds of the ramps [rad/s] (default: ``runup.start``, ``runup.stop``).
    nodes, steps_per_period
        As :func:`runup`.
    store, resume, executor, workers, timeout, progress
        As :func:`gearrotor.api.sweeps.sweep` (the store is ``runup_rates.zarr``).

    Returns
    -------
    Result
        ``rates``: per rate the peak of each node and of the critical and mesh passages
        (dynamic factor, flash temperature, contact loss); ``stationary_bode``; figures
        ``rates_node<N>``.
    """
    from gearrotor.analysis.runup import RATES_CODE_VERSION, rate_point, rates_schema
    from gearrotor.analysis.sweep import SweepPlan, sweep_axis

    cfg = model.config
    values = [as_si(r, "angular_acceleration", name="rates") for r in rates]
    if not values or any(not (math.isfinite(v) and v > 0) for v in values):
        raise InputError(f"rates must be positive accelerations, got {rates!r}", key="rates",
                         value=rates)
    if len(set(values)) != len(values):
        raise InputError(f"rates has repeated values: {rates!r}", key="rates", value=rates)
    start = cfg.runup.start if start is None else as_si(start, "angular_velocity",
                                                        name="start")
    stop = cfg.runup.stop if stop is None else as_si(stop, "angular_velocity", name="stop")
    if start is None or stop is None or not (start > 0 and stop > 0) or start == stop:
        raise InputError("start and stop (or runup.start and runup.stop) must be two "
                         "different speeds > 0", key="start", value=start)
    node_list = tuple(_nodes(model, nodes))
    base = model.with_values(**{"runup.start": start, "runup.stop": stop})
    # in rpm/s to 12 digits, so that 500 rpm/s given in rad/s^2 is 500 again
    axis = sweep_axis("runup.rate", sorted(float(f"{v / RPM:.12g}") for v in values),
                      unit="rpm/s", name="rate")
    point = functools.partial(rate_point, nodes=node_list,
                              steps_per_mesh_period=steps_per_period)
    run, ds = run_points(base, SweepPlan((axis,)), point, rates_schema(len(node_list)),
                         store=store, store_name="runup_rates.zarr",
                         code_version=RATES_CODE_VERSION, resume=resume, executor=executor,
                         workers=workers, timeout=timeout, progress=progress)
    ds = ds.assign_coords(node=("node", list(node_list)))
    ds.attrs["direction"] = "run-up" if stop > start else "coast-down"
    _, peaks = _stationary_peaks(model, *sorted((start, stop)), node_list)
    rows = []
    for k, rate in enumerate(ds["rate"].values):
        row = {"rate_rpm_per_s": float(rate / RPM), "done": bool(ds["done"].values[k])}
        row["nodes"] = [{"node": n, "peak_amplitude_m": float(ds["peak_amplitude"].values[k, i]),
                         "peak_speed_rpm": float(ds["peak_speed"].values[k, i] / RPM)}
                        for i, n in enumerate(node_list)]
        for p, name in enumerate(("critical", "mesh")):
            row[name] = {
                "peak_speed_rpm": float(ds["passage_peak_speed"].values[k, p] / RPM),
                "max_dynamic_factor": float(ds["max_dynamic_factor"].values[k, p]),
                "max_flash_temperature_K": float(ds["max_flash_temperature"].values[k, p]),
                "contact_loss_fraction": float(ds["contact_loss_fraction"].values[k, p])}
        rows.append(row)
    summary = {
        "direction": ds.attrs["direction"], "from_rpm": start / RPM, "to_rpm": stop / RPM,
        "rates": rows, "store": str(run.store_path) if store is not None else None,
        "points_computed": run.n_computed, "points_skipped": run.n_skipped,
        "wall_time_s": run.elapsed,
        "stationary_bode": [{"node": n, "peak_amplitude_m": p.amplitude,
                             "peak_speed_rpm": p.speed_rpm} for n, p in peaks.items()],
    }

    def draw():
        from gearrotor.plots.runup import plot_rates

        return {f"rates_node{node}": plot_rates(
            ds, node=node, stationary={"peak_amplitude_m": p.amplitude,
                                       "peak_speed_rpm": p.speed_rpm})
            for node, p in peaks.items()}

    return Result("runup_rates", ds, summary, draw, {"peaks": peaks})


def reproduce(model, output: str | Path, *, quick: bool = False,
              diagram_speeds: str | None = None, map_speeds: str | None = None,
              friction_speeds: str | None = None, workers: int | None = None,
              serial: bool = False, validation_md: str | Path | None = None,
              command: str | None = None, progress: Callable[[str], None] | None = None,
              show_command_progress: bool = False, only: str | Sequence[str] | None = None,
              dpi: int = 150, svg: bool = False) -> Result:
    """Every figure of the paper the model can make, with a verdict (``gearrotor reproduce``).

    Runs the analyses of :mod:`gearrotor.report` on the model (each through its method of
    the model, the sweeps resumed in ``output/data``) and writes ``output/report.html``
    and ``output/report.md``.

    Parameters
    ----------
    output : str or Path
        The report's directory.
    quick : bool
        Coarser grids (docs/reproduce.md gives the measured wall times).
    diagram_speeds, map_speeds, friction_speeds : str, optional
        ``"START:STOP:N"`` rpm of the bifurcation diagrams, the critical maps and
        sensitivity, the friction comparison (defaults: the preset's).
    workers : int, optional
        Workers of the one local Dask cluster all the sweeps run on, at once (default:
        one per core); ``serial``: no cluster, the steps one after the other in this
        process.
    validation_md : str or Path, optional
        A Markdown file whose ``sect4`` part is replaced by the report's table.
    command : str, optional
        The command line for the provenance (default: this call).
    progress : callable, optional
        Receives one line when each step starts and ends.
    show_command_progress : bool
        Let the sweeps draw their progress bars on stderr (with ``serial`` only).
    only : str or sequence of str, optional
        The sections to compute (``"fig2,fig6"`` or a list; names of
        ``gearrotor.report.runner.SECTION_STEPS``: fig2, fig4-fig14, friction); the others
        are reported "not computed".  Default: all.
    dpi : int
        Resolution of the report's PNG figures [dots per inch], 50-600.
    svg : bool
        Also write each figure of the report as ``output/figures/<name>.svg``.

    Returns
    -------
    Result
        ``counts`` of the verdicts, ``section_verdicts``, ``report_html``, ``report_md``,
        ``wall_time_s``, ``steps`` and ``commands`` (their times), ``points_computed``,
        ``figures_drawn``; no dataset variables, no figure (they are in the report).
    """
    import xarray as xr

    from gearrotor.report import write_report
    from gearrotor.report.runner import (
        PRESETS,
        SECTION_STEPS,
        ReproduceError,
        ReproduceOptions,
    )

    if getattr(model, "overrides", None):
        raise InputError("reproduce runs the configuration file as written: load it without "
                         "overrides", key="overrides", value=model.overrides)
    preset = PRESETS["quick" if quick else "full"]
    grids = {"diagram_speeds": diagram_speeds or preset["diagram_speeds"],
             "map_speeds": map_speeds or preset["map_speeds"],
             "friction_speeds": friction_speeds or preset["friction_speeds"]}
    sections = None
    if only is not None:
        names = only.split(",") if isinstance(only, str) else list(only)
        sections = tuple(str(name).strip().lower() for name in names if str(name).strip())
        if not sections or any(name not in SECTION_STEPS for name in sections):
            raise InputError(f"only takes sections among {', '.join(SECTION_STEPS)}, got "
                             f"{only!r}", key="only", value=only)
    try:
        options = ReproduceOptions(preset="quick" if quick else "full",
                                   variations=preset["variations"], workers=workers,
                                   serial=serial, only=sections, dpi=dpi, svg=svg, **grids)
    except ValueError as err:
        key = "dpi" if "dpi" in str(err) else "workers"
        raise InputError(str(err), key=key, value=dpi if key == "dpi" else workers) from None
    if command is None:
        command = f"gearrotor reproduce {model.source} -o {output}"
    cluster = None if serial else _OnDemandCluster(workers)
    cpu = _cpu_seconds()
    try:
        summary = write_report(model, Path(output), options, command=command, cluster=cluster,
                               progress=progress, show_progress=show_command_progress,
                               validation_md=validation_md)
    except BaseException as exc:  # a failed step or Ctrl-C: other steps' sweeps still run
        if cluster is not None:
            cluster.close(aborted=True)
        if isinstance(exc, ReproduceError):
            raise AnalysisError(str(exc)) from None
        raise
    if cluster is not None:
        cluster.close()
    summary["cluster_started"] = cluster is not None and cluster.started
    summary["cpu_time_s"] = {k: v - cpu[k] for k, v in _cpu_seconds().items()}
    return Result("reproduce", xr.Dataset(), summary)


class _OnDemandCluster:
    """The local Dask cluster of a report, started by the first sweep with points to
    compute (a second run into the same directory, whose stores are complete, starts none);
    calling it returns the scheduler address."""

    def __init__(self, workers: int | None) -> None:
        import threading

        self.workers, self.cluster, self.lock = workers, None, threading.Lock()

    @property
    def started(self) -> bool:
        return self.cluster is not None

    def __call__(self) -> str:
        from gearrotor.parallel.executor import local_cluster

        with self.lock:  # the sweep steps ask from their threads
            if self.cluster is None:
                self.cluster = local_cluster(self.workers)
            return self.cluster.scheduler_address

    def close(self, aborted: bool = False) -> None:
        """Close the cluster.  ``aborted``: the report stopped (a failed step, Ctrl-C) while
        sweep threads were still connected; their Dask clients would then log their lost
        scheduler (reconnection attempts and tracebacks, about 80 lines over 10 s), so the
        ``distributed`` loggers (each of them: its configuration gives some their own
        level) are set to CRITICAL for the rest of the process, and the error that stopped
        the report is the one the user sees."""
        if self.cluster is None:
            return
        if aborted:
            import logging

            for name in ["distributed", *logging.root.manager.loggerDict]:
                if name.split(".")[0] == "distributed":  # its config sets some levels apart
                    logging.getLogger(name).setLevel(logging.CRITICAL)
        self.cluster.close()


def _cpu_seconds() -> dict[str, float]:
    """CPU time [s] (user + system) of this process and of its ended children (the cluster's
    workers, once it is closed)."""
    import resource

    own, children = (resource.getrusage(who) for who in (resource.RUSAGE_SELF,
                                                         resource.RUSAGE_CHILDREN))
    return {"this_process": own.ru_utime + own.ru_stime,
            "workers": children.ru_utime + children.ru_stime}


def reproduce_presets() -> dict[str, dict[str, str]]:
    """The grids of the ``quick`` and ``full`` reports (``diagram_speeds``...)."""
    from gearrotor.report.runner import PRESETS

    return {name: dict(values) for name, values in PRESETS.items()}

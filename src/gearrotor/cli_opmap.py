"""The ``operating-map`` command: every criterion's margin over speed x torque x viscosity.

Registered on :data:`gearrotor.cli_common.main` when this module is imported.  The map is
a Dask sweep of :func:`gearrotor.analysis.operating_map.operating_map_point` (the
executor and resumable store of the ``sweep`` command: ``--resume``,
``--scheduler``, ``--workers``, ``--serial``, a progress bar) over (viscosity,
torque, speed), independent points.  It writes ``DIR/operating_map.zarr``, the
figures of :mod:`gearrotor.plots.operating_map` (``opmap_envelope``,
``opmap_<criterion>``, ``opmap_critical_torque`` and, with more than one viscosity,
``opmap_critical_viscosity``, each .png and .svg) and ``DIR/summary.json`` (the
``--json`` output).  Bad input exits with code 2 and one message before anything
is written.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import click
import numpy as np

from gearrotor import api
from gearrotor.cli_common import (
    MAIN_JOB_OPTIONS,
    UsageError,
    _emit,
    _run_options,
    command,
    save_figures,
    speed_axis,
    start_sweep,
    write_sweep,
)

__all__ = ["STORE_NAME", "operating_map", "parse_values", "run_operating_map"]

STORE_NAME = "operating_map.zarr"


def parse_values(text: str, *, option: str, unit: str) -> list[float]:
    """``START:STOP:N`` (N values, ends included) or ``V1,V2,...`` (or one value), > 0.

    >>> parse_values("2500:10000:4", option="--torques", unit="N m")
    [2500.0, 5000.0, 7500.0, 10000.0]
    >>> parse_values("30, 60", option="--viscosities", unit="cP")
    [30.0, 60.0]
    """
    try:
        return api.parse_values(text, name=option, unit=unit)
    except api.InputError as exc:
        raise UsageError(str(exc), key=option, value=text) from None


def run_operating_map(config_path: str, *, speeds: str, torques: str | None,
                      viscosities: str | None, transient, record, steps_per_period, section,
                      with_lyapunov, output, as_json, resume, scheduler, workers, serial,
                      timeout, progress: bool = True) -> dict[str, Any]:
    """Run (or resume) the map and return its summary (also written to DIR/summary.json)."""
    started = time.perf_counter()
    model, run = start_sweep(config_path, output, {
        "serial": serial, "scheduler": scheduler, "workers": workers, "timeout": timeout,
        "resume": resume})
    speed = speed_axis(speeds)
    if torques is not None:  # checked here, for messages that name the options
        parse_values(torques, option="--torques", unit="N m")
    if viscosities is not None:
        parse_values(viscosities, option="--viscosities", unit="cP")
    out = Path(output)
    result = model.operating_map(speed, torques=torques, viscosities=viscosities,
                                 transient=transient, record=record,
                                 steps_per_period=steps_per_period, section=section,
                                 lyapunov=with_lyapunov, store=out / STORE_NAME,
                                 progress=progress and not as_json, **run)
    return write_sweep(result, out, started=started)


def summary_lines(summary: dict[str, Any]) -> list[str]:
    """The text output of a map summary: the grid, ISO n_E1 and its main resonance range
    beside the response's dynamic factor per speed, the envelope, the cost."""
    low, high = summary["iso_main_resonance_range_rpm"]
    lines = [f"{summary['points_done']} of {summary['points']} points; ISO 6336-1 n_E1 = "
             f"{summary['iso_resonance_speed_rpm']:.0f} rpm, main resonance range "
             f"{low:.0f}-{high:.0f} rpm"]
    speeds = summary["speeds_rpm"]
    for k, eta in enumerate(summary["viscosities_Pa_s"]):
        for j, torque in enumerate(summary["torques_N_m"]):
            kdyn = np.asarray(summary["dynamic_factor"][k][j], dtype=float)
            if not np.isfinite(kdyn).any():
                continue
            s = int(np.nanargmax(kdyn))
            values = " ".join(f"{v:.3f}" for v in kdyn)
            lines.append(f"  {eta * 1e3:g} cP, {torque:g} N m: K_dyn per speed {values} "
                         f"(max {kdyn[s]:.4f} at {speeds[s]:.0f} rpm; n_E1 "
                         f"{summary['iso_resonance_speed_rpm']:.0f} rpm, ISO range "
                         f"{low:.0f}-{high:.0f} rpm)")
    for entry in summary["envelope"]:
        where = (f"{entry['viscosity_Pa_s'] * 1e3:g} cP, {entry['torque_N_m']:g} N m")
        intervals = entry["unacceptable_speed_intervals_rpm"]
        text = "; ".join(f"{iv['start']:.0f}-{iv['stop']:.0f} rpm ({iv['governing']}, "
                         f"{iv['min_margin']:.3g})" for iv in intervals) or "none"
        lines.append(f"  {where}: margin < 1 at {text}")
    cost = ", ".join(f"{k} {v:.3g}" for k, v in summary["cost_s"].items())
    lines.append(f"per point [s]: {cost}")
    lines.append(f"wall time {summary['wall_time_s']:.1f} s; store {summary['store']}")
    return lines


@command("operating-map")
@click.option("--speeds", required=True, help="START:STOP:N in rpm of rotor 1.")
@click.option("--torques", default=None,
              help="START:STOP:N or T1,T2,... in N m (default: operating.torque).")
@click.option("--viscosities", default=None,
              help="START:STOP:N or V1,V2,... in cP (default: lubricant.viscosity).")
@_run_options(torque=False, viscosity=False, continuation=False)
def operating_map(config: str, speeds: str, torques: str | None, viscosities: str | None,
                  **options) -> None:
    """Operating-risk maps: each criterion's margin over speed x torque (x viscosity).

    Heat maps with the margin = 1 contour, the envelope and its governing criterion,
    and the critical torque (viscosity) against the speed for every criterion.
    """
    summary = run_operating_map(config, speeds=speeds, torques=torques,
                                viscosities=viscosities, **options)
    payload = api.operating_map_json(summary) if options["as_json"] else summary
    _emit(payload, options["as_json"], summary_lines(summary))


def redraw(ds, store: str, output: str) -> tuple[dict[str, Any], list[str]]:
    """The summary and figures of an operating-map store (for ``gearrotor plot``)."""
    out = Path(output)
    out.mkdir(parents=True, exist_ok=True)
    result = api.store_result(ds, store)
    summary = result.summary | {"wall_time_s": 0.0, "figures": save_figures(result, out)}
    return summary, summary_lines(summary)[:-1] + summary["figures"]


def main_job_operating_map(config_path: str, output: Path, speeds: str, torques: str, *,
                           viscosity_cP: float = 30.0, progress: bool = True) -> dict[str, Any]:
    """The coarse operating map of the main job (`gearrotor run`), with its options.

    Local cluster (one worker per core), the options of :data:`MAIN_JOB_OPTIONS` (the
    converged Lyapunov exponent); an existing store in ``output`` is resumed.  A store of
    another map (configuration, grid or code changed) raises
    :class:`gearrotor.StoreMismatchError` (`run` keeps it aside and calls again).
    """
    return run_operating_map(
        config_path, speeds=speeds, torques=torques, viscosities=f"{viscosity_cP:g}",
        **MAIN_JOB_OPTIONS, output=str(output), as_json=not progress,
        resume=(Path(output) / STORE_NAME).exists(), serial=False, progress=progress)

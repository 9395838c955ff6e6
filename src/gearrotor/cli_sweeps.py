"""The sweep commands of the `gearrotor` command line: bifurcation, sweep, plot.

Registered on :data:`gearrotor.cli_common.main` when this module is imported.  A sweep
writes ``DIR/sweep.zarr`` (the store of :mod:`gearrotor.io.store`),
``DIR/bifurcation.png/svg``, ``DIR/response.png/svg`` and ``DIR/summary.json``
(also printed with ``--json``).  Bad input (grid text, unknown configuration
path, a store of another sweep, an unreachable scheduler) exits with code 2
and one message; a point that fails exits with code 1 and keeps the finished
points for ``--resume``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import click

from gearrotor import api
from gearrotor.cli_common import (
    MAIN_JOB_OPTIONS,
    MAX_SWEEP_POINTS,
    UsageError,
    _emit,
    _run_options,
    check_sweep_size,
    command,
    save_figures,
    speed_axis,
    start_sweep,
    write_sweep,
)
from gearrotor.cli_input import (
    Number,
    OutputDir,
    check_output,
    format_counts,
    format_quantity,
    over_limit,
)

__all__ = ["STORE_NAME", "bifurcation", "compare_friction", "main_job_bifurcation", "plot",
           "sweep"]

STORE_NAME = "sweep.zarr"


def _si_options(options: dict[str, Any]) -> dict[str, Any]:
    """The API keywords of the run options (torque [N m], viscosity [cP -> Pa s]...)."""
    values = dict(options)
    if values.get("viscosity") is not None:
        values["viscosity"] = float(values["viscosity"]) * 1e-3
    if "with_lyapunov" in values:
        values["lyapunov"] = values.pop("with_lyapunov")
    return values


def _run(config_path: str, axes: Sequence, *, output, as_json, emit=True,
         overrides=None, labels: Sequence[str] | None = None, **options) -> dict[str, Any]:
    """Check the sweep's size, run it into ``output`` and write its figures and summary."""
    model, run = start_sweep(config_path, output, options)
    values = _si_options(options)
    points = 1
    for a in axes:
        points *= len(a.values)
    check_sweep_size("the sweep grid" if len(axes) > 1 else f"the {axes[0].name} grid",
                     " x ".join(str(len(a.values)) for a in axes), points, model,
                     steps_per_period=values.get("steps_per_period"),
                     transient=values["transient"], record=values["record"],
                     lyapunov=values.get("lyapunov", True))
    with OutputDir(output) as out:
        result = model.sweep(*axes, store=out / STORE_NAME, progress=not as_json,
                             overrides=overrides, labels=labels, **run, **values)
    summary = write_sweep(result, out)
    if emit:
        _emit(summary, as_json, _summary_lines(summary))
    return summary


def _summary_lines(summary: dict[str, Any]) -> list[str]:
    counts = {k: v for k, v in summary["counts"].items() if v}
    lines = [f"{summary['points_done']} of {summary['points']} points: "
             f"{format_counts(counts) if counts else 'none done'}"]
    for axis in summary.get("axes", []):
        rpm = axis.get("unit") == "rad/s" and not axis["scale"]  # shown as typed: rpm
        values = ", ".join(f"{'x' if axis['scale'] else ''}"
                           f"{format_quantity(v * 30 / math.pi if rpm else v)}"
                           for v in axis["axis_values"])
        keys = axis["keys"]
        unit = " rpm" if rpm else (f" {axis['unit']}" if axis.get("unit") not in (
            None, "", "1") else "")
        lines.append(f"  {axis['name']}: {axis['path']} = {values}{unit}"
                     + (f" on {len(keys)} keys: {', '.join(keys)}" if keys != [axis["path"]]
                        else ""))
    for iv in summary["chaotic_intervals"]:
        where = " ".join(t for t in (iv["direction"], iv["other"]) if t)
        lines.append(f"  chaotic {format_quantity(iv['start'])} - {format_quantity(iv['stop'])} "
                     f"({summary['x_label']}){' ' + where if where else ''}")
    if "wall_time_s" in summary:
        rate = summary["points_per_second"]
        lines.append(f"wall time {format_quantity(summary['wall_time_s'], 's', digits=3)}"
                     + (f", {format_quantity(rate, 'points/s', digits=3)}" if rate else ""))
    if "store" in summary:
        lines.append(f"store {summary['store']}")
    return lines


@command()
@click.option("--speeds", required=True,
              help="START:STOP:N in rpm of rotor 1 (V:V:1 or V: one speed).")
@_run_options
def bifurcation(config: str, speeds: str, **options) -> None:
    """Bifurcation diagram against the speed: Poincaré samples, classes, Fig. 7 channels."""
    _run(config, [speed_axis(speeds)], **options)


@command()
@click.option("--param", "params", multiple=True, required=True,
              help="PATH=START:STOP:N [unit], PATH=V1,V2,... [unit] or PATH=V [unit] "
                   "(repeatable, 1 to 3 axes), e.g. 'operating.speed=1000:20000:96 rpm'. "
                   "PATH may hold list indices and wildcards ('rotor1.bearings[0].kxx', "
                   "'rotor*.bearings[*].cxx', 'gear.stiffness_harmonics[0][0]'); a wildcard "
                   "sets every value it matches.  An x before every value makes it a factor "
                   "of the configured value ('rotor*.bearings[*].cxx=x0.1,x1,x10', no unit), "
                   "each matched value scaled from its own.")
@_run_options
def sweep(config: str, params: tuple[str, ...], **options) -> None:
    """Sweep 1 to 3 configuration values (continuation along the speed if swept)."""
    for text in params:  # before parse_axis builds the values of a huge grid
        grid = re.search(r"=\s*[^:,\s]+:[^:,\s]+:\s*(\d+)", text)
        if grid is not None and int(grid[1]) > MAX_SWEEP_POINTS:
            raise over_limit("--param", text, f"asks for {int(grid[1])} values",
                             limit=f"{MAX_SWEEP_POINTS} points of a sweep",
                             fix="use a coarser grid")
    axes = []
    for text in params:
        try:
            axes.append(api.parse_axis(text))
        except api.InputError as err:
            raise UsageError(f"--param: {err}", key="--param", value=text) from None
    _run(config, axes, labels=[f"--param {text!r}" for text in params], **options)


@command(config=False)
@click.argument("store", type=click.Path(exists=True, file_okay=False))
@click.option("-o", "--output", "output", type=click.Path(file_okay=False), required=True,
              help="Directory for the figures.")
def plot(store: str, output: str, as_json: bool) -> None:
    """Redraw the figures (bifurcation, response panels) of a sweep STORE."""
    check_output(output)
    try:
        ds = api.open_store(store)
    except api.SweepError as exc:
        raise UsageError(str(exc), key="STORE", value=store) from None
    if "envelope_margin" in ds:  # an operating map (gearrotor operating-map)
        from gearrotor.cli_opmap import redraw

        summary, lines = redraw(ds, store, output)
        _emit(summary, as_json, lines)
        return
    if "classification" not in ds or "poincare_pinion_y" not in ds:
        raise UsageError(f"{store} is a sweep store but not of the gear-rotor point function "
                         "(no classification / poincare_pinion_y): it cannot be drawn here",
                         key="STORE", value=store)
    result = api.store_result(ds, store)
    with OutputDir(output) as out:
        summary = result.summary | {"figures": save_figures(result, out)}
    _emit(summary, as_json, _summary_lines(summary) + summary["figures"])


@command("compare-friction")
@click.option("--speeds", required=True,
              help="START:STOP:N in rpm of rotor 1 (V:V:1 or V: one speed).")
@click.option("--friction", type=Number(low=0.0, high=1.0), default=None,
              help="The constant friction coefficient (default: tribology.constant_friction).")
@_run_options
def compare_friction(config: str, speeds: str, friction: float | None, **options) -> None:
    """Flash temperature, mu and P vs speed: lubrication-state friction against a constant mu.

    Two speed sweeps (DIR/lubrication and DIR/constant, each a resumable store) and
    DIR/compare_friction.png/svg, the paper's central comparison.
    """
    axis = speed_axis(speeds)
    output, as_json = options.pop("output"), options.pop("as_json")
    model, run = start_sweep(config, output, options)
    values = _si_options(options)
    check_sweep_size(f"the {axis.name} grid", str(len(axis.values)), len(axis.values), model,
                     steps_per_period=values.get("steps_per_period"),
                     transient=values["transient"], record=values["record"],
                     lyapunov=values.get("lyapunov", True))
    out = Path(output)
    with OutputDir(out):
        result = model.compare_friction(axis, friction=friction, store=out,
                                        progress=not as_json, **run, **values)
    for name, sub in result.results.items():
        write_sweep(sub, out / name)
    summary = result.summary | {"figures": save_figures(result, out)}
    labels = {"lubrication": "friction from the lubrication state",
              "constant": f"constant friction {summary['constant_friction']:g}"}
    lines = []
    for k, label in labels.items():
        entry = summary[k]
        counts = {c: n for c, n in entry["counts"].items() if n}
        flash = [v for v in entry["flash_temperature_max_K"] if math.isfinite(v)]
        lines.append(f"{label}: flash temperature max "
                     f"{format_quantity(max(flash) if flash else None, 'K')}, "
                     f"{format_counts(counts)}; store {entry['store']}")
    _emit(summary, as_json, lines + summary["figures"])


def main_job_bifurcation(config_path: str, output: Path, speeds: str, *,
                         progress: bool = True) -> dict[str, Any]:
    """The bifurcation diagram of the main job (`gearrotor run`), with its options.

    Serial up-sweep with continuation and the options of :data:`MAIN_JOB_OPTIONS` (the
    largest Lyapunov exponent, so that the points are classified: stable periodic or
    chaotic; without it a 200-mesh-period record classifies nothing); an existing store
    in ``output`` is resumed (nothing recomputed when the configuration is unchanged).
    A store of another sweep raises :class:`gearrotor.StoreMismatchError` (`run` keeps
    it aside and calls again).
    """
    return _run(config_path, [speed_axis(speeds, option="--bifurcation-speeds")],
                **MAIN_JOB_OPTIONS, torque=None, viscosity=None, continuation="up",
                output=str(output), as_json=not progress, resume=True, serial=True,
                emit=False)

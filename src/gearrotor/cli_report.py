"""The `gearrotor reproduce` command: the paper reproduced as one self-contained report.

Registered on :data:`gearrotor.cli_common.main` when this module is imported.  Runs (or
resumes) every analysis of :mod:`gearrotor.report` and writes ``DIR/report.html``
(figures inline), ``DIR/report.md`` (figures in ``DIR/figures``) and, with
``--validation-md FILE``, the Sect. 4 part of FILE between its ``sect4`` markers.
Bad options exit with code 2 before anything is written; a command that fails
exits with code 1.
"""

from __future__ import annotations

import shlex
import sys
from pathlib import Path

import click

from gearrotor.api import InputError, reproduce_presets
from gearrotor.cli_common import (
    UsageError,
    _emit,
    _load,
    command,
)
from gearrotor.cli_input import Number, check_output

__all__ = ["reproduce"]


def _check_grid(text: str, option: str, *, at_least: int = 1) -> None:
    from gearrotor.cli_common import parse_speed_grid

    grid = parse_speed_grid(text, option=option)
    if grid[0] <= 0:
        raise UsageError(f"{option} must start above 0 rpm, got {text!r}", key=option,
                         value=text)
    if len(grid) < at_least:
        raise UsageError(f"{option} needs N >= {at_least} speeds for the sensitivity (Fig. 14: "
                         f"Q is a speed range), got {text!r}; give more speeds or leave fig14 "
                         "out with --only", key=option, value=text)


@command()
@click.option("-o", "--output", "output", type=click.Path(file_okay=False), required=True,
              help="Directory for report.html, report.md, the figures and the data.")
@click.option("--quick", is_flag=True,
              help="Coarser grids (measured wall times: docs/reproduce.md).")
@click.option("--diagram-speeds", default=None,
              help="START:STOP:N rpm of the bifurcation diagrams "
                   "(default: 1000:20000:96, --quick 1000:20000:16).")
@click.option("--map-speeds", default=None,
              help="START:STOP:N rpm of the critical maps and the sensitivity "
                   "(default: 1000:20000:20, --quick 1000:20000:5).")
@click.option("--friction-speeds", default=None,
              help="START:STOP:N rpm of the friction comparison "
                   "(default: 1000:20000:20, --quick 1000:20000:11).")
@click.option("--workers", type=Number(low=1, high=1024, integer=True), default=None,
              help="Workers of the one local Dask cluster every sweep runs on, the sweeps "
                   "at once (default: one per core).")
@click.option("--serial", is_flag=True,
              help="No cluster: the steps one after the other in this process, with "
                   "progress bars (default: off).")
@click.option("--dpi", type=Number(low=50, high=600, integer=True), default=150, show_default=True,
              help="Resolution of the report's PNG figures (50-600).")
@click.option("--svg", is_flag=True,
              help="Also write each figure of the report as DIR/figures/NAME.svg (default: "
                   "PNG only).")
@click.option("--validation-md", "validation_md", type=click.Path(dir_okay=False),
              default=None, help="Replace the part of this Markdown file between the "
                                 "'sect4' markers with the report's table (default: none, "
                                 "no file changed).")
@click.option("--only", default=None, metavar="SECTIONS",
              help="Comma-separated sections to compute (fig2, fig4-fig14, friction); the "
                   "others are reported 'not computed' (default: all).")
def reproduce(config: str, output: str, quick: bool, diagram_speeds: str | None,
              map_speeds: str | None, friction_speeds: str | None, workers: int | None,
              serial: bool, dpi: int, svg: bool, validation_md: str | None,
              only: str | None, as_json: bool) -> None:
    """Every figure of the paper the model can make, beside the paper's statement and a verdict.

    Runs the mesh (Fig. 2), Bode (Fig. 4b), influence signs (Fig. 5), bifurcation
    (Figs. 6-9, 11-12), critical maps (Figs. 10, 13), sensitivity (Fig. 14) and
    friction comparison analyses into DIR/data (resumed when run again) and writes
    DIR/report.html and DIR/report.md.
    """
    preset = reproduce_presets()["quick" if quick else "full"]
    grids = {"diagram_speeds": diagram_speeds or preset["diagram_speeds"],
             "map_speeds": map_speeds or preset["map_speeds"],
             "friction_speeds": friction_speeds or preset["friction_speeds"]}
    with_sensitivity = only is None or "fig14" in [x.strip().lower() for x in only.split(",")]
    for name, text in grids.items():
        _check_grid(text, "--" + name.replace("_", "-"),
                    at_least=2 if name == "map_speeds" and with_sensitivity else 1)
    if serial and workers is not None:
        raise UsageError("--serial and --workers exclude each other: give one of them",
                         key="--serial", value=workers)
    if validation_md is not None:
        doc = Path(validation_md)
        if not doc.is_file():
            raise UsageError(f"--validation-md must be an existing Markdown file, got "
                             f"{validation_md!r}", key="--validation-md",
                             value=validation_md)
    out = check_output(output)
    model = _load(config)  # a bad configuration stops here, before anything is written
    command = "gearrotor " + " ".join(shlex.quote(a) for a in sys.argv[1:]) \
        if Path(sys.argv[0]).name in ("gearrotor", "__main__.py") else \
        "gearrotor reproduce " + shlex.quote(config) + " -o " + shlex.quote(output)
    show = sys.stderr.isatty() and not as_json  # no bar on a pipe, nor under --json
    try:
        summary = model.reproduce(out, quick=quick, workers=workers,
                                  serial=serial, dpi=dpi, svg=svg, command=command,
                                  progress=None if as_json else (
                                      lambda line: click.echo(line, err=True)),
                                  show_command_progress=show, validation_md=validation_md,
                                  only=only, **grids).summary
    except InputError as exc:  # the API's names of the options: only, dpi
        if exc.key not in ("only", "dpi"):
            raise
        raise UsageError(f"--{exc}", key=f"--{exc.key}",
                         value=only if exc.key == "only" else str(dpi)) from None
    counts = summary["counts"]
    lines = [f"{counts['agrees']} agree, {counts['disagrees']} disagree, "
             f"{counts['not comparable']} not comparable ({summary['wall_time_s']:.0f} s, "
             f"{summary['points_computed']} sweep points computed)"]
    lines += [f"  {figure:14s} {verdict}" for figure, verdict in
              summary["section_verdicts"].items()]
    lines.append(f"report: {summary['report_html']}, {summary['report_md']}")
    _emit(summary, as_json, lines)

"""Run every analysis the report needs through the model's API, and collect the results.

:func:`run_analyses` runs the steps of :mod:`gearrotor.report.steps` (the mesh, the
Bode diagram, the Fig. 5 signs, three bifurcation diagrams, two critical maps, the
sensitivity and two friction comparisons), each sweep into its own directory under
``DIR/data/<preset>/`` (resumed: a second run only reads the complete stores), and
writes the figures the report shows into ``DIR/figures`` (:mod:`gearrotor.report.figures`:
only those whose data changed).

Without a cluster the steps run one after the other in this process.  With one (the
local cluster the report starts when a sweep has points to compute; a sweep whose
stores are complete only reads them, here) the sweep steps run at once, each in a
thread of this process that submits its points to the cluster, so that both cores stay
busy even while a single continuation chain (a bifurcation diagram) runs; the steps
without sweeps run before them in this thread, and the figures are drawn here when the
sweeps have ended.  The points are the same bits either way
(:mod:`gearrotor.parallel.executor`).

It returns plain data (:class:`AnalysisResults`) that :mod:`gearrotor.report.sections`
turns into verdicts; nothing here judges.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from gearrotor.report.figures import write_figures
from gearrotor.report.steps import STEPS, StepContext, StepOutput

__all__ = [
    "PRESETS",
    "SECTION_STEPS",
    "AnalysisResults",
    "ReproduceError",
    "ReproduceOptions",
    "run_analyses",
    "steps_of",
]


class ReproduceError(RuntimeError):
    """A step of the report failed; the message names it and says what failed."""


@dataclass(frozen=True)
class ReproduceOptions:
    """The grids and the executor of one report.

    ``diagram_speeds`` (bifurcation diagrams), ``map_speeds`` (critical maps,
    sensitivity) and ``friction_speeds`` (friction comparison) are ``START:STOP:N`` in
    rpm; ``variations`` the rates of the sensitivity; ``workers`` the workers of the one
    local Dask cluster every sweep of the report runs on (None: one per core), or
    ``serial`` to run the steps one after the other in this process; ``only`` the
    sections to compute (names of :data:`SECTION_STEPS`; None: all), the others
    reported "not computed"; ``dpi`` the resolution of the report's PNG figures and
    ``svg`` whether an SVG is written beside each.
    """

    preset: Literal["quick", "full"] = "full"
    diagram_speeds: str = "1000:20000:96"
    map_speeds: str = "1000:20000:20"
    friction_speeds: str = "1000:20000:20"
    variations: str = "0.2,0.4"
    viscosity_range_cP: str = "5:100"
    torque_range_N_m: str = "250:10000"
    workers: int | None = None
    serial: bool = False
    only: tuple[str, ...] | None = None
    dpi: int = 150
    svg: bool = False

    def __post_init__(self) -> None:
        if self.preset not in PRESET_NAMES:
            raise ValueError(f"preset must be one of {PRESET_NAMES}, got {self.preset!r}")
        if self.only is not None:
            steps_of(self.only)
        if self.workers is not None and self.workers < 1:
            raise ValueError(f"workers must be >= 1, got {self.workers!r} (--workers)")
        if self.serial and self.workers is not None:
            raise ValueError("serial and workers exclude each other: give --serial or "
                             "--workers N")
        if not MIN_DPI <= self.dpi <= MAX_DPI:
            raise ValueError(f"dpi must be in {MIN_DPI}..{MAX_DPI} dots per inch, got {self.dpi!r}")


PRESET_NAMES = ("quick", "full")
MIN_DPI, MAX_DPI = 50, 600

#: The grids of ``--quick`` and of the full report.
PRESETS: dict[str, dict[str, str]] = {
    "quick": {"diagram_speeds": "1000:20000:16", "map_speeds": "1000:20000:5",
              "friction_speeds": "1000:20000:11", "variations": "0.4"},
    "full": {"diagram_speeds": "1000:20000:96", "map_speeds": "1000:20000:20",
             "friction_speeds": "1000:20000:20", "variations": "0.2,0.4"},
}

#: The analyses each section needs (a section name of ``--only`` -> the steps it runs):
#: Figs. 7, 9 and 12 read the stores of Figs. 6, 8 and 11, which compare with Fig. 6.
SECTION_STEPS: dict[str, tuple[str, ...]] = {
    "fig2": ("fig2",), "fig4": ("fig4",), "fig5": ("fig5",),
    "fig6": ("fig4", "bifurcation_base"), "fig7": ("fig4", "bifurcation_base"),
    "fig8": ("bifurcation_base", "bifurcation_viscosity_60"),
    "fig9": ("bifurcation_base", "bifurcation_viscosity_60"),
    "fig10": ("critical_viscosity",), "fig11": ("bifurcation_base", "bifurcation_torque_2500"),
    "fig12": ("bifurcation_base", "bifurcation_torque_2500"), "fig13": ("critical_torque",),
    "fig14": ("sensitivity",),
    "friction": ("compare_friction_continuous", "compare_friction_paper"),
}


def steps_of(sections: tuple[str, ...] | None) -> set[str]:
    """The steps that the named sections need (all steps for None).

    >>> sorted(steps_of(("fig2", "fig8")))
    ['bifurcation_base', 'bifurcation_viscosity_60', 'fig2']
    """
    if sections is None:
        return {step for steps in SECTION_STEPS.values() for step in steps}
    unknown = [name for name in sections if name not in SECTION_STEPS]
    if unknown or not sections:
        raise ValueError(f"sections must be among {', '.join(SECTION_STEPS)}, got "
                         f"{', '.join(sections) or 'none'}")
    return {step for name in sections for step in SECTION_STEPS[name]}


@dataclass
class AnalysisResults:
    """What the steps produced: numbers per analysis, figures, calls and timings.

    ``figures``: report figure key -> its PNG in ``DIR/figures``; ``commands``: per API
    call its equivalent command line, wall time [s] and the sweep points it computed (0
    when it only read complete stores); ``steps``: per step its key, label, start and
    wall time [s] (from the start of the analyses; with a cluster the sweep steps run at
    once, so their times overlap), the sweep points it computed, the figures it drew and
    the time that took [s].
    """

    data: dict[str, Any] = field(default_factory=dict)
    figures: dict[str, Path] = field(default_factory=dict)
    commands: list[dict[str, Any]] = field(default_factory=list)
    steps: list[dict[str, Any]] = field(default_factory=list)


def _timed(step: Callable[[StepContext], StepOutput], ctx: StepContext, key: str, label: str,
           clock: float) -> tuple[StepOutput, dict[str, Any]]:
    """Run one step; its output and its timing record (times from ``clock``)."""
    started = time.perf_counter()
    try:
        output = step(ctx)
    except (RuntimeError, ValueError) as err:  # a failed point, run or store of the step
        raise ReproduceError(f"{label}: {type(err).__name__}: {err} (the finished sweep points "
                             f"stay in {ctx.data_dir}: run the command again to resume)"
                             ) from err
    finished = time.perf_counter()
    return output, {"key": key, "step": label, "started_s": started - clock,
                    "wall_time_s": finished - started,
                    "points_computed": sum(c["points_computed"] for c in output.calls)}


def run_analyses(model, directory: str | Path, options: ReproduceOptions, *,
                 cluster: Callable[[], str] | None = None,
                 progress: Callable[[str], None] | None = None,
                 show_progress: bool = False) -> AnalysisResults:
    """Run (or resume) every analysis of the report into ``directory/data/<preset>``.

    Parameters
    ----------
    model : gearrotor.Model
        The model of the configuration file (its public methods run the analyses).
    directory : str or Path
        The report directory: the stores go to ``data/<preset>``, the figures to
        ``figures``.
    options : ReproduceOptions
        Grids, sections, figure resolution.
    cluster : callable, optional
        Returns the address of the Dask scheduler every sweep with points to compute runs
        on (started on the first call); the sweep steps then run at once.  None: the
        steps one after the other, every sweep in this process.
    progress : callable, optional
        Called with one line when each step starts and ends (the CLI prints it on stderr).
    show_progress : bool, optional
        Let the sweeps draw their progress bars on stderr (serial only: steps that run
        at once would draw over each other).

    Returns
    -------
    AnalysisResults
    """
    clock = time.perf_counter()
    out = Path(directory)
    data_dir = out / "data" / options.preset
    data_dir.mkdir(parents=True, exist_ok=True)
    say = progress or (lambda _line: None)
    ctx = StepContext(model, data_dir, options, cluster=cluster,
                      progress=show_progress and cluster is None, say=say)
    wanted = steps_of(options.only)
    steps = [(key, label, step, sweeps) for key, label, step, sweeps in STEPS if key in wanted]
    results = AnalysisResults()
    index = {key: i for i, (key, *_) in enumerate(steps, 1)}
    records: dict[str, dict[str, Any]] = {}
    calls: dict[str, list[dict[str, Any]]] = {}

    def ended(record: dict[str, Any]) -> None:
        say(f"[{index[record['key']]}/{len(steps)}] {record['step']}: "
            f"{record['wall_time_s']:.1f} s, {record['points_computed']} sweep points computed")

    def finish(output: StepOutput, record: dict[str, Any]) -> None:
        results.data.update(output.data)
        calls[record["key"]] = output.calls
        pngs, drawn, seconds = write_figures(output.figures, out / "figures",
                                             dpi=options.dpi, svg=options.svg)
        results.figures.update(pngs)
        record |= {"figures_drawn": drawn, "figures_s": seconds}
        records[record["key"]] = record
        if drawn:
            say(f"  figures of {record['key']}: {', '.join(drawn)} drawn in {seconds:.1f} s")

    def start(key: str, label: str) -> None:
        say(f"[{index[key]}/{len(steps)}] {label} ...")

    if cluster is None:
        for key, label, step, _ in steps:
            start(key, label)
            output, record = _timed(step, ctx, key, label, clock)
            ended(record)
            finish(output, record)
    else:
        _run_at_once(steps, ctx, clock, start, ended, finish)
    results.steps = [records[key] for key, *_ in steps]
    results.commands = [c for key, *_ in steps for c in calls[key]]
    return results


#: The order in which the sweep steps start on a cluster: the longest continuation chains
#: first (a diagram is one chain of all its speeds, a friction comparison two chains one
#: after the other), the steps of many short chains or independent points after them, to
#: fill the workers while the long chains run.  Points submitted first run first (Dask
#: orders ready tasks by submission), so a chain started last would finish last, alone.
AT_ONCE_ORDER = ("bifurcation_base", "bifurcation_viscosity_60", "bifurcation_torque_2500",
                 "compare_friction_continuous", "compare_friction_paper", "sensitivity",
                 "critical_viscosity", "critical_torque")


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _run_at_once(steps, ctx: StepContext, clock: float, start, ended, finish) -> None:
    """The steps without sweeps here first, then the sweep steps in threads (their points on
    the cluster), at most one more at a time than there are workers, in the order of
    :data:`AT_ONCE_ORDER`, and ``finish`` (the figures) here when they have all ended:
    drawn while the threads' Dask clients run, a figure took about four times as long
    (they share this process's interpreter lock).  A failure stops waiting for the
    others."""
    outputs = {}
    for key, label, step, sweeps in steps:
        if not sweeps:
            start(key, label)
            outputs[key] = _timed(step, ctx, key, label, clock)
            ended(outputs[key][1])

    def run(key, label, step):
        start(key, label)
        return _timed(step, ctx, key, label, clock)

    sweeps = sorted((s for s in steps if s[3]), key=lambda s: AT_ONCE_ORDER.index(s[0]))
    pool = ThreadPoolExecutor(max_workers=(ctx.options.workers or _cores()) + 1,
                              thread_name_prefix="gearrotor-report")
    try:
        pending = [pool.submit(run, key, label, step) for key, label, step, _ in sweeps]
        for future in as_completed(pending):
            output, record = future.result()
            outputs[record["key"]] = output, record
            ended(record)
    finally:
        pool.shutdown(wait=False, cancel_futures=True)
    for key, *_ in steps:
        finish(*outputs[key])

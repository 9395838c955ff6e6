"""The paper reproduced as one report: `gearrotor reproduce CONFIG -o DIR [--quick]`.

- :mod:`~gearrotor.report.steps` holds the analyses, each a call of the model's API;
- :mod:`~gearrotor.report.runner` runs (or resumes) them, in order or at once on a cluster;
- :mod:`~gearrotor.report.figures` writes the figures the report shows (only those whose
  data changed);
- :mod:`~gearrotor.report.influence` measures the signs of the paper's Fig. 5;
- :mod:`~gearrotor.report.verdicts` holds the verdict rules (pure functions);
- :mod:`~gearrotor.report.sections` states each claim and applies the rules;
- :mod:`~gearrotor.report.render` renders the Jinja2 templates (package data).

:func:`write_report` ties them together.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import Any

__all__ = ["write_report"]


def write_report(model, directory: str | Path, options, *, command: str,
                 cluster: Callable[[], str] | None = None,
                 progress: Callable[[str], None] | None = None,
                 show_progress: bool = False,
                 validation_md: str | Path | None = None) -> dict[str, Any]:
    """Run the analyses, then write ``DIR/report.html`` and ``DIR/report.md``.

    Parameters
    ----------
    model : gearrotor.Model
        The model of the configuration file, as read (no overrides).
    directory : str or Path
        Output directory (created); the analyses' stores go to ``DIR/data/<preset>``,
        the figures (embedded in report.html, linked from report.md) to ``DIR/figures``.
    options : ReproduceOptions
        Grids, sections, figure resolution.
    command : str
        The command line, for the provenance.
    cluster : callable, optional
        Returns the address of the Dask scheduler the sweeps run on, starting it on the
        first call (:func:`gearrotor.report.runner.run_analyses`); None: in this process.
    progress : callable, optional
        Receives one line when each step starts and ends.
    show_progress : bool, optional
        Let the sweeps draw their progress bars on stderr (serial only).
    validation_md : str or Path, optional
        A Markdown file whose ``sect4`` part is replaced by the report's table.

    Returns
    -------
    dict
        ``verdicts`` (figure, statement, verdict), ``section_verdicts``, ``counts``,
        ``wall_time_s``, ``steps`` (per step: key, label, start and wall time, sweep
        points computed, figures drawn and their time), ``commands`` (the equivalent
        command line of each call, its wall time and sweep points), ``points_computed``
        (their sum: 0 when every store was complete and only read), ``figures_drawn``
        (0 when every figure's data was unchanged), the load average at the start and
        the end, and the paths written.
    """
    from gearrotor.report.render import (
        provenance,
        render_html,
        render_markdown,
        render_validation,
        replace_between_markers,
    )
    from gearrotor.report.runner import run_analyses
    from gearrotor.report.sections import build_sections, verdict_counts
    from gearrotor.report.tables import sect4_tables

    started = time.perf_counter()
    load_before = os.getloadavg()
    # the configuration text, version and commit as they are when the analyses start
    prov = provenance(model.source, command=command, wall_time_s=0.0, options=asdict(options),
                      load_before=load_before)
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    results = run_analyses(model, out, options, cluster=cluster, progress=progress,
                           show_progress=show_progress)
    sections = build_sections(results.data)
    tables = sect4_tables(results.data)
    pngs = results.figures
    relative = {key: f"figures/{path.name}" for key, path in pngs.items()}
    prov["wall_time_s"] = time.perf_counter() - started
    prov["load_after"] = list(os.getloadavg())
    prov["commands"] = results.commands
    prov["steps"] = results.steps
    html_path, md_path = out / "report.html", out / "report.md"
    html_path.write_text(render_html(sections, prov, pngs, tables))
    md_path.write_text(render_markdown(sections, prov, relative, tables))
    written = {"report_html": str(html_path), "report_md": str(md_path)}
    if validation_md is not None:
        doc = Path(validation_md)
        doc.write_text(replace_between_markers(doc.read_text(),
                                               render_validation(sections, prov, tables)))
        written["validation_md"] = str(doc)
    return {
        "verdicts": [{"figure": s.figure, "section": s.key, "statement": c.claim,
                      "verdict": c.verdict} for s in sections for c in s.checks],
        "section_verdicts": {s.figure: s.verdict for s in sections},
        "counts": verdict_counts(sections),
        "wall_time_s": prov["wall_time_s"],
        "steps": results.steps,
        "commands": results.commands,
        "points_computed": sum(c["points_computed"] for c in results.commands),
        "figures_drawn": sum(len(s["figures_drawn"]) for s in results.steps),
        "load_average": {"start": prov["load_before"], "end": prov["load_after"]},
        **written,
    }

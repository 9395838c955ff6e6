"""The tables of the paper's Sect. 4 on the model: the numbers behind the verdicts, per analysis.

:func:`sect4_tables` formats the plain results of
:func:`gearrotor.report.runner.run_analyses` into :class:`Table` rows of text: the
bifurcation diagrams with their chaos indicators (classes, the rule that decided each
point, λ with its standard error, λ·T_c, convergence, contact fraction) and mesh
quantities, the critical maps (outcomes and the side of the boundary where the runs
found chaos), the sensitivity and the friction comparison.  The report and the
docs/validation.md part print them; nothing here judges.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from gearrotor.report.formatting import class_counts, g, intervals, tally, value_range
from gearrotor.report.steps import DIAGRAM_CASES

__all__ = ["Table", "sect4_tables"]


@dataclass(frozen=True)
class Table:
    """A titled table of text cells; ``note`` is one sentence under it (may be empty)."""

    key: str
    title: str
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    note: str = ""


def _pm(values: Sequence[float | None], errors: Sequence[float | None], pick) -> str:
    rows = [(x, e) for x, e in zip(values, errors, strict=False) if x is not None]
    if not rows:
        return "-"
    x, e = pick(rows)
    return f"{g(x)} ± {g(e, 2)}"


def _computed(data: Mapping[str, Any], prefix: str, cases) -> list[tuple[str, Any]]:
    """(label, results) of each case ``(suffix, label, ...)`` whose analysis
    ``<prefix><suffix>`` ran (is in ``data``), in the order of ``cases``."""
    return [(label, data[prefix + suffix]) for suffix, label, *_ in cases
            if data.get(prefix + suffix) is not None]


def _diagrams(data: Mapping[str, Any]) -> Table | None:
    rows = []
    for label, s in _computed(data, "bifurcation_", DIAGRAM_CASES):
        lyap = s.get("lyapunov_exponent", [])
        error = s.get("lyapunov_standard_error", [])
        converged = [c for c in s.get("lyapunov_converged", []) if c is not None]
        fraction = [x for x in s.get("contact_fraction", []) if x is not None]
        rows.append((
            label, class_counts(s), tally(s.get("reasons", [])), intervals(s),
            f"{_pm(lyap, error, min)} … {_pm(lyap, error, max)}",
            value_range(s.get("lyapunov_per_common_period", [])),
            f"{sum(converged)} of {len(converged)}" if converged else "-",
            f"{min(fraction):.3f}" if fraction else "-",
            value_range(s.get("film_thickness_min", []), 1e6),
            value_range(s.get("friction_coefficient_mean", []), digits=2),
            value_range(s.get("flash_temperature_max", []))))
    if not rows:
        return None
    return Table("diagrams", "Bifurcation diagrams (Figs. 6, 8, 11) and mesh quantities "
                 "(Figs. 7, 9, 12)",
                 ("case", "classes", "decided by (reason)", "chaotic speeds [rpm]",
                  "λ ± SE [1/s] (lowest … highest)", "λ·T_c", "λ converged",
                  "contact fraction (min)", "h_min [µm]", "μ mean", "ΔT_fl max [K]"),
                 tuple(rows), "λ is the largest Lyapunov exponent run to its standard error "
                 "SE (docs/numerics.md §10); the reason is the rule of the decision procedure "
                 "that gave the class (§11).")


def _maps(data: Mapping[str, Any]) -> Table | None:
    rows = []
    for label, d in _computed(data, "critical_", (("viscosity", "critical viscosity"),
                                                  ("torque", "critical torque"))):
        rows.append((label, f"{g(d['range'][0])} - {g(d['range'][1])} {d['unit']}",
                     ", ".join(f"{k} {n}" for k, n in d["status_counts"].items() if n),
                     tally(d.get("chaotic_side", [])) if d.get("chaotic_side") else "-",
                     value_range(d["critical"]), str(d["runs"])))
    if not rows:
        return None
    return Table("maps", "Critical viscosity (Fig. 10) and critical torque (Fig. 13)",
                 ("map", "range searched", "outcomes per speed", "side of the chaos",
                  "critical values", "runs"), tuple(rows))


def _sensitivity(data: Mapping[str, Any]) -> Table | None:
    d = data.get("sensitivity")
    if d is None:
        return None
    rows = []
    for name, entry in d["parameters"].items():
        rows.append((name, ", ".join(g(x, 4) for x in entry["values"]) + f" {entry['unit']}",
                     ", ".join(g(q) for q in entry["chaotic_range_rpm"]),
                     ", ".join(g(None if q is None else abs(q))
                               for q in entry["chaotic_range_rate"])))
    base = d["base_chaotic_range_rpm"]
    note = ("No chaotic speed at the base parameters: Q = 0, so the variation rate |ΔQ/Q| is "
            "undefined." if not any(base.values()) else "")
    return Table("sensitivity", "Sensitivity (Fig. 14)",
                 ("parameter", "values", "Q [rpm]", "|ΔQ/Q|"), tuple(rows), note)


def _friction(data: Mapping[str, Any]) -> Table | None:
    rows = []
    for label, d in _computed(data, "compare_friction_", (("continuous", "continuous"),
                                                          ("paper", "paper (Eq. 14)"))):
        for kind in ("lubrication", "constant"):
            e = d[kind]
            flash = np.array([np.nan if x is None else x for x in e["flash_temperature_max"]])
            if np.isfinite(flash).any():
                top = int(np.nanargmax(flash))
                text = (f"{g(flash[0])}, {g(flash[top])} at {e['speeds_rpm'][top]:.0f} rpm, "
                        f"{g(flash[-1])}")
            else:
                text = "-"
            rows.append((label, kind, value_range(e["friction_coefficient_mean"], digits=2),
                         text))
    if not rows:
        return None
    return Table("friction", "Flash temperature with computed and constant friction (the "
                 "central claim)", ("load sharing", "friction", "μ mean",
                                    "ΔT_fl max [K] (first, peak, last speed)"), tuple(rows))


def sect4_tables(data: Mapping[str, Any]) -> list[Table]:
    """The Sect. 4 tables of the analyses that ran, in the paper's order.

    Parameters
    ----------
    data : mapping
        ``AnalysisResults.data`` of :func:`gearrotor.report.runner.run_analyses`.

    Returns
    -------
    list of Table
        Diagrams, maps, sensitivity, friction comparison; a table whose analyses did not
        run is left out.
    """
    tables = (_diagrams(data), _maps(data), _sensitivity(data), _friction(data))
    return [t for t in tables if t is not None]

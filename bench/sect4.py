"""The paper's Sect. 4 on the example, each analysis by its command; docs/validation.md's table.

    python bench/sect4.py [--out out/sect4] [--speeds 1000:20000:96] [--workers 2] [--write]

Runs, each into its own directory under ``--out`` (resumable: a rerun only computes
what is missing):

1. ``gearrotor bifurcation`` at 5000 N m / 30 cP, at 60 cP and at 2500 N m (Figs. 6-9,
   11-12), with the largest Lyapunov exponent;
2. ``gearrotor critical-viscosity`` over 5-100 cP (Fig. 10);
3. ``gearrotor critical-torque`` over 5 %-200 % of the rated torque (Fig. 13);
4. ``gearrotor sensitivity`` with variation rates 0.2 and 0.4 (Fig. 14);
5. ``gearrotor compare-friction`` with the continuous and the paper's piecewise load
   sharing (the paper's central claim), the latter on a configuration written next to
   the results with ``tribology.load_sharing = "paper"``.

Prints one Markdown section; ``--write`` replaces the part of docs/validation.md between
the ``sect4`` markers with it.  About 15 minutes on this 2-core machine.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "caes_expander.toml"
DOC = ROOT / "docs" / "validation.md"
BEGIN, END = "<!-- sect4:begin -->", "<!-- sect4:end -->"


def gearrotor(*args: str) -> dict:
    """Run one command with --json --resume and return its summary."""
    command = [sys.executable, "-m", "gearrotor", *args, "--json", "--resume"]
    print("$ gearrotor " + " ".join(args), file=sys.stderr, flush=True)
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        sys.exit(f"command failed ({done.returncode}): {' '.join(args)}\n{done.stderr[-2000:]}")
    return json.loads(done.stdout)


def compute_time(store: str) -> float:
    """Wall time of all runs that computed points of a store (resumed runs add nothing)."""
    from gearrotor.io.store import run_history

    return sum(entry.get("elapsed_s", 0.0) for entry in run_history(store)
               if entry.get("points_computed", 0) > 0)


def paper_load_sharing_config(out: Path) -> Path:
    from gearrotor.io.config import config_to_toml_text, load_config, override

    config = override(load_config(EXAMPLE), {"tribology.load_sharing": "paper"})
    path = out / "caes_expander_paper_load_sharing.toml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(config_to_toml_text(config))
    return path


def _intervals(summary: dict) -> str:
    spans = [f"{iv['start']:.0f}-{iv['stop']:.0f}" for iv in summary["chaotic_intervals"]]
    return ", ".join(spans) if spans else "none"


def _counts(counts: dict) -> str:
    return ", ".join(f"{k} {v}" for k, v in counts.items() if v) or "-"


def _range(values) -> str:
    finite = [v for v in values if v is not None and math.isfinite(v)]
    return f"{min(finite):.4g} - {max(finite):.4g}" if finite else "-"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "out" / "sect4"))
    parser.add_argument("--speeds", default="1000:20000:96")
    parser.add_argument("--map-speeds", default="1000:20000:20")
    parser.add_argument("--workers", default="2")
    parser.add_argument("--write", action="store_true")
    args = parser.parse_args()
    out = Path(args.out)
    run = ["--workers", args.workers]
    started = time.perf_counter()
    lines = [BEGIN, "## The paper's Sect. 4 on the example", "",
             f"Produced by `python bench/sect4.py --write` (speeds {args.speeds} rpm for the "
             f"diagrams, {args.map_speeds} for the maps; 300 transient + 200 recorded mesh "
             "periods, 64 steps per mesh period, full mesh physics, largest Lyapunov "
             "exponent on; figures in `out/sect4/`).", ""]

    lines += ["### Bifurcation diagrams (Figs. 6, 8, 11) and mesh quantities (Figs. 7, 9, 12)",
              "", "| case | classes | chaotic speeds [rpm] | contact fraction (min) | "
              "h_min [µm] | μ mean | ΔT_fl max [K] |", "|---|---|---|---|---|---|---|"]
    from gearrotor.io.store import open_sweep

    for name, extra in (("5000 N m, 30 cP", []), ("5000 N m, 60 cP", ["--viscosity", "60"]),
                        ("2500 N m, 30 cP", ["--torque", "2500"])):
        tag = name.replace(" ", "").replace(",", "_")
        summary = gearrotor("bifurcation", str(EXAMPLE), "--speeds", args.speeds, "--lyapunov",
                            *extra, "-o", str(out / f"bifurcation_{tag}"), *run)
        ds = open_sweep(summary["store"]).load()
        film = ds["film_thickness_min"].values * 1e6
        lines.append(
            f"| {name} | {_counts(summary['counts'])} | {_intervals(summary)} | "
            f"{float(ds['contact_fraction'].min()):.3f} | {film.min():.2f} - {film.max():.2f} | "
            f"{float(ds['friction_coefficient_mean'].min()):.3f} - "
            f"{float(ds['friction_coefficient_mean'].max()):.3f} | "
            f"{float(ds['flash_temperature_max'].min()):.0f} - "
            f"{float(ds['flash_temperature_max'].max()):.0f} |")

    viscosity = gearrotor("critical-viscosity", str(EXAMPLE), "--speeds", args.map_speeds,
                          "--viscosity-range", "5:100", "-o", str(out / "critical_viscosity"),
                          *run)
    torque = gearrotor("critical-torque", str(EXAMPLE), "--speeds", args.map_speeds,
                       "--torque-range", "250:10000", "--rated-torque", "5000",
                       "-o", str(out / "critical_torque"), *run)
    lines += ["", "### Critical viscosity (Fig. 10) and critical torque (Fig. 13)", "",
              "| map | range searched | outcomes per speed | critical values | runs | wall [s] |",
              "|---|---|---|---|---|---|"]
    for label, s, unit in (("critical viscosity", viscosity, "cP"),
                           ("critical torque / rated", torque, "× rated")):
        lines.append(f"| {label} | {s['range'][0]:.4g} - {s['range'][1]:.4g} {unit} | "
                     f"{_counts(s['status_counts'])} | {_range(s['critical'])} | {s['runs']} | "
                     f"{compute_time(s['store']):.0f} |")

    sens = gearrotor("sensitivity", str(EXAMPLE), "--speeds", args.map_speeds,
                     "--variations", "0.2,0.4", "-o", str(out / "sensitivity"), *run)
    lines += ["", "### Sensitivity (Fig. 14)", "", "| parameter | values | Q [rpm] | \\|ΔQ/Q\\| |",
              "|---|---|---|---|"]
    for name, entry in sens["parameters"].items():
        rates = ["-" if r is None else f"{r:.2f}" for r in entry["chaotic_range_rate"]]
        values = ", ".join(f"{v:.4g}" for v in entry["values"])
        ranges = ", ".join(f"{q:.0f}" for q in entry["chaotic_range_rpm"])
        lines.append(f"| {name} | {values} {entry['unit']} | {ranges} | {', '.join(rates)} |")
    if "note" in sens:
        lines += ["", sens["note"][0].upper() + sens["note"][1:] + "."]

    lines += ["", "### Flash temperature with computed and constant friction (the central claim)",
              "", "| load sharing | friction | μ mean | ΔT_fl max [K] (first, peak, last speed) |",
              "|---|---|---|---|"]
    for sharing, config in (("continuous", EXAMPLE), ("paper (Eq. 14)",
                                                      paper_load_sharing_config(out))):
        tag = "continuous" if sharing == "continuous" else "paper"
        s = gearrotor("compare-friction", str(config), "--speeds", args.map_speeds,
                      "-o", str(out / f"compare_friction_{tag}"), *run)
        for kind in ("lubrication", "constant"):
            flash = s[kind]["flash_temperature_max_K"]
            mu = s[kind]["friction_coefficient_mean"]
            peak = max(range(len(flash)), key=flash.__getitem__)
            lines.append(f"| {sharing} | {kind} | {min(mu):.3f} - {max(mu):.3f} | "
                         f"{flash[0]:.0f}, {flash[peak]:.0f} at {s['speeds_rpm'][peak]:.0f} rpm, "
                         f"{flash[-1]:.0f} |")
    lines += ["", f"Wall time of this invocation {time.perf_counter() - started:.0f} s with "
              f"{args.workers} workers "
              "(stores already complete are only read).", END]
    text = "\n".join(lines)
    print(text)
    if args.write:
        doc = DOC.read_text()
        if BEGIN in doc:
            head, rest = doc.split(BEGIN, 1)
            doc = head + text + rest.split(END, 1)[1]
        else:
            doc = doc.rstrip("\n") + "\n\n" + text + "\n"
        DOC.write_text(doc)


if __name__ == "__main__":
    main()

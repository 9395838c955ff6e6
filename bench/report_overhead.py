"""The fixed cost per step of `gearrotor reproduce`, before and after it ran in one process.

Two ratios, each against a baseline run in this same process (docs/performance.md):

1. a step as its own command (``python -m gearrotor bode CONFIG --node 1 --json``: a new
   Python with NumPy, Numba, Dask and xarray, the configuration and the FE model) against
   the same call in this process (``model.bode(None, nodes=[1])``), the median of 3;
2. the figures of a bifurcation diagram (its diagram and response panels, 8 speeds) as
   the commands write them (PNG at 300 dpi and SVG) against the report's (PNG at 150
   dpi), the median of 3.

Run: ``.venv/bin/python bench/report_overhead.py`` (about a minute on an idle machine).
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "caes_expander.toml"


def _median_time(call, repeats: int = 3) -> float:
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        call()
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def main() -> None:
    import gearrotor as gr
    from gearrotor.plots.style import save_figure

    model = gr.load(EXAMPLE)
    model.bode(None, nodes=[1])  # the first call loads what the later ones reuse
    command = [sys.executable, "-m", "gearrotor", "bode", str(EXAMPLE), "--node", "1", "--json"]
    as_command = _median_time(lambda: subprocess.run(command, check=True, capture_output=True))
    in_process = _median_time(lambda: model.bode(None, nodes=[1]))
    print(f"bode step: as a command {as_command:.2f} s, in this process {in_process:.2f} s, "
          f"ratio {as_command / in_process:.1f}")

    figures = model.bifurcation("1000:20000:8", executor="serial").figures()
    with tempfile.TemporaryDirectory() as folder:
        def write(dpi, formats):
            for stem, fig in figures.items():
                save_figure(fig, Path(folder) / stem, dpi=dpi, formats=formats)

        commands = _median_time(lambda: write(None, ("png", "svg")))
        report = _median_time(lambda: write(150, ("png",)))
    print(f"figures of a diagram: 300 dpi PNG + SVG {commands:.2f} s, 150 dpi PNG "
          f"{report:.2f} s, ratio {commands / report:.1f}")


if __name__ == "__main__":
    main()

"""The operating-map commands: critical-viscosity, critical-torque, sensitivity.

Registered on :data:`gearrotor.cli_common.main` when this module is imported.

- ``critical-viscosity`` / ``critical-torque`` write ``DIR/critical.zarr`` (one
  bisection per speed, :mod:`gearrotor.analysis.critical`), ``DIR/critical_viscosity``
  or ``DIR/critical_torque`` (.png/.svg) and ``DIR/summary.json``.
- ``sensitivity`` writes one speed sweep per parameter value (``DIR/viscosity`` and
  ``DIR/torque``, each a store with its bifurcation figures), ``DIR/sensitivity``
  (.png/.svg, paper Fig. 14) and ``DIR/summary.json``.

Every command resumes with ``--resume``, runs on the local Dask cluster by default
(``--workers``, ``--scheduler``, ``--serial``), and exits with code 2 on bad input.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import click
import numpy as np

from gearrotor import api
from gearrotor.cli_common import (
    MAX_TORQUE_N_M,
    MIN_VISCOSITY_CP,
    TORQUE_N_M,
    UsageError,
    _emit,
    _load,
    _run_options,
    check_sweep_size,
    command,
    speed_axis,
    start_sweep,
    write_sweep,
)
from gearrotor.cli_input import Number, OutputDir, format_counts

__all__ = ["critical_torque", "critical_viscosity", "sensitivity"]

CRITICAL_STORE = "critical.zarr"


def parse_range(text: str, *, option: str, low_min: float = 0.0,
                high_max: float = math.inf, unit: str = "") -> tuple[float, float]:
    """``LO:HI`` with 0 < LO < HI, ``low_min <= LO`` and ``HI <= high_max``.

    >>> parse_range("10:100", option="--viscosity-range")
    (10.0, 100.0)
    """
    parts = text.split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        low, high = float(parts[0]), float(parts[1])
    except ValueError:
        raise UsageError(f"{option} must be LO:HI, e.g. 5:100, got {text!r}", key=option,
                         value=text) from None
    if not (np.isfinite(low) and np.isfinite(high) and 0 < low < high):
        raise UsageError(f"{option} needs finite 0 < LO < HI, got {text!r}", key=option,
                         value=text)
    if low < low_min or high > high_max:
        unit = f" {unit}" if unit else ""
        raise UsageError(f"{option} needs {low_min:g}{unit} <= LO and HI <= {high_max:g}{unit}, "
                         f"got {text!r}", key=option, value=text)
    return low, high


def _run_critical(config_path: str, speeds: str, method: str, bracket, *, display: str,
                  transient, record, steps_per_period, section, output, as_json,
                  scan_points: int, max_runs: int, **options) -> dict[str, Any]:
    """Run a critical map (``method`` of the model) into ``output``; print its summary."""
    if not 2 <= scan_points <= max_runs:
        raise UsageError(f"need 2 <= --scan <= --max-runs, got --scan {scan_points} and "
                         f"--max-runs {max_runs}: scan at least the two ends, and allow at "
                         f"least as many runs per speed as the scan makes",
                         key="--scan", value=scan_points)
    axis = speed_axis(speeds)
    model, run = start_sweep(config_path, output, options)
    check_sweep_size(f"the {axis.name} grid", str(len(axis.values)), len(axis.values), model,
                     steps_per_period=steps_per_period, transient=transient, record=record,
                     lyapunov=True)
    with OutputDir(output) as out:
        result = getattr(model, method)(
            axis, bracket, transient=transient, record=record,
            steps_per_period=steps_per_period, section=section, scan_points=scan_points,
            max_runs=max_runs, store=out / CRITICAL_STORE, progress=not as_json, **run,
            **options)
    summary = write_sweep(result, out)
    lines = [f"{summary['points_done']} of {summary['points']} speeds, {summary['runs']} runs: "
             + format_counts({k: v for k, v in summary["status_counts"].items() if v})]
    for rpm, value, state, side in zip(summary["speeds_rpm"], summary["critical"],
                                       summary["status"], summary["chaotic_side"],
                                       strict=True):
        text = f"{value:.4g} {display}" if value is not None and np.isfinite(value) else "-"
        lines.append(f"  {rpm:8.0f} rpm  {state or 'not done':15s} chaos {side or '-':9s} "
                     f"{text}")
    _emit(summary, as_json, lines + summary["figures"])
    return summary


_TOLERANCE = click.option("--tolerance", type=Number(low=0.0, high=1.0, low_open=True,
                                                    high_open=True),
                          default=0.05, show_default=True,
                          help="Relative width at which each class change is located.")
_SCAN = click.option("--scan", "scan_points", type=int, default=5, show_default=True,
                     help="Values of the first scan of the range per speed, ends included "
                          "(2: the ends only).")
_MAX_RUNS = click.option("--max-runs", "max_runs", type=int, default=24, show_default=True,
                         help="Runs per speed at most, scan included.")


@command("critical-viscosity")
@click.option("--speeds", required=True, help="START:STOP:N in rpm of rotor 1.")
@click.option("--viscosity-range", "viscosity_range", required=True,
              help="LO:HI in cP: the bracket searched at each speed.")
@_TOLERANCE
@_SCAN
@_MAX_RUNS
@_run_options(viscosity=False, lyapunov=False, continuation=False)
def critical_viscosity(config: str, speeds: str, viscosity_range: str, tolerance: float,
                       torque: float | None, **options) -> None:
    """Per speed, the viscosity where chaos ends (Fig. 10), its side found from the runs.

    At each speed (independent points, in parallel) a scan of the range in log(viscosity),
    then a bisection of every class change; each run estimates the largest Lyapunov
    exponent.  The paper expects chaos below the critical viscosity; the summary says
    per speed where it is (chaotic_side), and which speeds are undetermined or not
    monotone.
    """
    low, high = parse_range(viscosity_range, option="--viscosity-range",
                            low_min=MIN_VISCOSITY_CP, unit="cP")
    _run_critical(config, speeds, "critical_viscosity", (low * 1e-3, high * 1e-3),
                  tolerance=tolerance, display="cP", torque=torque, **options)


@command("critical-torque")
@click.option("--speeds", required=True, help="START:STOP:N in rpm of rotor 1.")
@click.option("--torque-range", "torque_range", required=True,
              help="LO:HI in N m: the bracket searched at each speed.")
@click.option("--rated-torque", "rated_torque", type=TORQUE_N_M, default=None,
              help="Rated torque [N m] the critical torque is divided by "
                   "(default: analysis.rated_torque).")
@_TOLERANCE
@_SCAN
@_MAX_RUNS
@_run_options(torque=False, lyapunov=False, continuation=False)
def critical_torque(config: str, speeds: str, torque_range: str, rated_torque: float | None,
                    tolerance: float, viscosity: float | None, **options) -> None:
    """Per speed, the torque where chaos starts, ÷ rated (Fig. 13), its side from the runs.

    A scan in log(torque) at each speed, then a bisection of every class change; values
    in the summary and figure are dimensionless (torque / rated torque).  The paper
    expects chaos above the critical torque; the summary says per speed where it is.
    """
    low, high = parse_range(torque_range, option="--torque-range", high_max=MAX_TORQUE_N_M,
                            unit="N m")
    rated = (rated_torque if rated_torque is not None
             else _load(config).config.analysis.rated_torque)
    if not (rated and np.isfinite(rated) and rated > 0):
        raise UsageError(f"analysis.rated_torque must be > 0 N m, got {rated!r}: give "
                         "--rated-torque", key="--rated-torque", value=rated)
    _run_critical(config, speeds, "critical_torque", (low, high), tolerance=tolerance,
                  rated_torque=rated, display="x rated torque",
                  viscosity=None if viscosity is None else viscosity * 1e-3, **options)


@command()
@click.option("--speeds", required=True, help="START:STOP:N in rpm of rotor 1.")
@click.option("--variations", default="0.2,0.4", show_default=True,
              help="Variation rates |Δp/p0| of each parameter, applied down and up.")
@click.option("--parameters", default="viscosity,torque", show_default=True,
              help="Parameters varied: viscosity, torque or both.")
@_run_options(lyapunov=False)
def sensitivity(config: str, speeds: str, variations: str, parameters: str,
                **options) -> None:
    """Chaotic speed range Q and its variation rate |ΔQ/Q| against |Δη/η0| and |ΔM/M| (Fig. 14).

    One speed sweep per parameter value p0 (1 ± rate), continuation along the speed,
    chains in parallel; each point estimates the largest Lyapunov exponent.
    """
    rates = api.sensitivity_variations(variations, name="--variations")
    names = api.sensitivity_parameters(parameters, name="--parameters")
    axis = speed_axis(speeds)
    if len(axis) < 2:
        raise UsageError(f"--speeds: sensitivity needs N >= 2 speeds, got {speeds!r}: Q is the "
                         "number of chaotic speeds times the grid step, which one speed does "
                         "not have (run bifurcation or sweep for one speed)",
                         key="--speeds", value=speeds)
    output, as_json = options.pop("output"), options.pop("as_json")
    model, run = start_sweep(config, output, options)
    points = len(axis.values) * (2 * len(rates) + 1)
    check_sweep_size("the sweep grid", f"{len(axis.values)} x {2 * len(rates) + 1}", points,
                     model, steps_per_period=options["steps_per_period"],
                     transient=options["transient"], record=options["record"], lyapunov=True)
    if options.get("viscosity") is not None:
        options["viscosity"] = options["viscosity"] * 1e-3
    out = Path(output)
    with OutputDir(out):
        result = model.sensitivity(axis, variations=rates, parameters=names, store=out,
                                   progress=not as_json, **run, **options)
    for name, sub in result.results.items():
        write_sweep(sub, out / name)
    summary = write_sweep(result, out)
    lines = []
    for name, entry in summary["parameters"].items():
        lines.append(f"{name}: Q = " + ", ".join(
            (f"{q:.0f}-{top:.0f} rpm" if top > q else f"{q:.0f} rpm")
            + f" at {v:.4g} {entry['unit']}"
            for v, q, top in zip(entry["values"], entry["chaotic_range_rpm"],
                                 entry["chaotic_range_upper_rpm"], strict=True)))
    if "note" in summary:
        lines.append(summary["note"])
    _emit(summary, as_json, lines + summary["figures"])

"""The linear analyses of the `gearrotor` command line: check, modes, campbell, bode.

Registered on :data:`gearrotor.cli_common.main` when this module is imported.  Each
command parses its options, calls the method of the same name of
:class:`gearrotor.Model` and prints its summary; with ``-o DIR`` it writes the dataset
(NetCDF) and the figures.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click
import numpy as np

from gearrotor.cli_common import (
    RPM,
    SPEED_OR_REST_RPM,
    UsageError,
    _emit,
    _load,
    command,
    count_option,
    output_option,
    parse_speed_grid,
    save_figures,
    write_json,
)
from gearrotor.cli_input import (
    OutputDir,
    check_output,
    format_bytes,
    format_duration,
    format_quantity,
)

__all__ = ["bode", "campbell_command", "check", "check_lines", "modes", "write_bode",
           "write_campbell", "write_modes"]


# ----------------------------------------------------------------------------- check
def check_lines(summary: dict[str, Any]) -> list[str]:
    """The text output of `check`."""
    g = summary["gear"]
    if g is None:
        return [f"{summary['config']}: valid",
                f"  model: one rotor, no gear: {summary['nodes']} nodes, {summary['dofs']} DOFs "
                "(check, modes, campbell and bode run on it)"]
    return [
        f"{summary['config']}: valid",
        f"  model: {summary['nodes']} nodes ({summary['nodes_per_rotor'][0]} + "
        f"{summary['nodes_per_rotor'][1]}), {summary['dofs']} DOFs",
        f"  gear: z = {g['teeth'][0]}/{g['teeth'][1]}, working pressure angle "
        f"{g['working_pressure_angle_deg']:.4f} deg, contact ratios eps_a = "
        f"{g['transverse_contact_ratio']:.4f}, eps_b = {g['overlap_ratio']:.4f}",
        f"  base radii {g['base_radius_pinion_m'] * 1e3:.4f} / "
        f"{g['base_radius_gear_m'] * 1e3:.4f} mm, working centre distance "
        f"{g['working_centre_distance_m'] * 1e3:.3f} mm",
        f"  mean mesh stiffness ({g['stiffness_model']}): "
        f"{format_quantity(g['mean_mesh_stiffness_N_per_m'], 'N/m')}, equivalent mass "
        f"{format_quantity(g['equivalent_mass_kg'], 'kg')}, mesh natural frequency "
        f"{format_quantity(g['mesh_natural_frequency_hz'], 'Hz')}",
    ]


@command()
@output_option
def check(config: str, output: str | None, as_json: bool) -> None:
    """Validate CONFIG and print a summary (DOFs, gear geometry, mesh stiffness).

    With -o DIR the summary is also written to DIR/check.json.
    """
    check_output(output)
    summary = _load(config, linear=True).check().summary
    with OutputDir(output) as out:
        if out is not None:
            write_json(out / "check.json", summary)
    _emit(summary, as_json, check_lines(summary))


# ----------------------------------------------------------------------------- modes
def write_modes(result, out: Path) -> None:
    """modes.nc and mode_shapes.png/svg of a modes result."""
    result.dataset.to_netcdf(out / "modes.nc", engine="h5netcdf")
    save_figures(result, out)


@command()
@click.option("--speed", type=SPEED_OR_REST_RPM, default=None,
              help="Speed of rotor 1 [rpm] (default: operating.speed of CONFIG).")
@click.option("-n", "--count", type=count_option(1, 10_000), default=12, show_default=True,
              help="Number of vibration modes to list.")
@output_option
def modes(config: str, speed: float | None, count: int, output: str | None,
          as_json: bool) -> None:
    """Complex modes at one speed: frequency, damping ratio, whirl.

    Modes are numbered from 1 by frequency, the same in the text, the JSON, DIR/modes.nc
    and DIR/mode_shapes.png.  Roots that are not vibration modes (damping ratio >= 0.999,
    real overdamped roots, rigid-body roots) are listed apart, each with its reason.
    """
    check_output(output)
    model = _load(config, linear=True)
    with OutputDir(output) as out:
        result = model.modes(None if speed is None else speed * RPM, count=count)
        if out is not None:
            write_modes(result, out)
    summary = result.summary
    lines = [f"modes at {format_quantity(summary['speed_rpm'], 'rpm')} of rotor 1:"]
    lines += [
        f"  {m['mode']:3d}  {m['frequency_hz']:9.2f} Hz  zeta {m['damping_ratio']:7.4f}  "
        f"{m['whirl']:<10s} rotor {m['dominant_rotor']}"
        for m in summary["modes"]
    ]
    _emit(summary, as_json, lines + _roots_apart_lines(summary))


def _roots_apart_lines(summary: dict[str, Any]) -> list[str]:
    """The text lines of the roots that are not vibration modes, one per root."""
    rows = summary["not_vibration_modes"]
    if not rows:
        return []
    lines = ["not vibration modes (not numbered):"]
    for r in rows:
        lam = complex(r["eigenvalue_real_per_s"], r["eigenvalue_imag_per_s"])
        value = format_quantity(lam.real) + (
            f" {'+' if lam.imag >= 0 else '-'} {format_quantity(abs(lam.imag))}j"
            if lam.imag else "") + " 1/s"
        lines.append(f"  {r['kind']:<17s} lambda {value}: {r['reason']}")
    return lines


# -------------------------------------------------------------------------- campbell
def write_campbell(result, out: Path) -> None:
    """campbell.nc and campbell.png/svg of a Campbell result."""
    result.dataset.to_netcdf(out / "campbell.nc", engine="h5netcdf")
    save_figures(result, out)


#: Cost per speed of the linear analyses on the 135-DOF example, for the refusal of grids
#: too large: campbell 27 ms (`gearrotor campbell examples/caes_expander.toml --speeds
#: 0:25000:200` took 8.2 s against 2.9 s for 2 speeds) and 1.5 kB (16 modes, dataset
#: nbytes); bode 8 ms and 10.9 kB (unbalance_response over 200 speeds in-process, with
#: the machine loaded).  The limits keep a run under about 5 minutes.
_LINEAR_COST = {"campbell": (10_000, 0.027, 1.5e3), "bode": (40_000, 0.008, 10.9e3)}


def _linear_grid(text: str, option: str, command: str) -> np.ndarray:
    """A START:STOP:N grid of a linear analysis, refused when too large to be sensible."""
    limit, seconds, size = _LINEAR_COST[command]

    def estimate(count: int) -> str:
        return (f"about {format_bytes(count * size)} and {format_duration(count * seconds)} "
                f"(at {seconds * 1e3:g} ms per speed on the 135-DOF example): use a coarser "
                "grid")

    return parse_speed_grid(text, option=option, limit=limit, estimate=estimate)


@command("campbell")
@click.option("--speeds", default=None,
              help="START:STOP:N in rpm of rotor 1 (default: analysis.campbell_speeds of "
                   "CONFIG).")
@click.option("--modes", "n_modes", type=count_option(1, 10_000), default=None,
              help="Number of modes followed (default: analysis.campbell_modes of CONFIG).")
@output_option
def campbell_command(config: str, speeds: str | None, n_modes: int | None,
                     output: str | None, as_json: bool) -> None:
    """Campbell diagram and critical speeds (crossings with 1x and mesh lines)."""
    check_output(output)
    grid = None if speeds is None else _linear_grid(speeds, "--speeds", "campbell")
    model = _load(config, linear=True)
    with OutputDir(output) as out:
        result = model.campbell(grid, n_modes=n_modes, progress=not as_json)
        if out is not None:
            write_campbell(result, out)
    summary = result.summary
    lines = ["critical speeds (rpm of rotor 1):"]
    lines += [
        f"  {c['speed_rpm']:9.0f}  {c['excitation']:<10s} {c['whirl']:<10s} rotor "
        f"{c['dominant_rotor']}  {c['frequency_hz']:8.2f} Hz"
        for c in summary["critical_speeds_rpm"]
    ]
    first_rpm = summary["first_critical_speed_rpm"]
    lines.append("first forward critical speed of rotor 1: "
                 + (format_quantity(first_rpm, "rpm") if first_rpm is not None
                    else "none in the range"))
    _emit(summary, as_json, lines)


# ------------------------------------------------------------------------------ bode
def write_bode(result, out: Path) -> None:
    """bode.nc (the real variables) and bode_node<N>.png/svg of a Bode result."""
    response = result.dataset
    keep = response.drop_vars(
        [v for v in response.data_vars if np.iscomplexobj(response[v].values)]
    )
    keep.to_netcdf(out / "bode.nc", engine="h5netcdf")
    save_figures(result, out)


@command()
@click.option("--speeds", default=None,
              help="START:STOP:N in rpm of rotor 1 (default: analysis.bode_speeds of CONFIG).")
@click.option("--node", "nodes", type=count_option(1), multiple=True,
              help="Global node (repeatable) (default: analysis.bode_nodes of CONFIG).")
@output_option
def bode(config: str, speeds: str | None, nodes: tuple[int, ...], output: str | None,
         as_json: bool) -> None:
    """Unbalance response (Bode diagram) of rotor nodes versus speed."""
    check_output(output)
    grid = None if speeds is None else _linear_grid(speeds, "--speeds", "bode")
    model = _load(config, linear=True)
    n_total = sum(model.system.n_nodes)
    bad = [n for n in nodes if not 1 <= n <= n_total]
    if bad:
        raise UsageError(f"--node must be a global node in 1..{n_total}, got {bad[0]}",
                         key="--node", value=str(bad[0]))
    with OutputDir(output) as out:
        result = model.bode(grid, nodes=list(nodes) or None)
        if out is not None:
            write_bode(result, out)
    lines = [
        f"node {r['node']}: peak {r['peak_amplitude_m'] * 1e6:.2f} um at "
        f"{r['peak_speed_rpm']:.0f} rpm" for r in result.summary["nodes"]
    ]
    _emit(result.summary, as_json, lines)

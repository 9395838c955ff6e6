"""The `gearrotor` command line.

Every command takes a configuration file, writes figures and data under
``-o DIR`` and, with ``--json``, prints one JSON object on stdout, with a
``warnings`` list (implausible values, a regression used out of its range).
Bad input (configuration, options, an ``-o`` that cannot be created) is
reported in one message on stderr with exit code 2 before anything is written
(under ``--json``: ``{"error", "key", "value"}`` on stdout; see
:mod:`gearrotor.cli_input`); a simulation that fails (divergence, NaN, no
static equilibrium) exits with code 1.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import click

import gearrotor.cli_linear  # noqa: F401  (registers check, modes, campbell, bode on main)
import gearrotor.cli_maps  # noqa: F401  (registers the critical maps and sensitivity on main)
import gearrotor.cli_opmap  # noqa: F401  (registers the operating-map command on main)
import gearrotor.cli_report  # noqa: F401  (registers the reproduce command on main)
import gearrotor.cli_runup  # noqa: F401  (registers runup and runup-rates on main)
import gearrotor.cli_sweeps  # noqa: F401  (registers the sweep commands on main)
from gearrotor.cli_common import (
    MAIN_JOB_OPTIONS,
    RPM,
    UsageError,
    _emit,
    _load,
    check_sweep_size,
    command,
    count_option,
    main,
    operating_point_options,
    output_option,
    parse_speed_grid,
    rerun_if_stale,
    save_figures,
    speed_axis,
    steps_per_period_option,
    with_options,
    write_json,
)
from gearrotor.cli_input import (
    OutputDir,
    check_output,
    current_warnings,
    format_counts,
    format_duration,
    format_quantity,
    over_limit,
)
from gearrotor.cli_linear import check_lines, write_bode, write_campbell
from gearrotor.cli_opmap import STORE_NAME as MAP_STORE
from gearrotor.cli_opmap import main_job_operating_map
from gearrotor.cli_sweeps import STORE_NAME as SWEEP_STORE
from gearrotor.cli_sweeps import main_job_bifurcation

__all__ = ["UsageError", "check_lines", "main", "parse_speed_grid"]


# ------------------------------------------------------------------------------ mesh
def _si(speed, torque, viscosity) -> dict[str, float | None]:
    """SI values of the --speed [rpm], --torque [N m] and --viscosity [cP] options."""
    return {"speed": None if speed is None else speed * RPM, "torque": torque,
            "viscosity": None if viscosity is None else viscosity * 1e-3}


@command()
@with_options(operating_point_options)
@click.option("--periods", type=count_option(1, 1000), default=3, show_default=True,
              help="Mesh periods evaluated.")
@output_option
def mesh(config: str, speed: float | None, torque: float | None, viscosity: float | None,
         periods: int, output: str | None, as_json: bool) -> None:
    """Quasi-static mesh analysis: every channel of the Fig. 5 loop over mesh periods."""
    check_output(output)
    result = _load(config).mesh(**_si(speed, torque, viscosity), periods=periods)
    summary = result.summary
    with OutputDir(output) as out:
        if out is not None:
            result.dataset.to_netcdf(out / "mesh.nc", engine="h5netcdf")
            save_figures(result, out)
    keys = ["mean_mesh_stiffness_N_per_m", "film_thickness_min_m", "friction_coefficient_mean",
            "flash_temperature_max_K", "tooth_force_max_N", "friction_force_mean_N"]
    units = {"_N_per_m": "N/m", "_m": "m", "_K": "K", "_N": "N"}
    _emit(summary, as_json, [
        f"  {k}: " + format_quantity(summary.get(k), next(
            (u for suffix, u in units.items() if k.endswith(suffix)), "")) for k in keys])


# -------------------------------------------------------------------------- simulate
#: What `simulate -o DIR` writes: DIR/response.nc and DIR/response_<figure>.png/svg.
SIMULATE_STEM = "response"
SIMULATE_DATASET = f"{SIMULATE_STEM}.nc"


@command()
@with_options(operating_point_options)
@click.option("--periods", type=count_option(1), default=None,
              help="Mesh periods simulated in all (default: solver transient + record).")
@click.option("--record", type=count_option(1), default=None,
              help="Mesh periods recorded at the end of the run (default: half of --periods, "
                   "or solver.record_periods).")
@steps_per_period_option
@click.option("-o", "--output", "output", type=click.Path(file_okay=False), default=None,
              help=f"Directory: the dataset as DIR/{SIMULATE_DATASET} and the figures "
                   f"DIR/{SIMULATE_STEM}_*.png/svg (default: none, nothing is written).")
def simulate(config: str, speed, torque, viscosity, periods, record, steps_per_period,
             output, as_json: bool) -> None:
    """Time response at one operating point (Newmark, full mesh model).

    With -o DIR: DIR/response.nc (NetCDF) and the figures DIR/response_history,
    _orbit_pinion, _spectrum, _poincare and _phase_portrait (.png and .svg).
    """
    check_output(output)
    model = _load(config)
    if periods is not None and record is not None and not 1 <= record <= periods:
        raise UsageError(f"need 1 <= --record <= --periods, got --periods {periods} --record "
                         f"{record}", key="--record", value=str(record))
    periods, record = model.run_length(periods, record)
    n = steps_per_period or model.config.solver.steps_per_mesh_period
    _check_run_length(periods, record, n)
    with OutputDir(output) as out:
        result = model.simulate(**_si(speed, torque, viscosity), periods=periods,
                                record=record, steps_per_period=n, progress=not as_json)
        if out is not None:
            result.dataset.to_netcdf(out / SIMULATE_DATASET, engine="h5netcdf")
            _write_response_figures(result, out / SIMULATE_STEM)
    summary = result.summary
    sections = ", ".join(f"{n} per {name.replace('_', ' ')}"
                         for name, n in summary["poincare_points"].items())
    _emit(summary, as_json, [
        f"{summary['steps']} steps of {format_quantity(summary['dt_s'], 's')} at "
        f"{format_quantity(summary['steps_per_second'], 'steps/s', digits=3)}; contact "
        f"fraction {format_quantity(summary['mesh_contact_fraction'])}",
        f"Poincare points: {sections}",
        f"tooth force mean {format_quantity(summary.get('tooth_force_mean_N'), 'N')}, flash "
        f"temperature max {format_quantity(summary.get('flash_temperature_max_K'), 'K')}",
        *([f"dataset and figures in {out}"] if out is not None else []),
    ])


#: Limits of one `simulate` run: steps in all (~20 min at 1.5e6 steps/s, the full model's
#: rate in README.md) and recorded steps (the dataset holds 332 B per recorded step:
#: simulate_operating_point on the example, 20 and 40 recorded mesh periods of 64 steps,
#: 0.42 and 0.85 MB; 5e6 steps are 1.5 GiB).
MAX_SIMULATE_STEPS = 2_000_000_000
MAX_RECORDED_STEPS = 5_000_000
_STEPS_PER_SECOND = 1.5e6
_BYTES_PER_RECORDED_STEP = 332.0


def _check_run_length(periods: int, record: int, steps_per_period: int) -> None:
    """Refuse a simulate run whose length or recorded history is not sensible."""
    total, recorded = periods * steps_per_period, record * steps_per_period
    per_period = f"at {steps_per_period} steps per mesh period"
    if total > MAX_SIMULATE_STEPS:
        raise over_limit("--periods", periods, f"{per_period} is {total:.3g} steps, about "
                         f"{format_duration(total / _STEPS_PER_SECOND)} at "
                         f"{_STEPS_PER_SECOND:.2g} steps/s",
                         limit=f"{MAX_SIMULATE_STEPS:.2g} steps", fix="give fewer --periods")
    if recorded > MAX_RECORDED_STEPS:
        raise over_limit("--record", record, f"{per_period} records {recorded:.3g} steps, about "
                         f"{recorded * _BYTES_PER_RECORDED_STEP / 2**30:.3g} GiB",
                         limit=f"{MAX_RECORDED_STEPS:.2g} recorded steps",
                         fix="give a smaller --record")


def _write_response_figures(result, stem: Path) -> None:
    """The figures of a simulate result as ``<stem>_<name>.png/svg``."""
    from gearrotor.plots.style import paper_style, save_figure

    with paper_style():
        for name, fig in result.figures().items():
            save_figure(fig, f"{stem}_{name}")


# ------------------------------------------------------------------------------- run
@command()
@output_option
@click.option("--bifurcation-speeds", default="1000:20000:40", show_default=True,
              help="START:STOP:N in rpm for the bifurcation diagram ('' to skip it).")
@click.option("--map-speeds", default="1000:20000:20", show_default=True,
              help="START:STOP:N in rpm for the operating map at 30 cP ('' to skip it).")
@click.option("--map-torques", default="2500:7500:3", show_default=True,
              help="START:STOP:N or T1,T2,... in N m for the operating map.")
def run(config: str, output: str | None, bifurcation_speeds: str, map_speeds: str,
        map_torques: str, as_json: bool) -> None:
    """The main job: check, modes, Campbell, Bode, bifurcation diagram, operating map.

    The bifurcation diagram (paper Figs. 6-7) is at the configured torque and
    viscosity, 300 transient + 200 recorded mesh periods per speed, continuation
    up; its store in DIR/bifurcation is resumed when the job is run again.  The
    operating map (every criterion's margin over speed x torque at 30 cP,
    `gearrotor operating-map`) is in DIR/operating_map, resumed likewise.
    """
    started = time.perf_counter()
    output = output or "out"
    check_output(output)
    axis = speed_axis(bifurcation_speeds, option="--bifurcation-speeds") if (
        bifurcation_speeds) else None
    model = _load(config)
    if axis is not None:
        check_sweep_size("--bifurcation-speeds", bifurcation_speeds, len(axis.values),
                         model, steps_per_period=MAIN_JOB_OPTIONS["steps_per_period"],
                         transient=MAIN_JOB_OPTIONS["transient"],
                         record=MAIN_JOB_OPTIONS["record"],
                         lyapunov=MAIN_JOB_OPTIONS["with_lyapunov"], store=False)
    with OutputDir(output) as out:
        summary = _main_job(config, model, out, bifurcation_speeds, as_json,
                            map_speeds=map_speeds, map_torques=map_torques)
    summary["wall_time_s"] = time.perf_counter() - started
    summary["warnings"] = current_warnings()
    write_json(out / "summary.json", summary)
    first_rpm = summary["campbell"]["first_critical_speed_rpm"]
    _emit(summary, as_json, [
        f"{model.source}: {summary['check']['dofs']} DOFs",
        f"first forward critical speed of rotor 1: {format_quantity(first_rpm, 'rpm')}"
        if first_rpm is not None else "no forward critical speed of rotor 1 in the range",
        *[f"Bode peak at node {r['node']}: {r['peak_speed_rpm']:.0f} rpm, "
          f"{r['peak_amplitude_m'] * 1e6:.2f} um" for r in summary["bode"]["nodes"]],
        *([f"bifurcation: {summary['bifurcation']['points_done']} speeds, "
           + format_counts({k: v for k, v in summary["bifurcation"]["counts"].items() if v})
           + f"; figures in {out / 'bifurcation'}"] if "bifurcation" in summary else []),
        *([f"operating map: {summary['operating_map']['points_done']} points at 30 cP, "
           f"figures in {out / 'operating_map'}"] if "operating_map" in summary else []),
        f"figures and summary.json in {out} "
        f"({format_quantity(summary['wall_time_s'], 's', digits=3)})",
    ])


def _main_job(config: str, model, out: Path, bifurcation_speeds: str,
              as_json: bool, *, map_speeds: str = "", map_torques: str = "") -> dict[str, Any]:
    """The results of `gearrotor run` (figures written to ``out``), without timing."""
    cfg = model.config
    summary: dict[str, Any] = {"check": model.check().summary}
    modes = model.modes(count=cfg.analysis.campbell_modes)
    summary["modes"] = modes.summary
    save_figures(modes, out)
    campbell = model.campbell(progress=not as_json)
    write_campbell(campbell, out)
    summary["campbell"] = campbell.summary
    bode = model.bode()
    write_bode(bode, out)
    summary["bode"] = bode.summary
    # A store of another sweep (the configuration, the grid or the code changed since) is
    # not overwritten: it is renamed <store>.stale-N (said on stderr), the part computed again.
    if bifurcation_speeds:
        summary["bifurcation"] = rerun_if_stale(
            lambda: main_job_bifurcation(config, out / "bifurcation", bifurcation_speeds,
                                         progress=not as_json),
            out / "bifurcation" / SWEEP_STORE, "the diagram")
    if map_speeds:
        summary["operating_map"] = rerun_if_stale(
            lambda: main_job_operating_map(config, out / "operating_map", map_speeds,
                                           map_torques, progress=not as_json),
            out / "operating_map" / MAP_STORE, "the map")
    return summary

"""The `gearrotor runup` and `gearrotor runup-rates` commands (issue #12).

``runup`` integrates a run-up or coast-down of rotor 1 (ramp, steps with dwell, or a
table of points) with the full mesh model and writes the time history, the order tracks,
a waterfall figure and the Bode diagram from the run beside the stationary one.
``runup-rates`` runs one ramp per acceleration as a resumable Dask sweep and tabulates the
peak response through each resonance against the rate.
"""

from __future__ import annotations

import math
from pathlib import Path

import click

from gearrotor import api
from gearrotor.cli_common import (
    RPM,
    SPEED_RPM,
    UsageError,
    _emit,
    _load,
    command,
    output_option,
    save_figures,
    with_options,
    write_json,
)
from gearrotor.cli_input import Number, OutputDir, check_output

_RATE = Number("rpm/s", low=0.0, low_open=True)
_POSITIVE_RPM = Number("rpm", low=0.0, low_open=True)
_DWELL = Number("s", low=0.0)
_STEPS = Number(low=8, high=4096, integer=True)
_COUNT = Number(low=1, high=1_000_000, integer=True)
_WORKERS = Number(low=1, high=1024, integer=True)

#: The options of both commands after the speeds: the nodes tracked, the time step.
_NODES_AND_STEPS = [
    click.option("--node", "nodes", type=int, multiple=True,
                 help="Global node (repeatable); default: runup.nodes or analysis.bode_nodes."),
    click.option("--steps-per-period", "steps_per_period", type=_STEPS, default=None,
                 help="Time steps per mesh period (default: solver.steps_per_mesh_period)."),
]


def _parse_table(text: str):
    """``T:RPM,T:RPM,...`` (seconds, rpm) -> (times [s], speeds [rad/s])."""
    try:
        pairs = [item.split(":") for item in text.split(",") if item.strip()]
        times = [float(t) for t, _ in pairs]
        speeds = [float(v) * RPM for _, v in pairs]
    except ValueError:
        raise UsageError(f"--table must be T:RPM,T:RPM,... (seconds, rpm), got {text!r}",
                         key="--table", value=text) from None
    return times, speeds


def build_profile(cfg, start, stop, rate, step, dwell, table):
    """The speed profile from the options (rpm, rpm/s, s), defaults from ``[runup]``."""
    SpeedProfile, linear_ramp, stepped_profile = (api.SpeedProfile, api.linear_ramp,
                                                  api.stepped_profile)

    defaults = cfg.runup
    if table is not None:
        if any(v is not None for v in (start, stop, step, dwell)):
            raise UsageError("--table excludes --from, --to, --steps and --dwell; give either "
                             "a table or a ramp", key="--table", value=table)
        times, speeds = _parse_table(table)
        try:
            return SpeedProfile(times=times, speeds=speeds, name="table")
        except ValueError as exc:
            raise UsageError(f"--table: {exc}", key="--table", value=table) from None
    start = defaults.start if start is None else start * RPM
    stop = defaults.stop if stop is None else stop * RPM
    rate = defaults.rate if rate is None else rate * RPM
    step = defaults.step if step is None else step * RPM
    dwell = defaults.dwell if dwell is None else dwell
    if defaults.table and start is None and stop is None:
        return SpeedProfile(times=[t for t, _ in defaults.table],
                            speeds=[v for _, v in defaults.table], name="table")
    for name, value, unit in (("--from", start, "rpm"), ("--to", stop, "rpm"),
                              ("--rate", rate, "rpm/s")):
        if value is None:
            raise UsageError(f"{name} is required (or runup.{name[2:]} in the configuration), "
                             f"in {unit}", key=name, value=None)
        if not (math.isfinite(value) and value > 0):
            raise UsageError(f"{name} must be > 0 {unit}, got {value / RPM:g}", key=name,
                             value=value / RPM)
    if start == stop:
        raise UsageError(f"--from and --to are equal ({start / RPM:g} rpm); give two speeds",
                         key="--to", value=stop / RPM)
    if (step is None) != (dwell is None):
        raise UsageError("--steps and --dwell go together: give both (a stepped profile) or "
                         "neither (a ramp)", key="--steps" if dwell is None else "--dwell",
                         value=step / RPM if dwell is None else dwell)
    try:
        if step is not None:
            return stepped_profile(start=start, end=stop, step=step, dwell=dwell, rate=rate)
        return linear_ramp(start=start, end=stop, rate=rate)
    except ValueError as exc:
        raise UsageError(str(exc), key="--rate", value=rate / RPM) from None


def _options(cfg, segment_steps, band_width, record_every):
    RunupOptions = api.RunupOptions  # noqa: N806

    d = cfg.runup
    values = dict(segment_steps=d.segment_steps if segment_steps is None else segment_steps,
                  band_width=d.band_width if band_width is None else band_width * RPM,
                  record_every=d.record_every if record_every is None else record_every)
    for name in ("segment_steps", "record_every"):
        if values[name] < 1:
            raise UsageError(f"--{name.replace('_', '-')} must be >= 1, got {values[name]}",
                             key=f"--{name.replace('_', '-')}", value=values[name])
    if not values["band_width"] > 0:
        raise UsageError(f"--band-width must be > 0 rpm, got {values['band_width'] / RPM:g}",
                         key="--band-width", value=values["band_width"] / RPM)
    return RunupOptions(**values)


def _nodes(cfg, system, nodes):
    node_list = list(nodes) or list(cfg.runup.nodes or cfg.analysis.bode_nodes)
    n_total = sum(system.n_nodes)
    bad = [n for n in node_list if not 1 <= n <= n_total]
    if bad:
        raise UsageError(f"--node must be a global node in 1..{n_total}, got {bad[0]}",
                         key="--node", value=bad[0])
    return node_list


@command("runup")
@click.option("--from", "start", type=SPEED_RPM, default=None,
              help="Start speed of rotor 1 [rpm] (default: runup.start of CONFIG).")
@click.option("--to", "stop", type=SPEED_RPM, default=None,
              help="End speed of rotor 1 [rpm] (default: runup.stop of CONFIG).")
@click.option("--rate", type=_RATE, default=None,
              help="Acceleration [rpm/s] (ramp; with --steps: between the steps) "
                   "(default: runup.rate of CONFIG).")
@click.option("--steps", "step", type=_POSITIVE_RPM, default=None,
              help="Speed step [rpm] (default: runup.step of CONFIG, else a ramp).")
@click.option("--dwell", type=_DWELL, default=None,
              help="Dwell at each step [s] (default: runup.dwell of CONFIG).")
@click.option("--table", default=None,
              help="Profile points T:RPM,T:RPM,... (s, rpm) (default: runup.table of CONFIG, "
                   "used when --from and --to are not given).")
@with_options(_NODES_AND_STEPS)
@click.option("--segment-steps", type=_COUNT, default=None,
              help="Shortest segment of one step length and one set of speed parameters, in "
                   "steps; segments grow to 16 times it where the step length changes "
                   "slowly (default 64).")
@click.option("--band-width", type=_POSITIVE_RPM, default=None,
              help="Speed band of one eigenbasis [rpm] (default 1000).")
@click.option("--record-every", type=_COUNT, default=None, help="Record every N steps (default 8).")
@output_option
def runup_command(config, start, stop, rate, step, dwell, table, nodes, steps_per_period,
                  segment_steps, band_width, record_every, output, as_json):
    """Run-up or coast-down through the resonances at a set acceleration (full mesh model)."""
    check_output(output)
    model = _load(config)
    cfg, system = model.config, model.system
    profile = build_profile(cfg, start, stop, rate, step, dwell, table)
    options = _options(cfg, segment_steps, band_width, record_every)
    node_list = _nodes(cfg, system, nodes)
    result = model.runup(profile, nodes=node_list, options=options,
                         steps_per_period=steps_per_period, progress=not as_json)
    summary = result.summary
    with OutputDir(output) as out:
        if out is not None:
            _write_runup(result, out)
    lines = [f"{profile.name} {summary['profile']['from_rpm']:.0f} -> "
             f"{summary['profile']['to_rpm']:.0f} rpm in {profile.duration:.2f} s: "
             f"{summary['steps']} steps, {summary['seconds']:.1f} s"]
    lines += [f"node {r['node']}: 1x peak {r['peak_amplitude_m'] * 1e6:.2f} um at "
              f"{r['peak_speed_rpm']:.0f} rpm" for r in summary["nodes"]]
    for label, p in summary["passages"].items():
        flash = p.get("max_flash_temperature_K")
        lines.append(f"{label} passage {p['from_rpm']:.0f}-{p['to_rpm']:.0f} rpm: dynamic "
                     f"factor {p['max_dynamic_factor']:.3f}"
                     + ("" if flash is None else f", flash temperature {flash:.1f} K")
                     + f", contact loss {p['contact_loss_fraction']:.3g}")
    _emit(summary, as_json, lines)


def _write_runup(result, out: Path) -> None:
    result.dataset.to_netcdf(out / "runup.nc", engine="h5netcdf")
    result.tracks.to_netcdf(out / "orders.nc", engine="h5netcdf")
    save_figures(result, out)


STORE_NAME = "runup_rates.zarr"


@command("runup-rates")
@click.option("--rates", default=None,
              help="Accelerations R1,R2,... [rpm/s] (default: runup.rates).")
@click.option("--from", "start", type=SPEED_RPM, default=None,
              help="Start speed [rpm] (default: runup.start of CONFIG).")
@click.option("--to", "stop", type=SPEED_RPM, default=None,
              help="End speed [rpm] (default: runup.stop of CONFIG).")
@with_options(_NODES_AND_STEPS)
@click.option("-o", "--output", "output", type=click.Path(file_okay=False), required=True,
              help="Directory of the sweep store, the table and the figures.")
@click.option("--resume", is_flag=True, help="Continue the store in OUTPUT (only new rates).")
@click.option("--scheduler", default=None,
              help="Address of a running Dask scheduler (default: none, a local cluster).")
@click.option("--workers", type=_WORKERS, default=None, help="Local Dask workers (default: cores).")
@click.option("--serial", is_flag=True, help="Run in this process, without Dask.")
def runup_rates_command(config, rates, start, stop, nodes, steps_per_period, output, resume,
                        scheduler, workers, serial, as_json):
    """Peak response through each resonance against the acceleration (a Dask sweep)."""
    check_output(output)
    model = _load(config)
    cfg, system = model.config, model.system
    if rates is not None:
        try:
            values = [float(r) for r in rates.split(",") if r.strip()]
        except ValueError:
            raise UsageError(f"--rates must be R1,R2,... in rpm/s, got {rates!r}",
                             key="--rates", value=rates) from None
    else:
        values = [r / RPM for r in cfg.runup.rates]
    if not values or any(not (math.isfinite(v) and v > 0) for v in values):
        raise UsageError(f"--rates must be positive accelerations in rpm/s (or runup.rates), "
                         f"got {rates if rates is not None else 'none'}", key="--rates",
                         value=rates)
    if len(set(values)) != len(values):
        raise UsageError(f"--rates has repeated values: {rates}", key="--rates", value=rates)
    start = cfg.runup.start if start is None else start * RPM
    stop = cfg.runup.stop if stop is None else stop * RPM
    if start is None or stop is None or not (start > 0 and stop > 0) or start == stop:
        raise UsageError("--from and --to (or runup.start and runup.stop) must be two "
                         "different speeds > 0 rpm", key="--from",
                         value=None if start is None else start / RPM)
    node_list = tuple(_nodes(cfg, system, nodes))
    if serial and scheduler:
        raise UsageError("--serial and --scheduler exclude each other", key="--serial",
                         value=scheduler)
    executor = "serial" if serial else (scheduler or "local")
    try:
        with OutputDir(output) as out:
            result = model.runup_rates([v * RPM for v in values], start=start, stop=stop,
                                       nodes=node_list, steps_per_period=steps_per_period,
                                       store=out / STORE_NAME, resume=resume,
                                       executor=executor, workers=workers,
                                       progress=not as_json)
    except api.SweepError as exc:  # a failed rate (SweepPointError) exits 1 as usual
        raise UsageError(str(exc), key="-o", value=output) from None
    summary, peaks, rows = result.summary, result.peaks, result.summary["rates"]
    _write_rates(result, out)
    lines = [f"{summary['direction']} {start / RPM:.0f} -> {stop / RPM:.0f} rpm; stationary "
             f"peak node {node_list[0]}: {peaks[node_list[0]].amplitude * 1e6:.2f} um at "
             f"{peaks[node_list[0]].speed_rpm:.0f} rpm"]
    lines += ["  rate [rpm/s]  node  peak [um]  at [rpm]  mesh K_v  flash [K]"]
    for row in rows:
        for n in row["nodes"]:
            lines.append(f"  {row['rate_rpm_per_s']:12.0f}  {n['node']:4d}  "
                         f"{n['peak_amplitude_m'] * 1e6:9.2f}  {n['peak_speed_rpm']:8.0f}  "
                         f"{row['mesh']['max_dynamic_factor']:8.3f}  "
                         f"{row['mesh']['max_flash_temperature_K']:9.1f}")
    _emit(summary, as_json, lines)


def _write_rates(result, out: Path) -> None:
    """``summary.json``, ``rates.csv`` and the figures of :func:`gearrotor.api.runup_rates`."""
    summary = result.summary
    write_json(out / "summary.json", summary)
    lines = ["rate_rpm_per_s,node,peak_amplitude_m,peak_speed_rpm"]
    for row in summary["rates"]:
        lines += [f"{row['rate_rpm_per_s']:.6g},{n['node']},{n['peak_amplitude_m']:.6e},"
                  f"{n['peak_speed_rpm']:.6g}" for n in row["nodes"]]
    (out / "rates.csv").write_text("\n".join(lines) + "\n")
    save_figures(result, out)

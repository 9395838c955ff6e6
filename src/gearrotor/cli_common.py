"""What every command of the `gearrotor` command line shares.

The click group :data:`main` and the decorator every command registers on it with
(:func:`command`: the configuration argument, ``--json`` and the error handling in one
order), the options and option types they share (``-o``, the operating point, speeds,
torques, viscosities, the per-point run and executor options of the sweep commands),
the speed-grid parser, the error handling (:func:`_handle_errors`: bad input exits with
code 2 and one line, a failed run or sweep point with code 1), the first checks of a
sweep command (:func:`start_sweep`), the renaming of a stale store
(:func:`rerun_if_stale`) and the output (:func:`_emit`: the summary as lines or as one
JSON object with its ``warnings``; :func:`write_json`).  The command modules (``cli.py``,
``cli_linear.py``, ``cli_sweeps.py``, ``cli_maps.py``, ``cli_opmap.py``,
``cli_runup.py``, ``cli_report.py``) import from here; between themselves they import
one way only (``cli.py`` registers them all; the layers are in pyproject.toml), so no
import runs in a circle.
"""

from __future__ import annotations

import functools
import json
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click
import numpy as np

from gearrotor import api
from gearrotor.cli_input import (
    MainGroup,
    Number,
    UsageError,
    check_grid_size,
    check_output,
    collect_warnings,
    current_warnings,
    format_duration,
    over_limit,
)

RPM = api.RPM  #: rad/s per rpm, the one definition of gearrotor.api.units

#: Largest N of a START:STOP:N speed grid of any command (a 1-D grid of this size is
#: 8 MB of speeds); each command's own limit from its cost per speed is lower.
MAX_GRID_POINTS = 1_000_000


def _handle_errors(func: Callable) -> Callable:
    """Turn input errors into one-line messages with exit code 2; gather the warnings.

    A configuration error or a bad argument of the API (:class:`gearrotor.ConfigError`,
    :class:`gearrotor.InputError`) exits with code 2 naming the key and the value, a
    sweep that cannot run as asked (:class:`gearrotor.SweepError`: a store of another
    sweep, an unreachable scheduler) with code 2 and its message; a run that gives no
    result (:class:`gearrotor.SimulationError`, :class:`gearrotor.AnalysisError`, a
    failed sweep point: :class:`gearrotor.SweepPointError`) with code 1.
    """

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        as_json = bool(kwargs.get("as_json"))
        try:
            with collect_warnings():
                return func(*args, **kwargs)
        except api.ConfigError as exc:
            raise UsageError(str(exc), key=exc.key or None, value=exc.value) from None
        except api.InputError as exc:
            raise UsageError(str(exc), key=exc.key, value=exc.value) from None
        except api.SweepError as exc:
            raise UsageError(str(exc)) from None
        except (api.SimulationError, api.AnalysisError, api.SweepPointError) as exc:
            if as_json:  # under --json every error is JSON, these too
                click.echo(json.dumps({"error": str(exc), "key": None, "value": None}))
            else:
                click.echo(f"error: {exc}", err=True)
            sys.exit(1)

    return wrapper


def parse_speed_grid(text: str, *, option: str, positive_start: bool = False,
                     limit: int = MAX_GRID_POINTS,
                     estimate: Callable[[int], str] | None = None) -> np.ndarray:
    """Parse ``START:STOP:N`` (rpm) into speeds [rad/s]; ``V:V:1`` or ``V`` is one speed.

    The rule of :func:`gearrotor.speed_grid` (one for every command): finite START and
    STOP with 0 <= START < STOP (0 < START with ``positive_start``) and N a whole number
    in 2..``limit``, or START = STOP with N = 1 (or one value V) for a single speed.
    ``estimate(N)`` says what a refused N would cost (memory, time).

    Examples
    --------
    >>> parse_speed_grid("0:3000:4", option="--speeds").round(3).tolist()
    [0.0, 104.72, 209.44, 314.159]
    >>> parse_speed_grid("6000:6000:1", option="--speeds").round(3).tolist()
    [628.319]
    """
    try:
        return api.speed_grid(str(text), name=option, positive_start=positive_start,
                              limit=limit, estimate=estimate)
    except api.InputError as exc:
        raise UsageError(str(exc), key=option, value=str(text)) from None


def _load(config_path: str, *, linear: bool = False) -> api.Model:
    """The model of the configuration file (a ConfigError for a bad one).

    Without ``linear`` the command needs the gear pair: a rotor alone (no ``[gear]``)
    is refused here, before anything is written.
    """
    model = api.load(config_path)
    if not linear:
        model.require_gear_pair()
    return model


def all_warnings(payload: dict[str, Any]) -> list[str]:
    """The warnings of a summary: those in ``payload["warnings"]`` (the command's or the
    result's own) first, then those recorded while the command ran, each once."""
    own = list(payload.get("warnings") or [])
    return own + [w for w in current_warnings() if w not in own]


def _emit(payload: dict[str, Any], as_json: bool, lines: list[str]) -> None:
    """Print the summary (JSON or lines); its ``warnings`` list (:func:`all_warnings`) is
    set in ``payload``."""
    payload["warnings"] = all_warnings(payload)
    if as_json:
        click.echo(json.dumps(_json_safe(payload), indent=2))
    else:
        for line in lines:
            click.echo(line)
        for text in payload["warnings"]:
            click.echo(f"warning: {text}", err=True)


def write_json(path: Path, payload: dict[str, Any]) -> None:
    """``payload`` (a summary) as indented JSON in ``path``, NaN and inf as null."""
    path.write_text(json.dumps(_json_safe(payload), indent=2) + "\n")


def _json_safe(value):
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


#: Numeric options (finite, within bounds; the message quotes the value as typed).
#: Upper bounds of speeds and torques: far beyond any machine, below where the forces and
#: the gyroscopic terms overflow (the same bounds as the configuration's).
MAX_SPEED_RPM = 1e7
MAX_TORQUE_N_M = 1e50
SPEED_RPM = Number("rpm", low=0.0, low_open=True, high=MAX_SPEED_RPM)
SPEED_OR_REST_RPM = Number("rpm", low=0.0, high=MAX_SPEED_RPM)
TORQUE_N_M = Number("N m", low=0.0, low_open=True, high=MAX_TORQUE_N_M)
#: A viscosity floor: 1e-3 cP (1e-6 Pa s) is below every liquid and gas, so nothing
#: under it can be an oil (the static mesh balance stops converging far above 1e-30 cP).
MIN_VISCOSITY_CP = 1e-3
VISCOSITY_CP = Number("cP", low=MIN_VISCOSITY_CP)


def count_option(minimum: int, maximum: int | None = None) -> Number:
    """A whole-number option in ``minimum..maximum``."""
    return Number(low=minimum, high=maximum, integer=True)


#: ``--speed`` [rpm], ``--torque`` [N m] and ``--viscosity`` [cP] of one operating
#: point (``mesh``, ``simulate``), each defaulting to the value of CONFIG.
operating_point_options = [
    click.option("--speed", type=SPEED_RPM, default=None,
                 help="Speed of rotor 1 [rpm] (default: operating.speed of CONFIG)."),
    click.option("--torque", type=TORQUE_N_M, default=None,
                 help="Mean pinion torque [N m] (default: operating.torque of CONFIG)."),
    click.option("--viscosity", type=VISCOSITY_CP, default=None,
                 help="Oil viscosity [cP] (default: lubricant.viscosity of CONFIG)."),
]
steps_per_period_option = click.option(
    "--steps-per-period", "steps_per_period", type=count_option(8, 100_000), default=None,
    help="Time steps per mesh period (default: solver.steps_per_mesh_period).")


def with_options(options: list[Callable]) -> Callable[[Callable], Callable]:
    """A decorator adding ``options`` (click decorators) in their order in ``--help``."""

    def decorate(func: Callable) -> Callable:
        for option in reversed(options):
            func = option(func)
        return func

    return decorate


output_option = click.option(
    "-o", "--output", "output", type=click.Path(file_okay=False), default=None,
    help="Directory for figures and data (default: none, nothing is written).",
)


@click.group(cls=MainGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="gearrotor")
def main() -> None:
    """Nonlinear dynamics of geared two-rotor systems (gear-rotor of CAES machines)."""


def command(name: str | None = None, *,
            config: bool = True) -> Callable[[Callable], click.Command]:
    """Register the decorated function as the command ``name`` of :data:`main`.

    The one way every command is made, in this order: the argument CONFIG (a
    configuration file that exists) first, then the options decorated below this
    decorator in their order, ``--json`` last (every command has it), and
    :func:`_handle_errors` around the function.  ``config=False``: a command that reads
    something else declares its own argument.  The name defaults to click's (the
    function's name, ``_`` as ``-``).
    """

    def decorate(func: Callable) -> click.Command:
        params = [click.Argument(["config"], type=click.Path(exists=True, dir_okay=False))]
        cmd = main.command(name, params=params if config else [])(_handle_errors(func))
        cmd.params.append(click.Option(["--json", "as_json"], is_flag=True,
                                       help="Print one JSON object."))
        return cmd

    return decorate


class Periods(click.ParamType):
    """A run length: ``N`` mesh periods, or ``N rev`` (``Nrev``) pinion revolutions.

    Converted to ``("mesh", N)`` or ``("rev", N)``; :func:`gearrotor.mesh_periods` turns it
    into mesh periods with the pinion's tooth count (one revolution = z1 mesh periods).
    """

    name = "periods"

    def convert(self, value, param, ctx):
        if isinstance(value, tuple):
            return value
        text = str(value).strip().lower()
        unit = "mesh"
        for suffix in ("revolutions", "revs", "rev"):
            if text.endswith(suffix):
                text, unit = text[: -len(suffix)].strip(), "rev"
                break
        try:
            count = int(text)
        except ValueError:
            self.fail(f"{value!r}: give a whole number of mesh periods (e.g. 300) or of pinion "
                      "revolutions (e.g. 258rev)", param, ctx)
        if count < 0:
            self.fail(f"{value!r}: must be >= 0", param, ctx)
        return unit, count


def _run_options(func: Callable | None = None, *, torque: bool = True, viscosity: bool = True,
                 lyapunov: bool = True, continuation: bool = True) -> Callable:
    """Add the options of the sweep commands: the per-point run, the output, the executor.

    ``torque`` / ``viscosity``: add --torque / --viscosity (not for the command that
    searches that parameter); ``lyapunov``, ``continuation``: add --lyapunov/--fast and
    --continuation (not for the commands that always estimate the exponent, or that run
    independent points).  Without ``func``, returns the decorator.
    """
    if func is None:
        return functools.partial(_run_options, torque=torque, viscosity=viscosity,
                                 lyapunov=lyapunov, continuation=continuation)
    options = []
    if torque:
        options.append(click.option("--torque", type=TORQUE_N_M, default=None,
                                    help="Mean pinion torque [N m] (default: configuration)."))
    if viscosity:
        options.append(click.option("--viscosity", type=VISCOSITY_CP, default=None,
                                    help="Oil viscosity [cP] (default: configuration)."))
    options += [
        click.option("--transient", type=Periods(), default="300", show_default=True,
                     help="Run before recording, per point: mesh periods, or pinion "
                          "revolutions with 'rev' (e.g. 100rev)."),
        click.option("--record", type=Periods(), default="200", show_default=True,
                     help="Recorded per point: mesh periods, or pinion revolutions with "
                          "'rev' (e.g. 258rev = 2 T_c for a 29/129 pair)."),
        steps_per_period_option,
        click.option("--section", type=click.Choice(["mesh_period", "pinion_revolution",
                                                     "common_period"]),
                     default="mesh_period", show_default=True, help="Poincaré section."),
    ]
    if lyapunov:
        options.append(
            click.option("--lyapunov/--fast", "with_lyapunov", default=True, show_default=True,
                         help="Estimate the largest Lyapunov exponent to its standard error "
                              "(default), which classifies a point whose record does not "
                              "repeat; --fast skips it: cheaper, but such points are "
                              "'undetermined'."))
    if continuation:
        options.append(
            click.option("--continuation", type=click.Choice(["up", "down", "both", "off"]),
                         default="up", show_default=True,
                         help="Start each point from the previous one's final state along the "
                              "continuation axis (off: every point from the static "
                              "equilibrium)."))
    options += [
        click.option("-o", "--output", "output", type=click.Path(file_okay=False),
                     required=True, help="Directory for the store, figures and summary."),
        click.option("--resume", is_flag=True, help="Continue the store in DIR."),
        click.option("--scheduler", default=None,
                     help="Address of a running Dask scheduler (tcp://host:8786) "
                          "(default: none, a local cluster)."),
        click.option("--workers", type=count_option(1, 1024), default=None,
                     help="Local worker processes (default: one per core)."),
        click.option("--serial", is_flag=True, help="Run in this process, without Dask."),
        click.option("--timeout", type=Number("s", low=0.0, low_open=True, high=86400.0),
                     default=10.0, show_default=True,
                     help="Seconds to wait for --scheduler and its workers."),
    ]
    return with_options(options)(func)


def speed_axis(speeds: str, *, option: str = "--speeds"):
    """The ``operating.speed`` sweep axis of a ``START:STOP:N`` rpm grid (START > 0)."""
    return api.speed_axis(parse_speed_grid(speeds, option=option, positive_start=True))


#: The options of every point of the main job (`gearrotor run`: its bifurcation diagram
#: and its operating map): 300 transient + 200 recorded mesh periods, the configured
#: steps per period, the mesh-period section, the Lyapunov exponent (so that the stable
#: and the chaotic points are classified); the executor's defaults.
MAIN_JOB_OPTIONS: dict[str, Any] = {
    "transient": 300, "record": 200, "steps_per_period": None, "section": "mesh_period",
    "with_lyapunov": True, "scheduler": None, "workers": None, "timeout": 10.0}

#: Sweep size limits: points of one grid, and its estimated cost on one core
#: (:func:`gearrotor.point_cost`: the full model's 1.5e6 steps/s, twice that with the
#: Lyapunov exponent).
MAX_SWEEP_POINTS = 100_000
MAX_SWEEP_CORE_SECONDS = 30 * 86400.0


def check_sweep_size(option: str, text: str, points: int, model, *, steps_per_period,
                     transient, record, lyapunov: bool, store: bool = True) -> None:
    """Refuse a sweep of too many points, or of an estimated cost over 30 core-days.

    With ``store``, the estimate includes the store's size (one float64 row of the
    result variables and the final state per point).
    """
    cost = api.point_cost(model, steps_per_period=steps_per_period, transient=transient,
                          record=record, lyapunov=lyapunov)
    seconds, periods, n = cost["seconds"], cost["periods"], cost["steps_per_period"]
    what = (f"points of {periods} mesh periods x {n} steps (at least "
            f"{format_duration(seconds)} per point on one core at the engine's "
            f"{cost['steps_per_second']:.2g} steps/s)")
    check_grid_size(option, text, points, limit=MAX_SWEEP_POINTS,
                    bytes_per_point=cost["bytes"] if store else None,
                    seconds_per_point=seconds, what=what)
    if points * seconds > MAX_SWEEP_CORE_SECONDS:
        raise over_limit(option, text, f"asks for {points} {what}: at least "
                         f"{format_duration(points * seconds)} of computing on one core",
                         limit=f"{format_duration(MAX_SWEEP_CORE_SECONDS)} of computing",
                         fix="use fewer points or shorter --transient/--record")


def executor_options(options: dict[str, Any]) -> dict[str, Any]:
    """The executor keywords of the API (``executor``, ``workers``, ``timeout``, ``resume``)
    from the command's ``--serial``, ``--scheduler``, ``--workers``, ``--timeout``,
    ``--resume`` (removed from ``options``)."""
    executor = _executor(options.pop("serial"), options.pop("scheduler"))
    return {"executor": executor, "workers": options.pop("workers"),
            "timeout": options.pop("timeout"), "resume": options.pop("resume")}


def start_sweep(config_path: str, output: str, options: dict[str, Any]) -> tuple[api.Model,
                                                                              dict[str, Any]]:
    """The checks every sweep command makes first, in this order: the executor options
    (:func:`executor_options`, removed from ``options``), the output directory, the
    configuration.  Returns the model and the executor keywords of the API."""
    run = executor_options(options)
    check_output(output)
    return _load(config_path), run


def rerun_if_stale(run: Callable[[], dict[str, Any]], store: Path,
                   what: str) -> dict[str, Any]:
    """``run()``; if ``store`` is of another run (:class:`gearrotor.StoreMismatchError`:
    the configuration, the grid or the code changed since), it is renamed
    ``<store>.stale-N`` (said on stderr), not overwritten, and ``run()`` called again,
    computing ``what`` afresh."""
    try:
        return run()
    except api.StoreMismatchError as err:
        n = 1
        while store.with_name(f"{store.name}.stale-{n}").exists():
            n += 1
        stale = store.rename(store.with_name(f"{store.name}.stale-{n}"))
        click.echo(f"note: {store} cannot be resumed ({err.reason}); kept as {stale}, "
                   f"computing {what} again", err=True)
        return run()


def save_figures(result, out) -> list[str]:
    """Every figure of an API result as ``out/<stem>.png`` and ``.svg``; the paths."""
    from gearrotor.plots.style import save_figure

    written: list[str] = []
    for stem, fig in result.figures().items():
        written += [str(p) for p in save_figure(fig, out / stem)]
    return written


def write_sweep(result, out: Path, *, started: float | None = None) -> dict[str, Any]:
    """The figures and summary.json of a sweep or map result in ``out``; the summary written.

    Its ``warnings`` are the result's own, then those recorded so far (:func:`all_warnings`),
    as the command prints them.  ``started``: a ``time.perf_counter()`` reading; the summary
    then holds ``wall_time_s``, the time since, figures included.
    """
    summary = result.summary | {"figures": save_figures(result, out)}
    summary["warnings"] = all_warnings(summary)
    if started is not None:
        summary["wall_time_s"] = time.perf_counter() - started
    write_json(out / "summary.json", summary)
    return summary


def _executor(serial: bool, scheduler: str | None) -> str:
    if serial and scheduler:
        raise UsageError("--serial and --scheduler exclude each other: run in this process "
                         "(--serial) or on the cluster at the address (--scheduler)",
                         key="--scheduler", value=scheduler)
    return "serial" if serial else (scheduler or "local")



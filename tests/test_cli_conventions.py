"""One set of conventions for what the tool shows a person.

Numbers printed rounded with units, modes numbered the same in text, data and
figures with the roots that are not vibration modes listed apart, speeds in
rpm beside rad/s in every store and dataset, no library warning on the
terminal, figures of long records drawn as an envelope and a zoom and titled
with what they show.
"""

from __future__ import annotations

import functools
import json
import math
import shutil
import socket
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from gearrotor.analysis.modes import CRITICAL_DAMPING_LIMIT, complex_modes
from gearrotor.analysis.sweep import ResultSchema, ResultVariable, SweepPlan, sweep_axis
from gearrotor.cli_input import format_counts, format_quantity
from gearrotor.io.config import load_config
from gearrotor.io.speeds import with_rpm_coordinates
from gearrotor.io.store import open_sweep
from gearrotor.parallel.executor import run_sweep
from gearrotor.plots.linear import plot_mode_shapes
from gearrotor.plots.response import plot_spectrum, plot_time_history
from gearrotor.system.model import build_system

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "caes_expander.toml"
RPM = 2 * math.pi / 60


@functools.cache
def example():
    config = load_config(EXAMPLE)
    return config, build_system(config)


# ------------------------------------------------------------------ formatting
@pytest.mark.parametrize(("value", "unit", "text"), [
    (15326.83373950375, "rpm", "15327 rpm"),   # the integer part is kept whole
    (0.7714426839226717, "Hz", "0.7714 Hz"),   # 4 significant digits
    (9999.7, "", "10000"),                     # rounding carries into the next digit
    (0.17210650417, "", "0.1721"),
    (2.0, "m", "2 m"),                         # no false zeros
    (1.2349e-7, "m", "1.235e-07 m"),           # scientific outside 1e-3 .. 1e6
    (3.5e8, "N/m", "3.5e+08 N/m"),
    (40, "", "40"),                            # whole numbers as they are
    (None, "rpm", "n/a"),
    (float("nan"), "K", "nan K"),
])
def test_format_quantity_rounds_to_meaningful_digits(value, unit, text):
    """The one helper every command's text output uses (values checked by hand)."""
    assert format_quantity(value, unit) == text


def test_format_counts_is_words_not_a_dict():
    assert format_counts({"chaotic": 2, "periodic": 40}) == "40 periodic, 2 chaotic"
    assert format_counts({}) == "none"
    assert "{" not in format_counts({"periodic": 40})


# ------------------------------------------------------------------ modes
@pytest.fixture(scope="module")
def example_modes():
    config, system = example()
    full = complex_modes(system, config.operating.speed)
    return full, full.vibration_modes(6)


def test_near_critical_root_is_not_a_vibration_mode(example_modes):
    """The example's ~0.77 Hz root (damping ratio 0.99999 at 5000 rpm) is listed apart.

    Why: it was listed first as "mode 1"; a root whose damping ratio is above
    CRITICAL_DAMPING_LIMIT shows no oscillation and is reported with its reason.
    """
    full, modes = example_modes
    assert np.any(full.damping_ratio >= CRITICAL_DAMPING_LIMIT)  # the case exists
    assert modes.frequency_hz.size == 6
    assert np.all(modes.damping_ratio < CRITICAL_DAMPING_LIMIT)
    assert np.all(np.diff(modes.frequency_hz) > 0)
    apart = modes.roots_apart()
    kinds = [r["kind"] for r in apart]
    assert kinds.count("critically damped") == int(
        np.count_nonzero(full.damping_ratio >= CRITICAL_DAMPING_LIMIT))
    assert kinds.count("overdamped") == full.overdamped.eigenvalue.size
    assert kinds.count("rigid body") == full.n_rigid_body
    assert all(r["reason"] for r in apart)
    critical = [r["eigenvalue"] for r in apart if r["kind"] == "critically damped"]
    assert 0.5 < critical[0].imag / (2 * np.pi) < 1.0  # the 0.77 Hz root


def test_modes_are_numbered_from_1_in_data_and_figure(example_modes):
    """Dataset ``mode`` coordinate, panel titles and the text table all start at 1."""
    _, modes = example_modes
    ds = modes.to_dataset()
    assert ds["mode"].values.tolist() == [1, 2, 3, 4, 5, 6]
    assert ds["root_apart_kind"].size == len(modes.roots_apart())
    _, system = example()
    z1, z2 = system.node_positions
    positions = {i + 1: float(z) for i, z in enumerate([*z1, *z2])}
    fig = plot_mode_shapes(ds, positions)
    titles = [ax.get_title(loc="left") for ax in fig.axes]
    assert [t.split(":")[0] for t in titles] == ["mode 1", "mode 2", "mode 3", "mode 4"]
    assert f"{modes.frequency_hz[0]:.1f} Hz" in titles[0]
    suptitle = fig.get_suptitle()
    assert "5000 rpm" in suptitle and "not vibration modes" in suptitle
    assert "critically damped" in suptitle and "overdamped" in suptitle


# ------------------------------------------------------------------ rpm coordinate
SCHEMA = ResultSchema((ResultVariable("value", unit="1", description="speed x torque"),),
                      state_size=1)


def _point(config, coords, initial_state):
    return {"value": config.operating.speed * config.operating.torque * 1e-6}, np.zeros(1)


def _plan():
    return SweepPlan((sweep_axis("operating.speed", np.array([1000.0, 2000.0]) * RPM,
                                 unit="rad/s"),
                      sweep_axis("operating.torque", [2000.0, 4000.0], unit="N m")))


def test_sweep_store_carries_speed_in_rpm(tmp_path):
    """A store holds ``speed_rpm`` beside ``speed`` (on disk and when read); an older store
    without it is read as before and gets it derived."""
    path = tmp_path / "s.zarr"
    run_sweep(_plan(), _point, example()[0], SCHEMA, store_path=path, executor="serial",
              progress=False)
    assert (path / "speed_rpm").is_dir()
    ds = open_sweep(path)
    assert "speed_rpm" in ds.coords and ds["speed_rpm"].dims == ("speed",)
    np.testing.assert_allclose(ds["speed_rpm"].values, [1000.0, 2000.0], rtol=1e-12)
    assert ds["speed_rpm"].attrs["units"] == "rpm"
    assert "torque_rpm" not in ds.coords
    shutil.rmtree(path / "speed_rpm")  # as written before the coordinate existed
    old = open_sweep(path)
    np.testing.assert_array_equal(old["speed_rpm"].values, ds["speed_rpm"].values)
    np.testing.assert_array_equal(old["value"].values, ds["value"].values)


def test_linear_datasets_carry_speed_in_rpm():
    from gearrotor.analysis.campbell import campbell
    from gearrotor.analysis.response import unbalance_response

    _, system = example()
    speeds = np.array([3000.0, 6000.0]) * RPM
    for ds in (campbell(system, speeds, n_modes=2), unbalance_response(system, speeds)):
        np.testing.assert_allclose(ds["speed_rpm"].values, [3000.0, 6000.0], rtol=1e-12)
        assert ds["speed_rpm"].dims == ("speed",)


def test_scale_factor_axis_gets_no_rpm_coordinate():
    ds = xr.Dataset(coords={"speed": ("speed", [1.0, 2.0], {"units": "rad/s", "scale": True})})
    assert "speed_rpm" not in with_rpm_coordinates(ds).coords


# ------------------------------------------------------------------ no library warnings
def test_local_cluster_prints_no_port_warning(tmp_path, capfd):
    """With port 8787 taken, a sweep on the local Dask cluster prints no "Port" warning.

    Why: Dask's scheduler serves its HTTP routes on 8787 even without a dashboard and
    warned "Port 8787 is already in use" on the user's terminal.
    """
    blocker = socket.socket()
    blocker.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        blocker.bind(("127.0.0.1", 8787))
        blocker.listen()
    except OSError:  # already taken by another program: the same situation
        pass
    try:
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            run = run_sweep(_plan(), _point, example()[0], SCHEMA,
                            store_path=tmp_path / "local.zarr", executor="local", workers=1,
                            progress=False)
    finally:
        blocker.close()
    assert run.n_computed == 4
    err = capfd.readouterr().err
    assert "Port" not in err and "8787" not in err, err
    assert not [w for w in seen if "Port" in str(w.message)]


# ------------------------------------------------------------------ figures
def _long_record(periods: int = 300, per_period: int = 32) -> xr.Dataset:
    f_mesh = 2000.0
    t = np.arange(periods * per_period) / (f_mesh * per_period)
    deflection = 40e-6 + 1e-6 * np.sin(2 * np.pi * f_mesh * t)
    force = 7.8e4 + 1e3 * np.sin(2 * np.pi * f_mesh * t)
    return xr.Dataset({"mesh_deflection": ("time", deflection, {"units": "m"}),
                       "tooth_force": ("time", force, {"units": "N"})},
                      coords={"time": ("time", t, {"units": "s"})},
                      attrs={"mesh_frequency_hz": f_mesh})


def test_long_record_is_drawn_as_envelope_and_zoom():
    """300 mesh periods: an envelope (one min/max per period) and the last 3 periods as a line,
    in µm and kN, with no offset on the axis; a short record stays one line."""
    ds = _long_record()
    fig = plot_time_history(ds)
    left, right = fig.axes[0], fig.axes[1]
    (band,) = [c for c in left.collections if c.get_gid() == "mesh_deflection_envelope"]
    path = band.get_paths()[0].vertices
    assert path[:, 1].min() == pytest.approx(39.0, abs=1e-3)
    assert path[:, 1].max() == pytest.approx(41.0, abs=1e-3)
    (zoom,) = [ln for ln in right.get_lines() if ln.get_gid() == "mesh_deflection"]
    assert zoom.get_xdata().size == 3 * 32
    np.testing.assert_allclose(zoom.get_ydata(), ds["mesh_deflection"].values[-96:] * 1e6)
    fig.canvas.draw()
    assert all(ax.yaxis.get_major_formatter().get_offset() == "" for ax in fig.axes)
    assert "recorded window" in fig.get_suptitle()
    assert "300 periods" in left.get_title(loc="left")
    short = plot_time_history(_long_record(periods=5))
    assert len(short.axes) == 2 and [ln.get_gid() for ln in short.axes[0].get_lines()] == [
        "mesh_deflection"]


def test_spectrum_says_which_signal():
    amplitude = xr.DataArray(np.ones(8), dims="frequency", name="mesh_deflection_spectrum",
                             coords={"frequency": np.arange(8.0)}, attrs={"units": "m"})
    fig = plot_spectrum(amplitude, mesh_frequency_hz=3.0)
    assert "mesh deflection" in fig.axes[0].get_title()
    assert "pinion y" in plot_spectrum(amplitude, signal="pinion y").axes[0].get_title()


def _says_what_it_shows(fig) -> bool:
    titles = [fig.get_suptitle()] + [ax.get_title(loc=where) for ax in fig.axes
                                     for where in ("left", "center")]
    return any(t.strip() for t in titles)


def test_every_figure_has_a_title():
    """Campbell, Bode, mode shapes, mesh channels, sensitivity and the response figures each
    say what they show (a title or a figure title)."""
    from gearrotor.analysis.campbell import campbell
    from gearrotor.analysis.mesh_quasistatic import quasi_static_mesh
    from gearrotor.analysis.response import unbalance_response
    from gearrotor.plots.critical import plot_sensitivity
    from gearrotor.plots.linear import plot_bode, plot_campbell
    from gearrotor.plots.mesh import plot_mesh_channels, plot_mesh_stiffness_damping
    from gearrotor.plots.response import plot_orbit, plot_phase_portrait

    config, system = example()
    speeds = np.array([3000.0, 6000.0]) * RPM
    record = _long_record(periods=4)
    record["pinion_x"] = record["mesh_deflection"] * 0.1
    record["pinion_y"] = record["mesh_deflection"] * 0.2
    record["mesh_deflection_rate"] = record["mesh_deflection"] * 1e3
    mesh = quasi_static_mesh(config, periods=1, samples_per_period=16)
    figures = {
        "campbell": plot_campbell(campbell(system, speeds, n_modes=2)),
        "bode": plot_bode(unbalance_response(system, speeds), node=system.pinion_node),
        "mode shapes": plot_mode_shapes(complex_modes(system, 500.0, n_modes=2).to_dataset(),
                                        {1: 0.0}),
        "mesh": plot_mesh_channels(mesh),
        "stiffness": plot_mesh_stiffness_damping(mesh),
        "sensitivity": plot_sensitivity({"viscosity": (np.array([0.2]), np.array([0.1]))}),
        "history": plot_time_history(record),
        "orbit": plot_orbit(record),
        "phase portrait": plot_phase_portrait(record),
    }
    assert [name for name, fig in figures.items() if not _says_what_it_shows(fig)] == []


# ------------------------------------------------------------------ the command line
def _commands():
    import click

    from gearrotor.cli import main

    return main, click


def test_every_command_is_made_by_the_one_decorator():
    """`cli_common.command` registers every command: its argument first (CONFIG; the STORE
    of `plot`, the one command without a configuration), --json the last option, and the
    error handler around the function (so bad input exits 2 and, under --json, is JSON)."""
    from gearrotor.cli_common import _handle_errors

    main, click = _commands()
    wrapper_code = _handle_errors(lambda: None).__code__
    made = {}
    for name, command in main.commands.items():
        first, last = command.params[0], command.params[-1]
        made[name] = (isinstance(first, click.Argument), first.name, last.opts,
                      command.callback.__code__ is wrapper_code)
    assert made == {name: (True, "store" if name == "plot" else "config", ["--json"], True)
                    for name in main.commands}


def test_every_command_takes_output_dir_and_json():
    """Every command has -o/--output (a directory) and --json."""
    main, click = _commands()
    missing = {}
    for name, command in main.commands.items():
        options = {o: p for p in command.params if isinstance(p, click.Option) for o in p.opts}
        lacks = [o for o in ("-o", "--output", "--json") if o not in options]
        if "-o" in options and getattr(options["-o"].type, "file_okay", False):
            lacks.append("-o takes a file")
        if lacks:
            missing[name] = lacks
    assert missing == {}


def test_every_option_shows_its_default_in_help():
    """Each option that is neither a flag nor required says its default in --help
    (click's [default: ...] or a "(default: ...)" text)."""
    main, click = _commands()
    hidden = []
    for name, command in main.commands.items():
        ctx = click.Context(command, info_name=name)
        for param in command.params:
            if not isinstance(param, click.Option) or param.is_flag or param.required:
                continue
            record = param.get_help_record(ctx)
            if record is None or "default" not in record[1].lower():
                hidden.append(f"{name} {max(param.opts, key=len)}")
    assert hidden == []


def test_modes_command_numbers_from_1_and_lists_roots_apart(tmp_path):
    from click.testing import CliRunner

    main, _ = _commands()
    result = CliRunner().invoke(main, ["modes", str(EXAMPLE), "-n", "3", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert [line.split()[0] for line in lines[1:4]] == ["1", "2", "3"]
    assert lines[4].startswith("not vibration modes")
    assert any("critically damped" in line for line in lines[5:])
    data = json.loads(CliRunner().invoke(main, ["modes", str(EXAMPLE), "-n", "3",
                                                "--json"]).stdout)
    assert [m["mode"] for m in data["modes"]] == [1, 2, 3]
    assert data["modes"][0]["frequency_hz"] > 10.0  # the 0.77 Hz root is not mode 1
    assert {r["kind"] for r in data["not_vibration_modes"]} >= {"critically damped",
                                                                "overdamped"}
    stored = xr.open_dataset(tmp_path / "modes.nc", engine="h5netcdf")
    assert stored["mode"].values.tolist() == [1, 2, 3]
    np.testing.assert_allclose(stored["frequency_hz"].values,
                               [m["frequency_hz"] for m in data["modes"]])
    stored.close()
    assert (tmp_path / "mode_shapes.png").exists()


def test_sweep_command_store_has_rpm_and_rerun_advice_names_the_option(tmp_path):
    """A sweep written by the command carries speed_rpm; running it again into the same
    directory is refused with advice in command-line words (--resume)."""
    from click.testing import CliRunner

    main, _ = _commands()
    args = ["sweep", str(EXAMPLE), "--param", "operating.speed=1000,2000 rpm", "--transient",
            "1", "--record", "4", "--fast", "--serial", "-o", str(tmp_path / "s")]
    first = CliRunner().invoke(main, [*args, "--json"])
    assert first.exit_code == 0, first.output
    ds = open_sweep(tmp_path / "s" / "sweep.zarr")
    np.testing.assert_allclose(ds["speed_rpm"].values, [1000.0, 2000.0], rtol=1e-12)
    again = CliRunner().invoke(main, args)
    assert again.exit_code == 2
    assert "--resume" in again.stderr and "resume=True" not in again.stderr


def _run_on_terminal(args: list[str]) -> tuple[int, str, str]:
    """Run ``gearrotor ARGS`` with stderr on a pseudo-terminal: (exit code, stdout, stderr)."""
    import fcntl
    import os
    import pty
    import struct
    import subprocess
    import sys
    import termios

    leader, follower = pty.openpty()
    # a terminal of 24 x 120 characters (a fresh pty has 0 columns: tqdm would draw nothing)
    fcntl.ioctl(follower, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 120, 0, 0))
    proc = subprocess.Popen([sys.executable, "-m", "gearrotor", *args], stdout=subprocess.PIPE,
                            stderr=follower, stdin=subprocess.DEVNULL)
    os.close(follower)
    chunks = []
    while True:
        try:
            chunk = os.read(leader, 4096)
        except OSError:  # the child closed the terminal
            break
        if not chunk:
            break
        chunks.append(chunk)
    stdout = proc.stdout.read().decode()
    proc.wait(timeout=600)
    os.close(leader)
    return proc.returncode, stdout, b"".join(chunks).decode(errors="replace")


def test_progress_on_a_terminal_and_none_under_json():
    """campbell and a sweep command draw a progress bar on a terminal's stderr; under
    --json they draw nothing there."""
    campbell_args = ["campbell", str(EXAMPLE), "--speeds", "0:3000:6", "--modes", "2"]
    code, _, err = _run_on_terminal(campbell_args)
    assert code == 0 and "campbell" in err and "100%" in err, err
    code, out, err = _run_on_terminal([*campbell_args, "--json"])
    assert code == 0 and json.loads(out)["critical_speeds_rpm"] is not None
    assert "100%" not in err and "campbell:" not in err, err


def test_compare_friction_shows_both_sweeps_progress_on_a_terminal(tmp_path):
    """compare-friction runs two sweeps; each draws its bar (points done / total)."""
    code, _, err = _run_on_terminal([
        "compare-friction", str(EXAMPLE), "--speeds", "1000:2000:2", "--transient", "1",
        "--record", "4", "--fast", "--serial", "-o", str(tmp_path / "cmp")])
    assert code == 0, err
    assert "sweep lubrication/sweep.zarr" in err and "sweep constant/sweep.zarr" in err, err
    assert "2/2" in err


def test_campbell_marks_the_root_that_is_not_a_mode():
    """From 1000 rpm the example's lowest root has damping ratio ~1: the Campbell figure
    draws it as "not a mode"."""
    from gearrotor.analysis.campbell import campbell
    from gearrotor.plots.linear import plot_campbell

    _, system = example()
    ds = campbell(system, np.array([1000.0, 2000.0, 3000.0]) * RPM, n_modes=3)
    apart = ds["damping_ratio"].values >= ds.attrs["critical_damping_limit"]
    assert apart[:, 0].all() and not apart[:, 1:].any()
    gids = {line.get_gid() for line in plot_campbell(ds).axes[0].get_lines()}
    assert "not-a-mode-0" in gids and "mode-0" not in gids and "mode-1" in gids

"""Gear-rotor sweeps end to end: the point function, the CLI commands, stores and figures.

Sizes are tiny on purpose (3 speeds, 20 transient + 10 recorded mesh periods at
32 steps per mesh period, ``--fast``: no Lyapunov exponent): these tests check the
plumbing (continuation state, fixed shapes, identical stores for every executor,
exit codes), not the physics of the bifurcation diagram.  One test runs the
default, with the exponent.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import gearrotor.cli_sweeps  # noqa: F401 - registers the commands on main
from gearrotor.analysis import gear_sweep
from gearrotor.analysis.gear_sweep import (
    ALL_CHANNELS,
    CHANNELS,
    LABELS,
    GearSweepOptions,
    classify_section,
    gear_sweep_schema,
    point_function,
)
from gearrotor.analysis.sweep import SweepError
from gearrotor.cli import main
from gearrotor.io.config import load_config
from gearrotor.io.store import open_sweep
from gearrotor.plots.sweep import FIG7_CHANNELS, plot_bifurcation, plot_response_panels

EXAMPLE = str(Path(__file__).resolve().parents[1] / "examples" / "caes_expander.toml")
TINY = ["--transient", "20", "--record", "10", "--steps-per-period", "32", "--fast"]
SPEEDS = ["--speeds", "4000:6000:3"]


def _invoke(*args: str):
    return CliRunner().invoke(main, list(args))


def _command(*args: str) -> subprocess.CompletedProcess:
    """The command line in a fresh process, as a user runs it.

    In-process (CliRunner) runs inherit pytest's BLAS thread pool: numpy is
    imported before conftest.py can ask for one thread, and a 2-thread OpenBLAS
    rounds differently from the single-threaded Dask workers.  A fresh process
    imports gearrotor first, which asks for single-threaded BLAS.
    """
    code = "import gearrotor.cli_sweeps; from gearrotor.cli import main; main()"
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                          timeout=600, check=False)


def assert_identical(a, b):
    """Bitwise equal variables and coordinates, equal attributes (timing lives elsewhere)."""
    a, b = a.load(), b.load()
    assert sorted(a.variables) == sorted(b.variables)
    for name in a.variables:
        x, y = a[name].values, b[name].values
        assert x.dtype == y.dtype and x.shape == y.shape, name
        if x.dtype.kind in "fiub":
            assert x.tobytes() == y.tobytes(), name
        else:
            assert np.array_equal(x, y), name
        assert a[name].attrs == b[name].attrs, name
    assert a.attrs == b.attrs


@pytest.fixture(scope="module")
def serial_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    result = _command("bifurcation", EXAMPLE, *SPEEDS, *TINY, "--continuation", "both",
                      "-o", str(out), "--serial", "--json")
    assert result.returncode == 0, result.stderr
    return out, json.loads(result.stdout)


def test_point_function_shapes_and_continuation_state():
    """Fixed shapes from the schema; the state's last entry is the step mod T_c, and a
    point restarted from it runs on the same phase grid (whole mesh periods)."""
    config = load_config(EXAMPLE)
    options = GearSweepOptions(steps_per_mesh_period=32, transient=20, record=10,
                               with_lyapunov=False)
    schema = gear_sweep_schema(config, options)
    point = point_function(options)
    result, state = point(config, {}, None)
    values, state = schema.normalise(result, state, where="test")
    assert values["poincare_pinion_y"].shape == (10,)
    assert state.shape == (schema.state_size,)
    assert state[-1] == 30 * 32  # 30 mesh periods from step 0
    assert set(CHANNELS) < set(ALL_CHANNELS)
    assert {"contact_temperature", "thermal_stiffness", "asperity_load_share",
            "film_thickness_pitch", "effective_half_backlash"} < set(ALL_CHANNELS)
    for name in ALL_CHANNELS:
        assert values[f"{name}_min"] <= values[f"{name}_mean"] <= values[f"{name}_max"], name
    again, state2 = point(config, {}, state)
    assert state2[-1] == 2 * 30 * 32
    # deterministic: the same inputs give the same bits
    repeat, state3 = point(config, {}, state)
    assert state3.tobytes() == state2.tobytes()
    assert np.asarray(repeat["poincare_pinion_y"]).tobytes() == \
        np.asarray(again["poincare_pinion_y"]).tobytes()


def test_short_record_is_undetermined_with_the_reason():
    """A quasi-periodic-looking record shorter than 2 T_c (2 x 3741 mesh-period samples)
    with a zero exponent must be "undetermined" with the record-length reason: the
    classifier is given the record length in T_c from the sample count (MODEL.md §16)."""
    n = 500
    samples = np.sin(2 * np.pi * np.sqrt(2) * np.arange(n) * 0.1)  # aperiodic, regular
    verdict = classify_section(samples, teeth=(29, 129), section="mesh_period",
                               zero_one_K=None, lyapunov_exponent=0.01,
                               lyapunov_standard_error=0.01,
                               common_period_duration=1.0, tolerance=1e-6)
    assert verdict.label == "undetermined" and verdict.rule == "lyapunov_zero_short"
    assert "too short" in verdict.reason
    assert verdict.indicators.record_length_in_common_periods == pytest.approx(n / 3741)
    # the same series over > 2 T_c is quasi-periodic
    n = 2 * 3741 + 10
    long = np.sin(2 * np.pi * np.sqrt(2) * np.arange(n) * 0.1)
    verdict = classify_section(long, teeth=(29, 129), section="mesh_period", zero_one_K=None,
                               lyapunov_exponent=0.01, lyapunov_standard_error=0.01,
                               common_period_duration=1.0, tolerance=1e-6)
    assert verdict.label == "quasi-periodic"


def test_default_bifurcation_estimates_the_exponent_and_decides(tmp_path):
    """At the defaults the exponent is on: a 10-mesh-period record cannot show T_c, but the
    converged exponent (the least-damped mode, about -6.5 1/s) is negative beyond its
    error, so both points are periodic with the reason stored, never undetermined."""
    result = _invoke("bifurcation", EXAMPLE, "--speeds", "4000:6000:2", "--transient", "20",
                     "--record", "10", "--steps-per-period", "32", "-o", str(tmp_path),
                     "--serial", "--json")
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    assert summary["counts"]["periodic"] == 2, summary["counts"]
    ds = open_sweep(tmp_path / "sweep.zarr").load()
    assert bool(ds["lyapunov_converged"].all())
    assert bool((ds["lyapunov_intervals"] >= 40).all())
    assert bool((ds["lyapunov_exponent"] + 2 * ds["lyapunov_standard_error"] < 0).all())
    reasons = ds["reason"].attrs["flag_meanings"].split()
    assert {reasons[int(code)] for code in ds["reason"].values.ravel()} == {
        "lyapunov_negative_short"}


def test_options_are_checked():
    with pytest.raises(SweepError, match="section must be one of"):
        GearSweepOptions(steps_per_mesh_period=32, section="wheel")
    with pytest.raises(SweepError, match="record must be an integer >= 1"):
        GearSweepOptions(steps_per_mesh_period=32, record=0)
    with pytest.raises(SweepError, match="holds no sample"):
        gear_sweep_schema(load_config(EXAMPLE), GearSweepOptions(
            steps_per_mesh_period=32, record=10, section="pinion_revolution"))


def test_bifurcation_json_store_and_figures(serial_run):
    out, summary = serial_run
    for key in ("points", "points_done", "counts", "chaotic_intervals", "wall_time_s",
                "points_per_second", "store", "figures", "code_version", "executor"):
        assert key in summary, key
    assert summary["points"] == summary["points_done"] == 6  # 3 speeds x (up, down)
    assert set(summary["counts"]) == set(LABELS)
    assert sum(summary["counts"].values()) == 6
    # 10 mesh-period samples are far below 2 T_c: nothing may be called quasi-periodic
    assert summary["counts"]["undetermined"] == 6
    for stem in ("bifurcation", "response"):
        for suffix in (".png", ".svg"):
            assert (out / f"{stem}{suffix}").stat().st_size > 0
    assert json.loads((out / "summary.json").read_text())["counts"] == summary["counts"]
    ds = open_sweep(out / "sweep.zarr")
    assert ds["poincare_pinion_y"].dims == ("direction", "speed", "section_sample")
    assert ds["speed"].attrs["display_units"] == "rpm"
    np.testing.assert_allclose(ds["record_common_periods"].values, 10 / 3741)


def test_plots_draw_the_store_data(serial_run):
    """The drawn points are the stored samples (µm) at the stored speeds (rpm)."""
    out, _ = serial_run
    ds = open_sweep(out / "sweep.zarr").load()
    fig = plot_bifurcation(ds)
    lines = {line.get_gid(): line for line in fig.axes[0].get_lines()}
    up = lines["bifurcation_undetermined_up"]
    np.testing.assert_allclose(np.sort(up.get_ydata()),
                               np.sort(ds["poincare_pinion_y"].sel(direction="up").values.ravel()
                                       * 1e6))
    np.testing.assert_allclose(np.unique(up.get_xdata()), [4000, 5000, 6000])
    fig = plot_response_panels(ds)
    assert len(fig.axes) == len(FIG7_CHANNELS)
    line = next(x for x in fig.axes[1].get_lines() if x.get_gid() == "mesh_force_mean_down")
    np.testing.assert_allclose(line.get_ydata(),
                               ds["mesh_force_mean"].sel(direction="down").values * 1e-3)


def test_two_workers_write_the_same_store(serial_run, tmp_path):
    out, _ = serial_run
    result = _command("bifurcation", EXAMPLE, *SPEEDS, *TINY, "--continuation", "both",
                      "-o", str(tmp_path), "--workers", "2", "--json")
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["workers"] == 2
    assert_identical(open_sweep(out / "sweep.zarr"), open_sweep(tmp_path / "sweep.zarr"))


def test_plot_command_and_resume(serial_run, tmp_path):
    out, summary = serial_run
    result = _invoke("plot", str(out / "sweep.zarr"), "-o", str(tmp_path), "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.output)["counts"] == summary["counts"]
    assert (tmp_path / "bifurcation.svg").exists() and (tmp_path / "response.png").exists()
    again = _invoke("bifurcation", EXAMPLE, *SPEEDS, *TINY, "--continuation", "both",
                    "-o", str(out), "--serial", "--json", "--resume")
    assert again.exit_code == 0, again.output
    assert json.loads(again.output)["points_skipped"] == 6


def test_sweep_command_over_two_axes(tmp_path):
    result = _invoke("sweep", EXAMPLE, "--param", "operating.speed=4000,6000 rpm",
                     "--param", "lubricant.viscosity=20,40 cP", *TINY, "-o", str(tmp_path),
                     "--serial", "--json")
    assert result.exit_code == 0, result.output
    ds = open_sweep(tmp_path / "sweep.zarr")
    assert ds["done"].dims == ("direction", "speed", "viscosity")
    assert bool(ds["done"].all())
    # thicker oil, thicker film (same speed)
    film = ds["film_thickness_mean"].sel(direction="up")
    assert bool((film.isel(viscosity=1) > film.isel(viscosity=0)).all())


@pytest.mark.parametrize("args, message", [
    (["bifurcation", EXAMPLE, "--speeds", "4000:6000"], "START:STOP:N"),
    (["sweep", EXAMPLE, "--param", "operating.sped=1:2:2 rpm"], "did you mean"),
    (["sweep", EXAMPLE, "--param", "operating.speed=1:2"], "START:STOP:N"),
    (["bifurcation", EXAMPLE, *SPEEDS, "--scheduler", "tcp://127.0.0.1:9", "--timeout", "1"],
     "scheduler"),
    (["bifurcation", EXAMPLE, *SPEEDS, "--serial", "--workers", "2"], "workers"),
])
def test_input_errors_exit_2(tmp_path, args, message):
    result = _invoke(*args, *TINY, "-o", str(tmp_path / "out"))
    assert result.exit_code == 2, result.output
    assert message in result.output
    assert "Traceback" not in result.output


def test_store_of_another_configuration_exit_2(serial_run, tmp_path):
    out, _ = serial_run
    result = _invoke("bifurcation", EXAMPLE, *SPEEDS, *TINY, "--continuation", "both",
                     "--torque", "4000", "-o", str(out), "--serial", "--resume")
    assert result.exit_code == 2, result.output
    assert result.output.startswith("error:")


def test_failing_point_exit_1(tmp_path, monkeypatch):
    def failing(config, coords, initial_state, *, options):
        raise RuntimeError("boom")

    monkeypatch.setattr(gear_sweep, "gear_rotor_point", failing)
    result = _invoke("bifurcation", EXAMPLE, *SPEEDS, *TINY, "-o", str(tmp_path), "--serial")
    assert result.exit_code == 1, result.output
    assert "boom" in result.output


def test_compare_friction_constant_mu_scales_flash_temperature(tmp_path):
    """`compare-friction`: two stores and one figure.  With a constant mu the flash
    temperature follows Blok's sqrt(n) at fixed load (MODEL.md section 12), so doubling
    the speed multiplies it by ~sqrt(2) (the tooth force varies by < 1 %: 2 % tolerance);
    the lubrication-state mu lies between the EHL and boundary values (<= mu_c = 0.1)."""
    result = _invoke("compare-friction", EXAMPLE, "--speeds", "5000:10000:2", "--serial",
                     "--continuation", "off", *TINY, "-o", str(tmp_path), "--json")
    assert result.exit_code == 0, result.output
    out = json.loads(result.output)
    assert out["speeds_rpm"] == pytest.approx([5000.0, 10000.0])
    const = out["constant"]["flash_temperature_max_K"]
    assert const[1] / const[0] == pytest.approx(2**0.5, rel=0.02)
    assert all(0.0 < mu <= 0.1 for mu in out["lubrication"]["friction_coefficient_mean"])
    assert (tmp_path / "compare_friction.png").exists()
    assert (tmp_path / "lubrication" / "sweep.zarr").exists()
    assert (tmp_path / "constant" / "sweep.zarr").exists()


def test_lengths_in_pinion_revolutions(tmp_path):
    """--transient/--record accept pinion revolutions: 2rev = 2 z1 = 58 mesh periods."""
    result = _invoke("bifurcation", EXAMPLE, "--speeds", "5000:6000:2", "--transient", "1rev",
                     "--record", "2rev", "--section", "pinion_revolution",
                     "--steps-per-period", "32", "--continuation", "off", "-o", str(tmp_path),
                     "--serial", "--json", "--fast")
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    assert "record=58;" in summary["code_version"] and "transient=29;" in summary["code_version"]
    ds = open_sweep(tmp_path / "sweep.zarr")
    assert ds.sizes["section_sample"] == 2
    bad = _invoke("bifurcation", EXAMPLE, "--speeds", "5000:6000:2", "--record", "2 laps",
                  "-o", str(tmp_path / "bad"), "--serial")
    assert bad.exit_code == 2 and "pinion revolutions" in bad.output


def test_channel_statistics_take_the_finite_values_and_match_the_schema():
    """Min/mean/max over the finite entries (NaN where none); all NaN without a dataset;
    one value per variable of channel_statistics_variables, in its order."""
    import xarray as xr

    from gearrotor.analysis.gear_sweep import (
        ALL_CHANNELS,
        channel_statistics,
        channel_statistics_variables,
    )

    names = list(ALL_CHANNELS)
    data = {name: ("time", np.array([np.nan, 1.0, 3.0, np.inf])) for name in names}
    data[names[1]] = ("time", np.full(4, np.nan))
    stats = channel_statistics(xr.Dataset(data))
    variables = channel_statistics_variables("the record")
    assert list(stats) == [v.name for v in variables]
    assert [stats[f"{names[0]}_{s}"] for s in ("min", "mean", "max")] == [1.0, 2.0, 3.0]
    assert all(np.isnan(stats[f"{names[1]}_{s}"]) for s in ("min", "mean", "max"))
    assert all(np.isnan(v) for v in channel_statistics(None).values())
    assert variables[0].description == f"min of {names[0]} over the record"
    assert variables[0].unit == ALL_CHANNELS[names[0]]


def test_xu_warning_is_noted_and_other_warnings_pass():
    """noting_xu_extrapolation keeps the Xu warning quiet and reports it; any other warning
    of the run is issued again."""
    import warnings

    from gearrotor.analysis.simulate import noting_xu_extrapolation
    from gearrotor.tribology.friction import XuExtrapolationWarning

    def run():
        warnings.warn("beyond 40 m/s", XuExtrapolationWarning, stacklevel=1)
        warnings.warn("something else", RuntimeWarning, stacklevel=1)
        return "done"

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert noting_xu_extrapolation(run) == ("done", True)
    assert [w.category for w in caught] == [RuntimeWarning]
    assert noting_xu_extrapolation(lambda: 1) == (1, False)

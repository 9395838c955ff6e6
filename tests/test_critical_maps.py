"""Critical viscosity and critical torque searches, sensitivity analysis (Figs. 10, 13, 14).

The bisection and the store plumbing are checked against a point function whose chaotic
set is known exactly (chaos below a speed-dependent viscosity); the commands run end to
end on the example with tiny runs (its response is not chaotic anywhere in these ranges,
so they must report "never_chaotic" and a Q of 0 with the undefined rate said).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from gearrotor.analysis import critical
from gearrotor.analysis.critical import (
    STATUSES,
    CriticalOptions,
    bisect_boundary,
    critical_schema,
)
from gearrotor.analysis.gear_sweep import LABELS, GearSweepOptions
from gearrotor.analysis.sensitivity import chaotic_speed_range, variation_rates
from gearrotor.analysis.sweep import SweepAxis, SweepError, SweepPlan
from gearrotor.cli import main
from gearrotor.io.config import load_config
from gearrotor.io.store import open_sweep
from gearrotor.parallel.executor import run_sweep
from gearrotor.plots.critical import plot_critical_map, plot_sensitivity

EXAMPLE = str(Path(__file__).resolve().parents[1] / "examples" / "caes_expander.toml")
TINY = ["--transient", "20", "--record", "40", "--steps-per-period", "32"]


# ------------------------------------------------------------------ bisection
@pytest.mark.parametrize("side", ["below", "above"])
@pytest.mark.parametrize("scale", ["log", "linear"])
def test_bisection_brackets_a_known_boundary(side, scale):
    boundary = 37.3

    def chaotic(x):
        return x < boundary if side == "below" else x > boundary

    r = bisect_boundary(chaotic, 5.0, 120.0, chaotic_side=side, relative_tolerance=0.01,
                        scale=scale)
    assert r.status == "bracketed"
    assert r.bracket_low <= boundary <= r.bracket_high
    width = (r.bracket_high / r.bracket_low - 1 if scale == "log"
             else (r.bracket_high - r.bracket_low) / r.bracket_high)
    assert width <= 0.01
    # The safe limit is the bracket end on the non-chaotic side.
    assert r.safe_limit == (r.bracket_high if side == "below" else r.bracket_low)
    assert not chaotic(r.safe_limit)
    assert r.values[:2] == (5.0, 120.0) and len(r.values) == len(r.chaotic)
    # log bisection of 120/5 to 1 %: ceil(log2(ln 24 / ln 1.01)) = 9 midpoints
    if scale == "log":
        assert len(r.values) == 2 + math.ceil(math.log2(math.log(24) / math.log(1.01)))


def test_bisection_outcomes_without_a_crossing():
    never = bisect_boundary(lambda x: False, 10.0, 60.0, chaotic_side="below",
                            relative_tolerance=0.05)
    assert (never.status, never.values, never.safe_limit) == ("never_chaotic", (10.0, 60.0),
                                                               10.0)
    assert math.isnan(never.critical)
    always = bisect_boundary(lambda x: True, 10.0, 60.0, chaotic_side="above",
                             relative_tolerance=0.05)
    assert always.status == "always_chaotic" and math.isnan(always.safe_limit)
    capped = bisect_boundary(lambda x: x < 20.0, 10.0, 60.0, chaotic_side="below",
                             relative_tolerance=1e-9, max_evaluations=6)
    assert len(capped.values) == 6 and capped.bracket_low <= 20.0 <= capped.bracket_high


@pytest.mark.parametrize("kwargs", [
    dict(low=0.0, high=1.0), dict(low=2.0, high=1.0), dict(chaotic_side="left"),
    dict(relative_tolerance=0.0), dict(scale="cubic"),
])
def test_bisection_rejects_bad_input(kwargs):
    args = dict(low=1.0, high=2.0, chaotic_side="below", relative_tolerance=0.1) | kwargs
    with pytest.raises(ValueError):
        bisect_boundary(lambda x: False, args.pop("low"), args.pop("high"), **args)


# ------------------------------------------------------------------ point function and store
def fake_run_point(config, coords, initial_state, *, options):
    """Chaotic below eta_c = 1e-5 s * speed [Pa s]: 1.05 cP at 1000 rpm, 4.2 cP at 4000."""
    eta = config.lubricant.viscosity
    boundary = 1e-5 * config.operating.speed
    chaos = eta < boundary
    return {"classification": LABELS.index("chaotic" if chaos else "undetermined"),
            "lyapunov_per_common_period": 1.0 if chaos else -5.0,
            "zero_one_K": 0.99 if chaos else 0.0}, None


def _options(**kw):
    point = GearSweepOptions(steps_per_mesh_period=32)
    return CriticalOptions(**(dict(parameter="lubricant.viscosity", low=1e-3, high=0.1,
                                   chaotic_side="below", point=point,
                                   relative_tolerance=0.02, unit="Pa s") | kw))


def test_options_force_the_lyapunov_exponent_and_check_ranges():
    assert _options().point.with_lyapunov is True
    for bad in (dict(low=0.1, high=0.01), dict(low=-1.0), dict(relative_tolerance=1.5),
                dict(chaotic_side="sideways"), dict(max_evaluations=1)):
        with pytest.raises(SweepError):
            _options(**bad)


def test_critical_sweep_finds_the_boundary_at_every_speed(tmp_path):
    config = load_config(EXAMPLE)
    options = _options()
    speeds = np.array([1000.0, 2000.0, 4000.0]) * np.pi / 30  # boundary 1.0 / 2.1 / 4.2 cP
    plan = SweepPlan((SweepAxis("operating.speed", tuple(speeds), unit="rad/s"),))
    run_sweep(plan, critical.point_function(options, run_point=fake_run_point), config,
              critical_schema(options), store_path=tmp_path / "c.zarr", executor="serial",
              progress=False, code_version=critical.code_version(options))
    ds = open_sweep(tmp_path / "c.zarr").load()
    boundary = 1e-5 * speeds
    assert np.all(ds["status"].values == STATUSES.index("bracketed"))
    assert np.all(ds["bracket_low"].values <= boundary)
    assert np.all(boundary <= ds["bracket_high"].values)
    assert np.all(ds["bracket_high"].values / ds["bracket_low"].values - 1 <= 0.02)
    np.testing.assert_allclose(ds["critical"].values, boundary, rtol=0.01)
    assert ds["critical"].attrs["units"] == "Pa s"
    n = ds["n_evaluations"].values
    assert np.all(n >= 3)
    used = ds["evaluated_value"].values
    assert np.all(np.isfinite(used[0, :n[0]])) and np.all(np.isnan(used[0, n[0]:]))
    classes = ds["evaluated_class"].values[0, :n[0]]
    assert set(classes.tolist()) == {LABELS.index("chaotic"), LABELS.index("undetermined")}
    fig = plot_critical_map(ds, scale=1e3, y_label="critical viscosity [cP]",
                            chaotic_side="below")
    line = [a for a in fig.axes[0].lines if a.get_gid() == "critical"][0]
    np.testing.assert_allclose(line.get_ydata(), ds["critical"].values * 1e3)


# ------------------------------------------------------------------ sensitivity arithmetic
def test_chaotic_speed_range_and_variation_rates():
    speeds = np.linspace(1000, 20000, 20)  # step 1000 rpm
    flags = np.zeros(20, bool)
    flags[4:8] = True  # 5000-8000 rpm: four points
    flags[12] = True
    assert chaotic_speed_range(speeds, flags) == 5000.0
    with pytest.raises(ValueError):
        chaotic_speed_range([1000, 2000, 4000], [True, True, True])
    p, q = variation_rates([0.024, 0.03, 0.036], [3000.0, 5000.0, 1000.0], 0.03)
    np.testing.assert_allclose(p, [0.2, 0.0, 0.2])
    np.testing.assert_allclose(q, [0.4, 0.0, 0.8])
    _, undefined = variation_rates([1.0, 2.0], [0.0, 0.0], 1.0)
    assert np.all(np.isnan(undefined))
    empty = plot_sensitivity({"torque": (np.array([0.0, 1.0]), undefined)})
    assert [t.get_gid() for t in empty.axes[0].texts] == ["undefined_note"]
    fig = plot_sensitivity({"viscosity": (p, q)})
    drawn = [a for a in fig.axes[0].lines if a.get_gid() == "sensitivity_0"][0]
    np.testing.assert_allclose(drawn.get_xdata(), [0.0, 0.2, 0.2])
    np.testing.assert_allclose(drawn.get_ydata(), [0.0, 0.4, 0.8])  # stable order of ties


# ------------------------------------------------------------------ commands on the example
def _invoke(*args):
    return CliRunner().invoke(main, list(args))


def test_critical_viscosity_command_on_the_example(tmp_path):
    result = _invoke("critical-viscosity", EXAMPLE, "--speeds", "5000:7000:2",
                     "--viscosity-range", "10:60", *TINY, "-o", str(tmp_path), "--serial",
                     "--json")
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    assert summary["status"] == ["never_chaotic", "never_chaotic"]
    assert summary["safe_limit"] == [10.0, 10.0]  # every viscosity from 10 cP up is safe
    assert summary["runs"] == 4 and summary["counts"]["chaotic"] == 0
    assert summary["range"] == [10.0, 60.0]
    for key in ("wall_time_s", "points_per_second", "chaotic_intervals", "counts"):
        assert key in summary
    assert (tmp_path / "critical_viscosity.png").stat().st_size > 0
    assert (tmp_path / "critical_viscosity.svg").exists()
    again = _invoke("critical-viscosity", EXAMPLE, "--speeds", "5000:7000:2",
                    "--viscosity-range", "10:60", *TINY, "-o", str(tmp_path), "--serial",
                    "--json", "--resume")
    assert again.exit_code == 0 and json.loads(again.output)["points_skipped"] == 2


def test_critical_torque_command_is_dimensionless(tmp_path):
    result = _invoke("critical-torque", EXAMPLE, "--speeds", "6000:7000:2",
                     "--torque-range", "500:5000", "--rated-torque", "5000", *TINY,
                     "-o", str(tmp_path), "--serial", "--json")
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    assert summary["range"] == [0.1, 1.0]
    assert summary["status"] == ["never_chaotic", "never_chaotic"]
    assert summary["safe_limit"] == [1.0, 1.0]  # every torque up to the rated one is safe
    assert (tmp_path / "critical_torque.png").exists()


def test_sensitivity_command_reports_an_undefined_rate_without_chaos(tmp_path):
    result = _invoke("sensitivity", EXAMPLE, "--speeds", "5000:7000:3", "--variations", "0.5",
                     "--parameters", "viscosity", *TINY, "-o", str(tmp_path), "--serial",
                     "--json")
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    entry = summary["parameters"]["viscosity"]
    assert entry["values"] == pytest.approx([15.0, 30.0, 45.0])
    assert entry["chaotic_range_rpm"] == [0.0, 0.0, 0.0]
    assert all(v is None for v in entry["chaotic_range_rate"])  # NaN: Q0 = 0
    assert "no chaotic speed" in summary["note"]
    assert (tmp_path / "sensitivity.png").exists()
    assert (tmp_path / "viscosity" / "sweep.zarr").exists()


@pytest.mark.parametrize("args, message", [
    (["critical-viscosity", EXAMPLE, "--speeds", "5000:7000:2", "--viscosity-range", "60:10"],
     "0 < LO < HI"),
    (["critical-viscosity", EXAMPLE, "--speeds", "5000:7000:2", "--viscosity-range", "10"],
     "LO:HI"),
    (["critical-torque", EXAMPLE, "--speeds", "5000:7000:2", "--torque-range", "1:2",
      "--rated-torque", "-5"], "rated-torque"),
    (["sensitivity", EXAMPLE, "--speeds", "5000:7000:2", "--variations", "1.5"], "(0, 1)"),
    (["sensitivity", EXAMPLE, "--speeds", "5000:7000:2", "--parameters", "speed"],
     "viscosity and/or torque"),
])
def test_map_commands_reject_bad_input_with_exit_2(tmp_path, args, message):
    result = _invoke(*args, "-o", str(tmp_path / "out"), "--serial")
    assert result.exit_code == 2, result.output
    assert message in result.output
    assert not (tmp_path / "out" / "critical.zarr").exists()

"""The pieces the command modules share (gearrotor.cli_common, the API's input checks)
keep the wording each command printed before they were shared: the note on a stale
store, the sensitivity options, the run-up commands' node and executor messages."""

from __future__ import annotations

import json
import time
import warnings
from pathlib import Path

import pytest
from click.testing import CliRunner

import gearrotor as gr
from gearrotor.cli import main
from gearrotor.cli_common import rerun_if_stale, write_json, write_sweep
from gearrotor.cli_input import collect_warnings

EXAMPLE = str(Path(__file__).resolve().parents[1] / "examples" / "caes_expander.toml")


def test_a_sweep_summary_holds_its_own_warnings_then_the_recorded_ones(tmp_path):
    """write_sweep (the summary.json of every sweep command, the critical maps' and the
    sensitivity's too) keeps the result's own warnings and adds those recorded while the
    command ran, each once: the list the command prints under --json."""

    class Result:
        summary = {"points": 2, "warnings": ["speed 2: undetermined", "seen twice"]}

        def figures(self):
            return {}

    with collect_warnings():
        warnings.warn("seen twice", stacklevel=1)
        warnings.warn("a regression out of its range", stacklevel=1)
        summary = write_sweep(Result(), tmp_path)
    expected = ["speed 2: undetermined", "seen twice", "a regression out of its range"]
    assert summary["warnings"] == expected
    assert json.loads((tmp_path / "summary.json").read_text()) == {
        "points": 2, "figures": [], "warnings": expected}
    assert Result.summary["warnings"] == ["speed 2: undetermined", "seen twice"]
    # the operating map's summary.json also carries its wall time, the figures included
    later = tmp_path / "map"
    later.mkdir()
    summary = write_sweep(Result(), later, started=time.perf_counter() - 5.0)
    assert summary["wall_time_s"] >= 5.0
    assert json.loads((later / "summary.json").read_text())["wall_time_s"] == pytest.approx(
        summary["wall_time_s"])


@pytest.mark.parametrize("what", ["the diagram", "the map"])
def test_a_stale_store_is_kept_aside_with_a_note(tmp_path, capsys, what):
    """The first run finds a store of another sweep: it is renamed .stale-N (the next free
    N) with the note of `gearrotor run`, and the run is made again."""
    store = tmp_path / "sweep.zarr"
    store.mkdir()
    (tmp_path / "sweep.zarr.stale-1").mkdir()
    calls = []

    def run():
        calls.append(1)
        if len(calls) == 1:
            raise gr.StoreMismatchError("another sweep", reason="the grid changed")
        return {"done": True}

    assert rerun_if_stale(run, store, what) == {"done": True}
    assert len(calls) == 2
    assert (tmp_path / "sweep.zarr.stale-2").is_dir() and not store.exists()
    assert capsys.readouterr().err == (
        f"note: {store} cannot be resumed (the grid changed); kept as "
        f"{tmp_path / 'sweep.zarr.stale-2'}, computing {what} again\n")


def test_write_json_writes_nan_as_null_and_ends_the_line(tmp_path):
    write_json(tmp_path / "summary.json", {"a": float("nan"), "b": [1.5, float("inf")]})
    text = (tmp_path / "summary.json").read_text()
    assert text.endswith("}\n") and json.loads(text) == {"a": None, "b": [1.5, None]}


@pytest.mark.parametrize(("value", "message"), [
    ("0,1.5", "variations must be rates in (0, 1), got '0,1.5'"),
    ("a,b", "variations must be rates like 0.1,0.2,0.3, got 'a,b'"),
    ("", "variations must be rates like 0.1,0.2,0.3, got ''"),
    ((0.2, 2.0), "variations must be rates in (0, 1), got (0.2, 2.0)"),
])
def test_sensitivity_variations_say_what_is_wrong(value, message):
    with pytest.raises(gr.InputError) as err:
        gr.sensitivity_variations(value)
    assert str(err.value) == message and err.value.key == "variations"


@pytest.mark.parametrize(("value", "message"), [
    ("viscosity,pressure", "parameters must list viscosity and/or torque, got "
                           "'viscosity,pressure'"),
    (["torque", "torque"], "parameters must list viscosity and/or torque, got "
                           "['torque', 'torque']"),
    (",", "parameters must list viscosity and/or torque, got ','"),
])
def test_sensitivity_parameters_say_what_is_wrong(value, message):
    with pytest.raises(gr.InputError) as err:
        gr.sensitivity_parameters(value)
    assert str(err.value) == message and err.value.key == "parameters"


def test_sensitivity_checks_accept_text_and_sequences_alike():
    assert gr.sensitivity_variations("0.4, 0.2,0.4") == gr.sensitivity_variations(
        [0.2, 0.4]) == [0.2, 0.4]
    assert gr.sensitivity_parameters(" torque ,viscosity") == gr.sensitivity_parameters(
        ("torque", "viscosity")) == ["torque", "viscosity"]


def _error(*args: str) -> str:
    result = CliRunner().invoke(main, list(args))
    assert result.exit_code == 2, result.output
    return result.stderr.strip()


def test_sensitivity_options_name_the_option(tmp_path):
    out = str(tmp_path / "out")
    base = ["sensitivity", EXAMPLE, "--speeds", "100:2000:3", "-o", out]
    assert _error(*base, "--variations", "0,1.5") == (
        "error: --variations must be rates in (0, 1), got '0,1.5'")
    assert _error(*base, "--variations", "a,b") == (
        "error: --variations must be rates like 0.1,0.2,0.3, got 'a,b'")
    assert _error(*base, "--parameters", "torque,torque") == (
        "error: --parameters must list viscosity and/or torque, got 'torque,torque'")
    assert not Path(out).exists()


def test_runup_messages_of_nodes_and_executor(tmp_path):
    """The wording of the run-up commands' own checks (they differ from the API's
    ``nodes must be global nodes ...`` and from the sweep commands' executor message)."""
    out = str(tmp_path / "out")
    ramp = ["--from", "1000", "--to", "2000"]
    assert _error("runup", EXAMPLE, *ramp, "--rate", "500", "--node", "0", "-o", out) == (
        "error: --node must be a global node in 1..27, got 0")
    assert _error("runup-rates", EXAMPLE, "--rates", "100", *ramp, "--node", "99",
                  "-o", out) == "error: --node must be a global node in 1..27, got 99"
    assert _error("runup-rates", EXAMPLE, "--rates", "100", *ramp, "--serial",
                  "--scheduler", "tcp://127.0.0.1:1", "-o", out) == (
        "error: --serial and --scheduler exclude each other")
    assert not Path(out).exists()


def test_mesh_and_simulate_share_the_operating_point_options():
    def options(name):
        return {p.name: (p.help, p.type) for p in main.commands[name].params
                if p.name in ("speed", "torque", "viscosity")}

    assert options("mesh") == options("simulate")
    assert set(options("mesh")) == {"speed", "torque", "viscosity"}


def test_a_failing_rate_of_runup_rates_exits_1_with_its_message(tmp_path, monkeypatch):
    """A rate whose run fails (a SweepPointError of the sweep) is reported like a failed
    point of every sweep command: its message on stderr, exit code 1."""
    import gearrotor.analysis.runup as runup

    def failing(*args, **kwargs):
        raise RuntimeError("boom")

    monkeypatch.setattr(runup, "rate_point", failing)
    result = CliRunner().invoke(main, ["runup-rates", EXAMPLE, "--rates", "500", "--from",
                                       "1000", "--to", "2000", "--serial",
                                       "-o", str(tmp_path / "out")])
    assert result.exit_code == 1, result.output
    assert result.stderr.startswith("error: ") and "boom" in result.stderr

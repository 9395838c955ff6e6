"""The report of `gearrotor reproduce`: verdict rules, rendering, Fig. 5 signs, end to end.

The rendering tests feed :func:`build_sections` small synthetic results (no
simulation), so the template and every verdict rule are checked in the default suite;
the end-to-end run of the command is marked slow.
"""

from __future__ import annotations

import json
import struct
import subprocess
import sys
import zlib
from html.parser import HTMLParser
from pathlib import Path

import pytest

from gearrotor.report import verdicts as v
from gearrotor.report.render import (
    BEGIN,
    END,
    render_html,
    render_markdown,
    render_validation,
    replace_between_markers,
)
from gearrotor.report.sections import build_sections, verdict_counts

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "caes_expander.toml"
FIGURES = ("Fig. 2", "Fig. 4b", "Fig. 5", "Fig. 6", "Fig. 7", "Fig. 8", "Fig. 9", "Fig. 10",
           "Fig. 11", "Fig. 12", "Fig. 13", "Fig. 14", "Central claim")


# ------------------------------------------------------------------------------ rules
def test_rules_on_both_sides_of_their_thresholds():
    """Each rule flips where its stated threshold says (synthetic numbers)."""
    assert v.relative_match(15500 * 1.049, 15500, 0.05) == v.AGREES
    assert v.relative_match(15500 * 1.051, 15500, 0.05) == v.DISAGREES
    assert v.relative_match(None, 15500, 0.05) == v.NOT_COMPARABLE
    assert v.rises_with_speed([1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]) == v.AGREES
    # one falling step in 10 is allowed (90 %), two are not
    assert v.rises_with_speed([1, 2, 3, 4, 5, 6, 7, 8, 9, 8.5, 11]) == v.AGREES
    assert v.rises_with_speed([1, 2, 3, 4, 5, 6, 7, 6.5, 9, 8.5, 11]) == v.DISAGREES
    assert v.falls_with_speed([1, 2, 3, 4], [1.0, 1.0, 0.8, 0.8], 2.5) == v.AGREES
    assert v.falls_with_speed([1, 2, 3, 4], [1.0, 1.0, 0.81, 0.81], 2.5) == v.DISAGREES
    assert v.rises_then_falls([1, 10, 9]) == v.AGREES
    assert v.rises_then_falls([1, 10, 9.1]) == v.DISAGREES
    assert v.rises_then_falls([1, 2]) == v.NOT_COMPARABLE
    assert v.similar_to([1.2], [1.0]) == v.AGREES
    assert v.similar_to([1.21], [1.0]) == v.DISAGREES
    assert v.chaos_in_band([1, 2, 3, 4], [True, True, False, False], (1.5, 3)) == v.AGREES
    assert v.chaos_in_band([1, 2, 3, 4], [True, True, True, False], (2.5, 3)) == v.DISAGREES
    assert v.no_chaos_improvement([False], [True]) == v.AGREES
    assert v.no_chaos_improvement([True], [True]) == v.DISAGREES
    assert v.peak_location([3000, 5000], [10, 60], (4000, 7000), (30, 120)) == v.AGREES
    assert v.peak_location([3000, 5000], [60, 10], (4000, 7000), (30, 120)) == v.DISAGREES
    assert v.peak_location([3000, 5000], [1.0, 0.05], (4000, 7000), (0, 0.1),
                           largest=False) == v.AGREES
    assert v.combine([v.AGREES, v.NOT_COMPARABLE]) == v.NOT_COMPARABLE
    assert v.combine([]) == v.NOT_COMPARABLE


# ------------------------------------------------------------------- synthetic results
def _png() -> bytes:
    """A valid 1x1 grey PNG, built by hand."""
    def chunk(kind: bytes, body: bytes) -> bytes:
        return (struct.pack(">I", len(body)) + kind + body
                + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 1, 1, 8, 0, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(b"\x00\x80")) + chunk(b"IEND", b""))


def _series(chaotic, film, mu, flash, force):
    speeds = [1000.0, 4000.0, 6000.0, 10000.0, 20000.0]
    return {"speeds_rpm": speeds, "chaotic": chaotic,
            "classes": ["chaotic" if c else "periodic" for c in chaotic],
            "film_thickness_min": film, "friction_coefficient_mean": mu,
            "flash_temperature_max": flash, "tooth_force_mean": force,
            "reasons": ["lyapunov_positive" if c else "recurrence" for c in chaotic],
            "contact_fraction": [1.0] * 5,
            "lyapunov_exponent": [2.0 if c else -6.5 for c in chaotic],
            "lyapunov_standard_error": [0.05] * 5,
            "lyapunov_per_common_period": [2.0 if c else -8.0 for c in chaotic],
            "lyapunov_converged": [True] * 5, "lyapunov_intervals": [40] * 5}


def synthetic_results() -> tuple[dict, dict]:
    """Results shaped like run_analyses' output, built so each verdict is known."""
    base = _series([False, False, True, False, False], [0.5e-6, 1e-6, 1.5e-6, 2e-6, 4e-6],
                   [0.1, 0.1, 0.09, 0.04, 0.03], [50, 90, 110, 80, 60], [4e4] * 5)
    visc = _series([False] * 5, [0.8e-6, 1.6e-6, 2.4e-6, 3.2e-6, 6e-6],
                   [0.08, 0.07, 0.06, 0.03, 0.02], [40, 70, 80, 60, 50], [4e4] * 5)
    torque = _series([False] * 5, [0.55e-6, 1.1e-6, 1.6e-6, 2.1e-6, 4.2e-6],
                     [0.1, 0.1, 0.09, 0.04, 0.03], [30, 50, 60, 45, 35], [2e4] * 5)
    compare = {"lubrication": {"speeds_rpm": base["speeds_rpm"],
                               "flash_temperature_max": [50, 90, 110, 80, 60],
                               "friction_coefficient_mean": [0.1, 0.1, 0.09, 0.04, 0.03]},
               "constant": {"speeds_rpm": base["speeds_rpm"],
                            "flash_temperature_max": [50, 60, 70, 90, 120],
                            "friction_coefficient_mean": [0.08] * 5}}
    links = [{"cause": "speed", "effect": "film_thickness", "expected": 1, "perturb": "speed",
              "source": "Eq. 13", "sign": 1, "derivative": 2e-9},
             {"cause": "film_thickness", "effect": "friction_coefficient", "expected": -1,
              "perturb": "viscosity", "source": "Sect. 4", "sign": 1, "derivative": 1.4e3}]
    data = {
        "fig2": {"speed_rpm": 5000.0, "torque_N_m": 5000.0, "stiffness_min": 2.9e9,
                 "stiffness_mean": 3.0e9, "stiffness_max": 3.1e9, "damping_min": 9.9e3,
                 "damping_mean": 1.0e4, "damping_max": 1.01e4, "correlation": 0.999},
        "fig4": {"node": 1, "peak_speed_rpm": 15250.0, "peak_amplitude_m": 2e-5},
        "fig5": {"speed_rpm": 5000.0, "torque_N_m": 5000.0, "viscosity_cP": 30.0,
                 "links": links},
        "bifurcation_base": base, "bifurcation_viscosity_60": visc,
        "bifurcation_torque_2500": torque,
        "critical_viscosity": {"speeds_rpm": [1000.0, 5000.0, 10000.0],
                               "critical": [10.0, 55.0, None],
                               "status": ["bracketed", "bracketed", "never_chaotic"],
                               "status_counts": {"bracketed": 2, "never_chaotic": 1,
                                                 "always_chaotic": 0},
                               "range": [5.0, 100.0], "unit": "cP", "runs": 12},
        "critical_torque": {"speeds_rpm": [1000.0, 5000.0, 10000.0],
                            "critical": [None, None, None],
                            "status": ["never_chaotic"] * 3,
                            "status_counts": {"bracketed": 0, "never_chaotic": 3,
                                              "always_chaotic": 0},
                            "range": [0.05, 2.0], "unit": "x rated torque", "runs": 6},
        "sensitivity": {"variations": [0.4], "base_chaotic_range_rpm": {"viscosity": 0.0,
                                                                        "torque": 0.0},
                        "parameters": {name: {"base_value": 1.0, "unit": "-",
                                              "values": [0.6, 1.0, 1.4],
                                              "chaotic_range_rpm": [0.0, 0.0, 0.0],
                                              "parameter_rate": [0.4, 0.0, 0.4],
                                              "chaotic_range_rate": [None, None, None]}
                                       for name in ("viscosity", "torque")}},
        "compare_friction_continuous": compare,
    }
    figures = {key: ["unused"] for key in ("fig2", "fig4", "bifurcation_base")}
    return data, figures


EXPECTED = {"Fig. 2": v.AGREES, "Fig. 4b": v.AGREES, "Fig. 5": v.DISAGREES,
            "Fig. 6": v.AGREES, "Fig. 8": v.AGREES, "Fig. 10": v.AGREES,
            "Fig. 11": v.AGREES, "Fig. 13": v.DISAGREES, "Fig. 14": v.NOT_COMPARABLE,
            "Central claim": v.AGREES}


def test_sections_apply_the_rules_to_synthetic_results():
    data, figures = synthetic_results()
    sections = {s.figure: s for s in build_sections(data, figures)}
    assert tuple(sections) == FIGURES
    for figure, verdict in EXPECTED.items():
        assert sections[figure].verdict == verdict, figure
    # Fig. 7: film rises, μ falls above the split, ΔT_fl peaks inside: all three agree
    assert [c.verdict for c in sections["Fig. 7"].checks] == [v.AGREES] * 3
    # Fig. 12: tooth force and flash temperature lower, μ the same
    assert [c.verdict for c in sections["Fig. 12"].checks] == [v.AGREES] * 3
    # a missing analysis is "not computed", not a verdict on the paper
    data.pop("fig4")
    again = {s.figure: s for s in build_sections(data)}
    assert again["Fig. 4b"].verdict == v.NOT_COMPARABLE
    assert "not computed" in again["Fig. 4b"].checks[0].model


def test_the_numbers_of_the_text_come_from_the_results():
    data, _ = synthetic_results()
    data["fig4"]["peak_speed_rpm"] = 12345.0
    fig4 = next(s for s in build_sections(data) if s.figure == "Fig. 4b")
    assert "12345 rpm" in fig4.checks[0].model
    assert fig4.verdict == v.DISAGREES


class _Collector(HTMLParser):
    def __init__(self):
        super().__init__()
        self.sections, self.images, self.stack = [], [], []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "section" and "data-figure" in attrs:
            self.sections.append((attrs["data-figure"], attrs["data-verdict"]))
        if tag == "img":
            self.images.append(attrs["src"])
        if tag not in ("img", "meta", "br"):
            self.stack.append(tag)

    def handle_endtag(self, tag):
        assert self.stack and self.stack[-1] == tag, f"</{tag}> closes <{self.stack[-1:]}>"
        self.stack.pop()


def _provenance():
    return {"config_path": "x.toml", "config_sha256": "0" * 64, "config_text": "a = 1 < 2",
            "version": "0.1.0", "git_commit": None, "command": "gearrotor reproduce x.toml",
            "wall_time_s": 1.5, "options": {"preset": "quick"}, "machine": "test",
            "load_before": [1.0, 1.0, 1.0], "load_after": [1.0, 1.0, 1.0],
            "commands": [{"step": "fig2_mesh", "command": "gearrotor mesh", "wall_time_s": 1.0,
                          "points_computed": 0}],
            "steps": [{"step": "Fig. 2: mesh stiffness and damping", "wall_time_s": 1.0}]}


def test_html_parses_has_every_section_and_embeds_the_figures(tmp_path):
    data, figures = synthetic_results()
    sections = build_sections(data, figures)
    png = tmp_path / "f.png"
    png.write_bytes(_png())
    html = render_html(sections, _provenance(), {"fig2": png, "bifurcation_base": png})
    parser = _Collector()
    parser.feed(html)
    parser.close()
    assert parser.stack == ["html"] or parser.stack == []
    assert [f for f, _ in parser.sections] == list(FIGURES)
    assert dict(parser.sections)["Fig. 14"] == v.NOT_COMPARABLE
    assert parser.images and all(src.startswith("data:image/png;base64,")
                                 for src in parser.images)
    assert "http://" not in html and "https://" not in html
    assert "a = 1 &lt; 2" in html  # the configuration text is escaped
    counts = verdict_counts(sections)
    assert f"{counts['agrees']} agree, {counts['disagrees']} disagree" in html


def test_markdown_carries_the_same_sections_and_verdicts():
    data, figures = synthetic_results()
    sections = build_sections(data, figures)
    md = render_markdown(sections, _provenance(), {"fig2": "figures/fig2.png"})
    for section in sections:
        assert f"## {section.figure}: " in md
        assert f"Verdict of the section: **{section.verdict}**" in md
    assert "![Fig. 2: fig2](figures/fig2.png)" in md
    part = render_validation(sections, _provenance())
    assert part.startswith(BEGIN) and part.endswith(END)
    doc = replace_between_markers(f"intro\n{BEGIN}\nold\n{END}\ntail\n", part)
    assert doc.startswith("intro\n") and doc.endswith("\ntail\n") and "old" not in doc


def test_undetermined_speeds_make_a_missing_chaos_not_comparable():
    """No chaotic speed disproves the paper only when every speed was decided."""
    data, figures = synthetic_results()
    data["bifurcation_base"]["chaotic"] = [False] * 5
    data["bifurcation_base"]["classes"] = ["periodic"] * 4 + ["undetermined"]
    data["bifurcation_viscosity_60"]["classes"] = ["periodic"] * 4 + ["undetermined"]
    sections = {s.figure: s for s in build_sections(data, figures)}
    assert sections["Fig. 6"].verdict == v.NOT_COMPARABLE
    assert sections["Fig. 8"].verdict == v.NOT_COMPARABLE
    data["bifurcation_base"]["classes"] = ["periodic"] * 5
    assert {s.figure: s for s in build_sections(data)}["Fig. 6"].verdict == v.DISAGREES
    # a critical map with undetermined speeds and no boundary is not a disagreement
    data["critical_torque"]["status_counts"] = {"never_chaotic": 2, "undetermined": 1}
    assert {s.figure: s for s in build_sections(data)}["Fig. 13"].verdict == v.NOT_COMPARABLE


def test_sect4_tables_carry_the_chaos_indicators():
    """The diagrams table prints the classes, the deciding rule, λ ± SE and λ·T_c of the
    results; the validation part and both reports print the tables."""
    from gearrotor.report.tables import sect4_tables

    data, figures = synthetic_results()
    tables = {t.key: t for t in sect4_tables(data)}
    assert list(tables) == ["diagrams", "maps", "sensitivity", "friction"]
    base = tables["diagrams"].rows[0]
    assert base[:4] == ("5000 N m, 30 cP", "periodic 4, chaotic 1",
                        "recurrence 4, lyapunov_positive 1", "6000")
    assert base[4] == "-6.5 ± 0.05 … 2 ± 0.05" and base[5] == "-8 to 2"
    assert base[6] == "5 of 5"
    sections = build_sections(data, figures)
    part = render_validation(sections, _provenance(), list(tables.values()))
    assert "| 5000 N m, 30 cP | periodic 4, chaotic 1 |" in part
    assert "| fig2_mesh | `gearrotor mesh` | 1.0 | 0 |" in part
    md = render_markdown(sections, _provenance(), {}, list(tables.values()))
    assert "recurrence 4, lyapunov_positive 1" in md
    del data["sensitivity"], data["compare_friction_continuous"]
    assert [t.key for t in sect4_tables(data)] == ["diagrams", "maps"]


def test_only_names_the_steps_of_its_sections():
    from gearrotor.report.runner import ReproduceOptions, steps_of

    assert steps_of(("fig9",)) == {"bifurcation_base", "bifurcation_viscosity_60"}
    assert len(steps_of(None)) == 11
    with pytest.raises(ValueError, match="fig3"):
        ReproduceOptions(only=("fig3",))


# --------------------------------------------------------------------------- Fig. 5
def test_fig5_signs_of_the_composed_mesh_model():
    """Signs that the model's equations fix: h_min rises with speed and viscosity (Eq. 13,
    (η0 u)^0.7), b_eff = b_n − e_T (dB/dA = −1 up to the difference's round-off), P rises
    with F_m at fixed speed; and a perturbation that cannot move a link gives 0."""
    from gearrotor.io.config import load_config
    from gearrotor.report.influence import INFLUENCE_LINKS, InfluenceLink, influence_signs

    config = load_config(EXAMPLE)
    links = {(s.link.cause, s.link.effect, s.link.perturb): s for s in influence_signs(config)}
    assert len(links) == len(INFLUENCE_LINKS)
    assert links[("speed", "film_thickness", "speed")].sign == 1
    assert links[("viscosity", "film_thickness", "viscosity")].sign == 1
    backlash = links[("thermal_thickening", "effective_half_backlash", "viscosity")]
    assert backlash.derivative == pytest.approx(-1.0, abs=1e-6)
    assert links[("mesh_force", "tooth_force", "deflection")].sign == 1
    # the viscosity does not enter the deflection-only perturbation: viscosity unmoved
    still = influence_signs(config, links=(InfluenceLink(
        "viscosity", "film_thickness", 1, "deflection", source="test"),))
    assert still[0].sign == 0
    with pytest.raises(ValueError, match="relative_step"):
        influence_signs(config, relative_step=0.5)


# ------------------------------------------------------------------------------- CLI
@pytest.mark.parametrize(("options", "starts"), [
    (["--map-speeds", "5:1:3"], "error: --map-speeds"),
    (["--serial", "--workers", "2"], "error: --serial and --workers"),
    (["--validation-md", "no-such-file.md"], "error: --validation-md"),
])
def test_bad_options_exit_2_and_write_nothing(tmp_path, options, starts):
    out = tmp_path / "rep"
    done = subprocess.run([sys.executable, "-m", "gearrotor", "reproduce", str(EXAMPLE), "-o",
                           str(out), *options], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 2
    assert done.stderr.startswith(starts) and done.stderr.count("\n") == 1
    assert not out.exists()


def test_paper_load_sharing_configuration(tmp_path):
    """The friction comparison's second case differs from the example by the load sharing,
    and the model the report runs it on is the same sweep as the written file (the store's
    identity drops the leading comment, which names the file)."""
    import gearrotor as gr
    from gearrotor.io.config import config_to_toml_text, load_config
    from gearrotor.io.store import _canonical_config
    from gearrotor.report.steps import paper_load_sharing_config

    path = paper_load_sharing_config(EXAMPLE, tmp_path)
    written, original = load_config(path), load_config(EXAMPLE)
    assert written.tribology.load_sharing == "paper"
    assert original.tribology.load_sharing == "continuous"
    assert written.gear == original.gear and written.operating == original.operating
    model = gr.load(EXAMPLE).with_values(**{"tribology.load_sharing": "paper"})
    assert _canonical_config(config_to_toml_text(model.config)) == _canonical_config(
        config_to_toml_text(written))


class _Drawn:
    """A result whose figures() counts its calls (one line on a figure of its data)."""

    def __init__(self, ds):
        self.ds, self.calls = ds, 0

    def figures(self):
        from matplotlib.figure import Figure

        self.calls += 1
        fig = Figure(figsize=(2, 1.5))
        fig.subplots().plot(self.ds["y"].values)
        return {"line": fig, "other": Figure(figsize=(1, 1))}


def test_figures_are_drawn_again_only_when_their_data_changed(tmp_path):
    """write_figures draws a figure on the first call, not on a second one with the same
    data, again when a value of its dataset changes, when its file is gone or when the
    resolution or the formats change; the drawing function runs once per result."""
    import xarray as xr

    from gearrotor.report.figures import MANIFEST, FigureSource, write_figures

    ds = xr.Dataset({"y": ("x", [1.0, 2.0, 3.0])})
    result = _Drawn(ds)
    sources = {"a": FigureSource(result, "line", (ds,)), "b": FigureSource(result, "other", ())}
    pngs, drawn, _ = write_figures(sources, tmp_path, dpi=100)
    assert drawn == ["a", "b"] and result.calls == 1
    assert pngs["a"].read_bytes().startswith(b"\x89PNG") and not (tmp_path / "a.svg").exists()
    assert set(json.loads((tmp_path / MANIFEST).read_text())) == {"a", "b"}
    assert write_figures(sources, tmp_path, dpi=100)[1] == []
    changed = ds.copy(deep=True)
    changed["y"].values[1] = 2.5
    sources["a"] = FigureSource(result, "line", (changed,))
    assert write_figures(sources, tmp_path, dpi=100)[1] == ["a"]
    (tmp_path / "b.png").unlink()
    assert write_figures(sources, tmp_path, dpi=100)[1] == ["b"]
    assert write_figures(sources, tmp_path, dpi=120)[1] == ["a", "b"]
    assert write_figures(sources, tmp_path, dpi=120, svg=True)[1] == ["a", "b"]
    assert (tmp_path / "a.svg").exists()


def test_a_complete_store_is_read_without_the_cluster(tmp_path):
    """A step whose stores are all complete runs in this process (no cluster started); an
    incomplete or missing store asks for the cluster."""
    import gearrotor as gr
    from gearrotor.report.runner import ReproduceOptions
    from gearrotor.report.steps import StepContext, diagram

    model = gr.load(EXAMPLE)
    asked = []
    options = ReproduceOptions(diagram_speeds="6000:6000:1")

    def cluster():
        asked.append(1)
        return "serial"  # the points of this test run here all the same

    ctx = StepContext(model, tmp_path, options, cluster=cluster)
    first = diagram("base")(ctx)
    assert asked == [1] and first.calls[0]["points_computed"] == 1
    again = diagram("base")(ctx)
    assert asked == [1] and again.calls[0]["points_computed"] == 0
    assert again.data == first.data


def _check_report(out: Path, summary: dict) -> None:
    """report.html parses, has a section and a verdict per figure and embeds its figures;
    report.md has the same sections."""
    assert set(summary["section_verdicts"]) == set(FIGURES)
    assert all(s in v.VERDICTS for s in summary["section_verdicts"].values())
    parser = _Collector()
    parser.feed((out / "report.html").read_text())
    parser.close()
    assert [f for f, _ in parser.sections] == list(FIGURES)
    assert [verdict for _, verdict in parser.sections] == [
        summary["section_verdicts"][f] for f in FIGURES]
    assert parser.images and all(src.startswith("data:image/png;base64,")
                                 for src in parser.images)
    md = (out / "report.md").read_text()
    assert all(f"## {f}: " in md for f in FIGURES)


def _reproduce(out: Path, *options: str) -> dict:
    done = subprocess.run([sys.executable, "-m", "gearrotor", "reproduce", str(EXAMPLE), "-o",
                           str(out), "--json", *options], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout)


def test_reproduce_one_diagram_point_end_to_end(tmp_path):
    """The command on a reduced grid (Fig. 6 only, one speed: the Bode and one bifurcation
    point): the same properties as the --quick test below; the second run computes no
    sweep point (its summary counts 0), starts no cluster, draws no figure (the files are
    those of the first run) and keeps the verdicts; a serial run gives the same report."""
    out = tmp_path / "rep"
    options = ("--only", "fig6", "--diagram-speeds", "6000:6000:1")
    first = _reproduce(out, *options)
    _check_report(out, first)
    assert first["points_computed"] == 1 and first["cluster_started"]
    computed = {c["step"]: c["points_computed"] for c in first["commands"]}
    assert computed == {"fig4_bode": 0, "bifurcation_base": 1}
    drawn = {s["key"]: s["figures_drawn"] for s in first["steps"]}
    assert drawn == {"fig4": ["fig4"], "bifurcation_base": ["bifurcation_base",
                                                            "response_base"]}
    assert first["figures_drawn"] == 3
    assert sorted(p.name for p in (out / "figures").glob("*.png")) == [
        "bifurcation_base.png", "fig4.png", "response_base.png"]
    assert not list((out / "figures").glob("*.svg")) and not list(out.rglob("*.svg"))
    assert first["section_verdicts"]["Fig. 2"] == v.NOT_COMPARABLE  # not computed
    html = (out / "report.html").read_text()
    assert "not computed" in html and "λ from" in html
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "figures").glob("*.png")}
    second = _reproduce(out, *options)
    assert second["points_computed"] == 0 and second["figures_drawn"] == 0
    assert not second["cluster_started"]
    assert {p.name: p.stat().st_mtime_ns for p in (out / "figures").glob("*.png")} == stamps
    assert second["section_verdicts"] == first["section_verdicts"]
    assert [s["step"] for s in second["steps"]] == [s["step"] for s in first["steps"]]
    serial = _reproduce(tmp_path / "serial", *options, "--serial")
    assert serial["verdicts"] == first["verdicts"] and not serial["cluster_started"]

    def sections(path):
        text = (path / "report.md").read_text()  # the sections, not the command line
        return text[text.index("\n## "):text.index("## Provenance")]

    assert sections(tmp_path / "serial") == sections(out)


@pytest.mark.slow
def test_reproduce_quick_end_to_end(tmp_path):
    """The command on the example with --quick: report.html parses, every figure has a
    section, a verdict and (where it has one) an embedded figure; the second run reuses
    the stores: it computes no sweep point (its summary counts 0)."""
    out = tmp_path / "rep"
    summary = _reproduce(out, "--quick")
    _check_report(out, summary)
    parser = _Collector()
    parser.feed((out / "report.html").read_text())
    assert len(parser.images) >= 12
    assert summary["points_computed"] > 0
    second = _reproduce(out, "--quick")
    assert second["section_verdicts"] == summary["section_verdicts"]
    assert second["points_computed"] == 0 and second["figures_drawn"] == 0
    assert not second["cluster_started"]
    sweeps = [c for c in second["commands"] if "--resume" in c["command"]]
    assert len(sweeps) == 8 and not any(c["points_computed"] for c in sweeps)


def test_every_sweep_step_has_its_place_in_the_order_on_a_cluster():
    """The steps that run at once start in AT_ONCE_ORDER: it names each sweep step once."""
    from gearrotor.report.runner import AT_ONCE_ORDER
    from gearrotor.report.steps import STEPS

    assert sorted(AT_ONCE_ORDER) == sorted(key for key, _, _, sweeps in STEPS if sweeps)


def test_an_aborted_report_closes_its_cluster_with_the_dask_loggers_silenced():
    """After a failed step or Ctrl-C the sweep threads' clients lose their scheduler: the
    cluster is closed and every ``distributed`` logger (those the Dask configuration gives
    their own level too) is set to CRITICAL; a normal close leaves the levels alone."""
    import logging

    from gearrotor.api.runs import _OnDemandCluster

    class Cluster:
        closed = False

        def close(self):
            self.closed = True

    names = ("distributed", "distributed.client", "distributed.comm")
    saved = {name: logging.getLogger(name).level for name in names}
    logging.getLogger("distributed.client").setLevel(logging.WARNING)
    try:
        normal = _OnDemandCluster(1)
        normal.cluster = Cluster()
        normal.close()
        assert normal.cluster.closed
        assert logging.getLogger("distributed.client").level == logging.WARNING
        aborted = _OnDemandCluster(1)
        aborted.cluster = Cluster()
        aborted.close(aborted=True)
        assert aborted.cluster.closed
        assert all(logging.getLogger(name).level == logging.CRITICAL for name in names)
    finally:
        for name, level in saved.items():
            logging.getLogger(name).setLevel(level)

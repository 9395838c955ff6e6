"""The report's sections: the paper's claims, the model's numbers and the verdicts.

:func:`build_sections` turns the plain results of
:func:`gearrotor.report.runner.run_analyses` (``data``: numbers per analysis) into one
:class:`Section` per figure of the paper, each with one or more :class:`Check`:
the paper's statement (in our words, with its place in the paper), the model's number,
the verdict of a rule of :mod:`gearrotor.report.verdicts` (the rule is written out),
and the cause.  Every number of the text is formatted from ``data``; none is stored
here except the paper's own values (15 000 / 15 500 rpm, 60 cP, 5 % rated torque,
4000-7000 rpm), quoted from the paper.

The "first critical speed" of the paper's speed bands (1/3-1/2 of it) is the model's
own Bode peak of rotor 1 (Fig. 4b section) when it was computed, else the paper's
15 500 rpm.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gearrotor.report import verdicts as v
from gearrotor.report.formatting import (
    all_negative,
    class_counts,
    g,
    indicators,
    intervals,
    tally,
    value_range,
)

__all__ = ["Check", "Section", "build_sections", "verdict_counts"]

PAPER_PEAK_RPM = 15500.0  # Sect. 3, Fig. 4b: computed peak of the paper's model
MEASURED_PEAK_RPM = 15000.0  # Sect. 3, Fig. 4a: measured first critical speed
PEAK_TOLERANCE = 0.05
DANGER_BAND_RPM = (4000.0, 7000.0)  # Sect. 4.2-4.3, Figs. 10 and 13


@dataclass(frozen=True)
class Check:
    """One statement of the paper tested on the model."""

    claim: str
    model: str
    verdict: str
    rule: str
    cause: str

    def __post_init__(self) -> None:
        if self.verdict not in v.VERDICTS:
            raise ValueError(f"verdict must be one of {v.VERDICTS}, got {self.verdict!r}")


@dataclass(frozen=True)
class Section:
    """One figure of the paper: its checks, its figures (keys of the figure files), a table."""

    key: str
    figure: str
    title: str
    checks: tuple[Check, ...]
    figures: tuple[str, ...] = ()
    table: tuple[tuple[str, ...], ...] = field(default_factory=tuple)

    @property
    def verdict(self) -> str:
        """The section's verdict: :func:`~gearrotor.report.verdicts.combine` of its checks."""
        return v.combine([c.verdict for c in self.checks])


def _missing(key: str, figure: str, title: str, claim: str) -> Section:
    return Section(key, figure, title, (Check(claim, "not computed", v.NOT_COMPARABLE,
                                              "the analysis did not run", "-"),))


#: The figure, title and claim of the sections that test one statement of one analysis.
_HEADS: dict[str, tuple[str, str, str]] = {
    "fig2": ("Fig. 2", "Mesh stiffness and damping",
             "The mesh stiffness varies periodically over each mesh period and the mesh "
             "damping, made from a damping ratio and the stiffness (Eq. 9), follows it "
             "(Sect. 2.2, Fig. 2)."),
    "fig4": ("Fig. 4b", "Bode diagram of rotor 1",
             "The computed unbalance response of rotor 1 peaks at about 15 500 rpm, the "
             "measured one at about 15 000 rpm, 3.3 % apart (Sect. 3, Fig. 4)."),
    "fig6": ("Fig. 6", "Bifurcation diagram, 5000 N m, 30 cP",
             "At 5000 N m and 30 cP the response is chaotic mainly between 1/3 and 1/2 of the "
             "first critical speed and quasi-periodic elsewhere (Sect. 4.1, Fig. 6)."),
    "fig14": ("Fig. 14", "Sensitivity of the chaotic speed range",
              "The chaotic speed range Q changes more with the viscosity than with the torque "
              "at equal variation rates (Sect. 4.4, Fig. 14)."),
    "friction": ("Central claim",
                 "Flash temperature with computed and constant friction (the central claim)",
                 "With μ from the lubrication state the flash temperature first rises and then "
                 "falls with the speed, whereas with a constant μ it rises slowly (Sect. 4.1, "
                 "Conclusion 2, after Gou et al. 2017)."),
}


def _head(key: str, results: Any) -> tuple[tuple[str, str, str], Section | None]:
    """The figure, title and claim of section ``key`` (:data:`_HEADS`), and its "not
    computed" section when ``results`` (what its analysis gave) is None."""
    head = _HEADS[key]
    return head, (_missing(key, *head) if results is None else None)


def _critical_speed(data: Mapping[str, Any]) -> tuple[float, str]:
    peak = data.get("fig4", {}).get("peak_speed_rpm")
    if peak is not None and math.isfinite(peak):
        return float(peak), f"the model's Bode peak, {peak:.0f} rpm"
    return PAPER_PEAK_RPM, f"the paper's {PAPER_PEAK_RPM:.0f} rpm"


# ---------------------------------------------------------------------------------- Fig. 2
def _fig2(data, figures) -> Section:
    d = data.get("fig2")
    (figure, title, claim), missing = _head("fig2", d)
    if missing:
        return missing
    k_var = (d["stiffness_max"] - d["stiffness_min"]) / d["stiffness_mean"]
    c_var = (d["damping_max"] - d["damping_min"]) / d["damping_mean"]
    r = d["correlation"]
    verdict = (v.AGREES if k_var > 1e-3 and c_var > 1e-3 and math.isfinite(r) and r > 0.9
               else v.DISAGREES)
    model = (f"k_m(t) {g(d['stiffness_min'], 4)} - {g(d['stiffness_max'], 4)} N/m (mean "
             f"{g(d['stiffness_mean'], 4)}, peak-to-peak {100 * k_var:.2f} % of the mean); "
             f"c(t) {g(d['damping_min'], 4)} - {g(d['damping_max'], 4)} N s/m "
             f"({100 * c_var:.2f} %); correlation of c with k over the period r = {r:.4f}")
    cause = ("The stiffness follows the total length of the contact lines of the helical pair "
             "which varies little for this helical pair; the damping is c = 2 ξ sqrt(k_m m_e) "
             "(docs/model.md), which moves with k_m.  The paper's figure prints no values in "
             "its text, so the magnitudes are not compared.")
    rule = ("agrees when both k_m(t) and c(t) vary (peak-to-peak > 0.1 % of the mean) and "
            "their correlation over the mesh period exceeds 0.9")
    return Section("fig2", figure, title, (Check(claim, model, verdict, rule, cause),),
                   figures=("fig2",))


# --------------------------------------------------------------------------------- Fig. 4b
def _fig4(data, figures) -> Section:
    d = data.get("fig4")
    (figure, title, claim), missing = _head("fig4", d)
    if missing:
        return missing
    peak = d["peak_speed_rpm"]
    verdict = v.combine([v.relative_match(peak, PAPER_PEAK_RPM, PEAK_TOLERANCE),
                         v.relative_match(peak, MEASURED_PEAK_RPM, PEAK_TOLERANCE)])
    model = (f"peak of node {d['node']} at {peak:.0f} rpm "
             f"({100 * (peak / PAPER_PEAK_RPM - 1):+.1f} % from 15 500, "
             f"{100 * (peak / MEASURED_PEAK_RPM - 1):+.1f} % from 15 000), amplitude "
             f"{g(d['peak_amplitude_m'] * 1e6)} µm")
    rule = (f"agrees when the peak is within {100 * PEAK_TOLERANCE:.0f} % of both 15 500 and "
            "15 000 rpm (the paper's own model-test gap is 3.3 %)")
    cause = ("The paper gives no shaft dimensions; the example's shaft geometry is calibrated "
             "so that this peak lands at 15 000-15 500 rpm (MODEL.md §16, docs/model.md), so "
             "an agreement here checks the calibration, not a prediction.")
    return Section("fig4", figure, title, (Check(claim, model, verdict, rule, cause),),
                   figures=("fig4",))


# ---------------------------------------------------------------------------------- Fig. 5
_NAMES = {
    "speed": "speed", "viscosity": "viscosity η0", "film_thickness": "h_min",
    "friction_coefficient": "μ", "friction_force": "friction force F_f",
    "flash_temperature": "flash temperature ΔT_fl", "tooth_force": "tooth force P",
    "thermal_thickening": "thermal deformation e_T", "thermal_force": "thermal force F_T",
    "effective_half_backlash": "backlash b_eff", "stiffness": "stiffness k",
    "mesh_force": "mesh force F_m",
}

_LINK_CAUSES = {
    ("film_thickness", "friction_coefficient"): (
        "μ depends on the speed and the viscosity directly (Xu's EHL regression, Eq. 15, "
        "and the asperity share of Eq. 14), not only through h_min; the finite difference "
        "measures the total change along the perturbed input"),
    ("thermal_force", "tooth_force"): (
        "at a fixed deflection, e_T also softens k through k_T = F_m/e_T (Eq. 22), which "
        "cancels the thermal force (gearmesh/force.py: P = k_m (D² − e_T²)/D)"),
}


def _fig5(data, figures) -> Section:
    title = "Signs of the influence chain"
    d = data.get("fig5")
    if d is None:
        return _missing("fig5", "Fig. 5", title, "The signs of Fig. 5.")
    checks = []
    table = [("link", "expected", "model", "dB/dA", "perturbed", "verdict")]
    for link in d["links"]:
        cause_name, effect_name = _NAMES.get(link["cause"], link["cause"]), _NAMES.get(
            link["effect"], link["effect"])
        expected = "+" if link["expected"] > 0 else "−"
        measured = {1: "+", -1: "−", 0: "0"}[link["sign"]]
        verdict = v.sign_match(link["sign"], link["expected"])
        table.append((f"{cause_name} → {effect_name}", expected, measured,
                      g(link["derivative"]), link["perturb"], verdict))
        if verdict == v.AGREES:
            cause = "the composed model has the sign of the paper's arrow"
        elif verdict == v.NOT_COMPARABLE:
            cause = "the perturbation did not move the cause or the effect"
        else:
            cause = _LINK_CAUSES.get((link["cause"], link["effect"]),
                                     "the model's composition gives the opposite sign")
        checks.append(Check(
            f"{cause_name} → {effect_name} is {'positive' if link['expected'] > 0 else 'negative'}"
            f" ({link['source']}; measured through the {link['perturb']}).",
            f"dB/dA = {g(link['derivative'])} (perturbing the {link['perturb']})",
            verdict, "agrees when the sign of the central difference equals the expected sign; "
            "not comparable when it is 0", cause))
    return Section("fig5", "Fig. 5", title + (
        f" at {d['speed_rpm']:.0f} rpm, {d['torque_N_m']:.0f} N m, {d['viscosity_cP']:.0f} cP"),
        tuple(checks), table=tuple(table))


# ------------------------------------------------------------------------ Figs. 6, 8, 11
def _chaos_cause(series) -> str:
    fraction = [x for x in series.get("contact_fraction", []) if x is not None]
    parts = []
    if fraction:
        parts.append(f"the teeth stay in contact over at least {100 * min(fraction):.1f} % of "
                     "the recorded steps at every speed")
    lyap = [x for x in series.get("lyapunov_exponent", []) if x is not None]
    if lyap:
        parts.append(f"the largest Lyapunov exponent is negative beyond its error at every "
                     f"speed (at most {g(max(lyap))} 1/s)" if all_negative(series) else
                     f"the largest Lyapunov exponent is {g(max(lyap))} 1/s at most")
    text = "; ".join(parts) or "no diagnostic recorded"
    return (text + ".  The classifier knows the commensurate period T_c of the 29/129 pair "
            "(MODEL.md §16), so a response the paper's section would show as quasi-periodic "
            "is reported periodic here.")


def _undetermined(series) -> list[bool]:
    return [c in ("undetermined", "diverged", None) for c in series["classes"]]


def _fig6(data, figures, critical, critical_text) -> Section:
    s = data.get("bifurcation_base")
    (figure, title, claim), missing = _head("fig6", s)
    if missing:
        return missing
    band = (critical / 3.0, critical / 2.0)
    verdict = v.chaos_in_band(s["speeds_rpm"], s["chaotic"], band,
                              undetermined=_undetermined(s))
    model = (f"classes over {len(s['speeds_rpm'])} speeds: {class_counts(s)}; chaotic speeds "
             f"[rpm]: {intervals(s)}; band 1/3-1/2 of {critical_text}: "
             f"{band[0]:.0f}-{band[1]:.0f} rpm; {indicators(s)}")
    rule = ("agrees when some speeds are chaotic and at least half of them lie in the band; "
            "no chaotic speed disagrees only when no speed is undetermined")
    cause = (_chaos_cause(s) if not any(s["chaotic"]) else
             "chaotic speeds found; see the diagram")
    return Section("fig6", figure, title, (Check(claim, model, verdict, rule, cause),),
                   figures=("bifurcation_base",))


def _stability(key, case, figure, title, claim, data) -> Section:
    s, base = data.get(f"bifurcation_{case}"), data.get("bifurcation_base")
    if s is None or base is None:
        return _missing(key, figure, title, claim)
    verdict = v.no_chaos_improvement(s["chaotic"], base["chaotic"],
                                     undetermined=_undetermined(s))
    model = (f"classes: {class_counts(s)} (chaotic speeds {intervals(s)}; {indicators(s)}); "
             f"base case 5000 N m, 30 cP: {class_counts(base)} (chaotic speeds "
             f"{intervals(base)})")
    rule = ("agrees when no speed is chaotic and the base case has chaotic speeds; not "
            "comparable when neither has any (no improvement can be seen) or a speed is "
            "undetermined")
    cause = (_chaos_cause(s) if verdict != v.DISAGREES else "chaotic speeds remain; see the "
             "diagram")
    return Section(key, figure, title, (Check(claim, model, verdict, rule, cause),),
                   figures=(f"bifurcation_{case}",))


# ------------------------------------------------------------------------ Figs. 7, 9, 12
def _fig7(data, figures, critical, critical_text) -> Section:
    title = "Mesh quantities against speed, 5000 N m, 30 cP"
    s = data.get("bifurcation_base")
    if s is None:
        return _missing("fig7", "Fig. 7", title, "Fig. 7 trends.")
    speeds = s["speeds_rpm"]
    film, mu, flash = s["film_thickness_min"], s["friction_coefficient_mean"], s[
        "flash_temperature_max"]
    top = int(np.nanargmax(np.asarray([np.nan if x is None else x for x in flash], float)))
    checks = (
        Check("The minimum film thickness rises with the speed (Sect. 4.1, Fig. 7a, Eq. 13).",
              f"h_min {value_range(film, 1e6)} µm from {speeds[0]:.0f} to {speeds[-1]:.0f} rpm",
              v.rises_with_speed(film),
              "agrees when h_min at the last speed exceeds the first and >= 90 % of the "
              "steps rise", "Eq. 13: h_min grows as (η0 u)^0.7 with the entrainment speed u"),
        Check("The friction coefficient stays high (boundary lubrication) below about 1/2 of "
              "the first critical speed and drops above it (Fig. 7c).",
              f"μ {value_range(mu)} (mean over the record); split at 1/2 of {critical_text} = "
              f"{critical / 2:.0f} rpm",
              v.falls_with_speed(speeds, mu, critical / 2.0),
              "agrees when the mean μ above the split is at least 20 % below the mean under it",
              "the asperity share (Eq. 14) falls as the film ratio λ grows with the speed"),
        Check("The flash temperature rises while μ is constant and then falls with μ, being "
              "highest around 1/3-1/2 of the first critical speed (Fig. 7f, Conclusion 2).",
              f"ΔT_fl max {value_range(flash)} K; highest at {speeds[top]:.0f} rpm, "
              f"{g(flash[-1])} K at {speeds[-1]:.0f} rpm",
              v.rises_then_falls(flash),
              "agrees when the maximum is at an inner speed and the last speed is at least "
              "10 % below it",
              "Blok's flash temperature grows with sqrt(speed) (Eq. 18); it falls only if μ "
              "falls faster, which depends on the load-sharing law (see the friction "
              "comparison below)"),
    )
    return Section("fig7", "Fig. 7", title, checks, figures=("response_base",))


def _compare_cases(key, figure, title, case, data, specs) -> Section:
    s, base = data.get(f"bifurcation_{case}"), data.get("bifurcation_base")
    if s is None or base is None:
        return _missing(key, figure, title, "comparison with the base case")
    checks = []
    for claim, channel, rule_name, unit, scale in specs:
        a, b = s[channel], base[channel]
        if rule_name == "lower":
            verdict, rule = v.lower_than(a, b), "agrees when lower at >= 90 % of the speeds"
        elif rule_name == "higher":
            verdict, rule = v.lower_than(b, a), "agrees when higher at >= 90 % of the speeds"
        else:
            verdict, rule = v.similar_to(a, b), "agrees when the mean ratio is within 1 ± 0.2"
        ratio = [x / y for x, y in zip(a, b, strict=True)
                 if x is not None and y is not None and y != 0]
        model = (f"{value_range(a, scale)} {unit} against {value_range(b, scale)} {unit} at "
                 f"the base case; ratio {value_range(ratio)}")
        checks.append(Check(claim, model, verdict, rule, _TREND_CAUSES.get(
            (case, channel), "see the response panels")))
    return Section(key, figure, title, tuple(checks), figures=(f"response_{case}",))


_TREND_CAUSES = {
    ("viscosity_60", "film_thickness_min"): "Eq. 13: h_min ∝ (η0 u)^0.7",
    ("viscosity_60", "friction_coefficient_mean"): (
        "a thicker film lowers the asperity share (Eq. 14), but Xu's EHL friction (Eq. 15) "
        "grows with η0; the sum decides"),
    ("viscosity_60", "flash_temperature_max"): "ΔT_fl ∝ μ (Eq. 18): it follows μ",
    ("torque_2500", "tooth_force_mean"): "the tooth force carries the torque: P ≈ T/r_b1",
    ("torque_2500", "flash_temperature_max"): "ΔT_fl ∝ μ P^0.75 (Eq. 18)",
    ("torque_2500", "friction_coefficient_mean"): (
        "h_min depends weakly on the load (w'^-0.13, Eq. 13)"),
}


# ----------------------------------------------------------------------- Figs. 10, 13, 14
def _critical_map(key, figure, title, claim, data, kind, band_values, largest) -> Section:
    d = data.get(f"critical_{kind}")
    if d is None:
        return _missing(key, figure, title, claim)
    verdict = v.peak_location(d["speeds_rpm"], d["critical"], DANGER_BAND_RPM, band_values,
                              largest=largest)
    counts = ", ".join(f"{k} {n}" for k, n in d["status_counts"].items() if n)
    sides = (f"; side of the boundary where the runs found chaos, per speed: "
             f"{tally(d['chaotic_side'])}" if d.get("chaotic_side") else "")
    values = value_range(d["critical"])
    values = (f"critical values {values} {d['unit']}" if values != "-"
              else "no critical value (no boundary in the range)")
    model = (f"outcomes over {len(d['speeds_rpm'])} speeds: {counts}; {values} (searched "
             f"{g(d['range'][0])} - {g(d['range'][1])} {d['unit']}, {d['runs']} runs){sides}")
    undecided = sum(d["status_counts"].get(k, 0) for k in ("undetermined", "non_monotone"))
    if verdict == v.DISAGREES and undecided:
        verdict = v.NOT_COMPARABLE
    extreme = "highest" if largest else "lowest"
    rule = (f"agrees when the {extreme} critical value lies at 4000-7000 rpm and within "
            f"{g(band_values[0])} - {g(band_values[1])} {d['unit']}; disagrees when no speed "
            "has a boundary in the searched range and every speed was decided; not comparable "
            "when some speed is undetermined or not monotone")
    if undecided and verdict == v.NOT_COMPARABLE:
        cause = (f"{undecided} speed(s) undetermined or not monotone in the range: "
                 + "; ".join(d.get("warnings", [])[:3]))
    elif d["status_counts"].get("never_chaotic", 0) == len(d["speeds_rpm"]):
        cause = ("the response is not chaotic at either end of the searched range at any "
                 "speed, so there is no boundary to find (see Fig. 6's cause)")
    elif verdict == v.AGREES:
        cause = "the chaotic set of the model sits where the paper's does"
    else:
        cause = "the model's chaotic set lies elsewhere; see the map"
    return Section(key, figure, title, (Check(claim, model, verdict, rule, cause),),
                   figures=(f"critical_{kind}",))


def _fig14(data, figures) -> Section:
    d = data.get("sensitivity")
    if d is not None and not {"viscosity", "torque"} <= set(d["parameters"]):
        d = None  # the sensitivity to one parameter only: nothing to compare
    (figure, title, claim), missing = _head("fig14", d)
    if missing:
        return missing
    visc, torque = d["parameters"]["viscosity"], d["parameters"]["torque"]
    pairs = []
    for rate_v, q_v in zip(visc["parameter_rate"], visc["chaotic_range_rate"], strict=True):
        for rate_t, q_t in zip(torque["parameter_rate"], torque["chaotic_range_rate"],
                               strict=True):
            if rate_v is not None and rate_t is not None and rate_v > 0 and math.isclose(
                    rate_v, rate_t, rel_tol=1e-6) and q_v is not None and q_t is not None:
                pairs.append((q_v, q_t))
    base = d["base_chaotic_range_rpm"]
    if not pairs:
        verdict = v.NOT_COMPARABLE
    else:
        verdict = v.AGREES if all(a > b for a, b in pairs) else v.DISAGREES
    model = (f"Q at the base values: viscosity {g(base.get('viscosity'))} rpm, torque "
             f"{g(base.get('torque'))} rpm; Q per value: viscosity "
             f"{', '.join(g(q) for q in visc['chaotic_range_rpm'])} rpm, torque "
             f"{', '.join(g(q) for q in torque['chaotic_range_rpm'])} rpm")
    rule = ("agrees when |ΔQ/Q| of the viscosity exceeds that of the torque at every common "
            "variation rate; not comparable when |ΔQ/Q| is undefined (Q = 0 at the base)")
    cause = ("Q = 0 at the base parameters: the base diagram has no chaos, so no relative "
             "change of Q exists" if not pairs else "computed from the two sweeps")
    return Section("fig14", figure, title, (Check(claim, model, verdict, rule, cause),),
                   figures=("sensitivity",))


# ------------------------------------------------------------------------- central claim
def _friction(data, figures) -> Section:
    figure, title, claim = _HEADS["friction"]
    checks, figs = [], []
    for tag, label in (("continuous", "continuous load sharing (default)"),
                       ("paper", "the paper's piecewise load sharing (Eq. 14)")):
        d = data.get(f"compare_friction_{tag}")
        if d is None:
            continue
        lub, con = d["lubrication"], d["constant"]
        verdict = v.combine([v.rises_then_falls(lub["flash_temperature_max"]),
                             v.rises_with_speed(con["flash_temperature_max"], share=0.9)])
        speeds = lub["speeds_rpm"]
        flash = [np.nan if x is None else x for x in lub["flash_temperature_max"]]
        top = int(np.nanargmax(flash))
        model = (f"{label}: with μ from the lubrication state ΔT_fl max "
                 f"{g(flash[0])} K at {speeds[0]:.0f} rpm, {g(flash[top])} K at "
                 f"{speeds[top]:.0f} rpm (highest), {g(flash[-1])} K at {speeds[-1]:.0f} rpm; "
                 f"with constant μ {value_range(con['flash_temperature_max'])} K "
                 f"(μ {value_range(con['friction_coefficient_mean'])}); μ from the lubrication "
                 f"state {value_range(lub['friction_coefficient_mean'])}")
        rule = ("agrees when the computed-μ curve peaks at an inner speed and ends >= 10 % "
                "below its peak, and the constant-μ curve rises at >= 90 % of the steps")
        cause = ("Blok's ΔT_fl ∝ μ P^0.75 sqrt(speed) (Eq. 18): with constant μ it rises as "
                 "sqrt(speed); with computed μ it falls only where μ falls faster than "
                 "1/sqrt(speed), which the load-sharing law decides")
        checks.append(Check(claim + f" [{label}]", model, verdict, rule, cause))
        figs.append(f"compare_friction_{tag}")
    if not checks:
        return _missing("friction", figure, title, claim)
    return Section("friction", figure, title, tuple(checks), figures=tuple(figs))


def build_sections(data: Mapping[str, Any], figures: Mapping[str, Sequence[str]] | None = None
                   ) -> list[Section]:
    """The report's sections in the paper's order, from the results of the analyses.

    Parameters
    ----------
    data : mapping
        ``AnalysisResults.data`` (see :mod:`gearrotor.report.runner`); a missing
        analysis gives a section whose verdict is ``not comparable`` ("not computed").
    figures : mapping, optional
        Unused by the rules (the figures are attached by key); kept for symmetry.

    Returns
    -------
    list of Section
    """
    figures = figures or {}
    critical, critical_text = _critical_speed(data)
    builders: list[Callable[[], Section]] = [
        lambda: _fig2(data, figures),
        lambda: _fig4(data, figures),
        lambda: _fig5(data, figures),
        lambda: _fig6(data, figures, critical, critical_text),
        lambda: _fig7(data, figures, critical, critical_text),
        lambda: _stability("fig8", "viscosity_60", "Fig. 8",
                           "Bifurcation diagram, 5000 N m, 60 cP",
                           "At 60 cP the response is quasi-periodic over the whole speed range, "
                           "more stable than at 30 cP (Sect. 4.2, Fig. 8).", data),
        lambda: _compare_cases("fig9", "Fig. 9", "Mesh quantities, 60 cP against 30 cP",
                               "viscosity_60", data, (
            ("The film is thicker at 60 cP (Fig. 9a).", "film_thickness_min", "higher",
             "µm", 1e6),
            ("The friction coefficient is lower at 60 cP (Fig. 9c).",
             "friction_coefficient_mean", "lower", "", 1.0),
            ("The flash temperature is lower at 60 cP (Fig. 9f).", "flash_temperature_max",
             "lower", "K", 1.0))),
        lambda: _critical_map("fig10", "Fig. 10", "Critical viscosity",
                              "The critical viscosity is highest at 4000-7000 rpm, up to about "
                              "60 cP; above it the response is quasi-periodic (Sect. 4.2, "
                              "Fig. 10).", data, "viscosity", (30.0, 120.0), largest=True),
        lambda: _stability("fig11", "torque_2500", "Fig. 11",
                           "Bifurcation diagram, 2500 N m, 30 cP",
                           "At 2500 N m the response is quasi-periodic over the whole speed "
                           "range, more stable than at 5000 N m (Sect. 4.3, Fig. 11).", data),
        lambda: _compare_cases("fig12", "Fig. 12", "Mesh quantities, 2500 N m against 5000 N m",
                               "torque_2500", data, (
            ("The tooth force is lower at 2500 N m (Fig. 12b, d).", "tooth_force_mean",
             "lower", "N", 1.0),
            ("The flash temperature is lower at 2500 N m (Fig. 12f).",
             "flash_temperature_max", "lower", "K", 1.0),
            ("The friction coefficient changes little (Fig. 12c).",
             "friction_coefficient_mean", "similar", "", 1.0))),
        lambda: _critical_map("fig13", "Fig. 13", "Critical torque",
                              "The critical torque (÷ rated) is lowest at 4000-7000 rpm, near "
                              "5 % of the rated torque, and near 100 % elsewhere (Sect. 4.3, "
                              "Fig. 13).", data, "torque", (0.0, 0.1), largest=False),
        lambda: _fig14(data, figures),
        lambda: _friction(data, figures),
    ]
    return [build() for build in builders]


def verdict_counts(sections: Sequence[Section]) -> dict[str, int]:
    """How many checks of each verdict, over all sections."""
    counts = dict.fromkeys(v.VERDICTS, 0)
    for section in sections:
        for check in section.checks:
            counts[check.verdict] += 1
    return counts

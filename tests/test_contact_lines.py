"""Tests of gearrotor.geometry.contact_lines (Kar & Mohanty 2007; MODEL.md Sect. 8)."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from gearrotor.geometry.contact_lines import (
    ContactLines,
    contact_line_length,
    contact_line_length_for_pair,
    contact_line_segments,
    contact_lines_for_pair,
    default_line_count,
    split_at_pitch_line,
)
from gearrotor.geometry.involute import gear_pair_geometry

DEG = math.pi / 180.0
PHASE = np.arange(4096) / 4096


def paper_pair(tip_shortening=False):
    """The pair of Wang et al. (2021), Table 2."""
    return gear_pair_geometry(
        teeth=(29, 129), normal_module=4.5e-3, normal_pressure_angle=20 * DEG,
        helix_angle=13 * DEG, face_width=0.13, profile_shift=(1.0, 1.0),
        tip_shortening=tip_shortening,
    )


def test_paper_pair_length_range_and_mean():
    """MODEL.md Sect. 8 check: L(t) in [199.74, 204.2] mm, mean b eps_alpha/cos(beta_b) = 202.03.

    Tolerances: half a unit in the last printed digit for the minimum and the mean (0.005
    mm).  The maximum is 204.147 mm, inside the stated interval but not 204.2 to the printed
    digit, so it is checked against the closed-form peak-to-peak ripple (see
    :func:`test_ripple_closed_form`) and against the interval bound.  The extremes of a
    piecewise-linear L sampled on 4096 phases are within (slope ~11 mm per period)/4096
    = 3e-3 mm of the true ones.
    """
    length_mm = contact_line_length_for_pair(paper_pair(), PHASE) * 1e3
    assert length_mm.min() == pytest.approx(199.74, abs=5e-3)
    assert 204.1 < length_mm.max() <= 204.2
    assert length_mm.mean() == pytest.approx(202.03, abs=5e-3)


def _ripple_closed_form(path_length, face_width, base_helix_angle, base_pitch):
    """Peak-to-peak of L: (p_bt/tan beta_b) min(f_a, 1 - f_a, f_b, 1 - f_b)/cos beta_b.

    f_a, f_b are the fractional parts of eps_alpha and eps_beta: the rectangle swept by
    parallel oblique lines (cf. Maatar & Velex, J. Mech. Des. 118, 586-589, 1996).
    """
    eps_a = path_length / base_pitch
    eps_b = face_width * math.tan(base_helix_angle) / base_pitch
    f_a, f_b = eps_a % 1.0, eps_b % 1.0
    return (base_pitch / math.tan(base_helix_angle) * min(f_a, 1 - f_a, f_b, 1 - f_b)
            / math.cos(base_helix_angle))


def test_ripple_closed_form():
    """Peak-to-peak of L(t) for the paper's pair against the closed form: 4.4086 mm.

    Here min(...) = frac(eps_beta) = 0.0686 (eps_beta = 2.07 is near an integer, hence the small
    ripple).  Tolerance 1e-5 relative: the sampled extremes miss the kinks by < 3e-3 mm on a
    slope, and L is flat at its extremes here, so they are in fact hit to round-off.
    """
    g = paper_pair()
    length = contact_line_length_for_pair(g, np.linspace(0.0, 1.0, 20001))
    expected = _ripple_closed_form(g.path_of_contact_length, g.face_width, g.base_helix_angle,
                                   g.transverse_base_pitch)
    assert expected * 1e3 == pytest.approx(4.4086, abs=5e-5)
    assert length.max() - length.min() == pytest.approx(expected, rel=1e-5)


def test_period_mean_equals_mean_formula():
    """The integral of L over a period is b eps_alpha / cos(beta_b) exactly (MODEL.md Sect. 8).

    Each line sweeps the rectangle g_alpha x b once per base pitch.  L is continuous and
    piecewise linear, so the uniform-sample mean converges as 1/N^2: 1e-8 relative at N = 4096.
    """
    for tip in (False, True):
        g = paper_pair(tip)
        expected = g.face_width * g.transverse_contact_ratio / math.cos(g.base_helix_angle)
        assert contact_line_length_for_pair(g, PHASE).mean() == pytest.approx(expected, rel=1e-8)


def test_default_slot_count_for_paper_pair():
    """ceil(eps_alpha + eps_beta) + 1 = ceil(3.5875) + 1 = 5 slots; at most 4 lines present."""
    lines = contact_lines_for_pair(paper_pair(), PHASE)
    assert lines.length.shape == (PHASE.size, 5)
    assert ((lines.length > 0).sum(axis=-1) <= 4).all()
    assert ((lines.length > 0).sum(axis=-1) >= 3).all()


def test_spur_pair_alternates_one_and_two_lines():
    """Spur gears (beta_b = 0): two full-width lines for a fraction eps_alpha - 1 of the period.

    Classic double/single contact zones (e.g. Dudley's handbook); half-open x in [0, g_alpha)
    makes the count exact at the switching instants too, so the tolerance is round-off.
    """
    eps, b = 1.6, 0.02
    kwargs = dict(path_length=eps * 1e-2, face_width=b, base_helix_angle=0.0, base_pitch=1e-2)
    length = contact_line_length(PHASE, **kwargs)
    two = PHASE < eps - 1.0
    np.testing.assert_allclose(length[two], 2 * b, rtol=1e-15)
    np.testing.assert_allclose(length[~two], b, rtol=1e-15)
    # sampled mean of a step function: off by at most one sample, 1/N
    assert length.mean() == pytest.approx(b * eps, abs=b / PHASE.size)


def test_phase_direction_convention():
    """Documented convention: line k has its y = 0 end at xi_0 + k p_bt, xi_0 = phase p_bt.

    Lines therefore move from A (x = 0) towards E as the phase grows.  Narrow helical face
    (b tan(beta_b) = 0.2 p_bt) and a path of 3 p_bt, so no line is clipped at phase 0.5:
    x_start = (0.5, 1.5, 2.5) p_bt and x_end = x_start + 0.2 p_bt.  Exact up to round-off.
    """
    p, beta_b = 0.01, 0.3
    width = 0.2 * p / math.tan(beta_b)
    lines = contact_line_segments(
        [0.5, 0.6], path_length=3 * p, face_width=width, base_helix_angle=beta_b, base_pitch=p
    )
    present = lines.length[0] > 0
    np.testing.assert_allclose(lines.x_start[0][present], [0.5 * p, 1.5 * p, 2.5 * p], rtol=1e-12)
    np.testing.assert_allclose(lines.x_end[0][present], lines.x_start[0][present] + 0.2 * p,
                               rtol=1e-12)
    np.testing.assert_allclose(
        lines.x_start[1][lines.length[1] > 0], [0.6 * p, 1.6 * p, 2.6 * p], rtol=1e-12
    )
    np.testing.assert_allclose(lines.length[0][present], width / math.cos(beta_b), rtol=1e-12)


def test_split_on_paper_pair_and_pitch_position():
    """above + below = L at every phase; the pitch point lies inside the path for this pair.

    x_P = s_C - s_A = 5.316 mm (MODEL.md Sect. 2 numbers); round-off tolerance on the sum.
    """
    g = paper_pair()
    above, below = (part.sum(axis=-1) for part in
                    split_at_pitch_line(contact_lines_for_pair(g, PHASE), g.s_C - g.s_A))
    total = contact_line_length_for_pair(g, PHASE)
    np.testing.assert_allclose(above + below, total, rtol=1e-13)
    assert g.pitch_position * 1e3 == pytest.approx(27.514 - 22.198, abs=1e-3)
    # more of the path lies above the pitch point (x_P / g_alpha = 0.26), so on average
    # the part above dominates in the ratio of the path lengths (exact for the mean)
    ratio = (g.path_of_contact_length - g.pitch_position) / g.path_of_contact_length
    assert above.mean() / total.mean() == pytest.approx(ratio, rel=1e-6)


def test_max_lines_validation_and_padding():
    """Too few slots are refused with the minimum named; more slots only add zeros."""
    kwargs = dict(path_length=0.02, face_width=0.13, base_helix_angle=0.213, base_pitch=0.0136)
    with pytest.raises(ValueError, match="max_lines must be an integer >= 4"):
        contact_line_segments(0.3, max_lines=3, **kwargs)
    wide = contact_line_segments(PHASE, max_lines=8, **kwargs)
    default = contact_line_segments(PHASE, **kwargs)
    np.testing.assert_allclose(wide.length.sum(-1), default.length.sum(-1), rtol=1e-14)
    assert default_line_count(**kwargs) == default.length.shape[-1]


def test_invalid_parameters_are_refused():
    """STYLE.md: the parameter, its value and the allowed range are named."""
    with pytest.raises(ValueError, match="face_width must be > 0 m, got -0.1"):
        contact_line_length(0.0, path_length=0.02, face_width=-0.1, base_helix_angle=0.2,
                            base_pitch=0.01)
    with pytest.raises(ValueError, match="base_helix_angle"):
        contact_line_length(0.0, path_length=0.02, face_width=0.1, base_helix_angle=2.0,
                            base_pitch=0.01)


def test_shape_is_phase_shape_plus_lines():
    """Any phase shape is accepted; the line axis is last; scalars give floats."""
    lines = contact_lines_for_pair(paper_pair(), np.zeros((2, 3)))
    assert lines.x_start.shape == lines.x_end.shape == lines.length.shape == (2, 3, 5)
    assert isinstance(contact_line_length_for_pair(paper_pair(), 0.3), float)


geometry_strategy = st.fixed_dictionaries(
    {
        "path_length": st.floats(2e-3, 5e-2),
        "face_width": st.floats(5e-3, 0.3),
        "base_helix_angle": st.floats(0.0, 0.6),
        "base_pitch": st.floats(3e-3, 3e-2),
    }
)


@settings(max_examples=80, deadline=None)
@given(params=geometry_strategy, phase=st.floats(-5.0, 5.0), shift=st.integers(-3, 3))
def test_length_periodic_and_bounded(params, phase, shift):
    """Properties: L(phase + n) = L(phase); 0 <= each length <= b/cos(beta_b); ends in [0, g].

    Periodicity to 1e-9 relative (the phase is reduced modulo 1, which moves it by a few ulps
    and L is Lipschitz for helical gears); bounds exact up to round-off.  A spur pair
    (beta_b = 0) has jumps of L where a line enters or leaves the path (phase = 0 or
    g_alpha / p_bt modulo 1): a phase within 1e-9 of a jump may be reduced to either side, so
    such phases are left out of the periodicity check for spur pairs.
    """
    if params["base_helix_angle"] == 0.0:
        jumps = np.array([0.0, params["path_length"] / params["base_pitch"]]) % 1.0
        offset = np.abs(((phase - jumps) + 0.5) % 1.0 - 0.5)
        assume(offset.min() > 1e-9)
    lines = contact_line_segments(phase, **params)
    shifted = contact_line_segments(phase + shift, **params)
    b, g = params["face_width"], params["path_length"]
    cap = b / math.cos(params["base_helix_angle"])
    assert lines.length.sum() == pytest.approx(shifted.length.sum(), rel=1e-9, abs=1e-12)
    assert (lines.length >= 0.0).all() and (lines.length <= cap * (1 + 1e-12)).all()
    assert (lines.x_start >= 0.0).all() and (lines.x_end <= g * (1 + 1e-12)).all()
    assert (lines.x_start <= lines.x_end).all()


@settings(max_examples=60, deadline=None)
@given(params=geometry_strategy, phase=st.floats(0.0, 1.0), pitch=st.floats(-0.01, 0.06))
def test_split_adds_up_and_limits(params, phase, pitch):
    """Properties: above + below = L; x_P <= 0 puts all above, x_P >= g_alpha all below."""
    above, below = (float(part.sum()) for part in
                    split_at_pitch_line(contact_line_segments(phase, **params), pitch))
    total = contact_line_length(phase, **params)
    assert above + below == pytest.approx(total, rel=1e-12, abs=1e-15)
    assert above >= 0.0 and below >= 0.0
    if pitch < 0.0:
        assert below == pytest.approx(0.0, abs=1e-15)
    if pitch >= params["path_length"]:
        assert above == pytest.approx(0.0, abs=1e-15)


@settings(max_examples=30, deadline=None)
@given(params=geometry_strategy.filter(lambda p: p["base_helix_angle"] > 0.05))
def test_ripple_closed_form_random_pairs(params):
    """Property: peak-to-peak of L equals the closed form for any helical geometry.

    Tolerance: sampling the kinks on 4096 phases misses each extreme by at most
    (slope) x (1/4096); slope <= 2 b / (cos beta_b eps_beta) per period bounds it.
    """
    length = contact_line_length(PHASE, **params)
    eps_b = params["face_width"] * math.tan(params["base_helix_angle"]) / params["base_pitch"]
    slope = 2 * params["face_width"] / (math.cos(params["base_helix_angle"]) * eps_b)
    assert length.max() - length.min() == pytest.approx(
        _ripple_closed_form(**params), abs=2 * slope / PHASE.size + 1e-12
    )


@settings(max_examples=30, deadline=None)
@given(params=geometry_strategy.filter(lambda p: p["base_helix_angle"] > 0.05))
def test_mean_formula_for_random_helical_pairs(params):
    """Property: mean L over a period = b eps_alpha / cos(beta_b) for any helical geometry.

    Uniform sampling of a continuous piecewise-linear function: error O(1/N^2); with N = 4096
    samples the relative error stays below 1e-4 even for steep ramps.
    """
    expected = params["face_width"] * params["path_length"] / params["base_pitch"] / math.cos(
        params["base_helix_angle"]
    )
    assert contact_line_length(PHASE, **params).mean() == pytest.approx(expected, rel=1e-4)


def test_split_single_line_by_hand():
    """A line from x = 0 to 0.02 m of length 0.1 m split at 0.015 m: 1/4 above, 3/4 below."""
    lines = ContactLines(np.array([0.0, 0.01]), np.array([0.02, 0.01]), np.array([0.1, 0.05]))
    above, below = split_at_pitch_line(lines, 0.015)
    np.testing.assert_allclose(above, [0.025, 0.0], atol=1e-15)
    np.testing.assert_allclose(below, [0.075, 0.05], atol=1e-15)

"""Involute function and the geometry of an external helical gear pair with profile shift.

Everything here is SI: lengths in metres, angles in radians.  The pair is described as
(pinion, wheel) = (gear 1, gear 2); per-gear quantities are stored as 2-tuples in that order.

References
----------
.. [1] ISO 21771:2007, Gears -- Cylindrical involute gears and gear pairs -- Concepts and
   geometry.
.. [2] Wang, X., Li, W., Hu, D., Dai, X., Chen, H., "Dynamic characteristics of the gear-rotor
   system in compressed air energy storage considering friction effects", Mech. Sci. 12,
   677-688, 2021 (Table 2: the example pair), doi:10.5194/ms-12-677-2021.
.. [3] gearrotor model reference, MODEL.md, Sect. 1-2.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

__all__ = [
    "GearPairGeometry",
    "gear_pair_geometry",
    "gear_pair_wang_2021",
    "involute",
    "pair_of_floats",
    "positive_float",
    "inverse_involute",
]

_NEWTON_MAX_ITER = 60
_NEWTON_RTOL = 4.0 * np.finfo(float).eps
_SERIES_LIMIT = 0.1
# Maclaurin coefficients of tan(a) - a = sum c_n a^(2n+1), n = 1..7 (truncation < 1e-16
# relative for |a| < 0.1).
_TAN_SERIES = (1 / 3, 2 / 15, 17 / 315, 62 / 2835, 1382 / 155925, 21844 / 6081075,
               929569 / 638512875)


def _tan_minus_angle(a):
    """tan(a) - a without cancellation for small |a| [rad]."""
    a2 = a * a
    series = a * a2 * np.polyval(_TAN_SERIES[::-1], a2)
    return np.where(np.abs(a) < _SERIES_LIMIT, series, np.tan(a) - a)


def _t_minus_arctan(t):
    """t - atan(t) without cancellation for small |t| [-]."""
    t2 = t * t
    coefficients = [(-1.0) ** (n + 1) / (2 * n + 1) for n in range(1, 9)]
    series = t * t2 * np.polyval(coefficients[::-1], t2)
    return np.where(np.abs(t) < _SERIES_LIMIT, series, t - np.arctan(t))


def involute(angle):
    """Involute function inv(a) = tan(a) - a.

    Parameters
    ----------
    angle : float or array_like
        Pressure (roll) angle [rad], |angle| < pi/2.

    Returns
    -------
    float or ndarray
        Involute of ``angle`` [rad].

    Notes
    -----
    ISO 21771:2007, Eq. (9). Odd in ``angle``.  Below 0.1 rad the Maclaurin series
    a^3/3 + 2a^5/15 + ... (7 terms) replaces the difference, which would lose digits.

    Examples
    --------
    >>> round(float(involute(np.deg2rad(20.0))), 9)
    0.014904384
    """
    angle = np.asarray(angle, dtype=float)
    result = _tan_minus_angle(angle)
    return result if result.ndim else float(result)


def inverse_involute(value):
    """Angle whose involute is ``value``: the inverse of :func:`involute`.

    Parameters
    ----------
    value : float or array_like
        Involute value [rad], any finite real (the involute is odd, so negative values give
        negative angles).

    Returns
    -------
    float or ndarray
        Angle a with tan(a) - a = value [rad], in (-pi/2, pi/2).

    Notes
    -----
    Solved for t = tan(a): g(t) = t - atan(t) - |value| is convex and increasing for t > 0,
    so Newton's method started from the lower bound t0 = (3 |value|)^(1/3) (from
    t - atan t <= t^3/3) lands right of the root after one step and then decreases
    monotonically to it; iteration stops at a relative correction of 4 machine epsilons.
    Vectorised over ``value``.

    Examples
    --------
    >>> round(float(np.rad2deg(inverse_involute(0.014904383867336446))), 12)
    20.0
    """
    value = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(value)):
        raise ValueError(f"inverse_involute needs finite values, got {value!r}")
    sign = np.sign(value)
    v = np.abs(value)
    t = np.cbrt(3.0 * v)
    positive = v > 0.0
    t_safe = np.where(positive, t, 1.0)
    for _ in range(_NEWTON_MAX_ITER):
        g = _t_minus_arctan(t_safe) - np.where(positive, v, 1.0 - np.arctan(1.0))
        step = g * (1.0 + t_safe**2) / t_safe**2
        t_safe = t_safe - step
        if np.all(np.abs(step) <= _NEWTON_RTOL * np.abs(t_safe)):
            break
    angle = sign * np.where(positive, np.arctan(t_safe), 0.0)
    return angle if angle.ndim else float(angle)


@dataclass(frozen=True)
class GearPairGeometry:
    """Geometry of an external helical gear pair; build it with :func:`gear_pair_geometry`.

    Per-gear fields are tuples (pinion, wheel); all values SI (m, rad).  Points on the line
    of action (``s_A`` ... ``s_E``) are distances from T1, the tangency point of the line of
    action with the pinion base circle, in the transverse plane.

    Attributes
    ----------
    teeth : tuple of int
        Numbers of teeth z1, z2 [-].
    normal_module : float
        Normal module m_n [m].
    normal_pressure_angle : float
        Normal pressure angle of the basic rack alpha_n [rad].
    helix_angle : float
        Reference helix angle beta (magnitude; the hand is not part of this object) [rad].
    face_width : float
        Common face width b [m].
    profile_shift : tuple of float
        Profile-shift coefficients x1, x2 [-].
    addendum_coefficient : tuple of float
        Addendum coefficients h_a* [-].
    dedendum_coefficient : tuple of float
        Dedendum coefficients h_f* (basic rack h_fP/m_n) [-].
    tip_shortening : float
        Tip-shortening coefficient k, applied to both tip radii; 0 when off [-].
    transverse_pressure_angle : float
        alpha_t [rad].
    working_pressure_angle : float
        Transverse working pressure angle alpha_wt [rad].
    base_helix_angle : float
        beta_b [rad].
    reference_radius, base_radius, tip_radius, root_radius, working_pitch_radius : tuple
        r, r_b, r_a, r_f, r_w of each gear [m].
    tip_pressure_angle : tuple of float
        Transverse pressure angle on the tip circle alpha_at = arccos(r_b/r_a) [rad].
    reference_centre_distance, working_centre_distance : float
        a = r1 + r2 and a_w [m].
    transverse_base_pitch : float
        p_bt [m].
    transverse_contact_ratio, overlap_ratio, total_contact_ratio : float
        epsilon_alpha, epsilon_beta, epsilon_gamma [-].
    line_of_action_length : float
        T1T2 [m].
    path_of_contact_length : float
        g_alpha = s_E - s_A [m].
    gear_ratio : float
        u = z2/z1 [-].
    s_A, s_B, s_C, s_D, s_E : float
        From T1: start of contact A (wheel tip), B = E - p_bt and D = A + p_bt (limits of the
        single-pair zone), pitch point C, end of contact E (pinion tip) [m].
    tip_thickness : tuple of float
        Transverse tooth thickness on the tip circle, arc length, zero backlash [m].
        Non-positive means a pointed tooth.
    min_profile_shift_no_undercut : tuple of float
        Smallest profile-shift coefficient generated without undercut by a rack [-].
    """

    teeth: tuple[int, int]
    normal_module: float
    normal_pressure_angle: float
    helix_angle: float
    face_width: float
    profile_shift: tuple[float, float]
    addendum_coefficient: tuple[float, float]
    dedendum_coefficient: tuple[float, float]
    tip_shortening: float
    transverse_pressure_angle: float
    working_pressure_angle: float
    base_helix_angle: float
    reference_radius: tuple[float, float]
    base_radius: tuple[float, float]
    tip_radius: tuple[float, float]
    root_radius: tuple[float, float]
    working_pitch_radius: tuple[float, float]
    tip_pressure_angle: tuple[float, float]
    reference_centre_distance: float
    working_centre_distance: float
    transverse_base_pitch: float
    transverse_contact_ratio: float
    overlap_ratio: float
    total_contact_ratio: float
    line_of_action_length: float
    path_of_contact_length: float
    gear_ratio: float
    s_A: float
    s_B: float
    s_C: float
    s_D: float
    s_E: float
    tip_thickness: tuple[float, float]
    min_profile_shift_no_undercut: tuple[float, float]

    @property
    def pitch_position(self) -> float:
        """Pitch point on the path of contact measured from A, x_P = s_C - s_A [m]."""
        return self.s_C - self.s_A


def pair_of_floats(name, value, *, scalar: bool = True):
    """Return ``value`` as a (pinion, wheel) tuple of finite floats.

    With ``scalar`` (the default) a single number applies to both; ValueError naming
    ``name`` and the value for anything else.
    """
    if scalar and isinstance(value, numbers.Real):
        value = (value, value)
    try:
        first, second = value
        pair = (float(first), float(second))
    except (TypeError, ValueError):
        allowed = "a number or a (pinion, wheel) pair" if scalar else "a (pinion, wheel) pair"
        raise ValueError(f"{name} must be {allowed} of numbers, got {value!r}") from None
    if not all(math.isfinite(v) for v in pair):
        raise ValueError(f"{name} must be finite, got {pair!r}")
    return pair


def positive_float(name, value, unit):
    """``value`` as a float, or ValueError naming ``name``, the value and ``unit`` unless > 0."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number in {unit}, got {value!r}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name} must be > 0 {unit}, got {value!r}")
    return v


def _teeth_pair(teeth):
    try:
        z1, z2 = teeth
    except (TypeError, ValueError):
        raise ValueError(
            f"teeth must be a (pinion, wheel) pair of integers, got {teeth!r}"
        ) from None
    pair = []
    for z in (z1, z2):
        if isinstance(z, bool) or not isinstance(z, numbers.Real) or float(z) != int(z):
            raise ValueError(f"teeth must be integers, got {teeth!r}")
        pair.append(int(z))
    if min(pair) < 5:
        raise ValueError(
            f"teeth must be >= 5 for both gears of an external pair, got {tuple(pair)!r} "
            "(internal gears are not supported)"
        )
    return tuple(pair)


def gear_pair_geometry(
    *,
    teeth,
    normal_module,
    normal_pressure_angle,
    helix_angle,
    face_width,
    profile_shift=(0.0, 0.0),
    addendum_coefficient=(1.0, 1.0),
    dedendum_coefficient=(1.25, 1.25),
    tip_shortening=False,
) -> GearPairGeometry:
    """Geometry of an external helical gear pair with profile shift, at zero backlash.

    Parameters
    ----------
    teeth : tuple of int
        Numbers of teeth (pinion, wheel), each >= 5 [-].
    normal_module : float
        Normal module m_n [m].
    normal_pressure_angle : float
        Normal pressure angle alpha_n, 0 < alpha_n < pi/2 [rad].
    helix_angle : float
        Reference helix angle beta, 0 <= beta < pi/2 (0: spur) [rad].
    face_width : float
        Common face width b [m].
    profile_shift : tuple of float or float, optional
        Profile-shift coefficients (x1, x2) [-].
    addendum_coefficient : tuple of float or float, optional
        Addendum coefficients h_a* [-], > 0.
    dedendum_coefficient : tuple of float or float, optional
        Dedendum coefficients h_f* [-], > 0.
    tip_shortening : bool, optional
        If True, shorten both tips by the standard k = (x1 + x2) - (a_w - a)/m_n, which
        keeps the standard bottom clearance at the working centre distance.

    Returns
    -------
    GearPairGeometry
        All derived quantities, SI.

    Raises
    ------
    ValueError
        For impossible input (non-positive module or width, fewer than 5 teeth, angles out of
        range, a tip circle inside the base circle, a non-positive root radius, or a profile
        shift sum so negative that no working pressure angle exists).  Contact ratio, pointed
        teeth and undercut are *not* checked here: the fields ``transverse_contact_ratio``,
        ``tip_thickness`` and ``min_profile_shift_no_undercut`` are for the caller to judge.

    Notes
    -----
    MODEL.md Sect. 2, after ISO 21771:2007:

    .. math::

        \\tan\\alpha_t = \\tan\\alpha_n/\\cos\\beta,\\quad
        \\sin\\beta_b = \\sin\\beta\\cos\\alpha_n,\\quad
        r_i = z_i m_n/(2\\cos\\beta),\\quad r_{bi} = r_i\\cos\\alpha_t

        \\mathrm{inv}\\,\\alpha_{wt} = \\mathrm{inv}\\,\\alpha_t
            + 2\\tan\\alpha_n (x_1 + x_2)/(z_1 + z_2),\\quad
        a_w = (r_{b1} + r_{b2})/\\cos\\alpha_{wt}

        r_{ai} = r_i + (h_a^* + x_i - k) m_n,\\quad r_{fi} = r_i - (h_f^* - x_i) m_n,\\quad
        p_{bt} = \\pi m_n\\cos\\alpha_t/\\cos\\beta

        T_1T_2 = a_w\\sin\\alpha_{wt},\\quad s_E = \\sqrt{r_{a1}^2 - r_{b1}^2},\\quad
        s_A = T_1T_2 - \\sqrt{r_{a2}^2 - r_{b2}^2},\\quad s_C = r_{b1}\\tan\\alpha_{wt}

        g_\\alpha = s_E - s_A,\\quad \\varepsilon_\\alpha = g_\\alpha/p_{bt},\\quad
        \\varepsilon_\\beta = b\\sin\\beta/(\\pi m_n)

    Tip thickness (arc, transverse): s_at = 2 r_a [(pi/2 + 2 x tan alpha_n)/z + inv alpha_t
    - inv alpha_at].  No undercut by a rack: x_min = h_a* - z sin^2(alpha_t)/(2 cos beta),
    with the straight-flank addendum of the generating rack taken equal to h_a*.
    The pair of the paper (Wang et al. 2021, Table 2) gives alpha_wt = 23.6817 deg (not 20
    deg: the profile shift moves it) and epsilon_alpha = 1.5189 (1.3212 with tip shortening).

    Examples
    --------
    The pair of the paper (:func:`gear_pair_wang_2021`):

    >>> g = gear_pair_geometry(teeth=(29, 129), normal_module=4.5e-3,
    ...     normal_pressure_angle=np.deg2rad(20.0), helix_angle=np.deg2rad(13.0),
    ...     face_width=0.13, profile_shift=(1.0, 1.0))
    >>> round(float(np.rad2deg(g.working_pressure_angle)), 4)
    23.6817
    >>> round(g.working_centre_distance * 1e3, 3), round(g.transverse_contact_ratio, 4)
    (373.212, 1.5189)
    """
    z1, z2 = _teeth_pair(teeth)
    m_n = positive_float("normal_module", normal_module, "m")
    b = positive_float("face_width", face_width, "m")
    alpha_n = float(normal_pressure_angle)
    if not (0.0 < alpha_n < 0.5 * math.pi):
        raise ValueError(
            f"normal_pressure_angle must be in (0, pi/2) rad, got {normal_pressure_angle!r} "
            "(give radians, e.g. np.deg2rad(20.0))"
        )
    beta = float(helix_angle)
    if not (0.0 <= beta < 0.5 * math.pi):
        raise ValueError(
            f"helix_angle must be in [0, pi/2) rad (its magnitude; the hand is set elsewhere), "
            f"got {helix_angle!r}"
        )
    x1, x2 = pair_of_floats("profile_shift", profile_shift)
    ha1, ha2 = pair_of_floats("addendum_coefficient", addendum_coefficient)
    hf1, hf2 = pair_of_floats("dedendum_coefficient", dedendum_coefficient)
    if min(ha1, ha2) <= 0.0:
        raise ValueError(f"addendum_coefficient must be > 0, got {(ha1, ha2)!r}")
    if min(hf1, hf2) <= 0.0:
        raise ValueError(f"dedendum_coefficient must be > 0, got {(hf1, hf2)!r}")

    alpha_t = math.atan(math.tan(alpha_n) / math.cos(beta))
    beta_b = math.asin(math.sin(beta) * math.cos(alpha_n))
    r1 = z1 * m_n / (2.0 * math.cos(beta))
    r2 = z2 * m_n / (2.0 * math.cos(beta))
    rb1 = r1 * math.cos(alpha_t)
    rb2 = r2 * math.cos(alpha_t)

    inv_wt = involute(alpha_t) + 2.0 * math.tan(alpha_n) * (x1 + x2) / (z1 + z2)
    if inv_wt <= 0.0:
        raise ValueError(
            f"profile_shift sum x1 + x2 = {x1 + x2!r} is too negative: no working pressure "
            f"angle exists for teeth {(z1, z2)!r} (need x1 + x2 > "
            f"{-involute(alpha_t) * (z1 + z2) / (2.0 * math.tan(alpha_n)):.4f})"
        )
    alpha_wt = inverse_involute(inv_wt)
    a = r1 + r2
    a_w = (rb1 + rb2) / math.cos(alpha_wt)

    k = (x1 + x2) - (a_w - a) / m_n if tip_shortening else 0.0
    ra1 = r1 + (ha1 + x1 - k) * m_n
    ra2 = r2 + (ha2 + x2 - k) * m_n
    rf1 = r1 - (hf1 - x1) * m_n
    rf2 = r2 - (hf2 - x2) * m_n
    for name, ra, rb, rf in (("pinion", ra1, rb1, rf1), ("wheel", ra2, rb2, rf2)):
        if ra <= rb:
            raise ValueError(
                f"{name} tip radius {ra:.6g} m is not outside its base radius {rb:.6g} m: "
                "raise the addendum or profile shift"
            )
        if rf <= 0.0:
            raise ValueError(
                f"{name} root radius {rf:.6g} m is not positive: check teeth, dedendum "
                "coefficient and profile shift"
            )

    p_bt = math.pi * m_n * math.cos(alpha_t) / math.cos(beta)
    t1t2 = a_w * math.sin(alpha_wt)
    s_E = math.sqrt(ra1**2 - rb1**2)
    s_A = t1t2 - math.sqrt(ra2**2 - rb2**2)
    s_C = rb1 * math.tan(alpha_wt)
    g_alpha = s_E - s_A
    eps_alpha = g_alpha / p_bt
    eps_beta = b * math.sin(beta) / (math.pi * m_n)

    alpha_at1 = math.acos(rb1 / ra1)
    alpha_at2 = math.acos(rb2 / ra2)

    def tip_thickness(z, x, ra, alpha_at):
        half_angle = (
            (0.5 * math.pi + 2.0 * x * math.tan(alpha_n)) / z
            + involute(alpha_t)
            - involute(alpha_at)
        )
        return 2.0 * ra * half_angle

    def x_min(z, ha):
        return ha - z * math.sin(alpha_t) ** 2 / (2.0 * math.cos(beta))

    return GearPairGeometry(
        teeth=(z1, z2),
        normal_module=m_n,
        normal_pressure_angle=alpha_n,
        helix_angle=beta,
        face_width=b,
        profile_shift=(x1, x2),
        addendum_coefficient=(ha1, ha2),
        dedendum_coefficient=(hf1, hf2),
        tip_shortening=float(k),
        transverse_pressure_angle=alpha_t,
        working_pressure_angle=float(alpha_wt),
        base_helix_angle=beta_b,
        reference_radius=(r1, r2),
        base_radius=(rb1, rb2),
        tip_radius=(ra1, ra2),
        root_radius=(rf1, rf2),
        working_pitch_radius=(rb1 / math.cos(alpha_wt), rb2 / math.cos(alpha_wt)),
        tip_pressure_angle=(alpha_at1, alpha_at2),
        reference_centre_distance=a,
        working_centre_distance=a_w,
        transverse_base_pitch=p_bt,
        transverse_contact_ratio=eps_alpha,
        overlap_ratio=eps_beta,
        total_contact_ratio=eps_alpha + eps_beta,
        line_of_action_length=t1t2,
        path_of_contact_length=g_alpha,
        gear_ratio=z2 / z1,
        s_A=s_A,
        s_B=s_E - p_bt,
        s_C=s_C,
        s_D=s_A + p_bt,
        s_E=s_E,
        tip_thickness=(
            tip_thickness(z1, x1, ra1, alpha_at1),
            tip_thickness(z2, x2, ra2, alpha_at2),
        ),
        min_profile_shift_no_undercut=(x_min(z1, ha1), x_min(z2, ha2)),
    )


def gear_pair_wang_2021(**changes) -> GearPairGeometry:
    """The helical pair of the paper's Table 2 (Wang et al. 2021) [2]_.

    Parameters
    ----------
    **changes
        Keyword arguments of :func:`gear_pair_geometry` that replace the paper's values
        (e.g. ``tip_shortening=True``).

    Returns
    -------
    GearPairGeometry
        z = 29/129, m_n = 4.5 mm, alpha_n = 20 deg, beta = 13 deg, b = 130 mm,
        x = 1.0/1.0, standard addendum (1.0) and dedendum (1.25), no tip shortening.

    Notes
    -----
    The examples of the geometry and the gear mesh use it; the example configuration
    (examples/caes_expander.toml) holds the same pair.

    Examples
    --------
    >>> g = gear_pair_wang_2021()
    >>> g.teeth, round(g.transverse_contact_ratio, 4)
    ((29, 129), 1.5189)
    >>> round(gear_pair_wang_2021(tip_shortening=True).transverse_contact_ratio, 4)
    1.3212
    """
    paper = dict(teeth=(29, 129), normal_module=4.5e-3, normal_pressure_angle=math.radians(20.0),
                 helix_angle=math.radians(13.0), face_width=0.13, profile_shift=(1.0, 1.0))
    return gear_pair_geometry(**{**paper, **changes})

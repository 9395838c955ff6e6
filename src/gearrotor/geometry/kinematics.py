"""Kinematics of a contact point on the line of action (MODEL.md §8).

A contact point is located by its distance ``position`` = s from the pinion's
tangency point T1 on the transverse line of action T1T2. All functions are pure
and vectorised; inputs and outputs are SI.

References
----------
.. [1] Wang, Li, Hu, Dai, Chen, "Dynamic characteristics of the gear-rotor
   system in compressed air energy storage considering friction effects",
   Mech. Sci. 12, 677-688, 2021, doi:10.5194/ms-12-677-2021.
.. [2] ISO 21771:2007, Gears - Cylindrical involute gears and gear pairs -
   Concepts and geometry (radii of curvature along the path of contact).
"""

from __future__ import annotations

import numpy as np

from gearrotor.docstrings import fill_docstrings

__all__ = [
    "radii_of_curvature",
    "surface_velocities",
    "sliding_velocity",
    "entrainment_velocity",
    "slide_to_roll_ratio",
    "normal_relative_radius",
]


# The parameters of the three functions of the two surface velocities (filled in by
# fill_docstrings below them).
_VELOCITIES = """\
Parameters
----------
velocity_1, velocity_2 : float or array_like
    Surface velocities of the pinion and wheel flanks, as :func:`surface_velocities`
    returns them [m/s].
"""


def radii_of_curvature(position, line_of_action_length):
    """Transverse radii of curvature of the two involute flanks at a contact point.

    Parameters
    ----------
    position : float or array_like
        Distance s of the contact point from the pinion tangency point T1 along
        the transverse line of action [m].
    line_of_action_length : float or array_like
        Length T1T2 of the line of action between the two tangency points [m].

    Returns
    -------
    rho_1 : float or ndarray
        Radius of curvature of the pinion flank, ρ1 = s [m].
    rho_2 : float or ndarray
        Radius of curvature of the wheel flank, ρ2 = T1T2 − s [m].

    Notes
    -----
    MODEL.md §8: ρ1 = s, ρ2 = T1T2 − s (the involute's radius of curvature is
    its distance from the tangency point on the base circle) [2]_. Valid for
    0 ≤ s ≤ T1T2 (both bounds inclusive, a radius is 0 at its tangency point);
    real contact lies between the start of contact A and the end E.

    Examples
    --------
    Pitch point of the paper's pair (T1C = 27.514 mm, T1T2 = 149.903 mm):

    >>> rho_1, rho_2 = radii_of_curvature(0.027514, 0.149903)
    >>> print(f"{rho_1 * 1e3:.3f} mm, {rho_2 * 1e3:.3f} mm")
    27.514 mm, 122.389 mm
    """
    s = np.asarray(position, dtype=float)
    return s, np.asarray(line_of_action_length, dtype=float) - s


def surface_velocities(position, line_of_action_length, pinion_speed, gear_ratio):
    """Rolling (tangential) velocities of the pinion and wheel flanks at a contact point.

    Parameters
    ----------
    position : float or array_like
        Distance s of the contact point from T1 along the line of action [m].
    line_of_action_length : float or array_like
        Length T1T2 of the line of action [m].
    pinion_speed : float or array_like
        Angular speed Ω1 of the pinion [rad/s].
    gear_ratio : float or array_like
        Tooth ratio z2/z1 [-] (≥ 1 for a speed-reducing pair seen from the pinion).

    Returns
    -------
    velocity_1 : float or ndarray
        Surface velocity of the pinion flank, v1 = Ω1 ρ1 [m/s].
    velocity_2 : float or ndarray
        Surface velocity of the wheel flank, v2 = Ω2 ρ2 = Ω1 (z1/z2)(T1T2 − s) [m/s].

    Notes
    -----
    MODEL.md §8 (the paper's Eq. 18 uses v1, v2 without defining them). The
    velocities are the speeds of the flanks relative to the contact point,
    perpendicular to the line of action in the transverse plane. Both are ≥ 0 for
    Ω1 ≥ 0 and 0 ≤ s ≤ T1T2 (bounds inclusive). They are equal at the pitch
    point s = r_b1 tan α_wt.

    Examples
    --------
    Pitch point of the paper's pair at 5000 rpm:

    >>> import numpy as np
    >>> v1, v2 = surface_velocities(0.0275138, 0.1499027, 5000 * np.pi / 30, 129 / 29)
    >>> print(f"{v1:.3f} m/s, {v2:.3f} m/s")
    14.406 m/s, 14.406 m/s
    """
    rho_1, rho_2 = radii_of_curvature(position, line_of_action_length)
    omega_1 = np.asarray(pinion_speed, dtype=float)
    return omega_1 * rho_1, omega_1 * rho_2 / np.asarray(gear_ratio, dtype=float)


def sliding_velocity(velocity_1, velocity_2):
    """Sliding velocity between the two flanks.

    {parameters}

    Returns
    -------
    float or ndarray
        v1 − v2 [m/s]; positive on the pinion's addendum side of the pitch point
        (s > T1C), negative on its dedendum side, 0 at the pitch point.

    Notes
    -----
    MODEL.md §8; the paper's Eq. (18) uses its magnitude |v1 − v2|.

    Examples
    --------
    >>> print(f"{sliding_velocity(22.433, 12.602):.3f}")
    9.831
    """
    return np.asarray(velocity_1, dtype=float) - np.asarray(velocity_2, dtype=float)


def entrainment_velocity(velocity_1, velocity_2):
    """Mean entrainment (rolling) velocity u = (v1 + v2)/2.

    {parameters}

    Returns
    -------
    float or ndarray
        Entrainment velocity u [m/s], the mean of the two (not their sum).

    Notes
    -----
    MODEL.md §8; u_r(t) of the paper's Eq. (13) and V_e of Xu et al. (2007).
    Dowson-Higginson's film formula is written with the mean velocity.

    Examples
    --------
    >>> print(f"{entrainment_velocity(22.433, 12.602):.4f}")
    17.5175
    """
    return 0.5 * (np.asarray(velocity_1, dtype=float) + np.asarray(velocity_2, dtype=float))


def slide_to_roll_ratio(velocity_1, velocity_2):
    """Slide-to-roll ratio SR = (v1 − v2)/u with u = (v1 + v2)/2.

    {parameters}

    Returns
    -------
    float or ndarray
        SR [-], signed like v1 − v2; 0 where u = 0 (no rolling, the ratio is
        undefined and the lubrication models treat the point as unloaded by the
        film) and 0 at the pitch point.

    Notes
    -----
    MODEL.md §8. |SR| ≤ 2 while both velocities have the same sign.

    Examples
    --------
    >>> print(f"{slide_to_roll_ratio(22.433, 12.602):.4f}")
    0.5612
    >>> print(slide_to_roll_ratio(0.0, 0.0))
    0.0
    """
    v1 = np.asarray(velocity_1, dtype=float)
    v2 = np.asarray(velocity_2, dtype=float)
    u = 0.5 * (v1 + v2)
    has_rolling = u != 0.0
    return np.where(has_rolling, (v1 - v2) / np.where(has_rolling, u, 1.0), 0.0)[()]


fill_docstrings(sliding_velocity, entrainment_velocity, slide_to_roll_ratio,
                parameters=_VELOCITIES)


def normal_relative_radius(rho_1, rho_2, base_helix_angle):
    """Relative radius of curvature in the normal plane of a helical contact.

    Parameters
    ----------
    rho_1, rho_2 : float or array_like
        Transverse radii of curvature of the pinion and wheel flanks [m].
    base_helix_angle : float or array_like
        Base helix angle β_b [rad].

    Returns
    -------
    float or ndarray
        R = ρ1 ρ2 / ((ρ1 + ρ2) cos β_b) [m].

    Notes
    -----
    MODEL.md §8; R_c of the paper's Eq. (13) ("comprehensive equivalent
    radius"). The normal-plane radius of curvature of an involute helicoid is
    ρ/cos β_b (ISO 21771). Valid for ρ1 + ρ2 > 0; R = 0 at either tangency point.

    Examples
    --------
    Pitch point of the paper's pair (β_b = 12.2035°):

    >>> import numpy as np
    >>> r = normal_relative_radius(0.0275138, 0.1223889, np.deg2rad(12.2035))
    >>> print(f"{r * 1e3:.3f} mm")
    22.983 mm
    """
    r1 = np.asarray(rho_1, dtype=float)
    r2 = np.asarray(rho_2, dtype=float)
    return r1 * r2 / ((r1 + r2) * np.cos(base_helix_angle))

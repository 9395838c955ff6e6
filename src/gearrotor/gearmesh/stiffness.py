"""Mesh stiffness: ISO 6336-1 Method B mean value, contact-line harmonics, thermal series.

SI inside: single-tooth flexibility in m^2/N (per unit face width), single-tooth and mesh
stiffness per unit face width in N/m^2 (= N/m per m of face width), mesh stiffness in N/m.
The ISO regression works in mm.um/N; it lives in one private function and is converted once.

References
----------
.. [1] ISO 6336-1:2019, Calculation of load capacity of spur and helical gears -- Part 1,
   Sect. 9 (tooth stiffness parameters c' and c_gamma, Method B).
.. [2] Wang et al., Mech. Sci. 12, 677-688, 2021, Eqs. (5)-(8).
.. [3] Kahraman, A., Singh, R., "Interactions between time-varying mesh stiffness and
   clearance non-linearities in a geared system", J. Sound Vib. 146, 135-156, 1991 (Fourier
   series of the mesh stiffness, Eq. 7 of the paper).
.. [4] Kar, C., Mohanty, A. R., Mech. Mach. Theory 42, 482-496, 2007 (contact lines).
.. [5] gearrotor model reference, MODEL.md, Sect. 3-4.
"""

from __future__ import annotations

import math
import warnings
from typing import NamedTuple

import numpy as np

from gearrotor.geometry.contact_lines import contact_line_length_for_pair

__all__ = [
    "StiffnessHarmonics",
    "basic_rack_factor_iso6336",
    "mesh_stiffness_iso6336",
    "mesh_stiffness_paper_eq6",
    "mesh_stiffness_series_thermal",
    "mesh_stiffness_time_varying",
    "single_tooth_flexibility_iso6336",
    "single_tooth_stiffness_iso6336",
    "stiffness_harmonics_from_contact_lines",
    "virtual_teeth_iso6336",
]

# 1 mm.um/N = 1e-3 m * 1e-6 m / N
_MM_UM_PER_N = 1.0e-9
# ISO 6336-1: c' applies as it stands for F_t K_A / b >= 100 N/mm
_REFERENCE_SPECIFIC_LOAD = 100.0e3  # [N/m]
_RANGE_TOLERANCE = 1.0e-12
_ISO_PRESSURE_ANGLE = math.radians(20.0)


def virtual_teeth_iso6336(teeth, helix_angle):
    """Virtual number of teeth used by the ISO 6336-1 Method B regression, z_n = z/cos^3(beta).

    Parameters
    ----------
    teeth : float or array_like
        Number of teeth z [-].
    helix_angle : float or array_like
        Reference helix angle beta [rad].

    Returns
    -------
    float or ndarray
        z_n [-].

    Notes
    -----
    ISO 6336-1 Method B; MODEL.md Sect. 3.  The paper (text below Eq. 5) prints
    z_n = z cos^3(beta), an erratum: the virtual spur gear of a helical gear has *more* teeth.

    Examples
    --------
    >>> round(float(virtual_teeth_iso6336(29, np.deg2rad(13.0))), 3)
    31.349
    """
    result = np.asarray(teeth, dtype=float) / np.cos(np.asarray(helix_angle, dtype=float)) ** 3
    return result if result.ndim else float(result)


def _flexibility_regression_mm_um_per_n(zn1, zn2, x1, x2):
    """ISO 6336-1 Method B q' regression in its own unit set [mm.um/N] (Eq. 5 of the paper)."""
    return (
        0.04723
        + 0.15551 / zn1
        + 0.25791 / zn2
        - 0.00635 * x1
        - 0.11654 * x1 / zn1
        - 0.00193 * x2
        - 0.24188 * x2 / zn2
        + 0.00529 * x1**2
        + 0.00182 * x2**2
    )


def single_tooth_flexibility_iso6336(
    virtual_teeth_1, virtual_teeth_2, profile_shift_1, profile_shift_2
):
    """Minimum flexibility of a single tooth pair per unit face width q' (ISO 6336-1 Method B).

    Parameters
    ----------
    virtual_teeth_1, virtual_teeth_2 : float or array_like
        Virtual numbers of teeth z_n of pinion and wheel, z/cos^3(beta) [-]; ``np.inf`` for a
        rack.
    profile_shift_1, profile_shift_2 : float or array_like
        Profile-shift coefficients x1, x2 [-].

    Returns
    -------
    float or ndarray
        q' [m^2/N]: the tooth-pair compliance times the face width (1 mm.um/N = 1e-9 m^2/N).

    Warns
    -----
    UserWarning
        Outside the validity range of the regression, x1 >= x2 and -0.5 <= x1 + x2 <= 2
        (bounds inclusive).  The value is returned anyway.

    Notes
    -----
    ISO 6336-1:2019 Method B; Eq. (5) of the paper; MODEL.md Sect. 3:

    q' = 0.04723 + 0.15551/z_n1 + 0.25791/z_n2 - 0.00635 x1 - 0.11654 x1/z_n1
    - 0.00193 x2 - 0.24188 x2/z_n2 + 0.00529 x1^2 + 0.00182 x2^2   [mm.um/N].

    Valid for external gears with a solid blank and steel-steel contact.  The paper's pair
    (x1 = x2 = 1) sits at the upper bound x1 + x2 = 2.

    Examples
    --------
    >>> round(float(single_tooth_flexibility_iso6336(31.349, 139.450, 1.0, 1.0)) * 1e9, 6)
    0.047418
    """
    x1 = np.asarray(profile_shift_1, dtype=float)
    x2 = np.asarray(profile_shift_2, dtype=float)
    total = x1 + x2
    outside = (x1 < x2 - _RANGE_TOLERANCE) | (total < -0.5 - _RANGE_TOLERANCE) | (
        total > 2.0 + _RANGE_TOLERANCE
    )
    if np.any(outside):
        warnings.warn(
            "ISO 6336-1 Method B flexibility q' is used outside its validity range "
            f"(x1 >= x2 and -0.5 <= x1 + x2 <= 2): got x1 = {profile_shift_1!r}, "
            f"x2 = {profile_shift_2!r}; the value is extrapolated",
            UserWarning,
            stacklevel=2,
        )
    q = _flexibility_regression_mm_um_per_n(
        np.asarray(virtual_teeth_1, dtype=float), np.asarray(virtual_teeth_2, dtype=float), x1, x2
    )
    q = q * _MM_UM_PER_N
    return q if q.ndim else float(q)


def basic_rack_factor_iso6336(dedendum_coefficient, normal_pressure_angle):
    """Basic-rack factor C_B of ISO 6336-1 Method B.

    Parameters
    ----------
    dedendum_coefficient : float or array_like
        Dedendum of the basic rack h_fP/m_n [-].
    normal_pressure_angle : float or array_like
        Pressure angle of the basic rack alpha_Pn [rad].

    Returns
    -------
    float or ndarray
        C_B [-].

    Notes
    -----
    ISO 6336-1:2019 Method B; MODEL.md Sect. 3:
    C_B = [1 + 0.5 (1.2 - h_fP/m_n)] [1 - 0.02 (20 deg - alpha_Pn)], alpha_Pn in degrees.
    For pinion and wheel cut by different racks ISO takes the mean of the two C_B.

    Examples
    --------
    >>> round(float(basic_rack_factor_iso6336(1.25, np.deg2rad(20.0))), 6)
    0.975
    """
    h = np.asarray(dedendum_coefficient, dtype=float)
    alpha_deg = np.rad2deg(np.asarray(normal_pressure_angle, dtype=float))
    result = (1.0 + 0.5 * (1.2 - h)) * (1.0 - 0.02 * (20.0 - alpha_deg))
    return result if result.ndim else float(result)


def single_tooth_stiffness_iso6336(
    virtual_teeth_1,
    virtual_teeth_2,
    profile_shift_1,
    profile_shift_2,
    *,
    helix_angle,
    normal_pressure_angle=_ISO_PRESSURE_ANGLE,
    basic_rack_dedendum_1=1.25,
    basic_rack_dedendum_2=1.25,
    theoretical_correction=0.8,
    blank_factor=1.0,
    specific_load=None,
):
    """Single-tooth (pair) stiffness per unit face width c' (ISO 6336-1 Method B).

    Parameters
    ----------
    virtual_teeth_1, virtual_teeth_2 : float or array_like
        Virtual numbers of teeth z/cos^3(beta) [-].
    profile_shift_1, profile_shift_2 : float or array_like
        Profile-shift coefficients [-].
    helix_angle : float
        Reference helix angle beta [rad].
    normal_pressure_angle : float, optional
        Basic-rack pressure angle alpha_Pn [rad].
    basic_rack_dedendum_1, basic_rack_dedendum_2 : float, optional
        Basic-rack dedendum h_fP/m_n of the racks cutting pinion and wheel [-].
    theoretical_correction : float, optional
        C_M, ratio of measured to theoretical stiffness, 0.8 in ISO [-].
    blank_factor : float, optional
        C_R, 1 for solid gear blanks [-].
    specific_load : float, optional
        F_t K_A / b [N/m]; below 100 N/mm ISO scales c' by (F_t K_A/b / 100 N/mm)^0.25.
        ``None`` (default) assumes >= 100 N/mm (5000 N m on the paper's pinion gives about
        570 N/mm).

    Returns
    -------
    float or ndarray
        c' [N/m^2] (N/m per metre of face width; 1 N/(mm.um) = 1e9 N/m^2).

    Notes
    -----
    ISO 6336-1:2019 Method B; MODEL.md Sect. 3:
    c'_th = 1/q',  c' = c'_th C_M C_R C_B cos(beta),  C_B the mean of the two racks' factors.
    Warns like :func:`single_tooth_flexibility_iso6336` outside its range.

    Examples
    --------
    >>> c = single_tooth_stiffness_iso6336(31.349, 139.450, 1.0, 1.0,
    ...     helix_angle=np.deg2rad(13.0))
    >>> round(float(c) / 1e9, 3)
    16.028
    """
    q = single_tooth_flexibility_iso6336(
        virtual_teeth_1, virtual_teeth_2, profile_shift_1, profile_shift_2
    )
    c_b = 0.5 * (
        basic_rack_factor_iso6336(basic_rack_dedendum_1, normal_pressure_angle)
        + basic_rack_factor_iso6336(basic_rack_dedendum_2, normal_pressure_angle)
    )
    c = theoretical_correction * blank_factor * c_b * math.cos(helix_angle) / np.asarray(q)
    if specific_load is not None:
        load = np.asarray(specific_load, dtype=float)
        c = c * np.where(
            load < _REFERENCE_SPECIFIC_LOAD,
            (np.maximum(load, 0.0) / _REFERENCE_SPECIFIC_LOAD) ** 0.25,
            1.0,
        )
    return c if np.ndim(c) else float(c)


def _geometry_flexibility_arguments(geometry):
    zn1, zn2 = (virtual_teeth_iso6336(z, geometry.helix_angle) for z in geometry.teeth)
    return zn1, zn2, geometry.profile_shift[0], geometry.profile_shift[1]


def _warn_contact_ratio_range(geometry):
    if geometry.transverse_contact_ratio < 1.2:
        warnings.warn(
            "ISO 6336-1 c_gamma_alpha = c'(0.75 eps_alpha + 0.25) is meant for "
            f"eps_alpha >= 1.2, got eps_alpha = {geometry.transverse_contact_ratio:.4f}; "
            "the mean stiffness may be overestimated",
            UserWarning,
            stacklevel=3,
        )
    if geometry.helix_angle > math.radians(30.0) + _RANGE_TOLERANCE:
        warnings.warn(
            "ISO 6336-1 Method B mesh stiffness is meant for helix angles <= 30 deg, got "
            f"{math.degrees(geometry.helix_angle):.3f} deg",
            UserWarning,
            stacklevel=3,
        )


def mesh_stiffness_iso6336(
    geometry,
    *,
    theoretical_correction=0.8,
    blank_factor=1.0,
    specific_load=None,
):
    """Mean mesh stiffness k_m of a gear pair by ISO 6336-1 Method B.

    Parameters
    ----------
    geometry : GearPairGeometry
        The gear pair (teeth, helix, profile shift, pressure angle, dedendum coefficients as
        the basic-rack h_fP/m_n, face width, eps_alpha).
    theoretical_correction : float, optional
        C_M [-].
    blank_factor : float, optional
        C_R [-].
    specific_load : float, optional
        F_t K_A / b [N/m], see :func:`single_tooth_stiffness_iso6336`.

    Returns
    -------
    float
        k_m = c_gamma_alpha b [N/m], a transverse-plane stiffness: use it with the transverse
        mesh coordinate (a spring along the normal line of action has k_m / cos^2(beta_b)).

    Notes
    -----
    ISO 6336-1:2019 Method B; MODEL.md Sect. 3: c_gamma_alpha = c'(0.75 eps_alpha + 0.25),
    k_m = c_gamma_alpha b.  Warns outside x1 >= x2, -0.5 <= x1 + x2 <= 2, for
    eps_alpha < 1.2 and for beta > 30 deg; never refuses.  Units trap: with q' in mm.um/N and
    b in m the result would be 1e3 (or 1e9) too small; here everything is SI.

    Examples
    --------
    >>> from gearrotor.geometry.involute import gear_pair_wang_2021
    >>> round(mesh_stiffness_iso6336(gear_pair_wang_2021()) / 1e9, 4)
    2.8946
    """
    _warn_contact_ratio_range(geometry)
    c = single_tooth_stiffness_iso6336(
        *_geometry_flexibility_arguments(geometry),
        helix_angle=geometry.helix_angle,
        normal_pressure_angle=geometry.normal_pressure_angle,
        basic_rack_dedendum_1=geometry.dedendum_coefficient[0],
        basic_rack_dedendum_2=geometry.dedendum_coefficient[1],
        theoretical_correction=theoretical_correction,
        blank_factor=blank_factor,
        specific_load=specific_load,
    )
    c_gamma_alpha = c * (0.75 * geometry.transverse_contact_ratio + 0.25)
    return float(c_gamma_alpha * geometry.face_width)


def mesh_stiffness_paper_eq6(geometry):
    """Mean mesh stiffness as printed in Eq. (6) of the paper, k_m = (0.75 eps + 0.25) B / q.

    Parameters
    ----------
    geometry : GearPairGeometry
        The gear pair.

    Returns
    -------
    float
        k_m [N/m].

    Notes
    -----
    Eq. (6) of Wang et al. (2021), with q from Eq. (5) evaluated with the corrected virtual
    numbers of teeth z/cos^3(beta) (the printed z cos^3(beta) is an erratum).  It drops the
    ISO factors C_M C_R C_B cos(beta) (0.760 for the paper's pair), so it is 1/0.760 = 1.32
    times the ISO value.  Kept as the ``paper`` stiffness option; MODEL.md Sect. 3.

    Examples
    --------
    The paper's pair, and the ratio 1/0.760 to the ISO value:

    >>> from gearrotor.geometry.involute import gear_pair_wang_2021
    >>> g = gear_pair_wang_2021()
    >>> k_m = mesh_stiffness_paper_eq6(g)
    >>> round(k_m / 1e9, 4), round(k_m / mesh_stiffness_iso6336(g), 3)
    (3.8086, 1.316)
    """
    q = single_tooth_flexibility_iso6336(*_geometry_flexibility_arguments(geometry))
    return float((0.75 * geometry.transverse_contact_ratio + 0.25) * geometry.face_width / q)


class StiffnessHarmonics(NamedTuple):
    """Fourier coefficients of the mesh stiffness relative to its mean.

    k(phase) = k_m [1 + sum_n relative_cos[n-1] cos(2 pi n phase)
    + relative_sin[n-1] sin(2 pi n phase)].

    Attributes
    ----------
    relative_cos : ndarray
        k_cos,n / k_m for n = 1..N [-].
    relative_sin : ndarray
        k_sin,n / k_m [-].
    """

    relative_cos: np.ndarray
    relative_sin: np.ndarray


def stiffness_harmonics_from_contact_lines(geometry, n_harmonics=1, n_phase=512):
    """Harmonics of the mesh stiffness from the total contact-line length L(t).

    Parameters
    ----------
    geometry : GearPairGeometry
        The gear pair.
    n_harmonics : int, optional
        Number of harmonics N, 1 <= N < n_phase/2 [-].
    n_phase : int, optional
        Samples of L over one mesh period (uniform, phase j/n_phase) [-].

    Returns
    -------
    StiffnessHarmonics
        (relative_cos, relative_sin), each of shape (N,), relative to the mean [-]; multiply
        by k_m to get the k1, k2 of Eq. (7) in N/m.

    Notes
    -----
    MODEL.md Sect. 4: the stiffness is taken proportional to L(t) (Kar & Mohanty 2007,
    MODEL.md Sect. 8), so k_n / k_m = (2/mean L) (1/N) sum_j L_j [cos, sin](2 pi n j/N).
    The phase origin is that of :mod:`gearrotor.geometry.contact_lines` (omega_m t =
    2 pi phase).  L is continuous and piecewise linear for helical gears, so the sampled
    coefficients converge as 1/n_phase^2; for spur gears L jumps and they converge as
    1/n_phase.  For the paper's pair eps_beta = 2.07 is close to an integer and the first
    harmonic is only ~1.4 % (1.3 % with tip shortening).

    Examples
    --------
    >>> from gearrotor.geometry.involute import gear_pair_wang_2021
    >>> g = gear_pair_wang_2021()
    >>> h = stiffness_harmonics_from_contact_lines(g)
    >>> round(float(np.hypot(h.relative_cos[0], h.relative_sin[0])) * 100, 2)
    1.38
    """
    n_harmonics = int(n_harmonics)
    n_phase = int(n_phase)
    if n_harmonics < 1 or 2 * n_harmonics >= n_phase:
        raise ValueError(
            f"need 1 <= n_harmonics < n_phase/2, got n_harmonics = {n_harmonics}, "
            f"n_phase = {n_phase}"
        )
    phase = np.arange(n_phase) / n_phase
    length = contact_line_length_for_pair(geometry, phase)
    spectrum = np.fft.rfft(length) / n_phase
    mean = spectrum[0].real
    coefficients = 2.0 * spectrum[1 : n_harmonics + 1] / mean
    return StiffnessHarmonics(relative_cos=coefficients.real, relative_sin=-coefficients.imag)


def mesh_stiffness_time_varying(mesh_phase, mean_stiffness, harmonics_cos=(), harmonics_sin=()):
    """Time-varying mesh stiffness as a Fourier series (Eq. 7, any number of harmonics).

    Parameters
    ----------
    mesh_phase : float or array_like
        Fraction of a mesh period, omega_m t / (2 pi) [-].
    mean_stiffness : float or array_like
        k_m [N/m].
    harmonics_cos, harmonics_sin : array_like, optional
        Amplitudes k_cos,n and k_sin,n of harmonic n = 1, 2, ... [N/m] (not relative: multiply
        :class:`StiffnessHarmonics` by k_m).  Missing trailing entries count as 0.

    Returns
    -------
    float or ndarray
        k(t) = k_m + sum_n [k_cos,n cos(2 pi n phase) + k_sin,n sin(2 pi n phase)] [N/m],
        shape of ``mesh_phase`` broadcast with ``mean_stiffness``.

    Notes
    -----
    Eq. (7) of the paper (after Kahraman & Singh 1991) keeps n = 1 only; omega_m = z1 Omega1.

    Examples
    --------
    >>> float(mesh_stiffness_time_varying(0.25, 3.0e9, [1.0e7], [2.0e7]))
    3020000000.0
    """
    phase = np.asarray(mesh_phase, dtype=float)
    k_cos = np.atleast_1d(np.asarray(harmonics_cos, dtype=float))
    k_sin = np.atleast_1d(np.asarray(harmonics_sin, dtype=float))
    if k_cos.ndim != 1 or k_sin.ndim != 1:
        raise ValueError("harmonics_cos and harmonics_sin must be 1-D sequences of amplitudes")
    n = max(k_cos.size, k_sin.size)
    k_cos = np.pad(k_cos, (0, n - k_cos.size))
    k_sin = np.pad(k_sin, (0, n - k_sin.size))
    result = np.asarray(mean_stiffness, dtype=float) + np.zeros_like(phase)
    for order in range(1, n + 1):
        angle = 2.0 * np.pi * order * phase
        result = result + k_cos[order - 1] * np.cos(angle) + k_sin[order - 1] * np.sin(angle)
    return result if result.ndim else float(result)


def mesh_stiffness_series_thermal(mesh_stiffness, thermal_stiffness):
    """Mesh stiffness in series with the thermal stiffness, 1/k = 1/k_m + 1/k_T (Eq. 8).

    Parameters
    ----------
    mesh_stiffness : float or array_like
        k_m(t) [N/m], >= 0.
    thermal_stiffness : float or array_like
        k_T [N/m], >= 0; ``np.inf`` means no thermal effect.

    Returns
    -------
    float or ndarray
        k(t) [N/m]; exactly k_m when k_T = inf, 0 when either is 0.

    Notes
    -----
    Eq. (8) of the paper, k = k_m k_T / (k_m + k_T), written as a compliance sum so that
    k_T -> inf is finite and exact (MODEL.md Sect. 4).

    Examples
    --------
    >>> mesh_stiffness_series_thermal(3.0e9, np.inf)
    3000000000.0
    >>> round(mesh_stiffness_series_thermal(3.0e9, 1.0e11) / 1e9, 6)
    2.912621
    """
    k_m = np.asarray(mesh_stiffness, dtype=float)
    k_t = np.asarray(thermal_stiffness, dtype=float)
    with np.errstate(divide="ignore"):
        compliance = 1.0 / k_m + 1.0 / k_t
        result = 1.0 / compliance
    return result if result.ndim else float(result)

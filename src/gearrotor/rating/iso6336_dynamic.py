"""Dynamic factor K_v of ISO 6336-1 Method B, and the ISO 1328-1 deviations it needs.

The form implemented is ISO 6336-1:2006 (second edition), clause 6.5 (Method B):
the resonance running speed n_E1 (Eq. 6) from the mesh stiffness c_gamma_alpha
and the reduced mass m_red of the pair (Eq. 7; for solid gears Eq. 30), the
resonance ratio N = n1/n_E1 (Eq. 9), the lower limit of the main resonance
range N_S (Eqs. 11-12), the factors B_p, B_f, B_k (Eqs. 15-17) with the
coefficients C_v1 ... C_v7 of Table 8, and K_v in the four ranges: subcritical
N <= N_S (Eqs. 13-14), main resonance N_S < N <= 1.15 (Eq. 20), intermediate
1.15 < N < 1.5 (Eq. 22, linear between the values at 1.15 and 1.5), supercritical
N >= 1.5 (Eq. 21).  The 2019 edition keeps these formulas.

The deviations are the ISO 1328-1:1995 tolerance formulas for accuracy grade Q:
single pitch deviation f_pt (clause 6.1, used by ISO 6336-1 for the base pitch
deviation f_pb) and profile form deviation f_f_alpha (Annex B), scaled from
grade 5 by 2^(0.5 (Q - 5)).  They are evaluated at the gear's own module and
reference diameter and not rounded (the standard tabulates them at the
geometric mean of its size ranges and rounds them); the difference is a few per
cent of a deviation.

The standard's units (N/mm, um, kg/mm, min^-1) are converted at the boundary of
each function; arguments and results are SI.

References
----------
.. [1] ISO 6336-1:2006, Calculation of load capacity of spur and helical gears,
   Part 1: Basic principles, introduction and general influence factors, 6.5.
.. [2] ISO 1328-1:1995, Cylindrical gears, ISO system of accuracy, Part 1,
   6.1 and Annex B.
"""

from __future__ import annotations

import math

import numpy as np

from gearrotor.docstrings import fill_docstrings

__all__ = [
    "SPEED_RANGES",
    "dynamic_factor_coefficients_iso6336",
    "dynamic_factor_iso6336_method_b",
    "main_resonance_lower_limit_iso6336",
    "pitch_deviation_iso1328",
    "profile_form_deviation_iso1328",
    "reduced_mass_solid_gears_iso6336",
    "resonance_speed_iso6336",
    "running_in_allowance_case_hardened_iso6336",
    "running_in_tip_relief_iso6336",
    "speed_range_iso6336",
]

#: Names of the speed ranges of ISO 6336-1 6.5.3, in the order of :func:`speed_range_iso6336`.
SPEED_RANGES = ("subcritical", "main resonance", "intermediate", "supercritical")

_N_PER_MM = 1e3  # N/m per N/mm
_UM = 1e-6

# The parameters of the two ISO 1328-1 deviations (filled in by fill_docstrings below them).
_ISO1328_PARAMETERS = """\
Parameters
----------
normal_module : float or array_like
    m_n [m].
reference_diameter : float or array_like
    d [m].
grade : int or array_like
    Accuracy grade Q, 0 (finest) to 12 [-].
"""


def _iso1328_deviation(grade_5_value, normal_module, reference_diameter, grade):
    """An ISO 1328-1:1995 deviation for grade Q, g(m_n, d) 2^(0.5 (Q - 5)) [m].

    ``grade_5_value(m, d)`` is the standard's formula of grade 5 in um, with m_n and d in
    mm; the standard steps from grade to grade by sqrt 2.  The value is not rounded (module
    docstring).
    """
    m = np.asarray(normal_module, dtype=float) * 1e3
    d = np.asarray(reference_diameter, dtype=float) * 1e3
    q = np.asarray(grade, dtype=float)
    return (grade_5_value(m, d) * 2.0 ** (0.5 * (q - 5.0)) * _UM)[()]


def pitch_deviation_iso1328(normal_module, reference_diameter, grade):
    """Single pitch deviation f_pt of ISO 1328-1:1995 for an accuracy grade.

    {parameters}

    Returns
    -------
    float or ndarray
        f_pt [m].

    Notes
    -----
    ISO 1328-1:1995, 6.1: f_pt = (0.3 (m_n + 0.4 sqrt(d)) + 4) 2^(0.5 (Q - 5)) um with
    m_n and d in mm, evaluated at the given m_n and d, not rounded (module docstring).
    ISO 6336-1 6.5.9 takes the base pitch deviation f_pb of the pair as f_pt of the
    coarser gear.

    Examples
    --------
    Pinion of the example (m_n 4.5 mm, d = 29 x 4.5 / cos 13 deg = 133.93 mm), grade 5:

    >>> print(f"{pitch_deviation_iso1328(4.5e-3, 0.13393, 5) * 1e6:.3f} um")
    6.739 um
    """
    return _iso1328_deviation(
        lambda m, d: 0.3 * (m + 0.4 * np.sqrt(d)) + 4.0, normal_module, reference_diameter,
        grade)


def profile_form_deviation_iso1328(normal_module, reference_diameter, grade):
    """Profile form deviation f_f_alpha of ISO 1328-1:1995 for an accuracy grade.

    {parameters}

    Returns
    -------
    float or ndarray
        f_f_alpha [m].

    Notes
    -----
    ISO 1328-1:1995, Annex B.2.1: f_f_alpha = (2.5 sqrt(m_n) + 0.17 sqrt(d) + 0.5)
    2^(0.5 (Q - 5)) um with m_n and d in mm (not rounded).

    Examples
    --------
    >>> print(f"{profile_form_deviation_iso1328(4.5e-3, 0.13393, 5) * 1e6:.3f} um")
    7.771 um
    """
    return _iso1328_deviation(
        lambda m, d: 2.5 * np.sqrt(m) + 0.17 * np.sqrt(d) + 0.5, normal_module,
        reference_diameter, grade)


fill_docstrings(pitch_deviation_iso1328, profile_form_deviation_iso1328,
                parameters=_ISO1328_PARAMETERS)


def running_in_allowance_case_hardened_iso6336(deviation):
    """Running-in allowance y of case-hardened or nitrided gears (ISO 6336-1).

    Parameters
    ----------
    deviation : float or array_like
        The deviation that runs in: f_pb for y_p, f_f_alpha for y_f [m].

    Returns
    -------
    float or ndarray
        y = 0.075 x deviation, at most 3 um [m].

    Notes
    -----
    ISO 6336-1:2006, running-in allowance y_alpha for case-hardened and nitrided
    steels (y_alpha = 0.075 f_pb, y_alpha <= 3 um); for K_v the same rule gives
    y_p from f_pb and y_f from f_f_alpha.  Through-hardened steels have another rule
    (160/sigma_Hlim f_pb): give y_p, y_f as ``rating`` keys for them.

    Examples
    --------
    >>> print(f"{running_in_allowance_case_hardened_iso6336(6.739e-6) * 1e6:.4f} um")
    0.5054 um
    >>> print(f"{running_in_allowance_case_hardened_iso6336(60e-6) * 1e6:.1f} um")
    3.0 um
    """
    f = np.asarray(deviation, dtype=float)
    return np.minimum(0.075 * f, 3.0 * _UM)[()]


def running_in_tip_relief_iso6336(contact_fatigue_limit):
    """Tip relief by running-in C_ay of ISO 6336-1 (for gears without designed tip relief).

    Parameters
    ----------
    contact_fatigue_limit : float or array_like
        Allowable stress number for contact sigma_Hlim of the material [Pa].

    Returns
    -------
    float or ndarray
        C_ay = (1/18) (sigma_Hlim / 97 - 18.45)^2 + 1.5 um, sigma_Hlim in N/mm^2 [m].

    Notes
    -----
    ISO 6336-1:2006, 6.5.9 (C_a in B_k, Eq. 17, is C_ay when the flanks have no tip
    relief); for a pair of different materials the mean of the two values.

    Examples
    --------
    Case-hardened steel, sigma_Hlim = 1500 N/mm^2:

    >>> print(f"{running_in_tip_relief_iso6336(1500e6) * 1e6:.3f} um")
    1.995 um
    """
    s = np.asarray(contact_fatigue_limit, dtype=float) / 1e6
    return ((s / 97.0 - 18.45) ** 2 / 18.0 + 1.5) * _UM


def reduced_mass_solid_gears_iso6336(*, mean_diameter_1, base_diameter_1, density_1,
                                      density_2, gear_ratio):
    """Reduced mass per unit face width m_red of a pair of solid gears (ISO 6336-1 Eq. 30).

    Parameters
    ----------
    mean_diameter_1 : float or array_like
        d_m1 = (d_a1 + d_f1)/2 of the pinion [m].
    base_diameter_1 : float or array_like
        d_b1 [m].
    density_1, density_2 : float or array_like
        rho of pinion and wheel [kg/m^3].
    gear_ratio : float or array_like
        u = z2/z1 [-].

    Returns
    -------
    float or ndarray
        m_red [kg/m] (kg per metre of face width).

    Notes
    -----
    ISO 6336-1:2006 Eq. (30): m_red = (pi/8) (d_m1/d_b1)^2 d_m1^2 / (1/rho_1 + 1/(rho_2 u^2)),
    the reduced mass m1* m2*/(m1* + m2*) of Eq. (7) with m* = J*/r_b^2 of solid discs
    of diameter d_m.  :func:`resonance_speed_iso6336` takes any m_red, e.g. the
    model's own equivalent mass divided by the face width.
    """
    dm = np.asarray(mean_diameter_1, dtype=float)
    db = np.asarray(base_diameter_1, dtype=float)
    u = np.asarray(gear_ratio, dtype=float)
    return (math.pi / 8.0 * (dm / db) ** 2 * dm**2
            / (1.0 / np.asarray(density_1, float) + 1.0 / (np.asarray(density_2, float) * u**2)))


def resonance_speed_iso6336(*, mesh_stiffness_per_width, reduced_mass_per_width, pinion_teeth):
    """Resonance running speed of the pinion n_E1 (ISO 6336-1 Eq. 6).

    Parameters
    ----------
    mesh_stiffness_per_width : float or array_like
        Mean mesh stiffness c_gamma_alpha [N/m^2] (N/m per metre of face width;
        1 N/(mm um) = 1e9 N/m^2).
    reduced_mass_per_width : float or array_like
        m_red [kg/m].
    pinion_teeth : int or array_like
        z1 [-].

    Returns
    -------
    float or ndarray
        Omega_E1 = sqrt(c_gamma_alpha / m_red) / z1 [rad/s] (the pinion speed whose mesh
        frequency equals the natural frequency of the mesh).

    Notes
    -----
    ISO 6336-1:2006 Eq. (6): n_E1 = 30000/(pi z1) sqrt(c_gamma_alpha/m_red) min^-1 with
    c_gamma_alpha in N/(mm um) and m_red in kg/mm, which is the SI form above.

    Examples
    --------
    The example's pair: c_gamma_alpha = k_m / b = 2.8946e9 / 0.13, m_red = m_e / b with
    the model's m_e = 7.80 kg:

    >>> w = resonance_speed_iso6336(mesh_stiffness_per_width=2.8946e9 / 0.13,
    ...                             reduced_mass_per_width=7.80 / 0.13, pinion_teeth=29)
    >>> print(f"{w * 30 / 3.141592653589793:.0f} rpm")
    6343 rpm
    """
    c = np.asarray(mesh_stiffness_per_width, dtype=float)
    m = np.asarray(reduced_mass_per_width, dtype=float)
    return (np.sqrt(c / m) / np.asarray(pinion_teeth, dtype=float))[()]


def main_resonance_lower_limit_iso6336(specific_load):
    """Lower limit N_S of the main resonance range (ISO 6336-1 Eqs. 11-12).

    Parameters
    ----------
    specific_load : float or array_like
        F_t K_A / b [N/m].

    Returns
    -------
    float or ndarray
        N_S = 0.5 + 0.35 sqrt(F_t K_A/b / 100 N/mm) below 100 N/mm (Eq. 11), 0.85 at
        and above (Eq. 12) [-].

    Examples
    --------
    >>> print(main_resonance_lower_limit_iso6336(50e3), main_resonance_lower_limit_iso6336(2e5))
    0.7474873734152916 0.85
    """
    w = np.asarray(specific_load, dtype=float) / _N_PER_MM
    return np.where(w < 100.0, 0.5 + 0.35 * np.sqrt(np.maximum(w, 0.0) / 100.0), 0.85)[()]


def dynamic_factor_coefficients_iso6336(total_contact_ratio):
    """Coefficients C_v1 ... C_v7 of ISO 6336-1 Table 8.

    Parameters
    ----------
    total_contact_ratio : float
        eps_gamma = eps_alpha + eps_beta [-], > 1.

    Returns
    -------
    dict
        ``{"C_v1": .., ..., "C_v7": ..}`` [-].

    Notes
    -----
    ISO 6336-1:2006 Table 8.  1 < eps_gamma <= 2: C_v1 = 0.32, C_v2 = 0.34,
    C_v3 = 0.23, C_v4 = 0.90, C_v5 = 0.47, C_v6 = 0.47.  eps_gamma > 2:
    C_v1 = 0.32, C_v2 = 0.57/(eps_gamma - 0.3), C_v3 = 0.096/(eps_gamma - 1.56),
    C_v4 = (0.57 - 0.05 eps_gamma)/(eps_gamma - 1.44), C_v5 = 0.47,
    C_v6 = 0.12/(eps_gamma - 1.74).  C_v7 = 0.75 for 1 < eps_gamma <= 1.5,
    0.125 sin(pi (eps_gamma - 2)) + 0.875 for 1.5 < eps_gamma <= 2.5, 1 above.

    Raises
    ------
    ValueError
        For eps_gamma <= 1 (the table starts above 1).
    """
    e = float(total_contact_ratio)
    if not e > 1.0:
        raise ValueError(f"total_contact_ratio must be > 1 (ISO 6336-1 Table 8), got {e!r}")
    if e <= 2.0:
        c2, c3, c4, c6 = 0.34, 0.23, 0.90, 0.47
    else:
        c2 = 0.57 / (e - 0.3)
        c3 = 0.096 / (e - 1.56)
        c4 = (0.57 - 0.05 * e) / (e - 1.44)
        c6 = 0.12 / (e - 1.74)
    if e <= 1.5:
        c7 = 0.75
    elif e <= 2.5:
        c7 = 0.125 * math.sin(math.pi * (e - 2.0)) + 0.875
    else:
        c7 = 1.0
    return {"C_v1": 0.32, "C_v2": c2, "C_v3": c3, "C_v4": c4, "C_v5": 0.47, "C_v6": c6,
            "C_v7": c7}


def speed_range_iso6336(resonance_ratio, lower_limit):
    """Index of the ISO 6336-1 speed range of N in :data:`SPEED_RANGES`.

    Parameters
    ----------
    resonance_ratio : float or array_like
        N = n1 / n_E1 [-].
    lower_limit : float or array_like
        N_S [-].

    Returns
    -------
    int or ndarray of int
        0 subcritical (N <= N_S), 1 main resonance (N_S < N <= 1.15), 2 intermediate
        (1.15 < N < 1.5), 3 supercritical (N >= 1.5).

    Examples
    --------
    >>> [int(speed_range_iso6336(n, 0.85)) for n in (0.5, 0.85, 1.0, 1.15, 1.2, 1.5)]
    [0, 0, 1, 1, 2, 3]
    """
    n = np.asarray(resonance_ratio, dtype=float)
    return np.select([n <= lower_limit, n <= 1.15, n < 1.5], [0, 1, 2], 3)[()]


def dynamic_factor_iso6336_method_b(*, resonance_ratio, specific_load, single_stiffness,
                                    pitch_deviation, profile_deviation, tip_relief,
                                    total_contact_ratio):
    """Dynamic factor K_v of ISO 6336-1 Method B in each speed range.

    Parameters
    ----------
    resonance_ratio : float or array_like
        N = n1 / n_E1 [-].
    specific_load : float
        F_t K_A / b [N/m], > 0.
    single_stiffness : float
        c' [N/m^2].
    pitch_deviation : float
        Effective base pitch deviation f_pb,eff = f_pb - y_p [m], >= 0.
    profile_deviation : float
        Effective profile form deviation f_f_alpha,eff = f_f_alpha - y_f [m], >= 0.
    tip_relief : float
        C_a [m] (C_ay of :func:`running_in_tip_relief_iso6336` without designed relief).
    total_contact_ratio : float
        eps_gamma [-].

    Returns
    -------
    float or ndarray
        K_v [-].

    Notes
    -----
    ISO 6336-1:2006: B_p = c' f_pb,eff / (F_t K_A/b) (Eq. 15),
    B_f = c' f_f_alpha,eff / (F_t K_A/b) (Eq. 16), B_k = |1 - c' C_a / (F_t K_A/b)|
    (Eq. 17); with the C_v of :func:`dynamic_factor_coefficients_iso6336`:

    - subcritical, N <= N_S: K_v = N K + 1, K = C_v1 B_p + C_v2 B_f + C_v3 B_k (Eqs. 13-14);
    - main resonance, N_S < N <= 1.15: K_v = C_v1 B_p + C_v2 B_f + C_v4 B_k + 1 (Eq. 20);
    - intermediate, 1.15 < N < 1.5: K_v = K_v(1.5) + (K_v(1.15) - K_v(1.5)) (1.5 - N)/0.35
      (Eq. 22);
    - supercritical, N >= 1.5: K_v = C_v5 B_p + C_v6 B_f + C_v7 (Eq. 21).

    Examples
    --------
    The hand calculation of ``tests/test_rating.py``: c' = 14 N/(mm um), 600 N/mm,
    f_pb,eff = 10 um, f_f_alpha,eff = 8 um, C_a = 2 um, eps_gamma = 1.8, N = 0.5:

    >>> kv = dynamic_factor_iso6336_method_b(resonance_ratio=0.5, specific_load=600e3,
    ...     single_stiffness=14e9, pitch_deviation=10e-6, profile_deviation=8e-6,
    ...     tip_relief=2e-6, total_contact_ratio=1.8)
    >>> print(f"{kv:.5f}")
    1.17870
    """
    w = float(specific_load)
    if not w > 0:
        raise ValueError(f"specific_load must be > 0 N/m, got {w!r}: K_v divides by F_t K_A/b")
    c = dynamic_factor_coefficients_iso6336(total_contact_ratio)
    b_p = single_stiffness * pitch_deviation / w
    b_f = single_stiffness * profile_deviation / w
    b_k = abs(1.0 - single_stiffness * tip_relief / w)
    n = np.asarray(resonance_ratio, dtype=float)
    n_s = float(main_resonance_lower_limit_iso6336(w))
    k_sub = n * (c["C_v1"] * b_p + c["C_v2"] * b_f + c["C_v3"] * b_k) + 1.0
    k_main = c["C_v1"] * b_p + c["C_v2"] * b_f + c["C_v4"] * b_k + 1.0
    k_super = c["C_v5"] * b_p + c["C_v6"] * b_f + c["C_v7"]
    k_mid = k_super + (k_main - k_super) * (1.5 - n) / 0.35
    return np.select([n <= n_s, n <= 1.15, n < 1.5], [k_sub, k_main, k_mid], k_super)[()]

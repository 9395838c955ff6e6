"""Thermal deformation of the teeth, thermal force and thermal stiffness.

MODEL.md §12, the paper's Eqs. (19)-(23), after Gou, Zhu and Qi (2017). In
Eqs. (19)-(20) the paper's λ is the linear expansion coefficient and its μ is
Poisson's ratio (MODEL.md §13); temperatures are rises over the reference
(assembly) temperature.

References
----------
.. [1] X. Gou, L. Zhu, C. Qi, "Nonlinear dynamic model of a gear-rotor-bearing
   system considering the flash temperature", J. Sound Vib. 410, 187-208, 2017.
.. [2] Wang et al., Mech. Sci. 12, 677-688, 2021 (the paper), Eqs. (19)-(23).
.. [3] ISO 21771:2007, transverse tooth thickness of a profile-shifted helical
   gear, s_t = m_n (π/2 + 2 x tan α_n) / cos β.
"""

from __future__ import annotations

import numpy as np

from gearrotor.docstrings import fill_docstrings

__all__ = [
    "reference_angular_tooth_thickness",
    "tooth_thickness_quantity",
    "base_circle_growth_gou",
    "profile_deformation_gou",
    "thermal_thickening",
    "thermal_force",
    "thermal_stiffness",
    "tooth_force",
]

# Arguments that several functions below take (filled in by fill_docstrings at the end).
_ARGUMENTS = {
    "base_radius": """\
base_radius : float or array_like
    Base radius r_b [m].
""",
    "thickening": """\
thickening : float or array_like
    Thermal thickening e_T = |σ1| + |σ2| [m] (≥ 0, :func:`thermal_thickening`).
""",
    "mesh_force": """\
mesh_force : float or array_like
    Mesh force F_m [N].
""",
}


def _involute(angle):
    return np.tan(angle) - angle


def reference_angular_tooth_thickness(teeth, profile_shift, normal_pressure_angle):
    """Angular tooth thickness at the reference circle, s/r = (π + 4 x tan α_n)/z.

    Parameters
    ----------
    teeth : int, float or array_like
        Number of teeth z [-].
    profile_shift : float or array_like
        Profile-shift coefficient x [-], in the normal section (ISO convention,
        x m_n the shift; the paper's "modification coefficient").
    normal_pressure_angle : float or array_like
        Normal pressure angle α_n [rad].

    Returns
    -------
    float or ndarray
        s/r [rad], the transverse tooth thickness at the reference circle over
        the reference radius (backlash-free tooth).

    Notes
    -----
    MODEL.md §12, input of the paper's Eq. (19). For a helical gear in the
    transverse plane, s_t = m_n (π/2 + 2 x tan α_n)/cos β [3]_ and
    r = z m_n/(2 cos β), so s_t/r = (π + 4 x tan α_n)/z: the **normal** pressure
    angle is correct with the normal shift coefficient x. The transverse form is
    the same number, (π + 4 x_t tan α_t)/z with x_t = x cos β; writing α_t with
    the normal x would overstate the shift term by 1/cos β (for the paper's
    pinion: σ −0.889 µm instead of −0.841 µm).

    Examples
    --------
    Pinion of the paper's pair (z = 29, x = 1, α_n = 20°):

    >>> import numpy as np
    >>> print(f"{reference_angular_tooth_thickness(29, 1.0, np.deg2rad(20.0)):.5f}")
    0.15853
    """
    return (
        np.pi + 4.0 * np.asarray(profile_shift, dtype=float) * np.tan(normal_pressure_angle)
    ) / (np.asarray(teeth, dtype=float))


def tooth_thickness_quantity(base_radius, angular_tooth_thickness):
    """Tooth-thickness quantity l = r_b s/r of the paper's Eq. (19).

    Parameters
    ----------
    {base_radius}
    angular_tooth_thickness : float or array_like
        Angular tooth thickness at the reference circle s/r [rad]
        (:func:`reference_angular_tooth_thickness`).

    Returns
    -------
    float or ndarray
        l [m], so that l/r_b in Eq. (19) is the angular thickness s/r.

    Notes
    -----
    MODEL.md §12. With this l the bracket of Eq. (19), l/r_b − 2(inv α_k − inv α),
    is the angular tooth thickness at the tip circle. The paper's text calls l the
    face width; that literal reading (pass the face width, 0.13 m, to
    :func:`profile_deformation_gou` instead) gives about −70 µm for 100 K on the
    paper's pinion, more than twice the backlash.

    Examples
    --------
    >>> print(f"{tooth_thickness_quantity(0.06273252, 0.1585345) * 1e3:.3f} mm")
    9.945 mm
    """
    return np.asarray(base_radius, dtype=float) * np.asarray(angular_tooth_thickness, dtype=float)


def base_circle_growth_gou(
    base_radius,
    shaft_radius,
    bulk_temperature_rise,
    shaft_temperature_rise,
    expansion_coefficient,
    poisson_ratio,
):
    """Steady-state growth u_b of the base-circle radius (Gou et al.).

    Parameters
    ----------
    {base_radius}
    shaft_radius : float or array_like
        Radius r_0 of the shaft under the gear [m], r_0 < r_b.
    bulk_temperature_rise : float or array_like
        Bulk temperature of the gear body at the base circle T_0, as a rise over
        the reference temperature [K] (40 °C over 20 °C: 20 K).
    shaft_temperature_rise : float or array_like
        Shaft temperature T_b, as a rise over the reference temperature [K].
    expansion_coefficient : float or array_like
        Linear thermal expansion coefficient (the paper's λ) [1/K].
    poisson_ratio : float or array_like
        Poisson's ratio (the paper's μ) [-].

    Returns
    -------
    float or ndarray
        u_b = λ r_b T_0 + (1+μ)λ/(1−μ) · r_b [r_b²(1−2μ) − r_0²]/(r_b² − r_0²)
        · (T_b − T_0) [m].

    Notes
    -----
    Eq. (20) of the paper, from Gou et al. (2017) [1]_, MODEL.md §12, as printed.
    The first term is the free expansion of the base radius; the second the
    effect of a radial temperature difference between shaft and gear body. Its
    factor r_b²(1−2μ) − r_0² is negative for the paper's pinion (r_0 = 40 mm), so
    a hotter shaft lowers u_b here; its size (~0.5 % of u_b) and the weak
    influence of u_b on Eq. (19) (relative ~u_b/r_b) make this immaterial.
    Validity: 0 ≤ r_0 < r_b (exclusive), linear thermoelasticity.

    Examples
    --------
    Pinion of the paper's pair, bulk 40 °C, shaft 35 °C over 20 °C, r_0 = 40 mm:

    >>> u_b = base_circle_growth_gou(0.0627325, 0.04, 20.0, 15.0, 1.16e-5, 0.3)
    >>> print(f"{u_b * 1e6:.3f} um")
    14.629 um
    """
    r_b = np.asarray(base_radius, dtype=float)
    r_0 = np.asarray(shaft_radius, dtype=float)
    lam = np.asarray(expansion_coefficient, dtype=float)
    nu = np.asarray(poisson_ratio, dtype=float)
    t_0 = np.asarray(bulk_temperature_rise, dtype=float)
    free = lam * r_b * t_0
    gradient = (
        (1.0 + nu)
        * lam
        / (1.0 - nu)
        * r_b
        * (r_b**2 * (1.0 - 2.0 * nu) - r_0**2)
        / (r_b**2 - r_0**2)
        * (np.asarray(shaft_temperature_rise, dtype=float) - t_0)
    )
    return free + gradient


def profile_deformation_gou(
    temperature_rise,
    base_radius,
    base_circle_growth,
    tip_pressure_angle,
    transverse_pressure_angle,
    tooth_thickness_quantity,
    expansion_coefficient,
):
    """Thermal deformation σ of a tooth profile (Gou et al.); negative = thickening.

    Parameters
    ----------
    temperature_rise : float or array_like
        Contact temperature rise ΔT over the reference temperature [K]
        (:func:`gearrotor.tribology.flash.contact_temperature`).
    {base_radius}
    base_circle_growth : float or array_like
        Base-circle growth u_b [m] (:func:`base_circle_growth_gou`).
    tip_pressure_angle : float or array_like
        Transverse pressure angle at the tip α_k = arccos(r_b/r_a) [rad].
    transverse_pressure_angle : float or array_like
        Transverse pressure angle at the reference circle α = α_t [rad].
    tooth_thickness_quantity : float or array_like
        l = r_b s/r [m] (:func:`tooth_thickness_quantity`). The paper's literal
        reading, the face width, is available by passing the face width here.
    expansion_coefficient : float or array_like
        Linear thermal expansion coefficient (the paper's λ) [1/K].

    Returns
    -------
    float or ndarray
        σ = −ΔT λ r_b (r_b + u_b) / (2 [r_b + u_b cos α_k + ΔT λ r_b (1 − cos α_k)])
        · [l/r_b − 2 (inv α_k − inv α)] [m]; negative when the tooth thickens
        (ΔT > 0).

    Notes
    -----
    Eq. (19) of the paper, from Gou et al. (2017) [1]_, MODEL.md §12. With
    l = r_b s/r the bracket is the angular tooth thickness at the tip circle,
    s/r − 2(inv α_k − inv α_t), and σ ≈ −ΔT λ r_b ψ_a/2: the thermal strain of
    half the tooth measured along the base circle, i.e. the flank's normal
    displacement at the tip. α is α_t because s/r is taken at the reference
    circle, whose transverse pressure angle is α_t (the working angle α_wt
    would give −1.51 µm for the check below).

    Validity: uniform temperature rise of the tooth, linear expansion,
    ΔT λ ≪ 1; bracket > 0 (tooth not pointed).

    Examples
    --------
    Pinion tip of the paper's pair at ΔT = 100 K (MODEL.md §12: ≈ −0.841 µm):

    >>> import numpy as np
    >>> r_b, r_a = 0.06273252, 0.07596634
    >>> sigma = profile_deformation_gou(
    ...     temperature_rise=100.0, base_radius=r_b, base_circle_growth=14.629e-6,
    ...     tip_pressure_angle=np.arccos(r_b / r_a),
    ...     transverse_pressure_angle=np.deg2rad(20.48288),
    ...     tooth_thickness_quantity=r_b * 0.1585345, expansion_coefficient=1.16e-5)
    >>> print(f"{sigma * 1e6:.3f} um")
    -0.841 um
    """
    dt = np.asarray(temperature_rise, dtype=float)
    r_b = np.asarray(base_radius, dtype=float)
    u_b = np.asarray(base_circle_growth, dtype=float)
    strain = dt * np.asarray(expansion_coefficient, dtype=float)
    cos_tip = np.cos(tip_pressure_angle)
    factor = (
        -strain * r_b * (r_b + u_b) / (2.0 * (r_b + u_b * cos_tip + strain * r_b * (1.0 - cos_tip)))
    )
    bracket = np.asarray(tooth_thickness_quantity, dtype=float) / r_b - 2.0 * (
        _involute(tip_pressure_angle) - _involute(transverse_pressure_angle)
    )
    return factor * bracket


def thermal_thickening(sigma_1, sigma_2):
    """Total thermal thickening of the mating teeth, e_T = |σ1| + |σ2|.

    Parameters
    ----------
    sigma_1, sigma_2 : float or array_like
        Profile deformations of the pinion and wheel teeth [m]
        (:func:`profile_deformation_gou`).

    Returns
    -------
    float or ndarray
        e_T [m] (≥ 0): the reduction of the backlash, acting as an extra
        interference along the line of action.

    Notes
    -----
    MODEL.md §12 (the σ_i of the paper's Eqs. 21-22). The magnitudes assume both
    teeth are heated above the reference temperature (σ ≤ 0); a tooth cooled
    below it would thin, and −(σ1 + σ2) would then be the signed alternative.

    Examples
    --------
    >>> print(f"{thermal_thickening(-0.841e-6, -0.5e-6) * 1e6:.3f} um")
    1.341 um
    """
    return np.abs(sigma_1) + np.abs(sigma_2)


def thermal_force(stiffness, thickening):
    """Thermal force F_T = k e_T.

    Parameters
    ----------
    stiffness : float or array_like
        Mesh stiffness k [N/m] (the composed stiffness of Eq. 8).
    {thickening}

    Returns
    -------
    float or ndarray
        F_T [N].

    Notes
    -----
    Eq. (21) of the paper (F_T = k σ), MODEL.md §12: the thickening acts like an
    extra interference, P = k f(Δ + e_T) + c Δ' = F_m + F_T with F_T = k e_T
    while the teeth are in contact on the driving flank.

    Examples
    --------
    >>> print(f"{thermal_force(3.0e9, 1.0e-6):.1f} N")
    3000.0 N
    """
    return np.asarray(stiffness, dtype=float) * np.asarray(thickening, dtype=float)


def thermal_stiffness(mesh_force, thickening):
    """Thermal stiffness k_T = F_m / e_T.

    Parameters
    ----------
    {mesh_force}
    {thickening}

    Returns
    -------
    float or ndarray
        k_T [N/m]; +inf where e_T = 0 (no thermal deformation: the series
        stiffness of Eq. 8 reduces to k_m).

    Notes
    -----
    Eq. (22) of the paper, MODEL.md §12. As printed, k_T = F_m/(l σ) with l the
    face width has units N/m², which cannot enter the series k_m k_T/(k_m + k_T)
    of Eq. (8) with k_m in N/m; the project uses F_m/e_T [N/m] (for the paper's
    pair k_T ~ 1e11 N/m against k_m ~ 3e9 N/m). F_m ≤ 0 (teeth apart or back
    contact) gives k_T ≤ 0; the caller decides how the series stiffness treats
    it.

    Examples
    --------
    >>> print(f"{thermal_stiffness(8.0e4, 1.0e-6):.2e} N/m")
    8.00e+10 N/m
    >>> print(thermal_stiffness(8.0e4, 0.0))
    inf
    """
    e_t = np.asarray(thickening, dtype=float)
    deformed = e_t != 0.0
    return np.where(
        deformed, np.asarray(mesh_force, dtype=float) / np.where(deformed, e_t, 1.0), np.inf
    )[()]


def tooth_force(mesh_force, thermal_force):
    """Normal tooth force P = F_m + F_T.

    Parameters
    ----------
    {mesh_force}
    thermal_force : float or array_like
        Thermal force F_T [N].

    Returns
    -------
    float or ndarray
        P [N], the paper's "pressure of the tooth surface", which is a force.

    Notes
    -----
    Eq. (23) of the paper, MODEL.md §12-13.

    Examples
    --------
    >>> print(f"{tooth_force(79.7e3, 3.0e3):.0f} N")
    82700 N
    """
    return np.asarray(mesh_force, dtype=float) + np.asarray(thermal_force, dtype=float)


fill_docstrings(tooth_thickness_quantity, base_circle_growth_gou, profile_deformation_gou,
                thermal_force, thermal_stiffness, tooth_force, **_ARGUMENTS)

"""Lubricant film thickness, film thickness ratio and load sharing (MODEL.md §9-10).

Chain of the paper's Fig. 5: P → w' → h_min (Eq. 13) → λ (Eq. 12) → asperity
load share s_c (Eq. 14) → μ (Eq. 15, in :mod:`gearrotor.tribology.friction`).

References
----------
.. [1] Wang et al., Mech. Sci. 12, 677-688, 2021 (the paper), Eqs. (12)-(14).
.. [2] D. Dowson, G. R. Higginson, *Elasto-hydrodynamic Lubrication*, SI ed.,
   Pergamon, 1977 (minimum film thickness of a line contact).
.. [3] The load-sharing fit f(λ) = 1.21 λ^0.64/(1 + 0.37 λ^1.26) as used by the
   paper's Eq. (14) (film share of the load, mixed lubrication).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from gearrotor.docstrings import fill_docstrings

__all__ = [
    "DOWSON_HIGGINSON_COEFFICIENT",
    "FILM_SHARE_FIT",
    "FILM_SHARE_FIT_FIRST_ZERO",
    "min_film_thickness_dowson_higginson",
    "load_per_length",
    "composite_roughness",
    "film_thickness_ratio",
    "film_load_share_fit",
    "film_load_share_fit_terms",
    "asperity_load_share_continuous",
    "asperity_load_share_paper",
]

#: Leading constant of the Dowson-Higginson line-contact formula, Eq. (13) [-].
DOWSON_HIGGINSON_COEFFICIENT = 2.65


def min_film_thickness_dowson_higginson(
    viscosity,
    entrainment_velocity,
    pressure_viscosity_coefficient,
    relative_radius,
    load_per_length,
    reduced_modulus,
):
    """Minimum EHL film thickness of a line contact (Dowson-Higginson).

    Parameters
    ----------
    viscosity : float or array_like
        Dynamic viscosity η0 of the oil at ambient pressure [Pa s].
    entrainment_velocity : float or array_like
        Mean entrainment velocity u = (v1 + v2)/2 [m/s]; its magnitude is used.
    pressure_viscosity_coefficient : float or array_like
        Barus pressure-viscosity coefficient α_p [1/Pa] (= m²/N).
    relative_radius : float or array_like
        Normal relative radius of curvature R [m].
    load_per_length : float or array_like
        Normal load per length of contact line w' [N/m].
    reduced_modulus : float or array_like
        Reduced modulus E' = 2/[(1−ν1²)/E1 + (1−ν2²)/E2] [Pa].

    Returns
    -------
    float or ndarray
        h_min = 2.65 (η0 u)^0.70 α_p^0.54 R^0.43 w'^−0.13 E'^−0.03 [m];
        +inf where w' ≤ 0 (unloaded contact: the formula's limit, no asperity
        contact follows from it).

    Notes
    -----
    Eq. (13) of the paper [1]_, the Dowson-Higginson formula [2]_, MODEL.md §9.
    The exponents sum to the dimensionally consistent form, so the formula holds
    in any coherent unit set; SI here. h ∝ u^0.7 and h ∝ η0^0.7 exactly.

    The paper writes the load as P/l with l the face width; MODEL.md uses the
    load per length of contact line w' = P/L(t) (see :func:`load_per_length`).
    The literal reading overstates w' by ε_α/cos β_b ≈ 1.55 and changes h_min by
    about −5 %.

    Validity: isothermal, fully flooded, Newtonian EHL line contact; intended
    for λ ≳ 1 (below, the value only drives the boundary share of the load).
    Loads w' ≤ 0 (inclusive) return +inf.

    Examples
    --------
    Pitch point of the paper's pair at 5000 rpm, 5000 N m on the pinion
    (MODEL.md §9: 1.8160 µm):

    >>> h = min_film_thickness_dowson_higginson(
    ...     viscosity=0.03, entrainment_velocity=14.40619,
    ...     pressure_viscosity_coefficient=2.2e-8, relative_radius=0.02298315,
    ...     load_per_length=403.6409e3, reduced_modulus=226.3736e9)
    >>> print(f"{h * 1e6:.4f} um")
    1.8160 um
    """
    load = np.asarray(load_per_length, dtype=float)
    loaded = load > 0.0
    safe_load = np.where(loaded, load, 1.0)
    h = (
        DOWSON_HIGGINSON_COEFFICIENT
        * (np.asarray(viscosity, dtype=float) * np.abs(entrainment_velocity)) ** 0.70
        * np.asarray(pressure_viscosity_coefficient, dtype=float) ** 0.54
        * np.asarray(relative_radius, dtype=float) ** 0.43
        * safe_load**-0.13
        * np.asarray(reduced_modulus, dtype=float) ** -0.03
    )
    return np.where(loaded, h, np.inf)[()]


def load_per_length(tooth_force, contact_line_length):
    """Normal load per length of contact line w' = P / L.

    Parameters
    ----------
    tooth_force : float or array_like
        Normal tooth force P [N].
    contact_line_length : float or array_like
        Total length of the contact lines L(t) [m] (MODEL.md §8). Pass the face
        width b instead to reproduce the paper's literal P/l of Eqs. (13), (18).

    Returns
    -------
    float or ndarray
        w' [N/m]; 0 where the length is ≤ 0 (no line in contact).

    Notes
    -----
    MODEL.md §9. The paper writes P/l with l "the tooth width" in Eqs. (13) and
    (18). For a helical pair the load is carried by contact lines of total length
    L(t) ≈ b ε_α / cos β_b (202.03 mm for the paper's pair against b = 130 mm), so
    the recommended default divides by L(t); the face-width reading is the
    ``literal`` option and is obtained by passing the face width.

    Examples
    --------
    5000 N m on the pinion, normal force M/(r_b1 cos β_b), mean line length:

    >>> import numpy as np
    >>> force = 5000 / (0.06273252 * np.cos(np.deg2rad(12.20352)))
    >>> print(f"{load_per_length(force, 0.2020266) / 1e3:.2f} N/mm")
    403.64 N/mm
    """
    length = np.asarray(contact_line_length, dtype=float)
    positive = length > 0.0
    return np.where(
        positive, np.asarray(tooth_force, dtype=float) / np.where(positive, length, 1.0), 0.0
    )[()]


def composite_roughness(roughness_1, roughness_2):
    """Composite RMS roughness sqrt(Rq1² + Rq2²) of two surfaces.

    Parameters
    ----------
    roughness_1, roughness_2 : float or array_like
        RMS roughness Rq of each flank [m].

    Returns
    -------
    float or ndarray
        Composite roughness [m].

    Notes
    -----
    Denominator of the paper's Eq. (12). The paper gives no roughness; MODEL.md
    §1 suggests a composite of about 2.4 µm to reproduce its regime change near
    7 500 rpm.

    Examples
    --------
    >>> print(f"{composite_roughness(3e-6, 4e-6) * 1e6:.1f} um")
    5.0 um
    """
    return np.hypot(roughness_1, roughness_2)


def film_thickness_ratio(min_film_thickness, roughness_1, roughness_2):
    """Film thickness ratio λ = h_min / sqrt(Rq1² + Rq2²).

    Parameters
    ----------
    min_film_thickness : float or array_like
        Minimum film thickness h_min [m].
    roughness_1, roughness_2 : float or array_like
        RMS roughness Rq of the pinion and wheel flanks [m]; not both zero.

    Returns
    -------
    float or ndarray
        λ [-].

    Notes
    -----
    Eq. (12) of the paper, MODEL.md §10. λ < 1 boundary, 1 ≤ λ ≤ 3 mixed, λ > 3
    full-film lubrication in the paper's classification.

    Examples
    --------
    >>> print(f"{film_thickness_ratio(1.8160e-6, 1.2e-6, 1.2e-6):.4f}")
    1.0701
    """
    return np.asarray(min_film_thickness, dtype=float) / composite_roughness(
        roughness_1, roughness_2
    )


# The parameters of the four functions of the film thickness ratio alone (filled in by
# fill_docstrings below the last of them).  Each gives at λ < 0 its value at λ = 0.
_FILM_RATIO = """\
Parameters
----------
film_ratio : float or array_like
    Film thickness ratio λ [-]; negative values are treated as 0.
"""

#: Constants (a, p, c, q) of the load-sharing fit f(λ) = a λ^p / (1 + c λ^q) of Eq. (14) [-].
FILM_SHARE_FIT = (1.21, 0.64, 0.37, 1.26)


def film_load_share_fit_terms(film_ratio):
    """The two power terms of the load-sharing fit, a λ^p and c λ^q.

    {parameters}

    Returns
    -------
    numerator : float or ndarray
        1.21 λ^0.64 [-].
    denominator_term : float or ndarray
        0.37 λ^1.26 [-]; f(λ) = numerator / (1 + denominator_term).

    Notes
    -----
    The fit inside the paper's Eq. (14), MODEL.md §10, constants :data:`FILM_SHARE_FIT`.
    Separate because λ = Λ_p s factors into a per-point constant Λ_p and a state scalar s,
    so the compiled hook stores these terms at Λ_p and multiplies them by s^p, s^q
    (:mod:`gearrotor.kernels.tribology`).

    Examples
    --------
    >>> numerator, denominator = film_load_share_fit_terms(1.0)
    >>> print(numerator, denominator)
    1.21 0.37
    """
    lam = np.maximum(film_ratio, 0.0)
    factor, power, denominator_factor, denominator_power = FILM_SHARE_FIT
    return factor * lam**power, denominator_factor * lam**denominator_power


def film_load_share_fit(film_ratio):
    """Film's share of the load, the fit f(λ) = 1.21 λ^0.64 / (1 + 0.37 λ^1.26).

    {parameters}

    Returns
    -------
    float or ndarray
        f(λ) [-], unbounded fit: f(0) = 0, f rises to 1.0026 at λ ≈ 2.258 and
        falls again; it equals 1 at λ ≈ 2.0126 and λ ≈ 2.5325.

    Notes
    -----
    The fit inside the paper's Eq. (14); MODEL.md §10. s_c = 1 − f.

    Examples
    --------
    >>> print(f"{film_load_share_fit(1.0):.5f}")
    0.88321
    """
    numerator, denominator_term = film_load_share_fit_terms(film_ratio)
    return numerator / (1.0 + denominator_term)


#: First zero of the asperity share 1 − f(λ) of the paper's Eq. (14) fit [-],
#: computed once at import with Brent's method on [1.5, 2.2], where f is
#: strictly increasing (f' > 0 for λ < 2.258): 2.01264...
FILM_SHARE_FIT_FIRST_ZERO = float(
    brentq(lambda lam: 1.0 - film_load_share_fit(lam), 1.5, 2.2, xtol=1e-14, rtol=1e-15)
)


def asperity_load_share_continuous(film_ratio):
    """Asperity share of the load s_c, continuous form (recommended default).

    {parameters}

    Returns
    -------
    float or ndarray
        s_c = clip(1 − f(λ), 0, 1) for λ < λ0 and 0 for λ ≥ λ0, with
        λ0 = :data:`FILM_SHARE_FIT_FIRST_ZERO` ≈ 2.0126 [-]. s_c → 1 as λ → 0,
        continuous and non-increasing in λ.

    Notes
    -----
    MODEL.md §10 (recommended form of the paper's Eq. 14). The paper's piecewise
    form (:func:`asperity_load_share_paper`) jumps from 1 to 0.1168 at λ = 1 and
    follows a fit that dips below zero on (2.0126, 2.5325) and rises again;
    this form uses the fit only below its first zero λ0 (exclusive) and is 0 at
    and above λ0 (inclusive), so e.g. s_c(1) = 0.11679, s_c(2) = 0.00029,
    s_c(3) = 0. The zero is found numerically once at import (brentq).

    Examples
    --------
    >>> print(f"{asperity_load_share_continuous(1.0):.5f}")
    0.11679
    >>> print(asperity_load_share_continuous(3.0), asperity_load_share_continuous(0.0))
    0.0 1.0
    """
    lam = np.asarray(film_ratio, dtype=float)
    share = 1.0 - film_load_share_fit(np.minimum(lam, FILM_SHARE_FIT_FIRST_ZERO))
    return np.where(lam >= FILM_SHARE_FIT_FIRST_ZERO, 0.0, np.clip(share, 0.0, 1.0))[()]


def asperity_load_share_paper(film_ratio):
    """Asperity share of the load s_c, the paper's piecewise Eq. (14) as printed.

    {parameters}

    Returns
    -------
    float or ndarray
        s_c [-]: 1 for λ < 1; 1 − f(λ) for 1 ≤ λ ≤ 3 (both bounds inclusive);
        0 for λ > 3. Not clipped: on (2.0126, 2.5325) it is slightly negative
        (minimum −0.0026 at λ ≈ 2.258).

    Notes
    -----
    Eq. (14) of the paper, MODEL.md §10 (``paper`` option). Discontinuous at
    λ = 1 (1 → 0.11679) and at λ = 3 (0.01322 → 0). Checks: s_c(1) = 0.11679,
    s_c(2) = 0.00029, s_c(3) = 0.01322.

    Examples
    --------
    On both sides of its jumps, against the continuous form
    (:func:`asperity_load_share_continuous`):

    >>> for lam in (0.999, 1.0, 2.0, 3.0, 3.001):
    ...     paper = asperity_load_share_paper(lam)
    ...     print(f"{lam:5}: {paper:.5f} {asperity_load_share_continuous(lam):.5f}")
    0.999: 1.00000 0.11705
      1.0: 0.11679 0.11679
      2.0: 0.00029 0.00029
      3.0: 0.01322 0.00000
    3.001: 0.00000 0.00000
    """
    lam = np.asarray(film_ratio, dtype=float)
    fit = 1.0 - film_load_share_fit(np.clip(lam, 1.0, 3.0))
    return np.where(lam < 1.0, 1.0, np.where(lam > 3.0, 0.0, fit))[()]


fill_docstrings(film_load_share_fit_terms, film_load_share_fit,
                asperity_load_share_continuous, asperity_load_share_paper,
                parameters=_FILM_RATIO)

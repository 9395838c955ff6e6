"""Friction coefficient of the tooth contact (MODEL.md §11).

μ = s_c μ_c + (1 − s_c) μ_EHL (the paper's Eq. 15), with μ_EHL from the
regression of Xu, Kahraman, Anderson and Maddock (2007). The regression is
written in its own unit set (GPa, mPa s, µm) in one private function; the public
wrapper takes SI and converts.

References
----------
.. [1] H. Xu, A. Kahraman, N. E. Anderson, D. G. Maddock, "A model to predict
   friction coefficients and power losses of parallel axis gear pairs", ASME J.
   Mech. Des. 129(1), 58-68, 2007 (regression from H. Xu, PhD dissertation, The
   Ohio State University, 2005).
.. [2] Wang et al., Mech. Sci. 12, 677-688, 2021 (the paper), Eq. (15).
"""

from __future__ import annotations

import warnings

import numpy as np

from gearrotor.docstrings import fill_docstrings

__all__ = [
    "XU_B1",
    "XU_B2",
    "XU_B3",
    "XU_B4",
    "XU_B5",
    "XU_B6",
    "XU_B7",
    "XU_B8",
    "XU_B9",
    "XU_MAX_ENTRAINMENT_VELOCITY",
    "XuExtrapolationWarning",
    "friction_coefficient_ehl_xu",
    "xu_pressure_sliding_group",
    "friction_coefficient_mixed",
]

# Coefficients of the Xu et al. (2007) regression [1]_ (MODEL.md §11). In the
# regression's unit set: Ph [GPa], Ve [m/s], nu0 [mPa s], R [m], S [µm].
#: Constant term of the exponent f [-].
XU_B1 = -8.916465
#: Exponent of the maximum Hertz pressure Ph [-].
XU_B2 = 1.03303
#: Exponent of the slide-to-roll ratio |SR| [-].
XU_B3 = 1.036077
#: Coefficient of |SR| Ph log10(nu0) in the exponent f [-].
XU_B4 = -0.354068
#: Coefficient of exp(-|SR| Ph log10(nu0)) in the exponent f [-].
XU_B5 = 2.812084
#: Exponent of the entrainment velocity Ve [-].
XU_B6 = -0.100601
#: Exponent of the dynamic viscosity nu0 [-].
XU_B7 = 0.752755
#: Exponent of the relative radius R [-].
XU_B8 = -0.390958
#: Coefficient of exp(S) in the exponent f [-].
XU_B9 = 0.620305

#: Entrainment velocity above which the regression extrapolates [m/s].
XU_MAX_ENTRAINMENT_VELOCITY = 40.0


class XuExtrapolationWarning(UserWarning):
    """The Xu et al. (2007) regression is evaluated outside its fitted range."""


# The first two arguments of both functions of Xu's regression (filled in by
# fill_docstrings below them).
_PRESSURE_SLIDING = """\
max_hertz_pressure : float or array_like
    Maximum Hertz pressure p_H [Pa] (≥ 0).
slide_to_roll_ratio : float or array_like
    Slide-to-roll ratio SR = (v1 − v2)/u [-]; its magnitude is used.
"""


def _friction_coefficient_xu_regression(
    hertz_pressure_gpa, slide_to_roll, entrainment_m_s, viscosity_mpa_s, radius_m, roughness_um
):
    """Xu et al. (2007) regression in its own unit set (GPa, -, m/s, mPa s, m, µm).

    μ = e^f Ph^b2 |SR|^b3 Ve^b6 ν0^b7 R^b8,
    f = b1 + b4 |SR| Ph log10(ν0) + b5 exp(−|SR| Ph log10 ν0) + b9 exp(S).
    Inputs must be positive where evaluated; the caller guards SR = 0, Ve = 0.
    """
    sr = np.abs(slide_to_roll)
    group = sr * hertz_pressure_gpa * np.log10(viscosity_mpa_s)
    exponent = XU_B1 + XU_B4 * group + XU_B5 * np.exp(-group) + XU_B9 * np.exp(roughness_um)
    return (
        np.exp(exponent)
        * hertz_pressure_gpa**XU_B2
        * sr**XU_B3
        * entrainment_m_s**XU_B6
        * viscosity_mpa_s**XU_B7
        * radius_m**XU_B8
    )


def friction_coefficient_ehl_xu(
    max_hertz_pressure,
    slide_to_roll_ratio,
    entrainment_velocity,
    viscosity,
    relative_radius,
    composite_roughness,
):
    """EHL friction coefficient of a gear contact, Xu et al. (2007) regression (SI).

    Parameters
    ----------
    {pressure_sliding}
    entrainment_velocity : float or array_like
        Mean entrainment velocity u = (v1 + v2)/2 [m/s]; its magnitude is used.
    viscosity : float or array_like
        Dynamic viscosity of the oil at ambient pressure η0 [Pa s].
    relative_radius : float or array_like
        Normal relative radius of curvature R [m].
    composite_roughness : float or array_like
        Composite roughness S [m] (the project passes sqrt(Rq1² + Rq2²)).

    Returns
    -------
    float or ndarray
        μ_EHL [-]; 0 where SR = 0 (pure rolling, e.g. the pitch point) or u = 0
        (no entrainment: no film, the boundary share is 1 there anyway).

    Warns
    -----
    XuExtrapolationWarning
        If any |u| > 40 m/s: the regression extrapolates. Issued through
        :func:`warnings.warn`, so under the default filter it is shown once per
        calling line; the value is still returned.

    Notes
    -----
    μ_1 of the paper's Eq. (15), from Xu et al. (2007) [1]_, MODEL.md §11:

        μ = e^f Ph^b2 |SR|^b3 Ve^b6 ν0^b7 R^b8,
        f = b1 + b4 |SR| Ph log10 ν0 + b5 exp(−|SR| Ph log10 ν0) + b9 e^S,

    with Ph in GPa, Ve in m/s, ν0 in mPa s, R in m and S in µm (a regression's
    unit set, not SI). This wrapper converts p_H/1e9, η0·1e3, S·1e6 and calls
    the one private function that holds the regression. μ → 0 continuously as
    SR → 0 (|SR|^1.036), so the SR = 0 guard only avoids evaluating 0^b3 with
    other degenerate inputs.

    Validity: the range of Xu's EHL simulations; entrainment up to about
    40 m/s (inclusive; above it the function warns). Oils thinner than 1 mPa s
    make log10 ν0 negative, far outside the fitted data.

    Examples
    --------
    MODEL.md §11 check point (SR 0.2, 1.0 GPa, 10 m/s, 30 mPa s, 15 mm, 0.5 µm):

    >>> mu = friction_coefficient_ehl_xu(
    ...     max_hertz_pressure=1.0e9, slide_to_roll_ratio=0.2,
    ...     entrainment_velocity=10.0, viscosity=0.030, relative_radius=0.015,
    ...     composite_roughness=0.5e-6)
    >>> print(f"{mu:.6f}")
    0.027255
    """
    sr = np.abs(np.asarray(slide_to_roll_ratio, dtype=float))
    ve = np.abs(np.asarray(entrainment_velocity, dtype=float))
    if np.any(ve > XU_MAX_ENTRAINMENT_VELOCITY):
        warnings.warn(
            f"entrainment velocity up to {float(np.max(ve)):.1f} m/s exceeds the "
            f"{XU_MAX_ENTRAINMENT_VELOCITY:.0f} m/s range of the Xu et al. (2007) friction "
            "regression; the EHL friction coefficient is extrapolated",
            XuExtrapolationWarning,
            stacklevel=2,
        )
    active = (sr > 0.0) & (ve > 0.0)
    mu = _friction_coefficient_xu_regression(
        hertz_pressure_gpa=np.asarray(max_hertz_pressure, dtype=float) * 1e-9,
        slide_to_roll=np.where(active, sr, 1.0),
        entrainment_m_s=np.where(active, ve, 1.0),
        viscosity_mpa_s=np.asarray(viscosity, dtype=float) * 1e3,
        radius_m=np.asarray(relative_radius, dtype=float),
        roughness_um=np.asarray(composite_roughness, dtype=float) * 1e6,
    )
    return np.where(active, mu, 0.0)[()]


def xu_pressure_sliding_group(max_hertz_pressure, slide_to_roll_ratio):
    """Factor |SR| Ph of the group g = |SR| Ph log10 ν0 in Xu's exponent (Ph in GPa).

    Parameters
    ----------
    {pressure_sliding}

    Returns
    -------
    float or ndarray
        |SR| p_H / 1e9 [GPa], the factor of log10 ν0 (ν0 in mPa s) in the group
        g = |SR| Ph log10 ν0 of the exponent f of :func:`friction_coefficient_ehl_xu`.

    Notes
    -----
    MODEL.md §11, Xu et al. (2007). The mesh tables store it per contact point at
    w' = 1 N/m; the hot path multiplies it by w'^0.5 log10 ν0
    (:mod:`gearrotor.gearmesh.tables`).

    Examples
    --------
    >>> print(f"{xu_pressure_sliding_group(1.0e9, -0.2):.3f}")
    0.200
    """
    sr = np.abs(np.asarray(slide_to_roll_ratio, dtype=float))
    return (sr * (np.asarray(max_hertz_pressure, dtype=float) * 1e-9))[()]


fill_docstrings(friction_coefficient_ehl_xu, xu_pressure_sliding_group,
                pressure_sliding=_PRESSURE_SLIDING)


def friction_coefficient_mixed(asperity_share, boundary_friction, ehl_friction):
    """Friction coefficient of mixed lubrication, μ = s_c μ_c + (1 − s_c) μ_EHL.

    Parameters
    ----------
    asperity_share : float or array_like
        Asperity (boundary) share of the load s_c [-], in [0, 1] for the
        continuous form.
    boundary_friction : float or array_like
        Boundary friction coefficient μ_c [-] (MODEL.md default 0.1).
    ehl_friction : float or array_like
        EHL friction coefficient μ_EHL [-].

    Returns
    -------
    float or ndarray
        μ [-], between μ_EHL and μ_c when 0 ≤ s_c ≤ 1.

    Notes
    -----
    Eq. (15) of the paper, MODEL.md §10-11.

    Examples
    --------
    >>> print(f"{friction_coefficient_mixed(0.11679, 0.1, 0.027255):.5f}")
    0.03575
    """
    s_c = np.asarray(asperity_share, dtype=float)
    return s_c * boundary_friction + (1.0 - s_c) * ehl_friction

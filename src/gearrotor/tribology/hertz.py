"""Hertz line contact of two cylinders (MODEL.md §9, §12).

The tooth contact is treated per unit length of contact line as two cylinders of
relative radius R pressed together by the load per length w'.

References
----------
.. [1] K. L. Johnson, *Contact Mechanics*, Cambridge University Press, 1985,
   §4.2 (two-dimensional contact of cylinders), Eqs. (4.43)-(4.45).
.. [2] Wang et al., Mech. Sci. 12, 677-688, 2021 (the paper), Eqs. (13), (18).
"""

from __future__ import annotations

import numpy as np

from gearrotor.docstrings import fill_docstrings

__all__ = ["reduced_modulus", "hertz_half_width_line", "hertz_peak_pressure_line"]

# The parameters of the two line-contact functions (filled in by fill_docstrings below
# them).
_LINE_CONTACT = """\
Parameters
----------
load_per_length : float or array_like
    Normal load per length of contact line w' [N/m].
relative_radius : float or array_like
    Relative radius of curvature R [m].
reduced_modulus : float or array_like
    Reduced modulus E' = 2/[(1−ν1²)/E1 + (1−ν2²)/E2] [Pa] (:func:`reduced_modulus`).
"""


def reduced_modulus(youngs_modulus_1, poisson_ratio_1, youngs_modulus_2, poisson_ratio_2):
    """Reduced (plane-strain) elastic modulus E' of two bodies in contact.

    Parameters
    ----------
    youngs_modulus_1, youngs_modulus_2 : float or array_like
        Young's moduli of the two bodies [Pa].
    poisson_ratio_1, poisson_ratio_2 : float or array_like
        Poisson's ratios of the two bodies [-].

    Returns
    -------
    float or ndarray
        E' = 2 / [(1 − ν1²)/E1 + (1 − ν2²)/E2] [Pa].

    Notes
    -----
    E_c of the paper's Eq. (13), MODEL.md §9. This is the EHL convention
    (Dowson-Higginson); it is twice Johnson's contact modulus E* [1]_. For equal
    materials E' = E/(1 − ν²).

    Examples
    --------
    Steel, E = 206 GPa, ν = 0.3 (the paper's Table 2):

    >>> print(f"{reduced_modulus(206e9, 0.3, 206e9, 0.3) / 1e9:.2f} GPa")
    226.37 GPa
    """
    compliance = (1.0 - np.square(poisson_ratio_1)) / youngs_modulus_1 + (
        1.0 - np.square(poisson_ratio_2)
    ) / youngs_modulus_2
    return 2.0 / compliance


def hertz_half_width_line(load_per_length, relative_radius, reduced_modulus):
    """Semi-width b_H of the Hertzian contact band of a line contact.

    {parameters}

    Returns
    -------
    float or ndarray
        b_H = sqrt(8 w' R / (π E')) [m]; 0 for w' ≤ 0 (no contact).

    Notes
    -----
    Johnson [1]_ Eq. (4.43), a = sqrt(4 P R/(π E*)) with E* = E'/2; B of the
    paper's Eq. (18) ("semi-width of the Hertzian contact band"), MODEL.md §12.
    Valid for R > 0, E' > 0; loads w' ≤ 0 (inclusive) are clipped to 0.

    Examples
    --------
    Pitch point of the paper's pair, 5000 N m on the pinion (MODEL.md §12):

    >>> b = hertz_half_width_line(403.6409e3, 0.02298315, 226.3736e9)
    >>> print(f"{b * 1e6:.2f} um")
    323.04 um
    """
    load = np.maximum(load_per_length, 0.0)
    return np.sqrt(8.0 * load * relative_radius / (np.pi * reduced_modulus))


def hertz_peak_pressure_line(load_per_length, relative_radius, reduced_modulus):
    """Maximum Hertz pressure p_H of a line contact.

    {parameters}

    Returns
    -------
    float or ndarray
        p_H = sqrt(w' E' / (2 π R)) = 2 w'/(π b_H) [Pa]; 0 for w' ≤ 0.

    Notes
    -----
    Johnson [1]_ Eq. (4.45), p0 = sqrt(P E*/(π R)) with E* = E'/2; MODEL.md §12.
    It is the P_h input of the Xu et al. (2007) friction regression. Valid for
    R > 0; loads w' ≤ 0 (inclusive) are clipped to 0.

    Examples
    --------
    >>> p = hertz_peak_pressure_line(403.6409e3, 0.02298315, 226.3736e9)
    >>> print(f"{p / 1e6:.2f} MPa")
    795.46 MPa
    """
    load = np.maximum(load_per_length, 0.0)
    return np.sqrt(load * reduced_modulus / (2.0 * np.pi * relative_radius))


fill_docstrings(hertz_half_width_line, hertz_peak_pressure_line, parameters=_LINE_CONTACT)

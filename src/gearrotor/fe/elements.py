"""Finite elements of the rotors: Timoshenko shaft, rigid disk, linear bearing.

Conventions (docs/_interfaces.md): each node carries five DOFs in the order
(x, y, rx, ry, rz): translations x, y; small rotations rx, ry about the global x
and y axes; torsion rz about the shaft axis z. The slopes of the centre line are
dx/dz = ry and dy/dz = -rx. The rotor spins at +Omega about +z, and every
gyroscopic matrix here is given *per unit spin speed*: the velocity term of the
equation of motion is (C + Omega G) q'.

With this convention the gyroscopic coupling of a body with polar inertia Ip is
G[rx, ry] = +Ip, G[ry, rx] = -Ip (from dH/dt = M with the angular momentum
H = Ip Omega (ry, -rx, 1) + Id (rx', ry', 0)), so that the forward whirl
frequency of a disk with Ip > 0 rises with Omega.

All element functions are vectorised: array arguments broadcast against each
other and the matrices gain the broadcast shape in front, e.g. (n_el, 10, 10).

References
----------
1. H. D. Nelson, "A finite rotating shaft element using Timoshenko beam theory",
   J. Mech. Des. 102 (1980) 793-803.
2. H. D. Nelson, J. M. McVaugh, "The dynamics of rotor-bearing systems using
   finite elements", J. Eng. Ind. 98 (1976) 593-600.
3. M. I. Friswell, J. E. T. Penny, S. D. Garvey, A. W. Lees, Dynamics of Rotating
   Machines, Cambridge University Press (2010), Ch. 5.
4. G. R. Cowper, "The shear coefficient in Timoshenko's beam theory",
   J. Appl. Mech. 33 (1966) 335-340.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "DOFS_PER_NODE",
    "DIRECTIONS",
    "ShaftElementMatrices",
    "RigidDiskMatrices",
    "SupportMatrices",
    "CircularSection",
    "circular_section",
    "shear_coefficient_cowper",
    "shaft_element_timoshenko",
    "rigid_disk",
    "linear_bearing",
    "torsional_spring",
]

DOFS_PER_NODE = 5
DIRECTIONS = ("x", "y", "rx", "ry", "rz")

# Local DOF indices of the 10-DOF shaft element, node a then node b.
# Bending in the x-z plane uses (x, ry) with ry = dx/dz: the textbook planar
# beam with DOFs (w, theta = dw/dz).
_XZ_PLANE = np.array([0, 3, 5, 8])
# Bending in the y-z plane uses (y, rx) with dy/dz = -rx, i.e. the textbook
# planar beam in (y, -rx): a sign change of the rotations.
_YZ_PLANE = np.array([1, 2, 6, 7])
_YZ_SIGNS = np.array([1.0, -1.0, 1.0, -1.0])
_TORSION = np.array([4, 9])


def read_only_array(array) -> np.ndarray:
    """``array`` as a C-ordered float copy that cannot be written (the FE results' arrays)."""
    array = np.array(array, dtype=float, order="C")
    array.setflags(write=False)
    return array


def read_only_arrays(**arrays) -> dict[str, np.ndarray]:
    """:func:`read_only_array` of each keyword, for the array fields of a result."""
    return {name: read_only_array(value) for name, value in arrays.items()}


def _check(name: str, values: np.ndarray, valid: np.ndarray, requirement: str) -> None:
    """Raise ValueError naming the first value of ``name`` that fails ``requirement``."""
    if not np.all(valid):
        bad = np.flatnonzero(~np.broadcast_to(valid, values.shape).ravel())[0]
        value = values.ravel()[bad]
        where = f" (entry {bad})" if values.size > 1 else ""
        raise ValueError(f"{name} must be {requirement}, got {value!r}{where}")


@dataclass(frozen=True, eq=False)
class CircularSection:
    """Properties of a (hollow) circular cross-section.

    Attributes
    ----------
    area : numpy.ndarray
        A = pi (D^2 - d^2) / 4 [m^2].
    second_moment : numpy.ndarray
        Diametral second moment of area I = pi (D^4 - d^4) / 64 [m^4].
    polar_moment : numpy.ndarray
        Polar second moment of area J = 2 I = pi (D^4 - d^4) / 32 [m^4].
    diameter_ratio : numpy.ndarray
        d / D [-].
    """

    area: np.ndarray
    second_moment: np.ndarray
    polar_moment: np.ndarray
    diameter_ratio: np.ndarray


def circular_section(outer_diameter, inner_diameter=0.0) -> CircularSection:
    """Area and second moments of a hollow circular section.

    Parameters
    ----------
    outer_diameter : float or array_like
        Outer diameter D, > 0 [m].
    inner_diameter : float or array_like
        Bore diameter d, 0 <= d < D [m].

    Returns
    -------
    CircularSection

    Examples
    --------
    >>> section = circular_section(0.1)
    >>> round(float(section.second_moment) * 1e6, 6)  # pi 0.1^4 / 64
    4.908739
    """
    outer, inner = np.broadcast_arrays(
        np.asarray(outer_diameter, dtype=float), np.asarray(inner_diameter, dtype=float)
    )
    _check("outer_diameter", outer, outer > 0.0, "> 0 m")
    _check("inner_diameter", inner, (inner >= 0.0) & (inner < outer), ">= 0 m and < outer_diameter")
    area = np.pi * (outer**2 - inner**2) / 4.0
    second_moment = np.pi * (outer**4 - inner**4) / 64.0
    return CircularSection(
        area=area,
        second_moment=second_moment,
        polar_moment=2.0 * second_moment,
        diameter_ratio=inner / outer,
    )


def shear_coefficient_cowper(poisson_ratio, diameter_ratio=0.0):
    """Timoshenko shear coefficient of a hollow circular section after Cowper.

    Parameters
    ----------
    poisson_ratio : float or array_like
        Poisson's ratio nu [-].
    diameter_ratio : float or array_like
        Bore-to-outer diameter ratio m = d / D, 0 <= m < 1 [-].

    Returns
    -------
    numpy.ndarray
        Shear coefficient kappa [-].

    Notes
    -----
    Cowper (1966), hollow circular section::

        kappa = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 + m^2)^2 + (20 + 12 nu) m^2)

    For a solid section (m = 0) this is 6 (1 + nu) / (7 + 6 nu); for a thin tube
    (m -> 1) it tends to 2 (1 + nu) / (4 + 3 nu).

    Examples
    --------
    >>> round(float(shear_coefficient_cowper(0.3)), 6)  # 7.8 / 8.8
    0.886364
    """
    nu = np.asarray(poisson_ratio, dtype=float)
    ratio_squared = np.asarray(diameter_ratio, dtype=float) ** 2
    one_plus = (1.0 + ratio_squared) ** 2
    denominator = (7.0 + 6.0 * nu) * one_plus + (20.0 + 12.0 * nu) * ratio_squared
    return 6.0 * (1.0 + nu) * one_plus / denominator


@dataclass(frozen=True, eq=False)
class ShaftElementMatrices:
    """Matrices of one (or a batch of) 10-DOF shaft element(s).

    DOF order: node a (x, y, rx, ry, rz), node b (x, y, rx, ry, rz).

    Attributes
    ----------
    mass : numpy.ndarray
        Consistent mass, (..., 10, 10) [kg, kg m, kg m^2].
    stiffness : numpy.ndarray
        Stiffness, bending with shear plus torsion, (..., 10, 10) [N/m, N, N m].
    gyroscopic : numpy.ndarray
        Gyroscopic matrix per unit spin speed, skew-symmetric, (..., 10, 10)
        [kg, kg m, kg m^2] (times Omega [rad/s] gives a damping-like matrix).
    shear_parameter : numpy.ndarray
        phi = 12 E I / (kappa G A L^2) of each element (0 without shear) [-].
    shear_coefficient : numpy.ndarray
        kappa of each element (Cowper) [-].
    """

    mass: np.ndarray
    stiffness: np.ndarray
    gyroscopic: np.ndarray
    shear_parameter: np.ndarray
    shear_coefficient: np.ndarray


def _planar_timoshenko(length, phi):
    """Dimensionless-coefficient planar matrices of the Timoshenko beam (Nelson 1980).

    Planar DOFs (w_a, theta_a, w_b, theta_b) with theta = dw/dz (without shear).
    Returns (translational mass / (rho A), rotary mass / (rho I), stiffness / (E I)),
    each (..., 4, 4).
    """
    L = length[..., None, None]
    p = phi[..., None, None]
    d = 1.0 + p

    m1 = 13 / 35 + 7 * p / 10 + p**2 / 3
    m2 = (11 / 210 + 11 * p / 120 + p**2 / 24) * L
    m3 = 9 / 70 + 3 * p / 10 + p**2 / 6
    m4 = (13 / 420 + 3 * p / 40 + p**2 / 24) * L
    m5 = (1 / 105 + p / 60 + p**2 / 120) * L**2
    m6 = (1 / 140 + p / 60 + p**2 / 120) * L**2
    translational = _symmetric4(
        m1, m2, m3, -m4,
        m5, m4, -m6,
        m1, -m2,
        m5,
    ) * (L / d**2)

    r1 = 6 / 5 + 0 * p
    r2 = (1 / 10 - p / 2) * L
    r3 = (2 / 15 + p / 6 + p**2 / 3) * L**2
    r4 = (-1 / 30 - p / 6 + p**2 / 6) * L**2
    rotary = _antisymmetric_coupling4(r1, r2, r3, r4) / (L * d**2)

    k1 = 12.0 + 0 * p
    k2 = 6.0 * L
    k3 = (4.0 + p) * L**2
    k4 = (2.0 - p) * L**2
    stiffness = _antisymmetric_coupling4(k1, k2, k3, k4) / (d * L**3)
    return translational, rotary, stiffness


def _symmetric4(a00, a01, a02, a03, a11, a12, a13, a22, a23, a33):
    """Assemble symmetric (..., 4, 4) matrices from their upper triangles (each (..., 1, 1))."""
    upper = {
        (0, 0): a00, (0, 1): a01, (0, 2): a02, (0, 3): a03,
        (1, 1): a11, (1, 2): a12, (1, 3): a13,
        (2, 2): a22, (2, 3): a23,
        (3, 3): a33,
    }
    shape = np.broadcast_shapes(*(np.shape(value) for value in upper.values()))
    out = np.empty(shape[:-2] + (4, 4))
    for (row, col), value in upper.items():
        out[..., row, col] = value[..., 0, 0]
        out[..., col, row] = value[..., 0, 0]
    return out


def _antisymmetric_coupling4(a, b, c, e):
    """The pattern of the rotary-inertia and the stiffness matrix of the planar beam.

    [[a, b, -a, b], [b, c, -b, e], [-a, -b, a, -b], [b, e, -b, c]] (Nelson 1980); the
    translational mass has a pattern of its own.
    """
    return _symmetric4(
        a, b, -a, b,
        c, -b, e,
        a, -b,
        c,
    )


def _embed_planes(xz_block, yz_block, shape):
    """Place planar (..., 4, 4) blocks into (..., 10, 10) matrices (y-z block sign-flipped)."""
    out = np.zeros(shape + (10, 10))
    out[..., _XZ_PLANE[:, None], _XZ_PLANE] = xz_block
    flip = _YZ_SIGNS[:, None] * _YZ_SIGNS[None, :]
    out[..., _YZ_PLANE[:, None], _YZ_PLANE] = yz_block * flip
    return out


def shaft_element_timoshenko(
    length,
    outer_diameter,
    inner_diameter,
    youngs_modulus,
    shear_modulus,
    density,
    *,
    shear_deformation: bool = True,
    rotary_inertia: bool = True,
) -> ShaftElementMatrices:
    """Rotating Timoshenko shaft element with 5 DOFs per node (Nelson 1980).

    Parameters
    ----------
    length : float or array_like
        Element length L, > 0 [m].
    outer_diameter : float or array_like
        Outer diameter D, > 0 [m].
    inner_diameter : float or array_like
        Bore diameter d, 0 <= d < D [m].
    youngs_modulus : float or array_like
        Young's modulus E, > 0 [Pa].
    shear_modulus : float or array_like
        Shear modulus G, > 0 [Pa]; also gives nu = E / (2 G) - 1 for kappa.
    density : float or array_like
        Density rho, >= 0 [kg/m^3] (0 gives a massless shaft, useful in tests).
    shear_deformation : bool
        Timoshenko bending (True) or Euler-Bernoulli bending, phi = 0 (False).
    rotary_inertia : bool
        Keep the diametral rotary inertia rho I of the cross-sections in the mass
        matrix (True: Rayleigh/Timoshenko beam) or drop it (False: the classical
        Euler-Bernoulli beam). The gyroscopic matrix is kept either way.

    Returns
    -------
    ShaftElementMatrices
        ``mass``, ``stiffness``, ``gyroscopic`` (per unit spin) of shape
        (..., 10, 10), DOFs node a (x, y, rx, ry, rz) then node b.

    Notes
    -----
    Bending uses the shape functions of the Timoshenko beam that are exact for a
    uniform beam under end loads (Nelson 1980; Friswell et al. 2010, Ch. 5)
    with the shear parameter

        phi = 12 E I / (kappa G A L^2),

    kappa after Cowper (1966) for a hollow circular section
    (:func:`shear_coefficient_cowper`). In the planar DOFs (w_a, theta_a, w_b,
    theta_b), theta = dw/dz,

        K = E I / ((1 + phi) L^3) [[12, 6L, -12, 6L], [6L, (4+phi)L^2, -6L, (2-phi)L^2],
                                  [-12, -6L, 12, -6L], [6L, (2-phi)L^2, -6L, (4+phi)L^2]],

    the translational mass rho A L / (1+phi)^2 [m1 .. m6] and the rotary mass
    rho I / (L (1+phi)^2) [m7 .. m10] of Nelson (1980). The x-z plane uses
    (x, ry); the y-z plane uses (y, -rx), because dy/dz = -rx. Torsion is the
    linear element: K = G J / L [[1, -1], [-1, 1]], M = rho J L / 6 [[2, 1], [1, 2]].

    The gyroscopic matrix follows from the kinetic energy of spin
    T = rho J Omega int rx' ry dz (J = 2 I), giving G = A - A^T with
    A = rho J int N_rx^T N_ry dz; in planar blocks G[xz, yz] = 2 M_r S and
    G[yz, xz] = -S 2 M_r with S = diag(1, -1, 1, -1) and M_r the rotary mass.

    Examples
    --------
    >>> element = shaft_element_timoshenko(1.0, 0.1, 0.0, 2.06e11, 7.9e10, 7850.0)
    >>> element.mass.shape
    (10, 10)
    >>> # rigid translation in x: the element moves its whole mass rho A L
    >>> unit_x = np.zeros(10); unit_x[[0, 5]] = 1.0
    >>> round(float(unit_x @ element.mass @ unit_x), 4)  # 7850 pi 0.1^2 / 4
    61.6538
    """
    length = np.asarray(length, dtype=float)
    youngs = np.asarray(youngs_modulus, dtype=float)
    shear = np.asarray(shear_modulus, dtype=float)
    rho = np.asarray(density, dtype=float)
    _check("length", length, length > 0.0, "> 0 m")
    _check("youngs_modulus", youngs, youngs > 0.0, "> 0 Pa")
    _check("shear_modulus", shear, shear > 0.0, "> 0 Pa")
    _check("density", rho, rho >= 0.0, ">= 0 kg/m^3")
    section = circular_section(outer_diameter, inner_diameter)

    length, youngs, shear, rho, area, inertia, polar, ratio = np.broadcast_arrays(
        length, youngs, shear, rho, section.area, section.second_moment,
        section.polar_moment, section.diameter_ratio,
    )
    shape = length.shape
    poisson = youngs / (2.0 * shear) - 1.0
    kappa = shear_coefficient_cowper(poisson, ratio)
    if shear_deformation:
        phi = 12.0 * youngs * inertia / (kappa * shear * area * length**2)
    else:
        phi = np.zeros(shape)

    translational, rotary, bending = _planar_timoshenko(length, phi)
    rho_area = (rho * area)[..., None, None]
    rho_inertia = (rho * inertia)[..., None, None]
    planar_mass = rho_area * translational
    if rotary_inertia:
        planar_mass = planar_mass + rho_inertia * rotary
    planar_stiffness = (youngs * inertia)[..., None, None] * bending

    mass = _embed_planes(planar_mass, planar_mass, shape)
    stiffness = _embed_planes(planar_stiffness, planar_stiffness, shape)

    torsion_pattern = np.array([[1.0, -1.0], [-1.0, 1.0]])
    torsion_mass_pattern = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6.0
    stiffness[..., _TORSION[:, None], _TORSION] = (shear * polar / length)[..., None, None] * (
        torsion_pattern
    )
    mass[..., _TORSION[:, None], _TORSION] = (rho * polar * length)[..., None, None] * (
        torsion_mass_pattern
    )

    polar_rotary = 2.0 * rho_inertia * rotary  # rho J int N_theta^T N_theta dz
    gyroscopic = np.zeros(shape + (10, 10))
    gyroscopic[..., _XZ_PLANE[:, None], _YZ_PLANE] = polar_rotary * _YZ_SIGNS[None, :]
    gyroscopic[..., _YZ_PLANE[:, None], _XZ_PLANE] = -_YZ_SIGNS[:, None] * polar_rotary

    return ShaftElementMatrices(**read_only_arrays(
        mass=mass, stiffness=stiffness, gyroscopic=gyroscopic, shear_parameter=phi,
        shear_coefficient=kappa,
    ))


@dataclass(frozen=True, eq=False)
class RigidDiskMatrices:
    """Matrices of a rigid disk on one node (DOFs x, y, rx, ry, rz).

    Attributes
    ----------
    mass : numpy.ndarray
        diag(m, m, Id, Id, Ip), (..., 5, 5) [kg, kg m^2].
    gyroscopic : numpy.ndarray
        Per unit spin: G[rx, ry] = Ip, G[ry, rx] = -Ip, (..., 5, 5) [kg m^2].
    """

    mass: np.ndarray
    gyroscopic: np.ndarray


def rigid_disk(mass, polar_inertia, diametral_inertia) -> RigidDiskMatrices:
    """Rigid disk attached to a node.

    Parameters
    ----------
    mass : float or array_like
        Disk mass m, >= 0 [kg].
    polar_inertia : float or array_like
        Polar moment of inertia Ip about the spin axis, >= 0 [kg m^2].
    diametral_inertia : float or array_like
        Diametral (transverse) moment of inertia Id, >= 0 [kg m^2].

    Returns
    -------
    RigidDiskMatrices

    Notes
    -----
    With H = Ip Omega (ry, -rx, 1) + Id (rx', ry', 0) and dH/dt = M:
    Id rx'' + Omega Ip ry' = M_x and Id ry'' - Omega Ip rx' = M_y, hence the
    per-unit-spin gyroscopic entries G[rx, ry] = +Ip, G[ry, rx] = -Ip
    (cf. Friswell et al. 2010, Ch. 5, in this DOF order). Ip also acts as the
    torsional inertia on rz.

    Examples
    --------
    >>> disk = rigid_disk(15.0, 0.23, 0.12)
    >>> float(disk.gyroscopic[2, 3]), float(disk.gyroscopic[3, 2])
    (0.23, -0.23)
    """
    mass, polar, diametral = np.broadcast_arrays(
        np.asarray(mass, dtype=float),
        np.asarray(polar_inertia, dtype=float),
        np.asarray(diametral_inertia, dtype=float),
    )
    _check("mass", mass, mass >= 0.0, ">= 0 kg")
    _check("polar_inertia", polar, polar >= 0.0, ">= 0 kg m^2")
    _check("diametral_inertia", diametral, diametral >= 0.0, ">= 0 kg m^2")
    shape = mass.shape
    mass_matrix = np.zeros(shape + (5, 5))
    diagonal = np.stack([mass, mass, diametral, diametral, polar], axis=-1)
    mass_matrix[..., range(5), range(5)] = diagonal
    gyroscopic = np.zeros(shape + (5, 5))
    gyroscopic[..., 2, 3] = polar
    gyroscopic[..., 3, 2] = -polar
    return RigidDiskMatrices(**read_only_arrays(mass=mass_matrix, gyroscopic=gyroscopic))


@dataclass(frozen=True, eq=False)
class SupportMatrices:
    """Stiffness and damping of a support on one node (DOFs x, y, rx, ry, rz).

    Attributes
    ----------
    stiffness : numpy.ndarray
        (..., 5, 5) [N/m or N m/rad].
    damping : numpy.ndarray
        (..., 5, 5) [N s/m or N m s/rad].
    """

    stiffness: np.ndarray
    damping: np.ndarray


def linear_bearing(
    kxx, kyy, cxx, cyy, kxy=0.0, kyx=0.0, cxy=0.0, cyx=0.0
) -> SupportMatrices:
    """Linear bearing between a node and the ground, acting on x and y.

    Parameters
    ----------
    kxx, kyy : float or array_like
        Direct stiffness [N/m].
    cxx, cyy : float or array_like
        Direct damping [N s/m].
    kxy, kyx : float or array_like
        Cross-coupled stiffness [N/m].
    cxy, cyx : float or array_like
        Cross-coupled damping [N s/m].

    Returns
    -------
    SupportMatrices
        Bearing force on the shaft: (F_x, F_y) = -K_b (x, y) - C_b (x', y'),
        K_b = [[kxx, kxy], [kyx, kyy]], C_b likewise.

    Examples
    --------
    >>> bearing = linear_bearing(1.80e8, 1.74e8, 2.38e5, 2.34e5)  # paper, Table 1
    >>> float(bearing.stiffness[1, 1]), float(bearing.damping[0, 0])
    (174000000.0, 238000.0)
    """
    values = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (
        kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy)))
    for name, value in zip(("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"), values,
                           strict=True):
        _check(name, value, np.isfinite(value), "finite")
    _check("kxx", values[0], values[0] >= 0.0, ">= 0 N/m")
    _check("kyy", values[3], values[3] >= 0.0, ">= 0 N/m")
    _check("cxx", values[4], values[4] >= 0.0, ">= 0 N s/m")
    _check("cyy", values[7], values[7] >= 0.0, ">= 0 N s/m")
    shape = values[0].shape
    stiffness = np.zeros(shape + (5, 5))
    damping = np.zeros(shape + (5, 5))
    for (row, col), k_value, c_value in zip(
        ((0, 0), (0, 1), (1, 0), (1, 1)), values[:4], values[4:], strict=True
    ):
        stiffness[..., row, col] = k_value
        damping[..., row, col] = c_value
    return SupportMatrices(**read_only_arrays(stiffness=stiffness, damping=damping))


def torsional_spring(stiffness, damping=0.0) -> SupportMatrices:
    """Torsional spring and damper from the rz DOF of a node to the ground.

    Parameters
    ----------
    stiffness : float or array_like
        Torsional stiffness, >= 0 [N m/rad].
    damping : float or array_like
        Torsional damping, >= 0 [N m s/rad].

    Returns
    -------
    SupportMatrices
        Non-zero only at [rz, rz] = index (4, 4).

    Examples
    --------
    >>> float(torsional_spring(1.0e5).stiffness[4, 4])
    100000.0
    """
    stiffness, damping = np.broadcast_arrays(
        np.asarray(stiffness, dtype=float), np.asarray(damping, dtype=float)
    )
    _check("stiffness", stiffness, stiffness >= 0.0, ">= 0 N m/rad")
    _check("damping", damping, damping >= 0.0, ">= 0 N m s/rad")
    shape = stiffness.shape
    stiffness_matrix = np.zeros(shape + (5, 5))
    damping_matrix = np.zeros(shape + (5, 5))
    stiffness_matrix[..., 4, 4] = stiffness
    damping_matrix[..., 4, 4] = damping
    return SupportMatrices(**read_only_arrays(stiffness=stiffness_matrix,
                                              damping=damping_matrix))

"""Rotor elements and assembly: matrix properties, gyroscopic whirl, supports, combination.

Sign convention under test (docs/_interfaces.md): DOFs (x, y, rx, ry, rz) per
node, dx/dz = ry, dy/dz = -rx, spin +Omega about +z, velocity term
(C + Omega G) q'. A whirl mode with eigenvalue +i w (w > 0) is *forward* when
its orbit turns counter-clockwise about +z, i.e. (x, y) ~ (1, -i) and
Im(conj(x) y) < 0.
"""

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from gearrotor.fe.assembly import (
    Bearing,
    Disk,
    RotorMatrices,
    ShaftSection,
    TorsionalSupport,
    assemble_rotor,
    combine_rotors,
    mesh_sections,
    scatter_element_matrices,
    spin_ratio_external_gears,
)
from gearrotor.fe.elements import (
    circular_section,
    linear_bearing,
    rigid_disk,
    shaft_element_timoshenko,
    shear_coefficient_cowper,
    torsional_spring,
)

YOUNGS = 2.1e11
POISSON = 0.3
SHEAR = YOUNGS / (2.0 * (1.0 + POISSON))
DENSITY = 7850.0
STEEL = dict(youngs_modulus=YOUNGS, shear_modulus=SHEAR, density=DENSITY)


# ---------------------------------------------------------------- helpers


def whirl_frequencies(mass, damping, gyroscopic, stiffness, spin, x_dofs, y_dofs):
    """Forward and backward whirl frequencies [rad/s], each sorted ascending.

    Solves M q'' + (C + spin G) q' + K q = 0 in first-order form
    B z' = A z, z = [q, q'], with scipy.linalg.eig (finite eigenvalues only, so a
    singular M of massless DOFs is allowed), keeps Im(lambda) > 0 and classifies
    each mode by the orbit of the node with the largest translation.
    """
    n = mass.shape[0]
    identity, zeros = np.eye(n), np.zeros((n, n))
    state = np.block([[zeros, identity], [-stiffness, -(damping + spin * gyroscopic)]])
    weight = np.block([[identity, zeros], [zeros, mass]])
    eigenvalues, vectors = scipy.linalg.eig(state, weight)
    keep = np.isfinite(eigenvalues) & (eigenvalues.imag > 1e-9 * np.abs(eigenvalues))
    forward, backward = [], []
    for value, vector in zip(eigenvalues[keep], vectors[:n, keep].T, strict=True):
        x, y = vector[x_dofs], vector[y_dofs]
        node = np.argmax(np.abs(x) ** 2 + np.abs(y) ** 2)
        orbit = np.imag(np.conj(x[node]) * y[node])
        (forward if orbit < 0 else backward).append(value.imag)
    return np.sort(forward), np.sort(backward)


def reduce(rotor, keep):
    """(M, C, G, K) restricted to the DOFs ``keep``."""
    return tuple(
        matrix[np.ix_(keep, keep)]
        for matrix in (rotor.mass, rotor.damping, rotor.gyroscopic, rotor.stiffness)
    )


def shape_function_rows(xi, length, phi):
    """Independent Timoshenko interpolation of the 10-DOF element (Friswell 2010, 5.4.3).

    Returns the rows (10,) giving x, y, rx, ry, rz and their z-derivatives at
    xi = z / L from the nodal vector, built from the slope convention
    dx/dz = ry, dy/dz = -rx: the x-z plane interpolates (x, ry), the y-z plane
    (y, theta = -rx).
    """
    d = 1.0 + phi
    w = np.array([1 - 3 * xi**2 + 2 * xi**3 + (1 - xi) * phi,
                  length * (xi - 2 * xi**2 + xi**3 + (xi - xi**2) * phi / 2),
                  3 * xi**2 - 2 * xi**3 + xi * phi,
                  length * (-xi**2 + xi**3 - (xi - xi**2) * phi / 2)]) / d
    dw = np.array([-6 * xi + 6 * xi**2 - phi,
                   length * (1 - 4 * xi + 3 * xi**2 + (1 - 2 * xi) * phi / 2),
                   6 * xi - 6 * xi**2 + phi,
                   length * (-2 * xi + 3 * xi**2 - (1 - 2 * xi) * phi / 2)]) / (d * length)
    theta = np.array([6 * (xi**2 - xi) / length,
                      1 - 4 * xi + 3 * xi**2 + (1 - xi) * phi,
                      6 * (xi - xi**2) / length,
                      -2 * xi + 3 * xi**2 + xi * phi]) / d
    dtheta = np.array([6 * (2 * xi - 1) / length, -4 + 6 * xi - phi,
                       6 * (1 - 2 * xi) / length, -2 + 6 * xi + phi]) / (d * length)
    xz = [0, 3, 5, 8]  # x_a, ry_a, x_b, ry_b
    yz = [1, 2, 6, 7]  # y_a, rx_a, y_b, rx_b, planar DOFs (y, -rx)
    flip = np.array([1.0, -1.0, 1.0, -1.0])
    rows = {name: np.zeros(10) for name in
            ("x", "dx", "ry", "dry", "y", "dy", "rx", "drx", "rz", "drz")}
    rows["x"][xz], rows["dx"][xz] = w, dw
    rows["ry"][xz], rows["dry"][xz] = theta, dtheta
    rows["y"][yz], rows["dy"][yz] = w * flip, dw * flip
    rows["rx"][yz], rows["drx"][yz] = -theta * flip, -dtheta * flip
    rows["rz"][[4, 9]] = [1 - xi, xi]
    rows["drz"][[4, 9]] = [-1 / length, 1 / length]
    return rows


def element_by_quadrature(length, outer, inner):
    """M, K, G of one element from the kinetic and strain energies by Gauss quadrature."""
    section = circular_section(outer, inner)
    area, inertia, polar = section.area, section.second_moment, section.polar_moment
    kappa = shear_coefficient_cowper(POISSON, inner / outer)
    phi = 12 * YOUNGS * inertia / (kappa * SHEAR * area * length**2)
    points, weights = np.polynomial.legendre.leggauss(8)
    mass, stiffness, coupling = np.zeros((10, 10)), np.zeros((10, 10)), np.zeros((10, 10))
    for point, weight in zip((points + 1) / 2, weights / 2, strict=True):
        r = shape_function_rows(point, length, phi)
        dz = weight * length
        translation = np.outer(r["x"], r["x"]) + np.outer(r["y"], r["y"])
        tilt = np.outer(r["rx"], r["rx"]) + np.outer(r["ry"], r["ry"])
        mass += dz * DENSITY * (area * translation + inertia * tilt
                                + polar * np.outer(r["rz"], r["rz"]))
        shear_xz = r["dx"] - r["ry"]
        shear_yz = r["dy"] + r["rx"]
        stiffness += dz * (YOUNGS * inertia * (np.outer(r["dry"], r["dry"])
                                               + np.outer(r["drx"], r["drx"]))
                           + kappa * SHEAR * area * (np.outer(shear_xz, shear_xz)
                                                     + np.outer(shear_yz, shear_yz))
                           + SHEAR * polar * np.outer(r["drz"], r["drz"]))
        # spin kinetic energy rho J Omega int rx' ry dz  ->  G = A - A^T
        coupling += dz * DENSITY * polar * np.outer(r["rx"], r["ry"])
    return mass, stiffness, coupling - coupling.T


# (length [m], outer diameter [m], bore ratio [-]); slenderness L/D from 0.1 (shorter
# elements are outside beam theory) to 50.
geometry = st.tuples(st.floats(0.01, 0.4), st.floats(0.1, 50.0), st.floats(0.0, 0.9)).map(
    lambda drawn: (drawn[0] * drawn[1], drawn[0], drawn[2])
)


# ---------------------------------------------------------------- element matrices


@settings(max_examples=25, deadline=None)
@given(geometry)
def test_element_equals_energy_quadrature(shape):
    """Closed-form element (Nelson 1980) == Gauss quadrature of the energies.

    Independent reference: the kinetic energy (translation, rotary, torsion, spin
    coupling) and strain energy (bending, shear, torsion) of the Timoshenko shape
    functions written out in ``shape_function_rows`` with the slope convention,
    integrated with 8-point Gauss-Legendre (exact for these polynomials of degree
    <= 6). Tolerance 1e-12 relative to the largest entry: round-off only.
    """
    length, outer, ratio = shape
    element = shaft_element_timoshenko(length, outer, ratio * outer, YOUNGS, SHEAR, DENSITY)
    mass, stiffness, gyroscopic = element_by_quadrature(length, outer, ratio * outer)
    for computed, reference in ((element.mass, mass), (element.stiffness, stiffness),
                                (element.gyroscopic, gyroscopic)):
        scale = np.abs(reference).max()
        np.testing.assert_allclose(computed, reference, rtol=0, atol=1e-12 * scale)


def scaled(matrix, length):
    """D M D with D = diag(1, 1, 1/L, 1/L, 1/L): rotations as L-lengths, one unit."""
    scale = np.tile([1.0, 1.0, 1.0 / length, 1.0 / length, 1.0 / length], 2)
    return matrix * scale[:, None] * scale[None, :]


@settings(max_examples=50, deadline=None)
@given(geometry, st.booleans(), st.booleans())
def test_element_symmetry_definiteness_and_rank(shape, shear_deformation, rotary_inertia):
    """M symmetric positive definite; K symmetric with exactly 5 zero modes; G skew.

    Five rigid-body modes of a free 5-DOF element: x, y translations, rx, ry tilts
    and rz rotation (no axial DOF). Eigenvalues are taken after scaling the
    rotations by 1/L (same units); "zero" means < 1e-9 of the largest, round-off
    being ~1e-15. The smallest mass eigenvalue is ~1e-9 of the largest only for
    very thick elements (L/D = 0.1, large phi) without rotary inertia, whose
    translational shape functions then tend to linear ones; bound 1e-12.
    """
    length, outer, ratio = shape
    element = shaft_element_timoshenko(
        length, outer, ratio * outer, YOUNGS, SHEAR, DENSITY,
        shear_deformation=shear_deformation, rotary_inertia=rotary_inertia,
    )
    np.testing.assert_array_equal(element.mass, element.mass.T)
    np.testing.assert_array_equal(element.stiffness, element.stiffness.T)
    np.testing.assert_array_equal(element.gyroscopic, -element.gyroscopic.T)
    mass_eigenvalues = np.linalg.eigvalsh(scaled(element.mass, length))
    assert mass_eigenvalues.min() > 1e-12 * mass_eigenvalues.max()
    stiffness_eigenvalues = np.linalg.eigvalsh(scaled(element.stiffness, length))
    zero = np.abs(stiffness_eigenvalues) < 1e-9 * stiffness_eigenvalues.max()
    assert zero.sum() == 5
    assert np.all(stiffness_eigenvalues[~zero] > 0)


def test_euler_bernoulli_is_the_slender_limit():
    """shear_deformation=False equals the Timoshenko element as phi -> 0.

    Nelson (1980): the Timoshenko element reduces to the Rayleigh element as
    phi = 12 E I / (kappa G A L^2) -> 0. An element with L/D = 1000 has
    phi = 2.2e-6; the matrices (rotations scaled by 1/L) then agree to O(phi);
    tolerance 1e-5 of the largest entry.
    """
    length, diameter = 10.0, 0.01
    bernoulli = shaft_element_timoshenko(length, diameter, 0.0, YOUNGS, SHEAR, DENSITY,
                                         shear_deformation=False)
    timoshenko = shaft_element_timoshenko(length, diameter, 0.0, YOUNGS, SHEAR, DENSITY)
    assert float(bernoulli.shear_parameter) == 0.0
    assert 1e-6 < float(timoshenko.shear_parameter) < 1e-5
    for name in ("mass", "stiffness", "gyroscopic"):
        reference = scaled(getattr(bernoulli, name), length)
        np.testing.assert_allclose(scaled(getattr(timoshenko, name), length), reference,
                                   rtol=0, atol=1e-5 * np.abs(reference).max())


def test_element_is_vectorised():
    """A batch of elements equals the elements built one by one (exact)."""
    lengths = np.array([0.1, 0.2, 0.35])
    outer = np.array([0.05, 0.08, 0.1])
    inner = np.array([0.0, 0.02, 0.05])
    batch = shaft_element_timoshenko(lengths, outer, inner, YOUNGS, SHEAR, DENSITY)
    assert batch.mass.shape == (3, 10, 10)
    for i in range(3):
        single = shaft_element_timoshenko(lengths[i], outer[i], inner[i], YOUNGS, SHEAR, DENSITY)
        np.testing.assert_array_equal(batch.mass[i], single.mass)
        np.testing.assert_array_equal(batch.stiffness[i], single.stiffness)
        np.testing.assert_array_equal(batch.gyroscopic[i], single.gyroscopic)


def test_cowper_shear_coefficient_values():
    """Cowper (1966): solid 6(1+nu)/(7+6nu); thin tube 2(1+nu)/(4+3nu).

    Exact closed forms; the thin-tube limit is approached as m -> 1 with error
    O(1 - m), tolerance 1e-3 at m = 0.9999.
    """
    assert shear_coefficient_cowper(0.3) == pytest.approx(7.8 / 8.8, rel=1e-15)
    assert shear_coefficient_cowper(0.3, 0.9999) == pytest.approx(2.6 / 4.9, rel=1e-3)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: shaft_element_timoshenko(-0.1, 0.05, 0.0, YOUNGS, SHEAR, DENSITY), "length"),
        (lambda: shaft_element_timoshenko(0.1, 0.05, 0.05, YOUNGS, SHEAR, DENSITY),
         "inner_diameter"),
        (lambda: shaft_element_timoshenko(0.1, 0.05, 0.0, YOUNGS, SHEAR, -1.0), "density"),
        (lambda: rigid_disk(-1.0, 0.1, 0.1), "mass"),
        (lambda: linear_bearing(-1.0, 1.0, 0.0, 0.0), "kxx"),
        (lambda: torsional_spring(-1.0), "stiffness"),
    ],
)
def test_invalid_element_inputs_are_named(call, message):
    """Errors name the offending argument and the value received."""
    with pytest.raises(ValueError, match=message):
        call()


def test_point_elements():
    """Disk, bearing and torsional spring put their entries where the DOF order says."""
    disk = rigid_disk(15.0, 0.23, 0.12)
    np.testing.assert_array_equal(np.diag(disk.mass), [15.0, 15.0, 0.12, 0.12, 0.23])
    assert disk.gyroscopic[2, 3] == 0.23 and disk.gyroscopic[3, 2] == -0.23
    assert np.count_nonzero(disk.gyroscopic) == 2
    bearing = linear_bearing(1.0, 2.0, 3.0, 4.0, kxy=5.0, kyx=6.0, cxy=7.0, cyx=8.0)
    np.testing.assert_array_equal(bearing.stiffness[:2, :2], [[1.0, 5.0], [6.0, 2.0]])
    np.testing.assert_array_equal(bearing.damping[:2, :2], [[3.0, 7.0], [8.0, 4.0]])
    assert np.count_nonzero(bearing.stiffness[2:, :]) == 0
    assert np.count_nonzero(bearing.stiffness[:, 2:]) == 0
    spring = torsional_spring(10.0, 0.5)
    assert spring.stiffness[4, 4] == 10.0 and spring.damping[4, 4] == 0.5
    assert np.count_nonzero(spring.stiffness) == 1


# ---------------------------------------------------------------- gyroscopic whirl


def cantilever_disk_whirl_analytic(spin, length, diameter, mass, polar, diametral):
    """Signed whirl roots of a rigid disk on the tip of a massless Timoshenko cantilever.

    Tip stiffness on (x, ry) of a clamped-free Timoshenko beam
    (exact for end loads): k11 = 12 c, k12 = -6 L c, k22 = (4 + phi) L^2 c,
    c = E I / ((1 + phi) L^3). With a circular forward orbit x = X cos wt,
    y = X sin wt, ry = T cos wt, rx = -T sin wt and Id rx'' + Omega Ip ry' = M_x:

        (k11 - m w^2) (k22 - Id w^2 + Ip Omega w) - k12^2 = 0,

    a quartic in the signed whirl speed w: roots w > 0 are forward whirl,
    roots w < 0 backward whirl with frequency |w|.
    """
    area, inertia = np.pi * diameter**2 / 4, np.pi * diameter**4 / 64
    kappa = shear_coefficient_cowper(POISSON)
    phi = 12 * YOUNGS * inertia / (kappa * SHEAR * area * length**2)
    c = YOUNGS * inertia / ((1 + phi) * length**3)
    k11, k12, k22 = 12 * c, -6 * length * c, (4 + phi) * length**2 * c
    roots = np.roots([mass * diametral, -mass * polar * spin, -(mass * k22 + diametral * k11),
                      k11 * polar * spin, k11 * k22 - k12**2]).real
    return np.sort(roots[roots > 0]), np.sort(-roots[roots < 0])


def test_disk_on_massless_cantilever_whirl_matches_analytic():
    """Gyroscopic splitting of a Jeffcott-type overhung disk, FE vs analytic quartic.

    Source: overhung rigid disk on a flexible shaft, e.g. Friswell et al. (2010);
    the frequency equation is in ``cantilever_disk_whirl_analytic``. The shaft is
    massless (density 0) in 3 elements, so the FE model is exact (the element
    shape functions solve the static beam) and the tolerance 1e-6 relative only
    covers eigen-solver round-off (measured <= 3.3e-12). Checks the sign convention:
    forward whirl rises and backward whirl falls with Omega for Ip > 0.
    """
    length, diameter, mass, polar, diametral = 0.3, 0.05, 15.0, 0.23, 0.12
    rotor = assemble_rotor(
        [ShaftSection(length, diameter, elements=3)],
        youngs_modulus=YOUNGS, shear_modulus=SHEAR, density=0.0,
        disks=[Disk(4, mass, polar, diametral)],
    )
    dofmap = rotor.dofmap
    keep = np.flatnonzero((dofmap.node > 1) & (dofmap.direction != "rz"))  # clamp node 1
    mass_matrix, damping, gyroscopic, stiffness = reduce(rotor, keep)
    x_dofs = np.flatnonzero(dofmap.direction[keep] == "x")
    y_dofs = np.flatnonzero(dofmap.direction[keep] == "y")
    forward_previous, backward_previous = None, None
    for spin in (0.0, 500.0, 2000.0):
        exact_forward, exact_backward = cantilever_disk_whirl_analytic(
            spin, length, diameter, mass, polar, diametral
        )
        forward, backward = whirl_frequencies(
            mass_matrix, damping, gyroscopic, stiffness, spin, x_dofs, y_dofs
        )
        if spin == 0.0:  # forward = backward, classification is arbitrary
            np.testing.assert_allclose(np.sort(np.concatenate([forward, backward])),
                                       np.repeat(exact_forward, 2), rtol=1e-6)
            forward, backward = exact_forward, exact_backward
        else:
            np.testing.assert_allclose(forward, exact_forward, rtol=1e-6)
            np.testing.assert_allclose(backward, exact_backward, rtol=1e-6)
        if forward_previous is not None:
            assert np.all(forward > forward_previous)
            assert np.all(backward < backward_previous)
        forward_previous, backward_previous = forward, backward


def pinned_spinning_shaft(n_elements, length, diameter, **options):
    """Pinned-pinned shaft (x, y fixed at both ends), lateral DOFs only."""
    rotor = assemble_rotor([ShaftSection(length, diameter, elements=n_elements)], **STEEL,
                           **options)
    dofmap = rotor.dofmap
    ends = np.isin(dofmap.node, [1, dofmap.n_nodes]) & np.isin(dofmap.direction, ["x", "y"])
    keep = np.flatnonzero(~ends & (dofmap.direction != "rz"))
    matrices = reduce(rotor, keep)
    x_dofs = np.flatnonzero(dofmap.direction[keep] == "x")
    y_dofs = np.flatnonzero(dofmap.direction[keep] == "y")
    return matrices, x_dofs, y_dofs


def test_spinning_rayleigh_shaft_whirl_converges_at_fourth_order():
    """Distributed gyroscopic matrix: pinned-pinned spinning Rayleigh shaft.

    Source: e.g. Genta, Dynamics of Rotating Systems (2005) (Rayleigh
    beam with gyroscopic moments); with w(z) ~ sin(k z) on a circular orbit,

        (rho A + rho I k^2) w^2 - 2 rho I k^2 Omega w - E I k^4 = 0,

    signed w as in the disk test (rho J = 2 rho I). Mode 1 at Omega = 2e4 rad/s
    on a shaft with L/d = 5: forward 5547 rad/s, backward 4584 rad/s. Cubic
    Hermite elements: h^4, measured rates 3.98-3.99 from 4 to 16 elements
    (errors 9.4e-7, 1.1e-6 at 16); bound 3.5.
    """
    length, diameter, spin = 0.5, 0.1, 2.0e4
    area, inertia = np.pi * diameter**2 / 4, np.pi * diameter**4 / 64
    k = np.pi / length
    roots = np.roots([DENSITY * (area + inertia * k**2), -2 * DENSITY * inertia * k**2 * spin,
                      -YOUNGS * inertia * k**4])
    exact = np.array([roots.max(), -roots.min()])  # forward, backward
    errors = []
    for n_elements in (4, 8, 16):
        (mass, damping, gyroscopic, stiffness), x_dofs, y_dofs = pinned_spinning_shaft(
            n_elements, length, diameter, shear_deformation=False
        )
        forward, backward = whirl_frequencies(mass, damping, gyroscopic, stiffness, spin,
                                              x_dofs, y_dofs)
        errors.append(np.abs(np.array([forward[0], backward[0]]) - exact) / exact)
    assert exact[0] > 1.2 * exact[1]
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(rates >= 3.5), rates


def test_spinning_timoshenko_shaft_whirl():
    """Pinned-pinned spinning Timoshenko shaft vs its analytic frequency equation.

    With w = W sin(k z), psi = Psi cos(k z) on a circular orbit (signed w):

        (kappa G A k^2 - rho A w^2)(E I k^2 + kappa G A - rho I w^2 + 2 rho I Omega w)
            - (kappa G A k)^2 = 0,

    the spinning form of Han, Benaroya & Wei (1999)'s equation. L/d = 5,
    Omega = 1e4 rad/s. Measured errors 3.1e-5 (forward), 2.7e-5 (backward) at
    32 elements with h^2 convergence (see test_fe_beams); tolerance 5e-5.
    """
    length, diameter, spin = 0.5, 0.1, 1.0e4
    area, inertia = np.pi * diameter**2 / 4, np.pi * diameter**4 / 64
    shear_stiffness = shear_coefficient_cowper(POISSON) * SHEAR * area
    k = np.pi / length
    polynomial = np.poly1d([-DENSITY * area, 0.0, shear_stiffness * k**2]) * np.poly1d(
        [-DENSITY * inertia, 2 * DENSITY * inertia * spin,
         YOUNGS * inertia * k**2 + shear_stiffness]
    ) - (shear_stiffness * k) ** 2
    roots = polynomial.roots.real
    exact = np.array([roots[roots > 0].min(), -roots[roots < 0].max()])
    (mass, damping, gyroscopic, stiffness), x_dofs, y_dofs = pinned_spinning_shaft(32, length,
                                                                                   diameter)
    forward, backward = whirl_frequencies(mass, damping, gyroscopic, stiffness, spin,
                                          x_dofs, y_dofs)
    np.testing.assert_allclose([forward[0], backward[0]], exact, rtol=5e-5)


# ---------------------------------------------------------------- assembly


def stepped_rotor(**options):
    """A hollow, stepped rotor with two overhung disks (no supports unless given)."""
    sections = [
        ShaftSection(0.15, 0.10, elements=3),
        ShaftSection(0.40, 0.12, 0.04, elements=8),
        ShaftSection(0.15, 0.10, elements=2),
    ]
    disks = [Disk(1, 15.0, 0.23, 0.12), Disk(14, 12.0, 0.18, 0.10)]
    return assemble_rotor(sections, **STEEL, disks=disks, **options), sections, disks


def rigid_modes(rotor):
    """Unit rigid-body motions: x, y translations; rotations about x, y (through z = 0); rz."""
    dofmap, z = rotor.dofmap, rotor.node_positions[rotor.dofmap.node - 1]
    direction = dofmap.direction
    translate_x = (direction == "x").astype(float)
    translate_y = (direction == "y").astype(float)
    # rotation about x by 1: rx = 1, y = -z (dy/dz = -rx); about y: ry = 1, x = z
    rotate_x = (direction == "rx") - z * (direction == "y")
    rotate_y = (direction == "ry") + z * (direction == "x")
    rotate_z = (direction == "rz").astype(float)
    return translate_x, translate_y, rotate_x, rotate_y, rotate_z


def test_rigid_body_inertia_and_polar_gyroscopic_moment():
    """The assembled mass and gyroscopic matrices carry the exact rigid-body inertia.

    Reference: integrals of the section properties computed here, independent of
    the elements: total mass, polar inertia, inertia about the x axis through
    z = 0, and rotate_x^T G rotate_y = total polar inertia (G[rx, ry] = +Ip).
    The Timoshenko shape functions reproduce rigid motions exactly, so the
    tolerance is round-off (1e-12).
    """
    rotor, sections, disks = stepped_rotor()
    mesh = mesh_sections(sections)
    section = circular_section(mesh.element_outer_diameters, mesh.element_inner_diameters)
    z_a, z_b = mesh.node_positions[:-1], mesh.node_positions[1:]
    disk_z = rotor.node_positions[[d.node - 1 for d in disks]]
    disk_mass = np.array([d.mass for d in disks])
    total_mass = DENSITY * np.sum(section.area * mesh.element_lengths) + disk_mass.sum()
    polar = (DENSITY * np.sum(section.polar_moment * mesh.element_lengths)
             + sum(d.polar_inertia for d in disks))
    tilt = (DENSITY * np.sum(section.area * (z_b**3 - z_a**3) / 3
                             + section.second_moment * mesh.element_lengths)
            + np.sum(disk_mass * disk_z**2) + sum(d.diametral_inertia for d in disks))
    translate_x, translate_y, rotate_x, rotate_y, rotate_z = rigid_modes(rotor)
    mass, gyroscopic = rotor.mass, rotor.gyroscopic
    assert translate_x @ mass @ translate_x == pytest.approx(total_mass, rel=1e-12)
    assert translate_y @ mass @ translate_y == pytest.approx(total_mass, rel=1e-12)
    assert rotor.node_masses.sum() == pytest.approx(total_mass, rel=1e-12)
    assert rotate_z @ mass @ rotate_z == pytest.approx(polar, rel=1e-12)
    assert rotate_x @ mass @ rotate_x == pytest.approx(tilt, rel=1e-12)
    assert rotate_y @ mass @ rotate_y == pytest.approx(tilt, rel=1e-12)
    assert rotate_x @ gyroscopic @ rotate_y == pytest.approx(polar, rel=1e-12)
    for mode in rigid_modes(rotor):
        assert np.abs(rotor.stiffness @ mode).max() < 1e-12 * np.abs(rotor.stiffness).max()


def count_zero_modes(rotor):
    eigenvalues = scipy.linalg.eigh(rotor.stiffness, rotor.mass, eigvals_only=True)
    return int(np.sum(np.abs(eigenvalues) < 1e-8 * np.abs(eigenvalues).max()))


def test_rigid_body_mode_counts_with_and_without_supports():
    """Zero eigenvalues of (K, M): 5 free; 1 (torsion) on two bearings; 0 with a torsional support.

    The DOF set (x, y, rx, ry, rz) implies 5 rigid modes of a free rotor (no axial
    DOF). Threshold 1e-8 of the largest eigenvalue: rigid ones are ~1e-16 of it,
    the lowest elastic one ~1e-6.
    """
    free, _, _ = stepped_rotor()
    assert count_zero_modes(free) == 5
    bearings = [Bearing(node, kxx=1.8e8, kyy=1.74e8, cxx=2.38e5, cyy=2.34e5) for node in (4, 12)]
    supported, _, _ = stepped_rotor(bearings=bearings)
    assert count_zero_modes(supported) == 1
    held, _, _ = stepped_rotor(bearings=bearings, torsional_supports=[TorsionalSupport(1, 1e6)])
    assert count_zero_modes(held) == 0


def test_assembled_matrices_are_symmetric_and_gyroscopic_skew():
    """Assembly preserves symmetry (M, K, C) and skew-symmetry (G), exactly."""
    bearings = [Bearing(node, kxx=1.8e8, kyy=1.74e8, cxx=2.38e5, cyy=2.34e5) for node in (4, 12)]
    rotor, _, _ = stepped_rotor(bearings=bearings)
    for matrix in (rotor.mass, rotor.stiffness, rotor.damping):
        np.testing.assert_array_equal(matrix, matrix.T)
    np.testing.assert_array_equal(rotor.gyroscopic, -rotor.gyroscopic.T)
    assert np.linalg.eigvalsh(rotor.mass).min() > 0


def test_vectorised_scatter_equals_element_loop():
    """One np.add.at scatter == a plain loop over elements (exact, same sums)."""
    rotor, sections, disks = stepped_rotor()
    mesh = mesh_sections(sections)
    reference = np.zeros_like(rotor.mass)
    for e in range(mesh.n_elements):
        element = shaft_element_timoshenko(
            mesh.element_lengths[e], mesh.element_outer_diameters[e],
            mesh.element_inner_diameters[e], YOUNGS, SHEAR, DENSITY,
        )
        dofs = slice(5 * e, 5 * e + 10)
        reference[dofs, dofs] += element.stiffness
    np.testing.assert_allclose(rotor.stiffness, reference, rtol=1e-14,
                               atol=1e-14 * np.abs(reference).max())
    batch = shaft_element_timoshenko(mesh.element_lengths, mesh.element_outer_diameters,
                                     mesh.element_inner_diameters, YOUNGS, SHEAR, DENSITY)
    scattered = scatter_element_matrices(batch.stiffness, np.arange(1, mesh.n_elements + 1),
                                         mesh.n_nodes)
    np.testing.assert_allclose(scattered, reference, rtol=1e-14,
                               atol=1e-14 * np.abs(reference).max())


def test_rigid_rotor_on_anisotropic_bearings():
    """Bounce and rocking frequencies of a stiff symmetric rotor on two bearings.

    Rigid-rotor result (e.g. Friswell et al. 2010, rigid rotor on bearings): bounce
    w = sqrt(2 k / m), rocking w = sqrt(2 k a^2 / I_t) about the centre, a the
    half bearing span, in each direction with its own k. The shaft is made 1e6
    times stiffer than steel, so its flexibility lowers the rigid frequencies by
    <= 3.5e-7 (measured); tolerance 1e-6.
    """
    length, diameter, kxx, kyy = 0.4, 0.1, 1.8e8, 1.74e8
    rotor = assemble_rotor(
        [ShaftSection(length, diameter, elements=4)],
        youngs_modulus=1e6 * YOUNGS, shear_modulus=1e6 * SHEAR, density=DENSITY,
        bearings=[Bearing(1, kxx=kxx, kyy=kyy, cxx=0.0, cyy=0.0),
                  Bearing(5, kxx=kxx, kyy=kyy, cxx=0.0, cyy=0.0)],
    )
    keep = np.flatnonzero(rotor.dofmap.direction != "rz")
    mass, _, _, stiffness = reduce(rotor, keep)
    frequencies = np.sqrt(scipy.linalg.eigh(stiffness, mass, eigvals_only=True)[:4])
    area, inertia = np.pi * diameter**2 / 4, np.pi * diameter**4 / 64
    total = DENSITY * area * length
    transverse = total * length**2 / 12 + DENSITY * inertia * length
    half_span = length / 2
    exact = np.sort([np.sqrt(2 * k / total) for k in (kxx, kyy)]
                    + [np.sqrt(2 * k * half_span**2 / transverse) for k in (kxx, kyy)])
    np.testing.assert_allclose(frequencies, exact, rtol=1e-6)


def test_node_masses_are_half_elements_plus_disks():
    """node_masses: half of each adjacent element's rho A L plus the disks (definition)."""
    rotor = assemble_rotor([ShaftSection(0.2, 0.1, elements=2), ShaftSection(0.3, 0.08)],
                           **STEEL, disks=[Disk(3, 5.0, 0.01, 0.005)])
    element_masses = DENSITY * np.pi / 4 * np.array([0.1**2 * 0.1, 0.1**2 * 0.1, 0.08**2 * 0.3])
    expected = np.array([element_masses[0] / 2, element_masses[:2].sum() / 2,
                         element_masses[1:].sum() / 2 + 5.0, element_masses[2] / 2])
    np.testing.assert_allclose(rotor.node_masses, expected, rtol=1e-14)
    np.testing.assert_allclose(rotor.node_positions, [0.0, 0.1, 0.2, 0.5], rtol=1e-14)
    np.testing.assert_array_equal(rotor.element_diameters, [0.1, 0.1, 0.08])
    assert not rotor.mass.flags.writeable


@pytest.mark.parametrize(
    "build, error, message",
    [
        (lambda: ShaftSection(0.1, 0.05, 0.06), ValueError, "inner_diameter"),
        (lambda: ShaftSection(0.1, 0.05, elements=0), ValueError, "elements"),
        (lambda: ShaftSection(-0.1, 0.05), ValueError, "length"),
        (lambda: Disk(0, 1.0, 0.1, 0.1), ValueError, "node"),
        (lambda: Bearing(1, kxx=-1.0, kyy=1.0, cxx=0.0, cyy=0.0), ValueError, "Bearing.kxx"),
        (lambda: Bearing(0, kxx=1.0, kyy=1.0, cxx=0.0, cyy=0.0), ValueError, "Bearing.node"),
        (lambda: Bearing(1, kxx=1.0, kyy=1.0, cxx=0.0, cyy=0.0, kyx=float("nan")), ValueError,
         "Bearing.kyx must be a finite number"),
        (lambda: assemble_rotor([], **STEEL), ValueError, "sections"),
        (lambda: assemble_rotor([ShaftSection(0.1, 0.05)], **STEEL, disks=[Disk(3, 1, 0.1, 0.1)]),
         ValueError, r"1\.\.2"),
        (lambda: assemble_rotor([ShaftSection(0.1, 0.05)], **STEEL, bearings=[Disk(1, 1, 1, 1)]),
         TypeError, "Bearing"),
    ],
)
def test_invalid_assembly_inputs(build, error, message):
    """Errors name the field, the value and the valid range."""
    with pytest.raises(error, match=message):
        build()


# ---------------------------------------------------------------- two rotors


def small_rotor(disk_node=3):
    return assemble_rotor([ShaftSection(0.3, 0.05, elements=2)], **STEEL,
                          disks=[Disk(disk_node, 15.0, 0.23, 0.12)],
                          bearings=[Bearing(1, kxx=1e8, kyy=1e8, cxx=0.0, cyy=0.0)])


def test_combine_rotors_blocks_and_spin_ratio():
    """Block-diagonal M, K, C; G = G_r1 + (Omega2/Omega1) G_r2 with -z1/z2 = -29/129."""
    rotor1 = small_rotor()
    rotor2 = assemble_rotor([ShaftSection(0.5, 0.12, elements=4)], **STEEL,
                            disks=[Disk(2, 80.0, 2.0, 1.1)])
    ratio = spin_ratio_external_gears(29, 129)
    assert ratio == pytest.approx(-29 / 129, rel=1e-15)
    combined = combine_rotors(rotor1, rotor2, ratio)
    first, second = combined.rotor_slice(1), combined.rotor_slice(2)
    assert combined.mass.shape == (40, 40)
    assert (first, second) == (slice(0, 15), slice(15, 40))
    for name in ("mass", "stiffness", "damping"):
        matrix = getattr(combined, name)
        np.testing.assert_array_equal(matrix[first, first], getattr(rotor1, name))
        np.testing.assert_array_equal(matrix[second, second], getattr(rotor2, name))
        assert np.count_nonzero(matrix[first, second]) == 0
    np.testing.assert_array_equal(combined.gyroscopic[first, first], rotor1.gyroscopic)
    np.testing.assert_allclose(combined.gyroscopic[second, second], ratio * rotor2.gyroscopic,
                               rtol=1e-15)
    np.testing.assert_allclose(
        combined.gyroscopic, combined.gyroscopic_rotor1 + ratio * combined.gyroscopic_rotor2,
        rtol=1e-15,
    )
    assert combined.dofmap.index_local(2, 1, "x") == 15
    assert combined.node_masses.size == 8
    np.testing.assert_array_equal(combined.node_positions[3:], rotor2.node_positions)


def lateral_whirl(model, dofmap, spin):
    """Forward/backward whirl of a model without its torsion DOFs."""
    keep = np.flatnonzero(dofmap.direction != "rz")
    matrices = [m[np.ix_(keep, keep)] for m in
                (model.mass, model.damping, model.gyroscopic, model.stiffness)]
    x_dofs = np.flatnonzero(dofmap.direction[keep] == "x")
    y_dofs = np.flatnonzero(dofmap.direction[keep] == "y")
    return whirl_frequencies(*matrices, spin, x_dofs, y_dofs)


def test_counter_rotating_rotor_whirls_forward_in_its_own_sense():
    """Rotor 2 with spin ratio -1/2 behaves as the same rotor spun about -z.

    Reference: the rotor alone, whose sign convention the cantilever test checks.
    (a) Mirror symmetry of an isotropic rotor: spun at -s, its whirl turning
    clockwise about +z (global "backward") has the frequency of its forward whirl
    at +s, i.e. each rotor whirls forward in its own spin sense. (b) The combined
    (decoupled) model's forward/backward spectra are the unions of rotor 1 at
    Omega and rotor 2 at -Omega/2. Round-off only: rtol 1e-9, and for the
    rigid-body roots an atol of 1e-9 of the largest frequency.
    """
    rotor = small_rotor()
    spin, ratio = 2000.0, -0.5
    forward_plus, backward_plus = lateral_whirl(rotor, rotor.dofmap, spin)
    forward_minus, backward_minus = lateral_whirl(rotor, rotor.dofmap, -spin)
    np.testing.assert_allclose(backward_minus, forward_plus, rtol=1e-9)
    np.testing.assert_allclose(forward_minus, backward_plus, rtol=1e-9)
    forward2, backward2 = lateral_whirl(rotor, rotor.dofmap, ratio * spin)
    combined = combine_rotors(rotor, rotor, ratio)
    forward, backward = lateral_whirl(combined, combined.dofmap, spin)
    # A rigid-body root (~1e-11 rad/s) is zero up to the eigensolver's round-off, which
    # scales with the largest frequency, not with the root itself: hence the atol.
    round_off = 1e-9 * forward_plus.max()
    np.testing.assert_allclose(forward, np.sort(np.concatenate([forward_plus, forward2])),
                               rtol=1e-9, atol=round_off)
    np.testing.assert_allclose(backward, np.sort(np.concatenate([backward_plus, backward2])),
                               rtol=1e-9, atol=round_off)


def test_combine_rotors_rejects_bad_input():
    """spin_ratio must be finite; rotors must be RotorMatrices."""
    rotor = small_rotor()
    with pytest.raises(ValueError, match="spin_ratio"):
        combine_rotors(rotor, rotor, float("nan"))
    with pytest.raises(TypeError, match="rotor2"):
        combine_rotors(rotor, rotor.mass, -1.0)
    assert isinstance(rotor, RotorMatrices)

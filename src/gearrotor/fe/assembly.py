"""Assembly of the rotor matrices from shaft sections, disks and bearings.

A rotor is a chain of shaft elements on nodes 1..n (local, 1-based) along +z.
All shaft elements are built at once as (n_el, 10, 10) arrays
(:func:`~gearrotor.fe.elements.shaft_element_timoshenko` is vectorised) and
scattered into the global matrices with one ``np.add.at`` per matrix; disks and
supports are scattered the same way as (n, 5, 5) stacks.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from numbers import Integral, Real

import numpy as np

from gearrotor.docstrings import fill_docstrings
from gearrotor.fe.dofmap import DofMap
from gearrotor.fe.elements import (
    DOFS_PER_NODE,
    circular_section,
    linear_bearing,
    read_only_array,
    read_only_arrays,
    rigid_disk,
    shaft_element_timoshenko,
    torsional_spring,
)
from gearrotor.tribology.journal_bearing import COEFFICIENT_NAMES, BearingCoefficients

__all__ = [
    "ShaftSection",
    "ShaftMesh",
    "Disk",
    "Bearing",
    "TorsionalSupport",
    "RotorMatrices",
    "CombinedRotors",
    "mesh_sections",
    "scatter_element_matrices",
    "assemble_rotor",
    "combine_rotors",
    "spin_ratio_external_gears",
]

# Arguments that several classes and functions below take (filled in by fill_docstrings
# after assemble_rotor).
_ARGUMENTS = {
    "node": "node : int\n    Local node number, >= 1.",
    "start_position": "start_position : float\n    Axial position of node 1 [m].",
}


def _positive(owner: str, name: str, value, *, allow_zero: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, Real) or not np.isfinite(value):
        raise ValueError(f"{owner}.{name} must be a finite number, got {value!r}")
    if value < 0.0 or (value == 0.0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{owner}.{name} must be {bound}, got {value!r}")
    return float(value)


def _node_number(owner: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, Integral) or value < 1:
        raise ValueError(f"{owner}.node must be a local node number >= 1, got {value!r}")
    return int(value)


@dataclass(frozen=True)
class ShaftSection:
    """A uniform piece of shaft, divided into equal elements.

    Parameters
    ----------
    length : float
        Section length, > 0 [m].
    outer_diameter : float
        Outer diameter, > 0 [m].
    inner_diameter : float
        Bore diameter, 0 <= inner < outer [m].
    elements : int
        Number of equal elements, >= 1.
    """

    length: float
    outer_diameter: float
    inner_diameter: float = 0.0
    elements: int = 1

    def __post_init__(self) -> None:
        _positive("ShaftSection", "length", self.length)
        _positive("ShaftSection", "outer_diameter", self.outer_diameter)
        _positive("ShaftSection", "inner_diameter", self.inner_diameter, allow_zero=True)
        if self.inner_diameter >= self.outer_diameter:
            raise ValueError(
                "ShaftSection.inner_diameter must be < outer_diameter "
                f"({self.outer_diameter!r} m), got {self.inner_diameter!r}"
            )
        if (
            isinstance(self.elements, bool)
            or not isinstance(self.elements, Integral)
            or self.elements < 1
        ):
            raise ValueError(
                f"ShaftSection.elements must be an integer >= 1, got {self.elements!r}"
            )


@dataclass(frozen=True, eq=False)
class ShaftMesh:
    """Elements and nodes of a rotor cut from its sections.

    Attributes
    ----------
    element_lengths : numpy.ndarray
        (n_el,) [m].
    element_outer_diameters : numpy.ndarray
        (n_el,) [m].
    element_inner_diameters : numpy.ndarray
        (n_el,) [m].
    node_positions : numpy.ndarray
        Axial position z of each node, first node at ``start_position``, (n_el + 1,) [m].
    """

    element_lengths: np.ndarray
    element_outer_diameters: np.ndarray
    element_inner_diameters: np.ndarray
    node_positions: np.ndarray

    @property
    def n_elements(self) -> int:
        return int(self.element_lengths.size)

    @property
    def n_nodes(self) -> int:
        return int(self.node_positions.size)


def mesh_sections(sections: Sequence[ShaftSection], start_position: float = 0.0) -> ShaftMesh:
    """Cut shaft sections into elements; nodes follow each other along +z.

    Parameters
    ----------
    sections : sequence of ShaftSection
        Sections from the first node to the last.
    {start_position}

    Returns
    -------
    ShaftMesh

    Examples
    --------
    >>> mesh = mesh_sections([ShaftSection(0.2, 0.1, elements=2), ShaftSection(0.3, 0.08)])
    >>> mesh.node_positions.round(3).tolist()
    [0.0, 0.1, 0.2, 0.5]
    """
    sections = tuple(sections)
    if not sections:
        raise ValueError("sections must hold at least one ShaftSection, got none")
    for i, section in enumerate(sections):
        if not isinstance(section, ShaftSection):
            raise TypeError(f"sections[{i}] must be a ShaftSection, got {type(section).__name__}")
    counts = np.array([section.elements for section in sections])
    lengths = np.repeat([section.length / section.elements for section in sections], counts)
    outer = np.repeat([section.outer_diameter for section in sections], counts)
    inner = np.repeat([section.inner_diameter for section in sections], counts)
    positions = start_position + np.concatenate(([0.0], np.cumsum(lengths)))
    return ShaftMesh(
        element_lengths=lengths,
        element_outer_diameters=outer,
        element_inner_diameters=inner,
        node_positions=positions,
    )


@dataclass(frozen=True)
class Disk:
    """A rigid disk on a local node (1-based) of a rotor.

    Parameters
    ----------
    {node}
    mass : float
        Mass, >= 0 [kg].
    polar_inertia : float
        Polar moment of inertia about the spin axis, >= 0 [kg m^2].
    diametral_inertia : float
        Diametral moment of inertia, >= 0 [kg m^2].
    """

    node: int
    mass: float
    polar_inertia: float
    diametral_inertia: float

    def __post_init__(self) -> None:
        _node_number("Disk", self.node)
        for name in ("mass", "polar_inertia", "diametral_inertia"):
            _positive("Disk", name, getattr(self, name), allow_zero=True)


@dataclass(frozen=True)
class Bearing(BearingCoefficients):
    """A linear bearing from a local node (1-based) to the ground (x, y only).

    The oil film's coefficients of
    :class:`~gearrotor.tribology.journal_bearing.BearingCoefficients` (keyword-only:
    ``kxx``, ``kyy``, ``cxx``, ``cyy`` [N/m, N s/m], direct ones >= 0, and the cross terms
    ``kxy``, ``kyx``, ``cxy``, ``cyx``, default 0) at a node:
    ``Bearing(4, kxx=1.8e8, kyy=1.74e8, cxx=2.38e5, cyy=2.34e5)``.

    Parameters
    ----------
    {node}
    """

    node: int

    def __post_init__(self) -> None:
        _node_number("Bearing", self.node)
        super().__post_init__()


@dataclass(frozen=True)
class TorsionalSupport:
    """A torsional spring and damper from the rz DOF of a local node to the ground.

    Parameters
    ----------
    {node}
    stiffness : float
        >= 0 [N m/rad].
    damping : float
        >= 0 [N m s/rad].
    """

    node: int
    stiffness: float
    damping: float = 0.0

    def __post_init__(self) -> None:
        _node_number("TorsionalSupport", self.node)
        _positive("TorsionalSupport", "stiffness", self.stiffness, allow_zero=True)
        _positive("TorsionalSupport", "damping", self.damping, allow_zero=True)


@dataclass(frozen=True, eq=False)
class RotorMatrices:
    """Assembled matrices of one rotor, DOFs 5 (node - 1) + (x, y, rx, ry, rz).

    Attributes
    ----------
    mass, stiffness, damping : numpy.ndarray
        Dense (n, n), n = 5 n_nodes [SI per DOF pair].
    shaft_mass, shaft_stiffness : numpy.ndarray
        The shaft elements' part of ``mass`` and ``stiffness`` alone (no disks,
        bearings or torsional supports), (n, n): what a proportional damping of
        the shaft, C = alpha M_shaft + beta K_shaft, multiplies [SI per DOF pair].
    gyroscopic : numpy.ndarray
        Dense (n, n) per unit spin of this rotor; the velocity term is
        (C + Omega G) q' [kg, kg m, kg m^2].
    node_positions : numpy.ndarray
        Axial position z of each node (n_nodes,) [m].
    node_masses : numpy.ndarray
        Translational mass lumped at each node: half the mass rho A L of each
        adjacent shaft element plus the disk masses on the node (n_nodes,) [kg].
        The paper's unbalance force on node n is F_n = m_n e_n Omega^2 (Eq. 11).
    element_lengths, element_outer_diameters, element_inner_diameters : numpy.ndarray
        (n_el,) [m].
    disks, bearings, torsional_supports : tuple
        The point elements as given.
    """

    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    gyroscopic: np.ndarray
    shaft_mass: np.ndarray
    shaft_stiffness: np.ndarray
    node_positions: np.ndarray
    node_masses: np.ndarray
    element_lengths: np.ndarray
    element_outer_diameters: np.ndarray
    element_inner_diameters: np.ndarray
    disks: tuple[Disk, ...] = ()
    bearings: tuple[Bearing, ...] = ()
    torsional_supports: tuple[TorsionalSupport, ...] = ()

    @property
    def element_diameters(self) -> np.ndarray:
        """Outer diameter of each element (n_el,) [m]."""
        return self.element_outer_diameters

    @property
    def n_nodes(self) -> int:
        return int(self.node_positions.size)

    @property
    def n_dofs(self) -> int:
        return DOFS_PER_NODE * self.n_nodes

    @property
    def dofmap(self) -> DofMap:
        """DOF map of this rotor alone (rotor number 1)."""
        return DofMap.for_rotors(self.n_nodes)


def scatter_element_matrices(
    element_matrices: np.ndarray, first_nodes: np.ndarray, n_nodes: int
) -> np.ndarray:
    """Add a stack of element matrices into a dense global matrix in one call.

    Parameters
    ----------
    element_matrices : numpy.ndarray
        (n_el, 5 k, 5 k) matrices of elements spanning k consecutive nodes.
    first_nodes : numpy.ndarray
        Local node (1-based) of the first node of each element, (n_el,).
    n_nodes : int
        Number of nodes of the rotor.

    Returns
    -------
    numpy.ndarray
        (5 n_nodes, 5 n_nodes).
    """
    element_matrices = np.asarray(element_matrices, dtype=float)
    size = element_matrices.shape[-1]
    dofs = DOFS_PER_NODE * (np.asarray(first_nodes)[:, None] - 1) + np.arange(size)
    global_matrix = np.zeros((DOFS_PER_NODE * n_nodes, DOFS_PER_NODE * n_nodes))
    np.add.at(global_matrix, (dofs[:, :, None], dofs[:, None, :]), element_matrices)
    return global_matrix


def _point_nodes(kind: str, items, n_nodes: int) -> np.ndarray:
    nodes = np.array([item.node for item in items], dtype=int)
    if nodes.size and nodes.max() > n_nodes:
        bad = int(nodes[np.argmax(nodes > n_nodes)])
        raise ValueError(f"{kind} node must be in 1..{n_nodes} (the rotor's nodes), got {bad}")
    return nodes


def _check_types(name: str, items, kind: type) -> tuple:
    items = tuple(items)
    for i, item in enumerate(items):
        if not isinstance(item, kind):
            raise TypeError(f"{name}[{i}] must be a {kind.__name__}, got {type(item).__name__}")
    return items


def assemble_rotor(
    sections: Sequence[ShaftSection],
    *,
    youngs_modulus: float,
    shear_modulus: float,
    density: float,
    disks: Sequence[Disk] = (),
    bearings: Sequence[Bearing] = (),
    torsional_supports: Sequence[TorsionalSupport] = (),
    shear_deformation: bool = True,
    rotary_inertia: bool = True,
    start_position: float = 0.0,
) -> RotorMatrices:
    """Assemble the mass, stiffness, damping and gyroscopic matrices of one rotor.

    Parameters
    ----------
    sections : sequence of ShaftSection
        Shaft from node 1 to the last node.
    youngs_modulus : float
        E [Pa].
    shear_modulus : float
        G [Pa].
    density : float
        rho [kg/m^3].
    disks : sequence of Disk
        Rigid disks on local nodes.
    bearings : sequence of Bearing
        Linear bearings to the ground on local nodes.
    torsional_supports : sequence of TorsionalSupport
        Torsional springs to the ground on local nodes.
    shear_deformation, rotary_inertia : bool
        Passed to :func:`~gearrotor.fe.elements.shaft_element_timoshenko`.
    {start_position}

    Returns
    -------
    RotorMatrices

    Examples
    --------
    >>> rotor = assemble_rotor(
    ...     [ShaftSection(0.4, 0.1, elements=4)],
    ...     youngs_modulus=2.06e11, shear_modulus=7.9e10, density=7850.0,
    ...     disks=[Disk(3, 15.0, 0.23, 0.12)],
    ... )
    >>> rotor.mass.shape, round(float(rotor.node_masses.sum()), 3)  # 7850 pi 0.05^2 0.4 + 15
    ((25, 25), 39.662)
    """
    mesh = mesh_sections(sections, start_position)
    disks = _check_types("disks", disks, Disk)
    bearings = _check_types("bearings", bearings, Bearing)
    torsional_supports = _check_types("torsional_supports", torsional_supports, TorsionalSupport)
    n_nodes = mesh.n_nodes

    elements = shaft_element_timoshenko(
        mesh.element_lengths,
        mesh.element_outer_diameters,
        mesh.element_inner_diameters,
        youngs_modulus,
        shear_modulus,
        density,
        shear_deformation=shear_deformation,
        rotary_inertia=rotary_inertia,
    )
    first_nodes = np.arange(1, mesh.n_elements + 1)
    mass = scatter_element_matrices(elements.mass, first_nodes, n_nodes)
    stiffness = scatter_element_matrices(elements.stiffness, first_nodes, n_nodes)
    gyroscopic = scatter_element_matrices(elements.gyroscopic, first_nodes, n_nodes)
    shaft_mass, shaft_stiffness = mass.copy(), stiffness.copy()
    damping = np.zeros_like(mass)

    element_masses = density * circular_section(
        mesh.element_outer_diameters, mesh.element_inner_diameters
    ).area * mesh.element_lengths
    node_masses = np.zeros(n_nodes)
    np.add.at(node_masses, first_nodes - 1, element_masses / 2.0)
    np.add.at(node_masses, first_nodes, element_masses / 2.0)

    if disks:
        nodes = _point_nodes("Disk", disks, n_nodes)
        disk = rigid_disk(
            [d.mass for d in disks], [d.polar_inertia for d in disks],
            [d.diametral_inertia for d in disks],
        )
        mass += scatter_element_matrices(disk.mass, nodes, n_nodes)
        gyroscopic += scatter_element_matrices(disk.gyroscopic, nodes, n_nodes)
        np.add.at(node_masses, nodes - 1, [d.mass for d in disks])

    if bearings:
        nodes = _point_nodes("Bearing", bearings, n_nodes)
        support = linear_bearing(**{name: [getattr(b, name) for b in bearings]
                                    for name in COEFFICIENT_NAMES})
        stiffness += scatter_element_matrices(support.stiffness, nodes, n_nodes)
        damping += scatter_element_matrices(support.damping, nodes, n_nodes)

    if torsional_supports:
        nodes = _point_nodes("TorsionalSupport", torsional_supports, n_nodes)
        spring = torsional_spring(
            [t.stiffness for t in torsional_supports], [t.damping for t in torsional_supports]
        )
        stiffness += scatter_element_matrices(spring.stiffness, nodes, n_nodes)
        damping += scatter_element_matrices(spring.damping, nodes, n_nodes)

    return RotorMatrices(
        **read_only_arrays(
            mass=mass, stiffness=stiffness, damping=damping, gyroscopic=gyroscopic,
            shaft_mass=shaft_mass, shaft_stiffness=shaft_stiffness,
            node_positions=mesh.node_positions, node_masses=node_masses,
            element_lengths=mesh.element_lengths,
            element_outer_diameters=mesh.element_outer_diameters,
            element_inner_diameters=mesh.element_inner_diameters,
        ),
        disks=disks,
        bearings=bearings,
        torsional_supports=torsional_supports,
    )


fill_docstrings(mesh_sections, Disk, Bearing, TorsionalSupport, assemble_rotor, **_ARGUMENTS)


def spin_ratio_external_gears(teeth_pinion: int, teeth_wheel: int) -> float:
    """Spin ratio Omega2 / Omega1 = -z1 / z2 of an external gear pair.

    Both rotors' spins are written about +z, so the wheel turns backwards.

    Examples
    --------
    >>> round(spin_ratio_external_gears(29, 129), 6)
    -0.224806
    """
    for name, value in (("teeth_pinion", teeth_pinion), ("teeth_wheel", teeth_wheel)):
        if isinstance(value, bool) or not isinstance(value, Integral) or value < 1:
            raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return -teeth_pinion / teeth_wheel


@dataclass(frozen=True, eq=False)
class CombinedRotors:
    """Block-diagonal matrices of rotor 1 followed by rotor 2 (uncoupled).

    Attributes
    ----------
    mass, stiffness, damping : numpy.ndarray
        Block-diagonal (n, n), n = n_dofs(rotor 1) + n_dofs(rotor 2).
    gyroscopic : numpy.ndarray
        Per unit spin of ROTOR 1: G = G_r1 + spin_ratio G_r2, so that the velocity
        term is (C + Omega1 G) q'.
    gyroscopic_rotor1, gyroscopic_rotor2 : numpy.ndarray
        Each rotor's gyroscopic matrix per unit of its own spin, embedded (n, n).
    spin_ratio : float
        Omega2 / Omega1 [-] (negative for an external gear pair, -z1 / z2).
    dofmap : DofMap
        Global numbering: rotor 1 nodes 1..n1, rotor 2 nodes n1+1..n1+n2.
    rotor1, rotor2 : RotorMatrices
        The rotors as assembled.
    """

    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    gyroscopic: np.ndarray
    gyroscopic_rotor1: np.ndarray
    gyroscopic_rotor2: np.ndarray
    spin_ratio: float
    dofmap: DofMap
    rotor1: RotorMatrices
    rotor2: RotorMatrices

    def rotor_slice(self, rotor: int) -> slice:
        """Global DOF slice of rotor 1 or 2 (its diagonal block is ``M[s, s]``)."""
        return self.dofmap.rotor_slice(rotor)

    @property
    def node_positions(self) -> np.ndarray:
        """Axial positions of all global nodes, rotor 1 then rotor 2 [m]."""
        return np.concatenate((self.rotor1.node_positions, self.rotor2.node_positions))

    @property
    def node_masses(self) -> np.ndarray:
        """Lumped translational node masses of all global nodes [kg]."""
        return np.concatenate((self.rotor1.node_masses, self.rotor2.node_masses))


def combine_rotors(
    rotor1: RotorMatrices, rotor2: RotorMatrices, spin_ratio: float
) -> CombinedRotors:
    """Place two rotors block-diagonally; gyroscopics per unit spin of rotor 1.

    Parameters
    ----------
    rotor1, rotor2 : RotorMatrices
        Pinion rotor (global nodes first) and wheel rotor.
    spin_ratio : float
        Omega2 / Omega1 [-]; -z1 / z2 for an external pair
        (:func:`spin_ratio_external_gears`).

    Returns
    -------
    CombinedRotors
        The rotors are not coupled here; the system layer adds gear bodies and
        the mesh element.
    """
    for name, rotor in (("rotor1", rotor1), ("rotor2", rotor2)):
        if not isinstance(rotor, RotorMatrices):
            raise TypeError(f"{name} must be RotorMatrices, got {type(rotor).__name__}")
    if isinstance(spin_ratio, bool) or not isinstance(spin_ratio, Real) or not np.isfinite(
        spin_ratio
    ):
        raise ValueError(f"spin_ratio must be a finite number (Omega2/Omega1), got {spin_ratio!r}")
    dofmap = DofMap.for_rotors(rotor1.n_nodes, rotor2.n_nodes)
    first, second = dofmap.rotor_slice(1), dofmap.rotor_slice(2)

    def block_diagonal(matrix1, matrix2):
        out = np.zeros((dofmap.n_dofs, dofmap.n_dofs))
        out[first, first] = matrix1
        out[second, second] = matrix2
        return read_only_array(out)

    zeros1, zeros2 = np.zeros_like(rotor1.gyroscopic), np.zeros_like(rotor2.gyroscopic)
    gyroscopic_rotor1 = block_diagonal(rotor1.gyroscopic, zeros2)
    gyroscopic_rotor2 = block_diagonal(zeros1, rotor2.gyroscopic)
    return CombinedRotors(
        mass=block_diagonal(rotor1.mass, rotor2.mass),
        stiffness=block_diagonal(rotor1.stiffness, rotor2.stiffness),
        damping=block_diagonal(rotor1.damping, rotor2.damping),
        gyroscopic=read_only_array(gyroscopic_rotor1 + float(spin_ratio) * gyroscopic_rotor2),
        gyroscopic_rotor1=gyroscopic_rotor1,
        gyroscopic_rotor2=gyroscopic_rotor2,
        spin_ratio=float(spin_ratio),
        dofmap=dofmap,
        rotor1=rotor1,
        rotor2=rotor2,
    )

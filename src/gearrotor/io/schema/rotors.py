"""``[material]`` and the rotors: ``[rotorN]`` with its shaft sections, disks, bearings,
proportional damping and drive."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gearrotor.tribology.journal_bearing import BearingCoefficients


@dataclass(frozen=True)
class MaterialConfig:
    """``[material]`` (also ``[rotorN.material]``, a per-rotor override).

    Attributes
    ----------
    youngs_modulus : float
        [Pa], > 0; default 206e9 (steel, paper Table 2).
    poisson_ratio : float
        [-], in (-1, 0.5); default 0.3.
    density : float
        [kg/m^3], > 0; default 7850 (steel).

    A ``[rotorN.material]`` table takes the keys it omits from ``[material]``.
    """

    youngs_modulus: float = 206e9
    poisson_ratio: float = 0.3
    density: float = 7850.0


@dataclass(frozen=True)
class SectionConfig:
    """One shaft section (an entry of ``rotorN.sections``), left to right.

    Attributes
    ----------
    length : float
        [m], > 0, required.
    diameter : float
        Outer diameter [m], > 0, required.
    inner_diameter : float
        Bore [m], 0 <= inner_diameter < diameter; default 0 (solid).
    elements : int
        Finite elements the section is split into, >= 1; default 1.
    """

    length: float
    diameter: float
    inner_diameter: float = 0.0
    elements: int = 1


@dataclass(frozen=True)
class DiskConfig:
    """A rigid disk (turbine wheel, coupling) at a node (``rotorN.disks``).

    Attributes
    ----------
    node : int
        Node on its rotor, 1..n_nodes, required.
    mass : float
        [kg], > 0, required.
    polar_inertia : float
        [kg m^2], >= 0, at most 2 x diametral_inertia (rigid body); default 0.
    diametral_inertia : float
        [kg m^2], >= 0; default 0.
    """

    node: int
    mass: float
    polar_inertia: float = 0.0
    diametral_inertia: float = 0.0


@dataclass(frozen=True, kw_only=True)
class BearingConfig(BearingCoefficients):
    """Linear bearing coefficients at a node (``rotorN.bearings``).

    Attributes
    ----------
    node : int
        Node on its rotor, 1..n_nodes, one bearing per node; required.
    kxx, kyy, cxx, cyy, kxy, kyx, cxy, cyx : float
        The oil film's coefficients,
        :class:`~gearrotor.tribology.journal_bearing.BearingCoefficients`: the direct
        stiffness [N/m] and damping [N s/m], >= 0, required; the cross-coupled ones, any
        sign, default 0.
    """

    node: int


@dataclass(frozen=True)
class ProportionalDampingConfig:
    """Rayleigh damping C = mass M + stiffness K of a rotor's shaft elements.

    Attributes: mass [1/s], >= 0, default 0; stiffness [s], >= 0, default 0.
    """

    mass: float = 0.0
    stiffness: float = 0.0


@dataclass(frozen=True)
class DriveConfig:
    """Optional torsional spring and damper from a node to ground (``[rotorN.drive]``).

    Attributes
    ----------
    node : int
        Node on its rotor, 1..n_nodes, required.
    torsional_stiffness : float
        [N m/rad], >= 0; default 0.
    torsional_damping : float
        [N m s/rad], >= 0; default 0.
    """

    node: int
    torsional_stiffness: float = 0.0
    torsional_damping: float = 0.0


@dataclass(frozen=True)
class RotorConfig:
    """``[rotor1]`` (pinion shaft) or ``[rotor2]`` (wheel shaft).

    Attributes
    ----------
    sections : tuple of SectionConfig
        Required, at least one; nodes 1..n_nodes run from the left end.
    gear_node : int or None
        Node carrying the gear (pinion on rotor 1, wheel on rotor 2), required
        with a ``[gear]`` table; None for a rotor alone (no ``[gear]``), whose
        gear, if any, is one of its disks.
    disks : tuple of DiskConfig
        Default none.
    bearings : tuple of BearingConfig
        Default none (a rotor without bearings has rigid-body modes).
    eccentricity : float or tuple of float
        Mass eccentricity [m], >= 0, one value for every node or one per node;
        default 0 (no unbalance).
    unbalance_phase : float or tuple of float
        Phase of the unbalance [rad], one value or one per node; default 0.
    proportional_damping : ProportionalDampingConfig
        Default no proportional damping.
    drive : DriveConfig or None
        Default None (no torsional connection to ground).
    material : MaterialConfig or None
        Default None: the rotor uses ``[material]``.
    """

    sections: tuple[SectionConfig, ...]
    gear_node: int | None
    disks: tuple[DiskConfig, ...] = ()
    bearings: tuple[BearingConfig, ...] = ()
    eccentricity: float | tuple[float, ...] = 0.0
    unbalance_phase: float | tuple[float, ...] = 0.0
    proportional_damping: ProportionalDampingConfig = field(
        default_factory=ProportionalDampingConfig
    )
    drive: DriveConfig | None = None
    material: MaterialConfig | None = None

    @property
    def n_elements(self) -> int:
        """Number of shaft elements."""
        return sum(s.elements for s in self.sections)

    @property
    def n_nodes(self) -> int:
        """Number of nodes, n_elements + 1."""
        return self.n_elements + 1

    def node_positions(self) -> np.ndarray:
        """Axial position of each node from the left end [m], shape (n_nodes,)."""
        lengths = [s.length / s.elements for s in self.sections for _ in range(s.elements)]
        return np.concatenate(([0.0], np.cumsum(lengths)))

    def eccentricity_per_node(self) -> np.ndarray:
        """Eccentricity at each node [m], shape (n_nodes,)."""
        return np.broadcast_to(np.asarray(self.eccentricity, dtype=float), (self.n_nodes,)).copy()

    def unbalance_phase_per_node(self) -> np.ndarray:
        """Unbalance phase at each node [rad], shape (n_nodes,)."""
        phase = np.asarray(self.unbalance_phase, dtype=float)
        return np.broadcast_to(phase, (self.n_nodes,)).copy()


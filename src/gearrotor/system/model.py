"""The assembled geared two-rotor model (paper Sect. 2.1, Eq. 1), and a rotor alone.

`build_system(config)` turns a validated configuration into a frozen
`GearRotorSystem` that hands out M, K, C, G, the DOF map, the mesh projection
vector, the friction directions, the node masses and the unbalance forcing.
The linear analyses (modes, Campbell, Bode) use it through the attributes of
the `LinearModel` protocol; the nonlinear engine uses the structural matrices
and the mesh directions.

A configuration of one rotor (no ``[gear]`` or ``[rotor2]`` table) is a shaft
checked on its own before it is coupled: `build_linear_system(config)` gives a
`RotorSystem` (the same FE assembly, no mesh) for the linear analyses, and
`build_system` refuses it with a `ConfigError` naming the missing ``[gear]``
table, so every analysis that needs the gear pair (mesh, simulate, sweeps,
maps, run-up, operating map, report) stops there, before anything is written.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.linalg import block_diag

from gearrotor.fe.assembly import Bearing, Disk, ShaftSection, TorsionalSupport, assemble_rotor
from gearrotor.fe.dofmap import DofMap
from gearrotor.gearmesh.damping import (
    equivalent_mass_gear_pair,
    gear_body_solid_disk,
    mesh_damping_ratio_method,
)
from gearrotor.gearmesh.loads import unbalance_force_amplitude
from gearrotor.gearmesh.stiffness import (
    mesh_stiffness_iso6336,
    mesh_stiffness_paper_eq6,
    stiffness_harmonics_from_contact_lines,
)
from gearrotor.geometry.involute import GearPairGeometry, gear_pair_geometry
from gearrotor.io.config import Config, GearWheelConfig, RotorConfig
from gearrotor.io.units import ConfigError
from gearrotor.system.mesh_element import MeshDirections, mesh_directions, mesh_element_matrix


@dataclass(frozen=True)
class GearBody:
    """Rigid body of one gear added at its node (the shaft under it is in the FE model).

    Attributes
    ----------
    mass : float
        Mass added at the gear node [kg].
    polar_inertia, diametral_inertia : float
        Inertias added at the gear node [kg m^2].
    full_polar_inertia : float
        Polar inertia of the whole gear (solid to the axis), used for the
        equivalent mass of the pair [kg m^2].
    shaft_radius : float
        Radius of the shaft under the gear, r0 in Eq. (20) [m].
    """

    mass: float
    polar_inertia: float
    diametral_inertia: float
    full_polar_inertia: float
    shaft_radius: float


class _DofLabels:
    """The DOF labels of the `LinearModel` protocol, read from ``self.dofmap``."""

    dofmap: DofMap

    @property
    def dof_rotor(self) -> np.ndarray:
        return self.dofmap.rotor

    @property
    def dof_node(self) -> np.ndarray:
        return self.dofmap.node

    @property
    def dof_direction(self) -> np.ndarray:
        return self.dofmap.direction

    @property
    def n_dofs(self) -> int:
        return self.dofmap.n_dofs


@dataclass(frozen=True)
class GearRotorSystem(_DofLabels):
    """The assembled linear part of the geared two-rotor system.

    Matrices are dense (n, n) with n = 5 x (number of nodes); the gyroscopic
    matrix is per unit speed of rotor 1 (rotor 2's part already carries the
    speed ratio -z1/z2).  `stiffness` and `damping` include the mean mesh
    stiffness and damping; `structural_stiffness` and `structural_damping` do
    not.
    """

    config: Config
    geometry: GearPairGeometry
    dofmap: DofMap
    mass: np.ndarray
    structural_stiffness: np.ndarray
    structural_damping: np.ndarray
    gyroscopic: np.ndarray
    directions: MeshDirections
    mean_mesh_stiffness: float
    stiffness_harmonics_cos: np.ndarray
    stiffness_harmonics_sin: np.ndarray
    equivalent_mass: float
    mean_mesh_damping: float
    node_masses: np.ndarray
    node_positions: tuple[np.ndarray, np.ndarray]
    pinion_node: int
    wheel_node: int
    bodies: tuple[GearBody, GearBody]

    # --- the LinearModel protocol -------------------------------------------------
    @cached_property
    def stiffness(self) -> np.ndarray:
        """K with the mean mesh stiffness k_m h h^T [N/m]."""
        return self.structural_stiffness + mesh_element_matrix(
            self.directions.mesh, self.mean_mesh_stiffness
        )

    @cached_property
    def damping(self) -> np.ndarray:
        """C with the mean mesh damping c_m h h^T [N s/m]."""
        return self.structural_damping + mesh_element_matrix(
            self.directions.mesh, self.mean_mesh_damping
        )

    @property
    def mesh_vector(self) -> np.ndarray:
        """h, Delta = h^T q."""
        return self.directions.mesh

    @property
    def speed_ratio(self) -> float:
        """Omega2 / Omega1 = -z1/z2 (opposite senses)."""
        z1, z2 = self.geometry.teeth
        return -z1 / z2

    @property
    def mesh_teeth_pinion(self) -> int:
        return self.geometry.teeth[0]

    def eccentricities(self) -> np.ndarray:
        """Eccentricity e_n of every node (27,) [m]."""
        return np.concatenate([self.config.rotor1.eccentricity_per_node(),
                               self.config.rotor2.eccentricity_per_node()])

    def unbalance_phases(self) -> np.ndarray:
        """Phase of the unbalance of every node (27,) [rad]."""
        return np.concatenate([self.config.rotor1.unbalance_phase_per_node(),
                               self.config.rotor2.unbalance_phase_per_node()])

    @property
    def n_nodes(self) -> tuple[int, int]:
        return (len(self.node_positions[0]), len(self.node_positions[1]))

    def unbalance_forcing(self, speed: float) -> list[tuple[float, np.ndarray]]:
        """Unbalance forces of both rotors as complex amplitudes (paper Eq. 11).

        Parameters
        ----------
        speed : float
            Speed of rotor 1 [rad/s].

        Returns
        -------
        list of (frequency, amplitude)
            One entry per rotor: the excitation frequency |Omega_i| [rad/s] and
            the complex amplitude vector F (n,) [N], the force being
            Re(F exp(i |Omega_i| t)).

        Notes
        -----
        F_n = m_n e_n Omega_i^2 at every node n, rotating with its rotor: rotor 1
        spins about +z (counter-clockwise), so F_y lags F_x by 90 deg; rotor 2
        spins the other way and F_y leads.  m_n is the translational mass lumped
        at the node (FE lumping plus disks and gear bodies).
        """
        return _unbalance_forcing(self, (speed, speed * self.speed_ratio))


def _unbalance_forcing(system, omegas: tuple[float, ...]) -> list[tuple[float, np.ndarray]]:
    """Unbalance forcing of each rotor of ``system`` at its speed ``omegas[i]`` [rad/s].

    F_n = m_n e_n Omega_i^2 (paper Eq. 11) at the nodes of rotor i, rotating with
    it: rotor 1 turns about +z (F_y = -i F_x), rotor 2 the other way (F_y = +i F_x).
    """
    forcing = []
    phase = np.exp(1j * system.unbalance_phases())
    eccentricity = system.eccentricities()
    first = 1
    for count, omega, sense in zip(system.n_nodes, omegas, (-1j, 1j), strict=False):
        nodes = np.arange(first, first + count)
        first += count
        f = unbalance_force_amplitude(
            system.node_masses[nodes - 1], eccentricity[nodes - 1], omega
        ) * phase[nodes - 1]
        amplitude = np.zeros(system.n_dofs, dtype=complex)
        amplitude[5 * (nodes - 1)] = f
        amplitude[5 * (nodes - 1) + 1] = sense * f
        forcing.append((abs(omega), amplitude))
    return forcing


def _sections(rotor: RotorConfig) -> list[ShaftSection]:
    return [
        ShaftSection(
            length=s.length,
            outer_diameter=s.diameter,
            inner_diameter=s.inner_diameter,
            elements=s.elements,
        )
        for s in rotor.sections
    ]


def _shaft_diameter_at_node(rotor: RotorConfig, node: int) -> float:
    """Largest outer diameter of the shaft elements adjacent to a local node [m]."""
    diameters = [s.diameter for s in rotor.sections for _ in range(s.elements)]
    adjacent = [diameters[i] for i in (node - 2, node - 1) if 0 <= i < len(diameters)]
    return max(adjacent)


def _gear_body(
    wheel: GearWheelConfig, rotor: RotorConfig, reference_radius: float, face_width: float,
    density: float,
) -> GearBody:
    shaft_radius = (
        wheel.shaft_radius
        if wheel.shaft_radius is not None
        else 0.5 * _shaft_diameter_at_node(rotor, rotor.gear_node)
    )
    full = gear_body_solid_disk(reference_radius, face_width, density)
    annulus = gear_body_solid_disk(reference_radius, face_width, density, bore_radius=shaft_radius)
    mass = wheel.mass if wheel.mass is not None else annulus[0]
    polar = wheel.polar_inertia if wheel.polar_inertia is not None else annulus[1]
    diametral = wheel.diametral_inertia if wheel.diametral_inertia is not None else annulus[2]
    full_polar = wheel.polar_inertia if wheel.polar_inertia is not None else full[1]
    return GearBody(float(mass), float(polar), float(diametral), float(full_polar),
                    float(shaft_radius))


def _assemble(rotor: RotorConfig, material, extra_disks: tuple[Disk, ...] = ()):
    disks = [Disk(d.node, d.mass, d.polar_inertia, d.diametral_inertia) for d in rotor.disks]
    disks.extend(extra_disks)
    bearings = [Bearing(b.node, **b.coefficients()) for b in rotor.bearings]
    supports = () if rotor.drive is None else (
        TorsionalSupport(rotor.drive.node, rotor.drive.torsional_stiffness,
                         rotor.drive.torsional_damping),)
    youngs = material.youngs_modulus
    matrices = assemble_rotor(
        _sections(rotor),
        youngs_modulus=youngs,
        shear_modulus=youngs / (2.0 * (1.0 + material.poisson_ratio)),
        density=material.density,
        disks=disks,
        bearings=bearings,
        torsional_supports=supports,
    )
    # Proportional damping of the shaft elements only (C = alpha M_shaft + beta K_shaft): the
    # bearings, the drive spring and the disks carry their own damping (docs/model.md).
    rayleigh = rotor.proportional_damping
    damping = (matrices.damping + rayleigh.mass * matrices.shaft_mass
               + rayleigh.stiffness * matrices.shaft_stiffness)
    return matrices, matrices.stiffness, damping


def require_gear_pair(config: Config) -> None:
    """Refuse a rotor alone (no ``[gear]``) where an analysis needs the gear pair.

    Raises
    ------
    ConfigError
        Key ``gear``, naming the missing table and what a rotor alone runs.
    """
    if config.gear is None or config.rotor2 is None:
        raise ConfigError(
            "the configuration is one rotor without a [gear] table (and no [rotor2]): "
            "this analysis needs the gear pair; a rotor alone runs check, modes, campbell "
            "and bode only", source=config.source, key="gear")


def build_system(config: Config) -> GearRotorSystem:
    """Assemble the geared two-rotor model from a validated configuration.

    Parameters
    ----------
    config : Config
        Loaded with `gearrotor.io.config.load_config`.

    Returns
    -------
    GearRotorSystem

    Raises
    ------
    ConfigError
        If the configuration is a rotor alone (no ``[gear]`` table): the gear
        pair is what this model is about; `build_linear_system` takes it.
    """
    require_gear_pair(config)
    gear = config.gear
    geometry = gear_pair_geometry(
        teeth=(gear.pinion.teeth, gear.wheel.teeth),
        normal_module=gear.normal_module,
        normal_pressure_angle=gear.normal_pressure_angle,
        helix_angle=gear.helix_angle,
        face_width=gear.face_width,
        profile_shift=(gear.pinion.profile_shift, gear.wheel.profile_shift),
        addendum_coefficient=(gear.pinion.addendum_coefficient, gear.wheel.addendum_coefficient),
        dedendum_coefficient=(gear.pinion.dedendum_coefficient, gear.wheel.dedendum_coefficient),
        tip_shortening=gear.tip_shortening,
    )
    density = config.material.density
    bodies = tuple(
        _gear_body(wheel, rotor, radius, gear.face_width, density)
        for wheel, rotor, radius in (
            (gear.pinion, config.rotor1, geometry.reference_radius[0]),
            (gear.wheel, config.rotor2, geometry.reference_radius[1]),
        )
    )
    assembled = []
    for rotor, body in ((config.rotor1, bodies[0]), (config.rotor2, bodies[1])):
        material = rotor.material if rotor.material is not None else config.material
        assembled.append(
            _assemble(rotor, material, (
                Disk(rotor.gear_node, body.mass, body.polar_inertia, body.diametral_inertia),))
        )
    (r1, k1, c1), (r2, k2, c2) = assembled
    n1 = r1.mass.shape[0] // 5
    n2 = r2.mass.shape[0] // 5
    dofmap = DofMap.for_rotors(n1, n2)
    speed_ratio = -geometry.teeth[0] / geometry.teeth[1]
    mass = block_diag(r1.mass, r2.mass)
    stiffness = block_diag(k1, k2)
    damping = block_diag(c1, c2)
    gyroscopic = block_diag(r1.gyroscopic, speed_ratio * r2.gyroscopic)
    pinion_node = config.rotor1.gear_node
    wheel_node = n1 + config.rotor2.gear_node
    directions = mesh_directions(
        geometry, dofmap, pinion_node=pinion_node, wheel_node=wheel_node, hand=gear.hand
    )
    if gear.stiffness_model == "iso":
        k_mean = float(mesh_stiffness_iso6336(geometry))
    else:
        k_mean = float(mesh_stiffness_paper_eq6(geometry))
    if gear.stiffness_harmonics == "contact_lines":
        rel_cos, rel_sin = stiffness_harmonics_from_contact_lines(geometry, n_harmonics=1)
        harm_cos = np.atleast_1d(rel_cos) * k_mean
        harm_sin = np.atleast_1d(rel_sin) * k_mean
    else:
        pairs = np.asarray(gear.stiffness_harmonics, dtype=float).reshape(-1, 2)
        harm_cos, harm_sin = pairs[:, 0], pairs[:, 1]
    m_e = float(
        equivalent_mass_gear_pair(
            bodies[0].full_polar_inertia,
            bodies[1].full_polar_inertia,
            geometry.base_radius[0],
            geometry.base_radius[1],
        )
    )
    c_mean = float(mesh_damping_ratio_method(k_mean, m_e, gear.damping_ratio))
    return GearRotorSystem(
        config=config,
        geometry=geometry,
        dofmap=dofmap,
        mass=mass,
        structural_stiffness=stiffness,
        structural_damping=damping,
        gyroscopic=gyroscopic,
        directions=directions,
        mean_mesh_stiffness=k_mean,
        stiffness_harmonics_cos=np.asarray(harm_cos, float),
        stiffness_harmonics_sin=np.asarray(harm_sin, float),
        equivalent_mass=m_e,
        mean_mesh_damping=c_mean,
        node_masses=np.concatenate([r1.node_masses, r2.node_masses]),
        node_positions=(np.asarray(r1.node_positions), np.asarray(r2.node_positions)),
        pinion_node=pinion_node,
        wheel_node=wheel_node,
        bodies=bodies,  # type: ignore[arg-type]
    )



@dataclass(frozen=True)
class RotorSystem(_DofLabels):
    """One rotor alone: its shaft, disks, bearings and drive, without a gear mesh.

    The linear analyses take it as they take a `GearRotorSystem` (the
    `LinearModel` protocol): matrices (n, n) with n = 5 x (number of nodes),
    the gyroscopic matrix per unit speed of the rotor.  There is no rotor 2 and
    no mesh: ``speed_ratio`` is 0 and ``mesh_teeth_pinion`` 0, so a Campbell
    diagram has the rotor's 1x line only, and the unbalance forcing has one
    entry.  A gear on the shaft is one of its disks (mass and inertias given in
    the configuration).
    """

    config: Config
    dofmap: DofMap
    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    gyroscopic: np.ndarray
    node_masses: np.ndarray
    node_positions: tuple[np.ndarray]

    #: No rotor 2: its 1x excitation line is left out of the analyses.
    speed_ratio = 0.0
    #: No gear mesh: no mesh-frequency line.
    mesh_teeth_pinion = 0

    @property
    def n_nodes(self) -> tuple[int]:
        return (len(self.node_positions[0]),)

    def eccentricities(self) -> np.ndarray:
        """Eccentricity e_n of every node (n_nodes,) [m]."""
        return np.asarray(self.config.rotor1.eccentricity_per_node(), dtype=float)

    def unbalance_phases(self) -> np.ndarray:
        """Phase of the unbalance of every node (n_nodes,) [rad]."""
        return np.asarray(self.config.rotor1.unbalance_phase_per_node(), dtype=float)

    def unbalance_forcing(self, speed: float) -> list[tuple[float, np.ndarray]]:
        """Unbalance forces of the rotor as one complex amplitude (paper Eq. 11).

        Parameters
        ----------
        speed : float
            Speed of the rotor [rad/s].

        Returns
        -------
        list of (frequency, amplitude)
            One entry: |speed| [rad/s] and F (n,) [N], the force being
            Re(F exp(i |speed| t)); as `GearRotorSystem.unbalance_forcing` for rotor 1.
        """
        return _unbalance_forcing(self, (speed,))


def build_rotor_system(config: Config) -> RotorSystem:
    """Assemble rotor 1 of a configuration alone (its disks, bearings and drive, no gear).

    Parameters
    ----------
    config : Config
        A configuration without ``[gear]`` (``config.gear`` is None).

    Returns
    -------
    RotorSystem
        The FE assembly of `build_system` for this rotor, with its proportional
        damping; nothing of a gear is added (a gear on the shaft is one of its
        disks).
    """
    if config.gear is not None:
        raise ConfigError(
            "build_rotor_system takes a rotor alone (no [gear] table); this configuration "
            "has a gear pair: use build_system", source=config.source, key="gear")
    rotor = config.rotor1
    material = rotor.material if rotor.material is not None else config.material
    matrices, stiffness, damping = _assemble(rotor, material)
    return RotorSystem(
        config=config,
        dofmap=DofMap.for_rotors(matrices.n_nodes),
        mass=np.asarray(matrices.mass),
        stiffness=np.asarray(stiffness),
        damping=np.asarray(damping),
        gyroscopic=np.asarray(matrices.gyroscopic),
        node_masses=np.asarray(matrices.node_masses),
        node_positions=(np.asarray(matrices.node_positions),),
    )


def build_linear_system(config: Config) -> GearRotorSystem | RotorSystem:
    """The model the linear analyses (check, modes, Campbell, Bode) take.

    The geared two-rotor `GearRotorSystem` of `build_system`, or a
    `RotorSystem` when the configuration is one rotor without ``[gear]``.
    """
    return build_rotor_system(config) if config.gear is None else build_system(config)

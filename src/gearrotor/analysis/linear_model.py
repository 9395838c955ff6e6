"""The interface the linear analyses take, and the DOF bookkeeping they share.

The system layer assembles the geared two-rotor model; the linear analyses
(:mod:`gearrotor.analysis.modes`, :mod:`~gearrotor.analysis.campbell`,
:mod:`~gearrotor.analysis.response`) only need the matrices and the DOF map
described by :class:`LinearModel`. :class:`LinearModelData` is a plain container
that satisfies it, for small systems built by hand (tests, examples).

Conventions (``docs/_interfaces.md``): both rotor axes are parallel to global z;
rotor 1 spins at ``+speed`` about +z, rotor 2 at ``speed_ratio * speed`` (negative:
the rotors turn in opposite senses). DOF directions are ``"x", "y", "rx", "ry",
"rz"``; slopes are ``dx/dz = ry`` and ``dy/dz = -rx``. All quantities are SI.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "DIRECTIONS",
    "EXCITATIONS",
    "LinearModel",
    "LinearModelData",
    "LateralMap",
    "SpeedPoint",
    "check_linear_model",
    "dof_index",
    "excitation_frequencies_hz",
    "lateral_map",
    "model_excitations",
    "rotor_spin_sign",
]

#: DOF direction names, in the per-node order of the FE model.
DIRECTIONS = ("x", "y", "rx", "ry", "rz")

#: Names of the excitation lines of the Campbell diagram: once per revolution of
#: rotor 1, once per revolution of rotor 2, and the mesh frequency z1 * f1.
EXCITATIONS = ("rotor1_1x", "rotor2_1x", "mesh")


@runtime_checkable
class LinearModel(Protocol):
    """Linearised geared two-rotor model, as the linear analyses consume it.

    Attributes
    ----------
    mass, stiffness, damping : ndarray, shape (n, n)
        M [kg, kg m^2], K [N/m, N m/rad] and C [N s/m, N m s/rad]; the mean mesh
        stiffness and mesh damping already included.
    gyroscopic : ndarray, shape (n, n)
        G per unit speed of rotor 1 [kg m^2]: the velocity term at rotor-1 speed
        ``Omega1`` is ``(C + Omega1 * G) q'``. Rotor 2's blocks therefore already
        carry the factor ``speed_ratio``.
    dof_rotor : ndarray of int, shape (n,)
        Rotor (1 or 2) of each DOF.
    dof_node : ndarray of int, shape (n,)
        Global node number of each DOF.
    dof_direction : ndarray of str, shape (n,)
        Direction of each DOF, one of :data:`DIRECTIONS`.
    speed_ratio : float
        Omega2 / Omega1 [-], negative for an external gear pair; 0 for a rotor
        alone (no rotor 2: its 1x line is left out, see :func:`model_excitations`).
    mesh_teeth_pinion : int
        Number of teeth z1 of the pinion on rotor 1 (mesh frequency z1 * f1);
        0 for a rotor alone (no mesh line).
    """

    mass: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    damping: NDArray[np.float64]
    gyroscopic: NDArray[np.float64]
    dof_rotor: NDArray[np.int_]
    dof_node: NDArray[np.int_]
    dof_direction: NDArray[np.str_]
    speed_ratio: float
    mesh_teeth_pinion: int

    def unbalance_forcing(self, speed: float) -> list[tuple[float, NDArray[np.complex128]]]:
        """Harmonic unbalance forcing at rotor-1 speed ``speed`` [rad/s].

        Returns one ``(frequency, F)`` entry per rotor, rotor 1 first: the
        excitation frequency [rad/s] (``|Omega_r|``, >= 0) and the complex force
        amplitude vector F, shape (n,) [N, N m]; the physical force is
        ``Re(F exp(i frequency t))``.
        """
        ...


def check_linear_model(model: LinearModel) -> int:
    """Check the shapes and labels of a :class:`LinearModel`; return its DOF count.

    Raises
    ------
    TypeError
        If an attribute is missing.
    ValueError
        If a matrix is not (n, n), a DOF label array is not (n,), a direction is
        unknown, a rotor number is not 1 or 2, or a matrix holds non-finite values.
    """
    members = (*LinearModel.__annotations__, "unbalance_forcing")
    missing = [name for name in members if not hasattr(model, name)]
    if missing:
        raise TypeError(
            f"model lacks the LinearModel attribute(s) {missing}; "
            "see gearrotor.analysis.linear_model.LinearModel for the interface"
        )
    n = np.shape(model.mass)[0] if np.ndim(model.mass) == 2 else -1
    for name in ("mass", "stiffness", "damping", "gyroscopic"):
        matrix = np.asarray(getattr(model, name))
        if matrix.shape != (n, n):
            raise ValueError(
                f"model.{name} must be a square (n, n) array matching model.mass, "
                f"got shape {matrix.shape} (mass has shape {np.shape(model.mass)})"
            )
        if not np.all(np.isfinite(matrix)):
            raise ValueError(f"model.{name} holds non-finite values (nan or inf)")
    for name in ("dof_rotor", "dof_node", "dof_direction"):
        labels = np.asarray(getattr(model, name))
        if labels.shape != (n,):
            raise ValueError(f"model.{name} must have shape ({n},), got {labels.shape}")
    unknown = sorted(set(np.asarray(model.dof_direction).tolist()) - set(DIRECTIONS))
    if unknown:
        raise ValueError(
            f"model.dof_direction holds unknown direction(s) {unknown}; allowed: {DIRECTIONS}"
        )
    rotors = sorted(set(np.asarray(model.dof_rotor).tolist()) - {1, 2})
    if rotors:
        raise ValueError(f"model.dof_rotor must hold 1 or 2, got also {rotors}")
    return n


def rotor_spin_sign(speed: float, speed_ratio: float) -> dict[int, float]:
    """Sense of spin about +z of each rotor at rotor-1 speed ``speed`` [rad/s].

    At standstill the sense of a positive rotor-1 speed is used, so that whirl
    labels at ``speed = 0`` refer to the intended running direction.

    Returns
    -------
    dict
        ``{1: s1, 2: s2}`` with ``s1 = sign(speed)`` (+1 at 0) and
        ``s2 = sign(speed_ratio) * s1`` (+1 if ``speed_ratio == 0``) [-].
    """
    s1 = -1.0 if speed < 0 else 1.0
    s2 = -s1 if speed_ratio < 0 else s1
    return {1: s1, 2: s2}


def excitation_frequencies_hz(
    speeds: NDArray[np.float64], speed_ratio: float, mesh_teeth_pinion: int
) -> NDArray[np.float64]:
    """Frequencies of the excitation lines of :data:`EXCITATIONS` [Hz].

    Parameters
    ----------
    speeds : array_like, shape (s,)
        Rotor-1 speeds Omega1 [rad/s].
    speed_ratio : float
        Omega2 / Omega1 [-].
    mesh_teeth_pinion : int
        Pinion tooth count z1 [-].

    Returns
    -------
    ndarray, shape (s, 3)
        Columns ``|Omega1|/2pi``, ``|speed_ratio Omega1|/2pi`` and
        ``z1 |Omega1|/2pi`` [Hz].

    Examples
    --------
    >>> excitation_frequencies_hz([2 * np.pi * 100.0], -29 / 129, 29).round(3).tolist()
    [[100.0, 22.481, 2900.0]]
    """
    f1 = np.abs(np.asarray(speeds, dtype=float)) / (2.0 * np.pi)
    return np.stack([f1, abs(speed_ratio) * f1, mesh_teeth_pinion * f1], axis=-1)


def model_excitations(model: LinearModel) -> tuple[str, ...]:
    """The excitation lines of :data:`EXCITATIONS` a model has.

    The 1x line of rotor 1 always; that of rotor 2 unless ``speed_ratio`` is 0
    (a rotor alone); the mesh line unless ``mesh_teeth_pinion`` is 0 (no mesh).
    A line of zero frequency at every speed excites nothing.

    Examples
    --------
    >>> class Alone:
    ...     speed_ratio, mesh_teeth_pinion = 0.0, 0
    >>> model_excitations(Alone())
    ('rotor1_1x',)
    """
    present = {
        "rotor1_1x": True,
        "rotor2_1x": float(model.speed_ratio) != 0.0,
        "mesh": int(model.mesh_teeth_pinion) > 0,
    }
    return tuple(name for name in EXCITATIONS if present[name])


def dof_index(model: LinearModel, node: int, direction: str) -> int:
    """Global index of the DOF ``direction`` at global node ``node``.

    Raises
    ------
    ValueError
        If the model has no such DOF; the message lists the node's DOFs.
    """
    nodes = np.asarray(model.dof_node)
    directions = np.asarray(model.dof_direction)
    hit = np.flatnonzero((nodes == node) & (directions == direction))
    if hit.size != 1:
        available = directions[nodes == node].tolist()
        raise ValueError(
            f"no unique DOF {direction!r} at node {node}; that node has the DOFs "
            f"{available} (allowed directions: {DIRECTIONS})"
        )
    return int(hit[0])


@dataclass(frozen=True)
class SpeedPoint:
    """A result at one rotor-1 speed (a critical speed, a peak).

    Attributes
    ----------
    speed : float
        Rotor-1 speed [rad/s].
    speed_rpm : float
        The same [rpm].
    """

    speed: float

    @property
    def speed_rpm(self) -> float:
        """Rotor-1 speed [rpm]."""
        return self.speed * 60.0 / (2.0 * math.pi)


@dataclass(frozen=True)
class LateralMap:
    """Index arrays of the nodes that carry lateral DOF pairs.

    ``x``, ``y`` index the translations of the nodes in ``node`` (those with both
    an x and a y DOF); ``rx``, ``ry`` their tilts, -1 where a node has none.
    """

    node: NDArray[np.int_]
    rotor: NDArray[np.int_]
    x: NDArray[np.int_]
    y: NDArray[np.int_]
    rx: NDArray[np.int_]
    ry: NDArray[np.int_]


def lateral_map(
    dof_node: NDArray[np.int_], dof_direction: NDArray[np.str_], dof_rotor: NDArray[np.int_]
) -> LateralMap:
    """Build the :class:`LateralMap` of a DOF map (nodes sorted by number)."""
    dof_node = np.asarray(dof_node)
    dof_direction = np.asarray(dof_direction)
    dof_rotor = np.asarray(dof_rotor)
    pairs = zip(dof_node.tolist(), dof_direction.tolist(), strict=True)
    lookup = {(int(nd), str(dr)): i for i, (nd, dr) in enumerate(pairs)}
    nodes = sorted({nd for nd, dr in lookup if (nd, "x") in lookup and (nd, "y") in lookup})
    x = np.array([lookup[(nd, "x")] for nd in nodes], dtype=int)
    return LateralMap(
        node=np.array(nodes, dtype=int),
        rotor=dof_rotor[x] if nodes else np.zeros(0, dtype=int),
        x=x,
        y=np.array([lookup[(nd, "y")] for nd in nodes], dtype=int),
        rx=np.array([lookup.get((nd, "rx"), -1) for nd in nodes], dtype=int),
        ry=np.array([lookup.get((nd, "ry"), -1) for nd in nodes], dtype=int),
    )


@dataclass(frozen=True, eq=False)
class LinearModelData:
    """A plain :class:`LinearModel` built from arrays, for hand-made systems.

    Parameters
    ----------
    mass, stiffness, damping, gyroscopic, dof_rotor, dof_node, dof_direction,
    speed_ratio, mesh_teeth_pinion
        As in :class:`LinearModel`.
    unbalance : mapping of int to complex
        Unbalance ``m e exp(i phi)`` [kg m] per global node; the node must carry x
        and y DOFs. The force turns with the rotor: at rotor speed ``Omega_r`` the
        entry is ``(|Omega_r|, F)`` with ``F_x = U Omega_r^2`` and
        ``F_y = -i sign(Omega_r) U Omega_r^2``, so that for real U
        ``Fx = U Omega_r^2 cos(|Omega_r| t)`` and
        ``Fy = sign(Omega_r) U Omega_r^2 sin(|Omega_r| t)``.

    Examples
    --------
    A 2-DOF isotropic point-mass rotor with 1 g m unbalance at 100 rad/s:

    >>> model = LinearModelData(
    ...     mass=np.eye(2), stiffness=1e4 * np.eye(2), damping=np.zeros((2, 2)),
    ...     gyroscopic=np.zeros((2, 2)), dof_rotor=np.array([1, 1]),
    ...     dof_node=np.array([1, 1]), dof_direction=np.array(["x", "y"]),
    ...     speed_ratio=-0.5, mesh_teeth_pinion=20, unbalance={1: 1e-3})
    >>> [(w, F.round(6).tolist()) for w, F in model.unbalance_forcing(100.0)]
    [(100.0, [(10+0j), -10j]), (50.0, [0j, 0j])]
    """

    mass: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    damping: NDArray[np.float64]
    gyroscopic: NDArray[np.float64]
    dof_rotor: NDArray[np.int_]
    dof_node: NDArray[np.int_]
    dof_direction: NDArray[np.str_]
    speed_ratio: float
    mesh_teeth_pinion: int
    unbalance: Mapping[int, complex] = field(default_factory=dict)

    def unbalance_forcing(self, speed: float) -> list[tuple[float, NDArray[np.complex128]]]:
        """Per-rotor unbalance forcing at rotor-1 speed ``speed`` [rad/s]; see the class."""
        n = len(self.dof_node)
        out: list[tuple[float, NDArray[np.complex128]]] = []
        for rotor, omega in ((1, speed), (2, self.speed_ratio * speed)):
            force = np.zeros(n, dtype=complex)
            for node, me in self.unbalance.items():
                ix = dof_index(self, node, "x")
                if self.dof_rotor[ix] != rotor:
                    continue
                iy = dof_index(self, node, "y")
                force[ix] += me * omega**2
                force[iy] += -1j * np.sign(omega) * me * omega**2
            out.append((abs(float(omega)), force))
        return out


def _as_speeds(speeds: float | Sequence[float] | NDArray[np.float64]) -> NDArray[np.float64]:
    """Validate a 1-D array of finite rotor-1 speeds [rad/s]."""
    values = np.atleast_1d(np.asarray(speeds, dtype=float))
    if values.ndim != 1 or values.size == 0:
        raise ValueError(f"speeds must be a non-empty 1-D array [rad/s], got shape {values.shape}")
    if not np.all(np.isfinite(values)):
        raise ValueError("speeds must be finite [rad/s], got nan or inf")
    return values

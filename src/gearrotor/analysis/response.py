"""Steady-state unbalance response of the linear model (Bode diagrams).

Each rotor's unbalance excites at its own speed: rotor 1 at |Omega1|, rotor 2
at |Omega2| = |speed_ratio Omega1|. The response to each is the harmonic
solution of

    (K - w^2 M + i w (C + Omega1 G)) X = F,

with the excitation frequency w of that rotor and the gyroscopic matrix at the
running speed Omega1; the physical response is ``Re(X exp(i w t))``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from gearrotor.analysis.linear_model import (
    LinearModel,
    SpeedPoint,
    _as_speeds,
    check_linear_model,
    lateral_map,
)
from gearrotor.analysis.modes import major_semi_axis
from gearrotor.io.speeds import with_rpm_coordinates

__all__ = ["Peak", "peak", "unbalance_response"]


@dataclass(frozen=True)
class Peak(SpeedPoint):
    """Largest amplitude of a response curve on its speed grid, at the
    :class:`~gearrotor.analysis.linear_model.SpeedPoint` ``speed`` of the maximum.

    Attributes
    ----------
    amplitude : float
        The maximum [m, or rad for a rotation DOF].
    variable : str
        Dataset variable the maximum was taken of.
    """

    amplitude: float
    variable: str


def unbalance_response(
    model: LinearModel,
    speeds: Sequence[float] | NDArray[np.float64],
    *,
    dofs: Sequence[int] | NDArray[np.int_] | None = None,
) -> xr.Dataset:
    """Unbalance response of selected DOFs and of all lateral nodes versus speed.

    Parameters
    ----------
    model : LinearModel
        The linearised model; ``model.unbalance_forcing(speed)`` gives one
        ``(frequency, F)`` entry per rotor, rotor 1 first.
    speeds : array_like, shape (s,)
        Rotor-1 speeds [rad/s].
    dofs : sequence of int, optional
        Global DOF indices to report (see
        :func:`~gearrotor.analysis.linear_model.dof_index`); all DOFs by default.

    Returns
    -------
    xarray.Dataset
        Coordinates ``speed`` [rad/s], ``excitation`` ("rotor1_1x", "rotor2_1x"),
        ``dof`` (global index, with ``dof_node``, ``dof_direction``,
        ``dof_rotor``, ``dof_unit``) and ``node`` (nodes with x and y DOFs, with
        ``node_rotor``). Variables:

        - ``excitation_frequency`` (speed, excitation) [rad/s];
        - ``response`` (speed, excitation, dof): complex amplitude X [m or rad];
        - ``amplitude`` = |X| and ``phase`` = arg X, unwrapped along speed
          (speed, excitation, dof) [m or rad], [rad]: ``x(t) = |X| cos(w t + phase)``;
        - ``total_amplitude`` (speed, dof): sum of the amplitudes of the
          excitations [m or rad];
        - ``lateral_amplitude`` (speed, excitation, node): major semi-axis of the
          x-y orbit [m], and ``lateral_phase``: phase of the node's x motion [rad];
        - ``lateral_amplitude_total`` (speed, node): sum over excitations [m].

    Notes
    -----
    The two excitations have different frequencies, so the response is not one
    harmonic. Its peak over time is bounded by the sum of the harmonics'
    amplitudes and approaches it over long times (the phases of the two
    harmonics drift through all relative values unless the frequency ratio is a
    ratio of small integers); ``total_amplitude`` and
    ``lateral_amplitude_total`` are that estimate (for the orbit, the sum of the
    major semi-axes).
    """
    n = check_linear_model(model)
    speeds = _as_speeds(speeds)
    dofs = np.arange(n) if dofs is None else np.asarray(dofs, dtype=int).ravel()
    if dofs.size == 0 or dofs.min() < 0 or dofs.max() >= n:
        raise ValueError(f"dofs must be global DOF indices in [0, {n - 1}], got {dofs.tolist()}")
    mass = np.asarray(model.mass, dtype=float)
    stiffness = np.asarray(model.stiffness, dtype=float)
    damping = np.asarray(model.damping, dtype=float)
    gyroscopic = np.asarray(model.gyroscopic, dtype=float)
    lat = lateral_map(model.dof_node, model.dof_direction, model.dof_rotor)

    n_exc = None
    frequency_rows = []
    x_rows = []
    for speed in speeds:
        forcing = model.unbalance_forcing(float(speed))
        if n_exc is None:
            n_exc = len(forcing)
            if n_exc == 0:
                raise ValueError("model.unbalance_forcing returned no excitation")
        elif len(forcing) != n_exc:
            raise ValueError(
                f"model.unbalance_forcing returned {len(forcing)} excitations at speed "
                f"{speed} rad/s but {n_exc} at {speeds[0]} rad/s; it must return one per rotor"
            )
        omega = np.array([float(w) for w, _ in forcing])
        force = np.stack([np.asarray(f, dtype=complex).reshape(n) for _, f in forcing])
        velocity_term = damping + speed * gyroscopic
        dynamic = (
            stiffness[None]
            - omega[:, None, None] ** 2 * mass[None]
            + 1j * omega[:, None, None] * velocity_term[None]
        )
        x_rows.append(np.linalg.solve(dynamic, force[..., None])[..., 0])
        frequency_rows.append(omega)
    response_all = np.stack(x_rows)  # (speed, excitation, n)
    excitation = [f"rotor{i + 1}_1x" for i in range(n_exc)]

    response = response_all[:, :, dofs]
    amplitude = np.abs(response)
    phase = np.unwrap(np.angle(response), axis=0)
    lateral = major_semi_axis(response_all[:, :, lat.x], response_all[:, :, lat.y])
    lateral_phase = np.unwrap(np.angle(response_all[:, :, lat.x]), axis=0)
    direction = np.asarray(model.dof_direction)[dofs]
    dof_unit = np.where(np.isin(direction, ("x", "y")), "m", "rad")
    mixed_units = "m (translations) or rad (rotations), see dof_unit"
    return with_rpm_coordinates(xr.Dataset(
        {
            "excitation_frequency": (
                ("speed", "excitation"),
                np.stack(frequency_rows),
                {"units": "rad/s"},
            ),
            "response": (("speed", "excitation", "dof"), response, {"units": mixed_units}),
            "amplitude": (("speed", "excitation", "dof"), amplitude, {"units": mixed_units}),
            "phase": (("speed", "excitation", "dof"), phase, {"units": "rad"}),
            "total_amplitude": (("speed", "dof"), amplitude.sum(axis=1), {"units": mixed_units}),
            "lateral_amplitude": (("speed", "excitation", "node"), lateral, {"units": "m"}),
            "lateral_phase": (("speed", "excitation", "node"), lateral_phase, {"units": "rad"}),
            "lateral_amplitude_total": (("speed", "node"), lateral.sum(axis=1), {"units": "m"}),
        },
        coords={
            "speed": ("speed", speeds, {"units": "rad/s", "long_name": "rotor 1 speed"}),
            "excitation": excitation,
            "dof": dofs,
            "dof_node": ("dof", np.asarray(model.dof_node)[dofs]),
            "dof_direction": ("dof", direction),
            "dof_rotor": ("dof", np.asarray(model.dof_rotor)[dofs]),
            "dof_unit": ("dof", dof_unit),
            "node": lat.node,
            "node_rotor": ("node", lat.rotor),
        },
        attrs={"speed_ratio": float(model.speed_ratio)},
    ))


def peak(
    response: xr.Dataset,
    node: int | None = None,
    *,
    dof: int | None = None,
    excitation: str | None = None,
) -> Peak:
    """Speed and amplitude of the largest response of a node or a DOF.

    Parameters
    ----------
    response : xarray.Dataset
        Result of :func:`unbalance_response`.
    node : int, optional
        Global node: its orbit major semi-axis (``lateral_amplitude``).
    dof : int, optional
        Global DOF index instead of ``node``: its ``amplitude``.
    excitation : str, optional
        One excitation (e.g. "rotor1_1x"); by default the sum over excitations
        (``lateral_amplitude_total`` / ``total_amplitude``).

    Returns
    -------
    Peak
        The maximum on the speed grid (no interpolation: refine the grid near
        the peak for more accuracy).
    """
    if (node is None) == (dof is None):
        raise ValueError(f"give exactly one of node or dof, got node={node}, dof={dof}")
    if node is not None:
        if node not in response["node"].values:
            raise ValueError(
                f"node {node} has no lateral response; nodes: {response['node'].values.tolist()}"
            )
        name = "lateral_amplitude" if excitation else "lateral_amplitude_total"
        curve = response[name].sel(node=node)
    else:
        if dof not in response["dof"].values:
            raise ValueError(
                f"dof {dof} was not selected; selected dofs: {response['dof'].values.tolist()}"
            )
        name = "amplitude" if excitation else "total_amplitude"
        curve = response[name].sel(dof=dof)
    if excitation:
        valid = response["excitation"].values.tolist()
        if excitation not in valid:
            raise ValueError(f"unknown excitation {excitation!r}; choose from {valid}")
        curve = curve.sel(excitation=excitation)
    index = int(np.nanargmax(curve.values))
    return Peak(
        speed=float(response["speed"].values[index]),
        amplitude=float(curve.values[index]),
        variable=name if not excitation else f"{name}[{excitation}]",
    )

"""Campbell diagram with MAC mode tracking, and critical speeds.

:func:`campbell` computes the complex modes over a speed range and follows each
mode by the similarity of its shape (MAC), not by the order of its frequency,
so a mode line keeps its identity where it crosses another.
:func:`critical_speeds` intersects the mode lines with the excitation lines
(1x rotor 1, 1x rotor 2, mesh frequency).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

from gearrotor.analysis.linear_model import (
    EXCITATIONS,
    LinearModel,
    SpeedPoint,
    _as_speeds,
    check_linear_model,
    excitation_frequencies_hz,
    model_excitations,
)
from gearrotor.analysis.modes import CRITICAL_DAMPING_LIMIT, complex_modes, mac_matrix
from gearrotor.io.speeds import with_rpm_coordinates

__all__ = ["CriticalSpeed", "campbell", "critical_speeds", "first_critical_speed"]

#: Weight of the relative frequency change in the tracking cost (tie-breaker only).
FREQUENCY_TIE_BREAK = 1e-3


@dataclass(frozen=True)
class CriticalSpeed(SpeedPoint):
    """A crossing of a mode line with an excitation line of the Campbell diagram.

    Its ``speed`` (:class:`~gearrotor.analysis.linear_model.SpeedPoint`) is that of the
    crossing.

    Attributes
    ----------
    frequency_hz : float
        Frequency of the crossing [Hz].
    excitation : str
        One of :data:`~gearrotor.analysis.linear_model.EXCITATIONS`.
    mode : int
        Index of the tracked mode (``mode`` coordinate of the Campbell dataset).
    whirl : str
        Whirl label of the mode at the sample nearest to the crossing.
    dominant_rotor : int
        Rotor carrying most of the mode's kinetic energy there.
    damping_ratio : float
        Damping ratio of the mode, interpolated to the crossing [-].
    """

    frequency_hz: float
    excitation: str
    mode: int
    whirl: str
    dominant_rotor: int
    damping_ratio: float


def campbell(
    model: LinearModel,
    speeds: Sequence[float] | NDArray[np.float64],
    *,
    n_modes: int = 10,
    rigid_body_tolerance: float | None = None,
    planar_tolerance: float = 1e-2,
    torsional_threshold: float = 0.5,
    progress: Callable[[int, int], None] | None = None,
) -> xr.Dataset:
    """Campbell diagram: damped natural frequencies versus rotor-1 speed.

    Parameters
    ----------
    model : LinearModel
        The linearised model.
    speeds : array_like, shape (s,)
        Rotor-1 speeds [rad/s], in the order the modes are followed (normally
        increasing, from 0); steps small enough that mode shapes change little.
    n_modes : int
        Number of modes followed: the lowest ``n_modes`` at ``speeds[0]``.
    rigid_body_tolerance, planar_tolerance, torsional_threshold
        Passed to :func:`~gearrotor.analysis.modes.complex_modes`.
    progress : callable, optional
        Called as ``progress(done, total)`` after each speed (a progress bar).

    Returns
    -------
    xarray.Dataset
        Dims ``(speed, mode)``; coordinates ``speed`` [rad/s] and ``speed_rpm`` [rpm]
        on it, ``mode`` (order at
        ``speeds[0]``), ``excitation``. Variables ``frequency_hz`` [Hz],
        ``damping_ratio`` [1], ``whirl`` (str), ``whirl_ellipticity`` [1],
        ``torsional_fraction`` [1], ``dominant_rotor`` (int), ``rotor1_fraction``
        [1], ``mac`` [1] (MAC of each mode with its shape at the previous speed)
        and ``excitation_hz`` (speed, excitation) [Hz], the excitation lines the
        model has (:func:`~gearrotor.analysis.linear_model.model_excitations`:
        all three for a gear pair, the 1x line alone for a rotor alone).
        Attributes ``speed_ratio`` and ``mesh_teeth_pinion``. A mode without a
        match at a speed (it became overdamped) is nan there, whirl "".

    Notes
    -----
    Tracking: the modes at ``speeds[0]`` define the lines. At each next speed all
    underdamped modes are computed and assigned one-to-one to the lines by
    :func:`scipy.optimize.linear_sum_assignment` minimising
    ``1 - MAC(phi_line, phi_candidate) + 1e-3 |df| / f_max``, where the MAC is
    taken with the shape the line had at the previous speed and the small
    frequency term only breaks ties (degenerate pairs). The line then takes the
    candidate's shape as its new reference. A crossing of two frequencies is
    followed correctly when their shapes differ (MAC well below 1) and the
    speed step is small enough for each shape to change little; check ``mac``
    (values near 1 mean a confident match). Coupled modes that veer (an avoided
    crossing, e.g. a forward mode of rotor 1 and a backward mode of rotor 2
    coupled by the mesh) exchange their shapes within a narrow speed band:
    there a line follows the continuous frequency branch (steps finer than
    the band) or jumps with the shape (coarser steps), its whirl label or
    dominant rotor may change, and ``mac`` dips.
    """
    check_linear_model(model)
    speeds = _as_speeds(speeds)
    if n_modes < 1:
        raise ValueError(f"n_modes must be a positive int, got {n_modes}")
    options = {
        "rigid_body_tolerance": rigid_body_tolerance,
        "planar_tolerance": planar_tolerance,
        "torsional_threshold": torsional_threshold,
    }
    first = complex_modes(model, speeds[0], **options)
    k = min(n_modes, first.eigenvalue.size)
    if k == 0:
        raise ValueError(
            f"the model has no underdamped mode at speed {speeds[0]} rad/s to follow "
            "(all roots are rigid-body or overdamped); check the matrices"
        )
    s = speeds.size
    fields = (
        "frequency_hz",
        "damping_ratio",
        "whirl_ellipticity",
        "torsional_fraction",
        "rotor1_fraction",
    )
    values = {name: np.full((s, k), np.nan) for name in fields}
    whirl = np.full((s, k), "", dtype="<U9")
    dominant = np.zeros((s, k), dtype=int)
    mac = np.full((s, k), np.nan)

    def store(i: int, rows: NDArray[np.int_], cols: NDArray[np.int_], modes) -> None:
        for name in fields:
            values[name][i, rows] = getattr(modes, name)[cols]
        whirl[i, rows] = modes.whirl[cols]
        dominant[i, rows] = modes.dominant_rotor[cols]

    lines = np.arange(k)
    store(0, lines, lines, first)
    mac[0] = 1.0
    reference = first.mode_shape[:, :k].copy()
    last_frequency = first.frequency_hz[:k].copy()
    for i in range(1, s):
        if progress is not None:
            progress(i, s)
        modes = complex_modes(model, speeds[i], **options)
        if modes.eigenvalue.size == 0:
            continue
        similarity = mac_matrix(reference, modes.mode_shape)
        f_scale = max(float(np.max(last_frequency)), float(np.max(modes.frequency_hz)), 1e-300)
        cost = (1.0 - similarity) + FREQUENCY_TIE_BREAK * np.abs(
            last_frequency[:, None] - modes.frequency_hz[None, :]
        ) / f_scale
        rows, cols = linear_sum_assignment(cost)
        store(i, rows, cols, modes)
        mac[i, rows] = similarity[rows, cols]
        reference[:, rows] = modes.mode_shape[:, cols]
        last_frequency[rows] = modes.frequency_hz[cols]
    if progress is not None:
        progress(s, s)

    units = {
        "frequency_hz": "Hz",
        "damping_ratio": "1",
        "whirl_ellipticity": "1",
        "torsional_fraction": "1",
        "rotor1_fraction": "1",
    }
    data = {name: (("speed", "mode"), values[name], {"units": units[name]}) for name in fields}
    data["whirl"] = (("speed", "mode"), whirl)
    data["dominant_rotor"] = (("speed", "mode"), dominant)
    data["mac"] = (("speed", "mode"), mac, {"units": "1"})
    excitations = model_excitations(model)
    columns = [EXCITATIONS.index(name) for name in excitations]
    data["excitation_hz"] = (
        ("speed", "excitation"),
        excitation_frequencies_hz(speeds, model.speed_ratio, model.mesh_teeth_pinion)[:, columns],
        {"units": "Hz"},
    )
    return with_rpm_coordinates(xr.Dataset(
        data,
        coords={
            "speed": ("speed", speeds, {"units": "rad/s", "long_name": "rotor 1 speed"}),
            "mode": lines,
            "excitation": list(excitations),
        },
        attrs={
            "speed_ratio": float(model.speed_ratio),
            "mesh_teeth_pinion": int(model.mesh_teeth_pinion),
            "tracking": "MAC with the previous speed, linear_sum_assignment",
            "critical_damping_limit": CRITICAL_DAMPING_LIMIT,
        },
    ))


def critical_speeds(
    campbell_ds: xr.Dataset,
    model: LinearModel | None = None,
    *,
    excitations: Sequence[str] | None = None,
) -> list[CriticalSpeed]:
    """Crossings of the Campbell mode lines with excitation lines.

    Parameters
    ----------
    campbell_ds : xarray.Dataset
        Result of :func:`campbell`.
    model : LinearModel, optional
        If given, the excitation lines are computed from its ``speed_ratio`` and
        ``mesh_teeth_pinion``; otherwise the ``excitation_hz`` of the dataset.
    excitations : sequence of str, optional
        Any of ``"rotor1_1x"`` (f = f1), ``"rotor2_1x"`` (f = |Omega2|/2 pi),
        ``"mesh"`` (f = z1 f1) that the dataset has; default: all it has
        (a rotor alone has ``"rotor1_1x"`` only).

    Returns
    -------
    list of CriticalSpeed
        Sorted by speed, then frequency.

    Notes
    -----
    A crossing is a sign change of ``f_mode - f_excitation`` between two
    consecutive speeds (or an exact zero at a sample), placed by linear
    interpolation of that difference. The error is second order in the speed
    step (curvature of the mode line times step^2 / 8).
    """
    available = [str(name) for name in campbell_ds["excitation"].values]
    excitations = available if excitations is None else list(excitations)
    unknown = [name for name in excitations if name not in EXCITATIONS]
    if unknown:
        raise ValueError(f"unknown excitation(s) {unknown}; choose from {EXCITATIONS}")
    absent = [name for name in excitations if name not in available]
    if absent:
        raise ValueError(f"the Campbell dataset has no excitation line {absent}; it has "
                         f"{available}")
    speeds = campbell_ds["speed"].values
    if model is None:
        lines = campbell_ds["excitation_hz"].sel(excitation=available).values
    else:
        lines = excitation_frequencies_hz(
            speeds, model.speed_ratio, model.mesh_teeth_pinion
        )[:, [EXCITATIONS.index(name) for name in available]]
    frequency = campbell_ds["frequency_hz"].values
    zeta = campbell_ds["damping_ratio"].values
    whirl = campbell_ds["whirl"].values
    dominant = campbell_ds["dominant_rotor"].values
    modes = campbell_ds["mode"].values

    found: list[CriticalSpeed] = []
    for name in excitations:
        line = lines[:, available.index(name)]
        diff = frequency - line[:, None]
        for col, mode in enumerate(modes):
            d = diff[:, col]
            ok = np.isfinite(d[:-1]) & np.isfinite(d[1:])
            exact = np.flatnonzero(np.isfinite(d) & (d == 0.0))
            change = np.flatnonzero(ok & (d[:-1] * d[1:] < 0.0))
            for i, t in [(i, 0.0) for i in exact] + [(i, d[i] / (d[i] - d[i + 1])) for i in change]:
                j = min(i + 1, speeds.size - 1)
                near = i if t < 0.5 else j
                if zeta[near, col] >= CRITICAL_DAMPING_LIMIT:  # not a vibration mode there
                    continue
                found.append(
                    CriticalSpeed(
                        speed=float(speeds[i] + t * (speeds[j] - speeds[i])),
                        frequency_hz=float(line[i] + t * (line[j] - line[i])),
                        excitation=name,
                        mode=int(mode),
                        whirl=str(whirl[near, col]),
                        dominant_rotor=int(dominant[near, col]),
                        damping_ratio=float(zeta[i, col] + t * (zeta[j, col] - zeta[i, col])),
                    )
                )
    return sorted(found, key=lambda c: (abs(c.speed), c.frequency_hz))


def first_critical_speed(
    campbell_ds: xr.Dataset,
    model: LinearModel | None = None,
    *,
    dominant_rotor: int | None = 1,
) -> CriticalSpeed:
    """Lowest crossing of a forward-whirl (lateral) mode with the 1x line of rotor 1.

    Parameters
    ----------
    campbell_ds, model
        As in :func:`critical_speeds`.
    dominant_rotor : {1, 2} or None
        Only modes dominated by this rotor; default 1 (see Notes); None: any.

    Notes
    -----
    "Forward" is relative to the spin of the mode's own rotor. Rotor-1
    unbalance turns counter-clockwise, so in an isotropic system it drives the
    forward modes of rotor 1 (and backward modes of rotor 2), not the forward
    modes of rotor 2, which turn clockwise: hence the default
    ``dominant_rotor=1``. A heavy, slow rotor 2 can have such a forward mode
    crossing the 1x line of rotor 1 well below rotor 1's own critical speed.

    Raises
    ------
    ValueError
        If no forward mode crosses the 1x line of rotor 1 in the speed range.
    """
    candidates = [
        c
        for c in critical_speeds(campbell_ds, model, excitations=("rotor1_1x",))
        if c.whirl == "forward" and (dominant_rotor is None or c.dominant_rotor == dominant_rotor)
    ]
    if not candidates:
        speeds = campbell_ds["speed"].values * 60.0 / (2.0 * np.pi)
        raise ValueError(
            "no forward-whirl mode"
            + ("" if dominant_rotor is None else f" of rotor {dominant_rotor}")
            + f" crosses the 1x line of rotor 1 between {speeds.min():.6g} and "
            f"{speeds.max():.6g} rpm; extend the speed range or raise n_modes of campbell()"
        )
    return candidates[0]

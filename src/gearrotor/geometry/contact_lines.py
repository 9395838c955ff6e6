"""Contact lines of a helical gear pair in the plane of action (Kar & Mohanty 2007).

Coordinates in the plane of action (MODEL.md Sect. 8): x in [0, g_alpha] along the path of
contact, x = 0 at A (start of contact, on the wheel tip circle) and x = g_alpha at E (pinion
tip); y in [0, b] across the face width.  The contact lines are the straight lines

    x = xi_k + y tan(beta_b),   xi_k = xi_0 + k p_bt,   xi_0 = phase * p_bt,

where ``phase`` in [0, 1) is the fraction of a mesh period elapsed (omega_m t = 2 pi phase,
xi_0 = (Omega_1 r_b1 t) mod p_bt).  Sign/direction convention: as the phase grows every line
moves towards +x, i.e. from A (pinion root) to E (pinion tip), the pinion driving; at phase 0
one line has its y = 0 end exactly at A.  Lines are clipped to the rectangle
[0, g_alpha] x [0, b]; the true length of a clipped line is Delta y / cos(beta_b).  The helix
hand only mirrors the picture in y and does not change any length.

Arrays have the shape ``mesh_phase.shape + (n_lines,)`` with a fixed ``n_lines`` so that they
pack into flat arrays for a compiled kernel; absent lines have length 0 and x_start = x_end =
0.  Along a line x is linear in arc length, so the integral of any f(x) over a line is
``length / (x_end - x_start) * integral(f, x_start, x_end)`` (or ``length * f(x_start)`` for
spur gears, where x_start = x_end).

References
----------
.. [1] Kar, C., Mohanty, A. R., "Determination of time-varying contact length, friction force,
   torque and forces at the bearings in a helical gear system", Mech. Mach. Theory 42,
   482-496, 2007.
.. [2] Wang et al., Mech. Sci. 12, 677-688, 2021, Eq. (16).
.. [3] gearrotor model reference, MODEL.md, Sect. 8.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from gearrotor.docstrings import fill_docstrings
from gearrotor.geometry.involute import positive_float

__all__ = [
    "ContactLines",
    "contact_line_length",
    "contact_line_segments",
    "contact_lines_for_pair",
    "contact_line_length_for_pair",
    "default_line_count",
    "split_at_pitch_line",
]


class ContactLines(NamedTuple):
    """Clipped contact lines at one or more mesh phases.

    Attributes
    ----------
    x_start : ndarray
        Path coordinate of the y-lower end of each clipped line, shape phase.shape + (n,) [m].
    x_end : ndarray
        Path coordinate of the y-upper end (x_end >= x_start) [m].
    length : ndarray
        True length of each clipped line, Delta y / cos(beta_b); 0 for absent lines [m].
    """

    x_start: np.ndarray
    x_end: np.ndarray
    length: np.ndarray


# The arguments of the functions of one pair's contact lines (filled in by fill_docstrings
# below the last of them).
_MESH_PHASE = """\
mesh_phase : float or array_like
    Fraction of a mesh period [-]; any real, reduced modulo 1 (so everything is periodic
    with period 1).
"""
_PAIR = """\
path_length : float
    Length of the path of contact g_alpha [m].
face_width : float
    Face width b [m].
base_helix_angle : float
    Base helix angle beta_b, 0 for spur gears [rad].
base_pitch : float
    Transverse base pitch p_bt [m].
"""


def _check_parameters(path_length, face_width, base_helix_angle, base_pitch):
    g = positive_float("path_length", path_length, "m")
    b = positive_float("face_width", face_width, "m")
    beta_b = float(base_helix_angle)
    p = positive_float("base_pitch", base_pitch, "m")
    if not (0.0 <= beta_b < 0.5 * math.pi):
        raise ValueError(f"base_helix_angle must be in [0, pi/2) rad, got {base_helix_angle!r}")
    return g, b, beta_b, p


def default_line_count(*, path_length, face_width, base_helix_angle, base_pitch) -> int:
    """Fixed number of line slots, ceil(eps_alpha + eps_beta) + 1.

    Parameters
    ----------
    {pair}

    Returns
    -------
    int
        Number of slots [-]; never fewer than the lines that can touch the rectangle.

    Notes
    -----
    With eps_beta = b tan(beta_b)/p_bt, a line touches the rectangle when its y = 0 end xi lies
    in [-b tan(beta_b), g_alpha], an interval of (eps_alpha + eps_beta) pitches, so at most
    floor(eps_alpha + eps_beta) + 1 lines are present at any instant.

    Examples
    --------
    >>> default_line_count(path_length=20.645e-3, face_width=0.13,
    ...     base_helix_angle=0.212992, base_pitch=13.5917e-3)
    5
    """
    g, b, beta_b, p = _check_parameters(path_length, face_width, base_helix_angle, base_pitch)
    return math.ceil((g + b * math.tan(beta_b)) / p) + 1


def contact_line_segments(
    mesh_phase, *, path_length, face_width, base_helix_angle, base_pitch, max_lines=None
) -> ContactLines:
    """Contact lines clipped to the zone of action, at the given mesh phases.

    Parameters
    ----------
    {mesh_phase}
    {pair}
    max_lines : int, optional
        Number of line slots; default ``ceil(eps_alpha + eps_beta) + 1``.  Must be at least
        ``floor(eps_alpha + eps_beta) + 1``, the most lines that can be present.

    Returns
    -------
    ContactLines
        ``x_start``, ``x_end``, ``length`` with shape mesh_phase.shape + (n_lines,) [m].
        Slot j holds line k = k_0 + j, with k_0 the lowest line whose upper end has entered
        the zone (xi_k + b tan(beta_b) >= 0), so slots are ordered by increasing x.

    Notes
    -----
    Kar & Mohanty (2007); MODEL.md Sect. 8.  Clipping of x = xi + y tan(beta_b) (beta_b > 0):
    y_lo = clip(-xi/tan(beta_b), 0, b), y_hi = clip((g_alpha - xi)/tan(beta_b), 0, b),
    length = max(y_hi - y_lo, 0)/cos(beta_b).  For spur gears (beta_b = 0) a line is present
    when 0 <= xi < g_alpha (half-open, so a line leaving at E and the next one entering at A
    are not counted twice) and has length b.

    Examples
    --------
    The paper's pair at phase 0 (L ranges over [199.74, 204.2] mm in a mesh period):

    >>> lines = contact_line_segments(0.0, path_length=20.6448e-3, face_width=0.13,
    ...     base_helix_angle=0.2129917, base_pitch=13.59172e-3)
    >>> bool(199.7 < lines.length.sum() * 1e3 < 204.3)
    True
    """
    g, b, beta_b, p = _check_parameters(path_length, face_width, base_helix_angle, base_pitch)
    tan_b = math.tan(beta_b)
    width_x = b * tan_b
    needed = math.floor((g + width_x) / p) + 1
    n_lines = default_line_count(
        path_length=g, face_width=b, base_helix_angle=beta_b, base_pitch=p
    )
    if max_lines is not None:
        if int(max_lines) != max_lines or max_lines < needed:
            raise ValueError(
                f"max_lines must be an integer >= {needed} (floor(eps_alpha + eps_beta) + 1) "
                f"for this pair, got {max_lines!r}"
            )
        n_lines = int(max_lines)

    phase = np.mod(np.asarray(mesh_phase, dtype=float), 1.0)
    xi0 = phase * p
    k0 = np.ceil(-(xi0 + width_x) / p)
    xi = (xi0 + k0 * p)[..., None] + p * np.arange(n_lines)

    if tan_b > 0.0:
        with np.errstate(over="ignore"):  # near-spur: +-inf clips to the face edges
            y_lo = np.clip(-xi / tan_b, 0.0, b)
            y_hi = np.clip((g - xi) / tan_b, 0.0, b)
        dy = np.maximum(y_hi - y_lo, 0.0)
        present = dy > 0.0
        x_start = np.where(present, np.clip(xi + y_lo * tan_b, 0.0, g), 0.0)
        x_end = np.where(present, np.clip(xi + y_hi * tan_b, 0.0, g), 0.0)
        x_end = np.maximum(x_end, x_start)
    else:
        present = (xi >= 0.0) & (xi < g)
        dy = np.where(present, b, 0.0)
        x_start = np.where(present, xi, 0.0)
        x_end = x_start
    return ContactLines(x_start=x_start, x_end=x_end, length=dy / math.cos(beta_b))


def split_at_pitch_line(lines: ContactLines, pitch_position):
    """Split each clipped contact line at the pitch line x = x_P.

    Parameters
    ----------
    lines : ContactLines
        Output of :func:`contact_line_segments`.
    pitch_position : float
        Pitch line on the path, measured from A, x_P = s_C - s_A [m].

    Returns
    -------
    above : ndarray
        Length of each line with x > x_P (between the pitch line and E, the pinion
        addendum) [m].
    below : ndarray
        Length with x <= x_P (between A and the pitch line, the pinion dedendum) [m].
        ``above + below == lines.length``; summed over the lines (the last axis) they are
        the total length above and below the pitch line.

    Notes
    -----
    x is linear along a line, so the part above is length * clip((x_end - x_P)/(x_end -
    x_start), 0, 1).  A spur line lying exactly on the pitch line counts as below.  These are
    the l_k+ and l_k- of Eq. (16) of the paper: F_f = mu P sum_k (l_k+ - l_k-)/L(t).

    Examples
    --------
    >>> lines = ContactLines(np.array([0.0]), np.array([0.02]), np.array([0.1]))
    >>> [round(float(v[0]), 12) for v in split_at_pitch_line(lines, 0.015)]
    [0.025, 0.075]
    """
    x_p = float(pitch_position)
    span = lines.x_end - lines.x_start
    with np.errstate(divide="ignore", invalid="ignore"):
        fraction = np.where(
            span > 0.0,
            np.clip((lines.x_end - x_p) / np.where(span > 0.0, span, 1.0), 0.0, 1.0),
            (lines.x_start > x_p).astype(float),
        )
    above = lines.length * fraction
    return above, lines.length - above


def contact_line_length(
    mesh_phase, *, path_length, face_width, base_helix_angle, base_pitch
):
    """Total length of the contact lines L(t).

    Parameters
    ----------
    {mesh_phase}
    {pair}

    Returns
    -------
    float or ndarray
        L at each phase, same shape as ``mesh_phase`` [m].

    Notes
    -----
    Kar & Mohanty (2007); MODEL.md Sect. 8.  Its mean over a period is exactly
    b eps_alpha / cos(beta_b) (each line sweeps the rectangle once per pitch).

    Examples
    --------
    Spur pair with eps_alpha = 1.5: one line or two lines of length b.

    >>> [float(v) for v in contact_line_length([0.25, 0.75], path_length=1.5,
    ...     face_width=0.1, base_helix_angle=0.0, base_pitch=1.0)]
    [0.2, 0.1]
    """
    lines = contact_line_segments(
        mesh_phase,
        path_length=path_length,
        face_width=face_width,
        base_helix_angle=base_helix_angle,
        base_pitch=base_pitch,
    )
    total = lines.length.sum(axis=-1)
    return total if total.ndim else float(total)


fill_docstrings(default_line_count, contact_line_segments, contact_line_length,
                mesh_phase=_MESH_PHASE, pair=_PAIR)


def _pair_kwargs(geometry):
    return {
        "path_length": geometry.path_of_contact_length,
        "face_width": geometry.face_width,
        "base_helix_angle": geometry.base_helix_angle,
        "base_pitch": geometry.transverse_base_pitch,
    }


def contact_lines_for_pair(geometry, mesh_phase, *, max_lines=None) -> ContactLines:
    """:func:`contact_line_segments` for a :class:`~gearrotor.geometry.involute.GearPairGeometry`.

    Parameters
    ----------
    geometry : GearPairGeometry
        The gear pair.
    mesh_phase : float or array_like
        Fraction of a mesh period [-].
    max_lines : int, optional
        Number of line slots (see :func:`contact_line_segments`).

    Returns
    -------
    ContactLines
        Clipped lines [m].

    Examples
    --------
    >>> from gearrotor.geometry.involute import gear_pair_wang_2021
    >>> g = gear_pair_wang_2021()
    >>> lines = contact_lines_for_pair(g, np.linspace(0.0, 1.0, 1000, endpoint=False))
    >>> round(float(lines.length.sum(axis=-1).mean()) * 1e3, 2)
    202.03
    """
    return contact_line_segments(mesh_phase, max_lines=max_lines, **_pair_kwargs(geometry))


def contact_line_length_for_pair(geometry, mesh_phase):
    """:func:`contact_line_length` for a gear pair geometry [m]."""
    return contact_line_length(mesh_phase, **_pair_kwargs(geometry))

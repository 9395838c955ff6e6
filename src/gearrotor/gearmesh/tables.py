"""Phase tables of the mesh: everything that depends only on geometry and mesh phase.

The mesh force is evaluated at N phases per mesh period, phi_j = j/N (N = steps per mesh
period of the integrator, so the engine never interpolates).  At each phase the contact
lines (Kar & Mohanty 2007, :mod:`gearrotor.geometry.contact_lines`) are sampled by fixed
quadrature points, and the kinematics and the load-independent factors of the tribology
sub-models are stored per point.  Speed Omega1, viscosity eta0 and the load per length w'
enter the sub-models only as scalar powers, so a state needs a handful of scalar powers
and a few transcendental functions per point (:mod:`gearrotor.gearmesh.force`):

====================  =====================================================  =========
quantity              factorisation (per point p, state scalars right)       source
====================  =====================================================  =========
film thickness        h = H_p (eta0 Omega1)^0.7 w'^-0.13                     Eq. 13
max Hertz pressure    p_H = Q_p w'^0.5                                       MODEL §12
Hertz semi-width      b_H = W_p w'^0.5                                       MODEL §12
EHL friction (Xu)     mu_EHL = M_p w'^(b2/2) Omega1^b6 (1e3 eta0)^b7         MODEL §11
                      x exp(b4 g + b5 e^-g),  g = G_p w'^0.5 log10(1e3 eta0)
flash temperature     dT_fl = mu_p F_p Omega1^0.5 w'^0.75                    Eq. 18
====================  =====================================================  =========

with u = Omega1 u_hat (u_hat = (rho1 + rho2 z1/z2)/2), v_i = Omega1 v_hat_i, Ph in GPa,
Ve in m/s, nu0 in mPa s and S in um inside Xu's regression (its constants
exp(b1 + b9 e^S) and the per-point powers are folded into M_p).

Quadrature.  Every contact-line slot is split at the pitch line (where the friction
reverses and |SR| has a kink) into the part below and the part above it; each part carries
``points_per_line`` Gauss-Legendre nodes (weights = part length x GL weight / 2, so that
sum_p weight_p = L(phi) exactly and Eq. 16 with constant mu is exact).  Two more points
per slot sit at the ends of the line with zero weight: they take part in the minimum
film thickness and the maximum flash temperature (which lie at the ends of the lines:
h grows and |v1 - v2| falls towards the pitch point) but not in the integrals.  Slots
without a line, and parts of zero length, have zero weight and are inactive (``active``
= 0); their coefficients are finite (evaluated at A).  Point index p = slot * P + k with
P = 2 points_per_line + 2: k < points_per_line below the pitch line, then above, then
the two end points.

References
----------
.. [1] Kar, C., Mohanty, A. R., Mech. Mach. Theory 42, 482-496, 2007 (contact lines).
.. [2] Wang et al., Mech. Sci. 12, 677-688, 2021, Eqs. 7, 9, 13-18.
.. [3] gearrotor model reference, MODEL.md, §4, §8-§12.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from gearrotor.gearmesh.damping import mesh_damping_ratio_method
from gearrotor.gearmesh.parameters import MeshParameters
from gearrotor.gearmesh.stiffness import mesh_stiffness_time_varying
from gearrotor.geometry import kinematics
from gearrotor.geometry.contact_lines import contact_lines_for_pair, split_at_pitch_line
from gearrotor.geometry.involute import GearPairGeometry
from gearrotor.tribology import film as tribology_film
from gearrotor.tribology import flash as tribology_flash
from gearrotor.tribology import friction, hertz

__all__ = [
    "PER_PHASE_ROWS",
    "PER_POINT_ROWS",
    "MeshTables",
    "contact_point_coefficients",
    "mesh_tables",
]

#: Rows of the stacked per-phase array of :meth:`MeshTables.pack` (shape (rows, N)).
PER_PHASE_ROWS = (
    "contact_length", "length_above", "length_below", "mesh_stiffness", "mesh_damping",
    "film_coefficient_min",
)
#: Rows of the stacked per-point array of :meth:`MeshTables.pack` (shape (rows, N, n_points)).
PER_POINT_ROWS = (
    "position", "weight", "active", "rho_1", "rho_2", "relative_radius",
    "velocity_1_per_speed", "velocity_2_per_speed", "slide_to_roll", "sliding_sign",
    "film_coefficient", "hertz_pressure_coefficient", "hertz_half_width_coefficient",
    "friction_ehl_coefficient", "friction_group_coefficient", "flash_coefficient",
    "weight_sign", "weight_sign_arm_pinion", "weight_sign_arm_wheel",
)

# The unit state at which the sub-models give the per-point factors.
_UNIT_SPEED = 1.0  # Omega1 [rad/s]: v_i = v_hat_i, u = u_hat
_UNIT_LOAD = 1.0  # w' [N/m]
_UNIT_VISCOSITY = 1.0  # eta0 [Pa s] of the film formula
_XU_UNIT_VISCOSITY = 1e-3  # eta0 [Pa s] = 1 mPa s, log10 nu0 = 0 in Xu's regression


def contact_point_coefficients(position, *, geometry: GearPairGeometry,
                               parameters: MeshParameters) -> dict[str, np.ndarray]:
    """Kinematics and load-independent tribology factors at contact points.

    Parameters
    ----------
    position : array_like
        Distance s of each point from T1 along the transverse line of action [m],
        0 < s < T1T2.
    geometry : GearPairGeometry
        The gear pair.
    parameters : MeshParameters
        E', alpha_p, roughness of Xu's regression, Blok coefficient, B_i.

    Returns
    -------
    dict of ndarray
        ``rho_1, rho_2`` [m], ``relative_radius`` R [m], ``velocity_1_per_speed``,
        ``velocity_2_per_speed`` v_i/Omega1 [m/rad], ``slide_to_roll`` SR [-],
        ``sliding_sign`` sgn(v1 - v2) [-], and the factors of the module table:
        ``film_coefficient`` H [m (Pa s rad/s)^-0.7 (N/m)^0.13],
        ``hertz_pressure_coefficient`` Q [Pa (N/m)^-0.5],
        ``hertz_half_width_coefficient`` W [m (N/m)^-0.5],
        ``friction_ehl_coefficient`` M [-, in Xu's unit set],
        ``friction_group_coefficient`` G [(N/m)^-0.5, Ph in GPa],
        ``flash_coefficient`` F [K (rad/s)^-0.5 (N/m)^-0.75].

    Notes
    -----
    MODEL §8-§12. Each factor is its sub-model of :mod:`gearrotor.tribology` (and the
    kinematics of :mod:`gearrotor.geometry.kinematics`) evaluated at the unit state
    Omega1 = 1 rad/s, w' = 1 N/m, eta0 = 1 Pa s (1 mPa s for Xu's regression, where
    log10 nu0 = 0 and the exponent's factor exp(b4 g + b5 e^-g) is exp(b5), divided out);
    the formulas are not repeated here. The functions are looked up through their modules
    at each call (``film.min_film_thickness_dowson_higginson``, ...), so a change of the
    one function reaches the tables (tests/test_tables_one_source.py perturbs each).
    F vanishes at the pitch point (v1 = v2) and M wherever SR = 0 (Xu's mu_EHL -> 0
    there).
    """
    s = np.asarray(position, dtype=float)
    rho_1, rho_2 = kinematics.radii_of_curvature(s, geometry.line_of_action_length)
    # Every factor is its sub-model evaluated at the unit state (Omega1 = 1 rad/s,
    # w' = 1 N/m, eta0 = 1 Pa s, or 1 mPa s in Xu's regression where log10 nu0 = 0):
    # the state scalars of the module table multiply it back (gearmesh.force).
    v1, v2 = kinematics.surface_velocities(s, geometry.line_of_action_length,
                                           _UNIT_SPEED, geometry.gear_ratio)
    u_hat = kinematics.entrainment_velocity(v1, v2)
    sr = kinematics.slide_to_roll_ratio(v1, v2)
    radius = kinematics.normal_relative_radius(rho_1, rho_2, geometry.base_helix_angle)
    e_prime = parameters.reduced_modulus
    film = tribology_film.min_film_thickness_dowson_higginson(
        viscosity=_UNIT_VISCOSITY, entrainment_velocity=u_hat,
        pressure_viscosity_coefficient=parameters.pressure_viscosity_coefficient,
        relative_radius=radius, load_per_length=_UNIT_LOAD, reduced_modulus=e_prime)
    pressure = hertz.hertz_peak_pressure_line(_UNIT_LOAD, radius, e_prime)
    half_width = hertz.hertz_half_width_line(_UNIT_LOAD, radius, e_prime)
    # Xu at nu0 = 1 mPa s: the group g vanishes, exp(b4 g + b5 e^-g) = exp(b5)
    ehl = friction.friction_coefficient_ehl_xu(
        max_hertz_pressure=pressure, slide_to_roll_ratio=sr, entrainment_velocity=u_hat,
        viscosity=_XU_UNIT_VISCOSITY, relative_radius=radius,
        composite_roughness=parameters.ehl_friction_roughness) * math.exp(-friction.XU_B5)
    group = friction.xu_pressure_sliding_group(pressure, sr)
    b1, b2 = parameters.thermal_contact_coefficient
    flash = tribology_flash.flash_temperature_blok(
        friction_coefficient=1.0, load_per_length=_UNIT_LOAD, velocity_1=v1, velocity_2=v2,
        hertz_half_width=half_width, thermal_coefficient_1=b1, thermal_coefficient_2=b2,
        blok_coefficient=parameters.blok_coefficient)
    return {
        "rho_1": rho_1, "rho_2": rho_2, "relative_radius": radius,
        "velocity_1_per_speed": v1, "velocity_2_per_speed": v2,
        "slide_to_roll": sr, "sliding_sign": np.sign(kinematics.sliding_velocity(v1, v2)),
        "film_coefficient": film, "hertz_pressure_coefficient": pressure,
        "hertz_half_width_coefficient": half_width, "friction_ehl_coefficient": ehl,
        "friction_group_coefficient": group, "flash_coefficient": flash,
    }


def _readonly(array) -> np.ndarray:
    out = np.ascontiguousarray(array, dtype=float)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class MeshTables:
    """Phase tables of the mesh force, built once per run by :func:`mesh_tables`.

    Per-phase arrays have shape (N,), per-point arrays (N, n_points); all float64,
    C-contiguous and read-only.  Units: SI (see :func:`contact_point_coefficients`).

    Attributes
    ----------
    n_phase, n_points, points_per_line, n_lines : int
        N; points per phase; Gauss-Legendre nodes per line part; line slots.
    phase : ndarray (N,)
        phi_j = j/N [-].
    contact_length, length_above, length_below : ndarray (N,)
        L(phi) and its parts above / below the pitch line [m].
    mesh_stiffness : ndarray (N,)
        k_m(phi) = k_m + sum_n (k_cos,n cos 2 pi n phi + k_sin,n sin 2 pi n phi) (Eq. 7) [N/m].
    mesh_damping : ndarray (N,)
        c(phi) = 2 xi sqrt(k_m(phi) m_e) (Eq. 9 corrected, with k_m(t): it does not depend
        on the thermal state) [N s/m].
    film_coefficient_min : ndarray (N,)
        Minimum of H_p over the active points [see coefficients].
    unit_friction_weights : ndarray (3, N)
        Friction weights (a_trans, a_pinion, a_wheel) per unit mu for a constant friction
        coefficient (see :mod:`gearrotor.gearmesh.force`) [-, m, m].
    position ... weight_sign_arm_wheel : ndarray (N, n_points)
        The rows :data:`PER_POINT_ROWS`: position s from T1 [m], quadrature weight [m],
        active flag, rho_1, rho_2, R, v_i/Omega1, SR, sgn(v1 - v2), the factors of
        :func:`contact_point_coefficients`, and weight x sgn, weight x sgn x s,
        weight x sgn x rho_2 [m, m^2, m^2].
    pitch_position : float
        s_C = T1C [m].
    film_coefficient_pitch : float
        H at the pitch point.
    max_entrainment_per_speed : float
        Largest u/Omega1 over the active points [m/rad] (Xu's range check).
    cos_base_helix, face_width, gear_ratio : float
        cos beta_b [-], b [m], z2/z1 [-].
    """

    n_phase: int
    n_points: int
    points_per_line: int
    n_lines: int
    phase: np.ndarray
    contact_length: np.ndarray
    length_above: np.ndarray
    length_below: np.ndarray
    mesh_stiffness: np.ndarray
    mesh_damping: np.ndarray
    film_coefficient_min: np.ndarray
    unit_friction_weights: np.ndarray
    position: np.ndarray
    weight: np.ndarray
    active: np.ndarray
    rho_1: np.ndarray
    rho_2: np.ndarray
    relative_radius: np.ndarray
    velocity_1_per_speed: np.ndarray
    velocity_2_per_speed: np.ndarray
    slide_to_roll: np.ndarray
    sliding_sign: np.ndarray
    film_coefficient: np.ndarray
    hertz_pressure_coefficient: np.ndarray
    hertz_half_width_coefficient: np.ndarray
    friction_ehl_coefficient: np.ndarray
    friction_group_coefficient: np.ndarray
    flash_coefficient: np.ndarray
    weight_sign: np.ndarray
    weight_sign_arm_pinion: np.ndarray
    weight_sign_arm_wheel: np.ndarray
    pitch_position: float
    film_coefficient_pitch: float
    max_entrainment_per_speed: float
    cos_base_helix: float
    face_width: float
    gear_ratio: float

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray):
                object.__setattr__(self, f.name, _readonly(value))

    def pack(self) -> tuple[np.ndarray, np.ndarray]:
        """Stacked C-contiguous float64 arrays for a compiled kernel.

        Returns
        -------
        per_phase : ndarray (len(PER_PHASE_ROWS), N)
            Rows in the order of :data:`PER_PHASE_ROWS`.
        per_point : ndarray (len(PER_POINT_ROWS), N, n_points)
            Rows in the order of :data:`PER_POINT_ROWS`.
        """
        per_phase = np.ascontiguousarray(np.stack([getattr(self, n) for n in PER_PHASE_ROWS]))
        per_point = np.ascontiguousarray(np.stack([getattr(self, n) for n in PER_POINT_ROWS]))
        return per_phase, per_point


def mesh_tables(geometry: GearPairGeometry, parameters: MeshParameters, *, n_phase: int,
                points_per_line: int = 11) -> MeshTables:
    """Build the phase tables of the mesh force.

    Parameters
    ----------
    geometry : GearPairGeometry
        The gear pair (``system.geometry``).
    parameters : MeshParameters
        Mean stiffness and harmonics, damping, and the tribology constants folded into the
        per-point factors.
    n_phase : int
        N phases per mesh period, phi_j = j/N, N >= 2 (use the integrator's steps per
        mesh period) [-].
    points_per_line : int, optional
        Gauss-Legendre nodes on each part of a contact line (below / above the pitch
        line), >= 1 (``solver.contact_points_per_line``) [-].

    Returns
    -------
    MeshTables

    Examples
    --------
    >>> from gearrotor.geometry.involute import gear_pair_wang_2021
    >>> from gearrotor.gearmesh.parameters import _EXAMPLE
    >>> g = gear_pair_wang_2021()
    >>> t = mesh_tables(g, _EXAMPLE, n_phase=64, points_per_line=4)
    >>> t.weight.shape, round(float(t.weight.sum(axis=1).mean()) * 1e3, 2)
    ((64, 50), 202.03)
    """
    n_phase = int(n_phase)
    n_gl = int(points_per_line)
    if n_phase < 2:
        raise ValueError(f"n_phase must be an integer >= 2, got {n_phase!r}")
    if n_gl < 1:
        raise ValueError(f"points_per_line must be an integer >= 1, got {points_per_line!r}")
    phase = np.arange(n_phase) / n_phase
    lines = contact_lines_for_pair(geometry, phase)
    above, below = split_at_pitch_line(lines, geometry.pitch_position)
    n_lines = lines.length.shape[-1]
    x_p = geometry.pitch_position
    x0, x1 = lines.x_start, lines.x_end
    # x-ranges of the part below (x <= x_P) and above the pitch line; for a spur line
    # (x0 == x1) both ranges collapse to the line's x.
    lo_start, lo_end = x0, np.minimum(x1, np.maximum(x0, x_p))
    hi_start, hi_end = np.maximum(x0, np.minimum(x1, x_p)), x1
    nodes, gl_weights = np.polynomial.legendre.leggauss(n_gl)
    frac = 0.5 * (1.0 + nodes)
    per_slot = 2 * n_gl + 2

    x = np.empty((n_phase, n_lines, per_slot))
    w = np.zeros((n_phase, n_lines, per_slot))
    x[..., :n_gl] = lo_start[..., None] + (lo_end - lo_start)[..., None] * frac
    x[..., n_gl:2 * n_gl] = hi_start[..., None] + (hi_end - hi_start)[..., None] * frac
    x[..., 2 * n_gl] = x0
    x[..., 2 * n_gl + 1] = x1
    w[..., :n_gl] = below[..., None] * 0.5 * gl_weights
    w[..., n_gl:2 * n_gl] = above[..., None] * 0.5 * gl_weights
    present = lines.length > 0.0
    active = np.zeros_like(w)
    active[..., :n_gl] = (below > 0.0)[..., None]
    active[..., n_gl:2 * n_gl] = (above > 0.0)[..., None]
    active[..., 2 * n_gl:] = present[..., None]
    x = np.where(active > 0.0, x, 0.0)
    shape = (n_phase, n_lines * per_slot)
    x, w, active = x.reshape(shape), w.reshape(shape), active.reshape(shape)

    position = geometry.s_A + x
    coefficients = contact_point_coefficients(position, geometry=geometry, parameters=parameters)
    sign = coefficients["sliding_sign"]
    # A weighted point takes the sign of its part: Gauss nodes lie inside the parts, so
    # this only matters for a spur line lying exactly on the pitch line (kinematic sign 0).
    part_sign = np.zeros((n_phase, n_lines, per_slot))
    part_sign[..., :n_gl] = -1.0
    part_sign[..., n_gl:2 * n_gl] = 1.0
    part_sign = part_sign.reshape(shape)
    sign = np.where(w > 0.0, part_sign, sign)
    coefficients["sliding_sign"] = sign
    flash = coefficients["flash_coefficient"] * active

    k_m = mesh_stiffness_time_varying(phase, parameters.mean_stiffness,
                                      parameters.stiffness_harmonics_cos,
                                      parameters.stiffness_harmonics_sin)
    c = mesh_damping_ratio_method(k_m, parameters.equivalent_mass, parameters.damping_ratio)
    length = lines.length.sum(axis=-1)
    film = coefficients["film_coefficient"]
    film_min = np.where(active > 0.0, film, np.inf).min(axis=-1)
    weight_sign = w * sign
    rho_2 = coefficients["rho_2"]
    cos_b = math.cos(geometry.base_helix_angle)
    with np.errstate(invalid="ignore", divide="ignore"):
        inv_normal_length = np.where(length > 0.0, 1.0 / (cos_b * length), 0.0)
    unit_weights = -np.stack([
        weight_sign.sum(axis=-1), (weight_sign * position).sum(axis=-1),
        (weight_sign * rho_2).sum(axis=-1),
    ]) * inv_normal_length
    pitch = contact_point_coefficients(np.array([geometry.s_C]), geometry=geometry,
                                       parameters=parameters)
    u_hat = kinematics.entrainment_velocity(coefficients["velocity_1_per_speed"],
                                            coefficients["velocity_2_per_speed"])
    return MeshTables(
        n_phase=n_phase, n_points=shape[1], points_per_line=n_gl, n_lines=n_lines,
        phase=phase, contact_length=length, length_above=above.sum(axis=-1),
        length_below=below.sum(axis=-1), mesh_stiffness=np.broadcast_to(k_m, phase.shape),
        mesh_damping=np.broadcast_to(c, phase.shape), film_coefficient_min=film_min,
        unit_friction_weights=unit_weights, position=position, weight=w, active=active,
        rho_1=coefficients["rho_1"], rho_2=rho_2,
        relative_radius=coefficients["relative_radius"],
        velocity_1_per_speed=coefficients["velocity_1_per_speed"],
        velocity_2_per_speed=coefficients["velocity_2_per_speed"],
        slide_to_roll=coefficients["slide_to_roll"], sliding_sign=sign,
        film_coefficient=film,
        hertz_pressure_coefficient=coefficients["hertz_pressure_coefficient"],
        hertz_half_width_coefficient=coefficients["hertz_half_width_coefficient"],
        friction_ehl_coefficient=coefficients["friction_ehl_coefficient"],
        friction_group_coefficient=coefficients["friction_group_coefficient"],
        flash_coefficient=flash, weight_sign=weight_sign,
        weight_sign_arm_pinion=weight_sign * position, weight_sign_arm_wheel=weight_sign * rho_2,
        pitch_position=geometry.s_C, film_coefficient_pitch=float(pitch["film_coefficient"][0]),
        max_entrainment_per_speed=float(np.max(np.where(active > 0.0, u_hat, 0.0))),
        cos_base_helix=cos_b, face_width=geometry.face_width, gear_ratio=geometry.gear_ratio,
    )

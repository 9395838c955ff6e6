"""The thermo-tribological mesh force as a coupling hook of the time-integration engine.

:func:`tribology_coupling` packs the mesh tables, parameters and options into the flat
arrays of the compiled hook :func:`gearrotor.kernels.tribology.coupling_tribology` (the
``lagged`` Fig. 5 pass of :func:`gearrotor.gearmesh.force.mesh_state`, one call per step)
and returns a :class:`~gearrotor.integrate.coupling.CouplingHook`.
:func:`hook_channels` recomputes, from the recorded (Δ_n, Δ'_n, P_n, j_n) of every step,
every :class:`~gearrotor.gearmesh.force.MeshChannels` channel as the hook evaluated it,
with ``mesh_state`` (the NumPy reference), for the results dataset.

Wiring into :class:`~gearrotor.integrate.problem.MeshOscillatorProblem`
------------------------------------------------------------------------
- ``friction_directions`` = (``friction_translation``, ``pinion_torsion``,
  ``wheel_torsion``) of :class:`~gearrotor.system.mesh_element.MeshDirections`, in this order.
- Sign of the friction weights: ``mesh_state`` returns a's such that the generalised
  friction force is +P Σ a_k g_k; the engine applies −P Σ a_k g_k.  The hook writes
  −a_k.  The engine's ``friction_weights`` table (handed to hooks as ``tables``; this hook
  does not read it) must follow the engine's sign too for ``constant_friction(mu)``:
  :func:`engine_friction_weights` = −``tables.unit_friction_weights``.
- ``half_backlash`` of the problem should be b_n of the parameters (the hook uses its own
  packed b_n).  ``coupling_mode = "lagged"``.

Lagged semantics and what differs from ``mesh_state``
------------------------------------------------------
The hook of step n+1 receives (P_n, Δ_n, Δ'_n), the phase j_{n+1} and its own state of step
n, (e_T, k, b_eff, c)_n.  It evaluates ``mesh_state`` at j_{n+1} with
``previous = MeshCoupling(P_n, F_m,n, s_n)``, s_n the flank of Δ_n against b_eff,n and
F_m,n the mesh force of step n (Eq. 4).  It does not know Δ_{n+1}: the thermal stiffness
k_T = s_n F_m,n / e_T and the friction weights (their sign and their mask) are those of
flank s_n, where ``mesh_state`` uses the flank of Δ_{n+1} and also zeroes the friction
weights when P_{n+1} pulls on it.  The two agree unless the flank changes between steps n
and n+1 (contact ↔ separation, drive ↔ back) or P_{n+1} is tensile (a damping-dominated
contact step, or separation with ``mesh_damping = "always"``); then the engine applies the
hook's values, and its friction force −P_{n+1} Σ a_k g_k changes sign with a tensile P.
:func:`hook_channels` reports, for every step, the tribology and coupling channels of the
hook (flank s_n) and the force channels of the step's actual state.

Without history (the initial state e_T = k = c = 0, b_eff = b_n, which ``initial_state``
and ``static_equilibrium`` keep for steps 0 and 1) F_m is the mesh force without thermal
effects at the phase of the call, k_m(j) f(Δ; b_n) + c(j) Δ' (``mesh_state`` without
``previous`` starts from it too, but also loads the tribology with it, the hook with P).
"""

from __future__ import annotations

import math

import numpy as np

from gearrotor.gearmesh.force import (
    MeshChannels,
    MeshCoupling,
    checked_speed_viscosity,
    mesh_state,
    warn_xu_extrapolation,
)
from gearrotor.gearmesh.parameters import MeshOptions, MeshParameters, half_backlash
from gearrotor.gearmesh.tables import MeshTables
from gearrotor.integrate.coupling import CouplingHook
from gearrotor.kernels import tribology as K
from gearrotor.kernels.replay import hook_chain, hook_chain_python
from gearrotor.tribology import film as tribology_film
from gearrotor.tribology.film import FILM_SHARE_FIT_FIRST_ZERO
from gearrotor.tribology.friction import (
    XU_B2,
    XU_B4,
    XU_B5,
    XU_B6,
    XU_B7,
)

__all__ = [
    "HOOK_VIEW_CHANNELS",
    "engine_friction_weights",
    "hook_channels",
    "hook_state_from_channels",
    "pack_tribology",
    "tribology_coupling",
]

#: The bounds of the paper's piecewise Eq. 14
#: (:func:`gearrotor.tribology.film.asperity_load_share_paper`).
_PAPER_BOUNDS = (1.0, 3.0)
#: Exponents of w' in h (Eq. 13) and in ΔT_fl (Eq. 18), as in ``gearmesh.steps._point_tribology``.
_FILM_LOAD_EXPONENT = -0.13
_FLASH_LOAD_EXPONENT = 0.75
#: Deflection beyond the nominal gap that puts the reference on the hook's flank [m].
_FLANK_PROBE = 1e-3

#: Channels of :func:`hook_channels` taken from the hook's evaluation (flank of the last
#: step); the others describe the actual state of the step.
HOOK_VIEW_CHANNELS = (
    "stiffness", "film_thickness", "film_thickness_pitch", "film_thickness_ratio",
    "asperity_load_share", "friction_coefficient", "flash_temperature",
    "contact_temperature", "thermal_deformation_pinion", "thermal_deformation_wheel",
    "thermal_thickening", "thermal_stiffness", "effective_half_backlash", "load_per_length",
    "friction_weight_translation", "friction_weight_pinion", "friction_weight_wheel",
    "iterations",
)


def _check_setup(tables: MeshTables, parameters: MeshParameters, options: MeshOptions,
                 speed, viscosity) -> tuple[float, float]:
    if options.coupling != "lagged":
        raise ValueError(
            f"the compiled tribology hook implements coupling = 'lagged' only, got "
            f"options.coupling = {options.coupling!r}; set tribology.coupling = 'lagged' "
            "(engine coupling_mode='lagged'), or evaluate the fixed point with "
            "gearrotor.gearmesh.force.mesh_state"
        )
    speed, viscosity = checked_speed_viscosity(speed, viscosity)
    if not math.isclose(tables.cos_base_helix, parameters.cos_base_helix, rel_tol=1e-12):
        raise ValueError(
            f"tables and parameters describe different gear pairs (cos beta_b "
            f"{tables.cos_base_helix!r} vs {parameters.cos_base_helix!r}); build the tables "
            "with mesh_tables(system.geometry, parameters, ...)"
        )
    warn_xu_extrapolation(speed, tables, options, stacklevel=4)
    return speed, viscosity


def _involute(angle):
    return np.tan(angle) - angle


#: entries of the tribology hook's params that follow the pinion speed (a run-up updates them)
SPEED_HEADER_SLOTS = (K.P_FILM_SCALE, K.P_EHL_SCALE, K.P_FLASH_SCALE)


def speed_header(speed, viscosity: float) -> np.ndarray:
    """The speed-dependent hook parameters at ``SPEED_HEADER_SLOTS`` for pinion speeds.

    Parameters
    ----------
    speed : array_like
        Pinion speed Omega1 [rad/s], > 0.
    viscosity : float
        Dynamic viscosity eta0 [Pa s].

    Returns
    -------
    ndarray, shape (..., 3)
        (eta0 Omega1)^0.7 (film thickness, Eq. 13), Omega1^b6 (1e3 eta0)^b7 (Xu's mu_EHL)
        and Omega1^0.5 (flash temperature, Eq. 18), as in ``mesh_state``.
    """
    speed = np.asarray(speed, dtype=float)
    nu = 1e3 * viscosity
    return np.stack([(viscosity * speed) ** 0.7, speed**XU_B6 * nu**XU_B7, np.sqrt(speed)],
                    axis=-1)


def _header(parameters: MeshParameters, options: MeshOptions, speed: float,
            viscosity: float) -> np.ndarray:
    """The scalar part params[:N_HEADER], powers of speed and viscosity as in mesh_state."""
    head = np.zeros(K.N_HEADER)
    nu = 1e3 * viscosity
    head[K.P_HALF_BACKLASH] = half_backlash(parameters, options)
    head[K.P_BOUNDARY_FRICTION] = parameters.boundary_friction
    head[K.P_CONSTANT_FRICTION] = parameters.constant_friction
    head[K.P_LUBRICATION] = float(options.friction_model == "lubrication")
    head[K.P_PAPER_LOAD_SHARING] = float(options.load_sharing == "paper")
    head[K.P_THERMAL_DEFORMATION] = float(options.thermal_deformation)
    head[K.P_DAMPING_ALWAYS] = float(options.mesh_damping == "always")
    head[list(SPEED_HEADER_SLOTS)] = speed_header(speed, viscosity)
    head[K.P_FILM_LOAD_EXPONENT] = _FILM_LOAD_EXPONENT
    head[K.P_EHL_LOAD_EXPONENT] = 0.5 * XU_B2
    head[K.P_LOG_VISCOSITY] = math.log10(nu)
    head[K.P_XU_B4] = XU_B4
    head[K.P_XU_B5] = XU_B5
    head[K.P_FLASH_LOAD_EXPONENT] = _FLASH_LOAD_EXPONENT
    head[K.P_SHARE_FIT_POWER] = tribology_film.FILM_SHARE_FIT[1]
    head[K.P_SHARE_FIT_DENOMINATOR_POWER] = tribology_film.FILM_SHARE_FIT[3]
    head[K.P_SHARE_ZERO] = FILM_SHARE_FIT_FIRST_ZERO
    head[K.P_PAPER_LOWER], head[K.P_PAPER_UPPER] = _PAPER_BOUNDS
    head[K.P_BULK_RISE] = parameters.bulk_temperature_rise
    head[K.P_EXPANSION] = parameters.expansion_coefficient
    for i in range(2):
        r_b = parameters.base_radius[i]
        tip = parameters.tip_pressure_angle[i]
        head[K.P_BASE_RADIUS + i] = r_b
        head[K.P_BASE_CIRCLE_GROWTH + i] = parameters.base_circle_growth[i]
        head[K.P_COS_TIP + i] = np.cos(tip)
        # the bracket of Eq. 19, evaluated as in tribology.thermal.profile_deformation_gou
        head[K.P_TOOTH_BRACKET + i] = (
            np.asarray(parameters.tooth_thickness_quantity[i], dtype=float) / r_b
            - 2.0 * (_involute(tip) - _involute(parameters.transverse_pressure_angle)))
    return head


def _phase_records(tables: MeshTables, parameters: MeshParameters,
                   options: MeshOptions) -> tuple[np.ndarray, int]:
    """Per-phase records (n_phase, record_length): phase fields, then the point fields in
    blocks of ``stride`` entries, the active points first."""
    n_phase = tables.n_phase
    active = tables.active > 0.0
    counts = active.sum(axis=1)
    stride = int(max(counts.max(), 1))
    length = K.N_PHASE_FIELDS + K.N_POINT_FIELDS * stride
    records = np.zeros((n_phase, length))
    cos_b = tables.cos_base_helix
    contact = tables.contact_length
    if options.load_per_length == "contact_line":
        denominator = np.where(contact > 0.0, cos_b * contact, 0.0)
    else:
        denominator = np.full(n_phase, cos_b * tables.face_width)
    friction_scale = np.where(contact > 0.0,
                              1.0 / (cos_b * np.where(contact > 0.0, contact, 1.0)), 0.0)
    ratio = tables.film_coefficient / parameters.composite_roughness
    # the fit's terms at Λ_p, looked up through the module (one source, perturbation-tested)
    share_numerator, share_denominator = tribology_film.film_load_share_fit_terms(ratio)
    point_rows = (
        (K.Q_FILM_RATIO, ratio),
        (K.Q_SHARE_NUMERATOR, share_numerator),
        (K.Q_SHARE_DENOMINATOR, share_denominator),
        (K.Q_EHL, tables.friction_ehl_coefficient),
        (K.Q_GROUP, tables.friction_group_coefficient),
        (K.Q_FLASH, tables.flash_coefficient),
        (K.Q_WEIGHT_SIGN, tables.weight_sign),
        (K.Q_WEIGHT_SIGN_ARM_PINION, tables.weight_sign_arm_pinion),
        (K.Q_WEIGHT_SIGN_ARM_WHEEL, tables.weight_sign_arm_wheel),
    )
    records[:, K.R_N_ACTIVE] = counts
    records[:, K.R_LOAD_DENOMINATOR] = denominator
    records[:, K.R_FRICTION_SCALE] = friction_scale
    records[:, K.R_MESH_STIFFNESS] = tables.mesh_stiffness
    records[:, K.R_MESH_DAMPING] = tables.mesh_damping
    records[:, K.R_MAX_FLASH_COEFFICIENT] = tables.flash_coefficient.max(axis=1)
    records[:, K.R_SUM_WEIGHT_SIGN] = tables.weight_sign.sum(axis=1)
    records[:, K.R_SUM_WEIGHT_SIGN_ARM_PINION] = tables.weight_sign_arm_pinion.sum(axis=1)
    records[:, K.R_SUM_WEIGHT_SIGN_ARM_WHEEL] = tables.weight_sign_arm_wheel.sum(axis=1)
    points = records[:, K.N_PHASE_FIELDS:].reshape(n_phase, K.N_POINT_FIELDS, stride)
    for j in range(n_phase):
        index = np.flatnonzero(active[j])
        for field, values in point_rows:
            points[j, field, :index.size] = values[j, index]
    return records, length


def pack_tribology(tables: MeshTables, parameters: MeshParameters, options: MeshOptions, *,
                   speed: float, viscosity: float) -> tuple[np.ndarray, np.ndarray]:
    """The packed ``params`` and the initial hook state of :func:`coupling_tribology`.

    Parameters
    ----------
    tables : MeshTables
        ``mesh_tables(system.geometry, parameters, n_phase=N)`` with N the steps per mesh
        period of the run.
    parameters : MeshParameters
    options : MeshOptions
        ``coupling`` must be ``"lagged"``.
    speed : float
        Pinion speed Ω1 [rad/s], > 0.
    viscosity : float
        Dynamic viscosity η0 [Pa s], > 0.

    Returns
    -------
    params : ndarray
        float64[N_HEADER + N · record_length], layout in :mod:`gearrotor.kernels.tribology`.
    initial_state : ndarray
        float64[N_STATE]: e_T = 0, k = 0 (no history: F_m from k_m(j), c(j)), b_eff = b_n,
        c = 0.

    Raises
    ------
    ValueError
        ``fixed_point`` coupling, non-positive speed or viscosity, tables of another pair.
    """
    speed, viscosity = _check_setup(tables, parameters, options, speed, viscosity)
    head = _header(parameters, options, speed, viscosity)
    records, length = _phase_records(tables, parameters, options)
    head[K.P_N_PHASE] = tables.n_phase
    head[K.P_POINT_STRIDE] = (length - K.N_PHASE_FIELDS) // K.N_POINT_FIELDS
    head[K.P_RECORD_LENGTH] = length
    params = np.concatenate([head, records.ravel()])
    state = np.zeros(K.N_STATE)
    state[K.S_EFFECTIVE_HALF_BACKLASH] = head[K.P_HALF_BACKLASH]
    return params, state


def tribology_coupling(tables: MeshTables, parameters: MeshParameters, options: MeshOptions,
                       *, speed: float, viscosity: float) -> CouplingHook:
    """The engine's coupling hook of the composed mesh force (``lagged`` Fig. 5 loop).

    ``options.friction_model`` selects the friction inside the same hook: ``"lubrication"``
    (μ from film thickness and load sharing, Eqs. 12-15) or ``"constant"`` (μ =
    ``parameters.constant_friction``, with its flash temperature); ``options.
    thermal_deformation`` False gives e_T = 0 (b_eff = b_n, k = k_m(t)).  Parameters as in
    :func:`pack_tribology`; wiring into the problem in the module notes.
    """
    params, state = pack_tribology(tables, parameters, options, speed=speed,
                                   viscosity=viscosity)
    name = f"tribology_{options.friction_model}"
    if not options.thermal_deformation:
        name += "_no_thermal"
    return CouplingHook(function=K.coupling_tribology, params=params, initial_state=state,
                        name=name)


def engine_friction_weights(tables: MeshTables) -> np.ndarray:
    """Unit-μ friction weights in the engine's sign, for ``MeshOscillatorProblem``.

    ``tables.unit_friction_weights`` follow ``mesh_state`` (generalised friction force
    +P Σ a_k g_k); the engine applies −P Σ a_k g_k, so its table is the negative
    (``constant_friction(mu)`` then applies the physical friction of the drive flank).
    """
    return -np.asarray(tables.unit_friction_weights, dtype=float)


def hook_state_from_channels(channels: MeshChannels) -> np.ndarray:
    """The hook state (e_T, k, b_eff, c) of a step from its channels (shape (..., N_STATE))."""
    state = np.stack([np.asarray(channels.thermal_thickening, dtype=float),
                      np.asarray(channels.stiffness, dtype=float),
                      np.asarray(channels.effective_half_backlash, dtype=float),
                      np.asarray(channels.mesh_damping, dtype=float)], axis=-1)
    return state


def _side(deflection, gap):
    return np.where(deflection > gap, 1, np.where(deflection < -gap, -1, 0))


def hook_channels(*, deflection, deflection_rate, tooth_force, phase_index,
                  tables: MeshTables, parameters: MeshParameters, options: MeshOptions,
                  speed: float, viscosity: float, hook_state=None,
                  integrals: str = "numpy") -> MeshChannels:
    """All mesh channels of a recorded run, as the tribology hook evaluated them.

    Parameters
    ----------
    deflection, deflection_rate, tooth_force : array_like
        Δ_n [m], Δ'_n [m/s], P_n [N] of consecutive steps n = 0, 1, ... (every step,
        e.g. ``Samples`` recorded with ``every=1``).
    phase_index : array_like of int
        j_n = n mod N [-]; consecutive (j_n = j_{n-1} + 1 mod N).
    tables, parameters, options, speed, viscosity
        As given to :func:`tribology_coupling` for the run.
    hook_state : array_like, optional
        ``hook_state`` of the :class:`~gearrotor.integrate.state.MeshState` of the first
        recorded step: the state the hook reads for the step after it (default the hook's
        initial state, which ``initial_state`` and ``static_equilibrium`` keep).
    integrals : {"numpy", "compiled"}
        Passed to :func:`~gearrotor.gearmesh.force.mesh_state`: the NumPy reference
        (default) or the compiled reduction over the contact (the same values to
        round-off, several times faster on long records); "compiled" also runs the chain
        of hook states with :func:`gearrotor.kernels.replay.hook_chain` instead of the same
        loop run by the interpreter (bitwise the same).

    Returns
    -------
    MeshChannels
        One entry per recorded step.  Step n ≥ 1 is the lagged pass from step n−1 (step 1
        with ``hook_state``, step n ≥ 2 with the hook's output of step n−1); step 0 is the
        pass from step 0 itself with ``hook_state``, the fixed point that ``initial_state``
        and ``static_equilibrium`` iterate to (for a run continued from an earlier final
        state, step 0 belongs to that run and is not reproduced).  Channels in
        :data:`HOOK_VIEW_CHANNELS` are those of the hook (tribology from P_{n−1} on the
        flank of step n−1, k, k_T, friction weights as applied); ``mesh_force``,
        ``tooth_force``, ``thermal_force``, ``in_contact``, ``contact_side`` are
        ``mesh_state`` at (Δ_n, Δ'_n) with the hook's k and e_T, and the friction force
        and moments are P_n times the applied per-unit values.

    Notes
    -----
    ``tooth_force`` is recomputed; it equals the engine's P_n to round-off except at a
    grazing step (Δ = ±b_eff, set-valued force) and where e_T > b_n (b_eff clamped at 0).
    """
    delta = np.asarray(deflection, dtype=float).ravel()
    rate = np.asarray(deflection_rate, dtype=float).ravel()
    force = np.asarray(tooth_force, dtype=float).ravel()
    j = np.asarray(phase_index).ravel().astype(np.int64)
    n = delta.size
    if not (rate.size == force.size == j.size == n) or n == 0:
        raise ValueError(
            f"deflection, deflection_rate, tooth_force and phase_index must be non-empty and "
            f"of equal length, got {delta.size}, {rate.size}, {force.size}, {j.size}"
        )
    if n > 1 and np.any((j[1:] - j[:-1]) % tables.n_phase != 1):
        raise ValueError(
            "hook_channels needs every step of the run (phase_index advancing by 1 mod "
            f"N = {tables.n_phase}); record with Recording(every=1)"
        )
    _, initial = pack_tribology(tables, parameters, options, speed=speed,
                                viscosity=viscosity)
    state0 = initial if hook_state is None else np.asarray(hook_state, dtype=float)
    if state0.shape != (K.N_STATE,):
        raise ValueError(f"hook_state must have {K.N_STATE} entries (e_T, k, b_eff, c), got "
                         f"shape {state0.shape}")
    kw = dict(tables=tables, parameters=parameters, options=options, speed=speed,
              viscosity=viscosity, integrals=integrals)
    b_n = half_backlash(parameters, options)
    always = options.mesh_damping == "always"
    # The step before each step (step 0: itself; the hook reads ``hook_state`` for steps 0
    # and 1, as the engine's initial state keeps it).
    p_prev = np.concatenate([force[:1], force[:-1]])
    d_prev = np.concatenate([delta[:1], delta[:-1]])
    r_prev = np.concatenate([rate[:1], rate[:-1]])
    zeros = np.zeros(n)
    # e_T and b_eff of every step for a loaded and an unloaded last flank.
    loaded_view = mesh_state(deflection=zeros, deflection_rate=zeros, phase_index=j,
                             previous=MeshCoupling(np.abs(p_prev), zeros, np.ones(n)), **kw)
    # Without load e_T and b_eff depend on the phase only: evaluate each phase once.
    phases, first = np.unique(j, return_inverse=True)
    none = np.zeros(phases.size)
    unloaded = mesh_state(deflection=none, deflection_rate=none, phase_index=phases,
                          previous=MeshCoupling(none, none, none), **kw)
    # Chain of the hook states: flank and F_m of step n-1 (Eq. 4), k of step n (Eq. 8).
    chain = hook_chain if integrals == "compiled" else hook_chain_python
    side_prev, fm_prev = chain(
        d_prev, r_prev, p_prev, np.asarray(loaded_view.thermal_thickening, dtype=float),
        np.asarray(loaded_view.effective_half_backlash, dtype=float),
        np.asarray(unloaded.thermal_thickening, dtype=float)[first],
        np.asarray(unloaded.effective_half_backlash, dtype=float)[first],
        np.ascontiguousarray(tables.mesh_stiffness[j]),
        np.ascontiguousarray(tables.mesh_damping[j]),
        np.asarray(state0, dtype=float), float(b_n), bool(always))
    # The hook's view: mesh_state on the flank of step n-1, with its F_m.
    probe = side_prev * (b_n + _FLANK_PROBE)
    view = mesh_state(deflection=probe, deflection_rate=zeros, phase_index=j,
                      previous=MeshCoupling(p_prev, fm_prev, side_prev), **kw)
    # The step itself: its flank with the hook's k_T (mesh_state takes k_T on the flank of
    # the current deflection: pass the F_m that gives the hook's s_{n-1} F_m,{n-1} there).
    side = _side(delta, view.effective_half_backlash)
    actual = mesh_state(deflection=delta, deflection_rate=rate, phase_index=j,
                        previous=MeshCoupling(p_prev, side * side_prev * fm_prev, side_prev),
                        **kw)
    p = actual.tooth_force
    view_p = np.abs(view.tooth_force)
    unit_force = np.where(view.friction_force != 0.0,
                          view.friction_force / np.where(view_p > 0.0, view_p, 1.0), 0.0)
    fields = {name: getattr(view, name) for name in HOOK_VIEW_CHANNELS}
    fields.update(
        mesh_stiffness=actual.mesh_stiffness, mesh_damping=actual.mesh_damping,
        mesh_force=actual.mesh_force, tooth_force=p, thermal_force=actual.thermal_force,
        in_contact=actual.in_contact, contact_side=actual.contact_side,
        friction_force=np.abs(p) * unit_force,
        friction_moment_pinion=p * view.friction_weight_pinion,
        friction_moment_wheel=p * view.friction_weight_wheel,
    )
    return MeshChannels(**fields)

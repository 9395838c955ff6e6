"""State of the integrated system at one step, and how to build initial states."""

from dataclasses import dataclass

import numpy as np

from gearrotor.integrate.arrays import readonly
from gearrotor.kernels.layout import (
    N_COUPLING_BASE,
    REGIME_BACK_CONTACT,
    REGIME_CONTACT,
    REGIME_SEPARATED,
)


@dataclass(frozen=True, eq=False)
class MeshState:
    """Everything the step map needs at step ``step`` (continuation is exact).

    Attributes
    ----------
    step
        Absolute step index n (t = n dt; fixes every table and harmonic phase).
    displacement, velocity
        q_n [m or rad], q'_n [m/s or rad/s].
    tooth_force
        P_n, the element force in the equation at t_n [N].
    coupling
        The coupling values in force at t_n: b_eff [m], stiffness factor, damping factor,
        friction weights a_k (length 3 + n_friction).
    hook_state
        The hook's persistent state.
    regime
        Contact regime of step n (see ``gearrotor.kernels.layout``); used by the tie-break.
    """

    step: int
    displacement: np.ndarray
    velocity: np.ndarray
    tooth_force: float
    coupling: np.ndarray
    hook_state: np.ndarray
    regime: int = REGIME_SEPARATED

    def __post_init__(self):
        put = object.__setattr__
        put(self, "step", int(self.step))
        for name in ("displacement", "velocity", "coupling", "hook_state"):
            put(self, name, readonly(np.array(getattr(self, name), dtype=float)))
        put(self, "tooth_force", float(self.tooth_force))
        put(self, "regime", int(self.regime))
        if self.displacement.shape != self.velocity.shape or self.displacement.ndim != 1:
            raise ValueError(
                f"displacement and velocity must be 1-D of equal length, got "
                f"{self.displacement.shape} and {self.velocity.shape}"
            )

    def time(self, problem):
        """t_n = n dt [s]."""
        return self.step * problem.time_step

    def to_vector(self):
        """1-D state vector [q, v, P, coupling, hook_state] (see :func:`state_layout`)."""
        return np.concatenate([
            self.displacement, self.velocity, [self.tooth_force], self.coupling,
            self.hook_state,
        ])

    def from_vector(self, vector):
        """A state like this one (same step and regime) with the coordinates of ``vector``.

        With :meth:`to_vector` this is the object protocol of
        ``gearrotor.analysis.chaos.largest_lyapunov_two_trajectory``: the step (the time
        and every forcing phase) travels with the state and is never perturbed.
        """
        n = self.displacement.size
        sizes = np.cumsum([0, n, n, 1, self.coupling.size, self.hook_state.size])
        vector = np.asarray(vector, dtype=float)
        if vector.shape != (sizes[-1],):
            raise ValueError(f"state vector must have length {sizes[-1]} (q, v, P, "
                             f"{self.coupling.size} coupling values, {self.hook_state.size} "
                             f"hook state), got shape {vector.shape}")
        return MeshState(
            step=self.step, displacement=vector[sizes[0]:sizes[1]],
            velocity=vector[sizes[1]:sizes[2]], tooth_force=float(vector[sizes[2]]),
            coupling=vector[sizes[3]:sizes[4]], hook_state=vector[sizes[4]:sizes[5]],
            regime=self.regime)


def state_from_vector(problem, vector, *, step):
    """The MeshState of ``problem`` at absolute step ``step`` with the coordinates of
    ``vector`` (layout :func:`state_layout`); the regime is classified from delta = w^T q."""
    layout = state_layout(problem)
    vector = np.asarray(vector, dtype=float)
    if vector.shape != (layout["size"],):
        raise ValueError(
            f"state vector must have length {layout['size']} (n={problem.n_dofs} DOFs: q, v, "
            f"P, {N_COUPLING_BASE + problem.n_friction} coupling values, "
            f"{problem.coupling.initial_state.size} hook state), got shape {vector.shape}")
    coupling = vector[layout["coupling"]]
    delta = float(problem.mesh_direction @ vector[layout["displacement"]])
    return MeshState(
        step=step, displacement=vector[layout["displacement"]],
        velocity=vector[layout["velocity"]], tooth_force=float(vector[layout["tooth_force"]][0]),
        coupling=coupling, hook_state=vector[layout["hook_state"]],
        regime=classify_regime(delta, coupling[0]))


def state_layout(problem):
    """Slices of the state vector: displacement, velocity, tooth_force, coupling, hook_state."""
    n = problem.n_dofs
    n_coupling = N_COUPLING_BASE + problem.n_friction
    n_hook = problem.coupling.initial_state.size
    edges = np.cumsum([0, n, n, 1, n_coupling, n_hook])
    names = ("displacement", "velocity", "tooth_force", "coupling", "hook_state")
    bounds = zip(names, edges[:-1], edges[1:], strict=True)
    layout = {name: slice(int(a), int(b)) for name, a, b in bounds}
    layout["size"] = int(edges[-1])
    return layout


def classify_regime(deflection, half_backlash):
    """Contact regime of a deflection: separated (|delta| <= b), contact, back contact."""
    if deflection > half_backlash:
        return REGIME_CONTACT
    if deflection < -half_backlash:
        return REGIME_BACK_CONTACT
    return REGIME_SEPARATED


def dead_zone(deflection, half_backlash):
    """f(delta; b) = delta - b (delta > b), 0 (|delta| <= b), delta + b (delta < -b) [m]."""
    return np.where(deflection > half_backlash, deflection - half_backlash,
                    np.where(deflection < -half_backlash, deflection + half_backlash, 0.0))


def tooth_force_law(problem, deflection, deflection_rate, phase_index, coupling):
    """P = k_j kf f(delta; b_eff) + c_j cf delta' (damping only in contact if contact_only) [N]."""
    b_eff, k_factor, c_factor = coupling[0], coupling[1], coupling[2]
    stiffness = problem.mesh_stiffness[phase_index] * k_factor
    damping = problem.mesh_damping[phase_index] * c_factor
    elastic = stiffness * float(dead_zone(deflection, b_eff))
    in_contact = abs(deflection) > b_eff
    if problem.damping_mode == "contact_only" and not in_contact:
        return elastic
    return elastic + damping * deflection_rate


def evaluate_hook(problem, tooth_force, deflection, deflection_rate, phase_index, hook_state):
    """Call the coupling hook once from Python: (coupling values, new hook state)."""
    out = np.zeros(N_COUPLING_BASE + problem.n_friction)
    new_state = np.zeros(problem.coupling.initial_state.size)
    problem.coupling.function(
        float(tooth_force), float(deflection), float(deflection_rate), int(phase_index),
        float(problem.half_backlash), np.asarray(problem.coupling.params),
        np.ascontiguousarray(problem.friction_weights), np.array(hook_state, dtype=float),
        new_state, out,
    )
    if not (np.all(np.isfinite(out)) and out[0] >= 0.0 and out[1] >= 0.0 and out[2] >= 0.0):
        raise ValueError(
            f"coupling hook {problem.coupling.name!r} returned invalid values {out} at phase "
            f"{phase_index}: b_eff, stiffness and damping factors must be finite and >= 0"
        )
    return out, new_state


def initial_state(problem, *, displacement=None, velocity=None, step=0, hook_state=None):
    """A state from given q, q' (zero if omitted) at absolute step ``step``.

    The tooth force and the coupling values are made consistent with each other by a
    fixed-point iteration P = law(q, q'; coupling(P)) (at most 50 iterations); the hook
    state is the given one (default: the hook's initial state).
    """
    n = problem.n_dofs
    q = np.zeros(n) if displacement is None else np.asarray(displacement, dtype=float)
    v = np.zeros(n) if velocity is None else np.asarray(velocity, dtype=float)
    if q.shape != (n,) or v.shape != (n,):
        raise ValueError(f"displacement and velocity must have shape ({n},)")
    hook = problem.coupling.initial_state if hook_state is None else np.asarray(hook_state)
    phase = step % problem.n_phase
    delta = float(problem.mesh_direction @ q)
    rate = float(problem.mesh_direction @ v)
    nominal = np.zeros(N_COUPLING_BASE + problem.n_friction)
    nominal[:3] = (problem.half_backlash, 1.0, 1.0)
    force = tooth_force_law(problem, delta, rate, phase, nominal)
    coupling = nominal
    for _ in range(50):
        coupling, _unused = evaluate_hook(problem, force, delta, rate, phase, hook)
        new_force = tooth_force_law(problem, delta, rate, phase, coupling)
        converged = abs(new_force - force) <= 1e-13 * max(abs(new_force), 1e-300)
        force = new_force
        if converged:
            break
    return MeshState(step=step, displacement=q, velocity=v, tooth_force=force,
                     coupling=coupling, hook_state=hook,
                     regime=classify_regime(delta, coupling[0]))

"""The problem class integrated by the engine (physics-free).

    M q'' + C q' + K q = f_ext(t_n) - (P_n - k_ref delta_n) w - P_n sum_k a_k,n g_k

with delta = w^T q, the tooth force P = k_j f(delta; b_eff) + c_j delta' of a dead zone
f (half-width b_eff), j = n mod N_phase, and the harmonic forcing
f_ext(t_n) = f0 + sum_r Re(F_r exp(2 pi i (n mod N_r) / N_r)). ``K`` contains the reference
mesh stiffness k_ref w w^T, which the engine subtracts again through the nonlinear force.
See docs/numerics.md.
"""

import math
from dataclasses import dataclass, field, fields
from typing import Literal

import numpy as np

from gearrotor.integrate.arrays import readonly, real_array
from gearrotor.integrate.coupling import CouplingHook, no_coupling

DAMPING_MODES = ("always", "contact_only")
COUPLING_MODES = ("lagged", "fixed_point")
DampingMode = Literal["always", "contact_only"]
CouplingMode = Literal["lagged", "fixed_point"]


def _choice(value, *, name, allowed):
    if value not in allowed:
        raise ValueError(f"{name} must be one of {allowed}, got {value!r}")
    return value


@dataclass(frozen=True, eq=False)
class HarmonicForcing:
    """One harmonic of the external force, periodic in an integer number of steps.

    f_r(t_n) = Re(amplitude * exp(2 pi i (n mod period_steps) / period_steps)).

    Parameters
    ----------
    amplitude
        Complex force amplitude per DOF [N or N m].
    period_steps
        Period in time steps, >= 3 (e.g. z1 * N_phase for the pinion speed).
    """

    amplitude: np.ndarray
    period_steps: int

    def __post_init__(self):
        amplitude = np.array(self.amplitude, dtype=complex)
        if amplitude.ndim != 1 or not np.all(np.isfinite(amplitude)):
            raise ValueError("HarmonicForcing.amplitude must be a finite 1-D complex array")
        period = int(self.period_steps)
        if period != self.period_steps or period < 3:
            raise ValueError(
                f"HarmonicForcing.period_steps must be an integer >= 3, got {self.period_steps}; "
                "a period of 1 step is a constant (add it to mean_force) and 2 steps is the "
                "Nyquist frequency, which the trapezoidal rule does not resolve"
            )
        object.__setattr__(self, "amplitude", readonly(amplitude))
        object.__setattr__(self, "period_steps", period)


def _finite(problem, name):
    value = float(getattr(problem, name))
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value}")
    object.__setattr__(problem, name, value)


@dataclass(frozen=True, eq=False, kw_only=True)
class MeshStructure:
    """The linear structure and its one backlash element with friction directions.

    What the stationary problem (:class:`MeshOscillatorProblem`) and the run-up
    (:class:`gearrotor.integrate.runup.RunupProblem`) share; each adds its own time grid and
    forcing.

    Parameters
    ----------
    mass, damping, stiffness
        M (symmetric positive definite), C (may contain Omega*G: not symmetric),
        K (contains k_ref w w^T; may be non-symmetric) [SI: kg, N s/m, N/m].
    mesh_direction
        w, with delta = w^T q [m per unit of q].
    reference_stiffness
        k_ref contained in K along w [N/m].
    mesh_stiffness, mesh_damping
        Tables k_j, c_j of length N_phase, sampled at the step phases [N/m], [N s/m].
    half_backlash
        Nominal dead-zone half-width b [m] (the hook returns the effective b_eff).
    damping_mode
        ``"always"``: P = k f + c delta'; ``"contact_only"``: c delta' only when |delta| > b.
    mean_force
        f0 [N]; zero if omitted.
    friction_directions
        g_k, shape (n_friction, n) [-]; the force on the DOFs is -P a_k g_k.
    friction_weights
        Geometric weight tables, shape (n_friction, N_phase), handed to the hook [-].
    coupling
        Coupling hook (``no_coupling()``, ``constant_friction(mu)`` or a custom one).
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    mesh_direction: np.ndarray
    reference_stiffness: float
    mesh_stiffness: np.ndarray
    mesh_damping: np.ndarray
    half_backlash: float
    damping_mode: DampingMode = "always"
    mean_force: np.ndarray | None = None
    friction_directions: np.ndarray | None = None
    friction_weights: np.ndarray | None = None
    coupling: CouplingHook = field(default_factory=no_coupling)

    def __post_init__(self):
        mass = np.asarray(self.mass, dtype=float)
        if mass.ndim != 2 or mass.shape[0] != mass.shape[1]:
            raise ValueError(f"mass must be a square matrix, got shape {mass.shape}")
        n = mass.shape[0]
        put = object.__setattr__
        put(self, "mass", real_array(mass, name="mass", shape=(n, n)))
        put(self, "damping", real_array(self.damping, name="damping", shape=(n, n)))
        put(self, "stiffness", real_array(self.stiffness, name="stiffness", shape=(n, n)))
        put(self, "mesh_direction",
            real_array(self.mesh_direction, name="mesh_direction", shape=(n,)))
        stiffness_table = np.atleast_1d(np.asarray(self.mesh_stiffness, dtype=float))
        n_phase = stiffness_table.shape[0]
        if stiffness_table.ndim != 1 or n_phase < 1:
            raise ValueError("mesh_stiffness must be a 1-D table with at least one entry")
        put(self, "mesh_stiffness",
            real_array(stiffness_table, name="mesh_stiffness", shape=(n_phase,)))
        put(self, "mesh_damping", real_array(
            np.broadcast_to(np.asarray(self.mesh_damping, dtype=float), (n_phase,)),
            name="mesh_damping", shape=(n_phase,)))
        mean = np.zeros(n) if self.mean_force is None else self.mean_force
        put(self, "mean_force", real_array(mean, name="mean_force", shape=(n,)))
        directions = np.zeros((0, n)) if self.friction_directions is None else np.atleast_2d(
            np.asarray(self.friction_directions, dtype=float))
        n_friction = directions.shape[0]
        put(self, "friction_directions", real_array(
            directions, name="friction_directions", shape=(n_friction, n)))
        weights = (np.zeros((n_friction, n_phase)) if self.friction_weights is None
                   else np.asarray(self.friction_weights, dtype=float))
        if weights.size == 0:
            weights = np.zeros((n_friction, n_phase))
        elif weights.ndim == 1:
            weights = weights[None, :]
        if weights.shape != (n_friction, n_phase):
            raise ValueError(
                f"friction_weights must have shape (n_friction, N_phase) = "
                f"({n_friction}, {n_phase}) to match friction_directions and mesh_stiffness, "
                f"got {weights.shape}"
            )
        put(self, "friction_weights",
            real_array(weights, name="friction_weights", shape=(n_friction, n_phase)))
        _choice(self.damping_mode, name="damping_mode", allowed=DAMPING_MODES)
        if not isinstance(self.coupling, CouplingHook):
            raise TypeError(
                "coupling must be a CouplingHook (no_coupling(), constant_friction(mu) or "
                f"CouplingHook(function=...)), got {self.coupling!r}"
            )
        _finite(self, "reference_stiffness")
        _finite(self, "half_backlash")
        if self.half_backlash < 0.0:
            raise ValueError(f"half_backlash must be >= 0 m, got {self.half_backlash}")

    def structure_fields(self) -> dict:
        """The fields declared here, by name (to build another problem on this structure)."""
        return {f.name: getattr(self, f.name) for f in fields(MeshStructure)}

    @property
    def n_dofs(self):
        """Number of DOFs n."""
        return self.mass.shape[0]

    @property
    def n_phase(self):
        """Steps per mesh period N_phase (length of the phase tables)."""
        return self.mesh_stiffness.shape[0]

    @property
    def n_friction(self):
        """Number of friction directions g_k."""
        return self.friction_directions.shape[0]


@dataclass(frozen=True, eq=False, kw_only=True)
class MeshOscillatorProblem(MeshStructure):
    """Linear structure + one backlash element + friction directions, on a fixed step grid.

    The fields of :class:`MeshStructure` (the structure and its mesh element), and:

    Parameters
    ----------
    time_step
        dt = T_mesh / N_phase [s].
    harmonics
        Harmonic forcing terms.
    coupling_mode
        ``"lagged"`` (hook from the previous step) or ``"fixed_point"`` (iterated).
    newmark_gamma, newmark_beta
        Newmark parameters; the modal kernel needs 1/2 and 1/4 (others run dense).
    fixed_point_rtol, fixed_point_atol, fixed_point_max_iterations
        Convergence test |P_i - P_(i-1)| <= atol + rtol |P_i| of the fixed-point coupling.
    """

    time_step: float
    harmonics: tuple[HarmonicForcing, ...] = ()
    coupling_mode: CouplingMode = "lagged"
    newmark_gamma: float = 0.5
    newmark_beta: float = 0.25
    fixed_point_rtol: float = 1e-10
    fixed_point_atol: float = 0.0
    fixed_point_max_iterations: int = 50

    def __post_init__(self):
        super().__post_init__()
        n = self.n_dofs
        harmonics = tuple(self.harmonics)
        for i, harmonic in enumerate(harmonics):
            if not isinstance(harmonic, HarmonicForcing):
                raise TypeError(f"harmonics[{i}] must be a HarmonicForcing, got {harmonic!r}")
            if harmonic.amplitude.shape != (n,):
                raise ValueError(
                    f"harmonics[{i}].amplitude must have shape ({n},), "
                    f"got {harmonic.amplitude.shape}"
                )
        object.__setattr__(self, "harmonics", harmonics)
        _choice(self.coupling_mode, name="coupling_mode", allowed=COUPLING_MODES)
        _finite(self, "time_step")
        if self.time_step <= 0.0:
            raise ValueError(f"time_step must be > 0 s, got {self.time_step}")
        if not (0.0 < self.newmark_beta and 0.0 < self.newmark_gamma):
            raise ValueError(
                f"newmark_gamma and newmark_beta must be > 0, got gamma={self.newmark_gamma}, "
                f"beta={self.newmark_beta}; use gamma=0.5, beta=0.25 (average acceleration)"
            )
        if int(self.fixed_point_max_iterations) < 1:
            raise ValueError("fixed_point_max_iterations must be >= 1")

    @property
    def is_trapezoidal(self):
        """True for gamma = 1/2, beta = 1/4 (the trapezoidal rule, basis invariant)."""
        return self.newmark_gamma == 0.5 and self.newmark_beta == 0.25

    @property
    def period_steps(self):
        """Common period of all phase tables and harmonics [steps] (lcm)."""
        period = self.n_phase
        for harmonic in self.harmonics:
            period = math.lcm(period, harmonic.period_steps)
        return period

    def external_force(self, step):
        """f_ext at absolute step ``step`` [N] (exact integer phase, no recurrence)."""
        force = np.array(self.mean_force, dtype=float)
        for harmonic in self.harmonics:
            m = step % harmonic.period_steps
            angle = 2.0 * np.pi * m / harmonic.period_steps
            force += (harmonic.amplitude.real * np.cos(angle)
                      - harmonic.amplitude.imag * np.sin(angle))
        return force

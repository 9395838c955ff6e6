"""Run-up and coast-down: Newmark at constant pinion angle per step (physics-free).

The non-stationary equations of motion

    M q'' + (C + Omega_1(t) G) q' + K q = f0 + sum_r Re((U_r (theta_r'^2 - i theta_r'')
                                       + T_r) e^{i theta_r}) - (P - k_ref delta) w - P sum a_k g_k

with theta_r = rho_r phi, phi the prescribed angle of rotor 1 (``SpeedProfile``), are
integrated with the trapezoidal rule (Newmark 1/2, 1/4) on steps of constant angle
Delta phi = 2 pi / (steps per revolution of rotor 1): the mesh phase j = n mod N_phase and
every rotor's angle are exact integers of the step, and the time step shrinks as the speed
rises.  What is held constant, and for how long (docs/numerics.md, "Run-up"):

- over a *segment* of U 2^k steps (U = ``segment_steps``; k > 0 where the step length
  changes by at most ``segment_tolerance`` over the longer segment, up to
  ``segment_growth`` U steps) the step length h_s, the mean of the exact h_n over the
  segment (the segment starts and ends at its exact times), and the speed-dependent hook
  parameters (film, friction and flash-temperature scales at the segment's mean speed
  Delta phi / h_s);
- over a *band* of segments (consecutive segments whose speed lies in one interval of
  ``band_width``) the eigenvectors of (M, C + Omega_b G, K), Omega_b the band's mean segment
  speed weighted by the segments' steps; the eigenvalues follow each segment's speed to first order
  (``integrate.runup_bands``; ``gyroscopic_update="none"`` holds them at Omega_b).

The forcing is exact at every step (speed and acceleration of the profile at the step's
exact time).  Two paths integrate the same discrete equations: the compiled modal kernel
(``kernels.runup``; an eigen-decomposition per band) and
``gearrotor.integrate.runup_reference.run_reference``, the plain dense NumPy trapezoidal
rule; they agree to round-off (tests/test_runup.py).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from gearrotor.integrate.coupling import CouplingHook
from gearrotor.integrate.errors import SimulationError
from gearrotor.integrate.problem import MeshOscillatorProblem, MeshStructure
from gearrotor.integrate.profile import SpeedProfile
from gearrotor.integrate.runup_bands import (
    UPDATES,
    band_plan,
    forcing_layout,
    from_band,
    segment_coefficients,
    to_band,
)
from gearrotor.integrate.state import MeshState
from gearrotor.integrate.statics import static_equilibrium
from gearrotor.kernels import layout as L
from gearrotor.kernels import runup as _kernel

METHODS = ("kernel", "reference")
DEFAULT_BAND_WIDTH = 1000.0 * math.pi / 30.0  #: 1000 rpm (docs/numerics.md section 12)
__all__ = ["METHODS", "UPDATES", "RotorForcing", "RunupOptions", "RunupProblem",
           "RunupResult", "Schedule", "forcing_inputs", "forcing_layout",
           "initial_runup_state", "run_runup", "schedule"]


@dataclass(frozen=True)
class RotorForcing:
    """The speed-following external forcing of one rotor.

    Parameters
    ----------
    unbalance : array_like of complex, shape (n,)
        U_r: the unbalance force per unit squared rotor speed [N s^2]: at constant speed the
        force is Re(U_r theta'^2 e^{i theta}).
    torque : array_like of complex, shape (n,)
        T_r: torque fluctuation amplitude Re(T_r e^{i theta}) [N m, N].
    speed_ratio : float
        |Omega_r / Omega_1| [-].
    revolution_steps : int
        Steps per revolution of this rotor (its angle theta_r = 2 pi m / N_r, m = n mod N_r).
    """

    unbalance: np.ndarray
    torque: np.ndarray
    speed_ratio: float
    revolution_steps: int

    def __post_init__(self):
        for name in ("unbalance", "torque"):
            value = np.array(getattr(self, name), dtype=complex, ndmin=1)
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        if not self.speed_ratio > 0 or int(self.revolution_steps) < 1:
            raise ValueError(f"speed_ratio must be > 0 and revolution_steps >= 1, got "
                             f"{self.speed_ratio!r}, {self.revolution_steps!r}")


@dataclass(frozen=True, eq=False, kw_only=True)
class RunupProblem(MeshStructure):
    """The non-stationary problem: linear part, mesh element, forcing and speed profile.

    The fields of :class:`~gearrotor.integrate.problem.MeshStructure` (``damping`` is C
    without the gyroscopic part; the steps per mesh period are the length of the phase
    tables), and ``gyroscopic``, G per unit speed of rotor 1 [N s^2/m] (C + Omega_1 G);
    ``profile``, the speed of rotor 1; ``revolution_steps``, the steps per revolution of
    rotor 1; ``rotors``, the forcing of each rotor.  ``hook_speed_slots`` are entries of the
    coupling's ``params`` that depend on the speed; ``hook_speed_values(speeds)`` returns
    them (shape (len(speeds), len(slots))) for speeds [rad/s].
    """

    gyroscopic: np.ndarray
    profile: SpeedProfile
    revolution_steps: int
    rotors: tuple[RotorForcing, ...] = ()
    hook_speed_slots: tuple[int, ...] = ()
    hook_speed_values: Callable | None = None

    def stationary(self, speed: float, time_step: float) -> MeshOscillatorProblem:
        """The stationary engine problem at speed Omega_1 (C + Omega_1 G, no harmonics)."""
        coupling = self.coupling
        if self.hook_speed_slots:
            params = np.array(coupling.params)
            params[list(self.hook_speed_slots)] = self.hook_speed_values(np.array([speed]))[0]
            coupling = CouplingHook(function=coupling.function, params=params,
                                    initial_state=coupling.initial_state, name=coupling.name)
        return MeshOscillatorProblem(
            **(self.structure_fields()
               | {"damping": self.damping + speed * self.gyroscopic, "coupling": coupling}),
            time_step=time_step)

    @property
    def step_angle(self) -> float:
        """Delta phi of rotor 1 per step [rad]."""
        return 2.0 * math.pi / self.revolution_steps


@dataclass(frozen=True)
class RunupOptions:
    """How the speed-dependent parts are held, what is recorded.

    Parameters
    ----------
    segment_steps : int
        U, the shortest segment: steps with one step length and one set of hook speed
        parameters (> 0).
    segment_growth : int
        Segments are U 2^k steps long, at most ``segment_growth`` U (a power of 2; 1: every
        segment has U steps).
    segment_tolerance : float
        A segment is longer than U only where the step length changes by at most this
        fraction over it [-] (docs/numerics.md section 12: the default from the convergence
        study of bench/runup.py).
    band_width : float
        Speed interval [rad/s] over which one eigenbasis is used (> 0).
    gyroscopic_update : {"first_order", "none"}
        Inside a band, "first_order" moves the eigenvalues with the segment's speed to first
        order (``integrate.runup_bands``); "none" holds the band's gyroscopic matrix.
    record_every : int
        Record every this many steps (absolute steps n with n % record_every == 0).
    record_dofs : tuple of int
        DOFs whose displacements are recorded.
    max_deflection : float or None
        Divergence bound on |delta| [m] (default 1e3 x the static deflection + backlash).
    """

    segment_steps: int = 64
    segment_growth: int = 16
    segment_tolerance: float = 4e-3
    band_width: float = DEFAULT_BAND_WIDTH
    record_every: int = 8
    record_dofs: tuple[int, ...] = ()
    max_deflection: float | None = None
    gyroscopic_update: str = "first_order"

    def __post_init__(self):
        if self.gyroscopic_update not in UPDATES:
            raise ValueError(f"gyroscopic_update must be one of {UPDATES}, got "
                             f"{self.gyroscopic_update!r}")
        if int(self.segment_steps) < 1:
            raise ValueError(f"segment_steps must be >= 1, got {self.segment_steps!r}")
        growth = int(self.segment_growth)
        if growth < 1 or growth & (growth - 1):
            raise ValueError(f"segment_growth must be a power of 2 (1, 2, 4, ...), got "
                             f"{self.segment_growth!r}")
        if not self.segment_tolerance >= 0:
            raise ValueError(f"segment_tolerance must be >= 0, got {self.segment_tolerance!r}")
        if not self.band_width > 0:
            raise ValueError(f"band_width must be > 0 rad/s, got {self.band_width!r}")
        if int(self.record_every) < 1:
            raise ValueError(f"record_every must be >= 1, got {self.record_every!r}")
        object.__setattr__(self, "record_dofs", tuple(int(d) for d in self.record_dofs))


@dataclass(frozen=True)
class Schedule:
    """Steps, segments and bands of a run."""

    n_steps: int
    segment_dt: np.ndarray  #: h_s of each segment [s]
    segment_speed: np.ndarray  #: Delta phi / h_s [rad/s]
    bands: tuple  #: (first segment, end segment, band speed [rad/s]) per band
    segment_start: np.ndarray  #: int64[n_segments + 1]: first step of each segment, then n_steps

    def whole_segments(self, steps: int) -> int:
        """The number of segments that end at or before step ``steps``."""
        return int(np.searchsorted(self.segment_start, steps, side="right")) - 1


def segment_lengths(change, growth: int, tolerance: float) -> np.ndarray:
    """Length (in base segments, a power of 2 <= ``growth``) of the segment at each start.

    ``change[s]`` is the relative change of the step length over base segment s.  Base
    segments are merged in aligned blocks of g = 2, 4, ... base segments where
    g max(change over the block) <= ``tolerance`` (the change over the merged segment); each
    base segment goes to its largest such block (the condition only weakens as g halves, so
    the blocks nest).  Returns the lengths of the merged segments in order.
    """
    n = change.size
    level = np.ones(n, dtype=np.int64)
    g = 2
    while g <= growth:
        m = n // g
        ok = change[:m * g].reshape(m, g).max(axis=1) * g <= tolerance
        level[:m * g][np.repeat(ok, g)] = g
        g *= 2
    starts = np.flatnonzero(np.arange(n) % level == 0)
    return level[starts]


def schedule(problem: RunupProblem, options: RunupOptions) -> Schedule:
    """Segments of U 2^k steps (a whole number of U) and the bands of one gyroscopic matrix."""
    u = int(options.segment_steps)
    n_base = int(problem.profile.total_angle / (problem.step_angle * u))
    if n_base < 1:
        raise ValueError(
            f"the profile turns rotor 1 by {problem.profile.total_angle:.3g} rad, less than one "
            f"segment of {u} steps; lengthen the profile or reduce segment_steps")
    base_times = problem.profile.time_at_angle(np.arange(n_base + 1) * (u * problem.step_angle))
    base_dt = np.diff(base_times)
    change = np.abs(np.diff(base_dt)) / base_dt[:-1]  # over one base segment, from s to s + 1
    change = np.append(change, change[-1:] if change.size else 0.0)
    lengths = segment_lengths(change, int(options.segment_growth),
                              float(options.segment_tolerance))
    first_base = np.concatenate([[0], np.cumsum(lengths)])
    times = base_times[first_base]
    dt = np.diff(times) / (lengths * u)
    speed = problem.step_angle / dt
    n_segments = lengths.size
    key = np.floor(speed / options.band_width).astype(np.int64)
    starts = np.concatenate([[0], np.flatnonzero(np.diff(key)) + 1])
    ends = np.concatenate([starts[1:], [n_segments]])
    # the band speed: the mean segment speed over the band's steps
    bands = tuple((int(a), int(b), float(np.average(speed[a:b], weights=lengths[a:b])))
                  for a, b in zip(starts, ends, strict=True))
    return Schedule(n_steps=n_base * u, segment_dt=dt, segment_speed=speed, bands=bands,
                    segment_start=(first_base * u).astype(np.int64))


def forcing_inputs(problem: RunupProblem, spec, step: int, speed: float, acceleration: float):
    """The real forcing scalars sigma_f at absolute step ``step`` (same as the kernel)."""
    values = np.empty(spec.shape[0])
    for f, (rotor, kind) in enumerate(spec):
        forcing = problem.rotors[rotor]
        angle = 2.0 * math.pi * (step % forcing.revolution_steps) / forcing.revolution_steps
        values[f] = _kernel.forcing_value(int(kind), forcing.speed_ratio * speed,
                                          forcing.speed_ratio * acceleration, math.cos(angle),
                                          math.sin(angle))
    return values


@dataclass
class RunupResult:
    """Records of a run: channels every ``record_every`` steps."""

    step: np.ndarray  #: absolute step of each record
    time: np.ndarray  #: [s]
    speed: np.ndarray  #: Omega_1 [rad/s]
    acceleration: np.ndarray  #: Omega_1' [rad/s^2]
    deflection: np.ndarray  #: delta [m]
    deflection_rate: np.ndarray  #: delta' [m/s]
    tooth_force: np.ndarray  #: P [N]
    regime: np.ndarray  #: contact regime code
    displacement: np.ndarray  #: (n_records, n_dofs) recorded DOFs
    final_state: MeshState
    separated_steps: int
    n_steps: int
    n_bands: int
    method: str
    seconds: float = 0.0
    kernel_seconds: float = 0.0

    @property
    def steps_per_second(self) -> float:
        """Steps over the whole run's wall time (set-up and eigen-decompositions included)."""
        return self.n_steps / self.seconds if self.seconds > 0 else float("nan")


def _state_angles(problem, first, count):
    steps = np.arange(first, first + count + 1)
    return problem.profile.state_at_angle(steps * problem.step_angle)


def initial_runup_state(problem: RunupProblem, options: RunupOptions) -> MeshState:
    """Static equilibrium under the mean force at the profile's first speed."""
    sched = schedule(problem, options)
    return static_equilibrium(problem.stationary(float(problem.profile.speeds[0]),
                                                 float(sched.segment_dt[0])))


def _sigma_nonlinear(problem, state):
    delta = float(problem.mesh_direction @ state.displacement)
    n_f = problem.n_friction
    sig = np.empty(1 + n_f)
    sig[0] = -(state.tooth_force - problem.reference_stiffness * delta)
    sig[1:] = -np.asarray(state.coupling[3:3 + n_f]) * state.tooth_force
    return sig


def _hook_table(problem, sched, a, b):
    if not problem.hook_speed_slots:
        return np.zeros((b - a, 0)), np.zeros(0, dtype=np.int64)
    values = np.asarray(problem.hook_speed_values(sched.segment_speed[a:b]), dtype=float)
    return (np.ascontiguousarray(values.reshape(b - a, len(problem.hook_speed_slots))),
            np.asarray(problem.hook_speed_slots, dtype=np.int64))


def run_runup(problem: RunupProblem, options: RunupOptions, *, method: str = "kernel",
              initial_state: MeshState | None = None, progress: Callable | None = None,
              until_step: int | None = None) -> RunupResult:
    """Integrate the run-up; ``method`` "kernel" (compiled modal) or "reference" (NumPy).

    ``progress(done_steps, total_steps)`` is called after every band (kernel) or segment
    (reference).  ``until_step`` stops after the last whole segment that ends at or before
    that step (default the whole profile).
    """
    import time as _time

    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    start_clock = _time.perf_counter()
    sched = schedule(problem, options)
    state = initial_state if initial_state is not None else initial_runup_state(problem,
                                                                               options)
    if state.step != 0:
        raise ValueError(f"a run-up starts at step 0 (the profile's start), got a state at "
                         f"step {state.step}")
    total = sched.n_steps if until_step is None else min(int(until_step), sched.n_steps)
    total = int(sched.segment_start[sched.whole_segments(total)])
    if method == "kernel":
        runner = _run_kernel
    else:
        from gearrotor.integrate.runup_reference import run_reference as runner
    result = runner(problem, options, sched, state, total, progress)
    result.seconds = _time.perf_counter() - start_clock
    return result


def _bound(problem, options, state):
    if options.max_deflection is not None:
        return float(options.max_deflection)
    return 1e3 * (abs(float(problem.mesh_direction @ state.displacement))
                  + problem.half_backlash + 1e-12)


def _records(options, n_steps):
    return n_steps // options.record_every + 1


def _finish(problem, options, rec_steps, chan, dofs, final, separated, total, n_bands,
            method, kernel_seconds=0.0):
    time, speed, acc = problem.profile.state_at_angle(rec_steps * problem.step_angle)
    return RunupResult(
        step=rec_steps, time=time, speed=speed, acceleration=np.broadcast_to(acc, time.shape)
        .astype(float), deflection=chan[0], deflection_rate=chan[1], tooth_force=chan[2],
        regime=chan[3].astype(np.int64), displacement=chan[4:4 + len(dofs)].T.copy(),
        final_state=final, separated_steps=int(separated), n_steps=int(total),
        n_bands=n_bands, method=method, kernel_seconds=kernel_seconds)


# ------------------------------------------------------------------------ kernel
def _kernel_for(hook):
    for function, kernel in _kernel.KNOWN_HOOKS:
        if hook is function:
            return kernel
    return lambda *args: _kernel.run_runup_generic(hook, *args)


def _band_inputs(problem, options, sched, first, end, band_speed):
    """What the kernel needs of one band besides the state (no state: run ahead)."""
    bp = band_plan(problem, options, band_speed, float(sched.segment_dt[first]))
    shifts = np.ascontiguousarray(sched.segment_speed[first:end] - band_speed)
    start = int(sched.segment_start[first])
    _, speeds, accs = _state_angles(problem, start, int(sched.segment_start[end]) - start)
    hook_values, slots = _hook_table(problem, sched, first, end)
    return (bp, shifts, np.ascontiguousarray(speeds, dtype=float),
            np.ascontiguousarray(np.broadcast_to(accs, speeds.shape), dtype=float),
            hook_values, slots)


def _run_kernel(problem, options, sched, state, total, progress):
    import time as _time

    dofs = np.asarray(options.record_dofs, dtype=np.int64)
    spec, _ = forcing_layout(problem)
    n_f = problem.n_friction
    ints = np.zeros(L.N_INTS, dtype=np.int64)
    ints[L.INT_N_PHASE] = problem.n_phase
    ints[L.INT_CONTACT_ONLY] = int(problem.damping_mode == "contact_only")
    ints[L.INT_RECORD_EVERY] = options.record_every
    reals = np.zeros(L.N_REALS)
    reals[L.REAL_K_REF] = problem.reference_stiffness
    reals[L.REAL_MAX_DEFLECTION] = _bound(problem, options, state)
    reals[L.REAL_NOMINAL_BACKLASH] = problem.half_backlash
    phase_tables = np.ascontiguousarray(np.vstack([problem.mesh_stiffness,
                                                   problem.mesh_damping]), dtype=float)
    hook_tables = problem.friction_weights
    hook_params = np.array(problem.coupling.params, dtype=float)
    f_index = np.zeros((len(problem.rotors), 2), dtype=np.int64)
    offset = 0
    table_parts = []
    for r, rotor in enumerate(problem.rotors):
        f_index[r] = offset, rotor.revolution_steps
        angle = 2.0 * math.pi * np.arange(rotor.revolution_steps) / rotor.revolution_steps
        table_parts.append(np.vstack([np.cos(angle), np.sin(angle)]))
        offset += rotor.revolution_steps
    f_table = (np.ascontiguousarray(np.hstack(table_parts)) if table_parts
               else np.zeros((2, 1)))
    f_ratio = np.array([rotor.speed_ratio for rotor in problem.rotors], dtype=float)
    kernel = _kernel_for(problem.coupling.function)
    capacity = _records(options, total)
    records = np.zeros((4 + dofs.size, capacity))
    status = np.zeros(L.N_STATUS, dtype=np.int64)
    status_value = np.zeros(2)
    q, v = state.displacement.copy(), state.velocity.copy()
    w = problem.mesh_direction
    scalars = np.concatenate([[state.tooth_force, w @ q, w @ v, state.regime],
                              np.asarray(state.coupling, dtype=float)])
    hook_state = np.array(state.hook_state, dtype=float)
    scratch = np.zeros((3, max(3 + n_f, hook_state.size, 1)))
    counters = np.zeros(1 + len(problem.rotors), dtype=np.int64)
    n = 0
    n_recorded = 0
    rec_steps = []
    first_record = np.zeros((4 + dofs.size,))
    first_record[:4] = (scalars[L.STATE_DEFLECTION], scalars[L.STATE_DEFLECTION_RATE],
                        scalars[L.STATE_TOOTH_FORCE], scalars[L.STATE_REGIME])
    first_record[4:] = q[dofs]
    separated = 0
    n_bands = 0
    kernel_seconds = 0.0
    _, s0, a0 = problem.profile.state_at_angle(0.0)
    sigma = np.concatenate([_sigma_nonlinear(problem, state),
                            forcing_inputs(problem, spec, 0, float(s0), float(a0))])
    # band b + 1 (eigen-decomposition, per-step speeds, tables) is prepared in a thread
    # while the kernel, compiled without the GIL, runs band b
    last = sched.whole_segments(total)
    bands = [(first, min(end, last), speed) for first, end, speed in sched.bands
             if first < last]
    lengths = np.diff(sched.segment_start)
    pool = ThreadPoolExecutor(max_workers=1)
    try:
        pending = pool.submit(_band_inputs, problem, options, sched, *bands[0]) if bands else None
        for index, (first, end, band_speed) in enumerate(bands):
            n_bands += 1
            bp, shifts, speeds, accs, hook_values, slots = pending.result()
            if index + 1 < len(bands):
                pending = pool.submit(_band_inputs, problem, options, sched, *bands[index + 1])
            h0 = float(sched.segment_dt[first])
            zeta, rigid = to_band(bp, q, v, sigma, h0, float(shifts[0]))
            count = int(sched.segment_start[end] - sched.segment_start[first])
            model = _kernel.RunupModel(
                ints=ints, reals=reals, phase_tables=phase_tables,
                forcing_spec=spec, forcing_index=f_index, forcing_table=f_table,
                forcing_ratio=f_ratio, speed=speeds, acceleration=accs,
                segment_dt=np.ascontiguousarray(sched.segment_dt[first:end]),
                segment_length=np.ascontiguousarray(lengths[first:end]),
                segment_shift=shifts,
                segment_hook=hook_values, hook_slots=slots, hook_params=hook_params,
                hook_tables=hook_tables, **bp.model_arrays)
            kstate = _kernel.RunupState(zeta=zeta, rigid=rigid, scalars=scalars, sigma=sigma,
                                        counters=counters, hook_state=hook_state, work=scratch)
            work = segment_coefficients(bp, h0, float(shifts[0]), dofs.size)
            # the kernel writes from column n_recorded on (the whole array: one contiguous
            # layout, one compiled signature)
            status[L.STATUS_N_RECORDED] = n_recorded
            clock = _time.perf_counter()
            kernel(model, kstate, work, records, status, status_value, count)
            kernel_seconds += _time.perf_counter() - clock
            if status[L.STATUS_CODE] != L.CODE_OK:
                raise SimulationError(
                    f"run-up kernel stopped at step {status[L.STATUS_STEP]} (code "
                    f"{status[L.STATUS_CODE]}, deflection {status_value[0]:.6g} m, force "
                    f"{status_value[1]:.6g} N) in the band at {band_speed:.6g} rad/s")
            got = int(status[L.STATUS_N_RECORDED]) - n_recorded
            every = options.record_every
            rec_steps.extend(range((n // every + 1) * every, n + count + 1, every)[:got])
            n_recorded += got
            n += count
            h_last = float(sched.segment_dt[end - 1])
            q, v = from_band(bp, zeta, rigid, sigma, h_last, float(shifts[-1]))
            if progress is not None:
                progress(n, total)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    separated = int(status[L.STATUS_SEPARATED])
    final = MeshState(step=n, displacement=q, velocity=v,
                      tooth_force=float(scalars[L.STATE_TOOTH_FORCE]),
                      coupling=scalars[L.STATE_COUPLING:].copy(), hook_state=hook_state.copy(),
                      regime=int(scalars[L.STATE_REGIME]))
    chan = np.hstack([first_record[:, None], records[:, :n_recorded]])
    steps = np.array([0] + rec_steps, dtype=np.int64)
    return _finish(problem, options, steps, chan, list(dofs), final, separated, n, n_bands,
                   "kernel", kernel_seconds)

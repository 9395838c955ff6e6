"""Entry points: prepare, integrate, advance and the vector form for Lyapunov estimators."""

import math
import time as _time
from dataclasses import dataclass

import numpy as np

from gearrotor.integrate import dense as _dense
from gearrotor.integrate import eigenbasis as _eigen
from gearrotor.integrate.coupling import no_coupling
from gearrotor.integrate.errors import SimulationError
from gearrotor.integrate.linear import unstable_modes
from gearrotor.integrate.newmark import run_reference
from gearrotor.integrate.problem import MeshOscillatorProblem
from gearrotor.integrate.recording import (
    IntegrationResult,
    Recording,
    RunDiagnostics,
    Samples,
    Schedule,
)
from gearrotor.integrate.state import MeshState, state_from_vector
from gearrotor.kernels import layout as L
from gearrotor.kernels.modal import KernelOutput
from gearrotor.kernels.specialize import kernel_set

METHODS = ("kernel", "dense", "reference")
DEFAULT_PROGRESS_EVERY = 1_000_000


@dataclass(frozen=True, eq=False)
class PreparedProblem:
    """A problem with its step data built once (eigenbasis or dense inverse).

    Reuse it for many runs of the same problem (sweeps with continuation, Lyapunov
    intervals): ``integrate(prepared, ...)`` skips the set-up.
    """

    problem: MeshOscillatorProblem
    method: str  #: "modal", "dense" or "reference" (what actually runs)
    requested: str  #: the method asked for
    fallback_reason: str | None
    plan: object  #: eigenbasis.ModalPlan for "modal", else None


def prepare(problem, *, method="kernel", max_condition=_eigen.DEFAULT_MAX_CONDITION):
    """Build the step data of ``problem`` for ``method``.

    Parameters
    ----------
    method
        ``"kernel"``: the compiled modal kernel, or the compiled dense kernel with a
        ``fallback_reason`` when the eigenbasis cannot be used (gamma/beta not 1/2, 1/4;
        defective or ill-conditioned eigenvectors; non-symmetric M);
        ``"dense"``: the compiled dense kernel; ``"reference"``: the NumPy reference.
    max_condition
        Largest accepted 1-norm condition number of the eigenvector matrix [-].
    """
    if isinstance(problem, PreparedProblem):
        return problem
    if not isinstance(problem, MeshOscillatorProblem):
        raise TypeError(f"problem must be a MeshOscillatorProblem, got {type(problem).__name__}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if method == "reference":
        return PreparedProblem(problem, "reference", method, None, None)
    if method == "dense":
        return PreparedProblem(problem, "dense", method, None, None)
    basis, reason = _eigen.modal_basis(problem, max_condition=max_condition)
    if basis is None:
        return PreparedProblem(problem, "dense", method, reason, None)
    return PreparedProblem(problem, "modal", method, None, _eigen.modal_plan(problem, basis))


def _deflection_bound(problem, state):
    scale = max(problem.half_backlash, abs(problem.mesh_direction @ state.displacement))
    k_max = max(problem.reference_stiffness, float(np.max(np.abs(problem.mesh_stiffness))))
    if k_max > 0.0:
        force = np.linalg.norm(problem.mean_force) + sum(
            np.linalg.norm(h.amplitude) for h in problem.harmonics)
        scale = max(scale, force * np.linalg.norm(problem.mesh_direction) / k_max,
                    abs(state.tooth_force) / k_max)
    return 1e4 * max(scale, 1e-300)


def _options(problem, schedule, bound):
    ints = np.zeros(L.N_INTS, dtype=np.int64)
    ints[L.INT_N_PHASE] = problem.n_phase
    ints[L.INT_CONTACT_ONLY] = problem.damping_mode == "contact_only"
    ints[L.INT_FIXED_POINT] = problem.coupling_mode == "fixed_point"
    ints[L.INT_MAX_ITER] = problem.fixed_point_max_iterations
    ints[L.INT_RECORD_EVERY] = schedule.record_every
    ints[L.INT_RECORD_FIRST] = schedule.record_first
    ints[L.INT_POINCARE_FIRST] = schedule.poincare_first
    reals = np.zeros(L.N_REALS)
    reals[L.REAL_DT] = problem.time_step
    reals[L.REAL_K_REF] = problem.reference_stiffness
    reals[L.REAL_FP_RTOL] = problem.fixed_point_rtol
    reals[L.REAL_FP_ATOL] = problem.fixed_point_atol
    reals[L.REAL_MAX_DEFLECTION] = bound
    reals[L.REAL_NOMINAL_BACKLASH] = problem.half_backlash
    return ints, reals


def _outputs(schedule, n_dofs):
    n_channels = L.N_CHANNEL_BASE + 2 * n_dofs
    capacity = schedule.record_steps().size
    p_capacity = max([schedule.poincare_steps(s).size for s in schedule.strides], default=0)
    return KernelOutput(
        records=np.zeros((n_channels, capacity)),
        poincare=np.zeros((len(schedule.strides), n_channels, p_capacity)),
        poincare_count=np.zeros(len(schedule.strides), dtype=np.int64),
        status=np.zeros(L.N_STATUS, dtype=np.int64),
        status_value=np.full(2, np.nan),
        section_next=np.zeros(len(schedule.strides), dtype=np.int64),
    )


_QUANTITY = {
    L.CODE_NONFINITE: "deflection/tooth force is not finite",
    L.CODE_DEFLECTION_BOUND: "|deflection| exceeds the divergence bound",
    L.CODE_NO_SOLUTION: "the mesh equation of the step has no admissible root",
    L.CODE_FIXED_POINT: "the fixed-point coupling did not converge",
    L.CODE_BAD_COUPLING: "the coupling hook returned a non-finite or negative value",
}


def _raise_for_status(prepared, out, bound):
    code = int(out.status[L.STATUS_CODE])
    if code == L.CODE_OK:
        return
    problem = prepared.problem
    step = int(out.status[L.STATUS_STEP])
    t = step * problem.time_step
    value = float(out.status_value[0])
    quantity = _QUANTITY.get(code, f"kernel status {code}")
    causes = []
    if problem.n_dofs <= 600:
        n_unstable, max_real = unstable_modes(problem.mass, problem.damping, problem.stiffness)
        if n_unstable:
            causes.append(
                f"the linear part has {n_unstable} eigenvalue(s) with positive real part "
                f"(max Re lambda = {max_real:.3g} 1/s), i.e. negative damping: check the "
                "damping matrix (bearing/mesh damping signs, gyroscopic terms)")
    if np.any(problem.mesh_damping < 0) or np.any(problem.mesh_stiffness < 0):
        causes.append("mesh_damping or mesh_stiffness has negative entries: make the "
                      "tables >= 0")
    if code == L.CODE_FIXED_POINT:
        causes.append(
            f"remedy: reduce time_step, raise fixed_point_max_iterations "
            f"(now {problem.fixed_point_max_iterations}) or use coupling_mode='lagged'")
    elif code == L.CODE_BAD_COUPLING:
        causes.append(f"remedy: fix the coupling hook {problem.coupling.name!r} (b_eff, "
                      "stiffness and damping factors must be finite and >= 0)")
    else:
        if problem.coupling_mode == "lagged" and problem.coupling.name != "none":
            causes.append("the lagged coupling may be unstable at this step: use "
                          "coupling_mode='fixed_point' or a smaller time_step")
        causes.append(
            f"remedy: reduce time_step (now {problem.time_step:.3g} s, N_phase = "
            f"{problem.n_phase} steps per mesh period) or check the forcing; the "
            f"divergence bound is {bound:.3g} m (integrate(..., max_deflection=...))")
    message = (f"step {step} (t = {t:.6g} s): {quantity} (deflection = {value:.4g} m, "
               f"method = {prepared.method}); likely cause: " + "; ".join(causes))
    raise SimulationError(message, step=step, time=t, quantity=quantity, value=value)


def integrate(
    problem, *, initial_state, n_steps, record=None, method="kernel", progress=None,
    progress_every=DEFAULT_PROGRESS_EVERY, max_deflection=None,
):
    """Integrate ``n_steps`` Newmark steps from ``initial_state``.

    Parameters
    ----------
    problem
        A MeshOscillatorProblem, or a PreparedProblem from :func:`prepare` (then
        ``method`` must be left at its default or equal the prepared request).
    initial_state
        A MeshState: ``static_equilibrium(...)``, ``initial_state(...)`` or the
        ``final_state`` of an earlier run (continuation is exact).
    n_steps
        Number of steps [-].
    record
        Recording options; None (default) records nothing but the final state.
    method
        ``"kernel"`` (modal, dense fallback), ``"dense"`` or ``"reference"``.
    progress
        Callable ``progress(steps_done, n_steps)``, called every ``progress_every`` steps.
    max_deflection
        Divergence bound on |delta| [m]; default 1e4 times the response scale.

    Raises
    ------
    SimulationError
        NaN, divergence, an unsolvable step or a failed coupling, naming the step.
    """
    if isinstance(problem, PreparedProblem):
        if method not in ("kernel", problem.requested):
            raise ValueError(
                f"method={method!r} conflicts with the PreparedProblem built for "
                f"{problem.requested!r}: call prepare(problem, method={method!r}) instead")
        prepared = problem
    else:
        prepared = prepare(problem, method=method)
    problem = prepared.problem
    nothing = record is None
    record = Recording() if nothing else record
    if not isinstance(initial_state, MeshState):
        raise TypeError("initial_state must be a MeshState (static_equilibrium, "
                        "initial_state or a result's final_state)")
    if initial_state.displacement.shape != (problem.n_dofs,):
        raise ValueError(f"initial_state has {initial_state.displacement.size} DOFs, the "
                         f"problem {problem.n_dofs}")
    n_steps = int(n_steps)
    if n_steps < 0:
        raise ValueError(f"n_steps must be >= 0, got {n_steps}")
    if any(d < 0 or d >= problem.n_dofs for d in record.dofs):
        raise ValueError(f"record.dofs must lie in [0, {problem.n_dofs}), got {record.dofs}")
    schedule = Schedule.of(record, first_step=initial_state.step, n_steps=n_steps)
    if nothing:  # no time series, no sections: only the final state
        never = initial_state.step + n_steps + 1
        schedule = Schedule(initial_state.step, n_steps, never, 1, never, ())
    bound = _deflection_bound(problem, initial_state) if max_deflection is None \
        else float(max_deflection)
    out = _outputs(schedule, len(record.dofs))
    chunk = max(int(progress_every), 1)
    started = _time.perf_counter()
    if prepared.method == "reference":
        final = run_reference(problem, initial_state, schedule, out, dofs=record.dofs,
                              bound=bound, progress=progress, progress_every=chunk)
        _raise_for_status(prepared, out, bound)
    else:
        final = _run_compiled(prepared, initial_state, schedule, record, out, bound,
                              progress, chunk)
    elapsed = _time.perf_counter() - started
    n_dofs = len(record.dofs)
    steps = schedule.record_steps()
    samples = Samples.from_channels(out.records, steps, dt=problem.time_step,
                                    n_phase=problem.n_phase, n_dofs=n_dofs)
    sections = {}
    for s, stride in enumerate(schedule.strides):
        sections[stride] = Samples.from_channels(
            out.poincare[s], schedule.poincare_steps(stride), dt=problem.time_step,
            n_phase=problem.n_phase, n_dofs=n_dofs)
    st = out.status
    diagnostics = RunDiagnostics(
        grazing_steps=int(st[L.STATUS_GRAZING]), tensile_rejections=int(st[L.STATUS_TENSILE]),
        tie_breaks=int(st[L.STATUS_TIE]), separated_steps=int(st[L.STATUS_SEPARATED]),
        fixed_point_iterations=int(st[L.STATUS_ITERATIONS]))
    return IntegrationResult(
        samples=samples, poincare=sections, dofs=record.dofs, final_state=final,
        n_steps=n_steps, steps_per_second=n_steps / elapsed if elapsed > 0 else math.inf,
        method=prepared.method, fallback_reason=prepared.fallback_reason,
        diagnostics=diagnostics)


def _run_compiled(prepared, state, schedule, record, out, bound, progress, chunk):
    problem = prepared.problem
    ints, reals = _options(problem, schedule, bound)
    kernels = kernel_set(problem.coupling.function)
    # writable contiguous copies: read-only arrays are a different numba type
    hook_params = np.array(problem.coupling.params, dtype=float)
    hook_tables = np.array(problem.friction_weights, dtype=float)
    width = max(3 + problem.n_friction, problem.coupling.initial_state.size, 1)
    if prepared.method == "modal":
        model = _eigen.pack_modal_model(
            problem, prepared.plan, ints=ints, reals=reals, dofs=record.dofs,
            hook_params=hook_params, hook_tables=hook_tables, strides=schedule.strides)
        kstate = _eigen.to_modal_state(problem, prepared.plan, state, work_width=width)
        if problem.coupling_mode == "fixed_point":
            runner = kernels.modal_fixed_point
        elif problem.n_friction and problem.coupling.function is not no_coupling().function:
            runner = (kernels.modal_lagged_friction3 if problem.n_friction <= 3
                      else kernels.modal_lagged_friction)
        else:  # the "none" hook writes a_k = 0: the friction inputs vanish exactly
            runner = kernels.modal_lagged
    else:
        model = _dense.pack_dense_model(
            problem, ints=ints, reals=reals, dofs=record.dofs, hook_params=hook_params,
            hook_tables=hook_tables, strides=schedule.strides)
        kstate = _dense.to_dense_state(problem, state, work_width=width)
        runner = (kernels.dense_fixed_point if problem.coupling_mode == "fixed_point"
                  else kernels.dense_lagged)
    done = 0
    first = True
    while first or done < schedule.n_steps:
        steps = min(chunk, schedule.n_steps - done)
        runner(model, kstate, out, steps, first)
        first = False
        _raise_for_status(prepared, out, bound)
        done += steps
        if not all(np.all(np.isfinite(a)) for a in kstate[:2]):
            out.status[L.STATUS_CODE] = L.CODE_NONFINITE
            out.status[L.STATUS_STEP] = kstate.counters[0]
            _raise_for_status(prepared, out, bound)
        if progress is not None and steps:
            progress(done, schedule.n_steps)
    if prepared.method == "modal":
        return _eigen.from_modal_state(problem, prepared.plan, kstate)
    physical, sc = kstate.physical, kstate.scalars
    return MeshState(step=int(kstate.counters[0]), displacement=physical[0].copy(),
                     velocity=physical[1].copy(), tooth_force=sc[L.STATE_TOOTH_FORCE],
                     coupling=sc[L.STATE_COUPLING:].copy(),
                     hook_state=kstate.hook_state.copy(), regime=int(sc[L.STATE_REGIME]))


def advance(problem, state, n_steps, *, method="kernel"):
    """The state after ``n_steps`` steps from ``state`` (nothing recorded)."""
    return integrate(problem, initial_state=state, n_steps=n_steps, method=method).final_state


def _steps_of(problem, duration):
    n = round(duration / problem.time_step)
    if n <= 0 or abs(n * problem.time_step - duration) > 1e-9 * abs(duration):
        raise ValueError(f"duration {duration!r} s is not a positive whole number of time "
                         f"steps (dt = {problem.time_step!r} s)")
    return n


def make_advance(problem, *, method="kernel"):
    """``advance(state, duration) -> state`` on MeshState objects, for chaos indicators.

    ``duration`` [s] must be a whole number of time steps. The state carries its step, so
    the phase of every table and harmonic is right for any duration; with
    ``MeshState.to_vector`` / ``from_vector`` this is the object form expected by
    ``gearrotor.analysis.chaos.largest_lyapunov_two_trajectory``. The step data are
    prepared once.
    """
    prepared = prepare(problem, method=method)

    def advance_by(state, duration):
        return advance(prepared, state, _steps_of(prepared.problem, duration))

    return advance_by


class VectorAdvance:
    """``advance(vector, duration) -> vector`` on plain vectors (no clock in the vector).

    The vector is ``MeshState.to_vector()``: [q, v, P, coupling values, hook state]. The
    system is non-autonomous (phase tables, harmonics), so every call starts at the same
    absolute step ``start_step`` and ``duration`` must be a whole number of the common
    period ``period_steps * dt`` of all tables and harmonics: then the phase at the start of
    every interval is the same. Prefer :func:`make_advance` on MeshState objects, which
    carry their step and accept any whole number of steps.
    """

    def __init__(self, problem, *, start_step=0, method="kernel"):
        self.prepared = prepare(problem, method=method)
        self.start_step = int(start_step)
        self.period_steps = self.prepared.problem.period_steps

    def steps_of(self, duration):
        problem = self.prepared.problem
        n = _steps_of(problem, duration)
        if n % self.period_steps:
            raise ValueError(
                f"duration {duration!r} s = {n} steps is not a multiple of the common period "
                f"of the phase tables and harmonics ({self.period_steps} steps = "
                f"{self.period_steps * problem.time_step!r} s): use a multiple of it, or "
                "advance MeshState objects with make_advance(problem)")
        return n

    def __call__(self, vector, duration):
        n = self.steps_of(duration)
        problem = self.prepared.problem
        state = state_from_vector(problem, vector, step=self.start_step)
        return advance(self.prepared, state, n).to_vector()

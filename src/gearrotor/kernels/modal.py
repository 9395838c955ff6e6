"""Compiled Newmark (trapezoidal) kernel in the complex eigenbasis of the linear part.

With gamma = 1/2, beta = 1/4 Newmark is the trapezoidal rule on the first-order form, so in
the eigenbasis of the elastic first-order matrix it is the per-mode scalar recurrence

    eta_i(n+1) = A_i eta_i(n) + B_i sum_m psi_mi (sigma_m(n) + sigma_m(n+1)),
    A_i = (1 + h lambda_i / 2) / (1 - h lambda_i / 2),  B_i = (h / 2) / (1 - h lambda_i / 2),

driven only by the scalar nonlinear inputs sigma_0 = -(P - k_ref delta) (along w) and
sigma_k = -a_k P (along the friction directions g_k). The kernel carries
zeta = eta - B sum_m psi_m sigma_m, for which one pass per step suffices:

    zeta(n+1) = A zeta(n) + sum_m G_m sigma_m(n),   G_m = (A + 1) B psi_m.

The response to the harmonic external forcing is the exact discrete periodic particular
solution, added from per-harmonic tables; rigid-body modes (zero eigenvalue, Jordan block)
are integrated as trapezoidal double integrators. The builder is
``gearrotor.integrate.eigenbasis``; the layout of the packed arrays is in ``layout``.
"""

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from gearrotor.kernels import common
from gearrotor.kernels import layout as L
from gearrotor.kernels.modal_update import ROW_A, ROW_G, ROW_W, ROW_WV, modal_update

# rows of ModalModel.modes: the table of the per-mode update (one contiguous table, so that
# the update takes two arrays, the table and zeta, instead of eighteen rows)
MODE_A = ROW_A  #: re, im of A_i
MODE_W = ROW_W  #: re, im of the deflection weights (2 for a conjugate pair, 1 for a real mode)
MODE_WV = ROW_WV  #: re, im of the deflection-rate weights
MODE_G = ROW_G  #: re, im of G_0 (input along w), then G_k at MODE_G + 2 k (zero rows if unused)
# rows of ModalModel.harmonic_coef / harmonic_mean
HROW_DEFLECTION = 0
HROW_RATE = 1
HROW_RIGID = 2  #: one row per rigid coordinate (its external acceleration input)
# then one row per recorded displacement, then one per recorded velocity
MAX_FUSED_FRICTION = 4  #: friction inputs of the fused sweep (more: not supported)
N_MODE_ROWS = MODE_G + 2 * (1 + MAX_FUSED_FRICTION)


class ModalModel(NamedTuple):
    """Constant packed data of the modal kernel (built by integrate.eigenbasis)."""

    ints: np.ndarray  #: int64[N_INTS]
    reals: np.ndarray  #: float64[N_REALS]
    phase_tables: np.ndarray  #: float64[2, n_phase]: k_j, c_j
    modes: np.ndarray  #: float64[N_MODE_ROWS, n_modes]: A, W, WV, G_0..G_4 (re, im rows)
    friction_chi: np.ndarray  #: float64[2, n_friction]: instantaneous delta, rate gains
    rigid_gain: np.ndarray  #: float64[n_rigid, 1 + n_friction]: acceleration per sigma_m
    rigid_out: np.ndarray  #: float64[n_rigid]: w^T phi_r
    harmonic_index: np.ndarray  #: int64[n_harm, 2]: table offset, period N_r
    harmonic_table: np.ndarray  #: float64[2, sum N_r]: cos, sin of 2 pi m / N_r
    harmonic_coef: np.ndarray  #: float64[n_rows, n_harm, 2]
    harmonic_mean: np.ndarray  #: float64[n_rows]
    record_modes: np.ndarray  #: float64[4 n_dof, n_modes]: q re, q im, v re, v im per DOF
    record_chi: np.ndarray  #: float64[2 n_dof, 1 + n_friction]
    record_rigid: np.ndarray  #: float64[n_dof, n_rigid]
    hook_params: np.ndarray  #: float64[:]
    hook_tables: np.ndarray  #: float64[n_friction, n_phase]
    poincare_strides: np.ndarray  #: int64[n_sections]


class ModalState(NamedTuple):
    """Mutable state of the modal kernel, updated in place."""

    zeta: np.ndarray  #: float64[2, n_modes]
    rigid: np.ndarray  #: float64[3, n_rigid]: rho, rho', rho'' (total input at step n)
    scalars: np.ndarray  #: float64[4 + 3 + n_friction]
    counters: np.ndarray  #: int64[1 + n_harm]
    hook_state: np.ndarray  #: float64[n_hook_state]
    work: np.ndarray  #: float64[4, max(3 + n_friction, n_hook_state, 4)] scratch:
    #: coupling result, coupling trial, new hook state, friction inputs sigma_k


class KernelOutput(NamedTuple):
    """Preallocated outputs shared by both kernels."""

    records: np.ndarray  #: float64[n_channels, capacity]
    poincare: np.ndarray  #: float64[n_sections, n_channels, capacity]
    poincare_count: np.ndarray  #: int64[n_sections]
    status: np.ndarray  #: int64[N_STATUS]
    status_value: np.ndarray  #: float64[2]
    section_next: np.ndarray  #: int64[n_sections]: next Poincare step of each section


# Performance rules for this file (numba 0.68, each measured on this loop):
# - unpack every array before the step loop: a namedtuple attribute, a row view or a
#   namedtuple passed to a call inside the loop costs a reference-count pair per array;
# - no early exit from the loop or from helpers (it defeats the reference-count pruning);
# - no call with array arguments on a branch that the compile-time flags do not prune
#   (its mere presence made a step 5x slower);
# - the per-mode update is one fused pass over the modes (see below).


# The per-mode update (16 multiply-adds per mode with three friction inputs, 137 modes in
# the example) is kernels.modal_update.modal_update, shared with the run-up kernel: one
# compiled version per number of inputs (the tuple's length), so the row count is a
# compile-time constant (zero rows for unused inputs cost ~20 % per input).  Measured on the
# example (numba 0.68, AVX2 code): the three-input pass over one table ~1.5x faster than the
# former four-input sweep of eighteen row arrays without 'contract'; the shared update
# against the three functions it replaced in docs/performance.md (bench/kernel_ab.py).


@njit(cache=True)
def _record(target, column, sc, counters, zeta, rigid, record_modes, record_chi,
            record_rigid, harmonic_index, harmonic_table, harmonic_coef, harmonic_mean,
            sig0, sigma_friction, n_friction):
    """Write the channels of the current state into target[:, column]."""
    common.record_mesh_channels(target, column, sc)
    n_dof = record_rigid.shape[0]
    n_rigid = record_rigid.shape[1]
    base = HROW_RIGID + n_rigid
    for d in range(n_dof):
        for kind in range(2):  # 0 displacement, 1 velocity
            value = common.harmonic_sum(base + kind * n_dof + d, harmonic_mean,
                                        harmonic_coef, harmonic_index, harmonic_table, counters)
            for r in range(n_rigid):
                value += record_rigid[d, r] * rigid[kind, r]
            row = 4 * d + 2 * kind
            for i in range(zeta.shape[1]):
                value += record_modes[row, i] * zeta[0, i] - record_modes[row + 1, i] * zeta[1, i]
            chi_row = 2 * d + kind
            value += record_chi[chi_row, 0] * sig0
            for k in range(n_friction):
                value += record_chi[chi_row, 1 + k] * sigma_friction[k]
            target[L.N_CHANNEL_BASE + kind * n_dof + d, column] = value


@njit(cache=True)
def _record_sections(n, poincare, poincare_count, section_next, strides, sc, counters,
                     zeta, rigid, record_modes, record_chi, record_rigid, harmonic_index,
                     harmonic_table, harmonic_coef, harmonic_mean, sig0, sigma_friction,
                     n_friction):
    """Write step n into every Poincare section that is due at n."""
    for s in range(strides.shape[0]):
        if n == section_next[s]:
            column = poincare_count[s]
            if column < poincare.shape[2]:
                _record(poincare[s], column, sc, counters, zeta, rigid, record_modes,
                        record_chi, record_rigid, harmonic_index, harmonic_table,
                        harmonic_coef, harmonic_mean, sig0, sigma_friction, n_friction)
                poincare_count[s] = column + 1
            section_next[s] += strides[s]


@njit(cache=True, inline="always")
def _nonlinear_inputs(scalars, k_ref, sigma_friction, n_friction):
    p = scalars[L.STATE_TOOTH_FORCE]
    for k in range(n_friction):
        sigma_friction[k] = -scalars[L.STATE_COUPLING + 3 + k] * p
    return -(p - k_ref * scalars[L.STATE_DEFLECTION])


@njit(cache=True, inline="always")
def _run_body(hook, model, state, out, n_steps, record_start, friction_inputs, fixed_point):
    """Advance ``state`` by ``n_steps`` Newmark steps; status in ``out.status``.

    ``friction_inputs`` (0, 3 or MAX_FUSED_FRICTION: the friction inputs the sweep carries,
    at least the problem's n_friction) and ``fixed_point`` are compile-time constants of
    the wrappers.
    """
    (ints, reals, phase_tables, friction_chi, harmonic_index, harmonic_table, hook_params,
     hook_tables, sc, counters, hook_state, work, status, status_value,
     section_next) = common.shared_arrays(model, state, out)
    h, k_ref, bound, nominal_backlash, n_phase, every = common.step_constants(ints, reals)
    modes = model.modes
    rigid_gain = model.rigid_gain
    rigid_out = model.rigid_out
    harmonic_coef = model.harmonic_coef
    harmonic_mean = model.harmonic_mean
    strides = model.poincare_strides
    record_modes = model.record_modes
    record_chi = model.record_chi
    record_rigid = model.record_rigid
    zeta = state.zeta
    rigid = state.rigid
    records = out.records
    poincare = out.poincare
    poincare_count = out.poincare_count
    n_rigid = rigid_out.shape[0]
    n_friction = friction_chi.shape[1]
    cpl_new, cpl_trial, hook_new = common.coupling_views(work, 0, n_friction, hook_state.shape[0])
    sigma_friction = work[3]  # entries beyond n_friction stay zero
    code = L.CODE_OK
    sig0 = _nonlinear_inputs(sc, k_ref, sigma_friction, n_friction)
    n0 = counters[0]
    start = n0 if record_start else n0 + 1
    next_record = common.next_sample_steps(start, ints, strides, section_next)
    n_dof = record_rigid.shape[0]
    capacity = records.shape[1]
    # One record block for the initial state and every accepted step: with record_start
    # the first pass of the loop only records the initial state; every other pass takes
    # one step and records its state when it is due.  Measured as fast as the two written-
    # out copies it replaced, where one helper called from both places made the loop
    # 1.13-1.89x slower (bench/kernel_ab.py, docs/performance.md).
    unrecorded = record_start  # an accepted state (step counters[0]) not yet recorded
    step = 0
    while (step < n_steps or unrecorded) and code == L.CODE_OK:
        if not unrecorded:
            step += 1
            # lagged coupling for step n+1 from the accepted state at n
            # The hook call, the mesh solve and its checks and the update of the mesh state of
            # this loop are written out, not taken from common.next_step_coupling, solve_step,
            # checked_step and accept_mesh_state as the dense kernel does: with those calls the
            # loop was 1.14-1.22x slower (median ns per step over 9-15 alternating pairs of
            # bench/kernel_ab.py, 2026-12-20; written out: 1.01x), see docs/performance.md.
            n1 = counters[0] + 1
            j1 = n1 % n_phase
            hook(sc[L.STATE_TOOTH_FORCE], sc[L.STATE_DEFLECTION], sc[L.STATE_DEFLECTION_RATE], j1,
                 nominal_backlash, hook_params, hook_tables, hook_state, hook_new, cpl_new)
            # linear part: one pass over the modes, driven by the inputs of step n
            if friction_inputs == 0:
                dsum, vsum = modal_update(modes, zeta, (sig0,))
            elif friction_inputs == 3:
                dsum, vsum = modal_update(modes, zeta, (
                    sig0, sigma_friction[0], sigma_friction[1], sigma_friction[2]))
            else:
                dsum, vsum = modal_update(modes, zeta, (
                    sig0, sigma_friction[0], sigma_friction[1], sigma_friction[2],
                    sigma_friction[3]))
            common.step_counters(counters, harmonic_index)
            dstar = dsum + common.harmonic_sum(HROW_DEFLECTION, harmonic_mean, harmonic_coef,
                                               harmonic_index, harmonic_table, counters)
            vstar = vsum + common.harmonic_sum(HROW_RATE, harmonic_mean, harmonic_coef,
                                               harmonic_index, harmonic_table, counters)
            for r in range(n_rigid):
                ext = common.harmonic_sum(HROW_RIGID + r, harmonic_mean, harmonic_coef,
                                          harmonic_index, harmonic_table, counters)
                total = rigid[2, r] + ext
                rho = rigid[0, r] + h * rigid[1, r] + 0.25 * h * h * total
                rate = rigid[1, r] + 0.5 * h * total
                rigid[0, r] = rho  # predictor; completed after the mesh solve
                rigid[1, r] = rate
                rigid[2, r] = ext
                dstar += rigid_out[r] * rho
                vstar += rigid_out[r] * rate
            # nonlinear scalar solve (iterated for fixed_point coupling)
            previous = int(sc[L.STATE_REGIME])
            d, r_, p, regime, flags, code = common.solve_lagged(
                dstar, vstar, j1, cpl_new, phase_tables, friction_chi, ints, reals, previous)
            iterations = 1
            if fixed_point:
                if code == L.CODE_OK:
                    d, r_, p, regime, flags, iterations, code = common.fixed_point_iterations(
                        hook, dstar, vstar, j1, ints, reals, phase_tables, friction_chi,
                        hook_params, hook_tables, previous, hook_state, hook_new, cpl_new,
                        cpl_trial, d, r_, p, flags)
            status[L.STATUS_ITERATIONS] += iterations
            if code == L.CODE_OK and not (math.isfinite(d) and math.isfinite(p)
                                          and math.isfinite(r_)):
                code = L.CODE_NONFINITE
            if code == L.CODE_OK and abs(d) > bound:
                code = L.CODE_DEFLECTION_BOUND
            if code != L.CODE_OK:
                status[L.STATUS_STEP] = n1
                status_value[0] = d if code != L.CODE_NO_SOLUTION else dstar
                status_value[1] = p
            else:
                sc[L.STATE_TOOTH_FORCE] = p
                sc[L.STATE_DEFLECTION] = d
                sc[L.STATE_DEFLECTION_RATE] = r_
                sc[L.STATE_REGIME] = regime
                for k in range(cpl_new.shape[0]):
                    sc[L.STATE_COUPLING + k] = cpl_new[k]
                for i in range(hook_new.shape[0]):
                    hook_state[i] = hook_new[i]
                sig0 = _nonlinear_inputs(sc, k_ref, sigma_friction, n_friction)
                for r in range(n_rigid):
                    acc = rigid_gain[r, 0] * sig0
                    for k in range(n_friction):
                        acc += rigid_gain[r, 1 + k] * sigma_friction[k]
                    rigid[0, r] += 0.25 * h * h * acc
                    rigid[1, r] += 0.5 * h * acc
                    rigid[2, r] += acc
                common.count_flags(status, flags, regime)
                unrecorded = True
        if unrecorded:
            unrecorded = False
            n = counters[0]
            if n == next_record:
                column = status[L.STATUS_N_RECORDED]
                if column < capacity:
                    if n_dof == 0:
                        common.record_mesh_channels(records, column, sc)
                    else:
                        _record(records, column, sc, counters, zeta, rigid, record_modes,
                                record_chi, record_rigid, harmonic_index, harmonic_table,
                                harmonic_coef, harmonic_mean, sig0, sigma_friction,
                                n_friction)
                    status[L.STATUS_N_RECORDED] = column + 1
                next_record += every
            if common.section_due(n, section_next):
                _record_sections(
                    n, poincare, poincare_count, section_next, strides, sc, counters, zeta,
                    rigid, record_modes, record_chi, record_rigid, harmonic_index,
                    harmonic_table, harmonic_coef, harmonic_mean, sig0, sigma_friction,
                    n_friction)
    common.finish_run(status, code, counters)


@njit
def run_modal_lagged(hook, model, state, out, n_steps, record_start):
    """Modal kernel: lagged coupling, no friction inputs."""
    _run_body(hook, model, state, out, n_steps, record_start, 0, False)


@njit
def run_modal_lagged_friction3(hook, model, state, out, n_steps, record_start):
    """Modal kernel: lagged coupling with up to three friction inputs."""
    _run_body(hook, model, state, out, n_steps, record_start, 3, False)


@njit
def run_modal_lagged_friction(hook, model, state, out, n_steps, record_start):
    """Modal kernel: lagged coupling with up to four friction inputs."""
    _run_body(hook, model, state, out, n_steps, record_start, MAX_FUSED_FRICTION, False)


@njit
def run_modal_fixed_point(hook, model, state, out, n_steps, record_start):
    """Modal kernel: fixed-point coupling (with or without friction inputs)."""
    _run_body(hook, model, state, out, n_steps, record_start, MAX_FUSED_FRICTION, True)

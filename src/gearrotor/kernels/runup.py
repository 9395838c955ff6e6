"""Compiled run-up kernel: trapezoidal Newmark at constant pinion angle per step.

The speed of rotor 1 follows a prescribed profile, so the time step h_n = t(phi_{n+1}) -
t(phi_n) shrinks as the speed rises.  The run is split into *segments* (of
``RunupModel.segment_length`` steps, U 2^k, see ``integrate.runup.schedule``) with one
step length h_s (the mean over the segment, so the segment ends exactly at its time) and
*bands* of segments with one eigenbasis, that of (M, C + Omega_b G, K).  Inside a band
the elastic part is, per mode of the band's first-order matrix,

    eta_i(n+1) = A_i(h_s, lambda_is) eta_i(n) + B_i(h_s, lambda_is) sum_m psi_mi
                 (sigma_m(n) + sigma_m(n+1)),   lambda_is = lambda_i + (Omega_s - Omega_b) d_i,

the trapezoidal rule with step h_s and the eigenvalue of segment s: d_i = d lambda_i /
d Omega_1 at Omega_b (the first-order update in the speed; d = 0 holds the band's
eigenvalues), driven by the nonlinear inputs (sigma_0 along the mesh
direction, sigma_k along the friction directions) and, unlike the stationary modal kernel,
by the external forcing as inputs of the recurrence: for each rotor r the unbalance
Re(U_r (theta_r'^2 - i theta_r'') e^{i theta_r}) and the torque fluctuation
Re(T_r e^{i theta_r}), split into real inputs (see ``forcing_value``).  The kernel carries
zeta = eta - B sum_m psi_m sigma_m; when a new segment changes B it adds
(B_old - B_new) sum_m psi_m sigma_m(n).  A_i, B_i, the gains G_m = (A + 1) B psi_m and the
instantaneous gains chi of the deflection, its rate and the recorded DOFs are recomputed at
every segment start (O(modes x inputs), against O(modes x inputs) per step for the sweep).

The mean force has the exact static particular solution (independent of h and Omega);
rigid-body coordinates are trapezoidal double integrators, as in ``kernels.modal``.  The
mesh solve is ``kernels.common.solve_lagged`` (lagged coupling only).  The builder and the
NumPy reference are ``gearrotor.integrate.runup``.  The entry points release the GIL
(``nogil``): the builder prepares the next band in a thread meanwhile.
"""

from typing import NamedTuple

import numpy as np
from numba import njit

from gearrotor.kernels.common import accept_mesh_state, checked_step, solve_lagged
from gearrotor.kernels.hooks import coupling_constant_friction, coupling_none
from gearrotor.kernels.layout import (
    CODE_OK,
    INT_N_PHASE,
    INT_RECORD_EVERY,
    REAL_ALPHA_W,
    REAL_ALPHAV_W,
    REAL_DT,
    REAL_K_REF,
    REAL_MAX_DEFLECTION,
    REAL_NOMINAL_BACKLASH,
    STATE_DEFLECTION,
    STATE_DEFLECTION_RATE,
    STATE_REGIME,
    STATE_TOOTH_FORCE,
    STATUS_CODE,
    STATUS_N_RECORDED,
    STATUS_STEP,
)
from gearrotor.kernels.modal_update import ROW_A, ROW_G, ROW_W, ROW_WV, modal_update
from gearrotor.kernels.tribology import coupling_tribology

# forcing kinds of a real forcing input (RunupModel.forcing_spec[:, 1])
FORCING_UNBALANCE_RE = 0  #: Re U_r: theta'^2 cos theta + theta'' sin theta
FORCING_UNBALANCE_IM = 1  #: Im U_r: -theta'^2 sin theta + theta'' cos theta
FORCING_TORQUE_RE = 2  #: Re T_r: cos theta
FORCING_TORQUE_IM = 3  #: Im T_r: -sin theta
# rows of RunupModel.outputs (re, im pairs)
OUT_W = 0  #: deflection weights (2 for a conjugate pair, 1 for a real mode)
OUT_WV = 2  #: deflection-rate weights
OUT_DOF = 4  #: then one (re, im) pair per recorded displacement
# recorded channels
REC_DEFLECTION = 0
REC_RATE = 1
REC_FORCE = 2
REC_REGIME = 3
REC_DOF = 4


class RunupModel(NamedTuple):
    """Packed data of one band (built by ``gearrotor.integrate.runup``)."""

    ints: np.ndarray  #: int64[N_INTS] (layout.INT_*)
    reals: np.ndarray  #: float64[N_REALS]; the kernel writes DT and the ALPHA entries
    phase_tables: np.ndarray  #: float64[2, n_phase]: k_j, c_j
    eigenvalues: np.ndarray  #: float64[2, n_modes]: re, im of lambda_i at the band speed
    eigenvalue_slope: np.ndarray  #: float64[2, n_modes]: d lambda_i / d Omega_1 (or zero)
    psi: np.ndarray  #: float64[2 n_in, n_modes]: re, im rows of the modal input psi_m
    outputs: np.ndarray  #: float64[4 + 2 n_dof, n_modes] (OUT_* rows)
    rigid_gain: np.ndarray  #: float64[n_rigid, n_in]: rigid acceleration per sigma_m
    rigid_out: np.ndarray  #: float64[n_rigid]: w^T phi_r
    rigid_mean: np.ndarray  #: float64[n_rigid]: rigid acceleration of the mean force
    record_rigid: np.ndarray  #: float64[n_dof, n_rigid]
    mean: np.ndarray  #: float64[1 + n_dof]: static delta, static recorded displacements
    forcing_spec: np.ndarray  #: int64[n_forcing, 2]: rotor, kind (FORCING_*)
    forcing_index: np.ndarray  #: int64[n_rotors, 2]: table offset, steps per revolution
    forcing_table: np.ndarray  #: float64[2, sum]: cos, sin of 2 pi m / N_r
    forcing_ratio: np.ndarray  #: float64[n_rotors]: |Omega_r / Omega_1|
    speed: np.ndarray  #: float64[n_steps + 1]: Omega_1 at the band's steps [rad/s]
    acceleration: np.ndarray  #: float64[n_steps + 1]: Omega_1' [rad/s^2]
    segment_dt: np.ndarray  #: float64[n_segments]: h_s
    segment_length: np.ndarray  #: int64[n_segments]: steps of segment s
    segment_shift: np.ndarray  #: float64[n_segments]: Omega_s - Omega_b [rad/s]
    segment_hook: np.ndarray  #: float64[n_segments, n_slots]: hook parameters of segment s
    hook_slots: np.ndarray  #: int64[n_slots]: where they go in hook_params
    hook_params: np.ndarray  #: float64[:] (written at each segment start)
    hook_tables: np.ndarray  #: float64[n_friction, n_phase]


class RunupState(NamedTuple):
    """Mutable state of the run-up kernel (updated in place)."""

    zeta: np.ndarray  #: float64[2, n_modes]
    rigid: np.ndarray  #: float64[3, n_rigid]: rho, rho', rho'' (total input at step n)
    scalars: np.ndarray  #: float64[4 + 3 + n_friction] (layout.STATE_*)
    sigma: np.ndarray  #: float64[n_in]: every input at step n
    counters: np.ndarray  #: int64[1 + n_rotors]: n, then n mod N_r per rotor
    hook_state: np.ndarray  #: float64[n_hook_state]
    work: np.ndarray  #: float64[3, max(3 + n_friction, n_hook_state)]: coupling, hook state


class RunupWork(NamedTuple):
    """Per-segment coefficients (scratch, rebuilt at every segment start; see runup_work)."""

    modes: np.ndarray  #: float64[ROW_G + 2 n_in, n_modes]: the table of modal_update
    amplification: np.ndarray  #: float64[2, n_modes]: A_i (a view of modes)
    gain: np.ndarray  #: float64[2, n_modes]: B_i
    gains: np.ndarray  #: float64[2 n_in, n_modes]: G_m = (A + 1) B psi_m (a view of modes)
    chi: np.ndarray  #: float64[2 + n_dof, n_in]: instantaneous gains of delta, rate, dofs
    inputs: np.ndarray  #: float64[2, n_modes]: sum_m psi_m sigma_m (segment change)


def runup_work(outputs, n_in: int, n_dof: int) -> RunupWork:
    """The scratch of a band: the W, WV rows of ``outputs`` copied into the update's table.

    A_i and G_m are written by :func:`segment_coefficients` into views of the same table, so
    that the per-mode update (``kernels.modal_update``) reads one array.
    """
    n_modes = outputs.shape[1]
    modes = np.zeros((ROW_G + 2 * n_in, n_modes))
    modes[ROW_W:ROW_WV + 2] = outputs[OUT_W:OUT_WV + 2]
    return RunupWork(modes, modes[ROW_A:ROW_A + 2], np.zeros((2, n_modes)), modes[ROW_G:],
                     np.zeros((2 + n_dof, n_in)), np.zeros((2, n_modes)))


@njit(cache=True, inline="always")
def forcing_value(kind, speed, acceleration, cos_t, sin_t):
    """Scalar of a real forcing input at rotor speed theta', acceleration theta''.

    Re((U (theta'^2 - i theta'') + T) e^{i theta}) = Re U (theta'^2 c + theta'' s)
    + Im U (-theta'^2 s + theta'' c) + Re T c - Im T s, with c, s = cos, sin theta: the
    unbalance force m e (theta'^2 cos + theta'' sin, theta'^2 sin - theta'' cos) of a mass
    at angle theta, written for complex amplitudes.
    """
    value = cos_t
    if kind == FORCING_UNBALANCE_RE:
        value = speed * speed * cos_t + acceleration * sin_t
    elif kind == FORCING_UNBALANCE_IM:
        value = -speed * speed * sin_t + acceleration * cos_t
    elif kind == FORCING_TORQUE_IM:
        value = -sin_t
    return value


@njit(cache=True, inline="always")
def _forcing_inputs(sigma, first, spec, index, table, ratio, counters, speed, acceleration):
    for f in range(spec.shape[0]):
        rotor = spec[f, 0]
        at = index[rotor, 0] + counters[1 + rotor]
        sigma[first + f] = forcing_value(spec[f, 1], ratio[rotor] * speed,
                                         ratio[rotor] * acceleration, table[0, at],
                                         table[1, at])


@njit(cache=True, fastmath={"reassoc", "contract"})
def segment_coefficients(h, shift, eigenvalues, slope, psi, outputs, rigid_gain, rigid_out,
                         record_rigid, amplification, gain, gains, chi):
    """A_i, B_i, G_m and the instantaneous gains chi for step length h (in place).

    The eigenvalues of the segment are lambda_i + shift * slope_i (the first-order update in
    the speed, shift = Omega_s - Omega_b; a zero slope keeps the band's eigenvalues).  With
    lambda = x + i y and den = 1 - h lambda / 2 = d_r + i d_i:

        A = (1 + h lambda / 2) / den,  B = (h / 2) / den,  1 / den = (d_r - i d_i) / |den|^2,
        G_m = (A + 1) B psi_m,  chi_{o,m} = sum_i Re(out_{o,i} B_i psi_{m,i}).

    Written in real arithmetic, one pass over the modes per quantity, so that the passes
    over the inputs vectorise (complex arithmetic with numba's complex division and an inner
    loop over the outputs did not; ``bench/runup_parts.py`` times it).  Called once per
    segment.
    """
    n_modes = eigenvalues.shape[1]
    n_in = rigid_gain.shape[1]
    n_dof = chi.shape[0] - 2
    half = 0.5 * h
    for i in range(n_modes):
        x = eigenvalues[0, i] + shift * slope[0, i]
        y = eigenvalues[1, i] + shift * slope[1, i]
        dr = 1.0 - half * x
        di = -half * y
        scale = 1.0 / (dr * dr + di * di)
        nr = 1.0 + half * x
        ni = half * y
        amplification[0, i] = (nr * dr + ni * di) * scale
        amplification[1, i] = (ni * dr - nr * di) * scale
        gain[0, i] = half * dr * scale
        gain[1, i] = -half * di * scale
    gr = gain[0]
    gi = gain[1]
    ar = amplification[0]
    ai = amplification[1]
    wr = outputs[OUT_W]
    wi = outputs[OUT_W + 1]
    vr = outputs[OUT_WV]
    vi = outputs[OUT_WV + 1]
    for m in range(n_in):
        # B psi_m into the rows of G_m first: the reductions read it, then G_m = (A + 1) B psi_m
        pr = psi[2 * m]
        pi = psi[2 * m + 1]
        qr = gains[2 * m]
        qi = gains[2 * m + 1]
        c0 = 0.0
        c1 = 0.0
        for i in range(n_modes):
            bpr = gr[i] * pr[i] - gi[i] * pi[i]
            bpi = gr[i] * pi[i] + gi[i] * pr[i]
            qr[i] = bpr
            qi[i] = bpi
            c0 += wr[i] * bpr - wi[i] * bpi
            c1 += vr[i] * bpr - vi[i] * bpi
        chi[0, m] = c0
        chi[1, m] = c1
        for d in range(n_dof):
            rr = outputs[OUT_DOF + 2 * d]
            ri = outputs[OUT_DOF + 2 * d + 1]
            c = 0.0
            for i in range(n_modes):
                c += rr[i] * qr[i] - ri[i] * qi[i]
            chi[2 + d, m] = c
        for i in range(n_modes):
            bpr = qr[i]
            bpi = qi[i]
            qr[i] = (ar[i] + 1.0) * bpr - ai[i] * bpi
            qi[i] = (ar[i] + 1.0) * bpi + ai[i] * bpr
    for m in range(n_in):
        for r in range(rigid_out.shape[0]):
            chi[0, m] += 0.25 * h * h * rigid_out[r] * rigid_gain[r, m]
            chi[1, m] += 0.5 * h * rigid_out[r] * rigid_gain[r, m]
            for d in range(n_dof):
                chi[2 + d, m] += 0.25 * h * h * record_rigid[d, r] * rigid_gain[r, m]


@njit(cache=True, inline="always")
def _input_sum(psi, sigma, inputs):
    for i in range(psi.shape[1]):
        ur = 0.0
        ui = 0.0
        for m in range(sigma.shape[0]):
            ur += psi[2 * m, i] * sigma[m]
            ui += psi[2 * m + 1, i] * sigma[m]
        inputs[0, i] = ur
        inputs[1, i] = ui


@njit(cache=True, inline="always")
def _shift_zeta(zeta, gain, inputs, sign):
    """zeta += sign * B * inputs (per mode, complex)."""
    for i in range(zeta.shape[1]):
        zeta[0, i] += sign * (gain[0, i] * inputs[0, i] - gain[1, i] * inputs[1, i])
        zeta[1, i] += sign * (gain[0, i] * inputs[1, i] + gain[1, i] * inputs[0, i])


@njit(cache=True, fastmath={"reassoc", "contract"})
def _sweep_inputs(amplification, gains, zeta, sigma, outputs):
    """zeta <- A zeta + sum_m G_m sigma_m; return Re(W . zeta), Re(WV . zeta) of the new zeta.

    One pass per input (a vectorisable multiply-add over the modes) and a last pass with the
    reductions: an inner loop over the inputs is a dependency chain per mode that does not
    vectorise (measured ~5x slower on the example).
    """
    n_modes = zeta.shape[1]
    for i in range(n_modes):
        zr = zeta[0, i]
        zi = zeta[1, i]
        zeta[0, i] = amplification[0, i] * zr - amplification[1, i] * zi
        zeta[1, i] = amplification[0, i] * zi + amplification[1, i] * zr
    for m in range(sigma.shape[0]):
        s = sigma[m]
        for i in range(n_modes):
            zeta[0, i] += gains[2 * m, i] * s
            zeta[1, i] += gains[2 * m + 1, i] * s
    dsum = 0.0
    vsum = 0.0
    for i in range(n_modes):
        dsum += outputs[OUT_W, i] * zeta[0, i] - outputs[OUT_W + 1, i] * zeta[1, i]
        vsum += outputs[OUT_WV, i] * zeta[0, i] - outputs[OUT_WV + 1, i] * zeta[1, i]
    return dsum, vsum


@njit(cache=True, fastmath={"reassoc", "contract"})
def _record(records, column, sc, zeta, rigid, sigma, outputs, chi, mean, record_rigid):
    """Write the channels of the current state into records[:, column].

    Not inlined, so that its sums over the modes are reassociated and vectorise (the step
    loop keeps the plain order of operations; ``bench/runup_parts.py`` times it).
    """
    records[REC_DEFLECTION, column] = sc[STATE_DEFLECTION]
    records[REC_RATE, column] = sc[STATE_DEFLECTION_RATE]
    records[REC_FORCE, column] = sc[STATE_TOOTH_FORCE]
    records[REC_REGIME, column] = sc[STATE_REGIME]
    zr = zeta[0]
    zi = zeta[1]
    for d in range(record_rigid.shape[0]):
        rr = outputs[OUT_DOF + 2 * d]
        ri = outputs[OUT_DOF + 2 * d + 1]
        value = 0.0
        for i in range(zr.shape[0]):
            value += rr[i] * zr[i] - ri[i] * zi[i]
        value += mean[1 + d]
        for m in range(sigma.shape[0]):
            value += chi[2 + d, m] * sigma[m]
        for r in range(record_rigid.shape[1]):
            value += record_rigid[d, r] * rigid[0, r]
        records[REC_DOF + d, column] = value


@njit(cache=True, inline="always")
def _runup_body(hook, model, state, work, records, status, status_value, n_steps):
    """Advance ``state`` by ``n_steps`` steps of the band in ``model``."""
    ints = model.ints
    reals = model.reals
    phase_tables = model.phase_tables
    eigenvalues = model.eigenvalues
    slope = model.eigenvalue_slope
    psi = model.psi
    outputs = model.outputs
    rigid_gain = model.rigid_gain
    rigid_out = model.rigid_out
    rigid_mean = model.rigid_mean
    record_rigid = model.record_rigid
    mean = model.mean
    spec = model.forcing_spec
    f_index = model.forcing_index
    f_table = model.forcing_table
    f_ratio = model.forcing_ratio
    speed = model.speed
    accel = model.acceleration
    segment_dt = model.segment_dt
    segment_shift = model.segment_shift
    segment_hook = model.segment_hook
    hook_slots = model.hook_slots
    hook_params = model.hook_params
    hook_tables = model.hook_tables
    zeta, rigid, sc, sigma, counters, hook_state, scratch = state
    modes, amplification, gain, gains, chi, inputs = work
    k_ref = reals[REAL_K_REF]
    bound = reals[REAL_MAX_DEFLECTION]
    nominal_backlash = reals[REAL_NOMINAL_BACKLASH]
    n_phase = ints[INT_N_PHASE]
    every = ints[INT_RECORD_EVERY]
    segment_length = model.segment_length
    n_rigid = rigid_out.shape[0]
    n_friction = hook_tables.shape[0]
    n_in = sigma.shape[0]
    first_forcing = 1 + n_friction
    n_coupling = 3 + n_friction
    n_hook = hook_state.shape[0]
    cpl_new = scratch[0, :n_coupling]
    hook_new = scratch[1, :n_hook]
    capacity = records.shape[1]
    friction_chi = chi[:2, 1:1 + n_friction]  # a view: follows the segment updates
    n0 = counters[0]
    j1 = n0 % n_phase  # mesh phase and the next record step, advanced without a division
    next_record = (n0 // every + 1) * every
    code = CODE_OK
    h = 0.0
    local = 0  # steps done in this call (the index of the per-step speed tables)
    s = 0
    while local < n_steps and code == CODE_OK:
        if s > 0:  # zeta carries B: move it to the new segment's B
            _input_sum(psi, sigma, inputs)
            _shift_zeta(zeta, gain, inputs, 1.0)
        h = segment_dt[s]
        segment_coefficients(h, segment_shift[s], eigenvalues, slope, psi, outputs,
                             rigid_gain, rigid_out, record_rigid, amplification, gain,
                             gains, chi)
        if s > 0:
            _shift_zeta(zeta, gain, inputs, -1.0)
        reals[REAL_DT] = h
        reals[REAL_ALPHA_W] = chi[0, 0]
        reals[REAL_ALPHAV_W] = chi[1, 0]
        for k in range(hook_slots.shape[0]):
            hook_params[hook_slots[k]] = segment_hook[s, k]
        s += 1
        segment_end = min(local + segment_length[s - 1], n_steps)
        while local < segment_end and code == CODE_OK:
            local += 1
            n1 = counters[0] + 1
            j1 = 0 if j1 + 1 == n_phase else j1 + 1
            hook(sc[STATE_TOOTH_FORCE], sc[STATE_DEFLECTION], sc[STATE_DEFLECTION_RATE], j1,
                 nominal_backlash, hook_params, hook_tables, hook_state, hook_new, cpl_new)
            if n_in == 8:  # three friction directions and the unbalance of both rotors
                dsum, vsum = modal_update(modes, zeta, (
                    sigma[0], sigma[1], sigma[2], sigma[3], sigma[4], sigma[5], sigma[6],
                    sigma[7]))
            else:
                dsum, vsum = _sweep_inputs(amplification, gains, zeta, sigma, outputs)
            counters[0] = n1
            for r in range(f_index.shape[0]):
                m_r = counters[1 + r] + 1
                counters[1 + r] = 0 if m_r == f_index[r, 1] else m_r
            _forcing_inputs(sigma, first_forcing, spec, f_index, f_table, f_ratio, counters,
                            speed[local], accel[local])
            dstar = mean[0] + dsum
            vstar = vsum
            for f in range(first_forcing, n_in):
                dstar += chi[0, f] * sigma[f]
                vstar += chi[1, f] * sigma[f]
            for r in range(n_rigid):
                ext = rigid_mean[r]
                for f in range(first_forcing, n_in):
                    ext += rigid_gain[r, f] * sigma[f]
                total = rigid[2, r] + ext
                rho = rigid[0, r] + h * rigid[1, r] + 0.25 * h * h * total
                rate = rigid[1, r] + 0.5 * h * total
                rigid[0, r] = rho
                rigid[1, r] = rate
                rigid[2, r] = ext
                dstar += rigid_out[r] * rho
                vstar += rigid_out[r] * rate
            previous = int(sc[STATE_REGIME])
            d, r_, p, regime, flags, code = solve_lagged(
                dstar, vstar, j1, cpl_new, phase_tables, friction_chi, ints, reals, previous)
            code = checked_step(code, d, r_, p, dstar, n1, bound, 1, status, status_value)
            if code == CODE_OK:
                accept_mesh_state(sc, p, d, r_, regime, flags, cpl_new, hook_state, hook_new,
                                  status)
                sigma[0] = -(p - k_ref * d)
                for k in range(n_friction):
                    sigma[1 + k] = -cpl_new[3 + k] * p
                for r in range(n_rigid):
                    acc = 0.0
                    for m in range(first_forcing):
                        acc += rigid_gain[r, m] * sigma[m]
                    rigid[0, r] += 0.25 * h * h * acc
                    rigid[1, r] += 0.5 * h * acc
                    rigid[2, r] += acc
                if n1 == next_record:
                    next_record += every
                    column = status[STATUS_N_RECORDED]
                    if column < capacity:
                        _record(records, column, sc, zeta, rigid, sigma, outputs, chi, mean,
                                record_rigid)
                        status[STATUS_N_RECORDED] = column + 1
    status[STATUS_CODE] = code
    if code == CODE_OK:
        status[STATUS_STEP] = counters[0]


@njit(nogil=True)
def run_runup_generic(hook, model, state, work, records, status, status_value, n_steps):
    """Run-up kernel with the hook as an argument (compiled in every process)."""
    _runup_body(hook, model, state, work, records, status, status_value, n_steps)


@njit(cache=True, nogil=True)
def run_runup_tribology(model, state, work, records, status, status_value, n_steps):
    """Run-up kernel with the compiled tribology hook (cached)."""
    _runup_body(coupling_tribology, model, state, work, records, status, status_value,
                n_steps)


@njit(cache=True, nogil=True)
def run_runup_none(model, state, work, records, status, status_value, n_steps):
    """Run-up kernel without coupling (cached)."""
    _runup_body(coupling_none, model, state, work, records, status, status_value, n_steps)


@njit(cache=True, nogil=True)
def run_runup_constant_friction(model, state, work, records, status, status_value, n_steps):
    """Run-up kernel with constant friction (cached)."""
    _runup_body(coupling_constant_friction, model, state, work, records, status, status_value,
                n_steps)


KNOWN_HOOKS = ((coupling_tribology, run_runup_tribology), (coupling_none, run_runup_none),
               (coupling_constant_friction, run_runup_constant_friction))

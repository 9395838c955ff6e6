"""Builder of the modal kernel: eigenbasis of the linear part, packed for numba.

See ``gearrotor.kernels.modal`` for the recurrence and docs/numerics.md for the design.
Steps:

1. split off the rigid-body subspace (``linear.rigid_split``);
2. reduce to the elastic complement, mass-normalise (M_e = L L^T, x = L^T xi) and write
   the first-order form y = (x, x'/s) with a velocity scale s = (omega_min omega_max)^1/2,
   which keeps the eigenvector matrix well conditioned;
3. diagonalise; if the eigenvector matrix is ill-conditioned (near-defective) return a
   reason instead, and the engine uses the dense kernel;
4. keep one mode of each complex-conjugate pair (weight 2) and the real modes (weight 1);
5. tabulate the exact discrete periodic particular response to each harmonic: for the
   trapezoidal rule, forcing F e^(i theta n) gives q_n = Q e^(i theta n) with
   (K - w~^2 M + i w~ C) Q = F at the discrete frequency w~ = (2/h) tan(theta/2).
"""

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from gearrotor.integrate.linear import factor_checked, rigid_split
from gearrotor.integrate.state import MeshState, classify_regime
from gearrotor.kernels.layout import (
    REAL_ALPHA_W,
    REAL_ALPHAV_W,
    STATE_COUPLING,
    STATE_DEFLECTION,
    STATE_REGIME,
    STATE_TOOTH_FORCE,
)
from gearrotor.kernels.modal import (
    HROW_DEFLECTION,
    HROW_RIGID,
    MAX_FUSED_FRICTION,
    MODE_A,
    MODE_G,
    MODE_W,
    MODE_WV,
    N_MODE_ROWS,
    ModalModel,
    ModalState,
)

DEFAULT_MAX_CONDITION = 1e8


@dataclass(frozen=True)
class ModalBasis:
    """Eigen-data of the linear part (everything independent of the recording)."""

    split: object  #: linear.RigidSplit
    eigenvalues: np.ndarray  #: kept lambda_i [1/s]
    weights: np.ndarray  #: 2 for a conjugate pair, 1 for a real mode
    out_q: np.ndarray  #: (n, n_modes) complex: q_e = Re(out_q @ (weights * eta))
    out_v: np.ndarray  #: (n, n_modes) complex: q_e' likewise
    into: np.ndarray  #: (n_modes, n) complex: psi(F) = into @ F
    from_state: tuple  #: (n_modes, n) complex maps of (q_e, q_e') to eta
    amplification: np.ndarray  #: A_i
    input_gain: np.ndarray  #: B_i
    reduced: tuple  #: (E_in, E_out, K_hat, C_hat) of the elastic part
    condition: float  #: 1-norm condition number of the eigenvector matrix


def modal_basis(problem, *, max_condition=DEFAULT_MAX_CONDITION):
    """Eigen-data of ``problem``, or (None, reason) when the modal kernel cannot be used."""
    if not problem.is_trapezoidal:
        return None, (f"newmark_gamma={problem.newmark_gamma}, newmark_beta="
                      f"{problem.newmark_beta}: the modal kernel is the trapezoidal rule "
                      "(gamma=1/2, beta=1/4)")
    if problem.n_friction > MAX_FUSED_FRICTION:
        return None, (f"{problem.n_friction} friction directions: the modal kernel fuses at "
                      f"most {MAX_FUSED_FRICTION}")
    M, C, K = problem.mass, problem.damping, problem.stiffness
    if not np.allclose(M, M.T, rtol=1e-12, atol=0.0):
        return None, "the mass matrix is not symmetric"
    split = rigid_split(M, C, K)
    if split.reason is not None:
        return None, f"rigid-body split failed: {split.reason}"
    T = split.elastic_basis
    m_e = T.T @ M @ T
    try:
        chol = np.linalg.cholesky(m_e)
    except np.linalg.LinAlgError:
        return None, "the (elastic) mass matrix is not positive definite"
    linv = np.linalg.inv(chol)
    k_hat = linv @ (T.T @ K @ T) @ linv.T
    c_hat = linv @ (T.T @ C @ T) @ linv.T
    e_in = linv @ T.T @ split.projector  # forces -> reduced accelerations
    e_out = T @ linv.T  # reduced coordinates -> q_e
    e_back = chol.T @ T.T  # q_e -> reduced coordinates
    n_e = T.shape[1]
    if n_e == 0:
        return None, "no elastic DOFs (all modes are rigid-body modes)"
    freq2 = np.abs(np.linalg.eigvals(k_hat))
    freq2 = freq2[freq2 > 1e-14 * max(freq2.max(), 1e-300)]
    s = (freq2.max() * freq2.min()) ** 0.25 if freq2.size else 1.0
    a_y = np.block([[np.zeros((n_e, n_e)), s * np.eye(n_e)], [-k_hat / s, -c_hat]])
    lam, vec = np.linalg.eig(a_y)
    try:
        inverse_all = np.linalg.inv(vec)
    except np.linalg.LinAlgError:
        inverse_all = np.full_like(vec, np.nan)
    # 1-norm condition number from the inverse the projection needs anyway (an SVD for
    # the 2-norm one costs a third of the eigen-decomposition); cond_1/n <= cond_2 <= n cond_1.
    condition = float(np.linalg.norm(vec, 1) * np.linalg.norm(inverse_all, 1))
    if not np.isfinite(condition) or condition > max_condition:
        return None, (f"eigenvector matrix of the linear part is ill-conditioned "
                      f"(cond_1 = {condition:.2e} > max_condition = {max_condition:.1e}): "
                      "near-defective eigenvalues (e.g. a critically damped mode)")
    residual = np.linalg.norm(a_y @ vec - vec * lam) / max(np.linalg.norm(a_y), 1e-300)
    if residual > 1e-8:
        return None, f"eigen-decomposition residual {residual:.1e} too large"
    h = problem.time_step
    if np.min(np.abs(1.0 - 0.5 * h * lam)) < 1e-12:
        return None, "an eigenvalue equals 2/dt: the step matrix S is singular"
    keep = lam.imag >= 0.0
    weights = np.where(lam.imag[keep] > 0.0, 2.0, 1.0)
    if 2 * np.sum(weights == 2.0) + np.sum(weights == 1.0) != 2 * n_e:
        return None, "eigenvalues do not form complex-conjugate pairs"
    inverse = inverse_all[keep]
    lam_k = lam[keep]
    vec_k = vec[:, keep]
    out_q = e_out @ vec_k[:n_e]
    out_v = s * (e_out @ vec_k[n_e:])
    into = (inverse[:, n_e:] / s) @ e_in
    from_q = inverse[:, :n_e] @ e_back
    from_v = (inverse[:, n_e:] / s) @ e_back
    amplification = (1.0 + 0.5 * h * lam_k) / (1.0 - 0.5 * h * lam_k)
    input_gain = (0.5 * h) / (1.0 - 0.5 * h * lam_k)
    return ModalBasis(split, lam_k, weights, out_q, out_v, into, (from_q, from_v),
                      amplification, input_gain, (e_in, e_out, k_hat, c_hat), condition), None


def particular_response(problem, basis):
    """Discrete periodic particular response: (mean Q0, [(Q_r, V_r)]) of the elastic part."""
    e_in, e_out, k_hat, c_hat = basis.reduced
    n_e = k_hat.shape[0]
    f0 = e_in @ problem.mean_force
    if np.any(f0 != 0.0):
        factors = factor_checked(k_hat, 1e13)
        if factors is None:
            raise ValueError(
                "the mean force drives a zero-frequency elastic mode (K singular on the "
                "elastic subspace): add the reference mesh stiffness k_ref w w^T to K, or "
                "remove the mean force component along that mode"
            )
        mean = e_out @ scipy.linalg.lu_solve(factors, f0, check_finite=False)
    else:
        mean = np.zeros(problem.n_dofs)
    harmonics = []
    for i, harmonic in enumerate(problem.harmonics):
        theta = 2.0 * np.pi / harmonic.period_steps
        w_disc = (2.0 / problem.time_step) * np.tan(0.5 * theta)
        dynamic = k_hat - w_disc**2 * np.eye(n_e) + 1j * w_disc * c_hat
        factors = factor_checked(dynamic, 1e13)
        if factors is None:
            raise ValueError(
                f"harmonics[{i}] (period {harmonic.period_steps} steps) is at a discrete "
                "resonance of an undamped mode; add damping or change its period"
            )
        amplitude = e_out @ scipy.linalg.lu_solve(factors, e_in @ harmonic.amplitude,
                                                  check_finite=False)
        harmonics.append((amplitude, 1j * w_disc * amplitude))
    return mean, harmonics


def harmonic_tables(problem):
    """(index (n_h, 2): offset, period; table (2, sum N_r): cos, sin of 2 pi m / N_r)."""
    periods = [h.period_steps for h in problem.harmonics]
    offsets = np.concatenate([[0], np.cumsum(periods)[:-1]]).astype(np.int64) \
        if periods else np.zeros(0, dtype=np.int64)
    index = np.zeros((len(periods), 2), dtype=np.int64)
    table = np.zeros((2, int(sum(periods))))
    for r, period in enumerate(periods):
        angle = 2.0 * np.pi * np.arange(period) / period
        index[r] = offsets[r], period
        table[0, offsets[r]:offsets[r] + period] = np.cos(angle)
        table[1, offsets[r]:offsets[r] + period] = np.sin(angle)
    return index, table


def harmonic_phasors(problem, step):
    """exp(2 pi i (step mod N_r) / N_r) for each harmonic (same values as the tables)."""
    values = []
    for harmonic in problem.harmonics:
        angle = 2.0 * np.pi * (step % harmonic.period_steps) / harmonic.period_steps
        values.append(np.cos(angle) + 1j * np.sin(angle))
    return np.array(values, dtype=complex)


@dataclass(frozen=True)
class ModalPlan:
    """Everything needed to run the modal kernel and to convert states."""

    basis: ModalBasis
    mean: np.ndarray
    harmonics: list
    rigid_in: np.ndarray  #: m_r^-1 Psi_r^T (n_r, n)
    rigid_from_state: np.ndarray  #: m_r^-1 Psi_r^T M (n_r, n)
    inputs: np.ndarray  #: (1 + n_friction, n): w, g_k
    psi: np.ndarray  #: (1 + n_friction, n_modes) modal input vectors
    #: the run-independent arrays of :func:`pack_modal_model` per recorded-DOF tuple
    packed: dict = field(default_factory=dict, compare=False, repr=False)


def modal_plan(problem, basis):
    split = basis.split
    mean, harmonics = particular_response(problem, basis)
    if split.n_rigid:
        rigid_in = np.linalg.solve(split.rigid_mass, split.left.T)
    else:
        rigid_in = np.zeros((0, problem.n_dofs))
    inputs = np.vstack([problem.mesh_direction[None, :], problem.friction_directions])
    psi = (basis.into @ inputs.T).T
    return ModalPlan(basis, mean, harmonics, rigid_in, rigid_in @ problem.mass, inputs, psi)


def _complex_rows(values):
    values = np.asarray(values)
    return np.stack([values.real, values.imag], axis=-1)


def pack_modal_model(problem, plan, *, ints, reals, dofs, hook_params, hook_tables, strides):
    """The ModalModel arrays for the kernel (``ints``, ``reals`` prepared by the engine).

    The arrays that depend on the plan and the recorded DOFs only are built once per DOF
    tuple and kept in ``plan.packed`` (the kernel only reads them): a chaos indicator
    runs thousands of short integrations of one prepared problem.
    """
    dofs = np.asarray(dofs, dtype=np.int64)
    key = (id(problem), tuple(dofs.tolist()))
    fixed = plan.packed.get(key)
    if fixed is None:
        fixed = plan.packed[key] = _fixed_modal_arrays(problem, plan, dofs)
    alphas, arrays = fixed
    reals = reals.copy()
    reals[REAL_ALPHA_W], reals[REAL_ALPHAV_W] = alphas
    return ModalModel(ints=ints, reals=reals, hook_params=hook_params, hook_tables=hook_tables,
                      poincare_strides=np.asarray(strides, dtype=np.int64), **arrays)


def _fixed_modal_arrays(problem, plan, dofs):
    """((alpha_w, alpha'_w), the ModalModel arrays fixed by the plan and ``dofs``)."""
    basis = plan.basis
    split = basis.split
    w = problem.mesh_direction
    weights = basis.weights
    big_a = basis.amplification
    big_b = basis.input_gain
    n_in = plan.inputs.shape[0]
    n_modes = big_a.size
    out_w = weights * (w @ basis.out_q)
    out_wv = weights * (w @ basis.out_v)
    modes = np.zeros((N_MODE_ROWS, n_modes))  # unused friction rows stay zero
    modes[MODE_A], modes[MODE_A + 1] = big_a.real, big_a.imag
    modes[MODE_W], modes[MODE_W + 1] = out_w.real, out_w.imag
    modes[MODE_WV], modes[MODE_WV + 1] = out_wv.real, out_wv.imag
    gains = (big_a + 1.0) * big_b * plan.psi  # (n_in, n_modes): G_0, G_1, ...
    for m in range(n_in):
        modes[MODE_G + 2 * m], modes[MODE_G + 2 * m + 1] = gains[m].real, gains[m].imag
    h = problem.time_step
    rigid_out = split.right.T @ w
    rigid_gain = plan.rigid_in @ plan.inputs.T  # (n_r, n_in)
    chi = np.real((big_b * plan.psi) @ out_w) + 0.25 * h * h * (rigid_out @ rigid_gain)
    chi_rate = np.real((big_b * plan.psi) @ out_wv) + 0.5 * h * (rigid_out @ rigid_gain)
    friction_chi = np.vstack([chi[1:], chi_rate[1:]])
    # harmonic rows: delta, rate, rigid inputs, recorded q, recorded v
    n_rows = HROW_RIGID + split.n_rigid + 2 * dofs.size
    coef = np.zeros((n_rows, len(plan.harmonics), 2))
    mean = np.zeros(n_rows)
    mean[HROW_DEFLECTION] = w @ plan.mean
    mean[HROW_RIGID:HROW_RIGID + split.n_rigid] = plan.rigid_in @ problem.mean_force
    base = HROW_RIGID + split.n_rigid
    mean[base:base + dofs.size] = plan.mean[dofs]
    pairs = zip(plan.harmonics, problem.harmonics, strict=True)
    for r, ((amp_q, amp_v), harmonic) in enumerate(pairs):
        column = np.concatenate([
            [w @ amp_q, w @ amp_v], plan.rigid_in @ harmonic.amplitude,
            amp_q[dofs], amp_v[dofs],
        ])
        coef[:, r, :] = _complex_rows(column)
    record_modes = np.zeros((4 * dofs.size, n_modes))
    record_chi = np.zeros((2 * dofs.size, n_in))
    for d, dof in enumerate(dofs):
        for kind, out in enumerate((basis.out_q, basis.out_v)):
            row = weights * out[dof]
            record_modes[4 * d + 2 * kind] = row.real
            record_modes[4 * d + 2 * kind + 1] = row.imag
            record_chi[2 * d + kind] = np.real((big_b * plan.psi) @ row)
    index, table = harmonic_tables(problem)
    return (float(chi[0]), float(chi_rate[0])), dict(
        phase_tables=np.vstack([problem.mesh_stiffness, problem.mesh_damping]),
        modes=modes,
        friction_chi=np.ascontiguousarray(friction_chi),
        rigid_gain=np.ascontiguousarray(rigid_gain.reshape(split.n_rigid, n_in)),
        rigid_out=np.ascontiguousarray(rigid_out),
        harmonic_index=index, harmonic_table=table, harmonic_coef=coef, harmonic_mean=mean,
        record_modes=record_modes, record_chi=record_chi,
        record_rigid=np.ascontiguousarray(split.right[dofs].reshape(dofs.size, split.n_rigid)),
    )


def _particular_state(problem, plan, step):
    phasors = harmonic_phasors(problem, step)
    q = plan.mean.copy()
    v = np.zeros(problem.n_dofs)
    for (amp_q, amp_v), e in zip(plan.harmonics, phasors, strict=True):
        q += np.real(amp_q * e)
        v += np.real(amp_v * e)
    return q, v


def _sigma(problem, state):
    delta = problem.mesh_direction @ state.displacement
    sig = np.empty(1 + problem.n_friction)
    sig[0] = -(state.tooth_force - problem.reference_stiffness * delta)
    sig[1:] = -state.coupling[3:] * state.tooth_force
    return sig, delta


def to_modal_state(problem, plan, state, *, work_width):
    """MeshState -> ModalState (subtract the particular response, split, project)."""
    basis = plan.basis
    split = basis.split
    q_p, v_p = _particular_state(problem, plan, state.step)
    q_h = state.displacement - q_p
    v_h = state.velocity - v_p
    rho = plan.rigid_from_state @ q_h
    rho_rate = plan.rigid_from_state @ v_h
    q_e = q_h - split.right @ rho
    v_e = v_h - split.right @ rho_rate
    eta = basis.from_state[0] @ q_e + basis.from_state[1] @ v_e
    sig, delta = _sigma(problem, state)
    zeta = eta - basis.input_gain * (sig @ plan.psi)
    rigid = np.zeros((3, split.n_rigid))
    rigid[0], rigid[1] = rho, rho_rate
    rigid[2] = plan.rigid_in @ (problem.external_force(state.step) + plan.inputs.T @ sig)
    scalars = np.concatenate([[state.tooth_force, delta,
                               problem.mesh_direction @ state.velocity, state.regime],
                              state.coupling])
    counters = np.array([state.step] + [state.step % h.period_steps for h in problem.harmonics],
                        dtype=np.int64)
    return ModalState(
        zeta=np.ascontiguousarray(np.vstack([zeta.real, zeta.imag])),
        rigid=rigid, scalars=scalars, counters=counters,
        hook_state=np.array(state.hook_state, dtype=float),
        work=np.zeros((4, max(work_width, MAX_FUSED_FRICTION))),
    )


def from_modal_state(problem, plan, kstate):
    """ModalState -> MeshState (the inverse of :func:`to_modal_state`)."""
    basis = plan.basis
    step = int(kstate.counters[0])
    sc = kstate.scalars
    force = sc[STATE_TOOTH_FORCE]
    coupling = sc[STATE_COUPLING:].copy()
    zeta = kstate.zeta[0] + 1j * kstate.zeta[1]
    q_p, v_p = _particular_state(problem, plan, step)
    sig = np.concatenate([[-(force - problem.reference_stiffness * sc[STATE_DEFLECTION])],
                          -coupling[3:] * force])
    eta = zeta + basis.input_gain * (sig @ plan.psi)
    q = q_p + basis.split.right @ kstate.rigid[0] + np.real(basis.out_q @ (basis.weights * eta))
    v = v_p + basis.split.right @ kstate.rigid[1] + np.real(basis.out_v @ (basis.weights * eta))
    return MeshState(step=step, displacement=q, velocity=v, tooth_force=force,
                     coupling=coupling, hook_state=kstate.hook_state.copy(),
                     regime=int(sc[STATE_REGIME]) if np.isfinite(sc[STATE_REGIME])
                     else classify_regime(sc[STATE_DEFLECTION], coupling[0]))

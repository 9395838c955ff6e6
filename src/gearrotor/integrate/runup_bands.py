"""The eigenbasis of one run-up band, packed for ``kernels.runup``, and its speed update.

A band is a run of segments with one eigenbasis, that of (M, C + Omega_b G, K) at the band
speed Omega_b.  With ``RunupOptions.gyroscopic_update = "first_order"`` the eigenvalues
follow the speed inside the band to first order,

    lambda_i(Omega) = lambda_i(Omega_b) + (Omega - Omega_b) d_i,
    d_i = d lambda_i / d Omega_1 = -psi_i(G v_i),

the classical first-order eigenvalue perturbation (e.g. Lancaster, *Lambda-matrices and
vibrating systems*, Pergamon 1966, on the perturbation of latent roots): the gyroscopic
force -(Omega - Omega_b) G q' projected on mode i by the same left eigenvector ``into``
that projects every force (psi_i), with v_i = ``out_v`` the mode's velocity shape.  The
eigenvectors stay those of Omega_b; the off-diagonal part of the projected gyroscopic term
is what is left out (its effect on the eigenvalues is of second order in Omega - Omega_b).
:func:`gyroscopic_correction` writes the same update as a dense matrix of the first-order
equations for the NumPy reference.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearrotor.integrate.eigenbasis import modal_basis, modal_plan
from gearrotor.integrate.errors import SimulationError
from gearrotor.kernels import runup as _kernel

UPDATES = ("first_order", "none")


def forcing_layout(problem):
    """(spec (n_f, 2): rotor, kind; vectors (n_f, n)) of the non-zero real forcing inputs."""
    spec, vectors = [], []
    kinds = (_kernel.FORCING_UNBALANCE_RE, _kernel.FORCING_UNBALANCE_IM,
             _kernel.FORCING_TORQUE_RE, _kernel.FORCING_TORQUE_IM)
    for r, rotor in enumerate(problem.rotors):
        parts = (rotor.unbalance.real, rotor.unbalance.imag, rotor.torque.real, rotor.torque.imag)
        for kind, vector in zip(kinds, parts, strict=True):
            if np.any(vector != 0.0):
                spec.append((r, kind))
                vectors.append(np.asarray(vector, dtype=float))
    n = problem.mass.shape[0]
    return (np.array(spec, dtype=np.int64).reshape(-1, 2),
            np.array(vectors, dtype=float).reshape(-1, n))


@dataclass(frozen=True)
class BandPlan:
    """Eigen-data of one band, packed for the kernel, and the state conversions."""

    model_arrays: dict
    basis: object
    mean: np.ndarray
    rigid_in: np.ndarray
    rigid_from_state: np.ndarray
    psi: np.ndarray  #: complex (n_in, n_modes)
    inputs: np.ndarray  #: (n_in, n) input vectors: w, g_k, forcing vectors
    speed: float  #: Omega_b [rad/s]
    slope: np.ndarray  #: complex (n_modes,): d lambda_i / d Omega_1 [-] (zero: no update)

    def eigenvalues(self, shift: float) -> np.ndarray:
        """lambda_i + shift d_i: the eigenvalues at Omega_b + shift [1/s]."""
        return self.basis.eigenvalues + shift * self.slope


def eigenvalue_slopes(basis, gyroscopic):
    """d lambda_i / d Omega_1 = -psi_i(G v_i) of the kept modes of ``basis`` [-]."""
    return -np.einsum("ij,ji->i", basis.into, gyroscopic @ basis.out_v)


def band_plan(problem, options, band_speed: float, first_dt: float) -> BandPlan:
    """Eigen-decomposition of (M, C + Omega_b G, K) and the packed arrays of the band."""
    stationary = problem.stationary(band_speed, first_dt)
    basis, reason = modal_basis(stationary)
    if basis is None:
        raise SimulationError(
            f"run-up kernel: no eigenbasis at {band_speed:.6g} rad/s ({reason}); use "
            "method='reference'")
    plan = modal_plan(stationary, basis)
    _, vectors = forcing_layout(problem)
    inputs = np.vstack([plan.inputs, vectors])
    psi = (basis.into @ inputs.T).T  # (n_in, n_modes)
    w = problem.mesh_direction
    dofs = np.asarray(options.record_dofs, dtype=np.int64)
    weights = basis.weights
    outputs = np.zeros((4 + 2 * dofs.size, weights.size))
    rows = [weights * (w @ basis.out_q), weights * (w @ basis.out_v)]
    rows += [weights * basis.out_q[d] for d in dofs]
    for k, row in enumerate(rows):
        outputs[2 * k], outputs[2 * k + 1] = row.real, row.imag
    split = basis.split
    rigid_gain = plan.rigid_in @ inputs.T
    slope = (eigenvalue_slopes(basis, problem.gyroscopic)
             if options.gyroscopic_update == "first_order"
             else np.zeros(weights.size, dtype=complex))
    arrays = dict(
        eigenvalues=np.ascontiguousarray(np.vstack([basis.eigenvalues.real,
                                                    basis.eigenvalues.imag])),
        eigenvalue_slope=np.ascontiguousarray(np.vstack([slope.real, slope.imag])),
        psi=np.ascontiguousarray(np.stack([psi.real, psi.imag], axis=1).reshape(-1, weights.size)),
        outputs=outputs,
        rigid_gain=np.ascontiguousarray(rigid_gain.reshape(split.n_rigid, inputs.shape[0])),
        rigid_out=np.ascontiguousarray(split.right.T @ w),
        rigid_mean=np.ascontiguousarray(plan.rigid_in @ stationary.mean_force),
        record_rigid=np.ascontiguousarray(split.right[dofs].reshape(dofs.size, split.n_rigid)),
        mean=np.concatenate([[w @ plan.mean], plan.mean[dofs]]),
    )
    return BandPlan(arrays, basis, plan.mean, plan.rigid_in, plan.rigid_in @ problem.mass,
                    psi, inputs, float(band_speed), slope)


def segment_coefficients(bp: BandPlan, h: float, shift: float, n_dof: int):
    """The kernel's per-segment coefficients (``kernels.runup.RunupWork``) at h, shift."""
    n_in = bp.inputs.shape[0]
    a = bp.model_arrays
    work = _kernel.runup_work(a["outputs"], n_in, n_dof)
    _kernel.segment_coefficients(h, shift, a["eigenvalues"], a["eigenvalue_slope"], a["psi"],
                                 a["outputs"], a["rigid_gain"], a["rigid_out"],
                                 a["record_rigid"], work.amplification, work.gain, work.gains,
                                 work.chi)
    return work


def to_band(bp: BandPlan, q, v, sigma, h: float, shift: float):
    """Physical (q, v) at a step with inputs sigma -> (zeta, rigid rows) of the band."""
    basis = bp.basis
    split = basis.split
    q_h = q - bp.mean
    rho = bp.rigid_from_state @ q_h
    rho_rate = bp.rigid_from_state @ v
    q_e = q_h - split.right @ rho
    v_e = v - split.right @ rho_rate
    eta = basis.from_state[0] @ q_e + basis.from_state[1] @ v_e
    b = (0.5 * h) / (1.0 - 0.5 * h * bp.eigenvalues(shift))
    zeta = eta - b * (sigma @ bp.psi)
    rigid = np.zeros((3, split.n_rigid))
    rigid[0], rigid[1] = rho, rho_rate
    rigid[2] = bp.model_arrays["rigid_mean"] + bp.model_arrays["rigid_gain"] @ sigma
    return np.ascontiguousarray(np.vstack([zeta.real, zeta.imag])), rigid


def from_band(bp: BandPlan, zeta, rigid, sigma, h: float, shift: float):
    """The inverse of :func:`to_band`: (q, v) of the band's state."""
    basis = bp.basis
    b = (0.5 * h) / (1.0 - 0.5 * h * bp.eigenvalues(shift))
    eta = zeta[0] + 1j * zeta[1] + b * (sigma @ bp.psi)
    q = bp.mean + basis.split.right @ rigid[0] + np.real(basis.out_q @ (basis.weights * eta))
    v = basis.split.right @ rigid[1] + np.real(basis.out_v @ (basis.weights * eta))
    return q, v


def gyroscopic_correction(bp: BandPlan) -> np.ndarray:
    """T (2n, 2n): the update's change of (q', q') per unit shift, applied to (q - q_0, q').

    The first-order equations of the band are y' = A(Omega_b) y + b + (Omega - Omega_b)
    T (y - (q_0, 0)), y = (q, q'), q_0 the static mean: T = Q diag(d) Q^-1 on the elastic
    modes (Q the map from eta to y), zero on the rigid-body coordinates and the mean.
    """
    basis = bp.basis
    split = basis.split
    n = bp.mean.size
    elastic = np.eye(n) - split.right @ bp.rigid_from_state
    into_q = basis.from_state[0] @ elastic
    into_v = basis.from_state[1] @ elastic
    scaled = basis.weights * bp.slope
    out = np.vstack([basis.out_q, basis.out_v]) * scaled
    return np.real(np.hstack([out @ into_q, out @ into_v]))

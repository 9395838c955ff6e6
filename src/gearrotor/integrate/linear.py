"""Linear-algebra helpers of the engine: rigid-body subspace and elastic complement.

A rigid-body mode here is a vector phi with K phi = 0 and C phi = 0 (e.g. both gears
turning in the gear ratio): the first-order matrix then has a zero eigenvalue with a
Jordan block (phi, 0), (0, phi), which no eigenbasis can represent. The engine splits
q = Phi_r rho + q_e with Psi_r^T M q_e = 0 (Psi_r: left null vectors, Psi_r^T K =
Psi_r^T C = 0), which decouples exactly:

    m_r rho'' = Psi_r^T f,        m_r = Psi_r^T M Phi_r       (double integrator)
    M q_e'' + C q_e' + K q_e = Pi f,   Pi = I - M Phi_r m_r^-1 Psi_r^T.

Because the split is a change of basis of the first-order state, the trapezoidal rule on
the split system is the trapezoidal rule on the full system.
"""

import hashlib
import threading
import warnings
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
import scipy.linalg


@dataclass(frozen=True)
class RigidSplit:
    """Rigid-body subspace and its elastic complement."""

    right: np.ndarray  #: Phi_r (n, n_r), orthonormal
    left: np.ndarray  #: Psi_r (n, n_r), orthonormal
    rigid_mass: np.ndarray  #: m_r = Psi_r^T M Phi_r (n_r, n_r)
    elastic_basis: np.ndarray  #: T_e (n, n - n_r), orthonormal, Psi_r^T M T_e = 0
    projector: np.ndarray  #: Pi (n, n)
    reason: str | None  #: why the split is unusable (then the dense step is used)

    @property
    def n_rigid(self):
        return self.right.shape[1]


def _null_space(blocks, rtol):
    stacked = np.vstack(blocks)
    _, sigma, vt = np.linalg.svd(stacked)
    scale = sigma[0] if sigma.size and sigma[0] > 0 else 1.0
    rank = int(np.sum(sigma > rtol * scale))
    return vt[rank:].T


#: Splits of the last few matrix triples: the modal basis and the static equilibrium of
#: one problem need the same split (three SVDs), e.g. at every point of a sweep.
_SPLITS: OrderedDict[bytes, RigidSplit] = OrderedDict()
_SPLITS_KEPT = 4
_SPLITS_LOCK = threading.Lock()


def rigid_split(mass, damping, stiffness, *, rtol=1e-10):
    """Rigid-body modes (K phi = C phi = 0) of M q'' + C q' + K q = f and their complement.

    The null spaces are computed in mass-scaled coordinates (D = diag(M)^-1/2) with the
    damping scaled by sqrt(||D K D||), so that translations and rotations of very different
    units compare fairly; ``rtol`` is relative to the largest singular value.

    The result of bitwise-equal inputs is remembered (the last few; its arrays are
    read-only), since a problem's modal basis and its static equilibrium both need it.
    """
    arrays = [np.ascontiguousarray(a, dtype=float) for a in (mass, damping, stiffness)]
    digest = hashlib.blake2b(repr((rtol, arrays[0].shape)).encode(), digest_size=20)
    for a in arrays:
        digest.update(a.data)
    key = digest.digest()
    with _SPLITS_LOCK:  # workers of an existing Dask cluster may run several threads
        if key in _SPLITS:
            _SPLITS.move_to_end(key)
            return _SPLITS[key]
    split = _rigid_split(*arrays, rtol=rtol)
    for a in (split.right, split.left, split.rigid_mass, split.elastic_basis, split.projector):
        a.setflags(write=False)
    with _SPLITS_LOCK:
        _SPLITS[key] = split
        while len(_SPLITS) > _SPLITS_KEPT:
            _SPLITS.popitem(last=False)
    return split


def _rigid_split(mass, damping, stiffness, *, rtol):
    n = mass.shape[0]
    d = 1.0 / np.sqrt(np.abs(np.diag(mass)))
    k_scaled = d[:, None] * stiffness * d[None, :]
    c_scaled = d[:, None] * damping * d[None, :]
    k_norm = np.linalg.norm(k_scaled, 2)
    c_weight = np.sqrt(k_norm) if k_norm > 0 else 1.0
    right_scaled = _null_space([k_scaled, c_weight * c_scaled], rtol)
    left_scaled = _null_space([k_scaled.T, c_weight * c_scaled.T], rtol)
    empty = np.zeros((n, 0))
    if right_scaled.shape[1] != left_scaled.shape[1]:
        return RigidSplit(empty, empty, np.zeros((0, 0)), np.eye(n), np.eye(n),
                          f"{right_scaled.shape[1]} right but {left_scaled.shape[1]} left "
                          "rigid-body vectors")
    n_rigid = right_scaled.shape[1]
    if n_rigid == 0:
        return RigidSplit(empty, empty, np.zeros((0, 0)), np.eye(n), np.eye(n), None)
    right, _ = np.linalg.qr(d[:, None] * right_scaled)
    left, _ = np.linalg.qr(d[:, None] * left_scaled)
    rigid_mass = left.T @ mass @ right
    if np.linalg.cond(rigid_mass) > 1e10:
        return RigidSplit(empty, empty, np.zeros((0, 0)), np.eye(n), np.eye(n),
                          "singular rigid-body mass Psi_r^T M Phi_r")
    q_full, _ = np.linalg.qr(mass @ left, mode="complete")
    elastic = q_full[:, n_rigid:]
    projector = np.eye(n) - mass @ right @ np.linalg.solve(rigid_mass, left.T)
    return RigidSplit(right, left, rigid_mass, elastic, projector, None)


def first_order_matrix(mass, damping, stiffness):
    """A = [[0, I], [-M^-1 K, -M^-1 C]] of the state (q, q')."""
    n = mass.shape[0]
    minv_k = np.linalg.solve(mass, stiffness)
    minv_c = np.linalg.solve(mass, damping)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-minv_k, -minv_c]])


def unstable_modes(mass, damping, stiffness, *, tol=1e-9):
    """(count, max real part) of eigenvalues of the linear part with Re > tol |lambda|_max."""
    lam = np.linalg.eigvals(first_order_matrix(mass, damping, stiffness))
    scale = max(np.max(np.abs(lam)), 1e-300)
    unstable = lam.real > tol * scale
    return int(np.sum(unstable)), float(np.max(lam.real))


def factor_checked(matrix, max_condition):
    """LU factors of a square ``matrix`` for :func:`scipy.linalg.lu_solve`, or None when
    its 1-norm condition number exceeds ``max_condition`` (LAPACK ``gecon`` estimate).

    One factorisation serves the singularity check and the solves; a 2-norm condition
    number (``np.linalg.cond``) would cost an SVD on top.
    """
    matrix = np.asarray(matrix)
    with warnings.catch_warnings():  # an exactly singular matrix: rcond = 0 below
        warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
        lu, piv = scipy.linalg.lu_factor(matrix, check_finite=False)
    if matrix.size == 0:  # an empty system (no elastic DOF): nothing to check
        return lu, piv
    gecon = scipy.linalg.get_lapack_funcs("gecon", (lu,))
    rcond, info = gecon(lu, np.linalg.norm(matrix, 1), norm="1")
    if info != 0 or not rcond * max_condition >= 1.0:
        return None
    return lu, piv

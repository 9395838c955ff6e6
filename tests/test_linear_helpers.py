"""The engine's linear-algebra helpers: the checked LU factorisation and the split memo."""

from __future__ import annotations

import numpy as np
import scipy.linalg

from gearrotor.integrate.linear import factor_checked, rigid_split


def test_factor_checked_solves_refuses_singular_and_accepts_empty(capfd):
    """Same solution as np.linalg.solve; None when singular; an empty system is solvable.

    Why: it replaced np.linalg.cond (an SVD) in the statics and the particular response;
    an all-rigid problem has an empty elastic system, which LAPACK's gecon rejects with a
    message on stdout (that would corrupt --json output).
    """
    rng = np.random.default_rng(3)
    a = rng.normal(size=(6, 6)) + 6 * np.eye(6)
    b = rng.normal(size=6)
    factors = factor_checked(a, 1e13)
    np.testing.assert_allclose(scipy.linalg.lu_solve(factors, b), np.linalg.solve(a, b),
                               rtol=1e-13)
    singular = a.copy()
    singular[:, 2] = singular[:, 1]
    assert factor_checked(singular, 1e13) is None
    assert factor_checked(np.diag([1.0, 1e-15]), 1e13) is None  # cond_1 = 1e15
    complex_matrix = a + 1j * np.eye(6)
    assert factor_checked(complex_matrix, 1e13) is not None
    empty = factor_checked(np.zeros((0, 0)), 1e13)
    assert empty is not None and scipy.linalg.lu_solve(empty, np.zeros(0)).shape == (0,)
    assert capfd.readouterr().out == ""


def test_rigid_split_memo_returns_the_same_read_only_split():
    """Bitwise-equal matrices give the remembered split; its arrays cannot be changed.

    Why: the modal basis and the static equilibrium share it; a caller writing into it
    would change the other's result.
    """
    k = np.array([[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]])
    k_free = k.copy()
    k_free[0, 0] = 1.0  # a free chain: one rigid mode
    m, c = np.eye(3), 0.01 * k_free
    first = rigid_split(m, c, k_free)
    again = rigid_split(m.copy(), c.copy(), k_free.copy())
    assert again is first and first.n_rigid == 1
    assert not first.projector.flags.writeable
    other = rigid_split(m, 0.01 * k, k)
    assert other is not first and other.n_rigid == 0

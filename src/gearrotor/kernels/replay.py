"""Compiled chain of the tribology hook's states over a recorded run (the channel replay).

:func:`hook_chain_loop` is the loop, written once; :func:`hook_chain` is its compiled form,
and the loop run by the interpreter on lists of floats (:func:`hook_chain_python`) is the
reference (tests/test_contact_integrals.py compares the two bit for bit).  For each recorded
step n, from the hook's state (k, b_eff, c) read for it,

    s_{n-1} = sgn(Δ_{n-1}) if |Δ_{n-1}| > b_eff, else 0                 (contact side)
    F_m,{n-1} = k (Δ_{n-1} − s b_n) [if in contact] + c Δ'_{n-1} [if in contact or
                damping "always"]                                       (Eq. 4)
    k ← 1 / (1/k_j + e_T / (s F_m))  on a loaded flank (s F_m > 0, e_T ≠ 0), else k_j
                                                                         (Eq. 8, Eq. 22)
    b_eff, e_T: of the loaded flank if s P_{n-1} > 0, else of the unloaded mesh
    c ← c_j

with k = 0 in the state meaning "no history" (then k, c of the phase's tables).  The
state of step 0 is the one the hook reads for step 1, so it is reset to the initial state
after the first pass.  Returns s_{n-1} and F_m,{n-1} of every step.

Pure Python costs ~1 µs per step (12 800 steps per point of the sweep issue's record);
the compiled loop, a few ns.

References
----------
.. [1] Wang et al., Mech. Sci. 12, 677-688, 2021, Eqs. 4, 8, 22.
.. [2] MODEL.md §13-§14.
"""

import numpy as np
from numba import njit


def hook_chain_loop(d_prev, r_prev, p_prev, e_loaded, b_loaded, e_unloaded, b_unloaded,
                    k_table, c_table, state0, b_n, always):
    """(s_{n-1} int64 (n,), F_m,{n-1} (n,)) of the recorded steps; see the module docstring.

    ``state0`` = (e_T, k, b_eff, c) of the hook's state read for steps 0 and 1; the other
    sequences are per step (``*_loaded``, ``*_unloaded``: e_T and b_eff of the loaded and
    the unloaded flank, ``k_table``, ``c_table``: the phase's k_j and c_j).  Arrays for
    :func:`hook_chain`, lists of floats for :func:`hook_chain_python`.
    """
    n = len(d_prev)
    side_prev = np.zeros(n, dtype=np.int64)
    fm_prev = np.zeros(n)
    k_state, b_state, c_state = state0[1], state0[2], state0[3]
    for i in range(n):
        d = d_prev[i]
        if k_state == 0.0:
            k_state, c_state = k_table[i], c_table[i]
        s = 1 if d > b_state else (-1 if d < -b_state else 0)
        fm = 0.0
        if s != 0:
            fm = k_state * (d - s * b_n)
        if s != 0 or always:
            fm = fm + c_state * r_prev[i]
        side_prev[i] = s
        fm_prev[i] = fm
        loaded = s * p_prev[i] > 0.0
        e_t = e_loaded[i] if loaded else e_unloaded[i]
        flank = s * fm
        compliance = 1.0 / k_table[i]
        if s != 0 and flank > 0.0 and e_t != 0.0:
            compliance = compliance + 1.0 / (flank / e_t)
        k_state = 1.0 / compliance
        b_state = b_loaded[i] if loaded else b_unloaded[i]
        c_state = c_table[i]
        if i == 0:
            k_state, b_state, c_state = state0[1], state0[2], state0[3]
    return side_prev, fm_prev


#: :func:`hook_chain_loop` compiled (the replay of ``integrals="compiled"``).
hook_chain = njit(cache=True)(hook_chain_loop)


def hook_chain_python(d_prev, r_prev, p_prev, e_loaded, b_loaded, e_unloaded, b_unloaded,
                      k_table, c_table, state0, b_n, always):
    """:func:`hook_chain_loop` run by the interpreter: the reference of :func:`hook_chain`.

    Same arguments; the arrays are read as lists of Python floats (several times faster
    than indexing arrays element by element, and the same IEEE operations as the compiled
    loop).
    """
    return hook_chain_loop(
        *(np.asarray(a, dtype=float).tolist() for a in (
            d_prev, r_prev, p_prev, e_loaded, b_loaded, e_unloaded, b_unloaded, k_table,
            c_table, state0)),
        float(b_n), bool(always))

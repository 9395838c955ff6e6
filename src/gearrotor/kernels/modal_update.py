"""The per-mode update of the modal kernels: one step of the trapezoidal rule per mode.

Both the stationary modal kernel (``kernels.modal``) and the run-up kernel
(``kernels.runup``) advance the modal coordinates zeta_i (the complex eigenbasis of the
elastic first-order matrix, carried as zeta = eta - B sum_m psi_m sigma_m) by

    zeta_i(n+1) = A_i zeta_i(n) + sum_m G_mi sigma_m(n),   G_m = (A + 1) B psi_m,

and read the mesh deflection and its rate of the new zeta as d = Re(sum_i W_i zeta_i) and
v = Re(sum_i WV_i zeta_i), with A_i = (1 + h lambda_i / 2) / (1 - h lambda_i / 2) and
B_i = (h / 2) / (1 - h lambda_i / 2) (the trapezoidal rule, Newmark gamma = 1/2,
beta = 1/4, on the first-order form; see the module docstrings of both kernels).
"""

from numba import njit

# rows of the table of the update (float64[ROW_G + 2 n_in, n_modes]; re, im row pairs)
ROW_A = 0  #: re, im of A_i
ROW_W = 2  #: re, im of the deflection weights W_i (2 for a conjugate pair, 1 for a real mode)
ROW_WV = 4  #: re, im of the deflection-rate weights WV_i
ROW_G = 6  #: re, im of G_0, then of G_m at ROW_G + 2 m


# Compiled with fastmath 'reassoc' and 'contract' only: 'reassoc' lets the two reductions
# vectorise (it only reorders the sums), 'contract' fuses a * b + c into one FMA (one
# rounding instead of two; ~30 instead of ~16 operations per mode without it).  Neither
# changes the handling of NaN/Inf or signed zeros; the results are deterministic for a given
# machine and differ from the plain order of operations by round-off only (kernel ==
# reference to 1e-9 is tested, tests/test_kernel_fast_paths.py, tests/test_runup.py).  Not
# inlined: inlined into a step loop it loses its fastmath flags (2x slower, see
# docs/performance.md).  The inputs are a homogeneous tuple: numba compiles one version per
# tuple length, so the loop over the inputs has a compile-time trip count and is unrolled
# into one fused pass over the modes that vectorises across the modes (a loop over an input
# array of run-time length does not: ``kernels.runup._sweep_inputs`` takes one pass per
# input instead).  One table for all rows: with the rows of A, G and W, WV as three views
# (four arrays with zeta) the loop with five and eight inputs shuffled the row pointers
# between registers and was not interleaved (numba's inspect_asm), a few per cent slower
# in isolation than the functions this one replaced (docs/performance.md).
@njit(cache=True, fastmath={"reassoc", "contract"})
def modal_update(table, zeta, inputs):
    """zeta <- A zeta + sum_m G_m sigma_m; return Re(W . zeta), Re(WV . zeta) of the new zeta.

    Parameters
    ----------
    table : float64[>= ROW_G + 2 len(inputs), n_modes]
        Re and Im rows of A_i [-] (ROW_A), of the deflection weights W_i [m per unit of
        zeta] (ROW_W), of the rate weights WV_i [m/s per unit of zeta] (ROW_WV) and of the
        gains G_m [per unit of sigma_m] (ROW_G + 2 m).
    zeta : float64[2, n_modes]
        Re and Im rows of the modal coordinates, updated in place.
    inputs : UniTuple(float64, n_in)
        The scalar inputs sigma_m(n) of the step [N] (sigma_0 along the mesh direction,
        then the friction and, in the run-up, the forcing inputs).

    Returns
    -------
    (d, v) : float, float
        Re(W . zeta) [m] and Re(WV . zeta) [m/s] of the updated zeta.

    Notes
    -----
    zeta_i(n+1) = A_i zeta_i(n) + sum_m G_mi sigma_m(n), d = Re(sum_i W_i zeta_i(n+1)),
    v = Re(sum_i WV_i zeta_i(n+1)): the recurrence of the module docstring, in real
    arithmetic (re, im rows), one pass over the modes.
    """
    dsum = 0.0
    vsum = 0.0
    for i in range(zeta.shape[1]):
        zr = zeta[0, i]
        zi = zeta[1, i]
        nr = table[ROW_A, i] * zr - table[ROW_A + 1, i] * zi
        ni = table[ROW_A, i] * zi + table[ROW_A + 1, i] * zr
        for m in range(len(inputs)):
            nr += table[ROW_G + 2 * m, i] * inputs[m]
            ni += table[ROW_G + 2 * m + 1, i] * inputs[m]
        zeta[0, i] = nr
        zeta[1, i] = ni
        dsum += table[ROW_W, i] * nr - table[ROW_W + 1, i] * ni
        vsum += table[ROW_WV, i] * nr - table[ROW_WV + 1, i] * ni
    return dsum, vsum

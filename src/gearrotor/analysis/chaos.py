"""Chaos indicators: the 0-1 test and the largest Lyapunov exponent (two trajectories).

Both indicators are physics-free (MODEL.md §19); the exponent lives in
:mod:`gearrotor.analysis.lyapunov` and is re-exported here:

- :func:`zero_one_test` works on a scalar series, typically one coordinate of the
  Poincaré section samples of a steady response;
- :func:`largest_lyapunov_two_trajectory` works on any integrator wrapped as
  ``advance(state, duration) -> new_state``; it uses no Jacobian, so it applies
  to the non-smooth mesh force (backlash, damping that switches off in
  separation), where a variational method would need saltation matrices.

References
----------
.. [1] G. A. Gottwald, I. Melbourne, "A new test for chaos in deterministic
       systems", Proc. R. Soc. Lond. A 460, 603-611, 2004.
.. [2] G. A. Gottwald, I. Melbourne, "On the implementation of the 0-1 test for
       chaos", SIAM J. Appl. Dyn. Syst. 8(1), 129-145, 2009.
.. [3] G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn, "Lyapunov
       characteristic exponents for smooth dynamical systems and for Hamiltonian
       systems; a method for computing all of them", Meccanica 15, 9-20, 1980.
.. [4] J. C. Sprott, Chaos and Time-Series Analysis, Oxford University Press,
       2003 (Lorenz system: largest exponent 0.9056).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.fft import next_fast_len

from gearrotor.analysis import lyapunov
from gearrotor.analysis.checks import check_integer
from gearrotor.analysis.lyapunov import *  # noqa: F403  (re-exports lyapunov.__all__)

#: The names of :mod:`gearrotor.analysis.lyapunov`, re-exported, and the 0-1 test's.
__all__ = [*lyapunov.__all__, "ZeroOneResult", "correlation_lag", "zero_one_test",
           "zero_one_test_decorrelated"]


# ---------------------------------------------------------------------------------
# 0-1 test
# ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class ZeroOneResult:
    """Result of :func:`zero_one_test`.

    Attributes
    ----------
    K : float
        Median of ``K_c`` over the values of c: about 1 for chaotic, about 0 for
        regular dynamics; exactly 0 when ``constant_input`` is True [-].
    K_c : numpy.ndarray, shape (n_c,)
        Correlation coefficient of the modified mean-square displacement with n,
        for each c [-].
    c : numpy.ndarray, shape (n_c,)
        The frequencies c used, drawn uniformly from ``c_range`` [rad per sample].
    constant_input : bool
        True when the series is constant up to the tolerance; the test is then
        not run, ``K`` is 0 and ``K_c`` is all zeros (a fixed point of the
        section is regular, and the correlation of a constant is undefined).
    n_cut : int
        Largest lag n used in the correlation [samples].
    stride : int
        Every ``stride``-th sample of the input was used (1 unless sub-sampled by
        :func:`zero_one_test_decorrelated`) [samples].
    """

    K: float
    K_c: np.ndarray
    c: np.ndarray
    constant_input: bool
    n_cut: int
    stride: int = 1


_BLOCK_ELEMENTS = 1 << 22


def _zero_one_kc(phi: np.ndarray, c: np.ndarray, n_cut: int, n_fft: int) -> np.ndarray:
    """K_c for a block of c; see :func:`zero_one_test` for the equations.

    The series is split as phi = m + psi (m its mean) and the algebra done exactly:
    with z the translation variables of psi and E(n) = Σ_{k=1..n} e^{ikc},

        D_c(n) = M_c[psi](n) + 2 m Re( conj(E(n)) mean_j (z(j+n) - z(j)) e^{-ijc} ),

    because V_osc = m² |E(n)|² cancels the m² term of M_c[phi] identically. This
    is the same D_c as in [2], without the round-off of a large mean.
    """
    n = phi.size
    m = float(np.mean(phi))
    psi = phi - m
    j = np.arange(1, n + 1, dtype=float)
    lags = np.arange(1, n_cut + 1)
    count = (n - lags).astype(float)
    rot = np.exp(1j * np.outer(c, j))  # e^{ijc}, shape (n_c, N)
    z = np.cumsum(psi * rot, axis=1)  # p_c + i q_c of psi
    abs2 = np.abs(z) ** 2
    csum = np.concatenate([np.zeros((c.size, 1)), np.cumsum(abs2, axis=1)], axis=1)
    tail = csum[:, n][:, np.newaxis] - csum[:, lags]  # Σ_{j=1..N-n} |z(j+n)|²
    head = csum[:, n - lags]  # Σ_{j=1..N-n} |z(j)|²
    # Σ_{j=1..N-n} z(j+n) conj(z(j)): autocorrelation by FFT, padded against wrap-around.
    spectrum = np.fft.fft(z, n=n_fft, axis=1)
    cross = np.fft.ifft(np.abs(spectrum) ** 2, axis=1)[:, lags].real
    msd = (tail + head - 2.0 * cross) / count
    # Mean term: mean_j (z(j+n) - z(j)) e^{-ijc}, from cumulative sums of w = z e^{-ijc}.
    w = np.cumsum(z * np.conj(rot), axis=1)
    w = np.concatenate([np.zeros((c.size, 1), dtype=complex), w], axis=1)
    phase = np.exp(1j * np.outer(c, lags))
    drift = (phase * (w[:, n][:, np.newaxis] - w[:, lags]) - w[:, n - lags]) / count
    e_n = np.cumsum(phase, axis=1)  # E(n) = Σ_{k=1..n} e^{ikc}
    d = msd + 2.0 * m * np.real(np.conj(e_n) * drift)

    xi = lags - lags.mean()
    dd = d - d.mean(axis=1, keepdims=True)
    denom = np.sqrt(np.sum(xi**2) * np.sum(dd**2, axis=1))
    safe = np.where(denom > 0.0, denom, 1.0)
    return np.where(denom > 0.0, (dd @ xi) / safe, 0.0)


def zero_one_test(
    series,
    *,
    n_c: int = 100,
    c_range: tuple[float, float] = (np.pi / 5, 4 * np.pi / 5),
    n_cut: int | None = None,
    seed: int = 0,
    constant_rtol: float = 1e-9,
    constant_atol: float = 0.0,
) -> ZeroOneResult:
    """0-1 test for chaos of Gottwald and Melbourne, correlation method.

    Parameters
    ----------
    series : array_like, shape (N,)
        Scalar observable phi_j, j = 1..N, e.g. one coordinate of the Poincaré
        section samples [any unit].
    n_c : int, optional
        Number of values of c [-]. Default 100, as in [2]_.
    c_range : (float, float), optional
        Open interval from which the c are drawn uniformly [rad per sample].
        Default (π/5, 4π/5), as in [2]_, which avoids the resonances c = 0, π.
    n_cut : int, optional
        Largest lag n of the mean-square displacement [samples]. Default N // 10,
        as in [2]_; must satisfy 3 <= n_cut < N.
    seed : int, optional
        Seed of the generator that draws the c, so that the result is
        reproducible [-]. Default 0.
    constant_rtol : float, optional
        The series counts as constant when its standard deviation is at most
        ``constant_rtol * max|phi|`` [-]. Default 1e-9.
    constant_atol : float, optional
        ... or at most ``constant_atol`` [unit of the series]. Default 0.

    Returns
    -------
    ZeroOneResult
        ``K``, ``K_c``, ``c``, ``constant_input`` and ``n_cut``.

    Notes
    -----
    For each c, with phi the series (the correlation method of [2]_):

        p_c(n) = Σ_{j=1..n} phi_j cos(j c),   q_c(n) = Σ_{j=1..n} phi_j sin(j c),
        M_c(n) = mean_{j=1..N-n} [p_c(j+n) - p_c(j)]² + [q_c(j+n) - q_c(j)]²,
        D_c(n) = M_c(n) - V_osc(c, n),
        V_osc(c, n) = (mean phi)² (1 - cos n c) / (1 - cos c),
        K_c = corr(n, D_c(n)),  n = 1..n_cut,

    and K = median over c of K_c. M_c grows linearly in n for chaotic data and
    stays bounded for regular data, hence K ≈ 1 or ≈ 0. The average over
    ``j = 1..N-n`` follows the reference implementation of the 2009 paper
    (P. Matthews, ``z1test.m``). The c are drawn at random (seeded) because a
    regular series resonates with the few c that match its frequencies, giving
    K_c ≈ 1 there; the median discards them.

    The c are handled together in blocks (arrays of shape (block, N)), and the
    cross term Σ_j z(j+n) conj(z(j)) of the mean-square displacement, with
    z = p + i q, is the autocorrelation of z computed by FFT, so there is no
    loop over n; the cost is O(n_c N log N). The mean of phi is split off and
    its contribution to M_c, which V_osc removes, cancelled algebraically
    rather than numerically, so a small variation on a large mean (a shaft
    displacement around its static deflection) keeps its digits.

    Caveats (discussed in [2]_): noise and measurement jitter look chaotic to the
    test, so a series that is constant up to integration noise must be caught by
    ``constant_rtol``/``constant_atol`` (or classified periodic from its section
    first); a continuous signal sampled much faster than its own time scale
    ("oversampled") gives wrong answers; use section samples. Convergence for
    quasi-periodic data is slower than for periodic data.

    Examples
    --------
    >>> zero_one_test(np.full(500, 2.5)).K
    0.0
    >>> x = np.empty(3000); x[0] = 0.3
    >>> for j in range(1, x.size):
    ...     x[j] = 3.97 * x[j - 1] * (1.0 - x[j - 1])
    >>> zero_one_test(x).K > 0.9
    True
    """
    phi = np.asarray(series, dtype=float)
    if phi.ndim != 1:
        raise ValueError(
            f"series must be a 1-D array (one scalar observable), got shape {phi.shape}; "
            "pass one coordinate of the section samples, e.g. samples[:, 0]"
        )
    if not np.all(np.isfinite(phi)):
        raise ValueError("series contains nan or inf; drop them before the 0-1 test")
    n_c = check_integer("n_c", n_c)
    lo, hi = (float(v) for v in c_range)
    if not (0.0 < lo < hi < np.pi):
        raise ValueError(
            f"c_range must satisfy 0 < low < high < pi [rad], got {c_range!r}; "
            "the default (pi/5, 4*pi/5) avoids the resonances at 0 and pi"
        )
    n = phi.size
    if n_cut is None:
        n_cut = n // 10
    if isinstance(n_cut, bool) or int(n_cut) != n_cut or not (3 <= n_cut < n):
        raise ValueError(
            f"n_cut must be an integer with 3 <= n_cut < N = {n}, got {n_cut!r} "
            f"(default N // 10); a series of at least 30 samples is needed, "
            "and a few thousand give a reliable K"
        )
    n_cut = int(n_cut)
    if constant_rtol < 0.0 or constant_atol < 0.0:
        raise ValueError(
            f"constant_rtol and constant_atol must be >= 0, got {constant_rtol!r}, "
            f"{constant_atol!r}"
        )

    c = np.random.default_rng(seed).uniform(lo, hi, size=n_c)
    scale = float(np.max(np.abs(phi)))
    spread = float(np.std(phi))
    if spread <= max(constant_rtol * scale, constant_atol):
        return ZeroOneResult(K=0.0, K_c=np.zeros(n_c), c=c, constant_input=True, n_cut=n_cut)

    # Blocks of c bound the memory to about _BLOCK_ELEMENTS complex numbers.
    n_fft = next_fast_len(n + n_cut)
    block = max(1, _BLOCK_ELEMENTS // n_fft)
    k_c = np.concatenate(
        [_zero_one_kc(phi, c[i : i + block], n_cut, n_fft) for i in range(0, n_c, block)]
    )
    return ZeroOneResult(K=float(np.median(k_c)), K_c=k_c, c=c, constant_input=False, n_cut=n_cut)


def correlation_lag(series) -> int | None:
    """First lag at which the autocorrelation of a series is <= 0 [samples].

    Parameters
    ----------
    series : array_like, shape (N,)
        Scalar series [any unit].

    Returns
    -------
    int or None
        The smallest lag m >= 1 with r(m) <= 0, r the autocorrelation of the
        series minus its mean; None when there is none up to N // 2 (a periodic
        or quasi-periodic series whose correlation does not decay) or the
        series is constant.

    Notes
    -----
    The first zero of the autocorrelation is the usual correlation time of a
    series (the delay of the delay-embedding literature). Sampled no faster
    than that, consecutive samples are roughly uncorrelated.

    Examples
    --------
    >>> correlation_lag(np.cos(2 * np.pi * np.arange(400) / 40))
    10
    """
    x = np.asarray(series, dtype=float)
    x = x - x.mean()
    n = x.size
    if n < 4 or not np.any(x != 0.0):
        return None
    spectrum = np.fft.rfft(x, n=next_fast_len(2 * n))
    acf = np.fft.irfft(np.abs(spectrum) ** 2)[: n // 2 + 1]
    below = np.nonzero(acf[1:] <= 0.0)[0]
    return int(below[0] + 1) if below.size else None


def zero_one_test_decorrelated(series, *, min_samples: int = 1000,
                               **options) -> ZeroOneResult | None:
    """0-1 test on a series sub-sampled to its correlation time, or None (abstain).

    Parameters
    ----------
    series : array_like, shape (N,)
        Scalar observable in time order, e.g. one coordinate of section samples
        [any unit].
    min_samples : int, optional
        Fewest samples the sub-sampled series must keep [-]. Default 1000 (the
        test needs "thousands" [2]_; 1000 keeps it usable on 2 T_c of
        once-per-mesh-period samples sub-sampled to a quarter of a revolution).
    **options
        Passed to :func:`zero_one_test` (``n_c``, ``c_range``, ``seed``, ...).

    Returns
    -------
    ZeroOneResult or None
        The test on ``series[::stride]`` with ``stride`` = :func:`correlation_lag`,
        or None when the rules do not hold: the autocorrelation does not fall to 0
        within N / 2 samples (a regular series that is oversampled however it is
        thinned; the recurrence and the exponent decide it) or fewer than
        ``min_samples`` samples remain. A constant series gives the constant
        result of :func:`zero_one_test` (K = 0).

    Notes
    -----
    Sampling rule: sample no faster than the correlation time of the response,
    taken as the first zero of its autocorrelation. An oversampled continuous
    signal drifts smoothly from sample to sample and its mean-square
    displacement grows for a while, so K comes out anywhere between -1 and 1
    for periodic data ([2]_; MODEL.md §19a: K wanders over ±0.7 on periodic
    responses of the example sampled every mesh period).

    Examples
    --------
    >>> x = np.empty(3000); x[0] = 0.3
    >>> for j in range(1, x.size):
    ...     x[j] = 3.97 * x[j - 1] * (1.0 - x[j - 1])
    >>> res = zero_one_test_decorrelated(x)
    >>> res.stride, res.K > 0.9
    (1, True)
    >>> zero_one_test_decorrelated(np.sin(0.01 * np.arange(3000))) is None
    True
    """
    phi = np.asarray(series, dtype=float)
    min_samples = check_integer("min_samples", min_samples, minimum=30)
    if phi.ndim != 1 or phi.size < min_samples:
        return None
    if float(np.std(phi)) <= options.get("constant_rtol", 1e-9) * float(np.max(np.abs(phi))):
        return replace(zero_one_test(phi, **options), stride=1)
    lag = correlation_lag(phi)
    if lag is None or phi.size // lag < min_samples:
        return None
    return replace(zero_one_test(phi[::lag], **options), stride=lag)

"""Largest Lyapunov exponent by the two-trajectory method, fixed length or run to an error.

Physics-free (MODEL.md §19): the estimators work on any integrator wrapped as
``advance(state, duration) -> new_state``; they use no Jacobian, so they apply to the
non-smooth mesh force (backlash, damping that switches off in separation), where a
variational method would need saltation matrices. Re-exported by
:mod:`gearrotor.analysis.chaos`.

References
----------
.. [1] G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn, "Lyapunov
       characteristic exponents for smooth dynamical systems and for Hamiltonian
       systems; a method for computing all of them", Meccanica 15, 9-20, 1980.
.. [2] J. C. Sprott, Chaos and Time-Series Analysis, Oxford University Press,
       2003 (Lorenz system: largest exponent 0.9056).
.. [3] J. M. Flegal, G. L. Jones, "Batch means and spectral variance estimators in
       Markov chain Monte Carlo", Ann. Statist. 38(2), 1034-1070, 2010.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from gearrotor.analysis.checks import check_integer

__all__ = [
    "ConvergedLyapunov",
    "LyapunovResult",
    "batch_means_error",
    "largest_lyapunov_converged",
    "largest_lyapunov_two_trajectory",
]


# ---------------------------------------------------------------------------------
# Largest Lyapunov exponent, two-trajectory method
# ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class LyapunovResult:
    """Result of :func:`largest_lyapunov_two_trajectory`.

    Attributes
    ----------
    exponent : float
        Largest Lyapunov exponent, the mean log growth rate of the separation
        over the counted intervals [1/time unit of ``advance``]; ``-inf`` if the
        separation collapsed to exactly zero (see ``collapsed``).
    history : numpy.ndarray, shape (n_intervals,)
        Running estimate after each counted interval [1/time unit]; its spread
        over the last half of the run is a measure of the statistical error.
    log_growth : numpy.ndarray, shape (n_intervals,)
        ln(d_k / d0) of each counted interval [-]. A value close to
        ``-ln(perturbation)`` means the separation saturated (interval too long).
    interval : float
        Renormalisation interval [time unit].
    n_intervals : int
        Number of counted intervals [-].
    n_discard : int
        Number of leading intervals run but not counted [-].
    initial_separation : float
        Separation d0 of the first interval, in the measure of ``norm`` [unit of
        the state]; in "relative" mode each later interval restarts at
        ``perturbation * norm(reference state)`` instead.
    collapsed : bool
        True when the two trajectories became identical to round-off (the
        separation was exactly 0); the run stops there, the remaining entries of
        ``history`` and ``log_growth`` are ``-inf``.
    """

    exponent: float
    history: np.ndarray
    log_growth: np.ndarray
    interval: float
    n_intervals: int
    n_discard: int
    initial_separation: float
    collapsed: bool


def _to_vector(state: Any) -> np.ndarray:
    if isinstance(state, np.ndarray):
        vec = state
    elif hasattr(state, "to_vector") and hasattr(state, "from_vector"):
        vec = np.asarray(state.to_vector())
    else:
        raise TypeError(
            "state must be a 1-D numpy array or an object with to_vector() and "
            f"from_vector(vector) methods, got {type(state).__name__}"
        )
    vec = np.asarray(vec, dtype=float)
    if vec.ndim != 1:
        raise ValueError(f"the state vector must be 1-D, got shape {vec.shape}")
    return vec


def _from_vector(template: Any, vector: np.ndarray) -> Any:
    if isinstance(template, np.ndarray):
        return vector.astype(template.dtype, copy=True)
    return template.from_vector(vector)


class _TwoTrajectories:
    """The reference and the perturbed copy of the two-trajectory method.

    ``next_log_growth(k)`` advances both by one interval, returns ln(d_k / s_{k-1}) and
    renormalises the copy (see :func:`largest_lyapunov_two_trajectory`, Notes), or
    returns None when the separation collapsed to exactly zero.
    """

    def __init__(self, advance, state, *, perturbation, interval, norm, weights,
                 perturbation_mode, rng_seed, metric=None):
        if not (np.isfinite(perturbation) and perturbation > 0.0):
            raise ValueError(f"perturbation must be a finite number > 0, got {perturbation!r}")
        if perturbation_mode not in ("relative", "absolute"):
            raise ValueError(
                f"perturbation_mode must be 'relative' or 'absolute', got {perturbation_mode!r}"
            )
        x_vec = _to_vector(state)
        if norm is not None and weights is not None:
            raise ValueError(
                "give either norm or weights, not both; to combine them, pass "
                "norm=lambda d: my_norm(w * d)"
            )
        active = np.ones(x_vec.shape, dtype=bool)
        if metric is not None and (norm is not None or weights is not None):
            raise ValueError("give one of norm, weights and metric, not several")
        if metric is not None:
            g = np.asarray(metric, dtype=float)
            if g.shape != (x_vec.size, x_vec.size) or not np.allclose(g, g.T, rtol=1e-12,
                                                                        atol=0.0):
                raise ValueError(
                    f"metric must be a symmetric ({x_vec.size}, {x_vec.size}) matrix (the "
                    f"state has {x_vec.size} coordinates), got shape {g.shape}"
                )
            active = np.any(g != 0.0, axis=1)
            sub = g[np.ix_(active, active)]
            if np.linalg.eigvalsh(sub).min() <= 0.0:
                raise ValueError(
                    "metric must be positive definite on the coordinates it measures (its "
                    "non-zero rows); it has a non-positive eigenvalue there"
                )

            def quadratic(v: np.ndarray) -> float:
                part = v[active]
                return float(np.sqrt(max(float(part @ sub @ part), 0.0)))

            self._measure = quadratic
        elif weights is not None:
            w = np.asarray(weights, dtype=float)
            if w.shape != x_vec.shape or np.any(w < 0.0) or not np.any(w > 0.0):
                raise ValueError(
                    f"weights must be a non-negative array of the state's shape {x_vec.shape} "
                    f"with at least one positive entry, got shape {w.shape}"
                )
            self._measure = lambda v: float(np.linalg.norm(w * v))
            active = w > 0.0
        elif norm is not None:
            self._measure = lambda v: float(norm(v))
        else:
            self._measure = lambda v: float(np.linalg.norm(v))
        self._perturbation = float(perturbation)
        self._relative = perturbation_mode == "relative"
        self._scale0 = self._measure(x_vec)
        if self._relative and not (np.isfinite(self._scale0) and self._scale0 > 0.0):
            raise ValueError(
                f"the initial state has norm {self._scale0!r}, so a relative perturbation is "
                "undefined; use perturbation_mode='absolute'"
            )
        self._advance = advance
        self._interval = interval
        self._d0 = self._target(x_vec)
        self.initial_separation = self._d0
        direction = np.random.default_rng(rng_seed).standard_normal(x_vec.shape) * active
        size = self._measure(direction)
        if not (np.isfinite(size) and size > 0.0):
            raise ValueError(
                "the norm of a random perturbation direction is zero or not finite; "
                "check the norm callable"
            )
        self.reference = state
        self._perturbed = _from_vector(state, x_vec + direction * (self._d0 / size))

    def _target(self, vector: np.ndarray) -> float:
        if not self._relative:
            return self._perturbation
        scale = self._measure(vector)
        return self._perturbation * (scale if scale > 0.0 else self._scale0)

    def next_log_growth(self, k: int) -> float | None:
        self.reference = self._advance(self.reference, self._interval)
        perturbed = self._advance(self._perturbed, self._interval)
        x_vec = _to_vector(self.reference)
        delta = _to_vector(perturbed) - x_vec
        d = self._measure(delta)
        if not np.isfinite(d):
            raise FloatingPointError(
                f"the separation became {d!r} in interval {k}: advance returned a non-finite "
                "state; shorten the interval or check the integrator"
            )
        if d == 0.0:
            return None
        growth = float(np.log(d / self._d0))
        self._d0 = self._target(x_vec)
        self._perturbed = _from_vector(self.reference, x_vec + delta * (self._d0 / d))
        return growth


def largest_lyapunov_two_trajectory(
    advance: Callable[[Any, float], Any],
    state: Any,
    *,
    perturbation: float = 1e-8,
    interval: float,
    n_intervals: int,
    n_discard: int = 0,
    norm: Callable[[np.ndarray], float] | None = None,
    weights=None,
    perturbation_mode: Literal["relative", "absolute"] = "relative",
    rng_seed: int = 0,
) -> LyapunovResult:
    """Largest Lyapunov exponent by the two-trajectory method of Benettin et al.

    Parameters
    ----------
    advance : callable
        ``advance(state, duration) -> new_state`` integrates a state over
        ``duration`` time units and returns the new state; it must not mutate
        its argument and must be deterministic. For a map, ``duration`` is the
        number of iterations.
    state : numpy.ndarray or object
        Initial state, on (or near) the attractor: the transient should already
        have decayed. Either a 1-D float array, or an object with
        ``to_vector() -> 1-D array`` (the coordinates to perturb) and
        ``from_vector(vector) -> state`` (a new state like this one with the
        coordinates replaced; anything else it carries, such as the time or the
        phase of the forcing, is kept). A non-autonomous system needs the
        object form, so that the time travels with the state without being
        perturbed.
    perturbation : float, optional
        Size of the separation restored after every interval [-] (relative) or
        [unit of the state] (absolute). Default 1e-8 (MODEL.md §19).
    interval : float
        Renormalisation interval [time unit]. Choose it so that the separation
        grows by far less than 1/perturbation in one interval.
    n_intervals : int
        Number of intervals whose growth is averaged [-].
    n_discard : int, optional
        Leading intervals run and renormalised but not counted, so the separation
        aligns with the most unstable direction first [-]. Default 0.
    norm : callable, optional
        ``norm(difference_vector) -> float`` measuring the separation, e.g. a
        weighted norm for states mixing displacements and velocities.
        Default: Euclidean norm. Not together with ``weights``.
    weights : array_like, optional
        Per-coordinate weights w; the separation is ``‖w ⊙ δ‖₂`` and the initial
        perturbation is zero where w is zero [1/unit of each coordinate].
    perturbation_mode : {"relative", "absolute"}, optional
        "relative": the separation restored at the start of each interval is
        ``perturbation * norm(reference state vector)`` (the initial norm if the
        state is exactly zero); "absolute": it is ``perturbation``. Default
        "relative".
    rng_seed : int, optional
        Seed of the random initial direction of the perturbation [-]. Default 0.

    Returns
    -------
    LyapunovResult
        ``exponent`` [1/time unit], running ``history``, ``log_growth``,
        ``interval``, ``n_intervals``, ``n_discard``, ``initial_separation``
        and ``collapsed``.

    Notes
    -----
    With x the reference and y = x + δ the perturbed copy ([1]_; MODEL.md §19):
    for k = 1, 2, ..., start the interval with ``‖δ‖ = s_{k-1}``, advance both by
    the interval τ, measure d_k = ‖y - x‖ and restart the copy at
    ``x + (y - x) s_k / d_k``, with ``s_k = perturbation · ‖x_k‖`` (relative) or
    ``perturbation`` (absolute). Then

        λ_1 ≈ (1 / (n τ)) Σ_{k=1..n} ln(d_k / s_{k-1}).

    Only states are differenced, no Jacobian is formed, so the method works for
    non-smooth right-hand sides. Scaling the separation with the current state
    keeps its relative size, hence its round-off (about eps / perturbation ≈
    2e-8 relative per interval for the default), the same wherever the orbit
    goes. The estimate converges like 1/sqrt(n τ) for chaotic motion; for a
    regular (quasi-periodic) orbit the separation grows linearly and the
    finite-time estimate decays only like ln(n τ)/(n τ) towards 0.

    Examples
    --------
    A linear system x' = a x has exponent a exactly:

    >>> res = largest_lyapunov_two_trajectory(
    ...     lambda x, t: x * np.exp(-0.5 * t), np.array([1.0]),
    ...     interval=1.0, n_intervals=10)
    >>> round(res.exponent, 6)
    -0.5
    """
    if not (np.isfinite(interval) and interval > 0.0):
        raise ValueError(f"interval must be a finite number > 0 [time unit], got {interval!r}")
    n_intervals = check_integer("n_intervals", n_intervals)
    n_discard = check_integer("n_discard", n_discard, minimum=0)
    pair = _TwoTrajectories(advance, state, perturbation=perturbation, interval=interval,
                            norm=norm, weights=weights, perturbation_mode=perturbation_mode,
                            rng_seed=rng_seed)
    log_growth = np.full(n_intervals, -np.inf)
    collapsed = False
    for k in range(n_discard + n_intervals):
        growth = pair.next_log_growth(k)
        if growth is None:
            collapsed = True
            break
        if k >= n_discard:
            log_growth[k - n_discard] = growth

    counted = np.arange(1, n_intervals + 1) * interval
    history = np.cumsum(log_growth) / counted
    exponent = float(history[-1])
    return LyapunovResult(
        exponent=exponent,
        history=history,
        log_growth=log_growth,
        interval=float(interval),
        n_intervals=n_intervals,
        n_discard=n_discard,
        initial_separation=float(pair.initial_separation),
        collapsed=collapsed,
    )


# ---------------------------------------------------------------------------------
# Largest Lyapunov exponent run to a standard error
# ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class ConvergedLyapunov:
    """Result of :func:`largest_lyapunov_converged`.

    Attributes
    ----------
    exponent : float
        Mean log growth rate over the counted intervals, the second half of the run
        [1/time unit]; ``-inf`` if the separation collapsed to exactly zero.
    standard_error : float
        Batch-means standard error of ``exponent`` [1/time unit]; 0 if collapsed.
    n_intervals : int
        Intervals run, alignment half included [-].
    n_counted : int
        Intervals averaged (the last half of the run) [-].
    converged : bool
        True when ``standard_error <= target_error`` at a check (or the run collapsed);
        False when ``max_intervals`` was reached first.
    target_error : float
        ``max(rtol * |exponent|, atol)`` at the last check [1/time unit].
    interval : float
        Renormalisation interval [time unit].
    log_growth : numpy.ndarray, shape (n_intervals,)
        ln(d_k / s_{k-1}) of every interval run [-].
    collapsed : bool
        True when the two trajectories became identical to round-off.
    """

    exponent: float
    standard_error: float
    n_intervals: int
    n_counted: int
    converged: bool
    target_error: float
    interval: float
    log_growth: np.ndarray
    collapsed: bool


def batch_means_error(values, *, n_batches: int = 10) -> tuple[float, float]:
    """Mean of a correlated series and its batch-means standard error.

    Parameters
    ----------
    values : array_like, shape (n,)
        The series, e.g. the log growth of consecutive renormalisation intervals [any].
    n_batches : int, optional
        Number of contiguous batches B [-], >= 2 and <= n. Default 10.

    Returns
    -------
    (float, float)
        The mean of the last ``B * (n // B)`` values and its standard error
        ``std(batch means, ddof=1) / sqrt(B)`` [unit of the values].

    Notes
    -----
    Batch means ([3]_; Law & Kelton, Simulation Modeling and
    Analysis, 2000, §9.5.3): the series is cut into B contiguous batches of
    b = n // B values (the first n - B b dropped), and the spread of the batch means
    estimates the error of their mean. It stays honest for correlated values as
    long as a batch is longer than the correlation time: positively correlated
    values inflate the spread of the batch means, and the alternating,
    anti-correlated log growth of an oscillating separation (whose sum telescopes)
    deflates it as the true error does. A drift over the run (an alignment
    transient) shows up as spread too.

    Examples
    --------
    >>> mean, error = batch_means_error(np.arange(100.0) % 2, n_batches=10)
    >>> round(mean, 6), round(error, 6)
    (0.5, 0.0)
    """
    x = np.asarray(values, dtype=float)
    n_batches = check_integer("n_batches", n_batches, minimum=2)
    if x.ndim != 1 or x.size < n_batches:
        raise ValueError(
            f"values must be a 1-D series of at least n_batches = {n_batches} entries, got "
            f"shape {x.shape}"
        )
    size = x.size // n_batches
    means = x[x.size - n_batches * size:].reshape(n_batches, size).mean(axis=1)
    return float(means.mean()), float(means.std(ddof=1) / np.sqrt(n_batches))


def largest_lyapunov_converged(
    advance: Callable[[Any, float], Any],
    state: Any,
    *,
    interval: float,
    rtol: float = 0.05,
    atol: float = 0.0,
    min_intervals: int = 40,
    max_intervals: int = 2000,
    check_every: int = 20,
    n_batches: int = 10,
    perturbation: float = 1e-8,
    norm: Callable[[np.ndarray], float] | None = None,
    weights=None,
    metric=None,
    perturbation_mode: Literal["relative", "absolute"] = "relative",
    rng_seed: int = 0,
) -> ConvergedLyapunov:
    """Largest Lyapunov exponent, renormalised until its standard error is small enough.

    Parameters
    ----------
    advance, state, perturbation, norm, weights, perturbation_mode, rng_seed
        As in :func:`largest_lyapunov_two_trajectory`.
    metric : array_like, shape (n, n), optional
        Symmetric matrix G of the separation ``sqrt(δᵀ G δ)``, positive definite on
        the coordinates of its non-zero rows; the other coordinates are neither
        perturbed nor measured [1/unit² of the coordinates]. An energy norm
        (G = diag(K, M) on displacements and velocities) keeps the norm of a lightly
        damped oscillating separation nearly constant over a cycle, so the log
        growth of an interval does not swing with the phase of the oscillation.
        Not together with ``norm`` or ``weights``.
    interval : float
        Renormalisation interval tau [time unit].
    rtol : float, optional
        Relative tolerance on the standard error [-]. Default 0.05.
    atol : float, optional
        Absolute floor of the tolerance [1/time unit], so an exponent near zero
        can converge; tie it to the slowest time scale of the forcing (the
        gear-rotor uses a fraction of 1/T_c). Default 0.
    min_intervals : int, optional
        Intervals run before the first check [-], >= 2 ``n_batches``. Default 40.
    max_intervals : int, optional
        Cap on the intervals run [-]; reaching it returns ``converged=False``.
        Default 2000.
    check_every : int, optional
        Intervals between checks after the first [-]. Default 20.
    n_batches : int, optional
        Batches of the standard error [-] (:func:`batch_means_error`). Default 10.

    Returns
    -------
    ConvergedLyapunov
        ``exponent`` and ``standard_error`` [1/time unit], ``n_intervals``,
        ``n_counted``, ``converged``, ``target_error``, ``interval``,
        ``log_growth``, ``collapsed``.

    Notes
    -----
    The intervals are those of :func:`largest_lyapunov_two_trajectory`, with
    g_k = ln(d_k / s_{k-1}). After n intervals (a check) the estimate is the mean
    over the last half,

        λ_1 ≈ mean_{k > n/2} g_k / τ,   SE = batch-means error of that mean / τ,

    and the run stops when SE <= max(rtol |λ_1|, atol). The first half is the
    alignment of the separation with the most unstable direction: a random initial
    direction contributes ln|c_1| (its projection on that direction) to the sum,
    which biases a mean over all intervals like ln|c_1| / (n τ), and its other
    components decay only at the gaps between the exponents. Discarding a fixed
    half makes that bias fall exponentially with the run length instead. The
    batch-means error (10 batches of the counted half by default) accounts for the
    correlation of consecutive g_k; it does not see a bias that is constant over
    the counted half, which is why the counted half moves with the run.

    Examples
    --------
    >>> res = largest_lyapunov_converged(
    ...     lambda x, t: x * np.exp(np.array([-0.5, -2.0]) * t), np.array([1.0, 1.0]),
    ...     interval=1.0, min_intervals=40)
    >>> round(res.exponent, 6), res.converged, res.n_intervals
    (-0.5, True, 40)
    """
    if not (np.isfinite(interval) and interval > 0.0):
        raise ValueError(f"interval must be a finite number > 0 [time unit], got {interval!r}")
    if not (np.isfinite(rtol) and rtol >= 0.0 and np.isfinite(atol) and atol >= 0.0
            and (rtol > 0.0 or atol > 0.0)):
        raise ValueError(
            f"rtol and atol must be finite and >= 0, at least one > 0, got rtol={rtol!r}, "
            f"atol={atol!r}"
        )
    n_batches = check_integer("n_batches", n_batches, minimum=2)
    min_intervals = check_integer("min_intervals", min_intervals, minimum=2 * n_batches)
    max_intervals = check_integer("max_intervals", max_intervals, minimum=min_intervals)
    check_every = check_integer("check_every", check_every)
    pair = _TwoTrajectories(advance, state, perturbation=perturbation, interval=interval,
                            norm=norm, weights=weights, perturbation_mode=perturbation_mode,
                            rng_seed=rng_seed, metric=metric)
    growth = np.empty(max_intervals)
    n = 0
    exponent, error, target = math.nan, math.inf, math.inf
    while n < max_intervals:
        value = pair.next_log_growth(n)
        if value is None:
            return ConvergedLyapunov(
                exponent=-math.inf, standard_error=0.0, n_intervals=n + 1, n_counted=0,
                converged=True, target_error=atol, interval=float(interval),
                log_growth=np.append(growth[:n], -np.inf), collapsed=True)
        growth[n] = value
        n += 1
        if n < min_intervals or ((n - min_intervals) % check_every and n < max_intervals):
            continue
        mean, spread = batch_means_error(growth[n // 2:n], n_batches=n_batches)
        exponent, error = mean / interval, spread / interval
        target = max(rtol * abs(exponent), atol)
        if error <= target:
            break
    return ConvergedLyapunov(
        exponent=float(exponent), standard_error=float(error), n_intervals=n,
        n_counted=n - n // 2, converged=bool(error <= target), target_error=float(target),
        interval=float(interval), log_growth=growth[:n].copy(), collapsed=False)

"""Sensitivity of the chaotic speed range to the oil viscosity and the torque (paper Fig. 14).

The paper (Sect. 4.4) measures the *chaotic speed range* Q of a bifurcation diagram and
its variation rate Q̄ = |ΔQ/Q| when the viscosity or the torque changes by the rates
η̄ = |Δη/η0| and M̄ = |ΔM/M|, and concludes that the viscosity matters more.

Definitions used here (the paper gives none):

- On a uniform speed grid of step Δn, Q is the measure of the chaotic set: the number
  of chaotic grid points times Δn [rpm or rad/s, as the grid]. A run of consecutive
  chaotic points [n_i, n_j] counts (j - i + 1) Δn, so that an isolated chaotic point
  counts Δn and not 0.
- The variation rate of parameter value p against the base value p0 is
  |Q(p) - Q(p0)| / Q(p0); it is undefined (NaN) when Q(p0) = 0, i.e. the base
  diagram has no chaos: then no relative change of Q exists, and the command says so.

References
----------
.. [1] Wang et al., Mech. Sci. 12, 677-688, 2021, Sect. 4.4, Fig. 14.
.. [2] MODEL.md §17.
"""

from __future__ import annotations

import numpy as np

__all__ = ["chaotic_speed_range", "variation_rates"]


def chaotic_speed_range(speeds, chaotic) -> float:
    """Q: the number of chaotic points of a uniform speed grid times its step.

    Parameters
    ----------
    speeds : array_like, shape (n,)
        Increasing, uniformly spaced speeds (n >= 2) [any speed unit].
    chaotic : array_like of bool, shape (n,)
        Whether the response at each speed is chaotic.

    Returns
    -------
    float
        Q [unit of ``speeds``].

    Examples
    --------
    >>> chaotic_speed_range([1000, 2000, 3000, 4000], [False, True, True, False])
    2000.0
    """
    speeds = np.asarray(speeds, dtype=float)
    flags = np.asarray(chaotic, dtype=bool)
    if speeds.ndim != 1 or speeds.size < 2 or flags.shape != speeds.shape:
        raise ValueError(f"need >= 2 speeds and one flag per speed, got shapes {speeds.shape} "
                         f"and {flags.shape}")
    steps = np.diff(speeds)
    if np.any(steps <= 0) or not np.allclose(steps, steps[0], rtol=1e-9, atol=0):
        raise ValueError("the speeds must be increasing and uniformly spaced")
    return float(np.count_nonzero(flags) * steps[0])


def variation_rates(values, ranges, base_value: float) -> tuple[np.ndarray, np.ndarray]:
    """(|Δp/p0|, |ΔQ/Q0|) of each parameter value against the base value p0.

    Parameters
    ----------
    values : array_like, shape (m,)
        Parameter values p, containing ``base_value`` [unit of p].
    ranges : array_like, shape (m,)
        Chaotic speed range Q at each value [speed unit].
    base_value : float
        p0 [unit of p].

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The parameter variation rates and the Q variation rates (all NaN when
        Q(p0) = 0) [-].

    Examples
    --------
    >>> p, q = variation_rates([20.0, 30.0, 40.0], [3000.0, 2000.0, 1000.0], 30.0)
    >>> p.round(3).tolist(), q.tolist()
    ([0.333, 0.0, 0.333], [0.5, 0.0, 0.5])
    """
    values = np.asarray(values, dtype=float)
    ranges = np.asarray(ranges, dtype=float)
    if values.shape != ranges.shape or values.ndim != 1:
        raise ValueError(f"values and ranges must be 1-D of equal length, got {values.shape} "
                         f"and {ranges.shape}")
    matches = np.flatnonzero(np.isclose(values, base_value, rtol=1e-12, atol=0))
    if matches.size != 1:
        raise ValueError(f"the base value {base_value!r} must appear once in {values.tolist()}")
    q0 = ranges[matches[0]]
    rate_p = np.abs(values - base_value) / abs(base_value)
    rate_q = np.abs(ranges - q0) / q0 if q0 > 0 else np.full(values.shape, np.nan)
    return rate_p, rate_q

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
- A speed the classifier could not tell ("undetermined") is neither chaotic nor
  safe, and a diverged run is no bounded response at all: Q counts neither.  Their
  measures (counted the same way) are reported apart, so that the chaotic speed range
  is only known to lie in [Q, Q + Q_undetermined + Q_diverged]; when that interval is
  not a point, Q is a lower bound, and :func:`variation_rate_bounds` gives the interval
  of the variation rate over the two intervals of Q(p) and Q(p0).

References
----------
.. [1] Wang et al., Mech. Sci. 12, 677-688, 2021, Sect. 4.4, Fig. 14.
.. [2] MODEL.md §17.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearrotor.analysis.classify import RUN_CLASSES

__all__ = ["SpeedRanges", "chaotic_speed_range", "speed_ranges", "sweep_speed_ranges",
           "variation_rate_bounds", "variation_rates"]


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


def _base_index(values: np.ndarray, base_value: float) -> int:
    """Index of the one entry of ``values`` equal to ``base_value`` (to 1e-12 relative)."""
    matches = np.flatnonzero(np.isclose(values, base_value, rtol=1e-12, atol=0))
    if matches.size != 1:
        raise ValueError(f"the base value {base_value!r} must appear once in {values.tolist()}")
    return int(matches[0])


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
    q0 = ranges[_base_index(values, base_value)]
    rate_p = np.abs(values - base_value) / abs(base_value)
    rate_q = np.abs(ranges - q0) / q0 if q0 > 0 else np.full(values.shape, np.nan)
    return rate_p, rate_q


@dataclass(frozen=True)
class SpeedRanges:
    """Measures of the chaotic, undetermined and diverged speeds of one diagram.

    Attributes
    ----------
    chaotic : float
        Q, from the chaotic speeds only: a lower bound of the chaotic range [speed unit].
    undetermined : float
        Measure of the undetermined speeds [speed unit].
    diverged : float
        Measure of the speeds whose run diverged [speed unit].
    """

    chaotic: float
    undetermined: float
    diverged: float

    @property
    def upper(self) -> float:
        """Q + undetermined + diverged: the largest chaotic range the runs allow [speed unit]."""
        return self.chaotic + self.undetermined + self.diverged

    @property
    def is_bound(self) -> bool:
        """Whether Q is only a lower bound (some speed is undetermined or diverged)."""
        return self.upper > self.chaotic


def speed_ranges(speeds, labels) -> SpeedRanges:
    """Q and the measures of the undetermined and diverged speeds (:func:`chaotic_speed_range`).

    Parameters
    ----------
    speeds : array_like, shape (n,)
        As in :func:`chaotic_speed_range`.
    labels : sequence of str, shape (n,)
        The class of each speed, one of
        :data:`~gearrotor.analysis.classify.RUN_CLASSES` (``None`` for a speed not
        computed, counted as undetermined).

    Returns
    -------
    SpeedRanges
        [unit of ``speeds``].

    Examples
    --------
    >>> r = speed_ranges([1000, 2000, 3000, 4000],
    ...                  ["periodic", "chaotic", "undetermined", "chaotic"])
    >>> r.chaotic, r.undetermined, r.upper, r.is_bound
    (2000.0, 1000.0, 3000.0, True)
    """
    labels = ["undetermined" if label is None else str(label) for label in labels]
    unknown = sorted(set(labels) - set(RUN_CLASSES))
    if unknown:
        raise ValueError(f"unknown class {unknown[0]!r} in the labels; the classes are "
                         f"{', '.join(RUN_CLASSES)}")
    labels_array = np.asarray(labels, dtype=object)
    measures = [chaotic_speed_range(speeds, labels_array == name)
                for name in ("chaotic", "undetermined", "diverged")]
    return SpeedRanges(*measures)


def sweep_speed_ranges(ds, axis: str) -> tuple[np.ndarray, list[SpeedRanges]]:
    """The speeds [rpm] and the :class:`SpeedRanges` at each value of ``axis`` of a sweep.

    ``ds`` is a gear sweep dataset (:func:`gearrotor.io.store.open_sweep` of
    :func:`gearrotor.analysis.gear_sweep.gear_rotor_point`) over ``speed`` [rad/s] and
    ``axis``; of a continuation store, the first direction.  A point not done counts
    as undetermined.
    """
    branch = ds.isel(direction=0) if "direction" in ds.dims else ds
    labels = branch["classification"].attrs["flag_meanings"].split()
    codes = branch["classification"].transpose("speed", axis).values
    done = branch["done"].transpose("speed", axis).values
    speeds_rpm = np.asarray(branch["speed"].values, dtype=float) * 30.0 / np.pi
    ranges = [speed_ranges(speeds_rpm, [labels[c] if d and 0 <= c < len(labels) else None
                                        for c, d in zip(codes[:, k], done[:, k], strict=True)])
              for k in range(codes.shape[1])]
    return speeds_rpm, ranges


def variation_rate_bounds(values, ranges_low, ranges_high, base_value: float
                          ) -> tuple[np.ndarray, np.ndarray]:
    """Smallest and largest |Q(p) - Q(p0)| / Q(p0) when each Q lies in [low, high].

    With Q(p) in [a0, a1] and Q(p0) in [b0, b1], the rate is |t - 1| with t = Q(p)/Q(p0)
    in [a0/b1, a1/b0]: its minimum is 0 if the two intervals overlap, else the distance
    of that t interval from 1; its maximum is max(1 - a0/b1, a1/b0 - 1).  When b0 = 0 the
    maximum is infinite (unless a1 = 0, where the rate is 1); when b1 = 0 no rate is
    defined (NaN, as in :func:`variation_rates`).

    Parameters
    ----------
    values : array_like, shape (m,)
        Parameter values p, containing ``base_value`` [unit of p].
    ranges_low, ranges_high : array_like, shape (m,)
        The bounds of Q at each value, low <= high (e.g. :attr:`SpeedRanges.chaotic`
        and :attr:`SpeedRanges.upper`) [speed unit].
    base_value : float
        p0 [unit of p].

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The smallest and the largest rate [-].

    Examples
    --------
    Q0 in [2000, 3000] rpm, Q in [1000, 1000] and [2500, 4000] rpm:

    >>> low, high = variation_rate_bounds([1.0, 2.0, 3.0], [1000.0, 2000.0, 2500.0],
    ...                                   [1000.0, 3000.0, 4000.0], 2.0)
    >>> low.round(3).tolist(), high.round(3).tolist()
    ([0.5, 0.0, 0.0], [0.667, 0.5, 1.0])
    """
    values = np.asarray(values, dtype=float)
    a0, a1 = np.asarray(ranges_low, dtype=float), np.asarray(ranges_high, dtype=float)
    if not (values.shape == a0.shape == a1.shape) or values.ndim != 1:
        raise ValueError(f"values and the range bounds must be 1-D of equal length, got "
                         f"{values.shape}, {a0.shape} and {a1.shape}")
    if np.any(a1 < a0) or np.any(a0 < 0):
        raise ValueError(f"need 0 <= low <= high at every value, got low {a0.tolist()} and "
                         f"high {a1.tolist()}")
    base = _base_index(values, base_value)
    b0, b1 = a0[base], a1[base]
    if b1 <= 0.0:
        nan = np.full(values.shape, np.nan)
        return nan, nan.copy()
    with np.errstate(divide="ignore", invalid="ignore"):
        t_low = a0 / b1
        t_high = np.where(a1 > 0, a1 / b0, 0.0) if b0 == 0.0 else a1 / b0
    low = np.where(t_high < 1.0, 1.0 - t_high, np.where(t_low > 1.0, t_low - 1.0, 0.0))
    high = np.maximum(1.0 - t_low, t_high - 1.0)
    if b0 == 0.0:  # Q(p0) may be 0+: no finite bound, except where Q(p) = 0 (rate 1)
        high = np.where(a1 > 0, np.inf, 1.0)
    return low, high

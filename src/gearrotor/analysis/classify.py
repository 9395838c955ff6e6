"""Classification of a steady response as periodic, quasi-periodic or chaotic.

Physics-free: the classifier reads Poincaré section samples and, optionally, the
two chaos indicators of :mod:`gearrotor.analysis.chaos`, and applies written-out
rules. It knows the commensurate period of the gear pair (MODEL.md §16): with
f_m = 29 f1 = 129 f2, a response that repeats after T_c = 129 pinion revolutions
shows up to 129 points on a once-per-pinion-revolution section, which can lie on
a closed curve and look quasi-periodic. A record shorter than two common periods
therefore cannot tell periodic from quasi-periodic, and the classifier says so
("undetermined") instead of guessing.

References
----------
.. [1] MODEL.md §16 (commensurate periods) and §19 (chaos indicators).
.. [2] G. A. Gottwald, I. Melbourne, SIAM J. Appl. Dyn. Syst. 8, 129-145, 2009
       (K ≈ 0 regular, K ≈ 1 chaotic).
.. [3] G. Benettin et al., Meccanica 15, 9-20, 1980 (largest Lyapunov exponent).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from gearrotor.analysis.poincare import (
    SECTIONS,
    commensurate_period,
    detect_period,
    distinct_points,
)

__all__ = ["Classification", "ClassificationIndicators", "classify_response"]

Label = Literal["periodic", "quasi-periodic", "chaotic", "undetermined"]


@dataclass(frozen=True)
class ClassificationIndicators:
    """The numbers a :class:`Classification` was decided from.

    Attributes
    ----------
    n_samples : int
        Number of section samples N [-].
    samples_per_common_period : int
        Section samples in one common period T_c (the commensurate period) [-].
    record_length_in_common_periods : float
        Length of the record, as given by the caller [T_c].
    max_period : int
        Largest period tested for, ``max_subharmonic * samples_per_common_period``
        [samples].
    period_status : {"periodic", "not_periodic", "record_too_short"}
        Outcome of :func:`gearrotor.analysis.poincare.detect_period`.
    distinct_points : int
        Number of distinct section points up to the tolerance [-].
    lyapunov_per_common_period : float or None
        Largest Lyapunov exponent times T_c (log growth per common period) [-].
    zero_one_K : float or None
        Result K of the 0-1 test [-].
    """

    n_samples: int
    samples_per_common_period: int
    record_length_in_common_periods: float
    max_period: int
    period_status: str
    distinct_points: int
    lyapunov_per_common_period: float | None
    zero_one_K: float | None


@dataclass(frozen=True)
class Classification:
    """Result of :func:`classify_response`.

    Attributes
    ----------
    label : {"periodic", "quasi-periodic", "chaotic", "undetermined"}
        The class of the response.
    period : int or None
        Period in section samples when ``label == "periodic"``, else None [-].
    reason : str
        One sentence saying which rule decided, with the numbers.
    indicators : ClassificationIndicators
        The numbers behind the decision.
    """

    label: Label
    period: int | None
    reason: str
    indicators: ClassificationIndicators


def _finite_or_none(name: str, value) -> float | None:
    if value is None:
        return None
    value = float(value)
    if not np.isfinite(value) and not (name == "lyapunov_exponent" and value == -np.inf):
        raise ValueError(f"{name} must be a finite number or None, got {value!r}")
    return value


def classify_response(
    *,
    section_samples,
    section: str,
    record_length_in_common_periods: float,
    lyapunov_exponent: float | None = None,
    common_period_duration: float | None = None,
    zero_one_K: float | None = None,
    teeth: tuple[int, int] = (29, 129),
    tolerance: float = 1e-6,
    absolute_tolerance: float = 0.0,
    max_subharmonic: int = 1,
    lyapunov_threshold: float = 0.1,
    zero_one_threshold: float = 0.5,
    distinct_fraction: float = 0.5,
) -> Classification:
    """Classify a steady response from its section samples and chaos indicators.

    Parameters
    ----------
    section_samples : array_like, shape (N,) or (N, d)
        Poincaré section samples after the transient, in time order [unit of each
        coordinate].
    section : {"pinion_revolution", "wheel_revolution", "mesh_period", "common_period"}
        When the samples were taken (see
        :func:`gearrotor.analysis.poincare.commensurate_period`).
    record_length_in_common_periods : float
        Duration of the sampled record divided by T_c [-]. Checked against N:
        ``|N - L * P| <= 1`` with P the samples per T_c, which catches samples
        labelled with the wrong ``section``.
    lyapunov_exponent : float, optional
        Largest Lyapunov exponent [1/time unit], e.g.
        ``largest_lyapunov_two_trajectory(...).exponent``.
    common_period_duration : float, optional
        Duration of T_c in the same time unit [time unit]; required with
        ``lyapunov_exponent``, which is compared per common period.
    zero_one_K : float, optional
        K of the 0-1 test, e.g. ``zero_one_test(samples[:, 0]).K`` [-].
    teeth : (int, int), optional
        Teeth of pinion and wheel (z1, z2) [-]. Default (29, 129), the paper's pair.
    tolerance : float, optional
        Relative tolerance of sample equality, a fraction of each coordinate's
        spread [-]. Default 1e-6: far above the round-off of a converged
        periodic record, far below the spacing of N <= 1e5 points on a
        quasi-periodic curve (about 1/N of the spread). Raise it when a residual
        transient or integrator noise is larger.
    absolute_tolerance : float, optional
        Absolute floor of the tolerance [unit of the samples]. Default 0.
    max_subharmonic : int, optional
        Periods up to ``max_subharmonic * P`` samples are looked for [-].
        Default 1 (periods up to T_c); raise it to resolve period-doubled
        (subharmonic) responses of the T_c orbit.
    lyapunov_threshold : float, optional
        Threshold on λ·T_c, the log growth per common period [-]. Default 0.1.
    zero_one_threshold : float, optional
        Threshold on K [-]. Default 0.5.
    distinct_fraction : float, optional
        A non-periodic record whose distinct points are at most this fraction
        of N repeats itself and is not called quasi-periodic [-]. Default 0.5.

    Returns
    -------
    Classification
        ``label``, ``period`` (samples, periodic only), ``reason`` and
        ``indicators``.

    Notes
    -----
    The rules, in order (P = samples per T_c, p_max = max_subharmonic · P):

    1. **periodic** if the samples repeat with a period p <= p_max over the
       whole record, which must hold at least two periods (N >= 2p); ``period``
       is the smallest such p. If both chaos indicators say chaos as well, the
       evidence conflicts: **undetermined**.
    2. **chaotic** if λ·T_c > ``lyapunov_threshold`` **and** K >
       ``zero_one_threshold``. Both are required because each can be fooled
       alone: K of a T_c-periodic record whose 129 points per period look
       irregular comes out near 1 (a record of 3 T_c gives 0.998); a
       finite-time λ of a regular orbit is biased upward (linear growth on a
       torus, transient chaos before the orbit settles). A
       positive λ means the orbit is not a stable periodic one, so this label
       does not need the record of rule 3.
    3. If the record has fewer than 2 p_max samples, a period up to p_max could
       not be excluded, so the samples cannot tell periodic from quasi-periodic
       (a T_c-periodic response over 150 pinion revolutions). Then **periodic**
       with ``period`` None (not resolved) if λ·T_c < -``lyapunov_threshold``:
       a negative largest exponent means a stable orbit, and the stable orbits
       of a T_c-periodic forcing are periodic (a quasi-periodic torus has a zero
       exponent). K does not veto it: as in rule 1, K is fooled by periodic
       records (a short, densely sampled stretch of a T_c-periodic orbit drifts
       smoothly and gives |K| ≈ 0.7). Else **undetermined**.
    4. **undetermined** if neither indicator is given, if only one is given and
       it says chaos, if they disagree, or if λ·T_c < -``lyapunov_threshold``
       (a stable periodic orbit whose period exceeds p_max, or a transient that
       has not decayed), or if the distinct points are at most
       ``distinct_fraction`` · N (the record repeats with a period above p_max).
    5. **quasi-periodic** otherwise: no period up to p_max over >= 2 p_max
       samples, |λ·T_c| <= threshold and/or K <= threshold, points not repeating.

    Thresholds. K is about 0 for regular and about 1 for chaotic data [2]_;
    0.5 is the midpoint, the usual decision value. λ is compared per common
    period, λ·T_c, so one dimensionless threshold serves every speed and
    section: λ·T_c > 0.1 is exponential growth of more than about 10 % per
    common period. For the gear-rotor, T_c holds 3741 mesh periods, so chaos
    whose separation grows even by 1 % per mesh period has λ·T_c ≈ 37 ≫ 0.1;
    for a single-frequency forcing (section "common_period", MODEL.md §18),
    T_c is the forcing period and a stable period-1 orbit there has
    λ·T_c = -ζ·2π/Ω ≈ -0.2. The finite-time estimate of a quasi-periodic orbit
    over a run of n common periods is biased upward by ln(1 + n s T_c)/n per
    common period, s being the rate of the linear growth of the separation on
    the torus: with s T_c ≈ 1 that is 0.08 for n = 50, so the default suits
    runs of many tens of common periods; for shorter Lyapunov runs raise the
    threshold. The AND with K keeps a biased λ from giving a false "chaotic"
    on its own, and vice versa.

    Examples
    --------
    >>> pattern = np.sin(2 * np.pi * 7 * np.arange(129) / 129) + np.arange(129) % 5
    >>> c = classify_response(section_samples=np.tile(pattern, 3),
    ...     section="pinion_revolution", record_length_in_common_periods=3)
    >>> c.label, c.period
    ('periodic', 129)
    """
    samples = np.asarray(section_samples, dtype=float)
    if samples.ndim not in (1, 2):
        raise ValueError(
            f"section_samples must be an (N,) or (N, d) array, got shape {samples.shape}"
        )
    if section not in SECTIONS:
        raise ValueError(f"section must be one of {SECTIONS}, got {section!r}")
    if len(teeth) != 2:
        raise ValueError(f"teeth must be (teeth_pinion, teeth_wheel), got {teeth!r}")
    per_tc = commensurate_period(teeth[0], teeth[1], section)
    if (
        isinstance(max_subharmonic, bool)
        or int(max_subharmonic) != max_subharmonic
        or (max_subharmonic < 1)
    ):
        raise ValueError(f"max_subharmonic must be an integer >= 1, got {max_subharmonic!r}")
    max_period = int(max_subharmonic) * per_tc
    n = samples.shape[0]
    length = float(record_length_in_common_periods)
    if not (np.isfinite(length) and length >= 0.0):
        raise ValueError(
            f"record_length_in_common_periods must be a finite number >= 0, got {length!r}"
        )
    if abs(n - length * per_tc) > 1.0 + 1e-9 * n:
        raise ValueError(
            f"section_samples has N = {n} samples but record_length_in_common_periods = "
            f"{length:g} with {per_tc} samples per common period for section={section!r} "
            f"implies {length * per_tc:g}; check the section kind or the record length"
        )
    for name, value in (
        ("lyapunov_threshold", lyapunov_threshold),
        ("zero_one_threshold", zero_one_threshold),
    ):
        if not (np.isfinite(value) and value > 0.0):
            raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    if not (0.0 < distinct_fraction <= 1.0):
        raise ValueError(f"distinct_fraction must be in (0, 1], got {distinct_fraction!r}")

    lyap = _finite_or_none("lyapunov_exponent", lyapunov_exponent)
    k_value = _finite_or_none("zero_one_K", zero_one_K)
    lyap_tc = None
    if lyap is not None:
        if common_period_duration is None:
            raise ValueError(
                "lyapunov_exponent needs common_period_duration (the duration of T_c in the "
                "time unit of the exponent, e.g. 129 / f1 s for the pinion-revolution "
                "section), because the exponent is compared per common period"
            )
        duration = float(common_period_duration)
        if not (np.isfinite(duration) and duration > 0.0):
            raise ValueError(f"common_period_duration must be > 0, got {duration!r}")
        lyap_tc = lyap * duration

    detection = detect_period(
        samples,
        max_period=max_period,
        tolerance=tolerance,
        absolute_tolerance=absolute_tolerance,
    )
    n_distinct = distinct_points(
        samples, tolerance=tolerance, absolute_tolerance=absolute_tolerance
    )
    indicators = ClassificationIndicators(
        n_samples=n,
        samples_per_common_period=per_tc,
        record_length_in_common_periods=length,
        max_period=max_period,
        period_status=detection.status,
        distinct_points=n_distinct,
        lyapunov_per_common_period=lyap_tc,
        zero_one_K=k_value,
    )

    def result(label: Label, reason: str, period: int | None = None) -> Classification:
        return Classification(label=label, period=period, reason=reason, indicators=indicators)

    lyap_vote = None  # "chaos", "zero" or "negative"
    if lyap_tc is not None:
        if lyap_tc > lyapunov_threshold:
            lyap_vote = "chaos"
        elif lyap_tc < -lyapunov_threshold:
            lyap_vote = "negative"
        else:
            lyap_vote = "zero"
    k_vote = None if k_value is None else ("chaos" if k_value > zero_one_threshold else "regular")
    both_chaos = lyap_vote == "chaos" and k_vote == "chaos"
    lyap_text = "not given" if lyap_tc is None else f"{lyap_tc:.3g} per T_c"
    k_text = "not given" if k_value is None else f"{k_value:.3g}"

    # Rule 1: periodic.
    if detection.period is not None:
        p = detection.period
        if both_chaos:
            return result(
                "undetermined",
                f"the samples repeat with period {p} but λ·T_c = {lyap_text} > "
                f"{lyapunov_threshold:g} and K = {k_text} > {zero_one_threshold:g} say chaos; "
                "the evidence conflicts (check the transient and the tolerance)",
            )
        return result(
            "periodic",
            f"the samples repeat with period {p} (<= {max_period}) over all {n} samples "
            f"({n / p:.3g} periods; {p / per_tc:.4g} common periods per period)",
            period=p,
        )

    # Rule 2: chaotic.
    if both_chaos:
        return result(
            "chaotic",
            f"λ·T_c = {lyap_text} > {lyapunov_threshold:g} and K = {k_text} > "
            f"{zero_one_threshold:g}, and no period up to {detection.tested_up_to} samples",
        )

    # Rule 3: record too short to exclude a period up to max_period.
    if detection.status == "record_too_short" and lyap_vote == "negative":
        return result(
            "periodic",
            f"λ·T_c = {lyap_text} < -{lyapunov_threshold:g}: the orbit is stable, hence "
            "periodic (its period a multiple of T_c, the period of the forcing); the record "
            f"of {n} samples ({length:g} common periods) is too short to resolve the period",
        )
    if detection.status == "record_too_short":
        return result(
            "undetermined",
            f"record too short to tell periodic from quasi-periodic: {n} samples "
            f"({length:g} common periods) exclude periods only up to "
            f"{detection.tested_up_to} samples, but a response periodic with "
            f"{max_period} samples ({max_subharmonic} T_c) needs at least "
            f"{2 * max_period} samples ({2 * max_subharmonic} common periods)",
        )

    # Rule 4: indicators missing, one-sided or conflicting; points repeating.
    if lyap_vote is None and k_vote is None:
        return result(
            "undetermined",
            f"no period up to {max_period} samples, but no chaos indicator was given, so "
            "quasi-periodic cannot be told from chaotic; pass lyapunov_exponent and "
            "zero_one_K",
        )
    if lyap_vote == "negative":
        return result(
            "undetermined",
            f"no period up to {max_period} samples, but λ·T_c = {lyap_text} < "
            f"-{lyapunov_threshold:g} indicates a stable periodic orbit: its period exceeds "
            "the one tested (raise max_subharmonic) or the transient has not decayed",
        )
    votes = {lyap_vote, k_vote} - {None}
    if "chaos" in votes:
        return result(
            "undetermined",
            f"chaos needs both indicators above threshold: λ·T_c = {lyap_text} "
            f"(threshold {lyapunov_threshold:g}), K = {k_text} "
            f"(threshold {zero_one_threshold:g})",
        )
    if n_distinct <= distinct_fraction * n:
        return result(
            "undetermined",
            f"no period up to {max_period} samples, but only {n_distinct} of {n} points are "
            "distinct, so the record repeats with a longer period (raise max_subharmonic) "
            "or the tolerance merges different points",
        )

    # Rule 5: quasi-periodic.
    return result(
        "quasi-periodic",
        f"no period up to {max_period} samples over {n} samples ({length:g} common "
        f"periods), {n_distinct} distinct points, λ·T_c = {lyap_text}, K = {k_text}",
    )

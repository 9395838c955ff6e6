"""Classification of a steady response as periodic, quasi-periodic or chaotic.

Physics-free: the classifier reads Poincaré section samples and, optionally, the
two chaos indicators of :mod:`gearrotor.analysis.chaos`, and applies written-out
rules. It knows the commensurate period of the gear pair (MODEL.md §16): with
f_m = 29 f1 = 129 f2, a response that repeats after T_c = 129 pinion revolutions
shows up to 129 points on a once-per-pinion-revolution section, which can lie on
a closed curve and look quasi-periodic. The samples alone therefore decide only
"periodic" (they repeat); everything else is decided by the largest Lyapunov
exponent with its standard error (negative: attracted to a periodic orbit;
positive: chaos; zero and no recurrence over 2 T_c: a torus), so the class does
not depend on the record length once the record is long enough to decide.

References
----------
.. [1] MODEL.md §16 (commensurate periods) and §19 (chaos indicators).
.. [2] G. A. Gottwald, I. Melbourne, SIAM J. Appl. Dyn. Syst. 8, 129-145, 2009
       (K ≈ 0 regular, K ≈ 1 chaotic).
.. [3] G. Benettin et al., Meccanica 15, 9-20, 1980 (largest Lyapunov exponent).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from gearrotor.analysis.poincare import (
    SECTIONS,
    commensurate_period,
    detect_period,
    distinct_points,
)

__all__ = ["REASONS", "RUN_CLASSES", "Classification", "ClassificationIndicators",
           "classify_response"]

Label = Literal["periodic", "quasi-periodic", "chaotic", "undetermined"]

#: The classes of a run: the labels of :func:`classify_response` and "diverged" (a run
#: the integrator stopped, set by the sweeps); the sweeps store the index as
#: ``classification`` (:data:`gearrotor.analysis.gear_sweep.LABELS`).
RUN_CLASSES: tuple[str, ...] = (*get_args(Label), "diverged")

#: Which rule decided (``Classification.rule``), in the order of the rules of
#: :func:`classify_response`; the sweep store keeps the index as ``reason``.
REASONS: tuple[str, ...] = (
    "recurrence",                  # periodic: the samples repeat
    "lyapunov_negative",           # periodic: attracted, the record shows no recurrence yet
    "lyapunov_negative_short",     # periodic: attracted, record too short for the recurrence
    "lyapunov_positive",           # chaotic
    "lyapunov_zero",               # quasi-periodic: zero exponent, no recurrence
    "conflict",                    # undetermined: the indicators disagree
    "no_lyapunov",                 # undetermined: no recurrence and no exponent
    "lyapunov_zero_short",         # undetermined: zero exponent, record too short
    "not_decaying",                # undetermined: negative exponent, record does not converge
    "repeats_beyond_max_period",   # undetermined: few distinct points, no period found
    "diverged",                    # the run diverged (set by the sweep, not here)
)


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
    lyapunov_error_per_common_period : float or None
        The half-width of the band in which the exponent counts as zero, times T_c:
        ``max(error_factor * standard_error * T_c, lyapunov_threshold)`` [-].
    zero_one_K : float or None
        Result K of the 0-1 test, None when it was not run or abstained [-].
    """

    n_samples: int
    samples_per_common_period: int
    record_length_in_common_periods: float
    max_period: int
    period_status: str
    distinct_points: int
    lyapunov_per_common_period: float | None
    lyapunov_error_per_common_period: float | None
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
    rule : str
        The rule that decided, one of :data:`REASONS`.
    """

    label: Label
    period: int | None
    reason: str
    indicators: ClassificationIndicators
    rule: str


def _finite_or_none(name: str, value) -> float | None:
    if value is None:
        return None
    value = float(value)
    if not np.isfinite(value) and not (name == "lyapunov_exponent" and value == -np.inf):
        raise ValueError(f"{name} must be a finite number or None, got {value!r}")
    return value


def _convergence_of_recurrence(samples: np.ndarray, lag: int, *, tolerance: float,
                               absolute_tolerance: float, exponent_per_sample: float
                               ) -> tuple[float, float, float]:
    """(first, last, predicted): the largest scaled distance d(i) between the record and
    itself ``lag`` samples later over the first and the last quarter of the i with a
    partner, and the log decay e^(λ Δt) predicts between the two quarters' middles."""
    x = samples if samples.ndim == 2 else samples[:, np.newaxis]
    spread = np.maximum(np.ptp(x, axis=0), absolute_tolerance)
    spread = np.where(spread > 0.0, spread, 1.0)
    d = np.max(np.abs(x[lag:] - x[:-lag]) / spread, axis=1)
    quarter = max(d.size // 4, 1)
    first = float(np.max(d[:quarter]))
    last = float(np.max(d[-quarter:]))
    predicted = exponent_per_sample * (d.size - quarter)
    return max(first, 1e-300), max(last, 1e-300), float(predicted)


def classify_response(
    *,
    section_samples,
    section: str,
    record_length_in_common_periods: float,
    lyapunov_exponent: float | None = None,
    lyapunov_standard_error: float | None = None,
    common_period_duration: float | None = None,
    zero_one_K: float | None = None,
    teeth: tuple[int, int] = (29, 129),
    tolerance: float = 1e-6,
    absolute_tolerance: float = 0.0,
    max_subharmonic: int = 1,
    lyapunov_threshold: float = 0.1,
    error_factor: float = 2.0,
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
        ``largest_lyapunov_converged(...).exponent``.
    lyapunov_standard_error : float, optional
        Its standard error [1/time unit], e.g.
        ``largest_lyapunov_converged(...).standard_error``; None counts as 0 (an
        exponent known exactly), so only the band ``lyapunov_threshold`` applies.
    common_period_duration : float, optional
        Duration of T_c in the same time unit [time unit]; required with
        ``lyapunov_exponent``, which is compared per common period.
    zero_one_K : float, optional
        K of the 0-1 test where its sampling rules hold
        (:func:`gearrotor.analysis.chaos.zero_one_test_decorrelated`), else None [-].
    teeth : (int, int), optional
        Teeth of pinion and wheel (z1, z2) [-]. Default (29, 129), the paper's pair.
    tolerance : float, optional
        Relative tolerance of sample equality, a fraction of each coordinate's
        spread [-]. Default 1e-6: far above the round-off of a converged
        periodic record, far below the spacing of N <= 1e5 points on a
        quasi-periodic curve (about 1/N of the spread).
    absolute_tolerance : float, optional
        Absolute floor of the tolerance [unit of the samples]. Default 0.
    max_subharmonic : int, optional
        Periods up to ``max_subharmonic * P`` samples are looked for [-].
        Default 1 (periods up to T_c); raise it to resolve period-doubled
        (subharmonic) responses of the T_c orbit.
    lyapunov_threshold : float, optional
        Smallest half-width of the zero band of λ·T_c [-]. Default 0.1.
    error_factor : float, optional
        The zero band is ``max(error_factor · SE, lyapunov_threshold / T_c)`` wide on
        each side [-]. Default 2 (about 95 % for a normal error).
    zero_one_threshold : float, optional
        Threshold on K [-]. Default 0.5.
    distinct_fraction : float, optional
        A non-periodic record whose distinct points are at most this fraction
        of N repeats itself and is not called quasi-periodic [-]. Default 0.5.

    Returns
    -------
    Classification
        ``label``, ``period`` (samples, periodic only), ``reason``, ``rule`` (one
        of :data:`REASONS`) and ``indicators``.

    Notes
    -----
    With P = samples per T_c, p_max = max_subharmonic · P, SE the standard error
    and the zero band e = max(error_factor · SE, lyapunov_threshold / T_c), the
    exponent is *positive* when λ > e, *negative* when λ < -e, else *zero*. The
    rules, in order:

    1. **periodic** (``recurrence``) if the samples repeat with a period
       p <= p_max over the whole record, which must hold at least two periods
       (N >= 2p); ``period`` is the smallest such p. A positive exponent
       contradicts it: **undetermined** (``conflict``).
    2. **undetermined** (``no_lyapunov``) without an exponent: a record that does
       not repeat may be a torus, chaos, or a periodic orbit still approached;
       only the exponent tells them apart (K alone is not enough: it is ≈ 1 on a
       T_c-periodic record whose points per period look irregular).
    3. **chaotic** (``lyapunov_positive``) if the exponent is positive; where
       the 0-1 test ran and says regular (K <= ``zero_one_threshold``), the
       indicators conflict: **undetermined** (``conflict``).
    4. **periodic** with ``period`` None if the exponent is negative. The forcing
       of the gear-rotor is T_c-periodic, so an attractor on which every
       separation shrinks is a periodic orbit (a fixed point or a cycle of the
       T_c map); the record shows no recurrence because the transient has not
       decayed to the tolerance yet (``lyapunov_negative``: the reason says so),
       or because the record is shorter than 2 p_max (``lyapunov_negative_short``).
       The record can refute the transient: with d(i) = max_j |x_j(i + p_max) -
       x_j(i)| / spread_j, a transient decaying at λ makes d fall like
       e^(λ t). If the largest d over the last quarter of i = 0 .. N - p_max - 1 is
       above ``tolerance`` and has fallen by less than half the predicted
       e^(λ Δt) from the first quarter (Δt three quarters of that span), the
       record does not converge as the exponent says: **undetermined**
       (``not_decaying``). That happens where the mesh force is discontinuous
       (tooth separation with damping only in contact): infinitesimal separations
       shrink between the events while finite ones are torn apart at them, and
       the response need not settle on a periodic orbit (docs/numerics.md §11).
    5. A zero exponent: **undetermined** if the record is shorter than 2 p_max
       (``lyapunov_zero_short``: a T_c-periodic orbit at a bifurcation cannot be
       excluded), if at most ``distinct_fraction`` · N points are distinct
       (``repeats_beyond_max_period``), or if the 0-1 test ran and says chaos
       (``conflict``); else **quasi-periodic** (``lyapunov_zero``): a zero largest
       exponent and no recurrence over >= 2 p_max samples is the signature of a
       torus (the motion along the torus neither grows nor shrinks), and a
       periodic orbit is never called so from the exponent alone.

    The decision does not depend on the record length once it holds 2 p_max
    samples: the record only enters through the recurrence of rule 1, and a
    periodic orbit that the record shows repeating has a negative (or zero, at
    a bifurcation) exponent, so rules 1 and 4 agree; chaos and tori never
    repeat. The exponent comes from its own run to a standard error, not from
    the record.

    Thresholds. λ is compared per common period, λ·T_c, so one dimensionless
    band serves every speed and section: 0.1 per T_c is growth or decay of 10 %
    per common period, far inside the error of a short record and far below the
    contraction of any damped mode of the gear-rotor (its least-damped mode has
    λ·T_c ≈ -8 at 6000 rpm). For a single-frequency forcing (section
    "common_period", MODEL.md §18) T_c is the forcing period, and a stable
    period-1 orbit there has λ·T_c = -ζ·2π/Ω ≈ -0.2. K is about 0 for regular and
    about 1 for chaotic data [2]_; 0.5 is the midpoint.

    Examples
    --------
    >>> pattern = np.sin(2 * np.pi * 7 * np.arange(129) / 129) + np.arange(129) % 5
    >>> c = classify_response(section_samples=np.tile(pattern, 3),
    ...     section="pinion_revolution", record_length_in_common_periods=3)
    >>> c.label, c.period, c.rule
    ('periodic', 129, 'recurrence')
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
        ("error_factor", error_factor),
    ):
        if not (np.isfinite(value) and value > 0.0):
            raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    if not (0.0 < distinct_fraction <= 1.0):
        raise ValueError(f"distinct_fraction must be in (0, 1], got {distinct_fraction!r}")

    lyap = _finite_or_none("lyapunov_exponent", lyapunov_exponent)
    error = _finite_or_none("lyapunov_standard_error", lyapunov_standard_error)
    if error is not None and error < 0.0:
        raise ValueError(f"lyapunov_standard_error must be >= 0, got {error!r}")
    k_value = _finite_or_none("zero_one_K", zero_one_K)
    lyap_tc = band_tc = None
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
        band_tc = max(error_factor * (error or 0.0) * duration, lyapunov_threshold)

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
        lyapunov_error_per_common_period=band_tc,
        zero_one_K=k_value,
    )

    def result(label: Label, rule: str, reason: str, period: int | None = None
               ) -> Classification:
        return Classification(label=label, period=period, reason=reason, indicators=indicators,
                              rule=rule)

    lyap_vote = None  # "positive", "zero" or "negative"
    if lyap_tc is not None:
        lyap_vote = ("positive" if lyap_tc > band_tc
                     else "negative" if lyap_tc < -band_tc else "zero")
    k_vote = None if k_value is None else ("chaos" if k_value > zero_one_threshold else "regular")
    lyap_text = ("not given" if lyap_tc is None
                 else f"{lyap_tc:.3g} ± {band_tc:.2g} per T_c")
    k_text = "not run (its sampling rules do not hold)" if k_value is None else f"{k_value:.3g}"
    short = detection.status == "record_too_short"

    # Rule 1: recurrence.
    if detection.period is not None:
        p = detection.period
        if lyap_vote == "positive":
            return result(
                "undetermined", "conflict",
                f"the samples repeat with period {p} but λ·T_c = {lyap_text} is positive "
                "beyond its error; the evidence conflicts (check the transient and the "
                "tolerance)",
            )
        return result(
            "periodic", "recurrence",
            f"the samples repeat with period {p} (<= {max_period}) over all {n} samples "
            f"({n / p:.3g} periods; {p / per_tc:.4g} common periods per period)",
            period=p,
        )

    # Rule 2: no exponent.
    if lyap_vote is None:
        why = (f"the record of {length:g} common periods is too short to test periods up to "
               f"{max_period} samples (needs {2 * max_period})" if short else
               f"no period up to {max_period} samples over {n} samples")
        return result(
            "undetermined", "no_lyapunov",
            f"{why}, and without the largest Lyapunov exponent a non-repeating record "
            "cannot be told apart as a torus, chaos or a periodic orbit still being "
            "approached; estimate the exponent (drop --fast)",
        )

    # Rule 3: positive exponent.
    if lyap_vote == "positive":
        if k_vote == "regular":
            return result(
                "undetermined", "conflict",
                f"λ·T_c = {lyap_text} is positive beyond its error but the 0-1 test says "
                f"regular (K = {k_text} <= {zero_one_threshold:g})",
            )
        return result(
            "chaotic", "lyapunov_positive",
            f"λ·T_c = {lyap_text} is positive beyond its error (0-1 test K = {k_text}), "
            f"and no period up to {detection.tested_up_to} samples",
        )

    # Rule 4: negative exponent.
    if lyap_vote == "negative" and not short:
        first, last, predicted = _convergence_of_recurrence(
            samples, max_period, tolerance=tolerance, absolute_tolerance=absolute_tolerance,
            exponent_per_sample=lyap_tc / per_tc)
        if last > tolerance and np.log(last / first) > 0.5 * predicted:
            return result(
                "undetermined", "not_decaying",
                f"λ·T_c = {lyap_text} is negative beyond its error, but the record does not "
                f"converge as a decaying transient would: the distance between the record "
                f"and itself {max_period} samples later fell from {first:.3g} to {last:.3g} "
                f"of the spread, where e^(λ t) predicts a factor e^({predicted:.3g}); "
                "infinitesimal separations shrink, but the response does not settle (a "
                "non-smooth mesh force: see docs/numerics.md §11)",
            )
    if lyap_vote == "negative":
        if short:
            return result(
                "periodic", "lyapunov_negative_short",
                f"λ·T_c = {lyap_text} is negative beyond its error: the response is "
                "attracted to a periodic orbit (the forcing is T_c-periodic); the record of "
                f"{n} samples ({length:g} common periods) is too short to show its "
                f"recurrence (needs {2 * max_period} samples)",
            )
        return result(
            "periodic", "lyapunov_negative",
            f"λ·T_c = {lyap_text} is negative beyond its error: the response is attracted "
            "to a periodic orbit (the forcing is T_c-periodic), but the record of "
            f"{length:g} common periods does not repeat to the tolerance {tolerance:g} "
            "yet: a transient that has not decayed (it shrinks by about "
            f"e^({lyap_tc:.3g}) per T_c), or an orbit with a period above {max_period} "
            "samples (raise max_subharmonic)",
        )

    # Rule 5: zero exponent.
    if short:
        return result(
            "undetermined", "lyapunov_zero_short",
            f"λ·T_c = {lyap_text} is zero within its error and the record of {length:g} "
            f"common periods is too short to test periods up to {max_period} samples "
            f"(needs {2 * max_period}): a torus cannot be told from a periodic orbit at a "
            "bifurcation; record at least 2 T_c",
        )
    if n_distinct <= distinct_fraction * n:
        return result(
            "undetermined", "repeats_beyond_max_period",
            f"no period up to {max_period} samples, but only {n_distinct} of {n} points are "
            "distinct, so the record repeats with a longer period (raise max_subharmonic) "
            "or the tolerance merges different points",
        )
    if k_vote == "chaos":
        return result(
            "undetermined", "conflict",
            f"λ·T_c = {lyap_text} is zero within its error but the 0-1 test says chaos "
            f"(K = {k_text} > {zero_one_threshold:g})",
        )
    return result(
        "quasi-periodic", "lyapunov_zero",
        f"λ·T_c = {lyap_text} is zero within its error and the record does not repeat: no "
        f"period up to {max_period} samples over {n} samples ({length:g} common periods), "
        f"{n_distinct} distinct points (0-1 test K = {k_text})",
        )

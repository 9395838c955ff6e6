"""Compiled steps 2-5 of the mesh model reduced over the contact, for a batch of states.

:func:`contact_integrals` computes exactly what ``gearrotor.gearmesh.steps._contact_integrals``
computes with NumPy (the reference; tests/test_contact_integrals.py compares the two to
round-off): for each state i with phase j_i and load per unit length w'_i > 0,

    h_p = H_p (η0 Ω1)^0.7 w'^−0.13                      (Eq. 13, per contact point p)
    λ_p = h_p / S                                        (Eq. 12)
    s_c,p = the continuous fit or the paper's Eq. 14      (MODEL §10)
    μ_p = s_c,p μ_c + (1 − s_c,p) μ_EHL,p  (Xu), or μ    (Eq. 15; constant friction)
    ΔT_fl,p = μ_p F_p Ω1^0.5 w'^0.75                      (Eq. 18, Blok)

and the reductions h_min, h at the pitch point, the contact means of s_c and μ (weights w_p
over the contact length L_j), the signed friction sums Σ w sgn μ, Σ w sgn s μ, Σ w sgn ρ2 μ
and max_p ΔT_fl.  Unloaded states (w' = 0) give h = +inf, sums 0, ΔT_fl 0.  The loop runs
over the active points of each phase (``tables.active``); the others have zero weights and
zero flash coefficients, so the reference's sums and maximum over all points are the same.

The powers of the load-sharing fit are factored per point (``_fit_factors``), the
exponentials of Xu's μ_EHL are the library-free ``exp_vectorizable`` of the tribology hook,
and the point loop uses selects, so it vectorises; the values agree with the NumPy
reference to a few ulp (the sums are reassociated).

It exists for the replay of recorded runs (``gearrotor.system.coupling.hook_channels``,
tens of thousands of states per sweep point), where the NumPy form costs ~15 µs per state.

References
----------
.. [1] Wang et al., Mech. Sci. 12, 677-688, 2021, Eqs. 12-18.
.. [2] MODEL.md §9-§12.
"""

import math

import numpy as np
from numba import njit

from gearrotor.kernels.tribology import exp_vectorizable


@njit(cache=True)
def _fit_factors(film_coefficient, roughness):
    """Per (phase, point): 1.21 Λ^0.64 and 0.37 Λ^1.26 with Λ = max(H_p / S, 0).

    λ_p = Λ_p σ with σ = (η0 Ω1)^0.7 w'^−0.13 the same for every point of a state, so the
    powers of the load-sharing fit f(λ) = 1.21 λ^0.64 / (1 + 0.37 λ^1.26) factor into
    these tables times σ^0.64 and σ^1.26 (the same values as the direct powers to a few
    ulp).
    """
    ratio = np.maximum(film_coefficient / roughness, 0.0)
    return 1.21 * ratio**0.64, 0.37 * ratio**1.26


@njit(cache=True)
def _compact(active, fields):
    """The fields (stacked, shape (k, N, n_points)) with each phase's active points first.

    Inactive points (no contact line there) have zero weights and a zero flash coefficient
    in the tables, so they add nothing to the sums nor to the maximum; dropping them halves
    the loop.  Returns (counts (N,), compacted fields of the same shape).
    """
    n_phase, n_points = active.shape
    counts = np.zeros(n_phase, dtype=np.int64)
    out = np.zeros_like(fields)
    for j in range(n_phase):
        c = 0
        for p in range(n_points):
            if active[j, p] > 0.0:
                for f in range(fields.shape[0]):
                    out[f, j, c] = fields[f, j, p]
                c += 1
        counts[j] = c
    return counts, out


@njit(cache=True, fastmath={"reassoc", "contract", "nsz"}, error_model="numpy")
def _point_sums(j, n_points, scale, root, ehl, flash_w, film_coefficient, fit_numerator,
                fit_denominator, group_coefficient, ehl_coefficient, flash_coefficient,
                weight, weight_sign, weight_sign_arm_pinion, weight_sign_arm_wheel,
                roughness, boundary_friction, constant_friction, lubrication, paper,
                share_zero, log_nu, xu_b4, xu_b5):
    """Sums over the active points of one loaded state (selects, no branches: it
    vectorises)."""
    power_numerator = scale**0.64
    power_denominator = scale**1.26
    s_sum = 0.0
    mu_sum = 0.0
    fs = 0.0
    mp = 0.0
    mw = 0.0
    hottest = 0.0
    group_scale = root * log_nu
    for p in range(n_points):
        lam = film_coefficient[j, p] * scale / roughness
        fitted = 1.0 - fit_numerator[j, p] * power_numerator / (
            1.0 + fit_denominator[j, p] * power_denominator)
        continuous = 0.0 if lam >= share_zero else min(max(fitted, 0.0), 1.0)
        piecewise = 1.0 if lam < 1.0 else (0.0 if lam > 3.0 else fitted)
        share = piecewise if paper else continuous
        group = group_coefficient[j, p] * group_scale
        mu_ehl = ehl_coefficient[j, p] * ehl * exp_vectorizable(
            xu_b4 * group + xu_b5 * exp_vectorizable(-group))
        mu_lubricated = share * boundary_friction + (1.0 - share) * mu_ehl
        mu = mu_lubricated if lubrication else constant_friction
        flash = mu * flash_coefficient[j, p] * flash_w
        hottest = max(hottest, flash)
        s_sum += weight[j, p] * share
        mu_sum += weight[j, p] * mu
        fs += weight_sign[j, p] * mu
        mp += weight_sign_arm_pinion[j, p] * mu
        mw += weight_sign_arm_wheel[j, p] * mu
    return s_sum, mu_sum, fs, mp, mw, hottest


@njit(cache=True)
def contact_integrals(phase_index, load_per_length, active, film_coefficient, group_coefficient,
                      ehl_coefficient, flash_coefficient, weight, weight_sign,
                      weight_sign_arm_pinion, weight_sign_arm_wheel, contact_length,
                      film_coefficient_min, film_coefficient_pitch, film_scale, ehl_scale,
                      log_nu, flash_scale, roughness, boundary_friction, constant_friction,
                      lubrication, paper, share_zero, xu_b2, xu_b4, xu_b5, out):
    """The eight reductions of the module docstring for states i = 0..n-1, into ``out``.

    Per-point tables have shape (N, n_points), per-phase ones (N,); scalars as
    ``steps._Scalars`` ((η0 Ω1)^0.7, Ω1^b6 (1e3 η0)^b7, log10(1e3 η0), Ω1^0.5).  ``out``
    holds (h_min, h_pitch, share_mean, mu_mean, friction_sum, moment_sum_pinion,
    moment_sum_wheel, flash_max), arrays of shape (n,) as ``steps._Integrals.unloaded``
    makes them (h = +inf, the others 0); the loaded states are written.  ΔT_fl ≥ 0, so the
    maximum over the points starts from 0.
    """
    n = phase_index.shape[0]
    fit_numerator, fit_denominator = _fit_factors(film_coefficient, roughness)
    stacked = np.stack((film_coefficient, fit_numerator, fit_denominator, group_coefficient,
                        ehl_coefficient, flash_coefficient, weight, weight_sign,
                        weight_sign_arm_pinion, weight_sign_arm_wheel))
    counts, packed = _compact(active, stacked)
    film_coefficient, fit_numerator, fit_denominator = packed[0], packed[1], packed[2]
    group_coefficient, ehl_coefficient, flash_coefficient = packed[3], packed[4], packed[5]
    weight, weight_sign = packed[6], packed[7]
    weight_sign_arm_pinion, weight_sign_arm_wheel = packed[8], packed[9]
    h_min, h_pitch, share_mean, mu_mean, f_sum, m_pinion, m_wheel, flash_max = out
    for i in range(n):
        w = load_per_length[i]
        if not w > 0.0:
            continue
        j = phase_index[i]
        scale = film_scale * w**-0.13
        h_min[i] = film_coefficient_min[j] * scale
        h_pitch[i] = film_coefficient_pitch * scale
        ehl = w ** (0.5 * xu_b2) * ehl_scale
        s_sum, mu_sum, fs, mp, mw, hottest = _point_sums(
            j, counts[j], scale, math.sqrt(w), ehl, flash_scale * w**0.75,
            film_coefficient, fit_numerator, fit_denominator, group_coefficient,
            ehl_coefficient, flash_coefficient, weight, weight_sign, weight_sign_arm_pinion,
            weight_sign_arm_wheel, roughness, boundary_friction, constant_friction,
            lubrication, paper, share_zero, log_nu, xu_b4, xu_b5)
        total = contact_length[j]
        inv = 1.0 / total if total > 0.0 else 0.0
        share_mean[i] = s_sum * inv
        mu_mean[i] = mu_sum * inv
        f_sum[i] = fs
        m_pinion[i] = mp
        m_wheel[i] = mw
        flash_max[i] = hottest

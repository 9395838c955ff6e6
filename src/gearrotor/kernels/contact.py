"""Compiled scalar solve of the backlash element at the end of a Newmark step.

The linear part of the step reduces the implicit mesh force to three scalar relations
(see ``gearrotor.integrate.newmark.solve_mesh_step``, the readable reference of the same
rule, and docs/numerics.md):

    (1 - alpha_w k_ref) delta + (alpha_w + alpha_u) P = delta_star
    rate = rate_star + alphav_w k_ref delta - (alphav_w + alphav_u) P
    P = k_s (delta - s b) + c_s rate               (regime law)

Each regime is a 2x2 linear system solved in closed form. Admissibility, the tensile
rejection, the grazing solution and the tie-break are documented in the reference.
"""

from numba import njit

from gearrotor.kernels.layout import (
    FLAG_GRAZING,
    FLAG_TENSILE_REJECTED,
    FLAG_TIE_BREAK,
    REGIME_BACK_CONTACT,
    REGIME_BACK_GRAZING,
    REGIME_CONTACT,
    REGIME_GRAZING,
    REGIME_NONE,
    REGIME_SEPARATED,
)

BOUNDARY_SLACK = 1e-13  #: relative tolerance of the regime bounds |delta| <= b, delta > b


@njit(cache=True)
def _regime_root(dstar, vstar, e, a, avk, av, ks, cs, sb):
    kappa = ks + cs * avk
    mu = 1.0 + cs * av
    rho = cs * vstar - ks * sb
    det = e * mu + a * kappa
    ok = det != 0.0
    safe = det if ok else 1.0
    delta = (dstar * mu - a * rho) / safe
    force = (e * rho + kappa * dstar) / safe
    rate = vstar + avk * delta - av * force
    return ok, delta, rate, force


@njit(cache=True)
def _prefer(new_regime, new_force, old_regime, old_force, previous_regime):
    new_prev = new_regime == previous_regime
    old_prev = old_regime == previous_regime
    better = abs(new_force) < abs(old_force)
    if new_prev != old_prev:
        better = new_prev
    return better


@njit(cache=True)
def _better(take, d, r, p, regime, best_d, best_r, best_p, best_regime, previous_regime):
    """Fold candidate (d, r, p, regime) into the best one if ``take`` (tie-break rule)."""
    replace = take and (best_regime == REGIME_NONE
                        or _prefer(regime, p, best_regime, best_p, previous_regime))
    if replace:
        best_d, best_r, best_p, best_regime = d, r, p, regime
    return best_d, best_r, best_p, best_regime


@njit(cache=True)
def solve_mesh_step(
    dstar, vstar, alpha_w, alpha_u, alphav_w, alphav_u, k_ref, stiffness, damping,
    half_backlash, contact_only, previous_regime,
):
    """Return (delta, rate, force, regime, flags) of the end-of-step mesh state.

    Same rule as gearrotor.integrate.newmark.solve_mesh_step (the readable reference).
    """
    e = 1.0 - alpha_w * k_ref
    a = alpha_w + alpha_u
    avk = alphav_w * k_ref
    av = alphav_w + alphav_u
    b = half_backlash
    c_sep = 0.0 if contact_only else damping
    ok0, d0, r0, p0 = _regime_root(dstar, vstar, e, a, avk, av, 0.0, c_sep, 0.0)
    ok1, d1, r1, p1 = _regime_root(dstar, vstar, e, a, avk, av, stiffness, damping, b)
    ok2, d2, r2, p2 = _regime_root(dstar, vstar, e, a, avk, av, stiffness, damping, -b)
    # a root at |delta| = b may fall on the wrong side of b in every regime by round-off:
    # admit both sides within a relative slack, the tie-break then chooses
    slack = BOUNDARY_SLACK * (b + abs(dstar))
    ok0 = ok0 and abs(d0) <= b + slack
    ok1 = ok1 and d1 > b - slack
    ok2 = ok2 and d2 < -b + slack
    tensile1 = contact_only and p1 < 0.0
    tensile2 = contact_only and p2 > 0.0
    # 1) admissible roots with a compressive (or, for "always", any) tooth force
    c1 = ok1 and not tensile1
    c2 = ok2 and not tensile2
    n_compressive = int(ok0) + int(c1) + int(c2)
    n_tensile = int(ok1 and tensile1) + int(ok2 and tensile2)
    flags = 0
    if n_compressive > 0:
        take0, take1, take2 = ok0, c1, c2
        if n_tensile > 0:
            flags |= FLAG_TENSILE_REJECTED
        if n_compressive > 1:
            flags |= FLAG_TIE_BREAK
    else:
        # 2) only tensile contact roots (the Kelvin-Voigt law itself gives P < 0), or none
        take0, take1, take2 = False, ok1, ok2
        if n_tensile > 1:
            flags |= FLAG_TIE_BREAK
    bd, br, bp, bg = _better(take0, d0, r0, p0, REGIME_SEPARATED, 0.0, 0.0, 0.0, REGIME_NONE,
                             previous_regime)
    bd, br, bp, bg = _better(take1, d1, r1, p1, REGIME_CONTACT, bd, br, bp, bg,
                             previous_regime)
    bd, br, bp, bg = _better(take2, d2, r2, p2, REGIME_BACK_CONTACT, bd, br, bp, bg,
                             previous_regime)
    if n_compressive == 0 and n_tensile == 0 and contact_only and a != 0.0:
        # 3) no root at all: grazing with the set-valued force at |delta| = b
        pg1 = (dstar - e * b) / a
        rg1 = vstar + avk * b - av * pg1
        okg1 = pg1 >= 0.0 and pg1 <= damping * rg1
        pg2 = (dstar + e * b) / a
        rg2 = vstar - avk * b - av * pg2
        okg2 = pg2 <= 0.0 and pg2 >= damping * rg2
        bd, br, bp, bg = _better(okg1, b, rg1, pg1, REGIME_GRAZING, bd, br, bp, bg,
                                 previous_regime)
        bd, br, bp, bg = _better(okg2, -b, rg2, pg2, REGIME_BACK_GRAZING, bd, br, bp, bg,
                                 previous_regime)
        if okg1 or okg2:
            flags |= FLAG_GRAZING
        if okg1 and okg2:
            flags |= FLAG_TIE_BREAK
    return bd, br, bp, bg, flags

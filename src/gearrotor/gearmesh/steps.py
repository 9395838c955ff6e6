"""The steps of the Fig. 5 loop, per channel: load, film, sharing, friction, flash, σ.

:func:`gearrotor.gearmesh.force.mesh_state` composes these pieces in the order of the
paper's Fig. 5; each evaluates one stage for a batch of states over the phase tables
(:class:`~gearrotor.gearmesh.tables.MeshTables`), calling the sub-models of
:mod:`gearrotor.tribology` where the state enters them (load sharing, the contact
temperature, σ of Eq. 19) and the factorised forms of :mod:`gearrotor.gearmesh.tables`
where it enters as scalar powers (film, Hertz, Xu, Blok):

1. P → w' (:func:`_load_per_length`);
2.-5. w' → h → λ → s_c → μ → ΔT_fl per contact point (:func:`_point_tribology`), reduced
   over the contact (:func:`_contact_integrals`: minimum h, mean s_c and μ, the friction
   sums, maximum ΔT_fl; NumPy or the compiled loop of
   :mod:`gearrotor.kernels.contact_integrals`);
6. ΔT_fl → σ1, σ2 (:func:`_thermal_deformations`, Eqs. 17, 19-20).

The powers of speed and viscosity that the factorised forms need are fixed for a call
(:func:`_state_scalars`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from gearrotor.tribology.film import (
    FILM_SHARE_FIT_FIRST_ZERO,
    asperity_load_share_continuous,
    asperity_load_share_paper,
)
from gearrotor.tribology.flash import contact_temperature
from gearrotor.tribology.friction import XU_B2, XU_B4, XU_B5, XU_B6, XU_B7
from gearrotor.tribology.thermal import profile_deformation_gou

# States per chunk of the per-point work: keeps the (chunk, n_points) temporaries small.
_CHUNK_ELEMENTS = 1 << 17


def _load_per_length(load, phase_index, tables, options):
    """Step 1: P → w' = (P / cos β_b) / L(t) (or / b, the paper's P/l) [N/m]; 0 if P ≤ 0."""
    if options.load_per_length == "contact_line":
        length = tables.contact_length[phase_index]
    else:
        length = np.full(load.shape, tables.face_width)
    positive = (load > 0.0) & (length > 0.0)
    return np.where(positive, load / (tables.cos_base_helix * np.where(positive, length, 1.0)),
                    0.0)


class _Scalars(NamedTuple):
    """Powers of speed and viscosity, fixed for a call."""

    film: float  # (eta0 Omega1)^0.7
    ehl: float  # Omega1^b6 (1e3 eta0)^b7
    log_nu: float  # log10(1e3 eta0)
    flash: float  # Omega1^0.5


def _state_scalars(speed: float, viscosity: float) -> _Scalars:
    """The powers of Ω1 [rad/s] and η0 [Pa s] that multiply the per-point factors."""
    nu = 1e3 * viscosity
    return _Scalars(film=(viscosity * speed) ** 0.7, ehl=speed**XU_B6 * nu**XU_B7,
                    log_nu=math.log10(nu), flash=math.sqrt(speed))


def _point_tribology(phase_index, load_per_length, tables, parameters, options, scalars,
                     *, with_ehl=False):
    """Steps 2-5 per point: w' → h → λ → s_c → μ → ΔT_fl, shape (states, n_points)."""
    w = load_per_length[:, None]
    loaded = w > 0.0
    w_safe = np.where(loaded, w, 1.0)
    # 2. h = H_p (eta0 Omega1)^0.7 w'^-0.13 (Eq. 13)
    h = np.where(loaded, tables.film_coefficient[phase_index] * (scalars.film * w_safe**-0.13),
                 np.inf)
    # 3. λ = h / S (Eq. 12)
    lam = h / parameters.composite_roughness
    # 4. s_c (Eq. 14) and μ (Eq. 15)
    if options.load_sharing == "continuous":
        share = asperity_load_share_continuous(lam)
    else:
        share = asperity_load_share_paper(lam)
    share = np.where(loaded, share, 0.0)
    mu_ehl = None
    if options.friction_model == "lubrication":
        root = np.sqrt(w_safe)
        group = tables.friction_group_coefficient[phase_index] * (root * scalars.log_nu)
        mu_ehl = np.where(
            loaded,
            tables.friction_ehl_coefficient[phase_index] * (w_safe ** (0.5 * XU_B2)
                                                            * scalars.ehl)
            * np.exp(XU_B4 * group + XU_B5 * np.exp(-group)),
            0.0,
        )
        mu = share * parameters.boundary_friction + (1.0 - share) * mu_ehl
    else:
        mu = np.where(loaded, parameters.constant_friction, 0.0) * np.ones_like(h)
        if with_ehl:
            mu_ehl = np.full(h.shape, np.nan)
    # 5. ΔT_fl = μ_p F_p Omega1^0.5 w'^0.75 (Eq. 18)
    flash = mu * tables.flash_coefficient[phase_index] * (scalars.flash * w_safe**0.75)
    flash = np.where(loaded, flash, 0.0)
    return h, lam, share, mu, mu_ehl, flash


class _Integrals(NamedTuple):
    film_thickness: np.ndarray
    film_thickness_pitch: np.ndarray
    asperity_load_share: np.ndarray
    friction_coefficient: np.ndarray
    friction_sum: np.ndarray  # Σ w sgn μ [m]
    moment_sum_pinion: np.ndarray  # Σ w sgn s μ [m^2]
    moment_sum_wheel: np.ndarray  # Σ w sgn ρ2 μ [m^2]
    flash_temperature: np.ndarray

    @classmethod
    def unloaded(cls, n):
        """The reductions of n unloaded states (w' = 0: h = +inf, the means, sums and
        ΔT_fl 0), which both paths of :func:`_contact_integrals` fill for the loaded ones."""
        return cls(np.full(n, np.inf), np.full(n, np.inf), *(np.zeros(n) for _ in range(6)))


def _contact_integrals_compiled(phase_index, load_per_length, tables, parameters, options,
                                scalars):
    """:func:`_contact_integrals` by the compiled loop of ``kernels.contact_integrals``."""
    from gearrotor.kernels.contact_integrals import contact_integrals

    integrals = _Integrals.unloaded(phase_index.shape[0])
    contact_integrals(
        np.ascontiguousarray(phase_index, dtype=np.int64),
        np.ascontiguousarray(load_per_length, dtype=float), tables.active,
        tables.film_coefficient, tables.friction_group_coefficient,
        tables.friction_ehl_coefficient, tables.flash_coefficient, tables.weight,
        tables.weight_sign, tables.weight_sign_arm_pinion, tables.weight_sign_arm_wheel,
        tables.contact_length, tables.film_coefficient_min,
        float(tables.film_coefficient_pitch), scalars.film, scalars.ehl, scalars.log_nu,
        scalars.flash, parameters.composite_roughness, parameters.boundary_friction,
        parameters.constant_friction, options.friction_model == "lubrication",
        options.load_sharing == "paper", FILM_SHARE_FIT_FIRST_ZERO, XU_B2, XU_B4, XU_B5,
        integrals)
    return integrals


def _contact_integrals(phase_index, load_per_length, tables, parameters, options, scalars,
                       method="numpy"):
    """Steps 2-5 reduced over the contact (chunked over the states).

    ``method = "compiled"``: the same reductions by a compiled loop (to round-off; for the
    replay of long recorded runs).
    """
    if method == "compiled":
        return _contact_integrals_compiled(phase_index, load_per_length, tables, parameters,
                                           options, scalars)
    n = phase_index.shape[0]
    out = _Integrals.unloaded(n)
    loaded = load_per_length > 0.0
    w_safe = np.where(loaded, load_per_length, 1.0)
    film_scale = scalars.film * w_safe**-0.13
    np.copyto(out.film_thickness, tables.film_coefficient_min[phase_index] * film_scale,
              where=loaded)
    np.copyto(out.film_thickness_pitch, tables.film_coefficient_pitch * film_scale,
              where=loaded)
    chunk = max(1, _CHUNK_ELEMENTS // tables.n_points)
    length = tables.contact_length
    for start in range(0, n, chunk):
        sl = slice(start, min(start + chunk, n))
        j = phase_index[sl]
        _, _, sc, mu, _, dt = _point_tribology(j, load_per_length[sl], tables, parameters,
                                               options, scalars)
        weight = tables.weight[j]
        total = length[j]
        inv = np.where(total > 0.0, 1.0 / np.where(total > 0.0, total, 1.0), 0.0)
        out.asperity_load_share[sl] = np.einsum("ij,ij->i", weight, sc) * inv
        out.friction_coefficient[sl] = np.einsum("ij,ij->i", weight, mu) * inv
        out.friction_sum[sl] = np.einsum("ij,ij->i", tables.weight_sign[j], mu)
        out.moment_sum_pinion[sl] = np.einsum("ij,ij->i", tables.weight_sign_arm_pinion[j], mu)
        out.moment_sum_wheel[sl] = np.einsum("ij,ij->i", tables.weight_sign_arm_wheel[j], mu)
        out.flash_temperature[sl] = dt.max(axis=1)
    return out


def _thermal_deformations(flash_temperature, parameters, options):
    """Step 6: ΔT = ΔT_fl + Δ_m T (Eq. 17) → σ1, σ2 (Eqs. 19-20), at the hottest point."""
    temperature = contact_temperature(flash_temperature, parameters.bulk_temperature_rise)
    if not options.thermal_deformation:
        zero = np.zeros_like(temperature)
        return temperature, zero, zero.copy()
    sigmas = [
        profile_deformation_gou(
            temperature_rise=temperature,
            base_radius=parameters.base_radius[i],
            base_circle_growth=parameters.base_circle_growth[i],
            tip_pressure_angle=parameters.tip_pressure_angle[i],
            transverse_pressure_angle=parameters.transverse_pressure_angle,
            tooth_thickness_quantity=parameters.tooth_thickness_quantity[i],
            expansion_coefficient=parameters.expansion_coefficient,
        )
        for i in range(2)
    ]
    return temperature, np.asarray(sigmas[0], float), np.asarray(sigmas[1], float)

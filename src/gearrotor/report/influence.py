"""The signs of the paper's Fig. 5 influence chain, by finite differences of the mesh model.

The paper's Fig. 5 draws the influences between the mesh quantities with a sign on
each arrow (Sect. 4: "a negative correlation between friction coefficient and oil film
thickness", "the flash temperature ... positively correlated with the friction
coefficient and the tooth surface pressure", ...).  MODEL.md §14 writes the chain the
model evaluates at each step,

    speed, viscosity → h_min → μ → F_f, ΔT_fl → e_T → b_eff, k → F_m → P,

and :func:`influence_signs` measures the sign of every link on the composed mesh model
(:func:`gearrotor.gearmesh.force.mesh_state`, fixed-point coupling) at one operating
point: the teeth are held at the deflections Δ_j that balance the torque at each mesh
phase (:func:`gearrotor.analysis.mesh_quasistatic.quasi_static_mesh`), one input (speed,
viscosity or the deflection) is moved by a central difference ±ε, and the sign of a link
"A → B" is the sign of dB/dA = (ΔB/Δx)/(ΔA/Δx), both differences from the same
perturbation x of an input that moves A first.  Each quantity is its mean over the phase
samples of one mesh period.

A link whose cause or effect does not move (|Δ| below ``1e-9`` of its magnitude) has
sign 0: the perturbation did not reach it (e.g. μ pinned at the boundary value).

References
----------
.. [1] Wang et al., Mech. Sci. 12, 677-688, 2021, Sect. 4 and Fig. 5; Eqs. 8, 12-23.
.. [2] MODEL.md §12, §14.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

__all__ = ["INFLUENCE_LINKS", "InfluenceLink", "LinkSign", "influence_signs"]


@dataclass(frozen=True)
class InfluenceLink:
    """One arrow of Fig. 5: cause → effect, the expected sign and where it comes from.

    ``perturb`` is the model input moved to measure it: ``"speed"``, ``"viscosity"``
    (the default: most links of the chain follow a change of the film) or
    ``"deflection"``; ``cause`` and ``effect`` are mesh channels (or ``"speed"`` /
    ``"viscosity"`` for the inputs themselves); ``expected`` is +1 unless given.
    """

    cause: str
    effect: str
    expected: int = +1
    perturb: str = "viscosity"
    source: str = field(kw_only=True)

    def __post_init__(self) -> None:
        if self.expected not in (-1, 1):
            raise ValueError(f"expected sign must be -1 or +1, got {self.expected!r}")
        if self.perturb not in ("speed", "viscosity", "deflection"):
            raise ValueError(f"perturb must be 'speed', 'viscosity' or 'deflection', got "
                             f"{self.perturb!r}")


#: The links checked, in the order of the chain.
INFLUENCE_LINKS: tuple[InfluenceLink, ...] = (
    InfluenceLink("speed", "film_thickness", perturb="speed",
                  source="Sect. 4.1 and Eq. 13: h_min rises with the entrainment speed"),
    InfluenceLink("viscosity", "film_thickness",
                  source="Sect. 4.2 and Eq. 13: h_min rises with the viscosity"),
    InfluenceLink("film_thickness", "friction_coefficient", -1,
                  source="Sect. 4: negative correlation of μ and the film thickness"),
    InfluenceLink("film_thickness", "friction_coefficient", -1, "speed",
                  source="Sect. 4: negative correlation of μ and the film thickness"),
    InfluenceLink("friction_coefficient", "friction_force", source="Eq. 16: F_f = μ P"),
    InfluenceLink("friction_coefficient", "flash_temperature",
                  source="Sect. 4: flash temperature positively correlated with μ (Eq. 18)"),
    InfluenceLink("tooth_force", "flash_temperature", perturb="deflection",
                  source="Sect. 4: flash temperature positively correlated with P (Eq. 18)"),
    InfluenceLink("flash_temperature", "thermal_thickening",
                  source="Sect. 4: thermal stress positively correlated with ΔT_fl (Eq. 19)"),
    InfluenceLink("thermal_thickening", "thermal_force", source="Eq. 21: F_T = k e_T"),
    InfluenceLink("thermal_thickening", "effective_half_backlash", -1,
                  source="MODEL §12: b_eff = b_n − e_T"),
    InfluenceLink("thermal_thickening", "stiffness", -1,
                  source="Eqs. 8 and 22: k_T = F_m/e_T in series with k_m"),
    InfluenceLink("thermal_force", "tooth_force",
                  source="Sect. 4: P positively correlated with the thermal stress (Eq. 23)"),
    InfluenceLink("mesh_force", "tooth_force", perturb="deflection",
                  source="Sect. 4: P positively correlated with the meshing force (Eq. 23)"),
)


@dataclass(frozen=True)
class LinkSign:
    """The measured sign of one link: dB/dA from the finite differences, and its sign."""

    link: InfluenceLink
    derivative: float
    sign: int
    cause_change: float
    effect_change: float


_STILL = 1e-9


def _moved(change: float, scale: float) -> bool:
    return math.isfinite(change) and abs(change) > _STILL * max(abs(scale), 1e-300)


def influence_signs(config, system=None, *, speed=None, torque=None, viscosity=None,
                    relative_step: float = 1e-3,
                    links: tuple[InfluenceLink, ...] = INFLUENCE_LINKS) -> list[LinkSign]:
    """Measure the sign of each Fig. 5 link on the composed mesh model.

    Parameters
    ----------
    config : Config
        Validated configuration.
    system : GearRotorSystem, optional
        ``build_system(config)`` (built when omitted).
    speed, torque, viscosity : float, optional
        Operating point: pinion speed [rad/s], pinion torque [N m], η0 [Pa s];
        defaults from ``config.operating`` and ``config.lubricant``.
    relative_step : float, optional
        ε of the central differences, relative to the input [-]; in (0, 0.1].
    links : tuple of InfluenceLink, optional
        The links measured.

    Returns
    -------
    list of LinkSign
        One per link, in order.

    Notes
    -----
    For the link A → B perturbed through x: dB/dA = (B(x+ε) − B(x−ε)) / (A(x+ε) − A(x−ε)),
    with A = x when A is the input itself.  The coupling loop is the fixed point
    (iterated to 1e-12), so the signs do not depend on the lagged coupling's step.
    """
    from gearrotor.analysis.mesh_quasistatic import quasi_static_mesh
    from gearrotor.gearmesh.force import mesh_state
    from gearrotor.gearmesh.tables import mesh_tables
    from gearrotor.system.mesh_parameters import mesh_parameters_from_config
    from gearrotor.system.model import build_system

    if not 0.0 < relative_step <= 0.1:
        raise ValueError(f"relative_step must be in (0, 0.1], got {relative_step!r}")
    system = build_system(config) if system is None else system
    speed = float(config.operating.speed if speed is None else speed)
    torque = float(config.operating.torque if torque is None else torque)
    viscosity = float(config.lubricant.viscosity if viscosity is None else viscosity)
    base = quasi_static_mesh(config, system, speed=speed, torque=torque, viscosity=viscosity,
                             periods=1)
    parameters, options = mesh_parameters_from_config(config, system)
    options = replace(options, coupling="fixed_point")
    parameters = replace(parameters, coupling_tolerance=min(parameters.coupling_tolerance,
                                                            1e-12),
                         coupling_max_iterations=max(parameters.coupling_max_iterations, 200))
    n = int(base.sizes["time"])
    tables = mesh_tables(system.geometry, parameters, n_phase=n,
                         points_per_line=config.solver.contact_points_per_line)
    deflection = np.asarray(base["deflection"].values, dtype=float)
    phase = np.asarray(base["phase_index"].values)

    def channels(factor_speed=1.0, factor_viscosity=1.0, factor_deflection=1.0):
        state = mesh_state(deflection=deflection * factor_deflection, deflection_rate=0.0,
                           phase_index=phase, tables=tables, parameters=parameters,
                           options=options, speed=speed * factor_speed,
                           viscosity=viscosity * factor_viscosity)
        means = {name: float(np.mean(np.asarray(v, dtype=float)))
                 for name, v in state._asdict().items()}
        means["speed"] = speed * factor_speed
        means["viscosity"] = viscosity * factor_viscosity
        return means

    eps = relative_step
    pairs = {}
    for perturb in {link.perturb for link in links}:
        key = {"speed": "factor_speed", "viscosity": "factor_viscosity",
               "deflection": "factor_deflection"}[perturb]
        pairs[perturb] = (channels(**{key: 1.0 + eps}), channels(**{key: 1.0 - eps}))
    out = []
    for link in links:
        up, down = pairs[link.perturb]
        d_cause = up[link.cause] - down[link.cause]
        d_effect = up[link.effect] - down[link.effect]
        scale_cause = 0.5 * (up[link.cause] + down[link.cause])
        scale_effect = 0.5 * (up[link.effect] + down[link.effect])
        if _moved(d_cause, scale_cause) and _moved(d_effect, scale_effect):
            derivative = d_effect / d_cause
            sign = int(np.sign(derivative))
        else:
            derivative, sign = 0.0, 0
        out.append(LinkSign(link, derivative, sign, d_cause, d_effect))
    return out

"""Readers of the ``[gear]`` table (the pair and its two wheels) and the check that the
gear pair can mesh (:func:`validate_gear_geometry`)."""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from gearrotor.geometry.involute import gear_pair_geometry
from gearrotor.io import schema as s
from gearrotor.io.config.limits import MAX_CONTACT_LINE_SLOTS
from gearrotor.io.plausibility import typed_value as _typed_value
from gearrotor.io.schema import Config
from gearrotor.io.units import (
    Bound,
    ConfigError,
    ConfigWarning,
    TableReader,
    describe_value,
    nonnegative,
    positive,
)

_DEG = math.pi / 180.0


def _wheel(t: TableReader, lubricated: bool) -> s.GearWheelConfig:
    optional = {k: t.quantity(k, dim, None, positive(unit)) for k, dim, unit in (
        ("mass", "mass", "kg"), ("polar_inertia", "moment_of_inertia", "kg m^2"),
        ("diametral_inertia", "moment_of_inertia", "kg m^2"), ("shaft_radius", "length", "m"))}
    roughness = t.quantity("roughness_rq", "length", 1.7e-6, nonnegative("m"))
    if lubricated and roughness <= 0:
        raise t.error("roughness_rq", 'roughness_rq must be > 0 m when tribology.friction_model '
                      f'= "lubrication" (the film ratio divides by it), got '
                      f'{describe_value(t.data["roughness_rq"])}: give e.g. "1.7 um" or set '
                      'friction_model = "constant"', t.data["roughness_rq"])
    return s.GearWheelConfig(
        teeth=t.integer("teeth", minimum=3),
        profile_shift=t.quantity("profile_shift", "dimensionless", 0.0, Bound(-3.0, 3.0)),
        addendum_coefficient=t.quantity("addendum_coefficient", "dimensionless", 1.0,
                                        positive()),
        dedendum_coefficient=t.quantity("dedendum_coefficient", "dimensionless", 1.25,
                                        positive()),
        roughness_rq=roughness, **optional)


def _harmonics(t: TableReader) -> Any:
    raw = t.data.get("stiffness_harmonics", "contact_lines")
    if isinstance(raw, str):
        return t.option("stiffness_harmonics", s.OPTIONS["gear.stiffness_harmonics"],
                        "contact_lines")
    value = t.parse(raw, "stiffness", "stiffness_harmonics")
    if np.ndim(value) != 2 or np.shape(value)[1] != 2 or np.shape(value)[0] < 1:
        raise t.error("stiffness_harmonics", 'stiffness_harmonics must be "contact_lines" or a '
                      "list of [k_cos, k_sin] pairs in N/m, e.g. [[3.8e7, -1.2e7]], got "
                      f"{describe_value(raw)}", raw)
    return tuple((float(c), float(si)) for c, si in value)


def read_gear(t: TableReader, lubricated: bool) -> s.GearConfig:
    o = s.OPTIONS
    deg = {"unit": "deg", "scale": _DEG}
    return s.GearConfig(
        normal_module=t.quantity("normal_module", "length", bound=positive("m")),
        normal_pressure_angle=t.quantity("normal_pressure_angle", "angle",
                                         bound=Bound(0.0, 45 * _DEG, False, False, **deg)),
        helix_angle=t.quantity("helix_angle", "angle", bound=Bound(0.0, 45 * _DEG, True, False,
                                                                    **deg)),
        face_width=t.quantity("face_width", "length", bound=positive("m")),
        pinion=_wheel(t.table("pinion", required_keys="teeth"), lubricated),
        wheel=_wheel(t.table("wheel", required_keys="teeth"), lubricated),
        hand=t.option("hand", o["gear.hand"], "right"),
        backlash=t.quantity("backlash", "length", 0.0, nonnegative("m")),
        backlash_definition=t.option("backlash_definition", o["gear.backlash_definition"],
                                     "total"),
        stiffness_model=t.option("stiffness_model", o["gear.stiffness_model"], "iso"),
        stiffness_harmonics=_harmonics(t),
        damping_ratio=t.quantity("damping_ratio", "dimensionless", 0.07,
                                 Bound(0.0, 1.0, True, False)),
        mesh_damping=t.option("mesh_damping", o["gear.mesh_damping"], "contact_only"),
        tip_shortening=t.boolean("tip_shortening", False),
    )


def validate_gear_geometry(config: Config) -> None:
    """Refuse a gear pair that cannot mesh; warn about thin tooth tips.

    Builds the pair with :func:`gearrotor.geometry.involute.gear_pair_geometry`
    and raises ConfigError for a transverse contact ratio below 1, a pointed
    tooth (transverse tip thickness <= 0) or an undercut tooth (profile shift
    below the minimum without undercut); warns (:class:`ConfigWarning`) for a
    transverse tip thickness below 0.2 m_n.
    """
    g = config.gear
    wheels = (("pinion", g.pinion), ("wheel", g.wheel))
    try:
        geo = gear_pair_geometry(
            teeth=(g.pinion.teeth, g.wheel.teeth), normal_module=g.normal_module,
            normal_pressure_angle=g.normal_pressure_angle, helix_angle=g.helix_angle,
            face_width=g.face_width, profile_shift=(g.pinion.profile_shift, g.wheel.profile_shift),
            addendum_coefficient=(g.pinion.addendum_coefficient, g.wheel.addendum_coefficient),
            dedendum_coefficient=(g.pinion.dedendum_coefficient, g.wheel.dedendum_coefficient),
            tip_shortening=g.tip_shortening)
    except ValueError as err:
        raise ConfigError(f"the gear pair has no valid geometry: {err}", source=config.source,
                          key="gear") from None
    _check_contact_line_slots(config, geo)
    ratio = float(geo.transverse_contact_ratio)
    if not ratio >= 1.0:
        raise ConfigError(
            f"transverse contact ratio must be >= 1, got {ratio:.4g}: the next tooth pair would "
            "engage after the last one leaves; raise the addendum coefficients or lower the "
            "profile shifts or the pressure angle", source=config.source, key="gear", value=ratio)
    for i, (name, wheel) in enumerate(wheels):
        key = f"gear.{name}"
        tip, x_min = float(geo.tip_thickness[i]), float(geo.min_profile_shift_no_undercut[i])
        # x_min rises one for one with the addendum coefficient: blame the addendum when
        # the profile shift would do with the standard h_a* = 1
        long_addendum = wheel.addendum_coefficient > 1.0 and (
            wheel.profile_shift >= x_min - (wheel.addendum_coefficient - 1.0) - 1e-12)
        blamed = "addendum_coefficient" if long_addendum else "profile_shift"
        typed = _typed_value(config, f"{key}.{blamed}", getattr(wheel, blamed))
        if wheel.profile_shift < x_min - 1e-12:
            raise ConfigError(
                f"profile_shift must be >= {x_min:.4g} to avoid undercut with {wheel.teeth} teeth"
                f" and addendum_coefficient {wheel.addendum_coefficient:g}, got "
                f"{wheel.profile_shift:g}: " + (
                    f"addendum_coefficient = {typed} is long (standard 1): lower it"
                    if long_addendum else "raise the profile shift or the number of teeth"),
                source=config.source, key=f"{key}.{blamed}", value=typed)
        if tip <= 0:
            raise ConfigError(
                f"the {name} tooth is pointed: transverse tip thickness {tip * 1e3:.4g} mm <= 0 "
                f"with profile_shift {wheel.profile_shift:g} and addendum_coefficient "
                f"{wheel.addendum_coefficient:g}; lower either, or set gear.tip_shortening = true",
                source=config.source, key=f"{key}.{blamed}", value=typed)
        _check_shaft_radius(config, name, wheel, (config.rotor1, config.rotor2)[i],
                            float(geo.root_radius[i]))
        if tip < 0.2 * g.normal_module:
            warnings.warn(
                f"{key}: transverse tip thickness {tip * 1e3:.3g} mm is below 0.2 m_n = "
                f"{0.2 * g.normal_module * 1e3:.3g} mm (in {config.source}): the tip may "
                "chip or harden through; consider less profile shift", ConfigWarning,
                stacklevel=3)


def _check_shaft_radius(config: Config, name: str, wheel: s.GearWheelConfig,
                        rotor: s.RotorConfig, root_radius: float) -> None:
    """Refuse a shaft under the gear that is wider than the gear's root circle."""
    if wheel.shaft_radius is not None:
        radius, key = wheel.shaft_radius, f"gear.{name}.shaft_radius"
        typed = describe_value(_typed_value(config, key, radius))
        what = f"shaft_radius = {typed}"
    else:  # as system.model: the largest section diameter next to the gear node
        diameters = [sec.diameter for sec in rotor.sections for _ in range(sec.elements)]
        node = rotor.gear_node
        radius = 0.5 * max(diameters[j] for j in (node - 2, node - 1)
                           if 0 <= j < len(diameters))
        rotor_name = "rotor1" if rotor is config.rotor1 else "rotor2"
        key = f"{rotor_name}.sections"
        what = (f"the shaft at the {name} ({rotor_name} node {node}) has radius "
                f"{radius * 1e3:.4g} mm")
    if radius < root_radius:
        return
    raise ConfigError(f"{what}, not below the {name}'s root radius {root_radius * 1e3:.4g} mm: "
                      f"the gear body would have no material; give a smaller shaft (or "
                      f"gear.{name}.shaft_radius) or a larger gear", source=config.source,
                      key=key, value=_typed_value(config, key, radius))


def _check_contact_line_slots(config: Config, geo) -> None:
    """Refuse a face so wide for its helix that the contact-line tables cannot be held."""
    from gearrotor.geometry.contact_lines import default_line_count

    g = config.gear
    slots = default_line_count(path_length=geo.line_of_action_length, face_width=g.face_width,
                               base_helix_angle=geo.base_helix_angle,
                               base_pitch=geo.transverse_base_pitch)
    if slots <= MAX_CONTACT_LINE_SLOTS:
        return
    samples = config.solver.mesh_phase_samples
    size = 2 * samples * slots * 8  # one (2 samples, slots) float64 array of the tables
    typed = _typed_value(config, "gear.face_width", g.face_width)
    raise ConfigError(
        f"face_width = {describe_value(typed)} gives an overlap ratio of "
        f"{float(geo.overlap_ratio):.4g} and {slots} contact-line slots: each array of the "
        f"contact-line tables would need {size / 2**20:.4g} MiB ({2 * samples} samples x "
        f"{slots} slots), about ten of them; at most {MAX_CONTACT_LINE_SLOTS} slots are "
        "accepted (5 for the example): check the units of face_width and normal_module",
        source=config.source,
        key="gear.face_width", value=typed)


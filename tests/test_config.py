"""The configuration layer: reading, validation messages, overrides, TOML output."""

import math
import re
import tomllib
import warnings
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gearrotor.io.config import (
    ConfigError,
    ConfigWarning,
    config_from_dict,
    config_to_toml_text,
    load_config,
    override,
)
from gearrotor.io.schema import Config, SpeedRange

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "caes_expander.toml"
# The example's [rotor1]/[rotor2] sections and bearings are placeholders until the
# rotor geometry is calibrated (MODEL.md section 16); set this to False then.
EXAMPLE_ROTORS_ARE_PLACEHOLDERS = False

RPM = 2 * math.pi / 60


def _bearing(node):
    return {"node": node, "kxx": "1.80e8 N/m", "kyy": "1.74e8 N/m",
            "cxx": "2.38e5 N s/m", "cyy": "2.34e5 N s/m"}


def valid_data():
    """A complete plausible two-rotor system: 13 + 14 = 27 nodes."""
    wheel_disk = {"mass": "15 kg", "polar_inertia": "0.23 kg m^2",
                  "diametral_inertia": "0.12 kg m^2"}
    return {
        "system": {"name": "test pair"},
        "material": {"youngs_modulus": "206 GPa", "poisson_ratio": 0.3, "density": "7850 kg/m^3"},
        "rotor1": {  # 2 + 3 + 2 + 3 + 2 = 12 elements, 13 nodes
            "sections": [
                {"length": "150 mm", "diameter": "100 mm", "elements": 2},
                {"length": "150 mm", "diameter": "110 mm", "elements": 3},
                {"length": "100 mm", "diameter": "120 mm", "elements": 2},
                {"length": "150 mm", "diameter": "110 mm", "inner_diameter": "20 mm",
                 "elements": 3},
                {"length": "150 mm", "diameter": "100 mm", "elements": 2},
            ],
            "gear_node": 7,
            "disks": [{"node": 1, **wheel_disk}, {"node": 13, **wheel_disk}],
            "bearings": [_bearing(3), _bearing(11)],
            "eccentricity": "1e-5 m",
        },
        "rotor2": {  # 1 + 5 + 5 + 1 + 1 = 13 elements, 14 nodes
            "sections": [
                {"length": "100 mm", "diameter": "200 mm"},
                {"length": "250 mm", "diameter": "220 mm", "elements": 5},
                {"length": "250 mm", "diameter": "220 mm", "elements": 5},
                {"length": "100 mm", "diameter": "200 mm"},
                {"length": "100 mm", "diameter": "180 mm"},
            ],
            "gear_node": 7,
            "bearings": [_bearing(2), _bearing(13)],
            "eccentricity": "1e-5 m",
            "drive": {"node": 14, "torsional_stiffness": "1e6 N m/rad"},
        },
        "gear": {
            "normal_module": "4.5 mm", "normal_pressure_angle": "20 deg",
            "helix_angle": "13 deg", "face_width": "0.13 m", "backlash": "3e-5 m",
            "pinion": {"teeth": 29, "profile_shift": 1.0, "roughness_rq": "1.7 um"},
            "wheel": {"teeth": 129, "profile_shift": 1.0, "roughness_rq": "1.7 um"},
        },
        "lubricant": {"viscosity": "30 cP", "pressure_viscosity_coefficient": "2.2e-8 m^2/N"},
        "thermal": {"gear_bulk_temperature": "40 degC", "shaft_temperature": "35 degC"},
        "operating": {"speed": "5000 rpm", "torque": "5000 N m"},
        "solver": {"steps_per_mesh_period": 64},
    }


@pytest.fixture
def config():
    return config_from_dict(valid_data(), source="test.toml")


def _set(data, path, value):
    """Set (or delete, for value DELETE) a key path like 'rotor1.bearings[0].kxx'."""
    parts = [int(p) if p.isdigit() else p for p in re.split(r"\.|\[|\]\.?", path) if p]
    node = data
    for part in parts[:-1]:
        node = node[part] if isinstance(part, int) else node.setdefault(part, {})
    if value is DELETE:
        del node[parts[-1]]
    else:
        node[parts[-1]] = value


DELETE = object()


# ------------------------------------------------------------------ valid input
def test_valid_config_values_are_si(config):
    assert isinstance(config, Config)
    assert config.rotor1.n_nodes == 13 and config.rotor2.n_nodes == 14 and config.n_nodes == 27
    assert config.gear.normal_module == 4.5e-3
    assert config.gear.helix_angle == pytest.approx(math.radians(13), rel=1e-12)
    assert config.gear.half_backlash == 1.5e-5  # "total" backlash = 2 b_n
    assert config.lubricant.viscosity == 0.03
    assert config.operating.speed == pytest.approx(5000 * RPM, rel=1e-12)
    assert config.thermal.gear_bulk_temperature == pytest.approx(313.15, rel=1e-12)
    assert config.rotor1.bearings[1].kyy == 1.74e8
    assert config.rotor1.disks[1].node == 13
    assert config.rotor1.eccentricity == 1e-5
    assert config.rotor2.drive.torsional_stiffness == 1e6
    assert config.rotor1.node_positions()[-1] == pytest.approx(0.7, rel=1e-12)
    assert config.global_node(2, 7) == 20
    assert config.common_period_revolutions == 129


def test_defaults_of_optional_keys(config):
    assert config.gear.hand == "right" and config.gear.stiffness_model == "iso"
    assert config.gear.stiffness_harmonics == "contact_lines"
    assert config.gear.damping_ratio == 0.07 and config.gear.tip_shortening is False
    assert config.gear.pinion.dedendum_coefficient == 1.25 and config.gear.pinion.mass is None
    assert config.tribology.friction_model == "lubrication"
    assert config.tribology.boundary_friction == 0.1
    assert config.thermal.reference_temperature == pytest.approx(293.15)
    assert config.solver.newmark_gamma == 0.5 and config.solver.newmark_beta == 0.25
    assert config.rotor1.material is None
    w = config.operating.speed
    assert config.analysis.campbell_speeds == SpeedRange(0.0, 4 * w, 41)
    assert config.analysis.bode_nodes == (3, 11)  # bearings of rotor 1
    assert config.analysis.response_node == 7
    assert config.analysis.rated_torque == 5000.0


def test_options_tables_and_per_node_values():
    data = valid_data()
    data["rotor1"]["eccentricity"] = ["2e-5 m"] + [0.0] * 12
    data["rotor1"]["material"] = {"density": "7800 kg/m^3"}
    data["rotor1"]["proportional_damping"] = {"mass": "0.5 1/s", "stiffness": "1e-6 s"}
    data["gear"]["stiffness_harmonics"] = [["3.8e7 N/m", -1.2e7]]
    data["tribology"] = {"friction_model": "constant", "coupling": "fixed_point"}
    data["analysis"] = {"sweep_speeds": {"start": "500 rpm", "stop": "20000 rpm", "count": 40},
                        "bode_nodes": [3, 16]}
    c = config_from_dict(data)
    assert c.rotor1.eccentricity_per_node()[0] == 2e-5 and len(c.rotor1.eccentricity) == 13
    assert c.rotor1.material.density == 7800.0
    assert c.rotor1.material.youngs_modulus == 206e9  # from [material]
    assert c.rotor1.proportional_damping.stiffness == 1e-6
    assert c.gear.stiffness_harmonics == ((3.8e7, -1.2e7),)
    assert c.analysis.sweep_speeds.values()[0] == pytest.approx(500 * RPM)
    assert c.analysis.bode_nodes == (3, 16)


def test_round_trip_load_raw_text_override(tmp_path):
    path = tmp_path / "pair.toml"
    path.write_text(config_to_toml_text(valid_data()))
    loaded = load_config(path)
    assert loaded.raw == valid_data()
    assert loaded.source == str(path)
    assert tomllib.loads(config_to_toml_text(loaded)) == loaded.raw

    changed = override(loaded, {"operating.speed": "6000 rpm", "lubricant.viscosity": 0.06,
                                "rotor1.bearings[0].kxx": "2e8 N/m",
                                "tribology.constant_friction": 0.05})
    assert changed.operating.speed == pytest.approx(6000 * RPM, rel=1e-12)
    assert changed.lubricant.viscosity == 0.06
    assert changed.rotor1.bearings[0].kxx == 2e8
    assert changed.tribology.constant_friction == 0.05
    assert changed.raw["operating"]["speed"] == "6000 rpm"
    assert changed.source == loaded.source
    assert loaded.operating.speed == pytest.approx(5000 * RPM)  # the original is untouched
    assert changed.gear == loaded.gear and changed != loaded
    assert override(loaded, {"rotor1.bearings.1.cxx": 1e5}).rotor1.bearings[1].cxx == 1e5


@pytest.mark.parametrize(
    ("path", "fragments"),
    [
        ("operating.sped", ["unknown key 'operating.sped'", "did you mean 'speed'"]),
        ("lubricnt.viscosity", ["unknown key 'lubricnt'", "did you mean 'lubricant'"]),
        ("rotor1.bearings[5].kxx", ["rotor1.bearings has 2 entries", "0..1", "5"]),
        ("operating.speed.value", ["operating.speed is a value, not a table"]),
    ],
)
def test_override_rejects_unknown_paths(config, path, fragments):
    with pytest.raises(ConfigError) as info:
        override(config, {path: 1.0})
    for fragment in fragments:
        assert fragment in str(info.value)


def test_override_revalidates(config):
    with pytest.raises(ConfigError, match=r'got "-30 cP".*\(lubricant.viscosity in override of '
                                          r"test.toml\)"):
        override(config, {"lubricant.viscosity": "-30 cP"})


def test_error_attributes():
    data = valid_data()
    data["gear"]["face_width"] = -0.13
    with pytest.raises(ConfigError) as info:
        config_from_dict(data, source="caes.toml")
    err = info.value
    assert str(err) == "face_width must be > 0 m, got -0.13 (gear.face_width in caes.toml)"
    assert (err.source, err.key, err.value) == ("caes.toml", "gear.face_width", -0.13)


# ------------------------------------------------------------------ bad input
BAD = [
    # path, value (DELETE removes the key), fragments the message must contain
    ("gear.helix_angel", "13 deg", ["unknown key 'gear.helix_angel'",
                                    "did you mean 'helix_angle'"]),
    ("operatng", {}, ["unknown key 'operatng'", "did you mean 'operating'"]),
    ("rotor1.bearings[0].kxxx", 1.0, ["rotor1.bearings[0].kxxx", "did you mean 'kxx'",
                                      # the node, then the film's coefficients
                                      "[rotor1.bearings[0]] are: node, kxx, kyy, cxx, cyy, "
                                      "kxy, kyx, cxy, cyx ("]),
    ("lubricant.viscosity", "30 mm", ["lubricant.viscosity", '"30 mm"', "viscosity", '"30 cP"']),
    ("operating.speed", "100 Hz", ["operating.speed", '"100 Hz"', "rev/s"]),
    ("operating.torque", DELETE, ["missing required key 'operating.torque'", '"5000 N m"']),
    ("gear.pinion.teeth", DELETE, ["missing required key 'gear.pinion.teeth'", "integer >= 3"]),
    ("gear", DELETE, ["missing required table [gear]", "normal_module, normal_pressure_angle"]),
    ("gear.face_width", "-130 mm", ["gear.face_width", '"-130 mm"', "> 0 m"]),
    ("gear.normal_module", 0, ["gear.normal_module", "got 0", "> 0 m"]),
    ("lubricant.viscosity", 0.0, ["lubricant.viscosity", "got 0.0", "> 0 Pa s"]),
    ("rotor1.disks[0].mass", "0 kg", ["rotor1.disks[0].mass", '"0 kg"', "> 0 kg"]),
    ("rotor1.sections[0].diameter", "-100 mm", ["rotor1.sections[0].diameter", '"-100 mm"',
                                                "> 0 m"]),
    ("rotor1.sections[3].inner_diameter", "110 mm", ["rotor1.sections[3].inner_diameter",
                                                     '"110 mm"', "< diameter = 0.11 m"]),
    ("rotor1.sections[0].elements", 2.5, ["rotor1.sections[0].elements", "2.5", "integer >= 1"]),
    ("rotor2.sections[1].elements", 0, ["rotor2.sections[1].elements", "got 0", "integer >= 1"]),
    ("rotor2.sections", [], ["rotor2.sections", "got []", "at least one shaft section"]),
    ("rotor1.bearings[1].node", 14, ["rotor1.bearings[1].node", "got 14", "1..13"]),
    ("rotor1.disks[0].node", 0, ["rotor1.disks[0].node", "got 0", "1..13"]),
    ("rotor2.gear_node", 15, ["rotor2.gear_node", "got 15", "1..14"]),
    ("rotor2.drive.node", 20, ["rotor2.drive.node", "got 20", "1..14"]),
    ("rotor1.bearings[1].node", 3, ["rotor1.bearings[1].node", "node 3 already has a bearing",
                                    "rotor1.bearings[0]"]),
    ("rotor1.bearings[0].kxx", "-1.8e8 N/m", ["rotor1.bearings[0].kxx", '"-1.8e8 N/m"',
                                              ">= 0 N/m"]),
    ("rotor2.bearings[1].cyy", -5.0, ["rotor2.bearings[1].cyy", "-5.0", ">= 0 N s/m"]),
    ("rotor1.eccentricity", [1e-5, 1e-5], ["rotor1.eccentricity", "2 values", "13 nodes"]),
    ("rotor1.disks[0].polar_inertia", "0.3 kg m^2", ["rotor1.disks[0].polar_inertia",
                                                     '"0.3 kg m^2"', "<= 2 x diametral"]),
    ("gear.damping_ratio", 1.0, ["gear.damping_ratio", "got 1.0", "in [0, 1)"]),
    ("tribology.boundary_friction", 1.3, ["tribology.boundary_friction", "1.3", "in [0, 1]",
                                          "a friction coefficient above 1"]),
    ("tribology.constant_friction", -0.1, ["tribology.constant_friction", "-0.1", "in [0, 1]"]),
    ("tribology.blok_coefficient", 0, ["tribology.blok_coefficient", "got 0", "> 0"]),
    ("gear.pinion.roughness_rq", "0 um", ["gear.pinion.roughness_rq", '"0 um"', "> 0 m",
                                          '"lubrication"']),
    ("gear.helix_angle", "45 deg", ["gear.helix_angle", '"45 deg"', "in [0, 45) deg"]),
    ("gear.helix_angle", "-5 deg", ["gear.helix_angle", '"-5 deg"', "in [0, 45) deg"]),
    ("gear.normal_pressure_angle", "0 deg", ["gear.normal_pressure_angle", '"0 deg"',
                                             "in (0, 45) deg"]),
    ("gear.hand", "up", ["gear.hand", '"up"', '"right", "left"']),
    ("tribology.coupling", "fixed-point", ["tribology.coupling", '"fixed-point"',
                                           '"lagged", "fixed_point"',
                                           'did you mean "fixed_point"']),
    ("gear.mesh_damping", 1, ["gear.mesh_damping", "got 1", '"contact_only", "always"']),
    ("gear.tip_shortening", "yes", ["gear.tip_shortening", '"yes"', "true or false"]),
    ("gear.stiffness_harmonics", [[1e7]], ["gear.stiffness_harmonics", "[[10000000.0]]",
                                           "[k_cos, k_sin] pairs"]),
    ("solver.newmark_gamma", 0.4, ["solver.newmark_gamma", "0.4", ">= 0.5", "unstable"]),
    ("solver.steps_per_mesh_period", 4, ["solver.steps_per_mesh_period", "got 4", ">= 8"]),
    ("thermal.gear_bulk_temperature", "-5 K", ["thermal.gear_bulk_temperature", '"-5 K"',
                                               "> 0 K"]),
    ("thermal.shaft_temperature", "-300 degC", ["thermal.shaft_temperature", '"-300 degC"',
                                                "-26.85 K", "> 0 K"]),
    ("material.poisson_ratio", 0.6, ["material.poisson_ratio", "0.6", "in (-1, 0.5)"]),
    ("operating.speed", "-100 rpm", ["operating.speed", '"-100 rpm"', "> 0 rad/s"]),
    ("analysis", {"bode_nodes": [28]}, ["analysis.bode_nodes", "28",
                                        "1..27 (rotor1: 1..13, rotor2: 14..27)"]),
    ("analysis", {"sweep_speeds": ["0 rpm", "9000 rpm", 10]},
     ["analysis.sweep_speeds", "start must be > 0 rad/s", '"0 rpm"']),
]


@pytest.mark.parametrize(("path", "value", "fragments"), BAD, ids=[f"{p}={v!r}"[:60]
                                                                    for p, v, _ in BAD])
def test_bad_input_is_rejected_with_key_value_and_allowed(path, value, fragments):
    data = valid_data()
    _set(data, path, value)
    with pytest.raises(ConfigError) as info:
        config_from_dict(data, source="caes.toml")
    message = str(info.value)
    assert "in caes.toml)" in message
    for fragment in fragments:
        assert fragment in message, message


def test_unknown_key_suggests_and_lists_allowed_keys():
    data = valid_data()
    data["gear"]["helix_angel"] = data["gear"].pop("helix_angle")
    with pytest.raises(ConfigError) as info:
        config_from_dict(data, source="caes.toml")
    message = str(info.value)
    assert message.startswith("unknown key 'gear.helix_angel' — did you mean 'helix_angle'?")
    assert "face_width" in message  # the allowed keys are listed
    assert info.value.key == "gear.helix_angel"


# ------------------------------------------------------------------ gear geometry
GEOMETRY_BAD = [
    ({"pinion": {"teeth": 12, "profile_shift": -0.5}},
     ["gear.pinion.profile_shift", "undercut", "12 teeth", "got -0.5"]),
    ({"pinion": {"teeth": 12, "profile_shift": 1.5}, "tip_shortening": False},
     ["gear.pinion.profile_shift", "pointed", "tip thickness"]),
    ({"pinion": {"teeth": 29, "addendum_coefficient": 0.3, "profile_shift": 0.0},
      "wheel": {"teeth": 129, "addendum_coefficient": 0.3, "profile_shift": 0.0}},
     ["(gear in caes.toml)", "transverse contact ratio must be >= 1"]),
]


@pytest.mark.parametrize(("changes", "fragments"), GEOMETRY_BAD)
def test_impossible_gear_geometry_is_rejected(changes, fragments):
    data = valid_data()
    for key, value in changes.items():
        if isinstance(value, dict):
            data["gear"][key] = {**data["gear"][key], **value}
        else:
            data["gear"][key] = value
    with pytest.raises(ConfigError) as info:
        config_from_dict(data, source="caes.toml")
    for fragment in fragments:
        assert fragment in str(info.value), str(info.value)


def test_thin_tooth_tip_warns():
    data = valid_data()
    # tip 0.17 m_n; a shaft under the 25 mm root radius (the 120 mm shaft would not fit)
    data["gear"]["pinion"] = {"teeth": 12, "profile_shift": 0.7, "shaft_radius": "10 mm"}
    with pytest.warns(ConfigWarning, match="gear.pinion: transverse tip thickness"):
        config_from_dict(data)


def test_newmark_below_optimal_beta_warns():
    data = valid_data()
    data["solver"] = {"newmark_gamma": 0.5, "newmark_beta": 0.1}
    with pytest.warns(ConfigWarning, match="conditionally stable"):
        c = config_from_dict(data)
    assert c.solver.newmark_beta == 0.1


def test_newmark_beta_zero_is_refused():
    """beta = 0 passed with a warning and then crashed `simulate` (the engine needs beta > 0)."""
    data = valid_data()
    data["solver"] = {"newmark_gamma": 0.5, "newmark_beta": 0}
    with pytest.raises(ConfigError, match=r"newmark_beta must be > 0, got 0.*solver.newmark_beta"):
        config_from_dict(data)


def test_valid_config_gives_no_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        config_from_dict(valid_data())


# ------------------------------------------------------------------ files
def test_toml_syntax_error_names_the_file(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("[gear\nface_width = 1\n")
    with pytest.raises(ConfigError, match=r"not valid TOML.*broken\.toml"):
        load_config(path)


def test_example_keys_and_units_parse():
    """Every key of the example except the placeholder rotor geometry is valid."""
    data = tomllib.loads(EXAMPLE.read_text())
    if EXAMPLE_ROTORS_ARE_PLACEHOLDERS:
        fixture = valid_data()
        for rotor in ("rotor1", "rotor2"):
            data[rotor] = {**data[rotor], **{k: fixture[rotor][k] for k in
                                             ("sections", "gear_node", "bearings")}}
    c = config_from_dict(data, source=str(EXAMPLE))
    assert c.lubricant.viscosity == 0.03
    assert c.operating.speed == pytest.approx(5000 * RPM)
    assert c.gear.pinion.teeth == 29 and c.gear.wheel.teeth == 129
    assert c.thermal.reference_temperature == pytest.approx(293.15)
    assert c.tribology.thermal_deformation is True


@pytest.mark.skipif(EXAMPLE_ROTORS_ARE_PLACEHOLDERS,
                    reason="examples/caes_expander.toml: [rotor1]/[rotor2] sections and bearings "
                           "are placeholders until the rotor geometry is calibrated")
def test_example_loads():
    c = load_config(EXAMPLE)
    assert c.n_nodes == 27
    assert len(c.rotor1.bearings) == len(c.rotor2.bearings) == 2


# ------------------------------------------------------------------ TOML writer
_keys = st.from_regex(r"[a-z_][a-z0-9_]{0,8}", fullmatch=True) | st.text(min_size=1, max_size=6)
_scalars = (st.booleans() | st.integers(-10**12, 10**12) | st.text(max_size=12)
            | st.floats(allow_nan=False))
_values = st.recursive(_scalars, lambda inner: st.lists(inner, max_size=3)
                       | st.dictionaries(_keys, inner, max_size=3), max_leaves=8)


@settings(max_examples=60, deadline=None)
@given(st.dictionaries(_keys, st.dictionaries(_keys, _values, max_size=4), max_size=4))
def test_toml_text_round_trips(data):
    assert tomllib.loads(config_to_toml_text(data)) == data


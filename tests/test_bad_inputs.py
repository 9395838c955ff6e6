"""Bad input never ends in a traceback, and nothing is written before the input is checked.

Every case below is one bad input to a command or a configuration key.  Each is
run in-process (click's CliRunner) with ``-o`` pointing to a path that does not
exist yet, and must give: exit code 2, no traceback, one ``error:`` line that
names the option or key and quotes the value as typed (the fragments listed),
and no ``-o`` path afterwards.  The inputs are refused before any heavy work,
which is what keeps this file fast: a case that reached an analysis would
show up as a slow test and then fail its assertions.

The cases include every input listed in the issue (non-UTF-8 file, ``--speed
nan``/``inf`` for modes, ``modes -n 0``, ``campbell --modes -1``/``0``, unwritable
or misplaced ``-o``, huge grids and face widths, a 1e-30 cP oil, a step count of 5,
``newmark_beta = 0``, a BOM, a duplicated key, an addendum coefficient of 4, the
``1:2`` bifurcation grid of `run`).
"""

from __future__ import annotations

import copy
import json
import os
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from click.testing import CliRunner

from gearrotor.cli import main
from gearrotor.io.config import config_to_toml_text

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "caes_expander.toml"
E = "{example}"
OUT = "{out}"
SPEEDS = "100:2000:3"


@dataclass(frozen=True)
class Case:
    """A bad input: the arguments (``{example}``, ``{config}``, ``{out}``, ``{file}``,
    ``{dir}`` substituted), the fragments the message must hold, and the changes to the
    example configuration (``{config}``) or the raw bytes of the file (``raw``)."""

    id: str
    args: tuple[str, ...]
    fragments: tuple[str, ...]
    changes: dict = field(default_factory=dict)
    raw: bytes | None = None


def cli(id_, *args, expect):
    return Case(id_, tuple(args), tuple(expect))


def key(path, value, *expect, command=("modes", "{config}", "-o", OUT)):
    """A bad configuration value: ``path`` (dots, [i] indices) set to ``value``."""
    return Case(f"config:{path}={value!r}", tuple(command), tuple(expect),
                changes={path: value})


def sweep(command, *args, expect):
    return Case(f"{command}:{' '.join(args)}", (command, E, *args, "-o", OUT), tuple(expect))


CASES = [
    # ---------------------------------------------------------------- modes
    cli("modes speed nan", "modes", E, "--speed", "nan", "-o", OUT,
        expect=("--speed", "'nan'")),
    cli("modes speed inf", "modes", E, "--speed", "inf", "-o", OUT,
        expect=("--speed", "'inf'")),
    cli("modes speed -inf", "modes", E, "--speed", "-inf", "-o", OUT,
        expect=("--speed", "'-inf'")),
    cli("modes speed negative", "modes", E, "--speed", "-5", "-o", OUT,
        expect=("--speed", "'-5'", ">= 0 rpm")),
    cli("modes speed text", "modes", E, "--speed", "fast", "-o", OUT,
        expect=("--speed", "'fast'")),
    cli("modes -n 0", "modes", E, "-n", "0", "-o", OUT, expect=("--count", "'0'", ">= 1")),
    cli("modes -n -3", "modes", E, "-n", "-3", "-o", OUT, expect=("--count", "'-3'")),
    cli("modes -n 2.5", "modes", E, "-n", "2.5", "-o", OUT,
        expect=("--count", "'2.5'", "whole number")),
    cli("modes -n huge", "modes", E, "-n", "100000", "-o", OUT,
        expect=("--count", "'100000'", "<= 10000")),
    cli("modes unknown option", "modes", E, "--sped", "5000", "-o", OUT,
        expect=("--sped",)),
    cli("modes -o is a file", "modes", E, "-o", "{file}", expect=("-o", "{file}", "is a file")),
    cli("modes -o under a file", "modes", E, "-o", "{file}/sub",
        expect=("-o", "{file}/sub", "is a file, not a directory")),
    cli("modes missing config", "modes", "{dir}/missing.toml", "-o", OUT,
        expect=("CONFIG", "missing.toml")),
    cli("check config is a directory", "check", "{dir}", expect=("CONFIG", "is a directory")),
    cli("check -o is a file", "check", E, "-o", "{file}",
        expect=("-o", "{file}", "is a file")),
    cli("unknown command", "modez", E, expect=("No such command", "modez")),
    # ---------------------------------------------------------------- campbell
    cli("campbell --modes -1", "campbell", E, "--modes", "-1", "-o", OUT,
        expect=("--modes", "'-1'")),
    cli("campbell --modes 0", "campbell", E, "--modes", "0", "-o", OUT,
        expect=("--modes", "'0'", ">= 1")),
    cli("campbell 1e8 speeds", "campbell", E, "--speeds", "0:25000:100000000", "-o", OUT,
        expect=("--speeds", "'0:25000:100000000'", "GiB", "days", "2..10000")),
    cli("campbell 20000 speeds", "campbell", E, "--speeds", "0:25000:20000", "-o", OUT,
        expect=("--speeds", "'0:25000:20000'", "ms per speed")),
    cli("campbell nan start", "campbell", E, "--speeds", "nan:20000:5", "-o", OUT,
        expect=("--speeds", "'nan:20000:5'", "START:STOP:N")),
    cli("campbell inf stop", "campbell", E, "--speeds", "0:inf:5", "-o", OUT,
        expect=("--speeds", "'0:inf:5'")),
    cli("campbell two parts", "campbell", E, "--speeds", "0:20000", "-o", OUT,
        expect=("--speeds", "'0:20000'")),
    cli("campbell stop below start", "campbell", E, "--speeds", "5000:1000:10", "-o", OUT,
        expect=("--speeds", "'5000:1000:10'", "START < STOP")),
    cli("campbell negative start", "campbell", E, "--speeds", "-100:1000:10", "-o", OUT,
        expect=("--speeds", "'-100:1000:10'", "0 <= START")),
    cli("campbell one speed", "campbell", E, "--speeds", "0:1000:1", "-o", OUT,
        expect=("--speeds", "'0:1000:1'", "N a whole number in 2..")),
    cli("campbell fractional count", "campbell", E, "--speeds", "0:1000:2.5", "-o", OUT,
        expect=("--speeds", "'0:1000:2.5'")),
    cli("campbell letters", "campbell", E, "--speeds", "a:b:c", "-o", OUT,
        expect=("--speeds", "'a:b:c'")),
    # ---------------------------------------------------------------- bode
    cli("bode 1e8 speeds", "bode", E, "--speeds", "0:25000:100000000", "-o", OUT,
        expect=("--speeds", "'0:25000:100000000'", "GiB")),
    cli("bode equal ends", "bode", E, "--speeds", "1000:1000:5", "-o", OUT,
        expect=("--speeds", "'1000:1000:5'")),
    cli("bode node 0", "bode", E, "--node", "0", "-o", OUT, expect=("--node", "'0'")),
    cli("bode node 99", "bode", E, "--node", "99", "-o", OUT,
        expect=("--node", "99", "1..27")),
    cli("bode node text", "bode", E, "--node", "x", "-o", OUT, expect=("--node", "'x'")),
    # ---------------------------------------------------------------- mesh
    cli("mesh viscosity -30 cP", "mesh", E, "--viscosity", "-30", "-o", OUT,
        expect=("--viscosity", "'-30'", "cP")),
    cli("mesh viscosity 1e-30 cP", "mesh", E, "--viscosity", "1e-30", "-o", OUT,
        expect=("--viscosity", "'1e-30'", "0.001 cP")),
    cli("mesh viscosity nan", "mesh", E, "--viscosity", "nan", "-o", OUT,
        expect=("--viscosity", "'nan'")),
    cli("mesh torque 0", "mesh", E, "--torque", "0", "-o", OUT,
        expect=("--torque", "'0'", "> 0 N m")),
    cli("mesh torque -5", "mesh", E, "--torque", "-5", "-o", OUT, expect=("--torque", "'-5'")),
    cli("mesh torque inf", "mesh", E, "--torque", "inf", "-o", OUT,
        expect=("--torque", "'inf'")),
    cli("mesh speed 0", "mesh", E, "--speed", "0", "-o", OUT,
        expect=("--speed", "'0'", "> 0 rpm")),
    cli("mesh speed nan", "mesh", E, "--speed", "nan", "-o", OUT, expect=("--speed", "'nan'")),
    cli("mesh periods 0", "mesh", E, "--periods", "0", "-o", OUT,
        expect=("--periods", "'0'")),
    cli("mesh periods 5000", "mesh", E, "--periods", "5000", "-o", OUT,
        expect=("--periods", "'5000'", "<= 1000")),
    # ---------------------------------------------------------------- simulate
    cli("simulate periods 0", "simulate", E, "--periods", "0", "-o", OUT,
        expect=("--periods", "'0'")),
    cli("simulate record > periods", "simulate", E, "--periods", "10", "--record", "20",
        "-o", OUT, expect=("--record", "20", "--periods 10")),
    cli("simulate 5 steps per period", "simulate", E, "--steps-per-period", "5",
        "-o", OUT, expect=("--steps-per-period", "'5'", ">= 8")),
    cli("simulate 1e9 periods", "simulate", E, "--periods", "1000000000",
        "-o", OUT, expect=("--periods", "1000000000", "steps/s",
                           "; at most 2e+09 steps are accepted: give fewer --periods")),
    cli("simulate 4e5 recorded periods", "simulate", E, "--periods", "400000", "--record",
        "400000", "-o", OUT, expect=("--record", "400000", "GiB",
                                     "; at most 5e+06 recorded steps are accepted: give")),
    cli("simulate torque 1e308", "simulate", E, "--torque", "1e308", "-o", OUT,
        expect=("--torque", "'1e308'", "<= 1e+50 N m")),
    cli("simulate speed 1e300", "simulate", E, "--speed", "1e300", "-o", OUT,
        expect=("--speed", "'1e300'", "rpm")),
    cli("simulate speed -1", "simulate", E, "--speed", "-1", "-o", OUT,
        expect=("--speed", "'-1'")),
    cli("simulate viscosity 0", "simulate", E, "--viscosity", "0", "-o", OUT,
        expect=("--viscosity", "'0'")),
    cli("simulate -o is a file", "simulate", E, "-o", "{file}",
        expect=("-o", "{file}", "is a file")),
    cli("simulate -o under a file", "simulate", E, "-o", "{file}/sim",
        expect=("-o", "{file}", "is a file")),
    # ---------------------------------------------------------------- run
    cli("run bifurcation 1:2", "run", E, "--bifurcation-speeds", "1:2", "-o", OUT,
        expect=("--bifurcation-speeds", "'1:2'")),
    cli("run bifurcation from 0", "run", E, "--bifurcation-speeds", "0:20000:3", "-o", OUT,
        expect=("--bifurcation-speeds", "'0:20000:3'", "0 < START")),
    cli("run bifurcation huge", "run", E, "--bifurcation-speeds", "1000:20000:1000000",
        "-o", OUT, expect=("--bifurcation-speeds", "'1000:20000:1000000'", "at most")),
    cli("run -o under a file", "run", E, "-o", "{file}/out",
        expect=("-o", "{file}/out", "is a file")),
    # ---------------------------------------------------------------- bifurcation
    sweep("bifurcation", "--speeds", "0:20000:3", expect=("--speeds", "'0:20000:3'")),
    sweep("bifurcation", "--speeds", SPEEDS, "--steps-per-period", "5",
          expect=("--steps-per-period", "'5'", ">= 8")),
    sweep("bifurcation", "--speeds", "100:20000:200000",
          expect=("speed grid", "200000", "at most 100000")),
    sweep("bifurcation", "--speeds", "100:20000:1000", "--transient", "100000000",
          expect=("speed grid", "1000", "core",
                  "; at most 30 days of computing are accepted: use fewer points")),
    sweep("bifurcation", "--speeds", SPEEDS, "--transient", "abc",
          expect=("--transient", "'abc'")),
    sweep("bifurcation", "--speeds", SPEEDS, "--record", "-5", expect=("--record", "'-5'")),
    sweep("bifurcation", "--speeds", SPEEDS, "--workers", "0", expect=("--workers", "'0'")),
    sweep("bifurcation", "--speeds", SPEEDS, "--timeout", "-1", expect=("--timeout", "'-1'")),
    sweep("bifurcation", "--speeds", SPEEDS, "--timeout", "nan",
          expect=("--timeout", "'nan'")),
    sweep("bifurcation", "--speeds", SPEEDS, "--serial", "--scheduler", "tcp://h:1",
          expect=("--serial", "--scheduler")),
    sweep("bifurcation", "--speeds", SPEEDS, "--torque", "0", expect=("--torque", "'0'")),
    sweep("bifurcation", "--speeds", SPEEDS, "--viscosity", "-1",
          expect=("--viscosity", "'-1'", "cP")),
    sweep("bifurcation", "--speeds", SPEEDS, "--section", "bogus",
          expect=("--section", "bogus")),
    sweep("bifurcation", "--speeds", SPEEDS, "--continuation", "sideways",
          expect=("--continuation", "sideways")),
    sweep("bifurcation", expect=("--speeds",)),
    cli("bifurcation without -o", "bifurcation", E, "--speeds", SPEEDS,
        expect=("--output",)),
    cli("bifurcation -o is a file", "bifurcation", E, "--speeds", SPEEDS, "-o", "{file}",
        expect=("-o", "{file}", "is a file")),
    cli("bifurcation -o under a file", "bifurcation", E, "--speeds", SPEEDS, "-o",
        "{file}/out", expect=("-o", "{file}/out")),
    # ---------------------------------------------------------------- sweep, plot
    sweep("sweep", "--param", "operating.speed=100:20000:3 rpm", "--steps-per-period", "4",
          expect=("--steps-per-period", "'4'")),
    sweep("sweep", "--param", "operating.speed=100:20000:3 rpm", "--workers", "-2",
          expect=("--workers", "'-2'")),
    sweep("sweep", expect=("--param",)),
    sweep("sweep", "--param", "operating.speed=100:2000:100000000 rpm",
          expect=("--param", "'operating.speed=100:2000:100000000 rpm'", "100000",
                  "; at most 100000 points of a sweep are accepted: use a coarser grid")),
    sweep("sweep", "--param", "operating.speed=1000:2000:300 rpm", "--param",
          "lubricant.viscosity=1:100:400 cP", expect=("sweep grid", "300 x 400", "120000")),
    cli("plot missing store", "plot", "{dir}/none.zarr", "-o", OUT,
        expect=("STORE", "none.zarr")),
    cli("plot not a store", "plot", "{dir}", "-o", OUT, expect=("cannot open the sweep store",)),
    # ---------------------------------------------------------------- compare-friction
    sweep("compare-friction", "--speeds", SPEEDS, "--friction", "1.5",
          expect=("--friction", "'1.5'", "<= 1")),
    sweep("compare-friction", "--speeds", SPEEDS, "--friction", "nan",
          expect=("--friction", "'nan'")),
    sweep("compare-friction", "--speeds", "0:2000:3", expect=("--speeds", "'0:2000:3'")),
    # ---------------------------------------------------------------- runup, runup-rates
    sweep("runup", "--from", "1000", "--to", "2000", "--rate", "nan",
          expect=("--rate", "'nan'")),
    sweep("runup", "--from", "-1000", "--to", "2000", "--rate", "500",
          expect=("--from", "'-1000'")),
    sweep("runup", "--from", "1000", "--to", "2000", "--rate", "500", "--node", "99",
          expect=("--node", "99")),
    sweep("runup-rates", "--rates", "100,x", "--from", "1000", "--to", "2000",
          expect=("--rates", "'100,x'")),
    sweep("runup-rates", "--rates", "100,-5", "--from", "1000", "--to", "2000",
          expect=("--rates",)),
    # ---------------------------------------------------------------- operating-map
    sweep("operating-map", "--speeds", SPEEDS, "--torques", "2500:1000:3",
          expect=("--torques", "'2500:1000:3'")),
    cli("operating-map -o under a file", "operating-map", E, "--speeds", SPEEDS, "-o",
        "{file}/map", expect=("-o", "{file}/map", "is a file, not a directory")),
    sweep("operating-map", "--speeds", SPEEDS, "--torques", "2500,x",
          expect=("--torques", "'2500,x'")),
    sweep("operating-map", "--speeds", SPEEDS, "--torques", "2500", "--viscosities", "-30",
          expect=("--viscosities", "'-30'")),
    # ---------------------------------------------------------------- reproduce
    sweep("reproduce", "--workers", "0", expect=("--workers", "'0'")),
    sweep("reproduce", "--diagram-speeds", "0:20000:5", expect=("--diagram-speeds",
                                                                "'0:20000:5'")),
    sweep("reproduce", "--validation-md", "{dir}/none.md",
          expect=("--validation-md", "none.md")),
    sweep("reproduce", "--only", "fig3", expect=("--only", "'fig3'")),
    sweep("reproduce", "--map-speeds", "6000:6000:1", expect=("--map-speeds", "'6000:6000:1'",
                                                              "sensitivity")),
    sweep("reproduce", "--only", ",", expect=("--only", "','")),
    sweep("reproduce", "--dpi", "10", expect=("--dpi", "10", ">= 50 and <= 600")),
    sweep("reproduce", "--dpi", "x", expect=("--dpi", "'x'")),
    # ---------------------------------------------------------------- critical maps
    sweep("critical-viscosity", "--speeds", SPEEDS, "--viscosity-range", "10",
          expect=("--viscosity-range", "'10'")),
    sweep("critical-viscosity", "--speeds", SPEEDS, "--viscosity-range", "100:10",
          expect=("--viscosity-range", "'100:10'")),
    sweep("critical-viscosity", "--speeds", SPEEDS, "--viscosity-range", "0:10",
          expect=("--viscosity-range", "'0:10'")),
    sweep("critical-viscosity", "--speeds", SPEEDS, "--viscosity-range", "nan:10",
          expect=("--viscosity-range", "'nan:10'")),
    sweep("critical-viscosity", "--speeds", SPEEDS, "--viscosity-range", "5:100",
          "--tolerance", "0", expect=("--tolerance", "'0'")),
    sweep("critical-viscosity", "--speeds", SPEEDS, "--viscosity-range", "5:100",
          "--tolerance", "2", expect=("--tolerance", "'2'")),
    sweep("critical-viscosity", "--speeds", "nan:1:3", "--viscosity-range", "5:100",
          expect=("--speeds", "'nan:1:3'")),
    sweep("critical-torque", "--speeds", SPEEDS, "--torque-range", "1:2:3",
          expect=("--torque-range", "'1:2:3'")),
    sweep("critical-torque", "--speeds", SPEEDS, "--torque-range", "1000:8000",
          "--rated-torque", "0", expect=("--rated-torque", "'0'")),
    sweep("critical-torque", "--speeds", SPEEDS, "--torque-range", "1000:8000",
          "--rated-torque", "-5", expect=("--rated-torque", "'-5'")),
    sweep("critical-torque", "--speeds", SPEEDS, expect=("--torque-range",)),
    sweep("critical-torque", "--speeds", SPEEDS, "--torque-range", "1e-300:1e300",
          expect=("--torque-range", "'1e-300:1e300'", "1e+50 N m")),
    sweep("critical-viscosity", "--speeds", SPEEDS, "--viscosity-range", "1e-30:10",
          expect=("--viscosity-range", "'1e-30:10'", "0.001 cP")),
    # ---------------------------------------------------------------- sensitivity
    sweep("sensitivity", "--speeds", SPEEDS, "--variations", "0,1.5",
          expect=("--variations", "'0,1.5'")),
    sweep("sensitivity", "--speeds", SPEEDS, "--variations", "a,b",
          expect=("--variations", "'a,b'")),
    sweep("sensitivity", "--speeds", SPEEDS, "--parameters", "viscosity,pressure",
          expect=("--parameters", "'viscosity,pressure'")),
    sweep("sensitivity", "--speeds", SPEEDS, "--parameters", "torque,torque",
          expect=("--parameters", "'torque,torque'")),
    sweep("sensitivity", "--speeds", "100:2000:1", expect=("--speeds", "'100:2000:1'")),
    # ---------------------------------------------------------------- configuration files
    Case("file not UTF-8", ("modes", "{config}", "-o", OUT), ("not UTF-8", "0xe9", "line 1"),
         raw="# caf\xe9\n".encode("latin-1")),
    Case("file with a BOM", ("modes", "{config}", "-o", OUT), ("byte-order mark",),
         raw=b"\xef\xbb\xbf" + EXAMPLE.read_bytes()),
    Case("file duplicated key", ("modes", "{config}", "-o", OUT),
         ("gear.face_width", "twice", 'face_width = "1 m"'),
         raw=EXAMPLE.read_bytes().replace(b'face_width = "0.13 m"',
                                          b'face_width = "0.13 m"\nface_width = "1 m"')),
    Case("file duplicated table", ("modes", "{config}", "-o", OUT),
         ("[lubricant]", "twice"),
         raw=EXAMPLE.read_bytes() + b'\n[lubricant]\nviscosity = "20 cP"\n'),
    Case("file syntax error", ("check", "{config}"), ("not valid TOML at line", "speed ="),
         raw=EXAMPLE.read_bytes().replace(b'speed = "5000 rpm"', b'speed = "5000 rpm')),
    Case("file empty", ("check", "{config}"), ("missing required table [rotor1]",), raw=b""),
    # ---------------------------------------------------------------- gear
    key("gear.face_width", "13 km", "gear.face_width", '"13 km"', "MiB", "slots"),
    key("gear.face_width", "-0.13 m", "gear.face_width", '"-0.13 m"', "> 0 m"),
    key("gear.face_width", "0.13 kg", "gear.face_width", '"0.13 kg"', "length"),
    key("gear.normal_module", 0, "gear.normal_module", "got 0"),
    key("gear.normal_pressure_angle", "50 deg", "gear.normal_pressure_angle", '"50 deg"'),
    key("gear.helix_angle", "-5 deg", "gear.helix_angle", '"-5 deg"'),
    key("gear.helix_angle", "13 Hz", "gear.helix_angle", '"13 Hz"'),
    key("gear.pinion.teeth", 2, "gear.pinion.teeth", "got 2", ">= 3"),
    key("gear.pinion.teeth", 29.5, "gear.pinion.teeth", "got 29.5"),
    key("gear.pinion.addendum_coefficient", 4, "gear.pinion.addendum_coefficient",
        "addendum_coefficient = 4"),
    key("gear.pinion.profile_shift", 5, "gear.pinion.profile_shift", "got 5"),
    key("gear.pinion.profile_shift", -1.0, "gear.pinion.profile_shift", "got -1",
        "undercut"),
    key("gear.hand", "middle", "gear.hand", '"middle"'),
    key("gear.backlash", "-1 um", "gear.backlash", '"-1 um"'),
    key("gear.backlash_definition", "full", "gear.backlash_definition", '"full"'),
    key("gear.stiffness_model", "isoo", "gear.stiffness_model", '"isoo"', 'did you mean "iso"'),
    key("gear.damping_ratio", 1.0, "gear.damping_ratio", "got 1.0"),
    key("gear.mesh_damping", 3, "gear.mesh_damping", "got 3"),
    key("gear.tip_shortening", "yes", "gear.tip_shortening", '"yes"'),
    key("gear.helix_angel", "13 deg", "gear.helix_angel", "did you mean 'helix_angle'"),
    key("gear.pinion.roughness_rq", 0, "gear.pinion.roughness_rq", "got 0"),
    key("gear.pinion.shaft_radius", "1 km", "gear.pinion.shaft_radius", '"1 km"',
        "root radius"),
    key("rotor1.sections[1].diameter", "300 mm", "rotor1.sections", "radius 150 mm",
        "root radius"),
    # ---------------------------------------------------------------- lubricant, tribology
    key("lubricant.viscosity", "1e-30 cP", "lubricant.viscosity", '"1e-30 cP"', ">= 0.001 cP"),
    key("lubricant.viscosity", "-30 cP", "lubricant.viscosity", '"-30 cP"'),
    key("lubricant.viscosity", "30 mm", "lubricant.viscosity", '"30 mm"'),
    key("lubricant.pressure_viscosity_coefficient", 0,
        "lubricant.pressure_viscosity_coefficient", "got 0"),
    key("tribology.boundary_friction", 1.5, "tribology.boundary_friction", "got 1.5"),
    key("tribology.friction_model", "dry", "tribology.friction_model", '"dry"'),
    key("tribology.coupling_max_iterations", 0, "tribology.coupling_max_iterations", "got 0"),
    key("tribology.blok_coefficient", 0, "tribology.blok_coefficient", "got 0"),
    # ---------------------------------------------------------------- operating
    key("operating.speed", "0 rpm", "operating.speed", '"0 rpm"'),
    key("operating.speed", "5000 Hz", "operating.speed", '"5000 Hz"', "angle unit"),
    key("operating.speed", "nan rpm", "operating.speed", '"nan rpm"'),
    key("operating.torque", "-5 N m", "operating.torque", '"-5 N m"'),
    key("operating.torque", "1e308 N m", "operating.torque", '"1e308 N m"', "<= 1e+50 N m"),
    key("operating.speed", "1e300 rpm", "operating.speed", '"1e300 rpm"', "<= 1e+07 rpm"),
    key("operating.torque", "5000 N", "operating.torque", '"5000 N"', "torque"),
    key("operating.torque_fluctuation", "-1 N m", "operating.torque_fluctuation", '"-1 N m"'),
    # ---------------------------------------------------------------- solver
    key("solver.newmark_beta", 0, "solver.newmark_beta", "got 0", "> 0",
        command=("simulate", "{config}", "-o", OUT)),
    key("solver.newmark_gamma", 0.4, "solver.newmark_gamma", "got 0.4"),
    key("solver.steps_per_mesh_period", 4, "solver.steps_per_mesh_period", "got 4"),
    key("solver.steps_per_mesh_period", 10_000_000, "solver.steps_per_mesh_period",
        "got 10000000", "memory or time"),
    key("solver.mesh_phase_samples", 1_000_000_000, "solver.mesh_phase_samples",
        "got 1000000000"),
    key("solver.contact_points_per_line", 1, "solver.contact_points_per_line", "got 1"),
    key("solver.period", "year", "solver.period", '"year"'),
    key("solver.record_periods", 0, "solver.record_periods", "got 0"),
    # ---------------------------------------------------------------- analysis
    key("analysis.campbell_speeds", ["0 rpm", "25000 rpm", 100_000_000],
        "analysis.campbell_speeds", "100000000", "1..10000",
        command=("campbell", "{config}", "-o", OUT)),
    key("analysis.campbell_modes", 0, "analysis.campbell_modes", "got 0"),
    key("analysis.bode_nodes", [99], "analysis.bode_nodes", "got 99"),
    key("analysis.bode_nodes", [], "analysis.bode_nodes", "got []"),
    key("analysis.bode_speeds", ["1000 rpm", "500 rpm", 10], "analysis.bode_speeds",
        "stop must be > start"),
    key("analysis.sweep_speeds", ["0 rpm", "500 rpm", 10], "analysis.sweep_speeds",
        '"0 rpm"'),
    key("analysis.response_direction", "z", "analysis.response_direction", '"z"'),
    # ---------------------------------------------------------------- rotors, material
    key("rotor1.gear_node", 99, "rotor1.gear_node", "got 99"),
    key("rotor1.sections[0].elements", 100_000, "rotor1.sections[0].elements", "got 100000"),
    key("rotor1.sections[1].elements", 399, "rotor1.sections", "403 elements", "GiB"),
    key("rotor1.sections", [], "rotor1.sections", "got []"),
    key("rotor1.sections[0].diameter", "-100 mm", "rotor1.sections[0].diameter",
        '"-100 mm"'),
    key("rotor1.sections[0].inner_diameter", "200 mm", "rotor1.sections[0].inner_diameter",
        '"200 mm"'),
    key("rotor1.disks[0].node", 0, "rotor1.disks[0].node", "got 0"),
    key("rotor1.disks[0].mass", "0 kg", "rotor1.disks[0].mass", '"0 kg"'),
    key("rotor1.disks[0].polar_inertia", "10 kg m^2", "rotor1.disks[0].polar_inertia",
        '"10 kg m^2"'),
    key("rotor1.bearings[0].kxx", "-1 N/m", "rotor1.bearings[0].kxx", '"-1 N/m"'),
    key("rotor1.bearings[1].node", 3, "rotor1.bearings[1].node", "node 3"),
    key("rotor1.eccentricity", [1e-5, 2e-5], "rotor1.eccentricity", "2 values"),
    key("rotor2.drive.node", 99, "rotor2.drive.node", "got 99"),
    key("rotor2.gears", 1, "rotor2.gears", "unknown key"),
    key("material.poisson_ratio", 0.5, "material.poisson_ratio", "got 0.5"),
    key("material.youngs_modulus", "206 kg", "material.youngs_modulus", '"206 kg"'),
    key("thermal.gear_bulk_temperature", "-300 degC", "thermal.gear_bulk_temperature",
        '"-300 degC"'),
    key("thermal.conductivity", 0, "thermal.conductivity", "got 0"),
    key("system.name", 5, "system.name", "got 5"),
    key("gears", {"face_width": 1}, "gears", "did you mean 'gear'"),
    # ---------------------------------------------------------------- every other key
    key("gear.stiffness_harmonics", [[1.0, 2.0, 3.0]], "gear.stiffness_harmonics",
        "[[1.0, 2.0, 3.0]]"),
    key("gear.pinion.dedendum_coefficient", -1, "gear.pinion.dedendum_coefficient", "got -1"),
    key("gear.pinion.mass", "-2 kg", "gear.pinion.mass", '"-2 kg"'),
    key("gear.pinion.polar_inertia", "0 kg m^2", "gear.pinion.polar_inertia", '"0 kg m^2"'),
    key("gear.pinion.diametral_inertia", "1 kg", "gear.pinion.diametral_inertia", '"1 kg"'),
    key("gear.wheel.teeth", "129", "gear.wheel.teeth", '"129"'),
    key("gear.wheel.profile_shift", "1 mm", "gear.wheel.profile_shift", '"1 mm"'),
    key("gear.wheel.roughness_rq", "-1 um", "gear.wheel.roughness_rq", '"-1 um"'),
    key("gear.wheel.shaft_radius", "0 m", "gear.wheel.shaft_radius", '"0 m"'),
    key("tribology.constant_friction", -0.1, "tribology.constant_friction", "got -0.1"),
    key("tribology.load_sharing", "smooth", "tribology.load_sharing", '"smooth"'),
    key("tribology.load_per_length", "tooth", "tribology.load_per_length", '"tooth"'),
    key("tribology.coupling", "tight", "tribology.coupling", '"tight"'),
    key("tribology.coupling_tolerance", 0, "tribology.coupling_tolerance", "got 0"),
    key("tribology.thermal_deformation", 1, "tribology.thermal_deformation", "got 1"),
    key("thermal.shaft_temperature", "-1 K", "thermal.shaft_temperature", '"-1 K"'),
    key("thermal.reference_temperature", "20 deg", "thermal.reference_temperature",
        '"20 deg"'),
    key("thermal.specific_heat", 0, "thermal.specific_heat", "got 0"),
    key("thermal.expansion_coefficient", "-1e-5 1/K", "thermal.expansion_coefficient",
        '"-1e-5 1/K"'),
    key("operating.torque_fluctuation_phase", "90 N m", "operating.torque_fluctuation_phase",
        '"90 N m"'),
    key("solver.transient_periods", -1, "solver.transient_periods", "got -1"),
    key("analysis.poincare_section", "daily", "analysis.poincare_section", '"daily"'),
    key("analysis.response_node", 0, "analysis.response_node", "got 0"),
    key("analysis.rated_torque", "0 N m", "analysis.rated_torque", '"0 N m"'),
    key("analysis.zero_one_frequencies", 0, "analysis.zero_one_frequencies", "got 0"),
    key("analysis.lyapunov_perturbation", 0, "analysis.lyapunov_perturbation", "got 0"),
    key("rotor1.proportional_damping", {"stiffness": "-1 s"},
        "rotor1.proportional_damping.stiffness", '"-1 s"'),
    key("rotor1.proportional_damping.mass", "1 s", "rotor1.proportional_damping.mass",
        '"1 s"'),
    key("rotor2.drive.torsional_stiffness", "-1 N m/rad", "rotor2.drive.torsional_stiffness",
        '"-1 N m/rad"'),
    key("rotor2.drive.torsional_damping", "1 N m", "rotor2.drive.torsional_damping",
        '"1 N m"'),
    key("rotor1.unbalance_phase", "90 Hz", "rotor1.unbalance_phase", '"90 Hz"'),
    key("rotor1.bearings[0].cxx", "-1 N s/m", "rotor1.bearings[0].cxx", '"-1 N s/m"'),
    key("rotor1.bearings[0].kxy", "1 N s/m", "rotor1.bearings[0].kxy", '"1 N s/m"'),
    key("rotor1.disks[0].diametral_inertia", "-1 kg m^2", "rotor1.disks[0].diametral_inertia",
        '"-1 kg m^2"'),
    key("rotor1.sections[0].length", "0 mm", "rotor1.sections[0].length", '"0 mm"'),
    key("rotor1.material", {"density": "-1 kg/m^3"}, "rotor1.material.density",
        '"-1 kg/m^3"'),
    key("material.density", 0, "material.density", "got 0"),
    key("system.description", ["a"], "system.description", "got ['a']"),
]
# both rotors within the per-rotor limit, together above it
CASES.append(Case("config:nodes of both rotors", ("modes", "{config}", "-o", OUT),
                  ("rotor2.sections", "414 nodes", "GiB"),
                  changes={"rotor1.sections[1].elements": 300,
                           "rotor2.sections[1].elements": 100}))


def _set(data, path, value):
    parts = []
    for segment in path.split("."):
        name, *indices = segment.replace("]", "").split("[")
        parts += [name, *(int(i) for i in indices)]
    node = data
    for part in parts[:-1]:
        node = node.setdefault(part, {}) if isinstance(part, str) else node[part]
    node[parts[-1]] = value


@pytest.fixture(scope="module")
def example_data():
    return tomllib.loads(EXAMPLE.read_text())


def _prepare(case: Case, tmp_path: Path, example_data) -> tuple[list[str], dict[str, str]]:
    where = {"example": str(EXAMPLE), "out": str(tmp_path / "out"),
             "file": str(tmp_path / "a_file.txt"), "dir": str(tmp_path / "a_dir"),
             "config": str(tmp_path / "bad.toml")}
    Path(where["file"]).write_text("not a directory\n")
    Path(where["dir"]).mkdir()
    if case.raw is not None:
        Path(where["config"]).write_bytes(case.raw)
    elif case.changes:
        data = copy.deepcopy(example_data)
        for path, value in case.changes.items():
            _set(data, path, value)
        Path(where["config"]).write_text(config_to_toml_text(data))
    return [a.format(**where) for a in case.args], where


def _files(path: Path) -> dict[str, bytes]:
    return {str(p.relative_to(path)): p.read_bytes() for p in path.rglob("*") if p.is_file()}


def test_there_are_at_least_100_distinct_bad_inputs():
    assert len({c.id for c in CASES}) == len(CASES) >= 100
    commands = {c.args[0] for c in CASES}
    assert commands >= set(main.commands), set(main.commands) - commands


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(case, tmp_path, example_data):
    """Exit code 2, no traceback, one ``error:`` line naming the option/key and the value
    as typed, and nothing created under -o (nor in the temporary directory at all)."""
    args, where = _prepare(case, tmp_path, example_data)
    before = _files(tmp_path)
    result = CliRunner().invoke(main, args)
    message = result.stderr
    assert result.exit_code == 2, (result.exit_code, result.output, result.exception)
    assert "Traceback" not in result.output
    assert isinstance(result.exception, SystemExit), result.exception
    lines = [line for line in message.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), message
    for fragment in case.fragments:
        assert fragment.format(**where) in message, (fragment, message)
    assert not Path(where["out"]).exists()
    assert _files(tmp_path) == before


#: A bad input of every command, for the --json test.
JSON_CASES = {
    "check": ["check", "{config}", "-o", OUT],
    "modes": ["modes", E, "--speed", "nan"],
    "campbell": ["campbell", E, "--modes", "0"],
    "bode": ["bode", E, "--node", "99"],
    "mesh": ["mesh", E, "--viscosity", "-30"],
    "simulate": ["simulate", E, "--steps-per-period", "5", "-o", OUT],
    "run": ["run", E, "--bifurcation-speeds", "1:2", "-o", OUT],
    "bifurcation": ["bifurcation", E, "--speeds", "0:20000:3", "-o", OUT],
    "sweep": ["sweep", E, "--param", "operating.speed=100:2000:3 rpm", "--workers", "0",
              "-o", OUT],
    "plot": ["plot", "{dir}", "-o", OUT],
    "compare-friction": ["compare-friction", E, "--speeds", SPEEDS, "--friction", "2",
                         "-o", OUT],
    "critical-viscosity": ["critical-viscosity", E, "--speeds", SPEEDS,
                           "--viscosity-range", "100:10", "-o", OUT],
    "critical-torque": ["critical-torque", E, "--speeds", SPEEDS, "--torque-range", "x",
                        "-o", OUT],
    "sensitivity": ["sensitivity", E, "--speeds", SPEEDS, "--variations", "2", "-o", OUT],
    "operating-map": ["operating-map", E, "--speeds", SPEEDS, "--torques", "x", "-o", OUT],
    "reproduce": ["reproduce", E, "--map-speeds", "x", "-o", OUT],
    "runup": ["runup", E, "--from", "1000", "--to", "2000", "--rate", "0", "-o", OUT],
    "runup-rates": ["runup-rates", E, "--rates", "x", "--from", "1000", "--to", "2000",
                    "-o", OUT],
}


def test_json_cases_cover_every_command():
    assert set(JSON_CASES) == set(main.commands)


@pytest.mark.parametrize("command", sorted(JSON_CASES))
def test_errors_under_json_are_json(command, tmp_path, example_data):
    """Under --json an error is one JSON object on stdout: error, key, value; exit 2."""
    case = Case(command, tuple(JSON_CASES[command]), (),
                changes={"gear.face_width": "-1 m"} if command == "check" else {})
    args, where = _prepare(case, tmp_path, example_data)
    result = CliRunner().invoke(main, [*args, "--json"])
    assert result.exit_code == 2, result.output
    payload = json.loads(result.stdout)
    assert set(payload) == {"error", "key", "value"}
    assert payload["error"] and payload["key"]
    assert payload["value"] is None or isinstance(payload["value"], str)
    assert not Path(where["out"]).exists()


def test_json_error_names_key_and_value_typed(tmp_path, example_data):
    """The key and the value as typed, for an option and for a configuration key."""
    result = CliRunner().invoke(main, ["modes", str(EXAMPLE), "--speed", "inf", "--json"])
    assert json.loads(result.stdout)["key"] == "--speed"
    assert json.loads(result.stdout)["value"] == "inf"
    args, _ = _prepare(key("gear.face_width", "13 km"), tmp_path, example_data)
    payload = json.loads(CliRunner().invoke(main, [*args, "--json"]).stdout)
    assert payload["key"] == "gear.face_width" and payload["value"] == "13 km"
    assert "13 km" in payload["error"]


def test_existing_output_is_not_touched_by_a_refused_command(tmp_path):
    """A refused command leaves an existing -o directory as it was (nothing overwritten)."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "modes.nc").write_bytes(b"earlier results")
    before = _files(out)
    for args in (["modes", str(EXAMPLE), "-n", "0", "-o", str(out)],
                 ["run", str(EXAMPLE), "--bifurcation-speeds", "1:2", "-o", str(out)],
                 ["bifurcation", str(EXAMPLE), "--speeds", "0:1:3", "-o", str(out)]):
        assert CliRunner().invoke(main, args).exit_code == 2
    assert _files(out) == before


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only directories")
def test_unwritable_output_directory(tmp_path):
    """An -o under a directory without write permission is refused before any work."""
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        result = CliRunner().invoke(main, ["modes", str(EXAMPLE), "-o", str(locked / "out")])
    finally:
        locked.chmod(0o700)
    assert result.exit_code == 2
    assert "cannot be written" in result.stderr and str(locked / "out") in result.stderr


# ------------------------------------------------------------------ warnings
@pytest.mark.parametrize("changes, fragment", [
    ({"gear.normal_module": "4.5 m"}, 'gear.normal_module = "4.5 m"'),
    ({"operating.torque": "1e30 N m", "analysis.rated_torque": "5000 N m"},
     "operating.torque = 1e+30 N m"),
    ({"operating.torque_fluctuation": "1e9 N m"}, "torque_fluctuation = 1e+09 N m"),
    ({"lubricant.viscosity": "0.5 cP"}, "Xu et al. (2007)"),
])
def test_implausible_values_warn_in_the_summary(changes, fragment, tmp_path, example_data):
    """Valid but implausible values: exit 0 and a warning naming the key in ``warnings``."""
    args, _ = _prepare(Case("w", ("check", "{config}"), (), changes=changes), tmp_path,
                       example_data)
    result = CliRunner().invoke(main, [*args, "--json"])
    assert result.exit_code == 0, result.output
    found = json.loads(result.stdout)["warnings"]
    assert any(fragment in w for w in found), found


def test_the_example_has_no_warnings():
    result = CliRunner().invoke(main, ["check", str(EXAMPLE), "--json"])
    assert json.loads(result.stdout)["warnings"] == []


def test_option_values_are_checked_for_plausibility_too():
    """--torque is checked as the configuration's torque is (mesh uses the option)."""
    from gearrotor.io.config import implausible_values, load_config

    config = load_config(EXAMPLE)
    assert implausible_values(config) == []
    assert any("operating.torque" in w for w in implausible_values(config, torque=1e30))
    assert any("below the 1 cP" in w for w in implausible_values(config, viscosity=5e-4))


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux /proc")
def test_output_on_a_filesystem_that_refuses_it(tmp_path):
    """An -o that cannot be created even by root (/proc) is one message, exit 2."""
    result = CliRunner().invoke(main, ["modes", str(EXAMPLE), "-o", "/proc/gearrotor-out"])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert "-o '/proc/gearrotor-out' cannot be" in result.stderr


@pytest.mark.slow
def test_a_torque_fluctuation_above_the_torque_warns_about_the_results(tmp_path, example_data):
    """torque_fluctuation = "1e9 N m" gave a 4.5 m mesh deflection and 690 000 K with exit 0
    and no word: now the input and the implausible results are named in ``warnings``."""
    args, _ = _prepare(Case("w", ("simulate", "{config}", "--periods", "40"), (),
                            changes={"operating.torque_fluctuation": "1e9 N m"}),
                       tmp_path, example_data)
    result = CliRunner().invoke(main, [*args, "--json"])
    assert result.exit_code == 0, result.output
    found = json.loads(result.stdout)["warnings"]
    assert any("torque_fluctuation = 1e+09 N m is larger than the torque" in w for w in found)
    assert any("the flash temperature reaches" in w for w in found), found
    assert any("the mesh deflection reaches" in w for w in found), found

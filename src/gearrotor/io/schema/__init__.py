"""The configuration schema: frozen dataclasses of SI floats and the key tree.

Each TOML table of a configuration file maps to one dataclass below; every
field is in SI units (m, kg, s, rad, rad/s, K, N, Pa, ...), converted once by
:mod:`gearrotor.io.config` when the file is read.  Defaults of optional keys are
listed in each class's docstring; keys without a default are required.

:data:`SCHEMA` is the tree of allowed keys, the one list that the reader (which
rejects unknown keys) and :func:`gearrotor.io.config.override` (which walks key
paths) both use.  Node numbers count from 1 along each rotor; list indices in
key paths (``rotor1.bearings[0].kxx``) count from 0.

One module per group of tables: :mod:`.rotors` (material, rotors and their elements),
:mod:`.gear`, :mod:`.lubrication` (lubricant, tribology, thermal), :mod:`.operation`
(operating point, solver, analysis), :mod:`.rating`, :mod:`.runup`; :mod:`.options`
holds the valid choices of every option.  This module composes them into
:class:`Config` and :data:`SCHEMA`; every name is importable from here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, is_dataclass
from typing import Any

from gearrotor.io.schema.gear import GearConfig, GearWheelConfig
from gearrotor.io.schema.lubrication import LubricantConfig, ThermalConfig, TribologyConfig
from gearrotor.io.schema.operation import (
    AnalysisConfig,
    OperatingConfig,
    SolverConfig,
    SpeedRange,
)
from gearrotor.io.schema.options import OPTIONS
from gearrotor.io.schema.rating import RatingConfig
from gearrotor.io.schema.rotors import (
    BearingConfig,
    DiskConfig,
    DriveConfig,
    MaterialConfig,
    ProportionalDampingConfig,
    RotorConfig,
    SectionConfig,
)
from gearrotor.io.schema.runup import RunupConfig

__all__ = [
    "AnalysisConfig",
    "BearingConfig",
    "Config",
    "DiskConfig",
    "DriveConfig",
    "GearConfig",
    "GearWheelConfig",
    "LubricantConfig",
    "MaterialConfig",
    "OperatingConfig",
    "ProportionalDampingConfig",
    "RatingConfig",
    "RotorConfig",
    "RunupConfig",
    "SCHEMA",
    "SectionConfig",
    "SolverConfig",
    "SpeedRange",
    "SystemConfig",
    "ThermalConfig",
    "TribologyConfig",
    "OPTIONS",
]


@dataclass(frozen=True)
class SystemConfig:
    """``[system]``: labels only.

    Attributes: name (default ``"gearrotor system"``), description (default ``""``).
    """

    name: str = "gearrotor system"
    description: str = ""



@dataclass(frozen=True)
class Config:
    """A complete, validated configuration in SI units.

    ``raw`` is the configuration as read (plain dict of TOML values, units as
    written), kept to store with results; do not mutate it.  ``source`` names
    the file.  Neither takes part in equality.

    A rotor alone (no ``[gear]`` and no ``[rotor2]`` table) has ``gear``,
    ``rotor2`` and, without a ``[lubricant]`` table, ``lubricant`` None; only the
    linear analyses take it (``gearrotor.system.model.build_linear_system``).
    """

    system: SystemConfig
    material: MaterialConfig
    rotor1: RotorConfig
    rotor2: RotorConfig | None
    gear: GearConfig | None
    lubricant: LubricantConfig | None
    tribology: TribologyConfig
    thermal: ThermalConfig
    operating: OperatingConfig
    solver: SolverConfig
    analysis: AnalysisConfig
    rating: RatingConfig = field(default_factory=RatingConfig)
    runup: RunupConfig = field(default_factory=RunupConfig)
    source: str = field(default="<dict>", compare=False)
    raw: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)

    @property
    def n_nodes(self) -> int:
        """Nodes of both rotors (of rotor 1 for a rotor alone)."""
        return self.rotor1.n_nodes + (0 if self.rotor2 is None else self.rotor2.n_nodes)

    def global_node(self, rotor: int, node: int) -> int:
        """Global number of ``node`` (1-based) of rotor 1 or 2."""
        rotors = (1,) if self.rotor2 is None else (1, 2)
        if rotor not in rotors:
            raise ValueError(f"rotor must be {' or '.join(map(str, rotors))}, got {rotor!r}")
        return node if rotor == 1 else self.rotor1.n_nodes + node

    @property
    def common_period_revolutions(self) -> int:
        """Pinion revolutions in one common period, z2 / gcd(z1, z2)."""
        z1, z2 = self.gear.pinion.teeth, self.gear.wheel.teeth
        return z2 // math.gcd(z1, z2)


# ------------------------------------------------------------------ key tree
def _keys(cls: type, nested: dict[str, Any] | None = None) -> dict[str, Any]:
    """The keys of a table: the dataclass's fields, its own before those it inherits (a
    bearing's node, then the coefficients of its film); nested tables from ``nested``."""
    nested = nested or {}
    inherited = {f.name for base in cls.__mro__[1:] if is_dataclass(base) for f in fields(base)}
    ordered = sorted(fields(cls), key=lambda f: f.name in inherited)
    return {f.name: nested.get(f.name) for f in ordered if f.name not in ("source", "raw")}


_ROTOR_KEYS = _keys(RotorConfig, {
    "sections": [_keys(SectionConfig)],
    "disks": [_keys(DiskConfig)],
    "bearings": [_keys(BearingConfig)],
    "proportional_damping": _keys(ProportionalDampingConfig),
    "drive": _keys(DriveConfig),
    "material": _keys(MaterialConfig),
})
SCHEMA: dict[str, Any] = _keys(Config, {
    "system": _keys(SystemConfig),
    "material": _keys(MaterialConfig),
    "rotor1": _ROTOR_KEYS,
    "rotor2": _ROTOR_KEYS,
    "gear": _keys(GearConfig, {"pinion": _keys(GearWheelConfig), "wheel": _keys(GearWheelConfig)}),
    "lubricant": _keys(LubricantConfig),
    "tribology": _keys(TribologyConfig),
    "thermal": _keys(ThermalConfig),
    "operating": _keys(OperatingConfig),
    "solver": _keys(SolverConfig),
    "analysis": _keys(AnalysisConfig),
    "rating": _keys(RatingConfig),
    "runup": _keys(RunupConfig),
})
"""Allowed keys of a configuration, as a tree: a leaf is None, a table a dict,
an array of tables a one-element list holding the item's keys.  Derived from
the dataclass fields, so a TOML key is always the field's name."""

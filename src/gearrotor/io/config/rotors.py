"""Readers of the rotor tables: ``[material]``, ``[rotorN]`` with its sections, disks,
bearings, proportional damping, drive and per-node unbalance."""

from __future__ import annotations

from typing import Any

import numpy as np

from gearrotor.io import schema as s
from gearrotor.io.config.limits import MAX_NODES
from gearrotor.io.units import (
    Bound,
    TableReader,
    describe_value,
    nonnegative,
    positive,
)

_ANY = Bound()


def read_material(t: TableReader | None, base: s.MaterialConfig) -> s.MaterialConfig:
    if t is None:
        return base
    return s.MaterialConfig(
        youngs_modulus=t.quantity("youngs_modulus", "pressure", base.youngs_modulus,
                                  positive("Pa")),
        poisson_ratio=t.quantity("poisson_ratio", "dimensionless", base.poisson_ratio,
                                 Bound(-1.0, 0.5, False, False)),
        density=t.quantity("density", "density", base.density, positive("kg/m^3")),
    )


def _node(t: TableReader, name: str, rotor: str, n_nodes: int, n_elements: int) -> int:
    raw = t.get(name, f"a node number in 1..{n_nodes}")
    if isinstance(raw, bool) or not isinstance(raw, int) or not 1 <= raw <= n_nodes:
        raise t.error(name, f"{name} must be a node number in 1..{n_nodes} (the nodes of "
                      f"{rotor}: {n_elements} elements), got {describe_value(raw)}", raw)
    return raw


def _per_node(t: TableReader, name: str, dimension: str, n_nodes: int, bound: Bound) -> Any:
    if not t.has(name):
        return 0.0
    raw = t.get(name, "one value or one per node")
    value = t.parse(raw, dimension, name)
    values = np.atleast_1d(value)
    if isinstance(value, np.ndarray) and values.shape != (n_nodes,):
        raise t.error(name, f"{name} has {values.size} values but {t.path} has {n_nodes} nodes:"
                      " give one value (all nodes) or one per node", raw)
    for v in values:
        t.check(name, float(v), bound, raw)
    return tuple(float(v) for v in values) if isinstance(value, np.ndarray) else float(value)


def read_rotor(t: TableReader, material: s.MaterialConfig, *,
               geared: bool = True) -> s.RotorConfig:
    """Read ``[rotorN]``; ``geared=False``: a rotor alone (no ``[gear]``), without gear_node."""
    name = t.path
    sections = []
    for st in t.tables("sections"):
        diameter = st.quantity("diameter", "length", bound=positive("m"))
        inner = st.quantity("inner_diameter", "length", 0.0, nonnegative("m"))
        if inner >= diameter:
            raise st.error("inner_diameter", f"inner_diameter must be < diameter = {diameter:g} m,"
                           f" got {describe_value(st.data['inner_diameter'])}",
                           st.data["inner_diameter"])
        sections.append(s.SectionConfig(
            length=st.quantity("length", "length", bound=positive("m")),
            diameter=diameter, inner_diameter=inner,
            elements=st.integer("elements", 1, maximum=MAX_NODES)))
    if not sections:
        raise t.error("sections", f"{name}.sections must list at least one shaft section, e.g. "
                      '[{ length = "150 mm", diameter = "100 mm", elements = 2 }], '
                      f"got {describe_value(t.data.get('sections'))}", t.data.get("sections"))
    n_el = sum(sec.elements for sec in sections)
    n_nodes = n_el + 1
    if n_nodes > MAX_NODES:
        raise t.error("sections", f"{name}.sections has {n_el} elements ({n_nodes} nodes, "
                      f"{5 * n_nodes} DOFs): the modal analyses would need about "
                      f"{(10 * n_nodes) ** 2 * 16 / 2**30:.3g} GiB per state matrix; at most "
                      f"{MAX_NODES} nodes per model are accepted: use fewer elements",
                      t.data.get("sections"))
    if geared:
        gear_node = _node(t, "gear_node", name, n_nodes, n_el)
    elif t.has("gear_node"):
        raise t.error("gear_node", f"gear_node = {describe_value(t.data['gear_node'])} places a "
                      "gear, but there is no [gear] table to build it from (a rotor alone): "
                      f"give the gear as one of {name}.disks (mass and inertias) and remove "
                      "gear_node, or add [gear] and [rotor2]", t.data["gear_node"])
    else:
        gear_node = None
    disks = []
    for dt in t.tables("disks"):
        disk = s.DiskConfig(
            node=_node(dt, "node", name, n_nodes, n_el),
            mass=dt.quantity("mass", "mass", bound=positive("kg")),
            polar_inertia=dt.quantity("polar_inertia", "moment_of_inertia", 0.0,
                                      nonnegative("kg m^2")),
            diametral_inertia=dt.quantity("diametral_inertia", "moment_of_inertia", 0.0,
                                          nonnegative("kg m^2")),
        )
        if disk.polar_inertia > 2 * disk.diametral_inertia * (1 + 1e-12):
            raise dt.error("polar_inertia", f"polar_inertia must be <= 2 x diametral_inertia = "
                           f"{2 * disk.diametral_inertia:g} kg m^2 for a rigid body, got "
                           f"{describe_value(dt.data['polar_inertia'])}: check both inertias",
                           dt.data["polar_inertia"])
        disks.append(disk)
    bearings: list[s.BearingConfig] = []
    for bt in t.tables("bearings"):
        node = _node(bt, "node", name, n_nodes, n_el)
        for j, other in enumerate(bearings):
            if other.node == node:
                raise bt.error("node", f"node {node} already has a bearing ({name}.bearings[{j}]):"
                               " give each bearing its own node or merge the coefficients", node)
        k_min, c_min = nonnegative("N/m"), nonnegative("N s/m")
        direct = {k: bt.quantity(k, "stiffness", bound=k_min) for k in ("kxx", "kyy")}
        direct |= {k: bt.quantity(k, "damping", bound=c_min) for k in ("cxx", "cyy")}
        cross = {k: bt.quantity(k, "stiffness", 0.0) for k in ("kxy", "kyx")}
        cross |= {k: bt.quantity(k, "damping", 0.0) for k in ("cxy", "cyx")}
        bearings.append(s.BearingConfig(node=node, **direct, **cross))
    pd = t.table("proportional_damping")
    damping = s.ProportionalDampingConfig() if pd is None else s.ProportionalDampingConfig(
        mass=pd.quantity("mass", "frequency", 0.0, nonnegative("1/s")),
        stiffness=pd.quantity("stiffness", "time", 0.0, nonnegative("s")))
    dr = t.table("drive")
    drive = None if dr is None else s.DriveConfig(
        node=_node(dr, "node", name, n_nodes, n_el),
        torsional_stiffness=dr.quantity("torsional_stiffness", "torsional_stiffness", 0.0,
                                        nonnegative("N m/rad")),
        torsional_damping=dr.quantity("torsional_damping", "torsional_damping", 0.0,
                                      nonnegative("N m s/rad")))
    mt = t.table("material")
    return s.RotorConfig(
        sections=tuple(sections), gear_node=gear_node, disks=tuple(disks),
        bearings=tuple(bearings),
        eccentricity=_per_node(t, "eccentricity", "length", n_nodes, nonnegative("m")),
        unbalance_phase=_per_node(t, "unbalance_phase", "angle", n_nodes, _ANY),
        proportional_damping=damping, drive=drive,
        material=None if mt is None else read_material(mt, material))


"""Readers of the operating point and the run: ``[operating]``, ``[solver]`` and
``[analysis]`` (speed ranges, nodes, options of the analyses)."""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from typing import Any

from gearrotor.io import schema as s
from gearrotor.io.config.limits import MAX_SPEED, MAX_TORQUE
from gearrotor.io.speeds import RAD_S_PER_RPM
from gearrotor.io.units import (
    Bound,
    ConfigWarning,
    TableReader,
    describe_value,
    nonnegative,
    positive,
)


def _bounded(t: TableReader, name: str, dimension: str, bound: Bound, ceiling: Bound,
             default: Any = None) -> float:
    """A quantity within ``bound`` and then below ``ceiling`` (a size limit, own message)."""
    if default is not None and not t.has(name):
        return default
    value = t.quantity(name, dimension, bound=bound)
    t.check(name, value, ceiling, t.data.get(name),
            why=": far beyond any machine (a limit that keeps the forces finite)")
    return value


def read_operating(t: TableReader, *, geared: bool = True) -> s.OperatingConfig:
    """``[operating]``: speed of rotor 1, torque and its fluctuation.

    The torque is required with a gear pair; a rotor alone (``geared=False``) carries
    none, its default is 0.
    """
    return s.OperatingConfig(
        speed=_bounded(t, "speed", "angular_velocity", positive("rad/s"),
                       Bound(high=MAX_SPEED, unit="rpm", scale=RAD_S_PER_RPM)),
        torque=_bounded(t, "torque", "torque", nonnegative("N m"),
                        Bound(high=MAX_TORQUE, unit="N m"), default=None if geared else 0.0),
        torque_fluctuation=_bounded(t, "torque_fluctuation", "torque", nonnegative("N m"),
                                    Bound(high=MAX_TORQUE, unit="N m"), default=0.0),
        torque_fluctuation_phase=t.quantity("torque_fluctuation_phase", "angle", 0.0))


def read_solver(t: TableReader) -> s.SolverConfig:
    gamma = t.quantity("newmark_gamma", "dimensionless", 0.5)
    t.check("newmark_gamma", gamma, Bound(0.5), t.data.get("newmark_gamma"),
            why=": with gamma < 1/2 the Newmark scheme amplifies every mode (unstable for any"
            " step); use 0.5 (no numerical damping) or a little more")
    beta = t.quantity("newmark_beta", "dimensionless", 0.25)
    t.check("newmark_beta", beta, positive(), t.data.get("newmark_beta"),
            why=": the engine solves the mesh force implicitly through beta h^2, so beta = 0"
            " (central differences) is not available; use 0.25 (average acceleration)")
    if beta < (gamma + 0.5) ** 2 / 4 - 1e-12:
        stable = ("conditionally stable only (beta < gamma/2): the step must resolve the "
                  f"highest mode, omega dt <= {1 / math.sqrt(max(gamma / 2 - beta, 1e-300)):.3g}"
                  if beta < gamma / 2 else "unconditionally stable but damps high frequencies "
                  "less than beta = (gamma + 1/2)^2 / 4 does")
        warnings.warn(f"solver.newmark_beta = {beta:g} < (gamma + 1/2)^2 / 4 = "
                      f"{(gamma + 0.5) ** 2 / 4:g} in {t.source}: the scheme is {stable}; "
                      "use newmark_beta = 0.25 with newmark_gamma = 0.5 unless this is meant",
                      ConfigWarning, stacklevel=3)
    return s.SolverConfig(
        steps_per_mesh_period=t.integer("steps_per_mesh_period", 64, minimum=8,
                                        maximum=100_000),
        newmark_gamma=gamma, newmark_beta=beta,
        transient_periods=t.integer("transient_periods", 100, minimum=0, maximum=10_000_000),
        record_periods=t.integer("record_periods", 129, maximum=10_000_000),
        period=t.option("period", s.OPTIONS["solver.period"], "rotor1_revolution"),
        mesh_phase_samples=t.integer("mesh_phase_samples", 256, minimum=8, maximum=65_536),
        contact_points_per_line=t.integer("contact_points_per_line", 4, minimum=2,
                                          maximum=64))


def _speed_range(t: TableReader, name: str, default: s.SpeedRange,
                 min_start: Bound, max_count: int) -> s.SpeedRange:
    if not t.has(name):
        return default
    raw = t.data[name]
    expect = (f'{name} must be [start, stop, count] or {{ start = .., stop = .., count = .. }}, '
              f'e.g. ["500 rpm", "20000 rpm", 40], got {describe_value(raw)}')
    if isinstance(raw, Mapping) and set(raw) == {"start", "stop", "count"}:
        parts = (raw["start"], raw["stop"], raw["count"])
    elif isinstance(raw, Sequence) and not isinstance(raw, str) and len(raw) == 3:
        parts = tuple(raw)
    else:
        raise t.error(name, expect, raw)
    start, stop = (t.parse(v, "angular_velocity", name, i) for i, v in enumerate(parts[:2]))
    count = parts[2]
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= max_count:
        raise t.error(name, f"{name}: count must be an integer in 1..{max_count}, got "
                      f"{describe_value(count)}", raw)
    if not min_start.contains(start):
        raise t.error(name, f"{name}: start must be {min_start.text()}, got "
                      f"{describe_value(parts[0])}", raw)
    if count > 1 and not stop > start:
        raise t.error(name, f"{name}: stop must be > start with count > 1, got "
                      f"{describe_value(raw)}", raw)
    return s.SpeedRange(float(start), float(stop), int(count))


def read_analysis(t: TableReader, r1: s.RotorConfig, r2: s.RotorConfig | None,
                  op: s.OperatingConfig) -> s.AnalysisConfig:
    """``[analysis]``; ``r2`` None for a rotor alone (global nodes are rotor 1's)."""
    n1 = r1.n_nodes
    if r2 is None:
        n, span = n1, f"1..{n1} (the nodes of rotor1)"
    else:
        n = n1 + r2.n_nodes
        span = f"1..{n} (rotor1: 1..{n1}, rotor2: {n1 + 1}..{n})"

    def node(name: str, raw: Any) -> int:
        if isinstance(raw, bool) or not isinstance(raw, int) or not 1 <= raw <= n:
            raise t.error(name, f"{name} must hold global node numbers in {span}, got "
                          f"{describe_value(raw)}", raw)
        return raw

    w = op.speed
    bode_default = tuple(b.node for b in r1.bearings) or (r1.gear_node or 1,)
    bode = t.data.get("bode_nodes", list(bode_default))
    if isinstance(bode, str) or not isinstance(bode, Sequence) or not bode:
        raise t.error("bode_nodes", f"bode_nodes must be a non-empty list of global node numbers"
                      f" in {span}, got {describe_value(bode)}", bode)
    return s.AnalysisConfig(
        campbell_speeds=_speed_range(t, "campbell_speeds", s.SpeedRange(0.0, 4 * w, 41),
                                     nonnegative("rad/s"), 10_000),
        campbell_modes=t.integer("campbell_modes", 12, maximum=10_000),
        bode_speeds=_speed_range(t, "bode_speeds", s.SpeedRange(0.1 * w, 4 * w, 40),
                                 nonnegative("rad/s"), 100_000),
        bode_nodes=tuple(node("bode_nodes", b) for b in bode),
        sweep_speeds=_speed_range(t, "sweep_speeds", s.SpeedRange(0.1 * w, 4 * w, 40),
                                  positive("rad/s"), 100_000),
        poincare_section=t.option("poincare_section", s.OPTIONS["analysis.poincare_section"],
                                  "rotor1_revolution"),
        response_node=node("response_node", t.data.get("response_node",
                                                     r1.gear_node or bode_default[0])),
        response_direction=t.option("response_direction",
                                    s.OPTIONS["analysis.response_direction"], "y"),
        rated_torque=t.quantity("rated_torque", "torque", op.torque, positive("N m")),
        zero_one_frequencies=t.integer("zero_one_frequencies", 100, maximum=100_000),
        lyapunov_perturbation=t.quantity("lyapunov_perturbation", "dimensionless", 1e-8,
                                         positive()),
    )



"""The analyses of the report, one function per step, each a call of the model's public API.

Every step takes a :class:`StepContext` (the model, the data directory, the grids, the
executor) and returns a :class:`StepOutput`: the plain numbers the sections judge
(``data``), the figures the report shows (``figures``, drawn later by
:mod:`gearrotor.report.figures`) and one record per API call (``calls``: the call, the
``gearrotor`` command that does the same, its wall time and the sweep points it computed).

- ``fig2``: :meth:`Model.mesh` at the operating point (paper Fig. 2);
- ``fig4``: :meth:`Model.bode` of the first node of ``analysis.bode_nodes`` (Fig. 4b);
- ``fig5``: :func:`gearrotor.report.influence.influence_signs` (Fig. 5);
- ``bifurcation_<case>``: :meth:`Model.bifurcation` at 5000 N m / 30 cP, 60 cP and
  2500 N m with the largest Lyapunov exponent (Figs. 6-9, 11-12);
- ``critical_viscosity``, ``critical_torque``: the critical maps (Figs. 10, 13);
- ``sensitivity``: :meth:`Model.sensitivity` (Fig. 14);
- ``compare_friction_<tag>``: :meth:`Model.compare_friction` with the continuous and the
  paper's piecewise load sharing (the central claim).

The sweeps write their stores in ``DIR/data/<preset>/<step>/`` and resume them (a
second run only reads the complete stores); nothing here judges.
"""

from __future__ import annotations

import math
import shlex
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gearrotor.io.speeds import RAD_S_PER_RPM
from gearrotor.report.figures import FigureSource

__all__ = ["DIAGRAM_CASES", "STEPS", "StepContext", "StepOutput", "paper_load_sharing_config",
           "plain"]

RPM = RAD_S_PER_RPM


@dataclass(frozen=True)
class StepContext:
    """What every step needs: the model (a :class:`gearrotor.Model`), where its stores go,
    the grids (:class:`gearrotor.report.runner.ReproduceOptions`), the cluster of the
    sweeps (``cluster()`` returns its scheduler address, starting it on the first call;
    None: every sweep in this process) and whether the sweeps draw progress bars;
    ``say`` receives a note (a store set aside)."""

    model: Any
    data_dir: Path
    options: Any
    cluster: Callable[[], str] | None = None
    progress: bool = False
    say: Callable[[str], None] = field(default=lambda _line: None)


@dataclass
class StepOutput:
    """The numbers, the figures and the API calls of one step."""

    data: dict[str, Any] = field(default_factory=dict)
    figures: dict[str, FigureSource] = field(default_factory=dict)
    calls: list[dict[str, Any]] = field(default_factory=list)


def plain(value):
    """``value`` with NumPy scalars as Python numbers and non-finite floats as None (as the
    commands' JSON summaries have them).

    >>> plain({"a": [1.0, float("nan")], "b": (np.int64(2),)})
    {'a': [1.0, None], 'b': [2]}
    """
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    value = value.item() if isinstance(value, np.generic) else value
    return None if isinstance(value, float) and not math.isfinite(value) else value


def _floats(values) -> list[float | None]:
    return plain([float(v) for v in np.asarray(values, dtype=float).ravel()])


def store_series(ds) -> dict[str, Any]:
    """The per-speed reductions of a bifurcation sweep's dataset that the sections compare."""
    from gearrotor.analysis.classify import REASONS
    from gearrotor.analysis.gear_sweep import LABELS

    if "direction" in ds.dims:
        ds = ds.isel(direction=0)
    done = np.asarray(ds["done"].values, dtype=bool)

    def labels(name: str, names: tuple[str, ...]) -> list[str | None]:
        codes = np.asarray(ds[name].values)
        return [names[c] if d and 0 <= c < len(names) else None
                for c, d in zip(codes, done, strict=True)]

    classes = labels("classification", LABELS)
    out: dict[str, Any] = {"speeds_rpm": _floats(np.asarray(ds["speed"].values) / RPM),
                           "chaotic": [c == "chaotic" for c in classes], "classes": classes}
    if "reason" in ds:
        out["reasons"] = labels("reason", REASONS)
    if "lyapunov_converged" in ds:
        out["lyapunov_converged"] = [bool(c) if d else None for c, d in zip(
            np.asarray(ds["lyapunov_converged"].values), done, strict=True)]
    for name in ("film_thickness_min", "friction_coefficient_mean", "flash_temperature_max",
                 "tooth_force_mean", "friction_force_mean", "thermal_force_mean",
                 "contact_fraction", "lyapunov_exponent", "lyapunov_standard_error",
                 "lyapunov_per_common_period", "lyapunov_intervals"):
        if name in ds:
            out[name] = [x if d else None for x, d in zip(_floats(ds[name].values), done,
                                                          strict=True)]
    return out


def paper_load_sharing_config(config_path: str | Path, directory: Path) -> Path:
    """The configuration with ``tribology.load_sharing = "paper"``, written in ``directory``
    (for the command that runs the friction comparison of this case by hand)."""
    from gearrotor.io.config import config_to_toml_text, load_config, override

    config = override(load_config(config_path), {"tribology.load_sharing": "paper"})
    path = directory / f"{Path(config_path).stem}_paper_load_sharing.toml"
    directory.mkdir(parents=True, exist_ok=True)
    text = config_to_toml_text(config)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)
    return path


def _set_aside(directory: Path) -> Path:
    """Rename ``directory`` to ``directory.stale-N`` (the first N free) and return the name."""
    n = 1
    while directory.with_name(f"{directory.name}.stale-{n}").exists():
        n += 1
    return directory.rename(directory.with_name(f"{directory.name}.stale-{n}"))


def _points(result) -> int:
    """The sweep points a result computed (its sub-sweeps' for a comparison or sensitivity)."""
    subs = result.summary.get("points_computed")
    if subs is not None:
        return int(subs)
    return sum(int(r.summary.get("points_computed") or 0) for r in result.results.values())


def _complete(out: Path, stores: tuple[str, ...]) -> bool:
    """Whether every store of a step exists, was created completely and has every point done
    (a complete store is only read: its sweep needs no cluster)."""
    import zarr

    for name in stores:
        try:
            group = zarr.open_group(out / name, mode="r")
            if "sweep_hash" not in group.attrs or not np.all(group["done"][...]):
                return False
        except (OSError, KeyError, ValueError, zarr.errors.BaseZarrError):
            return False
    return True


def _sweep(ctx: StepContext, key: str, stores: tuple[str, ...], command: list[str],
           call: Callable[..., Any]):
    """Run (or resume) the sweeps ``call(out, executor=, progress=)`` into ``data_dir/key``.

    ``stores``: the stores the call writes under ``data_dir/key``; when they are all
    complete the call runs in this process (it only reads them), else on the cluster.
    A store that holds another sweep (the code or the configuration changed since it was
    written: :class:`gearrotor.io.store.StoreMismatchError`) is kept aside as
    ``key.stale-N`` and the step computed again, once.  Returns the result and the record
    of the call (``command``: the equivalent ``gearrotor`` command line).
    """
    from gearrotor.io.store import StoreMismatchError

    out = ctx.data_dir / key
    started = time.perf_counter()

    def run(read_only: bool):
        executor = "serial" if read_only or ctx.cluster is None else ctx.cluster()
        return call(out, executor=executor, progress=ctx.progress)

    try:
        result = run(_complete(out, stores))
    except StoreMismatchError as err:
        stale = _set_aside(out)
        ctx.say(f"  note: {out} could not be resumed ({err}); kept as {stale}, computing it "
                "again")
        result = run(False)
    line = ["gearrotor", *command, "--resume", "-o", str(out)]
    return result, {"step": key, "command": shlex.join(line),
                    "wall_time_s": time.perf_counter() - started,
                    "points_computed": _points(result)}


def _in_process(key: str, command: str, started: float) -> dict[str, Any]:
    return {"step": key, "command": command, "wall_time_s": time.perf_counter() - started,
            "points_computed": 0}


def fig2(ctx: StepContext) -> StepOutput:
    """Mesh stiffness and damping over three mesh periods at the operating point."""
    cfg, started = ctx.model.config, time.perf_counter()
    op = cfg.operating
    result = ctx.model.mesh(speed=op.speed, torque=op.torque, viscosity=cfg.lubricant.viscosity,
                            periods=3)
    k = np.asarray(result.dataset["mesh_stiffness"].values, dtype=float)
    c = np.asarray(result.dataset["mesh_damping"].values, dtype=float)
    data = {"speed_rpm": op.speed / RPM, "torque_N_m": op.torque,
            "stiffness_min": float(k.min()), "stiffness_mean": float(k.mean()),
            "stiffness_max": float(k.max()), "damping_min": float(c.min()),
            "damping_mean": float(c.mean()), "damping_max": float(c.max()),
            "correlation": float(np.corrcoef(k, c)[0, 1]) if k.std() > 0 and c.std() > 0
            else float("nan")}
    command = (f"gearrotor mesh {shlex.quote(ctx.model.source)} --speed {op.speed / RPM:.10g} "
               f"--torque {op.torque:.10g} --viscosity {cfg.lubricant.viscosity * 1e3:.10g} "
               "--periods 3")
    return StepOutput({"fig2": data},
                      {"fig2": FigureSource(result, "mesh_stiffness_damping", (result.dataset,))},
                      [_in_process("fig2_mesh", command, started)])


def fig4(ctx: StepContext) -> StepOutput:
    """The unbalance response of the first Bode node and its peak."""
    started = time.perf_counter()
    node = int(ctx.model.config.analysis.bode_nodes[0])
    result = ctx.model.bode(None, nodes=[node])
    peak = result.summary["nodes"][0]
    data = {"node": node, "peak_speed_rpm": plain(peak["peak_speed_rpm"]),
            "peak_amplitude_m": plain(peak["peak_amplitude_m"])}
    return StepOutput({"fig4": data},
                      {"fig4": FigureSource(result, f"bode_node{node}", (result.dataset,))},
                      [_in_process("fig4_bode", f"gearrotor bode {shlex.quote(ctx.model.source)}"
                                   f" --node {node}", started)])


def fig5(ctx: StepContext) -> StepOutput:
    """The signs of the influence chain by central differences of the composed mesh model."""
    from gearrotor.report.influence import influence_signs

    started, cfg = time.perf_counter(), ctx.model.config
    signs = influence_signs(cfg)
    data = {"speed_rpm": cfg.operating.speed / RPM, "torque_N_m": cfg.operating.torque,
            "viscosity_cP": cfg.lubricant.viscosity * 1e3,
            "links": [{"cause": s.link.cause, "effect": s.link.effect,
                       "expected": s.link.expected, "perturb": s.link.perturb,
                       "source": s.link.source, "sign": s.sign,
                       "derivative": s.derivative} for s in signs]}
    return StepOutput({"fig5": data}, {}, [_in_process(
        "fig5_influence", "gearrotor.report.influence.influence_signs (in this process)",
        started)])


#: The bifurcation cases of the paper: key, label, the API keywords [SI] and the options of
#: the equivalent command.
DIAGRAM_CASES: tuple[tuple[str, str, dict[str, float], tuple[str, ...]], ...] = (
    ("base", "5000 N m, 30 cP", {}, ()),
    ("viscosity_60", "5000 N m, 60 cP", {"viscosity": 60 * 1e-3}, ("--viscosity", "60")),
    ("torque_2500", "2500 N m, 30 cP", {"torque": 2500.0}, ("--torque", "2500")),
)


def diagram(case: str) -> Callable[[StepContext], StepOutput]:
    """The step of one bifurcation diagram (a case of :data:`DIAGRAM_CASES`)."""
    _, _, values, extra = next(c for c in DIAGRAM_CASES if c[0] == case)

    def step(ctx: StepContext) -> StepOutput:
        speeds = ctx.options.diagram_speeds
        result, call = _sweep(ctx, f"bifurcation_{case}", ("sweep.zarr",), [
            "bifurcation", ctx.model.source, "--speeds", speeds, "--lyapunov", *extra],
            lambda out, **ex: ctx.model.bifurcation(speeds, lyapunov=True, store=out / "sweep.zarr",
                                                    resume=True, **values, **ex))
        data = {"counts": result.summary["counts"],
                "chaotic_intervals": plain(result.summary["chaotic_intervals"]),
                **store_series(result.dataset)}
        figures = {f"bifurcation_{case}": FigureSource(result, "bifurcation", (result.dataset,)),
                   f"response_{case}": FigureSource(result, "response", (result.dataset,))}
        return StepOutput({f"bifurcation_{case}": data}, figures, [call])

    return step


def _bracket(text: str, scale: float) -> tuple[float, float]:
    low, high = (float(v) for v in text.split(":"))
    return low * scale, high * scale


def critical(kind: str) -> Callable[[StepContext], StepOutput]:
    """The step of the critical viscosity (``kind="viscosity"``) or torque map."""

    def step(ctx: StepContext) -> StepOutput:
        o, m = ctx.options, ctx.model
        if kind == "viscosity":
            args = ["critical-viscosity", m.source, "--viscosity-range", o.viscosity_range_cP]
            bracket, method = _bracket(o.viscosity_range_cP, 1e-3), m.critical_viscosity
        else:
            args = ["critical-torque", m.source, "--torque-range", o.torque_range_N_m]
            bracket, method = _bracket(o.torque_range_N_m, 1.0), m.critical_torque
        result, call = _sweep(ctx, f"critical_{kind}", ("critical.zarr",),
                              [*args, "--speeds", o.map_speeds],
                              lambda out, **ex: method(o.map_speeds, bracket, resume=True,
                                                       store=out / "critical.zarr", **ex))
        summary = plain(result.summary)
        data = {k: summary[k] for k in ("speeds_rpm", "critical", "status", "status_counts",
                                        "range", "unit", "runs", "chaotic_side",
                                        "expected_side", "warnings") if k in summary}
        figure = FigureSource(result, f"critical_{kind}", (result.dataset,))
        return StepOutput({f"critical_{kind}": data}, {f"critical_{kind}": figure}, [call])

    return step


def sensitivity(ctx: StepContext) -> StepOutput:
    """The chaotic speed range against the viscosity's and the torque's variation rates."""
    o = ctx.options
    rates = sorted({float(v) for v in o.variations.split(",")})
    result, call = _sweep(ctx, "sensitivity", ("viscosity/sweep.zarr", "torque/sweep.zarr"), [
        "sensitivity", ctx.model.source, "--speeds", o.map_speeds, "--variations",
        o.variations], lambda out, **ex: ctx.model.sensitivity(
            o.map_speeds, variations=rates, store=out, resume=True, **ex))
    summary = plain(result.summary)
    data = {"variations": summary["variations"],
            "base_chaotic_range_rpm": summary["base_chaotic_range_rpm"],
            "parameters": {name: {k: entry[k] for k in (
                "base_value", "unit", "values", "chaotic_range_rpm", "parameter_rate",
                "chaotic_range_rate")} for name, entry in summary["parameters"].items()}}
    figure = FigureSource(result, "sensitivity", tuple(result.stores.values()))
    return StepOutput({"sensitivity": data}, {"sensitivity": figure}, [call])


def compare(tag: str) -> Callable[[StepContext], StepOutput]:
    """The friction comparison with the continuous (``tag="continuous"``) or the paper's
    piecewise load sharing (``"paper"``)."""

    def step(ctx: StepContext) -> StepOutput:
        speeds, model, path = ctx.options.friction_speeds, ctx.model, ctx.model.source
        if tag == "paper":
            model = model.with_values(**{"tribology.load_sharing": "paper"})
            path = str(paper_load_sharing_config(path, ctx.data_dir))
        result, call = _sweep(ctx, f"compare_friction_{tag}", (
            "lubrication/sweep.zarr", "constant/sweep.zarr"), [
            "compare-friction", path, "--speeds", speeds],
            lambda out, **ex: model.compare_friction(speeds, store=out, resume=True, **ex))
        entry = {}
        for kind in ("lubrication", "constant"):
            series = store_series(result.stores[kind])
            entry[kind] = {k: series[k] for k in ("speeds_rpm", "flash_temperature_max",
                                                  "friction_coefficient_mean")}
        figure = FigureSource(result, "compare_friction", tuple(result.stores.values()))
        return StepOutput({f"compare_friction_{tag}": entry},
                          {f"compare_friction_{tag}": figure}, [call])

    return step


#: Every step of the report in its order: key, label, function, and whether it runs
#: sweeps (on the executor) or in this process only.
STEPS: tuple[tuple[str, str, Callable[[StepContext], StepOutput], bool], ...] = (
    ("fig2", "Fig. 2: mesh stiffness and damping", fig2, False),
    ("fig4", "Fig. 4b: Bode diagram of rotor 1", fig4, False),
    ("fig5", "Fig. 5: signs of the influence chain", fig5, False),
    *((f"bifurcation_{key}", f"Figs. 6-12: bifurcation diagram, {label}", diagram(key), True)
      for key, label, _, _ in DIAGRAM_CASES),
    ("critical_viscosity", "Fig. 10: critical viscosity", critical("viscosity"), True),
    ("critical_torque", "Fig. 13: critical torque", critical("torque"), True),
    ("sensitivity", "Fig. 14: sensitivity", sensitivity, True),
    ("compare_friction_continuous", "central claim: friction comparison, continuous load "
     "sharing", compare("continuous"), True),
    ("compare_friction_paper", "central claim: friction comparison, the paper's load sharing",
     compare("paper"), True),
)

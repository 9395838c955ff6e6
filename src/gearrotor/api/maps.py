"""The maps of a :class:`gearrotor.api.Model`: critical viscosity and torque, sensitivity,
operating map.

- ``critical_viscosity`` / ``critical_torque``: per speed (independent points), a scan of
  the range in log scale and a bisection of every class change (paper Figs. 10, 13);
- ``sensitivity``: the chaotic speed range Q and its variation rate against the
  viscosity's and the torque's (paper Fig. 14), one speed sweep per parameter value;
- ``operating_map``: every criterion's margin over speed x torque x viscosity
  (docs/operating-maps.md).

The run keywords (``transient``, ``record``, ``steps_per_period``, ``section``,
``store``, ``resume``, ``executor``, ``workers``, ``timeout``, ``progress``) are those of
:func:`gearrotor.api.sweeps.sweep`.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from gearrotor.api.results import Result
from gearrotor.api.sweeps import (
    _runs,
    base_model,
    point_options,
    run_points,
    speed_axis,
    sweep,
    timing,
)
from gearrotor.api.units import InputError, as_si

__all__ = ["critical_torque", "critical_viscosity", "operating_map", "sensitivity"]


def _critical_summary(ds, *, scale: float, display: str, expected_side: str,
                      elapsed: float | None, computed: int | None) -> dict[str, Any]:
    from gearrotor.analysis.critical import CHAOTIC_SIDES, OUTCOMES, STATUSES, outcome_of_class
    from gearrotor.analysis.gear_sweep import LABELS

    done = np.asarray(ds["done"].values, dtype=bool)
    speeds = np.asarray(ds["speed"].values, dtype=float) * 30.0 / np.pi
    status = np.asarray(ds["status"].values)
    side = np.asarray(ds["chaotic_side"].values)
    runs_class = np.asarray(ds["evaluated_class"].values)
    classes = runs_class[done].ravel()
    counts = {label: int(np.count_nonzero(classes == i)) for i, label in enumerate(LABELS)}
    # A speed shows chaos when one of its runs is chaotic (or diverged), undetermined
    # runs when one of them is: the two lists are apart, so undetermined is never safe.
    chaotic_codes = [i for i, c in enumerate(LABELS) if outcome_of_class(c) == "chaotic"]
    chaos_found = done & np.isin(runs_class, chaotic_codes).any(axis=-1)
    unknown_found = done & (runs_class == LABELS.index("undetermined")).any(axis=-1)
    intervals = [{"start": float(speeds[a]), "stop": float(speeds[b])}
                 for a, b in _runs(chaos_found)]
    unknown = [{"start": float(speeds[a]), "stop": float(speeds[b])}
               for a, b in _runs(unknown_found)]

    def shown(name):
        values = np.asarray(ds[name].values, dtype=float) * scale
        return [float(v) if d else None for v, d in zip(values, done, strict=True)]

    def label(codes, names, k):
        return names[codes[k]] if done[k] and 0 <= codes[k] < len(names) else None

    boundaries = []
    for k in range(done.size):
        count = int(ds["n_boundaries"].values[k]) if done[k] else 0
        boundaries.append([
            {"low": float(ds["boundary_low"].values[k, j]) * scale,
             "high": float(ds["boundary_high"].values[k, j]) * scale,
             "below": OUTCOMES[int(ds["boundary_below"].values[k, j])],
             "above": OUTCOMES[int(ds["boundary_above"].values[k, j])]}
            for j in range(count)] if done[k] else None)
    summary: dict[str, Any] = {
        "points": int(done.size), "points_done": int(done.sum()),
        "speeds_rpm": speeds.tolist(), "unit": display,
        "critical": shown("critical"), "bracket_low": shown("bracket_low"),
        "bracket_high": shown("bracket_high"), "safe_limit": shown("safe_limit"),
        "status": [label(status, STATUSES, k) for k in range(done.size)],
        "chaotic_side": [label(side, CHAOTIC_SIDES, k) for k in range(done.size)],
        "expected_side": expected_side,
        "monotone": [bool(m) if d else None for m, d in zip(ds["monotone"].values, done,
                                                            strict=True)],
        "resolved": [bool(m) if d else None for m, d in zip(ds["resolved"].values, done,
                                                            strict=True)],
        "boundaries": boundaries,
        "status_counts": {name: int(np.count_nonzero(done & (status == i)))
                          for i, name in enumerate(STATUSES)},
        "counts": counts, "chaotic_intervals": intervals,
        "undetermined_intervals": unknown,
        "runs": int(np.asarray(ds["n_evaluations"].values)[done].sum()),
        "code_version": ds.attrs.get("code_version", ""),
    }
    summary["warnings"] = _critical_warnings(summary)
    if elapsed is not None:
        summary |= timing(elapsed, computed)
    return summary


_SIDES_SEEN = ("below", "above")


def _critical_warnings(summary: dict[str, Any]) -> list[str]:
    """One line per speed whose verdict is not a plain one-sided boundary as expected."""
    lines = []
    expected = summary["expected_side"]
    for k, rpm in enumerate(summary["speeds_rpm"]):
        state, side = summary["status"][k], summary["chaotic_side"][k]
        if state is None:
            continue
        at = f"{rpm:.0f} rpm"
        changes = ", ".join(f"{b['below']}->{b['above']} in {b['low']:.4g}-{b['high']:.4g} "
                            f"{summary['unit']}" for b in summary["boundaries"][k])
        if state == "non_monotone":
            lines.append(f"{at}: outcome not monotone in the range (chaos {side}); "
                         f"class changes: {changes}")
        elif state == "undetermined":
            lines.append(f"{at}: undetermined runs, not counted as safe"
                         + (f"; class changes: {changes}" if changes else ""))
        elif side in _SIDES_SEEN and side != expected:
            lines.append(f"{at}: chaos lies {side} the boundary, not {expected} as expected")
        if summary["resolved"][k] is False:
            lines.append(f"{at}: the runs per speed ran out before every class change was "
                         f"within the tolerance (raise --max-runs)")
    return lines




def _critical(model, speeds, *, parameter: str, unit: str, low: float, high: float,
              expected_side: str, tolerance: float, scan_points: int, max_runs: int,
              scale: float, display: str, y_label: str, figure: str, torque=None,
              viscosity=None, transient=300, record=200, steps_per_period=None,
              section="mesh_period", store=None, resume=False, executor="serial",
              workers=None, timeout=10.0, progress=False) -> Result:
    from gearrotor.analysis import critical
    from gearrotor.analysis.sweep import SweepPlan

    if not 0 < tolerance < 1:
        raise InputError(f"tolerance must be in (0, 1), got {tolerance!r}", key="tolerance",
                         value=tolerance)
    if not 2 <= scan_points <= max_runs:
        raise InputError(f"need 2 <= scan_points <= max_runs, got {scan_points} and "
                         f"{max_runs}: scan at least the two ends, and allow at least as "
                         "many runs per speed as the scan makes", key="scan_points",
                         value=scan_points)
    if not (math.isfinite(low) and math.isfinite(high) and 0 < low < high):
        raise InputError(f"the range must be finite 0 < low < high, got {low!r}, {high!r}",
                         key="range", value=(low, high))
    axis = speed_axis(speeds)
    base = base_model(model, torque, viscosity)
    point = point_options(base.config, steps_per_period=steps_per_period, transient=transient,
                          record=record, section=section, lyapunov=True)
    options = critical.CriticalOptions(parameter=parameter, low=low, high=high,
                                       expected_side=expected_side, point=point,
                                       relative_tolerance=tolerance, scan_points=scan_points,
                                       max_evaluations=max_runs, unit=unit)
    run, ds = run_points(base, SweepPlan((axis,)), critical.point_function(options),
                         critical.critical_schema(options), store=store,
                         store_name="critical.zarr",
                         code_version=critical.code_version(options), resume=resume,
                         executor=executor, workers=workers, timeout=timeout,
                         progress=progress)
    summary = _critical_summary(ds, scale=scale, display=display, expected_side=expected_side,
                                elapsed=run.elapsed, computed=run.n_computed)
    summary |= {"parameter": parameter, "range": [low * scale, high * scale],
                "relative_tolerance": tolerance, "scan_points": scan_points,
                "max_runs": max_runs,
                "store": str(run.store_path) if store is not None else None,
                "executor": run.executor, "workers": run.workers,
                "points_computed": run.n_computed, "points_skipped": run.n_skipped}

    def draw():
        from gearrotor.plots.critical import plot_critical_map

        return {figure: plot_critical_map(ds, scale=scale, y_label=y_label,
                                          expected_side=expected_side)}

    return Result(figure, ds, summary, draw)


def critical_viscosity(model, speeds: Any, viscosity_range: tuple[Any, Any], *,
                       tolerance: float = 0.05, scan_points: int = 5, max_runs: int = 24,
                       torque: Any = None, **run: Any) -> Result:
    """Per speed, the viscosity where chaos ends (``gearrotor critical-viscosity``, Fig. 10).

    Parameters
    ----------
    speeds : str or array
        ``"START:STOP:N"`` in rpm or speeds [rad/s].
    viscosity_range : (low, high)
        The bracket searched at each speed [Pa s] (or quantities, ``("5 cP", "100 cP")``).
    tolerance : float
        Relative width at which each class change is located [-].
    scan_points, max_runs : int
        Values of the first scan (ends included) and runs per speed at most.
    torque : float, quantity or str, optional
        Mean pinion torque [N m] (default: the configuration).

    Returns
    -------
    Result
        Per speed ``critical`` [cP], ``status``, ``chaotic_side`` (the paper expects chaos
        below), brackets, boundaries; figure ``critical_viscosity``.
    """
    low, high = (as_si(v, "viscosity", name="viscosity_range") for v in viscosity_range)
    return _critical(model, speeds, parameter="lubricant.viscosity", unit="Pa s", low=low,
                     high=high, expected_side="below", tolerance=tolerance,
                     scan_points=scan_points, max_runs=max_runs, scale=1e3, display="cP",
                     y_label="critical viscosity [cP]", figure="critical_viscosity",
                     torque=torque, **run)


def critical_torque(model, speeds: Any, torque_range: tuple[Any, Any], *,
                    rated_torque: Any = None, tolerance: float = 0.05, scan_points: int = 5,
                    max_runs: int = 24, viscosity: Any = None, **run: Any) -> Result:
    """Per speed, the torque where chaos starts, / rated (``gearrotor critical-torque``, Fig. 13).

    ``torque_range``: the bracket [N m]; ``rated_torque`` [N m] (default:
    ``analysis.rated_torque``) divides the values of the summary and the figure
    (dimensionless); ``viscosity`` [Pa s] (default: the configuration).  The other
    keywords as :func:`critical_viscosity`.  The paper expects chaos above.
    """
    low, high = (as_si(v, "torque", name="torque_range") for v in torque_range)
    rated = (model.config.analysis.rated_torque if rated_torque is None
             else as_si(rated_torque, "torque", name="rated_torque"))
    if not (rated and np.isfinite(rated) and rated > 0):
        raise InputError(f"analysis.rated_torque must be > 0 N m, got {rated!r}: give "
                         "rated_torque", key="rated_torque", value=rated)
    return _critical(model, speeds, parameter="operating.torque", unit="N m", low=low,
                     high=high, expected_side="above", tolerance=tolerance,
                     scan_points=scan_points, max_runs=max_runs, scale=1.0 / rated,
                     display="x rated torque",
                     y_label=f"critical torque / rated torque ({rated:g} N m) [-]",
                     figure="critical_torque", viscosity=viscosity, **run)


_SENSITIVITY_PATHS = {"viscosity": ("lubricant.viscosity", "Pa s", "cP", 1e3),
                      "torque": ("operating.torque", "N m", "N m", 1.0)}


def sensitivity_variations(value: Any, *, name: str = "variations") -> list[float]:
    """The variation rates of :func:`sensitivity`, each in (0, 1), sorted, each once.

    ``value``: a sequence of rates or their text ``"R1,R2,..."``; ``name`` is what an
    :class:`InputError` calls it (the option of the command line, ``--variations``).

    >>> sensitivity_variations("0.4, 0.2")
    [0.2, 0.4]
    """
    try:
        rates = sorted({float(v) for v in (value.split(",") if isinstance(value, str)
                                           else value)})
    except ValueError:
        raise InputError(f"{name} must be rates like 0.1,0.2,0.3, got {value!r}", key=name,
                         value=value) from None
    if not rates or any(not (0 < v < 1) for v in rates):
        raise InputError(f"{name} must be rates in (0, 1), got {value!r}", key=name,
                         value=value)
    return rates


def sensitivity_parameters(value: Any, *, name: str = "parameters") -> list[str]:
    """The parameters :func:`sensitivity` varies: ``viscosity`` and/or ``torque``, each once.

    ``value``: a sequence of names or their text ``"viscosity,torque"``; ``name`` is what
    an :class:`InputError` calls it (the option of the command line, ``--parameters``).

    >>> sensitivity_parameters("viscosity, torque")
    ['viscosity', 'torque']
    """
    names = ([p.strip() for p in value.split(",") if p.strip()] if isinstance(value, str)
             else list(value))
    if (not names or any(n not in _SENSITIVITY_PATHS for n in names)
            or len(set(names)) != len(names)):
        raise InputError(f"{name} must list viscosity and/or torque, got {value!r}",
                         key=name, value=value)
    return names


def sensitivity(model, speeds: Any, *, variations: tuple[float, ...] = (0.2, 0.4),
                parameters: tuple[str, ...] = ("viscosity", "torque"),
                store: str | Path | None = None, **run: Any) -> Result:
    """Chaotic speed range Q and its variation rate against |Δη/η0| and |ΔM/M| (Fig. 14).

    Parameters
    ----------
    speeds : str or array
        At least two speeds: ``"START:STOP:N"`` in rpm or speeds [rad/s].
    variations : sequence of float
        Variation rates |Δp/p0| in (0, 1) of each parameter, applied down and up [-].
    parameters : sequence of {"viscosity", "torque"}
        The parameters varied.
    store : str or Path, optional
        A directory holding one store per parameter (``viscosity/sweep.zarr``...).
    **run
        The keywords of :func:`gearrotor.api.sweeps.sweep` (torque, viscosity,
        transient, record, executor...); each point estimates the Lyapunov exponent.

    Returns
    -------
    Result
        Per parameter the values, Q [rpm] (and its upper bound with undetermined
        speeds), the rates; ``note`` when |ΔQ/Q| is undefined or bounded; figure
        ``sensitivity``.
    """
    from gearrotor.analysis.sensitivity import (
        sweep_speed_ranges,
        variation_rate_bounds,
        variation_rates,
    )
    from gearrotor.analysis.sweep import SweepAxis

    started = time.perf_counter()
    rates = sensitivity_variations(variations)
    names = sensitivity_parameters(parameters)
    axis = speed_axis(speeds)
    if len(axis) < 2:
        raise InputError(f"sensitivity needs N >= 2 speeds, got {speeds!r}: Q is the number "
                         "of chaotic speeds times the grid step, which one speed does not "
                         "have (run a bifurcation for one speed)", key="speeds", value=speeds)
    run.pop("lyapunov", None)
    base = base_model(model, run.pop("torque", None), run.pop("viscosity", None))
    summary: dict[str, Any] = {"speeds_rpm": [v * 30 / np.pi for v in axis.values],
                               "variations": rates, "parameters": {}}
    series, bounds, base_q, stores, results = {}, {}, {}, {}, {}
    for name in names:
        path, unit, display, scale = _SENSITIVITY_PATHS[name]
        p0 = float(base.config.lubricant.viscosity if name == "viscosity"
                   else base.config.operating.torque)
        values = sorted({p0} | {p0 * (1 - r) for r in rates} | {p0 * (1 + r) for r in rates})
        p_axis = SweepAxis(path, tuple(values), unit=unit, display_unit=display, name=name)
        result = sweep(base, axis, p_axis, lyapunov=True, store=None if store is None
                       else Path(store) / name / "sweep.zarr", **run)
        ds = stores[name] = result.dataset
        results[name] = result
        _, measured = sweep_speed_ranges(ds, name)
        q = np.array([m.chaotic for m in measured])
        q_upper = np.array([m.upper for m in measured])
        rate_p, rate_q = variation_rates(values, q, p0)
        rate_low, rate_high = variation_rate_bounds(values, q, q_upper, p0)
        base_q[name] = float(q[values.index(p0)])
        label = f"{name} |Δ{'η/η0' if name == 'viscosity' else 'M/M'}|"
        series[label] = (rate_p, rate_q)
        bounds[label] = (rate_low, rate_high)
        summary["parameters"][name] = {
            "base_value": p0 * scale, "unit": display,
            "values": [v * scale for v in values], "chaotic_range_rpm": q.tolist(),
            "undetermined_range_rpm": [m.undetermined for m in measured],
            "diverged_range_rpm": [m.diverged for m in measured],
            "chaotic_range_upper_rpm": q_upper.tolist(),
            "chaotic_range_is_bound": [m.is_bound for m in measured],
            "parameter_rate": rate_p.tolist(), "chaotic_range_rate": rate_q.tolist(),
            "chaotic_range_rate_low": rate_low.tolist(),
            "chaotic_range_rate_high": rate_high.tolist(),
            "chaotic_intervals": result.summary["chaotic_intervals"],
            "counts": result.summary["counts"], "store": result.summary["store"],
            "wall_time_s": result.summary.get("wall_time_s"),
        }
    summary["base_chaotic_range_rpm"] = base_q
    notes = []
    if not any(base_q.values()):
        notes.append("no chaotic speed at the base parameters: Q = 0, so the variation "
                     "rate |ΔQ/Q| is undefined (NaN); the chart says so")
    bound = [name for name, e in summary["parameters"].items()
             if any(e["chaotic_range_is_bound"])]
    if bound:
        notes.append(f"undetermined or diverged speeds in the {' and '.join(bound)} sweeps: "
                     f"Q counts the chaotic speeds only and is a lower bound (the chaotic "
                     f"range lies in [chaotic_range_rpm, chaotic_range_upper_rpm]); "
                     f"|ΔQ/Q| lies in [chaotic_range_rate_low, chaotic_range_rate_high]")
    if notes:
        summary["note"] = "; ".join(notes)
    points = sum(len(e["values"]) for e in summary["parameters"].values()) * len(axis.values)
    summary |= timing(time.perf_counter() - started, points)
    ds = xr.Dataset({
        f"{name}_chaotic_range": xr.Variable(
            (f"{name}_value",), np.asarray(entry["chaotic_range_rpm"]), {"units": "rpm"})
        for name, entry in summary["parameters"].items()}).assign_coords({
            f"{name}_value": (f"{name}_value", np.asarray(entry["values"]),
                              {"units": entry["unit"]})
            for name, entry in summary["parameters"].items()})

    def draw():
        from gearrotor.plots.critical import plot_sensitivity

        return {"sensitivity": plot_sensitivity(series, bounds=bounds)}

    return Result("sensitivity", ds, summary, draw, {"stores": stores, "results": results})


def parse_values(text: Any, *, name: str, unit: str) -> list[float]:
    """``"START:STOP:N"`` (N values, ends included), ``"V1,V2,..."``, one value or a sequence;
    finite, > 0, distinct; sorted.

    >>> parse_values("2500:10000:4", name="torques", unit="N m")
    [2500.0, 5000.0, 7500.0, 10000.0]
    >>> parse_values("30, 60", name="viscosities", unit="cP")
    [30.0, 60.0]
    """
    if not isinstance(text, str):
        values = [float(v) for v in np.atleast_1d(np.asarray(text, dtype=float))]
    else:
        text = text.strip()
        hint = f"{name} must be START:STOP:N or V1,V2,... in {unit}, e.g. "
        hint += "2500:10000:4" if unit == "N m" else "20,30,60"
        try:
            if ":" in text:
                parts = text.split(":")
                if len(parts) != 3:
                    raise ValueError
                start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
                if count < 2 or not stop > start:
                    raise InputError(f"{name} START:STOP:N needs START < STOP and N >= 2, "
                                     f"got {text!r}", key=name, value=text)
                values = np.linspace(start, stop, count).tolist()
            else:
                values = [float(v) for v in text.split(",")]
        except ValueError as err:
            if isinstance(err, InputError):
                raise
            raise InputError(f"{hint}, got {text!r}", key=name, value=text) from None
    if not all(math.isfinite(v) and v > 0 for v in values):
        raise InputError(f"{name} values must be finite and > 0 {unit}, got {text!r}",
                         key=name, value=text)
    if len(set(values)) != len(values):
        raise InputError(f"{name} values must be distinct, got {text!r}", key=name,
                         value=text)
    return sorted(values)


def operating_map_json(summary: dict[str, Any]) -> dict[str, Any]:
    """The ``--json`` object of an operating map's summary (the keys of docs/operating-maps.md:
    criteria, speeds_rpm, torques_N_m, viscosities_Pa_s, margins, dynamic_factor,
    iso_resonance_speed_rpm, iso_main_resonance_range_rpm, envelope, warnings,
    wall_time_s)."""
    from gearrotor.analysis.operating_map_summary import operating_map_json as as_json

    return as_json(summary)


def operating_map_result(ds, summary: dict[str, Any]) -> Result:
    """The :class:`Result` of an operating map's dataset (its figures drawn from it)."""
    def draw():
        from gearrotor.analysis.operating_map import CRITERIA
        from gearrotor.analysis.operating_map_summary import critical_curves
        from gearrotor.plots.operating_map import (
            plot_criterion_map,
            plot_critical_curves,
            plot_envelope_map,
        )

        data = ds.transpose("viscosity", "torque", "speed", ...)
        figures = {"opmap_envelope": plot_envelope_map(data)}
        figures |= {f"opmap_{c.name}": plot_criterion_map(data, c.name) for c in CRITERIA}
        figures["opmap_critical_torque"] = plot_critical_curves(critical_curves(data, "torque"))
        if data.sizes["viscosity"] > 1:
            figures["opmap_critical_viscosity"] = plot_critical_curves(
                critical_curves(data, "viscosity"))
        return figures

    return Result("operating_map", ds, summary, draw)


def operating_map(model, speeds: Any, *, torques: Any = None, viscosities: Any = None,
                  transient: Any = 300, record: Any = 200, steps_per_period: int | None = None,
                  section: str = "mesh_period", lyapunov: bool = True,
                  store: str | Path | None = None, resume: bool = False,
                  executor: str = "serial", workers: int | None = None,
                  timeout: float = 10.0, progress: bool = False) -> Result:
    """Every criterion's margin over speed x torque x viscosity (``gearrotor operating-map``).

    Parameters
    ----------
    speeds : str or array
        ``"START:STOP:N"`` in rpm or speeds [rad/s].
    torques : str or sequence, optional
        ``"START:STOP:N"`` or ``"T1,T2,..."`` in N m, or values [N m] (default: the
        configured torque).
    viscosities : str or sequence, optional
        ``"START:STOP:N"`` or ``"V1,V2,..."`` in cP, or values [Pa s] or quantities
        (default: the configured viscosity).
    **run
        The run keywords of :func:`gearrotor.api.sweeps.sweep` (independent points).

    Returns
    -------
    Result
        The summary of
        :func:`gearrotor.analysis.operating_map_summary.operating_map_summary`
        (ISO 6336-1 resonance speed, the envelope's unacceptable intervals and their
        governing criterion, costs); figures ``opmap_envelope``, ``opmap_<criterion>``,
        ``opmap_critical_torque`` (and ``opmap_critical_viscosity``).
    """
    from gearrotor.analysis import operating_map as om
    from gearrotor.analysis.sweep import SweepPlan, check_axes, sweep_axis

    started = time.perf_counter()
    cfg = model.config
    speed = speed_axis(speeds)
    torque_values = ([cfg.operating.torque] if torques is None
                     else parse_values(torques, name="torques", unit="N m"))
    if viscosities is None:
        viscosity_values = [cfg.lubricant.viscosity * 1e3]
    elif isinstance(viscosities, str):
        viscosity_values = parse_values(viscosities, name="viscosities", unit="cP")
    else:  # SI values [Pa s] or quantities
        viscosity_values = parse_values(
            [as_si(v, "viscosity", name="viscosities") * 1e3 for v in viscosities],
            name="viscosities", unit="cP")
    axes = (sweep_axis("lubricant.viscosity", viscosity_values, unit="cP"),
            sweep_axis("operating.torque", torque_values, unit="N m"), speed)
    plan = SweepPlan(axes)
    check_axes(cfg, plan)
    options = point_options(cfg, steps_per_period=steps_per_period, transient=transient,
                            record=record, section=section, lyapunov=lyapunov)
    run, ds = run_points(model, plan, om.point_function(cfg, options, model.system),
                         om.operating_map_schema(cfg, model.system), store=store,
                         store_name="operating_map.zarr", code_version=om.code_version(options),
                         resume=resume, executor=executor, workers=workers, timeout=timeout,
                         progress=progress)
    from gearrotor.analysis.operating_map_summary import operating_map_summary

    summary = operating_map_summary(ds)
    summary |= {"store": str(run.store_path) if store is not None else None,
                "executor": run.executor, "workers": run.workers,
                "points_computed": run.n_computed, "points_skipped": run.n_skipped,
                "sweep_time_s": run.elapsed, "wall_time_s": time.perf_counter() - started}
    return operating_map_result(ds, summary)

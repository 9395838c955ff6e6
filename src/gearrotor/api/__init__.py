"""The public Python API of gearrotor: a configuration file as a model, analyses as methods.

>>> import gearrotor as gr
>>> m = gr.load("examples/caes_expander.toml")
>>> r = m.campbell(speeds="0:25000:26")  # doctest: +SKIP
>>> round(r.first_critical_speed_rpm)  # doctest: +SKIP
15327

Everything listed in ``__all__`` here (and re-exported by :mod:`gearrotor`) is the
stable surface, documented in docs/api.md; every other module of the package is
internal and may change.
"""

import importlib as _importlib

#: Where each public name is defined; loaded on first use, so that importing the API (and
#: the command line, which imports it) does not load xarray, Dask and Numba up front.
_SOURCES = {
    "AnalysisError": "gearrotor.api.errors",
    "ConfigError": "gearrotor.api.errors",
    "ConfigWarning": "gearrotor.api.errors",
    "InputError": "gearrotor.api.units",
    "SimulationError": "gearrotor.api.errors",
    "StoreMismatchError": "gearrotor.api.errors",
    "SweepError": "gearrotor.api.errors",
    "SweepPointError": "gearrotor.api.errors",
    "operating_map_json": "gearrotor.api.maps",
    "parse_values": "gearrotor.api.maps",
    "sensitivity_parameters": "gearrotor.api.maps",
    "sensitivity_variations": "gearrotor.api.maps",
    "Model": "gearrotor.api.model",
    "load": "gearrotor.api.model",
    "Result": "gearrotor.api.results",
    "reproduce_presets": "gearrotor.api.runs",
    "mesh_periods": "gearrotor.api.sweeps",
    "parse_axis": "gearrotor.api.sweeps",
    "point_cost": "gearrotor.api.sweeps",
    "speed_axis": "gearrotor.api.sweeps",
    "store_result": "gearrotor.api.sweeps",
    "RPM": "gearrotor.api.units",
    "as_si": "gearrotor.api.units",
    "speed_grid": "gearrotor.api.units",
    "SpeedProfile": "gearrotor.integrate.profile",
    "linear_ramp": "gearrotor.integrate.profile",
    "stepped_profile": "gearrotor.integrate.profile",
    "RunupOptions": "gearrotor.integrate.runup",
}

__all__ = [
    "RPM",
    "AnalysisError",
    "ConfigError",
    "ConfigWarning",
    "InputError",
    "Model",
    "Result",
    "RunupOptions",
    "SimulationError",
    "SpeedProfile",
    "StoreMismatchError",
    "SweepError",
    "SweepPointError",
    "as_si",
    "linear_ramp",
    "load",
    "mesh_periods",
    "open_store",
    "operating_map_json",
    "parse_axis",
    "parse_values",
    "point_cost",
    "reproduce_presets",
    "sensitivity_parameters",
    "sensitivity_variations",
    "speed_axis",
    "speed_grid",
    "stepped_profile",
    "store_result",
]


def open_store(path):
    """The dataset of a sweep store (``sweep.zarr``, ``operating_map.zarr``...), loaded.

    Raises :class:`SweepError` for a path that is not a finished or partial store.
    """
    from gearrotor.io.store import open_sweep

    return open_sweep(path).load()


def __getattr__(name: str):
    if name in _SOURCES:
        value = getattr(_importlib.import_module(_SOURCES[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'gearrotor.api' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))

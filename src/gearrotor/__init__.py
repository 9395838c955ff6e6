"""gearrotor: nonlinear dynamics of geared two-rotor systems.

The public API (docs/api.md): ``gearrotor.load(path, **overrides)`` returns a
:class:`~gearrotor.api.Model` whose methods are the commands (``check``, ``modes``,
``campbell``, ``bode``, ``mesh``, ``simulate``, ``bifurcation``, ``sweep``,
``compare_friction``, ``critical_viscosity``, ``critical_torque``, ``sensitivity``,
``operating_map``, ``runup``, ``runup_rates``, ``reproduce``), each returning a
:class:`~gearrotor.api.Result` (an xarray Dataset, its summary numbers, its figures).
The names are loaded on first use, so ``import gearrotor`` stays light.
"""

import os as _os

# The models are small (a few hundred DOFs): multithreaded BLAS only adds
# contention on shared machines (measured 100x slower Campbell diagrams on 2
# cores).  A user's own setting wins; parallelism comes from the sweep workers.
for _name in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OMP_NUM_THREADS"):
    _os.environ.setdefault(_name, "1")

__version__ = "0.1.0"

#: The names of the public API (those of :mod:`gearrotor.api`).
__all__ = [
    "RPM", "AnalysisError", "ConfigError", "ConfigWarning", "InputError", "Model", "Result",
    "RunupOptions", "SimulationError", "SpeedProfile", "StoreMismatchError", "SweepError",
    "SweepPointError", "as_si", "linear_ramp", "load", "mesh_periods", "open_store",
    "operating_map_json", "parse_axis", "parse_values", "point_cost", "reproduce_presets",
    "sensitivity_parameters", "sensitivity_variations", "speed_axis",
    "speed_grid", "stepped_profile", "store_result",
]


def __getattr__(name: str):
    # Loaded on first use, by name: modules below the API (io.store reads __version__)
    # import this package, and must not pull the API (and with it every layer) in.
    if name in __all__:
        import importlib

        return getattr(importlib.import_module("gearrotor.api"), name)
    raise AttributeError(f"module 'gearrotor' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))

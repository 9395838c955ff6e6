"""Coupling hooks: how the mesh parameters of step n+1 follow from the state of step n.

A hook is a compiled (numba ``@njit``) function with the signature documented in
``gearrotor.kernels.hooks``; :class:`CouplingHook` bundles it with its constant data. The
engine calls it once per step (``lagged``) or repeatedly until the tooth force converges
(``fixed_point``), in the compiled kernels and in the NumPy reference alike.
"""

from dataclasses import dataclass, field

import numpy as np

from gearrotor.integrate.arrays import real_array
from gearrotor.kernels import hooks as _hooks


@dataclass(frozen=True, eq=False)
class CouplingHook:
    """A compiled coupling hook with its constant parameters and initial state.

    Parameters
    ----------
    function
        numba dispatcher ``hook(tooth_force, deflection, deflection_rate, phase_index,
        half_backlash, params, tables, state, new_state, out)``.
    params
        Constant float parameters handed to the hook [mixed units, hook-defined].
    initial_state
        Initial persistent state of the hook (e.g. bulk temperatures) [hook-defined].
    name
        Short label used in results and error messages.
    """

    function: object
    params: np.ndarray = field(default_factory=lambda: np.zeros(0))
    initial_state: np.ndarray = field(default_factory=lambda: np.zeros(0))
    name: str = "custom"

    def __post_init__(self):
        if not hasattr(self.function, "py_func"):
            raise TypeError(
                f"CouplingHook.function must be a numba @njit function, got "
                f"{type(self.function).__name__}; decorate the hook with @numba.njit"
            )
        object.__setattr__(self, "params", real_array(self.params, name="params", ndim=1))
        object.__setattr__(
            self, "initial_state",
            real_array(self.initial_state, name="initial_state", ndim=1),
        )


def no_coupling():
    """Constant backlash, no thermal factor, no friction (the ``none`` hook)."""
    return CouplingHook(function=_hooks.coupling_none, name="none")


def constant_friction(coefficient):
    """Friction weights a_k = coefficient * friction_weights[k, j] (the ``constant_friction`` hook).

    Parameters
    ----------
    coefficient
        Constant friction coefficient mu [-].
    """
    if not np.isfinite(coefficient):
        raise ValueError(f"friction coefficient must be finite, got {coefficient}")
    return CouplingHook(
        function=_hooks.coupling_constant_friction,
        params=np.array([float(coefficient)]),
        name="constant_friction",
    )

"""gearrotor.integrate: the physics-free time-integration engine.

Newmark (average acceleration by default) for M q'' + C q' + K q = f_ext - P (w + u)
with one backlash element along w, phase tables, harmonic forcing and a compiled coupling
hook; a NumPy reference and two compiled kernels (modal, dense). See docs/numerics.md.
"""

from gearrotor.integrate.coupling import CouplingHook, constant_friction, no_coupling
from gearrotor.integrate.engine import (
    METHODS,
    PreparedProblem,
    VectorAdvance,
    advance,
    integrate,
    make_advance,
    prepare,
)
from gearrotor.integrate.errors import SimulationError, StaticEquilibriumError
from gearrotor.integrate.newmark import MeshStepSolution, solve_mesh_step
from gearrotor.integrate.problem import HarmonicForcing, MeshOscillatorProblem, MeshStructure
from gearrotor.integrate.recording import IntegrationResult, Recording, RunDiagnostics, Samples
from gearrotor.integrate.state import (
    MeshState,
    initial_state,
    state_from_vector,
    state_layout,
)
from gearrotor.integrate.statics import static_equilibrium

__all__ = [
    "METHODS", "CouplingHook", "HarmonicForcing", "IntegrationResult", "MeshOscillatorProblem",
    "MeshStructure",
    "MeshState", "MeshStepSolution", "PreparedProblem", "Recording", "RunDiagnostics",
    "Samples", "SimulationError", "StaticEquilibriumError", "VectorAdvance", "advance",
    "constant_friction",
    "initial_state", "integrate", "make_advance", "no_coupling", "prepare",
    "solve_mesh_step", "state_from_vector", "state_layout", "static_equilibrium",
]

"""Fast paths of the modal kernel against the plain paths and the NumPy reference.

The modal kernel has one sweep per number of friction inputs (none, up to three, up to
MAX_FUSED_FRICTION: kernels.modal_update compiled for 1, 4 and 5 inputs, and for the run-up
kernel's 8), compiled with fastmath 'reassoc' and 'contract' (FMA): the engine picks
the three-input kernel for problems with at most three friction directions (the gear-rotor
models have exactly three).  Each path must equal the NumPy reference to 1e-9 relative (the
engine's tolerance, tests/test_kernel.py), and the three-input kernel must equal the
four-input kernel (zero rows for the unused input) to round-off on the same packed model.
"""

import dataclasses

import numpy as np
import pytest

from gearrotor.integrate import Recording, engine, integrate, prepare, static_equilibrium
from gearrotor.integrate import eigenbasis as eigen
from gearrotor.integrate.recording import Schedule
from gearrotor.integrate.synthetic import synthetic_geared_problem
from gearrotor.kernels.modal import MAX_FUSED_FRICTION
from gearrotor.kernels.modal_update import ROW_A, ROW_G, ROW_W, ROW_WV, modal_update
from gearrotor.kernels.specialize import kernel_set

N_STEPS = 2000
DOFS = (0, 2, 5, 14)


def _friction_problem(n_friction, *, rattling):
    """The synthetic geared problem with constant friction along ``n_friction`` directions.

    Directions 0-2 are the synthetic ones (translation, torsion of each gear); a fourth is
    a translation of the other gear pair orthogonal to the first, with its own weight table.
    """
    options = (dict(torque=50.0, torque_fluctuation=600.0) if rattling
               else dict(torque=400.0, torque_fluctuation=0.0))
    base = synthetic_geared_problem(friction=0.05, **options)
    directions = base.friction_directions
    weights = base.friction_weights
    extra = np.roll(directions[0], 1)
    directions = np.vstack([directions, extra])[:n_friction]
    weights = np.vstack([weights, 0.5 * weights[0]])[:n_friction]
    return dataclasses.replace(base, friction_directions=directions, friction_weights=weights)


def _relative(a, b):
    worst = 0.0
    for name in ("deflection", "deflection_rate", "tooth_force", "displacement", "velocity"):
        x, y = getattr(a.samples, name), getattr(b.samples, name)
        scale = np.max(np.abs(y), axis=0)
        worst = max(worst, float(np.max(np.abs(x - y) / np.where(scale > 0, scale, 1.0))))
    return worst


@pytest.mark.parametrize("rattling", [False, True])
@pytest.mark.parametrize("n_friction", [1, 3, MAX_FUSED_FRICTION])
def test_friction_sweeps_match_reference(n_friction, rattling):
    """Modal kernel (1, 3 inputs: three-input sweep; 4: four-input) == reference to 1e-9."""
    problem = _friction_problem(n_friction, rattling=rattling)
    start = static_equilibrium(problem)
    record = Recording(dofs=DOFS, poincare_strides=(64,))
    reference = integrate(problem, initial_state=start, n_steps=N_STEPS, record=record,
                          method="reference")
    result = integrate(problem, initial_state=start, n_steps=N_STEPS, record=record)
    assert result.method == "modal"
    assert _relative(result, reference) < 1e-9
    assert np.array_equal(result.samples.regime, reference.samples.regime)
    assert result.diagnostics == reference.diagnostics


def _packed(problem, start, n_steps):
    """(model, state, out) of the modal kernel for ``problem``, as the engine packs them."""
    prepared = prepare(problem)
    record = Recording(dofs=DOFS, every=7)
    schedule = Schedule.of(record, first_step=start.step, n_steps=n_steps)
    bound = engine._deflection_bound(problem, start)
    ints, reals = engine._options(problem, schedule, bound)
    model = eigen.pack_modal_model(
        problem, prepared.plan, ints=ints, reals=reals, dofs=record.dofs,
        hook_params=np.array(problem.coupling.params, dtype=float),
        hook_tables=np.array(problem.friction_weights, dtype=float),
        strides=schedule.strides)
    width = max(3 + problem.n_friction, problem.coupling.initial_state.size, 1)
    state = eigen.to_modal_state(problem, prepared.plan, start, work_width=width)
    return model, state, engine._outputs(schedule, len(record.dofs))


def test_three_input_sweep_equals_four_input_sweep():
    """Same packed model, three friction directions: the two kernels agree to round-off."""
    problem = _friction_problem(3, rattling=True)
    start = static_equilibrium(problem)
    kernels = kernel_set(problem.coupling.function)
    finals = []
    for runner in (kernels.modal_lagged_friction3, kernels.modal_lagged_friction):
        model, state, out = _packed(problem, start, N_STEPS)
        runner(model, state, out, N_STEPS, True)
        assert out.status[0] == 0
        finals.append((state.zeta.copy(), out.records.copy()))
    (z3, r3), (z4, r4) = finals
    assert np.max(np.abs(z3 - z4)) <= 1e-12 * np.max(np.abs(z4))
    scale = np.max(np.abs(r4), axis=1, keepdims=True)
    assert np.max(np.abs(r3 - r4) / np.where(scale > 0, scale, 1.0)) <= 1e-12


@pytest.mark.parametrize("n_in", [1, 4, 5, 8])
def test_modal_update_equals_complex_arithmetic(n_in):
    """One step of modal_update == zeta <- A zeta + sum_m G_m sigma_m in complex NumPy.

    Random table (|A| < 1, as for damped modes) and inputs of 1, 4, 5 and 8 entries (the
    modal kernel's three versions and the run-up's): FMA and the reordered sums of
    'reassoc' differ from NumPy's order by a few ulp of the terms, so 1e-12 relative to the
    largest term; d and v are the real parts of W . zeta and WV . zeta of the new zeta.
    """
    rng = np.random.default_rng(n_in)
    n_modes = 37  # not a multiple of the vector width: the scalar remainder is covered
    table = rng.normal(size=(ROW_G + 2 * n_in, n_modes))
    table[ROW_A:ROW_A + 2] *= 0.6
    zeta = rng.normal(size=(2, n_modes))
    sigma = rng.normal(size=n_in)
    pair = lambda row: table[row] + 1j * table[row + 1]  # noqa: E731
    expected = pair(ROW_A) * (zeta[0] + 1j * zeta[1])
    for m in range(n_in):
        expected = expected + pair(ROW_G + 2 * m) * sigma[m]
    d, v = modal_update(table, zeta, tuple(float(s) for s in sigma))
    scale = np.max(np.abs(expected))
    assert np.max(np.abs(zeta[0] + 1j * zeta[1] - expected)) <= 1e-12 * scale
    assert abs(d - np.sum(pair(ROW_W) * expected).real) <= 1e-12 * scale * n_modes
    assert abs(v - np.sum(pair(ROW_WV) * expected).real) <= 1e-12 * scale * n_modes

"""Run-up engine: speed profiles, compiled kernel == NumPy reference, and solve_ivp.

The toy (tests/runup_toy.py) is a 6-DOF geared pair with bearings, a gyroscopic coupling,
one rigid-body mode, backlash, a time-varying mesh stiffness, unbalance on both rotors and a
torque fluctuation on rotor 1: every input path of the kernel is exercised in seconds.
"""

import math
import sys
from dataclasses import fields, replace
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).parent))

from runup_toy import toy_problem  # noqa: E402

from gearrotor.integrate.problem import MeshStructure  # noqa: E402
from gearrotor.integrate.profile import SpeedProfile, linear_ramp, stepped_profile  # noqa: E402
from gearrotor.integrate.runup import (  # noqa: E402
    RunupOptions,
    forcing_inputs,
    forcing_layout,
    initial_runup_state,
    run_runup,
    schedule,
)
from gearrotor.integrate.runup_bands import band_plan  # noqa: E402


def test_stationary_problem_is_built_on_the_same_structure():
    """RunupProblem and MeshOscillatorProblem declare the structure once (MeshStructure):
    stationary() carries every one of its fields over, C + Omega G for the damping, and the
    run-up problem is validated like the stationary one (exact: the same arrays)."""
    problem = toy_problem(friction=True)
    speed = 420.0
    stationary = problem.stationary(speed, 1e-5)
    for field in fields(MeshStructure):
        if field.name not in ("damping", "coupling"):
            np.testing.assert_array_equal(getattr(stationary, field.name),
                                          getattr(problem, field.name), err_msg=field.name)
    np.testing.assert_array_equal(stationary.damping,
                                  problem.damping + speed * problem.gyroscopic)
    assert stationary.coupling.function is problem.coupling.function
    assert stationary.time_step == 1e-5 and stationary.n_friction == problem.n_friction == 3
    with pytest.raises(ValueError, match="damping_mode"):
        replace(problem, damping_mode="sometimes")
    with pytest.raises(ValueError, match="friction_weights"):
        replace(problem, friction_weights=np.zeros((2, problem.n_phase)))


def test_ramp_angle_and_its_inverse():
    """t(phi) inverts phi(t) = Omega0 t + a t^2/2 exactly (closed form, round-off tolerance)."""
    profile = linear_ramp(start=100.0, end=300.0, rate=50.0)
    t = np.linspace(0.0, profile.duration, 17)
    angle = 100.0 * t + 25.0 * t * t
    np.testing.assert_allclose(profile.time_at_angle(angle), t, rtol=1e-13, atol=1e-13)
    _, speed, acc = profile.state_at_angle(angle)
    np.testing.assert_allclose(speed, 100.0 + 50.0 * t, rtol=1e-13)
    assert np.all(acc == 50.0)
    down = linear_ramp(start=300.0, end=100.0, rate=50.0)
    np.testing.assert_allclose(down.total_angle, profile.total_angle, rtol=1e-14)


def test_stepped_profile_dwells_and_ramps():
    """Levels start, start+step, ..., end; a dwell at each; ramps at the given rate."""
    profile = stepped_profile(start=100.0, end=250.0, step=60.0, dwell=0.5, rate=100.0)
    levels = np.unique(profile.speeds)
    np.testing.assert_allclose(levels, [100.0, 160.0, 220.0, 250.0])
    acc = profile.accelerations
    assert set(np.round(acc, 12)) == {0.0, 100.0}
    assert np.isclose(profile.duration, 4 * 0.5 + 150.0 / 100.0)


def test_profile_errors_name_the_fix():
    with pytest.raises(ValueError, match="must be > 0 rad/s"):
        SpeedProfile(times=[0.0, 1.0], speeds=[10.0, -1.0])
    with pytest.raises(ValueError, match="start at 0 s"):
        SpeedProfile(times=[1.0, 2.0], speeds=[10.0, 20.0])
    with pytest.raises(ValueError, match="rate"):
        linear_ramp(start=10.0, end=20.0, rate=0.0)
    with pytest.raises(ValueError, match="gyroscopic_update must be one of"):
        RunupOptions(gyroscopic_update="second_order")
    with pytest.raises(ValueError, match="segment_growth must be a power of 2"):
        RunupOptions(segment_growth=3)


@pytest.mark.parametrize("tolerance, growth", [(4e-3, 16), (0.05, 16), (0.05, 4), (1.0, 1)])
def test_segments_grow_only_where_the_step_length_changes_slowly(tolerance, growth):
    """Segments of U 2^k steps (k <= log2 growth) that tile the run; over every segment longer
    than U the exact step length h_n = t(phi_{n+1}) - t(phi_n) changes by at most the
    tolerance (checked on the closed-form t(phi) of the ramp, first against last step);
    growth 1 gives the fixed segments of U steps.  A ramp from 300 to 3000 rad/s: the
    change per segment falls as 1/Omega^2, so the segments lengthen with the speed.
    """
    problem = toy_problem(backlash=2e-6, harmonic=0.3, damping_mode="always", friction=False)
    problem = replace(problem, profile=linear_ramp(start=300.0, end=3000.0, rate=4000.0))
    u = 16
    options = RunupOptions(segment_steps=u, segment_tolerance=tolerance,
                           segment_growth=growth)
    sched = schedule(problem, options)
    start = sched.segment_start
    lengths = np.diff(start)
    assert start[0] == 0 and start[-1] == sched.n_steps
    ratio = lengths // u
    assert np.all(lengths % u == 0) and np.all(ratio & (ratio - 1) == 0)
    assert lengths.max() <= growth * u
    if growth == 1:
        assert np.all(lengths == u)
        return
    assert lengths[-1] > lengths[0]  # the ramp speeds up: the segments lengthen
    times = problem.profile.time_at_angle(np.arange(sched.n_steps + 1) * problem.step_angle)
    h = np.diff(times)
    long = lengths > u
    first, last = h[start[:-1][long]], h[start[1:][long] - 1]
    assert np.all(np.abs(last - first) <= tolerance * first)
    np.testing.assert_allclose(sched.segment_dt, np.diff(times[start]) / lengths, rtol=1e-12)


@pytest.mark.parametrize("damping_mode, friction, update, tolerance", [
    ("always", False, "first_order", 4e-3), ("contact_only", False, "first_order", 4e-3),
    ("always", True, "first_order", 4e-3), ("always", False, "none", 4e-3),
    ("always", True, "none", 4e-3), ("always", True, "first_order", 0.1)])
def test_kernel_equals_reference_to_round_off(damping_mode, friction, update, tolerance):
    """Compiled modal path == dense NumPy trapezoidal rule (same discrete equations).

    Backlash with contact loss, time-varying stiffness, unbalance on both rotors, a torque
    fluctuation, one eigenbasis per band with its eigenvalues moved per segment (``update``
    "first_order"; the reference adds the same update as a dense matrix) or held ("none":
    the reference uses no eigenbasis at all), h per segment; with ``friction`` three friction
    directions and eight inputs (the fused sweep of the example).  The two paths differ only
    in the order of floating-point operations (an eigenbasis against an LU solve): agreement
    to 1e-9 of the largest value, as for the stationary kernels.  With ``tolerance`` 0.1
    the segments have 16, 32 and 64 steps (merged where the step length changes slowly);
    with 4e-3 (the default) they all have 16 on this fast toy ramp.
    """
    problem = toy_problem(backlash=2e-6, harmonic=0.3, damping_mode=damping_mode,
                          friction=friction)
    if friction:  # the fused eight-input sweep
        assert 1 + 3 + forcing_layout(problem)[0].shape[0] == 8
    options = RunupOptions(segment_steps=16, band_width=20.0, record_every=1,
                           record_dofs=(0, 1, 3, 4), gyroscopic_update=update,
                           segment_tolerance=tolerance)
    lengths = np.diff(schedule(problem, options).segment_start)
    assert (np.unique(lengths).size > 1) == (tolerance > 0.01)
    kernel = run_runup(problem, options, method="kernel")
    reference = run_runup(problem, options, method="reference")
    assert kernel.n_bands > 5 and kernel.n_steps == reference.n_steps
    assert kernel.separated_steps == reference.separated_steps
    np.testing.assert_array_equal(kernel.step, reference.step)
    for name in ("deflection", "deflection_rate", "tooth_force", "displacement"):
        a, b = getattr(kernel, name), getattr(reference, name)
        assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(b)), name
    np.testing.assert_array_equal(kernel.regime, reference.regime)


def _solve_ivp_peaks(problem, options, times):
    """Peak |q| of the recorded DOFs from SciPy DOP853 on the continuous equations."""
    n = problem.mass.shape[0]
    w = problem.mesh_direction
    damping0 = problem.damping + problem.mesh_damping[0] * np.outer(w, w)
    spec, vectors = forcing_layout(problem)
    inverse_mass = np.linalg.inv(problem.mass)
    profile = problem.profile
    omega0, acc = profile.speeds[0], profile.accelerations[0]

    def rhs(t, y):
        speed = omega0 + acc * t
        angle = omega0 * t + 0.5 * acc * t * t
        # forcing_inputs takes the step; the angle of rotor r is ratio * angle
        force = problem.mean_force.copy()
        for (rotor, kind), vector in zip(spec, vectors, strict=True):
            ratio = problem.rotors[rotor].speed_ratio
            from gearrotor.kernels.runup import forcing_value
            force += vector * forcing_value(int(kind), ratio * speed, ratio * acc,
                                            math.cos(ratio * angle), math.sin(ratio * angle))
        q, v = y[:n], y[n:]
        a = inverse_mass @ (force - (damping0 + speed * problem.gyroscopic) @ v
                            - problem.stiffness @ q)
        return np.concatenate([v, a])

    q0 = initial_runup_state(problem, options).displacement
    sol = solve_ivp(rhs, (0.0, times[-1]), np.concatenate([q0, np.zeros(n)]),
                    method="DOP853", rtol=1e-11, atol=1e-16, t_eval=times)
    assert sol.success
    return np.max(np.abs(sol.y[list(options.record_dofs)]), axis=1)


@pytest.mark.parametrize("rate", [20000.0, 80000.0])
def test_linear_model_agrees_with_solve_ivp(rate):
    """Linear mesh (no backlash, constant stiffness): peak |x| within 1e-4 of solve_ivp.

    The ramp crosses the lateral resonances of the toy (~1000-1300 rad/s).  The tolerance
    (issue #12) bounds the trapezoidal rule's phase error at 320 steps per revolution,
    ~(omega h)^2/12 ~ 3e-5, and the segment's mean step at these extreme accelerations
    (Omega' h U / Omega up to 3e-4 per segment of 4 steps); the forcing sign
    conventions (the Omega' term of the unbalance) would be off by percent.
    """
    problem = toy_problem(start=600.0, end=1400.0, rate=rate, n_phase=64, backlash=0.0,
                          harmonic=0.0)
    options = RunupOptions(segment_steps=4, band_width=1.0, record_every=1,
                           record_dofs=(0, 1, 3, 4))
    result = run_runup(problem, options, method="kernel")
    reference = _solve_ivp_peaks(problem, options, result.time)
    peaks = np.max(np.abs(result.displacement), axis=0)
    np.testing.assert_allclose(peaks, reference, rtol=1e-4)


def test_forcing_inputs_follow_the_angle():
    """At step n the unbalance scalar is Omega^2 cos(theta) + Omega' sin(theta), theta exact."""
    problem = toy_problem()
    spec, _ = forcing_layout(problem)
    step = 37
    theta = 2 * math.pi * step / problem.rotors[0].revolution_steps
    values = forcing_inputs(problem, spec, step, 400.0, 900.0)
    assert spec[0].tolist() == [0, 0]
    assert math.isclose(values[0], 400.0**2 * math.cos(theta) + 900.0 * math.sin(theta),
                        rel_tol=1e-14)


def _eigenvalues_at(problem, speed):
    options = RunupOptions(gyroscopic_update="none")
    basis = band_plan(problem, options, speed, 1e-5).basis
    return basis.eigenvalues[np.argsort(basis.eigenvalues.imag)]


def test_eigenvalue_slope_is_the_derivative_in_the_speed():
    """d_i = -psi_i(G v_i) equals d lambda_i / d Omega of the exact eigenvalues.

    Central differences of the eigenvalues of (M, C + Omega G, K) over +-1 rad/s at 500 rad/s
    (error O(eps^2 lambda''), ~1e-6 of the slope on the toy): agreement to 1e-5 relative to
    the largest slope.  The update's error in the eigenvalues is then of second order: it
    falls by ~4 when the distance from the band speed halves (checked between 40 and
    20 rad/s, 3.5-4.5 allowed for the third-order term).
    """
    problem = toy_problem()
    speed, eps = 500.0, 1.0
    bp = band_plan(problem, RunupOptions(), speed, 1e-5)
    order = np.argsort(bp.basis.eigenvalues.imag)
    slope = bp.slope[order]
    numeric = (_eigenvalues_at(problem, speed + eps)
               - _eigenvalues_at(problem, speed - eps)) / (2 * eps)
    scale = np.max(np.abs(slope))
    assert scale > 1e-4  # the toy's gyroscopic coupling moves its eigenvalues
    assert np.max(np.abs(slope - numeric)) <= 1e-5 * scale
    errors = []
    for shift in (40.0, 20.0):
        exact = _eigenvalues_at(problem, speed + shift)
        errors.append(np.max(np.abs(bp.eigenvalues(shift)[order] - exact)))
    assert 3.5 < errors[0] / errors[1] < 4.5

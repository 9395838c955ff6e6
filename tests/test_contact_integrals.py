"""The compiled reduction over the contact equals the NumPy reference (steps 2-5, Eqs. 12-18).

``mesh_state(..., integrals="compiled")`` and ``hook_channels(..., integrals="compiled")``
are the fast path of the channel replay; ``integrals="numpy"`` is the reference.  They
must agree to round-off for every option that changes the point loop, for loaded,
unloaded (w' = 0) and separated states.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gearrotor.analysis.simulate import (
    default_record_dofs,
    gear_rotor_problem,
    mesh_channels_dataset,
    result_dataset,
    run_problem,
)
from gearrotor.gearmesh.force import MeshCoupling, mesh_state
from gearrotor.io.config import load_config, override
from gearrotor.system.model import build_system

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "caes_expander.toml"
FIELDS = ("film_thickness", "film_thickness_pitch", "asperity_load_share",
          "friction_coefficient", "friction_force", "flash_temperature", "tooth_force",
          "mesh_force", "thermal_force", "thermal_thickening", "friction_weight_translation",
          "friction_weight_pinion", "friction_weight_wheel", "effective_half_backlash")


def _problem(overrides=None, speed_rpm=5000.0):
    config = override(load_config(EXAMPLE), {"operating.speed": speed_rpm * np.pi / 30}
                      | (overrides or {}))
    return gear_rotor_problem(config, build_system(config), steps_per_mesh_period=64)


def _assert_same(a, b, fields=FIELDS):
    for name in fields:
        x, y = np.asarray(getattr(a, name), float), np.asarray(getattr(b, name), float)
        assert np.array_equal(np.isinf(x), np.isinf(y)), name
        finite = np.isfinite(x)
        scale = np.max(np.abs(x[finite])) if finite.any() else 1.0
        np.testing.assert_allclose(y[finite], x[finite], rtol=1e-12, atol=1e-13 * scale,
                                   err_msg=name)


@pytest.mark.parametrize("overrides, speed_rpm", [
    ({}, 5000.0),                                            # lubrication, continuous fit
    ({"tribology.load_sharing": "paper"}, 3000.0),           # the paper's Eq. 14 (λ < 1)
    ({"tribology.load_sharing": "paper"}, 15000.0),          # ... and λ > 1
    ({"tribology.friction_model": "constant"}, 8000.0),      # constant μ
    ({"tribology.load_per_length": "face_width"}, 5000.0),   # the paper's P/b
])
def test_mesh_state_compiled_equals_numpy(overrides, speed_rpm):
    gp = _problem(overrides, speed_rpm)
    rng = np.random.default_rng(3)
    n = 3000
    j = rng.integers(0, gp.tables.n_phase, n)
    load = rng.uniform(-3e4, 2e5, n)  # tensile (unloaded flank) and compressive loads
    load[::17] = 0.0
    delta = rng.uniform(-3e-5, 6e-5, n)  # both flanks and the dead zone
    rate = rng.normal(0.0, 1e-3, n)
    kw = dict(deflection=delta, deflection_rate=rate, phase_index=j, tables=gp.tables,
              parameters=gp.parameters, options=gp.options, speed=gp.speed,
              viscosity=gp.viscosity, previous=MeshCoupling(load, load, np.sign(load)))
    reference = mesh_state(**kw)
    fast = mesh_state(**kw, integrals="compiled")
    assert np.any(np.isinf(reference.film_thickness))  # unloaded states are in the batch
    assert np.any(reference.flash_temperature > 0)
    _assert_same(reference, fast)


def test_replay_of_a_recorded_run_compiled_equals_numpy():
    gp = _problem()
    dofs = default_record_dofs(build_system(load_config(EXAMPLE)))
    run = run_problem(gp, initial_state=None, n_steps=40 * 64, skip_steps=20 * 64, dofs=dofs)
    ds = result_dataset(gp, run, dofs)
    reference = mesh_channels_dataset(gp, ds, integrals="numpy")
    fast = mesh_channels_dataset(gp, ds)
    for name in FIELDS:
        x, y = reference[name].values, fast[name].values
        np.testing.assert_allclose(y, x, rtol=1e-12, atol=1e-13 * np.max(np.abs(x)),
                                   err_msg=name)


def test_bad_integrals_option():
    gp = _problem()
    with pytest.raises(ValueError, match="integrals"):
        mesh_state(deflection=0.0, deflection_rate=0.0, phase_index=0, tables=gp.tables,
                   parameters=gp.parameters, options=gp.options, speed=gp.speed,
                   viscosity=gp.viscosity, integrals="fortran")


@pytest.mark.parametrize("always, k0", [(False, 0.0), (True, 0.0), (False, 3e8), (True, 3e8)])
def test_hook_chain_compiled_equals_python(always, k0):
    """The compiled chain of hook states is bitwise the Python loop, through every branch.

    Deflections straddle ±b_eff (both flanks and separation), loads of both signs, zero and
    non-zero thermal thickening, and a state without history (k = 0) or with one.
    """
    from gearrotor.kernels.replay import hook_chain, hook_chain_python

    rng = np.random.default_rng(7)
    n, b_n = 4000, 50e-6
    d_prev = rng.uniform(-3 * b_n, 3 * b_n, n)
    r_prev = rng.normal(0.0, 1e-3, n)
    p_prev = rng.normal(0.0, 1e4, n)
    e_loaded = np.where(rng.random(n) < 0.2, 0.0, rng.uniform(0.0, 2e-6, n))
    b_loaded = b_n - rng.uniform(0.0, 2e-6, n)
    e_unloaded = rng.uniform(0.0, 1e-6, n)
    b_unloaded = b_n - rng.uniform(0.0, 1e-6, n)
    k_table = rng.uniform(2e8, 6e8, n)
    c_table = rng.uniform(1e3, 5e3, n)
    state0 = np.array([1e-6, k0, b_n, 2e3])
    args = (d_prev, r_prev, p_prev, e_loaded, b_loaded, e_unloaded, b_unloaded, k_table,
            c_table, state0, b_n, always)
    side_ref, fm_ref = hook_chain_python(*args)
    side, fm = hook_chain(*args)
    assert set(np.unique(side_ref)) == {-1, 0, 1}
    assert np.any((side_ref * p_prev > 0) & (side_ref * fm_ref > 0))  # thermal branch taken
    assert np.array_equal(side, side_ref)
    assert np.array_equal(fm.view(np.int64), fm_ref.view(np.int64))

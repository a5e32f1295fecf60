"""The physics solver and the per-swing blend from Python."""

import numpy as np
import pytest

import brachiate


@pytest.fixture(scope="module")
def scene():
    pts = np.array([[1.2 * i, 0.3 * np.sin(i), 5.0 + 0.2 * np.cos(i)] for i in range(6)])
    return brachiate.Scene.from_arrays(pts, start=0, goal=5)


def test_physics_reaches_every_hold_and_is_deterministic(scene):
    a = brachiate.animate(scene, solver=brachiate.PhysicsSolver(), fps=30)
    b = brachiate.animate(scene, solver=brachiate.PhysicsSolver(), fps=30)
    assert a.complete
    np.testing.assert_array_equal(a.positions, b.positions)
    assert all(s.diagnostics.loop_arounds == 0 for s in a.swings)
    assert max(s.diagnostics.max_constraint_error for s in a.swings) < 1e-3


def test_presets_by_name_and_settings():
    assert brachiate.physics_preset("vigorous").bias > brachiate.physics_preset("lethargic").bias
    s = brachiate.PhysicsSettings()
    s.max_retries = 1
    assert brachiate.PhysicsSolver(s).settings.max_retries == 1
    assert brachiate.PhysicsSolver("lethargic").settings.arrival_speed == pytest.approx(0.1)
    with pytest.raises(brachiate.InvalidArgument, match="use lethargic, normal or vigorous"):
        brachiate.PhysicsSolver("sleepy")


def test_blend_weights_select_each_solver_and_mix_between(scene):
    key = brachiate.animate(scene, fps=30)
    phys = brachiate.animate(scene, solver=brachiate.PhysicsSolver(), fps=30)
    blend = brachiate.BlendSolver()
    np.testing.assert_array_equal(brachiate.animate(scene, solver=blend, fps=30, default_weight=0).positions, key.positions)
    np.testing.assert_array_equal(brachiate.animate(scene, solver=blend, fps=30, default_weight=1).positions, phys.positions)
    half = brachiate.animate(scene, solver=blend, fps=30, weights=[0.5] * 5)
    assert half.complete
    # The first swing starts from the same hang in all three: the blend lasts between the two. Later
    # swings start where the blend left the body, so each is compared loosely.
    k0, p0, h0 = key.swings[0].duration, phys.swings[0].duration, half.swings[0].duration
    assert min(k0, p0) - 1e-9 <= h0 <= max(k0, p0) + 1e-9
    for h, k, p in zip(half.swings, key.swings, phys.swings):
        assert 0.9 * min(k.duration, p.duration) <= h.duration <= 1.1 * max(k.duration, p.duration)
    with pytest.raises(brachiate.InvalidArgument, match="weights\\[0\\] is -0.2"):
        brachiate.animate(scene, solver=blend, weights=[-0.2])


def test_passive_pendulum_period():
    r = brachiate.run_pendulum(0.75, 9.81, np.radians(90), 20.0)
    assert r.period == pytest.approx(2 * brachiate.pendulum_half_period(0.75, 9.81, np.radians(90)), rel=5e-3)
    assert np.ptp(r.energy) < 0.005 * 9.81 * 0.75
    # The per-step arrays as NumPy sees them: one entry per 1 ms step, the angle swinging through
    # +-90 degrees and the energy at its starting height (the arrays once read as all zeros).
    assert r.time.shape == r.angle.shape == r.energy.shape == (20001,)
    assert np.allclose(np.diff(r.time), 1e-3, atol=1e-12)
    assert r.time[-1] == pytest.approx(20.0, abs=1e-9)
    assert r.angle[0] == pytest.approx(np.radians(90), abs=1e-12)
    assert r.angle.min() == pytest.approx(-np.radians(90), abs=2e-3)
    assert np.abs(np.diff(r.angle)).max() < 0.01
    assert np.median(r.energy) == pytest.approx(0.0, abs=0.005 * 9.81 * 0.75)

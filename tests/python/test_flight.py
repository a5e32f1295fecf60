"""Ricochetal brachiation from Python (issue 14): gaits, flights, the leap limit."""

import math

import pytest

import brachiate


def line_scene(gaps, rises=None):
    pts = [(0.0, 0.0, 5.0)]
    for i, g in enumerate(gaps):
        x, y, z = pts[-1]
        pts.append((x + g, y, z + (rises[i] if rises else 0.0)))
    import numpy as np

    return brachiate.Scene.from_arrays(np.array(pts), start=0, goal=len(pts) - 1)


def test_plan_flight_is_tangent_and_lands_on_the_circle():
    arc = brachiate.plan_flight((0, 0, 5), (2.0, 0, 5))
    assert arc is not None
    assert math.degrees(arc.release_phase) == pytest.approx(45.0)
    assert arc.speed == pytest.approx(3.04, abs=0.01)
    end = arc.position(arc.duration)
    assert math.dist(end, arc.catch_point) < 1e-9
    assert math.dist(arc.catch_point, (2.0, 0, 5)) == pytest.approx(0.75, abs=1e-9)


def test_auto_gait_plans_a_leap_and_animates_it():
    scene = line_scene([1.2, 2.4, 1.2])
    with pytest.raises(brachiate.NoPathError, match="the longest 2.40 m from 1 to 2"):
        brachiate.plan(scene)
    path = brachiate.plan(scene, gait="auto")
    assert list(path.gaits) == ["continuous", "ricochetal", "continuous"]
    assert path.flight_count == 1
    anim = brachiate.animate(scene, path, fps=60, settle=0.3)
    assert anim.complete
    stats = brachiate.flight_stats(anim)
    assert stats.flights == 1
    assert 0.0 < stats.flight_fraction < 0.5
    assert anim.swings[1].swing.gait == "ricochetal"
    assert anim.swings[1].diagnostics.flight_time > 0.1
    assert anim.swings[1].diagnostics.release_time > 0.0


def test_the_leap_limit_is_settable_and_validated():
    scene = line_scene([1.2, 3.4, 1.2])
    result = brachiate.plan_result(scene, gait="auto")
    assert not result.ok
    assert result.no_path.leap == pytest.approx(3.4)
    assert result.no_path.leap_limit == pytest.approx(3.0)
    assert "needs a leap of 3.40 m, from 1 to 2, beyond the leap limit 3.00 m" in result.no_path.message
    scene.gibbon.leap_limit = 3.5
    assert brachiate.plan(scene, gait="auto").flight_count == 1
    with pytest.raises(brachiate.InvalidArgument, match="leap_limit is -2 m; it must be in"):
        scene.gibbon.leap_limit = -2.0


def test_ricochetal_gait_flies_every_swing_and_a_graph_shows_flight_edges():
    scene = line_scene([1.4, 1.6, 2.0, 1.3])
    path = brachiate.plan(scene, gait="ricochetal")
    assert path.flight_count == 4
    anim = brachiate.animate(scene, path, settle=0.0)
    assert anim.complete
    graph = brachiate.flight_graph(scene)
    assert graph.has_flights and graph.leap_limit == 3.0
    assert graph.is_flight(1, 2) and not graph.is_flight(0, 1)
    with pytest.raises(brachiate.InvalidArgument, match="gait is 'hop'"):
        brachiate.plan(scene, gait="hop")

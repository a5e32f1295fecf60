"""The scene, graph and planner as a Python user sees them."""

import json
import math

import numpy as np
import pytest

import brachiate


@pytest.fixture
def scene():
    return brachiate.sample_scene(box_min=(0, 0, 3), box_max=(8, 3, 5), cell_size=0.8, seed=5)


def test_save_load_round_trip_is_exact(tmp_path, scene):
    scene.path = list(brachiate.plan(scene).handholds)
    f = tmp_path / "s.json"
    scene.save(f)
    back = brachiate.Scene.load(f)
    assert back == scene
    np.testing.assert_array_equal(back.positions, scene.positions)


def test_errors_are_python_exceptions_with_the_core_messages(tmp_path, scene):
    doc = json.loads(scene.to_json())
    doc["handholds"][3]["position"][1] = 1e999
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(doc).replace("Infinity", "1e999"))
    with pytest.raises(brachiate.SceneError, match=r"bad.json: handholds\[3\].position\[1\] at line 1, column \d+: number overflow parsing '1e999'"):
        brachiate.Scene.load(f)
    doc = json.loads(scene.to_json())
    doc["handholds"][2]["radius"] = "thick"
    with pytest.raises(ValueError, match=r"handholds\[2\].radius must be a number, not a string"):
        brachiate.Scene.from_json(json.dumps(doc), "forest.json")
    with pytest.raises(OSError, match="no such file"):
        brachiate.Scene.load(tmp_path / "missing.json")
    bad = brachiate.Scene.from_json(scene.to_json())
    bad.move_handhold(4, (0.0, math.nan, 0.0))
    with pytest.raises(brachiate.SceneError, match=r"^scene: handholds\[4\].position\[1\] is NaN$"):
        bad.validate()
    with pytest.raises(brachiate.InvalidArgument, match="no handhold has id 999"):
        scene.move_handhold(999, (0, 0, 0))


def test_a_failed_load_leaves_the_scene_in_hand_unchanged(tmp_path, scene):
    f = tmp_path / "broken.json"
    f.write_text('{"format": "brachiate-scene", "version": 1, "handholds": [')
    kept = scene
    with pytest.raises(brachiate.SceneError, match="not valid JSON"):
        kept = brachiate.Scene.load(f)
    assert kept == scene


def test_plan_raises_no_path_error_with_diagnostics():
    pts = np.array([[0.5 * i, 0, 5] for i in range(10)] + [[6.8 + 0.5 * i, 0, 5] for i in range(10)])
    s = brachiate.Scene.from_arrays(pts, start=0, goal=19)
    with pytest.raises(brachiate.NoPathError) as e:
        brachiate.plan(s)
    np_ = e.value.no_path
    assert np_.reachable_count == 10
    assert np_.closest_reachable == 9
    assert np_.gap == pytest.approx(6.8, abs=1e-9)
    assert "no path: goal 19 is 6.80 m from the nearest reachable handhold 9 (max gap 1.50 m)" in str(e.value)
    assert isinstance(e.value, brachiate.Error)


def test_path_positions_are_numpy_and_match_the_scene(scene):
    path = brachiate.plan(scene)
    assert isinstance(path.positions, np.ndarray) and path.positions.shape == (len(path), 3)
    assert path.handholds[0] == scene.start and path.handholds[-1] == scene.goal
    for hid, p in zip(path.handholds, path.positions):
        assert tuple(p) == scene.handhold(int(hid)).position
    d = brachiate.plan(scene, algorithm="dijkstra")
    assert d.length == pytest.approx(path.length, rel=1e-12)
    with pytest.raises(brachiate.InvalidArgument, match='algorithm is "bfs"'):
        brachiate.plan(scene, algorithm="bfs")


def test_graph_edits_equal_a_rebuild(scene):
    g = brachiate.ReachGraph(scene)
    rng = np.random.default_rng(1)
    next_id = 10_000
    for step in range(300):
        ids = g.ids
        pick = int(ids[rng.integers(len(ids))])
        if step % 3 == 0:
            g.move(pick, tuple(rng.uniform((0, 0, 3), (8, 3, 5))))
        elif step % 3 == 1:
            g.add(next_id, tuple(rng.uniform((0, 0, 3), (8, 3, 5))))
            next_id += 1
        elif pick not in (scene.start, scene.goal):
            g.remove(pick)
    rebuilt = brachiate.ReachGraph(brachiate.Scene.from_arrays(g.positions, scene.start, scene.goal, ids=g.ids))
    np.testing.assert_array_equal(g.edges(), rebuilt.edges())
    assert brachiate.plan(g, scene.start, scene.goal).length == pytest.approx(
        brachiate.plan(rebuilt, scene.start, scene.goal).length, rel=1e-12)


def test_python_cost_model_prefers_level_swings(scene):
    climb = brachiate.ReachGraph(
        scene, cost=lambda a, b: math.dist(a.position, b.position) + 5 * abs(a.position[2] - b.position[2]))
    level = brachiate.plan(climb, scene.start, scene.goal)
    plain = brachiate.plan(scene)
    rise = lambda p: np.abs(np.diff(p.positions[:, 2])).sum()  # noqa: E731
    assert rise(level) == pytest.approx(2.0, abs=1e-9)  # only the 2 m the goal demands
    assert rise(level) <= rise(plain) + 1e-9
    assert brachiate.plan(climb, scene.start, scene.goal, algorithm="dijkstra").length == pytest.approx(
        level.length, rel=1e-12)


def test_regenerate_reports_the_seed_that_worked():
    args = dict(box_min=(0, 0, 0), box_max=(12, 1.5, 1), cell_size=1.0, empty_probability=0.35)
    failing = next(s for s in range(1, 500) if not brachiate.plan_result(brachiate.sample_scene(**args, seed=s)).ok)
    r = brachiate.sample_until_path(**args, seed=failing, max_attempts=200)
    assert r.ok and r.seed > failing and r.attempts == r.seed - failing + 1
    assert r.scene == brachiate.sample_scene(**args, seed=r.seed)


def test_reprs_are_readable(scene):
    assert repr(scene).startswith("Scene(") and "handholds" in repr(scene)
    assert "edges" in repr(brachiate.ReachGraph(scene))
    assert "swings" in repr(brachiate.plan(scene))


def test_replanner_matches_full_plans_while_dragging(scene):
    g = brachiate.ReachGraph(scene)
    r = brachiate.Replanner(scene.start, scene.goal)
    base = r.plan(g).path
    dragged = int(base.handholds[len(base) // 2])
    home = np.array(scene.handhold(dragged).position)
    rng = np.random.default_rng(3)
    for _ in range(40):
        g.move(dragged, tuple(home + rng.uniform(-1, 1, 3)))
        got = r.replan(g, dragged)
        want = brachiate.plan_result(g, scene.start, scene.goal, algorithm="dijkstra")
        assert got.ok == want.ok
        if want.ok:
            assert got.path.length == pytest.approx(want.path.length, rel=1e-12)
        assert r.last_was_fast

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


# ---- which swings fly, in the exports, the scene file and the command line


def _leap_animation(fps=30):
    scene = line_scene([1.2, 2.2, 1.2])
    path = brachiate.plan(scene, gait="auto")
    return scene, brachiate.animate(scene, path, fps=fps, settle=0.3)


def test_exports_say_which_swings_fly_and_the_gltf_still_validates(tmp_path, source_dir):
    import csv
    import json

    import os
    import subprocess

    def validate(*files):  # the Khronos glTF validator, as test_exports runs it
        tools = source_dir / "tests" / "tools"
        r = subprocess.run(["node", str(tools / "validate_gltf.mjs"), *map(str, files)], capture_output=True, text=True,
                           env={**os.environ, "BRACHIATE_NODE_MODULES": str(tools / "node_modules")})
        assert r.returncode in (0, 1), r.stderr
        return json.loads(r.stdout)

    scene, anim = _leap_animation()
    leap = anim.swings[1]
    t_release = leap.start_time + leap.diagnostics.release_time
    t_catch = t_release + leap.diagnostics.flight_time
    glb, gltf = tmp_path / "leap.glb", tmp_path / "leap.gltf"
    brachiate.export_gltf(anim, glb, scene)
    brachiate.export_gltf(anim, gltf, scene)
    for rep in validate(glb, gltf):
        assert rep["errors"] == 0, rep["messages"]
    swings = json.loads(gltf.read_text())["scenes"][0]["extras"]["brachiate_swings"]
    assert [s["gait"] for s in swings] == ["continuous", "ricochetal", "continuous"]
    assert "release_time" not in swings[0]
    assert swings[1]["release_time"] == pytest.approx(t_release, abs=1e-12)
    assert swings[1]["flight_time"] == pytest.approx(leap.diagnostics.flight_time, abs=1e-12)

    brachiate.export(anim, str(tmp_path / "leap.csv"))
    with open(tmp_path / "leap.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][-3:] == ["swing", "gait", "in_flight"]
    assert len({len(r) for r in rows}) == 1
    air = [float(r[1]) for r in rows[1:] if r[-1] == "1"]
    expected = [t for t in anim.times if t_release + 1e-12 < t < t_catch - 1e-12]
    assert air and air == pytest.approx(expected, abs=1e-6)
    assert all(r[-2] == "ricochetal" for r in rows[1:] if r[-1] == "1")
    assert rows[-1][-3:] == ["", "settle", "0"]

    brachiate.export(anim, str(tmp_path / "leap.json"))
    doc = json.loads((tmp_path / "leap.json").read_text())
    assert [s["gait"] for s in doc["swings"]] == ["continuous", "ricochetal", "continuous"]
    assert doc["swings"][1]["release_time"] == pytest.approx(t_release, abs=1e-9)
    assert "release_time" not in doc["swings"][0]


def test_an_animation_without_flights_exports_as_before(tmp_path):
    import json

    scene = line_scene([1.2, 1.1])
    anim = brachiate.animate(scene, fps=30, settle=0.0)
    brachiate.export(anim, str(tmp_path / "a.csv"))
    assert (tmp_path / "a.csv").read_text().split("\n", 1)[0].endswith("left_contact,right_contact")
    brachiate.export_gltf(anim, tmp_path / "a.gltf", scene)
    assert "extras" not in json.loads((tmp_path / "a.gltf").read_text())["scenes"][0]


def test_the_scene_files_gaits_load_in_python_with_clear_errors(tmp_path):
    import json

    scene = line_scene([1.2, 2.2, 1.2])
    scene.save(tmp_path / "s.json")
    doc = json.loads((tmp_path / "s.json").read_text())
    doc["version"] = 5
    doc["plan"] = {"gait": "auto", "gaits": ["auto", "auto", "ricochetal"]}
    (tmp_path / "s.json").write_text(json.dumps(doc))
    d = brachiate.load_document(tmp_path / "s.json")
    assert d.plan.gait == "auto" and list(d.plan.gaits) == ["auto", "auto", "ricochetal"]
    path = brachiate.plan(d.scene, gait=d.plan.gait)
    gaits = d.plan.swing_gaits(path)
    assert gaits == ["continuous", "ricochetal", "ricochetal"]
    anim = brachiate.animate(d.scene, path, gaits=gaits, settle=0.0)
    assert anim.complete and brachiate.flight_stats(anim).flights == 2
    doc["plan"]["gaits"][1] = "hop"
    (tmp_path / "s.json").write_text(json.dumps(doc))
    with pytest.raises(brachiate.SceneError, match=r'plan.gaits\[1\] is "hop"; a gait is "continuous", "ricochetal" or "auto"'):
        brachiate.load_document(tmp_path / "s.json")


def test_the_cli_takes_a_gait_per_swing_and_refuses_a_bad_one(tmp_path):
    import json
    import subprocess
    import sys

    def run(*args):
        return subprocess.run([sys.executable, "-m", "brachiate", *map(str, args)], capture_output=True, text=True)

    scene = line_scene([1.2, 1.3, 1.2])
    scene.save(tmp_path / "s.json")
    out = tmp_path / "a.json"
    r = run("animate", tmp_path / "s.json", "--gaits", "continuous,ricochetal", "--out", out)
    assert r.returncode == 0, r.stderr
    assert "flights    1 of 3 swings" in r.stdout
    assert [s["gait"] for s in json.loads(out.read_text())["swings"]] == ["continuous", "ricochetal", "continuous"]
    r = run("animate", tmp_path / "s.json", "--gaits", "continuous,hop", "--out", out)
    assert r.returncode != 0
    assert "gait 1 is 'hop'; each gait is continuous, ricochetal or auto" in r.stderr


def test_animate_names_a_bad_gait_argument():
    scene = line_scene([1.2, 1.2, 1.2])
    with pytest.raises(brachiate.InvalidArgument, match="gaits is the string 'ricochetal'; give one gait a swing"):
        brachiate.animate(scene, gaits="ricochetal")
    with pytest.raises(brachiate.InvalidArgument, match=r"gaits\[1\] is NoneType None; use continuous, ricochetal or auto"):
        brachiate.animate(scene, gaits=["ricochetal", None, "auto"])
    with pytest.raises(brachiate.InvalidArgument, match=r"gaits\[0\] is str 'ricochetal\\udcff'"):
        brachiate.animate(scene, gaits=["ricochetal\udcff"])
    with pytest.raises(brachiate.InvalidArgument, match="default_gait is int 3"):
        brachiate.animate(scene, default_gait=3)


# --- wind-up (issue 14)
def test_a_leap_from_a_hang_at_rest_winds_up_and_says_how_many_half_swings():
    # The first swing leaps 1.17 m across and 0.98 m up (1.53 m, 40 degrees) from hanging still:
    # the legs cannot pump its release speed over the way there, so it swings back first.
    scene = line_scene([1.17, 1.2], [0.98, 0.0])
    path = brachiate.plan(scene, gait="auto")
    assert list(path.gaits)[0] == "ricochetal"
    anim = brachiate.animate(scene, path, fps=60, settle=0.3)
    assert anim.complete
    d = anim.swings[0].diagnostics
    assert d.flight_time > 0.1
    assert d.half_swings >= 1
    assert anim.swings[1].diagnostics.half_swings >= 0
    assert anim.quality().ok, anim.quality().summary()
# --- end


# --- continuous fallback (issue 14)
def test_a_ricochetal_swing_no_flight_joins_swings_continuously_and_says_why():
    # 0.40 m level: its longest tangent flight is 0.074 s, under the 0.1 s a flight takes.
    scene = line_scene([1.2, 0.4, 1.2])
    for solver, weight in ((brachiate.KeyframeSolver(), 0.0), (brachiate.PhysicsSolver(), 1.0),
                           (brachiate.BlendSolver(), 0.5)):
        anim = brachiate.animate(scene, [0, 1, 2, 3], solver=solver, default_weight=weight,
                                 default_gait="ricochetal", settle=0.3)
        assert anim.complete
        gaits = [s.diagnostics.gait for s in anim.swings]
        assert gaits == ["ricochetal", "continuous", "ricochetal"]
        assert [s.swing.gait for s in anim.swings] == ["ricochetal"] * 3
        d = anim.swings[1].diagnostics
        assert d.flight_time == 0.0
        assert d.note.startswith("swing 1: no tangent flight joins handholds 1 and 2 (0.40 m apart")
        assert "swung continuously" in d.note
        assert anim.swings[0].diagnostics.note == ""
        assert anim.quality().ok, anim.quality().summary()


def test_exports_write_the_gait_a_swing_was_animated_with_and_why(tmp_path):
    # The middle swing asked to fly but swung continuously: the exports said "ricochetal" for it.
    import csv
    import json

    scene = line_scene([1.2, 0.4, 1.2])
    for name, solver, weight in (("key", brachiate.KeyframeSolver(), 0.0), ("blend", brachiate.BlendSolver(), 0.5)):
        anim = brachiate.animate(scene, [0, 1, 2, 3], solver=solver, default_weight=weight, default_gait="ricochetal")
        assert anim.complete
        gltf, table, doc_path = tmp_path / f"{name}.gltf", tmp_path / f"{name}.csv", tmp_path / f"{name}.json"
        brachiate.export_gltf(anim, gltf, scene)
        brachiate.export(anim, str(table))
        brachiate.export(anim, str(doc_path))
        for swings in (json.loads(gltf.read_text())["scenes"][0]["extras"]["brachiate_swings"],
                       json.loads(doc_path.read_text())["swings"]):
            assert [s["gait"] for s in swings] == ["ricochetal", "continuous", "ricochetal"]
            assert swings[1]["requested_gait"] == "ricochetal"
            assert swings[1]["note"] == anim.swings[1].diagnostics.note and "swung continuously" in swings[1]["note"]
            assert "note" not in swings[0] and "requested_gait" not in swings[2]
        with open(table, newline="") as fh:
            rows = list(csv.reader(fh))
        s1 = anim.swings[1]
        middle = [r for r in rows[1:] if r[-3] == "1"]
        assert middle and all(r[-2] == "continuous" and r[-1] == "0" for r in middle)
        assert len(middle) == sum(1 for t in anim.times if s1.start_time - 1e-12 <= t < s1.start_time + s1.duration - 1e-12)
# --- end

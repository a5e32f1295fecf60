"""An animation's clearance of a mesh from Python and the command line (brachiate clearance)."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import brachiate


def wall(y0, y1):
    """A box across the row of holds' path, y0 to y1 in front of it, 20 m wide and tall."""
    v = np.array([[x, y, z] for z in (-10.0, 30.0) for y in (y0, y1) for x in (-10.0, 10.0)])
    q = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    t = np.array([tri for a, b, c, d in q for tri in ((a, b, c), (a, c, d))])
    return brachiate.Geometry.from_arrays(v, t)


def row_animation():
    scene = brachiate.Scene.from_arrays(np.array([[0, 0, 10], [1.0, 0, 10], [2.0, 0, 10]], dtype=float), start=0, goal=2)
    return brachiate.animate(scene, [0, 1, 2], brachiate.KeyframeSolver(), settle=0.0)


def test_a_wall_in_front_of_the_swings_is_measured_per_swing_and_in_all():
    anim = row_animation()
    far = brachiate.mesh_clearance(anim, wall(1.0, 1.2))
    assert far.ok and far.total.ok
    assert len(far.swings) == 2
    assert far.body_radius == pytest.approx(0.15)
    # The wall's face is the plane y = 1: the body centre's distance is 1 - y at its nearest frame.
    hips_y = np.asarray(anim.positions)[:, 0, 1]
    assert far.total.body_distance == pytest.approx(1.0 - hips_y.max(), abs=1e-9)
    assert far.total.body_frame == int(np.argmax(hips_y))
    assert far.total.body_penetrations == 0
    assert 0 < far.total.rig_gap < 1.0
    assert [s.swing for s in far.swings] == [0, 1]
    assert far.swings[0].first_frame == 0 and far.swings[1].first_frame == far.swings[0].end_frame
    # A wall through the row meets everything but the hands' part.
    near = anim.mesh_clearance(wall(-0.05, 0.05))
    assert not near.ok
    assert near.total.body_penetrations == anim.frame_count
    assert near.total.rig_penetrations == anim.frame_count
    assert "frames inside" in near.summary()


def test_an_empty_mesh_and_bad_arguments():
    anim = row_animation()
    r = brachiate.mesh_clearance(anim, brachiate.Geometry())
    assert r.ok and math.isinf(r.total.body_distance)
    with pytest.raises(brachiate.InvalidArgument, match="hold_zone is -1 m"):
        brachiate.mesh_clearance(anim, brachiate.Geometry(), hold_zone=-1)
    with pytest.raises(brachiate.InvalidArgument, match="body_radius is str"):
        brachiate.mesh_clearance(anim, brachiate.Geometry(), body_radius="big")
    assert brachiate.mesh_clearance(anim, wall(0.1, 0.2), body_radius=0.05).total.body_penetrations == 0


def run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "brachiate", *map(str, args)], capture_output=True, text=True, cwd=cwd)


def test_cli_clearance_reports_the_forest_in_json_and_refuses_a_scene_without_a_mesh(source_dir, tmp_path):
    forest = source_dir / "examples" / "scenes" / "forest.json"
    # The reach graph's model path alone: 9 swings, and the physics body meets the mesh.
    r = run("clearance", forest, "--solver", "physics", "--json", "--model-only")
    assert r.returncode == 1, r.stderr
    info = json.loads(r.stdout)
    assert info["solver"] == "physics" and info["swings"] == 9 and info["complete"]
    assert not info["clear"] and info["rig_frames_inside"] > 0
    assert info["body_radius_m"] == pytest.approx(0.15)
    assert info["body_distance_m"] > 0.1
    # The clear plan (the default): a longer path the physics body keeps clear, arms and all.
    r = run("clearance", forest, "--solver", "physics", "--json")
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    assert info["clear"] and info["complete"] and info["swings"] > 9
    assert info["path"].startswith("planned clear of the mesh: ")
    assert info["body_frames_inside"] == info["rig_frames_inside"] == info["arm_frames_inside"] == 0
    assert info["body_distance_m"] >= 0.15 and info["rig_gap_m"] > 0 and info["arm_gap_m"] > 0
    r = run("clearance", source_dir / "examples" / "scenes" / "default.json")
    assert r.returncode == 1
    assert "stands in no mesh; give one with --mesh MESH" in r.stderr
    mesh = tmp_path / "wall.obj"
    wall(5.0, 5.2).save_obj(str(mesh))
    r = run("clearance", source_dir / "examples" / "scenes" / "default.json", "--mesh", mesh)
    assert r.returncode == 0, r.stderr
    assert "body sphere" in r.stdout and "0 frames inside" in r.stdout

"""Plans clear of the mesh as the solver animates them (brachiate.clear_plan, plan(clear_of=)), the
signed inside test, and info --quality --geometry."""

import json
import subprocess
import sys

import numpy as np
import pytest

import brachiate


def box(lo, hi):
    v = np.array([[x, y, z] for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])], dtype=float)
    q = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    t = np.array([tri for a, b, c, d in q for tri in ((a, b, c), (a, c, d))])
    return brachiate.Geometry.from_arrays(v, t)


def detour():
    """Holds 0 and 1 1.2 m apart with a block below the middle of their span, and hold 2 to the side."""
    scene = brachiate.Scene.from_arrays(np.array([[0, 0, 3], [1.2, 0, 3], [0.6, 1.0, 3]], dtype=float),
                                        start=0, goal=1)
    return scene, box((0.45, -0.2, 1.5), (0.75, 0.2, 2.5))


def test_the_clear_plan_goes_round_the_block_the_solver_meets():
    scene, block = detour()
    assert list(brachiate.plan(scene).handholds) == [0, 1]
    graph = brachiate.ReachGraph(scene)
    r = brachiate.clear_plan(scene, block, brachiate.PhysicsSolver(), graph=graph)
    assert r.ok and r.clear and r.rounds == 2 and r.arms
    assert list(r.path.handholds) == [0, 2, 1]
    (b,) = r.blocked
    assert (b.a, b.b, b.solver, b.by_solver) == (0, 1, "physics", True)
    assert b.clearance < 0 and b.frame >= 0 and b.part
    assert b.reason("block.obj").startswith("the physics solver's swing between handholds 0 and 1 meets block.obj")
    assert graph.blocked(0, 1) is not None and not graph.has_edge(0, 1)  # the graph keeps the block
    assert r.clearance.ok and r.animation.complete
    assert "clear path of 2 swings after 2 plans (1 swing blocked by the solver)" in r.summary()
    # plan(clear_of=) is the same plan.
    assert list(brachiate.plan(scene, clear_of=block, solver=brachiate.PhysicsSolver()).handholds) == [0, 2, 1]


def test_with_every_way_blocked_the_no_path_names_the_solver_swing():
    _, block = detour()
    scene = brachiate.Scene.from_arrays(np.array([[0, 0, 3], [1.2, 0, 3]], dtype=float), start=0, goal=1)
    # A graph without the model's test: the solver's animation alone finds the block.
    r = brachiate.clear_plan(scene, block, graph=brachiate.ReachGraph(scene))
    assert not r.ok and r.path is None and r.rounds == 2
    assert "the keyframe solver's swing between handholds 0 and 1 meets" in r.no_path.message
    with pytest.raises(brachiate.NoPathError, match="The geometry blocks the one swing"):
        brachiate.plan(scene, clear_of=block)
    with pytest.raises(brachiate.InvalidArgument, match="max_rounds is 0"):
        brachiate.clear_plan(scene, block, max_rounds=0)
    with pytest.raises(brachiate.InvalidArgument, match="solver is for clear_of"):
        brachiate.plan(scene, solver=brachiate.KeyframeSolver())


def test_a_point_inside_a_cube_has_a_negative_distance():
    cube = box((0, 0, 0), (1, 1, 1))
    assert cube.inside([0.5, 0.5, 0.5]) and not cube.inside([1.5, 0.5, 0.5])
    assert cube.signed_distance([0.25, 0.5, 0.5]) == pytest.approx(-0.25, abs=1e-12)
    assert cube.signed_distance([1.5, 0.5, 0.5]) == pytest.approx(0.5, abs=1e-12)
    d = cube.signed_distances(np.array([[0.5, 0.5, 0.9], [0.5, 0.5, 1.2]]))
    assert d == pytest.approx([-0.1, 0.2], abs=1e-12)
    assert cube.segment_distance([3, 0.5, 0.5], [4, 0.5, 0.5], below=2.5) == pytest.approx(2.0)
    assert cube.segment_distance([3, 0.5, 0.5], [4, 0.5, 0.5], below=1.5) == float("inf")


def test_info_quality_geometry_prints_the_clearance_beside_the_report(tmp_path):
    scene, block = detour()
    f = tmp_path / "detour.json"
    scene.save(str(f))
    mesh = tmp_path / "block.obj"
    block.save_obj(str(mesh))
    r = subprocess.run([sys.executable, "-m", "brachiate", "info", "--quality", "--geometry", str(mesh), str(f),
                        "--json"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    assert info["path"] == "planned clear of the mesh: 1 plan, 0 swings blocked by the solver"  # the model path
    assert info["mesh_clear"] is True and info["mesh_body_frames_inside"] == 0
    assert info["mesh_rig_frames_inside"] == 0 and info["mesh_arm_frames_inside"] == 0
    assert info["mesh_body_distance_m"] >= 0.15 and "max_hand_foot_speed_m_s" in info
    text = subprocess.run([sys.executable, "-m", "brachiate", "info", "--quality", "--geometry", str(mesh), str(f)],
                          capture_output=True, text=True)
    assert text.returncode == 0 and "mesh_rig_gap_m" in text.stdout
    bad = subprocess.run([sys.executable, "-m", "brachiate", "info", "--geometry", str(mesh), str(f)],
                         capture_output=True, text=True)
    assert bad.returncode == 1 and "give --quality too" in bad.stderr

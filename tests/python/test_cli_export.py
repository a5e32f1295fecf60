"""The command line's round trip sample -> plan -> animate -> export, read back by other readers,
and its refusals: every bad input exits non-zero with one line that says why."""

import csv
import json
import struct
import subprocess
import sys

import numpy as np
import pytest

import brachiate


def run(*args, cwd=None, env=None):
    return subprocess.run([sys.executable, "-m", "brachiate", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, env=env)


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    d = tmp_path_factory.mktemp("round_trip")
    forest, planned = d / "forest.json", d / "planned.json"
    r = run("sample", "--box-min", "0,0,3", "--box-max", "8,3,5", "--cell", "0.9", "--seed", "2", "--out", forest)
    assert r.returncode == 0, r.stderr
    r = run("plan", forest, "--out", planned)
    assert r.returncode == 0, r.stderr
    return forest, planned


def test_round_trip_sample_plan_animate_export(planned, tmp_path):
    forest, planned_file = planned
    scene = brachiate.Scene.load(planned_file)
    path = brachiate.plan(brachiate.Scene.load(forest))
    assert scene.path == list(path.handholds)

    r = run("animate", planned_file, "--fps", "30", "--out", tmp_path / "a.csv")
    assert r.returncode == 0, r.stderr
    assert f"animated   {path.swing_count} swings (the scene's stored path)" in r.stdout

    outs = [tmp_path / "x" / f"swing.{ext}" for ext in ("glb", "gltf", "bvh", "csv", "json")]
    args = ["export", planned_file, "--fps", "30", "--solver", "blend", "--weights", "0,1", "--weight", "0.5"]
    for o in outs:
        args += ["--out", o]
    r = run(*args)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    expected = brachiate.animate(scene, path, brachiate.BlendSolver(), fps=30, weights=[0, 1], default_weight=0.5)
    frames, joints = expected.frame_count, len(brachiate.JOINT_NAMES)

    glb = outs[0].read_bytes()
    magic, version, length = struct.unpack_from("<4sII", glb, 0)
    chunk_len, chunk_type = struct.unpack_from("<II", glb, 12)
    assert (magic, version, length) == (b"glTF", 2, len(glb))
    assert chunk_type == 0x4E4F534A  # "JSON"
    doc = json.loads(glb[20:20 + chunk_len])
    assert len(doc["animations"]) == 1 and doc["skins"]
    assert doc["accessors"][doc["animations"][0]["samplers"][0]["input"]]["count"] == frames

    gltf = json.loads(outs[1].read_text())
    assert gltf["asset"]["version"] == "2.0" and gltf["buffers"][0]["uri"].startswith("data:")

    bvh = outs[2].read_text().splitlines()
    assert bvh[0] == "HIERARCHY"
    assert f"Frames: {frames}" in bvh

    with open(outs[3], newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:2] == ["frame", "time"] and len(rows[0]) == 2 + 3 * joints + 2
    assert len(rows) == frames + 1
    table = np.array([[float(v) for v in row[2:2 + 3 * joints]] for row in rows[1:]])
    np.testing.assert_allclose(table.reshape(frames, joints, 3), expected.positions, atol=1e-9)

    anim = json.loads(outs[4].read_text())
    assert anim["format"] == "brachiate-animation" and len(anim["frames"]) == frames
    assert [s["solver"] for s in anim["swings"]] == ["blend"] * path.swing_count


def test_info_summarises_scenes_and_animations(planned, tmp_path):
    forest, planned_file = planned
    r = run("export", planned_file, "--solver", "physics", "--fps", "24", "--out", tmp_path / "a.json",
            "--out", tmp_path / "a.glb", "--out", tmp_path / "a.bvh")
    assert r.returncode == 0, r.stderr
    r = run("info", tmp_path / "a.json", "--json")
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    scene = brachiate.Scene.load(planned_file)
    expected = brachiate.animate(scene, scene.path, brachiate.PhysicsSolver(), fps=24)
    assert info["kind"] == "animation"
    assert info["frames"] == expected.frame_count and info["fps"] == 24
    assert info["swings"] == len(expected.swings) and info["solvers"] == ["physics"]
    assert info["complete"] is expected.complete
    assert info["holds"] == [scene.start, scene.goal]

    info = json.loads(run("info", tmp_path / "a.glb", "--json").stdout)
    assert info["kind"] == "glb" and info["animations"] == 1 and info["skins"] == 1
    assert info["duration_s"] == pytest.approx(expected.times[-1], abs=1e-4)
    info = json.loads(run("info", tmp_path / "a.bvh", "--json").stdout)
    assert info["frames"] == expected.frame_count and info["fps"] == pytest.approx(24, abs=1e-3)

    info = json.loads(run("info", planned_file, "--json").stdout)
    assert info["kind"] == "scene" and info["handholds"] == len(scene)
    assert info["planned_path"] == len(scene.path)
    text = run("info", tmp_path / "a.json").stdout
    assert "swings" in text and "complete" in text


def test_export_picks_the_format_by_extension_or_flag(planned, tmp_path):
    _, planned_file = planned
    r = run("export", planned_file, "--format", "csv", "--out", tmp_path / "take1.txt")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "take1.txt").read_text().startswith("frame,time,Hips.x")
    r = run("export", planned_file, "--rigid", "--path-only", "--out", tmp_path / "rigid.glb")
    assert r.returncode == 0, r.stderr
    assert json.loads(run("info", tmp_path / "rigid.glb", "--json").stdout)["skins"] == 0


def one_line_failure(r, code, *words):
    assert r.returncode == code, (r.returncode, r.stdout, r.stderr)
    assert r.stderr.count("\n") == 1 and r.stderr.endswith("\n"), r.stderr
    assert "Traceback" not in r.stderr
    for w in words:
        assert w in r.stderr, r.stderr


def test_bad_input_exits_non_zero_with_a_one_line_reason(planned, tmp_path):
    _, planned_file = planned
    one_line_failure(run("export", planned_file, "--out", tmp_path / "a.fbx"), 1, "a.fbx", "--format")
    assert not (tmp_path / "a.fbx").exists()
    one_line_failure(run("export", planned_file), 2, "--out")
    one_line_failure(run("export", planned_file, "--weights", "0,x", "--out", tmp_path / "a.glb"), 2, "0,x")
    one_line_failure(run("export", planned_file, "--solver", "blend", "--weights", "0,2", "--out",
                         tmp_path / "a.glb"), 1, "weight")
    one_line_failure(run("export", planned_file, "--fps", "0", "--out", tmp_path / "a.glb"), 1, "fps")
    one_line_failure(run("export", tmp_path / "absent.json", "--out", tmp_path / "a.glb"), 1, "absent.json")
    one_line_failure(run("animate", planned_file, "--solver", "magic"), 2, "magic")
    one_line_failure(run("frobnicate"), 2, "frobnicate")
    one_line_failure(run("sample", "--box-min", "0,0", "--out", tmp_path / "s.json"), 2, "X,Y,Z")

    broken = tmp_path / "broken.json"
    broken.write_text('{"format": "brachiate-animation", "frames": []}')
    one_line_failure(run("info", broken), 1, "not a brachiate animation")
    fake = tmp_path / "fake.glb"
    fake.write_bytes(b"not a glb at all, really")
    one_line_failure(run("info", fake), 1, "glTF")
    one_line_failure(run("info", tmp_path / "nothing.json"), 1, "nothing.json")

    blocker = tmp_path / "file"
    blocker.write_text("")
    one_line_failure(run("export", planned_file, "--out", blocker / "a.glb"), 1)

    far = brachiate.Scene.from_arrays(np.array([[0.0, 0, 5], [1.0, 0, 5], [9.0, 0, 5]]), start=0, goal=2)
    far.save(tmp_path / "far.json")
    one_line_failure(run("export", tmp_path / "far.json", "--out", tmp_path / "far.glb"), 2, "no path")


def test_help_shows_examples_for_every_command():
    r = run("--help")
    assert r.returncode == 0 and "examples:" in r.stdout
    for cmd in ("sample", "plan", "animate", "export", "render", "info", "validate"):
        assert cmd in r.stdout
        h = run(cmd, "--help")
        assert h.returncode == 0, h.stderr
        assert "example" in h.stdout and f"brachiate {cmd}" in h.stdout


def test_progress_is_drawn_only_when_asked_and_ends_clean(planned, tmp_path):
    _, planned_file = planned
    outs = [tmp_path / f"p.{ext}" for ext in ("glb", "bvh", "csv")]
    args = ["export", planned_file]
    for o in outs:
        args += ["--out", o]
    import os
    r = run(*args, env={**os.environ, "BRACHIATE_PROGRESS": "1"})
    assert r.returncode == 0, r.stderr
    assert "exporting [" in r.stderr and "3/3" in r.stderr
    r = run(*args)
    assert r.stderr == ""

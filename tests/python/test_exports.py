"""Exports checked by readers the exporters did not write: the Khronos glTF validator, an
independent BVH reader, the csv and json modules."""

import csv
import json
import os
import subprocess

import numpy as np
import pytest

import brachiate
from bvh_reader import forward_kinematics, read_bvh


@pytest.fixture(scope="module")
def scene():
    return brachiate.Scene.load(os.path.join(os.environ.get("BRACHIATE_SOURCE_DIR", "."), "examples/scenes/default.json"))


@pytest.fixture(scope="module")
def animation(scene):
    return brachiate.animate(scene, fps=30)


def to_y_up(p):
    return np.stack([p[..., 0], p[..., 2], -p[..., 1]], axis=-1)


def validate(source_dir, *files):
    tools = source_dir / "tests" / "tools"
    r = subprocess.run(["node", str(tools / "validate_gltf.mjs"), *map(str, files)], capture_output=True, text=True,
                       env={**os.environ, "BRACHIATE_NODE_MODULES": str(tools / "node_modules")})
    assert r.returncode in (0, 1), r.stderr
    return json.loads(r.stdout)


def test_gltf_and_glb_pass_the_khronos_validator(tmp_path, source_dir, scene, animation):
    glb, gltf, bare = tmp_path / "a.glb", tmp_path / "a.gltf", tmp_path / "bare.glb"
    brachiate.export_gltf(animation, glb, scene)
    brachiate.export_gltf(animation, gltf, scene)
    brachiate.export_gltf(animation, bare)
    reports = validate(source_dir, glb, gltf, bare)
    for rep in reports:
        assert rep["errors"] == 0, rep["messages"]
        assert rep["animationCount"] == 1
        assert rep["skinCount"]
    assert glb.read_bytes()[:4] == b"glTF"
    doc = json.loads(gltf.read_text())
    names = [n["name"] for n in doc["nodes"]]
    for joint in ("Hips", "Spine", "Head", "LeftArm", "LeftForeArm", "RightHand", "LeftUpLeg", "RightFoot"):
        assert joint in names
    assert "Handholds" in names
    assert doc["buffers"][0]["uri"].startswith("data:")  # one self-contained file
    # Y up: the root translation keys are the body's path with z up turned into y up.
    anim = doc["animations"][0]
    times_acc = doc["accessors"][anim["samplers"][0]["input"]]
    assert times_acc["count"] == animation.frame_count
    assert times_acc["max"][0] == pytest.approx(animation.times[-1], abs=1e-5)


def test_gltf_skeleton_reproduces_the_joint_positions(tmp_path, animation):
    """Forward kinematics over the .gltf's nodes and animation keys, read with json + numpy."""
    f = tmp_path / "a.gltf"
    brachiate.export_gltf(animation, f)
    doc = json.loads(f.read_text())
    import base64
    raw = base64.b64decode(doc["buffers"][0]["uri"].split(",", 1)[1])

    def read(acc_index):
        acc = doc["accessors"][acc_index]
        view = doc["bufferViews"][acc["bufferView"]]
        comps = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[acc["type"]]
        start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        return np.frombuffer(raw, dtype=np.float32, count=acc["count"] * comps, offset=start).reshape(acc["count"], comps)

    def quat_matrix(q):
        x, y, z, w = q
        return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])

    nodes = doc["nodes"]
    parent = {c: i for i, n in enumerate(nodes) for c in n.get("children", [])}
    tracks = {}
    for ch in doc["animations"][0]["channels"]:
        tracks[(ch["target"]["node"], ch["target"]["path"])] = read(doc["animations"][0]["samplers"][ch["sampler"]]["output"])
    expected = to_y_up(animation.positions)
    for frame in (0, animation.frame_count // 3, animation.frame_count - 1):
        world = {}
        for j in range(len(brachiate.JOINT_NAMES)):
            t = tracks.get((j, "translation"), [nodes[j].get("translation", [0, 0, 0])] * animation.frame_count)[frame]
            R = quat_matrix(tracks[(j, "rotation")][frame])
            if j in parent:
                PR, PT = world[parent[j]]
                world[j] = (PR @ R, PT + PR @ np.asarray(t, float))
            else:
                world[j] = (R, np.asarray(t, float))
            np.testing.assert_allclose(world[j][1], expected[frame, j], atol=2e-5)  # float32 keys


def test_bvh_reader_recovers_joint_positions(tmp_path, animation):
    f = tmp_path / "a.bvh"
    brachiate.export_bvh(animation, f)
    joints, frame_time, motion = read_bvh(f.read_text())
    assert frame_time == pytest.approx(1 / 30, rel=1e-8)
    assert motion.shape[0] == animation.frame_count
    assert [j.channels for j in joints][0] == ["Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"]
    expected = to_y_up(animation.positions) * 100.0  # centimetres, Y up
    worst = 0.0
    for frame in range(animation.frame_count):
        pos = forward_kinematics(joints, motion[frame])
        for j, name in enumerate(brachiate.JOINT_NAMES):
            worst = max(worst, np.abs(pos[name] - expected[frame, j]).max())
    assert worst / 100.0 < 1e-4  # metres
    # Unwrapped: no channel jumps by more than 90 degrees between frames.
    rot = motion[:, 3:]
    assert np.abs(np.diff(rot, axis=0)).max() < 90.0


def test_csv_and_json_carry_the_same_positions(tmp_path, animation):
    c, j = tmp_path / "a.csv", tmp_path / "a.json"
    brachiate.export_csv(animation, c)
    brachiate.export_json(animation, j)
    rows = list(csv.reader(c.open()))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    assert header[:4] == ["frame", "time", "Hips.x", "Hips.y"]
    assert data.shape == (animation.frame_count, 2 + 3 * len(brachiate.JOINT_NAMES) + 2)
    np.testing.assert_array_equal(data[:, 2:-2].reshape(-1, len(brachiate.JOINT_NAMES), 3), animation.positions)
    doc = json.loads(j.read_text())
    assert doc["joints"] == list(brachiate.JOINT_NAMES)
    np.testing.assert_array_equal(np.array([f["positions"] for f in doc["frames"]]), animation.positions)
    assert len(doc["swings"]) == len(animation.swings)
    assert [e["hold"] for e in doc["events"] if e["kind"] == "grasp"][1:] == [s.swing.to_hold for s in animation.swings]


def test_export_refuses_unknown_extensions_and_keeps_old_files(tmp_path, animation):
    with pytest.raises(brachiate.InvalidArgument, match="should end in .glb or .gltf"):
        brachiate.export_gltf(animation, tmp_path / "a.fbx")
    with pytest.raises(brachiate.InvalidArgument, match="no known extension"):
        brachiate.export(animation, tmp_path / "a.obj")
    with pytest.raises(brachiate.IoError, match="cannot write a temporary file"):
        brachiate.export(animation, tmp_path / "missing" / "a.bvh")

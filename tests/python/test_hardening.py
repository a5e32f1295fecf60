"""Regression cases of issue 19 (hostile input): each is refused with one line naming the field or the
line and column, with values cut short; never a traceback, a crash or a file lost or half written."""

import json
import os
import struct
import subprocess
import sys

import pytest

import brachiate

GOOD = {"format": "brachiate-scene", "version": 1, "start": 0, "goal": 2,
        "handholds": [{"id": 0, "position": [0, 0, 5]}, {"id": 1, "position": [1.0, 0, 5]},
                      {"id": 2, "position": [2.0, 0, 5]}]}


def run(*args, env=None):
    return subprocess.run([sys.executable, "-m", "brachiate", *map(str, args)], capture_output=True, text=True,
                          env=env)


def one_line_failure(r, code, *words):
    assert r.returncode == code, (r.returncode, r.stdout, r.stderr)
    assert "Traceback" not in r.stderr, r.stderr
    assert r.stderr.startswith("brachiate: ") and r.stderr.count("\n") == 1, r.stderr
    for w in words:
        assert w in r.stderr, r.stderr
    return r.stderr


@pytest.fixture
def scene_file(tmp_path):
    f = tmp_path / "good.json"
    f.write_text(json.dumps(GOOD))
    return f


def test_deep_nesting_under_format_is_refused_not_a_segfault(tmp_path):
    text = '{"format": ' + "[" * 100_000 + "]" * 100_000 + ', "version": 1}'
    with pytest.raises(brachiate.SceneError, match=r"format\[0\]\[0\].* is nested deeper than 64 levels"):
        brachiate.Scene.from_json(text, "deep.json")
    f = tmp_path / "deep.json"
    f.write_text(text)
    message = one_line_failure(run("validate", f), 1, "nested deeper than 64 levels")
    assert len(message) < 160 + len(str(f))


def test_invalid_utf8_is_a_scene_error_not_unicode_decode_error(tmp_path):
    f = tmp_path / "ff.json"
    f.write_bytes(b"\xff")
    with pytest.raises(brachiate.SceneError, match="line 1, column 1: byte 0xff is not UTF-8"):
        brachiate.Scene.load(f)
    one_line_failure(run("validate", f), 1, "byte 0xff is not UTF-8")
    one_line_failure(run("info", f), 1, "byte 0xff is not UTF-8")
    one_line_failure(run("plan", f), 1, "byte 0xff is not UTF-8")


def test_messages_cut_values_to_an_excerpt():
    doc = dict(GOOD, format="x" * 523_116)
    with pytest.raises(brachiate.SceneError) as e:
        brachiate.Scene.from_json(json.dumps(doc))
    assert len(str(e.value)) < 200 and "(523116 bytes)" in str(e.value)
    doc = dict(GOOD)
    doc["y" * 100_000] = 1
    with pytest.raises(brachiate.SceneError) as e:
        brachiate.Scene.from_json(json.dumps(doc))
    assert len(str(e.value)) < 400 and "unknown field" in str(e.value)


def test_number_overflow_names_the_field_and_the_line_and_column():
    text = json.dumps(GOOD, indent=1).replace('"goal": 2', '"goal": 2,\n "gibbon": {"mass": 1e999}')
    with pytest.raises(brachiate.SceneError, match=r"^scene: gibbon.mass at line \d+, column \d+: number overflow "
                                                   r"parsing '1e999'"):
        brachiate.Scene.from_json(text)


def test_duplicate_keys_are_refused():
    text = json.dumps(GOOD).replace('"goal": 2', '"goal": 2, "goal": 1')
    with pytest.raises(brachiate.SceneError, match="goal appears twice"):
        brachiate.Scene.from_json(text)


@pytest.mark.parametrize("change, words", [
    (lambda d: d["handholds"][1].update(position=[1, 0, 1e16]), "handholds[1].position[2] is 1e+16 m"),
    (lambda d: d["handholds"][1].update(position=[1e300, 0, 5]), "within 1e+06 m"),
    (lambda d: d.update(world={"gravity": [0, 0, -1e-12]}), "must be at least 0.1 and at most 100"),
    (lambda d: d.update(gibbon={"arm_length": 1e-300, "upper_arm_length": 0.01, "forearm_length": 0.01}),
     "gibbon.arm_length is 1e-300 m"),
])
def test_scene_limits_that_bound_the_work_downstream(tmp_path, change, words):
    doc = json.loads(json.dumps(GOOD))
    change(doc)
    f = tmp_path / "limit.json"
    f.write_text(json.dumps(doc))
    with pytest.raises(brachiate.SceneError, match="scene"):
        brachiate.Scene.from_json(json.dumps(doc))
    one_line_failure(run("animate", f), 1, words)


def test_an_in_memory_scene_beyond_the_limits_is_refused_by_validate():
    s = brachiate.Scene.from_json(json.dumps(GOOD))
    s.move_handhold(1, (1.0, 0.0, 1e16))
    with pytest.raises(brachiate.SceneError, match=r"handholds\[1\].position\[2\] is 1e\+16 m"):
        s.validate()
    s = brachiate.Scene.from_json(json.dumps(GOOD))
    w = s.world
    w.gravity = (0.0, 0.0, -1e-12)
    s.world = w
    with pytest.raises(brachiate.SceneError, match="world.gravity has magnitude 1e-12"):
        s.validate()


BVH_HEAD = "HIERARCHY\nROOT body\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\n"


@pytest.mark.parametrize("name, data, words", [
    ("zero.bvh", BVH_HEAD + "Frames: 2\nFrame Time: 0\n0 0 0\n0 0 0\n", "line 9: Frame Time must be a positive"),
    ("nan.bvh", BVH_HEAD + "Frames: 2\nFrame Time: nan\n", "Frame Time must be a positive"),
    ("tiny.bvh", BVH_HEAD + "Frames: 2\nFrame Time: 1e-320\n", "too short for a frame rate"),
    ("nonum.bvh", BVH_HEAD + "Frames:\nFrame Time: 0.1\n", "line 8: 'Frames:' must be followed by a whole number"),
    ("huge.bvh", BVH_HEAD + "Frames: " + "9" * 5000 + "\nFrame Time: 0.1\n", "whole number"),
    ("bytes.bvh", b"\xff\xfe", "byte 0xff at offset 0 is not UTF-8"),
    ("list.glb", None, "the glTF JSON is list"),
    ("noacc.gltf", json.dumps({"asset": {"version": "2.0"}, "animations": [{"samplers": [{"input": 0}]}]}),
     "animations[0].samplers[0].input is accessor 0, but the file has 0 accessors"),
    ("strs.gltf", json.dumps({"asset": {"version": "2.0"}, "accessors": "x", "animations": []}),
     "accessors must be an array"),
    ("deep.gltf", "[" * 100_000 + "]" * 100_000, "nested deeper than 64 levels"),
    ("nan.gltf", '{"asset": {}, "accessors": [{"max": [NaN]}]}', "NaN is not JSON"),
    ("dup.gltf", '{"asset": {}, "asset": {}}', "appears twice"),
    ("ff.gltf", b'{"asset": "\xff"}', "byte 0xff"),
    ("anim.json", json.dumps({"format": "brachiate-animation", "swings": [[1]], "frames": [], "joints": [],
                              "fps": 1}), "not a brachiate animation (swings[0] must be an object"),
    ("anim2.json", json.dumps({"format": "brachiate-animation", "swings": [], "frames": [{"time": 1e308 * 10}],
                               "joints": [], "fps": 1}).replace("Infinity", "1e999"), "not finite"),
])
def test_info_refuses_broken_files_without_a_traceback(tmp_path, name, data, words):
    f = tmp_path / name
    if data is None:  # a glb whose JSON chunk is a list
        chunk = b"[1, 2, 3]  "
        data = b"glTF" + struct.pack("<II", 2, 20 + len(chunk)) + struct.pack("<II", len(chunk), 0x4E4F534A) + chunk
    f.write_bytes(data if isinstance(data, bytes) else data.encode())
    one_line_failure(run("info", f), 1, words)


def test_info_of_a_folder_is_one_line(tmp_path):
    (tmp_path / "d.glb").mkdir()
    one_line_failure(run("info", tmp_path / "d.glb"), 1, "is a folder")


def test_a_second_unwritable_out_is_refused_before_anything_is_written(tmp_path, scene_file):
    first = tmp_path / "first.bvh"
    blocker = tmp_path / "blocker"
    blocker.write_text("")
    one_line_failure(run("export", scene_file, "--out", first, "--out", blocker / "second.csv"), 1,
                     "blocker is a file, not a folder")
    assert not first.exists()
    (tmp_path / "folder.csv").mkdir()
    one_line_failure(run("export", scene_file, "--out", first, "--out", tmp_path / "folder.csv"), 1, "is a folder")
    assert not first.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no probe or temporary file left  # no probe or temporary file left


def test_render_to_a_gif_is_refused_clearly_before_any_work(tmp_path, scene_file):
    out = tmp_path / "r.gif"
    one_line_failure(run("render", scene_file, "--out", out), 1, "r.gif", ".png", ".mp4", "not .gif")
    assert not out.exists()
    (tmp_path / "a_file").write_text("x")
    one_line_failure(run("render", scene_file, "--out", tmp_path / "a_file"), 1, "a PNG sequence goes into a folder")


def test_a_save_that_fails_midway_leaves_the_existing_file(tmp_path):
    """A file-size limit makes the write fail part way (as a full disk would)."""
    big = brachiate.sample_scene(box_max=(30, 8, 8), cell_size=0.5)
    target = tmp_path / "keep.json"
    brachiate.Scene.from_json(json.dumps(GOOD)).save(target)
    before = target.read_bytes()
    code = ("import resource, signal, sys, brachiate\n"
            "signal.signal(signal.SIGXFSZ, signal.SIG_IGN)\n"
            "resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))\n"
            "s = brachiate.Scene.from_json(open(sys.argv[1]).read())\n"
            "try:\n    s.save(sys.argv[2])\nexcept brachiate.IoError as e:\n    print(e)\n")
    (tmp_path / "big.json").write_text(big.to_json())
    r = subprocess.run([sys.executable, "-c", code, tmp_path / "big.json", target], capture_output=True, text=True,
                       env=os.environ)
    assert "the existing file is unchanged" in r.stdout, (r.stdout, r.stderr)
    assert target.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.json", "keep.json"]

"""The command line round trip and its refusals."""

import subprocess
import sys

import brachiate


def run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "brachiate", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd)


def test_sample_then_plan_writes_a_scene_with_its_path(tmp_path):
    forest = tmp_path / "forest.json"
    r = run("sample", "--box-min", "0,0,3", "--box-max", "10,4,5", "--cell", "0.8", "--seed", "4", "--out", forest)
    assert r.returncode == 0, r.stderr
    planned = tmp_path / "out" / "planned.json"
    r = run("plan", forest, "--out", planned)
    assert r.returncode == 0, r.stderr
    assert "swings" in r.stdout and "edges" in r.stdout
    scene = brachiate.Scene.load(planned)
    path = brachiate.plan(brachiate.Scene.load(forest))
    assert scene.path == list(path.handholds)
    assert f"{path.swing_count} swings" in r.stdout


def test_bad_input_exits_non_zero_with_one_line(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{ nope")
    r = run("plan", bad)
    assert r.returncode == 1
    assert r.stderr.count("\n") == 1 and "is not valid JSON at line 1" in r.stderr
    r = run("validate", tmp_path / "absent.json")
    assert r.returncode == 1 and "no such file" in r.stderr
    r = run("sample", "--cell", "-2", "--out", tmp_path / "x.json")
    assert r.returncode == 1 and "cell_size is -2" in r.stderr
    assert not (tmp_path / "x.json").exists()


def test_demo_scene_plans(source_dir):
    r = run("plan", source_dir / "examples" / "scenes" / "default.json")
    assert r.returncode == 0, r.stderr
    assert "handholds  276" in r.stdout


def test_info_quality_reports_the_motion_of_a_scene(tmp_path, source_dir):
    import json as _json
    import subprocess as _sp
    import sys as _sys
    scene = source_dir / "examples" / "scenes" / "default.json"
    r = _sp.run([_sys.executable, "-m", "brachiate", "info", str(scene), "--quality", "--json", "--fps", "120"],
                capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    info = _json.loads(r.stdout)
    assert info["swings"] >= 1 and info["complete"] is True
    assert info["locked_hand_error_m"] < 1e-3
    assert info["max_torso_turn_deg_per_120th"] < 6.0
    assert len(info["swing_durations_s"]) == info["swings"]

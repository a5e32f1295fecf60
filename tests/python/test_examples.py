"""Every script in examples/ runs, in under a minute, and writes what it says."""

import csv
import json
import os
import struct
import subprocess
import sys
import time

import pytest

import brachiate

EXAMPLES = ("plan_forest", "blend_path", "physics_sweep", "batch_export", "batch_courses")  # batch_courses: test_batch.py


def run_example(source_dir, name, out, *args):
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, str(source_dir / "examples" / f"{name}.py"), "--out", str(out), *args],
                       capture_output=True, text=True, timeout=60, env={**os.environ, "MPLBACKEND": "Agg"})
    elapsed = time.perf_counter() - t0
    assert r.returncode == 0, r.stdout + r.stderr
    assert elapsed < 60
    return r.stdout


def glb_json(path):
    data = path.read_bytes()
    magic, version, length = struct.unpack_from("<4sII", data)
    assert (magic, version, length) == (b"glTF", 2, len(data))
    n, _ = struct.unpack_from("<II", data, 12)
    return json.loads(data[20:20 + n])


def test_every_example_is_tested(source_dir):
    scripts = sorted(p.stem for p in (source_dir / "examples").glob("*.py"))
    assert scripts == sorted(EXAMPLES)


def test_plan_forest(source_dir, tmp_path):
    out = run_example(source_dir, "plan_forest", tmp_path)
    assert "Dijkstra agrees" in out and "no path: goal" in out
    scene = brachiate.Scene.load(tmp_path / "forest.json")
    assert scene.path is not None and scene.path[0] == scene.start and scene.path[-1] == scene.goal
    assert scene.path == list(brachiate.plan(scene).handholds)  # the saved forest is whole; only the graph was cut
    assert glb_json(tmp_path / "forest.glb")["animations"]


def test_blend_path(source_dir, tmp_path):
    out = run_example(source_dir, "blend_path", tmp_path)
    assert "weights ramp 0 -> 1" in out and "complete: True" in out
    with open(tmp_path / "blend.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:3] == ["frame", "time", "Hips.x"] and len(rows) > 100
    assert glb_json(tmp_path / "blend.glb")["skins"]


def test_physics_sweep_plots_period_against_spring(source_dir, tmp_path):
    out = run_example(source_dir, "physics_sweep", tmp_path, "--points", "7")
    for preset in ("lethargic", "normal", "vigorous"):
        assert preset in out
    png = (tmp_path / "physics_sweep.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", png[16:24])
    assert (width, height) == (700, 420)
    with open(tmp_path / "physics_sweep.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 7
    periods = [float(r["period_normal"]) for r in rows]
    assert all(0.6 < p < 1.0 for p in periods)  # every swing reached, at a gibbon's pace
    lethargic = [float(r["period_lethargic"]) for r in rows]
    assert min(lethargic) > max(periods)  # the lethargic preset swings slower at every strength


def test_batch_export_in_parallel_matches_a_serial_run(source_dir, tmp_path):
    out = run_example(source_dir, "batch_export", tmp_path, "--courses", "8", "--workers", "2")
    assert "identical  all 16 files" in out
    serial = sorted(p.name for p in (tmp_path / "batch_serial").iterdir())
    parallel = sorted(p.name for p in (tmp_path / "batch_parallel").iterdir())
    assert serial == parallel and len(serial) == 16
    for name in serial:
        assert (tmp_path / "batch_serial" / name).read_bytes() == (tmp_path / "batch_parallel" / name).read_bytes()

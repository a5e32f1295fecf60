"""Renders replace an existing file only once the new one is complete (run under xvfb-run by ctest):
a write that fails part way (here a file-size limit, as a full disk) leaves the old PNG or MP4 as it
was, and brachiate's own message comes first, with ffmpeg's after it on the same line."""

import json
import os
import subprocess
import sys

import pytest

GOOD = {"format": "brachiate-scene", "version": 1, "start": 0, "goal": 2,
        "handholds": [{"id": 0, "position": [0, 0, 5]}, {"id": 1, "position": [1.0, 0, 5]},
                      {"id": 2, "position": [2.0, 0, 5]}]}

# Runs the command line with writes limited to `limit` bytes (SIGXFSZ ignored: write() fails instead).
LIMITED = ("import resource, signal, sys\n"
           "signal.signal(signal.SIGXFSZ, signal.SIG_IGN)\n"
           "limit = int(sys.argv[1])\n"
           "resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))\n"
           "from brachiate.cli import main\n"
           "sys.exit(main(sys.argv[2:]))\n")


def render(*args, limit=None):
    cmd = [sys.executable, "-c", LIMITED, str(limit)] if limit else [sys.executable, "-m", "brachiate"]
    return subprocess.run(cmd + ["render", *map(str, args)], capture_output=True, text=True, env=os.environ)


@pytest.fixture
def scene_file(tmp_path):
    f = tmp_path / "s.json"
    f.write_text(json.dumps(GOOD))
    return f


@pytest.mark.parametrize("name, extra", [("still.png", ["--time", "0.3"]), ("video.mp4", ["--fps", "10"])])
def test_a_failed_render_keeps_the_existing_file(tmp_path, scene_file, name, extra):
    out = tmp_path / name
    r = render(scene_file, "--out", out, "--size", "320x240", *extra)
    assert r.returncode == 0, r.stderr
    before = out.read_bytes()
    assert len(before) > 2000
    r = render(scene_file, "--out", out, "--size", "640x480", *extra, limit=1000)
    assert r.returncode == 1, (r.stdout, r.stderr)
    assert r.stderr.startswith("brachiate: ") and r.stderr.count("\n") == 1, r.stderr
    assert "the existing file is unchanged" in r.stderr
    if name.endswith(".mp4"):
        assert "(ffmpeg: " in r.stderr  # ffmpeg's own line comes after brachiate's
    assert out.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["s.json", name])


def test_a_render_to_a_folder_writes_whole_frames(tmp_path, scene_file):
    folder = tmp_path / "frames"
    r = render(scene_file, "--out", folder, "--size", "160x120", "--fps", "4")
    assert r.returncode == 0, r.stderr
    frames = sorted(p.name for p in folder.iterdir())
    assert frames[0] == "frame_00000.png" and all(n.startswith("frame_") for n in frames)

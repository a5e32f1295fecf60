"""Rendering from Python (run under xvfb-run by ctest)."""

import subprocess
import sys

import numpy as np
import pytest

import brachiate
from brachiate import view


@pytest.fixture(scope="module")
def scene(source_dir):
    return brachiate.Scene.load(source_dir / "examples" / "scenes" / "default.json")


def test_render_returns_an_image_array(scene):
    anim = brachiate.animate(scene, fps=30)
    img = view.render(scene, anim, time=2.0, width=320, height=180, camera="follow")
    assert img.shape == (180, 320, 3) and img.dtype == np.uint8
    # Sky at the top, blue over red; something darker (the gibbon, the holds) in the middle.
    assert img[5].mean(axis=0)[2] > img[5].mean(axis=0)[0]
    assert img[40:140, 100:220].min() < 100
    later = view.render(scene, anim, time=2.5, width=320, height=180, camera="follow")
    err, glob, worst, diff = view.compare(img, later)
    assert err > 0.002 and diff.shape == img.shape
    assert view.compare(img, img)[0] == 0.0


def test_png_round_trip_and_repr(tmp_path, scene):
    img = view.render(scene, width=160, height=120)
    view.save_png(img, tmp_path / "a.png")
    np.testing.assert_array_equal(view.load_png(tmp_path / "a.png"), img)
    png = scene._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    anim = brachiate.animate(scene, fps=24)
    apng = anim._repr_png_()
    assert apng[:8] == b"\x89PNG\r\n\x1a\n" and apng != png


def test_bad_render_input_is_refused(scene):
    with pytest.raises(brachiate.InvalidArgument, match='camera "fisheye" is unknown'):
        view.render(scene, camera="fisheye")
    with pytest.raises(brachiate.InvalidArgument, match="size 4x4 is out of range"):
        view.render(scene, width=4, height=4)


def test_cli_render_writes_a_png_and_an_mp4(tmp_path, source_dir):
    scene = source_dir / "examples" / "scenes" / "default.json"
    still = tmp_path / "still.png"
    r = subprocess.run([sys.executable, "-m", "brachiate", "render", str(scene), "--out", str(still),
                        "--size", "320x180", "--camera", "frame"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert view.load_png(still).shape == (180, 320, 3)
    r = subprocess.run([sys.executable, "-m", "brachiate", "render", str(scene), "--out", str(tmp_path / "x.png"),
                        "--size", "big"], capture_output=True, text=True)
    assert r.returncode == 2 and "expected WIDTHxHEIGHT" in r.stderr

"""The exported .glb in a third-party viewer with no X server: PyPI's vtk (vtkGLTFImporter),
rendering through OSMesa, in its own environment (.deps/vtk-osmesa, made by scripts/install-deps).
The gibbon's parts must be where the core says at three animation times, within 1 cm."""

import json
import os
import shutil
import subprocess

import numpy as np
import pytest

import brachiate

TIMES = (0.5, 3.0, 7.0)


def part_centres(pose_positions):
    """Centres of the exported part meshes (export_gltf's parts), in the core's Z-up frame."""
    J = {n: i for i, n in enumerate(brachiate.JOINT_NAMES)}
    P = pose_positions
    hips = 0.5 * (P[J["LeftUpLeg"]] + P[J["RightUpLeg"]])
    out = [0.5 * (hips + P[J["Neck"]]), P[J["Head"]], 0.5 * (P[J["Neck"]] + P[J["Head"]])]
    for side in ("Left", "Right"):
        out += [0.5 * (P[J[side + "Arm"]] + P[J[side + "ForeArm"]]), 0.5 * (P[J[side + "ForeArm"]] + P[J[side + "Hand"]]),
                P[J[side + "Hand"]]]
    for side in ("Left", "Right"):
        out += [0.5 * (P[J[side + "UpLeg"]] + P[J[side + "Leg"]]), 0.5 * (P[J[side + "Leg"]] + P[J[side + "Foot"]]),
                P[J[side + "Foot"]]]
    return np.array(out)


def image_error(a, b):
    """brachiate.view.compare's measure, in numpy: max(mean, worst 16x16 block / 4)."""
    d = np.abs(a.astype(float) - b.astype(float)).mean(axis=2) / 255.0
    h, w = d.shape
    blocks = [d[y:y + 16, x:x + 16].mean() for y in range(0, h, 16) for x in range(0, w, 16)]
    return max(d.mean(), 0.25 * max(blocks))


def read_png(path, python):
    code = ("import sys, vtk, json\nfrom vtk.util.numpy_support import vtk_to_numpy\n"
            "r = vtk.vtkPNGReader(); r.SetFileName(sys.argv[1]); r.Update(); i = r.GetOutput()\n"
            "d = i.GetDimensions(); a = vtk_to_numpy(i.GetPointData().GetScalars()).reshape(d[1], d[0], -1)[::-1, :, :3]\n"
            "print(json.dumps(a.tolist()))")
    out = subprocess.run([python, "-c", code, str(path)], capture_output=True, text=True, check=True).stdout
    return np.array(json.loads(out), dtype=np.uint8)


@pytest.fixture(scope="module")
def osmesa_python(source_dir):
    python = source_dir / ".deps" / "vtk-osmesa" / "bin" / "python"
    assert python.exists(), "the OSMesa check needs .deps/vtk-osmesa: run scripts/install-deps"
    return python


def test_exported_glb_parts_are_where_the_core_puts_them(tmp_path, source_dir, osmesa_python):
    scene = brachiate.Scene.load(source_dir / "examples" / "scenes" / "default.json")
    anim = brachiate.animate(scene, fps=30)
    glb = tmp_path / "gibbon.glb"
    brachiate.export_gltf(anim, glb, skinned=False)
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}  # no X server at all
    env["VTK_DEFAULT_OPENGL_WINDOW"] = "vtkOSOpenGLRenderWindow"
    r = subprocess.run([str(osmesa_python), str(source_dir / "tests" / "python" / "osmesa_render.py"), str(glb),
                        str(tmp_path)] + [str(t) for t in TIMES], capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    report = json.loads(r.stdout.strip().splitlines()[-1])
    assert report["window"] == "vtkOSOpenGLRenderWindow"
    for frame, t in zip(report["frames"], TIMES):
        measured = np.array(frame["actors"])[:, :3]
        expected = part_centres(anim.sample(t).positions)
        expected_y_up = np.stack([expected[:, 0], expected[:, 2], -expected[:, 1]], axis=1)
        assert len(measured) == len(expected)
        for e in expected_y_up:
            gap = np.linalg.norm(measured - e, axis=1).min()
            assert gap < 0.01, f"t={t}: no part within 1 cm of {e} (nearest {gap:.4f} m)"

    # The picture against its baseline (BRACHIATE_RESET_BASELINES=1 rewrites it).
    actual_png = report["frames"][1]["png"]
    baseline = source_dir / "tests" / "baselines" / "osmesa_export.png"
    if os.environ.get("BRACHIATE_RESET_BASELINES") or not baseline.exists():
        missing = not baseline.exists()
        shutil.copy(actual_png, baseline)
        assert not missing, f"no baseline {baseline}: wrote the output there; check it and commit it"
        return
    err = image_error(read_png(actual_png, osmesa_python), read_png(baseline, osmesa_python))
    if err > 0.02:
        shutil.copy(actual_png, tmp_path / "osmesa_export.actual.png")
    assert err <= 0.02, f"OSMesa render differs from its baseline: error {err:.4f}; output in {tmp_path}"

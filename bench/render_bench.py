"""Rendering: milliseconds per 1280x720 frame and seconds to render the default animation to MP4,
beside PyPI vtk's OSMesa rendering of the same animation exported as .glb (a third-party viewer),
in the same run. Runs under xvfb-run (make bench does that).

    PYTHONPATH=build/bench/python xvfb-run -a .venv/bin/python bench/render_bench.py
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from statistics import median

import brachiate
from brachiate import view

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
from machine import machine_info  # noqa: E402

W, H = 1280, 720


def main() -> int:
    scene = brachiate.Scene.load(ROOT / "examples" / "scenes" / "default.json")
    anim = brachiate.animate(scene, fps=30)
    stills = []
    for t in (1.0, 2.0, 3.0, 4.0, 5.0):
        t0 = time.perf_counter()
        view.render(scene, anim, time=t, width=W, height=H, camera="follow")
        stills.append(time.perf_counter() - t0)
    with tempfile.TemporaryDirectory() as tmp:
        mp4 = Path(tmp) / "default.mp4"
        t0 = time.perf_counter()
        view.render_mp4(scene, anim, mp4, fps=30, width=W, height=H, camera="follow", progress=False)
        mp4_s = time.perf_counter() - t0
        frames = anim.frame_count
        # Peer: the same animation as .glb, rendered by PyPI vtk through OSMesa.
        glb = Path(tmp) / "gibbon.glb"
        brachiate.export_gltf(anim, glb, skinned=False)
        py = ROOT / ".deps" / "vtk-osmesa" / "bin" / "python"
        times = [str(round(0.5 + i / 30, 4)) for i in range(60)]
        env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
        env.update(VTK_DEFAULT_OPENGL_WINDOW="vtkOSOpenGLRenderWindow", BRACHIATE_OSMESA_SIZE=f"{W}x{H}")
        t0 = time.perf_counter()
        subprocess.run([str(py), str(ROOT / "tests" / "python" / "osmesa_render.py"), str(glb), tmp] + times,
                       check=True, capture_output=True, env=env)
        peer_s = (time.perf_counter() - t0) / len(times)
    ms_still = 1e3 * median(stills)
    ms_frame = 1e3 * mp4_s / frames
    print(f"Rendering at {W}x{H} (Mesa software rasteriser, 2 cores); default animation {frames} frames at 30 fps")
    print(f"  {'what':40s} {'brachiate':>12s} {'peer':>30s} {'ratio':>7s}")
    print(f"  {'one still (scene built each time), ms':40s} {ms_still:12.1f} {'-':>30s} {'-':>7s}")
    print(f"  {'per frame of an animation, ms':40s} {ms_frame:12.1f} {1e3 * peer_s:20.1f} (vtk OSMesa) {peer_s * 1e3 / ms_frame:6.1f}x")
    print(f"  {'default animation to MP4 (H.264), s':40s} {mp4_s:12.1f} {peer_s * frames:20.1f} (vtk, PNG) {peer_s * frames / mp4_s:6.1f}x")
    out = {"benchmark": "render", "machine": machine_info(), "width": W, "height": H, "frames": frames,
           "still_ms_median": ms_still, "frame_ms_in_mp4": ms_frame, "mp4_s": mp4_s,
           "peer_vtk_osmesa_frame_ms": 1e3 * peer_s}
    (HERE / "results").mkdir(exist_ok=True)
    (HERE / "results" / "render.json").write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

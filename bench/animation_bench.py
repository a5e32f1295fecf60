"""Key-based animation and export of a 100-swing path.

Frames solved per second by KeyframeSolver (no third-party tool solves brachiation, so the
figure is set beside real-time playback at 60 fps), and glTF export time beside pygltflib
writing the same model (read back from our .glb) in the same run. Medians.

    PYTHONPATH=build/bench/python .venv/bin/python bench/animation_bench.py
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path
from statistics import median

import numpy as np

import brachiate

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from machine import machine_info  # noqa: E402

SWINGS = 100
FPS = 60.0
REPEATS = 5


def course(swings: int, seed: int = 1) -> brachiate.Scene:
    """Holds 0.75 to 1.5 m apart (up to two reaches), heading and height wandering."""
    rng = np.random.default_rng(seed)
    pts = [np.array([0.0, 0.0, 5.0])]
    heading = 0.0
    for _ in range(swings):
        heading += rng.uniform(-0.6, 0.6)
        gap = rng.uniform(0.5, 1.0) * 1.5
        dz = rng.uniform(-0.3, 0.3) * gap
        flat = np.sqrt(gap * gap - dz * dz)
        pts.append(pts[-1] + [flat * np.cos(heading), flat * np.sin(heading), dz])
    return brachiate.Scene.from_arrays(np.array(pts), start=0, goal=swings)


def timed(fn, repeats=REPEATS):
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return median(out)


def main() -> int:
    import pygltflib

    scene = course(SWINGS)
    path = list(range(SWINGS + 1))
    anim = brachiate.animate(scene, path, fps=FPS)
    solve_s = timed(lambda: brachiate.animate(scene, path, fps=FPS))
    frames = anim.frame_count
    with tempfile.TemporaryDirectory() as tmp:
        glb = Path(tmp) / "a.glb"
        gltf_s = timed(lambda: brachiate.export_gltf(anim, glb, scene))
        bvh_s = timed(lambda: brachiate.export_bvh(anim, Path(tmp) / "a.bvh"))
        size = glb.stat().st_size
        model = pygltflib.GLTF2().load_binary(str(glb))
        peer_s = timed(lambda: model.save_binary(str(Path(tmp) / "peer.glb")))
        peer_size = (Path(tmp) / "peer.glb").stat().st_size

    fps_solved = frames / solve_s
    rows = [
        ("solve, frames per second", f"{fps_solved:,.0f}", f"{FPS:.0f} (real-time playback)", fps_solved / FPS),
        ("glTF .glb export, s", f"{gltf_s:.3f}", f"{peer_s:.3f} (pygltflib save_binary)", peer_s / gltf_s),
        ("BVH export, s", f"{bvh_s:.3f}", "-", None),
    ]
    print(f"Key-based animation of a {SWINGS}-swing path: {frames:,} frames at {FPS:g} fps, "
          f"{anim.end_time:.1f} s of motion; medians of {REPEATS}")
    print(f"  {'what':28s} {'brachiate':>12s}   {'peer':34s} {'ratio':>7s}")
    for what, ours, peer, ratio in rows:
        r = f"{ratio:6.1f}x" if ratio is not None else "      -"
        print(f"  {what:28s} {ours:>12s}   {peer:34s} {r}")
    print(f"  .glb size {size / 1e6:.2f} MB (pygltflib's rewrite {peer_size / 1e6:.2f} MB)")
    out = {
        "benchmark": "animation",
        "machine": machine_info(),
        "swings": SWINGS,
        "fps": FPS,
        "frames": frames,
        "solve_s_median": solve_s,
        "frames_per_second": fps_solved,
        "realtime_ratio": fps_solved / FPS,
        "gltf_export_s_median": gltf_s,
        "bvh_export_s_median": bvh_s,
        "peer_pygltflib_save_s_median": peer_s,
        "gltf_ratio_peer_over_ours": peer_s / gltf_s,
        "glb_bytes": size,
    }
    results = HERE / "results"
    results.mkdir(exist_ok=True)
    (results / "animation.json").write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

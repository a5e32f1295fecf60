"""USD export (usd-core, UsdSkel) of the 100-swing course beside the glTF export of the same animation.

The course of animation_bench.py, animated at 60 fps with KeyframeSolver; each file is written
REPEATS times in the same run and the medians compared (ratio = glTF time / USD time, so below 1
means USD is slower). The USD export builds the same skeleton, skinned mesh, handholds and per-frame
local transforms as the glTF writer, in Python through usd-core; the glTF writer is C++.

    PYTHONPATH=build/release/python .venv/bin/python bench/usd_export_bench.py
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

import brachiate
from brachiate.usd import local_transforms

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from animation_bench import FPS, REPEATS, SWINGS, course, timed  # noqa: E402
from machine import machine_info  # noqa: E402


def main() -> int:
    brachiate.usd.require_usd()
    scene = course(SWINGS)
    path = list(range(SWINGS + 1))
    anim = brachiate.animate(scene, path, fps=FPS)
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        glb = Path(tmp) / "a.glb"
        gltf_s = timed(lambda: brachiate.export_gltf(anim, glb, scene))
        results["glb"] = (gltf_s, glb.stat().st_size)
        for ext in ("usdc", "usda", "usdz"):
            out = Path(tmp) / f"a.{ext}"
            results[ext] = (timed(lambda: brachiate.export_usd(anim, out, scene)), out.stat().st_size)
        layered = Path(tmp) / "b.usdc"
        results["usdc+anim layer"] = (timed(lambda: brachiate.export_usd(anim, layered, scene, separate_animation=True)),
                                      layered.stat().st_size + (Path(tmp) / "b.anim.usdc").stat().st_size)
    local_s = timed(lambda: local_transforms(anim))

    print(f"USD export of a {SWINGS}-swing path: {anim.frame_count:,} frames at {FPS:g} fps, "
          f"{len(scene)} handholds; medians of {REPEATS}")
    print(f"  {'what':30s} {'brachiate USD, s':>16s}   {'peer: glTF .glb, s':>18s} {'ratio':>7s}  size")
    for what in ("usdc", "usda", "usdz", "usdc+anim layer"):
        usd_s, size = results[what]
        print(f"  {'.' + what + ' export':30s} {usd_s:16.3f}   {gltf_s:18.3f} {gltf_s / usd_s:6.2f}x  "
              f"{size / 1e6:.2f} MB (.glb {results['glb'][1] / 1e6:.2f} MB)")
    print(f"  of which local joint transforms (numpy) {local_s:.3f} s")
    out = {
        "benchmark": "usd_export",
        "machine": machine_info(),
        "swings": SWINGS,
        "fps": FPS,
        "frames": anim.frame_count,
        "handholds": len(scene),
        "repeats": REPEATS,
        "gltf_export_s_median": gltf_s,
        "glb_bytes": results["glb"][1],
        "usd": {k: {"export_s_median": v[0], "bytes": v[1], "ratio_gltf_over_usd": gltf_s / v[0]}
                for k, v in results.items() if k != "glb"},
        "local_transforms_s_median": local_s,
    }
    folder = HERE / "results"
    folder.mkdir(exist_ok=True)
    (folder / "usd_export.json").write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

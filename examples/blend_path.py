"""Blend weights along a path.

Animates the bundled forest three times, key-based, physics-based and with a BlendSolver whose
per-swing weight ramps from 0 (key-based) at the start to 1 (physics) at the goal, and prints the
swing durations side by side. Each blended swing runs both solvers from the state the previous
swing left, so only the first swing (weight 0) matches an independent run exactly; the others
follow the blend's own history. Writes the blended animation as glTF and CSV.

    python examples/blend_path.py --out out/examples
"""

from __future__ import annotations

import argparse
import os
from typing import List, Optional

import numpy as np

import brachiate

HERE = os.path.dirname(os.path.abspath(__file__))


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scene", default=os.path.join(HERE, "scenes", "default.json"))
    ap.add_argument("--out", default="out/examples", help="folder for the outputs")
    ap.add_argument("--fps", type=float, default=30.0)
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)

    scene = brachiate.Scene.load(args.scene)
    path = brachiate.plan(scene)
    n = path.swing_count
    weights = [float(w) for w in np.linspace(0.0, 1.0, n)]  # key-based at the start, physics at the goal

    physics = brachiate.PhysicsSolver("normal")
    key = brachiate.animate(scene, path, brachiate.KeyframeSolver(), fps=args.fps)
    phys = brachiate.animate(scene, path, physics, fps=args.fps)
    blend = brachiate.animate(scene, path, brachiate.BlendSolver(physics=physics), fps=args.fps, weights=weights)

    print(f"path       {n} swings, {path.length:.2f} m; weights ramp 0 -> 1")
    print(" swing   weight  key-based  physics   blend  (seconds)")
    for i, rec in enumerate(blend.swings):
        print(f"  {i:3d}    {rec.swing.weight:5.2f}   {key.swings[i].duration:6.3f}   {phys.swings[i].duration:6.3f}"
              f"  {rec.duration:6.3f}")
    # Weight 0 is the key-based swing unchanged; the first swing starts from the same state in both.
    assert abs(blend.swings[0].duration - key.swings[0].duration) < 1e-9
    print(f"total      key-based {key.end_time:.2f} s, physics {phys.end_time:.2f} s, blend {blend.end_time:.2f} s; "
          f"complete: {blend.complete}")
    if not blend.complete:
        print(f"           {blend.swings[-1].diagnostics.message}")

    for ext in ("glb", "csv"):
        f = os.path.join(args.out, f"blend.{ext}")
        brachiate.export(blend, f, scene)
        print(f"wrote      {f}")
    return 0 if blend.complete else 3


if __name__ == "__main__":
    raise SystemExit(main())

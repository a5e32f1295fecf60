"""Plan through a generated forest.

Samples a forest of handholds (trying the next seeds until start and goal are joined), builds its
reach graph, plans with A* and Dijkstra (the same length), then cuts the forest in two and shows
what the planner says when the goal is out of reach. Writes the planned scene and a glTF of the
key-based animation.

    python examples/plan_forest.py --out out/examples
"""

from __future__ import annotations

import argparse
import os
import time
from typing import List, Optional

import numpy as np

import brachiate


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="out/examples", help="folder for the outputs")
    ap.add_argument("--length", type=float, default=40.0, help="forest length along x, metres")
    ap.add_argument("--seed", type=int, default=7)
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)

    t0 = time.perf_counter()
    r = brachiate.sample_until_path(box_min=(0, 0, 3), box_max=(args.length, 8, 7), cell_size=0.9,
                                    empty_probability=0.25, seed=args.seed, max_attempts=20)
    if not r.ok:
        print(f"no forest with a path in 20 seeds from {args.seed}: {r.result.no_path.message}")
        return 1
    forest = r.scene
    print(f"forest     {len(forest)} handholds, seed {r.seed} ({r.attempts} attempt(s)), "
          f"{1e3 * (time.perf_counter() - t0):.0f} ms")

    graph = brachiate.ReachGraph(forest)  # max gap: two arm lengths
    print(f"graph      {graph.edge_count} reach edges, max gap {graph.max_gap:.2f} m")
    astar = brachiate.plan(graph, forest.start, forest.goal)
    dijkstra = brachiate.plan(graph, forest.start, forest.goal, algorithm="dijkstra")
    assert abs(astar.length - dijkstra.length) < 1e-9, "A* and Dijkstra must agree on the length"
    straight = float(np.linalg.norm(np.subtract(forest.handhold(forest.goal).position,
                                                forest.handhold(forest.start).position)))
    print(f"path       {astar.swing_count} swings, {astar.length:.2f} m "
          f"({astar.length / straight:.3f} x the straight line); Dijkstra agrees")

    # Cut the forest: remove every handhold in a 3 m band across the middle.
    mid = 0.5 * args.length
    for h in forest.handholds:
        if abs(h.position[0] - mid) < 1.5:
            graph.remove(h.id)
    try:
        brachiate.plan(graph, forest.start, forest.goal)
    except brachiate.NoPathError as e:
        why = e.no_path
        print(f"cut        {why.message}")
        print(f"           {why.reachable_count} handholds still reachable; closest {why.closest_reachable}, "
              f"gap {why.gap:.2f} m")

    forest.path = [int(i) for i in astar.handholds]
    scene_file = os.path.join(args.out, "forest.json")
    forest.save(scene_file)
    anim = brachiate.animate(forest, astar, fps=30)
    glb = os.path.join(args.out, "forest.glb")
    brachiate.export(anim, glb, forest)
    print(f"wrote      {scene_file}, {glb} ({anim.frame_count} frames, {anim.end_time:.1f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

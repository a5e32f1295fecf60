"""The clear plan on the bundled forest, and the signed inside test beside trimesh's.

    PYTHONPATH=build/release/python .venv/bin/python bench/geometry_bench_clear.py [--points 2000] [--skip-plans]

For each solver (key-based, physics, blend 0.5): the plain plan on the obstacle-aware graph
animated and measured (the least gaps of the body sphere, the rig and the arms), then
`clear_plan` (its rounds, the swings it blocked, its time and the same figures), and the time of
one `mesh_clearance` of its clip. Then the signed distances of --points random points in the
forest's box moved onto the surface and off it by 3 cm of noise, brachiate's `signed_distances` beside trimesh's `proximity.signed_distance` (the
peer, positive inside; rtree built first on both sides), with the points where the signs differ.
Writes bench/results/geometry_clear.json.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import brachiate

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
from machine import machine_info  # noqa: E402


def timed(f, repeat=1):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return out, statistics.median(times)


def figures(report):
    t = report.total
    return {"body_m": round(t.body_distance, 4), "body_inside": t.body_penetrations, "rig_m": round(t.rig_gap, 4),
            "rig_part": t.rig_part, "rig_inside": t.rig_penetrations, "arm_m": round(t.arm_gap, 4),
            "arm_part": t.arm_part, "arm_inside": t.arm_penetrations}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=2_000, help="trimesh needs about 1 GB a 1,000 points")
    ap.add_argument("--repeat", type=int, default=3, help="runs of the point rows (medians)")
    ap.add_argument("--skip-plans", action="store_true", help="only the signed distances")
    ap.add_argument("--out", type=Path, default=HERE / "results" / "geometry_clear.json")
    args = ap.parse_args()
    scene_file = ROOT / "examples" / "scenes" / "forest.json"
    scene = brachiate.Scene.load(str(scene_file))
    mesh = scene.load_geometry(str(scene_file))
    graph, graph_s = timed(lambda: brachiate.ReachGraph(scene, geometry=mesh))
    plain = brachiate.plan_result(graph, scene.start, scene.goal)
    solvers = [("key-based", brachiate.KeyframeSolver(), 0.0), ("physics", brachiate.PhysicsSolver(), 0.0),
               ("blend 0.5", brachiate.BlendSolver(), 0.5)]
    print(f"Clear plan on {scene_file.name}: {len(scene)} handholds, {mesh.triangle_count:,} triangles; "
          f"obstacle-aware graph {graph_s:.3f} s ({graph.blocked_count:,} model blocks)")
    print(f"  {'solver':10s} {'plan':>6s} {'rounds':>6s} {'blocked':>7s} {'time, s':>8s} {'swings':>6s} "
          f"{'body, m':>8s} {'rig, m':>8s} {'arms, m':>8s} {'inside':>7s} {'clearance of a clip, s':>22s}")
    rows = {}
    for name, solver, w in ([] if args.skip_plans else solvers):
        anim = brachiate.animate(scene, plain.path, solver, default_weight=w)
        before = figures(brachiate.mesh_clearance(anim, mesh))
        r, dt = timed(lambda: brachiate.clear_plan(scene, mesh, solver, default_weight=w))
        _, one = timed(lambda: brachiate.mesh_clearance(r.animation, mesh), 3)
        after = figures(r.clearance)
        for tag, f, n, rounds, blocked, t in (("plain", before, plain.path.swing_count, 1, 0, None),
                                              ("clear", after, r.path.swing_count, r.rounds, len(r.blocked), dt)):
            inside = f["body_inside"] + f["rig_inside"] + f["arm_inside"]
            print(f"  {name:10s} {tag:>6s} {rounds:6d} {blocked:7d} {'-' if t is None else f'{t:.3f}':>8s} {n:6d} "
                  f"{f['body_m']:8.3f} {f['rig_m']:+8.3f} {f['arm_m']:+8.3f} {inside:7d} "
                  f"{'' if t is None else f'{one:.3f} ({r.animation.frame_count} frames)':>22s}")
        rows[name] = {"plain": before, "clear": after, "rounds": r.rounds, "blocked": len(r.blocked), "seconds": dt,
                      "swings": r.path.swing_count, "plain_swings": plain.path.swing_count,
                      "clearance_of_clip_s": one, "frames": r.animation.frame_count}

    import trimesh  # the peer
    tm = trimesh.Trimesh(vertices=np.asarray(mesh.vertices), faces=np.asarray(mesh.triangles), process=False)
    lo, hi = (np.asarray(b) for b in mesh.bounds)
    rng = np.random.default_rng(15)
    # Points within a few centimetres of the surface (the mesh's closest points to random points in
    # its box, moved by 3 cm of noise each way), so that about half lie inside the branches.
    pts = mesh.closest_points(lo + rng.random((args.points, 3)) * (hi - lo)) + rng.normal(0.0, 0.03, (args.points, 3))
    _ = tm.triangles_tree
    ours, ours_s = timed(lambda: mesh.signed_distances(pts), args.repeat)
    peer, peer_s = timed(lambda: trimesh.proximity.signed_distance(tm, pts), 1)
    peer = -np.asarray(peer)  # trimesh: positive inside
    sign_diff = int(np.sum((ours < 0) != (peer < 0)))
    inside = int(np.sum(ours < 0))
    worst = float(np.max(np.abs(np.abs(ours) - np.abs(peer))))
    print(f"  {args.points:,} signed distances: brachiate {ours_s:.3f} s, trimesh {peer_s:.3f} s "
          f"({peer_s / ours_s:.1f}x); {inside:,} inside; signs differ at {sign_diff} points; "
          f"|distances| agree to {worst:.1e} m")
    out = {"benchmark": "geometry_clear", "machine": machine_info(), "handholds": len(scene),
           "triangles": mesh.triangle_count, "graph_s": graph_s, "solvers": rows,
           "signed": {"points": args.points, "brachiate_s": ours_s, "trimesh_s": peer_s, "inside": inside,
                      "sign_differences": sign_diff, "max_abs_difference_m": worst}}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

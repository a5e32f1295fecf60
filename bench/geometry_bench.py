"""A 1-million-triangle forest: generate, save and import, branches, handholds, and clearance
queries beside trimesh's proximity queries on the same mesh and the same points, in one run.

    PYTHONPATH=build/release/python .venv/bin/python bench/geometry_bench.py [--triangles 1000000]

The branches of the 1e6 forest are the generator's own centre lines: the mean curvature flow
skeleton is timed on a part of it (--skeleton-parts connected tubes) and its rate given per
triangle, because the flow on the whole forest would take far longer than the rest together.
The obstacle-aware reach graph is built on a scene of those handholds, with the mesh and without
(the same pairs; the difference is the swings' clearance tests). Query and graph rows are medians of
--repeat runs; generation, save and import run once. Writes bench/results/geometry.json.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import brachiate

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from machine import machine_info  # noqa: E402

SEED = 11


def timed(f):
    t0 = time.perf_counter()
    out = f()
    return out, time.perf_counter() - t0


def median_timed(f, repeat: int):
    """The last result and the median of `repeat` timings."""
    times = []
    for _ in range(repeat):
        out, dt = timed(f)
        times.append(dt)
    return out, statistics.median(times)


def forest_of(triangles: int):
    """Fewest trees whose forest has at least `triangles` triangles (about 17,000 a tree)."""
    probe = brachiate.generate_forest(trees=4, seed=SEED)
    per_tree = probe.mesh.triangle_count / 4
    trees = max(1, int(np.ceil(triangles / per_tree)))
    f, dt = timed(lambda: brachiate.generate_forest(trees=trees, seed=SEED))
    while f.mesh.triangle_count < triangles:
        trees += max(1, trees // 50)
        f, dt = timed(lambda: brachiate.generate_forest(trees=trees, seed=SEED))
    return f, trees, dt


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--triangles", type=int, default=1_000_000)
    ap.add_argument("--points", type=int, default=20_000, help="point queries, each side the same points")
    ap.add_argument("--ours-points", type=int, default=200_000, help="a larger batch for brachiate alone")
    ap.add_argument("--segments", type=int, default=20_000)
    ap.add_argument("--skeleton-parts", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=3, help="runs of each query and graph row (medians)")
    ap.add_argument("--out", type=Path, default=HERE / "results" / "geometry.json")
    args = ap.parse_args()
    import trimesh  # the peer: PyPI trimesh with rtree

    rows = {}
    forest, trees, gen_s = forest_of(args.triangles)
    n_tri = forest.mesh.triangle_count
    rows["generate"] = gen_s
    with tempfile.TemporaryDirectory() as tmp:
        obj = Path(tmp) / "forest.obj"
        _, rows["save_obj"] = timed(lambda: forest.mesh.save_obj(obj))
        size_mb = obj.stat().st_size / 1e6
        mesh, rows["import"] = timed(lambda: brachiate.Geometry.load(obj))
        peer_mesh, rows["peer_import"] = timed(lambda: trimesh.load(obj, process=False, force="mesh"))
    assert mesh.triangle_count == n_tri and len(peer_mesh.faces) == n_tri
    # The AABB tree is built on the first query: timed alone, before anything queries the mesh.
    _, rows["tree_build"] = timed(lambda: mesh.distance((0.0, 0.0, 0.0)))
    holds, rows["handholds"] = timed(lambda: brachiate.sample_handholds(forest.branches, mesh, seed=SEED))
    on_surface = float(mesh.distances(np.array([h.position for h in holds])).max())

    # The skeleton's rate on the first connected tubes of the forest (each branch is one part).
    tubes = forest.branches[: args.skeleton_parts]
    part_v, part_t, base = [], [], 0
    per_branch = 2 * 8 * np.array([len(b.radii) for b in forest.branches])  # sides 8: 16 a segment, caps 16
    count = int(sum(per_branch[: len(tubes)]))
    v = mesh.vertices
    t = mesh.triangles[:count]
    used = np.unique(t)
    remap = np.full(len(v), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    part = brachiate.Geometry.from_arrays(v[used], remap[t])
    skel, skel_s = timed(lambda: brachiate.skeleton_branches(part))
    skel_rate = part.triangle_count / skel_s

    # Clearance: random points in the forest's box, the same for both sides.
    lo, hi = (np.array(b) for b in mesh.bounds)
    rng = np.random.default_rng(SEED)
    pts = lo + (hi - lo) * rng.random((args.points, 3))
    rep = args.repeat
    ours_d, rows["points"] = median_timed(lambda: mesh.distances(pts), rep)
    ours_c, rows["closest"] = median_timed(lambda: mesh.closest_points(pts), rep)
    pq = trimesh.proximity.ProximityQuery(peer_mesh)
    _, rows["peer_tree_build"] = timed(lambda: peer_mesh.triangles_tree)
    (peer_c, peer_d, _), rows["peer_points"] = median_timed(lambda: pq.on_surface(pts), rep)
    worst = float(np.max(np.abs(ours_d - peer_d)))
    big = lo + (hi - lo) * rng.random((args.ours_points, 3))
    _, big_s = timed(lambda: mesh.distances(big))
    # Segments of a swing's length (1.5 m) and sweeps of a swing (60 frames), brachiate alone:
    # trimesh has no segment distance.
    starts = lo + (hi - lo) * rng.random((args.segments, 3))
    d = rng.normal(size=(args.segments, 3))
    ends = starts + 1.5 * d / np.linalg.norm(d, axis=1)[:, None]
    _, rows["segments"] = median_timed(lambda: mesh.segment_distances(starts, ends), rep)
    clear = [(a, b) for a, b in zip(starts[:2000], ends[:2000])]
    _, rows["segment_clear"] = median_timed(lambda: [mesh.segment_clear(tuple(a), tuple(b), 0.15) for a, b in clear],
                                            rep)

    # The obstacle-aware reach graph on a scene of the handholds: every pair within max_gap (1.5 m)
    # whose swing brings the body (a 0.15 m sphere along its path) nearer the mesh is blocked.
    scene = brachiate.Scene()
    scene.place_handholds_on_branches(forest.branches, mesh, seed=SEED)
    plain, rows["graph_plain"] = median_timed(lambda: brachiate.ReachGraph(scene), rep)
    graph, rows["graph"] = median_timed(lambda: brachiate.ReachGraph(scene, geometry=mesh), rep)
    pairs = plain.edge_count
    assert graph.edge_count + graph.blocked_count == pairs

    print(f"Geometry: a forest of {trees} trees, {n_tri:,} triangles ({size_mb:.0f} MB OBJ), "
          f"{len(forest.branches):,} branches, seed {SEED}")
    print(f"  {'step':44s} {'brachiate, s':>12s} {'peer: trimesh, s':>17s} {'ratio':>7s}")
    def row(what, ours, peer=None):
        if peer is None:
            print(f"  {what:44s} {ours:12.3f} {'-':>17s} {'':>7s}")
        else:
            print(f"  {what:44s} {ours:12.3f} {peer:17.3f} {peer / ours:6.1f}x")
    row("generate (space colonisation + tubes)", rows["generate"])
    row("save OBJ", rows["save_obj"])
    row("import OBJ (+ checks and repairs / trimesh.load)", rows["import"], rows["peer_import"])
    row(f"handholds on the generator's branches ({len(holds):,})", rows["handholds"])
    row(f"AABB tree / rtree build", rows["tree_build"], rows["peer_tree_build"])
    row(f"{args.points:,} point queries (closest point + distance)", rows["closest"], rows["peer_points"])
    row(f"{args.points:,} point distances", rows["points"], rows["peer_points"])
    row(f"{args.segments:,} segment distances (1.5 m)", rows["segments"])
    row("2,000 segment_clear (radius 0.15 m)", rows["segment_clear"])
    row(f"reach graph with the mesh ({pairs:,} pairs)", rows["graph"])
    row("  the same graph without the mesh", rows["graph_plain"])
    total = rows["import"] + rows["handholds"] + rows["tree_build"]
    print(f"  import + handholds + tree: {total:.2f} s; point queries {args.ours_points / big_s:,.0f}/s "
          f"({args.ours_points:,} in {big_s:.2f} s); segments {args.segments / rows['segments']:,.0f}/s")
    print(f"  skeleton (mean curvature flow) on {len(tubes)} tubes, {part.triangle_count:,} triangles: "
          f"{skel_s:.2f} s, {skel_rate:,.0f} triangles/s -> about {n_tri / skel_rate:,.0f} s for the whole forest "
          f"at that rate")
    print(f"  obstacle-aware graph: {len(scene):,} handholds, {pairs:,} pairs within {plain.max_gap:.2f} m, "
          f"{graph.blocked_count:,} blocked; {1e6 * (rows['graph'] - rows['graph_plain']) / max(pairs, 1):.1f} us a pair "
          f"for the clearance; import + handholds + tree + graph {total + rows['graph']:.2f} s "
          f"(+ the skeleton at its rate, about {n_tri / skel_rate:,.0f} s)")
    print(f"  agreement: largest |ours - trimesh| distance {worst:.2e} m over {args.points:,} points; "
          f"handholds within {on_surface:.1e} m of the mesh")
    out = {
        "benchmark": "geometry",
        "machine": machine_info(),
        "triangles": n_tri,
        "trees": trees,
        "branches": len(forest.branches),
        "handholds": len(holds),
        "points": args.points,
        "segments": args.segments,
        "repeat": args.repeat,
        "graph": {"handholds": len(scene), "pairs": pairs, "blocked": graph.blocked_count, "edges": graph.edge_count},
        "seconds": rows,
        "ours_points_per_s": args.ours_points / big_s,
        "skeleton": {"tubes": len(tubes), "triangles": part.triangle_count, "seconds": skel_s,
                     "branches": len(skel), "triangles_per_s": skel_rate},
        "max_distance_difference_m": worst,
        "handholds_max_distance_m": on_surface,
        "ratios": {"import": rows["peer_import"] / rows["import"], "tree_build": rows["peer_tree_build"] / rows["tree_build"],
                   "points": rows["peer_points"] / rows["closest"]},
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=1))
    if worst > 1e-6:
        print(f"  CHECK FAILED: brachiate and trimesh distances differ by {worst:.2e} m", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""One side of the end-to-end benchmark on one scene, in its own process: sample, build the reach
graph, plan from start to goal, `repeats` times. (The clustered scene's points come from numpy on
both sides; brachiate's "sample" is that plus Scene.from_arrays.) Prints one JSON object: per-phase times of every
repeat, the path, the edge count and the process's peak memory.

    python bench/end_to_end.py --side ours|scipy|scipy-symmetric --scene 1e5 [--repeats N]

run_benchmarks.py runs one process per side, scene and run, so a peak memory is that side's alone.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from time import perf_counter

sys.path.insert(0, str(Path(__file__).resolve().parent))

from memory import peak_rss_mib, rss_mib, ru_maxrss_mib
from scenes import MAX_GAP, SCENES, SEED, ClusteredScene


def run_ours(scene_spec, repeats: int) -> dict:
    import brachiate

    runs = []
    for _ in range(repeats):
        t0 = perf_counter()
        scene = scene_spec.sample()
        t1 = perf_counter()
        graph = brachiate.ReachGraph(scene, max_gap=MAX_GAP)
        t2 = perf_counter()
        dij = brachiate.plan_result(graph, scene.start, scene.goal, algorithm="dijkstra")
        t3 = perf_counter()
        astar = brachiate.plan_result(graph, scene.start, scene.goal, algorithm="astar")
        t4 = perf_counter()
        runs.append(
            {
                "sample": t1 - t0,
                "graph": t2 - t1,
                "plan_dijkstra": t3 - t2,
                "plan_astar": t4 - t3,
                "total_dijkstra": t3 - t0,
                "total_astar": (t2 - t0) + (t4 - t3),
            }
        )
        out = {
            "handholds": len(scene),
            "edges": graph.edge_count,
            "path": {
                "dijkstra": {"length": dij.path.length, "handholds": len(dij.path), "expanded": dij.expanded},
                "astar": {"length": astar.path.length, "handholds": len(astar.path), "expanded": astar.expanded},
            },
        }
        del scene, graph, dij, astar  # the next repeat starts from nothing
    out["runs"] = runs
    return out


def run_scipy(scene_spec, repeats: int, symmetric: bool) -> dict:
    from numpy_sampling import stratified_points
    from scipy_peer import edge_count, reach_csgraph, shortest_path

    runs = []
    for _ in range(repeats):
        times: dict = {}
        t0 = perf_counter()
        if isinstance(scene_spec, ClusteredScene):  # the same numpy points as brachiate's side
            points, start, goal = scene_spec.points_and_ends(SEED)
        else:
            points = stratified_points(scene_spec.box_min, scene_spec.box_max, scene_spec.cell_size, seed=SEED)
            start, goal = 0, len(points) - 1
        t1 = perf_counter()
        graph = reach_csgraph(points, MAX_GAP, symmetric, times)
        t2 = perf_counter()
        length, path = shortest_path(graph, start, goal)
        t3 = perf_counter()
        times.update(sample=t1 - t0, graph=t2 - t1, plan_dijkstra=t3 - t2, total_dijkstra=t3 - t0)
        runs.append(times)
        out = {
            "handholds": len(points),
            "edges": edge_count(graph, symmetric),
            "path": {"dijkstra": {"length": length, "handholds": len(path)}},
        }
        del points, graph, path
    out["runs"] = runs
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--side", choices=["ours", "scipy", "scipy-symmetric"], required=True)
    ap.add_argument("--scene", choices=sorted(SCENES), required=True)
    ap.add_argument("--repeats", type=int, default=None)
    args = ap.parse_args()
    spec = SCENES[args.scene]
    repeats = args.repeats or spec.repeats

    if args.side == "ours":
        import brachiate  # noqa: F401  (imported before the baseline is read)
    else:
        import scipy.sparse.csgraph
        import scipy.spatial  # noqa: F401
    baseline = rss_mib()
    if args.side == "ours":
        out = run_ours(spec, repeats)
    else:
        out = run_scipy(spec, repeats, symmetric=args.side == "scipy-symmetric")
    out.update(
        side=args.side,
        scene=args.scene,
        repeats=repeats,
        rss_after_imports_mib=baseline,
        peak_rss_mib=peak_rss_mib(),
        ru_maxrss_mib=ru_maxrss_mib(),
    )
    print(json.dumps(out))


if __name__ == "__main__":
    main()

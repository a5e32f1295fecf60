"""One side of the move-and-replan benchmark, in its own process: what an editor does when the user
drags one handhold of a 1e5 scene. Prints one JSON object.

    python bench/move_replan.py --side ours --moves 200 --drags 20 --steps 10 --rebuilds 20 \
        --positions-out FILE.npy
    python bench/move_replan.py --side scipy --positions FILE.npy --rebuilds 10

ours:  1. ReachGraph.move(id, position) of a random handhold near the current path (a neighbour
          of a random path handhold, or that handhold), then A* from scratch (and, separately
          timed, Dijkstra) on the edited graph: a different handhold every time.
       2. A drag, as the editor does it: grab a handhold (Replanner.plan, a full search), then
          `steps` times move it and Replanner.replan; `drags` such drags, every other one of a
          handhold on the path, the others of one near it. Every
          replan is checked against a full Dijkstra (not timed). Skipped when the package has no
          Replanner.
       For comparison, a full rebuild (ReachGraph(scene) + A*) of the edited scene. Checks the
       edited graph has the rebuilt graph's edges and path length. Saves the edited positions
       for the scipy side.
scipy: has no in-place edit, so a move costs a rebuild: cKDTree + query_pairs + csr + dijkstra
       on the edited positions.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from statistics import median
from time import perf_counter

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from scenes import MAX_GAP, SCENES

SCENE = "1e5"
MOVE_RADIUS = 0.3  # metres: each axis of a move is uniform in [-0.3, 0.3]


def quantiles(xs: list[float]) -> dict:
    a = np.sort(np.asarray(xs))
    return {"median": float(median(xs)), "p90": float(a[int(0.9 * (len(a) - 1))]), "max": float(a[-1])}


def pick_near_path(graph, path, start: int, goal: int, rng, on_path: bool = False) -> int:
    """A random handhold near the path: a neighbour of a random path handhold, or that one
    (always that one with on_path)."""
    interior = path.handholds[1:-1]
    anchor = int(interior[rng.integers(len(interior))])
    if on_path:
        return anchor
    near = [anchor] + [h for h in graph.neighbours(anchor) if h not in (start, goal)]
    return int(near[rng.integers(len(near))])


def drag(brachiate, graph, scene, original, path, drags: int, steps: int, rng) -> tuple[dict, object]:
    """Drags `drags` handholds near the path, `steps` moves each, re-planning with a Replanner."""
    start, goal = scene.start, scene.goal
    replanner = brachiate.Replanner(start, goal)
    t_grab, t_move, t_replan, t_total, expanded = [], [], [], [], []
    fast = mismatches = 0
    for k in range(drags):
        # Every other drag takes a handhold of the path itself, so that the path must change.
        hid = pick_near_path(graph, path, start, goal, rng, on_path=k % 2 == 0)
        t0 = perf_counter()
        path = replanner.plan(graph).path
        t_grab.append(perf_counter() - t0)
        for _ in range(steps):
            position = tuple(original[hid] + rng.uniform(-MOVE_RADIUS, MOVE_RADIUS, 3))
            t0 = perf_counter()
            graph.move(hid, position)
            t1 = perf_counter()
            result = replanner.replan(graph, hid)
            t2 = perf_counter()
            scene.move_handhold(hid, position)
            want = brachiate.plan_result(graph, start, goal, algorithm="dijkstra")
            if not math.isclose(result.path.length, want.path.length, rel_tol=1e-9):
                mismatches += 1
            fast += int(replanner.last_was_fast)
            path = result.path
            t_move.append(t1 - t0)
            t_replan.append(t2 - t1)
            t_total.append(t2 - t0)
            expanded.append(replanner.last_expanded)
    out = {
        "drags": drags,
        "steps": steps,
        "grab_full_plan_s": quantiles(t_grab),
        "move_s": quantiles(t_move),
        "replan_s": quantiles(t_replan),
        "move_and_replan_s": quantiles(t_total),
        "replan_expanded_median": float(median(expanded)),
        "replan_expanded_max": int(max(expanded)),
        "fast_replans": fast,
        "dijkstra_mismatches": mismatches,
    }
    return out, path


def run_ours(moves: int, drags: int, steps: int, rebuilds: int, seed: int, positions_out: str | None) -> dict:
    import brachiate

    scene = SCENES[SCENE].sample()
    graph = brachiate.ReachGraph(scene, max_gap=MAX_GAP)
    start, goal = scene.start, scene.goal
    original = graph.positions.copy()  # ids are 0..n-1, so row id is handhold id
    path = brachiate.plan_result(graph, start, goal, algorithm="astar").path
    rng = np.random.default_rng(seed)

    t_move, t_astar, t_total, t_dijkstra, expanded, mismatches = [], [], [], [], [], 0
    changed = 0
    for _ in range(moves):
        hid = pick_near_path(graph, path, start, goal, rng)
        position = tuple(original[hid] + rng.uniform(-MOVE_RADIUS, MOVE_RADIUS, 3))

        t0 = perf_counter()
        graph.move(hid, position)
        t1 = perf_counter()
        result = brachiate.plan_result(graph, start, goal, algorithm="astar")
        t2 = perf_counter()
        dij = brachiate.plan_result(graph, start, goal, algorithm="dijkstra")
        t3 = perf_counter()

        scene.move_handhold(hid, position)  # keeps the scene in step for the rebuild below
        new_path = result.path
        if not math.isclose(new_path.length, dij.path.length, rel_tol=1e-9):
            mismatches += 1
        changed += int(not np.array_equal(new_path.handholds, path.handholds))
        path = new_path
        t_move.append(t1 - t0)
        t_astar.append(t2 - t1)
        t_total.append(t2 - t0)
        t_dijkstra.append(t3 - t2)
        expanded.append(result.expanded)

    dragged = None
    if drags > 0 and hasattr(brachiate, "Replanner"):
        dragged, path = drag(brachiate, graph, scene, original, path, drags, steps, rng)

    t_rebuild, t_rebuild_graph = [], []
    for _ in range(rebuilds):
        t0 = perf_counter()
        fresh = brachiate.ReachGraph(scene, max_gap=MAX_GAP)
        t1 = perf_counter()
        rebuilt = brachiate.plan_result(fresh, start, goal, algorithm="astar")
        t2 = perf_counter()
        t_rebuild.append(t2 - t0)
        t_rebuild_graph.append(t1 - t0)
    same_edges = bool(np.array_equal(fresh.edges(), graph.edges()))
    same_length = math.isclose(rebuilt.path.length, path.length, rel_tol=1e-9)
    if positions_out:
        np.save(positions_out, graph.positions)
    return {
        "handholds": len(scene),
        "edges": graph.edge_count,
        "moves": moves,
        "rebuilds": rebuilds,
        "paths_changed": changed,
        "move_s": quantiles(t_move),
        "astar_s": quantiles(t_astar),
        "move_and_astar_s": quantiles(t_total),
        "dijkstra_after_move_s": quantiles(t_dijkstra),
        "astar_expanded_median": float(median(expanded)),
        "rebuild_and_astar_s": quantiles(t_rebuild),
        "rebuild_graph_s": quantiles(t_rebuild_graph),
        "final_path_length": path.length,
        "astar_dijkstra_mismatches": mismatches,
        "replanner": dragged,
        "edited_equals_rebuilt": same_edges and same_length,
    }


def run_scipy(positions: str, rebuilds: int) -> dict:
    from scipy_peer import edge_count, reach_csgraph, shortest_path

    points = np.load(positions)
    t_total, t_graph, length = [], [], float("nan")
    for _ in range(rebuilds):
        times: dict = {}
        t0 = perf_counter()
        graph = reach_csgraph(points, MAX_GAP, False, times)
        t1 = perf_counter()
        length, _ = shortest_path(graph, 0, len(points) - 1)
        t2 = perf_counter()
        t_total.append(t2 - t0)
        t_graph.append(t1 - t0)
    return {
        "handholds": len(points),
        "edges": edge_count(graph, False),
        "rebuilds": rebuilds,
        "rebuild_and_dijkstra_s": quantiles(t_total),
        "rebuild_graph_s": quantiles(t_graph),
        "final_path_length": length,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--side", choices=["ours", "scipy"], required=True)
    ap.add_argument("--moves", type=int, default=200)
    ap.add_argument("--drags", type=int, default=20)
    ap.add_argument("--steps", type=int, default=10, help="moves per drag")
    ap.add_argument("--rebuilds", type=int, default=20)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--positions-out", help="ours: where to save the edited positions (.npy)")
    ap.add_argument("--positions", help="scipy: the edited positions saved by the ours side")
    args = ap.parse_args()
    if args.side == "ours":
        out = run_ours(args.moves, args.drags, args.steps, args.rebuilds, args.seed, args.positions_out)
    else:
        if not args.positions:
            ap.error("--side scipy needs --positions")
        out = run_scipy(args.positions, args.rebuilds)
    out.update(side=args.side, scene=SCENE)
    print(json.dumps(out))


if __name__ == "__main__":
    main()

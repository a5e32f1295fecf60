"""Runs every benchmark of brachiate beside its peers, prints the tables and writes bench/results/.

    make bench
    # or, after building the bench preset:
    PYTHONPATH=build/bench/python .venv/bin/python bench/run_benchmarks.py --build build/bench

1. End to end (end_to_end.py) on 1e4, 1e5 and 1e6 handholds: sample + reach graph + plan, brachiate
   (Dijkstra and A*) beside numpy + scipy (cKDTree.query_pairs + csgraph.dijkstra) on the same
   points; one process per side, scene and run (the sides taking turns), so each peak memory is
   that side's alone.
2. Move and replan (move_replan.py) on 1e5: ReachGraph.move + A* from scratch, and a drag with
   Replanner, beside full rebuilds (ours and scipy's).
3. Reach graph edge set (reach_graph_peers.cpp): the hash grid beside CGAL's Kd_tree.
4. The physics solver beside MuJoCo (physics_vs_mujoco.py): per step, and a 100-swing course.
Then key-based animation, rendering and the editor's drag (--parts picks among them).
Also: animation and export, USD export beside glTF (usd_export_bench.py), batch runs on Dask (batch_bench.py), rendering, the editor drag,
drawing the skinned body (body_draw_bench.cpp: the skinned mesh beside the old parts drawing, per frame), and the motion sweep (motion_sweep.cpp:
random courses through both solvers and blends, held to the motion-quality report), and geometry (geometry_bench.py: a
1e6-triangle forest imported, its handholds, clearance queries beside trimesh's), and ricochetal flight
(flight_bench.cpp: a 100-swing mixed course with 30% flights beside all swings and all flights).
Then the issue's targets, each met or not. Exits non-zero when two sides disagree on a result
(points, edges, path length); a missed target is reported, not an error.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from statistics import median
from time import perf_counter

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from machine import machine_info
from scenes import SCENES, SEED

TARGET_SPEEDUP_1E6 = 4.0  # at least 4x faster than scipy end to end at 1e6 (box and clustered)
TARGET_TOTAL_1E6_S = 1.0  # under 1 s end to end at 1e6 (box and clustered)
TARGET_PHYSICS_RATIO = 10.0  # PhysicsSolver steps per second / MuJoCo rollout's
TARGET_REPLAN_1E5_S = 0.005  # moving one handhold and re-planning on 1e5 under 5 ms

# What a run measures (--parts): the planner's three tables, then the rest.
PARTS = ("end_to_end", "replan", "cgal", "animation", "usd", "physics", "render", "editor", "body", "batch", "sweep",
         "geometry", "flight")

SIDES = {
    "ours": "brachiate",
    "scipy": "scipy, upper-triangle csr",
    "scipy-symmetric": "scipy, symmetric csr",
}


class Report:
    """Prints lines and keeps them for bench/results/report.txt."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self.failures: list[str] = []

    def __call__(self, line: str = "") -> None:
        print(line, flush=True)
        self.lines.append(line)

    def check(self, ok: bool, what: str) -> bool:
        if not ok:
            self.failures.append(what)
            self(f"  CHECK FAILED: {what}")
        return ok


def child_env(build: Path) -> dict:
    env = dict(os.environ)
    python_dir = str((build / "python").resolve())
    env["PYTHONPATH"] = os.pathsep.join(p for p in (python_dir, env.get("PYTHONPATH")) if p)
    return env


def run_child(script: str, args: list[str], env: dict) -> dict:
    cmd = [sys.executable, str(HERE / script), *args]
    done = subprocess.run(cmd, check=False, capture_output=True, text=True, env=env)
    if done.returncode != 0:
        sys.stderr.write(done.stderr)
        raise SystemExit(f"run_benchmarks: {' '.join(cmd)} failed with exit code {done.returncode}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def same_length(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=1e-9)


def check_same_points(report: Report, names: list[str]) -> None:
    import numpy as np
    from numpy_sampling import stratified_points

    for name in names:
        spec = SCENES[name]
        if not hasattr(spec, "cells"):
            continue  # a scene made with numpy for both sides
        ours = spec.sample().positions
        peer = stratified_points(spec.box_min, spec.box_max, spec.cell_size, seed=SEED)
        report.check(np.array_equal(ours, peer), f"{name}: numpy sampler gives brachiate's points bit for bit")
    boxes = [n for n in names if hasattr(SCENES[n], "cells")]
    report(f"same points on both sides (numpy replay of brachiate's sampler, bit for bit): {', '.join(boxes)}")


def end_to_end(report: Report, name: str, env: dict) -> dict:
    spec = SCENES[name]
    # One process per side and run, the sides taking turns (in a rotating order), so that a burst
    # of load from elsewhere on the machine falls on all sides alike rather than on one.
    sides: dict[str, dict] = {}
    order = list(SIDES)
    for k in range(spec.repeats):
        for side in order[k % len(order) :] + order[: k % len(order)]:
            one = run_child("end_to_end.py", ["--side", side, "--scene", name, "--repeats", "1"], env)
            if side not in sides:
                sides[side] = one
            else:
                sides[side]["runs"] += one["runs"]
                sides[side]["peak_rss_mib"] = max(sides[side]["peak_rss_mib"], one["peak_rss_mib"])
    for side in sides:
        sides[side]["repeats"] = spec.repeats

    def med(side: str, key: str) -> float:
        return median(r[key] for r in sides[side]["runs"])

    ours = sides["ours"]
    n, edges = ours["handholds"], ours["edges"]
    rows = {
        f"brachiate {label}": dict(
            sample=med("ours", "sample"),
            graph=med("ours", "graph"),
            plan=med("ours", f"plan_{algo}"),
            total=med("ours", f"total_{algo}"),
            peak_mib=ours["peak_rss_mib"],
            length=ours["path"][algo]["length"],
            expanded=ours["path"][algo]["expanded"],
        )
        for label, algo in (("Dijkstra", "dijkstra"), ("A*", "astar"))
    }
    for label, side, key in (("brachiate Dijkstra", "ours", "total_dijkstra"), ("brachiate A*", "ours", "total_astar")):
        totals = [r[key] for r in sides[side]["runs"]]
        rows[label].update(total_min=min(totals), total_max=max(totals))
    for side in ("scipy", "scipy-symmetric"):
        totals = [r["total_dijkstra"] for r in sides[side]["runs"]]
        rows[SIDES[side]] = dict(
            total_min=min(totals),
            total_max=max(totals),
            sample=med(side, "sample"),
            graph=med(side, "graph"),
            plan=med(side, "plan_dijkstra"),
            total=med(side, "total_dijkstra"),
            peak_mib=sides[side]["peak_rss_mib"],
            length=sides[side]["path"]["dijkstra"]["length"],
            expanded=n,
            kdtree=med(side, "kdtree"),
            pairs=med(side, "pairs"),
            distances=med(side, "distances"),
            csr=med(side, "csr"),
        )

    report()
    shape = (
        f"cell {spec.cell_size} m, box {' x '.join(f'{v:g}' for v in spec.box_max)} m"
        if hasattr(spec, "cells")
        else f"{spec.trees[0]} x {spec.trees[1]} tree crowns {spec.spacing:g} m apart, sigma "
        f"{' x '.join(f'{v:g}' for v in spec.crown_sigma)} m"
    )
    report(
        f"End to end, {name}: {n:,} handholds, {edges:,} edges, mean {2 * edges / n:.2f} neighbours "
        f"({shape}); medians of {spec.repeats} runs, one process each"
    )
    report(
        f"  {'side':<28}{'sample s':>10}{'graph s':>10}{'plan s':>10}{'total s':>10}{'min-max s':>16}"
        f"{'peak MiB':>10}{'expanded':>10}  path m"
    )
    for label, r in rows.items():
        report(
            f"  {label:<28}{r['sample']:>10.4f}{r['graph']:>10.4f}{r['plan']:>10.4f}{r['total']:>10.4f}"
            f"{r['total_min']:>8.4f}-{r['total_max']:<7.4f}{r['peak_mib']:>10.0f}{r['expanded']:>10,}"
            f"  {r['length']:.6f}"
        )
    for side in ("scipy", "scipy-symmetric"):
        r = rows[SIDES[side]]
        report(
            f"  {SIDES[side]} graph = cKDTree {r['kdtree']:.4f} + query_pairs {r['pairs']:.4f} "
            f"+ distances {r['distances']:.4f} + csr {r['csr']:.4f} s"
        )
    base = sides["ours"]["rss_after_imports_mib"], sides["scipy"]["rss_after_imports_mib"]
    report(
        f"  peak MiB = VmHWM of the side's process, interpreter and imports included: {base[0]:.0f} MiB "
        f"(brachiate), {base[1]:.0f} MiB (scipy) before the first run"
    )

    ratios = {}
    for peer in ("scipy", "scipy-symmetric"):
        for ours_label in ("brachiate Dijkstra", "brachiate A*"):
            ratios[f"{SIDES[peer]} / {ours_label}"] = rows[SIDES[peer]]["total"] / rows[ours_label]["total"]
    ratios["graph + plan only: scipy, upper-triangle csr / brachiate Dijkstra"] = (
        rows[SIDES["scipy"]]["graph"] + rows[SIDES["scipy"]]["plan"]
    ) / (rows["brachiate Dijkstra"]["graph"] + rows["brachiate Dijkstra"]["plan"])
    for label, ratio in ratios.items():
        report(f"  ratio {label}: {ratio:.2f}x")

    for side in SIDES:
        report.check(sides[side]["edges"] == edges, f"{name}: {side} finds {sides[side]['edges']} edges, ours {edges}")
        report.check(sides[side]["handholds"] == n, f"{name}: {side} has {sides[side]['handholds']} handholds")
    for label, r in rows.items():
        report.check(
            same_length(r["length"], rows["brachiate Dijkstra"]["length"]),
            f"{name}: {label} path length {r['length']!r} differs from brachiate Dijkstra's",
        )
    return {
        "spec": {
            "cells": getattr(spec, "cells", None),
            "cell_size": spec.cell_size,
            "box_max": spec.box_max,
            "repeats": spec.repeats,
            "seed": SEED,
        },
        "handholds": n,
        "edges": edges,
        "mean_neighbours": 2 * edges / n,
        "medians": rows,
        "ratios": ratios,
        "sides": sides,
    }


def move_replan(report: Report, env: dict, moves: int, drags: int, steps: int, rebuilds: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        positions = str(Path(tmp) / "edited.npy")
        ours = run_child(
            "move_replan.py",
            [
                "--side",
                "ours",
                "--moves",
                str(moves),
                "--drags",
                str(drags),
                "--steps",
                str(steps),
                "--rebuilds",
                str(rebuilds),
                "--positions-out",
                positions,
            ],
            env,
        )
        scipy = run_child(
            "move_replan.py",
            ["--side", "scipy", "--positions", positions, "--rebuilds", str(max(3, rebuilds // 2))],
            env,
        )
    report()
    report(
        f"Move one handhold and replan, 1e5: {ours['handholds']:,} handholds, {ours['edges']:,} edges; "
        f"{moves} moves of a handhold near the path (up to 0.3 m on each axis), "
        f"{ours['paths_changed']} changed the path"
    )
    report(f"  {'what':<56}{'median ms':>11}{'p90 ms':>10}{'max ms':>10}")
    rows = [
        ("brachiate move", ours["move_s"]),
        ("brachiate A* after the move", ours["astar_s"]),
        ("brachiate move + A*", ours["move_and_astar_s"]),
        ("brachiate Dijkstra after the move", ours["dijkstra_after_move_s"]),
    ]
    drag = ours.get("replanner")
    if drag:
        rows += [
            (f"brachiate Replanner grab: full plan (x{drag['drags']})", drag["grab_full_plan_s"]),
            (
                f"brachiate drag step: move + Replanner.replan (x{drag['drags'] * drag['steps']})",
                drag["move_and_replan_s"],
            ),
        ]
    rows += [
        (f"brachiate rebuild + A* (x{rebuilds})", ours["rebuild_and_astar_s"]),
        (f"scipy rebuild + dijkstra (x{scipy['rebuilds']})", scipy["rebuild_and_dijkstra_s"]),
    ]
    for label, q in rows:
        report(f"  {label:<56}{q['median'] * 1e3:>11.3f}{q['p90'] * 1e3:>10.3f}{q['max'] * 1e3:>10.3f}")
    edit = ours["move_and_astar_s"]["median"]
    ratios = {
        "brachiate rebuild + A* / move + A*": ours["rebuild_and_astar_s"]["median"] / edit,
        "scipy rebuild + dijkstra / move + A*": scipy["rebuild_and_dijkstra_s"]["median"] / edit,
    }
    if drag:
        step = drag["move_and_replan_s"]["median"]
        ratios["brachiate rebuild + A* / drag step"] = ours["rebuild_and_astar_s"]["median"] / step
        ratios["scipy rebuild + dijkstra / drag step"] = scipy["rebuild_and_dijkstra_s"]["median"] / step
    for label, ratio in ratios.items():
        report(f"  ratio {label}: {ratio:.1f}x")
    report(f"  A* expands a median {ours['astar_expanded_median']:,.0f} of {ours['handholds']:,} handholds per replan")
    if drag:
        report(
            f"  Replanner: {drag['fast_replans']} of {drag['drags'] * drag['steps']} replans took the fast path, "
            f"settling a median {drag['replan_expanded_median']:,.0f} handholds (at most {drag['replan_expanded_max']:,}); "
            "every other drag is of a handhold on the path"
        )
        report.check(drag["dijkstra_mismatches"] == 0, "move_replan: a Replanner path length differs from Dijkstra's")
    else:
        report("  (this build of brachiate has no Replanner: drag not measured)")
    report.check(ours["edited_equals_rebuilt"], "move_replan: the edited graph differs from a rebuilt one")
    report.check(ours["astar_dijkstra_mismatches"] == 0, "move_replan: A* and Dijkstra disagree after a move")
    report.check(scipy["edges"] == ours["edges"], "move_replan: scipy's edge count differs")
    report.check(
        same_length(scipy["final_path_length"], ours["final_path_length"]),
        "move_replan: scipy's final path length differs",
    )
    return {"ours": ours, "scipy": scipy, "ratios": ratios}


def reach_graph_peers(report: Report, build: Path, names: list[str], out: Path) -> list | None:
    exe = build / "bench" / "reach_graph_peers"
    report()
    if not exe.exists():
        report(f"Reach graph vs CGAL: {exe} is missing (configure with BRACHIATE_BUILD_BENCH=ON); skipped")
        report.check(False, "reach_graph_peers was not built")
        return None
    args = [str(exe), "--seed", str(SEED), "--json", str(out)]
    for name in names:
        s = SCENES[name]
        if hasattr(s, "cells"):  # the box scenes (the tool samples them itself)
            args += ["--scene", *map(str, s.cells), repr(s.cell_size), str(s.repeats)]
    done = subprocess.run(args, check=False, capture_output=True, text=True)
    for line in done.stdout.splitlines():
        report(line if line.startswith("reach") else "  " + line)
    if done.stderr:
        sys.stderr.write(done.stderr)
    report.check(done.returncode == 0, "reach_graph_peers: CGAL and the hash grid disagree (or it failed)")
    return json.loads(out.read_text()) if out.exists() else None


def echo_part(report: Report, what: str, cmd: list[str], env: dict, cwd: Path | None = None) -> None:
    """Runs one benchmark's own script or binary and copies its table into the report; a failure is
    recorded with the last line it printed to stderr."""
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=cwd)
    for line in done.stdout.splitlines():
        report(line)
    if done.returncode != 0:
        report.failures.append(f"{what} failed: " + (done.stderr.strip().splitlines() or ["?"])[-1])
    report()


def physics_vs_mujoco(report: Report, env: dict, out: Path) -> dict | None:
    """The physics solver beside MuJoCo (physics_vs_mujoco.py), its table and physics.json."""
    report()
    done = subprocess.run([sys.executable, str(HERE / "physics_vs_mujoco.py")], env=env, capture_output=True, text=True)
    lines = done.stdout.strip().splitlines()
    for line in lines[:-1]:
        report(line)
    if done.returncode != 0 or not lines:
        report.failures.append("physics_vs_mujoco.py failed: " + (done.stderr.strip().splitlines() or ["?"])[-1])
        return None
    result = json.loads(lines[-1])
    out.write_text(json.dumps(result, indent=1))
    return result


def targets(report: Report, e2e: dict, replan: dict | None, cgal: list | None, physics: dict | None = None) -> list[dict]:
    rows = []

    def target(what: str, measured: str, met: bool, note: str = "") -> None:
        rows.append({"target": what, "measured": measured, "met": met, "note": note})

    for scene in ("1e6", "clustered"):
        if scene not in e2e:
            continue
        m = e2e[scene]["medians"]
        peer = min(m[SIDES["scipy"]]["total"], m[SIDES["scipy-symmetric"]]["total"])
        for label in ("brachiate Dijkstra", "brachiate A*"):
            ratio = peer / m[label]["total"]
            target(
                f">= {TARGET_SPEEDUP_1E6:g}x faster than scipy end to end, {scene} ({label})",
                f"{ratio:.2f}x (scipy {peer:.3f} s / ours {m[label]['total']:.3f} s)",
                ratio >= TARGET_SPEEDUP_1E6,
                "against the faster scipy variant",
            )
        for label in ("brachiate Dijkstra", "brachiate A*"):
            total = m[label]["total"]
            target(
                f"end to end under {TARGET_TOTAL_1E6_S:g} s, {scene} ({label})",
                f"{total:.3f} s",
                total < TARGET_TOTAL_1E6_S,
            )
    if physics:
        r = physics["ratio_physics_over_rollout"]
        target(
            f"PhysicsSolver >= {TARGET_PHYSICS_RATIO:g}x MuJoCo rollout per step (100-swing course)",
            f"{r:.2f}x ({physics['steps_per_s']['brachiate PhysicsSolver, course'] / 1e6:.2f} M steps/s vs "
            f"{physics['steps_per_s']['MuJoCo rollout'] / 1e6:.2f} M)",
            r >= TARGET_PHYSICS_RATIO,
        )
    if replan:
        drag = replan["ours"].get("replanner")
        if drag:
            t = drag["move_and_replan_s"]["median"]
            target(
                f"move one handhold + replan under {TARGET_REPLAN_1E5_S * 1e3:g} ms at 1e5 (Replanner drag, median)",
                f"{t * 1e3:.3f} ms (p90 {drag['move_and_replan_s']['p90'] * 1e3:.3f} ms)",
                t < TARGET_REPLAN_1E5_S,
            )
        t = replan["ours"]["move_and_astar_s"]["median"]
        target(
            f"move one handhold + replan under {TARGET_REPLAN_1E5_S * 1e3:g} ms at 1e5 (A* from scratch, median)",
            f"{t * 1e3:.2f} ms",
            t < TARGET_REPLAN_1E5_S,
        )
    if cgal:
        slowest = min(c["ratio_cgal_over_ours"] for c in cgal)
        target(
            "hash grid builds the edge set faster than CGAL Kd_tree + Fuzzy_sphere (all sizes)",
            f"{slowest:.2f}x at least",
            slowest > 1.0,
        )

    report()
    report("Targets")
    for r in rows:
        report(
            f"  [{'met' if r['met'] else 'MISSED':>6}] {r['target']}: {r['measured']}"
            + (f" ({r['note']})" if r["note"] else "")
        )
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", type=Path, default=ROOT / "build" / "bench", help="the bench preset's build folder")
    ap.add_argument("--out", type=Path, default=HERE / "results", help="where the JSON results go")
    ap.add_argument("--sizes", default="1e4,1e5,1e6,clustered", help="comma-separated scenes among " + ",".join(SCENES))
    ap.add_argument("--moves", type=int, default=200)
    ap.add_argument("--drags", type=int, default=20, help="handholds dragged with a Replanner")
    ap.add_argument("--steps", type=int, default=10, help="moves per drag")
    ap.add_argument("--rebuilds", type=int, default=20)
    ap.add_argument("--parts", default=",".join(PARTS), help="comma-separated parts among " + ",".join(PARTS))
    ap.add_argument("--sweep-courses", type=int, default=10000, help="courses of the motion sweep (blends a tenth)")
    args = ap.parse_args()
    parts = set(p for p in args.parts.split(",") if p)
    if parts - set(PARTS):
        ap.error(f"unknown part(s) {sorted(parts - set(PARTS))}; choose among {list(PARTS)}")
    names = [s for s in args.sizes.split(",") if s]
    unknown = [s for s in names if s not in SCENES]
    if unknown:
        ap.error(f"unknown scene(s) {unknown}; choose among {list(SCENES)}")
    args.out.mkdir(parents=True, exist_ok=True)
    env = child_env(args.build)
    t0 = perf_counter()

    report = Report()
    machine = machine_info(args.build)
    report(f"brachiate benchmarks, {machine['date']}")
    report(
        f"machine: {machine['cpu_model']}, {machine['nproc']} cores available, {machine['memory_gib']} GiB, "
        f"{machine['os']}, {machine['compiler']}"
    )
    report(
        f"peers: numpy {machine['numpy']}, scipy {machine['scipy']}, CGAL {machine['cgal']}; "
        f"Python {machine['python']}; build {args.build} ({machine.get('build_type')})"
    )
    report("load average (1, 5, 15 min) at the start: " + ", ".join(f"{v:.2f}" for v in machine["load_average_1_5_15"]))
    e2e, replan, cgal, physics = {}, None, None, None
    if "end_to_end" in parts:
        check_same_points(report, names)
        e2e = {name: end_to_end(report, name, env) for name in names}
        (args.out / "end_to_end.json").write_text(json.dumps({"machine": machine, "scenes": e2e}, indent=1))

    if "replan" in parts:
        replan = move_replan(report, env, args.moves, args.drags, args.steps, args.rebuilds)
        (args.out / "move_replan.json").write_text(json.dumps({"machine": machine, **replan}, indent=1))

    if "cgal" in parts:
        cgal_json = args.out / "reach_graph_peers.json"
        cgal = reach_graph_peers(report, args.build, names, cgal_json)
        if cgal is not None:
            cgal_json.write_text(json.dumps({"machine": machine, "scenes": cgal}, indent=1))

    if "physics" in parts:
        physics = physics_vs_mujoco(report, env, args.out / "physics.json")

    rows = targets(report, e2e, replan, cgal, physics)
    report()
    if "animation" in parts:
        # Key-based animation and export of a 100-swing path (its own table and animation.json).
        echo_part(report, "animation_bench.py", [sys.executable, str(HERE / "animation_bench.py")], env)
    if "usd" in parts:
        # USD export of the same 100-swing path beside its glTF export (usd_export.json; needs usd-core).
        echo_part(report, "usd_export_bench.py", [sys.executable, str(HERE / "usd_export_bench.py")], env)
    if "batch" in parts:
        # Courses per second: a serial loop beside brachiate.batch serial and on 1 and 2 Dask workers (batch.json).
        echo_part(report, "batch_bench.py", [sys.executable, str(HERE / "batch_bench.py")], env)
    if "geometry" in parts:
        # A 1e6-triangle forest: import, branches, handholds, clearance beside trimesh (geometry.json; issue 15).
        echo_part(report, "geometry_bench.py", [sys.executable, str(HERE / "geometry_bench.py"),
                                                "--out", str(args.out / "geometry.json")], env)
    # Rendering (needs X: a virtual server unless there is a display).
    xrun = [] if os.environ.get("DISPLAY") else ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24"]
    if "render" in parts:
        echo_part(report, "render_bench.py", xrun + [sys.executable, str(HERE / "render_bench.py")], env)
    drag_bin = args.build / "bench" / "editor_drag_bench"
    if "editor" in parts and drag_bin.exists():
        drag = subprocess.run(xrun[:-1] + ["-screen 0 1600x1000x24"] + [str(drag_bin)] if xrun else [str(drag_bin)],
                              env=env, capture_output=True, text=True)
        for line in drag.stdout.splitlines():
            report(line)
        if drag.returncode != 0:
            report.failures.append("editor_drag_bench failed")
        report()
    # Drawing the gibbon per frame: the skinned body mesh beside the old parts drawing (body_draw.json).
    body_bin = args.build / "bench" / "body_draw_bench"
    if "body" in parts and body_bin.exists():
        echo_part(report, "body_draw_bench", xrun + [str(body_bin), "--out", str(args.out / "body_draw.json")], env, cwd=ROOT)
    # The motion sweep: 10,000 random courses through both solvers, 1,000 through each blend weight
    # (a blend runs both solvers and costs several times either), every count and figure as JSON.
    sweep_bin = args.build / "bench" / "motion_sweep"
    if "sweep" in parts and sweep_bin.exists():
        for courses, solvers, name in ((args.sweep_courses, "keyframe,physics", "motion_sweep.json"),
                                       (args.sweep_courses // 10, "0.25,0.5,0.75", "motion_sweep_blends.json")):
            sweep = subprocess.run([str(sweep_bin), "--courses", str(courses), "--solvers", solvers,
                                    "--out", str(args.out / name)], capture_output=True, text=True, cwd=ROOT)
            for line in sweep.stdout.splitlines():
                report(line)
            if sweep.returncode != 0:
                report.failures.append("motion_sweep failed: " + (sweep.stderr.strip().splitlines() or ["?"])[-1])
        report()
    # --- flight (issue 14): plan + animate a 100-swing mixed course (30% flights) beside the same
    # course all swings and flown ricochetal throughout (docs/benchmarks.md section 11).
    flight_bin = args.build / "bench" / "flight_bench"
    if "flight" in parts:
        if flight_bin.exists():
            echo_part(report, "flight_bench", [str(flight_bin)], env, cwd=ROOT)
        else:
            report.failures.append("flight_bench was not built")
    # --- end flight
    end_load = list(os.getloadavg())
    report("load average at the end: " + ", ".join(f"{v:.2f}" for v in end_load))
    report(f"wall time {perf_counter() - t0:.0f} s; results in {args.out}")
    summary = {
        "machine": machine,
        "load_average_at_end": end_load,
        "targets": rows,
        "failures": report.failures,
        "wall_time_s": perf_counter() - t0,
    }
    (args.out / "summary.json").write_text(json.dumps(summary, indent=1))
    (args.out / "report.txt").write_text("\n".join(report.lines) + "\n")
    if report.failures:
        raise SystemExit("run_benchmarks: " + "; ".join(report.failures))


if __name__ == "__main__":
    main()

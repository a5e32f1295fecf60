"""The ``brachiate`` command line: sample, plan, animate, info, validate."""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from typing import List, Optional

import brachiate


def _triple(text: str) -> tuple:
    parts = text.split(",")
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"expected X,Y,Z (three numbers), got {text!r}")
    try:
        return tuple(float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y,Z (three numbers), got {text!r}") from None


def _cmd_sample(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()
    r = brachiate.sample_until_path(
        box_min=args.box_min,
        box_max=args.box_max,
        cell_size=args.cell,
        empty_probability=args.empty,
        seed=args.seed,
        max_attempts=args.regenerate,
    )
    scene = r.scene
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    scene.save(args.out)
    dt = time.perf_counter() - t0
    if not r.ok:
        print(f"brachiate: wrote {args.out}, but {r.result.no_path.message} "
              f"(tried seeds {args.seed}..{r.seed})", file=sys.stderr)
        return 2
    print(f"sampled {len(scene)} handholds with seed {r.seed} ({r.attempts} attempt(s)), "
          f"path of {r.result.path.swing_count} swings; wrote {args.out} in {dt:.2f} s")
    return 0


def _cmd_plan(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()
    scene = brachiate.Scene.load(args.scene)
    t1 = time.perf_counter()
    graph = brachiate.ReachGraph(scene, max_gap=args.max_gap)
    t2 = time.perf_counter()
    result = brachiate.plan_result(graph, scene.start, scene.goal, algorithm=args.algorithm)
    t3 = time.perf_counter()
    print(f"scene      {args.scene}")
    print(f"handholds  {len(scene)}")
    print(f"edges      {graph.edge_count} (max gap {graph.max_gap:.2f} m = 2 x arm length "
          f"{scene.gibbon.arm_length:.2f} m)" if args.max_gap is None else
          f"edges      {graph.edge_count} (max gap {graph.max_gap:.2f} m)")
    if not result.ok:
        print(f"brachiate: {result.no_path.message}", file=sys.stderr)
        return 2
    path = result.path
    print(f"path       {len(path)} handholds, {path.swing_count} swings, {path.length:.2f} m "
          f"(start {scene.start} -> goal {scene.goal}, {args.algorithm})")
    print(f"time       load {1e3 * (t1 - t0):.1f} ms, graph {1e3 * (t2 - t1):.1f} ms, "
          f"plan {1e3 * (t3 - t2):.2f} ms")
    if args.out:
        scene.path = list(path.handholds)
        os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
        scene.save(args.out)
        print(f"wrote      {args.out} (the scene with its planned path)")
    return 0


def _cmd_animate(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()
    scene = brachiate.Scene.load(args.scene)
    result = brachiate.plan_result(scene)
    if not result.ok:
        print(f"brachiate: {result.no_path.message}", file=sys.stderr)
        return 2
    if args.solver == "keyframe":
        solver = brachiate.KeyframeSolver()
    elif args.solver == "physics":
        solver = brachiate.PhysicsSolver(args.preset)
    else:
        solver = brachiate.BlendSolver(physics=brachiate.PhysicsSolver(args.preset))
    weights = [float(w) for w in args.weights.split(",")] if args.weights else []
    anim = brachiate.animate(scene, result.path, solver, fps=args.fps, first_leading=args.first_hand,
                             weights=weights, default_weight=args.weight)
    t1 = time.perf_counter()
    durations = [s.duration for s in anim.swings]
    print(f"animated   {len(anim.swings)} swings with the {solver.name} solver: {anim.frame_count} frames at "
          f"{args.fps:g} fps, {anim.end_time:.2f} s (swings {min(durations):.2f}-{max(durations):.2f} s) "
          f"in {1e3 * (t1 - t0):.0f} ms")
    for out in args.out:
        os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
        brachiate.export(anim, out, scene)
        print(f"wrote      {out}")
    if not anim.complete:
        print(f"brachiate: {anim.swings[-1].diagnostics.message}", file=sys.stderr)
        return 3
    return 0


def _size(text: str) -> tuple:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT such as 1280x720, got {text!r}") from None
    return w, h


def _cmd_render(args: argparse.Namespace) -> int:
    from . import view

    scene = brachiate.Scene.load(args.scene)
    result = brachiate.plan_result(scene)
    if not result.ok:
        print(f"brachiate: {result.no_path.message}", file=sys.stderr)
        return 2
    scene.path = list(result.path.handholds)
    anim = brachiate.animate(scene, result.path, fps=args.fps)
    w, h = args.size
    out = args.out
    os.makedirs(os.path.dirname(os.path.abspath(out)) or ".", exist_ok=True)
    if out.lower().endswith(".mp4"):
        view.render_mp4(scene, anim, out, fps=args.fps, width=w, height=h, camera=args.camera)
    elif out.lower().endswith(".png"):
        view.save_png(view.render(scene, anim, time=args.time, width=w, height=h, camera=args.camera), out)
    else:
        view.render_pngs(scene, anim, out, fps=args.fps, width=w, height=h, camera=args.camera)
    print(f"wrote      {out}")
    return 0


def _cmd_info(args: argparse.Namespace) -> int:
    scene = brachiate.Scene.load(args.scene)
    pos = scene.positions
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    info = {
        "handholds": len(scene),
        "start": scene.start,
        "goal": scene.goal,
        "extent_m": [round(float(v), 3) for v in (hi - lo)],
        "arm_length_m": scene.gibbon.arm_length,
        "mass_kg": scene.gibbon.mass,
        "planned_path": None if scene.path is None else len(scene.path),
    }
    if args.json:
        print(json.dumps(info))
    else:
        for k, v in info.items():
            print(f"{k:14s} {v}")
    return 0


def _cmd_validate(args: argparse.Namespace) -> int:
    brachiate.Scene.load(args.scene)
    print(f"{args.scene}: valid brachiate scene")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="brachiate",
        description="Plan gibbon brachiation through a forest of handholds.",
        epilog="examples:\n"
        "  brachiate sample --box-min 0,0,3 --box-max 16,5,6 --cell 0.9 --seed 1 --out forest.json\n"
        "  brachiate plan forest.json --out planned.json\n"
        "  brachiate animate forest.json --fps 30 --out forest.glb --out forest.bvh\n"
        "  brachiate animate forest.json --solver blend --weights 0,0.5,1 --out forest.glb\n"
        "  xvfb-run -a brachiate render forest.json --out forest.mp4 --size 1280x720 --fps 30 --camera follow\n"
        "  brachiate info forest.json\n"
        "  brachiate validate forest.json",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--version", action="version", version=f"brachiate {brachiate.__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("sample", help="stratified sampling of a handhold forest")
    s.add_argument("--box-min", type=_triple, default=(0.0, 0.0, 3.0), metavar="X,Y,Z")
    s.add_argument("--box-max", type=_triple, default=(16.0, 5.0, 6.0), metavar="X,Y,Z")
    s.add_argument("--cell", type=float, default=0.9, help="cell edge in metres (default 0.9)")
    s.add_argument("--empty", type=float, default=0.0, help="chance a cell stays empty (default 0)")
    s.add_argument("--seed", type=int, default=1)
    s.add_argument("--regenerate", type=int, default=10, metavar="N",
                   help="try up to N seeds until a path exists (default 10)")
    s.add_argument("--out", required=True)
    s.set_defaults(func=_cmd_sample)

    q = sub.add_parser("plan", help="shortest path from start to goal")
    q.add_argument("scene")
    q.add_argument("--algorithm", choices=["astar", "dijkstra"], default="astar")
    q.add_argument("--max-gap", type=float, default=None, help="metres (default 2 x arm length)")
    q.add_argument("--out", help="write the scene with its planned path here")
    q.set_defaults(func=_cmd_plan)

    a = sub.add_parser("animate", help="plan, animate and export (.glb, .gltf, .bvh, .csv, .json)")
    a.add_argument("scene")
    a.add_argument("--fps", type=float, default=60.0, help="frame rate (default 60)")
    a.add_argument("--first-hand", choices=["left", "right"], default="left", help="hand of the first grasp")
    a.add_argument("--solver", choices=["keyframe", "physics", "blend"], default="keyframe")
    a.add_argument("--preset", choices=["lethargic", "normal", "vigorous"], default="normal",
                   help="physics character (default normal)")
    a.add_argument("--weight", type=float, default=0.5, help="blend weight of every swing (default 0.5)")
    a.add_argument("--weights", help="per-swing blend weights, comma separated (the rest take --weight)")
    a.add_argument("--out", action="append", default=[], metavar="FILE", help="export here; repeat for more")
    a.set_defaults(func=_cmd_animate)

    r = sub.add_parser("render", help="render a still (.png), a PNG sequence (a folder) or a video (.mp4)")
    r.add_argument("scene")
    r.add_argument("--out", required=True, help="FILE.png, FILE.mp4 or a folder for frame_00000.png ...")
    r.add_argument("--size", type=_size, default=(1280, 720), metavar="WxH")
    r.add_argument("--fps", type=float, default=30.0)
    r.add_argument("--camera", choices=["frame", "follow", "side", "top", "perspective"], default="follow")
    r.add_argument("--time", type=float, default=0.0, help="time of a still, seconds")
    r.set_defaults(func=_cmd_render)

    i = sub.add_parser("info", help="summary of a scene")
    i.add_argument("scene")
    i.add_argument("--json", action="store_true")
    i.set_defaults(func=_cmd_info)

    v = sub.add_parser("validate", help="check a scene file")
    v.add_argument("scene")
    v.set_defaults(func=_cmd_validate)
    return p


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except brachiate.Error as e:
        print(f"brachiate: {e}", file=sys.stderr)
        return 1

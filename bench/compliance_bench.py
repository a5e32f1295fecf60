"""Compliant holds against rigid ones on the same 100-swing course (issue 16): the cost of swinging
about a moving hold, of the holds' tracks and of exporting them, measured in one run. Medians.

The key-based solver plans each swing about where its compliant hold ends up (a few rounds when
the hold is still taking the load at the swing's end); the physics solver simulates each locked
hold as a second body of its RATTLE step, coupled through the locked arm; a 0.5 blend runs both.
The quality report is read against the holds' tracks (Animation.quality(scene)).

    PYTHONPATH=build/bench/python .venv/bin/python bench/compliance_bench.py [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path
from statistics import median

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import brachiate  # noqa: E402
from animation_bench import course  # noqa: E402  (the same 100-swing course)
from machine import machine_info  # noqa: E402

SWINGS = 100
FPS = 60.0
REPEATS = 5
# N/m: 3 mm, 2.7 cm, 13 cm and 0.9 m of sag under 5.5 kg (60 N/m: a soft branch, where the
# solvers stop at a swing no gibbon could make, with a message naming the hold)
STIFFNESSES = (20000.0, 2000.0, 400.0, 60.0)


def timed(fn, repeats=REPEATS):
    out, value = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        value = fn()
        out.append(time.perf_counter() - t0)
    return median(out), value


def compliant(scene: brachiate.Scene, k: float) -> brachiate.Scene:
    s = brachiate.Scene.from_json(scene.to_json())
    holds = s.handholds
    for h in holds:
        h.compliance = brachiate.Compliance(k)
    s.handholds = holds
    return s


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", type=Path, help="write the results here")
    args = ap.parse_args()
    rigid = course(SWINGS)
    path = list(range(SWINGS + 1))
    rows = []
    solvers = (("keyframe", brachiate.KeyframeSolver(), 0.0), ("physics", brachiate.PhysicsSolver(), 1.0),
               ("blend 0.5", brachiate.BlendSolver(), 0.5))
    for solver_name, solver, weight in solvers:
        def run(scene):
            return brachiate.animate(scene, path, solver, fps=FPS, default_weight=weight)

        t_rigid, a_rigid = timed(lambda: run(rigid))
        rows.append({"solver": solver_name, "stiffness": None, "animate_s": t_rigid, "frames": len(a_rigid),
                     "complete": a_rigid.complete, "tracks_s": 0.0, "hold_travel_m": 0.0,
                     "quality_ok": a_rigid.quality().ok})
        for k in STIFFNESSES:
            s = compliant(rigid, k)
            t, a = timed(lambda: run(s))
            t_tracks, tracks = timed(lambda: brachiate.hold_tracks(s, a))
            travel = max(float(tr[:, 2].max() - tr[:, 2].min()) for tr in tracks.values())
            q = a.quality(s)  # hands against the holds' tracks
            stop = "" if a.complete else a.swings[-1].diagnostics.message
            rows.append({"solver": solver_name, "stiffness": k, "animate_s": t, "frames": len(a),
                         "complete": a.complete, "swings_reached": sum(r.diagnostics.reached for r in a.swings),
                         "stopped": stop,
                         "tracks_s": t_tracks, "hold_travel_m": travel, "ratio": t / t_rigid,
                         "locked_hand_error_m": q.total.locked_hand_error, "quality_broken": q.total.broken})
    with tempfile.TemporaryDirectory() as d:
        s = compliant(rigid, 2000.0)
        a = brachiate.animate(s, path, brachiate.KeyframeSolver(), fps=FPS)
        exports = {}
        for ext in ("glb", "bvh", "csv"):
            f = str(Path(d) / f"x.{ext}")
            t_plain, _ = timed(lambda: brachiate.export(a, f))
            t_holds, _ = timed(lambda: brachiate.export(a, f, s))
            exports[ext] = {"without_holds_s": t_plain, "with_holds_s": t_holds, "bytes": Path(f).stat().st_size}

    print(f"compliant holds on a {SWINGS}-swing course at {FPS:g} fps (medians of {REPEATS})")
    print(f"{'solver':9} {'k N/m':>8} {'animate s':>10} {'x rigid':>8} {'tracks ms':>10} {'hold travel m':>14} "
          f"{'hand mm':>8} reached  broken")
    for r in rows:
        k = "rigid" if r["stiffness"] is None else f"{r['stiffness']:.0f}"
        ratio = "" if r["stiffness"] is None else f"{r['ratio']:.2f}"
        hand = "" if r["stiffness"] is None else f"{1e3 * r['locked_hand_error_m']:.2f}"
        reached = r.get("swings_reached", SWINGS if r["complete"] else "?")
        broken = "" if r["stiffness"] is None else str(len(r["quality_broken"]))
        print(f"{r['solver']:9} {k:>8} {r['animate_s']:10.3f} {ratio:>8} {1e3 * r['tracks_s']:10.1f} "
              f"{r['hold_travel_m']:14.4f} {hand:>8} {reached!s:>7}  {broken}")
    for r in rows:
        if r.get("stopped"):
            print(f"{r['solver']} at {r['stiffness']:.0f} N/m stopped: {r['stopped']}")
    print(f"{'export':9} {'plain s':>10} {'with holds s':>13}")
    for ext, e in exports.items():
        print(f"{ext:9} {e['without_holds_s']:10.4f} {e['with_holds_s']:13.4f}")
    result = {"machine": machine_info(), "swings": SWINGS, "fps": FPS, "rows": rows, "exports": exports}
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(result, indent=1))
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())

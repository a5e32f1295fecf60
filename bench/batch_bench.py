"""Courses per second: a plain serial loop beside brachiate.batch, serial and on a local Dask cluster
of 1 and 2 workers, in the same run.

Every contender does the same work for each of COURSES sampled courses (seeds 1..N): sample the
scene, plan, animate it and export it, in two workloads: KeyframeSolver at 60 fps with a .glb (a
short course, about 10 ms), and PhysicsSolver (normal) at 60 fps with a .glb and a .bvh (a longer
one). The loop is what a user writes without the batch module (no manifest, no hashes, no
resuming); the batch runs add the manifest, the content hashes and the quality report. A
cluster's start-up is timed on its own and the rates are given with and without it. Ratios are
against the serial loop. The batch runs' outputs are compared byte for byte. Medians (and the
best) of --repeats runs, interleaved: the machine is shared, and the best run is the one least
disturbed.

    PYTHONPATH=build/release/python .venv/bin/python bench/batch_bench.py [--courses 300] [--repeats 5]
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import resource
import shutil
import sys
import tempfile
import time
from pathlib import Path
from statistics import median
from typing import Any, Dict, List

import brachiate
import brachiate.batch

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from machine import machine_info  # noqa: E402

BOX = {"box_min": [0, 0, 3], "box_max": [10.8, 2.7, 4.8], "cell_size": 0.9, "empty_probability": 0.05}
WORKLOADS = {
    "keyframe, .glb": {"solver": "keyframe", "formats": ["glb"]},
    "physics, .glb + .bvh": {"solver": "physics", "formats": ["glb", "bvh"]},
}


def spec(folder: Path, courses: int, work: Dict[str, Any]) -> dict:
    return {"output": str(folder), "solvers": [work["solver"]], "fps": 60, "formats": work["formats"],
            "scenes": [{"name": "course", "sample": BOX, "seeds": {"first": 1, "count": courses}}]}


def plain_loop(folder: Path, courses: int, work: Dict[str, Any]) -> int:
    """What a script does without brachiate.batch: one course after another."""
    folder.mkdir(parents=True)
    done = 0
    for seed in range(1, courses + 1):
        scene = brachiate.sample_scene(box_min=tuple(BOX["box_min"]), box_max=tuple(BOX["box_max"]),
                                       cell_size=BOX["cell_size"], empty_probability=BOX["empty_probability"],
                                       seed=seed)
        result = brachiate.plan_result(scene)
        if result.path is None:
            continue
        solver = brachiate.KeyframeSolver() if work["solver"] == "keyframe" else brachiate.PhysicsSolver("normal")
        anim = brachiate.animate(scene, result.path, solver, fps=60)
        for fmt in work["formats"]:
            brachiate.export(anim, str(folder / f"course-{seed}.{fmt}"), scene)
        done += 1
    return done


def cpu() -> float:
    """CPU seconds of this process so far (user + system)."""
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def outputs(folder: Path) -> dict:
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file() and not p.name.startswith(".")}


def measure(tmp: Path, n: int, repeats: int, work: Dict[str, Any]) -> Dict[str, Any]:
    times: Dict[str, Dict[str, List[float]]] = {}

    def record(what: str, run_s: float, cpu_s: float, startup_s: float = 0.0) -> None:
        t = times.setdefault(what, {"run_s": [], "cpu_s": [], "startup_s": []})
        t["run_s"].append(run_s)
        t["cpu_s"].append(cpu_s)
        t["startup_s"].append(startup_s)

    identical = True
    plain_loop(tmp / "warm-up", 10, work)  # first calls (imports, allocations) out of the timing
    for rep in range(repeats):  # interleaved, so a busy spell on the shared machine hits all four
        t0, c0 = time.perf_counter(), cpu()
        animated = plain_loop(tmp / f"loop{rep}", n, work)
        record("serial loop (no batch module)", time.perf_counter() - t0, cpu() - c0)
        t0, c0 = time.perf_counter(), cpu()
        brachiate.batch.run(spec(tmp / f"serial{rep}", n, work), serial=True, progress=False)
        record("brachiate.batch, serial", time.perf_counter() - t0, cpu() - c0)
        for workers in (1, 2):
            t0 = time.perf_counter()
            client = brachiate.batch.local_client(workers)  # what `brachiate batch --workers N` starts
            client.wait_for_workers(workers)
            client.run(lambda: __import__("brachiate.batch"))  # what the first task would import
            startup = time.perf_counter() - t0
            t0, c0, w0 = time.perf_counter(), cpu(), client.run(cpu)
            brachiate.batch.run(spec(tmp / f"cluster{workers}-{rep}", n, work), client, progress=False)
            # this process (the client and the scheduler) and every worker
            used = cpu() - c0 + sum(v - w0[k] for k, v in client.run(cpu).items())
            record(f"brachiate.batch, local cluster of {workers}", time.perf_counter() - t0, used, startup)
            client.close()
            identical = identical and outputs(tmp / f"cluster{workers}-{rep}") == outputs(tmp / f"serial{rep}")
        for d in list(tmp.iterdir()):
            shutil.rmtree(d)

    rows = [{"what": what, "run_s": median(t["run_s"]), "cpu_s": median(t["cpu_s"]),
             "startup_s": median(t["startup_s"]), "run_s_all": t["run_s"], "cpu_s_all": t["cpu_s"],
             "startup_s_all": t["startup_s"]} for what, t in times.items()]
    base, best_base = n / rows[0]["run_s"], n / min(rows[0]["run_s_all"])
    for row in rows:
        row["courses_per_s"] = n / row["run_s"]
        row["courses_per_s_best"] = n / min(row["run_s_all"])
        row["courses_per_s_with_startup"] = n / (row["run_s"] + row["startup_s"])
        row["ratio_to_loop"] = row["courses_per_s"] / base
        row["ratio_to_loop_best"] = row["courses_per_s_best"] / best_base
        row["ratio_to_loop_with_startup"] = row["courses_per_s_with_startup"] / base
    return {"courses_with_path": animated, "rows": rows, "outputs_identical": identical}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--courses", type=int, default=300)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    logging.getLogger("distributed").setLevel(logging.ERROR)
    n = args.courses
    load = os.getloadavg()
    results = {}
    tmp = Path(tempfile.mkdtemp(prefix="brachiate-batch-bench-"))
    try:
        for name, work in WORKLOADS.items():
            results[name] = measure(tmp, n, args.repeats, work)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    print(f"batch: {n} sampled courses (box {BOX['box_max'][0]:g} x {BOX['box_max'][1]:g} m, cell "
          f"{BOX['cell_size']:g} m; {results[next(iter(WORKLOADS))]['courses_with_path']} with a path) at 60 fps; "
          f"{len(os.sched_getaffinity(0))} cores; medians (and the best) of {args.repeats}, interleaved; "
          f"load average before {load[0]:.2f}, after {os.getloadavg()[0]:.2f}")
    for name, res in results.items():
        print(f"  {name}")
        print(f"    {'what':38s} {'courses/s':>10s} {'ratio':>7s} {'best':>7s} {'ratio':>7s} {'with start-up':>14s} "
              f"{'ratio':>7s} {'start-up s':>11s} {'CPU ms/course':>14s}")
        for row in res["rows"]:
            print(f"    {row['what']:38s} {row['courses_per_s']:10.1f} {row['ratio_to_loop']:6.2f}x "
                  f"{row['courses_per_s_best']:7.1f} {row['ratio_to_loop_best']:6.2f}x "
                  f"{row['courses_per_s_with_startup']:14.1f} {row['ratio_to_loop_with_startup']:6.2f}x "
                  f"{row['startup_s']:11.2f} {1e3 * row['cpu_s'] / n:14.1f}")
        print(f"    batch outputs serial / 1 worker / 2 workers identical byte for byte: {res['outputs_identical']}")
    out = {"benchmark": "batch", "machine": machine_info(), "courses": n, "box": BOX, "fps": 60,
           "repeats": args.repeats, "load_average_before": list(load), "load_average_after": list(os.getloadavg()),
           "workloads": {name: {**WORKLOADS[name], **res} for name, res in results.items()}}
    folder = HERE / "results"
    folder.mkdir(exist_ok=True)
    (folder / "batch.json").write_text(json.dumps(out, indent=1))
    return 0 if all(r["outputs_identical"] for r in results.values()) else 1


if __name__ == "__main__":
    raise SystemExit(main())

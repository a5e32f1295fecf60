"""A batch export of many courses in parallel.

Samples N courses (one seed each), plans and animates each with the blend solver and exports it
as .glb and .csv, first one after another, then on a process pool (concurrent.futures), and
checks that both runs wrote the same bytes: planning, both solvers and the exporters are
deterministic, so a farm of workers gives what one machine gives.

    python examples/batch_export.py --courses 16 --workers 2 --out out/examples
"""

from __future__ import annotations

import argparse
import concurrent.futures
import hashlib
import os
import time
from typing import Dict, List, NamedTuple, Optional

import brachiate


class Course(NamedTuple):
    seed: int
    folder: str


class Exported(NamedTuple):
    seed: int
    swings: int
    complete: bool
    files: Dict[str, str]  # file name -> sha256 of its bytes


def export_course(course: Course) -> Exported:
    """One course, start to finish: runs in a worker process, so it takes and returns plain values."""
    r = brachiate.sample_until_path(box_min=(0, 0, 3), box_max=(12, 4, 5), cell_size=0.9,
                                    empty_probability=0.15, seed=course.seed, max_attempts=10)
    scene = r.scene
    path = brachiate.plan(scene)
    weights = [(i % 3) / 2 for i in range(path.swing_count)]  # 0, 0.5, 1, 0, ...
    anim = brachiate.animate(scene, path, brachiate.BlendSolver(), fps=30, weights=weights)
    files: Dict[str, str] = {}
    for ext in ("glb", "csv"):
        name = f"course_{course.seed:03d}.{ext}"
        f = os.path.join(course.folder, name)
        brachiate.export(anim, f, scene)
        with open(f, "rb") as fh:
            files[name] = hashlib.sha256(fh.read()).hexdigest()
    return Exported(course.seed, path.swing_count, anim.complete, files)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="out/examples", help="folder for the outputs")
    ap.add_argument("--courses", type=int, default=16)
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    args = ap.parse_args(argv)
    serial_dir = os.path.join(args.out, "batch_serial")
    parallel_dir = os.path.join(args.out, "batch_parallel")
    os.makedirs(serial_dir, exist_ok=True)
    os.makedirs(parallel_dir, exist_ok=True)
    seeds = range(1, args.courses + 1)

    t0 = time.perf_counter()
    serial = [export_course(Course(s, serial_dir)) for s in seeds]
    t1 = time.perf_counter()
    with concurrent.futures.ProcessPoolExecutor(max_workers=args.workers) as pool:
        parallel = list(pool.map(export_course, [Course(s, parallel_dir) for s in seeds]))
    t2 = time.perf_counter()

    swings = sum(e.swings for e in serial)
    print(f"courses    {len(serial)}, {swings} swings, {sum(e.complete for e in serial)} complete")
    print(f"serial     {t1 - t0:.2f} s; {args.workers} workers {t2 - t1:.2f} s")
    differ = [name for a, b in zip(serial, parallel) for name in a.files if a.files[name] != b.files.get(name)]
    if differ:
        print(f"MISMATCH   {len(differ)} files differ between the serial and the parallel run: {differ[:4]}")
        return 1
    # Compare the bytes on disk too, not only the workers' own hashes.
    for e in serial:
        for name in e.files:
            with open(os.path.join(serial_dir, name), "rb") as fa, open(os.path.join(parallel_dir, name), "rb") as fb:
                if fa.read() != fb.read():
                    print(f"MISMATCH   {name}")
                    return 1
    print(f"identical  all {2 * len(serial)} files, byte for byte, in {serial_dir} and {parallel_dir}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

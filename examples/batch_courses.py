"""1,000 sampled courses, each swung with the three physics presets, as one Dask batch run.

Writes a batch spec (sampled courses, seeds 1..N, the physics solver with the lethargic, normal
and vigorous presets), runs it with brachiate.batch on a local Dask cluster, then reads the
Parquet manifest and plots, per preset, the distribution of swing durations, of course speeds
(path length over swinging time) and the failure rates (no path; a missed hold). A second run
of the script finds every run in the manifest and only plots.

    python examples/batch_courses.py --courses 1000 --workers 2 --out out/examples
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
from typing import Any, Dict, List, Optional

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import brachiate.batch  # noqa: E402

PRESETS = ("lethargic", "normal", "vigorous")
COLOURS = {"lethargic": "#4c72b0", "normal": "#55a868", "vigorous": "#c44e52"}


def spec(folder: str, courses: int, formats: List[str]) -> Dict[str, Any]:
    return {
        "output": folder,
        "solvers": ["physics"],
        "presets": list(PRESETS),
        "fps": 30,
        "settle": 0.5,
        "formats": formats,
        "scenes": [{"name": "course",
                    "sample": {"box_min": [0, 0, 3], "box_max": [10.8, 2.7, 4.8], "cell_size": 0.9,
                               "empty_probability": 0.05},
                    "seeds": {"first": 1, "count": courses}}],
    }


def plot(rows: List[Dict[str, Any]], png: str) -> None:
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(10, 3.6), dpi=100)
    for preset in PRESETS:
        mine = [r for r in rows if r["preset"] == preset]
        swings = [d for r in mine for d in (r["swing_durations_s"] or [])]
        speeds = [r["speed_m_s"] for r in mine if r["speed_m_s"] is not None]
        a.hist(swings, bins=52, range=(0.4, 3.0), histtype="step", color=COLOURS[preset], label=preset)
        b.hist(speeds, bins=40, range=(0.4, 2.0), histtype="step", color=COLOURS[preset], label=preset)
    a.set(title="swing durations", xlabel="s", ylabel="swings")
    b.set(title="course speeds", xlabel="path length / swinging time, m/s", ylabel="courses")
    a.legend(frameon=False, fontsize=8)
    x = range(len(PRESETS))
    no_path = [rate(rows, p, "no_path") for p in PRESETS]
    missed = [rate(rows, p, "missed") for p in PRESETS]
    c.bar(x, no_path, color="#bbbbbb", label="no path (the course)")
    c.bar(x, missed, bottom=no_path, color=[COLOURS[p] for p in PRESETS], label="missed a hold")
    c.set_xticks(list(x), PRESETS)
    c.set(title="failed runs", ylabel="% of courses")
    c.legend(frameon=False, fontsize=8)
    fig.tight_layout()
    fig.savefig(png)
    plt.close(fig)


def rate(rows: List[Dict[str, Any]], preset: str, failure: str) -> float:
    mine = [r for r in rows if r["preset"] == preset]
    return 100.0 * sum(r["failure"] == failure for r in mine) / max(1, len(mine))


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="out/examples", help="folder for the outputs")
    ap.add_argument("--courses", type=int, default=1000)
    ap.add_argument("--workers", type=int, default=None, help="local cluster size (default: the cores)")
    ap.add_argument("--formats", default="", help="files to write per run, e.g. glb,csv (default: the manifest only)")
    args = ap.parse_args(argv)
    folder = os.path.abspath(os.path.join(args.out, "batch_courses"))
    formats = [f for f in args.formats.split(",") if f]
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(args.out, "batch_courses.json"), "w") as fh:
        json.dump(spec(folder, args.courses, formats), fh, indent=1)  # the spec, for `brachiate batch` too

    result = brachiate.batch.run(os.path.join(args.out, "batch_courses.json"), workers=args.workers)
    print(result.summary(max_listed=3))
    rows = brachiate.batch.read_manifest(folder).to_pylist()
    print(f"{'preset':10s} {'runs':>5s} {'no path':>8s} {'missed':>7s} {'swing s (median)':>17s} {'speed m/s (median)':>19s}")
    for preset in PRESETS:
        mine = [r for r in rows if r["preset"] == preset]
        swings = [d for r in mine for d in (r["swing_durations_s"] or [])]
        speeds = [r["speed_m_s"] for r in mine if r["speed_m_s"] is not None]
        print(f"{preset:10s} {len(mine):5d} {rate(rows, preset, 'no_path'):7.1f}% {rate(rows, preset, 'missed'):6.1f}% "
              f"{statistics.median(swings) if swings else float('nan'):17.3f} "
              f"{statistics.median(speeds) if speeds else float('nan'):19.3f}")
    png = os.path.join(args.out, "batch_courses.png")
    plot(rows, png)
    print(f"wrote      {png}")
    return 0 if not result.errors else 1


if __name__ == "__main__":
    raise SystemExit(main())

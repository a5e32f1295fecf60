"""A sweep of the physics solver's character settings, with a plot.

Runs the three presets ("lethargic", "normal", "vigorous") on a level course of handholds 1.2 m
apart, then sweeps the body spring (the critically damped spring that holds the body at its
contact pose) over two decades for each preset, and plots the swing period (the mean duration
of a swing after the first) against the spring strength. Saves the plot as a PNG (matplotlib's
Agg backend: no display needed) and the numbers as CSV.

    python examples/physics_sweep.py --out out/examples
"""

from __future__ import annotations

import argparse
import csv
import os
from typing import Dict, List, Optional

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import brachiate  # noqa: E402

PRESETS = ("lethargic", "normal", "vigorous")


def level_course(holds: int = 10, spacing: float = 1.2, height: float = 5.0) -> brachiate.Scene:
    positions = np.array([[spacing * i, 0.0, height] for i in range(holds)])
    return brachiate.Scene.from_arrays(positions, start=0, goal=holds - 1)


def swing_period(scene: brachiate.Scene, settings: brachiate.PhysicsSettings) -> float:
    """Mean swing duration after the first (which starts from rest), seconds; NaN if a swing failed."""
    anim = brachiate.animate(scene, solver=brachiate.PhysicsSolver(settings), fps=60)
    if not anim.complete:
        return float("nan")
    return float(np.mean([rec.duration for rec in anim.swings[1:]]))


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="out/examples", help="folder for the outputs")
    ap.add_argument("--points", type=int, default=13, help="spring strengths per preset")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)

    scene = level_course()
    springs = np.geomspace(5.0, 500.0, args.points)  # 1/s^2 per kg
    periods: Dict[str, List[float]] = {}
    print("preset      body_spring  bias  period (s)")
    for name in PRESETS:
        base = brachiate.physics_preset(name)
        print(f"{name:10s}  {base.body_spring:11.1f}  {base.bias:4.2f}  {swing_period(scene, base):.3f}")
        periods[name] = []
        for k in springs:
            s = brachiate.physics_preset(name)
            s.body_spring = float(k)
            periods[name].append(swing_period(scene, s))

    table = os.path.join(args.out, "physics_sweep.csv")
    with open(table, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["body_spring", *(f"period_{n}" for n in PRESETS)])
        for i, k in enumerate(springs):
            w.writerow([f"{k:.6g}", *(f"{periods[n][i]:.6f}" for n in PRESETS)])

    # The key-based timing: a pendulum one reach long released from the contact pose (0.6 m half span).
    half_period = brachiate.pendulum_half_period(0.75, 9.81, float(np.arcsin(0.6 / 0.75)))
    fig, ax = plt.subplots(figsize=(7, 4.2), dpi=100)
    for name in PRESETS:
        ax.plot(springs, periods[name], marker="o", label=name)
    ax.axhline(half_period, color="grey", linestyle="--", linewidth=1,
               label=f"pendulum half period, the key-based timing ({half_period:.2f} s)")
    ax.axhspan(0.83, 0.95, color="green", alpha=0.1, label="measured on gibbons (0.83-0.95 s)")
    ax.set_xscale("log")
    ax.set_xlabel("body spring strength (1/s², per kg)")
    ax.set_ylabel("swing period (s)")
    ax.set_title("Swing period against body spring strength (holds 1.2 m apart)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    png = os.path.join(args.out, "physics_sweep.png")
    fig.savefig(png)
    plt.close(fig)
    print(f"wrote      {png}, {table}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

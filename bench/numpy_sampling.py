"""The peer's sampler: brachiate's stratified sampling written the way a numpy user would.

It replays core/src/sampling.cpp (one SplitMix64 stream per cell, the same arithmetic in the same
order), so it gives brachiate.sample_scene's points bit for bit: the two sides of a benchmark time
their own sampling yet plan on the same points. run_benchmarks.py checks the equality.
"""

from __future__ import annotations

import math

import numpy as np

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_SEED_MUL = np.uint64(0xD1B54A32D192ED03)
_CELL_MUL = np.uint64(0x8CB92BA72F3D8DD7)


def _mix(z: np.ndarray) -> np.ndarray:
    """SplitMix64's output function (the state already advanced)."""
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


def _unit(state: np.ndarray, draw: int) -> np.ndarray:
    """The `draw`-th SplitMix64 number of each stream, as a double in [0, 1)."""
    z = _mix(state + np.uint64(draw * int(_GOLDEN) % 2**64))
    return (z >> np.uint64(11)).astype(np.float64) * 2.0**-53


def stratified_points(
    box_min, box_max, cell_size: float, seed: int = 1, jitter: float = 1.0, empty_probability: float = 0.0
) -> np.ndarray:
    """(n, 3) float64 positions, ids 0..n-1 in cell order (x fastest); start first, goal last."""
    lo = [float(v) for v in box_min]
    hi = [float(v) for v in box_max]
    counts = [max(1.0, math.floor((hi[k] - lo[k]) / cell_size + 0.5)) for k in range(3)]
    cell = [(hi[k] - lo[k]) / counts[k] for k in range(3)]
    nx, ny, nz = (int(c) for c in counts)
    n = nx * ny * nz
    c = np.arange(n, dtype=np.uint64)
    with np.errstate(over="ignore"):
        state = np.uint64(seed) * _SEED_MUL + c * _CELL_MUL
        # Draw 1 is discarded, draw 2 decides an empty cell, draws 3-5 jitter x, y, z.
        keep = _unit(state, 2) >= empty_probability
        keep[0] = keep[-1] = True
        index = (c % np.uint64(nx), (c // np.uint64(nx)) % np.uint64(ny), c // np.uint64(nx * ny))
        points = np.empty((n, 3))
        for k in range(3):
            centre = lo[k] + (index[k].astype(np.float64) + 0.5) * cell[k]
            points[:, k] = centre + jitter * 0.5 * cell[k] * (2.0 * _unit(state, 3 + k) - 1.0)
    points[0] = lo
    points[-1] = hi
    return points if empty_probability == 0.0 else points[keep]

"""The benchmark scenes: stratified boxes of 1e4, 1e5 and 1e6 handholds, about 30 neighbours each,
and a clustered forest canopy of 1e6 handholds.

Each box is NX x NY x NZ sampling cells, one jittered handhold per cell (brachiate.sample_scene),
start at the box's min corner and goal at its max corner. The reach is the default max gap,
2 x 0.75 m. A handhold near a face has fewer neighbours than one inside, so the smaller boxes use
slightly smaller cells to keep the mean neighbour count near 30; every run measures and prints it.
"""

from __future__ import annotations

from dataclasses import dataclass

MAX_GAP = 1.5  # metres: 2 x the default arm length
SEED = 1


@dataclass(frozen=True)
class BenchScene:
    name: str
    cells: tuple[int, int, int]
    cell_size: float  # metres
    repeats: int  # timed repeats; the tables show medians

    @property
    def box_min(self) -> tuple[float, float, float]:
        return (0.0, 0.0, 0.0)

    @property
    def box_max(self) -> tuple[float, float, float]:
        return tuple(n * self.cell_size for n in self.cells)

    @property
    def size(self) -> int:
        nx, ny, nz = self.cells
        return nx * ny * nz

    def sample(self, seed: int = SEED):
        import brachiate

        return brachiate.sample_scene(self.box_min, self.box_max, self.cell_size, seed=seed)


@dataclass(frozen=True)
class ClusteredScene:
    """A forest canopy: trees on a jittered grid, each a Gaussian cloud of handholds (denser at the
    crown's centre, sparse where crowns meet). Made with numpy from SEED, the same points for
    every side; start is the handhold nearest the box's min corner, goal the one nearest its max.
    Handhold i has id i (Scene.from_arrays)."""

    @property
    def box_max(self) -> tuple[float, float, float]:
        return (self.trees[0] * self.spacing, self.trees[1] * self.spacing, 24.0)

    @property
    def cell_size(self) -> str:
        return "clustered"

    name: str
    trees: tuple[int, int]  # along x and y
    spacing: float  # metres between trees
    size: int  # handholds
    repeats: int
    crown_sigma: tuple[float, float, float] = (3.5, 3.5, 2.0)  # metres

    def points_and_ends(self, seed: int = SEED):
        """(points, start, goal): start and goal the handholds nearest the first and last crown's centre."""
        import numpy as np

        rng = np.random.default_rng(seed)
        tx, ty = self.trees
        gx, gy = np.meshgrid(np.arange(tx) * self.spacing, np.arange(ty) * self.spacing, indexing="ij")
        centres = np.stack([gx.ravel(), gy.ravel(), np.full(tx * ty, 12.0)], axis=1)
        centres += rng.uniform(-0.25, 0.25, centres.shape) * (self.spacing, self.spacing, 8.0)
        weights = rng.uniform(0.5, 1.5, len(centres))
        counts = rng.multinomial(self.size, weights / weights.sum())
        pts = np.repeat(centres, counts, axis=0)
        pts += rng.standard_normal(pts.shape) * self.crown_sigma
        first, last = counts[0], len(pts) - counts[-1]
        start = int(np.argmin(((pts[:first] - centres[0]) ** 2).sum(axis=1)))
        goal = last + int(np.argmin(((pts[last:] - centres[-1]) ** 2).sum(axis=1)))
        return np.ascontiguousarray(pts), start, goal

    def sample(self, seed: int = SEED):
        import brachiate

        pts, start, goal = self.points_and_ends(seed)
        return brachiate.Scene.from_arrays(pts, start, goal)


SCENES = {
    "1e4": BenchScene("1e4", (40, 25, 10), 0.740, repeats=5),
    "1e5": BenchScene("1e5", (100, 50, 20), 0.755, repeats=5),
    "1e6": BenchScene("1e6", (200, 100, 50), 0.765, repeats=5),
    "clustered": ClusteredScene("clustered", (40, 25), 8.0, 1_000_000, repeats=5),
}

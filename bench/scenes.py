"""The benchmark scenes: stratified boxes of 1e4, 1e5 and 1e6 handholds, about 30 neighbours each.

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


SCENES = {
    "1e4": BenchScene("1e4", (40, 25, 10), 0.740, repeats=5),
    "1e5": BenchScene("1e5", (100, 50, 20), 0.755, repeats=5),
    "1e6": BenchScene("1e6", (200, 100, 50), 0.765, repeats=5),
}

"""The peer: the reach graph and shortest path with scipy, as a scipy user would write them.

cKDTree.query_pairs finds the pairs at most max_gap apart, their distances become a sparse
matrix, and csgraph.dijkstra (scipy has no A*) plans from the start. Two ways to give csgraph an
undirected graph are measured: the upper triangle alone with directed=False (csgraph's documented
way, and the faster), and the full symmetric matrix with directed=False.
"""

from __future__ import annotations

from time import perf_counter

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

VARIANTS = {"scipy": False, "scipy-symmetric": True}  # name -> symmetric matrix


def reach_csgraph(points: np.ndarray, max_gap: float, symmetric: bool, times: dict) -> csr_matrix:
    """The reach graph as a csr matrix of distances; fills times[kdtree|pairs|distances|csr]."""
    t0 = perf_counter()
    tree = cKDTree(points)
    t1 = perf_counter()
    pairs = tree.query_pairs(r=max_gap, output_type="ndarray")
    t2 = perf_counter()
    # np.take gathers rows about 3x faster than fancy indexing points[i] here.
    diff = np.take(points, pairs[:, 0], axis=0)
    diff -= np.take(points, pairs[:, 1], axis=0)
    d = np.sqrt(np.einsum("ij,ij->i", diff, diff))
    del diff
    t3 = perf_counter()
    n = len(points)
    i = pairs[:, 0].astype(np.int32)
    j = pairs[:, 1].astype(np.int32)
    del pairs
    graph = csr_matrix((d, (i, j)), shape=(n, n))
    if symmetric:
        graph = (graph + graph.T).tocsr()
    t4 = perf_counter()
    times.update(kdtree=t1 - t0, pairs=t2 - t1, distances=t3 - t2, csr=t4 - t3)
    return graph


def shortest_path(graph: csr_matrix, start: int, goal: int) -> tuple[float, list[int]]:
    """(length, handhold indices from start to goal); length is inf when the goal is unreachable."""
    dist, pred = dijkstra(graph, directed=False, indices=start, return_predecessors=True)
    if not np.isfinite(dist[goal]):
        return float("inf"), []
    path = [goal]
    while path[-1] != start:
        path.append(int(pred[path[-1]]))
    return float(dist[goal]), path[::-1]


def edge_count(graph: csr_matrix, symmetric: bool) -> int:
    return graph.nnz // 2 if symmetric else graph.nnz

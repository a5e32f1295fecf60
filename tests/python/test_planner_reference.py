"""The planner against scipy.sparse.csgraph and networkx on the same graphs."""

import networkx as nx
import numpy as np
import pytest
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

import brachiate


def random_scene(rng: np.random.Generator) -> brachiate.Scene:
    box_max = (4 + 10 * rng.random(), 2 + 4 * rng.random(), 1 + 3 * rng.random())
    return brachiate.sample_scene(
        box_min=(0.0, 0.0, 0.0),
        box_max=box_max,
        cell_size=0.5 + 0.5 * rng.random(),
        empty_probability=0.4 * rng.random(),
        seed=int(rng.integers(1, 2**62)),
    )


def reference_edges(points: np.ndarray, max_gap: float) -> np.ndarray:
    return cKDTree(points).query_pairs(r=max_gap, output_type="ndarray")


def test_reach_graph_edges_equal_kdtree_pairs():
    rng = np.random.default_rng(7)
    for _ in range(20):
        scene = random_scene(rng)
        graph = brachiate.ReachGraph(scene)
        ours = graph.edges()
        ref = np.sort(reference_edges(scene.positions, graph.max_gap), axis=1)
        ids = scene.ids
        ref = np.unique(np.sort(ids[ref], axis=1), axis=0)
        assert ours.shape == ref.shape
        np.testing.assert_array_equal(ours, ref)


def test_path_lengths_equal_scipy_and_networkx_on_200_scenes():
    rng = np.random.default_rng(2025)
    solved = unsolved = 0
    for _ in range(200):
        scene = random_scene(rng)
        pts = scene.positions
        pairs = reference_edges(pts, 2 * scene.gibbon.arm_length)
        w = np.linalg.norm(pts[pairs[:, 0]] - pts[pairs[:, 1]], axis=1)
        n = len(pts)
        m = csr_matrix((w, (pairs[:, 0], pairs[:, 1])), shape=(n, n))
        s, g = scene.start, scene.goal  # ids are indices in sampled scenes
        dist = dijkstra(m, directed=False, indices=s)
        G = nx.Graph()
        G.add_nodes_from(range(n))
        G.add_weighted_edges_from((int(a), int(b), float(c)) for (a, b), c in zip(pairs, w))

        for algorithm in ("dijkstra", "astar"):
            r = brachiate.plan_result(scene, algorithm=algorithm)
            if np.isinf(dist[g]):
                assert not r.ok
                assert not nx.has_path(G, s, g)
                # The reachable set is scipy's finite distances; the closest one and its gap agree.
                reach = np.flatnonzero(np.isfinite(dist))
                assert r.no_path.reachable_count == len(reach)
                gaps = np.linalg.norm(pts[reach] - pts[g], axis=1)
                assert r.no_path.gap == pytest.approx(gaps.min(), abs=1e-12)
                assert r.no_path.closest_reachable == reach[np.argmin(gaps)]
                continue
            assert r.ok
            assert r.path.length == pytest.approx(dist[g], rel=1e-12)
            assert r.path.length == pytest.approx(nx.dijkstra_path_length(G, s, g), rel=1e-12)
            hops = np.linalg.norm(np.diff(r.path.positions, axis=0), axis=1)
            assert hops.max() <= 2 * scene.gibbon.arm_length + 1e-12
            assert hops.sum() == pytest.approx(r.path.length, rel=1e-12)
        if np.isinf(dist[g]):
            unsolved += 1
        else:
            solved += 1
    assert solved >= 100  # most random scenes are solvable; both branches are exercised
    assert unsolved >= 5

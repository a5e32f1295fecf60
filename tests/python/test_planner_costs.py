"""Custom costs: A*, Dijkstra and the Replanner against networkx; bad costs and arguments refused."""

import math
import re

import networkx as nx
import numpy as np
import pytest

import brachiate


def dist(a, b):
    return math.dist(a.position, b.position)


COSTS = {
    "per hop": lambda a, b: 1.0,
    "half the distance": lambda a, b: 0.5 * dist(a, b),
    "squared distance": lambda a, b: dist(a, b) ** 2,
    "climb penalty": lambda a, b: 0.4 * dist(a, b) + 3.0 * max(0.0, b.position[2] - a.position[2]),
    "numpy float": lambda a, b: np.float64(0.2) * dist(a, b),
}


@pytest.mark.parametrize("name", sorted(COSTS))
def test_astar_dijkstra_and_replanner_agree_with_networkx(name):
    cost = COSTS[name]
    rng = np.random.default_rng(sum(map(ord, name)))
    for _ in range(4):
        scene = brachiate.sample_scene(box_min=(0, 0, 0), box_max=(8 + 4 * rng.random(), 3, 2), cell_size=0.7,
                                       empty_probability=0.2, seed=int(rng.integers(1, 2**31)))
        graph = brachiate.ReachGraph(scene, cost=cost)
        ref = nx.DiGraph()
        for a, b in graph.edges():
            ha, hb = scene.handhold(int(a)), scene.handhold(int(b))
            ref.add_edge(int(a), int(b), w=float(cost(ha, hb)))
            ref.add_edge(int(b), int(a), w=float(cost(hb, ha)))
        want = nx.dijkstra_path_length(ref, scene.start, scene.goal, weight="w")
        for algorithm in ("astar", "dijkstra"):
            assert brachiate.plan(graph, scene.start, scene.goal, algorithm).length == pytest.approx(want, rel=1e-12)
        replanner = brachiate.Replanner(scene.start, scene.goal)
        assert replanner.plan(graph).path.length == pytest.approx(want, rel=1e-12)
        moved = int(brachiate.plan(graph, scene.start, scene.goal).handholds[3])
        home = np.array(scene.handhold(moved).position)
        for step in range(5):
            graph.move(moved, tuple(home + rng.uniform(-0.6, 0.6, 3)))
            got = replanner.replan(graph, moved)
            full = brachiate.plan_result(graph, scene.start, scene.goal, "dijkstra")
            assert got.ok == full.ok
            if full.ok:
                assert got.path.length == pytest.approx(full.path.length, rel=1e-12)
        assert graph.min_cost_per_metre <= min(
            cost(scene.handhold(int(a)), scene.handhold(int(b))) / dist(scene.handhold(int(a)), scene.handhold(int(b)))
            for a, b in brachiate.ReachGraph(scene).edges()) + 1e-12


@pytest.mark.parametrize("bad, what", [
    (lambda a, b: "1.0", "returned str '1.0'"),
    (lambda a, b: None, "returned NoneType None"),
    (lambda a, b: True, "returned bool True"),
    (lambda a, b: [1.0], "returned list [1.0]"),
    (lambda a, b: -1.0, "gave -1 for the swing"),
    (lambda a, b: float("nan"), "gave nan for the swing"),
    (lambda a, b: float("inf"), "gave inf for the swing"),
    (42, "cost is int 42; it must be a callable"),
])
def test_a_bad_cost_is_refused_with_invalid_argument(bad, what):
    scene = brachiate.sample_scene(box_min=(0, 0, 0), box_max=(4, 2, 1), seed=3)
    with pytest.raises(brachiate.InvalidArgument, match="cost") as e:
        brachiate.ReachGraph(scene, cost=bad)
    assert what in str(e.value)


def test_an_exception_in_the_cost_propagates_as_it_is():
    scene = brachiate.sample_scene(box_min=(0, 0, 0), box_max=(4, 2, 1), seed=3)
    with pytest.raises(ZeroDivisionError):
        brachiate.ReachGraph(scene, cost=lambda a, b: 1 / 0)


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -1.0, -0.5])
def test_min_cost_per_metre_must_be_a_finite_number_at_least_zero(value):
    scene = brachiate.sample_scene(box_min=(0, 0, 0), box_max=(4, 2, 1), seed=3)
    with pytest.raises(brachiate.InvalidArgument, match="min_cost_per_metre is"):
        brachiate.ReachGraph(scene, cost=lambda a, b: 1.0, min_cost_per_metre=value)


def test_min_cost_per_metre_caps_the_measured_bound():
    scene = brachiate.sample_scene(box_min=(0, 0, 0), box_max=(6, 2, 1), seed=3)
    assert brachiate.ReachGraph(scene).min_cost_per_metre == 1.0
    assert brachiate.ReachGraph(scene, min_cost_per_metre=0.0).min_cost_per_metre == 0.0
    g = brachiate.ReachGraph(scene, cost=lambda a, b: 0.25 * dist(a, b), min_cost_per_metre=5.0)
    assert g.min_cost_per_metre == pytest.approx(0.25)


@pytest.mark.parametrize("gap", [0, -1, 0.0, float("nan"), float("inf")])
def test_a_max_gap_that_is_not_a_positive_distance_is_refused(gap):
    scene = brachiate.sample_scene(box_min=(0, 0, 0), box_max=(4, 2, 1), seed=3)
    with pytest.raises(brachiate.InvalidArgument, match="max_gap is"):
        brachiate.ReachGraph(scene, max_gap=gap)
    with pytest.raises(brachiate.InvalidArgument, match="max_gap is"):
        brachiate.plan(scene, max_gap=gap)


def test_no_path_message_for_a_tiny_gap_and_a_single_handhold():
    scene = brachiate.Scene.from_arrays([[0, 0, 0], [0, 0, 0.0042]], 0, 1)
    message = brachiate.plan_result(scene, max_gap=0.003).no_path.message
    assert "goal 1 is 4.2 mm from the nearest reachable handhold 0 (max gap 3 mm)" in message
    assert "1 handhold is reachable from start 0" in message


def test_far_coordinates_and_overflowing_costs_are_refused():
    row = brachiate.Scene.from_arrays([[0, 0, 0], [1, 0, 0], [2, 0, 0]], 0, 2)
    graph = brachiate.ReachGraph(row)  # scenes stop at 1e6 m; a graph edit may go further
    with pytest.raises(brachiate.InvalidArgument, match="position\\[0\\] is 1e\\+300 m"):
        graph.move(1, (1e300, 0, 0))
    with pytest.raises(brachiate.InvalidArgument, match="position\\[2\\] is -1e\\+300 m"):
        graph.add(5, (0, 0, -1e300))
    assert graph.edge_count == 2
    graph = brachiate.ReachGraph(row, cost=lambda a, b: 1e308)
    with pytest.raises(brachiate.InvalidArgument, match="path costs overflow"):
        brachiate.plan(graph, 0, 2)


@pytest.mark.parametrize("bad, what", [
    (lambda a: 1.0, "(a)"),
    (lambda a, b, c: 1.0, "(a, b, c)"),
    (lambda: 1.0, "()"),
])
def test_a_cost_that_cannot_take_two_handholds_is_refused_before_it_is_called(bad, what):
    scene = brachiate.sample_scene(box_min=(0, 0, 0), box_max=(4, 2, 1), seed=3)
    with pytest.raises(brachiate.InvalidArgument, match="must take two Handholds") as e:
        brachiate.ReachGraph(scene, cost=bad)
    assert f"has the signature {what}" in str(e.value)
    # Defaults, *args and callable objects are fine.
    assert brachiate.ReachGraph(scene, cost=lambda a, b, c=2.0: c).min_cost_per_metre > 0
    assert brachiate.ReachGraph(scene, cost=lambda *args: 1.0).edge_count > 0

    class Cost:
        def __call__(self, a, b):
            return dist(a, b)

    assert brachiate.ReachGraph(scene, cost=Cost()).min_cost_per_metre == pytest.approx(1.0)


@pytest.mark.parametrize("value, what", [("1.5", "str '1.5'"), (True, "bool True"), ([1.5], "list [1.5]"),
                                         (1j, "complex 1j")])
def test_number_arguments_of_the_wrong_type_are_refused_naming_the_argument(value, what):
    scene = brachiate.sample_scene(box_min=(0, 0, 0), box_max=(4, 2, 1), seed=3)
    with pytest.raises(brachiate.InvalidArgument, match=re.escape(f"ReachGraph: max_gap is {what}; it must be a number")):
        brachiate.ReachGraph(scene, max_gap=value)
    with pytest.raises(brachiate.InvalidArgument, match=re.escape(f"ReachGraph: min_cost_per_metre is {what}")):
        brachiate.ReachGraph(scene, min_cost_per_metre=value)
    with pytest.raises(brachiate.InvalidArgument, match=re.escape(f"plan: max_gap is {what}")):
        brachiate.plan(scene, max_gap=value)
    # Numbers of any kind are numbers.
    assert brachiate.ReachGraph(scene, max_gap=np.float32(1.5)).max_gap == 1.5
    assert brachiate.ReachGraph(scene, max_gap=2).max_gap == 2.0
    assert brachiate.ReachGraph(scene, min_cost_per_metre=np.int64(0)).min_cost_per_metre == 0.0


def test_plan_refuses_arguments_it_would_ignore_or_cannot_use():
    scene = brachiate.sample_scene(box_min=(0, 0, 0), box_max=(4, 2, 1), seed=3)
    graph = brachiate.ReachGraph(scene)
    with pytest.raises(brachiate.InvalidArgument, match="max_gap=0.5 is for a Scene; the ReachGraph has its own"):
        brachiate.plan(graph, scene.start, scene.goal, max_gap=0.5)
    with pytest.raises(brachiate.InvalidArgument, match='algorithm is int 3; use "astar" or "dijkstra"'):
        brachiate.plan(scene, algorithm=3)
    with pytest.raises(brachiate.InvalidArgument, match="the target is list; it must be a Scene or a ReachGraph"):
        brachiate.plan([1, 2, 3])


@pytest.mark.parametrize("kwargs, what", [({"radius": -1.0}, "radius is -1 m"), ({"radius": float("nan")}, "radius is nan m"),
                                          ({"radius": 2.0}, "radius is 2 m")])
def test_a_graph_edit_with_a_bad_radius_or_id_is_refused(kwargs, what):
    scene = brachiate.sample_scene(box_min=(0, 0, 0), box_max=(4, 2, 1), seed=3)
    graph = brachiate.ReachGraph(scene)
    edges = graph.edge_count
    with pytest.raises(brachiate.InvalidArgument, match=what):
        graph.add(99999, (1, 1, 0.5), **kwargs)
    with pytest.raises(brachiate.InvalidArgument, match="handhold id -3 is negative"):
        graph.add(-3, (1, 1, 0.5))
    assert graph.edge_count == edges and len(graph) == len(scene)

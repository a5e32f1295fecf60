"""brachiate: plan and animate gibbon brachiation.

Three lines to a path::

    import brachiate
    scene = brachiate.Scene.load("examples/scenes/default.json")
    path = brachiate.plan(scene)          # raises brachiate.NoPathError if the goal is out of reach
"""

from __future__ import annotations

from typing import Optional, Union

from ._core import (
    Error,
    GibbonParams,
    Handhold,
    InvalidArgument,
    IoError,
    NoPath,
    Path,
    PlanResult,
    ReachGraph,
    RegenerateResult,
    Scene,
    SceneError,
    WorldSettings,
    __version__,
    plan_graph,
    plan_scene,
    sample_scene,
    sample_until_path,
)


class NoPathError(Error):
    """No chain of reach edges joins start and goal.

    ``no_path`` holds the diagnostics: ``reachable_count``, ``closest_reachable`` and ``gap``.
    """

    def __init__(self, no_path: NoPath):
        super().__init__(no_path.message)
        self.no_path = no_path


def plan_result(
    target: Union[Scene, ReachGraph],
    start: Optional[int] = None,
    goal: Optional[int] = None,
    algorithm: str = "astar",
    max_gap: Optional[float] = None,
) -> PlanResult:
    """Plans without raising on NoPath: returns a PlanResult (``.ok``, ``.path``, ``.no_path``)."""
    if isinstance(target, ReachGraph):
        if start is None or goal is None:
            raise InvalidArgument("plan: a ReachGraph needs start and goal ids")
        return plan_graph(target, start, goal, algorithm)
    if start is not None or goal is not None:
        raise InvalidArgument("plan: a Scene plans from its own start and goal; set scene.start / scene.goal")
    return plan_scene(target, algorithm, max_gap)


def plan(
    target: Union[Scene, ReachGraph],
    start: Optional[int] = None,
    goal: Optional[int] = None,
    algorithm: str = "astar",
    max_gap: Optional[float] = None,
) -> Path:
    """Shortest path from start to goal ("astar" or "dijkstra"; equal lengths).

    Raises NoPathError, whose message says how close the reachable handholds came to the goal.
    """
    result = plan_result(target, start, goal, algorithm, max_gap)
    if result.path is None:
        raise NoPathError(result.no_path)
    return result.path


__all__ = [
    "Error",
    "GibbonParams",
    "Handhold",
    "InvalidArgument",
    "IoError",
    "NoPath",
    "NoPathError",
    "Path",
    "PlanResult",
    "ReachGraph",
    "RegenerateResult",
    "Scene",
    "SceneError",
    "WorldSettings",
    "__version__",
    "plan",
    "plan_result",
    "sample_scene",
    "sample_until_path",
]

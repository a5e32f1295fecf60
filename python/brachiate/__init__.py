"""brachiate: plan and animate gibbon brachiation.

Three lines to a path::

    import brachiate
    scene = brachiate.Scene.load("examples/scenes/default.json")
    path = brachiate.plan(scene)          # raises brachiate.NoPathError if the goal is out of reach
"""

from __future__ import annotations

from typing import Optional, Sequence, Union

from . import _core
from ._core import (
    JOINT_NAMES,
    JOINT_PARENTS,
    Animation,
    BlendSolver,
    BlockedSwing,
    BodyMesh,
    Branch,
    ClearPlanResult,
    ContactEvent,
    ContactPose,
    Error,
    FlightArc,
    FlightStats,
    Forest,
    Geometry,
    GeometryReference,
    GibbonParams,
    Handhold,
    InvalidArgument,
    IoError,
    KeyframeSettings,
    KeyframeSolver,
    MeshClearance,
    MeshClearanceReport,
    MotionQuality,
    NoPath,
    Path,
    PendulumRun,
    PhysicsSettings,
    PhysicsSolver,
    PlanResult,
    ReachGraph,
    RegenerateResult,
    Replanner,
    Rig,
    RigPose,
    Scene,
    SceneError,
    Swing,
    SwingDiagnostics,
    SwingQuality,
    SwingRecord,
    SwingSolver,
    SweepClearance,
    WorldSettings,
    __version__,
    body_mesh,
    clear_plan,
    contact_pose,
    export_bvh,
    export_csv,
    export_gltf,
    export_json,
    flight_graph,
    flight_stats,
    plan_flight,
    generate_forest,
    load_scene_geometry,
    mesh_clearance,
    pendulum_half_period,
    physics_preset,
    run_pendulum,
    sample_handholds,
    plan_graph,
    plan_scene,
    sample_scene,
    sample_until_path,
    skeleton_branches,
)
from ._core import (  # the scene file's plan and its gaits (issue 14)
    PlanSettings,
    SceneDocument,
    load_document,
)
from ._core import (  # compliant branches (issue 16)
    BranchBend,
    Compliance,
    WoodParams,
    bent_vertices,
    branch_bend,
    branch_compliance,
    cantilever_compliance,
    derive_compliance,
    hold_energy,
    hold_tracks,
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
    gait: str = "continuous",
    clear_of: Optional[Geometry] = None,
    solver: Optional[SwingSolver] = None,
    default_weight: float = 0.0,
) -> PlanResult:
    """Plans without raising on NoPath: returns a PlanResult (``.ok``, ``.path``, ``.no_path``).

    With ``clear_of`` (a Geometry) the plan is ``clear_plan``'s: each swing whose body, as
    ``solver`` (default KeyframeSolver; a BlendSolver at ``default_weight``) animates it, meets the
    mesh is blocked and the path planned again; the PlanResult is the clear path or why none is.
    """
    if not isinstance(algorithm, str):
        raise InvalidArgument(f'plan: algorithm is {type(algorithm).__name__} {algorithm!r}; use "astar" or "dijkstra"')
    if clear_of is not None:
        if not isinstance(target, Scene):
            raise InvalidArgument(f"plan: clear_of plans a Scene; the target is {type(target).__name__}")
        if start is not None or goal is not None or max_gap is not None or gait != "continuous":
            raise InvalidArgument("plan: clear_of plans from the scene's own start and goal with the default max_gap "
                                  "and the continuous gait")
        return clear_plan(target, clear_of, solver, algorithm=algorithm, default_weight=default_weight).result
    if solver is not None:
        raise InvalidArgument("plan: solver is for clear_of=geometry (the swings it animates must clear the mesh)")
    if isinstance(target, ReachGraph):
        if start is None or goal is None:
            raise InvalidArgument("plan: a ReachGraph needs start and goal ids")
        if max_gap is not None:
            raise InvalidArgument(f"plan: max_gap={max_gap!r} is for a Scene; the ReachGraph has its own "
                                  f"({target.max_gap:g} m): build it with ReachGraph(scene, max_gap=...)")
        return plan_graph(target, start, goal, algorithm)
    if not isinstance(target, Scene):
        raise InvalidArgument(f"plan: the target is {type(target).__name__}; it must be a Scene or a ReachGraph")
    if start is not None or goal is not None:
        raise InvalidArgument("plan: a Scene plans from its own start and goal; set scene.start / scene.goal")
    if gait != "continuous":  # flight edges up to scene.gibbon.leap_limit (issue 14)
        if max_gap is not None:
            raise InvalidArgument(f"plan: max_gap={max_gap!r} with gait={gait!r}: build the graph with "
                                  f"flight_graph(scene, max_gap=...) and plan that")
        return _core.plan_scene_gait(target, gait, algorithm)
    return plan_scene(target, algorithm, max_gap)


def plan(
    target: Union[Scene, ReachGraph],
    start: Optional[int] = None,
    goal: Optional[int] = None,
    algorithm: str = "astar",
    max_gap: Optional[float] = None,
    gait: str = "continuous",
    clear_of: Optional[Geometry] = None,
    solver: Optional[SwingSolver] = None,
    default_weight: float = 0.0,
) -> Path:
    """Shortest path from start to goal ("astar" or "dijkstra"; equal lengths).

    With ``clear_of=geometry``, the shortest path whose swings, animated by ``solver``, keep the
    body outside the mesh at every frame (see ``clear_plan``).

    ``gait`` "auto" or "ricochetal" adds flight edges for gaps beyond two reaches, up to
    ``scene.gibbon.leap_limit`` ("ricochetal" also flies every swing); ``path.gaits`` says which
    swings fly. Raises NoPathError, whose message says how close the reachable handholds came to
    the goal and how long a leap would join them.
    """
    result = plan_result(target, start, goal, algorithm, max_gap, gait, clear_of, solver, default_weight)
    if result.path is None:
        raise NoPathError(result.no_path)
    return result.path


_GAITS = ("continuous", "ricochetal", "auto")


def _check_gaits(gaits: Optional[Sequence[str]], default_gait: str) -> None:
    if isinstance(gaits, (str, bytes)):
        raise InvalidArgument(f"animate: gaits is the string {gaits!r}; give one gait a swing (a list), "
                              f"or default_gait={gaits!r} for all")
    for i, g in enumerate(gaits or []):
        if not isinstance(g, str) or g not in _GAITS:
            raise InvalidArgument(f"animate: gaits[{i}] is {type(g).__name__} {g!r}; use continuous, ricochetal or auto")
    if not isinstance(default_gait, str) or default_gait not in _GAITS:
        raise InvalidArgument(f"animate: default_gait is {type(default_gait).__name__} {default_gait!r}; "
                              "use continuous, ricochetal or auto")


def animate(
    scene: Scene,
    path: Union[Path, Sequence[int], None] = None,
    solver: Optional[SwingSolver] = None,
    fps: float = 60.0,
    first_leading: str = "left",
    weights: Optional[Sequence[float]] = None,
    default_weight: float = 0.0,
    settle: float = 1.5,
    gaits: Optional[Sequence[str]] = None,
    default_gait: str = "continuous",
) -> Animation:
    """Animates a path through the scene (planned here when ``path`` is None).

    ``solver`` defaults to ``KeyframeSolver()``; ``fps`` is any rate in [1, 1000] (24, 30, 60, 120);
    ``first_leading`` is the hand that makes the first grasp. With ``BlendSolver()``, ``weights``
    gives each swing's blend (0 key-based, 1 physics; missing swings take ``default_weight``).
    A swing that misses its hold ends the animation: ``animation.complete`` is then False and the
    last ``animation.swings[-1].diagnostics.message`` says why. Joint positions come back as
    ``animation.positions``, a frames x joints x 3 numpy view (names in ``JOINT_NAMES``).
    After the last grasp the gibbon hangs from the goal for ``settle`` seconds (the other hand
    lets go and drops, the swing dies down); 0 ends the clip on the final contact pose.
    ``gaits`` gives each swing's gait ("continuous", "ricochetal" or "auto": ricochetal beyond two
    reaches; missing swings take ``default_gait``); a planned Path brings its own.
    """
    _check_gaits(gaits, default_gait)
    if path is None:
        path = plan(scene)
    ids = [int(i) for i in (path.handholds if isinstance(path, Path) else path)]
    if gaits is None and isinstance(path, Path):
        gaits = list(path.gaits)
    if any(g != "continuous" for g in gaits or []) or default_gait != "continuous":
        return _core.animate_gaits(scene, ids, solver, fps, first_leading, list(weights or []), default_weight, settle,
                                   list(gaits or []), default_gait)
    return _core.animate(scene, ids, solver, fps, first_leading, list(weights or []), default_weight, settle)


from . import view  # noqa: E402  (adds Scene._repr_png_ for Jupyter)
from .usd import MissingDependency, export_usd  # noqa: E402  (pxr is imported only when exporting)
from . import batch  # noqa: E402  (dask and pyarrow are imported only when a batch runs)


def export(animation: Animation, file: str, scene: Optional[Scene] = None, geometry: Optional[Geometry] = None) -> None:
    """Writes ``file`` in the format its extension names: .glb, .gltf, .bvh, .csv, .json, or USD
    (.usda, .usdc, .usdz, .usd; see ``export_usd``, which needs ``pip install brachiate[usd]``).
    glTF only: ``geometry`` (the scene's mesh) is written as bark, bending near compliant holds."""
    ext = str(file).lower().rsplit(".", 1)[-1]
    if ext in ("usd", "usda", "usdc", "usdz"):
        export_usd(animation, file, scene)
    elif ext in ("glb", "gltf"):
        export_gltf(animation, file, scene, geometry=geometry)  # geometry: issue 16
    elif ext == "bvh":
        export_bvh(animation, file) if scene is None else export_bvh(animation, scene, file)
    elif ext == "csv":
        export_csv(animation, file) if scene is None else export_csv(animation, scene, file)
    elif ext == "json":
        export_json(animation, file) if scene is None else export_json(animation, scene, file)
    else:
        raise InvalidArgument(f"export: {file} has no known extension; use .glb, .gltf, .bvh, .csv, .json, "
                              f".usda, .usdc or .usdz")


__all__ = [
    "JOINT_NAMES",
    "JOINT_PARENTS",
    "Animation",
    "BlendSolver",
    "BodyMesh",
    "ClearPlanResult",
    "clear_plan",
    "body_mesh",
    "PendulumRun",
    "PhysicsSettings",
    "PhysicsSolver",
    "physics_preset",
    "run_pendulum",
    "ContactEvent",
    "ContactPose",
    "KeyframeSettings",
    "KeyframeSolver",
    "MotionQuality",
    "SwingQuality",
    "Rig",
    "RigPose",
    "Swing",
    "SwingDiagnostics",
    "SwingRecord",
    "SwingSolver",
    "animate",
    "contact_pose",
    "export",
    "export_bvh",
    "export_csv",
    "export_gltf",
    "export_json",
    "export_usd",
    "pendulum_half_period",
    "BlockedSwing",
    "Error",
    "FlightArc",
    "FlightStats",
    "flight_graph",
    "flight_stats",
    "plan_flight",
    "GibbonParams",
    "Handhold",
    "InvalidArgument",
    "IoError",
    "MissingDependency",
    "NoPath",
    "NoPathError",
    "Path",
    "PlanResult",
    "ReachGraph",
    "RegenerateResult",
    "Replanner",
    "Scene",
    "SceneError",
    "WorldSettings",
    "__version__",
    "plan",
    "plan_result",
    "sample_scene",
    "sample_until_path",
    # the scene file's plan and its gaits (issue 14)
    "PlanSettings",
    "SceneDocument",
    "load_document",
    # compliant branches (issue 16)
    "Compliance",
    "WoodParams",
    "branch_compliance",
    "branch_bend",
    "bent_vertices",
    "BranchBend",
    "cantilever_compliance",
    "derive_compliance",
    "hold_energy",
    "hold_tracks",
    # geometry (issue 15)
    "Branch",
    "Forest",
    "Geometry",
    "GeometryReference",
    "MeshClearance",
    "MeshClearanceReport",
    "SweepClearance",
    "generate_forest",
    "load_scene_geometry",
    "mesh_clearance",
    "sample_handholds",
    "skeleton_branches",
]

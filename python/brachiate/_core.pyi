"""
brachiate core: scenes, handhold sampling, reach graph and path planning
"""
from __future__ import annotations
import numpy
import numpy.typing
import os
import typing
__all__: list[str] = ['Animation', 'BlendSolver', 'BlockedSwing', 'BodyMesh', 'Branch', 'BranchBend', 'ClearPlanResult', 'Compliance', 'ContactEvent', 'ContactPose', 'Error', 'FlightArc', 'FlightStats', 'Forest', 'Geometry', 'GeometryReference', 'GibbonParams', 'Handhold', 'InvalidArgument', 'IoError', 'JOINT_NAMES', 'JOINT_PARENTS', 'KeyframeSettings', 'KeyframeSolver', 'MeshClearance', 'MeshClearanceReport', 'MotionQuality', 'NoPath', 'Path', 'PendulumRun', 'PhysicsSettings', 'PhysicsSolver', 'PlanResult', 'PlanSettings', 'ReachGraph', 'RegenerateResult', 'Replanner', 'Rig', 'RigPose', 'Scene', 'SceneDocument', 'SceneError', 'SweepClearance', 'Swing', 'SwingDiagnostics', 'SwingQuality', 'SwingRecord', 'SwingSolver', 'WoodParams', 'WorldSettings', 'animate', 'animate_gaits', 'bent_vertices', 'body_mesh', 'branch_bend', 'branch_compliance', 'cantilever_compliance', 'clear_plan', 'contact_pose', 'derive_compliance', 'export_bvh', 'export_csv', 'export_gltf', 'export_json', 'flight_cost', 'flight_graph', 'flight_stats', 'generate_forest', 'hold_energy', 'hold_tracks', 'load_document', 'load_scene_geometry', 'mesh_clearance', 'pendulum_half_period', 'physics_preset', 'plan_flight', 'plan_graph', 'plan_scene', 'plan_scene_gait', 'run_pendulum', 'sample_handholds', 'sample_scene', 'sample_until_path', 'skeleton_branches', 'tangent_flight']
class Error(Exception):
    """Base of brachiate's errors."""
class SceneError(Error, ValueError):
    """A scene file or value that breaks the format's rules; the message names the place."""
class IoError(Error, OSError):
    """A file that cannot be read or written."""
class InvalidArgument(Error, ValueError):
    """An argument out of its range."""
class Handhold:
    """
    A place the gibbon can grasp.
    """
    __hash__: typing.ClassVar[None]  # type: ignore[assignment]
    branch: int | None
    id: int
    def __eq__(self, other: object) -> bool:
        ...
    def __init__(self, id: int, position: tuple[float, float, float], radius: float = 0.03, branch: int | None = None) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def compliance(self) -> Compliance | None:
        """
        a Compliance (a swaying branch), or None: rigid
        """
    @compliance.setter
    def compliance(self, arg0: Compliance | None) -> None:
        ...
    @property
    def direction(self) -> tuple[float, float, float] | None:
        """
        the branch's direction at the hold (unit), or None
        """
    @direction.setter
    def direction(self, arg0: tuple[float, float, float] | None) -> None:
        ...
    @property
    def position(self) -> tuple[float, float, float]:
        """
        metres, Z up
        """
    @position.setter
    def position(self, arg0: tuple[float, float, float]) -> None:
        ...
    @property
    def radius(self) -> float:
        """
        branch radius at the hold, metres
        """
    @radius.setter
    def radius(self, arg0: float) -> None:
        ...
class GibbonParams:
    """
    Gibbon measurements; defaults are Hylobates lar (docs/parameters.md).
    """
    __hash__: typing.ClassVar[None]  # type: ignore[assignment]
    forearm_length: float
    leg_length: float
    shoulder_width: float
    torso_length: float
    upper_arm_length: float
    def __eq__(self, other: object) -> bool:
        ...
    def __init__(self, mass: float = 5.5, arm_length: float = 0.75, upper_arm_length: float = 0.26, forearm_length: float = 0.28, shoulder_width: float = 0.16, torso_length: float = 0.3, leg_length: float = 0.415) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def arm_length(self) -> float:
        """
        body centre to hand, m
        """
    @arm_length.setter
    def arm_length(self, arg0: float) -> None:
        ...
    @property
    def leap_limit(self) -> float:
        """
        m: the longest gap a ricochetal flight is planned over (default 3.0; docs/parameters.md)
        """
    @leap_limit.setter
    def leap_limit(self, arg1: float) -> None:
        ...
    @property
    def mass(self) -> float:
        """
        kg
        """
    @mass.setter
    def mass(self, arg0: float) -> None:
        ...
class WorldSettings:
    """
    Gravity (m/s^2, Z up) and the bounds of the sampled volume.
    """
    def __init__(self) -> None:
        ...
    @property
    def bounds(self) -> typing.Any:
        """
        (min, max) of the sampled volume, or None
        """
    @bounds.setter
    def bounds(self, arg1: tuple[tuple[float, float, float], tuple[float, float, float]] | None) -> None:
        ...
    @property
    def branches(self) -> bool:
        """
        compliant holds move (sag and sway); False animates every hold as rigid
        """
    @branches.setter
    def branches(self, arg0: bool) -> None:
        ...
    @property
    def gravity(self) -> tuple[float, float, float]:
        """
        m/s^2, Z up
        """
    @gravity.setter
    def gravity(self, arg0: tuple[float, float, float]) -> None:
        ...
class Scene:
    """
    Handholds, start and goal, the gibbon and the world.
    """
    __hash__: typing.ClassVar[None]  # type: ignore[assignment]
    gibbon: GibbonParams
    goal: int
    start: int
    world: WorldSettings
    @staticmethod
    def from_arrays(positions: numpy.typing.NDArray[numpy.float64], start: int, goal: int, ids: numpy.typing.NDArray[numpy.int64] | None = None, radius: float = 0.03, gibbon: GibbonParams | None = None) -> Scene:
        """
        A scene from an (n, 3) array of positions; ids default to 0..n-1.
        """
    @staticmethod
    def from_json(text: str, source: str = 'scene') -> Scene:
        """
        Parses scene JSON; `source` names it in error messages.
        """
    @staticmethod
    def load(path: str | os.PathLike[str]) -> Scene:
        """
        Loads and validates a scene file (raises SceneError).
        """
    def __eq__(self, other: object) -> bool:
        ...
    def __init__(self) -> None:
        ...
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    def _repr_png_(self):
        ...
    def add_handhold(self, position: tuple[float, float, float], id: int | None = None, radius: float = 0.03) -> int:
        """
        Adds a handhold; returns its id.
        """
    def attach_geometry(self, mesh: str | os.PathLike[str], scene_file: str | os.PathLike[str] | None = None, transform: typing.Any = None, allow_open: bool = False) -> None:
        """
        Adds a mesh reference; with scene_file, its path is written relative to that file's folder.
        """
    def handhold(self, id: int) -> Handhold:
        """
        The handhold with this id (raises InvalidArgument if none).
        """
    def load_geometry(self, scene_file: str | os.PathLike[str]) -> Geometry:
        """
        The scene's meshes loaded and merged (paths relative to scene_file's folder).
        """
    def move_handhold(self, id: int, position: tuple[float, float, float]) -> None:
        ...
    def place_handholds_on_branches(self, branches: list[Branch], surface: Geometry, min_radius: float = 0.005, max_radius: float = 0.075, spacing: float = 0.5, min_separation: float = 0.15, max_incline: float = 1.0471975511965976, seed: int = 1) -> None:
        """
        Replaces the handholds by those sampled on the branches; start is the westmost (least x), goal the eastmost; the path is cleared.
        """
    def save(self, path: str | os.PathLike[str]) -> None:
        """
        Validates, then writes atomically (the old file survives any failure).
        """
    def to_json(self) -> str:
        """
        The scene file's JSON text.
        """
    def validate(self) -> None:
        """
        Raises SceneError naming the first broken rule.
        """
    @property
    def geometry(self) -> list[GeometryReference]:
        """
        the meshes it stands in (a copy; assign a list to change it)
        """
    @geometry.setter
    def geometry(self, arg0: list[GeometryReference]) -> None:
        ...
    @property
    def handholds(self) -> list[Handhold]:
        """
        a copy; assign a list to change it
        """
    @handholds.setter
    def handholds(self, arg0: list[Handhold]) -> None:
        ...
    @property
    def ids(self) -> numpy.typing.NDArray[numpy.int64]:
        ...
    @property
    def path(self) -> list[int] | None:
        """
        planned handhold ids, or None
        """
    @path.setter
    def path(self, arg0: list[int] | None) -> None:
        ...
    @property
    def positions(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n, 3) array of handhold positions
        """
class BlockedSwing:
    """
    A pair of handholds within max_gap whose swing the geometry blocks: the body's path between them comes nearer the mesh than the body's radius.
    """
    def __repr__(self) -> str:
        ...
    def reason(self, mesh_name: str = 'the mesh') -> str:
        """
        What blocks the swing, in a sentence.
        """
    @property
    def a(self) -> int:
        """
        the smaller id
        """
    @property
    def b(self) -> int:
        ...
    @property
    def body_radius(self) -> float:
        """
        the clearance the swing needed, metres
        """
    @property
    def by_solver(self) -> bool:
        ...
    @property
    def clearance(self) -> float:
        """
        least distance from the body's centre path to the mesh, metres (0: it cuts the mesh)
        """
    @property
    def frame(self) -> int:
        """
        the animation frame where it was deepest, or -1
        """
    @property
    def on_mesh(self) -> tuple[float, float, float]:
        """
        the point of the mesh nearest it
        """
    @property
    def on_path(self) -> tuple[float, float, float]:
        """
        the body's centre where it comes nearest the mesh
        """
    @property
    def part(self) -> str:
        """
        the body part that met the mesh (solver blocks)
        """
    @property
    def solver(self) -> str:
        """
        the solver whose animated swing met the mesh (clear_plan), or "" for the graph's model path
        """
class ReachGraph:
    """
    Edges between every two handholds at most max_gap apart (default two arm lengths). Edits in place: move, add, remove.
    """
    def __init__(self, scene: Scene, max_gap: float | None = None, cost: typing.Callable[[Handhold, Handhold], float] | None = None, min_cost_per_metre: float | None = None, geometry: Geometry | None = None, body_radius: float | None = None) -> None:
        """
        cost(a, b) -> float replaces the distance cost; it is called once for each direction of every edge (and again for the edges an edit makes) and must return a finite float >= 0. A* stays exact with any cost: the graph measures the least cost per metre over its edges. min_cost_per_metre, if given, caps that bound (0: A* searches as Dijkstra does). With geometry (a Geometry), a pair whose swing would bring the body (a sphere of body_radius, default the gibbon's: half its torso) nearer the mesh than its radius is no edge; it is listed in blocked_swings.
        """
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    def add(self, id: int, position: tuple[float, float, float], radius: float = 0.03) -> None:
        ...
    def blocked(self, a: int, b: int) -> BlockedSwing | None:
        """
        What blocks the swing between a and b, or None (an edge, or out of reach).
        """
    def edges(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        (m, 2) array of id pairs, smaller id first, sorted
        """
    def has_edge(self, a: int, b: int) -> bool:
        ...
    def is_flight(self, a: int, b: int) -> bool:
        ...
    def move(self, id: int, position: tuple[float, float, float]) -> None:
        ...
    def neighbours(self, id: int) -> list[int]:
        """
        Ids of the handholds in reach, sorted.
        """
    def remove(self, id: int) -> None:
        ...
    @property
    def blocked_count(self) -> int:
        ...
    @property
    def blocked_swings(self) -> list[BlockedSwing]:
        """
        the pairs within max_gap that the geometry blocks, sorted by (a, b)
        """
    @property
    def edge_count(self) -> int:
        ...
    @property
    def flight_edge_count(self) -> int:
        ...
    @property
    def handhold_count(self) -> int:
        ...
    @property
    def handholds(self) -> list[Handhold]:
        ...
    @property
    def has_flights(self) -> bool:
        ...
    @property
    def has_geometry(self) -> bool:
        """
        whether the swings are tested against a mesh
        """
    @property
    def ids(self) -> numpy.typing.NDArray[numpy.int64]:
        ...
    @property
    def leap_limit(self) -> float:
        ...
    @property
    def max_gap(self) -> float:
        ...
    @property
    def min_cost_per_metre(self) -> float:
        """
        the least cost per metre over the edges (1 for the distance cost), the bound A*'s heuristic uses
        """
    @property
    def positions(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class Path:
    """
    Handholds from start to goal.
    """
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def flight_count(self) -> int:
        """
        swings that fly
        """
    @property
    def gaits(self) -> list[str]:
        """
        each swing's gait: 'continuous' or 'ricochetal'
        """
    @property
    def handholds(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        ids, start first
        """
    @property
    def length(self) -> float:
        """
        total cost; metres with the distance cost
        """
    @property
    def positions(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (k, 3) array
        """
    @property
    def swing_count(self) -> int:
        ...
class NoPath:
    """
    Why no path exists.
    """
    def __repr__(self) -> str:
        ...
    @property
    def blocked_swings(self) -> int:
        """
        swings out of the reachable set that the geometry blocks (0: not what stops the path)
        """
    @property
    def closest_reachable(self) -> int:
        ...
    @property
    def gap(self) -> float:
        ...
    @property
    def goal(self) -> int:
        ...
    @property
    def leap(self) -> float:
        """
        m: the shortest gap between the reachable set and the goal's side
        """
    @property
    def leap_from(self) -> int:
        ...
    @property
    def leap_limit(self) -> float:
        """
        m; 0: planned without flights
        """
    @property
    def leap_to(self) -> int:
        ...
    @property
    def max_gap(self) -> float:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def nearest_blocked(self) -> BlockedSwing | None:
        """
        of those, the BlockedSwing whose far end lies nearest the goal, or None
        """
    @property
    def reachable_count(self) -> int:
        ...
    @property
    def start(self) -> int:
        ...
class PlanResult:
    """
    A plan that did not raise: the Path, or None and the NoPath diagnostics.
    """
    @property
    def expanded(self) -> int:
        """
        handholds the search settled
        """
    @property
    def no_path(self) -> NoPath:
        """
        diagnostics when path is None
        """
    @property
    def ok(self) -> bool:
        ...
    @property
    def path(self) -> Path | None:
        """
        the Path, or None
        """
class RegenerateResult:
    """
    What sample_until_path found: the scene, its plan, the seed that gave it and the attempts.
    """
    @property
    def attempts(self) -> int:
        ...
    @property
    def ok(self) -> bool:
        ...
    @property
    def result(self) -> PlanResult:
        ...
    @property
    def scene(self) -> Scene:
        ...
    @property
    def seed(self) -> int:
        """
        the seed that gave the scene
        """
class Replanner:
    """
    Exact re-planning while one handhold is dragged: call plan(graph) once, then replan(graph, id) after each graph.move(id, ...).
    """
    def __init__(self, start: int, goal: int) -> None:
        ...
    def plan(self, graph: ReachGraph) -> PlanResult:
        """
        Full search; caches the distances from start and goal.
        """
    def replan(self, graph: ReachGraph, changed: int) -> PlanResult:
        """
        After an edit of `changed`; a full search when anything else changed.
        """
    @property
    def last_expanded(self) -> int:
        ...
    @property
    def last_was_fast(self) -> bool:
        ...
class Rig:
    """
    The gibbon rig built from GibbonParams (T-pose rest, Z up).
    """
    def __init__(self, gibbon: GibbonParams = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def clavicle_length(self) -> float:
        ...
    @property
    def params(self) -> GibbonParams:
        ...
    @property
    def rest_offsets(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def rest_positions(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class RigPose:
    """
    Joint positions (joints x 3) and rotations (joints x 4, x y z w).
    """
    def joint(self, name: str) -> tuple[float, float, float]:
        ...
    @property
    def body(self) -> tuple[float, float, float]:
        ...
    @property
    def contact(self) -> tuple:
        """
        (left, right): hand on a hold
        """
    @property
    def holds(self) -> tuple:
        ...
    @property
    def positions(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def rotations(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class ContactPose:
    """
    Where the body hangs when both hands hold: the apex of the isosceles triangle of the two arms.
    """
    @property
    def angle(self) -> float:
        ...
    @property
    def axis(self) -> tuple[float, float, float]:
        ...
    @property
    def body(self) -> tuple[float, float, float]:
        ...
    @property
    def vertical(self) -> bool:
        ...
class Swing:
    """
    One swing of the plan: from one hold to the next, the leading (free) hand and its blend weight.
    """
    @property
    def from_hold(self) -> int:
        ...
    @property
    def gait(self) -> str:
        ...
    @property
    def index(self) -> int:
        ...
    @property
    def leading(self) -> str:
        ...
    @property
    def to_hold(self) -> int:
        ...
    @property
    def weight(self) -> float:
        """
        0 key-based, 1 physics
        """
    @weight.setter
    def weight(self, arg0: float) -> None:
        ...
class SwingDiagnostics:
    """
    How a swing went: reached or not, retries, constraint error, energy, and a message when it failed.
    """
    @property
    def energy_end(self) -> float:
        ...
    @property
    def energy_start(self) -> float:
        ...
    @property
    def flight_time(self) -> float:
        """
        s in the air
        """
    @property
    def gait(self) -> str:
        """
        the gait the swing was animated with: 'continuous' or 'ricochetal' (a ricochetal swing no tangent flight joins, within two reaches, swings continuously; see note)
        """
    @property
    def half_swings(self) -> int:
        """
        half swings round the hold before the release (a wind-up from low energy) or, after a catch at flight speed, before the grasp (a swing-through); 0: straight there
        """
    @property
    def hold_damping_loss(self) -> float:
        """
        J: what the locked hold's damping took over the swing
        """
    @property
    def hold_energy_end(self) -> float:
        """
        J: the locked hold's spring and kinetic energy at the swing's end (0 on a rigid hold)
        """
    @property
    def hold_energy_start(self) -> float:
        """
        J: the locked hold's spring and kinetic energy at the swing's start (0 on a rigid hold)
        """
    @property
    def loop_arounds(self) -> int:
        ...
    @property
    def max_constraint_error(self) -> float:
        """
        metres
        """
    @property
    def message(self) -> str:
        ...
    @property
    def note(self) -> str:
        """
        why the swing took another gait than its own (the swing, the reason, the gait used); empty otherwise
        """
    @property
    def reached(self) -> bool:
        ...
    @property
    def release_phase(self) -> float:
        """
        radians ahead of straight below the locked hold at the release (ricochetal)
        """
    @property
    def release_time(self) -> float:
        """
        s into the swing the locked hand let go (ricochetal); -1: none
        """
    @property
    def retries(self) -> int:
        ...
class SwingRecord:
    """
    A swing as animated: the swing, the solver that made it, its start time, duration and diagnostics.
    """
    def __repr__(self) -> str:
        ...
    @property
    def diagnostics(self) -> SwingDiagnostics:
        ...
    @property
    def duration(self) -> float:
        """
        seconds
        """
    @property
    def solver(self) -> str:
        ...
    @property
    def start_time(self) -> float:
        """
        seconds
        """
    @property
    def swing(self) -> Swing:
        ...
class ContactEvent:
    """
    A grasp or a release of one hand on one hold, with its time and first frame.
    """
    def __repr__(self) -> str:
        ...
    @property
    def frame(self) -> int:
        ...
    @property
    def hand(self) -> str:
        ...
    @property
    def hold(self) -> int:
        ...
    @property
    def kind(self) -> str:
        ...
    @property
    def swing(self) -> int:
        ...
    @property
    def time(self) -> float:
        ...
class SwingSolver:
    """
    The interface both solvers implement.
    """
    @property
    def name(self) -> str:
        ...
class KeyframeSettings:
    """
    Settings of the key-based solver: the lateral corrective (1 the full sideways shift) and each arm's mass fraction.
    """
    def __init__(self, lateral_corrective: float = 1.0, arm_mass_fraction: float = 0.08) -> None:
        ...
    @property
    def arm_mass_fraction(self) -> float:
        """
        of the total mass, per arm
        """
    @arm_mass_fraction.setter
    def arm_mass_fraction(self, arg0: float) -> None:
        ...
    @property
    def lateral_corrective(self) -> float:
        """
        0 none, 1 the full sideways shift against the free arm
        """
    @lateral_corrective.setter
    def lateral_corrective(self, arg0: float) -> None:
        ...
class KeyframeSolver(SwingSolver):
    """
    Key-based brachiation: contact poses, pendulum timing, IK.
    """
    def __init__(self, settings: KeyframeSettings = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def settings(self) -> KeyframeSettings:
        ...
class PhysicsSettings:
    """
    Character settings of the physics solver.
    """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        Raises InvalidArgument naming a setting that is NaN or outside its range (PhysicsSolver does it too).
        """
    @property
    def arm_extension_time(self) -> float:
        """
        s: the new locked arm straightens to one reach after a grasp
        """
    @arm_extension_time.setter
    def arm_extension_time(self, arg0: float) -> None:
        ...
    @property
    def arrival_speed(self) -> float:
        """
        m/s the controller aims to have left at the contact pose
        """
    @arrival_speed.setter
    def arrival_speed(self, arg0: float) -> None:
        ...
    @property
    def bias(self) -> float:
        """
        velocity bias towards the target, in g
        """
    @bias.setter
    def bias(self, arg0: float) -> None:
        ...
    @property
    def body_spring(self) -> float:
        """
        1/s^2 per kg, critically damped: holds the body at its contact pose once within near_radius
        """
    @body_spring.setter
    def body_spring(self, arg0: float) -> None:
        ...
    @property
    def capture_radius(self) -> float:
        """
        m: a grasp when the free hand is this close to the hold (and slower than 0.5 m/s)
        """
    @capture_radius.setter
    def capture_radius(self, arg0: float) -> None:
        ...
    @property
    def controls(self) -> bool:
        """
        False: a passive double pendulum
        """
    @controls.setter
    def controls(self, arg0: bool) -> None:
        ...
    @property
    def grasp_time(self) -> float:
        """
        s the body may wait at the contact pose for the hand
        """
    @grasp_time.setter
    def grasp_time(self, arg0: float) -> None:
        ...
    @property
    def guidance(self) -> float:
        """
        1/s^2, critically damped pull towards the key-based path (0: the paper's controller alone); doubled per retry
        """
    @guidance.setter
    def guidance(self, arg0: float) -> None:
        ...
    @property
    def hand_damping(self) -> float:
        """
        1/s: free hand relative to the body
        """
    @hand_damping.setter
    def hand_damping(self, arg0: float) -> None:
        ...
    @property
    def hand_mass_fraction(self) -> float:
        """
        of the total mass in each hand sphere (the arm's inertia)
        """
    @hand_mass_fraction.setter
    def hand_mass_fraction(self, arg0: float) -> None:
        ...
    @property
    def hand_spring(self) -> float:
        """
        1/s^2: its square root is the free hand's servo gain towards the hold (speed capped at 4 m/s)
        """
    @hand_spring.setter
    def hand_spring(self, arg0: float) -> None:
        ...
    @property
    def lateral_damping(self) -> float:
        """
        1/s: the velocity's part across the target direction
        """
    @lateral_damping.setter
    def lateral_damping(self, arg0: float) -> None:
        ...
    @property
    def max_retries(self) -> int:
        """
        backswings and new tries after a missed grasp
        """
    @max_retries.setter
    def max_retries(self, arg0: int) -> None:
        ...
    @property
    def near_radius(self) -> float:
        """
        m
        """
    @near_radius.setter
    def near_radius(self, arg0: float) -> None:
        ...
    @property
    def retry_energy(self) -> float:
        """
        extra energy per retry, as metres of height
        """
    @retry_energy.setter
    def retry_energy(self, arg0: float) -> None:
        ...
    @property
    def tempo(self) -> float:
        """
        how much faster than the key-based swing the guidance's path runs
        """
    @tempo.setter
    def tempo(self, arg0: float) -> None:
        ...
    @property
    def time_step(self) -> float:
        """
        s; fixed, so results do not depend on the frame rate
        """
    @time_step.setter
    def time_step(self, arg0: float) -> None:
        ...
class PhysicsSolver(SwingSolver):
    """
    Physics-based brachiation: a RATTLE-integrated double pendulum with springs.
    """
    def __init__(self, settings: typing.Any = None) -> None:
        """
        PhysicsSettings or a preset name
        """
    def __repr__(self) -> str:
        ...
    @property
    def settings(self) -> PhysicsSettings:
        ...
class BlendSolver(SwingSolver):
    """
    Per-swing blend of KeyframeSolver (weight 0) and PhysicsSolver (weight 1).
    """
    def __init__(self, keyframe: KeyframeSolver = ..., physics: PhysicsSolver = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
class PendulumRun:
    """
    A passive pendulum run: time, angle and energy per step, and the measured period.
    """
    @property
    def angle(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def energy(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def period(self) -> float:
        ...
    @property
    def time(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class SwingQuality:
    """
    Motion-quality measures of one swing (or of the whole animation): speeds in m/s, per-frame measures scaled to 1/120 s, errors in metres; `broken` names each limit broken.
    """
    @property
    def bone_length_error(self) -> float:
        ...
    @property
    def boundary_velocity_jump(self) -> float:
        ...
    @property
    def broken(self) -> list[str]:
        ...
    @property
    def duration(self) -> float:
        ...
    @property
    def early_release(self) -> float:
        """
        seconds before the catch the locked hand let go (a handover beyond the span both arms hold)
        """
    @property
    def gap(self) -> float:
        ...
    @property
    def grasp_speed(self) -> float:
        ...
    @property
    def hover_time(self) -> float:
        ...
    @property
    def limb_detachment(self) -> float:
        ...
    @property
    def locked_hand_error(self) -> float:
        ...
    @property
    def loop_arounds(self) -> int:
        ...
    @property
    def max_hand_foot_speed(self) -> float:
        ...
    @property
    def max_head_hips_speed(self) -> float:
        ...
    @property
    def max_joint_step(self) -> float:
        """
        metres per 1/120 s
        """
    @property
    def max_other_speed(self) -> float:
        ...
    @property
    def max_step_frame(self) -> int:
        """
        the frame of the largest joint step (Animation frame index: at time frame / fps)
        """
    @property
    def max_step_joint(self) -> str:
        """
        the joint of the largest step
        """
    @property
    def max_torso_turn(self) -> float:
        """
        degrees per 1/120 s
        """
    @property
    def max_turn_frame(self) -> int:
        """
        the frame of the largest torso turn (Animation frame index)
        """
    @property
    def min_duration(self) -> float:
        ...
    @property
    def non_finite_frames(self) -> int:
        ...
    @property
    def ok(self) -> bool:
        ...
    @property
    def start_time(self) -> float:
        ...
    @property
    def swing(self) -> int:
        ...
class MotionQuality:
    """
    The motion-quality report: per swing and for the whole animation.
    """
    def __repr__(self) -> str:
        ...
    def summary(self) -> str:
        ...
    @property
    def fps(self) -> float:
        ...
    @property
    def ok(self) -> bool:
        ...
    @property
    def swings(self) -> list[SwingQuality]:
        ...
    @property
    def total(self) -> SwingQuality:
        ...
class Animation:
    """
    Frames at a fixed rate, contact events and per-swing records.
    """
    @staticmethod
    def _repr_png_(animation) -> bytes | None:
        ...
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    def frame(self, index: int) -> RigPose:
        ...
    def mesh_clearance(self, geometry: Geometry, body_radius: float | None = None, hold_zone: float = 0.18) -> MeshClearanceReport:
        """
        The least distance from the body to the mesh, per swing and in all, with the frame and the frames inside: the body sphere (the reach graph's: the body centre, body_radius, default the gibbon's), the rig's trunk, neck, head and legs (capsules of the body mesh's thickness) and, apart, the arms; the hands and hold_zone m of forearm beside each hand (at a 0.75 m reach) are left out, since they close round branches.
        """
    @typing.overload
    def quality(self) -> MotionQuality:
        """
        The motion-quality report: speeds, torso turn and joint steps per frame, bone lengths, hands on holds, velocity jumps and hand speed at grasps, loop-arounds, swing durations, each against its limit.
        """
    @typing.overload
    def quality(self, scene: Scene) -> MotionQuality:
        """
        The motion-quality report with the scene's compliant holds moving: each hand in contact measured against its hold's track at that frame (hold_tracks), not the hold's rest place.
        """
    def sample(self, time: float) -> RigPose:
        """
        The pose at any time (interpolated between frames).
        """
    @property
    def complete(self) -> bool:
        """
        every swing reached its hold
        """
    @property
    def end_time(self) -> float:
        ...
    @property
    def events(self) -> list[ContactEvent]:
        ...
    @property
    def fps(self) -> float:
        ...
    @property
    def frame_count(self) -> int:
        ...
    @property
    def positions(self) -> numpy.ndarray:
        """
        frames x joints x 3, metres, Z up; a read-only view (no copy)
        """
    @property
    def rig(self) -> Rig:
        ...
    @property
    def swings(self) -> list[SwingRecord]:
        ...
    @property
    def times(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class BodyMesh:
    """
    The gibbon's one closed, skinned body mesh in the rig's rest (bind) pose: body frame, metres, Z up, facing +Y. Arrays are read-only views of the mesh (no copy).
    """
    def __repr__(self) -> str:
        ...
    def rest_pose(self) -> RigPose:
        """
        The bind pose (T-pose at the origin, every rotation identity): skin(rest_pose()) gives the vertices back.
        """
    def skin(self, pose: RigPose) -> numpy.typing.NDArray[numpy.float64]:
        """
        World positions (N x 3) of the vertices skinned to `pose` (linear blend skinning, as a glTF viewer does): any pose of the rig, e.g. animation.frame(i) or animation.sample(t).
        """
    def skin_with_normals(self, pose: RigPose) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        (positions, normals), each N x 3, of the mesh skinned to `pose` (normals unit).
        """
    @property
    def body_radius(self) -> float:
        """
        the farthest any vertex lies from the rest skeleton's bones, metres
        """
    @property
    def joints(self) -> numpy.typing.NDArray[numpy.uint16]:
        """
        N x 4 uint16 joint indices (into JOINT_NAMES), heaviest first; unused slots 0 with weight 0
        """
    @property
    def normals(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        N x 3 float64, unit, outwards
        """
    @property
    def rig(self) -> Rig:
        """
        the rig the mesh was built for
        """
    @property
    def triangle_count(self) -> int:
        ...
    @property
    def triangles(self) -> numpy.typing.NDArray[numpy.uint32]:
        """
        M x 3 uint32 vertex indices, counter-clockwise seen from outside
        """
    @property
    def vertex_count(self) -> int:
        ...
    @property
    def vertices(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        N x 3 float64, rest pose, metres
        """
    @property
    def weights(self) -> numpy.typing.NDArray[numpy.float32]:
        """
        N x 4 float32 skin weights, each row summing to 1
        """
class SweepClearance:
    """
    The clearance of a swept body's path against a mesh.
    """
    def __repr__(self) -> str:
        ...
    @property
    def clear(self) -> bool:
        """
        min_distance >= radius (and > 0)
        """
    @property
    def min_distance(self) -> float:
        """
        least distance from the path to the mesh, m
        """
    @property
    def on_mesh(self) -> tuple[float, float, float]:
        """
        the point of the mesh nearest the path
        """
    @property
    def on_path(self) -> tuple[float, float, float]:
        """
        the point of the path nearest the mesh
        """
    @property
    def segment(self) -> int:
        """
        index i of the segment points[i] -> points[i+1] where it is least
        """
class Geometry:
    """
    A triangle mesh (metres, Z up) with clearance queries on an AABB tree. Immutable; vertices and triangles are read-only views of the mesh (no copy).
    """
    @staticmethod
    def from_arrays(vertices: typing.Any, triangles: typing.Any, repair: bool = True, allow_open: bool = False, source: str = 'mesh') -> Geometry:
        """
        A mesh from an (n, 3) array of vertices and an (m, 3) array of indices, checked as load() checks a file.
        """
    @staticmethod
    def load(path: str | os.PathLike[str], transform: typing.Any = None, repair: bool = True, allow_open: bool = False) -> Geometry:
        """
        Reads .obj, .ply, .off, .stl, .gltf or .glb, applies a 4x4 transform (row by row), checks and repairs it (each repair listed in warnings; with repair=False each is refused). Raises IoError or InvalidArgument naming the file and the problem.
        """
    @staticmethod
    def merge(parts: list[Geometry]) -> Geometry:
        """
        The meshes side by side in one.
        """
    def __init__(self) -> None:
        """
        An empty mesh: every distance is infinite.
        """
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    def closest_point(self, point: tuple[float, float, float]) -> tuple[float, float, float]:
        ...
    def closest_points(self, points: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        closest_point() of each row of an (n, 3) array, on all cores.
        """
    def closest_triangle(self, point: tuple[float, float, float]) -> int:
        ...
    def distance(self, point: tuple[float, float, float]) -> float:
        """
        Distance to the surface (unsigned), m.
        """
    def distances(self, points: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        distance() of each row of an (n, 3) array, on all cores.
        """
    def inside(self, point: tuple[float, float, float]) -> bool:
        """
        Whether the point lies inside the closed mesh (winding number along three rays; overlapping closed parts are one inside). False for an open or empty mesh.
        """
    def polyline_clear(self, points: typing.Any, radius: float) -> bool:
        """
        segment_clear() of every segment of the polyline (an (n, 3) array), the same answer; parts far from the mesh are cleared by one query each.
        """
    def save_obj(self, path: str | os.PathLike[str]) -> None:
        """
        Writes Wavefront OBJ atomically (loads back bit for bit).
        """
    def segment_clear(self, a: tuple[float, float, float], b: tuple[float, float, float], radius: float) -> bool:
        """
        True when a sphere of radius moved from a to b keeps clear of the surface.
        """
    def segment_distance(self, a: tuple[float, float, float], b: tuple[float, float, float], below: float = ...) -> float:
        """
        Least distance from the segment a-b to the surface (0 if it passes through); inf when not below `below`.
        """
    def segment_distances(self, starts: typing.Any, ends: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        segment_distance() of each pair of rows.
        """
    def signed_distance(self, point: tuple[float, float, float]) -> float:
        """
        distance(), negative inside the mesh, m.
        """
    def signed_distances(self, points: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        signed_distance() of each row of an (n, 3) array, on all cores.
        """
    def sweep_clearance(self, points: typing.Any, radius: float) -> SweepClearance:
        """
        The clearance of a body of radius swept along the polyline (an (n, 3) array).
        """
    @property
    def area(self) -> float:
        """
        m^2
        """
    @property
    def bounds(self) -> tuple:
        """
        (min, max) corners
        """
    @property
    def closed(self) -> bool:
        """
        no boundary edge
        """
    @property
    def source(self) -> str:
        ...
    @property
    def triangle_count(self) -> int:
        ...
    @property
    def triangles(self) -> numpy.typing.NDArray[numpy.uint32]:
        """
        (m, 3) uint32 vertex indices, read-only
        """
    @property
    def vertex_count(self) -> int:
        ...
    @property
    def vertices(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n, 3) float64, read-only
        """
    @property
    def warnings(self) -> list[str]:
        """
        one line per repair made while loading
        """
class Branch:
    """
    A branch's centre line (base to tip) with its radius at each point.
    """
    def __init__(self, id: int, tree: int, points: typing.Any, radii: typing.Any) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def id(self) -> int:
        ...
    @property
    def length(self) -> float:
        """
        m of centre line
        """
    @property
    def points(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n, 3) centre line, m
        """
    @property
    def radii(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n,) radius at each point, m
        """
    @property
    def tree(self) -> int:
        """
        the tree, or connected part of the mesh, it belongs to
        """
class Forest:
    """
    A generated forest: its mesh and the branches it was built from.
    """
    def __repr__(self) -> str:
        ...
    @property
    def branches(self) -> list[Branch]:
        ...
    @property
    def mesh(self) -> Geometry:
        ...
class MeshClearance:
    """
    One swing's (or the whole clip's) clearance of the mesh: the body sphere's least distance, the rig's and the arms' least gap (negative inside), their frames, the frames inside.
    """
    def __repr__(self) -> str:
        ...
    @property
    def arm_frame(self) -> int:
        ...
    @property
    def arm_gap(self) -> float:
        """
        m, the arms away from the hands (not in ok)
        """
    @property
    def arm_part(self) -> str:
        ...
    @property
    def arm_penetrations(self) -> int:
        ...
    @property
    def body_distance(self) -> float:
        """
        m from the body centre to the mesh, least
        """
    @property
    def body_frame(self) -> int:
        ...
    @property
    def body_penetrations(self) -> int:
        """
        frames whose body centre is nearer the mesh than the body radius
        """
    @property
    def end_frame(self) -> int:
        """
        one past the last frame measured
        """
    @property
    def first_frame(self) -> int:
        ...
    @property
    def ok(self) -> bool:
        """
        the body sphere and the rig keep outside the mesh
        """
    @property
    def rig_frame(self) -> int:
        ...
    @property
    def rig_gap(self) -> float:
        """
        m between the trunk, neck, head or legs and the mesh, least
        """
    @property
    def rig_part(self) -> str:
        ...
    @property
    def rig_penetrations(self) -> int:
        """
        frames where a part meets the mesh
        """
    @property
    def swing(self) -> int:
        """
        index; for the whole clip the number of swings
        """
class MeshClearanceReport:
    """
    An animation's clearance of the mesh, per swing and in all.
    """
    def __repr__(self) -> str:
        ...
    def summary(self) -> str:
        ...
    @property
    def body_radius(self) -> float:
        """
        m, the body sphere's
        """
    @property
    def hold_zone(self) -> float:
        """
        m of forearm beside each hand left out
        """
    @property
    def ok(self) -> bool:
        ...
    @property
    def swings(self) -> list[MeshClearance]:
        ...
    @property
    def total(self) -> MeshClearance:
        ...
class GeometryReference:
    """
    A mesh a scene stands in: its path and transform.
    """
    __hash__: typing.ClassVar[None]  # type: ignore[assignment]
    allow_open: bool
    def __eq__(self, other: object) -> bool:
        ...
    def __init__(self, path: str, transform: typing.Any = None, allow_open: bool = False) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def path(self) -> str:
        """
        relative to the scene file's folder, or absolute
        """
    @path.setter
    def path(self, arg0: str) -> None:
        ...
    @property
    def transform(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        4x4, row by row
        """
    @transform.setter
    def transform(self, arg1: typing.Any) -> None:
        ...
class ClearPlanResult:
    """
    A plan whose swings, as the solver animates them, keep the body outside the mesh (clear_plan): the path, its animation and clearance, and the swings blocked.
    """
    def __repr__(self) -> str:
        ...
    def summary(self) -> str:
        ...
    @property
    def animation(self) -> Animation:
        """
        the path animated by the solver (empty without a path)
        """
    @property
    def arms(self) -> bool:
        """
        whether the arms (but the hands and the forearm beside them) counted
        """
    @property
    def blocked(self) -> list[BlockedSwing]:
        """
        the BlockedSwings the solver's animation met the mesh in, in the order found
        """
    @property
    def clear(self) -> bool:
        ...
    @property
    def clearance(self) -> MeshClearanceReport:
        """
        the MeshClearanceReport of that animation
        """
    @property
    def no_path(self) -> NoPath:
        """
        NoPath diagnostics when path is None
        """
    @property
    def ok(self) -> bool:
        """
        a path whose animation keeps clear
        """
    @property
    def path(self) -> Path | None:
        """
        the Path, or None
        """
    @property
    def result(self) -> PlanResult:
        """
        the last PlanResult: the path, or why there is none
        """
    @property
    def rounds(self) -> int:
        """
        plans made
        """
class Compliance:
    """
    A compliant hold: a damped spring-mass about its rest position, moving along gravity (docs/compliance.md). Raises InvalidArgument for a field outside the scene's limits: stiffness 10 to 1e9 N/m, damping_ratio 0 to 10, mass 0.001 to 1000 kg.
    """
    __hash__: typing.ClassVar[None]  # type: ignore[assignment]
    def __eq__(self, other: object) -> bool:
        ...
    def __init__(self, stiffness: float, damping_ratio: float = 0.1, mass: float = 0.5) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def free_sway(self, x: float, v: float, t: numpy.typing.NDArray[numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        """
        Displacement (m along gravity) of the unloaded hold released at x (m) and v (m/s), t seconds later.
        """
    def static_sag(self, load_mass: float, gravity: float = 9.81) -> float:
        """
        m g / k, metres
        """
    @property
    def damped_period(self) -> float:
        """
        s between upward zero crossings of the free sway
        """
    @property
    def damping_ratio(self) -> float:
        """
        of critical, in [0, 10]
        """
    @damping_ratio.setter
    def damping_ratio(self, arg1: float) -> None:
        ...
    @property
    def mass(self) -> float:
        """
        kg, in [0.001, 1000]: the branch's effective mass moving with the hold
        """
    @mass.setter
    def mass(self, arg1: float) -> None:
        ...
    @property
    def natural_frequency(self) -> float:
        """
        sqrt(k / m), rad/s
        """
    @property
    def stiffness(self) -> float:
        """
        N/m, in [10, 1e9]; a hanging mass m sags the hold m g / k
        """
    @stiffness.setter
    def stiffness(self, arg1: float) -> None:
        ...
class WoodParams:
    """
    Green wood for branch_compliance (docs/compliance.md for each source).
    """
    __hash__: typing.ClassVar[None]  # type: ignore[assignment]
    damping_ratio: float
    def __eq__(self, other: object) -> bool:
        ...
    def __init__(self, youngs_modulus: float = 8000000000.0, density: float = 900.0, damping_ratio: float = 0.1) -> None:
        ...
    @property
    def density(self) -> float:
        """
        kg/m^3
        """
    @density.setter
    def density(self, arg0: float) -> None:
        ...
    @property
    def youngs_modulus(self) -> float:
        """
        Pa
        """
    @youngs_modulus.setter
    def youngs_modulus(self, arg0: float) -> None:
        ...
class BranchBend:
    """
    How a mesh bends near the scene's compliant holds (branch_bend): per moving vertex, up to 3 holds and the share of each one's displacement it moves by.
    """
    def __len__(self) -> int:
        ...
    @property
    def holds(self) -> list[int]:
        """
        the hold ids, in the order joints index them
        """
    @property
    def joints(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        (n, 3) indices into holds
        """
    @property
    def vertices(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        (n,) indices of the mesh vertices that move
        """
    @property
    def weights(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n, 3) each hold's share of its displacement (0 in unused slots)
        """
class FlightArc:
    """
    A tangent flight (Bertram et al. 1999): release on one swing circle, an exact parabola, the catch on the next hold's circle moving along it.
    """
    def __repr__(self) -> str:
        ...
    def position(self, t: float) -> tuple[float, float, float]:
        ...
    def velocity(self, t: float) -> tuple[float, float, float]:
        ...
    @property
    def catch_phase(self) -> float:
        """
        radians from straight below the second (negative: behind)
        """
    @property
    def catch_point(self) -> tuple[float, float, float]:
        ...
    @property
    def catch_velocity(self) -> tuple[float, float, float]:
        ...
    @property
    def duration(self) -> float:
        """
        s in the air
        """
    @property
    def release(self) -> tuple[float, float, float]:
        ...
    @property
    def release_phase(self) -> float:
        """
        radians ahead of straight below the first hold
        """
    @property
    def release_velocity(self) -> tuple[float, float, float]:
        ...
    @property
    def speed(self) -> float:
        """
        release speed, m/s
        """
class FlightStats:
    """
    How an animation spends its time: in the air, and its speed.
    """
    @property
    def distance(self) -> float:
        """
        m along the holds
        """
    @property
    def duration(self) -> float:
        """
        s, the swings without the settle
        """
    @property
    def flight_fraction(self) -> float:
        ...
    @property
    def flight_time(self) -> float:
        """
        s
        """
    @property
    def flights(self) -> int:
        ...
    @property
    def speed(self) -> float:
        """
        m/s
        """
    @property
    def swings(self) -> int:
        ...
class PlanSettings:
    """
    The plan settings saved with a scene file (read-only).
    """
    def swing_gaits(self, path: Path) -> list[str]:
        """
        Each swing's gait: the artist's where set, else the planner's (path.gaits).
        """
    @property
    def default_weight(self) -> float:
        ...
    @property
    def fps(self) -> float:
        ...
    @property
    def gait(self) -> str:
        """
        the planner's gait: continuous, ricochetal or auto
        """
    @property
    def gaits(self) -> list[str]:
        """
        per swing as the artist set it; auto: the planner's choice
        """
    @property
    def solver(self) -> str:
        """
        keyframe, physics or blend
        """
    @property
    def weights(self) -> list[float]:
        """
        per swing: 0 key-based, 1 physics
        """
class SceneDocument:
    """
    A scene file whole: the scene and the plan saved with it.
    """
    @property
    def plan(self) -> PlanSettings:
        ...
    @property
    def scene(self) -> Scene:
        ...
def animate(scene: Scene, path: list[int], solver: SwingSolver | None = None, fps: float = 60.0, first_leading: str = 'left', weights: list[float] = [], default_weight: float = 0.0, settle: float = 1.5) -> Animation:
    """
    Animates a path (handhold ids) with a solver (default KeyframeSolver).
    """
def animate_gaits(scene: Scene, path: list[int], solver: SwingSolver | None = None, fps: float = 60.0, first_leading: str = 'left', weights: list[float] = [], default_weight: float = 0.0, settle: float = 1.5, gaits: list[str] = [], default_gait: str = 'continuous') -> Animation:
    """
    Animates with a gait per swing (missing entries take default_gait; auto flies beyond two reaches).
    """
def bent_vertices(mesh: Geometry, bend: BranchBend, scene: Scene, animation: Animation, frame: int) -> numpy.typing.NDArray[numpy.float64]:
    """
    The mesh's vertices (n, 3) at a frame of the animation, bent by the holds' tracks.
    """
def body_mesh(rig: typing.Any = None, resolution: float = 0.006) -> BodyMesh:
    """
    The gibbon's skinned body mesh for a Rig (e.g. animation.rig), GibbonParams or the default gibbon: the same mesh the view draws and glTF export writes. resolution is the meshing grid spacing in metres for a 0.75 m reach.
    """
def branch_bend(mesh: Geometry, scene: Scene, branches: list[Branch] = [], wood: WoodParams = ...) -> BranchBend:
    """
    How the mesh bends near the scene's compliant holds: along the holds' branches (by id) when given, else along each hold's direction (docs/compliance.md).
    """
def branch_compliance(branch: Branch, hold: tuple[float, float, float], wood: WoodParams = ...) -> Compliance:
    """
    The beam along a Branch's centre line (tapered), clamped at its base, loaded at the hold.
    """
def cantilever_compliance(radius: float, length: float, wood: WoodParams = ...) -> Compliance:
    """
    A uniform round cantilever of `radius` clamped `length` from the hold: k = 3 E I / L^3.
    """
def clear_plan(scene: Scene, geometry: Geometry, solver: SwingSolver | None = None, graph: ReachGraph | None = None, fps: float = 60.0, first_leading: str = 'left', weights: list[float] = [], default_weight: float = 0.0, settle: float = 1.5, algorithm: str = 'astar', arms: bool = True, max_rounds: int = 64, body_radius: float | None = None, hold_zone: float = 0.18) -> ClearPlanResult:
    """
    Plans from scene.start to scene.goal, animates the path with the solver (default KeyframeSolver), measures its clearance of the mesh, blocks each swing whose body meets the mesh and plans again, until the path is clear or none remains. graph (a ReachGraph of the scene) keeps the blocks; without it the obstacle-aware graph of the scene and geometry is built. arms=False leaves the arms out of the body.
    """
def contact_pose(a: tuple[float, float, float], b: tuple[float, float, float], reach: float, down: tuple[float, float, float] = (0.0, 0.0, -1.0), hint: tuple[float, float, float] = (1.0, 0.0, 0.0)) -> ContactPose:
    """
    Body position with both arms one reach long and the span a-b as base (the paper's figure 2).
    """
def derive_compliance(scene: Scene, branches: list[Branch] = [], wood: WoodParams = ..., point_length: float | None = None) -> int:
    """
    Makes holds compliant in place: those on a known branch from it, the others from their radius and point_length (m to the trunk), or rigid without it. Returns how many.
    """
@typing.overload
def export_bvh(animation: Animation, path: str | os.PathLike[str]) -> None:
    """
    BVH: Y up, centimetres, ZXY rotations.
    """
@typing.overload
def export_bvh(animation: Animation, scene: Scene, path: str | os.PathLike[str]) -> None:
    """
    BVH with an extra ROOT per compliant hold of the scene (position channels).
    """
@typing.overload
def export_csv(animation: Animation, path: str | os.PathLike[str]) -> None:
    """
    Joint world positions per frame (Z up, metres).
    """
@typing.overload
def export_csv(animation: Animation, scene: Scene, path: str | os.PathLike[str]) -> None:
    """
    CSV with hold_<id>.x/.y/.z columns for each compliant hold of the scene.
    """
def export_gltf(animation: Animation, path: str | os.PathLike[str], scene: Scene | None = None, handholds: bool = True, path_only: bool = False, skinned: bool = True, geometry: Geometry | None = None, branches: list[Branch] = []) -> None:
    """
    glTF 2.0: .glb (binary) or .gltf (embedded buffer), Y up; handholds from `scene` if given; skinned=False gives rigid part meshes under the joints, for viewers without skinning; `geometry` (a Geometry) adds the mesh as bark, bending near the scene's compliant holds (along `branches` by id, else each hold's direction).
    """
@typing.overload
def export_json(animation: Animation, path: str | os.PathLike[str]) -> None:
    """
    Joint positions per frame (Z up, metres) with joint names and parents, contact events and per-swing diagnostics; brachiate info summarises the file.
    """
@typing.overload
def export_json(animation: Animation, scene: Scene, path: str | os.PathLike[str]) -> None:
    """
    JSON with a "holds" list (id, rest, positions) of the scene's compliant holds.
    """
def flight_cost(a: Handhold, b: Handhold, reach: float = 0.75, gravity: float = 9.81) -> float:
    """
    The flight edges' default cost, metres.
    """
def flight_graph(scene: Scene, max_gap: float | None = None, leap_limit: float | None = None) -> ReachGraph:
    """
    A ReachGraph with flight edges up to leap_limit (default scene.gibbon.leap_limit).
    """
def flight_stats(animation: Animation) -> FlightStats:
    ...
def generate_forest(trees: int = 4, seed: int = 1, spacing: float = 4.0, height_min: float = 5.0, height_max: float = 7.0, crown_radius: float = 3.0, crown_height: float = 2.5, attraction_points: int = 500, segment_length: float = 0.25, influence_radius: float = 1.5, kill_radius: float = 0.4, tip_radius: float = 0.01, sides: int = 8) -> Forest:
    """
    Trees grown by space colonisation into closed tubes; the same arguments give the same forest on every machine.
    """
def hold_energy(scene: Scene, animation: Animation) -> dict:
    """
    Every compliant hold's energy at every frame: {hold id: {'spring', 'kinetic', 'damping_loss', 'velocity'}}, arrays of one value a frame: J (k x^2 / 2; m v^2 / 2 with the branch's effective mass; what the damper has taken since frame 0) and m/s along gravity. Empty with no compliant hold.
    """
def hold_tracks(scene: Scene, animation: Animation) -> dict:
    """
    Every compliant hold's position at every frame: {hold id: (frames, 3) array}; empty with no compliant hold.
    """
def load_document(path: str | os.PathLike[str]) -> SceneDocument:
    """
    Loads a scene file with its plan settings (raises SceneError naming a bad field).
    """
def load_scene_geometry(scene: Scene, scene_file: str | os.PathLike[str]) -> Geometry:
    """
    The scene's meshes, paths taken relative to scene_file's folder, loaded and merged.
    """
def mesh_clearance(animation: Animation, geometry: Geometry, body_radius: float | None = None, hold_zone: float = 0.18) -> MeshClearanceReport:
    """
    The least distance from the body to the mesh, per swing and in all, with the frame and the frames inside: the body sphere (the reach graph's: the body centre, body_radius, default the gibbon's), the rig's trunk, neck, head and legs (capsules of the body mesh's thickness) and, apart, the arms; the hands and hold_zone m of forearm beside each hand (at a 0.75 m reach) are left out, since they close round branches.
    """
def pendulum_half_period(length: float, gravity: float, amplitude: float) -> float:
    """
    2 sqrt(L/g) K(sin(amplitude/2)), seconds.
    """
def physics_preset(name: str) -> PhysicsSettings:
    """
    "lethargic", "normal" or "vigorous".
    """
def plan_flight(from_hold: tuple[float, float, float], to_hold: tuple[float, float, float], reach: float = 0.75, gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)) -> FlightArc | None:
    """
    The flight a ricochetal swing flies between two hold positions, or None.
    """
def plan_graph(graph: ReachGraph, start: int, goal: int, algorithm: str = 'astar') -> PlanResult:
    """
    Shortest path through a reach graph; returns a PlanResult.
    """
def plan_scene(scene: Scene, algorithm: str = 'astar', max_gap: float | None = None) -> PlanResult:
    ...
def plan_scene_gait(scene: Scene, gait: str = 'auto', algorithm: str = 'astar') -> PlanResult:
    """
    Plans with a gait (continuous, ricochetal, auto).
    """
def run_pendulum(length: float, gravity: float, amplitude: float, seconds: float, time_step: float = 0.001) -> PendulumRun:
    """
    A passive rigid pendulum integrated with the physics solver's RATTLE step.
    """
def sample_handholds(branches: list[Branch], surface: Geometry, min_radius: float = 0.005, max_radius: float = 0.075, spacing: float = 0.5, min_separation: float = 0.15, max_incline: float = 1.0471975511965976, seed: int = 1, first_id: int = 0) -> list[Handhold]:
    """
    Handholds stratified along the branches a gibbon can grasp (radius 0.5-7.5 cm), each on top of its branch on the surface, with the branch's direction, radius and id.
    """
def sample_scene(box_min: tuple[float, float, float] = (0.0, 0.0, 3.0), box_max: tuple[float, float, float] = (16.0, 5.0, 6.0), cell_size: float = 0.9, empty_probability: float = 0.0, jitter: float = 1.0, seed: int = 1, handhold_radius: float = 0.03, gibbon: GibbonParams | None = None) -> Scene:
    """
    Stratified sampling: one jittered handhold per cell of the box, start at box_min and goal at box_max. The same arguments give the same scene on every machine.
    """
def sample_until_path(box_min: tuple[float, float, float] = (0.0, 0.0, 3.0), box_max: tuple[float, float, float] = (16.0, 5.0, 6.0), cell_size: float = 0.9, empty_probability: float = 0.0, jitter: float = 1.0, seed: int = 1, gibbon: GibbonParams | None = None, max_attempts: int = 10, algorithm: str = 'astar') -> RegenerateResult:
    """
    Samples with seed, seed + 1, ... until a path exists (at most max_attempts scenes).
    """
def skeleton_branches(geometry: Geometry, quality_speed_tradeoff: float = 0.1, medially_centered_speed_tradeoff: float = 0.2, max_triangles_per_part: int = 200000, min_tip_branch_length: float = 0.0) -> list[Branch]:
    """
    Branches of a closed mesh from CGAL's mean curvature flow skeleton, one connected part at a time.
    """
def tangent_flight(from_hold: tuple[float, float, float], to_hold: tuple[float, float, float], reach: float, gravity: tuple[float, float, float], release_phase: float) -> FlightArc | None:
    """
    The tangent flight released at release_phase (radians), or None.
    """
JOINT_NAMES: tuple = ('Hips', 'Spine', 'Neck', 'Head', 'LeftShoulder', 'LeftArm', 'LeftForeArm', 'LeftHand', 'RightShoulder', 'RightArm', 'RightForeArm', 'RightHand', 'LeftUpLeg', 'LeftLeg', 'LeftFoot', 'RightUpLeg', 'RightLeg', 'RightFoot')
JOINT_PARENTS: tuple = (-1, 0, 1, 2, 1, 4, 5, 6, 1, 8, 9, 10, 0, 12, 13, 0, 15, 16)
__version__: str = '0.1.0'

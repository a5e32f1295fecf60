"""USD export (UsdSkel) through PyPI's ``usd-core``: a layer a layout or previs pipeline references.

The stage is Z up and in metres (``upAxis = "Z"``, ``metersPerUnit = 1``), as the core is, with one
time code a frame (``timeCodesPerSecond = framesPerSecond = animation.fps``). Layout::

    /Shot                     Xform, the defaultPrim (kind assembly)
      Gibbon                  SkelRoot
        Skeleton              Skeleton: joints Hips, Hips/Spine, Hips/Spine/Neck, ... (JOINT_NAMES)
        Animation             SkelAnimation: every joint's local translation and rotation per frame
        Body                  Mesh: the skinned body (BodyMesh), 4 joint indices and weights a vertex
      Handholds               Points: one per handhold, width = 2 x radius, primvars handholdId, branch
      Path                    BasisCurves (linear): the handholds the animation visits, in order

As in the glTF export, the rest (bind) pose is the rig's T-pose turned half round the up axis, so
it faces -Y (the front view of a Z-up DCC such as Blender); the animated rotations take the turn
back, so every joint lands where the core has it.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from os import PathLike
from typing import Any, List, Optional, Sequence, Tuple, Union

import numpy as np

from ._core import JOINT_NAMES, JOINT_PARENTS, Animation, Error, InvalidArgument, IoError, Scene, body_mesh

USD_EXTENSIONS = ("usd", "usda", "usdc", "usdz")
INSTALL_HINT = "USD export needs the usd-core package: pip install brachiate[usd] (or pip install usd-core)"

_FUR = (0.32, 0.24, 0.16)
_WOOD = (0.30, 0.45, 0.18)
_PATH_COLOUR = (0.85, 0.55, 0.10)
_PATH_WIDTH = 0.02  # metres


class MissingDependency(Error):
    """An optional package an exporter needs is not installed; the message says what to install."""


def require_usd() -> Any:
    """Imports pxr (usd-core) or raises MissingDependency with the pip command that installs it."""
    try:
        import pxr  # noqa: F401
        from pxr import Usd  # noqa: F401
    except ImportError:
        raise MissingDependency(INSTALL_HINT) from None
    return pxr


def joint_paths() -> List[str]:
    """Skeleton joint paths from JOINT_NAMES and JOINT_PARENTS: Hips, Hips/Spine, Hips/Spine/Neck, ..."""
    paths: List[str] = []
    for name, parent in zip(JOINT_NAMES, JOINT_PARENTS):
        paths.append(name if parent < 0 else f"{paths[parent]}/{name}")
    return paths


# Quaternions are numpy arrays (..., 4) in x y z w order, as RigPose.rotations.
def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ax, ay, az, aw = np.moveaxis(a, -1, 0)
    bx, by, bz, bw = np.moveaxis(b, -1, 0)
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=-1)


def _qconj(q: np.ndarray) -> np.ndarray:
    return q * np.array([-1.0, -1.0, -1.0, 1.0])


def _qrotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    u, w = q[..., :3], q[..., 3:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


_HALF_TURN = np.array([0.0, 0.0, 1.0, 0.0])  # half a turn round Z


def _turn(v: np.ndarray) -> np.ndarray:
    """The rig's rest frame (front +Y) to the exported rest frame (front -Y)."""
    return np.asarray(v, dtype=np.float64) * np.array([-1.0, -1.0, 1.0])


def local_transforms(animation: Animation) -> Tuple[np.ndarray, np.ndarray]:
    """(translations frames x joints x 3, rotations frames x joints x 4 x y z w) of the SkelAnimation.

    A joint's world transform is [R_j H^-1 | p_j] (R_j, p_j the core's world rotation and position,
    H the half turn of the rest pose); its local transform is its parent's inverse times that."""
    n = animation.frame_count
    joints = len(JOINT_NAMES)
    world_r = np.empty((n, joints, 4))
    for f in range(n):
        world_r[f] = animation.frame(f).rotations
    world_r = _qmul(world_r, _qconj(_HALF_TURN))
    world_p = np.asarray(animation.positions, dtype=np.float64)
    parents = np.array(JOINT_PARENTS)
    has_parent = parents >= 0
    pr = world_r[:, np.where(has_parent, parents, 0)]
    pp = world_p[:, np.where(has_parent, parents, 0)]
    inv = _qconj(pr)
    local_r = np.where(has_parent[None, :, None], _qmul(inv, world_r), world_r)
    local_t = np.where(has_parent[None, :, None], _qrotate(inv, world_p - pp), world_p)
    local_r /= np.linalg.norm(local_r, axis=-1, keepdims=True)
    # Keep consecutive keys in one hemisphere, so interpolation between frames takes the short way.
    flips = np.einsum("fjc,fjc->fj", local_r[1:], local_r[:-1]) < 0
    sign: np.ndarray = np.ones((n, joints))
    sign[0] = np.where(local_r[0, :, 3] < 0, -1.0, 1.0)  # the first key with w >= 0
    sign[1:] = np.where(flips, -1.0, 1.0)
    sign = np.cumprod(sign, axis=0)
    return local_t, local_r * sign[..., None]


def _path_holds(animation: Animation) -> List[int]:
    if not animation.swings:
        return []
    holds = [int(animation.swings[0].swing.from_hold)]
    holds += [int(s.swing.to_hold) for s in animation.swings]
    return holds


def _check(animation: Animation, file: str) -> str:
    if not isinstance(animation, Animation):
        raise InvalidArgument(f"export_usd: expected a brachiate.Animation, got {type(animation).__name__}")
    if animation.frame_count == 0:
        raise InvalidArgument("export_usd: the animation has no frames")
    base = os.path.basename(file)
    ext = base.lower().rsplit(".", 1)[-1] if "." in base else ""
    if ext not in USD_EXTENSIONS:
        raise InvalidArgument(f"export_usd: {file} should end in .usda, .usdc, .usdz or .usd")
    if os.path.isdir(file):
        raise IoError(f"{file}: is a folder; name a file to write")
    return ext


def _stage_metadata(stage: Any, animation: Animation) -> None:
    from pxr import UsdGeom

    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    stage.SetTimeCodesPerSecond(animation.fps)
    stage.SetFramesPerSecond(animation.fps)
    stage.SetStartTimeCode(0)
    stage.SetEndTimeCode(animation.frame_count - 1)


def _write_animation(stage: Any, path: str, animation: Animation) -> None:
    from pxr import UsdSkel, Vt

    skel_anim = UsdSkel.Animation.Define(stage, path)
    skel_anim.CreateJointsAttr(joint_paths())
    translations, rotations = local_transforms(animation)
    t32 = translations.astype(np.float32)
    r32 = rotations.astype(np.float32)
    t_attr = skel_anim.CreateTranslationsAttr()
    r_attr = skel_anim.CreateRotationsAttr()
    for f in range(animation.frame_count):
        t_attr.Set(Vt.Vec3fArray.FromNumpy(t32[f]), f)
        r_attr.Set(Vt.QuatfArray.FromNumpy(r32[f]), f)
    skel_anim.CreateScalesAttr(Vt.Vec3hArray.FromNumpy(np.ones((len(JOINT_NAMES), 3), dtype=np.float16)))


def _write_skeleton(stage: Any, root: str, animation: Animation, anim_source: str) -> str:
    from pxr import Gf, UsdSkel, Vt

    rig = animation.rig
    rest_world = _turn(rig.rest_positions)
    rest_local = _turn(rig.rest_offsets)
    skel = UsdSkel.Skeleton.Define(stage, f"{root}/Skeleton")
    skel.CreateJointsAttr(joint_paths())
    skel.CreateJointNamesAttr(list(JOINT_NAMES))

    def translation(t: np.ndarray) -> Any:
        m = Gf.Matrix4d(1.0)
        m.SetTranslateOnly(Gf.Vec3d(*map(float, t)))
        return m

    skel.CreateBindTransformsAttr(Vt.Matrix4dArray([translation(t) for t in rest_world]))
    skel.CreateRestTransformsAttr(Vt.Matrix4dArray([translation(t) for t in rest_local]))
    binding = UsdSkel.BindingAPI.Apply(skel.GetPrim())
    binding.CreateAnimationSourceRel().SetTargets([anim_source])
    return str(skel.GetPath())


def _write_body(stage: Any, root: str, animation: Animation, skeleton: str) -> None:
    from pxr import Gf, UsdGeom, UsdSkel, Vt

    mesh = body_mesh(animation.rig)
    points = _turn(mesh.vertices)
    normals = _turn(mesh.normals)
    tri = np.asarray(mesh.triangles, dtype=np.int32)
    weights = np.asarray(mesh.weights, dtype=np.float64)
    sums = weights.sum(axis=1, keepdims=True)
    weights = np.where(sums > 0, weights / np.where(sums > 0, sums, 1.0), weights)

    body = UsdGeom.Mesh.Define(stage, f"{root}/Body")
    body.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    body.CreateOrientationAttr(UsdGeom.Tokens.rightHanded)
    body.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points.astype(np.float32)))
    body.CreateNormalsAttr(Vt.Vec3fArray.FromNumpy(normals.astype(np.float32)))
    body.SetNormalsInterpolation(UsdGeom.Tokens.vertex)
    body.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(tri), 3, dtype=np.int32)))
    body.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(tri.reshape(-1)))
    lo, hi = points.min(axis=0), points.max(axis=0)
    body.CreateExtentAttr(Vt.Vec3fArray([Gf.Vec3f(*map(float, lo)), Gf.Vec3f(*map(float, hi))]))
    body.CreateDisplayColorPrimvar(UsdGeom.Tokens.constant).Set(Vt.Vec3fArray([Gf.Vec3f(*_FUR)]))

    binding = UsdSkel.BindingAPI.Apply(body.GetPrim())
    binding.CreateSkeletonRel().SetTargets([skeleton])
    binding.CreateJointIndicesPrimvar(False, 4).Set(
        Vt.IntArray.FromNumpy(np.asarray(mesh.joints, dtype=np.int32).reshape(-1)))
    binding.CreateJointWeightsPrimvar(False, 4).Set(Vt.FloatArray.FromNumpy(weights.astype(np.float32).reshape(-1)))
    binding.CreateGeomBindTransformAttr(Gf.Matrix4d(1.0))


def _write_scene_parts(stage: Any, root: str, animation: Animation, scene: Scene, handholds: bool,
                       path_only: bool) -> None:
    from pxr import Gf, Sdf, UsdGeom, Vt

    visited = _path_holds(animation)
    if handholds:
        holds = [h for h in scene.handholds if not path_only or h.id in set(visited)]
        if holds:
            pts = UsdGeom.Points.Define(stage, f"{root}/Handholds")
            xyz = np.array([h.position for h in holds], dtype=np.float64)
            pts.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(xyz.astype(np.float32)))
            pts.CreateWidthsAttr(Vt.FloatArray([2.0 * max(float(h.radius), 0.01) for h in holds]))
            pts.SetWidthsInterpolation(UsdGeom.Tokens.vertex)
            r = max(float(h.radius) for h in holds)
            pts.CreateExtentAttr(Vt.Vec3fArray([Gf.Vec3f(*map(float, xyz.min(axis=0) - r)),
                                                Gf.Vec3f(*map(float, xyz.max(axis=0) + r))]))
            api = UsdGeom.PrimvarsAPI(pts.GetPrim())
            api.CreatePrimvar("handholdId", Sdf.ValueTypeNames.IntArray, UsdGeom.Tokens.vertex).Set(
                Vt.IntArray([int(h.id) for h in holds]))
            api.CreatePrimvar("branch", Sdf.ValueTypeNames.IntArray, UsdGeom.Tokens.vertex).Set(
                Vt.IntArray([-1 if h.branch is None else int(h.branch) for h in holds]))
            pts.CreateDisplayColorPrimvar(UsdGeom.Tokens.constant).Set(Vt.Vec3fArray([Gf.Vec3f(*_WOOD)]))
    if len(visited) >= 2:
        xyz = np.array([scene.handhold(i).position for i in visited], dtype=np.float64)
        curve = UsdGeom.BasisCurves.Define(stage, f"{root}/Path")
        curve.CreateTypeAttr(UsdGeom.Tokens.linear)
        curve.CreateWrapAttr(UsdGeom.Tokens.nonperiodic)
        curve.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(xyz.astype(np.float32)))
        curve.CreateCurveVertexCountsAttr(Vt.IntArray([len(visited)]))
        curve.CreateWidthsAttr(Vt.FloatArray([_PATH_WIDTH]))
        curve.SetWidthsInterpolation(UsdGeom.Tokens.constant)
        h = _PATH_WIDTH / 2
        curve.CreateExtentAttr(Vt.Vec3fArray([Gf.Vec3f(*map(float, xyz.min(axis=0) - h)),
                                              Gf.Vec3f(*map(float, xyz.max(axis=0) + h))]))
        UsdGeom.PrimvarsAPI(curve.GetPrim()).CreatePrimvar(
            "handholdId", Sdf.ValueTypeNames.IntArray, UsdGeom.Tokens.vertex).Set(Vt.IntArray(visited))
        curve.CreateDisplayColorPrimvar(UsdGeom.Tokens.constant).Set(Vt.Vec3fArray([Gf.Vec3f(*_PATH_COLOUR)]))


def animation_layer_name(file: Union[str, PathLike]) -> str:
    """The file name of the separate animation layer of ``file``: shot.usda -> shot.anim.usda.

    In a .usdz the layer is a .usdc inside the package."""
    base = os.path.basename(os.fspath(file))
    stem, ext = os.path.splitext(base)
    ext = ext.lower()
    return f"{stem}.anim{'.usdc' if ext in ('.usdz', '.usd') else ext}"


def _author(folder: str, name: str, animation: Animation, scene: Optional[Scene], handholds: bool,
            path_only: bool, separate_animation: bool, anim_name: str) -> List[str]:
    """Writes the shot layer (and the animation layer) into folder; returns the files written."""
    from pxr import Kind, Usd, UsdGeom, UsdSkel

    written = []
    gibbon = "/Shot/Gibbon"
    anim_path = f"{gibbon}/Animation"
    if separate_animation:
        anim_stage = Usd.Stage.CreateNew(os.path.join(folder, anim_name))
        _stage_metadata(anim_stage, animation)
        _write_animation(anim_stage, "/Animation", animation)
        anim_stage.SetDefaultPrim(anim_stage.GetPrimAtPath("/Animation"))
        anim_stage.GetRootLayer().documentation = "brachiate: the gibbon's SkelAnimation, referenced by the shot"
        anim_stage.GetRootLayer().Save()
        written.append(anim_name)

    stage = Usd.Stage.CreateNew(os.path.join(folder, name))
    _stage_metadata(stage, animation)
    stage.GetRootLayer().documentation = "brachiate: a brachiating gibbon (UsdSkel) and its handholds"
    shot = UsdGeom.Xform.Define(stage, "/Shot")
    stage.SetDefaultPrim(shot.GetPrim())
    Usd.ModelAPI(shot.GetPrim()).SetKind(Kind.Tokens.assembly)
    UsdSkel.Root.Define(stage, gibbon)
    if separate_animation:
        prim = stage.DefinePrim(anim_path)
        prim.GetReferences().AddReference(f"./{anim_name}")
    else:
        _write_animation(stage, anim_path, animation)
    skeleton = _write_skeleton(stage, gibbon, animation, anim_path)
    _write_body(stage, gibbon, animation, skeleton)
    if scene is not None:
        _write_scene_parts(stage, "/Shot", animation, scene, handholds, path_only)
    stage.GetRootLayer().Save()
    written.insert(0, name)
    return written


def export_usd(animation: Animation, file: Union[str, PathLike], scene: Optional[Scene] = None, *,
               separate_animation: bool = False, handholds: bool = True, path_only: bool = False) -> List[str]:
    """Writes a USD stage (.usda text, .usdc binary, .usdz package; .usd is binary) with UsdSkel.

    A ``SkelRoot`` holds the ``Skeleton`` (joints named as ``JOINT_NAMES``, paths from the hierarchy,
    rest and bind transforms), a ``SkelAnimation`` with a time code a frame and the skinned body mesh;
    with ``scene``, the handholds are ``Points`` (primvar ``handholdId``) and the visited handholds a
    linear ``BasisCurves``. Z up, metres. ``separate_animation`` writes the SkelAnimation into its own
    layer beside the shot (``shot.anim.usdc`` for ``shot.usdc``, see ``animation_layer_name``) that the
    shot references; in a .usdz both layers go into the package. Needs usd-core
    (``pip install brachiate[usd]``). Returns the paths written."""
    require_usd()
    file = os.fspath(file)
    ext = _check(animation, file)
    if scene is not None and not isinstance(scene, Scene):
        raise InvalidArgument(f"export_usd: scene should be a brachiate.Scene or None, got {type(scene).__name__}")
    if scene is not None:
        missing = [i for i in _path_holds(animation) if not any(h.id == i for h in scene.handholds)]
        if missing:
            raise InvalidArgument(f"export_usd: the animation visits handhold {missing[0]}, which the scene does not have")
    target = os.path.abspath(file)
    folder = os.path.dirname(target)
    os.makedirs(folder, exist_ok=True)
    name = os.path.basename(target)
    anim_name = animation_layer_name(name)
    # Everything is written into a fresh folder beside the target and moved into place at the end,
    # so a failed export leaves no half-written file (and no layer the registry already holds open).
    work = tempfile.mkdtemp(dir=folder, prefix=".brachiate-usd-")
    try:
        if ext == "usdz":
            from pxr import Sdf, UsdUtils

            inner = os.path.splitext(name)[0] + ".usdc"
            _author(work, inner, animation, scene, handholds, path_only, separate_animation, anim_name)
            packaged = os.path.join(work, name)
            if not UsdUtils.CreateNewUsdzPackage(Sdf.AssetPath(os.path.join(work, inner)), packaged):
                raise IoError(f"{file}: usd-core could not write the .usdz package")
            os.replace(packaged, target)
            return [target]
        written = _author(work, name, animation, scene, handholds, path_only, separate_animation, anim_name)
        out: List[str] = []
        for w in reversed(written):  # the animation layer first, so the shot never points at nothing
            os.replace(os.path.join(work, w), os.path.join(folder, w))
            out.insert(0, os.path.join(folder, w))
        return out
    except OSError as e:
        raise IoError(f"{file}: cannot be written: {e.strerror or e}") from None
    finally:
        shutil.rmtree(work, ignore_errors=True)


__all__: Sequence[str] = ["MissingDependency", "animation_layer_name", "export_usd", "joint_paths", "require_usd"]

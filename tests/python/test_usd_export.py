"""USD export (UsdSkel): the stage passes usd-core's validators, UsdSkel puts every joint and every
skinned vertex where the core does, the handhold ids come back, and without usd-core the error
says what to install."""

import os
import subprocess
import sys

import numpy as np
import pytest

import brachiate
from brachiate import cli

pxr = pytest.importorskip("pxr", reason="usd-core is in scripts/requirements-dev.txt")
from pxr import Gf, Sdf, Usd, UsdGeom, UsdSkel, UsdValidation, Vt  # noqa: E402

TOL = 1e-5  # metres: float32 storage of positions up to 16 m is good to about 1e-6


@pytest.fixture(scope="module")
def shot(source_dir):
    scene = brachiate.Scene.load(source_dir / "examples" / "scenes" / "default.json")
    anim = brachiate.animate(scene, fps=30)
    return scene, anim


def validation_errors(stage):
    context = UsdValidation.ValidationContext(UsdValidation.ValidationRegistry().GetOrLoadAllValidators())
    return [f"{e.GetValidator().GetMetadata().name}: {e.GetMessage()}" for e in context.Validate(stage)
            if e.GetType() == UsdValidation.ValidationErrorType.Error]


def skel_queries(stage):
    cache = UsdSkel.Cache()
    cache.Populate(UsdSkel.Root(stage.GetPrimAtPath("/Shot/Gibbon")), Usd.PrimDefaultPredicate)
    skel = cache.GetSkelQuery(UsdSkel.Skeleton(stage.GetPrimAtPath("/Shot/Gibbon/Skeleton")))
    skin = cache.GetSkinningQuery(stage.GetPrimAtPath("/Shot/Gibbon/Body"))
    return skel, skin


def joint_world_positions(skel, time):
    return np.array([m.ExtractTranslation() for m in skel.ComputeJointWorldTransforms(UsdGeom.XformCache(time))])


def rotation_matrices(q):
    """Column-vector rotation matrices of quaternions (n x 4, x y z w)."""
    x, y, z, w = q.T
    return np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
                     np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
                     np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1)], 1)


@pytest.mark.parametrize("ext", ["usda", "usdc", "usdz"])
def test_usd_validators_report_no_errors(shot, tmp_path, ext):
    scene, anim = shot
    out = tmp_path / f"shot.{ext}"
    brachiate.export(anim, str(out), scene)
    stage = Usd.Stage.Open(str(out))
    assert validation_errors(stage) == []
    assert stage.GetDefaultPrim().GetPath() == "/Shot"


def test_the_validators_catch_a_mesh_bound_without_the_skel_binding_api(shot, tmp_path):
    scene, anim = shot
    out = tmp_path / "shot.usda"
    brachiate.export_usd(anim, out, scene)
    stage = Usd.Stage.Open(str(out))
    stage.GetPrimAtPath("/Shot/Gibbon/Body").RemoveAPI(UsdSkel.BindingAPI)
    assert any("SkelBindingApiApplied" in e for e in validation_errors(stage))


def test_stage_metadata_is_z_up_metres_with_a_time_code_a_frame(shot, tmp_path):
    scene, anim = shot
    out = tmp_path / "shot.usdc"
    brachiate.export_usd(anim, out, scene)
    stage = Usd.Stage.Open(str(out))
    assert UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.z
    assert UsdGeom.GetStageMetersPerUnit(stage) == 1.0
    assert stage.GetTimeCodesPerSecond() == 30.0 and stage.GetFramesPerSecond() == 30.0
    assert stage.GetStartTimeCode() == 0 and stage.GetEndTimeCode() == anim.frame_count - 1
    skel = UsdSkel.Skeleton(stage.GetPrimAtPath("/Shot/Gibbon/Skeleton"))
    joints = list(skel.GetJointsAttr().Get())
    assert joints[0] == "Hips" and joints[brachiate.JOINT_NAMES.index("LeftHand")] == \
        "Hips/Spine/LeftShoulder/LeftArm/LeftForeArm/LeftHand"
    assert [j.rsplit("/", 1)[-1] for j in joints] == list(brachiate.JOINT_NAMES)
    samples = UsdSkel.Animation(stage.GetPrimAtPath("/Shot/Gibbon/Animation")).GetRotationsAttr().GetTimeSamples()
    assert samples == list(range(anim.frame_count))


def test_skeleton_joint_world_positions_equal_the_animation_at_every_time_code(shot, tmp_path):
    scene, anim = shot
    out = tmp_path / "shot.usdc"
    brachiate.export_usd(anim, out, scene)
    stage = Usd.Stage.Open(str(out))  # the queries hold no reference to the stage: keep it alive
    skel, _ = skel_queries(stage)
    errors = [np.abs(joint_world_positions(skel, f) - anim.positions[f]).max() for f in range(anim.frame_count)]
    assert len(errors) == anim.frame_count and max(errors) < TOL, max(errors)
    # Joint rotations too: each skinning transform (bind inverse, then the joint's world transform)
    # first undoes the half turn H of the bind pose, then turns as the core's joint rotation R does.
    half_turn = np.diag([-1.0, -1.0, 1.0])
    worst = 0.0
    for f in range(0, anim.frame_count, 7):
        m = np.array(skel.ComputeSkinningTransforms(f))  # row vectors: v' = v @ m[:3, :3]
        expected = rotation_matrices(anim.frame(f).rotations) @ half_turn.T
        worst = max(worst, np.abs(np.transpose(m[:, :3, :3], (0, 2, 1)) - expected).max())
    assert worst < 1e-5, worst
    # The bind pose is the rig's T-pose turned half round Z (facing -Y), as in the glTF export.
    rest = np.array([m.ExtractTranslation() for m in skel.GetSkeleton().GetBindTransformsAttr().Get()])
    assert np.abs(rest - anim.rig.rest_positions * [-1, -1, 1]).max() < 1e-12


def test_usdskel_skinning_equals_the_body_mesh_skin(shot, tmp_path):
    scene, anim = shot
    out = tmp_path / "shot.usda"
    brachiate.export_usd(anim, out, scene)
    stage = Usd.Stage.Open(str(out))
    skel, skin = skel_queries(stage)
    mesh = brachiate.body_mesh(anim.rig)
    rest_points = UsdGeom.Mesh(stage.GetPrimAtPath("/Shot/Gibbon/Body")).GetPointsAttr().Get()
    assert len(rest_points) == len(mesh.vertices)
    for f in (0, anim.frame_count // 3, anim.frame_count // 2, anim.frame_count - 1):
        points = Vt.Vec3fArray(rest_points)
        assert skin.ComputeSkinnedPoints(skel.ComputeSkinningTransforms(f), points, f)
        error = np.abs(np.array(points) - mesh.skin(anim.frame(f))).max()
        assert error < TOL, (f, error)


def test_baked_skinning_of_a_copy_equals_the_body_mesh_skin(shot, tmp_path):
    scene, anim = shot
    out = tmp_path / "shot.usdc"
    brachiate.export_usd(anim, out, scene)
    copy = Sdf.Layer.CreateAnonymous(".usdc")
    copy.TransferContent(Sdf.Layer.FindOrOpen(str(out)))  # the bake rewrites the copy, not the file
    stage = Usd.Stage.Open(copy)
    frames = (5, anim.frame_count - 7)
    assert UsdSkel.BakeSkinning(stage.Traverse(), Gf.Interval(*frames))
    points = UsdGeom.Mesh(stage.GetPrimAtPath("/Shot/Gibbon/Body")).GetPointsAttr()
    mesh = brachiate.body_mesh(anim.rig)
    for f in frames:
        assert np.abs(np.array(points.Get(f)) - mesh.skin(anim.frame(f))).max() < TOL


def test_handhold_ids_and_the_path_round_trip(shot, tmp_path):
    scene, anim = shot
    out = tmp_path / "shot.usda"
    brachiate.export_usd(anim, out, scene)
    stage = Usd.Stage.Open(str(out))
    holds = UsdGeom.Points(stage.GetPrimAtPath("/Shot/Handholds"))
    ids = list(UsdGeom.PrimvarsAPI(holds).GetPrimvar("handholdId").Get())
    assert sorted(ids) == sorted(h.id for h in scene.handholds) and len(ids) == len(scene)
    positions = np.array(holds.GetPointsAttr().Get())
    for i, p in zip(ids, positions):
        assert np.abs(p - scene.handhold(i).position).max() < 1e-5
    widths = np.array(holds.GetWidthsAttr().Get())
    assert np.abs(widths - [2 * scene.handhold(i).radius for i in ids]).max() < 1e-7
    path = UsdGeom.BasisCurves(stage.GetPrimAtPath("/Shot/Path"))
    visited = [anim.swings[0].swing.from_hold] + [s.swing.to_hold for s in anim.swings]
    assert list(UsdGeom.PrimvarsAPI(path).GetPrimvar("handholdId").Get()) == visited
    assert list(path.GetCurveVertexCountsAttr().Get()) == [len(visited)]
    assert path.GetTypeAttr().Get() == UsdGeom.Tokens.linear


def test_path_only_keeps_the_visited_handholds(shot, tmp_path):
    scene, anim = shot
    out = tmp_path / "shot.usdc"
    brachiate.export_usd(anim, out, scene, path_only=True)
    stage = Usd.Stage.Open(str(out))
    ids = UsdGeom.PrimvarsAPI(stage.GetPrimAtPath("/Shot/Handholds")).GetPrimvar("handholdId").Get()
    assert sorted(ids) == sorted({anim.swings[0].swing.from_hold} | {s.swing.to_hold for s in anim.swings})


@pytest.mark.parametrize("ext", ["usda", "usdz"])
def test_a_separate_animation_layer_is_referenced_by_the_shot(shot, tmp_path, ext):
    scene, anim = shot
    out = tmp_path / f"shot.{ext}"
    written = brachiate.export_usd(anim, out, scene, separate_animation=True)
    if ext == "usdz":
        assert written == [str(out)]
    else:
        assert written == [str(out), str(tmp_path / "shot.anim.usda")]
        anim_stage = Usd.Stage.Open(written[1])
        assert anim_stage.GetDefaultPrim().GetTypeName() == "SkelAnimation"
        assert "SkelAnimation" not in out.read_text()  # the shot only references it
    stage = Usd.Stage.Open(str(out))
    assert validation_errors(stage) == []
    skel, _ = skel_queries(stage)
    for f in (0, anim.frame_count - 1):
        assert np.abs(joint_world_positions(skel, f) - anim.positions[f]).max() < TOL


def test_cli_exports_usdc_and_the_anim_layer(source_dir, tmp_path, capsys):
    out = tmp_path / "shot.usdc"
    code = cli.main(["export", str(source_dir / "examples" / "scenes" / "default.json"), "--fps", "24",
                     "--anim-layer", "--out", str(out)])
    assert code == 0
    assert (tmp_path / "shot.anim.usdc").exists()
    stage = Usd.Stage.Open(str(out))
    assert stage.GetTimeCodesPerSecond() == 24.0
    assert "shot.anim.usdc" in capsys.readouterr().out


def test_bad_input_names_what_is_wrong(shot, tmp_path):
    scene, anim = shot
    with pytest.raises(brachiate.InvalidArgument, match=r"shot\.usdx should end in \.usda, \.usdc, \.usdz"):
        brachiate.export_usd(anim, tmp_path / "shot.usdx", scene)
    with pytest.raises(brachiate.InvalidArgument, match="scene should be a brachiate.Scene"):
        brachiate.export_usd(anim, tmp_path / "shot.usda", "default.json")
    other = brachiate.Scene.from_arrays(np.array([[0.0, 0, 5], [1, 0, 5]]), start=500, goal=501,
                                        ids=np.array([500, 501]))
    with pytest.raises(brachiate.InvalidArgument, match="visits handhold .* which the scene does not have"):
        brachiate.export_usd(anim, tmp_path / "shot.usda", other)
    assert not list(tmp_path.iterdir())  # nothing half-written


def test_without_usd_core_the_error_says_how_to_install_it(shot, tmp_path, monkeypatch, capsys, source_dir):
    scene, anim = shot
    monkeypatch.setitem(sys.modules, "pxr", None)  # `import pxr` now raises ImportError
    with pytest.raises(brachiate.MissingDependency, match=r"pip install brachiate\[usd\] \(or pip install usd-core\)"):
        brachiate.export(anim, str(tmp_path / "shot.usdc"), scene)
    code = cli.main(["export", str(source_dir / "examples" / "scenes" / "default.json"),
                     "--out", str(tmp_path / "shot.usda")])
    err = capsys.readouterr().err
    assert code == cli.EXIT_ERROR
    assert err == "brachiate: USD export needs the usd-core package: pip install brachiate[usd] " \
                  "(or pip install usd-core)\n"
    assert not list(tmp_path.iterdir())


def test_without_usd_core_the_package_still_imports(tmp_path):
    # A fresh interpreter whose pxr import fails: brachiate imports and the other exporters work.
    code = ("import sys; sys.modules['pxr'] = None\n"
            "import brachiate\n"
            "try:\n    brachiate.usd.require_usd()\nexcept brachiate.MissingDependency as e:\n    print(e)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == brachiate.usd.INSTALL_HINT

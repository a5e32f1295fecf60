"""brachiate.body_mesh from Python: the arrays of the one skinned body mesh and skin(pose), checked
by numbers against the test's own linear blend skinning and the rig's joints."""

import numpy as np
import pytest

import brachiate

HAND = {name: JOINT for JOINT, name in enumerate(brachiate.JOINT_NAMES)}


@pytest.fixture(scope="module")
def anim():
    scene = brachiate.Scene.load("examples/scenes/default.json")
    return brachiate.animate(scene, fps=30)


@pytest.fixture(scope="module")
def mesh(anim):
    return brachiate.body_mesh(anim.rig)


def quat_matrices(q):
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def numpy_skin(mesh, pose):
    """Linear blend skinning written out: each joint moves its rest points rigidly to the pose."""
    rot = quat_matrices(pose.rotations)  # joints x 3 x 3
    rest = mesh.rig.rest_positions
    out = np.zeros_like(mesh.vertices)
    for k in range(4):
        j = mesh.joints[:, k].astype(int)
        w = mesh.weights[:, k].astype(np.float64)[:, None]
        moved = np.einsum("nab,nb->na", rot[j], mesh.vertices - rest[j]) + pose.positions[j]
        out += w * moved
    return out / mesh.weights.astype(np.float64).sum(axis=1)[:, None]


def test_arrays_have_their_shapes_types_and_ranges(mesh):
    n, m = mesh.vertex_count, mesh.triangle_count
    assert 5000 < n < 40000 and m > n  # a closed genus-0 mesh has about twice as many triangles
    assert mesh.vertices.shape == (n, 3) and mesh.vertices.dtype == np.float64
    assert mesh.normals.shape == (n, 3)
    assert mesh.triangles.shape == (m, 3) and mesh.triangles.dtype == np.uint32
    assert mesh.joints.shape == (n, 4) and mesh.joints.dtype == np.uint16
    assert mesh.weights.shape == (n, 4) and mesh.weights.dtype == np.float32
    assert mesh.triangles.min() == 0 and mesh.triangles.max() == n - 1  # every vertex used, none past the end
    assert mesh.joints.max() < len(brachiate.JOINT_NAMES)
    np.testing.assert_allclose(mesh.weights.sum(axis=1), 1.0, atol=1e-6)
    assert (mesh.weights >= 0).all()
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-9)
    with pytest.raises(ValueError):
        mesh.vertices[0, 0] = 1.0  # a read-only view of the mesh


def test_the_mesh_is_closed_every_edge_shared_by_two_triangles(mesh):
    t = mesh.triangles.astype(np.int64)
    edges = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    directed = edges[:, 0] * mesh.vertex_count + edges[:, 1]
    reverse = edges[:, 1] * mesh.vertex_count + edges[:, 0]
    assert len(np.unique(directed)) == len(directed)  # no edge used twice the same way
    assert np.isin(reverse, directed).all()  # and each once the other way: closed and oriented
    # Outwards: the signed volume is positive, a gibbon's in its fur (5.5 kg of body is 5.5 litres;
    # the coat and the figure's soft outline about double it).
    a, b, c = (mesh.vertices[t[:, k]] for k in range(3))
    volume = np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6
    assert 0.005 < volume < 0.015


def test_skinning_the_rest_pose_gives_the_bind_vertices(mesh):
    rest = mesh.rest_pose()
    positions, normals = mesh.skin_with_normals(rest)
    assert np.abs(positions - mesh.vertices).max() < 1e-9
    assert np.abs(normals - mesh.normals).max() < 1e-9


def test_skin_agrees_with_linear_blend_skinning_in_numpy(mesh, anim):
    for f in (0, anim.frame_count // 3, anim.frame_count // 2, anim.frame_count - 1):
        pose = anim.frame(f)
        ours = mesh.skin(pose)
        assert ours.shape == mesh.vertices.shape
        assert np.abs(ours - numpy_skin(mesh, pose)).max() < 1e-9


def test_posed_hands_stay_on_the_hand_joints(mesh, anim):
    # The hand's own vertices (palm and hooked fingers, 99% or more on the hand joint) lie within a
    # few centimetres of it in every pose, on the hold when the hand grips, and move with it almost
    # rigidly (the last 1% pulls them by at most a millimetre or two).
    rest = mesh.rig.rest_positions
    for name in ("LeftHand", "RightHand"):
        j = HAND[name]
        own = (mesh.joints[:, 0] == j) & (mesh.weights[:, 0] >= 0.99)
        assert own.sum() > 200
        d_rest = np.linalg.norm(mesh.vertices[own] - rest[j], axis=1)
        assert d_rest.max() < 0.065
        for f in range(0, anim.frame_count, 37):
            pose = anim.frame(f)
            d = np.linalg.norm(mesh.skin(pose)[own] - pose.positions[j], axis=1)
            assert d.max() < 0.065
            assert np.abs(d - d_rest).max() < 0.003


def test_every_posed_vertex_stays_within_the_body_radius_of_a_bone(mesh, anim):
    parents = brachiate.JOINT_PARENTS
    for f in range(0, anim.frame_count, 53):
        pose = anim.frame(f)
        p = mesh.skin(pose)
        best = np.full(len(p), np.inf)
        for j in range(1, len(parents)):
            a, b = pose.positions[parents[j]], pose.positions[j]
            t = np.clip((p - a) @ (b - a) / max((b - a) @ (b - a), 1e-18), 0, 1)
            best = np.minimum(best, np.linalg.norm(p - (a + t[:, None] * (b - a)), axis=1))
        assert best.max() <= mesh.body_radius * 1.05


def test_a_rig_and_its_params_give_the_same_mesh(mesh, anim):
    same = brachiate.body_mesh(anim.rig.params)
    np.testing.assert_array_equal(same.vertices, mesh.vertices)
    np.testing.assert_array_equal(same.triangles, mesh.triangles)
    default = brachiate.body_mesh()  # the default gibbon: GibbonParams()
    assert default.rig.params.arm_length == brachiate.GibbonParams().arm_length
    assert "vertices" in repr(default)
    # A longer-armed gibbon gets longer arms: the hands' vertices reach further out.
    long = brachiate.GibbonParams()
    long.arm_length = 0.85
    long.upper_arm_length *= 0.85 / 0.75
    long.forearm_length *= 0.85 / 0.75
    wide = brachiate.body_mesh(long)
    assert wide.vertices[:, 0].max() > default.vertices[:, 0].max() + 0.05


def test_bad_input_is_refused_by_name():
    with pytest.raises(brachiate.InvalidArgument, match="rig is a str"):
        brachiate.body_mesh("gibbon")
    with pytest.raises(brachiate.InvalidArgument, match="resolution"):
        brachiate.body_mesh(resolution=0.0)
    with pytest.raises(brachiate.InvalidArgument, match="resolution"):
        brachiate.body_mesh(resolution=float("nan"))

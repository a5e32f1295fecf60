"""The exported .glb's skinned body, read back with an independent reader (pygltflib) and skinned
by the test's own linear blend skinning from the file's joints, weights and inverse bind
matrices: one closed mesh, rest pose facing glTF +Z, and every vertex within the body's radius of
the skeleton's bones at every frame, as Blender or any glTF viewer will show it."""

import numpy as np
import pygltflib
import pytest

import brachiate

COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
DTYPES = {5121: np.uint8, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}


def read(gltf, blob, index):
    acc = gltf.accessors[index]
    view = gltf.bufferViews[acc.bufferView]
    n = COMPONENTS[acc.type]
    start = (view.byteOffset or 0) + (acc.byteOffset or 0)
    a = np.frombuffer(blob, dtype=DTYPES[acc.componentType], count=acc.count * n, offset=start)
    return a.reshape(acc.count, n) if n > 1 else a


def quat_matrix(q):
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def node_matrix(node, rotation=None, translation=None):
    m = np.eye(4)
    m[:3, :3] = quat_matrix(rotation if rotation is not None else (node.rotation or [0, 0, 0, 1]))
    m[:3, 3] = translation if translation is not None else (node.translation or [0, 0, 0])
    return m


def segment_distance(p, a, b):
    """Distance of points p (n x 3) to each segment a-b (m x 3): n x m."""
    ab = b - a
    t = np.einsum("nmk,mk->nm", p[:, None, :] - a[None], ab) / np.maximum((ab * ab).sum(1), 1e-18)
    t = np.clip(t, 0, 1)
    closest = a[None] + t[..., None] * ab[None]
    return np.linalg.norm(p[:, None, :] - closest, axis=2)


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    scene = brachiate.Scene.load(str(brachiate_source() / "examples" / "scenes" / "default.json"))
    path = brachiate.plan(scene)
    anim = brachiate.animate(scene, path, brachiate.PhysicsSolver("normal"), fps=24)
    f = tmp_path_factory.mktemp("glb") / "gibbon.glb"
    brachiate.export_gltf(anim, str(f), scene)
    gltf = pygltflib.GLTF2().load(str(f))
    return anim, gltf, gltf.binary_blob()


def brachiate_source():
    import os
    import pathlib
    return pathlib.Path(os.environ.get("BRACHIATE_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


def body(gltf, blob):
    node = next(n for n in gltf.nodes if n.skin is not None)
    prim = gltf.meshes[node.mesh].primitives[0]
    a = prim.attributes
    skin = gltf.skins[node.skin]
    return (read(gltf, blob, a.POSITION).astype(float), read(gltf, blob, a.JOINTS_0).astype(int),
            read(gltf, blob, a.WEIGHTS_0).astype(float), read(gltf, blob, prim.indices).reshape(-1, 3),
            read(gltf, blob, skin.inverseBindMatrices).reshape(-1, 4, 4).transpose(0, 2, 1), skin.joints)


def test_one_closed_mesh_with_four_weights_a_vertex_facing_plus_z(exported):
    anim, gltf, blob = exported
    skinned = [n for n in gltf.nodes if n.skin is not None]
    assert len(skinned) == 1 and len(gltf.meshes[skinned[0].mesh].primitives) == 1
    pos, joints, weights, tris, _, skin_joints = body(gltf, blob)
    assert 5000 < len(tris) < 60000
    assert np.allclose(weights.sum(1), 1, atol=1e-6) and (weights >= 0).all()
    assert joints.max() < len(skin_joints)
    # Closed: every edge in exactly two triangles, once each way.
    e = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    keys, counts = np.unique(e, axis=0, return_counts=True)
    assert (counts == 1).all()
    rev = {tuple(k) for k in keys}
    assert all((b, a) in rev for a, b in keys)
    # The rest pose faces +Z: the muzzle (the most forward point of the head) is in front, +Z.
    names = [gltf.nodes[j].name for j in skin_joints]
    head = names.index("Head")
    on_head = (joints[:, 0] == head) & (weights[:, 0] > 0.9)
    assert pos[on_head, 2].max() > 0.05 and pos[on_head, 2].max() > -pos[on_head, 2].min() + 0.02
    # Left hand on +X (facing +Z, Y up): the glTF convention for a character's rest pose.
    assert pos[:, 0].max() > 0.6 and names[joints[pos[:, 0].argmax(), 0]].startswith("Left")


def test_every_vertex_stays_within_the_body_radius_of_its_bones_at_every_frame(exported):
    anim, gltf, blob = exported
    pos, joints, weights, tris, ibm, skin_joints = body(gltf, blob)
    nodes = gltf.nodes
    parent = {c: i for i, n in enumerate(nodes) for c in (n.children or [])}
    anim_g = gltf.animations[0]
    tracks = {}
    for ch in anim_g.channels:
        tracks[(ch.target.node, ch.target.path)] = read(gltf, blob, anim_g.samplers[ch.sampler].output).astype(float)
    frames = len(read(gltf, blob, anim_g.samplers[0].input))
    bones = [(parent[j], j) for j in skin_joints if j in parent]

    def globals_at(frame):
        g = {}
        for j in sorted(skin_joints):  # parents come first in the rig's order
            local = node_matrix(nodes[j], tracks.get((j, "rotation"), [None] * frames)[frame],
                                tracks.get((j, "translation"), [None] * frames)[frame])
            g[j] = g[parent[j]] @ local if j in parent else local
        return g

    def skin_at(g):
        mats = np.stack([g[j] @ ibm[i] for i, j in enumerate(skin_joints)])
        p4 = np.c_[pos, np.ones(len(pos))]
        out = np.zeros((len(pos), 3))
        for k in range(4):
            out += weights[:, k, None] * np.einsum("nij,nj->ni", mats[joints[:, k]], p4)[:, :3]
        return out

    # The body's radius: how far the bind pose's vertices lie from the bind skeleton's bones.
    bind = {j: np.linalg.inv(ibm[i]) for i, j in enumerate(skin_joints)}
    a = np.array([bind[p][:3, 3] for p, j in bones])
    b = np.array([bind[j][:3, 3] for p, j in bones])
    radius = segment_distance(pos, a, b).min(1).max()
    assert 0.05 < radius < 0.15
    worst = 0.0
    for frame in range(frames):
        g = globals_at(frame)
        x = skin_at(g)
        a = np.array([g[p][:3, 3] for p, j in bones])
        b = np.array([g[j][:3, 3] for p, j in bones])
        worst = max(worst, segment_distance(x, a, b).min(1).max())
    assert worst < radius + 0.01, f"a vertex {worst:.3f} m from the skeleton (body radius {radius:.3f} m)"
    # The joints the file animates are where the core puts them (the mesh rides the real rig).
    g = globals_at(frames // 2)
    expected = anim.positions[frames // 2]
    for j in skin_joints:
        p = g[j][:3, 3]
        np.testing.assert_allclose(p, [expected[j][0], expected[j][2], -expected[j][1]], atol=2e-5)

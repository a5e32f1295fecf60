"""The branch mesh bends with its compliant holds in the glTF export (issue 16): the Khronos validator
passes the skinned bark, and its vertices, skinned by hand from the file, follow the holds."""

import base64
import json
import os
import subprocess

import numpy as np
import pytest

import brachiate


def tube(a, b, r, points, sides=8):
    """A closed tube round the straight centre line a-b (one ring a point, capped)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    d = (b - a) / np.linalg.norm(b - a)
    u = np.cross(d, [0, 0, 1.0])
    u /= np.linalg.norm(u)
    w = np.cross(d, u)
    centres = a + np.linspace(0, 1, points)[:, None] * (b - a)
    phi = 2 * np.pi * np.arange(sides) / sides
    rings = centres[:, None, :] + r * (np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * w)[None]
    v = np.vstack([rings.reshape(-1, 3), a, b])
    at = lambda i, s: i * sides + s % sides  # noqa: E731
    t = [[at(i, s), at(i, s + 1), at(i + 1, s + 1)] for i in range(points - 1) for s in range(sides)]
    t += [[at(i, s), at(i + 1, s + 1), at(i + 1, s)] for i in range(points - 1) for s in range(sides)]
    c0, c1 = len(v) - 2, len(v) - 1
    t += [[c0, at(0, s + 1), at(0, s)] for s in range(sides)] + [[c1, at(points - 1, s), at(points - 1, s + 1)]
                                                                 for s in range(sides)]
    return v, np.array(t), brachiate.Branch(0, 0, centres, np.full(points, r))


@pytest.fixture(scope="module")
def springy():
    """Five holds on top of one 2 cm branch at 2000 N/m, a second tree's branch 3 m away, key-based at 30 fps."""
    v1, t1, b1 = tube((-0.6, 0, 4.98), (5.0, 0, 4.98), 0.02, 113)
    v2, t2, _ = tube((0, 3, 4.98), (4, 3, 4.98), 0.02, 41)
    mesh = brachiate.Geometry.from_arrays(np.vstack([v1, v2]), np.vstack([t1, t2 + len(v1)]), repair=False)
    scene = brachiate.Scene.from_arrays(np.array([[1.1 * i, 0, 5] for i in range(5)]), start=0, goal=4)
    holds = scene.handholds
    for h in holds:
        h.compliance, h.branch, h.radius = brachiate.Compliance(2000.0), 0, 0.02
    scene.handholds = holds
    anim = brachiate.animate(scene, [0, 1, 2, 3, 4], brachiate.KeyframeSolver(), fps=30)
    assert anim.complete
    return mesh, b1, scene, anim


def validate(source_dir, *files):
    tools = source_dir / "tests" / "tools"
    r = subprocess.run(["node", str(tools / "validate_gltf.mjs"), *map(str, files)], capture_output=True, text=True,
                       env={**os.environ, "BRACHIATE_NODE_MODULES": str(tools / "node_modules")})
    assert r.returncode in (0, 1), r.stderr
    return json.loads(r.stdout)


def skinned_bark(doc, raw, frame):
    """The bark's vertices at a frame, skinned by hand: sum of w_j (joint world matrix x inverse bind) p."""
    def read(i, dtype=np.float32):
        acc = doc["accessors"][i]
        view = doc["bufferViews"][acc["bufferView"]]
        n = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[acc["type"]]
        start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        return np.frombuffer(raw, dtype=dtype, count=acc["count"] * n, offset=start).reshape(acc["count"], n)

    names = [n.get("name") for n in doc["nodes"]]
    node = doc["nodes"][names.index("BranchesMesh")]
    skin = doc["skins"][node["skin"]]
    prim = doc["meshes"][node["mesh"]]["primitives"][0]
    p = read(prim["attributes"]["POSITION"]).astype(float)
    joints = read(prim["attributes"]["JOINTS_0"], np.uint16)
    weights = read(prim["attributes"]["WEIGHTS_0"]).astype(float)
    ibm = read(skin["inverseBindMatrices"]).reshape(-1, 4, 4).transpose(0, 2, 1)  # column-major
    keys = {}
    for ch in doc["animations"][0]["channels"]:
        if ch["target"]["path"] == "translation":
            keys[ch["target"]["node"]] = read(doc["animations"][0]["samplers"][ch["sampler"]]["output"])
    parent = {c: i for i, n in enumerate(doc["nodes"]) for c in n.get("children", [])}

    def world(j):
        m = np.eye(4)
        m[:3, 3] = keys[j][frame] if j in keys else doc["nodes"][j].get("translation", [0, 0, 0])
        return world(parent[j]) @ m if j in parent else m

    mats = np.array([world(j) @ ibm[k] for k, j in enumerate(skin["joints"])])
    ph = np.hstack([p, np.ones((len(p), 1))])
    out = np.zeros_like(p)
    for s in range(4):
        out += weights[:, s, None] * np.einsum("nij,nj->ni", mats[joints[:, s]], ph)[:, :3]
    return p, out


def to_z_up(p):
    return np.stack([p[:, 0], -p[:, 2], p[:, 1]], axis=1)


def test_the_exported_bark_bends_with_its_holds_and_validates(tmp_path, source_dir, springy):
    mesh, branch, scene, anim = springy
    gltf, glb = tmp_path / "bend.gltf", tmp_path / "bend.glb"
    brachiate.export_gltf(anim, gltf, scene, geometry=mesh, branches=[branch])
    brachiate.export_gltf(anim, glb, scene, geometry=mesh)  # along the holds' directions: none given, so static
    for rep in validate(source_dir, gltf, glb):
        assert rep["errors"] == 0, rep["messages"]
    doc = json.loads(gltf.read_text())
    raw = base64.b64decode(doc["buffers"][0]["uri"].split(",", 1)[1])
    tracks = brachiate.hold_tracks(scene, anim)
    bend = brachiate.branch_bend(mesh, scene, [branch])
    assert len(bend) > 800
    deepest = 0.0
    for frame in range(0, len(anim), 7):
        rest, bent = skinned_bark(doc, raw, frame)
        rest, bent = to_z_up(rest), to_z_up(bent)
        np.testing.assert_allclose(bent, brachiate.bent_vertices(mesh, bend, scene, anim, frame), atol=2e-5)
        far = rest[:, 1] > 2
        assert np.abs(bent[far] - rest[far]).max() < 1e-6  # the other tree stands still
        # The ring under each hold is where the hold is (the hand on the hold, the hold on the bark).
        for hid, track in tracks.items():
            ring = (np.abs(rest[:, 0] - 1.1 * hid) < 0.026) & ~far
            assert ring.sum() == 8
            drop = track[frame, 2] - 5.0
            np.testing.assert_allclose(bent[ring, 2] - rest[ring, 2], drop, atol=1e-3 * max(1.0, abs(drop) / 0.01))
            deepest = min(deepest, drop)
        # The clamped base does not move.
        base = (rest[:, 0] < -0.59) & ~far
        assert np.abs(bent[base] - rest[base]).max() < 1e-7
    assert deepest < -0.9 * scene.gibbon.mass * 9.81 / 2000  # the bark did sag with its holds

    plain = json.loads(json.dumps(doc))
    assert "Branches" in [n.get("name") for n in plain["nodes"]]
    # Without branches or directions nothing bends: the bark is one static mesh.
    names = [n.get("name") for n in json.loads(subprocess.run(
        ["node", "-e", "const fs=require('fs');const b=fs.readFileSync(process.argv[1]);"
         "const n=b.readUInt32LE(12);console.log(b.slice(20,20+n).toString())", str(glb)],
        capture_output=True, text=True, check=True).stdout)["nodes"]]
    assert "Branches" in names and "BranchesMesh" not in names


def test_holds_sampled_on_a_forest_bend_their_branches():
    forest = brachiate.generate_forest(trees=2, seed=5, attraction_points=200)
    scene = brachiate.Scene()
    scene.place_handholds_on_branches(forest.branches, forest.mesh, seed=3)
    assert brachiate.derive_compliance(scene, forest.branches) == len(scene)
    v = np.asarray(forest.mesh.vertices)
    by_branch = brachiate.branch_bend(forest.mesh, scene, forest.branches)
    by_direction = brachiate.branch_bend(forest.mesh, scene)  # the scene file alone: each hold's direction
    for bend in (by_branch, by_direction):
        assert len(bend.holds) == len(scene)
        assert (bend.weights >= 0).all() and (bend.weights.sum(axis=1) <= 1 + 1e-6).all()
        w = np.zeros(len(v))
        w[bend.vertices] = bend.weights.sum(axis=1)
        # The bark at each hold moves (nearly) with the holds: the vertices within 3 cm of its surface.
        near = [w[np.linalg.norm(v - h.position, axis=1) < h.radius + 0.03] for h in scene.handholds]
        near = [x.max() for x in near if len(x)]
        # (a hold by a fork can have only the parent's vertices that near; along directions 4 of 71 here)
        assert len(near) > 50 and np.mean(np.array(near) > 0.5) > 0.9 and np.median(near) > 0.95
        assert (w[v[:, 2] < 1e-9] == 0).all()  # the trunks' feet on the ground stay
    # Along branches the whole branch from its fork out moves (trees are cantilevers from the ground);
    # along directions only the holds' own straight stretches: each moving vertex within 1.5 cantilever
    # lengths of a hold.
    assert len(by_direction) < len(by_branch)
    holds = np.array([h.position for h in scene.handholds])
    length = np.array([np.cbrt(3 * 8e9 * np.pi * h.radius**4 / 4 / h.compliance.stiffness) for h in scene.handholds])
    moving = v[by_direction.vertices]
    reach = (np.linalg.norm(moving[:, None, :] - holds[None], axis=2) - 1.5 * np.clip(length, 0, 10)[None]).min(axis=1)
    assert reach.max() < 0.2


def test_cli_export_mesh_writes_the_bending_bark(tmp_path, springy):
    from brachiate import cli

    mesh, _, scene, _ = springy
    mesh.save_obj(tmp_path / "branch.obj")
    holds = scene.handholds
    for h in holds:  # a scene file keeps no branch centre lines: the holds bend along their direction
        h.direction = (1.0, 0.0, 0.0)
    scene.handholds = holds
    scene.attach_geometry(tmp_path / "branch.obj", scene_file=tmp_path / "s.json")
    scene.save(tmp_path / "s.json")
    out = tmp_path / "s.gltf"
    assert cli.main(["export", str(tmp_path / "s.json"), "--fps", "30", "--mesh", "--out", str(out)]) == 0
    doc = json.loads(out.read_text())
    names = [n.get("name") for n in doc["nodes"]]
    assert "BranchesMesh" in names and sum(n.startswith("Branch_") for n in names if n) == 5
    assert cli.main(["export", str(tmp_path / "s.json"), "--out", str(tmp_path / "plain.gltf")]) == 0
    assert "Branches" not in [n.get("name") for n in json.loads((tmp_path / "plain.gltf").read_text())["nodes"]]

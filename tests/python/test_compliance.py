"""Compliant handholds from Python and the CLI: set, derive, save, animate, read the holds' tracks."""

import json
import math

import numpy as np
import pytest

import brachiate
from brachiate import cli


def course(k=None):
    xs = [(0, 0, 5), (1.1, 0, 5), (2.2, 0.1, 5), (3.3, 0, 5.05), (4.4, 0.05, 5)]
    s = brachiate.Scene()
    s.handholds = [brachiate.Handhold(i, p) for i, p in enumerate(xs)]
    s.start, s.goal = 0, len(xs) - 1
    if k is not None:
        holds = s.handholds
        for h in holds:
            h.compliance = brachiate.Compliance(k)
        s.handholds = holds
    return s


def test_compliance_values_and_closed_forms():
    c = brachiate.Compliance(1500.0, damping_ratio=0.05, mass=0.8)
    assert c.static_sag(5.5) == pytest.approx(5.5 * 9.81 / 1500, abs=1e-12)
    w = math.sqrt(1500 / 0.8)
    assert c.natural_frequency == pytest.approx(w)
    assert c.damped_period == pytest.approx(2 * math.pi / (w * math.sqrt(1 - 0.05**2)))
    t = np.linspace(0, 1, 50)
    x = c.free_sway(0.02, 0.0, t)
    wd = w * math.sqrt(1 - 0.05**2)
    expect = 0.02 * np.exp(-0.05 * w * t) * (np.cos(wd * t) + 0.05 * w / wd * np.sin(wd * t))
    assert np.allclose(x, expect, atol=1e-12)
    assert brachiate.Compliance(900.0) == brachiate.Compliance(900.0, 0.1, 0.5)


def test_cantilever_from_radius_and_length():
    c = brachiate.cantilever_compliance(0.02, 1.0)
    assert c.stiffness == pytest.approx(3 * 8e9 * math.pi * 0.02**4 / 4)
    soft = brachiate.cantilever_compliance(0.02, 1.0, brachiate.WoodParams(youngs_modulus=4e9))
    assert soft.stiffness == pytest.approx(c.stiffness / 2)
    with pytest.raises(brachiate.InvalidArgument, match="radius is -1"):
        brachiate.cantilever_compliance(-1.0, 1.0)
    s = course()
    assert brachiate.derive_compliance(s, point_length=1.5) == 5
    assert s.handholds[0].compliance.stiffness == pytest.approx(brachiate.cantilever_compliance(0.03, 1.5).stiffness)


def test_a_compliant_scene_saves_and_animates_with_moving_holds(tmp_path):
    s = course(1500.0)
    s.save(tmp_path / "s.json")
    doc = json.loads((tmp_path / "s.json").read_text())
    assert doc["version"] == 4
    assert doc["handholds"][0]["compliance"] == {"stiffness": 1500.0, "damping_ratio": 0.1, "mass": 0.5}
    back = brachiate.Scene.load(tmp_path / "s.json")
    assert back.handholds[2].compliance == brachiate.Compliance(1500.0)

    anim = brachiate.animate(back, [0, 1, 2, 3, 4], brachiate.KeyframeSolver())
    tracks = brachiate.hold_tracks(back, anim)
    assert sorted(tracks) == [0, 1, 2, 3, 4]
    sag = back.gibbon.mass * 9.81 / 1500
    z = tracks[2][:, 2]
    assert z.shape == (len(anim),)
    assert z.min() == pytest.approx(5 - sag, abs=1e-6)  # held: the static sag
    assert z.max() <= 5 + sag  # released: it sways back up, no higher than it sagged

    back.world.branches = False
    assert brachiate.hold_tracks(back, anim) == {}


def test_bad_compliance_is_refused_by_name(tmp_path):
    # Made or changed in a script, a Compliance outside the scene's limits is refused at once,
    # naming the field and the range (NaN, 0 and negative values were refused only at animate).
    for args, field in [((math.nan,), "stiffness is nan"), ((-1.0,), "stiffness is -1 N/m"), ((0.0,), "stiffness is 0 N/m"),
                        ((1.0,), "stiffness is 1 N/m"), ((2e9,), "stiffness is 2e\\+09 N/m"),
                        ((100.0, -0.1), "damping_ratio is -0.1"), ((100.0, math.inf), "damping_ratio is inf"),
                        ((100.0, 0.1, 0.0), "mass is 0 kg"), ((100.0, 0.1, math.nan), "mass is nan")]:
        with pytest.raises(brachiate.InvalidArgument, match=rf"^Compliance\.{field}.*; it must be in \["):
            brachiate.Compliance(*args)
    with pytest.raises(brachiate.InvalidArgument, match=r"Compliance.stiffness is nan; it must be in \[10, 1e9\] N/m"):
        brachiate.Compliance(float("nan"))
    c = brachiate.Compliance(10.0, 0.0, 0.001)  # the limits themselves are accepted
    assert (c.stiffness, c.damping_ratio, c.mass) == (10.0, 0.0, 0.001)
    assert brachiate.Compliance(1e9, 10.0, 1000.0).stiffness == 1e9
    with pytest.raises(brachiate.InvalidArgument, match=r"Compliance.stiffness is 5 N/m; it must be in \[10, 1e9\]"):
        c.stiffness = 5.0
    with pytest.raises(brachiate.InvalidArgument, match=r"Compliance.mass is -1 kg"):
        c.mass = -1.0
    assert (c.stiffness, c.mass) == (10.0, 0.001)  # unchanged by a refused value
    # A scene file is still checked field by field when it is loaded.
    src = tmp_path / "soft.json"
    course(k=1500.0).save(src)
    doc = json.loads(src.read_text())
    doc["handholds"][1]["compliance"] = {"stiffness": 1.0, "damping_ratio": 0.1, "mass": 0.5}
    src.write_text(json.dumps(doc))
    with pytest.raises(brachiate.SceneError, match=r"handholds\[1\].compliance.stiffness is 1 N/m; it must be at least 10"):
        brachiate.Scene.load(src)


def test_cli_branches_sets_lists_and_switches(tmp_path, capsys):
    src = tmp_path / "s.json"
    course().save(src)
    out = tmp_path / "springy.json"
    assert cli.main(["branches", str(src), "--ids", "1,2", "--stiffness", "800", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "2 of 5 handholds compliant, branches on; changed 2" in text
    assert "hold 1: 800.0 N/m" in text and "sags 6.74 cm" in text
    s = brachiate.Scene.load(out)
    assert s.handholds[1].compliance.stiffness == 800 and s.handholds[0].compliance is None

    assert cli.main(["branches", str(out), "--off", "--out", str(out)]) == 0
    assert brachiate.Scene.load(out).world.branches is False
    assert cli.main(["branches", str(out), "--length", "1.2", "--on", "--out", str(out)]) == 0
    s = brachiate.Scene.load(out)
    assert s.world.branches and all(h.compliance is not None for h in s.handholds)
    assert cli.main(["branches", str(out), "--rigid", "--out", str(out)]) == 0
    assert all(h.compliance is None for h in brachiate.Scene.load(out).handholds)
    capsys.readouterr()
    assert cli.main(["branches", str(out), "--ids", "9", "--stiffness", "800"]) == 1
    assert "--ids [9] are not handholds" in capsys.readouterr().err


def test_exports_with_the_scene_animate_the_holds(tmp_path):
    from bvh_reader import read_bvh

    s = course(1500.0)
    anim = brachiate.animate(s, [0, 1, 2, 3, 4], brachiate.KeyframeSolver())
    brachiate.export(anim, str(tmp_path / "a.bvh"), s)
    joints, _, motion = read_bvh((tmp_path / "a.bvh").read_text())
    roots = [j.name for j in joints if j.parent == -1]
    assert roots == ["Hips"] + [f"Handhold_{i}" for i in range(5)]
    tracks = brachiate.hold_tracks(s, anim)
    # Hold 2's Y-up height in cm (the last 15 channels are the five holds' positions).
    assert np.allclose(motion[:, -9 + 1], 100 * tracks[2][:, 2], atol=1e-5)
    brachiate.export(anim, str(tmp_path / "a.csv"), s)
    header = (tmp_path / "a.csv").read_text().split("\n", 1)[0]
    assert header.endswith("hold_4.x,hold_4.y,hold_4.z")
    brachiate.export(anim, str(tmp_path / "plain.csv"))
    assert "hold_" not in (tmp_path / "plain.csv").read_text().split("\n", 1)[0]


@pytest.mark.parametrize("solver", [brachiate.KeyframeSolver(), brachiate.PhysicsSolver()], ids=["keyframe", "physics"])
def test_both_solvers_keep_the_hand_on_its_moving_hold(solver):
    s = course(2000.0)
    anim = brachiate.animate(s, [0, 1, 2, 3, 4], solver)
    assert anim.complete
    q = anim.quality(s)  # against the holds' tracks
    assert q.ok, q.summary()
    assert q.total.locked_hand_error < 1e-3
    rest = anim.quality()  # against the holds' rest places: the sag shows
    assert rest.total.locked_hand_error > 0.9 * s.gibbon.mass * 9.81 / 2000
    assert not rest.ok


def bench_course(swings=100, seed=1):
    """bench/animation_bench.py's course: holds 0.75 to 1.5 m apart (up to two reaches), wandering."""
    rng = np.random.default_rng(seed)
    pts = [np.array([0.0, 0.0, 5.0])]
    heading = 0.0
    for _ in range(swings):
        heading += rng.uniform(-0.6, 0.6)
        gap = rng.uniform(0.5, 1.0) * 1.5
        dz = rng.uniform(-0.3, 0.3) * gap
        flat = np.sqrt(gap * gap - dz * dz)
        pts.append(pts[-1] + [flat * np.cos(heading), flat * np.sin(heading), dz])
    return brachiate.Scene.from_arrays(np.array(pts), start=0, goal=swings)


SETTINGS = [(w, f) for w in (0.0, 0.25, 0.5, 0.75, 1.0) for f in (30.0, 60.0, 120.0) if (w, f) != (1.0, 30.0)]


@pytest.mark.parametrize(("weight", "fps"), SETTINGS)
def test_the_100_swing_course_on_400_n_per_m_passes_the_report(weight, fps):
    """Benchmark 12's course at 400 N/m (13.5 cm of sag): every swing reached (key-based and the 0.5 blend
    stopped at swing 56 before the hold was lifted at the apex), and the report holds against the holds'
    tracks: the hand on its moving hold to 1 mm, no pops. The blends broke it at 60 fps (0.5: swing 70's
    grasp, 0.52 m/s; 0.25: the locked elbow, 6.6 cm a frame) before they read each solver's hold through
    the handover and passed on the velocity they showed."""
    s = bench_course()
    holds = s.handholds
    for h in holds:
        h.compliance = brachiate.Compliance(400.0)
    s.handholds = holds
    solver = {0.0: brachiate.KeyframeSolver(), 1.0: brachiate.PhysicsSolver()}.get(weight, brachiate.BlendSolver())
    anim = brachiate.animate(s, list(range(101)), solver, fps=fps, default_weight=weight)
    assert sum(r.diagnostics.reached for r in anim.swings) == 100
    assert anim.complete
    q = anim.quality(s)
    assert q.ok, q.summary()
    assert q.total.locked_hand_error < 1e-3


def test_the_holds_energy_per_swing_and_per_frame():
    """SwingDiagnostics carries the locked hold's energy beside the body's, hold_energy() the tracks' frame by
    frame. Passive (no controls, massless hands), the gibbon hangs still from the hold at its static sag: an
    equilibrium, the spring holding k x^2 / 2. (The passive swing's energy balance is the C++ test's.)"""
    s = brachiate.Scene()
    s.handholds = [brachiate.Handhold(0, (0, 0, 5)), brachiate.Handhold(1, (1.1, 0, 5))]
    s.start, s.goal = 0, 1
    holds = s.handholds
    for h in holds:
        h.compliance = brachiate.Compliance(800.0, damping_ratio=0.0, mass=0.6)
    s.handholds = holds
    ps = brachiate.PhysicsSettings()
    ps.controls = False
    ps.hand_mass_fraction = 0.0
    ps.max_retries = 0
    fps = 1000.0
    anim = brachiate.animate(s, [0, 1], brachiate.PhysicsSolver(ps), fps=fps, settle=0.0)
    d = anim.swings[0].diagnostics
    sag = 5.5 * 9.81 / 800.0
    assert d.hold_energy_start == pytest.approx(0.5 * 800.0 * sag**2, rel=1e-9)
    assert d.hold_energy_end == pytest.approx(d.hold_energy_start, rel=1e-9)
    assert d.hold_damping_loss == 0.0
    energy = brachiate.hold_energy(s, anim)
    assert set(energy) == {0, 1}
    e = energy[0]
    assert set(e) == {"spring", "kinetic", "damping_loss", "velocity"}
    assert len(e["spring"]) == len(anim)
    body = anim.positions[:, brachiate.JOINT_NAMES.index("Hips")]
    assert np.ptp(body[:, 2]) < 1e-9  # hanging still, one reach under the sagged hold
    assert body[0, 2] == pytest.approx(5 - sag - s.gibbon.arm_length, abs=1e-9)
    assert np.allclose(e["spring"], 0.5 * 800.0 * sag**2, rtol=1e-9) and np.abs(e["kinetic"]).max() < 1e-12
    assert not energy[1]["spring"].any()  # never grasped: at rest

    # Swinging with its controls on 400 N/m holds, the hold's share moves by joules, and the tracks'
    # spring energy is k x^2 / 2 of their displacement.
    springy = course(k=400.0)
    swung = brachiate.animate(springy, [0, 1, 2, 3, 4], brachiate.PhysicsSolver(), fps=120.0)
    assert swung.complete
    tracks = brachiate.hold_tracks(springy, swung)
    energy = brachiate.hold_energy(springy, swung)
    x = springy.handholds[1].position[2] - tracks[1][:, 2]
    assert np.allclose(energy[1]["spring"], 0.5 * 400.0 * x * x, rtol=1e-9, atol=1e-12)
    assert np.ptp(energy[1]["spring"] + energy[1]["kinetic"]) > 0.5
    rigid = brachiate.animate(course(), [0, 1, 2], brachiate.KeyframeSolver())
    assert rigid.swings[0].diagnostics.hold_energy_end == 0.0
    assert brachiate.hold_energy(course(), rigid) == {}


def test_the_physics_solver_alone_at_30_fps_passes_the_report_on_400_n_per_m():
    """The physics solver alone at 30 fps keeps every limit on benchmark 12's 400 N/m course. Its swing 80's
    grasp showed 0.509 m/s across the grasp frame (limit 0.5) until the physics grasp eased the controller's
    pushes in after a grasp (helper S): the guidance, towards a key-based reference that starts at rest,
    braked the body arriving at 1.4 m/s at 9 m/s^2 from the first step."""
    s = bench_course()
    holds = s.handholds
    for h in holds:
        h.compliance = brachiate.Compliance(400.0)
    s.handholds = holds
    anim = brachiate.animate(s, list(range(101)), brachiate.PhysicsSolver(), fps=30.0, default_weight=1.0)
    assert sum(r.diagnostics.reached for r in anim.swings) == 100
    q = anim.quality(s)
    assert q.ok, q.summary()
    assert q.total.locked_hand_error < 1e-3
    assert q.total.boundary_velocity_jump < 0.45

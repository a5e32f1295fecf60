"""The rig, the key-based solver and the animation from Python."""

import numpy as np
import pytest

import brachiate


@pytest.fixture(scope="module")
def level():
    pts = np.array([[1.2 * i, 0.0, 5.0] for i in range(6)])
    return brachiate.Scene.from_arrays(pts, start=0, goal=5)


def test_positions_are_frames_by_joints_by_3_without_copy(level):
    a = brachiate.animate(level, fps=60)
    p = a.positions
    assert p.shape == (a.frame_count, len(brachiate.JOINT_NAMES), 3)
    assert not p.flags.writeable and not p.flags.owndata
    np.testing.assert_array_equal(p[17], a.frame(17).positions)
    assert a.times[1] == pytest.approx(1 / 60)


def test_locked_hand_and_reach_in_every_frame(level):
    a = brachiate.animate(level, fps=120, first_leading="right")
    hand = {"left": brachiate.JOINT_NAMES.index("LeftHand"), "right": brachiate.JOINT_NAMES.index("RightHand")}
    pos = level.positions
    for rec in a.swings:
        locked = "left" if rec.swing.leading == "right" else "right"
        f0, f1 = int(np.ceil(rec.start_time * 120 - 1e-9)), int(np.ceil((rec.start_time + rec.duration) * 120 - 1e-9))
        hands = a.positions[f0:f1, hand[locked]]
        np.testing.assert_allclose(hands, np.broadcast_to(pos[rec.swing.from_hold], hands.shape), atol=1e-9)
        body = a.positions[f0:f1, 0]
        np.testing.assert_allclose(np.linalg.norm(body - pos[rec.swing.from_hold], axis=1), 0.75, atol=1e-9)
        assert 0.8 < rec.duration < 1.0 or rec.swing.index == 0


def test_contact_pose_and_pendulum_period():
    c = brachiate.contact_pose((0, 0, 5), (1.2, 0, 5), 0.75)
    assert c.body == pytest.approx((0.6, 0, 5 - 0.45), abs=1e-12)
    assert brachiate.pendulum_half_period(0.75, 9.81, 1e-6) == pytest.approx(np.pi * np.sqrt(0.75 / 9.81), rel=1e-9)


def test_rig_follows_the_gibbon_parameters():
    small = brachiate.Rig(brachiate.GibbonParams(arm_length=0.6, upper_arm_length=0.2, forearm_length=0.22))
    rest = small.rest_positions
    i = brachiate.JOINT_NAMES.index
    assert np.linalg.norm(rest[i("LeftForeArm")] - rest[i("LeftArm")]) == pytest.approx(0.2)
    assert np.linalg.norm(rest[i("LeftHand")] - rest[i("LeftForeArm")]) == pytest.approx(0.22)
    # The clavicle runs from the top of the sternum to the shoulder joint, on the thorax.
    assert np.linalg.norm(rest[i("LeftArm")] - rest[i("LeftShoulder")]) == pytest.approx(small.clavicle_length)
    assert 0.05 < small.clavicle_length < 0.1


def test_bad_animate_input_raises(level):
    with pytest.raises(brachiate.InvalidArgument, match="fps is 0"):
        brachiate.animate(level, fps=0)
    with pytest.raises(brachiate.InvalidArgument, match='hand is "middle"'):
        brachiate.animate(level, first_leading="middle")
    short = brachiate.animate(level, path=[0, 2])
    assert not short.complete
    assert "handholds 0 and 2 are 2.40 m apart, more than two reaches" in short.swings[-1].diagnostics.message


def test_quality_reports_each_swing_against_its_limits(level):
    anim = brachiate.animate(level, fps=120)
    q = anim.quality()
    assert isinstance(q, brachiate.MotionQuality)
    assert len(q.swings) == len(anim.swings)
    assert q.fps == 120
    assert q.total.locked_hand_error < 1e-3
    assert q.total.bone_length_error < 1e-3
    assert q.total.max_torso_turn < 6.0  # degrees per 1/120 s, the key-based torso
    assert q.total.non_finite_frames == 0
    assert "torso turn" in q.summary()
    assert all(isinstance(b, str) for s in q.swings for b in s.broken)


def test_physics_settings_are_validated_by_name():
    s = brachiate.PhysicsSettings()
    s.time_step = float("nan")
    with pytest.raises(brachiate.InvalidArgument, match="PhysicsSettings.time_step"):
        s.validate()
    with pytest.raises(brachiate.InvalidArgument, match="PhysicsSettings.time_step"):
        brachiate.PhysicsSolver(s)


def test_the_gibbon_hangs_and_settles_at_the_goal():
    scene = brachiate.Scene()
    scene.handholds = [brachiate.Handhold(i, (1.1 * i, 0.0, 5.0)) for i in range(4)]
    scene.start, scene.goal = 0, 3
    for solver in (brachiate.KeyframeSolver(), brachiate.PhysicsSolver()):
        short = brachiate.animate(scene, path=[0, 1, 2, 3], solver=solver, fps=120, settle=0.0)
        anim = brachiate.animate(scene, path=[0, 1, 2, 3], solver=solver, fps=120)
        swings_end = anim.swings[-1].start_time + anim.swings[-1].duration
        assert anim.end_time == pytest.approx(swings_end + 1.5)
        assert short.end_time == pytest.approx(swings_end)
        assert anim.frame_count - short.frame_count == pytest.approx(1.5 * 120, abs=2)
        pos = anim.positions
        goal = np.array(scene.handholds[3].position)
        last = anim.frame(anim.frame_count - 1)
        lead = 0 if anim.swings[-1].swing.leading == "left" else 1
        hand = brachiate.JOINT_NAMES.index("LeftHand" if lead == 0 else "RightHand")
        other = brachiate.JOINT_NAMES.index("RightHand" if lead == 0 else "LeftHand")
        # Hanging from the goal by one hand to 1 mm, the other let go and below the shoulders.
        assert np.linalg.norm(pos[-1, hand] - goal) < 1e-3
        assert last.contact[lead] and not last.contact[1 - lead]
        assert pos[-1, other, 2] < pos[-1, hand, 2] - 0.3
        # The swing dies down: the body's speed over the last 0.2 s is small next to its first.
        v = np.linalg.norm(np.diff(pos[:, 0], axis=0), axis=1) * 120
        start = short.frame_count - 1
        assert v[-24:].max() < 0.25 * max(v[start:start + 60].max(), 0.2) + 0.05
        q = anim.quality()
        assert q.total.max_hand_foot_speed <= 10.0
        assert q.total.boundary_velocity_jump <= 0.5
    with pytest.raises(brachiate.InvalidArgument, match="settle"):
        brachiate.animate(scene, path=[0, 1, 2, 3], settle=-1.0)


def test_quality_names_the_frame_and_joint_of_the_largest_step_and_turn(level):
    anim = brachiate.animate(level, fps=60)
    q = anim.quality()
    pos = anim.positions
    steps = np.linalg.norm(np.diff(pos, axis=0), axis=2) * (60 / 120)  # per frame, scaled to 1/120 s
    for s in [q.total, *q.swings]:
        f, j = s.max_step_frame, brachiate.JOINT_NAMES.index(s.max_step_joint)
        assert 1 <= f < anim.frame_count
        # The step named is the one measured, between frames f - 1 and f, of that joint.
        assert steps[f - 1, j] == pytest.approx(s.max_joint_step, rel=1e-12)
        assert 0 <= s.max_turn_frame < anim.frame_count
    # The whole animation's largest step is the largest of all its frames and joints.
    assert q.total.max_joint_step == pytest.approx(steps.max(), rel=1e-12)
    f, j = np.unravel_index(np.argmax(steps), steps.shape)
    assert q.total.max_step_frame == f + 1
    turns = [s.max_torso_turn for s in q.swings]
    if q.total.max_torso_turn == pytest.approx(max(turns)):
        assert q.total.max_turn_frame == q.swings[int(np.argmax(turns))].max_turn_frame

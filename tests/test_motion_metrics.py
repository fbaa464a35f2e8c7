"""The quality metrics and the detectors of issue 17 on hand-built motions with known answers.

Nothing here runs the retargeter: each test builds arrays whose right answer is known by
construction (a foot sunk 2 cm, a foot sliding at 0.1 m/s, a segment turned 30 degrees, a
one-frame spike, a parabola at a known g, a tilted floor, a calibration pose).
"""

import numpy as np
import pytest

from anyskill_cli.geometry.rotations import axis_rotation
from anyskill_cli.humanoid import kinematics, spec
from anyskill_cli.motion import calibration, quality, support, timing
from anyskill_cli.motion.joints import continuous_path, solve_ball

FPS = 30.0


def standing(T: int = 10, x_speed: float = 0.0):
    """The zero pose, root moving along x at `x_speed`, lowest geometry exactly on the floor."""
    root_rot = np.broadcast_to(np.eye(3), (T, 3, 3)).copy()
    dof = np.zeros((T, spec.NUM_DOFS))
    root = np.zeros((T, 3))
    root[:, 0] = np.arange(T) * x_speed / FPS
    pos, rot = kinematics.forward(root, root_rot, dof)
    root[:, 2] -= kinematics.lowest_points(pos, rot).min()
    return kinematics.forward(root, root_rot, dof)


def points_of(body_pos: np.ndarray) -> dict[str, np.ndarray]:
    """Source role points that coincide with the result's body origins (a perfect source)."""
    return {role: body_pos[:, b].copy() for b, role in enumerate(quality.BODY_ROLES)}


def test_a_foot_sunk_two_centimetres():
    pos, rot = standing()
    assert quality.max_penetration(pos, rot) == pytest.approx(0.0, abs=1e-9)
    pos[4:6, spec.FOOT_IDS[0], 2] -= 0.02  # one foot pushed 2 cm down for two frames
    assert quality.max_penetration(pos, rot) == pytest.approx(0.02, abs=1e-9)


def test_still_balance_flags_hips_too_far_back():
    pos, rot = standing(T=20)
    both = np.ones((20, 2), bool)
    ok = quality.still_balance(pos, rot, both, FPS)
    assert ok == {"still_frames": 20, "com_outside_support_fraction": 0.0, "com_outside_support_max_m": 0.0}
    back = pos.copy()
    feet = list(spec.FOOT_IDS)
    back[10:, :, 0] -= 0.25  # from frame 10 the body sits 25 cm behind the planted feet
    back[:, feet] = pos[:, feet]
    res = quality.still_balance(back, rot, both, FPS)
    # the jump itself (frames 9-10) is not still; every still frame after it is outside
    assert res["com_outside_support_fraction"] == pytest.approx(9 / 18)
    assert 0.15 < res["com_outside_support_max_m"] < 0.25
    one = both.copy()
    one[:, 0] = False  # on one foot the frames are not double support: not judged
    assert quality.still_balance(back, rot, one, FPS)["still_frames"] == 0


def test_a_planted_foot_sliding_at_a_known_speed():
    T = 30
    feet = np.zeros((T, 2, 3))
    feet[:, 0, 0] = np.arange(T) * 0.1 / FPS  # right foot slides along x at 0.1 m/s
    feet[:, 1, 1] = 0.2
    planted = np.zeros((T, 2), bool)
    planted[:, 0] = True
    assert quality.foot_skate(feet, planted, FPS) == pytest.approx(0.1, rel=1e-9)
    planted[:, 0], planted[:, 1] = False, True  # the still foot skates at 0
    assert quality.foot_skate(feet, planted, FPS) == pytest.approx(0.0, abs=1e-12)


def test_a_segment_rotated_by_a_known_angle():
    pos, rot = standing(T=5)
    pts = points_of(pos)
    assert quality.segment_errors(pos, rot, pts).max() < 1e-6
    # turn the source's right forearm 30 degrees about the elbow (the hand moves, nothing else)
    elbow, hand = pts["right_lower_arm"], pts["right_hand"]
    pts["right_hand"] = elbow + (hand - elbow) @ axis_rotation("y", np.deg2rad(30.0)).T
    err = quality.segment_errors(pos, rot, pts)
    k = [s[0] for s in quality.SEGMENTS].index("right_lower_arm")
    np.testing.assert_allclose(err[:, k], 30.0, atol=1e-6)
    assert np.delete(err, k, axis=1).max() < 1e-6


def test_a_one_frame_spike_is_one_discontinuity_pair():
    pos, rot = standing(T=40, x_speed=1.0)
    src = points_of(pos)
    result = pos.copy()
    result[20, spec.FOOT_IDS[0]] += [0.0, 0.3, 0.0]  # a foot jumps 30 cm sideways for one frame
    speed = quality.step_speeds(result, FPS)
    src_speed = quality.step_speeds(quality.source_body_points(src), FPS)
    np.testing.assert_allclose(src_speed, 1.0, atol=1e-9)
    assert speed.max() == pytest.approx(np.hypot(9.0, 1.0), rel=1e-9)  # 0.3 m in 1/30 s, plus the walk
    assert quality.discontinuities(speed, src_speed).tolist() == [19, 20]  # into the spike and out
    # the same spike in the source is the source's: no discontinuity
    assert len(quality.discontinuities(speed, speed)) == 0


def test_joint_speeds_of_hinges_and_rotations():
    dof = np.zeros((5, spec.NUM_DOFS))
    dof[3, 7] = 0.1  # one hinge moves 0.1 rad for one frame
    np.testing.assert_allclose(quality.dof_step_speeds(dof, FPS), [0, 0, 3.0, 3.0], atol=1e-9)
    rot = axis_rotation("z", np.arange(5) * 0.05)[:, None]  # 0.05 rad per frame
    np.testing.assert_allclose(quality.rotation_step_speeds(rot, FPS), 1.5, atol=1e-6)


def test_flight_and_raised_support_from_heights():
    T = 90
    pts = np.zeros((T, 2, 3))  # two "ankles", the second a little higher
    pts[:, 1, 2] = 0.05
    t = np.arange(20) / FPS  # a 0.67 s flight: up and down under g
    pts[30:50, :, 2] += ((9.81 * t[-1] / 2) * t - 0.5 * 9.81 * t**2)[:, None]
    pts[60:85, :, 2] += 0.4  # standing still on a 40 cm box for 25 frames
    sup = support.analyse(pts, FPS)
    assert sup.floor == pytest.approx(0.0, abs=1e-9)
    assert sup.raised[60:85].all() and not sup.raised[:60].any()
    assert sup.flight[33:47].all() and not sup.flight[50:].any() and not sup.flight[:30].any()
    s = sup.summary()
    assert s["raised_frames"] == 25 and s["raised_height_m"]["median"] == pytest.approx(0.4)
    assert support.longest_unraised(sup.raised) == (0, 60)


def test_a_tilted_floor_is_not_flight():
    T = 120
    pts = np.zeros((T, 1, 3))
    pts[:, 0, 0] = np.linspace(0, 4, T)  # a 4 m walk ...
    pts[:, 0, 2] = np.tan(np.deg2rad(1.5)) * pts[:, 0, 0]  # ... over a floor tilted 1.5 degrees (10 cm)
    sup = support.analyse(pts, FPS)
    assert np.abs(sup.height).max() < 1e-6 and not sup.flight.any()


def test_gravity_gives_the_true_frame_rate():
    n = 40  # a 120 Hz jump of 0.33 s
    t = np.arange(n) / 120.0
    z = 1.0 + 1.6 * t - 0.5 * 9.81 * t**2
    flight = np.ones(n, bool)
    height = z - 0.9
    assert timing.gravity(z, flight, 120.0, height) == pytest.approx(9.81, rel=1e-6)
    sup = support.Support(0.0, height, flight, np.zeros(n, bool))
    slow = timing.check(30.0, z, sup, np.zeros((n, 2)), np.zeros((n, 1, 3)))  # the same frames labelled 30 fps
    assert slow["gravity_mps2"] == pytest.approx(9.81 / 16, rel=1e-2)
    assert slow["suggested_fps"] == pytest.approx(120.0, rel=1e-3) and len(slow["flags"]) == 1
    assert timing.check(120.0, z, sup, np.zeros((n, 2)), np.zeros((n, 1, 3)))["flags"] == []


def _moving(T: int, fps: float) -> np.ndarray:
    pts = np.zeros((T, 3, 3))
    pts[:, :, 0] = (np.arange(T) * 1.0 / fps)[:, None]  # everything walks at 1 m/s
    pts[:, 1, 2], pts[:, 2, 2] = 0.5, 1.0
    return pts


def test_calibration_pose_and_easing_frames_are_found():
    fps = 120.0
    pts = _moving(200, fps)
    assert calibration.calibration_frames(pts, fps) == (0, 0)
    tpose = pts.copy()
    tpose[0, 2] += [0.0, 0.8, 0.0]  # a T-pose hand far from the motion
    assert calibration.calibration_frames(tpose, fps) == (1, 0)
    eased = pts.copy()  # a pose, then four frames easing into the motion (Daz)
    for k, w in enumerate((1.0, 0.6, 0.35, 0.15, 0.05)):
        eased[k, 2] += [0.0, w * 0.8, 0.0]
    assert calibration.calibration_frames(eased, fps) == (5, 0)
    late = pts.copy()  # a jump 40 frames from the end is part of the clip, not a calibration
    late[-40:, :, 1] += 0.3
    assert calibration.calibration_frames(late, fps) == (0, 0)
    both = tpose.copy()
    both[-1, 0] += [0.5, 0.0, 0.0]
    assert calibration.calibration_frames(both, fps) == (1, 1)


def test_continuous_path_does_not_flip_for_a_marginal_gain():
    T = 10
    cands = np.zeros((2, T, 3))
    cands[1] += 3.0  # the other branch, 3 rad away
    cost = np.zeros((2, T))
    cost[0, 1::2] = 0.05  # each branch is marginally better every other frame
    cost[1, 0::2] = 0.06
    assert continuous_path(cands, cost).tolist() == [0] * T
    cost[:] = 0.0
    cost[1, :3] = 3.0  # branch 1 is much worse at first, branch 0 from frame 3 on: one switch
    cost[0, 3:] = 3.0
    assert continuous_path(cands, cost).tolist() == [0, 0, 0] + [1] * (T - 3)


def test_ball_joint_at_its_limit_moves_continuously():
    # a hip asked to abduct 80 degrees (the range stops at 60), swinging slowly forward and back:
    # the two Euler branches trade places frame to frame; the solution must not
    T = 60
    lo, hi = np.deg2rad([-60, -140, -60]), np.deg2rad([15, 60, 35])
    flex = np.deg2rad(20) * np.sin(np.linspace(0, 2 * np.pi, T))
    local = axis_rotation("y", flex) @ axis_rotation("x", np.full(T, np.deg2rad(-80)))
    ang, _ = solve_ball(local, lo, hi, (0.0, 0.0, -1.0))
    assert (ang >= lo - 1e-9).all() and (ang <= hi + 1e-9).all()
    assert np.abs(np.diff(ang, axis=0)).max() < np.deg2rad(10)

"""Evaluation metrics on hand-built trajectories with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from anyskill_cli.eval import collision, metrics
from anyskill_cli.humanoid import kinematics, spec

FPS = 30.0
REST_SOLE = 0.0086  # the feet's lowest point at spawn height in the rest pose (asserted below)


def standing(T: int, root: np.ndarray | None = None, dof: np.ndarray | None = None):
    """Body positions and rotations of the rest pose, root at `root` (T, 3) (spawn height default)."""
    root = np.tile([0.0, 0.0, spec.SPAWN_HEIGHT], (T, 1)) if root is None else root
    dof = np.zeros((T, spec.NUM_DOFS)) if dof is None else dof
    return kinematics.forward(root, np.tile(np.eye(3), (T, 1, 1)), dof)


def test_rest_pose_is_clean():
    pos, rot = standing(8)
    assert kinematics.lowest_points(pos, rot)[0, list(spec.FOOT_IDS)] == pytest.approx(REST_SOLE, abs=1e-3)
    assert metrics.ground_penetration(pos, rot).max() == 0.0
    assert metrics.self_penetration(pos, rot).max() == 0.0
    assert metrics.joint_limit_hits(np.zeros((8, spec.NUM_DOFS))) == 0.0  # straight knees are not hits
    assert not metrics.fallen_frames(pos, rot).any()
    assert metrics.foot_contacts(pos, rot).all()


def test_sliding_foot_at_known_speed():
    T, speed = 40, 0.5
    root = np.tile([0.0, 0.0, spec.SPAWN_HEIGHT], (T, 1))
    root[:, 0] = speed * np.arange(T) / FPS
    pos, rot = standing(T, root)
    assert metrics.foot_skating(pos, rot, FPS) == pytest.approx(speed, rel=1e-6)
    pos, rot = standing(T, root[:, [1, 0, 2]])  # the same speed sideways
    assert metrics.foot_skating(pos, rot, FPS) == pytest.approx(speed, rel=1e-6)


def test_skating_ignores_feet_in_the_air():
    T = 20
    root = np.tile([0.0, 0.0, spec.SPAWN_HEIGHT + 0.2], (T, 1))
    root[:, 0] = np.arange(T) / FPS
    pos, rot = standing(T, root)
    assert math.isnan(metrics.foot_skating(pos, rot, FPS))
    assert metrics.motion_metrics(pos, rot, np.zeros((T, spec.NUM_DOFS)), FPS)["foot_skating_mps"] is None


def test_foot_sunk_two_centimetres():
    T = 5
    root = np.tile([0.0, 0.0, spec.SPAWN_HEIGHT - REST_SOLE - 0.02], (T, 1))
    pos, rot = standing(T, root)
    sole = kinematics.lowest_points(pos, rot)[0, spec.FOOT_IDS[0]]
    depth = metrics.ground_penetration(pos, rot)
    assert depth == pytest.approx(np.full(T, -sole))
    assert depth[0] == pytest.approx(0.02, abs=1e-3)
    corners = kinematics.foot_corners(pos, rot, spec.FOOT_IDS[0])
    assert corners[..., 2].min() == pytest.approx(-depth[0])


def test_jerk_of_a_cubic_is_its_coefficient():
    t = np.arange(30) / FPS
    pos = np.zeros((30, 2, 3))
    pos[:, 0, 0] = 4.0 * t**3 / 6.0  # third derivative 4 m/s^3
    pos[:, 1, 0] = 4.0 * t**3 / 6.0
    assert metrics.mean_jerk(pos, FPS) == pytest.approx(4.0, rel=1e-6)
    assert math.isnan(metrics.mean_jerk(pos[:3], FPS))


def test_jitter_raises_jerk():
    t = np.arange(90) / FPS
    smooth = np.zeros((90, 1, 3))
    smooth[:, 0, 2] = 0.1 * np.sin(2 * np.pi * t)  # jerk amplitude 0.1 (2 pi)^3 = 24.8 m/s^3
    jittery = smooth.copy()
    jittery[:, 0, 2] += np.random.default_rng(0).normal(0, 0.005, 90)
    j_smooth, j_jitter = metrics.mean_jerk(smooth, FPS), metrics.mean_jerk(jittery, FPS)
    assert j_smooth == pytest.approx(0.1 * (2 * np.pi) ** 3 * 2 / np.pi, rel=0.05)  # mean |cos| = 2/pi
    assert j_jitter > 10 * j_smooth


def test_two_overlapping_spheres():
    a, b = np.zeros(3), np.array([0.1, 0.0, 0.0])
    assert collision.overlap_depth(a, a, 0.08, b, b, 0.05) == pytest.approx(0.03)
    assert collision.overlap_depth(a, a, 0.04, b, b, 0.05) == 0.0


@pytest.mark.parametrize("p0,p1,q0,q1,expected", [
    ((0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0), 1.0),  # parallel
    ((0, 0, 0), (1, 0, 0), (0.5, -1, 0.3), (0.5, 1, 0.3), 0.3),  # crossing
    ((0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0), 1.0),  # collinear, end to end
    ((0, 0, 0), (1, 0, 0), (0.5, 0.2, 0), (0.5, 0.2, 0), 0.2),  # point above the middle
    ((0, 0, 0), (0, 0, 0), (3, 4, 0), (3, 4, 0), 5.0),  # two points
    ((0, 0, 0), (0, 0, 0), (1, -1, 1), (1, 1, 1), math.sqrt(2)),  # point against a segment
    ((0, 0, 0), (1, 0, 0), (2, 1, 0), (3, 1, 0), math.sqrt(2)),  # clamped at both ends
])
def test_segment_distance(p0, p1, q0, q1, expected):
    got = collision.segment_distance(*(np.array(v, float) for v in (p0, p1, q0, q1)))
    assert got == pytest.approx(expected)
    swapped = collision.segment_distance(*(np.array(v, float) for v in (q1, q0, p1, p0)))
    assert swapped == pytest.approx(expected)


def test_hand_inside_the_head():
    pos, rot = standing(2)
    head_centre = pos[1, spec.HEAD_ID] + np.array(spec.BODIES[spec.HEAD_ID].geoms[0].pos)
    hand = spec.BODY_NAMES.index("right_hand")
    pos[1, hand] = head_centre
    depth = metrics.self_penetration(pos, rot)
    assert depth[0] == 0.0
    assert depth[1] == pytest.approx(0.095 + 0.04)  # the two radii: centres coincide


def test_adjacent_bodies_are_not_pairs():
    bodies = collision.SHAPE_BODY[collision.PAIRS]
    assert not np.any(bodies[:, 0] == bodies[:, 1])
    assert not np.any(spec.PARENTS[bodies[:, 0]] == bodies[:, 1])
    assert not np.any(spec.PARENTS[bodies[:, 1]] == bodies[:, 0])
    feet = [collision.SHAPE_RADIUS[collision.SHAPE_BODY == f][0] for f in spec.FOOT_IDS]
    assert feet == [spec.FOOT_BOX_HALF.min()] * 2  # inscribed capsule


def test_joint_at_its_limit():
    dof = np.zeros((4, spec.NUM_DOFS))
    hip = spec.DOF_NAMES.index("right_hip_y")
    knee = spec.DOF_NAMES.index("right_knee_y")
    dof[1, hip] = spec.DOF_UPPER[hip]
    dof[2, hip] = spec.DOF_LOWER[hip] + math.radians(1)
    dof[3, knee] = math.radians(90)  # mid-range
    assert metrics.joint_limit_hits(dof) == pytest.approx(0.5)
    dof[3, knee] = -math.radians(10)  # hyperextended past the straight stop
    assert metrics.joint_limit_hits(dof) == pytest.approx(0.75)


def test_torque_effort_and_fall_rate():
    assert metrics.torque_effort(np.tile(0.5 * spec.DOF_TORQUE, (3, 1)) * [[1], [-1], [1]]) == pytest.approx(0.5)
    fallen = np.zeros((4, 10), bool)
    fallen[1, 7] = True
    assert metrics.fall_rate(fallen) == 0.25
    assert metrics.fall_rate(fallen[1]) == 1.0


def test_lying_body_has_fallen():
    pos, rot = standing(1)
    lying = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], float)  # pelvis z axis along world x
    pos2, rot2 = kinematics.forward(np.array([[0, 0, 0.12]]), lying[None], np.zeros((1, spec.NUM_DOFS)))
    assert metrics.fallen_frames(np.concatenate([pos, pos2]), np.concatenate([rot, rot2])).tolist() == [False, True]


def test_clip_s_equals_direct_computation():
    rng = np.random.default_rng(1)
    frames, text = rng.normal(size=(12, 16)), rng.normal(size=16)
    direct = np.mean([f @ text / (np.linalg.norm(f) * np.linalg.norm(text)) for f in frames]) * 100
    assert metrics.clip_s(frames, text) == pytest.approx(direct)
    assert metrics.clip_s(frames * 3.0, text * 0.1) == pytest.approx(direct)  # scale-free


def test_text_retrieval():
    texts = np.eye(4)
    frames = np.array([[1, 0.2, 0, 0], [0.9, 0, 0.5, 0], [0.1, 1, 0, 0]])
    assert metrics.text_retrieval(frames, texts, 0) == pytest.approx(2 / 3)
    assert metrics.text_retrieval(frames, texts, 1) == pytest.approx(1 / 3)
    assert metrics.text_retrieval(frames, texts, 0, per_frame=False) == 1.0
    assert metrics.text_retrieval(frames + 5.0 * np.eye(4)[3], texts, 3) == 1.0


def test_bootstrap_contains_the_mean_and_shrinks():
    rng = np.random.default_rng(2)
    small, large = rng.normal(5, 1, 20), rng.normal(5, 1, 2000)
    lo_s, hi_s = metrics.bootstrap_ci(small, seed=0)
    lo_l, hi_l = metrics.bootstrap_ci(large, seed=0)
    assert lo_s < small.mean() < hi_s and lo_l < large.mean() < hi_l
    assert hi_l - lo_l < (hi_s - lo_s) / 5
    assert metrics.bootstrap_ci(small, seed=3) == metrics.bootstrap_ci(small, seed=3)
    assert metrics.bootstrap_ci([4.0]) == (4.0, 4.0)


def test_cluster_bootstrap_is_wider_for_correlated_groups():
    rng = np.random.default_rng(4)
    offsets = rng.normal(0, 2, 6)
    values = np.repeat(offsets, 50) + rng.normal(0, 0.1, 300)
    groups = np.repeat(np.arange(6), 50)
    lo_i, hi_i = metrics.bootstrap_ci(values)
    lo_g, hi_g = metrics.bootstrap_ci(values, groups=groups)
    assert lo_g < values.mean() < hi_g
    assert hi_g - lo_g > 5 * (hi_i - lo_i)


def test_motion_file_is_scored_like_arrays(tmp_path):
    from anyskill_cli.geometry.rotations import quat_to_matrix
    from anyskill_cli.motion.clipfile import from_kinematics, load_clip, save_clip

    T = 30
    root = np.tile([0.0, 0.0, spec.SPAWN_HEIGHT - REST_SOLE - 0.01], (T, 1))
    root[:, 0] = 0.3 * np.arange(T) / FPS
    dof = np.zeros((T, spec.NUM_DOFS))
    pos, rot = standing(T, root, dof)
    clip = from_kinematics(FPS, root, dof, pos, rot, np.ones((T, 2), bool), {"source": "test"})
    save_clip(clip, tmp_path / "slide.npz")
    got = metrics.clip_motion_metrics(tmp_path / "slide.npz")
    loaded = load_clip(tmp_path / "slide.npz")
    want = metrics.motion_metrics(loaded.body_pos.astype(float), quat_to_matrix(loaded.body_quat.astype(float)),
                                  loaded.dof_pos.astype(float), FPS)
    assert got == want
    assert got["frames"] == T and got["fell"] is False and got["torque_effort"] is None
    assert got["foot_skating_mps"] == pytest.approx(0.3, rel=1e-3)
    assert got["ground_penetration_max_m"] == pytest.approx(0.01, abs=1e-4)

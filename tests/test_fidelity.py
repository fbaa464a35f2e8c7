"""Motion-fidelity metrics (`eval.fidelity`) on hand-built cases and the bundled clips retargeted."""

from __future__ import annotations

import numpy as np
import pytest

from anyskill_cli.eval import fidelity as F

DT = 1.0 / 30.0


@pytest.fixture(scope="module")
def bundled(bundled_library):
    """(library, {name: clip qpos (T, 35) at 30 Hz})."""
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    return lib, dict(zip(lib.names, F.clip_qpos(lib, DT)))


def textbook_dtw(cost: np.ndarray) -> float:
    n, m = cost.shape
    acc = np.full((n + 1, m + 1), np.inf)
    acc[0, 0] = 0.0
    for i in range(n):
        for j in range(m):
            acc[i + 1, j + 1] = cost[i, j] + min(acc[i, j], acc[i, j + 1], acc[i + 1, j])
    return acc[n, m]


def test_dtw_matches_the_textbook_recursion_and_returns_a_valid_path():
    rng = np.random.default_rng(0)
    for _ in range(30):
        cost = rng.random((rng.integers(1, 13), rng.integers(1, 13)))
        total, path = F.dtw(cost)
        assert total == pytest.approx(textbook_dtw(cost), abs=1e-9)
        assert tuple(path[0]) == (0, 0) and tuple(path[-1]) == (cost.shape[0] - 1, cost.shape[1] - 1)
        steps = {tuple(s) for s in np.diff(path, axis=0)}
        assert steps <= {(1, 0), (0, 1), (1, 1)}, steps
        assert cost[path[:, 0], path[:, 1]].sum() == pytest.approx(total, abs=1e-9)


def test_heading_positions_ignore_where_the_character_stands_and_faces_but_keep_heights(bundled):
    _, clips = bundled
    q = clips["wave"][:20].copy()
    moved = q.copy()
    yaw = 1.2  # a turn about z: quaternion (cos y/2, 0, 0, sin y/2) times the root's
    w, z = np.cos(yaw / 2), np.sin(yaw / 2)
    qw, qx, qy, qz = q[:, 3], q[:, 4], q[:, 5], q[:, 6]
    moved[:, 3:7] = np.stack([w * qw - z * qz, w * qx - z * qy, w * qy + z * qx, w * qz + z * qw], axis=-1)
    moved[:, :2] += [3.0, -2.0]
    a, b = F.heading_body_positions(q), F.heading_body_positions(moved)
    assert np.abs(a - b).max() < 1e-9
    assert np.allclose(a[:, 0, :2], 0.0) and np.allclose(a[:, 0, 2], q[:, 2])  # the root: at its own height


def test_a_clip_against_itself_has_no_error_and_unit_ratios(bundled):
    _, clips = bundled
    for name, q in clips.items():
        f = F.clip_fidelity(q, q, DT)
        assert f["pose_error"] == pytest.approx(0.0, abs=1e-9), name
        assert f["joint_speed_ratio"] == (pytest.approx(1.0) if f["joint_speed_clip"] > F.MOVE_JOINT_SPEED else None), name
        assert f["root_speed_ratio"] == (pytest.approx(1.0) if f["root_speed_clip"] > F.TRAVEL_SPEED else None), name
        assert f["pelvis_range_ratio"] == (pytest.approx(1.0) if f["pelvis_range_clip"] > F.DOWN_RANGE else None), name
    # Which clips move, travel and go down, as the thresholds are meant to sort them.
    assert F.joint_speed(clips["wave"], DT) > F.MOVE_JOINT_SPEED > F.joint_speed(clips["idle"], DT)
    assert F.root_speed(clips["walk"], DT) > F.TRAVEL_SPEED > F.root_speed(clips["wave"], DT)
    for name in ("squat", "jump"):
        assert F.pelvis_range(clips[name]) > F.DOWN_RANGE > F.pelvis_range(clips["walk"]), name


def test_a_frozen_first_frame_has_no_joint_root_or_pelvis_motion(bundled):
    _, clips = bundled
    for name in ("walk", "squat", "wave"):
        q = clips[name]
        frozen = np.repeat(q[:1], 2 * len(q), axis=0)
        f = F.clip_fidelity(frozen, q, DT)
        assert f["joint_speed_ratio"] == 0.0, name
        assert f["pose_error"] > 0.01, name
    walk, squat = clips["walk"], clips["squat"]
    assert F.clip_fidelity(np.repeat(walk[:1], len(walk), axis=0), walk, DT)["root_speed_ratio"] == 0.0
    assert F.clip_fidelity(np.repeat(squat[:1], len(squat), axis=0), squat, DT)["pelvis_range_ratio"] == 0.0


def test_dtw_aligns_a_late_or_slower_copy_where_frame_by_frame_error_does_not(bundled):
    lib, clips = bundled
    k = lib.names.index("walk")
    walk = clips["walk"]
    ref = F.heading_body_positions(walk)
    late = F.heading_body_positions(np.concatenate([np.repeat(walk[:1], 15, axis=0), walk]))
    assert F.dtw_error(late, ref) == pytest.approx(0.0, abs=1e-9)
    assert F.frame_error(late, ref) > 0.05

    from anyskill_cli.envs.observations import qpos_qvel_from_state

    times = np.arange(0.0, float(lib.durations[k]) + 1e-9, 0.7 * DT)  # played at 0.7 times the speed
    slow = F.heading_body_positions(qpos_qvel_from_state(lib.state(np.full(len(times), k), times))[0])
    assert F.dtw_error(slow, ref) < 0.015  # what remains (measured 4.5 mm): frames between the clip's frames
    assert F.frame_error(slow, ref) > 0.05


def test_a_rollout_that_repeats_the_clip_or_covers_its_start_has_no_error(bundled):
    _, clips = bundled
    q = clips["wave"]
    twice = np.concatenate([q, q])  # 10-s rollouts of 4-s clips: the clip is repeated to compare
    assert F.clip_fidelity(twice, q, DT)["pose_error"] == pytest.approx(0.0, abs=1e-9)
    assert F.clip_fidelity(q[:40], q, DT)["pose_error"] == pytest.approx(0.0, abs=1e-9)
    both = np.stack([q, np.repeat(q[:1], len(q), axis=0)], axis=1)  # (T, 2, 35): a faithful env and a frozen one
    f = F.clip_fidelity(both, q, DT)
    assert f["joint_speed_ratio"] == pytest.approx(0.5)
    assert f["pose_error"] == pytest.approx(F.clip_fidelity(both[:, 1], q, DT)["pose_error"] / 2)


def test_standing_motion_scores_a_clip_played_back_1_and_a_held_pose_or_a_fall_0(bundled):
    """standing_motion: the bundled clips played back (looped to 10 s) score about 1, and exactly 1
    at twice the speed (the ratio capped; idle left out as a clip that does not move); a frozen first frame and a played-back clip
    marked fallen both score 0; half the envs fallen, 0.5; only idle, None."""
    lib, clips = bundled
    refs = [clips[n] for n in lib.names]
    per, steps = 2, 300
    qpos = np.stack([F.looped(r, steps) for r in refs for _ in range(per)], axis=1)  # (T, K * per, 35)
    env_clip = np.repeat(np.arange(len(refs)), per)
    up = np.zeros(qpos.shape[:2], dtype=bool)
    assert 0.95 < F.standing_motion(qpos, up, env_clip, refs, DT) <= 1.0
    twice = np.stack([F.looped(r[::2], steps) for r in refs for _ in range(per)], axis=1)
    assert F.standing_motion(twice, up, env_clip, refs, DT) == 1.0
    frozen = np.repeat(qpos[:1], steps, axis=0)
    assert F.standing_motion(frozen, up, env_clip, refs, DT) == pytest.approx(0.0, abs=1e-9)
    down = up.copy()
    down[-1] = True
    assert F.standing_motion(twice, down, env_clip, refs, DT) == 0.0
    half = up.copy()
    half[100, ::per] = True
    assert F.standing_motion(twice, half, env_clip, refs, DT) == pytest.approx(0.5)
    idle = lib.names.index("idle")
    assert F.standing_motion(qpos, up, env_clip, [refs[idle]] + [r[:1] for r in refs[1:]], DT) is None

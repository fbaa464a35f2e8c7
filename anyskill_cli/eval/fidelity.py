"""Motion fidelity: how closely a rollout performs the clip whose latent it acted under.

Pure numpy functions of simulator coordinates at the control rate: qpos (T, 35) = root position
(0:3), root quaternion w, x, y, z (3:7), 28 hinge angles (7:35); rollouts (T, N, 35) for N envs.

- pose error (m): body positions in the heading frame (the root's yaw-only frame, with the root's
  ground-plane position removed and heights kept, so a squat or a fall shows), aligned in time by
  dynamic time warping (cost of a frame pair: the mean Euclidean distance over the 15 bodies) and
  averaged along the optimal path. A rollout is longer than its clip (10 s against 2 to 5 s), and
  DTW pins both ends, so the clip is repeated to the rollout's length first; a rollout that repeats
  the clip, late or slower, scores near 0.
- joint-speed ratio: the rollout's mean absolute DoF velocity over the clip's; a held pose scores
  about 0, a faithful rollout about 1. Only for clips that move (MOVE_JOINT_SPEED): an idle clip's
  joints barely move, and the ratio of one tremor to another says little (measured: 0.007 rad/s for
  the bundled idle, which made a policy's ratio 5, while the other clips' were 0.07 to 0.4).
- root-speed ratio: mean horizontal root speed over the clip's, only for clips that travel
  (TRAVEL_SPEED); else None.
- pelvis-range ratio: the root height's range (max - min) over the clip's, only for clips that go
  down (DOWN_RANGE: squat, jump); else None.
A rollout that falls scores high ratios and a large pose error; read them with the falls.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from anyskill_cli.humanoid import spec

MOVE_JOINT_SPEED = 0.05  # rad/s: a clip whose mean absolute DoF velocity exceeds this moves
TRAVEL_SPEED = 0.2  # m/s: a clip whose mean horizontal root speed exceeds this travels
DOWN_RANGE = 0.10  # m: a clip whose pelvis height spans more than this goes down (squat, jump)
_TINY = 1e-6  # a clip that moves less than this (per unit) gives no ratio


def clip_qpos(lib: Any, dt: float) -> list[np.ndarray]:
    """Each clip of a MotionLibrary as qpos (T_k, 35) at times 0, dt, ... up to its duration."""
    from anyskill_cli.envs.observations import qpos_qvel_from_state

    out = []
    for k in range(lib.num_clips):
        times = np.arange(0.0, float(lib.durations[k]) + 1e-9, dt)
        out.append(qpos_qvel_from_state(lib.state(np.full(len(times), k), times))[0])
    return out


def heading_body_positions(qpos: np.ndarray) -> np.ndarray:
    """(..., 35) -> (..., 15, 3) body positions in the root's heading frame: minus the root's
    ground-plane position, rotated by minus its yaw; heights above the floor kept."""
    from anyskill_cli.envs.observations import body_state, heading_cos_sin, to_heading

    q = np.asarray(qpos, dtype=np.float64)
    flat = q.reshape(-1, q.shape[-1])
    st = body_state(flat, np.zeros((len(flat), 6 + spec.NUM_DOFS)))
    rel = st.body_pos.copy()
    rel[..., :2] -= st.body_pos[:, :1, :2]
    c, s = heading_cos_sin(st.body_rot[:, 0])
    return to_heading(c, s, rel).reshape(*q.shape[:-1], spec.NUM_BODIES, 3)


def pose_costs(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(N, B, 3), (M, B, 3) -> (N, M): mean over the B bodies of the Euclidean distance of frames a_i, b_j."""
    cost = np.zeros((len(a), len(b)))
    for body in range(a.shape[1]):
        # One coordinate at a time: (N, M) temporaries; measured 5x faster than a norm over (N, M, 3).
        sq = np.zeros_like(cost)
        for k in range(3):
            d = a[:, None, body, k] - b[None, :, body, k]
            sq += d * d
        cost += np.sqrt(sq)
    return cost / a.shape[1]


def dtw(cost: np.ndarray) -> tuple[float, np.ndarray]:
    """Dynamic time warping over a cost matrix (N, M): (total cost, optimal path (L, 2) of index pairs
    from (0, 0) to (N-1, M-1), steps of (1, 0), (0, 1) or (1, 1))."""
    c = np.asarray(cost, dtype=np.float64)
    n, m = c.shape
    acc = np.empty((n, m))
    acc[0] = np.cumsum(c[0])
    for i in range(1, n):
        # acc[i, j] = c[i, j] + min(acc[i-1, j-1], acc[i-1, j], acc[i, j-1]). Entering row i at column
        # k (from above or the diagonal) and walking right to j costs enter[k] + S[j] - S[k-1], with S
        # the row's prefix sums, so the row is S + running minimum of (enter - S shifted): no inner loop.
        prev = acc[i - 1]
        enter = prev.copy()
        enter[1:] = np.minimum(prev[1:], prev[:-1])
        s = np.cumsum(c[i])
        acc[i] = s + np.minimum.accumulate(enter - np.concatenate([[0.0], s[:-1]]))
    i, j = n - 1, m - 1
    path = [(i, j)]
    while i or j:
        if i == 0:
            j -= 1
        elif j == 0:
            i -= 1
        else:
            step = int(np.argmin((acc[i - 1, j - 1], acc[i - 1, j], acc[i, j - 1])))  # ties: the diagonal
            i, j = (i - 1, j - 1) if step == 0 else (i - 1, j) if step == 1 else (i, j - 1)
        path.append((i, j))
    return float(acc[-1, -1]), np.array(path[::-1])


def dtw_error(a: np.ndarray, b: np.ndarray) -> float:
    """Mean frame-pair cost (`pose_costs`) along the optimal DTW path of body positions a (N, B, 3), b (M, B, 3)."""
    total, path = dtw(pose_costs(a, b))
    return total / len(path)


def frame_error(a: np.ndarray, b: np.ndarray) -> float:
    """Frame-by-frame error without alignment: mean distance of a_t and b_t over the common length."""
    n = min(len(a), len(b))
    return float(np.linalg.norm(a[:n] - b[:n], axis=-1).mean())


def looped(clip: np.ndarray, length: int) -> np.ndarray:
    """The clip's frames repeated (or cut) to `length` frames."""
    return clip[np.arange(length) % len(clip)]


def joint_speed(qpos: np.ndarray, dt: float) -> float:
    """Mean absolute hinge velocity (rad/s) by finite differences of qpos[:, 7:] (T, 35)."""
    dof = np.asarray(qpos)[:, 7:]
    return float(np.abs(np.diff(dof, axis=0)).mean() / dt) if len(dof) > 1 else float("nan")


def root_speed(qpos: np.ndarray, dt: float) -> float:
    """Mean horizontal root speed (m/s) of qpos (T, 35)."""
    xy = np.asarray(qpos)[:, :2]
    return float(np.linalg.norm(np.diff(xy, axis=0), axis=-1).mean() / dt) if len(xy) > 1 else float("nan")


def standing_motion(qpos: np.ndarray, fallen: np.ndarray, clips: np.ndarray, references: list[np.ndarray],
                    dt: float) -> float | None:
    """How much rollouts move while staying up, in [0, 1]: for each clip that moves
    (MOVE_JOINT_SPEED), the mean over its envs of the joint-speed ratio capped at 1 (faster than
    the clip is no better), 0 for an env that fell (a falling body's joints move fast); the mean of
    that over those clips. A still pose and a fall both score about 0. qpos (T, N, 35), fallen
    (T, N) bool, clips (N,) each env's clip index into references (T_k, 35). None with no moving clip."""
    qpos, clips = np.asarray(qpos), np.asarray(clips)
    speeds = np.abs(np.diff(qpos[:, :, 7:], axis=0)).mean(axis=(0, 2)) / dt  # (N,) `joint_speed` of each env
    speeds[np.asarray(fallen, dtype=bool).any(axis=0)] = 0.0
    scores = []
    for k, ref in enumerate(references):
        clip_speed, mine = joint_speed(ref, dt), clips == k
        if clip_speed > MOVE_JOINT_SPEED and mine.any():
            scores.append(float(np.minimum(speeds[mine] / clip_speed, 1.0).mean()))
    return float(np.mean(scores)) if scores else None


def pelvis_range(qpos: np.ndarray) -> float:
    """Range (m) of the root height over qpos (T, 35)."""
    z = np.asarray(qpos)[:, 2]
    return float(z.max() - z.min())


def _ratio(num: float, den: float) -> float | None:
    r = num / den if den > _TINY else float("nan")
    return float(r) if np.isfinite(r) else None


def clip_fidelity(rollouts: np.ndarray, clip: np.ndarray, dt: float) -> dict[str, float | None]:
    """Fidelity of rollouts (T, N, 35) (or one, (T, 35)) to a clip (M, 35), both at the control step dt;
    each measure is the mean over the N rollouts. None where a ratio is not defined (see module docstring)."""
    r = np.asarray(rollouts, dtype=np.float64)
    r = r[:, None] if r.ndim == 2 else r
    clip = np.asarray(clip, dtype=np.float64)
    ref = heading_body_positions(looped(clip, len(r)))
    envs = [r[:, i] for i in range(r.shape[1])]
    pos = heading_body_positions(r)  # (T, N, 15, 3): one forward-kinematics call for all envs
    error = np.mean([dtw_error(pos[:, i], ref) for i in range(r.shape[1])])
    joints = np.mean([joint_speed(q, dt) for q in envs])
    roots = np.mean([root_speed(q, dt) for q in envs])
    ranges = np.mean([pelvis_range(q) for q in envs])
    clip_joints, clip_root, clip_range = joint_speed(clip, dt), root_speed(clip, dt), pelvis_range(clip)
    return {
        "pose_error": float(error),
        "joint_speed_ratio": _ratio(float(joints), clip_joints) if clip_joints > MOVE_JOINT_SPEED else None,
        "joint_speed_clip": clip_joints,
        "root_speed_ratio": _ratio(float(roots), clip_root) if clip_root > TRAVEL_SPEED else None,
        "root_speed_clip": clip_root,
        "pelvis_range_ratio": _ratio(float(ranges), clip_range) if clip_range > DOWN_RANGE else None,
        "pelvis_range_clip": clip_range,
    }

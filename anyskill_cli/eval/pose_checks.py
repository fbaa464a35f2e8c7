"""Text checks measured from the simulator state, independent of any reward model.

"Raise both arms above the head" is checked by whether both hands are above the head; "squat down
low" by the pelvis height against standing. Pure functions of recorded qpos (T, N, 35); the
first second is left out of shares (the character needs time to get there). Also: a recorded
trajectory as motion clips (`anyskill.motion/1`), so rollouts are evaluated like any motion file.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from anyskill_cli.humanoid import spec

HAND_IDS = (spec.BODY_NAMES.index("right_hand"), spec.BODY_NAMES.index("left_hand"))
STANDING_PELVIS = spec.SPAWN_HEIGHT  # m, the rest pose's root height
SQUAT_PELVIS = 0.70  # m: a pelvis below this is well below standing (about 20 cm lower)


def body_positions(qpos: np.ndarray) -> np.ndarray:
    """(T, N, 35) qpos -> (T, N, 15, 3) world body positions."""
    from anyskill_cli.envs.observations import body_state

    t, n = qpos.shape[:2]
    flat = qpos.reshape(t * n, 35)
    return body_state(flat, np.zeros((t * n, 34))).body_pos.reshape(t, n, spec.NUM_BODIES, 3)


def hands_above_head(body_pos: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """(..., 15, 3) -> (...) bool: both hands higher than the head origin plus `margin` (m)."""
    head = body_pos[..., spec.HEAD_ID, 2]
    return (body_pos[..., HAND_IDS[0], 2] > head + margin) & (body_pos[..., HAND_IDS[1], 2] > head + margin)


def pose_checks(qpos: np.ndarray, fallen: np.ndarray, dt: float, skip_s: float = 1.0) -> dict[str, Any]:
    """Shares over the frames after `skip_s`, over all episodes: both hands above the head, pelvis
    height (mean) and below SQUAT_PELVIS, plus falls. qpos (T, N, 35), fallen (T, N)."""
    pos = body_positions(qpos)
    k = min(int(round(skip_s / dt)), max(0, len(qpos) - 1))
    pos, down = pos[k:], fallen[k:]
    pelvis = pos[..., 0, 2]
    hands = hands_above_head(pos)
    per_ep = hands.mean(0)
    return {
        "episodes": int(qpos.shape[1]), "frames": int(pos.shape[0]), "skip_s": skip_s,
        "hands_above_head": float(hands.mean()),
        "hands_above_head_per_episode": [round(float(x), 3) for x in per_ep],
        "pelvis_height_m": float(pelvis.mean()),
        "pelvis_below_squat": float((pelvis < SQUAT_PELVIS).mean()),
        "standing_pelvis_m": float(STANDING_PELVIS),
        "upright": float(1.0 - down.mean()),
        "fell": int(fallen.any(0).sum()),
    }


def trajectory_to_clips(qpos: np.ndarray, fps: float, meta: dict[str, Any]) -> list[Any]:
    """Each env's (T, 35) qpos as a motion clip (velocities by smoothed differences, contacts by sole height)."""
    from anyskill_cli.envs.observations import body_state
    from anyskill_cli.humanoid.kinematics import lowest_points
    from anyskill_cli.motion.clipfile import from_kinematics

    clips = []
    for i in range(qpos.shape[1]):
        q = qpos[:, i]
        st = body_state(q, np.zeros((len(q), 34)))
        low = lowest_points(st.body_pos, st.body_rot)
        contacts = low[:, list(spec.FOOT_IDS)] < 0.02
        clips.append(from_kinematics(fps, q[:, :3], q[:, 7:], st.body_pos, st.body_rot, contacts,
                                     dict(meta, episode=i)))
    return clips

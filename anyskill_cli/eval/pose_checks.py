"""Text checks measured from the simulator state, independent of any reward model.

"Raise both arms above the head" is checked by whether both hands are above the head; "squat down
low" by the pelvis height against standing; arms out to the sides, arms forward, a bow and hands
on the hips or the head by where the hands, elbows and head are in the body's heading frame. Pure functions of recorded qpos (T, N, 35); the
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
HEAD_CENTRE_M = spec.BODIES[spec.HEAD_ID].geoms[0].pos[2]  # m above the head's origin (the neck), upright
THIGH_IDS = (spec.BODY_NAMES.index("right_thigh"), spec.BODY_NAMES.index("left_thigh"))
ARM_BAND = (-0.25, 0.15)  # m: a hand this far below/above the head origin is at about shoulder height
SIDE_REACH = 0.5  # m: a hand this far out to its side of the pelvis (arms out: 0.72)
FORWARD_REACH = 0.3  # m: a hand this far in front of the pelvis (arms forward: 0.54)
BOW_DEG = 30.0  # degrees: the pelvis-to-head line tipped forward this far from vertical (the bundled bow: 46)
ELBOW_IDS = (spec.BODY_NAMES.index("right_lower_arm"), spec.BODY_NAMES.index("left_lower_arm"))
HIP_BAND = (0.0, 0.28)  # m above the pelvis: a wrist at the waist (hands on hips: 0.14; hanging: -0.05)
HIP_HAND_X = 0.15  # m: a wrist on the hip is no further than this in front of or behind the pelvis
ELBOW_OUT = 0.32  # m: hands on hips hold the elbows this far out to their side (0.40; hanging: 0.21)
ELBOW_TUCK = 0.1  # m: ... and each wrist at least this much nearer the middle than its elbow (0.20)
HEAD_TOUCH = 0.22  # m: a wrist this close to the head sphere's centre is on the head (hands on head: 0.13)


def body_positions(qpos: np.ndarray) -> np.ndarray:
    """(T, N, 35) qpos -> (T, N, 15, 3) world body positions."""
    from anyskill_cli.envs.observations import body_state

    t, n = qpos.shape[:2]
    flat = qpos.reshape(t * n, 35)
    return body_state(flat, np.zeros((t * n, 34))).body_pos.reshape(t, n, spec.NUM_BODIES, 3)


def each_hand_above_head(body_pos: np.ndarray, margin: float = HEAD_CENTRE_M) -> np.ndarray:
    """(..., 15, 3) -> (..., 2) bool, right hand then left: higher than the head origin (the neck)
    plus `margin` (m; by default the head sphere's centre, so arms held out level at shoulder
    height do not count)."""
    return body_pos[..., list(HAND_IDS), 2] > body_pos[..., spec.HEAD_ID, None, 2] + margin


def hands_above_head(body_pos: np.ndarray, margin: float = HEAD_CENTRE_M) -> np.ndarray:
    """(..., 15, 3) -> (...) bool: both hands above the head (`each_hand_above_head`)."""
    return each_hand_above_head(body_pos, margin).all(-1)


def heading_offsets(body_pos: np.ndarray) -> np.ndarray:
    """(..., 15, 3) -> (..., 15, 3): every body's position relative to the pelvis in the heading
    frame (x forward, y to the left, z up), the heading taken from the line between the hips."""
    left = body_pos[..., THIGH_IDS[1], :2] - body_pos[..., THIGH_IDS[0], :2]
    left = left / np.maximum(np.linalg.norm(left, axis=-1, keepdims=True), 1e-9)
    fwd = np.stack([left[..., 1], -left[..., 0]], axis=-1)  # left x up
    rel = body_pos - body_pos[..., :1, :]
    return np.stack([(rel[..., :2] * fwd[..., None, :]).sum(-1), (rel[..., :2] * left[..., None, :]).sum(-1),
                     rel[..., 2]], axis=-1)


def body_poses(body_pos: np.ndarray) -> dict[str, np.ndarray]:
    """(..., 15, 3) -> (...) bools: both arms out to the sides (both hands at about shoulder height,
    each at least SIDE_REACH out on its own side), both arms forward (at shoulder height, at least
    FORWARD_REACH in front, no wider than the shoulders' reach to the side), bowed (the
    pelvis-to-head line at least BOW_DEG forward of vertical, the pelvis above SQUAT_PELVIS), and
    the right or the left hand alone above the head (as `hands_above_head` counts it), both hands
    on the hips (each wrist at the waist beside the pelvis, its elbow out to its side) and both
    hands on the head (each wrist within HEAD_TOUCH of the head sphere's centre)."""
    rel = heading_offsets(body_pos)
    head_z = rel[..., spec.HEAD_ID, 2]
    hands = rel[..., list(HAND_IDS), :]  # right, left
    level = ((hands[..., 2] > head_z[..., None] + ARM_BAND[0]) & (hands[..., 2] < head_z[..., None] + ARM_BAND[1])).all(-1)
    sides = level & (hands[..., 0, 1] < -SIDE_REACH) & (hands[..., 1, 1] > SIDE_REACH)
    forward = level & (hands[..., 0] > FORWARD_REACH).all(-1) & (np.abs(hands[..., 1]) < SIDE_REACH).all(-1)
    head = rel[..., spec.HEAD_ID, :]
    tip = np.degrees(np.arctan2(head[..., 0], np.maximum(head[..., 2], 1e-9)))
    bowed = (tip > BOW_DEG) & (head[..., 2] > 0) & (body_pos[..., 0, 2] > SQUAT_PELVIS)
    above = each_hand_above_head(body_pos)
    outward = np.array([-1.0, 1.0])  # right, left: the sign of y on each hand's own side
    elbow_y, hand_y = rel[..., list(ELBOW_IDS), 1] * outward, hands[..., 1] * outward
    elbows_out = ((elbow_y > ELBOW_OUT) & (hand_y < elbow_y - ELBOW_TUCK)).all(-1)  # bent back in, not a straight arm
    at_waist = ((hands[..., 2] > HIP_BAND[0]) & (hands[..., 2] < HIP_BAND[1]) & (np.abs(hands[..., 0]) < HIP_HAND_X)
                & (hand_y > 0)).all(-1)
    centre = head + np.array([0.0, 0.0, HEAD_CENTRE_M])
    on_head = (np.linalg.norm(hands - centre[..., None, :], axis=-1) < HEAD_TOUCH).all(-1)
    return {"arms_out_to_sides": sides, "arms_forward": forward, "bowed": bowed,
            "right_hand_up": above[..., 0] & ~above[..., 1], "left_hand_up": above[..., 1] & ~above[..., 0],
            "hands_on_hips": at_waist & elbows_out, "hands_on_head": on_head}


def pose_checks(qpos: np.ndarray, fallen: np.ndarray, dt: float, skip_s: float = 1.0) -> dict[str, Any]:
    """Shares over the frames after `skip_s`, over all episodes: both hands above the head, the
    poses of `body_poses`, pelvis height (mean) and below SQUAT_PELVIS, plus falls. qpos (T, N, 35),
    fallen (T, N)."""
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
        **{name: float(v.mean()) for name, v in body_poses(pos).items()},
        "pelvis_height_m": float(pelvis.mean()),
        "pelvis_below_squat": float((pelvis < SQUAT_PELVIS).mean()),
        "standing_pelvis_m": float(STANDING_PELVIS),
        "upright": float(1.0 - down.mean()),
        "fell": int(fallen.any(0).sum()),
    }


def describe(checks: dict[str, Any]) -> str:
    """One line of `pose_checks`' shares: 'hands above head 1.00, arms out 0.00, arms forward 0.00,
    bowed 0.00, right hand up 0.00, left hand up 0.00, hands on hips 0.00, hands on head 0.00,
    pelvis 0.88 m (standing 0.89), fell 0/4' (the body poses where recorded)."""
    parts = [f"hands above head {checks['hands_above_head']:.2f}"]
    for key, label in (("arms_out_to_sides", "arms out"), ("arms_forward", "arms forward"), ("bowed", "bowed"),
                       ("right_hand_up", "right hand up"), ("left_hand_up", "left hand up"),
                       ("hands_on_hips", "hands on hips"), ("hands_on_head", "hands on head")):
        if key in checks:
            parts.append(f"{label} {checks[key]:.2f}")
    parts.append(f"pelvis {checks['pelvis_height_m']:.2f} m (standing {checks['standing_pelvis_m']:.2f})")
    parts.append(f"fell {checks['fell']}/{checks['episodes']}")
    return ", ".join(parts)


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

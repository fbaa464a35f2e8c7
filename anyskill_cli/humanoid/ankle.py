"""The ankle strategy: the simplest balance feedback people use, as changes to the ankles' PD targets.

The ankles' pitch and roll targets move in proportion to how far the centre of mass is from the
middle of the soles that touch the floor, and to how fast it moves, in the heading frame. A
positive ankle pitch points the toes down, which pushes the centre of pressure forward and the
body back; roll does the same sideways with the opposite sign. With no foot on the floor (flight)
nothing changes.

The balance teacher (llc/balance.py) adds it to a clip's pose; an env with `feedback_kp` or
`feedback_kd` set (envs/base.py) adds it to every action it is given, so that a controller's
actions are the targets before the feedback.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from anyskill_cli.humanoid import kinematics, spec

ANKLE_PITCH = [spec.DOF_NAMES.index(f"{s}_ankle_y") for s in ("right", "left")]
ANKLE_ROLL = [spec.DOF_NAMES.index(f"{s}_ankle_x") for s in ("right", "left")]
ANKLES = ANKLE_PITCH + ANKLE_ROLL  # the joints the feedback moves
SOLE_CONTACT_M = 0.03  # a foot whose lowest point is below this supports the body


def support_weights(low: np.ndarray, band: float) -> np.ndarray:
    """How much each foot supports the body (..., 2) in [0, 1], from its lowest point's height (m).

    With `band` 0 a foot supports fully below SOLE_CONTACT_M and not at all above it. In a walk
    the support centre then jumps by half a stride whenever a foot lifts or lands, and the
    feedback with it (over a radian at the teacher's gains): a target no smooth function of the
    state can follow. A band makes the weight fall linearly from 1 to 0 over `band` metres
    centred on SOLE_CONTACT_M, so centre and targets move continuously; a foot flat on the floor
    still weighs 1, which leaves standing clips' labels as they were."""
    if band <= 0:
        return (low < SOLE_CONTACT_M).astype(np.float64)
    return np.clip(0.5 + (SOLE_CONTACT_M - low) / band, 0.0, 1.0)


def ankle_feedback(st: Any, kp: float, kd: float, band: float = 0.0) -> np.ndarray:
    """(n, 28) changes to the PD targets (rad), zero but at the ankles' pitch and roll: `kp` rad per m
    of centre-of-mass offset from the support centre and `kd` rad per m/s of its velocity, from body
    states `st` (envs.observations.BodyState); `band` as in `support_weights`."""
    com = kinematics.centre_of_mass(st.body_pos, st.body_rot)
    vel = kinematics.centre_of_mass_velocity(st.body_rot, st.body_lin_vel, st.body_ang_vel)
    feet = list(spec.FOOT_IDS)
    sole = st.body_pos[:, feet] + np.einsum("nfij,j->nfi", st.body_rot[:, feet], spec.FOOT_BOX_CENTER)
    weight = support_weights(kinematics.lowest_points(st.body_pos, st.body_rot)[:, feet], band)
    n_touch = weight.sum(1)
    centre = np.einsum("nf,nfi->ni", weight, sole) / np.maximum(n_touch, 1e-9)[:, None]
    fwd = st.body_rot[:, 0, :2, 0]
    fwd = fwd / np.maximum(np.linalg.norm(fwd, axis=-1, keepdims=True), 1e-9)
    left = np.stack([-fwd[:, 1], fwd[:, 0]], axis=-1)
    err, v = com[:, :2] - centre[:, :2], vel[:, :2]
    pitch = kp * np.sum(err * fwd, -1) + kd * np.sum(v * fwd, -1)
    roll = -(kp * np.sum(err * left, -1) + kd * np.sum(v * left, -1))
    on = np.minimum(n_touch, 1.0)  # 1 with a foot down; fades to 0 as the last one lifts
    out = np.zeros((len(com), spec.NUM_DOFS))
    out[:, ANKLE_PITCH] = (on * pitch)[:, None]
    out[:, ANKLE_ROLL] = (on * roll)[:, None]
    return out

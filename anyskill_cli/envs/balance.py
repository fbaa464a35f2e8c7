"""Ankle feedback: the simplest balance rule people use (the ankle strategy), on PD targets.

Held by the PD servos alone, most clip frames fall within 1-2 s: the joints sag under gravity
and nothing moves the centre of mass back over the feet. The ankle strategy moves the ankles'
pitch and roll targets in proportion to how far the centre of mass is from the middle of the
soles that touch the floor, and to how fast it moves, in the heading frame. With gains of 6 rad/m
and 1 rad/(m/s), every frame of the bundled squat and raise_arms stood for 10 s, held or replayed
(3 of 8 and 5 of 8 stood under the servos alone).

Two users: the low-level controller's teacher (`llc/teacher.py`) adds it to a clip's pose, and
the env adds it to every action when `EnvConfig.ankle_feedback_kp` is above 0 (a reflex under
the controller, so that the controller itself need only give the pose).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anyskill_cli.envs.observations import BodyState
from anyskill_cli.humanoid import kinematics, spec

ANKLE_PITCH = [spec.DOF_NAMES.index(f"{s}_ankle_y") for s in ("right", "left")]
ANKLE_ROLL = [spec.DOF_NAMES.index(f"{s}_ankle_x") for s in ("right", "left")]
SOLE_CONTACT_M = 0.03  # a foot whose lowest point is below this supports the body


@dataclass
class BalanceGains:
    kp: float = 6.0  # rad of ankle target per m of centre-of-mass offset
    kd: float = 1.0  # rad per m/s of centre-of-mass velocity


def balance_targets(dof: np.ndarray, st: BodyState, gains: BalanceGains) -> np.ndarray:
    """PD targets (n, 28): `dof` with the ankle strategy added (module doc), in range.

    A positive ankle pitch points the toes down, which pushes the centre of pressure forward and
    the body back; roll does the same sideways with the opposite sign. With no foot on the floor
    (flight) the targets are unchanged."""
    com = kinematics.centre_of_mass(st.body_pos, st.body_rot)
    vel = kinematics.centre_of_mass_velocity(st.body_rot, st.body_lin_vel, st.body_ang_vel)
    feet = list(spec.FOOT_IDS)
    sole = st.body_pos[:, feet] + np.einsum("nfij,j->nfi", st.body_rot[:, feet], spec.FOOT_BOX_CENTER)
    touching = kinematics.lowest_points(st.body_pos, st.body_rot)[:, feet] < SOLE_CONTACT_M
    weight = touching.astype(np.float64)
    n_touch = weight.sum(1)
    centre = np.einsum("nf,nfi->ni", weight, sole) / np.maximum(n_touch, 1.0)[:, None]
    fwd = st.body_rot[:, 0, :2, 0]
    fwd = fwd / np.maximum(np.linalg.norm(fwd, axis=-1, keepdims=True), 1e-9)
    left = np.stack([-fwd[:, 1], fwd[:, 0]], axis=-1)
    err, v = com[:, :2] - centre[:, :2], vel[:, :2]
    pitch = gains.kp * np.sum(err * fwd, -1) + gains.kd * np.sum(v * fwd, -1)
    roll = -(gains.kp * np.sum(err * left, -1) + gains.kd * np.sum(v * left, -1))
    on = n_touch > 0
    out = dof.copy()
    out[:, ANKLE_PITCH] += np.where(on, pitch, 0.0)[:, None]
    out[:, ANKLE_ROLL] += np.where(on, roll, 0.0)[:, None]
    return np.clip(out, spec.DOF_LOWER, spec.DOF_UPPER)

"""The 15-body, 28-DoF humanoid as data (docs/method.md section 2).

Body order here is the body index everywhere (observations, motion files). Each 3-DoF joint is
three hinges x -> y -> z on one body (intrinsic Euler angles, the MuJoCo hinge chain); elbows and
knees are one hinge about y. Units: metres, kilograms, radians (ranges are stored in degrees in the
table and converted once below).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Geom:
    kind: str  # "sphere" | "capsule" | "box"
    size: tuple[float, ...]  # sphere (r,), capsule (r,), box half-extents (x, y, z)
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    fromto: tuple[float, ...] | None = None  # capsule end points in the body frame

    @property
    def volume(self) -> float:
        r = self.size[0]
        if self.kind == "sphere":
            return 4.0 / 3.0 * np.pi * r**3
        if self.kind == "capsule":
            length = float(np.linalg.norm(np.subtract(self.fromto[3:], self.fromto[:3])))
            return 4.0 / 3.0 * np.pi * r**3 + np.pi * r**2 * length
        hx, hy, hz = self.size
        return 8 * hx * hy * hz

    @property
    def centre(self) -> np.ndarray:
        """Centre of mass (3,) in the body frame (uniform density)."""
        if self.kind == "capsule":
            return 0.5 * (np.array(self.fromto[:3]) + np.array(self.fromto[3:]))
        return np.array(self.pos, dtype=np.float64)


@dataclass(frozen=True)
class Body:
    name: str
    parent: int  # -1 for the root
    offset: tuple[float, float, float]
    mass: float
    geoms: tuple[Geom, ...]
    joint: str | None  # joint name (prefix of its hinges) or None (root free joint / welded)
    axes: str = ""  # "xyz" for 3-DoF, "y" for 1-DoF, "" for none
    range_deg: tuple[tuple[float, float], ...] = ()
    kp: float = 0.0
    kd: float = 0.0
    torque: float = 0.0


def _arm(side: str, sign: float, first: int) -> list[Body]:
    """Upper arm (child of the torso, index `first`), lower arm and hand."""
    if side == "right":
        shoulder = ((-180, 45), (-180, 60), (-90, 90))
    else:
        shoulder = ((-45, 180), (-180, 60), (-90, 90))
    return [
        Body(f"{side}_upper_arm", 1, (-0.024, sign * 0.1831, 0.2435), 1.5,
             (Geom("capsule", (0.045,), fromto=(0, 0, -0.05, 0, 0, -0.23)),),
             f"{side}_shoulder", "xyz", shoulder, 400, 40, 100),
        Body(f"{side}_lower_arm", first, (0, 0, -0.2748), 1.0,
             (Geom("capsule", (0.04,), fromto=(0, 0, -0.0525, 0, 0, -0.1875)),),
             f"{side}_elbow", "y", ((-160, 0),), 300, 30, 70),
        Body(f"{side}_hand", first + 1, (0, 0, -0.2589), 0.5, (Geom("sphere", (0.04,)),), None),
    ]


def _leg(side: str, sign: float, first: int) -> list[Body]:
    """Thigh (child of the pelvis, index `first`), shin and foot."""
    hip = ((-60, 15), (-140, 60), (-60, 35)) if side == "right" else ((-15, 60), (-140, 60), (-35, 60))
    return [
        Body(f"{side}_thigh", 0, (0, sign * 0.0849, 0), 4.5,
             (Geom("capsule", (0.055,), fromto=(0, 0, -0.06, 0, 0, -0.36)),),
             f"{side}_hip", "xyz", hip, 500, 50, 200),
        Body(f"{side}_shin", first, (0, 0, -0.4215), 3.0,
             (Geom("capsule", (0.05,), fromto=(0, 0, -0.045, 0, 0, -0.355)),),
             f"{side}_knee", "y", ((0, 160),), 500, 50, 150),
        Body(f"{side}_foot", first + 1, (0, 0, -0.4099), 1.0,
             (Geom("box", (0.0885, 0.045, 0.0275), pos=(0.045, 0, -0.0225)),),
             f"{side}_ankle", "xyz", ((-30, 30), (-55, 55), (-40, 40)), 400, 40, 90),
    ]


BODIES: tuple[Body, ...] = tuple(
    [
        Body("pelvis", -1, (0, 0, 0), 10.0,
             (Geom("sphere", (0.09,), pos=(0, 0, 0.07)), Geom("sphere", (0.07,), pos=(0, 0, 0.205))), None),
        Body("torso", 0, (0, 0, 0.2362), 12.0,
             (Geom("sphere", (0.11,), pos=(0, 0, 0.12)),
              Geom("capsule", (0.045,), fromto=(-0.006, -0.0458, 0.2288, -0.0168, -0.1282, 0.2376)),
              Geom("capsule", (0.045,), fromto=(-0.006, 0.0458, 0.2288, -0.0168, 0.1282, 0.2376))),
             "abdomen", "xyz", ((-60, 60), (-60, 90), (-50, 50)), 1000, 100, 200),
        Body("head", 1, (0, 0, 0.2239), 3.9, (Geom("sphere", (0.095,), pos=(0, 0, 0.175)),),
             "neck", "xyz", ((-50, 50), (-40, 60), (-45, 45)), 100, 10, 50),
    ]
    + _arm("right", -1.0, 3)
    + _arm("left", 1.0, 6)
    + _leg("right", -1.0, 9)
    + _leg("left", 1.0, 12)
)
BODY_NAMES: tuple[str, ...] = tuple(b.name for b in BODIES)
NUM_BODIES = len(BODIES)
PARENTS = np.array([b.parent for b in BODIES])
OFFSETS = np.array([b.offset for b in BODIES], dtype=np.float64)

# DoF table: one entry per hinge, in MuJoCo qpos order (body order, then x, y, z).
DOF_NAMES: tuple[str, ...] = tuple(f"{b.joint}_{a}" for b in BODIES for a in b.axes)
DOF_BODY = np.array([i for i, b in enumerate(BODIES) for _ in b.axes])
DOF_AXIS = np.array(["xyz".index(a) for b in BODIES for a in b.axes])
DOF_LOWER = np.deg2rad([r[0] for b in BODIES for r in b.range_deg])
DOF_UPPER = np.deg2rad([r[1] for b in BODIES for r in b.range_deg])
DOF_KP = np.array([b.kp for b in BODIES for _ in b.axes], dtype=np.float64)
DOF_KD = np.array([b.kd for b in BODIES for _ in b.axes], dtype=np.float64)
DOF_TORQUE = np.array([b.torque for b in BODIES for _ in b.axes], dtype=np.float64)
NUM_DOFS = len(DOF_NAMES)

# Bodies with a joint, in order: (body index, first dof index, number of dofs).
JOINT_BODIES: tuple[tuple[int, int, int], ...] = tuple(
    (i, int(np.flatnonzero(DOF_BODY == i)[0]), len(b.axes)) for i, b in enumerate(BODIES) if b.axes
)
BALL_BODIES = tuple(i for i, s, n in JOINT_BODIES if n == 3)  # 8 three-hinge joints
HINGE_BODIES = tuple(i for i, s, n in JOINT_BODIES if n == 1)  # elbows and knees

KEY_BODIES = ("right_hand", "left_hand", "right_foot", "left_foot")
KEY_BODY_IDS = tuple(BODY_NAMES.index(n) for n in KEY_BODIES)
FOOT_IDS = (BODY_NAMES.index("right_foot"), BODY_NAMES.index("left_foot"))
HEAD_ID = BODY_NAMES.index("head")

SPAWN_HEIGHT = 0.89  # root height at reset (soles about 0.88 m below the pelvis origin)
ARMATURE = 0.015
TOTAL_MASS = float(sum(b.mass for b in BODIES))
MASSES = np.array([b.mass for b in BODIES])
# Each body's centre of mass in its own frame: its geoms' centres weighted by volume (the MJCF
# gives every geom the body's mass in proportion to its volume).
BODY_COM = np.array([
    sum(g.volume * g.centre for g in b.geoms) / sum(g.volume for g in b.geoms) if b.geoms else np.zeros(3)
    for b in BODIES
])

# Where the sole is, below the ankle (foot body origin) in the foot frame.
FOOT_BOX_CENTER = np.array(BODIES[FOOT_IDS[0]].geoms[0].pos)
FOOT_BOX_HALF = np.array(BODIES[FOOT_IDS[0]].geoms[0].size)


def action_scale_offset() -> tuple[np.ndarray, np.ndarray]:
    """PD target = offset + scale * a for a in [-1, 1] (docs/method.md section 4).

    3-DoF joints: offset 0, scale = min(pi, 1.2 * largest |limit| of the joint).
    1-DoF joints: centred on the range midpoint with half-width 0.7 * (upper - lower).
    """
    scale = np.zeros(NUM_DOFS)
    offset = np.zeros(NUM_DOFS)
    for body, start, n in JOINT_BODIES:
        sl = slice(start, start + n)
        if n == 3:
            lim = max(np.abs(DOF_LOWER[sl]).max(), np.abs(DOF_UPPER[sl]).max())
            scale[sl] = min(np.pi, 1.2 * lim)
        else:
            offset[sl] = 0.5 * (DOF_UPPER[sl] + DOF_LOWER[sl])
            scale[sl] = 0.7 * (DOF_UPPER[sl] - DOF_LOWER[sl])
    return scale, offset


def action_pose(action: np.ndarray) -> np.ndarray:
    """The PD targets (..., 28) of actions (..., 28) (clipped to [-1, 1]): `pose_action`'s inverse."""
    scale, offset = action_scale_offset()
    return offset + scale * np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)


def pose_action(dof_pos: np.ndarray) -> np.ndarray:
    """The actions (..., 28) whose PD targets are the DoF positions `dof_pos` (clipped to [-1, 1])."""
    scale, offset = action_scale_offset()
    return np.clip((np.asarray(dof_pos, dtype=np.float64) - offset) / scale, -1.0, 1.0)

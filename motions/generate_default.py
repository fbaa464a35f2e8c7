"""Write the bundled default clips (motions/default/*.bvh): keyframed motions made by this project.

The CMU and Bandai-Namco data cannot be redistributed, so the quickstart and tests use these.
They are procedural (sines, smooth steps and planar leg kinematics that keep planted feet still),
in a MotionBuilder-style BVH skeleton (y up, centimetres, 30 fps). Run `python motions/generate_default.py`
to regenerate them; the output is deterministic.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np

FPS = 30
OUT = Path(__file__).resolve().parent / "default"
THIGH, SHIN, ANKLE_H = 42.0, 41.0, 8.0  # cm
HIP_W = 9.0
HIPS_Y = THIGH + SHIN + ANKLE_H  # standing hips height

# name, parent, offset (cm), channels: rest pose has the arms hanging and legs straight.
JOINTS = [
    ("Hips", None, (0, HIPS_Y, 0)),
    ("Spine", "Hips", (0, 10, 0)), ("Spine1", "Spine", (0, 14, 0)), ("Neck", "Spine1", (0, 22, 0)), ("Head", "Neck", (0, 8, 0)),
    ("LeftShoulder", "Spine1", (4, 18, 0)), ("LeftArm", "LeftShoulder", (13, 0, 0)), ("LeftForeArm", "LeftArm", (0, -28, 0)), ("LeftHand", "LeftForeArm", (0, -26, 0)),
    ("RightShoulder", "Spine1", (-4, 18, 0)), ("RightArm", "RightShoulder", (-13, 0, 0)), ("RightForeArm", "RightArm", (0, -28, 0)), ("RightHand", "RightForeArm", (0, -26, 0)),
    ("LeftUpLeg", "Hips", (HIP_W, 0, 0)), ("LeftLeg", "LeftUpLeg", (0, -THIGH, 0)), ("LeftFoot", "LeftLeg", (0, -SHIN, 0)), ("LeftToeBase", "LeftFoot", (0, -ANKLE_H + 2, 12)),
    ("RightUpLeg", "Hips", (-HIP_W, 0, 0)), ("RightLeg", "RightUpLeg", (0, -THIGH, 0)), ("RightFoot", "RightLeg", (0, -SHIN, 0)), ("RightToeBase", "RightFoot", (0, -ANKLE_H + 2, 12)),
]
END_SITES = {"Head": (0, 18, 0), "LeftHand": (0, -8, 0), "RightHand": (0, -8, 0), "LeftToeBase": (0, 0, 5), "RightToeBase": (0, 0, 5)}
NAMES = [j[0] for j in JOINTS]


def smooth(x: float) -> float:
    x = min(max(x, 0.0), 1.0)
    return x * x * (3 - 2 * x)


def pose(**rot) -> dict:
    """Per-joint (z, x, y) rotations in degrees; the hips also carry a position."""
    return rot


def leg(flex: float, knee: float) -> tuple[float, float]:
    """Planar leg: ankle (forward, up) relative to the hip for hip flexion and knee bend (degrees)."""
    a = math.radians(flex)
    b = math.radians(flex - knee)
    return THIGH * math.sin(a) + SHIN * math.sin(b), -(THIGH * math.cos(a) + SHIN * math.cos(b))


def legs_planted(flex: float, knee: float) -> dict:
    """Hips height and ankle rotation that keep a flat foot on the floor under this leg pose."""
    fwd, up = leg(flex, knee)
    return {"height": -up + ANKLE_H, "back": fwd, "ankle": flex - knee}


def idle(t: float) -> dict:
    b = math.sin(2 * math.pi * t / 3.5)
    return {
        "Hips": (0, 0, 0), "pos": (0.5 * math.sin(2 * math.pi * t / 5), HIPS_Y + 0.4 * b, 0),
        "Spine": (0, 1.5 * b, 0), "Neck": (0, -1.0 * b, 3 * math.sin(2 * math.pi * t / 6)),
        "LeftArm": (6 + 1.5 * b, 0, 0), "RightArm": (-6 - 1.5 * b, 0, 0),
        "LeftForeArm": (0, -10, 0), "RightForeArm": (0, -10, 0),
    }


WALK_PERIOD = 1.1  # s per stride (two steps)
WALK_STANCE = 0.6  # share of the stride a foot is planted: 10% double support at each step
WALK_HALF_STEP = 26.0  # cm: the planted ankle goes from this far in front of the hip to this far behind
WALK_LIFT = 9.0  # cm: the swinging foot's highest lift above the floor
WALK_SPEED = 2 * WALK_HALF_STEP / (WALK_STANCE * WALK_PERIOD)  # cm/s: the planted foot's speed back
WALK_LEG = 0.997 * (THIGH + SHIN)  # hip-to-ankle distance of the straightest leg (knee bent 9 degrees)
WALK_BOB = 2.0  # cm: half the hips' rise and fall (about 2.6 m/s^2 at the top and bottom)


def _walk_ankle(u: float) -> tuple[float, float, float | None]:
    """Ankle forward offset from the hip (cm), lift above its planted height (cm) and how far
    through its swing the foot is (0-1; None while planted), at phase u of its stride (planted first)."""
    u %= 1.0
    if u < WALK_STANCE:  # planted: moves back at the walking speed, so it stays still on the floor
        return WALK_HALF_STEP * (1 - 2 * u / WALK_STANCE), 0.0, None
    s = (u - WALK_STANCE) / (1 - WALK_STANCE)  # swing: a cubic from behind to in front whose speed
    # at both ends is the planted foot's (it leaves and meets the floor without sliding)
    m = -2 * WALK_HALF_STEP * (1 - WALK_STANCE) / WALK_STANCE  # d(offset)/ds of a planted foot
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    x = -WALK_HALF_STEP * h00 + m * h10 + WALK_HALF_STEP * h01 + m * h11
    return x, WALK_LIFT * math.sin(math.pi * s), s  # lifted at once: no dragging toe


def _leg_ik(x: float, y: float) -> tuple[float, float]:
    """Hip flexion and knee bend (degrees) that put the ankle at (forward x, up y) from the hip."""
    d = min(math.hypot(x, y), 0.999 * (THIGH + SHIN))
    knee = math.pi - math.acos((THIGH**2 + SHIN**2 - d * d) / (2 * THIGH * SHIN))
    thigh = math.acos((THIGH**2 + d * d - SHIN**2) / (2 * THIGH * d))  # between thigh and hip-ankle line
    return math.degrees(math.atan2(x, -y) + thigh), math.degrees(knee)


def _walk_reach(u: float) -> float:
    """The highest the hips can be at stride phase u: every planted ankle on the floor, the swinging
    one at its lift."""
    return min(math.sqrt(WALK_LEG**2 - x * x) + lift for x, lift, _ in (_walk_ankle(u), _walk_ankle(u + 0.5)))


def _walk_bob(u: float) -> float:
    """The hips' rise and fall (cm): two per stride, lowest in the middle of each double support."""
    return -WALK_BOB * math.cos(4 * math.pi * (u - (1 - WALK_STANCE) / 4))


_WALK_BOB_OFFSET = min(_walk_reach(k / 600) - _walk_bob(k / 600) for k in range(600))


def _walk_height(t: float) -> float:
    """Hips height: a smooth rise and fall, as high as it can be while every leg reaches its ankle."""
    return _walk_bob(t / WALK_PERIOD) + _WALK_BOB_OFFSET + ANKLE_H


WALK_STAND = 0.6  # s standing still at the start and at the end of the walk
WALK_DURATION = 6.6  # s: standing, a stride speeding up, steady walking, a stride slowing down, standing


def walk_speed(t: float, duration: float = WALK_DURATION) -> float:
    """Share of the full walking speed at time t: 0 while standing, rising smoothly to 1 over one
    stride after WALK_STAND, and falling back to 0 over the last stride before the final stand."""
    return smooth((t - WALK_STAND) / WALK_PERIOD) - smooth((t - (duration - WALK_STAND - WALK_PERIOD)) / WALK_PERIOD)


@functools.cache
def walk_frames(duration: float = WALK_DURATION) -> tuple[dict, ...]:
    """The walk's poses at FPS: it starts and stops, standing, with the steady gait (cadence, stance
    share, lift, arm swing) in between.

    Feet are placed in the world: a planted foot stays where it landed, at the hips' position halfway
    through its stance (which is where the steady gait puts it), so steps lengthen from nothing as the
    body speeds up and shorten to nothing as it stops. The swinging foot moves between footholds on a
    cubic with zero speed at both ends and lifts in proportion to its step (fully from half a
    stride on). The hips are as high as the steady gait's bob, blended with standing by the speed,
    wherever both legs can reach their feet."""
    grid = np.arange(0.0, duration + 2 * WALK_PERIOD, 1 / 600)
    speed = np.array([walk_speed(g, duration) for g in grid])
    travelled = np.concatenate([[0.0], np.cumsum((speed[1:] + speed[:-1]) / 2 * np.diff(grid))]) * WALK_SPEED

    def hip_x(t: float) -> float:
        return float(np.interp(t, grid, travelled))

    def phase(t: float) -> float:  # stride phase of the left foot: 0.1 at the start, both feet planted
        return (t - WALK_STAND) / WALK_PERIOD + 0.1

    def foot(t: float, shift: float) -> tuple[float, float, float | None]:
        """World forward position (cm), lift (cm) and swing progress (None when planted) of a foot."""
        u = phase(t) + shift
        k = math.floor(u)

        def hold(j: int) -> float:  # foothold of the stance that starts at phase j
            a = (j - 0.1 - shift) * WALK_PERIOD + WALK_STAND
            b = (j + WALK_STANCE - 0.1 - shift) * WALK_PERIOD + WALK_STAND
            return 0.0 if a <= WALK_STAND + 1e-9 else hip_x((a + b) / 2)

        if u - k < WALK_STANCE:
            return hold(k), 0.0, None
        s = (u - k - WALK_STANCE) / (1 - WALK_STANCE)
        f0, f1 = hold(k), hold(k + 1)
        lift = WALK_LIFT * min(1.0, 2 * abs(f1 - f0) / (WALK_SPEED * WALK_PERIOD)) * math.sin(math.pi * s)
        return f0 + (f1 - f0) * (3 * s * s - 2 * s**3), lift, s

    def reach(t: float) -> float:  # the highest the hips can be with every leg reaching its foot
        heights = []
        for shift in (0.0, 0.5):
            x, lift, _ = foot(t, shift)
            x -= hip_x(t)
            heights.append(math.sqrt(max(WALK_LEG**2 - x * x, 0.0)) + lift)
        return min(heights) + ANKLE_H

    times = np.arange(round(duration * FPS)) / FPS
    s_t = np.array([walk_speed(t, duration) for t in times])
    want = np.array([(1 - s) * HIPS_Y + s * _walk_height(t - WALK_STAND + 0.1 * WALK_PERIOD) for t, s in zip(times, s_t)])
    cap = np.array([reach(t) for t in times])
    h = np.minimum(want, cap)
    box = np.ones(7) / 7  # smooth the reach limit's corners over 0.2 s, then keep every leg reaching
    h = np.minimum(np.convolve(np.pad(h, 3, mode="edge"), box, mode="valid"), cap)

    def pose(i: int) -> dict:
        t, s = times[i], s_t[i]
        ph = 2 * math.pi * (phase(t) - 0.1)
        out = {"Hips": (0, 0, 4 * s * math.sin(ph)), "pos": (0, h[i], hip_x(t))}
        for side, sign, shift in (("Left", 1, 0.0), ("Right", -1, 0.5)):
            x, lift, swing = foot(t, shift)
            flex, knee = _leg_ik(x - hip_x(t), -(h[i] - ANKLE_H - lift))
            toes = 0.0 if swing is None else 10 * min(1.0, lift / WALK_LIFT * 2) * math.sin(math.pi * swing)
            out[f"{side}UpLeg"] = (0, -flex, 0)
            out[f"{side}Leg"] = (0, knee, 0)
            out[f"{side}Foot"] = (0, flex - knee + toes, 0)  # flat when planted, toes up in the swing
            arm = ph + 2 * math.pi * shift  # arms swing against the legs, as far as the speed
            out[f"{side}Arm"] = (sign * (6 + s), -18 * s * math.cos(arm), 0)
            out[f"{side}ForeArm"] = (0, -10 - s * (10 + 8 * max(0.0, math.cos(arm))), 0)
        out["Spine"] = (0, 3 * s, -3 * s * math.sin(ph))
        return out

    return tuple(pose(i) for i in range(len(times)))


def walk(t: float) -> dict:
    """The walk at time t (a frame of `walk_frames`)."""
    return walk_frames()[round(t * FPS)]


def raise_arms(t: float) -> dict:
    up = smooth((t - 0.4) / 1.0) - smooth((t - 2.6) / 1.0)
    return {
        "Hips": (0, 0, 0), "pos": (0, HIPS_Y, 0), "Spine": (0, -4 * up, 0),
        "LeftArm": (6 + 4 * up, -165 * up, 0), "RightArm": (-6 - 4 * up, -165 * up, 0),
        "LeftForeArm": (0, -10 * (1 - up), 0), "RightForeArm": (0, -10 * (1 - up), 0), "Neck": (0, -10 * up, 0),
    }


def wave(t: float) -> dict:
    up = smooth((t - 0.3) / 0.7) - smooth((t - 3.4) / 0.6)
    w = math.sin(2 * math.pi * 1.8 * t) * smooth((t - 0.9) / 0.3) * (1 - smooth((t - 3.2) / 0.3))
    return {
        "Hips": (0, 0, 0), "pos": (0, HIPS_Y, 0),
        "RightArm": (-140 * up, -20 * up, 0), "RightForeArm": (25 * w * up, -70 * up, 0),
        "LeftArm": (6, 0, 0), "LeftForeArm": (0, -12, 0), "Neck": (0, 0, -12 * up),
    }


def squat(t: float) -> dict:
    d = smooth((t - 0.4) / 1.2) - smooth((t - 2.4) / 1.2)
    # The shins lean 40 degrees at the bottom and the arms reach forward, so the centre of mass stays
    # over the feet (within 1 cm behind the ankle to 7 cm in front of it, the foot reaching from 4 cm
    # behind to 13 cm in front): a squat that can be held in physics.
    flex, knee = 85 * d, 125 * d
    lp = legs_planted(flex, knee)
    out = {"Hips": (0, 20 * d, 0), "pos": (0, lp["height"], -lp["back"]), "Spine": (0, 15 * d, 0), "Spine1": (0, 10 * d, 0)}
    for side, sign in (("Left", 1), ("Right", -1)):
        out[f"{side}UpLeg"] = (0, -flex - 20 * d, 0)  # the pelvis tilt (hips x) is undone at the hip
        out[f"{side}Leg"] = (0, knee, 0)
        out[f"{side}Foot"] = (0, lp["ankle"], 0)
        out[f"{side}Arm"] = (sign * 8, -100 * d, 0)
        out[f"{side}ForeArm"] = (0, -10, 0)
    out["Neck"] = (0, -25 * d, 0)
    return out


def jump(t: float) -> dict:
    g = 981.0
    t_off, flight = 1.0, 0.5  # take-off time (s), flight time (s)
    crouch = smooth((t - 0.2) / 0.6) * (1 - smooth((t - 0.8) / 0.2)) + smooth((t - t_off - flight) / 0.1) * (1 - smooth((t - 1.6) / 0.6))
    flex, knee = 60 * crouch, 90 * crouch
    lp = legs_planted(flex, knee)
    rise = 0.0
    if t_off <= t <= t_off + flight:
        s = t - t_off
        rise = 0.5 * g * flight * s - 0.5 * g * s * s  # ballistic: v0 = g * flight / 2
    out = {"Hips": (0, 15 * crouch, 0), "pos": (0, lp["height"] + rise, -lp["back"]), "Spine": (0, 10 * crouch, 0)}
    arms = -60 * crouch + (-150 * smooth((t - 0.85) / 0.2) * (1 - smooth((t - 1.45) / 0.4)))
    for side, sign in (("Left", 1), ("Right", -1)):
        air = smooth((t - t_off + 0.05) / 0.1) * (1 - smooth((t - t_off - flight + 0.05) / 0.1))  # legs extend in flight
        out[f"{side}UpLeg"] = (0, -flex - 15 * crouch - 10 * air, 0)
        out[f"{side}Leg"] = (0, knee + 20 * air, 0)
        out[f"{side}Foot"] = (0, lp["ankle"] + 25 * air, 0)
        out[f"{side}Arm"] = (sign * 8, arms, 0)
        out[f"{side}ForeArm"] = (0, -15, 0)
    return out


def arms_sides(t: float) -> dict:
    """Both arms raised out to the sides to shoulder height, held, and lowered (a T)."""
    up = smooth((t - 0.4) / 0.9) - smooth((t - 2.6) / 0.9)
    return {
        "Hips": (0, 0, 0), "pos": (0, HIPS_Y, 0),
        "LeftArm": (6 + 76 * up, 0, 0), "RightArm": (-6 - 76 * up, 0, 0),
        "LeftForeArm": (0, -10 * (1 - up), 0), "RightForeArm": (0, -10 * (1 - up), 0),
    }


def reach_forward(t: float) -> dict:
    """Both arms raised straight forward to shoulder height, held, and lowered; the hips move back
    a little so the centre of mass stays over the feet."""
    up = smooth((t - 0.4) / 0.9) - smooth((t - 2.6) / 0.9)
    flex = 6.0 * up  # the legs lean back from the ankles (degrees)
    lp = legs_planted(flex, 0.0)
    out = {"Hips": (0, 0, 0), "pos": (0, lp["height"], -lp["back"]), "Spine": (0, 4 * up, 0)}
    for side, sign in (("Left", 1), ("Right", -1)):
        out[f"{side}UpLeg"] = (0, -flex, 0)
        out[f"{side}Foot"] = (0, lp["ankle"], 0)
        out[f"{side}Arm"] = (sign * 6 * (1 - up), -88 * up, 0)
        out[f"{side}ForeArm"] = (0, -10 * (1 - up), 0)
    return out


def bow(t: float) -> dict:
    """A bow from the hips: the trunk tips forward about 45 degrees, holds, and straightens, the legs
    straight and leaning back from the ankles so that the centre of mass stays over the feet."""
    d = smooth((t - 0.4) / 1.1) - smooth((t - 2.5) / 1.1)
    tilt, flex = 35 * d, 14 * d  # pelvis forward tilt; the legs' lean back from the ankles (degrees)
    lp = legs_planted(flex, 0.0)
    out = {"Hips": (0, tilt, 0), "pos": (0, lp["height"], -lp["back"]), "Spine": (0, 12 * d, 0),
           "Spine1": (0, 8 * d, 0), "Neck": (0, -15 * d, 0)}
    for side, sign in (("Left", 1), ("Right", -1)):
        out[f"{side}UpLeg"] = (0, -flex - tilt, 0)  # the pelvis tilt is undone at the hip
        out[f"{side}Foot"] = (0, lp["ankle"], 0)
        out[f"{side}Arm"] = (sign * 6, -20 * d, 0)  # the arms hang
        out[f"{side}ForeArm"] = (0, -10, 0)
    return out


def twist(t: float) -> dict:
    """The upper body turns to the left, to the right and back to the front about the spine, the
    elbows bent and the hands in front of the belly, the hips and feet still."""
    u = math.sin(2 * math.pi * (t - 0.5) / 3.0) * (smooth((t - 0.5) / 0.6) - smooth((t - 3.0) / 0.5))
    arms = smooth((t - 0.2) / 0.5) - smooth((t - 3.3) / 0.5)
    out = {"Hips": (0, 0, 0), "pos": (0, HIPS_Y, 0), "Spine": (0, 0, 22 * u), "Spine1": (0, 0, 18 * u),
           "Neck": (0, 0, 10 * u)}
    for side, sign in (("Left", 1), ("Right", -1)):
        out[f"{side}Arm"] = (sign * (6 + 24 * arms), -20 * arms, 0)
        out[f"{side}ForeArm"] = (0, -10 - 60 * arms, 0)
    return out


def _arms_held(t: float) -> float:
    """0 -> 1 -> 0: the arms move to their pose from 0.4 s, hold it from about 1.3 s to 2.8 s and
    come back down by about 3.7 s."""
    return smooth((t - 0.4) / 0.9) - smooth((t - 2.8) / 0.9)


def hands_on_hips(t: float) -> dict:
    """Both hands move to the hips, the elbows bent and out to the sides, held, and back down."""
    up = _arms_held(t)
    out = {"Hips": (0, 0, 0), "pos": (0, HIPS_Y, 0)}
    for side, sign in (("Left", 1), ("Right", -1)):
        out[f"{side}Arm"] = (sign * (6 + 45 * up), 0, -sign * 90 * up)  # out to the side, turned in
        out[f"{side}ForeArm"] = (0, -10 - 90 * up, 0)
    return out


def hands_on_head(t: float) -> dict:
    """Both hands move up onto the top of the head, the elbows out wide, held, and back down."""
    up = _arms_held(t)
    out = {"Hips": (0, 0, 0), "pos": (0, HIPS_Y, 0)}
    for side, sign in (("Left", 1), ("Right", -1)):
        out[f"{side}Arm"] = (sign * (6 + 140 * up), -20 * up, sign * 60 * up)  # up and out, turned out
        out[f"{side}ForeArm"] = (0, -10 - 130 * up, 0)
    return out


def right_arm_up(t: float) -> dict:
    """The right arm alone raised straight up above the head, held, and lowered; the left hangs."""
    up = smooth((t - 0.4) / 1.0) - smooth((t - 2.6) / 1.0)
    return {
        "Hips": (0, 0, 0), "pos": (0, HIPS_Y, 0), "Spine": (0, -2 * up, 0),
        "RightArm": (-6 - 4 * up, -165 * up, 0), "RightForeArm": (0, -10 * (1 - up), 0),
        "LeftArm": (6, 0, 0), "LeftForeArm": (0, -10, 0), "Neck": (0, -6 * up, 0),
    }


CLIPS = {"idle": (idle, 4.0), "walk": (walk, WALK_DURATION), "raise_arms": (raise_arms, 3.6), "wave": (wave, 4.0), "squat": (squat, 3.8), "jump": (jump, 2.6),
         "arms_sides": (arms_sides, 3.8), "reach_forward": (reach_forward, 3.8), "bow": (bow, 4.0),
         "twist": (twist, 3.8), "hands_on_hips": (hands_on_hips, 3.8), "hands_on_head": (hands_on_head, 3.8),
         "right_arm_up": (right_arm_up, 3.6)}


def hierarchy() -> list[str]:
    lines = ["HIERARCHY"]
    children: dict[str | None, list[int]] = {}
    for i, (_, parent, _) in enumerate(JOINTS):
        children.setdefault(parent, []).append(i)

    def emit(i: int, depth: int) -> None:
        name, parent, off = JOINTS[i]
        pad = "  " * depth
        lines.append(f"{pad}{'ROOT' if parent is None else 'JOINT'} {name}")
        lines.append(pad + "{")
        lines.append(f"{pad}  OFFSET {off[0]:.4f} {off[1]:.4f} {off[2]:.4f}")
        chans = "Xposition Yposition Zposition Zrotation Xrotation Yrotation" if parent is None else "Zrotation Xrotation Yrotation"
        lines.append(f"{pad}  CHANNELS {6 if parent is None else 3} {chans}")
        for c in children.get(name, []):
            emit(c, depth + 1)
        if name in END_SITES:
            e = END_SITES[name]
            lines.extend([f"{pad}  End Site", pad + "  {", f"{pad}    OFFSET {e[0]:.4f} {e[1]:.4f} {e[2]:.4f}", pad + "  }"])
        lines.append(pad + "}")

    emit(0, 0)
    return lines


def write_clip(name: str, fn, duration: float, out: Path | None = None) -> Path:
    """NAME.bvh in `out` (default OUT, read when called): `fn(t)`, a pose dict, at FPS for `duration` s."""
    out = OUT if out is None else out
    frames = int(round(duration * FPS))
    lines = hierarchy() + ["MOTION", f"Frames: {frames}", f"Frame Time: {1 / FPS:.7f}"]
    for k in range(frames):
        p = fn(k / FPS)
        vals = list(p["pos"])
        for jname in NAMES:
            vals += list(p.get(jname, (0.0, 0.0, 0.0)))
        lines.append(" ".join(f"{v:.4f}" for v in vals))
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{name}.bvh"
    path.write_text("\n".join(lines) + "\n")
    return path


def main() -> None:
    for name, (fn, dur) in CLIPS.items():
        print(write_clip(name, fn, dur))


if __name__ == "__main__":
    main()

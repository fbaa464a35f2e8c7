"""Write the bundled default clips (motions/default/*.bvh): keyframed motions made by this project.

The CMU and Bandai-Namco data cannot be redistributed, so the quickstart and tests use these.
They are procedural (sines, smooth steps and planar leg kinematics that keep planted feet still),
in a MotionBuilder-style BVH skeleton (y up, centimetres, 30 fps). Run `python motions/generate_default.py`
to regenerate them; the output is deterministic.
"""

from __future__ import annotations

import math
from pathlib import Path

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


def _walk_leg(p: float) -> tuple[float, float]:
    """Hip flexion and knee bend (degrees) of a leg at phase p: swing while cos p > 0."""
    flex = 22 * math.sin(p)
    knee = 55 * max(0.0, math.cos(p)) ** 2 + 4
    return flex, knee


def _walk_root(t: float) -> tuple[float, float]:
    """Root height and forward position that keep the stance foot still on the floor."""
    def stance(ph: float) -> float:
        return ph if math.cos(ph) <= 0 else ph + math.pi

    steps = max(1, int(t * 600))
    dt = t / steps
    z = 0.0
    for k in range(steps):  # forward speed = how fast the stance foot moves back relative to the hip
        ph = stance(2 * math.pi * (k + 0.5) * dt / WALK_PERIOD)
        f0 = leg(*_walk_leg(ph))[0]
        f1 = leg(*_walk_leg(ph + 2 * math.pi * dt / WALK_PERIOD))[0]
        z += max(0.0, f0 - f1)
    fwd, up = leg(*_walk_leg(stance(2 * math.pi * t / WALK_PERIOD)))
    return ANKLE_H - up, z


def walk(t: float) -> dict:
    ph = 2 * math.pi * t / WALK_PERIOD
    height, forward = _walk_root(t)
    out = {"Hips": (0, 0, 4 * math.sin(ph)), "pos": (0, height, forward)}
    for side, sign in (("Left", 1), ("Right", -1)):
        p = ph if sign > 0 else ph + math.pi
        flex, knee = _walk_leg(p)
        out[f"{side}UpLeg"] = (0, -flex, 0)
        out[f"{side}Leg"] = (0, knee, 0)
        swing = max(0.0, math.cos(p))
        out[f"{side}Foot"] = (0, flex - knee + 10 * swing, 0)  # flat in stance, toes up in swing
        out[f"{side}Arm"] = (sign * 7, 18 * math.sin(p), 0)
        out[f"{side}ForeArm"] = (0, -20 - 8 * max(0.0, -math.sin(p)), 0)
    out["Spine"] = (0, 3, -3 * math.sin(ph))
    return out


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


CLIPS = {"idle": (idle, 4.0), "walk": (walk, 4.4), "raise_arms": (raise_arms, 3.6), "wave": (wave, 4.0), "squat": (squat, 3.8), "jump": (jump, 2.6)}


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


def write_clip(name: str, fn, duration: float) -> Path:
    frames = int(round(duration * FPS))
    lines = hierarchy() + ["MOTION", f"Frames: {frames}", f"Frame Time: {1 / FPS:.7f}"]
    for k in range(frames):
        p = fn(k / FPS)
        vals = list(p["pos"])
        for jname in NAMES:
            vals += list(p.get(jname, (0.0, 0.0, 0.0)))
        lines.append(" ".join(f"{v:.4f}" for v in vals))
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / f"{name}.bvh"
    path.write_text("\n".join(lines) + "\n")
    return path


def main() -> None:
    for name, (fn, dur) in CLIPS.items():
        print(write_clip(name, fn, dur))


if __name__ == "__main__":
    main()

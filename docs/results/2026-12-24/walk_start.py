"""Session 32: the bundled walk with a start and a stop, for probes (bundled as motions/default/walk.bvh from session 33).

The bundled walk (motions/generate_default.py) is 4.4 s of steady walking at 0.79 m/s: it starts
and ends in mid-stride at full speed, so nothing in the library shows a body how to start walking
from standing, which validation, play and a high-level policy ask of it. This writes WALK_START.bvh
into DIR: the same gait (cadence, stance share, lift, arm swing), standing for 0.6 s, then the
speed rising smoothly to the walk's over one stride (1.1 s), steady walking, slowing to a stop over
one stride, and standing again. Feet are placed in the world: each planted foot stays where it
landed, at the hips' position halfway through its stance (which is the steady walk's rule), so
steps lengthen from nothing at the start and shorten to nothing at the stop; the swinging foot
moves between footholds on a cubic with zero speed at both ends and lifts in proportion to its
step (full lift from half a stride on).

    python docs/results/2026-12-24/walk_start.py DIR [SECONDS]
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np

_spec = importlib.util.spec_from_file_location("gen", Path(__file__).resolve().parents[3] / "motions" / "generate_default.py")
gen = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gen)

P, ST, V = gen.WALK_PERIOD, gen.WALK_STANCE, gen.WALK_SPEED
STAND, RAMP = 0.6, gen.WALK_PERIOD


def make(duration: float):
    grid = np.arange(0.0, duration + 2 * P, 1 / 600)
    speed = np.array([gen.smooth((t - STAND) / RAMP) - gen.smooth((t - (duration - STAND - RAMP)) / RAMP) for t in grid])
    hip = np.concatenate([[0.0], np.cumsum((speed[1:] + speed[:-1]) / 2 * np.diff(grid))]) * V

    def hip_x(t: float) -> float:
        return float(np.interp(t, grid, hip))

    def s_at(t: float) -> float:
        return float(np.interp(t, grid, speed))

    def clock(t: float) -> float:  # stride phase of the left foot: 0.1 at the start, both feet planted
        return (t - STAND) / P + 0.1

    def foot(t: float, shift: float) -> tuple[float, float, float | None]:
        """World forward position (cm), lift (cm) and swing progress (None when planted) of a foot."""
        u = clock(t) + shift
        k = math.floor(u)
        def hold(j: int) -> float:  # foothold of the stance that starts at phase j
            a, b = (j - 0.1 - shift) * P + STAND, (j + ST - 0.1 - shift) * P + STAND
            return 0.0 if a <= STAND + 1e-9 else hip_x((a + b) / 2)
        if u - k < ST:
            return hold(k), 0.0, None
        s = (u - k - ST) / (1 - ST)
        f0, f1 = hold(k), hold(k + 1)
        lift = gen.WALK_LIFT * min(1.0, 2 * abs(f1 - f0) / (V * P)) * math.sin(math.pi * s)
        return f0 + (f1 - f0) * (3 * s * s - 2 * s ** 3), lift, s

    def reach(t: float) -> float:
        best = math.inf
        for shift in (0.0, 0.5):
            x, lift, _ = foot(t, shift)
            x -= hip_x(t)
            best = min(best, math.sqrt(max(gen.WALK_LEG ** 2 - x * x, 0.0)) + lift)
        return best + gen.ANKLE_H

    frames = np.arange(0.0, duration, 1 / gen.FPS)
    want = np.array([(1 - s_at(t)) * gen.HIPS_Y + s_at(t) * gen._walk_height((t - STAND) + 0.1 * P) for t in frames])
    cap = np.array([reach(t) for t in frames])
    h = np.minimum(want, cap)
    k = np.ones(7) / 7  # smooth the clamp's corners over 0.2 s, then keep every leg reaching its foot
    h = np.minimum(np.convolve(np.pad(h, 3, mode="edge"), k, mode="valid"), cap)

    def pose(i: int) -> dict:
        t = frames[i]
        s = s_at(t)
        ph = 2 * math.pi * (clock(t) - 0.1)
        out = {"Hips": (0, 0, 4 * s * math.sin(ph)), "pos": (0, h[i], hip_x(t))}
        for side, sign, shift in (("Left", 1, 0.0), ("Right", -1, 0.5)):
            x, lift, swing = foot(t, shift)
            flex, knee = gen._leg_ik(x - hip_x(t), -(h[i] - gen.ANKLE_H - lift))
            toes = 0.0 if swing is None else 10 * min(1.0, lift / gen.WALK_LIFT * 2) * math.sin(math.pi * swing)
            out[f"{side}UpLeg"] = (0, -flex, 0)
            out[f"{side}Leg"] = (0, knee, 0)
            out[f"{side}Foot"] = (0, flex - knee + toes, 0)
            arm = ph + 2 * math.pi * shift
            out[f"{side}Arm"] = (sign * (6 + s), -18 * s * math.cos(arm), 0)
            out[f"{side}ForeArm"] = (0, -10 - s * (10 + 8 * max(0.0, math.cos(arm))), 0)
        out["Spine"] = (0, 3 * s, -3 * s * math.sin(ph))
        return out

    return [pose(i) for i in range(len(frames))]


def main() -> None:
    duration = float(sys.argv[2]) if len(sys.argv) > 2 else 6.6
    poses = make(duration)
    print(gen.write_clip("walk_start", lambda t: poses[round(t * gen.FPS)], len(poses) / gen.FPS, Path(sys.argv[1])))


if __name__ == "__main__":
    main()

"""Is the clip's frame rate right? Checks of the source against what a human body can do.

A header can give the wrong rate (a 60 Hz capture labelled 120 fps plays twice as fast; a 120 Hz
capture labelled 30 fps, four times as slow). Two checks from the data:
- gravity: in flight the pelvis falls with g, so a parabola fitted to its height over each flight
  phase gives g in the clip's time, g_clip = g (fps / fps_true)^2, so fps_true = fps sqrt(g / g_clip).
  Trusted when the flights total at least MIN_FLIGHT_S.
- speed: the root faster than ROOT_MPS or a joint faster than JOINT_MPS on more than 1% of the
  frames is beyond a human (sprinters reach about 10 m/s, a kicking foot about 15 m/s).
"""

from __future__ import annotations

import numpy as np

from anyskill_cli.motion.support import runs

G = 9.81
MIN_RUN_S = 0.12  # flight phases shorter than this are too short to fit a parabola to
MIN_FLIGHT_S = 0.2
JUMP_HEIGHT = 0.1  # m: the lowest joint's height at the top of a flight phase that is a jump
MIN_R2 = 0.9
# Flag only beyond a factor 5 in g (2.2 in time): small leaps, a tucked or rotating body and
# stepping off things give fits between G/4 and 3G on correctly timed clips; a 120 Hz capture
# labelled 30 fps gives G/16.
G_RANGE = (G / 5, 5 * G)
NEAR_SUPPORT_S = 0.2  # flight phases this close to a raised support are stepping on or off it
ROOT_MPS = 10.0
JOINT_MPS = 20.0


def gravity(pelvis_z: np.ndarray, flight: np.ndarray, fps: float, height: np.ndarray | None = None,
            raised: np.ndarray | None = None) -> float | None:
    """Downward acceleration (m/s^2, clip time) of the pelvis over the flight phases, or None.

    Only phases that look ballistic count: long enough, the lowest joint (`height` above the
    floor, (T,)) at least JUMP_HEIGHT up at the top, a parabola that explains the pelvis height
    (R^2 >= MIN_R2), and no `raised` support (T,) bool nearby; leaning off a support or a marker
    glitch is none of these."""
    num = den = 0.0
    near = int(round(NEAR_SUPPORT_S * fps))
    for a, b in runs(flight):
        n = b - a
        if n < max(5, MIN_RUN_S * fps) or (height is not None and height[a:b].max() < JUMP_HEIGHT):
            continue
        if raised is not None and raised[max(a - near, 0) : b + near].any():
            continue
        t = np.arange(n) / fps
        z = pelvis_z[a:b]
        coef = np.polyfit(t, z, 2)
        ss = float(((z - z.mean()) ** 2).sum())
        if ss <= 1e-9 or 1 - float(((np.polyval(coef, t) - z) ** 2).sum()) / ss < MIN_R2 or coef[0] >= 0:
            continue
        num += -2.0 * coef[0] * n
        den += n
    if den < MIN_FLIGHT_S * fps:
        return None
    return num / den


def check(fps: float, pelvis_z: np.ndarray, sup, root_xy: np.ndarray, joints: np.ndarray) -> dict:
    """Timing record for report.json: gravity, suggested fps and the flags raised (list of str).

    pelvis_z (T,), `support.Support` of the clip, root_xy (T, 2), joints (T, n, 3), all in
    metres at `fps`."""
    out: dict = {"flags": []}
    g = gravity(pelvis_z, sup.flight, fps, sup.height, sup.raised)
    out["gravity_mps2"] = None if g is None else round(float(g), 2)
    if g is not None and g > 0 and not G_RANGE[0] <= g <= G_RANGE[1]:
        suggested = fps * float(np.sqrt(G / g))
        out["suggested_fps"] = round(suggested, 1)
        out["flags"].append(f"flight falls at {g:.1f} m/s^2 instead of {G}: the clip's frame rate looks like {suggested:.0f} fps, not {fps:g} (override it)")
    if len(root_xy) > 2:
        root = np.percentile(np.linalg.norm(np.diff(root_xy, axis=0), axis=-1) * fps, 99)
        joint = np.percentile(np.linalg.norm(np.diff(joints, axis=0), axis=-1).max(-1) * fps, 99)
        out["root_speed_p99_mps"] = round(float(root), 2)
        out["joint_speed_p99_mps"] = round(float(joint), 2)
        if root > ROOT_MPS:
            out["flags"].append(f"root moves at {root:.1f} m/s (p99), faster than a human runs: check the frame rate")
        if joint > JOINT_MPS:
            out["flags"].append(f"a joint moves at {joint:.1f} m/s (p99), faster than a human limb: check the frame rate or capture glitches")
    return out

"""Calibration frames: poses at the start or end of a clip that are not part of the motion.

Converters add them (a T-pose as frame 1 in the CMU MotionBuilder BVH; a T-pose followed by a
few frames easing into the first pose in the CMU Daz BVH). They are found from the data, for any
convention: the body jumps between them and the next frames far faster than the clip moves
anywhere near them. Speeds are of the mapped joints, in m/s after scaling the source's legs to
the humanoid's (so no unit is assumed).
"""

from __future__ import annotations

import numpy as np

WINDOW_S = 0.5  # calibration frames are looked for in the first (last) half second
JUMP_MPS = 8.0  # a step must be at least this fast (m/s of the fastest joint) ...
JUMP_RATIO = 4.0  # ... and this many times the clip's typical speed just after it
EASE_RATIO = 2.0  # after a jump, frames still easing in this much faster than what follows are dropped
LOCAL_S = 0.1  # "just after": the median over this long
POSE_S = 0.05  # at most this long before the jump, unless held still (a mid-clip jump is not calibration)
STILL_MPS = 0.05  # a held calibration pose moves slower than this


def _leading(speed: np.ndarray, fps: float) -> int:
    """Number of leading calibration frames given step speeds (T-1,) in m/s."""
    n_win = max(2, int(round(WINDOW_S * fps)))
    n_loc = max(3, int(round(LOCAL_S * fps)))
    n = min(n_win, len(speed) - n_loc)
    if n <= 0:
        return 0
    # after[t]: the median speed over the n_loc steps following step t (one call for all t)
    after_all = np.median(np.lib.stride_tricks.sliding_window_view(speed[1 : n + n_loc], n_loc), axis=-1)
    last_jump = -1
    for t in range(n):
        after = after_all[t]
        short = t + 1 <= max(2, int(round(POSE_S * fps)))
        held = bool(np.all(speed[1:t] < STILL_MPS))  # frame 0 itself may jump into the hold
        if speed[t] > JUMP_MPS and speed[t] > JUMP_RATIO * max(after, 0.2) and (short or held):
            last_jump = t
    if last_jump < 0:
        return 0
    k = last_jump + 1  # frames 0..last_jump are before the jump
    while k < n:
        if speed[k] <= EASE_RATIO * max(after_all[k], 0.2):
            break
        k += 1
    return k


def calibration_frames(points: np.ndarray, fps: float) -> tuple[int, int]:
    """(leading, trailing) calibration frame counts for joint positions (T, J, 3) in metres."""
    T = len(points)
    if T < 8:
        return 0, 0
    speed = np.linalg.norm(np.diff(points, axis=0), axis=-1).max(-1) * fps
    start = _leading(speed, fps)
    end = _leading(speed[::-1], fps)
    if start + end > T - 4:  # a clip that is all jumps is noise, not calibration: keep it
        return 0, 0
    return start, end

"""What holds the performer up, from the source alone: the floor, flight and raised supports.

Heights are of the source's joints (ankles, toes, hands, ...) after scaling and rotating the
source to the humanoid's size and z-up; the floor is the level the lowest joint rests at. Speed
says nothing reliable here (a 30 fps clip, or one whose header gives the wrong rate, has slow
feet in flight too), so flight is height above the floor:
- flight: the lowest joint is more than FLIGHT_HEIGHT above the floor;
- raised support: a stretch above RAISED_HEIGHT in which the lowest joint is held nearly still
  at one height for at least RAISED_MIN_S (standing or sitting on something, hanging from a
  bar); these frames are not flight.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FLIGHT_HEIGHT = 0.05  # m above the floor (a standing ankle rests at the floor level by definition)
RAISED_HEIGHT = 0.10  # m
RAISED_SPEED = 0.3  # m/s of the lowest joint
RAISED_MIN_S = 0.3  # s
HELD_RANGE = 0.05  # m: a held support keeps the lowest joint within this height range
FLOOR_PERCENTILE = 2.0  # the floor: this percentile of the lowest joint's height over the clip
MODES = ("floor", "keep", "drop")


@dataclass
class Support:
    floor: float  # m, the source floor level
    height: np.ndarray  # (T,) lowest joint above the floor
    flight: np.ndarray  # (T,) bool
    raised: np.ndarray  # (T,) bool

    def summary(self) -> dict:
        h = self.height[self.raised]
        return {
            "raised_frames": int(self.raised.sum()),
            "raised_height_m": {"median": round(float(np.median(h)), 3) if len(h) else 0.0, "max": round(float(h.max()), 3) if len(h) else 0.0},
            "flight_frames": int(self.flight.sum()),
        }


def runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, end) index pairs of the True runs of a 1-D mask."""
    d = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(d == 1).tolist(), np.flatnonzero(d == -1).tolist()))


def analyse(points: np.ndarray, fps: float) -> Support:
    """Support of source joints (T, J, 3), z up, metres."""
    z = points[..., 2]
    arg = z.argmin(-1)
    T = len(points)
    lowest = points[np.arange(T), arg]
    plane = floor_plane(lowest)
    height = lowest[:, 2] - lowest[:, :2] @ plane[:2] - plane[2]
    floor = float(plane[2])
    if T > 1:
        vel = np.gradient(points[np.arange(T), arg], 1.0 / fps, axis=0)
        # the lowest joint can change between frames; take each frame's own joint on both sides
        speed = np.linalg.norm(vel, axis=-1)
    else:
        speed = np.zeros(T)
    high = height > RAISED_HEIGHT
    still = high & (speed < RAISED_SPEED)
    # A support holds the lowest joint at one height; a slow ballistic flight (a clip played
    # too slowly) is as still but rises and falls, so it is told apart by the height range.
    held = np.zeros(T, bool)
    for a, b in runs(still):
        if b - a >= RAISED_MIN_S * fps and np.ptp(height[a:b]) < HELD_RANGE:
            held[a:b] = True
    raised = np.zeros(T, bool)
    for a, b in runs(high):  # the whole stretch above the floor around a held support
        if held[a:b].any():
            raised[a:b] = True
    flight = (height > FLIGHT_HEIGHT) & ~raised
    return Support(floor, height, flight, raised)


def floor_plane(lowest: np.ndarray, iters: int = 3) -> np.ndarray:
    """(a, b, c) of the floor z = a x + b y + c under the lowest points (T, 3).

    A capture's floor is seldom exactly level in the file (a degree of tilt over a 4 m walk puts
    the far end 7 cm up), so it is a plane: fitted by least squares, then refitted to the lowest
    third of the points (those resting on it) a few times. Flat when the points barely move."""
    X = np.c_[lowest[:, :2], np.ones(len(lowest))]
    if np.ptp(lowest[:, 0]) < 0.5 and np.ptp(lowest[:, 1]) < 0.5:  # too little travel to see a tilt
        return np.array([0.0, 0.0, float(np.percentile(lowest[:, 2], FLOOR_PERCENTILE))])
    use = np.ones(len(lowest), bool)
    coef = np.zeros(3)
    for _ in range(iters):
        coef = np.linalg.lstsq(X[use], lowest[use, 2], rcond=None)[0]
        res = lowest[:, 2] - X @ coef
        use = res <= np.percentile(res, 33)
    res = lowest[:, 2] - X @ coef
    coef[2] += float(np.percentile(res, FLOOR_PERCENTILE))
    return coef


def flight_frames(points: np.ndarray) -> int:
    """Frames whose lowest point (T, n, 3) is FLIGHT_HEIGHT above its floor level (same rule for
    the result's body origins as for the source's joints, so the two counts compare)."""
    T = len(points)
    lowest = points[np.arange(T), points[..., 2].argmin(-1)]
    plane = floor_plane(lowest)
    return int((lowest[:, 2] - lowest[:, :2] @ plane[:2] - plane[2] > FLIGHT_HEIGHT).sum())


def longest_unraised(raised: np.ndarray) -> tuple[int, int]:
    """[start, end) of the longest stretch without raised support (what `drop` keeps)."""
    free = runs(~raised)
    if not free:
        return 0, 0
    return max(free, key=lambda r: r[1] - r[0])

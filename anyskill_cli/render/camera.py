"""Cameras as data: where the eye is and what it looks at, resolved per pose.

    Camera.hlc()                   the high-level policy's camera (docs/method.md section 5): 3 m in
                                   front of the start point, 1 m high, re-aimed at the pelvis every frame
    Camera.lookat(eye)             a fixed eye aimed at the pelvis of each pose
    Camera.fixed(eye, target)      eye and target fixed
    Camera.track(distance, ...)    orbit the pelvis at a fixed distance, azimuth and elevation

`Camera.aim(pelvis)` turns a camera and the pose's pelvis position into MuJoCo free-camera
parameters (lookat, distance, azimuth, elevation), a pure function tested on its own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

KINDS = ("lookat", "fixed", "track")


@dataclass(frozen=True)
class Camera:
    kind: str = "lookat"
    eye: tuple[float, float, float] = (3.0, 0.0, 1.0)
    target: tuple[float, float, float] = (0.0, 0.0, 0.9)
    distance: float = 3.2
    azimuth: float = 150.0  # degrees, MuJoCo's convention (0: looking along +x)
    elevation: float = -15.0  # degrees (negative: looking down)
    track_height: float | None = 0.9  # 'track': keep the aim at this height (a steady horizon); None: the pelvis
    fovy: float = 45.0

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"camera kind {self.kind!r} is not one of {', '.join(KINDS)}")

    @classmethod
    def hlc(cls, start_xy: tuple[float, float] = (0.0, 0.0), fovy: float = 45.0) -> "Camera":
        """The paper's training camera: at start + (3, 0) m, 1 m high, aimed at the pelvis."""
        return cls("lookat", eye=(start_xy[0] + 3.0, start_xy[1], 1.0), fovy=fovy)

    @classmethod
    def lookat(cls, eye: tuple[float, float, float], fovy: float = 45.0) -> "Camera":
        return cls("lookat", eye=tuple(map(float, eye)), fovy=fovy)

    @classmethod
    def fixed(cls, eye: tuple[float, float, float], target: tuple[float, float, float], fovy: float = 45.0) -> "Camera":
        return cls("fixed", eye=tuple(map(float, eye)), target=tuple(map(float, target)), fovy=fovy)

    @classmethod
    def track(cls, distance: float = 3.2, azimuth: float = 150.0, elevation: float = -15.0,
              height: float | None = 0.9) -> "Camera":
        return cls("track", distance=distance, azimuth=azimuth, elevation=elevation, track_height=height)

    def aim(self, pelvis: np.ndarray) -> tuple[np.ndarray, float, float, float]:
        """(lookat (3,), distance, azimuth deg, elevation deg) of a MuJoCo free camera for a pose
        whose pelvis is at `pelvis` (3,)."""
        pelvis = np.asarray(pelvis, dtype=np.float64)
        if self.kind == "track":
            look = pelvis.copy()
            if self.track_height is not None:
                look[2] = self.track_height
            return look, self.distance, self.azimuth, self.elevation
        target = pelvis if self.kind == "lookat" else np.asarray(self.target, dtype=np.float64)
        return (target, *look_at(np.asarray(self.eye, dtype=np.float64), target))


def look_at(eye: np.ndarray, target: np.ndarray) -> tuple[float, float, float]:
    """(distance, azimuth, elevation) in MuJoCo's free-camera convention for an eye looking at
    `target`: the camera sits at target - distance * (cos el cos az, cos el sin az, sin el)."""
    fwd = np.asarray(target, dtype=np.float64) - np.asarray(eye, dtype=np.float64)
    dist = float(np.linalg.norm(fwd))
    if dist < 1e-9:
        raise ValueError("camera eye and target coincide")
    fwd /= dist
    az = math.degrees(math.atan2(fwd[1], fwd[0]))
    el = math.degrees(math.asin(max(-1.0, min(1.0, fwd[2]))))
    return dist, az, el


def eye_position(lookat: np.ndarray, distance: float, azimuth: float, elevation: float) -> np.ndarray:
    """Inverse of `look_at`: where a free camera with these parameters sits."""
    az, el = math.radians(azimuth), math.radians(elevation)
    fwd = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    return np.asarray(lookat, dtype=np.float64) - distance * fwd

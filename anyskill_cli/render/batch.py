"""Batched offscreen rendering: poses (N, 35) -> images (N, H, W, 3) uint8.

One MuJoCo model, one MjData and one offscreen context per image size, reused across calls
(creating a GL context costs about 50 ms, a frame 8-15 ms at 224 px on a 2-core CPU). Each pose
is placed kinematically (`mj_kinematics`, no physics) and rendered with its own camera
(`render.camera.Camera`), so N characters that live in N separate simulations share one renderer.
Shadows, reflections and multisampling are off by default, and the offscreen buffer has the
image's size: on a software rasteriser these cost more than the frame itself, and an image reward
gains nothing from them. `model` may be changed between calls (lights, floor colour) by callers
that randomise the scene.
"""

from __future__ import annotations

import numpy as np

from anyskill_cli.render.camera import Camera
from anyskill_cli.render.gl import ensure_backend


class BatchRenderer:
    def __init__(self, width: int = 224, height: int = 224, shadows: bool = False, reflections: bool = False,
                 antialias: bool = False):
        ensure_backend()
        import mujoco

        from anyskill_cli.humanoid.mjcf import ASSET

        self.mujoco = mujoco
        self.width, self.height = int(width), int(height)
        self.model = mujoco.MjModel.from_xml_path(str(ASSET))
        # An offscreen buffer of the image's own size (the asset's is 1280 x 720, for videos) and no
        # multisampling: on Mesa's software rasteriser each costs as much as the frame itself
        # (measured at 112 px: 74 ms a frame with both, 22 ms without); an image reward needs neither.
        self.model.vis.global_.offwidth = self.width
        self.model.vis.global_.offheight = self.height
        self.model.vis.quality.offsamples = 4 if antialias else 0
        self.data = mujoco.MjData(self.model)
        self.renderer = mujoco.Renderer(self.model, self.height, self.width)
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = bool(shadows)
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = bool(reflections)
        self.cam = mujoco.MjvCamera()
        self.cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.pelvis_body = 1  # body 0 is the world

    def render(self, qpos: np.ndarray, cameras: Camera | list[Camera]) -> np.ndarray:
        """(N, 35) qpos (root position, root quaternion w,x,y,z, 28 hinges) -> (N, H, W, 3) uint8.

        `cameras`: one for all poses or one per pose."""
        q = np.asarray(qpos, dtype=np.float64)
        if q.ndim == 1:
            q = q[None]
        n = q.shape[0]
        cams = [cameras] * n if isinstance(cameras, Camera) else list(cameras)
        if len(cams) != n:
            raise ValueError(f"{len(cams)} cameras for {n} poses")
        out = np.empty((n, self.height, self.width, 3), np.uint8)
        m, d = self.model, self.data
        for i in range(n):
            d.qpos[:] = q[i]
            self.mujoco.mj_kinematics(m, d)
            look, dist, az, el = cams[i].aim(d.xpos[self.pelvis_body])
            self.cam.lookat[:] = look
            self.cam.distance, self.cam.azimuth, self.cam.elevation = dist, az, el
            m.vis.global_.fovy = cams[i].fovy
            self.renderer.update_scene(d, self.cam)
            self.renderer.render(out=out[i])
        return out

    def close(self) -> None:
        self.renderer.close()

    def __enter__(self) -> "BatchRenderer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

"""Kinematic playback of motion clips in MuJoCo with a tracking camera."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from anyskill_cli.render.gl import ensure_backend
from anyskill_cli.render.video import VideoWriter


class HumanoidRenderer:
    """Renders the humanoid at given qpos with a camera that follows the pelvis."""

    def __init__(self, width: int = 640, height: int = 480, distance: float = 3.2, elevation: float = -15.0, azimuth: float = 150.0):
        ensure_backend()
        import mujoco

        from anyskill_cli.humanoid.mjcf import ASSET

        self.mujoco = mujoco
        self.model = mujoco.MjModel.from_xml_path(str(ASSET))
        self.data = mujoco.MjData(self.model)
        self.renderer = mujoco.Renderer(self.model, height, width)
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.camera.distance = distance
        self.camera.elevation = elevation
        self.camera.azimuth = azimuth
        self._look = None

    def reset_camera(self) -> None:
        """Forget the smoothed aim (the next frame centres on its pelvis)."""
        self._look = None

    def render_qpos(self, qpos: np.ndarray, smooth: float = 0.15) -> np.ndarray:
        self.data.qpos[:] = qpos
        self.mujoco.mj_kinematics(self.model, self.data)
        target = self.data.xpos[1].copy()
        target[2] = 0.9  # keep the horizon steady; follow the pelvis horizontally
        self._look = target if self._look is None else (1 - smooth) * self._look + smooth * target
        self.camera.lookat[:] = self._look
        self.renderer.update_scene(self.data, self.camera)
        return self.renderer.render()

    def close(self) -> None:
        self.renderer.close()


def clip_qpos(clip) -> np.ndarray:
    """(T, 35) MuJoCo qpos of a clip: root position, root quaternion (w, x, y, z), 28 hinges."""
    return np.concatenate([clip.root_pos, clip.root_quat, clip.dof_pos], axis=-1).astype(np.float64)


def render_clip(clip, out: str | Path, width: int = 640, height: int = 480) -> Path:
    r = HumanoidRenderer(width, height)
    try:
        with VideoWriter(out, fps=clip.fps) as video:
            for q in clip_qpos(clip):
                video.write(r.render_qpos(q))
    finally:
        r.close()
    return Path(out)


def render_strip(clip, out: str | Path, frames: int = 6, size: int = 240) -> Path:
    """A PNG contact sheet: `frames` evenly spaced frames of the clip side by side."""
    return render_sheet([clip_qpos(clip)], clip.fps, out, frames, size)


def render_sheet(rows: list[np.ndarray], fps: float, out: str | Path, frames: int = 6, size: int = 240,
                 labels: list[str] | None = None) -> Path:
    """A PNG contact sheet: for each qpos sequence (T, 35) in `rows`, `frames` evenly spaced frames
    side by side (times shown on each tile, an optional label on the first); rows stacked."""
    import cv2

    r = HumanoidRenderer(size, size, distance=3.0)
    lines = []
    try:
        for k, qpos in enumerate(rows):
            idx = np.linspace(0, len(qpos) - 1, frames).round().astype(int)
            tiles = []
            for j, i in enumerate(idx):
                r.reset_camera()
                img = r.render_qpos(qpos[i]).copy()
                cv2.putText(img, f"{i / fps:.1f}s", (6, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (20, 20, 20), 1)
                if labels and j == 0:
                    cv2.putText(img, labels[k][:28], (6, size - 10), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (20, 20, 20), 1)
                tiles.append(img)
            lines.append(np.concatenate(tiles, axis=1))
    finally:
        r.close()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.stem + ".tmp" + out.suffix)
    cv2.imwrite(str(tmp), cv2.cvtColor(np.concatenate(lines, axis=0), cv2.COLOR_RGB2BGR))
    tmp.replace(out)
    return out

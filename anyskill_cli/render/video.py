"""H.264 / yuv420p MP4 writing through the ffmpeg binary that imageio-ffmpeg ships (plays in browsers)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np


class VideoWriter:
    """`with VideoWriter("x.mp4", fps=30) as v: v.write(rgb_uint8_hxwx3)`; written to a temp file
    and renamed on success, so an interrupted render leaves no broken video."""

    def __init__(self, path: str | Path, fps: float = 30.0, quality: int = 23):
        self.path = Path(path)
        self.fps = fps
        self.crf = quality
        self._tmp = self.path.with_name(self.path.stem + ".partial" + self.path.suffix)
        self._gen = None
        self.frames = 0

    def __enter__(self) -> "VideoWriter":
        return self

    def write(self, frame: np.ndarray) -> None:
        import imageio_ffmpeg

        frame = np.ascontiguousarray(frame, dtype=np.uint8)
        if self._gen is None:
            h, w = frame.shape[:2]
            if h % 2 or w % 2:
                raise ValueError(f"video frames need even sizes for yuv420p, got {w}x{h}")
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._gen = imageio_ffmpeg.write_frames(
                str(self._tmp), (w, h), fps=self.fps, codec="libx264", pix_fmt_out="yuv420p",
                output_params=["-crf", str(self.crf), "-movflags", "+faststart"], macro_block_size=1,
            )
            self._gen.send(None)
        self._gen.send(frame)
        self.frames += 1

    def __exit__(self, exc_type, exc, tb) -> None:
        if self._gen is not None:
            self._gen.close()
        if exc_type is None and self.frames:
            os.replace(self._tmp, self.path)
        elif self._tmp.exists():
            self._tmp.unlink()

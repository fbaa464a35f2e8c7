"""A motion library: clips plus sampling weights, with vectorised sampling and interpolation.

    lib = MotionLibrary.load("out/")            # library.toml + clips/*.npz
    ids = lib.sample_clips(n, rng)              # clip by weight
    t = lib.sample_times(ids, rng)              # time uniform in [0, duration]
    s = lib.state(ids, t)                       # MotionState, interpolated (lerp / slerp)
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from anyskill_cli.errors import InputFileError
from anyskill_cli.geometry.rotations import quat_slerp
from anyskill_cli.motion.clipfile import Clip, load_clip

LIBRARY_SCHEMA = "anyskill.library/1"


@dataclass
class MotionState:
    """Reference states of n samples (float64, quaternions w, x, y, z, world frame)."""

    root_pos: np.ndarray  # (n, 3)
    root_quat: np.ndarray  # (n, 4)
    root_lin_vel: np.ndarray  # (n, 3)
    root_ang_vel: np.ndarray  # (n, 3)
    dof_pos: np.ndarray  # (n, 28)
    dof_vel: np.ndarray  # (n, 28)
    body_pos: np.ndarray  # (n, 15, 3)
    body_quat: np.ndarray  # (n, 15, 4)
    body_lin_vel: np.ndarray  # (n, 15, 3)
    body_ang_vel: np.ndarray  # (n, 15, 3)
    contacts: np.ndarray  # (n, 2) bool


_LERP = ("root_pos", "root_lin_vel", "root_ang_vel", "dof_pos", "dof_vel", "body_pos", "body_lin_vel", "body_ang_vel")


class MotionLibrary:
    def __init__(self, clips: list[Clip], names: list[str], weights: np.ndarray, entries: list[dict] | None = None):
        if not clips:
            raise ValueError("a motion library needs at least one clip")
        self.clips = clips
        self.names = names
        w = np.asarray(weights, dtype=np.float64)
        self.weights = w / w.sum()
        self.entries = entries or [{} for _ in clips]
        self.fps = clips[0].fps
        self.num_frames = np.array([c.num_frames for c in clips])
        self.durations = (self.num_frames - 1) / self.fps
        self.starts = np.concatenate([[0], np.cumsum(self.num_frames)[:-1]])
        # Concatenate every array once so lookups are single fancy-indexing operations.
        self._data = {k: np.concatenate([getattr(c, k) for c in clips]).astype(np.float64) for k in _LERP}
        self._root_quat = np.concatenate([c.root_quat for c in clips]).astype(np.float64)
        self._body_quat = np.concatenate([c.body_quat for c in clips]).astype(np.float64)
        self._contacts = np.concatenate([c.contacts for c in clips])

    @property
    def num_clips(self) -> int:
        return len(self.clips)

    @classmethod
    def load(cls, directory: str | Path) -> "MotionLibrary":
        """Index and every clip; the first unreadable file is an InputFileError naming it."""
        d = Path(directory)
        entries = read_index(d)
        clips = [load_clip(d / e["file"]) for e in entries]
        return cls(clips, [e["name"] for e in entries], np.array([e["weight"] for e in entries]), entries)

    def sample_clips(self, n: int, rng: np.random.Generator) -> np.ndarray:
        return rng.choice(self.num_clips, size=n, p=self.weights)

    def sample_times(self, clip_ids: np.ndarray, rng: np.random.Generator, truncate: float = 0.0) -> np.ndarray:
        """Uniform times in [0, duration - truncate] (clamped at 0)."""
        hi = np.maximum(self.durations[clip_ids] - truncate, 0.0)
        return rng.uniform(0.0, 1.0, size=len(clip_ids)) * hi

    def state(self, clip_ids: np.ndarray, times: np.ndarray) -> MotionState:
        """Interpolated reference state; times are clamped to each clip's [0, duration]."""
        clip_ids = np.asarray(clip_ids)
        t = np.clip(np.asarray(times, dtype=np.float64), 0.0, self.durations[clip_ids]) * self.fps
        f0 = np.floor(t).astype(np.int64)
        f0 = np.minimum(f0, self.num_frames[clip_ids] - 1)
        f1 = np.minimum(f0 + 1, self.num_frames[clip_ids] - 1)
        w = t - f0
        i0 = self.starts[clip_ids] + f0
        i1 = self.starts[clip_ids] + f1
        out = {}
        for k, arr in self._data.items():
            ww = w.reshape((-1,) + (1,) * (arr.ndim - 1))
            out[k] = arr[i0] * (1 - ww) + arr[i1] * ww
        out["root_quat"] = quat_slerp(self._root_quat[i0], self._root_quat[i1], w)
        out["body_quat"] = quat_slerp(self._body_quat[i0], self._body_quat[i1], w[:, None])
        out["contacts"] = np.where((w < 0.5)[:, None], self._contacts[i0], self._contacts[i1])
        return MotionState(**out)


def read_index(directory: str | Path) -> list[dict]:
    """The clip entries of DIR/library.toml, each with a name, a file and a weight."""
    d = Path(directory)
    index = d / "library.toml"
    if not index.is_file():
        raise InputFileError(d, "no library.toml here; create a motion library with `anyskill retarget CLIPS --out DIR`")
    try:
        data = tomllib.loads(index.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputFileError(index, f"not valid TOML ({exc}); re-run `anyskill retarget` to rewrite it") from None
    if data.get("schema") != LIBRARY_SCHEMA:
        raise InputFileError(index, f"library schema {data.get('schema')!r} is not {LIBRARY_SCHEMA!r}; re-run `anyskill retarget`")
    entries = data.get("clips", [])
    if not entries:
        raise InputFileError(index, "the library lists no clips")
    for i, e in enumerate(entries):
        lacking = [k for k in ("name", "file", "weight") if k not in e]
        if lacking:
            raise InputFileError(index, f"clip entry {i + 1} has no {', '.join(lacking)}; re-run `anyskill retarget`")
        if not isinstance(e["weight"], (int, float)) or e["weight"] < 0:
            raise InputFileError(index, f"clip {e['name']!r}: weight must be a non-negative number, got {e['weight']!r}")
    return entries

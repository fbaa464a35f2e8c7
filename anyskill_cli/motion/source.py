"""The in-memory form every reader produces: a joint tree with per-frame local rotations.

Each joint sits at the start of its bone (BVH semantics). `offsets[j]` is the joint's position in
its parent's rest frame; 6-channel joints (Bandai) carry per-frame translations that replace the
offset. Rotations are local matrices (T, J, 3, 3). Units and axes are the source's own; the
retargeter detects them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from anyskill_cli.geometry.rotations import matrix_to_quat, quat_continuous, quat_slerp, quat_to_matrix


@dataclass
class SourceMotion:
    path: str
    format: str  # "bvh" | "amc"
    names: list[str]
    parents: np.ndarray  # (J,) parent index, -1 for the root
    offsets: np.ndarray  # (J, 3) rest offset from the parent
    rotations: np.ndarray  # (T, J, 3, 3) local rotations
    translations: np.ndarray  # (T, J, 3) local translations (offsets, or channel values)
    fps: float
    end_sites: dict[int, np.ndarray] = field(default_factory=dict)  # joint -> end offset (leaf joints)
    unit_hint: float | None = None  # metres per unit when the file says (ASF length)
    notes: list[str] = field(default_factory=list)

    @property
    def num_frames(self) -> int:
        return self.rotations.shape[0]

    def children(self, j: int) -> list[int]:
        return [int(c) for c in np.flatnonzero(self.parents == j)]

    def global_transforms(self) -> tuple[np.ndarray, np.ndarray]:
        """World positions (T, J, 3) and rotations (T, J, 3, 3) of every joint."""
        T, J = self.rotations.shape[:2]
        pos = np.zeros((T, J, 3))
        rot = np.zeros((T, J, 3, 3))
        for j in range(J):
            p = self.parents[j]
            if p < 0:
                pos[:, j] = self.translations[:, j]
                rot[:, j] = self.rotations[:, j]
            else:
                pos[:, j] = pos[:, p] + np.einsum("tij,tj->ti", rot[:, p], self.translations[:, j])
                rot[:, j] = rot[:, p] @ self.rotations[:, j]
        return pos, rot

    def rest_positions(self) -> np.ndarray:
        """Joint positions (J, 3) of the zero pose (all rotations identity, rest offsets)."""
        J = len(self.names)
        pos = np.zeros((J, 3))
        for j in range(J):
            p = self.parents[j]
            pos[j] = self.offsets[j] if p < 0 else pos[p] + self.offsets[j]
        return pos

    def trimmed(self, start: int, end: int) -> "SourceMotion":
        """The motion without its first `start` and last `end` frames."""
        stop = self.num_frames - end
        return SourceMotion(
            self.path, self.format, self.names, self.parents, self.offsets, self.rotations[start:stop],
            self.translations[start:stop], self.fps, self.end_sites, self.unit_hint, list(self.notes),
        )

    def resampled(self, fps: float) -> "SourceMotion":
        """The motion resampled to `fps`: slerp for rotations, linear for translations."""
        if abs(fps - self.fps) < 1e-6:
            return self
        T = self.num_frames
        duration = (T - 1) / self.fps
        n = int(np.floor(duration * fps + 0.01)) + 1  # tolerate headers like 0.0083333 s
        t = np.arange(n) / fps * self.fps
        i0 = np.clip(np.floor(t).astype(int), 0, T - 1)
        i1 = np.clip(i0 + 1, 0, T - 1)
        w = t - i0
        q = quat_continuous(matrix_to_quat(self.rotations))
        qi = quat_slerp(q[i0], q[i1], np.broadcast_to(w[:, None], (n, q.shape[1])))
        tr = self.translations[i0] * (1 - w)[:, None, None] + self.translations[i1] * w[:, None, None]
        return SourceMotion(
            self.path, self.format, self.names, self.parents, self.offsets, quat_to_matrix(qi), tr, fps,
            self.end_sites, self.unit_hint, self.notes + [f"resampled {self.fps:g} -> {fps:g} fps"],
        )


def clip_name(path: str | Path) -> str:
    """A clip name from a file path: the stem, with characters unsafe in file names replaced."""
    stem = Path(path).stem
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in stem)

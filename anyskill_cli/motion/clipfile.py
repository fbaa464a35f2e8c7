"""The versioned motion clip file (`clips/<name>.npz`).

Schema "anyskill.motion/1" (all arrays float32 unless noted; quaternions w, x, y, z):
    fps            ()           frames per second (30)
    root_pos       (T, 3)       pelvis position, z up, metres
    root_quat      (T, 4)       pelvis orientation
    root_lin_vel   (T, 3)       world frame
    root_ang_vel   (T, 3)       world frame
    dof_pos        (T, 28)      hinge angles in the simulator's order (humanoid.spec.DOF_NAMES)
    dof_vel        (T, 28)
    body_pos       (T, 15, 3)   world positions of the 15 bodies (humanoid.spec.BODY_NAMES order)
    body_quat      (T, 15, 4)
    body_lin_vel   (T, 15, 3)
    body_ang_vel   (T, 15, 3)
    contacts       (T, 2) bool  right foot, left foot planted
    meta           JSON string  schema, body and dof names, source, convention, notes
Velocities are central finite differences smoothed with a Gaussian (sigma 2 frames).
"""

from __future__ import annotations

import json
import os
import tempfile
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from anyskill_cli.errors import InputFileError
from anyskill_cli.geometry.rotations import (
    angular_velocity,
    gaussian_smooth,
    matrix_to_quat,
    quat_continuous,
)
from anyskill_cli.humanoid import spec

SCHEMA = "anyskill.motion/1"
ARRAYS = (
    "root_pos", "root_quat", "root_lin_vel", "root_ang_vel", "dof_pos", "dof_vel",
    "body_pos", "body_quat", "body_lin_vel", "body_ang_vel", "contacts",
)


@dataclass
class Clip:
    fps: float
    root_pos: np.ndarray
    root_quat: np.ndarray
    root_lin_vel: np.ndarray
    root_ang_vel: np.ndarray
    dof_pos: np.ndarray
    dof_vel: np.ndarray
    body_pos: np.ndarray
    body_quat: np.ndarray
    body_lin_vel: np.ndarray
    body_ang_vel: np.ndarray
    contacts: np.ndarray
    meta: dict

    @property
    def num_frames(self) -> int:
        return len(self.root_pos)

    @property
    def duration(self) -> float:
        return (self.num_frames - 1) / self.fps


def from_kinematics(
    fps: float, root_pos: np.ndarray, dof_pos: np.ndarray, body_pos: np.ndarray, body_rot: np.ndarray,
    contacts: np.ndarray, meta: dict, sigma: float = 2.0,
) -> Clip:
    """Build a clip from positions and rotations, deriving smoothed velocities."""
    dt = 1.0 / fps
    body_quat = quat_continuous(matrix_to_quat(body_rot))
    lin = gaussian_smooth(np.gradient(body_pos, dt, axis=0), sigma)
    ang = gaussian_smooth(angular_velocity(body_rot, dt), sigma)
    dof_vel = gaussian_smooth(np.gradient(dof_pos, dt, axis=0), sigma)
    f = np.float32
    return Clip(
        float(fps), root_pos.astype(f), body_quat[:, 0].astype(f), lin[:, 0].astype(f), ang[:, 0].astype(f),
        dof_pos.astype(f), dof_vel.astype(f), body_pos.astype(f), body_quat.astype(f), lin.astype(f), ang.astype(f),
        contacts.astype(bool), meta,
    )


def plain_mode() -> int:
    """The mode a plain `open()` gives a new file (0666 less the umask), for files written through
    mkstemp (0600) and renamed into place: a library shared with other users stays readable."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def save_clip(clip: Clip, path: str | Path) -> None:
    """Write atomically (temp file + rename), so an interrupted run leaves no partial clip.

    The file gets the mode a plain `open()` would give (0666 less the umask): mkstemp's 0600 would
    make a library folder shared with other users unreadable to them."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    meta = dict(clip.meta, schema=SCHEMA, body_names=list(spec.BODY_NAMES), dof_names=list(spec.DOF_NAMES))
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".npz.tmp")
    os.close(fd)
    try:
        with open(tmp, "wb") as fh:
            np.savez_compressed(fh, fps=np.float32(clip.fps), meta=np.array(json.dumps(meta)), **{k: getattr(clip, k) for k in ARRAYS})
        os.chmod(tmp, plain_mode())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def load_clip(path: str | Path) -> Clip:
    """Read a clip; a missing, damaged or foreign file is an InputFileError naming it."""
    path = Path(path)
    if not path.is_file():
        raise InputFileError(path, "motion clip not found; run `anyskill retarget` to create clips")
    try:
        with np.load(path, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            schema = meta.get("schema")
            if schema != SCHEMA:
                raise InputFileError(path, f"motion schema {schema!r} is not {SCHEMA!r}; re-run `anyskill retarget` on the source clips")
            arrays = {k: data[k] for k in ARRAYS}
            fps = float(data["fps"])
    except (zipfile.BadZipFile, zlib.error, EOFError) as exc:  # truncated or overwritten: np.load reads a zip
        raise InputFileError(path, f"damaged motion clip ({exc}); re-run `anyskill retarget` to rewrite it") from None
    except (OSError, ValueError, KeyError) as exc:
        raise InputFileError(path, f"not an anyskill motion clip ({exc}); re-run `anyskill retarget`") from None
    if list(meta.get("dof_names", [])) != list(spec.DOF_NAMES):
        raise InputFileError(path, "the clip's DoF order differs from this humanoid's; re-run `anyskill retarget`")
    return Clip(fps=fps, meta=meta, **arrays)

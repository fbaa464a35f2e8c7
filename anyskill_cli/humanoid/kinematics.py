"""Forward kinematics of the humanoid in numpy, batched over frames (no simulator needed).

Conventions: root rotation as a matrix (..., 3, 3); DoF positions (..., 28) in the MuJoCo hinge
convention of `spec`; outputs are world body positions (..., 15, 3) and rotations (..., 15, 3, 3).
"""

from __future__ import annotations

import numpy as np

from anyskill_cli.geometry.rotations import axis_rotation
from anyskill_cli.humanoid import spec


def local_rotations(dof: np.ndarray) -> np.ndarray:
    """Local rotation of every body relative to its parent (..., 15, 3, 3); identity for the root and hands."""
    shape = dof.shape[:-1]
    out = np.broadcast_to(np.eye(3), shape + (spec.NUM_BODIES, 3, 3)).copy()
    for body, start, n in spec.JOINT_BODIES:
        b = spec.BODIES[body]
        m = axis_rotation(b.axes[0], dof[..., start])
        for k in range(1, n):
            m = m @ axis_rotation(b.axes[k], dof[..., start + k])
        out[..., body, :, :] = m
    return out


def forward(root_pos: np.ndarray, root_rot: np.ndarray, dof: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World positions (..., 15, 3) and rotations (..., 15, 3, 3) of all bodies."""
    local = local_rotations(dof)
    shape = dof.shape[:-1]
    pos = np.zeros(shape + (spec.NUM_BODIES, 3))
    rot = np.zeros(shape + (spec.NUM_BODIES, 3, 3))
    pos[..., 0, :] = root_pos
    rot[..., 0, :, :] = root_rot
    for i in range(1, spec.NUM_BODIES):
        p = spec.PARENTS[i]
        pos[..., i, :] = pos[..., p, :] + np.einsum("...ij,j->...i", rot[..., p, :, :], spec.OFFSETS[i])
        rot[..., i, :, :] = rot[..., p, :, :] @ local[..., i, :, :]
    return pos, rot


def _geom_points() -> list[tuple[int, np.ndarray, float]]:
    """(body, points in the body frame, radius) describing each geom's extreme points."""
    out = []
    for i, b in enumerate(spec.BODIES):
        for g in b.geoms:
            if g.kind == "sphere":
                out.append((i, np.array([g.pos]), g.size[0]))
            elif g.kind == "capsule":
                out.append((i, np.array([g.fromto[:3], g.fromto[3:]]), g.size[0]))
            else:
                corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * np.array(g.size)
                out.append((i, corners + np.array(g.pos), 0.0))
    return out


GEOM_POINTS = _geom_points()


def _points_table() -> tuple[np.ndarray, np.ndarray, np.ndarray, dict[int, slice]]:
    """GEOM_POINTS flattened and grouped by body, so lowest_points is a few array operations."""
    bodies, local, radius = [], [], []
    for body, pts, r in GEOM_POINTS:
        for p in pts:
            bodies.append(body)
            local.append(p)
            radius.append(r)
    order = np.argsort(bodies, kind="stable")
    b = np.array(bodies)[order]
    slices = {int(k): slice(int(np.searchsorted(b, k)), int(np.searchsorted(b, k, side="right"))) for k in np.unique(b)}
    return b, np.array(local, dtype=np.float64)[order], np.array(radius)[order], slices


_PT_BODY, _PT_LOCAL, _PT_RADIUS, _PT_SLICES = _points_table()
_PT_OWNERS = np.array(list(_PT_SLICES))
_PT_STARTS = np.array([sl.start for sl in _PT_SLICES.values()])


def lowest_points(body_pos: np.ndarray, body_rot: np.ndarray) -> np.ndarray:
    """Height of the lowest point of each body's geometry (..., 15) (inf for bodies without geoms)."""
    lead = body_pos.shape[:-2]
    pos = body_pos.reshape(-1, spec.NUM_BODIES, 3)
    rot = body_rot.reshape(-1, spec.NUM_BODIES, 3, 3)
    z = pos[:, _PT_BODY, 2] + np.einsum("npj,pj->np", rot[:, _PT_BODY, 2, :], _PT_LOCAL) - _PT_RADIUS
    low = np.full(pos.shape[:2], np.inf)
    low[:, _PT_OWNERS] = np.minimum.reduceat(z, _PT_STARTS, axis=1)  # points are grouped by body
    return low.reshape(lead + (spec.NUM_BODIES,))


def foot_corners(body_pos: np.ndarray, body_rot: np.ndarray, foot: int) -> np.ndarray:
    """World positions (..., 8, 3) of the corners of a foot's box."""
    for body, pts, _ in GEOM_POINTS:
        if body == foot:
            return body_pos[..., foot, None, :] + np.einsum("...ij,kj->...ki", body_rot[..., foot, :, :], pts)
    raise ValueError(f"body {foot} has no box")


def centre_of_mass(body_pos: np.ndarray, body_rot: np.ndarray) -> np.ndarray:
    """Whole-body centre of mass (..., 3) from body positions (..., 15, 3) and rotations (..., 15, 3, 3)."""
    com = body_pos + np.einsum("...bij,bj->...bi", body_rot, spec.BODY_COM)
    return np.einsum("...bi,b->...i", com, spec.MASSES) / spec.TOTAL_MASS


def centre_of_mass_velocity(body_rot: np.ndarray, body_lin_vel: np.ndarray, body_ang_vel: np.ndarray) -> np.ndarray:
    """Velocity (..., 3) of the whole-body centre of mass from the bodies' world-frame origin
    velocities and angular velocities (..., 15, 3) and rotations (..., 15, 3, 3)."""
    r = np.einsum("...bij,bj->...bi", body_rot, spec.BODY_COM)
    v = body_lin_vel + np.cross(body_ang_vel, r)
    return np.einsum("...bi,b->...i", v, spec.MASSES) / spec.TOTAL_MASS


def _cross2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _hull(points: np.ndarray) -> np.ndarray:
    """Convex hull (k, 2) of 2-D points (n, 2), counter-clockwise (Andrew's monotone chain)."""
    pts = points[np.lexsort((points[:, 1], points[:, 0]))]

    def half(seq: np.ndarray) -> list[np.ndarray]:
        out: list[np.ndarray] = []
        for p in seq:
            while len(out) >= 2 and _cross2(out[-1] - out[-2], p - out[-2]) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return np.array(lower[:-1] + upper[:-1])


def distance_outside(point: np.ndarray, polygon: np.ndarray) -> float:
    """How far (m) a 2-D point lies outside a convex counter-clockwise polygon (k, 2); 0 inside."""
    a, b = polygon, np.roll(polygon, -1, axis=0)
    edge = b - a
    if not np.any(_cross2(edge, point - a) < 0):
        return 0.0
    t = np.clip(np.einsum("ki,ki->k", point - a, edge) / np.maximum(np.einsum("ki,ki->k", edge, edge), 1e-12), 0, 1)
    return float(np.min(np.linalg.norm(a + t[:, None] * edge - point, axis=-1)))


def support_polygon(body_pos: np.ndarray, body_rot: np.ndarray, feet: tuple[int, ...]) -> np.ndarray:
    """Convex hull (k, 2) of the soles of `feet` for one frame (bodies (15, 3), (15, 3, 3))."""
    soles = []
    for foot in feet:
        corners = foot_corners(body_pos, body_rot, foot)
        soles.append(corners[np.argsort(corners[:, 2])[:4], :2])  # the four lowest corners
    return _hull(np.concatenate(soles))

"""Self-penetration of the humanoid: overlap depth between collision shapes of non-adjacent bodies.

Every collision shape of `humanoid.spec` is a swept sphere: a segment (two end points in the body
frame, equal for a sphere) and a radius. Two shapes overlap by `r1 + r2 - distance(segments)`.
The foot boxes are replaced by their inscribed capsule along the foot's long axis, so a reported
foot overlap is a lower bound of the box's (never a false positive near the box's corners).
Bodies joined by a joint are skipped, as MuJoCo does: their shapes touch by construction.
"""

from __future__ import annotations

import numpy as np

from anyskill_cli.humanoid import spec

_EPS = 1e-12


def _shape_table() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(body index (G,), end points in the body frame (G, 2, 3), radius (G,)) of every shape."""
    bodies, ends, radii = [], [], []
    for i, body in enumerate(spec.BODIES):
        for g in body.geoms:
            if g.kind == "sphere":
                p = np.array(g.pos, dtype=np.float64)
                seg, r = np.stack([p, p]), g.size[0]
            elif g.kind == "capsule":
                seg, r = np.array(g.fromto, dtype=np.float64).reshape(2, 3), g.size[0]
            else:  # box: inscribed capsule along its longest half-extent
                half = np.array(g.size, dtype=np.float64)
                axis = int(half.argmax())
                r = float(np.delete(half, axis).min())
                d = np.zeros(3)
                d[axis] = half[axis] - r
                seg = np.array(g.pos) + np.stack([-d, d])
            bodies.append(i)
            ends.append(seg)
            radii.append(r)
    return np.array(bodies), np.array(ends), np.array(radii, dtype=np.float64)


SHAPE_BODY, SHAPE_ENDS, SHAPE_RADIUS = _shape_table()


def _pairs() -> np.ndarray:
    """(P, 2) shape index pairs on different bodies that are not parent and child."""
    out = []
    for a in range(len(SHAPE_BODY)):
        for b in range(a + 1, len(SHAPE_BODY)):
            ba, bb = SHAPE_BODY[a], SHAPE_BODY[b]
            if ba != bb and spec.PARENTS[ba] != bb and spec.PARENTS[bb] != ba:
                out.append((a, b))
    return np.array(out)


PAIRS = _pairs()


def segment_distance(p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """Shortest distance (...) between segments p0-p1 and q0-q1 (each (..., 3)); points allowed.

    The closest-point parameters are found in closed form and clamped to the segments, with
    degenerate segments (spheres) handled by their own branches.
    """
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a = np.sum(d1 * d1, -1)
    e = np.sum(d2 * d2, -1)
    f = np.sum(d2 * r, -1)
    c = np.sum(d1 * r, -1)
    b = np.sum(d1 * d2, -1)
    pa, pe = a > _EPS, e > _EPS
    a_ = np.where(pa, a, 1.0)
    e_ = np.where(pe, e, 1.0)
    denom = a * e - b * b
    s = np.where(denom > _EPS, np.clip((b * f - c * e) / np.where(denom > _EPS, denom, 1.0), 0, 1), 0.0)
    s = np.where(pe, s, np.clip(-c / a_, 0, 1))  # q is a point: project it onto p
    s = np.where(pa, s, 0.0)
    t = np.where(pe, (b * s + f) / e_, 0.0)
    # t outside the segment: clamp it and recompute s for the clamped end
    low, high = pe & (t < 0), pe & (t > 1)
    s = np.where(low & pa, np.clip(-c / a_, 0, 1), s)
    s = np.where(high & pa, np.clip((b - c) / a_, 0, 1), s)
    t = np.clip(t, 0, 1)
    gap = (p0 + d1 * s[..., None]) - (q0 + d2 * t[..., None])
    return np.linalg.norm(gap, axis=-1)


def overlap_depth(p0: np.ndarray, p1: np.ndarray, r1: np.ndarray | float, q0: np.ndarray, q1: np.ndarray,
                  r2: np.ndarray | float) -> np.ndarray:
    """Penetration depth (...) in metres of two capsules (a sphere when its ends coincide); 0 apart."""
    return np.maximum(0.0, np.asarray(r1) + np.asarray(r2) - segment_distance(p0, p1, q0, q1))


def world_shapes(body_pos: np.ndarray, body_rot: np.ndarray) -> np.ndarray:
    """End points (..., G, 2, 3) in the world of every shape, from body positions (..., 15, 3) and
    rotations (..., 15, 3, 3)."""
    rot = body_rot[..., SHAPE_BODY, :, :]
    return body_pos[..., SHAPE_BODY, None, :] + np.einsum("...gij,gkj->...gki", rot, SHAPE_ENDS)


def pair_depths(body_pos: np.ndarray, body_rot: np.ndarray) -> np.ndarray:
    """Overlap depth (..., P) of every non-adjacent shape pair (`PAIRS`)."""
    w = world_shapes(body_pos, body_rot)
    a, b = w[..., PAIRS[:, 0], :, :], w[..., PAIRS[:, 1], :, :]
    return overlap_depth(a[..., 0, :], a[..., 1, :], SHAPE_RADIUS[PAIRS[:, 0]],
                         b[..., 0, :], b[..., 1, :], SHAPE_RADIUS[PAIRS[:, 1]])

"""Motion categories and sampling weights (paper section 4.1).

Primary group, by action scale: idle / walk / complex. Secondary group, by the limbs involved and
motion features: attack / crawl / jump / dance, or none. Both are computed from the retargeted
motion and can be overridden per clip.

Weights: with n_p and n_s the number of clips in a clip's primary and secondary group,
    w_i proportional to n_p(i)^-alpha * n_s(i)^-alpha      (alpha = `temper`, default 0.5)
so alpha = 0 samples clips uniformly and alpha = 1 gives every group the same total share; a
per-clip `weight` override multiplies the result. Weights are normalised to sum to 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anyskill_cli.humanoid import kinematics, spec

PRIMARY = ("idle", "walk", "complex")
SECONDARY = ("attack", "crawl", "jump", "dance", "none")


@dataclass
class MotionFeatures:
    mean_speed: float  # m/s, horizontal root speed
    travel: float  # m, horizontal path length
    vertical_range: float  # m, p95 - p5 of root height
    flight_frames: int  # longest run of frames with no body on the floor
    low_fraction: float  # share of frames with the root below 0.55 m
    peak_hand_speed: float  # m/s, hands relative to the root (p95; robust to capture glitches)
    peak_foot_speed: float  # m/s, feet relative to the root (p95)
    joint_activity: float  # rad/s, mean |DoF velocity|
    turning: float  # total |yaw change| of the root, degrees
    turning_rate: float = 0.0  # deg/s, turning over the clip's duration
    limb_speed: float = 0.0  # m/s, median speed of the fastest hand or foot relative to the root
    limb_burst: float = 0.0  # p95 / median of that speed: strikes are bursts, dance is sustained
    raised_fraction: float = 0.0  # share of frames on a support above the floor (support.py)

    def as_dict(self) -> dict:
        return {k: round(float(v), 4) for k, v in self.__dict__.items()}


def features(fps: float, root_pos: np.ndarray, body_pos: np.ndarray, body_rot: np.ndarray, dof_vel: np.ndarray,
             raised_fraction: float = 0.0) -> MotionFeatures:
    dt = 1.0 / fps
    vel = np.gradient(root_pos[:, :2], dt, axis=0)
    speed = np.linalg.norm(vel, axis=-1)
    low = kinematics.lowest_points(body_pos, body_rot).min(-1)
    airborne = low > 0.03
    longest = 0
    run = 0
    for a in airborne:
        run = run + 1 if a else 0
        longest = max(longest, run)
    rel = body_pos - body_pos[:, :1]
    rel_speed = np.linalg.norm(np.gradient(rel, dt, axis=0), axis=-1)
    hands = rel_speed[:, [spec.BODY_NAMES.index("right_hand"), spec.BODY_NAMES.index("left_hand")]]
    feet = rel_speed[:, list(spec.FOOT_IDS)]
    yaw = np.unwrap(np.arctan2(body_rot[:, 0, 1, 0], body_rot[:, 0, 0, 0]))
    limbs = np.concatenate([hands, feet], 1).max(-1)
    limb_median = float(np.median(limbs))
    turning = float(np.degrees(np.abs(np.diff(yaw)).sum())) if len(yaw) > 1 else 0.0
    return MotionFeatures(
        mean_speed=float(speed.mean()),
        travel=float(speed.sum() * dt),
        vertical_range=float(np.percentile(root_pos[:, 2], 95) - np.percentile(root_pos[:, 2], 5)),
        flight_frames=int(longest),
        low_fraction=float((root_pos[:, 2] < 0.55).mean()),
        peak_hand_speed=float(np.percentile(hands, 95)),
        peak_foot_speed=float(np.percentile(feet, 95)),
        joint_activity=float(np.abs(dof_vel).mean()),
        turning=turning,
        turning_rate=turning / max((len(yaw) - 1) * dt, dt),
        limb_speed=limb_median,
        limb_burst=float(np.percentile(limbs, 95)) / max(limb_median, 0.05),
        raised_fraction=float(raised_fraction),
    )


def classify(f: MotionFeatures) -> tuple[str, str]:
    """(primary, secondary) from motion features; thresholds are documented in the README.

    Measured against the labelled clips of ../shared/mocap (`anyskill motions categories-check`):
    a jump is high, airborne for a while (not hanging) and not spinning; a strike is a burst of
    limb speed far above the clip's median; a dance is sustained joint activity while turning,
    not travelling fast and not climbing. Primary: any of those is complex, as is climbing."""
    if f.low_fraction > 0.3:
        secondary = "crawl"
    elif 8 <= f.flight_frames <= 60 and f.vertical_range >= 0.3 and f.turning_rate < 45:
        secondary = "jump"
    elif f.limb_burst >= 4.4 and f.limb_speed >= 0.2:
        secondary = "attack"
    elif f.joint_activity >= 0.6 and f.turning_rate >= 40 and f.mean_speed < 1.2 and f.raised_fraction < 0.2:
        secondary = "dance"
    else:
        secondary = "none"
    if secondary != "none" or f.raised_fraction > 0.2 or f.vertical_range > 0.25 or f.low_fraction > 0.1:
        primary = "complex"
    elif f.mean_speed >= 0.3 and f.travel >= 1.0:
        primary = "walk"
    elif f.mean_speed < 0.3:
        primary = "idle"
    else:
        primary = "complex"
    return primary, secondary


def sampling_weights(primary: list[str], secondary: list[str], temper: float = 0.5, multipliers: list[float] | None = None) -> np.ndarray:
    """Weights rebalancing rare groups (see the module docstring for the formula)."""
    p = np.array(primary)
    s = np.array(secondary)
    n_p = np.array([np.sum(p == g) for g in p], dtype=np.float64)
    n_s = np.array([np.sum(s == g) for g in s], dtype=np.float64)
    w = n_p**-temper * n_s**-temper
    if multipliers is not None:
        w = w * np.asarray(multipliers, dtype=np.float64)
    return w / w.sum()


def group_shares(groups: list[str], weights: np.ndarray, names: tuple[str, ...]) -> dict[str, dict[str, float]]:
    """Share of each group by clip count ("before") and by sampling weight ("after")."""
    g = np.array(groups)
    n = max(len(g), 1)
    return {
        name: {"clips": int(np.sum(g == name)), "before": round(float(np.sum(g == name)) / n, 4), "after": round(float(weights[g == name].sum()), 4)}
        for name in names
    }

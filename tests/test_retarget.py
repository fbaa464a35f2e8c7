"""Acceptance of the retargeter on the whole real mocap set (one retarget run per session)."""

import numpy as np

from anyskill_cli.humanoid import spec
from anyskill_cli.motion.clipfile import load_clip


def test_quality_on_all_shared_mocap(full_library):
    res = full_library
    assert not res.failed, res.failed
    assert len(res.clips) == 100
    o = res.overall
    assert o["max_penetration_m"] <= 0.01
    assert o["segment_angle_error_deg"]["mean"] <= 6.0
    assert o["segment_angle_error_deg"]["p95_upper_bound"] <= 15.0
    for c in res.clips:
        r = c["report"]
        assert r["max_penetration_m"] <= 0.01, c["name"]
        # no worse than the source's own skate on the same frames (1 mm/s tolerance)
        assert r["foot_skate_mps"] <= r["source_foot_skate_mps"] + 1e-3, c["name"]


def test_real_mocap_stands_still_on_balance(full_library):
    # Real people standing still keep their centre of mass over their feet; the ones that do not
    # are CMU subject 1, climbing and hanging in a playground, and a few centimetres elsewhere.
    off = full_library.overall["off_balance_clips"]
    assert len(off) <= 12, off
    for c in full_library.clips:
        bal = c["report"]["still_balance"]
        if not c["name"].startswith(("cmu_bvh_01_", "cmu_amc_01_")):
            assert bal["com_outside_support_max_m"] <= 0.08, (c["name"], bal)


def test_every_dof_inside_its_range(full_library):
    for c in full_library.clips:
        clip = load_clip(full_library.out / c["file"])
        assert (clip.dof_pos >= spec.DOF_LOWER - 1e-5).all() and (clip.dof_pos <= spec.DOF_UPPER + 1e-5).all(), c["name"]
        assert clip.fps == 30.0


def _aligned_rms(a: np.ndarray, b: np.ndarray) -> float:
    best = np.inf
    for off in range(-4, 5):
        x, y = (a[off:], b) if off >= 0 else (a, b[-off:])
        n = min(len(x), len(y))
        best = min(best, float(np.sqrt(((x[:n] - y[:n]) ** 2).sum(-1).mean())))
    return best


def test_same_trial_in_both_formats_agrees(full_library):
    out = full_library.out / "clips"
    for amc, bvh in (("cmu_amc_07_07_05-walk", "cmu_bvh_07_05"), ("cmu_amc_09_09_06-run", "cmu_bvh_09_06")):
        a = load_clip(out / f"{amc}.npz").body_pos
        b = load_clip(out / f"{bvh}.npz").body_pos
        assert _aligned_rms(a, b) < 0.02


def test_planted_feet_stay_on_the_floor(full_library):
    from anyskill_cli.geometry.rotations import quat_to_matrix
    from anyskill_cli.humanoid import kinematics

    clip = load_clip(full_library.out / "clips" / "cmu_bvh_07_05.npz")
    low = kinematics.lowest_points(clip.body_pos.astype(float), quat_to_matrix(clip.body_quat.astype(float)))
    for k, foot in enumerate(spec.FOOT_IDS):
        planted = clip.contacts[:, k]
        assert planted.mean() > 0.3  # a walk spends a good share of time on each foot
        gap = np.abs(low[planted, foot])
        # sole on the floor: no sinking, no floating (the last frames of a stance, as the heel
        # lifts and the leg reaches full extension, may leave it up to 2 cm)
        assert np.median(gap) < 0.001 and np.percentile(gap, 90) < 0.01 and gap.max() < 0.02


def test_group_distribution_rebalanced(full_library):
    # Categories are correlated (dances, strikes and jumps are all primary "complex"), so the most
    # common primary group can gain share from its rare secondaries; what the formula guarantees is
    # checked instead: the rare secondary gains and the common one loses, the (primary, secondary)
    # cells end up more even, and with the secondary fixed a rarer primary weighs more.
    groups = full_library.overall["groups"]["secondary"]
    shares = [g for g in groups.values() if g["clips"] > 0]
    rare = min(shares, key=lambda g: g["clips"])
    common = max(shares, key=lambda g: g["clips"])
    assert rare["after"] > rare["before"] and common["after"] < common["before"]
    clips = full_library.clips
    cells: dict = {}
    for c in clips:
        n, w = cells.get((c["primary"], c["secondary"]), (0, 0.0))
        cells[(c["primary"], c["secondary"])] = (n + 1, w + c["weight"])
    count = np.array([n for n, _ in cells.values()], float) / len(clips)
    weight = np.array([w for _, w in cells.values()])
    entropy = lambda x: float(-(x * np.log(x)).sum())  # noqa: E731
    assert entropy(weight / weight.sum()) > entropy(count)
    n_primary = {g: v["clips"] for g, v in full_library.overall["groups"]["primary"].items()}
    for a in clips:
        for b in clips:
            if a["secondary"] == b["secondary"] and n_primary[a["primary"]] < n_primary[b["primary"]]:
                assert a["weight"] > b["weight"], (a["name"], b["name"])

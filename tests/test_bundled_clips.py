"""The bundled clips are physically possible: planted feet lie flat and standing still stays balanced."""

import json

import numpy as np

from anyskill_cli.humanoid import spec
from anyskill_cli.motion.clipfile import load_clip
from anyskill_cli.geometry.rotations import quat_to_matrix


def test_still_frames_keep_the_centre_of_mass_over_the_feet(bundled_library):
    report = json.loads((bundled_library / "report.json").read_text())["clips"]
    for name, clip in report.items():
        bal = clip["still_balance"]
        assert bal["com_outside_support_fraction"] <= 0.05, (name, bal)
        assert bal["com_outside_support_max_m"] <= 0.05, (name, bal)
    # the squat stands still at the bottom: those frames are judged, not skipped
    assert report["squat"]["still_balance"]["still_frames"] >= 60


def test_planted_feet_are_flat(bundled_library):
    for path in sorted((bundled_library / "clips").glob("*.npz")):
        clip = load_clip(path)
        rot = quat_to_matrix(clip.body_quat.astype(float))
        for k, foot in enumerate(spec.FOOT_IDS):
            planted = clip.contacts[:, k]
            tilt = np.degrees(np.arccos(np.clip(rot[planted, foot, 2, 2], -1.0, 1.0)))
            # (a jump's take-off and landing frames stand on the toes)
            assert planted.any() and np.percentile(tilt, 90) < 3.0, (path.name, k, tilt)


def test_the_walk_moves_like_a_walk(bundled_library):
    """Planted feet stay put and the hips move smoothly: the generator's walk once dragged its
    swinging feet along the floor (1.1 m/s of foot sliding) and stopped the hips at every step.
    It starts and ends standing on both feet, as a controller and a high-level policy start, and
    speeds up and slows down smoothly (measured: 0 to 0.79 m/s and back, at most 0.036 m/s a frame)."""
    from anyskill_cli.eval.metrics import clip_motion_metrics

    walk = clip_motion_metrics(bundled_library / "clips" / "walk.npz")
    assert walk["foot_skating_mps"] < 0.15 and walk["mean_jerk_mps3"] < 100.0, walk
    clip = load_clip(bundled_library / "clips" / "walk.npz")
    speed = np.linalg.norm(np.diff(clip.body_pos[:, 0, :2], axis=0), axis=-1) * clip.fps
    half = int(clip.fps) // 2
    assert speed[:half].max() < 0.01 and speed[-half:].max() < 0.01, speed  # standing at both ends
    assert clip.contacts[:half].all() and clip.contacts[-half:].all()
    middle = speed[len(speed) // 3: 2 * len(speed) // 3]
    assert 0.6 < middle.mean() < 1.2 and middle.min() > 0.9 * middle.mean(), middle  # a steady pace, no stops
    assert np.abs(np.diff(speed)).max() < 0.1, speed  # no sudden start or stop (3 m/s^2)
    assert clip.contacts.any(axis=1).all() and clip.contacts.all(axis=1).mean() > 0.1  # never airborne; double support


def test_each_pose_check_finds_its_own_clip(bundled_library):
    """The state checks of arms out, arms forward, bowed, hands above the head, on the hips and on
    the head, on the bundled clips that perform them: each is true in its own clip's held middle and false through the
    clips that do something else, but for arms forward where the arms pass through or hold a
    forward reach (raising the arms, the squat's bottom, the twist, the jump's swing) and the
    jump's arms swinging above the head, and the hands out and over the head on their way to it and from it. The right hand alone is up in right_arm_up and in the wave
    (raised beside the head, above its centre); no bundled clip raises the left alone."""
    from anyskill_cli.eval.pose_checks import body_poses, hands_above_head

    own = {"arms_sides": "arms_out_to_sides", "reach_forward": "arms_forward", "bow": "bowed", "raise_arms": "above",
           "wave": "right_hand_up", "right_arm_up": "right_hand_up", "hands_on_hips": "hands_on_hips",
           "hands_on_head": "hands_on_head"}
    shares = {}
    for path in sorted((bundled_library / "clips").glob("*.npz")):
        pos = load_clip(path).body_pos.astype(float)
        checks = {**body_poses(pos), "above": hands_above_head(pos)}
        mid = len(pos) // 2
        shares[path.stem] = {k: float(v.mean()) for k, v in checks.items()}
        if path.stem in own:
            assert checks[own[path.stem]][mid - 5:mid + 5].all(), (path.stem, shares[path.stem])
    for clip, share in shares.items():
        for check, value in share.items():
            if own.get(clip) == check:
                assert value > 0.4, (clip, share)
            elif check == "arms_forward" and clip in ("raise_arms", "squat", "twist", "jump"):
                assert value < 0.3, (clip, share)
            elif check == "above" and clip == "jump":
                assert value < 0.3, (clip, share)
            elif check in ("arms_out_to_sides", "above") and clip == "hands_on_head":  # on the way up and down
                assert value < 0.15, (clip, share)
            else:
                assert value == 0.0, (clip, check, share)


def test_the_standing_clips_keep_the_centre_of_mass_over_the_feet_throughout(bundled_library):
    """Every frame of the clips a controller holds in place (bow, reach forward: the hips move back
    to balance the trunk and the arms), not only the still ones: the centre of mass over the soles."""
    from anyskill_cli.humanoid import kinematics

    for name in ("arms_sides", "reach_forward", "bow", "twist", "hands_on_hips", "hands_on_head", "right_arm_up"):
        clip = load_clip(bundled_library / "clips" / f"{name}.npz")
        pos, rot = clip.body_pos.astype(float), quat_to_matrix(clip.body_quat.astype(float))
        com = kinematics.centre_of_mass(pos, rot)
        out = [kinematics.distance_outside(com[t, :2], kinematics.support_polygon(pos[t], rot[t], spec.FOOT_IDS))
               for t in range(len(pos))]
        assert clip.contacts.all() and max(out) < 0.01, (name, max(out))

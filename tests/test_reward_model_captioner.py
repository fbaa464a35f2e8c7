"""The rule-based captioner on hand-built poses, and the pose sampler's filters."""

import numpy as np
import pytest

from anyskill_cli.reward.humanoid_clip import captioner, poses
from anyskill_cli.reward.humanoid_clip.geometry import qpos_bodies


def labels_of(q: np.ndarray) -> captioner.Labels:
    pos, rot = qpos_bodies(q)
    return captioner.label_poses(pos, rot)[0]


@pytest.mark.parametrize("arms,torso,legs,expect", [
    ("down", "upright", "stand", dict(whole="stand", arms="down", torso="upright", legs=None)),
    ("overhead", "upright", "stand", dict(arms="overhead")),
    (("overhead", "down"), "upright", "stand", dict(arms="one_up")),
    ("forward", "upright", "stand", dict(arms="forward")),
    ("side", "upright", "stand", dict(arms="sides")),
    ("hip", "upright", "stand", dict(arms="hips")),
    ("head", "upright", "stand", dict(arms="head")),
    ("down", "lean_forward", "stand", dict(torso="lean_forward", whole="stand")),
    ("down", "bow", "stand", dict(torso="bow")),
    ("down", "lean_back", "stand", dict(torso="lean_back")),
    ("down", "lean_side", "stand", dict(torso="lean_side")),
    ("down", "twisted", "stand", dict(torso="twisted")),
    ("down", "upright", "apart", dict(legs="apart", whole="stand")),
    ("down", "upright", "together", dict(legs="together")),
    ("down", "upright", "lunge", dict(legs="lunge")),
    ("down", "upright", "knee_up", dict(legs="knee_up", whole="stand")),
    ("down", "upright", "kick", dict(legs="kick")),
    ("down", "lean_forward", "squat", dict(legs="squat", whole="crouch")),
    ("down", "upright", "kneel", dict(legs="kneel")),
    ("down", "upright", "kneel_one", dict(legs="kneel")),
    ("down", "upright", "sit", dict(whole="sit", legs=None)),
    ("down", "upright", "lie_up", dict(whole="lie_up", torso=None)),
    ("down", "upright", "lie_down", dict(whole="lie_down")),
])
def test_canonical_poses_get_their_labels(arms, torso, legs, expect):
    got = labels_of(poses.build(arms, torso, legs, yaw=37.0)).as_dict()
    for fam, lab in expect.items():
        assert got[fam] == lab, (fam, got)


def test_labels_do_not_depend_on_heading_or_position():
    a = poses.build("side", "lean_forward", "apart", yaw=0.0)
    b = poses.build("side", "lean_forward", "apart", yaw=123.0)
    b[:2] += (4.0, -2.5)
    assert labels_of(a) == labels_of(b)


def test_lifted_pose_is_in_the_air_and_grounded_one_is_not():
    assert labels_of(poses.build(lift=0.3)).whole == "air"
    assert labels_of(poses.build(lift=0.0)).whole == "stand"


def test_captions_are_reproducible_distinct_and_name_the_labels():
    lab = captioner.Labels(whole="stand", legs=None, arms="overhead", torso=None)
    a, b = captioner.captions(lab, seed=5, k=4), captioner.captions(lab, seed=5, k=4)
    assert a == b and len(set(a)) == len(a) >= 3
    vocab = [w for style in (0, 1) for fam, l in (("whole", "stand"), ("arms", "overhead"))
             for w in captioner.PHRASES[fam][l][style]]
    for c in a:
        assert any(w in c for w in vocab), c


def test_held_out_wordings_never_appear_in_training_captions():
    rng = np.random.default_rng(0)
    held = {captioner.wordings(f, l, s, heldout=True)[0] for f in captioner.FAMILIES for l in captioner.LABELS[f]
            for s in ("describe", "command")}
    for _ in range(300):
        lab = captioner.Labels(*(str(rng.choice(captioner.LABELS[f])) for f in captioner.FAMILIES))
        for c in captioner.captions(lab, seed=int(rng.integers(1 << 30)), k=4, category="walk"):
            assert not any(h in c for h in held), c


def test_held_out_wordings_are_not_inside_training_ones():
    train = {w for f in captioner.FAMILIES for l in captioner.LABELS[f] for s in ("describe", "command")
             for w in captioner.wordings(f, l, s)}
    for f in captioner.FAMILIES:
        for l in captioner.LABELS[f]:
            for s in ("describe", "command"):
                h = captioner.wordings(f, l, s, heldout=True)[0]
                assert not any(h in w for w in train), (h, [w for w in train if h in w])


def test_a_composed_caption_says_what_it_names_as_the_stored_captions_do():
    # mentions() reads it back from the words, and may find more ("standing on one leg" for a
    # standing frame); every family the composer named must be found, with its label.
    from anyskill_cli.reward.humanoid_clip.batches import NOT_NAMED, mentions, named_code

    rng = np.random.default_rng(1)
    for _ in range(200):
        lab = captioner.Labels(*(str(rng.choice(captioner.LABELS[f])) if rng.random() < 0.8 else None
                                 for f in captioner.FAMILIES))
        cat = "dance" if rng.random() < 0.3 else None
        for text, named in captioner.coded_captions(lab, int(rng.integers(1 << 30)), 4, cat):
            assert all(named[f] == getattr(lab, f) for f in named if f != "category"), (text, named)
            assert named.get("category") in (None, cat)
            code, found = named_code(named), mentions(text, lab.as_dict(), cat)
            assert np.all((code == NOT_NAMED) | (code == found)), (text, code, found)


def test_zero_shot_texts_are_no_training_wording():
    from anyskill_cli.reward.humanoid_clip.evaluate import ZERO_SHOT_SETS

    train = {w for f in captioner.FAMILIES for l in captioner.LABELS[f] for s in ("describe", "command")
             for w in captioner.wordings(f, l, s)}
    for text, _ in sum(ZERO_SHOT_SETS.values(), ()):
        assert not any(text in w for w in train), text
        assert text not in train


def test_data_of_an_earlier_captioner_with_the_same_rules_gives_labels_not_captions():
    assert captioner.same_labels("humanoid-captioner/1") and captioner.same_labels(captioner.CAPTIONER_VERSION)
    assert not captioner.same_labels("humanoid-captioner/0") and not captioner.same_labels(None)


def test_no_label_no_caption():
    assert captioner.captions(captioner.Labels(None, None, None, None), seed=0) == []


def test_sampler_poses_are_in_range_on_the_floor_and_collision_free():
    from anyskill_cli.humanoid import kinematics, spec

    rng = np.random.default_rng(3)
    q = np.array([poses.sample_pose(rng) for _ in range(12)])
    assert np.all(q[:, 7:] >= spec.DOF_LOWER - 1e-9) and np.all(q[:, 7:] <= spec.DOF_UPPER + 1e-9)
    pos, rot = qpos_bodies(q)
    low = kinematics.lowest_points(pos, rot).min(axis=1)
    assert np.all(low > -1e-6)
    assert not poses.self_collision(pos, rot).any()


def test_filters_reject_what_they_should():
    # The right arm swung in across the body passes through the pelvis; crossed legs intersect.
    q = poses.build("down")
    d = poses.D
    q[7 + d["right_shoulder_x"]] = np.deg2rad(30)
    assert poses.self_collision(*qpos_bodies(q))[0]
    q = poses.build("down")
    q[7 + d["right_hip_x"]], q[7 + d["left_hip_x"]] = np.deg2rad(15), np.deg2rad(-15)
    assert poses.self_collision(*qpos_bodies(q))[0]
    assert not poses.self_collision(*qpos_bodies(poses.build("down")))[0]
    # Standing on one leg with the pelvis not over it topples; the sampler leans over the foot.
    dof = np.zeros(28)
    dof[d["left_hip_y"]], dof[d["left_knee_y"]] = np.deg2rad(-100), np.deg2rad(100)
    pos, rot = qpos_bodies(poses.place(dof, np.eye(3)))
    assert not poses.balanced(pos, rot)[0]
    pos, rot = qpos_bodies(poses.build(legs="knee_up"))
    assert poses.balanced(pos, rot)[0]


def test_sampler_is_deterministic():
    a = [poses.sample_pose(np.random.default_rng(11)) for _ in range(2)]
    np.testing.assert_array_equal(a[0], a[1])

import numpy as np
import pytest

from anyskill_cli.motion import categories
from anyskill_cli.motion.categories import MotionFeatures, classify, sampling_weights
from anyskill_cli.motion.library import MotionLibrary


def feats(**kw) -> MotionFeatures:
    base = dict(mean_speed=0.05, travel=0.2, vertical_range=0.02, flight_frames=0, low_fraction=0.0,
                peak_hand_speed=1.0, peak_foot_speed=0.5, joint_activity=0.2, turning=10.0)
    base.update(kw)
    return MotionFeatures(**base)


def test_classification_of_hand_built_features():
    assert classify(feats()) == ("idle", "none")
    assert classify(feats(mean_speed=1.2, travel=5.0, peak_foot_speed=2.5)) == ("walk", "none")
    assert classify(feats(vertical_range=0.4, flight_frames=12)) == ("complex", "jump")
    assert classify(feats(low_fraction=0.6, vertical_range=0.3))[1] == "crawl"
    assert classify(feats(joint_activity=1.1, turning=900, turning_rate=90, mean_speed=0.5, travel=3.0)) == ("complex", "dance")
    # the same activity while climbing (on a support above the floor) is not a dance
    assert classify(feats(joint_activity=1.1, turning_rate=90, mean_speed=0.5, raised_fraction=0.5))[1] == "none"
    # a burst of limb speed far above the clip's median is a strike; a sustained fast limb is not
    assert classify(feats(limb_speed=0.6, limb_burst=6.0))[1] == "attack"
    assert classify(feats(limb_speed=2.0, limb_burst=2.0))[1] == "none"
    # hanging airborne for seconds is not a jump; spinning in the air is judged as something else
    assert classify(feats(vertical_range=0.4, flight_frames=200))[1] == "none"
    assert classify(feats(vertical_range=0.4, flight_frames=12, turning_rate=200))[1] != "jump"


def test_weights_favour_rare_groups():
    primary = ["idle"] * 8 + ["walk"] * 3 + ["complex"]
    secondary = ["none"] * 9 + ["attack"] * 2 + ["jump"]
    w = sampling_weights(primary, secondary, temper=0.5)
    assert np.isclose(w.sum(), 1.0)
    assert w[-1] > 5 * w[0]  # the lone complex jump clip vs a common idle clip
    uniform = sampling_weights(primary, secondary, temper=0.0)
    np.testing.assert_allclose(uniform, 1 / 12)
    shares = categories.group_shares(primary, w, categories.PRIMARY)
    assert shares["complex"]["after"] > shares["complex"]["before"]
    assert shares["idle"]["after"] < shares["idle"]["before"]


def test_library_sampling_and_interpolation(bundled_library):
    lib = MotionLibrary.load(bundled_library)
    assert lib.num_clips == 13 and np.isclose(lib.weights.sum(), 1)
    rng = np.random.default_rng(0)
    ids = lib.sample_clips(20000, rng)
    freq = np.bincount(ids, minlength=lib.num_clips) / len(ids)
    np.testing.assert_allclose(freq, lib.weights, atol=0.02)
    t = lib.sample_times(ids, rng)
    assert (t >= 0).all() and (t <= lib.durations[ids]).all()
    # At frame times the state is the stored frame; half-way it is the average / slerp.
    clip = lib.clips[1]
    s = lib.state(np.array([1, 1]), np.array([10 / lib.fps, 10.5 / lib.fps]))
    np.testing.assert_allclose(s.body_pos[0], clip.body_pos[10], atol=1e-6)
    np.testing.assert_allclose(s.dof_pos[1], 0.5 * (clip.dof_pos[10] + clip.dof_pos[11]), atol=1e-6)
    q = s.root_quat[1]
    assert abs(np.linalg.norm(q) - 1) < 1e-9
    assert np.dot(q, clip.root_quat[10]) > 0.99 and np.dot(q, clip.root_quat[11]) > 0.99
    # Times past the end clamp to the last frame.
    end = lib.state(np.array([1]), np.array([1e6]))
    np.testing.assert_allclose(end.root_pos[0], clip.root_pos[-1], atol=1e-6)


def test_foreign_or_old_files_are_refused(tmp_path, bundled_library):
    from anyskill_cli.errors import InputFileError
    from anyskill_cli.motion.clipfile import load_clip

    with pytest.raises(InputFileError, match="library.toml"):
        MotionLibrary.load(tmp_path)
    bad = tmp_path / "x.npz"
    np.savez(bad, a=np.zeros(3))
    with pytest.raises(InputFileError, match="re-run"):
        load_clip(bad)
    (tmp_path / "library.toml").write_text('schema = "anyskill.library/0"\n')
    with pytest.raises(InputFileError, match="schema"):
        MotionLibrary.load(tmp_path)

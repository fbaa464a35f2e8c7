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

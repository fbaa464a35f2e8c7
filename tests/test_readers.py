import numpy as np
import pytest

from anyskill_cli.errors import InputFileError
from anyskill_cli.motion.asf_amc import find_asf, read_amc, read_asf
from anyskill_cli.motion.bvh import read_bvh
from anyskill_cli.motion.conventions import detect
from anyskill_cli.motion.retarget import detect_calibration

from conftest import needs_mocap, MOCAP

TINY = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation
  JOINT Chest
  {
    OFFSET 0 10 0
    CHANNELS 3 Xrotation Zrotation Yrotation
    End Site
    {
      OFFSET 0 5 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.0333333
1 2 3 90 0 0 0 0 0
1 2 3 0 0 0 90 0 0
"""


def test_channel_orders_and_crlf(tmp_path):
    f = tmp_path / "tiny.bvh"
    f.write_bytes(TINY.replace("\n", "\r\n").encode())
    m = read_bvh(f)
    assert m.names == ["Hips", "Chest"] and abs(m.fps - 30) < 1e-3
    np.testing.assert_allclose(m.translations[:, 0], [[1, 2, 3], [1, 2, 3]])
    pos, rot = m.global_transforms()
    # Frame 0: the hips turn 90 degrees about y; the chest offset stays vertical.
    np.testing.assert_allclose(pos[0, 1], [1, 12, 3], atol=1e-9)
    # Frame 1: the chest turns 90 degrees about x; its end site points along +z.
    np.testing.assert_allclose(rot[1, 1] @ m.end_sites[1], [0, 0, 5], atol=1e-9)


@pytest.mark.parametrize(
    "mutate, message, line",
    [
        (lambda s: s.replace("Frames: 2", "Frames: 5"), "only 2 data lines", None),
        (lambda s: s.replace("1 2 3 0 0 0 90 0 0", "1 2 3 0 0 0 90 0"), "expected 9", 20),
        (lambda s: s.replace("CHANNELS 3 Xrotation Zrotation Yrotation", "CHANNELS 3 Xrotation Zrotation"), "declares 3 channels", 9),
        (lambda s: s.split("MOTION")[0], "no MOTION section", None),
        (lambda s: "just some text\n", "first line must be HIERARCHY", 1),
        (lambda s: s.replace("1 2 3 90", "1 2 x 90"), "non-numeric", 19),
    ],
)
def test_malformed_bvh_names_file_and_line(tmp_path, mutate, message, line):
    f = tmp_path / "bad.bvh"
    f.write_text(mutate(TINY))
    with pytest.raises(InputFileError) as exc:
        read_bvh(f)
    assert message in str(exc.value) and str(f) in str(exc.value)
    if line is not None:
        assert exc.value.line == line


def test_binary_file_is_rejected(tmp_path):
    f = tmp_path / "image.bvh"
    f.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(InputFileError, match="not a"):
        read_bvh(f)


@needs_mocap
def test_every_shared_clip_parses_and_has_a_convention():
    seen = set()
    for f in sorted(MOCAP.rglob("*")):
        if f.suffix == ".bvh":
            m = read_bvh(f)
        elif f.suffix == ".amc":
            m = read_amc(f, find_asf(f))
        else:
            continue
        assert m.num_frames >= 2 and np.isfinite(m.rotations).all()
        seen.add(detect(m.names, m.end_sites, str(f)).convention)
    assert seen == {"bandai", "cmu", "daz", "max", "motionbuilder"}


@needs_mocap
def test_amc_and_bvh_of_the_same_trial_agree_on_the_legs():
    amc = MOCAP / "cmu_amc" / "07" / "07_05-walk.amc"
    a = read_amc(amc, find_asf(amc))
    b = read_bvh(MOCAP / "cmu_bvh" / "07_05.bvh")
    jm = detect(b.names, b.end_sites, "07_05.bvh")
    assert detect_calibration(b, jm) == (1, 0)  # the BVH conversion prepends a T-pose frame
    assert detect_calibration(a, detect(a.names, a.end_sites, "07_05-walk.amc")) == (0, 0)
    b = b.trimmed(1, 0)
    pa, _ = a.global_transforms()
    pb, _ = b.global_transforms()
    for ja, jb in (("lfemur", "LeftUpLeg"), ("ltibia", "LeftLeg"), ("rfoot", "RightFoot")):
        err = np.abs(pa[:, a.names.index(ja)] - pb[:, b.names.index(jb)]).max()
        assert err < 1e-3, (ja, err)


@needs_mocap
def test_asf_units_and_truncated_amc(tmp_path):
    skel = read_asf(MOCAP / "cmu_amc" / "07" / "07-walk.asf")
    assert skel.length_unit == 0.45 and skel.degrees
    text = (MOCAP / "cmu_amc" / "07" / "07_05-walk.amc").read_text().splitlines()
    bad = tmp_path / "07_05-walk.amc"
    bad.write_text("\n".join(text[:60] + ["lfemur 1 2"]))
    (tmp_path / "07-walk.asf").write_text((MOCAP / "cmu_amc" / "07" / "07-walk.asf").read_text())
    with pytest.raises(InputFileError, match="lfemur") as exc:
        read_amc(bad, find_asf(bad))
    assert exc.value.line == 61

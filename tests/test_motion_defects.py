"""Real clips of ../shared/mocap for each defect of issue 17 (each of these failed before the fix)."""

import json
import shutil

import numpy as np
import pytest

from anyskill_cli.errors import InputFileError
from anyskill_cli.humanoid import spec
from anyskill_cli.motion import quality
from anyskill_cli.motion.asf_amc import find_asf
from anyskill_cli.motion.conventions import detect
from anyskill_cli.motion.retarget import RetargetOptions, detect_calibration, retarget
from anyskill_cli.stages.retarget import RetargetConfig, read_source, run

from conftest import needs_mocap, MOCAP

pytestmark = needs_mocap


def _retarget(rel: str, **kw):
    src = read_source(MOCAP / rel)
    return retarget(src, detect(src.names, src.end_sites, rel), RetargetOptions(**kw))


def _first_step_ratio(ret) -> float:
    v = quality.step_speeds(ret.body_pos, ret.fps)
    return float(v[0] / np.median(v))


def test_daz_calibration_frames_are_dropped():
    # defect 1: a T-pose then four frames easing in, which a name list never caught
    for rel in ("cmu_bvh_daz/12_01.bvh", "cmu_bvh_daz/indian/04.bvh"):
        src = read_source(MOCAP / rel)
        assert detect_calibration(src, detect(src.names, src.end_sites, rel)) == (5, 0), rel
    ret = _retarget("cmu_bvh_daz/12_01.bvh")
    assert ret.info["calibration_frames"] == [5, 0]
    # the clip now starts in motion: its first step is as fast as a typical one (was 21 m/s, 9x)
    assert _first_step_ratio(ret) < 2.0


def test_no_calibration_where_there_is_none():
    for rel in ("cmu_amc/07/07_05-walk.amc", "bandai_bvh/dataset-2/dataset-2_run_normal_040.bvh", "cmu_bvh_max/131_01.bvh"):
        src = read_source(MOCAP / rel)
        assert detect_calibration(src, detect(src.names, src.end_sites, rel)) == (0, 0), rel


def _hip_flips(ret, deg: float = 50.0) -> int:
    """Frame steps where a hip's abduction hinge jumps by more than `deg` (a branch flip: the
    issue's (15, -140) <-> (-60, -69) degrees)."""
    names = list(spec.DOF_NAMES)
    hips = [names.index(f"{s}_hip_x") for s in ("left", "right")]
    return int((np.abs(np.diff(ret.dof_pos[:, hips], axis=0)) > np.deg2rad(deg)).any(-1).sum())


def test_hip_solutions_do_not_flip_in_high_leg_raises():
    # defect 2: the hip alternated between two solutions at its limits (8 flips in each clip;
    # 0 and 1 now)
    for rel, most in (("cmu_bvh/05_05.bvh", 1), ("cmu_bvh/05_17.bvh", 1)):
        ret = _retarget(rel)
        assert _hip_flips(ret) <= most, rel
    rep = quality.continuity_report(ret)  # 05_17: no step where a body outruns the source (was 6)
    assert rep["discontinuities"]["frames"] == 0
    assert rep["body_speed_max_mps"]["result"] <= 1.2 * rep["body_speed_max_mps"]["source"]


def test_a_jump_keeps_its_height_whatever_the_frame_rate():
    # defect 3: the 30 fps re-export of 16_01 kept both feet planted in every frame
    ret = _retarget("cmu_bvh_30fps/16_01.bvh")
    ankles = ret.body_pos[:, list(spec.FOOT_IDS), 2]
    src = np.stack([ret.source_points["right_foot"][:, 2], ret.source_points["left_foot"][:, 2]], 1)
    rise = (ankles.max(0) - ankles.min(0)).min()
    assert rise >= 0.8 * (src.max(0) - src.min(0)).min() and rise > 0.2  # was 0.12 m vs 0.28
    assert ret.contacts.mean() < 0.95 and ret.root_pos[:, 2].max() > 1.0  # was 1.0 and 0.92 m
    n_res = ret.info["flight_frames"]
    assert n_res > 30
    # its header says 30 fps for a 120 Hz capture: the flight falls at g/16, which is flagged
    timing = ret.info["timing"]
    assert timing["suggested_fps"] == pytest.approx(120, rel=0.05) and timing["flags"]


def test_a_120fps_jump_is_not_flagged():
    ret = _retarget("cmu_bvh/02_04.bvh")
    assert ret.info["timing"]["gravity_mps2"] == pytest.approx(9.81, rel=0.15) and not ret.info["timing"]["flags"]


def test_supports_above_the_floor_are_reported_and_can_be_kept_or_dropped():
    # defect 4: a playground climb stands on the structure for hundreds of frames
    floor = _retarget("cmu_bvh/01_02.bvh")
    assert floor.info["raised_frames"] > 300 and floor.info["raised_height_m"]["median"] > 0.3
    keep = _retarget("cmu_bvh/01_02.bvh", raised_support="keep")
    from anyskill_cli.humanoid import kinematics

    low_floor = kinematics.lowest_points(floor.body_pos, floor.body_rot).min(-1)
    low_keep = kinematics.lowest_points(keep.body_pos, keep.body_rot).min(-1)
    assert np.median(low_floor) < 0.02 and np.percentile(low_keep, 90) > 0.3  # kept at its height
    drop = _retarget("cmu_bvh/01_02.bvh", raised_support="drop")
    assert drop.info["raised_frames"] == 0 and drop.info["raised_dropped_frames"] > 300
    assert len(drop.root_pos) < len(floor.root_pos)


def test_skeleton_found_by_longest_common_prefix_and_by_flag(tmp_path):
    # defect 5: charleston1.amc beside charleston.asf and zombie.asf was skipped
    d = tmp_path / "mixed"
    d.mkdir()
    shutil.copy(MOCAP / "cmu_amc/unidentified/lambada.asf", d / "charleston.asf")
    shutil.copy(MOCAP / "cmu_amc/unidentified/backflip.asf", d / "zombie.asf")
    amc = (MOCAP / "cmu_amc/unidentified/lambada.amc").read_text().splitlines()
    cut = next(i for i, line in enumerate(amc) if line.strip() == "121")  # the first 120 frames
    (d / "charleston1.amc").write_text("\n".join(amc[:cut]) + "\n")
    shutil.copy(MOCAP / "cmu_amc/unidentified/backflip.amc", d / "zombie.amc")
    assert find_asf(d / "charleston1.amc") == d / "charleston.asf"
    assert find_asf(d / "zombie.amc") == d / "zombie.asf"
    (d / "take.amc").write_text((d / "charleston1.amc").read_text())  # nothing in its name
    with pytest.raises(InputFileError, match="--asf"):
        find_asf(d / "take.amc")
    res = run(RetargetConfig(inputs=[str(d / "take.amc")], out=str(tmp_path / "o"), asf=str(d / "charleston.asf"), jobs=1), progress=False)
    assert not res.failed and res.clips[0]["frames"] == 30


def test_categories_agree_with_the_labelled_index(full_library, capsys):
    # defect 6: no dance clip was told apart (agreement 0.69 / 0.63 / 0.50 before)
    from anyskill_cli import cli
    from anyskill_cli.motion import category_check as cc

    report = json.loads((full_library.out / "report.json").read_text())
    res = cc.check(report, cc.read_index(MOCAP / "README.md"))
    a = res.agreement()
    assert a["clips"] == 100
    assert a["primary"] >= 0.78 and a["secondary"] >= 0.78 and a["both"] >= 0.7, a
    dance = res.secondary[cc.SECONDARY.index("dance")]
    assert dance[cc.SECONDARY.index("dance")] >= 0.6 * dance.sum()  # most dances are found
    assert cli.main(["motions", "categories-check", str(full_library.out)]) == 0
    out = capsys.readouterr().out
    assert "secondary (rows: expected" in out and f"both {a['both']:.2f}" in out


def test_frame_rate_override_per_library_and_flag(tmp_path):
    # defect 7: the salsa takes were captured at 60 Hz but say 120 fps
    cats = tmp_path / "over.toml"
    cats.write_text('[sources."salsa/*"]\nfps = 60\n')
    salsa = str(MOCAP / "cmu_bvh_daz/salsa/10.bvh")
    plain = run(RetargetConfig(inputs=[salsa], out=str(tmp_path / "a"), jobs=1), progress=False).clips[0]
    fixed = run(RetargetConfig(inputs=[salsa], out=str(tmp_path / "b"), categories=str(cats), jobs=1), progress=False).clips[0]
    assert fixed["report"]["source_fps"] == 60 and fixed["report"]["source_header_fps"] == pytest.approx(120, rel=1e-4)
    assert fixed["duration"] == pytest.approx(2 * plain["duration"], rel=0.01)
    assert fixed["features"]["mean_speed"] == pytest.approx(plain["features"]["mean_speed"] / 2, rel=0.05)
    flag = run(RetargetConfig(inputs=[salsa], out=str(tmp_path / "c"), source_fps=60.0, jobs=1), progress=False).clips[0]
    assert flag["duration"] == pytest.approx(fixed["duration"], rel=1e-6)
    cats.write_text('[sources."salsa/*"]\nfps = -1\n')
    with pytest.raises(InputFileError, match="fps must be a positive number"):
        run(RetargetConfig(inputs=[salsa], out=str(tmp_path / "d"), categories=str(cats)), progress=False)


def test_validate_fails_a_clip_with_a_discontinuity_the_source_lacks(tmp_path, capsys):
    from anyskill_cli import cli
    from anyskill_cli.errors import AnyskillError

    # 05_05's source knee flips for a few frames during a leg raise beyond the hip's range; the
    # retargeted foot then moves much faster than the source's foot there
    out = tmp_path / "lib"
    res = run(RetargetConfig(inputs=[str(MOCAP / "cmu_bvh/05_05.bvh"), str(MOCAP / "cmu_bvh/07_05.bvh")], out=str(out), jobs=1), progress=False)
    by = {c["name"]: c["report"]["discontinuities"]["frames"] for c in res.clips}
    assert by["07_05"] == 0 and by["05_05"] > 0
    try:
        code = cli.main(["motions", "validate", str(out)])
    except (SystemExit, AnyskillError):
        code = 2
    assert code != 0
    text = capsys.readouterr()
    assert "05_05" in text.out + text.err and "discontinuit" in text.out + text.err

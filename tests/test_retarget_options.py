"""Joint maps for unknown skeletons, namespaced names, and per-clip category overrides."""

import re
import tomllib

import numpy as np
import pytest

from anyskill_cli.errors import AnyskillError, InputFileError
from anyskill_cli.motion.clipfile import load_clip
from anyskill_cli.stages.retarget import RetargetConfig, run

from conftest import BUNDLED

ROLES = {
    "pelvis": "Hips", "torso": "Spine1", "head": "Head",
    "left_upper_arm": "LeftArm", "left_lower_arm": "LeftForeArm", "left_hand": "LeftHand",
    "right_upper_arm": "RightArm", "right_lower_arm": "RightForeArm", "right_hand": "RightHand",
    "left_thigh": "LeftUpLeg", "left_shin": "LeftLeg", "left_foot": "LeftFoot", "left_toe": "LeftToeBase",
    "right_thigh": "RightUpLeg", "right_shin": "RightLeg", "right_foot": "RightFoot", "right_toe": "RightToeBase",
}


def renamed(text: str, fn) -> str:
    return re.sub(r"^(\s*(?:ROOT|JOINT)\s+)(\S+)", lambda m: m.group(1) + fn(m.group(2)), text, flags=re.M)


def test_unknown_skeleton_needs_a_joint_map_and_then_matches(tmp_path):
    src = tmp_path / "walk.bvh"
    src.write_text(renamed((BUNDLED / "walk.bvh").read_text(), lambda n: f"bone{n}"))
    with pytest.raises(AnyskillError, match="--joint-map"):
        run(RetargetConfig(inputs=[str(src)], out=str(tmp_path / "a"), jobs=1), progress=False)
    jm = tmp_path / "map.toml"
    jm.write_text("[joint_map]\n" + "".join(f'{k} = "bone{v}"\n' for k, v in ROLES.items()))
    res = run(RetargetConfig(inputs=[str(src)], out=str(tmp_path / "b"), joint_map=str(jm), jobs=1), progress=False)
    assert res.clips[0]["report"]["convention"] == "user"
    ref = run(RetargetConfig(inputs=[str(BUNDLED / "walk.bvh")], out=str(tmp_path / "c"), jobs=1), progress=False)
    a = load_clip(tmp_path / "b" / "clips" / "walk.npz").body_pos
    b = load_clip(tmp_path / "c" / "clips" / "walk.npz").body_pos
    np.testing.assert_allclose(a, b, atol=1e-6)
    assert ref.clips[0]["report"]["convention"] == "motionbuilder"


def test_bad_joint_map_names_the_missing_roles(tmp_path):
    jm = tmp_path / "map.toml"
    jm.write_text('[joint_map]\npelvis = "Hips"\nelbow = "x"\n')
    with pytest.raises(InputFileError, match="unknown roles"):
        run(RetargetConfig(inputs=[str(BUNDLED / "walk.bvh")], out=str(tmp_path / "o"), joint_map=str(jm)), progress=False)


def test_namespaced_joint_names_are_detected(tmp_path):
    src = tmp_path / "wave.bvh"
    src.write_text(renamed((BUNDLED / "wave.bvh").read_text(), lambda n: f"mixamorig:{n}"))
    res = run(RetargetConfig(inputs=[str(src)], out=str(tmp_path / "o"), jobs=1), progress=False)
    assert res.clips[0]["report"]["convention"] == "motionbuilder"


def test_category_overrides(tmp_path):
    cats = tmp_path / "cats.toml"
    cats.write_text('[clips.walk]\nsecondary = "dance"\nweight = 3.0\n[clips.idle]\nprimary = "complex"\n')
    out = tmp_path / "lib"
    res = run(RetargetConfig(inputs=[str(BUNDLED)], out=str(out), categories=str(cats), jobs=1), progress=False)
    lib = tomllib.loads((out / "library.toml").read_text())
    by_name = {c["name"]: c for c in lib["clips"]}
    assert by_name["walk"]["secondary"] == "dance" and by_name["idle"]["primary"] == "complex"
    assert np.isclose(sum(c["weight"] for c in lib["clips"]), 1.0, atol=1e-5)
    assert res.overall["groups"]["secondary"]["dance"]["clips"] == 1
    cats.write_text('[clips.walk]\nprimary = "run"\n')
    with pytest.raises(InputFileError, match="primary must be one of"):
        run(RetargetConfig(inputs=[str(BUNDLED)], out=str(tmp_path / "lib2"), categories=str(cats)), progress=False)


@pytest.mark.parametrize("flags, message", [
    (["--raised-support", "float"], "--raised-support float: use one of floor, keep, drop"),
    (["--source-fps", "0"], "--source-fps 0.0: must be positive"),
    (["--asf", "nowhere.asf"], "--asf nowhere.asf: no such file"),
])
def test_bad_source_flags_are_one_line_errors(tmp_path, capsys, flags, message):
    from anyskill_cli import cli

    code = cli.main(["retarget", str(BUNDLED / "walk.bvh"), "--out", str(tmp_path / "o"), "--quiet", *flags])
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_source_overrides_are_checked_before_any_work(tmp_path):
    cats = tmp_path / "over.toml"
    cats.write_text('[sources."*.bvh"]\nspeed = 2\n')
    with pytest.raises(InputFileError, match="unknown key"):
        run(RetargetConfig(inputs=[str(BUNDLED / "walk.bvh")], out=str(tmp_path / "o"), categories=str(cats)), progress=False)
    cats.write_text('[clips.walk]\nraised_support = "up"\n')
    with pytest.raises(InputFileError, match="raised_support must be one of"):
        run(RetargetConfig(inputs=[str(BUNDLED / "walk.bvh")], out=str(tmp_path / "o"), categories=str(cats)), progress=False)
    assert not (tmp_path / "o").exists()

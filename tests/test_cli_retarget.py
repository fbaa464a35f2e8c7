"""retarget's output folder and messages as a user meets them through the CLI."""

from __future__ import annotations

import re
from pathlib import Path

from anyskill_cli import cli

from conftest import BUNDLED


def one_line(text: str) -> str:
    lines = text.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in text, text
    return lines[0]


def broken_bvh(tmp_path: Path, name: str = "broken.bvh") -> Path:
    p = tmp_path / name
    p.write_text((BUNDLED / "idle.bvh").read_text()[:3000])
    return p


def test_out_at_an_existing_file_is_one_line_and_leaves_the_file(tmp_path, capsys):
    target = tmp_path / "lib.toml"
    target.write_text("mine")
    assert cli.main(["retarget", str(BUNDLED / "wave.bvh"), "--out", str(target), "--quiet"]) == 2
    err = one_line(capsys.readouterr().err)
    assert "--out" in err and "is a file" in err
    assert target.read_text() == "mine"
    # a file further up the path is caught too
    assert cli.main(["retarget", str(BUNDLED / "wave.bvh"), "--out", str(target / "sub"), "--quiet"]) == 2
    assert "is a file" in one_line(capsys.readouterr().err)


def test_a_failed_only_input_leaves_no_folder(tmp_path, capsys):
    src = broken_bvh(tmp_path)
    out = tmp_path / "new" / "deeper" / "lib"
    assert cli.main(["retarget", str(src), "--out", str(out), "--quiet", "--jobs", "1"]) == 2
    assert "broken.bvh" in one_line(capsys.readouterr().err)
    assert not (tmp_path / "new").exists()


def test_several_failed_inputs_are_one_line(tmp_path, capsys):
    srcs = [broken_bvh(tmp_path, f"b{i}.bvh") for i in range(2)]
    assert cli.main(["retarget", *map(str, srcs), "--out", str(tmp_path / "lib"), "--quiet", "--jobs", "1"]) == 2
    assert "none of the 2 inputs" in one_line(capsys.readouterr().err)
    assert not (tmp_path / "lib").exists()


def test_a_failed_run_into_an_existing_library_keeps_it(tmp_path, capsys):
    out = tmp_path / "lib"
    assert cli.main(["retarget", str(BUNDLED / "wave.bvh"), "--out", str(out), "--quiet", "--jobs", "1"]) == 0
    before = sorted(p.relative_to(out) for p in out.rglob("*"))
    assert cli.main(["retarget", str(broken_bvh(tmp_path)), "--out", str(out), "--quiet", "--jobs", "1"]) == 2
    assert sorted(p.relative_to(out) for p in out.rglob("*")) == before


def test_retarget_and_motions_info_agree_on_the_total_duration(tmp_path, capsys):
    out = tmp_path / "lib"
    assert cli.main(["retarget", str(BUNDLED), "--out", str(out), "--quiet", "--jobs", "1"]) == 0
    said = re.search(r"\(([\d.]+) s of motion", capsys.readouterr().out).group(1)
    assert cli.main(["motions", "info", str(out)]) == 0
    listed = re.search(r"clips, ([\d.]+) s at", capsys.readouterr().out).group(1)
    assert said == listed


def test_quality_thresholds_on_the_bundled_clips(bundled_library):
    """The thresholds of tests/test_retarget.py (real mocap), on clips every clone has."""
    import json

    import numpy as np

    from anyskill_cli.humanoid import spec
    from anyskill_cli.motion.clipfile import load_clip

    report = json.loads((bundled_library / "report.json").read_text())
    assert not report["failed"] and len(report["clips"]) == len(list(BUNDLED.glob("*.bvh")))
    o = report["overall"]
    assert o["max_penetration_m"] <= 0.01
    assert o["segment_angle_error_deg"]["mean"] <= 6.0
    assert o["segment_angle_error_deg"]["p95_upper_bound"] <= 15.0
    for name, r in report["clips"].items():
        assert r["max_penetration_m"] <= 0.01, name
        assert r["foot_skate_mps"] <= r["source_foot_skate_mps"] + 1e-3, name
        clip = load_clip(bundled_library / "clips" / f"{name}.npz")
        assert clip.fps == 30.0
        assert (clip.dof_pos >= spec.DOF_LOWER - 1e-5).all() and (clip.dof_pos <= spec.DOF_UPPER + 1e-5).all(), name
        assert np.isfinite(clip.body_pos).all()

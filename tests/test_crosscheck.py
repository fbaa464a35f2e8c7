"""`anyskill crosscheck` at toy size: both engines, a JSON report and a PNG per clip."""

from __future__ import annotations

import json

import pytest

from anyskill_cli.envs.crosscheck import CrosscheckConfig, run
from anyskill_cli.errors import AnyskillError


def test_tiny_crosscheck_writes_json_and_png(small_library, tmp_path):
    out = tmp_path / "cc"
    report = run(CrosscheckConfig(motions=str(small_library), out=str(out), clips=2, seconds=0.5))
    data = json.loads((out / "crosscheck.json").read_text())
    assert data["schema"] == "anyskill.crosscheck/1" and len(data["clips"]) == 2
    for clip in report["clips"]:
        assert (out / f"{clip['name']}.png").stat().st_size > 1000
        for engine in ("mujoco", "pybullet"):
            e = clip["engines"][engine]
            assert e["body_pos_error_m"]["mean"] < 0.3 and e["mean_abs_torque_nm"] > 0
            assert 0.0 <= e["foot_contact_agreement"] <= 1.0
        assert clip["divergence"]["body_pos_m"]["mean"] < 0.3


def test_checkpoints_are_refused_clearly(tmp_path):
    with pytest.raises(AnyskillError, match="not supported yet"):
        run(CrosscheckConfig(motions=str(tmp_path), checkpoint="llc.pt", out=str(tmp_path / "o")))


def test_cli_help_is_registered():
    from anyskill_cli.cli import build_parser

    args = build_parser().parse_args(["crosscheck", "--motions", "m", "--out", "o", "--clips", "1"])
    assert args.func is not None and args.clips == 1

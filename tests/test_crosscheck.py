"""`anyskill crosscheck` at toy size: both engines, a JSON report and a PNG per clip, for PD tracking
and for a one-update train-llc checkpoint."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import pytest

from anyskill_cli.stages.crosscheck import CrosscheckConfig, run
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


@pytest.fixture(scope="module")
def tiny_run(bundled_library, tmp_path_factory) -> Path:
    """A one-update train-llc run on the bundled clips (its config names that library)."""
    from anyskill_cli.cli import main

    run_dir = tmp_path_factory.mktemp("cc_llc") / "run"
    tiny = str(Path(__file__).resolve().parents[1] / "pipelines" / "llc_tiny.toml")
    assert main(["train-llc", "--motions", str(bundled_library), "--config", tiny, "--out", str(run_dir),
                 "--set", "max_updates=1"]) == 0
    return run_dir


def test_policy_crosscheck_in_both_engines(tiny_run, tmp_path, capsys):
    from anyskill_cli.cli import main

    out = tmp_path / "cc"
    # No --motions: the library the run was trained on.
    assert main(["crosscheck", "--checkpoint", str(tiny_run), "--clips", "2", "--seconds", "1", "--out", str(out)]) == 0
    assert "policy" in capsys.readouterr().out
    data = json.loads((out / "crosscheck.json").read_text())
    assert data["mode"] == "policy" and data["checkpoint"]["path"] == str(tiny_run / "checkpoints" / "latest.pt")
    assert data["checkpoint"]["update"] == 1 and len(data["clips"]) == 2
    for clip in data["clips"]:
        assert (out / f"{clip['name']}.png").stat().st_size > 1000
        assert clip["tracked_s"] > 0.5
        for engine in ("mujoco", "pybullet"):
            e = clip["engines"][engine]
            numbers = [e["body_pos_error_m"]["mean"], e["body_pos_error_m"]["max"], e["root_height_m"]["min"],
                       e["mean_abs_torque_nm"], e["foot_contact_agreement"]]
            assert all(math.isfinite(v) for v in numbers) and e["mean_abs_torque_nm"] > 0
            assert e["fall_time_s"] is None or 0 < e["fall_time_s"] <= clip["tracked_s"]
        assert math.isfinite(clip["divergence"]["body_pos_m"]["mean"])


def test_the_shipped_controller_crosschecks_on_its_own_library(tmp_path, capsys):
    """`--checkpoint default`: the library it was trained on lies beside its checkpoint in the
    package (its config names it relatively), found from any working directory."""
    from anyskill_cli.cli import main

    out = tmp_path / "cc"
    assert main(["crosscheck", "--checkpoint", "default", "--clips", "1", "--seconds", "0.5", "--out", str(out)]) == 0
    data = json.loads((out / "crosscheck.json").read_text())
    assert Path(data["motions"]).is_dir() and data["clips"][0]["name"] == "idle"
    assert data["clips"][0]["engines"]["mujoco"]["fall_time_s"] is None


def test_bad_checkpoints_are_refused_clearly(tiny_run, tmp_path, capsys):
    from anyskill_cli.cli import main

    out = tmp_path / "o"
    assert main(["crosscheck", "--checkpoint", str(tmp_path / "llc.pt"), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "--checkpoint" in err and "not found" in err and len(err.splitlines()) == 1
    assert not out.exists()
    # A checkpoint whose networks do not fit the env (here: its description says 100-d observations).
    other = tmp_path / "other"
    shutil.copytree(tiny_run / "checkpoints", other)
    meta = json.loads((other / "latest.json").read_text())
    meta["arch"]["actor"]["obs_dim"] = 100
    (other / "latest.json").write_text(json.dumps(meta))
    with pytest.raises(AnyskillError, match="100-d observations.*env has 223"):
        run(CrosscheckConfig(checkpoint=str(other / "latest.pt"), out=str(out)))


def test_cli_help_is_registered():
    from anyskill_cli.cli import build_parser

    args = build_parser().parse_args(["crosscheck", "--motions", "m", "--out", "o", "--clips", "1"])
    assert args.func is not None and args.clips == 1

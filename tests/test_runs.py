"""The shared run directory and checkpoints (anyskill_cli.runs): refusing to mix runs, and checkpoints
that are refused when pickled, damaged, incomplete or of another kind. Through the CLI where a user
would meet them."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import torch

from anyskill_cli.cli import main
from anyskill_cli.errors import AnyskillError
from anyskill_cli.runs import checkpoint, rundir

REPO = Path(__file__).resolve().parents[1]
TINY = str(REPO / "pipelines" / "llc_tiny.toml")


def _ckpt(tmp_path: Path, kind: str = "llc") -> Path:
    return checkpoint.save(tmp_path / "run" / "checkpoints" / "latest", {"networks": {"w": torch.ones(2)}},
                           {"arch": {}, "config": {}}, kind)


class Payload:  # anything beyond tensors and plain data needs pickled code to load
    pass


def test_a_checkpoint_holding_pickled_code_is_refused(tmp_path):
    pt = _ckpt(tmp_path)
    torch.save({"networks": Payload(), "schema": checkpoint.SCHEMA}, pt)
    with pytest.raises(AnyskillError, match="pickled Python objects") as exc:
        checkpoint.load(pt, "llc")
    assert "\n" not in str(exc.value)


def test_truncated_pt_and_missing_json_give_one_line(tmp_path):
    pt = _ckpt(tmp_path)
    data = pt.read_bytes()
    pt.write_bytes(data[: len(data) // 2])
    with pytest.raises(AnyskillError, match="damaged") as exc:
        checkpoint.load(pt, "llc")
    assert "\n" not in str(exc.value)
    pt.with_suffix(".json").unlink()
    with pytest.raises(AnyskillError, match="latest.json is missing"):
        checkpoint.load(pt, "llc")


def test_a_checkpoint_of_another_kind_names_what_it_is(tmp_path):
    pt = _ckpt(tmp_path, "hlc")
    with pytest.raises(AnyskillError, match="this is a hlc checkpoint.*anyskill train-llc"):
        checkpoint.load(pt, "llc")
    assert checkpoint.load(pt, "hlc")[1]["schema"] == checkpoint.KINDS["hlc"][0]


def test_plan_refuses_files_and_other_runs_but_allows_resuming_in_place(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(AnyskillError, match="existing file"):
        rundir.plan(str(f), None, False, "runs")
    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    with pytest.raises(AnyskillError, match="already holds a run.*--resume.*--overwrite"):
        rundir.plan(str(run), None, False, "runs")
    assert rundir.plan(str(run), run, False, "runs") == run  # resuming the same run
    assert rundir.plan("", run, False, "runs") == run
    assert rundir.plan(str(run), None, True, "runs") == run
    empty = tmp_path / "empty"
    empty.mkdir()
    assert rundir.plan(str(empty), None, False, "runs") == empty  # an empty folder is fine


def test_train_llc_refuses_an_existing_run_and_a_file_through_the_cli(bundled_library, tmp_path, capsys):
    out = tmp_path / "run"
    args = ["train-llc", "--motions", str(bundled_library), "--config", TINY, "--set", "max_updates=1", "--quiet"]
    assert main(args + ["--out", str(out)]) == 0
    before = {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()}
    lines = (out / "metrics.jsonl").read_text().splitlines()
    assert main(args + ["--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "already holds a run" in err and "--resume" in err and "Traceback" not in err
    assert {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()} == before  # nothing touched
    assert (out / "metrics.jsonl").read_text().splitlines() == lines
    # --overwrite replaces it: one run's metrics, no stale snapshot of the old one.
    (out / "checkpoints" / "policy_000999.pt").write_bytes(b"old")
    assert main(args + ["--out", str(out), "--overwrite"]) == 0
    assert not (out / "checkpoints" / "policy_000999.pt").exists()
    assert len((out / "metrics.jsonl").read_text().splitlines()) == 1
    # --out at an existing file: one line, exit 2.
    f = tmp_path / "a_file"
    f.write_text("keep")
    assert main(args + ["--out", str(f)]) == 2
    assert "existing file" in capsys.readouterr().err and f.read_text() == "keep"


def test_a_failed_start_leaves_no_run_folder(tmp_path, capsys):
    out = tmp_path / "never"
    assert main(["train-llc", "--motions", str(tmp_path / "missing"), "--config", TINY, "--out", str(out)]) == 2
    assert not out.exists()


def test_resume_config_merge_lives_in_the_stage(bundled_library, tmp_path):
    from anyskill_cli.stages.train_llc import build_config, run

    cfg = build_config(TINY, {"motions": str(bundled_library), "out": str(tmp_path / "r"), "max_updates": 1,
                              "progress": False})
    run(cfg)
    again = build_config(None, {"max_updates": 2}, resume=str(tmp_path / "r"))
    assert again.max_updates == 2 and again.num_envs == cfg.num_envs and again.resume
    saved = json.loads((tmp_path / "r" / "config.json").read_text())
    assert saved["num_envs"] == cfg.num_envs
    # A setting that fixes a saved shape cannot change on resume (it used to end in a state_dict
    # traceback); setting it to its saved value is fine.
    for key, value in (("actor_hidden", [8]), ("num_envs", cfg.num_envs + 1), ("enc_frame_stride", 3)):
        with pytest.raises(AnyskillError, match=f"--set {key}: a resumed run keeps the shapes"):
            build_config(None, {key: value}, resume=str(tmp_path / "r"))
    assert build_config(None, {"num_envs": cfg.num_envs}, resume=str(tmp_path / "r")).num_envs == cfg.num_envs


def test_a_key_in_two_toml_sections_is_an_error_not_an_overwrite(tmp_path):
    from anyskill_cli.config import load_config
    from anyskill_cli.llc.config import TrainLLCConfig

    f = tmp_path / "c.toml"
    f.write_text("[ppo]\nlr = 1e-4\n[discriminator]\nlr = 3e-4\n")
    with pytest.raises(AnyskillError, match=r"c.toml: 'lr' is set in \[ppo\] and again in \[discriminator\]"):
        load_config(TrainLLCConfig, f)
    for name in ("llc_cpu", "llc_paper", "llc_tiny", "hlc_cpu", "hlc_paper", "hlc_tiny"):  # the shipped ones are clean
        cls = TrainLLCConfig if name.startswith("llc") else __import__("anyskill_cli.hlc.config", fromlist=["x"]).TrainHLCConfig
        load_config(cls, REPO / "pipelines" / f"{name}.toml")


def test_a_single_spike_does_not_set_a_panels_scale():
    import numpy as np

    from anyskill_cli.runs.plots import y_range

    rising = np.linspace(27.0, 119.0, 200)
    assert y_range(rising) == (27.0, 119.0, False)
    spiked = np.concatenate([[5.5e6], np.random.default_rng(0).normal(0.1, 0.05, 280)])
    lo, hi, clipped = y_range(spiked)
    assert clipped and hi < 1.0 and lo < 0.0
    assert y_range(np.full(10, 2.0)) == (1.5, 2.5, False)

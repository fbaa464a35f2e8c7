"""`anyskill train-llc` / `play-llc` end to end through the CLI on the tiny config and the real env."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from anyskill_cli.cli import main

REPO = Path(__file__).resolve().parents[1]
TINY = str(REPO / "pipelines" / "llc_tiny.toml")

REQUIRED_METRICS = (
    "loss/actor", "loss/critic", "loss/bound", "loss/disc", "loss/disc_demo", "loss/disc_agent",
    "loss/disc_mismatch", "loss/grad_penalty", "loss/logit_l2", "loss/weight_decay", "loss/enc_alignment",
    "loss/enc_uniformity", "reward/disc", "disc/acc_demo", "disc/acc_agent", "episode/length", "episode/length_deterministic",
    "episode/fall_rate", "time/steps_per_s", "time/simulation_s", "update", "steps",
)


def test_help_is_instant_and_lists_the_commands():
    code = ("import sys; from anyskill_cli.cli import build_parser; p = build_parser(); "
            "print('torch' in sys.modules, 'mujoco' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]
    helptext = subprocess.run([sys.executable, "-m", "anyskill_cli", "--help"], cwd=REPO, capture_output=True,
                              text=True, check=True).stdout
    assert "train-llc" in helptext and "play-llc" in helptext


def test_bad_input_exits_2(tmp_path, capsys):
    assert main(["train-llc", "--config", TINY, "--out", str(tmp_path / "r")]) == 2
    assert "--motions" in capsys.readouterr().err
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "no_such_key=1"]) == 2
    assert "unknown key" in capsys.readouterr().err
    assert main(["play-llc", str(tmp_path)]) == 2
    capsys.readouterr()
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_sampling=sometimes", "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err
    assert "teacher_sampling must be one of off, auto, all" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "s").exists()
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_sampling=auto", "--set", "backend=pybullet",
                 "--out", str(tmp_path / "s")]) == 2
    assert "use backend mujoco" in capsys.readouterr().err and not (tmp_path / "s").exists()
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_windows=some", "--out", str(tmp_path / "s")]) == 2
    assert "teacher_windows must be one of all, balanced" in capsys.readouterr().err
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_redraw=reset", "--out", str(tmp_path / "s")]) == 2
    assert "teacher_redraw must be one of jump, restart" in capsys.readouterr().err
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_sampling_cost=joints", "--out", str(tmp_path / "s")]) == 2
    assert "teacher_sampling_cost must be one of world, pose" in capsys.readouterr().err
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_sampling_joints=arms", "--out", str(tmp_path / "s")]) == 2
    assert "teacher_sampling_joints must be one of all, lower, legs" in capsys.readouterr().err
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_sampling_pick=worst", "--out", str(tmp_path / "s")]) == 2
    assert "teacher_sampling_pick must be one of best, mean" in capsys.readouterr().err
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_sampling_knots=0", "--out", str(tmp_path / "s")]) == 2
    assert "teacher_sampling_knots must be >= 1" in capsys.readouterr().err
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_keep_motion=1.5", "--out", str(tmp_path / "s")]) == 2
    assert "teacher_keep_motion must be in [0, 1]" in capsys.readouterr().err
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_keep_retrieval=-0.1", "--out", str(tmp_path / "s")]) == 2
    assert "teacher_keep_retrieval must be in [0, 1]" in capsys.readouterr().err
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_sole_band=-0.01", "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err
    assert "teacher_sole_band must be 0-0.2" in err and len(err.strip().splitlines()) == 1 and not (tmp_path / "s").exists()
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_windows=balanced", "--set", "teacher_sampling=auto",
                 "--out", str(tmp_path / "s")]) == 2
    assert "use teacher_sampling=off" in capsys.readouterr().err and not (tmp_path / "s").exists()
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "precision=fp16", "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err
    assert "precision must be one of fp32, bf16, auto" in err and len(err.strip().splitlines()) == 1 and not (tmp_path / "s").exists()
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_blocks=[10, 0]", "--out", str(tmp_path / "s")]) == 2
    assert "teacher_blocks must be [A, T]" in capsys.readouterr().err and not (tmp_path / "s").exists()
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_blocks=[10, 20]", "--set", "teacher_mix=0.5",
                 "--out", str(tmp_path / "s")]) == 2
    assert "use teacher_mix or teacher_blocks, not both" in capsys.readouterr().err
    assert main(["train-llc", "--motions", str(tmp_path), "--set", "teacher_noise=-0.1", "--out", str(tmp_path / "s")]) == 2
    assert "teacher_noise and teacher_noise_steps must be >= 0" in capsys.readouterr().err and not (tmp_path / "s").exists()


def test_two_update_smoke_run_resume_and_play(small_library, tmp_path, capsys):
    run_dir = tmp_path / "run"
    rc = main(["train-llc", "--motions", str(small_library), "--config", TINY, "--out", str(run_dir),
               "--set", "max_updates=2", "--set", "disc_loss=ternary"])
    assert rc == 0
    out = capsys.readouterr().out
    assert "2 updates" in out and str(run_dir) in out
    for name in ("config.json", "command.txt", "version.json", "metrics.jsonl", "learning_curves.png",
                 "checkpoints/latest.pt", "checkpoints/latest.json"):
        assert (run_dir / name).is_file(), name
    cfg = json.loads((run_dir / "config.json").read_text())
    assert cfg["max_updates"] == 2 and cfg["num_envs"] == 4
    rows = [json.loads(x) for x in (run_dir / "metrics.jsonl").read_text().splitlines()]
    assert [r["update"] for r in rows] == [1, 2]
    missing = [k for k in REQUIRED_METRICS if k not in rows[-1]]
    assert not missing, missing
    assert rows[-1]["steps"] == 2 * 4 * 8

    # Continue the same run for one more update, with a changed setting.
    assert main(["train-llc", "--resume", str(run_dir), "--set", "max_updates=3", "--set", "disc_loss=binary"]) == 0
    meta = json.loads((run_dir / "checkpoints" / "latest.json").read_text())
    assert meta["counters"]["update"] == 3 and meta["config"]["disc_loss"] == "binary"
    capsys.readouterr()

    play = tmp_path / "play"
    assert main(["play-llc", str(run_dir), "--motions", str(small_library), "--out", str(play), "--no-video",
                 "--steps", "70", "--envs-per-clip", "1", "--stride", "10"]) == 0
    info = json.loads((play / "eval_info.json").read_text())
    assert info["clips"] == 3 and info["retrieval"]["chance"] == pytest.approx(1 / 3)
    assert info["retrieval"]["windows"] == 2 * 3  # steps 60 and 70 of each env (60 frames of its own motion)
    assert 0.0 <= info["retrieval"]["accuracy"] <= 1.0 and 0.0 <= info["standing_motion"] <= 1.0
    speeds = {name: c["hand_speed_clip"] for name, c in info["per_clip"].items()}
    wave = next(v for name, v in speeds.items() if "wave" in name)
    assert wave > 0.3 and all(c["hand_speed"] >= 0 for c in info["per_clip"].values())  # the waving hand moves
    assert "retrieval accuracy" in capsys.readouterr().out
    assert (play / "sheet.png").is_file() and not list(play.glob("*.mp4"))  # --no-video: the sheet, no videos


def test_snapshots_are_judged_by_the_last_discriminator(small_library, tmp_path, capsys):
    run_dir = tmp_path / "run"
    assert main(["train-llc", "--motions", str(small_library), "--config", TINY, "--out", str(run_dir),
                 "--set", "max_updates=2", "--set", "snapshot_every=1"]) == 0
    snaps = sorted(p.name for p in (run_dir / "checkpoints").glob("policy_*.pt"))
    assert snaps == ["policy_000000.pt", "policy_000001.pt", "policy_000002.pt"]  # 0: the untrained policy
    capsys.readouterr()
    out = tmp_path / "judge"
    assert main(["play-llc", str(run_dir), "--snapshots", "--out", str(out), "--steps", "30",
                 "--envs-per-clip", "2"]) == 0
    rows = [json.loads(x) for x in (out / "judge.jsonl").read_text().splitlines()]
    assert [r["update"] for r in rows] == [0, 1, 2]  # latest.pt has update 2 too: judged once
    for r in rows:
        assert r["judge/reward"] >= 0.0 and 0.0 <= r["judge/upright"] <= 1.0 and 0.0 <= r["judge/fell"] <= 1.0
        assert len(r["per_clip"]) == 3 and r["judge/hand_speed_ratio"] >= 0.0
        assert r["judge/pose_error"] > 0.0 and all("root_speed_ratio" in c for c in r["per_clip"].values())
    assert len({r["judge/reward"] for r in rows}) == 3  # different policies, different scores
    assert (out / "judge.png").is_file()
    assert "judged by the discriminator of update 2 (latest.pt)" in capsys.readouterr().out


def test_resume_on_the_real_env_is_bit_for_bit(small_library, tmp_path, capsys):
    """Two updates, stop, resume to four == four updates straight (env state is checkpointed)."""
    import torch

    straight, split = tmp_path / "straight", tmp_path / "split"
    common = ["--motions", str(small_library), "--config", TINY]
    assert main(["train-llc", *common, "--out", str(straight), "--set", "max_updates=4"]) == 0
    assert main(["train-llc", *common, "--out", str(split), "--set", "max_updates=2"]) == 0
    assert main(["train-llc", "--resume", str(split), "--set", "max_updates=4"]) == 0
    assert "not bit-for-bit" not in capsys.readouterr().err
    a = torch.load(straight / "checkpoints" / "latest.pt", weights_only=True)
    b = torch.load(split / "checkpoints" / "latest.pt", weights_only=True)
    rows_a = [json.loads(x) for x in (straight / "metrics.jsonl").read_text().splitlines()]
    rows_b = [json.loads(x) for x in (split / "metrics.jsonl").read_text().splitlines()]
    assert rows_a[-1]["reward/disc"] == rows_b[-1]["reward/disc"]

    def leaves(x, prefix=""):
        if isinstance(x, dict):
            for k, v in x.items():
                yield from leaves(v, f"{prefix}.{k}")
        elif isinstance(x, (list, tuple)):
            for k, v in enumerate(x):
                yield from leaves(v, f"{prefix}[{k}]")
        else:
            yield prefix, x

    la, lb = dict(leaves(a)), dict(leaves(b))
    assert la.keys() == lb.keys()
    tensors = [k for k, v in la.items() if isinstance(v, torch.Tensor)]
    assert any(k.startswith(".networks") for k in tensors) and any(k.startswith(".env_state") for k in tensors)
    for k in tensors:
        assert torch.equal(la[k], lb[k]), k


def test_max_minutes_stops_cleanly_and_motion_mean_starts_from_the_mean_pose(small_library, tmp_path, capsys):
    import numpy as np

    from anyskill_cli.humanoid import spec
    from anyskill_cli.llc.policy import FrozenLLC
    from anyskill_cli.motion.library import MotionLibrary

    run_dir = tmp_path / "run"
    rc = main(["train-llc", "--motions", str(small_library), "--config", TINY, "--out", str(run_dir),
               "--set", "max_updates=50", "--set", "max_minutes=1e-6", "--set", "actor_init=motion_mean"])
    assert rc == 0  # a time budget is not an error
    out = capsys.readouterr().out
    assert "max_minutes reached" in out and "--resume" in out
    meta = json.loads((run_dir / "checkpoints" / "latest.json").read_text())
    assert meta["counters"]["update"] == 1  # the first update always runs, then the budget stops it

    # The initial action bias holds the clip-weighted mean DoF positions of the library as PD targets.
    lib = MotionLibrary.load(small_library)
    pose = sum(w * lib.state(np.full(64, k), np.linspace(0, lib.durations[k], 64)).dof_pos.mean(0)
               for k, w in enumerate(lib.weights)) / lib.weights.sum()
    scale, offset = spec.action_scale_offset()
    bias = FrozenLLC.load(run_dir).actor.net[-1].bias.detach().numpy()
    inside = np.abs((pose - offset) / scale) < 1.0
    assert inside.sum() >= 20
    np.testing.assert_allclose((offset + scale * bias)[inside], pose[inside], atol=0.1)  # one update moves it a little
    assert main(["train-llc", "--motions", str(small_library), "--config", TINY, "--out", str(tmp_path / "bad"),
                 "--set", "actor_init=mean"]) == 2
    assert "actor_init" in capsys.readouterr().err


def test_kill_stops_a_background_run_as_ctrl_c_does(small_library, tmp_path):
    """Started as `nohup ... &` starts it (SIGINT ignored), a run stopped with `kill` (SIGTERM)
    finishes its update, saves a resumable checkpoint and exits 130."""
    import signal
    import time

    run_dir = tmp_path / "bg"
    # as a non-interactive shell starts a background job: SIGINT ignored, which exec keeps
    proc = subprocess.Popen(["sh", "-c", 'trap "" INT; exec "$0" "$@"', sys.executable, "-m", "anyskill_cli",
                             "train-llc", "--motions", str(small_library), "--config", TINY, "--out", str(run_dir),
                             "--set", "max_updates=100000"],
                            cwd=REPO, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    latest = run_dir / "checkpoints" / "latest.json"
    deadline = time.monotonic() + 120
    while not latest.is_file() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.2)
    assert latest.is_file(), proc.stderr.read() if proc.poll() is not None else "no checkpoint in 120 s"
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "SIGTERM - saving a checkpoint after this update" in err
    meta = json.loads(latest.read_text())
    assert 1 <= meta["counters"]["update"] < 100000
    rows = (run_dir / "metrics.jsonl").read_text().splitlines()
    assert json.loads(rows[-1])["update"] == meta["counters"]["update"]  # nothing half-written


def test_kill_outside_the_update_loop_interrupts_as_ctrl_c():
    """Where no loop catches it (the teacher fit, retargeting), SIGTERM raises KeyboardInterrupt, which
    each command turns into what it saved and exit 130, and main puts the old handler back."""
    import os
    import signal

    from anyskill_cli import cli

    before = signal.getsignal(signal.SIGTERM)
    previous = cli._stop_on_sigterm()
    try:
        with pytest.raises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGTERM)
            for _ in range(1000):  # the handler runs between bytecodes
                pass
    finally:
        signal.signal(signal.SIGTERM, previous)
    assert signal.getsignal(signal.SIGTERM) == before

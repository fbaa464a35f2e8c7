"""play-llc as a user meets it: the files it writes are the ones --help names, and its slow part shows progress."""

from __future__ import annotations

import argparse
import io
import json
import re
import sys
from pathlib import Path

import pytest

from anyskill_cli import cli

from conftest import REPO


class FakeTerminal(io.StringIO):
    """stderr as a terminal, so the progress bars draw."""

    def isatty(self) -> bool:
        return True


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory, bundled_library) -> Path:
    pytest.importorskip("torch")
    run = tmp_path_factory.mktemp("play") / "run"
    assert cli.main(["train-llc", "--motions", str(bundled_library), "--config", str(REPO / "pipelines" / "llc_tiny.toml"),
                     "--out", str(run), "--set", "max_updates=1", "--quiet"]) == 0
    return run


def test_play_llc_writes_what_help_names_and_shows_video_progress(tiny_run, bundled_library, tmp_path, capsys, monkeypatch):
    commands = next(a for a in cli.build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    help_text = " ".join(commands.choices["play-llc"].description.split())
    out = tmp_path / "play"
    terminal = FakeTerminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    code = cli.main(["play-llc", str(tiny_run), "--motions", str(bundled_library), "--out", str(out), "--steps", "6",
                     "--envs-per-clip", "1", "--max-videos", "2", "--width", "64", "--height", "48"])
    if code != 0 and "OpenGL" in terminal.getvalue():
        pytest.skip("no offscreen OpenGL on this machine")
    assert code == 0, terminal.getvalue()
    written = sorted(p.name for p in out.iterdir())
    videos = [n for n in written if n.endswith(".mp4")]
    assert len(videos) == 2 and all(re.fullmatch(r"\d\d_[A-Za-z0-9._-]+\.mp4", v) for v in videos), written
    assert "OUT/NN_<clip>.mp4" in help_text
    for name in ("sheet.png", "eval_info.json"):
        assert name in written and f"OUT/{name}" in help_text
    per_clip = json.loads((out / "eval_info.json").read_text())["per_clip"]
    for name, c in per_clip.items():  # motion fidelity beside retrieval and hand speed (eval.fidelity)
        assert c["pose_error"] >= 0.0, name
        assert (c["root_speed_ratio"] is None) == (c["root_speed_clip"] <= 0.2), name
    assert per_clip["wave"]["joint_speed_ratio"] >= 0.0 and per_clip["idle"]["joint_speed_ratio"] is None
    assert per_clip["squat"]["pelvis_range_ratio"] is not None and per_clip["wave"]["pelvis_range_ratio"] is None
    assert "pose error" in capsys.readouterr().out
    bars = terminal.getvalue()
    assert "play-llc [" in bars  # the rollout
    assert re.search(r"videos \[#+\] 100\.0%", bars), bars  # the rendering, which is most of the time


def test_export_writes_a_self_contained_controller_that_acts_like_the_run(tiny_run, bundled_library, tmp_path, capsys):
    import numpy as np
    import torch

    from anyskill_cli.llc.policy import FrozenLLC

    pkg = tmp_path / "pkg"
    assert cli.main(["play-llc", str(tiny_run), "--out", str(tmp_path / "play"), "--steps", "4", "--envs-per-clip", "1",
                     "--no-video", "--no-sheet", "--export", str(pkg)]) == 0
    assert sorted(p.name for p in pkg.iterdir()) == ["README.md", "motions", "policy.json", "policy.pt"]
    card = (pkg / "README.md").read_text()
    assert "pose error" in card and "| squat |" in card and "Updates 1," in card
    assert "no latent retrieval (rollouts of 4 steps are shorter than one 60-frame window" in card  # not 'nan'
    a, b = FrozenLLC.load(tiny_run), FrozenLLC.load(pkg)
    assert Path(b.motions) == pkg / "motions" and (pkg / "motions" / "library.toml").is_file()
    obs = np.random.default_rng(0).normal(size=(3, 223)).astype(np.float32)
    z = torch.nn.functional.normalize(torch.randn(3, a.latent_dim), dim=-1)
    assert np.array_equal(a.act(obs, z), b.act(obs, z))
    capsys.readouterr()
    assert cli.main(["train-llc", "--resume", str(pkg / "policy.pt")]) != 0
    assert "exported controller" in capsys.readouterr().err


def test_middle_window_latents_and_a_bad_latent_choice(tiny_run, bundled_library, tmp_path, capsys):
    """--latent middle holds each clip's middle-window encoding (recorded in eval_info.json); an
    unknown choice is one line and exit 2, with nothing written."""
    out = tmp_path / "mid"
    assert cli.main(["play-llc", str(tiny_run), "--motions", str(bundled_library), "--out", str(out), "--steps", "4",
                     "--envs-per-clip", "1", "--no-video", "--no-sheet", "--latent", "middle"]) == 0
    assert json.loads((out / "eval_info.json").read_text())["config"]["latent"] == "middle"
    capsys.readouterr()
    bad = tmp_path / "bad"
    assert cli.main(["play-llc", str(tiny_run), "--out", str(bad), "--latent", "first"]) == 2
    err = capsys.readouterr().err.strip()
    assert "--latent 'first'" in err and len(err.splitlines()) == 1 and not bad.exists()


def test_spread_latents_give_each_env_of_a_clip_its_own_window():
    """'spread': a clip's envs hold encodings of windows evenly spread over it, the middle one first
    (one env: the middle window, as 'middle'); 'mean' and 'middle' repeat one latent per clip."""
    import torch

    from anyskill_cli.stages.play_llc import env_latents, spread_positions

    enc = [torch.arange(11.0)[:, None].expand(11, 2), 100 + torch.arange(5.0)[:, None].expand(5, 2)]
    assert spread_positions(4) == [0.375, 0.625, 0.125, 0.875]
    z = env_latents(enc, "spread", 4)[:, 0].tolist()
    assert z == [4.0, 6.0, 1.0, 9.0, 102.0, 102.0, 100.0, 104.0]  # window round(f * (M - 1)) of M
    assert env_latents(enc, "spread", 1)[:, 0].tolist() == env_latents(enc, "middle", 1)[:, 0].tolist() == [5.0, 102.0]
    assert env_latents(enc, "middle", 3)[:, 0].tolist() == [5.0] * 3 + [102.0] * 3
    assert env_latents(enc, "mean", 2).shape == (4, 2)


def test_a_teacher_fitted_run_records_the_fit_and_its_card_says_so(bundled_library, tmp_path, capsys, monkeypatch):
    from anyskill_cli.runs import checkpoint
    from anyskill_cli.stages import train_llc

    monkeypatch.setattr(train_llc, "VALIDATE_STEPS", 60)  # teacher_keep_best's rollouts, shortened to one window
    run = tmp_path / "teach"
    assert cli.main(["train-llc", "--motions", str(bundled_library), "--config", str(REPO / "pipelines" / "llc_tiny.toml"),
                     "--out", str(run), "--set", "max_updates=1", "--set", "actor_init=teacher", "--set", "teacher_rounds=2",
                     "--set", "teacher_steps=6", "--set", "teacher_fit_steps=3", "--set", "update_normalizers=false",
                     "--set", "snapshot_every=1", "--set", "teacher_keep_best=true", "--set", "progress=true"]) == 0
    err = capsys.readouterr().err
    line = next(x for x in err.splitlines() if "the balance teacher falls within 3 s from most of 4 starts" in x)
    assert "walk" in line and "squat" not in line, line
    assert "motion while standing" in err and "held retrieval" in err  # the validation's line
    _, meta = checkpoint.load(run, "llc")
    counters = meta["counters"]
    assert counters["fit_steps"] == 2 * 6 * 4 and counters["fit_seconds"] > 0  # rounds x steps x envs
    rows = [json.loads(line) for line in (run / "metrics.jsonl").read_text().splitlines()]
    assert {"teacher/round0_falls_per_1k_steps", "teacher/round1_mse", "teacher/round1_val_tracked_falls"} <= set(rows[0])
    # each held rollout's one full window, encoded at its last step: a share of 13 clips x 4 envs
    share = rows[0]["teacher/round1_val_retrieval"]
    assert 0.0 <= share <= 1.0 and round(share * 52) == share * 52, share
    assert "teacher/round1_val_retrieval_falls" not in rows[0]
    for kind in ("held", "tracked"):  # mean seconds up of 60-step rollouts: all 2 s exactly when none fell
        up, fell = rows[0][f"teacher/round1_val_{kind}_up_s"], rows[0][f"teacher/round1_val_{kind}_falls"]
        assert 0.0 < up <= 2.0 + 1e-9 and (abs(up - 2.0) < 1e-9) == (fell == 0), (kind, up, fell)
    assert counters["fit_kept_round"] == rows[0]["teacher/kept_round"] in (0, 1)
    pkg = tmp_path / "pkg"
    assert cli.main(["play-llc", str(run), "--out", str(tmp_path / "play"), "--steps", "4", "--envs-per-clip", "1",
                     "--no-video", "--no-sheet", "--export", str(pkg)]) == 0
    card = (pkg / "README.md").read_text()
    assert "fitted by DAgger to the balance teacher" in card and "2 rounds of 6 steps" in card
    assert f"those of round {counters['fit_kept_round'] + 1}, whose actor fell least" in card
    assert "actor_init = teacher" in card and "update_normalizers = False" in card
    assert "Updates 1," in card and "No PPO update" not in card
    fit_only = tmp_path / "pkg0"  # the snapshot taken before the first update: the fit alone
    assert cli.main(["play-llc", str(run / "checkpoints" / "policy_000000.pt"), "--out", str(tmp_path / "play0"),
                     "--steps", "4", "--envs-per-clip", "1", "--no-video", "--no-sheet", "--latent", "track", "--export", str(fit_only)]) == 0
    card0 = (fit_only / "README.md").read_text()
    assert "No PPO update" in card0 and "teacher_fit_steps = 3" in card0 and "actor_lr_bounds" not in card0
    assert "latents that follow each clip, switched every 5 steps" in card0


def test_track_latents_follow_the_clip_from_its_current_frame():
    """'track': every `every` steps an env's latent becomes the window starting at the clip's
    current frame (looped); a clip's envs switch at staggered steps; near the end the window runs
    past the clip (its last frame held)."""
    from anyskill_cli.stages.play_llc import track_ends

    ends = track_ends([100, 40], per=2, every=30, steps=130, frames=60)
    assert ends.shape == (130, 4)
    first = ends[:, 0]  # clip 0, env 0: switches at 0, 30, 60, ...
    assert first[0] == first[29] == 59 and first[30] == first[59] == 89
    assert first[60] == 119 and first[100] == 90 + 59  # past the clip's end: the last frame held
    assert first[120] == 20 + 59  # step 120 is clip frame 20 (looped)
    second = ends[:, 1]  # clip 0, env 1: first switch at step 15
    assert second[0] == second[14] == 59 and second[15] == 59 + 15 and second[45] == 59 + 45
    assert ends[45, 2] == 30 + 59 and ends[65, 2] == 60 % 40 + 59  # the 40-frame clip loops too


def test_windows_past_a_clips_end_hold_its_last_frame():
    """The windows that tracking and the fit's going on use near a clip's end."""
    import torch

    from anyskill_cli.llc.buffers import DemoTable

    table = DemoTable([torch.arange(10.0)[:, None]], torch.ones(1))
    w = table.windows(torch.tensor([0]), torch.tensor([12]), 5)[0, :, 0]
    assert w.tolist() == [8.0, 9.0, 9.0, 9.0, 9.0]


def test_the_looped_reference_windows_are_the_clips_frames_played_round_and_round():
    """The ceiling of tracked retrieval: clip k's own frames looped (frame t mod n at step t), one
    window at each encoding step; those inside one pass are the clip's windows, those across the
    seam run from its end into its start; and retrieved against the clips' windows, the ones inside
    a pass find their own clip (an encoder that keeps the frames) while the seam's need not."""
    import torch

    from anyskill_cli.llc.buffers import DemoTable
    from anyskill_cli.llc.evaluation import Retrieval, looped_windows

    table = DemoTable([torch.arange(10.0)[:, None], 100 + torch.arange(7.0)[:, None]], torch.ones(2))
    w = looped_windows(table, 0, steps=25, every=2, frames=4)[..., 0]  # ends 3, 5, ..., 23
    assert w.shape == (11, 4) and w[0].tolist() == [0.0, 1.0, 2.0, 3.0] and w[3].tolist() == [6.0, 7.0, 8.0, 9.0]
    assert w[4].tolist() == [8.0, 9.0, 0.0, 1.0] and w[-1].tolist() == [0.0, 1.0, 2.0, 3.0]  # the seam; step 23 is frame 3
    assert looped_windows(table, 1, steps=9, every=1, frames=4)[..., 0][-1].tolist() == [105.0, 106.0, 100.0, 101.0]

    def encode(x):  # a "latent" that keeps the window's frames, scaled to unit length
        return torch.nn.functional.normalize(x.flatten(1), dim=-1)

    bank = [encode(table.windows(torch.full((n - 3,), k), torch.arange(3, n), 4)) for k, n in enumerate((10, 7))]
    ret = Retrieval(bank)
    for k in (0, 1):
        ret.add(encode(looped_windows(table, k, steps=int(table.lengths[k]), every=1, frames=4)), torch.full((7 if k == 0 else 4,), k))
    assert ret.overall()["accuracy"] == 1.0  # one pass: every window is one of its clip's


def test_a_run_stopped_during_the_teacher_fit_resumes_after_its_last_round(bundled_library, tmp_path, capsys, monkeypatch):
    """Ctrl-C in the second round's fit: the run folder holds its config and round 1's fit state (no
    checkpoint), and says how to go on; `--resume` fits round 2 only and ends with the networks of
    an unbroken run, bit for bit; the first checkpoint removes the fit state."""
    import torch

    from anyskill_cli.llc import teacher
    from anyskill_cli.runs import checkpoint

    common = ["--motions", str(bundled_library), "--config", str(REPO / "pipelines" / "llc_tiny.toml"),
              "--set", "max_updates=1", "--set", "actor_init=teacher", "--set", "teacher_rounds=2",
              "--set", "teacher_steps=6", "--set", "teacher_fit_steps=3", "--set", "progress=true"]
    whole, split = tmp_path / "whole", tmp_path / "split"
    assert cli.main(["train-llc", *common, "--out", str(whole)]) == 0
    fit, calls = teacher.fit_actor, []

    def stop_in_round_two(*a, **k):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return fit(*a, **k)

    monkeypatch.setattr(teacher, "fit_actor", stop_in_round_two)
    capsys.readouterr()
    assert cli.main(["train-llc", *common, "--out", str(split)]) == 130
    assert f"teacher round 1 of 2 is saved in {split}; continue with --resume {split}" in capsys.readouterr().err
    assert (split / "config.json").is_file() and not (split / "checkpoints").exists()
    assert torch.load(split / "teacher_fit.pt", weights_only=True)["rounds_done"] == 1
    assert cli.main(["play-llc", str(split), "--out", str(tmp_path / "play"), "--no-video"]) == 2
    assert f"stopped during its teacher fit, before the first checkpoint; continue it with `anyskill train-llc --resume {split}`" \
        in capsys.readouterr().err
    assert cli.main(["train-llc", "--resume", str(split), "--out", str(tmp_path / "elsewhere")]) == 2
    assert "goes on in its own folder; leave out --out" in capsys.readouterr().err
    assert not (tmp_path / "elsewhere").exists()
    monkeypatch.setattr(teacher, "fit_actor", fit)
    assert cli.main(["train-llc", "--resume", str(split)]) == 0
    err = capsys.readouterr().err
    assert "resuming the teacher fit after round 1 of 2" in err and "teacher round 1/2" not in err
    assert not (split / "teacher_fit.pt").exists()
    a, meta = checkpoint.load(whole, "llc")
    b, meta_b = checkpoint.load(split, "llc")
    for name, net in a["networks"].items():
        for k, v in net.items():
            assert torch.equal(v, b["networks"][name][k]), (name, k)
    assert meta_b["counters"]["fit_steps"] == meta["counters"]["fit_steps"]
    assert len((split / "command.txt").read_text().splitlines()) == 2


def test_the_model_card_names_the_rules_that_chose_the_kept_round():
    """An exported fit's card says which round was kept and by which of teacher_keep_best's rules."""
    from types import SimpleNamespace

    from anyskill_cli.stages.play_llc import model_card

    lib = SimpleNamespace(names=["idle"], entries=[{"primary": "idle"}], durations=[4.0], weights=[1.0])
    asked = []  # the card leaves out where this machine wrote the play's files
    result = SimpleNamespace(info={"config": {"track_every": 5}},
                             summary=lambda outputs=True: asked.append(outputs) or "play-llc: ...")

    def card(**cfg):
        policy = SimpleNamespace(meta={"counters": {"update": 0, "fit_kept_round": 3, "fit_steps": 96000,
                                                    "fit_seconds": 720.0}},
                                 config={"actor_init": "teacher", "teacher_rounds": 5, "teacher_steps": 300, **cfg},
                                 path=None)
        return model_card(policy, lib, result)

    both = card(teacher_keep_retrieval=0.9, teacher_keep_motion=0.5)
    assert ("those of round 4, whose actor fell least in the validation after each round (`teacher_keep_best`) "
            "among the rounds whose latent retrieval was at least 90% of the best round's (`teacher_keep_retrieval`) "
            "and that moved at least 50% as much as the most-moving one (`teacher_keep_motion`).") in " ".join(both.split())
    assert "teacher_keep_retrieval = 0.9" in both and "0.20 h" in both
    plain = " ".join(card().split())
    assert "(`teacher_keep_best`)." in plain and "among the rounds" not in plain
    assert asked == [False, False]

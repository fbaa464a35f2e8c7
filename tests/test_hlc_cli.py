"""train-hlc and play-hlc through the CLI at toy size: a two-update run with the random test scorer
on a one-update controller, resume bit for bit, the general policy's observation, and bad input."""

from __future__ import annotations

import json
from pathlib import Path

import torch

from anyskill_cli.cli import main

REPO = Path(__file__).resolve().parents[1]
HLC_TINY = str(REPO / "pipelines" / "hlc_tiny.toml")
RANDOM = "openclip-random:anyskill-tiny"
TEXT = "raise both arms above the head"


def _hlc(llc_run, out, *extra):
    return main(["train-hlc", "--llc", str(llc_run), "--text", TEXT, "--reward-model", RANDOM, "--config", HLC_TINY,
                 "--out", str(out), *extra])


def test_two_updates_write_a_complete_run_and_play_it(llc_run, tmp_path, capsys):
    out = tmp_path / "hlc"
    assert _hlc(llc_run, out, "--set", "play=true") == 0
    printed = capsys.readouterr()
    assert "RANDOM weights" in printed.err and "RANDOM weights" in printed.out  # said wherever it was used
    rows = [json.loads(x) for x in (out / "metrics.jsonl").read_text().splitlines()]
    assert [r["update"] for r in rows] == [1, 2]
    for key in ("reward/clip", "reward/latent", "reward/total", "similarity/mean", "et/head_rate", "et/decrease_rate",
                "loss/actor", "time/steps_per_s"):
        assert key in rows[-1], key
    meta = json.loads((out / "checkpoints" / "latest.json").read_text())
    assert meta["schema"] == "anyskill.hlc_checkpoint/1" and meta["texts"] == [TEXT]
    assert meta["llc"]["path"].endswith("latest.pt") and len(meta["llc"]["hash"]) == 16
    assert meta["reward_model"] == {"name": RANDOM, "version": "random-seed0", "is_random": True, "image_size": 64}
    assert (out / "checkpoints" / "best.pt").is_file() and (out / "learning_curves.png").is_file()
    info = json.loads((out / "play" / "play_info.json").read_text())
    for which in ("latest", "best"):
        p = info["policies"][which]
        assert 0.0 <= p["checks"]["hands_above_head"] <= 1.0 and p["checks"]["episodes"] == 4
        assert p["scores"]["is_random"] and set(p["scores"]["others"]) >= {"squat down low"}
        assert all(Path(f).is_file() for f in p["motion_files"]) and Path(p["videos"][0]).stat().st_size > 1000
    # The rollouts are motion files that the motion tools read.
    assert main(["motions", "render", info["policies"]["latest"]["motion_files"][0], "--out",
                 str(tmp_path / "ep.mp4")]) == 0


def test_resume_continues_bit_for_bit(llc_run, tmp_path):
    assert _hlc(llc_run, tmp_path / "full", "--set", "max_updates=3") == 0
    assert _hlc(llc_run, tmp_path / "half", "--set", "max_updates=1") == 0
    assert main(["train-hlc", "--resume", str(tmp_path / "half"), "--set", "max_updates=3"]) == 0
    a = torch.load(tmp_path / "full" / "checkpoints" / "latest.pt", weights_only=True)
    b = torch.load(tmp_path / "half" / "checkpoints" / "latest.pt", weights_only=True)
    for net in ("policy", "critic"):
        for k, v in a["networks"][net].items():
            assert torch.equal(v, b["networks"][net][k]), (net, k)
    rows = [json.loads(x) for x in (tmp_path / "half" / "metrics.jsonl").read_text().splitlines()]
    full = [json.loads(x) for x in (tmp_path / "full" / "metrics.jsonl").read_text().splitlines()]
    assert [r["update"] for r in rows] == [1, 2, 3] and rows[-1]["reward/total"] == full[-1]["reward/total"]


def test_general_policy_sees_the_text_feature(llc_run, tmp_path):
    from anyskill_cli.hlc.config import TrainHLCConfig
    from anyskill_cli.hlc.trainer import HLCTrainer
    from anyskill_cli.llc.policy import FrozenLLC
    from anyskill_cli.render.batch import BatchRenderer
    from anyskill_cli.render.camera import Camera
    from anyskill_cli.reward.base import load_scorer
    from anyskill_cli.stages.train_hlc import make_hlc_env

    cfg = TrainHLCConfig(num_envs=2, general=True, actor_hidden=[8], critic_hidden=[8])
    llc, scorer = FrozenLLC.load(llc_run), load_scorer(RANDOM)
    env = make_hlc_env(llc, cfg)
    with BatchRenderer(64, 64) as r:
        tr = HLCTrainer(cfg, env, llc, scorer, ["a", "b"], [1, 1], torch.randn(4, llc.latent_dim), r, Camera.hlc())
        x = tr.policy_input(env.observe()["obs"], torch.tensor([0, 1]))
    env.close()
    assert x.shape == (2, 223 + scorer.feature_dim) and tr.policy.arch["in_dim"] == 223 + scorer.feature_dim
    torch.testing.assert_close(x[:, 223:], scorer.encode_texts(["a", "b"]))


def test_bad_input_is_one_line_and_writes_nothing(llc_run, tmp_path, capsys):
    out = tmp_path / "never"
    cases = [
        (["train-hlc", "--text", TEXT, "--reward-model", RANDOM, "--out", str(out)], "--llc is required"),
        (["train-hlc", "--llc", str(tmp_path / "nope"), "--text", TEXT, "--reward-model", RANDOM, "--out", str(out)],
         "--llc"),
        (["train-hlc", "--llc", str(llc_run), "--text", "  ", "--reward-model", RANDOM, "--out", str(out)], "empty"),
        (["train-hlc", "--llc", str(llc_run), "--text", "raise the arm " * 30, "--reward-model", RANDOM, "--out",
          str(out)], "prompts enhance"),
        (["train-hlc", "--llc", str(llc_run), "--reward-model", RANDOM, "--out", str(out)], "--text"),
        (["train-hlc", "--llc", str(llc_run), "--text", TEXT, "--reward-model", "clap:x", "--out", str(out)],
         "unknown reward model kind"),
    ]
    for argv, expect in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert expect in err and "Traceback" not in err and len(err.strip().splitlines()) == 1, (argv, err)
        assert not out.exists(), argv
    # A train-hlc run passed as --llc names what it is; resuming with another scorer is refused.
    hlc = tmp_path / "hlc"
    assert _hlc(llc_run, hlc, "--set", "max_updates=1") == 0
    assert main(["train-hlc", "--llc", str(hlc), "--text", TEXT, "--reward-model", RANDOM, "--out", str(out)]) == 2
    assert "hlc checkpoint" in capsys.readouterr().err and not out.exists()
    assert main(["train-hlc", "--resume", str(hlc), "--reward-model", "openclip-random:ViT-B-32"]) == 2
    assert "was trained with --reward-model" in capsys.readouterr().err

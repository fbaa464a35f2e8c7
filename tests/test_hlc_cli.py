"""train-hlc and play-hlc through the CLI at toy size: a two-update run with the random test scorer
on a one-update controller, resume bit for bit, the general policy's observation, and bad input."""

from __future__ import annotations

import dataclasses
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
    state = next(line for line in printed.out.splitlines() if "state check:" in line)
    assert all(f"{what} " in state for what in ("hands above head", "arms out", "arms forward", "bowed", "right hand up", "pelvis",
                                                 "fell"))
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
        assert all(0.0 <= p["checks"][k] <= 1.0 for k in ("arms_out_to_sides", "arms_forward", "bowed", "right_hand_up"))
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
    before = (tmp_path / "half" / "checkpoints" / "latest.pt").read_bytes()
    for bad in ("num_envs=3", "actor_hidden=[8]"):  # shapes the checkpoint fixes: an error, not a traceback
        assert main(["train-hlc", "--resume", str(tmp_path / "half"), "--set", bad, "--set", "max_updates=4"]) == 2
    assert (tmp_path / "half" / "checkpoints" / "latest.pt").read_bytes() == before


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


class _LaneScorer:
    """A state scorer for the start search: the frames of env lane `lane` match the text (feature
    e0), all others are orthogonal to it (e1), so the best demo latent is the one that lane held."""

    from_states, is_random, feature_dim = True, False, 4

    def __init__(self, lane: int):
        self.lane = lane

    def encode_texts(self, texts):
        return torch.eye(4)[[0] * len(texts)]

    def encode_states(self, q, eye):
        f = torch.eye(4)[[1] * len(q)]
        f[self.lane] = torch.eye(4)[0]
        return f


def test_start_search_starts_the_policy_at_the_best_scoring_demo_latent(llc_run, tmp_path, capsys):
    from anyskill_cli.hlc.config import TrainHLCConfig
    from anyskill_cli.hlc.trainer import HLCTrainer
    from anyskill_cli.llc.policy import FrozenLLC
    from anyskill_cli.render.camera import Camera
    from anyskill_cli.stages.train_hlc import make_hlc_env

    cfg = TrainHLCConfig(num_envs=3, llc_steps=2, start_search_steps=2, actor_hidden=[16], critic_hidden=[16],
                         head_height=-1.0)
    llc = FrozenLLC.load(llc_run)
    bank = torch.nn.functional.normalize(torch.randn(7, llc.latent_dim, generator=torch.Generator().manual_seed(1)), dim=-1)
    env = make_hlc_env(llc, cfg)
    try:
        tr = HLCTrainer(cfg, env, llc, _LaneScorer(lane=2), [TEXT], [1], bank, None, Camera.hlc())
        before = tr.policy(torch.randn(5, env.obs_dim))
        st = tr.search_start()
        mean = tr.policy(torch.randn(5, env.obs_dim))
    finally:
        env.close()
    # Rounds of 3 lanes: bank latents 0-2, 3-5, then 6 (repeated into all lanes). Lane 2 scores 1
    # in every round: latents 2, 5 and 6 tie and the first of them is taken.
    assert st == {"start/similarity": 1.0, "start/median": 0.0, "start/index": 2.0, "start/kept": 7.0}
    cos = torch.nn.functional.cosine_similarity(mean, bank[2].expand_as(mean), dim=-1)
    assert (cos > 0.95).all() and (mean.norm(dim=-1) > 1.5).all(), cos
    assert torch.nn.functional.cosine_similarity(before, bank[2].expand_as(before), dim=-1).abs().max() < 0.8
    # Latents that drop the head are left out; when all do, all are ranked.
    env = make_hlc_env(llc, cfg)
    try:
        tr = HLCTrainer(dataclasses.replace(cfg, head_height=5.0), env, llc, _LaneScorer(lane=1), [TEXT], [1], bank,
                        None, Camera.hlc())
        st = tr.search_start()
        assert st["start/index"] == 1.0 and st["start/kept"] == 0.0
    finally:
        env.close()
    # Through the CLI it runs on a fresh run only, and says where it started.
    assert _hlc(llc_run, tmp_path / "s", "--set", "max_updates=1", "--set", "start_search_steps=1") == 0
    assert "start at demo latent" in capsys.readouterr().err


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

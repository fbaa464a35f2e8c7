"""Checkpoints: save / load round trip, weights_only loading, and bit-for-bit resume.

Uses a tiny deterministic stand-in env (numpy, with get_state / set_state) so the test runs in
seconds; the real env is exercised by test_llc_cli.py.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
import torch

from anyskill_cli.config import load_config
from anyskill_cli.errors import AnyskillError
from anyskill_cli.llc.policy import FrozenLLC
from anyskill_cli.runs import checkpoint
from anyskill_cli.llc.buffers import DemoTable
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.fit import imitate
from anyskill_cli.stages.train_llc import run

class FakeEnv:
    """A tiny deterministic stand-in for the vectorised env (interface.VecEnv) with get/set_state."""
    num_actions, obs_dim, amp_dim, control_dt = 28, 223, 125, 1 / 30

    def __init__(self, num_envs=4, episode_length=20, seed=0):
        self.num_envs, self.episode_length = num_envs, episode_length
        proj = np.random.default_rng(123)
        self.p_obs = proj.normal(size=(8, 223)).astype(np.float32)
        self.p_amp = proj.normal(size=(8, 125)).astype(np.float32)
        self.rng = np.random.default_rng(seed)
        self.x = np.zeros((num_envs, 8), np.float32)
        self.t = np.zeros(num_envs, np.int64)
        self.hist = np.zeros((num_envs, 60, 125), np.float32)

    def _reset(self, ids):
        self.x[ids] = self.rng.normal(size=(len(ids), 8)).astype(np.float32) * 0.1
        self.t[ids] = 0
        self.hist[ids] = (self.x[ids] @ self.p_amp)[:, None]

    def reset(self):
        self._reset(np.arange(self.num_envs))
        return self.observe()

    def reset_idx(self, ids):
        self._reset(np.asarray(ids))

    def observe(self):
        return {"obs": self.x @ self.p_obs, "amp": self.hist[:, -1].copy(), "amp_hist10": self.hist[:, -10:].copy(),
                "amp_hist60": self.hist.copy()}

    def step(self, a):
        self.x = (0.9 * self.x + 0.1 * a[:, :8] + 0.05 * self.rng.normal(size=self.x.shape)).astype(np.float32)
        self.t += 1
        self.hist = np.concatenate([self.hist[:, 1:], (self.x @ self.p_amp)[:, None]], 1)
        final = self.observe()
        term = np.abs(self.x[:, 0]) > 0.6
        timeout = (self.t >= self.episode_length) & ~term
        done = term | timeout
        length = self.t.copy()
        if done.any():
            self._reset(np.flatnonzero(done))
        return self.observe(), np.zeros(self.num_envs, np.float32), done, {
            "terminated": term, "timeout": timeout, "final_obs": final, "episode_length": length}

    def get_state(self):
        return {"x": self.x.copy(), "t": self.t.copy(), "hist": self.hist.copy(),
                "rng": __import__("json").dumps(self.rng.bit_generator.state)}

    def set_state(self, s):
        self.x, self.t, self.hist = s["x"].copy(), s["t"].copy(), s["hist"].copy()
        self.rng.bit_generator.state = __import__("json").loads(s["rng"])

    def close(self):
        pass


SMALL = dict(num_envs=4, horizon=12, enc_hidden=[24], style_hidden=[12], style_dim=6, actor_hidden=[24],
             critic_hidden=[24], disc_hidden=[24], latent_dim=8, minibatch=16, disc_minibatch=12, epochs=2,
             demo_buffer_size=128, replay_buffer_size=64, lr=1e-3, latent_steps_min=3, latent_steps_max=9,
             checkpoint_every=2, plot_every=2, snapshot_every=0, progress=False, threads=1)


def _table() -> DemoTable:
    g = torch.Generator().manual_seed(5)
    return DemoTable([torch.randn(90, 125, generator=g), torch.randn(40, 125, generator=g)],
                     torch.tensor([1.0, 2.0]), ["a", "b"])


def _train(out, max_updates, resume="", **overrides):
    cfg = load_config(TrainLLCConfig, None, dict(SMALL, max_updates=max_updates, out=str(out), resume=resume,
                                                 **overrides))
    return run(cfg, FakeEnv(4, episode_length=15), _table(), argv=["test"])


def _flat(state: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in state.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}/"))
        else:
            out[f"{prefix}{k}"] = v
    return out


def test_interrupted_and_resumed_run_matches_an_uninterrupted_one(tmp_path):
    full = _train(tmp_path / "full", 4)
    _train(tmp_path / "half", 2)
    resumed = _train(tmp_path / "half", 4, resume=str(tmp_path / "half"))
    assert resumed.exact_resume and resumed.updates == 4 and full.updates == 4
    a, meta_a = checkpoint.load(tmp_path / "full")
    b, meta_b = checkpoint.load(tmp_path / "half")
    fa, fb = _flat(a["networks"]), _flat(b["networks"])
    assert fa.keys() == fb.keys()
    for k in fa:
        assert torch.equal(fa[k], fb[k]), k
    oa, ob = _flat(a["optimizer"]["state"]), _flat(b["optimizer"]["state"])
    assert all(torch.equal(torch.as_tensor(oa[k]), torch.as_tensor(ob[k])) for k in oa)
    assert a["counters"]["steps"] == b["counters"]["steps"] == 4 * 4 * 12
    assert meta_a["counters"]["update"] == meta_b["counters"]["update"] == 4
    # The resumed run's metrics continue its log: updates 1, 2, then 3, 4.
    rows = [json.loads(x) for x in (tmp_path / "half" / "metrics.jsonl").read_text().splitlines()]
    assert [r["update"] for r in rows] == [1, 2, 3, 4]
    full_rows = [json.loads(x) for x in (tmp_path / "full" / "metrics.jsonl").read_text().splitlines()]
    assert rows[-1]["reward/disc"] == full_rows[-1]["reward/disc"]


def test_a_resumed_run_takes_a_new_action_noise(tmp_path):
    _train(tmp_path / "run", 2)
    before, _ = checkpoint.load(tmp_path / "run")
    assert torch.allclose(before["networks"]["actor"]["log_std"], torch.tensor(-2.9))
    _train(tmp_path / "run", 3, resume=str(tmp_path / "run"), log_std=-2.0)
    after, meta = checkpoint.load(tmp_path / "run")
    assert torch.equal(after["networks"]["actor"]["log_std"], torch.full((28,), -2.0))
    assert meta["arch"]["actor"]["log_std"] == -2.0 and meta["config"]["log_std"] == -2.0


def test_checkpoint_is_tensors_plus_json_and_rebuilds_a_policy(tmp_path):
    _train(tmp_path / "run", 2)
    pt = tmp_path / "run" / "checkpoints" / "latest.pt"
    tensors = torch.load(pt, weights_only=True)  # no pickled code
    assert tensors["schema"] == checkpoint.SCHEMA
    meta = json.loads(pt.with_suffix(".json").read_text())
    assert meta["arch"]["actor"]["hidden"] == [24] and meta["config"]["latent_dim"] == 8
    for name in ("config.json", "command.txt", "version.json", "metrics.jsonl", "learning_curves.png"):
        assert (tmp_path / "run" / name).is_file(), name
    policy = FrozenLLC.load(tmp_path / "run")
    z = policy.encode(np.zeros((3, 60, 125), np.float32))
    assert z.shape == (3, 8) and torch.allclose(z.norm(dim=-1), torch.ones(3), atol=1e-5)
    a = policy.act(np.zeros((3, 223), np.float32), z)
    assert a.shape == (3, 28) and np.isfinite(a).all()


def test_a_strided_encoder_reads_every_kth_frame_back_from_the_last(tmp_path):
    _train(tmp_path / "run", 1, enc_frame_stride=3)
    policy = FrozenLLC.load(tmp_path / "run")
    assert policy.encoder.net[0].in_features == 20 * 125
    w = np.random.default_rng(0).normal(size=(1, 60, 125)).astype(np.float32)
    z = policy.encode(w)
    for frame, read in ((59, True), (56, True), (2, True), (58, False), (1, False), (0, False)):
        v = w.copy()
        v[0, frame] += 1.0
        assert torch.equal(policy.encode(v), z) != read, frame
    # The trainer gathers only the frames read; the same latents as from whole windows.
    table, clips, ends = _table(), torch.tensor([0, 1, 0]), torch.tensor([70, 39, 10])
    whole = table.windows(clips, ends, 60)
    assert torch.equal(table.windows(clips, ends, 60, stride=3), whole[:, 2::3])
    assert torch.equal(policy.encoder(whole[:, 2::3]), policy.encoder(whole))
    with pytest.raises(AnyskillError, match="enc_frame_stride must be 1-60"):
        _train(tmp_path / "bad", 1, enc_frame_stride=0)


def test_a_strided_discriminator_reads_every_kth_frame_back_from_the_last(tmp_path):
    """disc_frame_stride: the discriminator's first layer reads only those frames, its logits do
    not change with the others, and the trainer gathers only the frames read from the demo table;
    a resume refuses another stride (the checkpoint's shapes)."""
    from anyskill_cli.llc.networks import build
    from anyskill_cli.llc.trainer import Trainer
    from anyskill_cli.stages.train_llc import build_config

    _train(tmp_path / "run", 1, disc_frame_stride=2)
    state = torch.load(tmp_path / "run" / "checkpoints" / "latest.pt", weights_only=False)
    arch = json.loads((tmp_path / "run" / "checkpoints" / "latest.json").read_text())["arch"]["discriminator"]
    disc = build("discriminator", arch)
    disc.load_state_dict(state["networks"]["discriminator"])
    assert arch["stride"] == 2 and disc.trunk[0].in_features == 5 * 125 + arch["style_dim"]
    gen = torch.Generator().manual_seed(0)
    w = torch.randn(2, 10, 125, generator=gen)
    z = torch.nn.functional.normalize(torch.randn(2, arch["latent_dim"], generator=gen), dim=-1)
    logit = disc(w, z)
    for frame, read in ((9, True), (7, True), (1, True), (8, False), (2, False), (0, False)):
        v = w.clone()
        v[:, frame] += 1.0
        assert torch.equal(disc(v, z), logit) != read, frame
    assert torch.equal(disc(w[:, 1::2], z), logit)
    cfg = load_config(TrainLLCConfig, None, dict(SMALL, disc_frame_stride=2))
    trainer = Trainer(cfg, FakeEnv(4, episode_length=15), _table())
    clips, ends = torch.tensor([0, 1, 0]), torch.tensor([70, 39, 10])
    whole = trainer.demo_windows(clips, ends, 10)
    assert torch.equal(trainer.demo_windows(clips, ends, 10, trainer.disc.stride), whole[:, 1::2])
    with pytest.raises(AnyskillError, match="--set disc_frame_stride: a resumed run keeps the shapes"):
        build_config(None, {"disc_frame_stride": 1}, resume=str(tmp_path / "run"))
    with pytest.raises(AnyskillError, match="disc_frame_stride must be 1-10"):
        _train(tmp_path / "bad", 1, disc_frame_stride=11)


def test_an_encoder_saved_before_the_stride_reads_all_60_frames():
    from anyskill_cli.llc.networks import build

    enc = build("encoder", {"amp_dim": 125, "frames": 60, "hidden": [8], "latent_dim": 4})  # no "stride" key
    assert enc.net[0].in_features == 60 * 125 and enc.arch["stride"] == 1
    disc = build("discriminator", {"amp_dim": 125, "frames": 10, "latent_dim": 4, "style_hidden": [8], "style_dim": 3,
                                   "hidden": [8]})
    assert disc.trunk[0].in_features == 10 * 125 + 3 and disc.arch["stride"] == 1


def test_bad_checkpoints_fail_with_a_clear_message(tmp_path):
    with pytest.raises(AnyskillError, match="no checkpoint"):
        checkpoint.resolve(tmp_path)
    _train(tmp_path / "run", 1)
    meta = tmp_path / "run" / "checkpoints" / "latest.json"
    meta.write_text(json.dumps(dict(json.loads(meta.read_text()), schema="anyskill.llc_checkpoint/0")))
    with pytest.raises(AnyskillError, match="schema"):
        FrozenLLC.load(tmp_path / "run")
    meta.write_text('{"schema": "anyskill.llc_chec')  # a truncated description
    with pytest.raises(AnyskillError, match="not valid JSON"):
        FrozenLLC.load(tmp_path / "run")


def test_rollout_acts_with_the_current_encoders_latents(tmp_path):
    """Latents held across updates are re-encoded, so the rollout's z is E(source) under the encoder
    the update uses: what is left of the drift comes from the frame normaliser's update."""
    from anyskill_cli.llc.trainer import Trainer

    cfg = load_config(TrainLLCConfig, None, dict(SMALL, latent_steps_min=80, latent_steps_max=81))
    trainer = Trainer(cfg, FakeEnv(4, episode_length=200), _table())
    trainer.update()
    with torch.no_grad():
        first = trainer.encode_sources(trainer.src_clip, trainer.src_end)
    drifts = [trainer.update()["encoder/latent_drift"] for _ in range(4)]
    with torch.no_grad():
        moved = float((trainer.encode_sources(trainer.src_clip, trainer.src_end) - first).norm(dim=-1).mean())
    # The same sources' encodings moved over the held period, but the rollouts did not lag behind.
    assert moved > 0.05 and max(drifts) < 0.25 * moved, (moved, drifts)


def test_adaptive_policy_lr_moves_only_the_actor_and_encoder_group():
    from anyskill_cli.llc.trainer import Trainer

    # every step is "too big"; the discriminator has its own lr
    cfg = load_config(TrainLLCConfig, None, dict(SMALL, actor_desired_kl=1e-6, disc_lr=3e-5))
    trainer = Trainer(cfg, FakeEnv(4), _table())
    row = trainer.update()
    actor, critic, disc = trainer.opt.param_groups
    policy = [*trainer.actor.parameters(), *trainer.encoder.parameters()]
    assert {id(p) for p in actor["params"]} == {id(p) for p in policy}
    assert {id(p) for p in disc["params"]} == {id(p) for p in trainer.disc.parameters()}
    steps = cfg.epochs * (cfg.num_envs * cfg.horizon // cfg.minibatch) - 1  # not after the first minibatch
    assert actor["lr"] == pytest.approx(max(cfg.lr / 1.5 ** steps, 1e-6))
    assert critic["lr"] == cfg.lr and disc["lr"] == 3e-5
    assert row["ppo/actor_lr"] == actor["lr"] and row["ppo/kl"] > 0


def test_actor_warmup_holds_actor_and_encoder_while_the_critic_learns():
    from anyskill_cli.llc.trainer import Trainer

    cfg = load_config(TrainLLCConfig, None, dict(SMALL, actor_warmup_updates=1, actor_desired_kl=0.01,
                                                 actor_lr_bounds=[1e-5, 1e-3]))
    trainer = Trainer(cfg, FakeEnv(4), _table())
    snap = lambda m: [p.detach().clone() for p in m.parameters()]  # noqa: E731
    actor, encoder, critic = snap(trainer.actor), snap(trainer.encoder), snap(trainer.critic)
    lr = trainer.opt.param_groups[0]["lr"]
    trainer.update()
    same = lambda a, m: all(torch.equal(x, y) for x, y in zip(a, m.parameters()))  # noqa: E731
    assert same(actor, trainer.actor) and same(encoder, trainer.encoder) and not same(critic, trainer.critic)
    assert trainer.opt.param_groups[0]["lr"] == lr  # neither zeroed nor adapted afterwards
    trainer.update()
    assert not same(actor, trainer.actor)


def test_normalisers_stay_put_when_not_updated():
    from anyskill_cli.llc.trainer import Trainer

    for update in (True, False):
        trainer = Trainer(load_config(TrainLLCConfig, None, dict(SMALL, update_normalizers=update)), FakeEnv(4), _table())
        before = {k: float(n.count) for k, n in trainer.normalizers().items()}
        trainer.update()
        after = {k: float(n.count) for k, n in trainer.normalizers().items()}
        moved = {k for k in before if after[k] != before[k]}
        # the critic's value normaliser always learns; observations and motion frames only when asked
        assert moved == ({"obs", "amp", "value"} if update else {"value"}), (update, moved)


def test_disc_coef_scales_the_discriminator_regularisers_too():
    """As published: disc_coef * (BCE + logit L2 + gradient penalty + weight decay)."""
    from anyskill_cli.llc.trainer import Trainer

    totals = {}
    for coef in (1.0, 3.0):
        cfg = load_config(TrainLLCConfig, None, dict(SMALL, disc_coef=coef, enc_align_coef=0.0, enc_uniform_coef=0.0,
                                                      disc_grad_penalty=50.0, disc_weight_decay=0.1))
        trainer = Trainer(cfg, FakeEnv(4), _table())
        batch = trainer._prepare(*trainer.rollout())
        idx = torch.arange(batch["obs_n"].shape[0])
        total, terms = trainer._disc_terms(batch, idx, trainer.encode_sources(batch["src_clip"], batch["src_end"]))
        totals[coef] = float(total.detach())
        t = {k: float(v.detach()) for k, v in terms.items()}
        regs = cfg.disc_grad_penalty * t["loss/grad_penalty"] + cfg.disc_weight_decay * t["loss/weight_decay"]
        assert regs > 0.1 * t["loss/disc"]  # the regularisers matter in this comparison
    assert totals[3.0] == pytest.approx(3.0 * totals[1.0], rel=1e-5)


@pytest.mark.parametrize("update_normalizers", [False, True])
def test_the_updates_old_means_and_next_values_equal_a_full_recomputation(update_normalizers):
    """`_prepare` takes the old action means from the rollout (normalisers frozen) and V(next) of an
    env that went on under the same latent from the next step's value: the same numbers as running
    the actor and the critic on every row, with episode ends and new latents inside the rollout."""
    from anyskill_cli.llc.trainer import Trainer

    cfg = load_config(TrainLLCConfig, None, dict(SMALL, update_normalizers=update_normalizers))
    trainer = Trainer(cfg, FakeEnv(4, episode_length=5), _table())
    trainer.update()
    ro, metrics = trainer.rollout()
    assert ro.done.any() and (ro.src_end[1:] != ro.src_end[:-1]).any()
    went_on = (ro.next_obs[:-1] == ro.obs[1:]).all(-1) & ~ro.done[:-1]
    assert went_on.float().mean() > 0.5  # most rows take the next step's value
    batch = trainer._prepare(ro, metrics)
    flat = lambda x: x.reshape(-1, *x.shape[2:])  # noqa: E731
    with torch.no_grad():
        z = trainer.encode_sources(batch["src_clip"], batch["src_end"])
        mean = trainer.actor(trainer.obs_norm(flat(ro.obs)), z)
        values = trainer.value_norm.denormalize(trainer._values(trainer.obs_norm(flat(ro.obs)), z))
        plain = trainer.value_norm.denormalize(trainer._values(trainer.obs_norm(flat(ro.next_obs)), z))
        reused = trainer._next_values(ro, flat(ro.obs), flat(ro.next_obs), z, values)
    torch.testing.assert_close(batch["old_mean"], mean, rtol=1e-5, atol=1e-6)
    torch.testing.assert_close(reused, plain, rtol=1e-5, atol=1e-6)


def test_lazy_gradient_penalty_runs_on_every_kth_minibatch_weighted_k_times():
    from anyskill_cli.llc.trainer import Trainer

    cfg = load_config(TrainLLCConfig, None, dict(SMALL, disc_grad_penalty_every=3))
    trainer = Trainer(cfg, FakeEnv(4), _table())
    batch = trainer._prepare(*trainer.rollout())
    idx = torch.arange(batch["obs_n"].shape[0])
    z = trainer.encode_sources(batch["src_clip"], batch["src_end"])
    gps = []
    for _ in range(6):
        _, terms = trainer._disc_terms(batch, idx, z)
        gps.append(float(terms["loss/grad_penalty"]))
    assert gps[0] > 0 and gps[3] > 0 and gps[1] == gps[2] == gps[4] == gps[5] == 0.0
    trainer._disc_steps, trainer.gen = 0, torch.Generator().manual_seed(7)
    with_k = float(trainer._disc_terms(batch, idx, z)[1]["loss/grad_penalty"])
    trainer.cfg = load_config(TrainLLCConfig, None, SMALL)
    trainer._disc_steps, trainer.gen = 0, torch.Generator().manual_seed(7)
    plain = float(trainer._disc_terms(batch, idx, z)[1]["loss/grad_penalty"])
    assert with_k == pytest.approx(3.0 * plain, rel=1e-5)  # logged as the penalty it adds, k times
    with pytest.raises(AnyskillError, match="disc_grad_penalty_every"):
        load_config(TrainLLCConfig, None, dict(SMALL, disc_grad_penalty_every=0))


def test_discriminator_negatives_take_latents_from_the_current_encoder():
    """Rollout and replay latents are re-encoded from their source windows: after the encoder moves,
    every agent negative's z is the moved encoder's encoding of a stored source, none a stale one."""
    from anyskill_cli.llc.trainer import Trainer

    cfg = load_config(TrainLLCConfig, None, SMALL)
    trainer = Trainer(cfg, FakeEnv(4), _table())
    trainer.update()  # fills the replay buffer
    batch = trainer._prepare(*trainer.rollout())
    with torch.no_grad():
        for p in trainer.encoder.parameters():
            p.add_(0.05 * torch.randn_like(p))
    idx = torch.arange(batch["obs_n"].shape[0])
    with torch.no_grad():
        z_idx = trainer.encode_sources(batch["src_clip"], batch["src_end"])  # as the PPO forward does
    _, z = trainer._agent_negatives(batch, idx, z_idx, 64)
    n = trainer.replay.size
    assert n > 0
    clips = torch.cat([batch["src_clip"], trainer.replay.src_clip[:n]])
    ends = torch.cat([batch["src_end"], trainer.replay.src_end[:n]])
    with torch.no_grad():
        bank = trainer.encode_sources(clips, ends)
    assert (z @ bank.T).max(1).values.min() > 1 - 1e-5  # the current encoding of a stored source
    assert (z @ batch["z"].T).max(1).values.mean() < 0.999  # not the rollout's (now stale) latent


def test_tracking_distance_is_zero_inside_the_latents_source_window_and_rewards_it():
    """A demo stretch from the 2-s window a latent was encoded from is at distance 0; the same
    stretch frozen (a held pose, velocities zero) or a stretch of another clip is not; with
    track_reward_weight > 0 the rollout logs the term."""
    from anyskill_cli.envs.observations import AMP_VELOCITIES
    from anyskill_cli.llc.trainer import Trainer

    cfg = load_config(TrainLLCConfig, None, dict(SMALL, track_reward_weight=1.0))
    table = _table()
    trainer = Trainer(cfg, FakeEnv(4), table)
    trainer.amp_norm.update(table.data)
    clips, ends = torch.tensor([0, 0, 0, 1]), torch.tensor([70, 70, 70, 39])
    inside = table.windows(torch.tensor([0]), torch.tensor([45]), 10)[0]  # ends 25 frames before 70
    held = inside[-1:].repeat(10, 1).clone()
    for sl in AMP_VELOCITIES:
        held[:, sl] = 0.0
    other = table.windows(torch.tensor([1]), torch.tensor([30]), 10)[0]
    d = trainer.tracking.distances(torch.stack([inside, held, other, other]), clips, ends)
    assert d[0] == pytest.approx(0.0, abs=1e-5) and d[3] == pytest.approx(0.0, abs=1e-5)
    assert d[1] > 0.3 and d[2] > 0.3
    row = trainer.update()
    assert 0.0 < row["reward/track"] <= 1.0 and row["reward/total"] > row["reward/disc"]


def test_timed_tracking_follows_the_clip_from_the_aligned_phase():
    """track_mode 'timed': a newly drawn latent's phase is the end of the source-window stretch
    nearest the agent's motion; the phase then advances a frame per step, so the stretch that
    matched at the draw no longer matches a step later (a held pose is penalised), while the
    next stretch of the clip does; rollouts and resumes carry the phase."""
    from anyskill_cli.llc.trainer import Trainer

    cfg = load_config(TrainLLCConfig, None, dict(SMALL, track_reward_weight=1.0, track_mode="timed",
                                                 latent_steps_min=50, latent_steps_max=51))  # one latent per episode
    table = _table()
    trainer = Trainer(cfg, FakeEnv(4), table)
    trainer.amp_norm.update(table.data)
    clips, ends = torch.tensor([0, 0]), torch.tensor([70, 70])
    agent = table.windows(torch.tensor([0, 0]), torch.tensor([45, 60]), 10)
    assert trainer.tracking.align_phase(agent, clips, ends).tolist() == [45, 60]
    now = trainer.tracking.distances(agent, clips, ends, torch.tensor([45, 60]))
    later = trainer.tracking.distances(agent, clips, ends, torch.tensor([46, 61]))
    moved = trainer.tracking.distances(table.windows(clips, torch.tensor([46, 61]), 10), clips, ends, torch.tensor([46, 61]))
    assert now.abs().max() < 1e-5 and moved.abs().max() < 1e-5 and later.min() > 0.05
    ro, _ = trainer.rollout()
    # Each step's phase is one frame on from the step before while the latent and episode last.
    same = ~ro.done[:-1]
    step = (ro.track_end[1:] - ro.track_end[:-1])[same]
    cap = (table.lengths[ro.src_clip[1:]] - 1)[same]
    assert same.any() and ((step == 1) | (ro.track_end[1:][same] == cap)).all()
    assert "track_end" in trainer.state_dict()["envs"]


def test_tracking_termination_ends_episodes_that_leave_the_clip_after_the_grace_steps():
    """track_terminate: the hand/foot error is 0 on the tracked clip frame; an env whose error is
    above the threshold once its latent is `track_terminate_grace` steps old ends the episode as a
    fall (no bootstrap) and starts a new one, logged apart from the env's own falls; a threshold
    no env reaches changes nothing."""
    from anyskill_cli.llc.trainer import Trainer

    table = _table()
    base = dict(SMALL, track_reward_weight=1.0, track_mode="timed", latent_steps_min=50, latent_steps_max=51)
    trainer = Trainer(load_config(TrainLLCConfig, None, dict(base, track_terminate=1e-6, track_terminate_grace=3)),
                      FakeEnv(4), table)
    trainer.src_clip[:] = torch.tensor([0, 0, 1, 1])
    trainer.track_end[:] = torch.tensor([5, 80, 0, 39])
    on_clip = table.data[table.starts[trainer.src_clip] + trainer.track_end]
    assert trainer.tracking.key_errors(on_clip, trainer.src_clip, trainer.track_end).abs().max() < 1e-6
    assert (trainer.tracking.key_errors(on_clip + 0.1, trainer.src_clip, trainer.track_end) > 0.1).all()
    ro, stats = trainer.rollout()
    assert ro.terminated.any() and stats["episode/off_track_per_1k_steps"] > 0
    assert (ro.done[ro.terminated]).all() and not (ro.timeout & ro.terminated).any()
    # A latent is at least 3 steps old when its episode ends this way: no episode shorter than that.
    assert stats["episode/length"] >= 3
    assert stats["episode/falls_per_1k_steps"] < stats["episode/off_track_per_1k_steps"]
    assert "latent_age" in trainer.state_dict()["envs"]

    never = Trainer(load_config(TrainLLCConfig, None, dict(base, track_terminate=1e6, track_terminate_grace=3)),
                    FakeEnv(4), table)
    ro, stats = never.rollout()
    assert stats["episode/off_track_per_1k_steps"] == 0 and stats["track/key_error_m"] > 0


def test_tracking_termination_needs_the_timed_phase():
    with pytest.raises(AnyskillError, match="track_terminate needs track_mode"):
        load_config(TrainLLCConfig, None, dict(SMALL, track_terminate=0.3))


def test_reference_starts_take_the_latent_of_the_motion_they_start_in():
    """With ref_start_latent, an env whose episode starts at clip c, time t holds E(c's window from t)."""
    from anyskill_cli.llc.trainer import Trainer

    class RefStartEnv(FakeEnv):
        def _reset(self, ids):
            super()._reset(ids)
            if not hasattr(self, "start_clip"):
                self.start_clip, self.start_time = np.full(self.num_envs, -1), np.zeros(self.num_envs)
            ids = np.asarray(ids)
            self.start_clip[ids] = np.where(ids % 2 == 0, ids % 2, -1)  # even envs: clip 0; odd: standing
            self.start_time[ids] = 0.5  # frame 15

    cfg = load_config(TrainLLCConfig, None, dict(SMALL, ref_start_latent=True, latent_steps_min=50, latent_steps_max=51))
    trainer = Trainer(cfg, RefStartEnv(4), _table())
    assert trainer.src_clip[[0, 2]].tolist() == [0, 0] and trainer.src_end[[0, 2]].tolist() == [15 + 59] * 2
    with torch.no_grad():
        want = trainer.encode_sources(trainer.src_clip[[0, 2]], trainer.src_end[[0, 2]])
    assert torch.allclose(trainer.z[[0, 2]], want)
    assert (trainer.latent_left[[1, 3]] == 0).all()  # standing starts draw a random latent at the first step
    # A reference start is on its latent's motion already: track_terminate's grace is behind it.
    assert (trainer.latent_age[[0, 2]] == cfg.track_terminate_grace).all()


def test_imitation_init_makes_the_actions_depend_on_the_latent(bundled_library):
    """actor_init 'imitate': fitted on states and windows drawn independently, the actor's action
    under a latent becomes that window's mean pose: across latents the actions differ far more
    than across states, and the fit's error falls."""
    from anyskill_cli.llc.setup import build_demo_table
    from anyskill_cli.llc.trainer import Trainer
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)

    class LibEnv(FakeEnv):
        motion_lib = lib

    cfg = load_config(TrainLLCConfig, None, dict(SMALL, actor_init="imitate", actor_hidden=[64], style_hidden=[32]))
    table = build_demo_table(lib, 1 / 30)
    trainer = Trainer(cfg, LibEnv(4), table)
    from anyskill_cli.envs import observations as O
    from anyskill_cli.envs.resets import reference_states

    qpos, qvel, _, _ = reference_states(lib, 6, np.random.default_rng(0))
    obs = torch.as_tensor(O.frames_from_body_state(O.body_state(qpos, qvel))[0], dtype=torch.float32)
    ends = torch.tensor([70, 90, 60, 75, 100, 70])
    with torch.no_grad():
        z = trainer.encode_sources(torch.arange(6), torch.minimum(ends, table.lengths[:6] - 1))
        before = trainer.actor(trainer.obs_norm(obs[:1]).expand(6, -1), z).std(0).mean()
    fit = imitate(trainer, 400, 3e-3)
    assert fit["imitate/mse_last"] < 0.5 * fit["imitate/mse_first"]
    with torch.no_grad():
        z = trainer.encode_sources(torch.arange(6), torch.minimum(ends, table.lengths[:6] - 1))
        across_latents = trainer.actor(trainer.obs_norm(obs[:1]).expand(6, -1), z).std(0).mean()
        across_states = trainer.actor(trainer.obs_norm(obs), z[:1].expand(6, -1)).std(0).mean()
    assert across_latents > 3 * across_states and across_latents > 3 * before


def test_actor_loss_stays_finite_for_huge_log_ratios():
    from anyskill_cli.rl.ppo import ppo_actor_loss

    logp, old = torch.tensor([200.0, 0.0]), torch.tensor([0.0, 0.0])
    loss, frac = ppo_actor_loss(logp, old, torch.tensor([-1.0, 1.0]), 0.2, mask=torch.tensor([False, True]))
    assert torch.isfinite(loss) and float(frac) == 0.0


def test_the_bench_counts_an_updates_flops_in_proportion_to_its_minibatches():
    """`bench llc` counts the floating-point work of an update's minibatches: twice the epochs,
    twice the operations (the rollout is outside the count); the matrix-product ceiling is a rate."""
    from anyskill_cli.bench.llc import matmul_rate, update_flops
    from anyskill_cli.llc.trainer import Trainer

    flops = [update_flops(Trainer(load_config(TrainLLCConfig, None, dict(SMALL, epochs=e)), FakeEnv(4), _table()))
             for e in (1, 2)]
    assert flops[0] > 0 and flops[1] / flops[0] == pytest.approx(2.0, rel=0.05)
    assert matmul_rate(0.05) > 0


def test_gradient_penalty_on_k_rows_is_the_mean_over_the_first_k_demo_windows(monkeypatch):
    from anyskill_cli.llc import losses
    from anyskill_cli.llc.trainer import Trainer

    cfg = load_config(TrainLLCConfig, None, SMALL)
    trainer = Trainer(cfg, FakeEnv(4), _table())
    batch = trainer._prepare(*trainer.rollout())
    idx = torch.arange(batch["obs_n"].shape[0])
    z = trainer.encode_sources(batch["src_clip"], batch["src_end"])
    per_row = []
    plain_gp = losses.gradient_penalty

    def recording(logits, inputs):  # the plain penalty, with each window's squared gradient norm kept
        (g,) = torch.autograd.grad(logits.sum(), inputs, retain_graph=True)
        per_row.append(g.flatten(1).pow(2).sum(-1))
        return plain_gp(logits, inputs)

    monkeypatch.setattr(losses, "gradient_penalty", recording)
    values = {}
    for rows in (0, 3, cfg.disc_minibatch + 5):  # more rows than the minibatch has: all of them
        trainer.cfg = dataclasses.replace(cfg, disc_grad_penalty_rows=rows)
        trainer._disc_steps, trainer.gen = 0, torch.Generator().manual_seed(7)
        values[rows] = float(trainer._disc_terms(batch, idx, z)[1]["loss/grad_penalty"])
    everyone, three, full = per_row
    assert everyone.shape == (cfg.disc_minibatch,) and three.shape == (3,)
    torch.testing.assert_close(three, everyone[:3], rtol=1e-5, atol=1e-7)  # the same windows, the same values
    assert values[3] == pytest.approx(float(everyone[:3].mean()), rel=1e-5)
    assert values[0] == values[cfg.disc_minibatch + 5] == pytest.approx(float(everyone.mean()), rel=1e-5)
    with pytest.raises(AnyskillError, match="disc_grad_penalty_rows"):
        load_config(TrainLLCConfig, None, dict(SMALL, disc_grad_penalty_rows=-1))

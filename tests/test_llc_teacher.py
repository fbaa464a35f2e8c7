"""The DAgger fit that hands the balance teacher (actor_init 'teacher') to the actor; the teacher's
law and its checks are in test_llc_balance.py."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from anyskill_cli.humanoid import spec
from anyskill_cli.llc import balance, teacher
from anyskill_cli.llc.fit import fit_actor
from conftest import BUNDLED


TOY = dict(num_envs=4, horizon=8, enc_hidden=[32], style_hidden=[16], style_dim=8, actor_hidden=[64], critic_hidden=[16],
           disc_hidden=[16], latent_dim=16, actor_init="teacher", log_std=-4.4)


def test_dagger_fit_hands_the_teacher_to_the_actor(tmp_path):
    """Two rounds on the first six bundled clips at toy size: the fit's error falls below what the
    actor started with, and the actor's actions then follow its latent. (On all ten, 8 envs seldom
    draw the two clips compared: a toy fit of 640 samples then barely tells them apart.)"""
    from anyskill_cli.config import load_config
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.llc.config import TrainLLCConfig
    from anyskill_cli.llc.setup import build_demo_table
    from anyskill_cli.llc.trainer import Trainer
    from anyskill_cli.motion.library import MotionLibrary

    from anyskill_cli.stages.retarget import RetargetConfig, run

    six = [str(BUNDLED / f"{c}.bvh") for c in ("idle", "jump", "raise_arms", "squat", "walk", "wave")]
    run(RetargetConfig(inputs=six, out=str(tmp_path / "six"), jobs=1), progress=False)
    lib = MotionLibrary.load(tmp_path / "six")
    cfg = load_config(TrainLLCConfig, None, TOY)
    env_cfg = dict(num_threads=1, init_fall_prob=0.0)
    train_env = make_mujoco_env(EnvConfig(num_envs=4, **env_cfg), lib)
    fit_env = make_mujoco_env(EnvConfig(num_envs=8, terminate=False, init_ref_prob=0.0, recovery_episode_prob=0.0, **env_cfg), lib)
    clips = torch.tensor([list(lib.names).index(c) for c in ("raise_arms", "squat")])
    try:
        trainer = Trainer(cfg, train_env, build_demo_table(lib, 1 / 30))
        ends = torch.minimum(torch.tensor([80, 70]), trainer.table.lengths[clips] - 1)
        obs = torch.as_tensor(fit_env.observe()["obs"][:1])
        with torch.no_grad():
            a = trainer.actor(trainer.obs_norm(obs).expand(2, -1), trainer.encode_sources(clips, ends))
        before = (a[0] - a[1]).abs().max()
        rounds = []
        fit = teacher.distil(trainer, fit_env, rounds=2, steps=40, fit_steps=150, lr=3e-3, gains=balance.BalanceGains(), batch=64,
                             progress=lambda r, falls, mse, n: rounds.append((r, n)))
    finally:
        train_env.close()
        fit_env.close()
    assert rounds == [(0, 320), (1, 640)]  # data aggregates over rounds
    assert fit["teacher/round1_mse"] < 0.01
    assert set(fit) <= set(trainer._pending_metrics)  # logged with the first update
    obs = torch.as_tensor(fit_env.observe()["obs"][:1])
    with torch.no_grad():
        a = trainer.actor(trainer.obs_norm(obs).expand(2, -1), trainer.encode_sources(clips, ends))
    after = (a[0] - a[1]).abs().max()
    assert after > 0.1 and after > 3 * before, (before, after)  # arms up vs knees bent from the same state


def test_going_on_along_a_clip_takes_the_window_that_starts_at_the_teachers_frame():
    """teacher_continue_prob: an env that goes on keeps its clip and frame, and its latent's window
    is the one starting at that frame (past the clip's end: its last frame held); a held last frame
    cannot go on."""
    from types import SimpleNamespace

    table = SimpleNamespace(lengths=torch.tensor([100, 50]))
    src = teacher.Sources(table, None, 3, 1 / 30, torch.Generator(), np.random.default_rng(0), hold=(30, 60))
    src.clip[:] = torch.tensor([0, 1, 1])
    src.frame[:] = [10, 20, 49]
    src.end[:] = torch.tensor([5, 6, 7])
    ids = np.array([0, 1])
    src.go_on(ids)
    assert src.end.tolist() == [69, 79, 7] and src.frame.tolist() == [10, 20, 49]
    assert src.clip.tolist() == [0, 1, 1] and all(30 <= h < 60 for h in src.left[ids])
    assert src.can_go_on(np.arange(3)).tolist() == [True, True, False]


def test_pingpong_holds_play_their_window_back_and_forth():
    """teacher_pingpong_prob: such a hold keeps its latent's window and plays it forward to its last
    frame (or the clip's, where the window runs past it) and back to its first, one frame per step;
    the frames it looks ahead are the ones it then steps to; once it has turned, the window its
    recent frames perform is its own; and with the share at 0 nothing changes, random draws included."""
    from types import SimpleNamespace

    from anyskill_cli.envs.interface import ENC_FRAMES

    table = SimpleNamespace(lengths=torch.tensor([100, 50]))
    src = teacher.Sources(table, None, 2, 1 / 30, torch.Generator(), np.random.default_rng(0), hold=(5, 6),
                          pingpong=(1.0, 200, 201))
    src.clip[:] = torch.tensor([0, 1])
    src.frame[:] = [20, 30]
    src.go_on(np.arange(2))  # windows [20, 79] and [30, 89], the second past its clip's last frame 49
    assert src.bounce.tolist() == [True, True] and src.left.tolist() == [200, 200]
    assert src.lo.tolist() == [20, 30] and src.hi.tolist() == [20 + ENC_FRAMES - 1, 49]
    seen = []
    for _ in range(150):
        ahead = src.frames_ahead(np.arange(2), np.arange(1, 4)[None, :])
        src.advance()
        seen.append(src.frame.copy())
        assert (ahead[:, 0] == src.frame).all()
    seen = np.array(seen)
    assert (np.abs(np.diff(seen, axis=0)) == 1).all()  # one frame a step, never a jump
    assert seen[:, 0].min() == 20 and seen[:, 0].max() == 79 and seen[:, 1].min() == 30 and seen[:, 1].max() == 49
    assert seen[59 - 1, 0] == 79 and seen[59, 0] == 78  # turned back at the window's last frame
    assert src.reflected.all() and src.followed_ends().tolist() == [79, 49]
    assert src.left.tolist() == [50, 50]

    off = teacher.Sources(table, None, 4, 1 / 30, torch.Generator(), rng := np.random.default_rng(3), hold=(5, 30),
                          pingpong=(0.0, 60, 300))
    off.go_on(np.arange(4))
    direct = np.random.default_rng(3)
    assert off.left.tolist() == direct.integers(5, 30, 4).tolist() and rng.random() == direct.random()
    assert not off.bounce.any() and off.followed_ends().tolist() == off.frame.tolist()


def test_followed_windows_pair_each_rollout_window_with_the_clip_window_it_followed():
    """teacher_align_coef: only envs that followed one clip for a full window (plus the settling
    steps) make pairs; a pair's rollout window is that env's last 60 recorded frames, oldest first,
    and its clip window ends at the teacher's frame of the newest one."""
    from anyskill_cli.envs.interface import ENC_FRAMES

    steps, n, a = ENC_FRAMES + 10, 3, 2
    frames = torch.arange(steps * n * a, dtype=torch.float32).view(steps, n, a)
    runs = np.tile(np.arange(steps)[:, None], (1, n))
    runs[:, 1] = 0  # env 1 drew a new window at every step: never a pair
    runs[:, 2] -= 3  # env 2 started 3 steps later
    clips = torch.tensor([4, 5, 6]).repeat(steps)
    ends = np.tile(np.arange(steps)[:, None] + 100, (1, n))
    fw = teacher.FollowedWindows.gather(frames, runs, clips, ends)
    first = ENC_FRAMES + teacher.ALIGN_SETTLE
    assert len(fw) == (steps - first) + (steps - first - 3)
    assert set(fw.clips.tolist()) == {4, 6}
    k = int(torch.nonzero((fw.clips == 6) & (fw.ends == 100 + steps - 1))[0])
    w = fw.rollout_windows(torch.tensor([k]))[0]
    assert torch.equal(w, frames[steps - ENC_FRAMES:, 2])
    # A strided encoder's frames only: every 3rd, back from the newest.
    assert torch.equal(fw.rollout_windows(torch.tensor([k]), stride=3)[0], w[2::3])


def test_the_alignment_term_pulls_rollout_encodings_onto_the_clip_windows_they_followed(bundled_library):
    """fit_actor with FollowedWindows: rollout windows that are the clip's frames seen through a
    shift (the simulator's motion is not the clip's, frame for frame) end up encoded close to the
    clip windows they pair with, and closer than a fit without the term leaves them."""
    from anyskill_cli.config import load_config
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.interface import ENC_FRAMES
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.llc import losses as L
    from anyskill_cli.llc.config import TrainLLCConfig
    from anyskill_cli.llc.setup import build_demo_table
    from anyskill_cli.llc.trainer import Trainer
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    env = make_mujoco_env(EnvConfig(num_envs=4, num_threads=1, init_fall_prob=0.0), lib)
    try:
        table = build_demo_table(lib, 1 / 30)
        k = list(lib.names).index("wave")
        n = int(table.lengths[k])
        gaps = {}
        for coef in (0.0, 1.0):
            trainer = Trainer(load_config(TrainLLCConfig, None, TOY), env, table)
            trainer.amp_norm.update(table.data)
            frames = trainer.amp_norm(table.data[table.starts[k]:table.starts[k] + n]) * 0.7 + 0.3
            fw = teacher.FollowedWindows.gather(frames[:, None], np.arange(n)[:, None], torch.full((n,), k),
                                                np.arange(n)[:, None])
            assert len(fw) == n - ENC_FRAMES - teacher.ALIGN_SETTLE
            ids = torch.arange(len(fw))
            obs = torch.zeros(n, trainer.obs_norm.mean.shape[0])
            opt = torch.optim.Adam([*trainer.actor.parameters(), *trainer.encoder.parameters()], lr=3e-3)
            mse, align = fit_actor(trainer, opt, obs, torch.full((n,), k), torch.arange(n), torch.zeros(n, spec.NUM_DOFS), 150, 32,
                                   followed=fw, align_coef=coef)
            assert len(mse) == 150 and len(align) == (150 if coef else 0)
            with torch.no_grad():
                gaps[coef] = float(L.alignment_loss(trainer.encoder(fw.rollout_windows(ids)),
                                                    trainer.encode_sources(fw.clips, fw.ends)))
    finally:
        env.close()
    assert gaps[1.0] < 0.01 and gaps[1.0] < gaps[0.0] / 10, gaps


def test_sources_draw_and_go_on_only_inside_the_window_set():
    """With a window set, every drawn window starts at one of its grid points or up to stride - 1
    frames after, in a clip that has one; going on needs the window starting at the frame reached."""
    from types import SimpleNamespace

    table = SimpleNamespace(lengths=torch.tensor([100, 50, 130]), weights=torch.tensor([0.2, 0.3, 0.5]))
    w = balance.Windows(10, [np.array([False, True, False, False, False]), np.array([False]),
                             np.array([True, False, False, False, False, False, True, True])])
    src = teacher.Sources(table, None, 400, 1 / 30, torch.Generator().manual_seed(0), np.random.default_rng(0), windows=w)
    src.draw(np.arange(400))
    clips, firsts = src.clip.numpy(), src.frame
    assert set(clips.tolist()) == {0, 2}  # clip 1 has no window in the set
    assert ((clips == 0) <= ((firsts >= 10) & (firsts < 20))).all()
    assert ((clips == 2) <= ((firsts < 10) | ((firsts >= 60) & (firsts <= 70)))).all()  # the last: at most 130 - 60
    np.testing.assert_array_equal(src.end.numpy(), firsts + 59)
    assert w.allows(np.array([0, 0, 2, 2, 1]), np.array([15, 25, 65, 45, 0])).tolist() == [True, False, True, False, False]
    src.clip[:3] = torch.tensor([2, 2, 0])
    src.frame[:3] = [72, 40, 10]
    assert src.can_go_on(np.arange(3)).tolist() == [True, False, True]
    with pytest.raises(ValueError):
        balance.Windows(10, [np.array([False]), np.array([False, False])])


def _toy_trainer(lib):
    from anyskill_cli.config import load_config
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.llc.config import TrainLLCConfig
    from anyskill_cli.llc.setup import build_demo_table
    from anyskill_cli.llc.trainer import Trainer

    cfg = load_config(TrainLLCConfig, None, dict(TOY, threads=1))
    env = make_mujoco_env(EnvConfig(num_envs=4, num_threads=1, init_fall_prob=0.0), lib)
    return Trainer(cfg, env, build_demo_table(lib, 1 / 30)), env


def weights(trainer) -> dict[str, torch.Tensor]:
    return {f"{name}.{k}": v.clone() for name, m in (("actor", trainer.actor), ("encoder", trainer.encoder))
            for k, v in m.state_dict().items()}


def test_the_kept_round_falls_least_among_the_rounds_that_move_enough():
    """keep_round: fewest falls (a tie: the later round); with keep_motion, only among rounds whose
    motion reaches that share of the largest; NaN motions count as enough."""
    nan = float("nan")
    rounds = [(0, 0.05, nan), (3, 0.40, nan), (2, 0.30, nan), (2, 0.10, nan)]
    assert teacher.keep_round(rounds, 0.0) == 0  # falls alone: the still actor that never fell
    assert teacher.keep_round(rounds, 0.5) == 2  # 0.30 >= 0.2 and fewer falls than round 1
    assert teacher.keep_round(rounds, 0.9) == 1  # only the most-moving round
    assert teacher.keep_round([(1, nan, nan), (1, nan, nan)], 0.5) == 1
    assert teacher.keep_round([(0, nan, nan), (2, 0.3, nan)], 0.5) == 0


def test_the_kept_round_is_one_whose_latents_the_encoder_tells_apart():
    """keep_retrieval: only the rounds whose retrieval reaches that share of the best compete, and
    keep_motion then compares motions among those. These are the validations of a stride-3 fit of
    the shipped recipe (session 39's seed 5, rounds 1-5: held + tracked falls, motion, retrieval),
    which kept round 2 (index 1, retrieval 0.79) on falls alone."""
    rounds = [(4, 0.637, 0.537), (1, 0.770, 0.787), (5, 0.569, 0.950), (3, 0.651, 0.950), (3, 0.631, 0.940)]
    assert teacher.keep_round(rounds, 0.0) == 1
    assert teacher.keep_round(rounds, 0.0, 0.9) == 4  # indices 2-4 reach 0.855; 3 and 4 tie on falls: the later
    assert teacher.keep_round(rounds, 0.0, 0.8) == 1  # 0.787 >= 0.76
    # keep_motion among the rounds retrieval left (the largest motion there is 0.651, not 0.770)
    assert teacher.keep_round(rounds, 0.99, 0.9) == 3
    assert teacher.keep_round(rounds, 0.0, 1.0) == 3  # only the best retrieval (0.950): indices 2 and 3, 3 fell less
    nan = float("nan")
    assert teacher.keep_round([(0, 0.5, nan), (2, 0.5, 0.9)], 0.0, 0.9) == 0  # NaN: too short to tell, counts as enough
    assert teacher.keep_round([(0, 0.5, nan), (2, 0.5, nan)], 0.0, 0.9) == 0


def test_keeping_the_best_round_restores_the_actor_and_encoder_of_the_round_that_fell_least(bundled_library):
    """teacher_keep_best: with a validation that reports 5, 1 and 3 falls after rounds 0-2, the fit
    ends with round 1's actor and encoder; with a tie, the later round's."""
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    for falls, kept in (([5, 1, 3], 1), ([2, 0, 0], 2)):
        trainer, env = _toy_trainer(lib)
        fit_env = make_mujoco_env(EnvConfig(num_envs=4, num_threads=1, terminate=False, init_ref_prob=0.0,
                                            recovery_episode_prob=0.0, init_fall_prob=0.0), lib)
        seen = []

        def validate(r):
            seen.append(weights(trainer))
            assert r == len(seen) - 1
            return {"held": falls[r] // 2, "tracked": falls[r] - falls[r] // 2}

        try:
            fit = teacher.distil(trainer, fit_env, rounds=3, steps=10, fit_steps=20, lr=3e-3, gains=balance.BalanceGains(),
                                 batch=16, validate=validate)
        finally:
            env.close()
            fit_env.close()
        assert fit["teacher/kept_round"] == kept and fit["teacher/round1_val_held_falls"] == falls[1] // 2
        now = weights(trainer)
        assert all(torch.equal(now[k], seen[kept][k]) for k in now)
        assert not all(torch.equal(seen[0][k], seen[2][k]) for k in now)  # the rounds' fits differ


def _applied_and_labelled(lib, rounds: int = 2, steps: int = 10, **kw) -> tuple[np.ndarray, np.ndarray]:
    """distil rounds of `steps` steps on 8 envs (the balance teacher; keywords to distil): the
    actions applied and the labels, each (rounds, steps, 8, 28)."""
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env

    trainer, env = _toy_trainer(lib)
    fit_env = make_mujoco_env(EnvConfig(num_envs=8, num_threads=1, terminate=False, init_ref_prob=0.0,
                                        recovery_episode_prob=0.0, init_fall_prob=0.0), lib)
    applied, labels = [], []
    step = fit_env.step
    fit_env.step = lambda a: (applied.append(np.array(a, dtype=np.float32)), step(a))[1]
    teacher.fit_actor = lambda tr, opt, obs, clip, end, target, *a, **k: (labels.append(target.numpy()),
                                                                           fit_actor(tr, opt, obs, clip, end, target, *a, **k))[1]
    try:
        teacher.distil(trainer, fit_env, rounds=rounds, steps=steps, fit_steps=5, lr=3e-3, gains=balance.BalanceGains(),
                       batch=16, **kw)
    finally:
        teacher.fit_actor = fit_actor
        env.close()
        fit_env.close()
    shape = (rounds, steps, 8, spec.NUM_DOFS)
    return np.concatenate(applied).reshape(shape), labels[-1].reshape(shape)


def test_after_a_turn_the_alignment_pairs_the_rollout_with_the_window_played_back_and_forth(bundled_library):
    """teacher_pingpong_prob with teacher_align_coef: once a back-and-forth hold has turned, each of
    its rollout windows pairs with the window being played (one clip window, step after step);
    going on along the clip instead, with the window that ends one frame later at each step."""
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    n, steps = 8, 90

    def pair_steps(pingpong: tuple) -> np.ndarray:
        """Per env and pair after the first, the change in the paired clip window's last frame."""
        trainer, env = _toy_trainer(lib)
        fit_env = make_mujoco_env(EnvConfig(num_envs=n, num_threads=1, terminate=False, init_ref_prob=0.0,
                                            recovery_episode_prob=0.0, init_fall_prob=0.0), lib)
        seen = []
        teacher.fit_actor = lambda *a, followed=None, **k: (seen.append(followed), fit_actor(*a, followed=followed, **k))[1]
        try:
            teacher.distil(trainer, fit_env, rounds=1, steps=steps, fit_steps=1, lr=1e-3, gains=balance.BalanceGains(),
                           batch=16, hold=(300, 301), align_coef=1.0, pingpong=pingpong)
        finally:
            teacher.fit_actor = fit_actor
            env.close()
            fit_env.close()
        fw = seen[0]
        env_of, ends = (fw.rows % n).numpy(), fw.ends.numpy()
        return np.concatenate([np.diff(ends[env_of == e]) for e in range(n)])

    bounced, along = pair_steps((1.0, 300, 301)), pair_steps((0.0, 60, 300))
    assert len(bounced) > 100 and len(along) > 100
    assert (bounced == 0).mean() > 0.9, np.unique(bounced, return_counts=True)
    assert ((along == 1) | (along == 0)).all() and (along == 1).mean() > 0.5  # 0: a clip's last frame held


def test_the_mixture_lets_the_teacher_act_in_later_rounds_with_probability_mix_to_the_round(bundled_library):
    """teacher_mix: in round 1 an env takes the teacher's labelled action with probability mix; with
    mix near 1 every action applied is the label, with 0 none is (the actor acts), and with 0.5
    about half are."""
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    share = {}
    for mix in (0.0, 0.5, 0.9999):
        applied, labels = _applied_and_labelled(lib, mix=mix)
        share[mix] = float((np.abs(applied[1] - labels[1]).max(-1) < 1e-5).mean())  # round 1, per env and step
    assert share[0.9999] == 1.0 and share[0.0] == 0.0, share
    assert 0.3 < share[0.5] < 0.7, share


def test_blocks_hand_control_between_actor_and_teacher_in_stretches_of_about_their_lengths(bundled_library):
    """teacher_blocks [A, T]: in round 1 each env is driven by the actor for about A steps, then by
    the teacher (its labelled action applied) for about T, in turn: about T / (A + T) of the steps,
    in stretches of about T steps (DAgger's per-step mixture at that share would switch every
    step or two)."""
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    applied, labels = _applied_and_labelled(lib, rounds=2, steps=60, blocks=(4, 8))
    took = np.abs(applied[1] - labels[1]).max(-1) < 1e-5  # (steps, envs)
    assert not took[0].any()  # each round starts with the actor
    assert 0.5 < took.mean() < 0.8, took.mean()
    runs = [len(r) for e in range(took.shape[1]) for r in "".join("t" if x else "a" for x in took[:, e]).split("a") if r]
    assert 5.0 < np.mean(runs) < 11.0 and max(runs) <= 12, runs


def test_dart_noise_perturbs_the_executed_teacher_actions_and_leaves_the_labels_clean(bundled_library):
    """teacher_noise: where the teacher drives (round 0) the action applied is its label plus noise
    of the given std, correlated over teacher_noise_steps (AR(1): exp(-1/10) = 0.90 from one step to
    the next) or independent (0); without it the applied action is the label."""
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    applied, labels = _applied_and_labelled(lib, rounds=1, steps=40)
    assert np.abs(applied - labels).max() < 1e-5
    for steps, lag1 in ((10.0, np.exp(-0.1)), (0.0, 0.0)):
        applied, labels = _applied_and_labelled(lib, rounds=1, steps=40, noise=(0.05, steps))
        wobble = (applied - labels)[0]  # (steps, envs, 28)
        assert abs(wobble.std() / 0.05 - 1.0) < 0.15, wobble.std()
        corr = float((wobble[1:] * wobble[:-1]).mean() / (wobble ** 2).mean())
        assert abs(corr - lag1) < 0.08, (steps, corr)


def test_the_fit_validation_counts_the_falls_of_held_and_tracked_rollouts(bundled_library, monkeypatch):
    """The validation behind teacher_keep_best, on an actor that holds one pose whatever its latent:
    the rest pose stands in every rollout and hardly moves; every joint at its lower limit crumples
    in every one (no motion). Its held latent retrieval is chance: a body that ignores its latent
    makes one window whatever the clip, nearest to one clip's windows."""
    from anyskill_cli.humanoid import spec
    from anyskill_cli.motion.library import MotionLibrary
    from anyskill_cli.stages import train_llc

    monkeypatch.setattr(train_llc, "VALIDATE_STEPS", 90)
    lib = MotionLibrary.load(bundled_library)
    trainer, env = _toy_trainer(lib)
    try:
        validate = train_llc._fit_validator(trainer.cfg, trainer, lib)
        out = {}
        for r, (name, pose) in enumerate((("rest", np.zeros(spec.NUM_DOFS)), ("limits", spec.DOF_LOWER))):
            with torch.no_grad():
                trainer.actor.net[-1].weight.zero_()
                trainer.actor.net[-1].bias.copy_(torch.as_tensor(spec.pose_action(pose), dtype=torch.float32))
            out[name] = validate(r)
    finally:
        env.close()
    n = lib.num_clips * train_llc.VALIDATE_ENVS_PER_CLIP
    falls = {name: {k: v for k, v in o.items() if k not in teacher.VALIDATION_SCORES} for name, o in out.items()}
    assert falls["rest"] == {"held": 0, "tracked": 0} and falls["limits"] == {"held": n, "tracked": n}, out
    for kind in ("held", "tracked"):  # 90 steps: 3 s up when none fell; a crumpling body is down well before
        assert out["rest"][f"{kind}_up_s"] == pytest.approx(3.0) and out["limits"][f"{kind}_up_s"] < 2.0, out
    assert out["rest"]["motion"] < 0.05 and out["limits"]["motion"] == 0.0, out  # a held pose, a fall: no motion
    assert out["rest"]["retrieval"] == pytest.approx(1 / lib.num_clips), out


@pytest.mark.parametrize("restart", [False, True])
def test_restarting_on_a_draw_puts_the_body_at_the_new_windows_reference_state(bundled_library, restart):
    """teacher_redraw: with holds of one step and no going on, every env draws a new window after
    every step; 'restart' sets each of them to that window's reference state, 'jump' only the fallen."""
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    trainer, env = _toy_trainer(lib)
    fit_env = make_mujoco_env(EnvConfig(num_envs=6, num_threads=1, terminate=False, init_ref_prob=0.0,
                                        recovery_episode_prob=0.0, init_fall_prob=0.0), lib)
    restarted = []
    set_states = fit_env.set_states
    fit_env.set_states = lambda ids, *a: (restarted.append(np.asarray(ids).copy()), set_states(ids, *a))[1]
    try:
        teacher.distil(trainer, fit_env, rounds=1, steps=5, fit_steps=1, lr=1e-3, gains=balance.BalanceGains(),
                       batch=16, hold=(1, 2), redraw="restart" if restart else "jump")
    finally:
        env.close()
        fit_env.close()
    assert len(restarted[0]) == 6  # the round's start
    later = restarted[1:]
    if restart:
        assert len(later) == 5 and all(len(ids) == 6 for ids in later)
    else:
        assert sum(len(ids) for ids in later) < 6  # falls only: the bundled clips stand for 5 steps


def test_a_fit_resumed_from_a_rounds_state_goes_on_as_the_unbroken_fit(bundled_library, tmp_path):
    """distil's `save` gets a state after each round; a fresh trainer resumed from round 1's state
    (written to disk and read with weights_only) fits rounds 2 and 3 to the weights of the unbroken
    fit, bit for bit, keeps the same round and has its metrics; resumed from the last state it only chooses."""
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    falls = [4, 1, 3]

    def fit(resume=None):
        trainer, env = _toy_trainer(lib)
        fit_env = make_mujoco_env(EnvConfig(num_envs=4, num_threads=1, terminate=False, init_ref_prob=0.0,
                                            recovery_episode_prob=0.0, init_fall_prob=0.0), lib)
        states, rounds = [], []
        try:
            out = teacher.distil(trainer, fit_env, rounds=3, steps=10, fit_steps=20, lr=3e-3, gains=balance.BalanceGains(),
                                 batch=16, validate=lambda r: {"held": falls[r], "tracked": 0}, resume=resume,
                                 save=states.append, progress=lambda r, f, m, n: rounds.append((r, n)))
        finally:
            env.close()
            fit_env.close()
        return weights(trainer), out, states, rounds

    whole, metrics, states, rounds = fit()
    assert [s["rounds_done"] for s in states] == [1, 2, 3] and rounds == [(0, 40), (1, 80), (2, 120)]
    path = tmp_path / "fit.pt"
    torch.save(states[0], path)
    again, resumed, _, rounds = fit(torch.load(path, weights_only=True))
    assert rounds == [(1, 80), (2, 120)]  # the labels of round 0 came back with the state
    assert resumed["teacher/kept_round"] == metrics["teacher/kept_round"] == 1
    assert resumed.keys() == metrics.keys()
    for k in whole:
        assert torch.equal(again[k], whole[k]), k
    chosen, _, saved, rounds = fit(states[-1])
    assert rounds == [] and saved == [] and all(torch.equal(chosen[k], whole[k]) for k in whole)

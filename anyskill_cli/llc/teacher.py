"""The low-level controller's first fit (`actor_init = "teacher"`): DAgger on a teacher.

The teacher is the balance law of llc/balance.py (a clip's PD targets plus ankle and height
feedback), or for the clips it cannot perform the sampling teacher of llc/mpc.py.

The controller is fitted to the teacher by DAgger: round 0 rolls the teacher out and
records (observation, source window, teacher action); later rounds roll the controller itself
out under the latents of its windows and label the states it visits with the teacher's action
there, so that it learns to recover from its own mistakes; each round refits actor and encoder
on everything gathered so far. Each env follows a 2-s source window of a clip from the window's
first frame to the clip's end, holding its last frame, and after U[lo, hi) steps
(`teacher_hold_steps`; llc_cpu.toml: 5-30) either goes on along the same clip under the latent of
the window that starts at its current frame (`teacher_continue_prob`), which is how a high-level
policy drives the controller, or draws a new window of any clip without a reset. A latent then
stands for its own window's motion, seen from its first frame on; with holds of 1-10 s most of its
labels came from the rest of the clip and its held last frame, the controller has no phase to tell
them apart, and 4-5 of 8 squat windows' latents tipped the character over when held from standing
(docs/results/2026-12-18, session 14). With short holds and going on, a squat driven along its clip
at 6 Hz stays up for 10 s in 4-6 of 8 rollouts, against none with 1-2-s holds (session 15).
`FollowedWindows` (`teacher_align_coef`) gives the encoder its own lesson: the action loss alone
left the encoding of a rollout that performs a clip nearly orthogonal to that of the clip window
it performed (latent retrieval 0.35-0.58), so the fit also pulls the one toward the other
(0.85-0.91 held, session 16).
Clips the balance law cannot perform (a walk, a jump) can be given to a sampling teacher
instead (`teacher_sampling`, llc/mpc.py; `balance.unbalanced_clips` finds them); it walks the bundled walk,
but controllers fitted to it do not yet (docs/results/2026-12-22); scored by the pose, it stays up on
CMU gestures the balance teacher falls on, and controllers fitted to it still fall on them
(docs/results/2026-12-23, session 25): they act like the clip's targets replayed, its corrections
averaging out. With the balance law run in every plan (`teacher_sampling_centre =
"balance"`) a label is that law's action plus the best plan's offset; fitted so, on 02_10 the actor
stayed up for 3 s from 6 of 8 reference starts, against 3 of 8 fitted to this teacher alone and 0
of 8 to the sampling teacher alone (session 26).
On a library where most clips move the feet (the bundled clips plus 24 CMU trials), most of the
fit's rollouts fall and its actor falls on nearly every clip; `balance.balanced_windows`
(`teacher_windows = "balanced"`) finds the 2-s windows the teacher performs from their reference
states, and the fit then draws and goes on along those alone. There, 98% of the teacher's falls came
within a median 13 steps of a switch to a new window of another clip where the body stood (37% of
646 switches fell, against 11% on the four standing clips); `teacher_redraw = "restart"` starts a
newly drawn window at its reference state instead (0.7 falls per 1,000 steps, against 12.7).
Switching to the closest in joint angles of 8 or 64 drawn windows still fell 11.4 and 9.1 times.
Neither lets the fit go past what the teacher can do: following the CMU clips for 3 s it falls
from most starts (`balance.clip_falls`, which train-llc reports before a fit: 26 of those 30 clips), and
the actor falls where its teacher does (docs/results/2026-12-23).
PPO can then refine the result with the adversarial (and tracking) reward; at CPU scale 150-400
updates did not improve it, and the shipped controller is the fit alone.
"""

from __future__ import annotations

import copy
import json
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np
import torch

from anyskill_cli.envs.interface import ENC_FRAMES
from anyskill_cli.envs.observations import BodyState, policy_obs, qpos_qvel_from_state
from anyskill_cli.geometry.rotations import quat_to_matrix
from anyskill_cli.llc.balance import BalanceGains, Windows, teacher_targets
from anyskill_cli.llc.fit import fit_actor, fit_optimizer
from anyskill_cli.llc.networks import window_offsets


class Sources:
    """Per env: the source window (clip, end frame) whose latent it runs, and the clip frame the
    teacher follows (the window's first frame when drawn, one frame per control step)."""

    def __init__(self, table: Any, lib: Any, n: int, dt: float, gen: torch.Generator, rng: np.random.Generator,
                 hold: tuple[int, int] = (30, 60), windows: Windows | None = None,
                 pingpong: tuple[float, int, int] = (0.0, 60, 300)):
        self.table, self.lib, self.dt, self.gen, self.rng, self.hold = table, lib, dt, gen, rng, hold
        self.windows = windows  # None: any window of any clip
        self.pingpong = pingpong  # (share of holds, [lo, hi) steps) played back and forth inside their window
        self.clip = torch.zeros(n, dtype=torch.long)
        self.end = torch.zeros(n, dtype=torch.long)
        self.frame = np.zeros(n, dtype=np.int64)
        self.left = np.zeros(n, dtype=np.int64)
        self.bounce = np.zeros(n, dtype=bool)  # this hold plays its window back and forth
        self.step = np.ones(n, dtype=np.int64)  # +1 forward along the clip, -1 back (bouncing holds)
        self.lo = np.zeros(n, dtype=np.int64)  # a bouncing hold's window: its first and last frame in the clip
        self.hi = np.zeros(n, dtype=np.int64)
        self.reflected = np.zeros(n, dtype=bool)  # a bouncing hold has turned back at least once

    def _new_holds(self, ids: np.ndarray) -> None:
        """Hold lengths for envs `ids` starting a window at their teacher frame; with `pingpong`, a
        share of them play the window back and forth for a long hold instead of on along the clip
        (a held latent then stands for its own window's motion, over and over)."""
        self.left[ids] = self.rng.integers(self.hold[0], self.hold[1], len(ids))
        self.bounce[ids], self.step[ids], self.reflected[ids] = False, 1, False
        share, lo, hi = self.pingpong
        if share <= 0 or len(ids) == 0:
            return
        b = ids[self.rng.random(len(ids)) < share]
        last = (self.table.lengths[self.clip[torch.from_numpy(b)]] - 1).numpy()
        self.lo[b] = self.frame[b]
        self.hi[b] = np.minimum(self.end.numpy()[b], last)
        b = b[self.hi[b] > self.lo[b]]  # a window of one frame has nothing to play
        self.bounce[b] = True
        self.left[b] = self.rng.integers(lo, hi, len(b))

    def frames_ahead(self, ids: Any, k: Any) -> np.ndarray:
        """The teacher frames k steps after the current ones of envs `ids` (k broadcasts against
        them): on along the clip, or for a bouncing hold back and forth between its window's ends."""
        f = self.frame[ids] if np.ndim(k) == 0 else self.frame[ids][:, None]
        on = f + k
        bounce = self.bounce[ids]
        if not bounce.any():
            return on
        lo, hi, step = self.lo[ids], self.hi[ids], self.step[ids]
        if np.ndim(k) != 0:
            lo, hi, step, bounce = lo[:, None], hi[:, None], step[:, None], bounce[:, None]
        span = np.maximum(hi - lo, 1)
        # unfold the back-and-forth onto a line of period 2 * span, move k along it, fold back
        u = np.where(step > 0, f - lo, 2 * span - (f - lo)) + k
        u = np.mod(u, 2 * span)
        return np.where(bounce, lo + np.where(u <= span, u, 2 * span - u), on)

    def draw(self, ids: np.ndarray) -> None:
        if len(ids) == 0:
            return
        t = torch.from_numpy(ids)
        if self.windows is None:
            clips, ends = self.table.sample_latent_sources(len(ids), ENC_FRAMES, self.gen)
        else:
            clips, ends = self.windows.sample(self.table, len(ids), self.gen)
        self.clip[t], self.end[t] = clips, ends
        self.frame[ids] = np.maximum(ends.numpy() - (ENC_FRAMES - 1), 0)
        self._new_holds(ids)

    def _clip_state(self, ids: Any, steps_ahead: int) -> Any:
        """The clip's reference state `steps_ahead` steps after the teacher frames of envs `ids`
        (held at the clip's end)."""
        c = self.clip.numpy()[ids]
        return self.lib.state(c, np.minimum(self.frames_ahead(ids, steps_ahead) * self.dt, self.lib.durations[c]))

    def start_states(self, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Reference states (qpos, qvel) at each env's current teacher frame."""
        return qpos_qvel_from_state(self._clip_state(ids, 0))

    def targets(self) -> tuple[np.ndarray, np.ndarray]:
        """The clip pose (n, 28) and pelvis height (n,) one step ahead of each env's teacher frame
        (held at the clip's end)."""
        st = self._clip_state(slice(None), 1)
        return st.dof_pos, st.root_pos[:, 2]

    def ahead(self, ids: np.ndarray, h: int) -> tuple[np.ndarray, np.ndarray]:
        """The clip pose (k, 28) and body positions (k, 15, 3) h + 1 steps ahead of the teacher frames
        of envs `ids` (the sampling teacher's reference)."""
        st = self._clip_state(ids, 1 + h)
        return st.dof_pos, st.body_pos

    def rows(self, ids: np.ndarray, horizon: int) -> np.ndarray:
        """(k, horizon) demo-table rows of the clip frames 1 .. horizon steps ahead of the teacher frames
        of envs `ids` (the clip's last frame where they run past its end)."""
        c = self.clip[torch.from_numpy(ids)]
        last = (self.table.lengths[c] - 1).numpy()
        ahead = np.minimum(self.frames_ahead(ids, 1 + np.arange(horizon)[None, :]), last[:, None])
        return self.table.starts[c].numpy()[:, None] + ahead

    def roots(self, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The clip's root position (k, 3) and rotation (k, 3, 3) at the teacher frames of `ids`."""
        st = self._clip_state(ids, 0)
        return st.root_pos, quat_to_matrix(st.root_quat)

    def go_on(self, ids: np.ndarray) -> None:
        """Continue along the same clip from the current teacher frame, under the latent of the window
        that starts there, for a new hold. Near the clip's end that window runs past it and holds
        the last frame (`DemoTable.windows` repeats it), as the teacher does."""
        if len(ids) == 0:
            return
        t = torch.from_numpy(ids)
        self.end[t] = torch.from_numpy(self.frame[ids]) + (ENC_FRAMES - 1)
        self._new_holds(ids)

    def can_go_on(self, ids: np.ndarray) -> np.ndarray:
        """Whether each env's teacher frame is still inside its clip (not holding the last frame) and,
        with `windows`, starts a window the teacher performs."""
        clips = self.clip[torch.from_numpy(ids)].numpy()
        ok = self.frame[ids] < self.table.lengths.numpy()[clips] - 1
        if self.windows is not None:
            ok &= self.windows.allows(clips, self.frame[ids])
        return ok

    def advance(self) -> np.ndarray:
        """One control step on; returns the envs whose window ran out (drawn again by the caller)."""
        nxt = self.frames_ahead(slice(None), 1)
        b = self.bounce
        turned = b & (nxt - self.frame != self.step)  # the last step met an end of the window
        self.step[turned] *= -1
        self.reflected |= turned
        self.frame = nxt
        self.left -= 1
        return np.flatnonzero(self.left <= 0)

    def followed_ends(self) -> np.ndarray:
        """Per env, the last frame of the clip window its recent frames perform (`FollowedWindows`):
        the teacher frame, or once a bouncing hold has turned back, the window it plays."""
        return np.where(self.reflected, self.hi, self.frame)


VALIDATION_SCORES = ("motion", "retrieval", "held_up_s", "tracked_up_s")  # a validation's entries that are not fall counts
ALIGN_SETTLE = 5  # steps after a new window before a rollout's frames count as following it


def validation_key(r: int, kind: str) -> str:
    """The metric a round's validation entry is logged as (fall counts get a `_falls` suffix)."""
    return f"teacher/round{r}_val_{kind}" + ("" if kind in VALIDATION_SCORES else "_falls")


@dataclass
class FollowedWindows:
    """The fit's rollout windows paired with the clip windows they followed (`teacher_align_coef`):
    pair k is the rollout's last 60 frames at one recorded step of one env that followed the same
    clip, one frame per step, for all of them, and the clip's window ending at the teacher's frame
    then (a window that runs past the clip's end holds the last frame, as the teacher does)."""

    frames: torch.Tensor  # (S * n, A) normalised motion frames of every recorded step, step-major
    n: int  # envs per step
    rows: torch.Tensor  # (P,) row of each pair's newest rollout frame (step * n + env)
    clips: torch.Tensor  # (P,) the clip it followed
    ends: torch.Tensor  # (P,) the clip frame at that step: the demo window's last frame

    @classmethod
    def gather(cls, frames: torch.Tensor, runs: np.ndarray, clips: torch.Tensor, ends: np.ndarray) -> "FollowedWindows":
        """From (S, n, A) normalised frames, (S, n) steps each env had followed its clip by then,
        and the (S * n,) clips and clip frames of every recorded step."""
        s, n = runs.shape
        rows = torch.from_numpy(np.flatnonzero(runs.reshape(-1) >= ENC_FRAMES + ALIGN_SETTLE))
        return cls(frames.reshape(s * n, -1), n, rows, clips[rows], torch.from_numpy(ends.reshape(-1))[rows])

    def __len__(self) -> int:
        return len(self.rows)

    def rollout_windows(self, k: torch.Tensor, stride: int = 1) -> torch.Tensor:
        """(B,) pair ids -> (B, 60, A) rollout windows, oldest frame first; with `stride` > 1 only
        the frames a strided encoder reads."""
        offs = window_offsets(ENC_FRAMES, stride)
        rows = self.rows[k][:, None] + self.n * offs[None, :]
        return torch.index_select(self.frames, 0, rows.reshape(-1).to(self.frames.device)).view(len(k), offs.numel(), -1)


def keep_round(rounds: list[tuple[int, float, float]], keep_motion: float, keep_retrieval: float = 0.0) -> int:
    """The round to keep of (falls, motion, retrieval) per round: the fewest falls (a tie: the later
    round) among the rounds whose retrieval is at least keep_retrieval times the best and, of
    those, whose motion is at least keep_motion times the largest among them (a NaN score, as with
    no moving clip or too short a validation, counts as enough)."""

    def enough(ids: list[int], column: int, share: float) -> list[int]:
        values = np.array([rounds[i][column] for i in ids], dtype=np.float64)
        if share <= 0.0 or not np.isfinite(values).any():
            return ids
        top = np.nanmax(values)
        return [i for i, v in zip(ids, values) if not np.isfinite(v) or v >= share * top]

    ok = enough(enough(list(range(len(rounds))), 2, keep_retrieval), 1, keep_motion)
    return min(ok, key=lambda i: (rounds[i][0], -i))


class FitState:
    """A DAgger fit's state between rounds, as plain tensors, lists and numbers (a checkpoint loads
    it with weights_only): the rounds done, the labelled data so far, the actor, encoder,
    normalisers and optimiser, the kept rounds' candidates, the metrics, and the fit's, the
    trainer's, torch's and the sampler's random generators."""

    @staticmethod
    def capture(done: int, trainer: Any, opt: torch.optim.Optimizer, rng: np.random.Generator, sampler: Any,
                data: dict[str, list], rounds_kept: list, metrics: dict[str, float]) -> dict[str, Any]:
        def joined(part: list, stack: bool) -> Any:
            if not part:
                return None
            if isinstance(part[0], torch.Tensor):
                return torch.cat(part)
            return torch.from_numpy(np.stack(part) if stack else np.concatenate(part))

        return {
            "rounds_done": done,
            "data": {k: joined(v, k in ("amp", "frame", "run")) for k, v in data.items()},
            **copy.deepcopy({  # not the live tensors: the fit goes on changing them
                "networks": {"actor": trainer.actor.state_dict(), "encoder": trainer.encoder.state_dict()},
                "normalizers": {"obs": trainer.obs_norm.state_dict(), "amp": trainer.amp_norm.state_dict()},
                "optimizer": opt.state_dict()}),
            "rounds_kept": [[f, m, a, e] for f, m, a, e in rounds_kept],
            "metrics": dict(metrics),
            "rng": {"fit": json.dumps(rng.bit_generator.state), "trainer": trainer.gen.get_state(),
                    "torch": torch.get_rng_state()},
            "sampler": None if sampler is None else sampler.state_dict(),
        }

    @staticmethod
    def restore(state: dict[str, Any], trainer: Any, opt: torch.optim.Optimizer, rng: np.random.Generator,
                sampler: Any, data: dict[str, list], rounds_kept: list, metrics: dict[str, float]) -> int:
        """Load `state` into the fit's objects (the lists and dicts in place); returns the rounds done."""
        for k, part in data.items():
            v = state["data"][k]
            if v is None:
                continue
            if k in ("clip", "end"):
                part.append(v)
            elif k in ("amp", "frame", "run"):
                part.extend(v.numpy())
            else:
                part.append(v.numpy())
        trainer.actor.load_state_dict(state["networks"]["actor"])
        trainer.encoder.load_state_dict(state["networks"]["encoder"])
        trainer.obs_norm.load_state_dict(state["normalizers"]["obs"])
        trainer.amp_norm.load_state_dict(state["normalizers"]["amp"])
        opt.load_state_dict(state["optimizer"])
        rounds_kept.extend((int(f), float(m), a, e) for f, m, a, e in state["rounds_kept"])
        metrics.update(state["metrics"])
        rng.bit_generator.state = json.loads(state["rng"]["fit"])
        trainer.gen.set_state(state["rng"]["trainer"])
        torch.set_rng_state(state["rng"]["torch"])
        if sampler is not None and state["sampler"] is not None:
            sampler.load_state_dict(state["sampler"])
        return int(state["rounds_done"])


def distil(trainer: Any, env: Any, rounds: int, steps: int, fit_steps: int, lr: float,
           gains: BalanceGains, batch: int = 512, hold: tuple[int, int] = (30, 60),
           continue_prob: float = 0.0, mix: float = 0.0, blocks: tuple[int, int] = (0, 0),
           noise: tuple[float, float] = (0.0, 0.0), align_coef: float = 0.0, progress: Any = None,
           validate: Callable[[int], dict[str, float]] | None = None, keep_motion: float = 0.0,
           keep_retrieval: float = 0.0, sampler: Any = None,
           sampled_clips: np.ndarray | None = None, tick: Callable[[], None] | None = None,
           windows: Windows | None = None, redraw: str = "jump", resume: dict | None = None,
           save: Callable[[dict], None] | None = None,
           pingpong: tuple[float, int, int] = (0.0, 60, 300)) -> dict[str, float]:
    """Fit trainer's actor and encoder to the teacher by DAgger (module doc). `env` is a
    non-terminating env over the trainer's motion library; falls are restarted here from a new
    source's reference state. In round r >= 1 the actor acts, each env at each step taking the
    teacher's action instead with probability `mix` ** r (DAgger's mixture of the two).
    With `blocks` (A, T) instead, control alternates in each env in rounds r >= 1: the actor for
    about A steps, then the teacher for about T (block lengths from [L/2, 3L/2]); a fall or restart
    hands it back to the actor. `noise` (std, correlation steps): wherever the teacher's action is
    executed, AR(1) noise of that std (action units) and correlation time is added to it, and the
    label stays the clean action (DART: the labels then cover the teacher's recoveries from its
    own perturbed path).
    `align_coef` weighs the pull of each rollout window's encoding toward its followed clip window's
    (`FollowedWindows`). With `validate` (round -> falls of the actor as fitted so far, by kind,
    how much it moves while staying up and, optionally, its latent retrieval, recorded only:
    {"held": n, "tracked": m, "motion": x, "retrieval": y}), called after each round's fit, the
    actor and encoder of the round with the fewest falls in all are kept (a tie: the later round),
    among the rounds whose latent retrieval is at least `keep_retrieval` times the best and, of
    those, whose motion is at least `keep_motion` times the largest (0: every round; an actor that
    stands still never falls, and the first round's encoder barely tells its latents apart). With
    `sampler` (llc/mpc.py's SamplingTeacher) the envs on the clips marked in `sampled_clips` (K,)
    are labelled (and in round 0 driven) by it instead, each anchored where it stands whenever it
    starts a window. `tick` is called once per rollout step (a progress bar). With `windows` the
    envs draw, and go on along, only those windows (`balanced_windows`). An env that draws a new
    window rather than going on switches latents where it stands (`redraw` 'jump'), or starts at the
    new window's reference state, as after a fall ('restart'). With `save`, the fit's state
    after each round (`FitState`: the labels so far, the networks, the optimiser and every random
    generator) is handed to it; `resume`, such a state, goes on from the round after it as the
    unbroken fit does (each round starts every env afresh), and a state of every round goes
    straight to choosing the kept round. With `pingpong` (share, lo, hi), that share of the holds
    last U[lo, hi) steps and play their window back and forth (`Sources`). Returns the fit's metrics
    (also logged with the first update)."""
    lib, n = env.motion_lib, env.num_envs
    rng = np.random.default_rng(trainer.cfg.seed + 2)
    src = Sources(trainer.table, lib, n, trainer.dt, trainer.gen, rng, hold, windows, pingpong)
    opt = fit_optimizer(trainer, lr)
    obs_all, clip_all, end_all, act_all = [], [], [], []
    amp_all, frame_all, run_all = [], [], []  # for align_coef only
    run = np.zeros(n, dtype=np.int64)  # steps each env has followed its clip, one frame per step
    noise_std, noise_steps = noise
    keep = float(np.exp(-1.0 / noise_steps)) if noise_steps > 0 else 0.0  # AR(1): the share of the last step's noise kept
    wobble = np.zeros((n, env.num_actions))  # the noise on each env's executed teacher action
    by_block = np.zeros(n, dtype=bool)  # blocks: the envs the teacher drives now
    block_left = np.zeros(n, dtype=np.int64)

    def new_blocks(ids: np.ndarray, teacher_drives: bool) -> None:
        length = blocks[1] if teacher_drives else blocks[0]
        by_block[ids] = teacher_drives
        block_left[ids] = rng.integers(max(1, length // 2), length + length // 2 + 1, len(ids))
    metrics: dict[str, float] = {}
    rounds_kept: list[tuple[int, float, dict, dict]] = []  # (falls, motion, actor, encoder) with validate
    all_ids = np.arange(n)
    sampled = np.zeros(lib.num_clips, dtype=bool) if sampled_clips is None or sampler is None else np.asarray(sampled_clips)

    def started(ids: np.ndarray) -> None:  # envs on a new window: the sampler follows it from where they stand
        if sampled.any() and len(ids):
            st = env.body_states
            sampler.forget(ids)
            sampler.anchor.set(ids, st.body_pos[ids, 0], st.body_rot[ids, 0], *src.roots(ids))

    def controller(env_ids: np.ndarray, st: BodyState, ref_dof: Any, ref_pos: Any) -> np.ndarray:
        """The actor's PD targets at simulator states (the sampler's centre "feedback")."""
        obs = torch.as_tensor(policy_obs(st.body_pos, st.body_rot, st.body_lin_vel, st.body_ang_vel), device=trainer.device)
        with torch.no_grad():
            a = trainer.actor(trainer.obs_norm(obs), z[torch.from_numpy(env_ids).to(z.device)])
        return env.targets_of(a.cpu().numpy(), st)

    def balance_law(env_ids: np.ndarray, st: BodyState, ref_dof: np.ndarray, ref_pos: np.ndarray) -> np.ndarray:
        """The balance teacher's PD targets at simulator states (the sampler's centre "balance")."""
        return teacher_targets(ref_dof, st, ref_pos[:, 0, 2], gains)

    data = {"obs": obs_all, "clip": clip_all, "end": end_all, "act": act_all, "amp": amp_all, "frame": frame_all,
            "run": run_all}
    first = 0
    if resume is not None:
        first = FitState.restore(resume, trainer, opt, rng, sampler, data, rounds_kept, metrics)
    env.reset()
    for r in range(first, rounds):
        src.draw(all_ids)
        env.set_states(all_ids, *src.start_states(all_ids))
        started(all_ids)
        run[:] = 0
        falls = 0
        if noise_std > 0:
            wobble = noise_std * rng.standard_normal(wobble.shape)
        if r > 0 and blocks[0] > 0:
            new_blocks(all_ids, False)
        with torch.no_grad():  # the encoder is fixed during a rollout: encode on each draw only
            z = trainer.encode_sources(src.clip, src.end)
        for _ in range(steps):
            o = env.observe()
            obs = o["obs"]
            if align_coef:
                amp_all.append(o["amp"].copy())
                frame_all.append(src.followed_ends())
                run_all.append(run.copy())
            pose, ref_pelvis = src.targets()
            now = env.body_states
            targets = teacher_targets(pose, now, ref_pelvis, gains)
            own = None  # the actor's mean action (rounds after the first)
            if r > 0:
                with torch.no_grad():
                    o = trainer.obs_norm(torch.as_tensor(obs, device=trainer.device))
                    own = trainer.actor(o, z).cpu().numpy().astype(np.float64)
            by_sampler = np.flatnonzero(sampled[src.clip.numpy()])
            if len(by_sampler):
                qpos, qvel = env.backend.qpos_qvel()
                centre = sampler.gains.centre
                if centre == "balance":  # the balance teacher's own targets, and its law in every plan
                    centred, law = targets[by_sampler].copy(), balance_law
                else:
                    law = controller
                    centred = None if own is None or centre not in ("policy", "feedback") else env.targets_of(own[by_sampler], env.backend.body_state(by_sampler))
                targets[by_sampler] = sampler.targets(by_sampler, qpos[by_sampler], qvel[by_sampler], src.ahead,
                                                      src.rows(by_sampler, sampler.gains.horizon), centred, law)
            teacher = env.action_for(targets, now)  # the teacher's PD targets as the actor's actions
            executed = teacher
            if noise_std > 0:
                wobble = keep * wobble + np.sqrt(1.0 - keep ** 2) * noise_std * rng.standard_normal(wobble.shape)
                executed = teacher + wobble
            if own is None:
                act = executed
            else:
                act = own + np.exp(trainer.cfg.log_std) * rng.standard_normal(own.shape)
                if mix > 0:
                    by_teacher = rng.random(n) < mix ** r
                    act[by_teacher] = executed[by_teacher]
                elif blocks[0] > 0:
                    act[by_block] = executed[by_block]
            obs_all.append(obs.copy())
            clip_all.append(src.clip.clone())
            end_all.append(src.end.clone())
            act_all.append(teacher.astype(np.float32))
            _, _, _, info = env.step(act)
            fell = np.flatnonzero(info["fallen"])
            falls += len(fell)
            expired = np.setdiff1d(src.advance(), fell)
            was_bouncing = expired[src.bounce[expired]]  # their last frames went back and forth: not along the clip
            go_on = expired[(rng.random(len(expired)) < continue_prob) & src.can_go_on(expired)] if continue_prob > 0 \
                else expired[:0]
            src.go_on(go_on)
            drawn = np.union1d(np.setdiff1d(expired, go_on), fell)
            src.draw(drawn)
            run += 1
            run[drawn] = 0
            run[was_bouncing] = 0
            changed = np.union1d(expired, fell)  # every env whose latent changed
            if len(changed):
                with torch.no_grad():
                    t = torch.from_numpy(changed)
                    z[t.to(z.device)] = trainer.encode_sources(src.clip[t], src.end[t])
            restart = drawn if redraw == "restart" else fell  # a fall restarts at the new source's reference state
            if r > 0 and blocks[0] > 0:
                block_left -= 1
                ended = np.flatnonzero(block_left <= 0)
                was = by_block[ended]  # a block that ended hands control to the other
                new_blocks(ended[was], False)
                new_blocks(ended[~was], True)
                new_blocks(restart, False)
            if len(restart):
                env.set_states(restart, *src.start_states(restart))
                if noise_std > 0:  # a fresh draw from the noise's stationary spread
                    wobble[restart] = noise_std * rng.standard_normal((len(restart), wobble.shape[1]))
            started(drawn)
            if tick is not None:
                tick()
        obs_t = torch.as_tensor(np.concatenate(obs_all), device=trainer.device)
        if r == 0:  # the normalisers from the teacher's own states and the demo frames
            trainer.obs_norm.update(obs_t)
            trainer.amp_norm.update(trainer.table.data)
        target = torch.as_tensor(np.concatenate(act_all), device=trainer.device)
        followed = None
        if align_coef:
            with torch.no_grad():
                frames = trainer.amp_norm(torch.as_tensor(np.stack(amp_all), device=trainer.device))
            followed = FollowedWindows.gather(frames, np.stack(run_all), torch.cat(clip_all), np.stack(frame_all))
        losses, align = fit_actor(trainer, opt, trainer.obs_norm(obs_t), torch.cat(clip_all), torch.cat(end_all), target,
                                          fit_steps, batch, followed=followed, align_coef=align_coef)
        if followed is not None:
            metrics[f"teacher/round{r}_align"] = float(np.mean(align[-50:])) if align else float("nan")
            metrics[f"teacher/round{r}_align_pairs"] = float(len(followed))
        rate = falls / max(steps * n, 1) * 1000.0
        metrics[f"teacher/round{r}_falls_per_1k_steps"] = rate
        metrics[f"teacher/round{r}_mse"] = float(np.mean(losses[-50:])) if losses else float("nan")
        if progress is not None:
            progress(r, rate, metrics[f"teacher/round{r}_mse"], len(target))
        if validate is not None:
            val = validate(r)
            for kind, value in val.items():
                metrics[validation_key(r, kind)] = float(value)
            falls_in_all = int(sum(v for kind, v in val.items() if kind not in VALIDATION_SCORES))
            rounds_kept.append((falls_in_all, float(val.get("motion", np.nan)),
                                copy.deepcopy(trainer.actor.state_dict()), copy.deepcopy(trainer.encoder.state_dict())))
        if save is not None:
            save(FitState.capture(r + 1, trainer, opt, rng, sampler, data, rounds_kept, metrics))
    if rounds_kept:
        scores = [(f, m, metrics.get(validation_key(i, "retrieval"), float("nan")))
                  for i, (f, m, _, _) in enumerate(rounds_kept)]
        kept = keep_round(scores, keep_motion, keep_retrieval)
        metrics["teacher/kept_round"] = kept
        trainer.actor.load_state_dict(rounds_kept[kept][2])
        trainer.encoder.load_state_dict(rounds_kept[kept][3])
    trainer.finish_fit(metrics)
    return metrics

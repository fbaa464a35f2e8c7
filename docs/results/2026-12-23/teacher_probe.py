"""Session 28 probe: can the fit's teacher itself follow a clip for SECONDS? N bodies start at the
reference state of clip CLIP at N frames spread over it (as ref_probe.py) and follow it, one frame
per step (its last frame held at the end), under the teacher of RUN's config: the balance teacher,
or with SAMPLER=1 the sampling teacher with RUN's teacher_sampling_* settings (its centre "balance":
the balance law in every plan). Prints each body's first fall (s) and the pose error while up.
KEY=VALUE after SAMPLER overrides RUN's settings (teacher_samples=32 teacher_horizon=30 ...);
repeat=R (session 30) applies the mean of R independent searches from each state: about the
expected label there, which is what a regression on the labels learns. Session 31 added the
labels' mean squared correction to the clip's targets, in action units, while the bodies are up;
session 32 the mean squared change of that correction from one step to the next (how jumpy the
labels are), with repeat=R the variance of one search's label about the mean (the labels' own
noise, unbiased over R), standing=1 (each body starts in the rest pose, as validation and play
start, instead of at the clip's state), starts=F,F,... (the clip frames to start from, N of them),
and teacher_sole_band=B (the balance law's support weights fading over B metres).
    python docs/results/2026-12-23/teacher_probe.py RUN LIB CLIP N SECONDS [SAMPLER [KEY=VALUE ...]]"""
import json
import sys

import numpy as np

from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.base import fallen, termination_heights
from anyskill_cli.envs.mujoco_env import MuJoCoBackend
from anyskill_cli.envs.observations import qpos_qvel_from_state
from anyskill_cli.envs.resets import standing_states
from anyskill_cli.geometry.rotations import axis_rotation, quat_to_matrix
from anyskill_cli.humanoid import spec
from anyskill_cli.llc import balance, mpc
from anyskill_cli.motion.library import MotionLibrary

a = sys.argv[1:]
cfg = json.load(open(f"{a[0]}/config.json"))
probe = {"repeat": "1", "standing": "0", "starts": ""}  # the probe's own options; the rest are RUN's settings
for kv in a[6:]:
    key, value = kv.split("=", 1)
    if key in probe:
        probe[key] = value
        continue
    cfg[key] = json.loads(value) if value[:1] in "0123456789-[" else value
repeat, standing = int(probe["repeat"]), probe["standing"] == "1"
starts = [int(f) for f in probe["starts"].split(",")] if probe["starts"] else None
lib = MotionLibrary.load(a[1])
k, n, seconds = list(lib.names).index(a[2]), int(a[3]), float(a[4])
use_sampler = len(a) > 5 and a[5] == "1"
dt, substeps = 1 / 30, 4
env_cfg = EnvConfig(**dict(cfg["env"], num_envs=n, num_threads=1))
real = MuJoCoBackend(env_cfg)
heights = termination_heights(env_cfg)
frames = int(round(lib.durations[k] / dt)) + 1
start = np.array(starts if starts else [round((j + 0.5) / n * (frames - 1)) for j in range(n)])
ids = np.arange(n)


def ref(f):
    return lib.state(np.full(len(f), k), np.minimum(f * dt, lib.durations[k]))


q0, v0 = qpos_qvel_from_state(ref(start))
if standing:  # the env's standing start, as validation, play and a high-level policy start
    q0, v0 = standing_states(n, np.random.default_rng(0), random_heading=False)
real.set_state(ids, q0, v0)
gains = balance.BalanceGains(cfg["teacher_kp"], cfg["teacher_kd"], cfg["teacher_kh"], cfg.get("teacher_sole_band", 0.0))
sampler = None
if use_sampler:
    g = mpc.SamplingGains(cfg["teacher_samples"], cfg["teacher_horizon"], cfg["teacher_sigma"], cfg["teacher_iterations"],
                          cfg["teacher_sampling_centre"], cfg["teacher_sampling_rate"], cfg["teacher_sampling_cost"],
                          cfg.get("teacher_sampling_joints", "all"), cfg.get("teacher_sampling_pick", "best"))
    sampler = mpc.SamplingTeacher(env_cfg, n, g, np.random.default_rng(cfg["seed"] + 3))
    st, r0 = real.body_state(), ref(start)
    sampler.anchor.set(ids, st.body_pos[:, 0], st.body_rot[:, 0], r0.root_pos, quat_to_matrix(r0.root_quat))


def law(env_ids, st, ref_dof, ref_pos):
    return balance.teacher_targets(ref_dof, st, ref_pos[:, 0, 2], gains)


def local(pos):
    r = axis_rotation("z", -mpc.hip_heading(pos))
    return np.einsum("nij,nbj->nbi", r, pos - pos[:, :1])


frame = start.copy()
fell_at, err, cnt, corr = np.full(n, np.nan), np.zeros(n), np.zeros(n), np.zeros(n)
jump, prev, noise = np.zeros(n), None, np.zeros(n)
for t in range(int(round(seconds / dt))):
    nxt = ref(frame + 1)
    st = real.body_state()
    tgt = balance.teacher_targets(nxt.dof_pos, st, nxt.root_pos[:, 2], gains)
    if sampler is not None:
        qp, qv = real.qpos_qvel()

        def ahead(ids_, h):
            s_ = ref(frame[ids_] + 1 + h)
            return s_.dof_pos, s_.body_pos

        centred = tgt.copy() if sampler.gains.centre == "balance" else None
        runs = np.array([sampler.targets(ids, qp, qv, ahead, None, centred, law if centred is not None else None)
                         for _ in range(repeat)])
        tgt = runs.mean(0)
    up = np.isnan(fell_at)
    if sampler is not None and repeat > 1:  # one search's label about the mean of R: the labels' own noise
        noise[up] += ((spec.pose_action(runs) - spec.pose_action(tgt)) ** 2).mean(-1).sum(0)[up] / (repeat - 1)
    c = spec.pose_action(tgt) - spec.pose_action(nxt.dof_pos)
    corr[up] += (c ** 2).mean(-1)[up]  # the label's correction
    if prev is not None:
        jump[up] += ((c - prev) ** 2).mean(-1)[up]
    prev = c
    real.step(tgt, substeps)
    frame += 1
    st = real.body_state()
    up = np.isnan(fell_at)
    e = np.sqrt(((local(st.body_pos) - local(ref(frame).body_pos)) ** 2).sum(-1)).mean(-1)
    err[up] += e[up]
    cnt[up] += 1
    fell_at[up & fallen(st, heights, env_cfg.contact_tolerance)] = (t + 1) * dt
who = "sampling teacher" if sampler is not None else "balance teacher"
print(f"{a[0]} {a[2]} ({who}{', ' + ' '.join(a[6:]) if a[6:] else ''}): starts (frames) {start.tolist()}")
print("first fall (s):", " ".join("-" if np.isnan(f) else f"{f:.1f}" for f in fell_at))
print(f"fell {int(np.isfinite(fell_at).sum())}/{n} within {seconds:g} s, {int((fell_at <= 3.0).sum())}/{n} within 3 s; "
      f"pose error while up {np.sum(err) / max(np.sum(cnt), 1):.3f} m; the labels' mean squared correction to the "
      f"clip's targets (action units) {np.sum(corr) / max(np.sum(cnt), 1):.4f}, its step-to-step change "
      f"{np.sum(jump) / max(np.sum(cnt), 1):.5f}"
      + (f"; one search's label varies about the mean by {np.sum(noise) / max(np.sum(cnt), 1):.5f}" if repeat > 1 else ""))

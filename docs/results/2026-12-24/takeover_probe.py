"""When does a fitted walker's fall become one the teacher cannot stop? (session 34) N bodies start
at the clip's reference state at frames spread over its first half and follow it under the fitted
controller (the latent of the window that starts at the body's clip frame, renewed every 5 steps);
after SWITCH steps the run's sampling teacher (its settings from RUN/config.json) takes over, anchored
where each body stands, and drives for HOLD more steps. Prints, per SWITCH, how many bodies had
fallen before the switch and how many fell after it, against the controller carrying on.

    python docs/results/2026-12-24/takeover_probe.py CKPT RUN CLIP N HOLD SWITCH [SWITCH ...]

Session 35: VELOCITY_WEIGHT=W in the environment sets the teacher's pose-cost weight on the pelvis
velocity error (llc/mpc.py's VELOCITY_WEIGHT, 0.1), HEIGHT_WEIGHT=W its pelvis-height weight (4),
KNOTS=K, SIGMA=S, SAMPLES=N override the run's teacher_sampling_knots, teacher_sigma, teacher_samples;
RESYNC=W lets the teacher start at the clip frame within W frames of the timed one whose pose (by
the sampling teacher's pose cost, the pelvis velocity included) is nearest the body's; with
RESYNC_EVERY=1 it does so at every step it drives (within W of its own frame).
"""
import os
import sys
import time

import numpy as np
import torch

from anyskill_cli.envs.interface import ENC_FRAMES
from anyskill_cli.envs.observations import qpos_qvel_from_state
from anyskill_cli.humanoid import spec
from anyskill_cli.llc import balance, mpc
from anyskill_cli.llc.policy import FrozenLLC
from anyskill_cli.llc.setup import build_demo_table, make_play_env
from anyskill_cli.llc.teacher import Sources
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.stages.train_llc import build_config


def nearest_frames(lib, k, frame, frames, st, w, dt, say=True):
    """Per body, the clip frame within w of `frame` whose pose and pelvis velocity are nearest its own."""
    best, best_cost = frame.copy(), np.full(len(frame), np.inf)
    for c in range(-w, w + 1):
        f = np.clip(frame + c, 1, frames - 2)
        ref = lib.state(np.full(len(f), k), f * dt)
        vel = (lib.state(np.full(len(f), k), (f + 1) * dt).root_pos - lib.state(np.full(len(f), k), (f - 1) * dt).root_pos) / (2 * dt)
        cost = mpc.pose_cost(st.body_pos, st.body_lin_vel[:, 0], ref.body_pos, vel)
        better = cost < best_cost
        best[better], best_cost[better] = f[better], cost[better]
    if say:
        print("resync shifts (frames):", (best - frame).tolist(), flush=True)
    return best


def main() -> None:
    for name in ("VELOCITY_WEIGHT", "HEIGHT_WEIGHT"):
        if name in os.environ:
            setattr(mpc, name, float(os.environ[name]))
    ckpt, run, clip = sys.argv[1:4]
    n, hold, switches = int(sys.argv[4]), int(sys.argv[5]), [int(s) for s in sys.argv[6:]]
    torch.set_num_threads(2)
    cfg = build_config(resume=run)
    policy, lib = FrozenLLC.load(ckpt), MotionLibrary.load(cfg.motions)
    dt = 1.0 / lib.fps
    table = build_demo_table(lib, dt)
    k = list(lib.names).index(clip)
    frames = int(table.lengths[k])
    gains = balance.BalanceGains(cfg.teacher_kp, cfg.teacher_kd, cfg.teacher_kh, cfg.teacher_sole_band)
    sgains = mpc.SamplingGains(int(os.environ.get("SAMPLES", cfg.teacher_samples)), cfg.teacher_horizon,
                               float(os.environ.get("SIGMA", cfg.teacher_sigma)), cfg.teacher_iterations,
                               cfg.teacher_sampling_centre, cfg.teacher_sampling_rate, cfg.teacher_sampling_cost,
                               cfg.teacher_sampling_joints, cfg.teacher_sampling_pick,
                               int(os.environ.get("KNOTS", getattr(cfg, "teacher_sampling_knots", 1))))
    resync, every = int(os.environ.get("RESYNC", 0)), os.environ.get("RESYNC_EVERY") == "1"
    f0 = np.linspace(0, frames // 2, n).astype(int)
    ids = np.arange(n)

    def law(env_ids, st, ref_dof, ref_pos):
        return balance.teacher_targets(ref_dof, st, ref_pos[:, 0, 2], gains)

    for switch in switches:
        t0 = time.time()
        env = make_play_env(policy.config, lib, n, switch + hold, 0)
        env.reset()
        env.set_states(ids, *qpos_qvel_from_state(lib.state(np.full(n, k), f0 * dt)))
        sampler = mpc.SamplingTeacher(env.cfg, n, sgains, np.random.default_rng(3), num_rows=int(table.data.shape[0]))
        src = Sources(table, lib, n, dt, torch.Generator(), np.random.default_rng(2))
        src.clip[:] = k
        fell_before = np.zeros(n, bool)
        fell_after = np.zeros(n, bool)
        obs = env.observe()
        for t in range(switch + hold):
            frame = (f0 + t) % frames
            if t < switch:
                if t % 5 == 0:
                    ends = torch.from_numpy(frame + ENC_FRAMES - 1)
                    with torch.no_grad():
                        z = policy.encode(table.windows(torch.full((n,), k), ends, ENC_FRAMES))
                act = policy.act(obs["obs"], z)
            else:
                if t == switch:  # the teacher follows the clip from each body's frame, where it stands
                    st = env.body_states
                    src.frame[:] = nearest_frames(lib, k, frame, frames, st, resync, dt) if resync else frame
                    sampler.forget(ids)
                    sampler.anchor.set(ids, st.body_pos[:, 0], st.body_rot[:, 0], *src.roots(ids))
                elif resync and every:
                    src.frame[:] = nearest_frames(lib, k, src.frame, frames, env.body_states, resync, dt, False)
                pose, pelvis = src.targets()
                targets = balance.teacher_targets(pose, env.body_states, pelvis, gains)
                qpos, qvel = env.backend.qpos_qvel()
                targets = sampler.targets(ids, qpos, qvel, src.ahead, src.rows(ids, sgains.horizon), targets.copy(), law)
                act = spec.pose_action(targets)
                src.frame[:] = np.minimum(src.frame + 1, frames - 1)
            obs, _, _, info = env.step(act)
            fallen = np.asarray(info["fallen"], bool)
            if t < switch:
                fell_before |= fallen
            else:
                fell_after |= fallen & ~fell_before
        env.close()
        sampler.close()
        print(f"{ckpt} {clip}: switch at {switch} steps ({switch / 30:.1f} s): {int(fell_before.sum())} of {n} fell "
              f"before, {int(fell_after.sum())} of the other {n - int(fell_before.sum())} fell in the teacher's "
              f"{hold} steps ({time.time() - t0:.0f} s)", flush=True)


if __name__ == "__main__":
    main()

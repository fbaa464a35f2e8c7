"""Session 19 probe (docs/results/2026-12-22): predictive sampling around a fitted controller's own
closed-loop actions, on one clip from its first frame, N bodies for T steps, the latent of the window
starting at the body's clip frame at every step.
  mode 'policy': the controller alone; 'seeded': plans are constant offsets (one per plan) to the
  controller's targets in each simulated state, from zero every step (nothing carried); 'hybrid': the
  same with the last step's best offsets carried as the next step's plan 0.
  're': the clip re-placed where the body stands at every step (else where it started); the error
  printed is against the clip re-placed where the body stands (root-relative), either way, from the version
  reported (earlier probes without 're' printed the world-frame error).
    python docs/results/2026-12-22/actor_sampler_probe.py RUN LIB CLIP SAMPLES HORIZON SIGMA ITERATIONS T N MODE [re]"""
import sys, time, dataclasses, numpy as np, torch
from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import MuJoCoBackend
from anyskill_cli.envs.base import fallen, termination_heights
from anyskill_cli.envs.observations import qpos_qvel_from_state, policy_obs
from anyskill_cli.geometry.rotations import quat_to_matrix
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.llc.mpc import Anchor, tracking_cost, FALL_COST
from anyskill_cli.llc.policy import FrozenLLC
from anyskill_cli.llc.setup import build_demo_table
from anyskill_cli.humanoid import spec
torch.set_num_threads(1)
run, libdir, name = sys.argv[1], sys.argv[2], sys.argv[3]
S, H, sigma, IT, T, N = int(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6]), int(sys.argv[7]), int(sys.argv[8]), int(sys.argv[9])
mode = sys.argv[10]; REANCHOR = len(sys.argv) > 11 and sys.argv[11] == "re"
pol = FrozenLLC.load(run)
lib = MotionLibrary.load(libdir); k = list(lib.names).index(name); dt = 1 / 30
table = build_demo_table(lib, dt)
scale, offset = spec.action_scale_offset()
cfg = EnvConfig(num_envs=N, num_threads=1); real = MuJoCoBackend(cfg)
sim = MuJoCoBackend(dataclasses.replace(cfg, num_envs=N * S))
heights = termination_heights(cfg)
def ref(f): return lib.state(np.full(len(f), k), np.minimum(f * dt, lib.durations[k]))
def latent(f):
    return pol.encode(table.windows(torch.full((len(f),), k), torch.as_tensor(f + 59), 60))
def act_targets(st, z):
    a = pol.act(policy_obs(st.body_pos, st.body_rot, st.body_lin_vel, st.body_ang_vel), z)
    return offset + scale * np.clip(a, -1, 1)
q0, v0 = qpos_qvel_from_state(ref(np.zeros(N, int)))
real.set_state(np.arange(N), q0, v0)
anchor = Anchor.identity(N)
rng = np.random.default_rng(0)
carried = np.zeros((N, H, 28)); frame = np.zeros(N, int); fell = np.zeros(N, bool); errs = []; t0 = time.time()
xy0 = real.body_state().body_pos[:, 0, :2].copy(); offs_all = []
for t in range(T):
    st = real.body_state(); z = latent(frame)
    base = act_targets(st, z)
    if mode == "policy":
        tgt = base
    else:
        qp, qv = real.qpos_qvel()
        if REANCHOR:
            r0 = ref(frame); anchor.set(np.arange(N), st.body_pos[:, 0], st.body_rot[:, 0], r0.root_pos, quat_to_matrix(r0.root_quat))
        refs = [np.repeat(anchor.apply(np.arange(N), ref(frame + 1 + h).body_pos), S, 0) for h in range(H)]
        zr = z.repeat_interleave(S, 0)
        centre, sg = (carried if mode == "hybrid" else np.zeros((N, H, 28))), sigma
        best, best_cost = centre.copy(), np.full(N, np.inf)
        for it in range(IT):
            o = rng.standard_normal((N, S, 1, 28)) * sg; o[:, 0] = 0
            plans = centre[:, None] + o  # (N, S, H, 28)
            sim.set_state(np.arange(N * S), np.repeat(qp, S, 0), np.repeat(qv, S, 0))
            cost = np.zeros(N * S)
            for h in range(H):
                s_ = sim.body_state()
                tg = act_targets(s_, zr) + plans[:, :, h].reshape(N * S, 28)
                sim.step(np.clip(tg, spec.DOF_LOWER, spec.DOF_UPPER), 4)
                s_ = sim.body_state()
                cost += tracking_cost(s_.body_pos, refs[h]) * (1 + FALL_COST * fallen(s_, heights, 0.02))
            cost = cost.reshape(N, S); order = np.argsort(cost, 1)
            b = cost[np.arange(N), order[:, 0]]; better = b < best_cost
            best = np.where(better[:, None, None], plans[np.arange(N), order[:, 0]], best); best_cost = np.minimum(b, best_cost)
            centre = plans[np.arange(N)[:, None], order[:, : max(1, S // 4)]].mean(1); sg *= 0.5
        carried = np.concatenate([best[:, 1:], best[:, -1:]], 1)
        tgt = base + best[:, 0]; offs_all.append(np.abs(best[:, 0]).mean())
    real.step(np.clip(tgt, spec.DOF_LOWER, spec.DOF_UPPER), 4)
    frame += 1
    st = real.body_state(); r = ref(frame)
    fell |= fallen(st, heights, 0.02)
    la = Anchor.identity(N); la.set(np.arange(N), st.body_pos[:, 0], st.body_rot[:, 0], r.root_pos, quat_to_matrix(r.root_quat))
    errs.append(np.linalg.norm(st.body_pos - la.apply(np.arange(N), r.body_pos), axis=-1).mean(-1))
    if t % 30 == 29:
        e = np.array(errs[-30:]).mean(0)
        print(f"t={t+1:3d} err {np.round(e, 2)} fell {int(fell.sum())} ({time.time()-t0:.0f}s) off {np.mean(offs_all[-30:]) if offs_all else 0:.3f}", flush=True)
dist = np.linalg.norm(st.body_pos[:, 0, :2] - xy0, axis=-1)
print(f"{mode} S{S} H{H} sig{sigma} it{IT}: fell {int(fell.sum())}/{N}, mean err {np.mean(errs):.3f}, travelled {np.round(dist, 2)} m, {time.time()-t0:.0f}s")

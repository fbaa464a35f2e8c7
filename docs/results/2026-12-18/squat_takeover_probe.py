"""Session 15 probe: the shipped controller drives the squat under --latent track to step T, then the balance teacher (the clip from frame T + 1 on, at its own pace, height and ankle feedback, plus HIP rad/m of hip pitch per m of centre-of-mass offset ahead of the soles) takes over the squat envs.
    python docs/results/2026-12-18/squat_takeover_probe.py CHECKPOINT T HIP   (reads runs/lib4)"""
import sys, numpy as np, torch
from anyskill_cli.llc.policy import FrozenLLC
from anyskill_cli.llc.setup import build_demo_table, make_play_env
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.stages.play_llc import tracking_policy
from anyskill_cli.humanoid import spec
from anyskill_cli.llc import balance
pol = FrozenLLC.load(sys.argv[1]); lib = MotionLibrary.load("runs/lib4")
T = int(sys.argv[2]); hip = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0
per = 8; steps = 200
k = list(lib.names).index("squat")
env = make_play_env(pol.config, lib, lib.num_clips * per, steps + 1, 0)
table = build_demo_table(lib, float(env.control_dt)); n = int(table.lengths[k])
act = tracking_policy(pol, table, per, 5, steps)
obs = env.reset(); fell = np.full(env.num_envs, -1)
mine = slice(k * per, (k + 1) * per)
for t in range(steps):
    a = act(min(t, n - 1) if t >= T else t, obs)   # after T the student would hold the clip's end
    if t >= T:
        st = lib.state(np.full(env.num_envs, k), np.full(env.num_envs, min(t + 1, n - 1) / 30))  # the clip at its own pace
        tgt = balance.height_targets(st.dof_pos, env.body_states.body_pos[:, 0, 2], st.root_pos[:, 2], 5.0)
        from anyskill_cli.humanoid import kinematics
        bs = env.body_states
        com = kinematics.centre_of_mass(bs.body_pos, bs.body_rot)
        feet = list(spec.FOOT_IDS)
        sole = bs.body_pos[:, feet] + np.einsum("nfij,j->nfi", bs.body_rot[:, feet], spec.FOOT_BOX_CENTER)
        centre = sole.mean(1)
        fwd = bs.body_rot[:, 0, :2, 0]; fwd = fwd / np.linalg.norm(fwd, axis=-1, keepdims=True)
        err_f = np.sum((com[:, :2] - centre[:, :2]) * fwd, -1)
        HIPS = [spec.DOF_NAMES.index(f"{s}_hip_y") for s in ("right", "left")]
        tgt = tgt.copy(); tgt[:, HIPS] += hip * err_f[:, None]
        tgt = balance.balance_targets(tgt, env.body_states, balance.BalanceGains())
        a = np.where(np.arange(env.num_envs)[:, None] // per == k, spec.pose_action(tgt), a)
    obs, _, _, info = env.step(a)
    f = info["fallen"]; fell[(fell < 0) & f] = t
env.close()
print(f"T={T}: squat envs first falls", fell[mine].tolist())

"""Session 17 probe: per window, whether the balance teacher (teacher_kh 5), started from the window's
reference state, follows the clip for the window's 60 frames without falling, and its mean body
position error (relative to the pelvis) against the clip while it does; windows every STRIDE frames.
    python docs/results/2026-12-18/teacher_windows_cmu_probe.py runs/lib_cmu 15"""
import sys, numpy as np
from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import make_mujoco_env
from anyskill_cli.envs.observations import qpos_qvel_from_state
from anyskill_cli.humanoid import spec
from anyskill_cli.llc import balance
from anyskill_cli.motion.library import MotionLibrary
lib = MotionLibrary.load(sys.argv[1]); stride = int(sys.argv[2]) if len(sys.argv) > 2 else 10
dt = 1 / 30; W = 60
clips, firsts = [], []
for k in range(lib.num_clips):
    n_frames = int(np.floor(lib.durations[k] / dt + 1e-6)) + 1
    for f in range(0, max(1, n_frames - W + 1), stride):
        clips.append(k); firsts.append(f)
clips, firsts = np.array(clips), np.array(firsts); n = len(clips)
gains = balance.BalanceGains(kh=5.0)
env = make_mujoco_env(EnvConfig(num_envs=n, num_threads=2, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                recovery_episode_prob=0.0), lib)
env.reset()
env.set_states(np.arange(n), *qpos_qvel_from_state(lib.state(clips, firsts * dt)))
fell = np.zeros(n, bool); err = np.zeros(n)
for t in range(W):
    tt = np.minimum((firsts + t + 1) * dt, lib.durations[clips])
    st = lib.state(clips, tt)
    pose = balance.height_targets(st.dof_pos, env.body_states.body_pos[:, 0, 2], st.root_pos[:, 2], gains.kh)
    fell |= env.step(spec.pose_action(balance.balance_targets(pose, env.body_states, gains)))[3]["fallen"]
    bp = env.body_states.body_pos
    ref = st.body_pos
    err += np.linalg.norm((bp - bp[:, :1]) - (ref - ref[:, :1]), axis=-1).mean(1) / W
env.close()
tot_ok = 0
for k in range(lib.num_clips):
    m = clips == k
    ok = (~fell[m]).sum(); tot_ok += ok
    print(f"{lib.names[k]:26s} {lib.durations[k]:5.1f}s  {ok:3d}/{m.sum():3d} windows up  err {np.round(err[m & ~fell].mean() if ok else np.nan, 3)}")
print("total", tot_ok, "/", n)

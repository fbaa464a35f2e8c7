"""Session 18 probe (docs/results/2026-12-22): the sampling teacher (llc/mpc.py) on one clip of the
bundled library for T steps, N bodies: from the reference state at frame F0 ('ref') or from standing
at N headings ('stand', the clip placed where each body stands), following the clip from F0 to its end,
then its last frame held. Prints falls, the mean body-position error against the placed clip, and how
far each pelvis travelled.
    python docs/results/2026-12-22/sampler_probe.py CLIP SAMPLES HORIZON SIGMA T N ref|stand [F0 [ITERATIONS]]
(reads runs/lib6: anyskill retarget motions/default --out runs/lib6)"""
import sys, time, numpy as np
from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import MuJoCoBackend
from anyskill_cli.envs.base import fallen, termination_heights
from anyskill_cli.envs.observations import qpos_qvel_from_state
from anyskill_cli.geometry.rotations import quat_to_matrix
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.llc.mpc import SamplingTeacher, SamplingGains
lib = MotionLibrary.load("runs/lib6")
name, S, H, sigma, T, N, start = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6]), sys.argv[7]
F0 = int(sys.argv[8]) if len(sys.argv) > 8 else 0
IT = int(sys.argv[9]) if len(sys.argv) > 9 else 1
k = list(lib.names).index(name); dt = 1 / 30
cfg = EnvConfig(num_envs=N, num_threads=1); real = MuJoCoBackend(cfg)
heights = termination_heights(cfg)
def ref(f): return lib.state(np.full(len(f), k), np.minimum(f * dt, lib.durations[k]))
if start == "ref":
    q0, v0 = qpos_qvel_from_state(ref(np.full(N, F0)))
else:
    idle = list(lib.names).index("idle")
    q0, v0 = qpos_qvel_from_state(lib.state(np.full(N, idle), np.zeros(N))); v0[:] = 0
    yaw = np.linspace(0, 2 * np.pi, N, endpoint=False)
    q0[:, 3:7] = np.stack([np.cos(yaw / 2), 0 * yaw, 0 * yaw, np.sin(yaw / 2)], -1); q0[:, :2] = 0
real.set_state(np.arange(N), q0, v0)
teach = SamplingTeacher(cfg, N, SamplingGains(S, H, sigma, IT), np.random.default_rng(0), capacity=8)
frame = np.full(N, F0)
st = real.body_state(); r0 = ref(frame)
teach.anchor.set(np.arange(N), st.body_pos[:, 0], st.body_rot[:, 0], r0.root_pos, quat_to_matrix(r0.root_quat))
ids = np.arange(N)
offs = []
fell = np.zeros(N, bool); errs = []; t0 = time.time(); xy0 = st.body_pos[:, 0, :2].copy(); travel = []
for t in range(T):
    qp, qv = real.qpos_qvel()
    def ahead(ids_, h): s_ = ref(frame[ids_] + 1 + h); return s_.dof_pos, s_.body_pos
    tgt = teach.targets(ids, qp, qv, ahead)
    offs.append(np.abs(tgt - np.clip(ahead(ids, 0)[0], -9, 9)).mean())
    real.step(tgt, 4)
    frame += 1
    st = real.body_state(); r = ref(frame)
    fell |= fallen(st, heights, 0.02)
    errs.append(np.linalg.norm(st.body_pos - teach.anchor.apply(ids, r.body_pos), axis=-1).mean(-1))
    if t % 30 == 29:
        e = np.array(errs[-30:]).mean(0)
        print(f"t={t+1:3d} err {np.round(e, 2)} fell {int(fell.sum())} pelvis {np.round(st.body_pos[:, 0, 2], 2)} ({time.time()-t0:.0f}s)", flush=True)
dist = np.linalg.norm(st.body_pos[:, 0, :2] - xy0, axis=-1)
print(f"{name} S{S} H{H} sig{sigma} it{IT} {start} F0={F0}: fell {int(fell.sum())}/{N}, mean err {np.mean(errs):.3f}, travelled {np.round(dist, 2)} m, mean |offset| {np.mean(offs):.3f} rad, {time.time()-t0:.0f}s")

"""Session 19 probe (docs/results/2026-12-22): the clip's PD targets plus SIMBICON-style feedback, from
the clip's first frame (N bodies, T steps, the clip's last frame held after its end): foot placement
(the swing hip's pitch and roll targets move by CD x the centre of mass's offset from the stance foot
and CV x its velocity, both minus the clip's, heading frame; the swing foot is the clip's higher one),
KA: the stance ankle by the same offset, KT: the stance hip keeps the pelvis's pitch and roll the
clip's, LEAD: targets that many frames ahead, PUSH: a random start velocity (m/s) added to the root's.
    python docs/results/2026-12-22/footplace_probe.py CLIP CD CV KA T N [PUSH [LEAD [KT]]]"""
import sys, numpy as np
from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import MuJoCoBackend
from anyskill_cli.envs.base import fallen, termination_heights
from anyskill_cli.envs.observations import qpos_qvel_from_state
from anyskill_cli.geometry.rotations import quat_to_matrix
from anyskill_cli.humanoid import kinematics, spec
from anyskill_cli.llc.mpc import Anchor
from anyskill_cli.motion.library import MotionLibrary
lib = MotionLibrary.load("runs/lib6")
name, CD, CV, KA, T, N = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6])
PUSH = float(sys.argv[7]) if len(sys.argv) > 7 else 0.0
LEAD = int(sys.argv[8]) if len(sys.argv) > 8 else 0
KT = float(sys.argv[9]) if len(sys.argv) > 9 else 0.0
k = list(lib.names).index(name); dt = 1 / 30
cfg = EnvConfig(num_envs=N, num_threads=1); real = MuJoCoBackend(cfg); heights = termination_heights(cfg)
D = spec.DOF_NAMES.index
HIP_Y = [D("right_hip_y"), D("left_hip_y")]; HIP_X = [D("right_hip_x"), D("left_hip_x")]
ANK_Y = [D("right_ankle_y"), D("left_ankle_y")]; ANK_X = [D("right_ankle_x"), D("left_ankle_x")]
FEET = list(spec.FOOT_IDS)
def ref(f): return lib.state(np.full(len(f), k), np.minimum(f * dt, lib.durations[k]))
def frame_of(rot):
    fwd = rot[:, :2, 0]; fwd = fwd / np.linalg.norm(fwd, axis=-1, keepdims=True)
    return fwd, np.stack([-fwd[:, 1], fwd[:, 0]], -1)
def com_terms(pos, rot, lin, ang, stance):
    com = kinematics.centre_of_mass(pos, rot); vel = kinematics.centre_of_mass_velocity(rot, lin, ang)
    fwd, left = frame_of(rot[:, 0])
    foot = pos[np.arange(len(pos)), np.array(FEET)[stance]]
    d = com[:, :2] - foot[:, :2]
    return np.stack([(d * fwd).sum(-1), (d * left).sum(-1)], -1), np.stack([(vel[:, :2] * fwd).sum(-1), (vel[:, :2] * left).sum(-1)], -1)
def targets(r, st):
    out = r.dof_pos.copy()
    rrot = quat_to_matrix(r.body_quat)
    fz = r.body_pos[:, FEET, 2]
    swing = np.argmax(fz, 1); stance = 1 - swing
    single = np.abs(fz[:, 0] - fz[:, 1]) > 0.01
    dr, vr = com_terms(r.body_pos, rrot, r.body_lin_vel, r.body_ang_vel, stance)
    db, vb = com_terms(st.body_pos, st.body_rot, st.body_lin_vel, st.body_ang_vel, stance)
    e = CD * (db - dr) + CV * (vb - vr)  # (n, 2) fwd, left
    n = np.arange(len(out))
    hy = np.array(HIP_Y)[swing]; hx = np.array(HIP_X)[swing]
    out[n, hy] -= np.where(single, e[:, 0], 0.0)
    out[n, hx] += np.where(single, e[:, 1], 0.0)
    if KT:  # stance hip keeps the pelvis's pitch and roll the clip's
        def pr(R):
            fwd, left = frame_of(R)
            x, y = R[:, :, 0], R[:, :, 1]
            return np.arcsin(np.clip(-x[:, 2], -1, 1)), np.arcsin(np.clip(y[:, 2], -1, 1))
        pb, rb = pr(st.body_rot[:, 0]); pr_, rr = pr(rrot[:, 0])
        sy = np.array(HIP_Y)[stance]; sx = np.array(HIP_X)[stance]
        out[n, sy] += KT * (pb - pr_)
        out[n, sx] += KT * (rb - rr)
    if KA:  # stance ankle: toes down when the centre of mass is ahead of the clip's
        ay = np.array(ANK_Y)[stance]; ax = np.array(ANK_X)[stance]
        out[n, ay] += KA * (db - dr)[:, 0]; out[n, ax] -= KA * (db - dr)[:, 1]
    return np.clip(out, spec.DOF_LOWER, spec.DOF_UPPER)
q0, v0 = qpos_qvel_from_state(ref(np.zeros(N, int)))
rng = np.random.default_rng(0)
v0[:, :2] += rng.normal(0, PUSH, (N, 2)) if PUSH else 0
real.set_state(np.arange(N), q0, v0)
frame = np.zeros(N, int); fell = np.zeros(N, bool); errs = []; first_fall = np.full(N, T)
xy0 = real.body_state().body_pos[:, 0, :2].copy()
for t in range(T):
    st = real.body_state()
    real.step(targets(ref(frame + 1 + LEAD), st), 4)
    frame += 1
    st = real.body_state(); r = ref(frame)
    f = fallen(st, heights, 0.02); first_fall = np.where(f & ~fell, t, first_fall); fell |= f
    la = Anchor.identity(N); la.set(np.arange(N), st.body_pos[:, 0], st.body_rot[:, 0], r.root_pos, quat_to_matrix(r.root_quat))
    errs.append(np.linalg.norm(st.body_pos - la.apply(np.arange(N), r.body_pos), axis=-1).mean(-1))
dist = np.linalg.norm(st.body_pos[:, 0, :2] - xy0, axis=-1)
print(f"{name} cd{CD} cv{CV} ka{KA} push{PUSH}: fell {int(fell.sum())}/{N} first falls {first_fall.tolist()}, root-rel err {np.mean(errs):.3f}, travelled {np.round(dist, 1)} m")

"""Session 25 probe: the sampling teacher (llc/mpc.py) on a clip from its reference state at frame
F0, N bodies, T steps (then the clip's last frame held), its plans scored by COST ("world" or "pose",
the module's tracking_cost and pose_cost). Prints per second the pose error (m, positions relative to
the pelvis in the heading frame), the world error, falls and the pelvis heights; at the end also how
far apart two searches from the same state put their labels (every 10th step, another random stream).
    python docs/results/2026-12-23/cost_probe.py LIB CLIP COST T N [F0 [SAMPLES HORIZON SIGMA ITERS [WV WH [KNOTS]]]]
F0 = -1: body i starts at i/N of the clip. WV, WH: the pose cost's velocity and heading weights
(0.1). KNOTS = 2: each plan's offset goes linearly from one random offset to another over the
horizon. WW (environment): the pose cost plus WW x the world pelvis position error (m^2) on the floor.
The first table's pose rows ran with this probe's own copy of the cost before it moved into
llc/mpc.py (the same terms), and the elite-mean labels with this file as of commit 357250a."""
import os, sys, time
import numpy as np
from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import MuJoCoBackend
from anyskill_cli.envs.base import fallen, termination_heights
from anyskill_cli.envs.observations import qpos_qvel_from_state
from anyskill_cli.geometry.rotations import quat_to_matrix, axis_rotation
from anyskill_cli.humanoid import spec
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.llc import mpc
from anyskill_cli.llc.mpc import SamplingTeacher, SamplingGains

a = sys.argv[1:]
lib = MotionLibrary.load(a[0]); name, COST, T, N = a[1], a[2], int(a[3]), int(a[4])
F0 = int(a[5]) if len(a) > 5 else 0
S, H, SIG, IT = (int(a[6]), int(a[7]), float(a[8]), int(a[9])) if len(a) > 9 else (16, 15, 0.15, 2)
WV, WH = (float(a[10]), float(a[11])) if len(a) > 11 else (0.1, 0.1)
KNOTS = int(a[12]) if len(a) > 12 else 1
WW = float(os.environ.get("WW", "0"))
k = list(lib.names).index(name); dt = 1 / 30
mpc.VELOCITY_WEIGHT, mpc.HEADING_WEIGHT = WV, WH
if WW:
    pose_cost = mpc.pose_cost
    mpc.pose_cost = lambda pos, vel, ref_pos, ref_vel: (pose_cost(pos, vel, ref_pos, ref_vel)
                                                        + WW * ((pos[:, 0, :2] - ref_pos[:, 0, :2]) ** 2).sum(-1))


def local(pos):
    """(n, 15, 3) positions relative to the pelvis in its heading frame."""
    return np.einsum("nij,nbj->nbi", axis_rotation("z", -mpc.hip_heading(pos)), pos - pos[:, :1])


class Ramps:
    """KNOTS = 2: stands in for the teacher's generator; each plan's offset (k, s, 1, 28) becomes a
    ramp over the horizon (k, s, H, 28) between two independent draws."""

    def __init__(self, rng):
        self.rng, self.w = rng, np.linspace(0, 1, H)[None, None, :, None]

    def standard_normal(self, shape):
        return (1 - self.w) * self.rng.standard_normal(shape) + self.w * self.rng.standard_normal(shape)


cfg = EnvConfig(num_envs=N, num_threads=1); real = MuJoCoBackend(cfg)
heights = termination_heights(cfg)
def ref(f): return lib.state(np.full(len(f), k), np.minimum(f * dt, lib.durations[k]))
starts = (np.arange(N) * lib.durations[k] * 30 / N).astype(int) if F0 < 0 else np.full(N, F0)
q0, v0 = qpos_qvel_from_state(ref(starts))
real.set_state(np.arange(N), q0, v0)
rng = np.random.default_rng(0)
teach = SamplingTeacher(cfg, N, SamplingGains(S, H, SIG, IT, cost=COST), Ramps(rng) if KNOTS == 2 else rng, capacity=8)
frame = starts.copy(); ids = np.arange(N)
st = real.body_state(); r0 = ref(frame)
teach.anchor.set(ids, st.body_pos[:, 0], st.body_rot[:, 0], r0.root_pos, quat_to_matrix(r0.root_quat))
fell = np.zeros(N, bool); perr, werr, spread = [], [], []; t0 = time.time()
for t in range(T):
    qp, qv = real.qpos_qvel()
    def ahead(ids_, h): s_ = ref(frame[ids_] + 1 + h); return s_.dof_pos, s_.body_pos
    if t % 10 == 5:
        saved, rs = teach.plans.copy(), teach.rng
        other_rng = np.random.default_rng(1000 + t)
        teach.rng = Ramps(other_rng) if KNOTS == 2 else other_rng
        other = teach.targets(ids, qp, qv, ahead)
        teach.plans, teach.rng = saved, rs
    tgt = teach.targets(ids, qp, qv, ahead)
    if t % 10 == 5:
        spread.append(np.abs(spec.pose_action(tgt) - spec.pose_action(other)).mean())
    real.step(tgt, cfg.substeps)
    frame += 1
    st = real.body_state(); r = ref(frame)
    fell |= fallen(st, heights, cfg.contact_tolerance)
    placed = teach.anchor.apply(ids, r.body_pos)
    perr.append(np.linalg.norm(local(st.body_pos) - local(placed), axis=-1).mean(-1))
    werr.append(np.linalg.norm(st.body_pos - placed, axis=-1).mean(-1))
    if t % 30 == 29:
        print(f"t={t+1:3d} pose {np.mean(perr[-30:]):.3f} world {np.mean(werr[-30:]):.3f} fell {int(fell.sum())} "
              f"pelvis {np.round(st.body_pos[:, 0, 2], 2)} ref {r.body_pos[0, 0, 2]:.2f} ({time.time()-t0:.0f}s)", flush=True)
print(f"{name} {COST} S{S} H{H} sig{SIG} it{IT} wv{WV} wh{WH} knots{KNOTS} ww{WW} F0={F0}: fell {int(fell.sum())}/{N}, "
      f"pose err {np.mean(perr):.3f} m, world err {np.mean(werr):.3f} m, "
      f"two searches from one state differ by {np.mean(spread):.4f} (mean |action|), {time.time()-t0:.0f}s")

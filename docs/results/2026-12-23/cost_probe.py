"""Session 25 probe: the sampling teacher (llc/mpc.py) with another plan cost, on a clip from its
reference state at frame F0, N bodies, T steps (then the clip's last frame held).

COST = world: the module's (world body positions against the anchored clip, pelvis height 4x).
COST = pose: llc/mpc.py's pose_cost (what `local` became).
COST = local: the pose seen from the pelvis in the heading frame (invariant to where the body has
drifted and how it has turned), the pelvis height 4x, the pelvis's horizontal velocity in the heading
frame against the clip's (weight WV per (m/s)^2) and the heading error (weight WH per rad^2).
Prints per second the pose error (local, m), the world error, falls, and the pelvis heights.
    python docs/results/2026-12-23/cost_probe.py LIB CLIP COST T N [F0 [SAMPLES HORIZON SIGMA ITERS [WV WH [KNOTS]]]]
F0 = -1: body i starts at i/N of the clip. KNOTS = 2: each plan's offset goes linearly from one random offset to another over the horizon."""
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
WW = float(os.environ.get("WW", "0"))  # local: weight of the world pelvis position error (m^2) on the floor
k = list(lib.names).index(name); dt = 1 / 30


def local(pos):
    """(n, 15, 3) positions -> relative to the pelvis in its heading frame, and the heading."""
    hd = heading_of(pos)
    r = axis_rotation("z", -hd)
    return np.einsum("nij,nbj->nbi", r, pos - pos[:, :1]), hd


def heading_of(pos):
    """Heading from the hips (bodies of the two thighs): their left-right axis turned by -90 deg."""
    lr = pos[:, spec.BODY_NAMES.index("left_thigh")] - pos[:, spec.BODY_NAMES.index("right_thigh")]
    return np.arctan2(lr[:, 1], lr[:, 0]) - np.pi / 2


def local_cost(pos, vel, ref_pos, ref_vel):
    lp, hd = local(pos)
    lr, hr = local(ref_pos)
    c = ((lp - lr) ** 2).sum(-1).mean(-1) + mpc.HEIGHT_WEIGHT * (pos[:, 0, 2] - ref_pos[:, 0, 2]) ** 2
    rv = lambda v, h: np.einsum("nij,nj->ni", axis_rotation("z", -h), v)[:, :2]
    c += WV * ((rv(vel, hd) - rv(ref_vel, hr)) ** 2).sum(-1)
    dh = np.angle(np.exp(1j * (hd - hr)))
    return c + WH * dh ** 2 + WW * ((pos[:, 0, :2] - ref_pos[:, 0, :2]) ** 2).sum(-1)


LABEL = os.environ.get("LABEL", "best")  # "elite": the label (and carried plan) is the last round's best quarter's mean


class Teacher(SamplingTeacher):
    def _chunk(self, ids, qpos, qvel, ref, rows):
        if KNOTS == 1 and LABEL == "best":
            return super()._chunk(ids, qpos, qvel, ref, rows)
        g, kk = self.gains, len(ids)
        s = g.samples
        refs = [ref(ids, h) for h in range(-1, g.horizon + 1)]
        refs = [(np.repeat(d, s, 0), np.repeat(self.anchor.apply(ids, p), s, 0)) for d, p in refs]
        centre, sigma = self.plans[ids], g.sigma
        best, best_cost = centre, np.full(kk, np.inf)
        w = np.linspace(0, 1, g.horizon)[None, None, :, None]
        for _ in range(g.iterations):
            o0 = self.rng.standard_normal((kk, s, 1, spec.NUM_DOFS)) * sigma
            o1 = self.rng.standard_normal((kk, s, 1, spec.NUM_DOFS)) * sigma if KNOTS == 2 else o0
            offsets = (1 - w) * o0 + w * o1
            offsets[:, 0] = 0.0
            plans = centre[:, None] + offsets
            cost = self._rollouts(kk, qpos, qvel, plans, refs).reshape(kk, s)
            order = np.argsort(cost, 1)
            top = plans[np.arange(kk), order[:, 0]]
            better = cost[np.arange(kk), order[:, 0]] < best_cost
            best = np.where(better[:, None, None], top, best)
            best_cost = np.minimum(best_cost, cost[np.arange(kk), order[:, 0]])
            centre = plans[np.arange(kk)[:, None], order[:, : max(1, s // 4)]].mean(1)
            sigma = sigma * 0.5
        if LABEL == "elite":
            best = centre
        self.plans[ids] = np.concatenate([best[:, 1:], best[:, -1:]], 1)
        return np.clip(refs[1][0][::s] + best[:, 0], spec.DOF_LOWER, spec.DOF_UPPER)

    def _rollouts(self, k, qpos, qvel, plans, refs):
        if COST in ("world", "pose"):  # the module's own costs
            return super()._rollouts(k, qpos, qvel, plans, refs)
        s = self.gains.samples
        sim = self._sim(k)
        sim.set_state(np.arange(k * s), np.repeat(qpos, s, 0), np.repeat(qvel, s, 0))
        cost = np.zeros(k * s)
        for h, (dof, pos) in enumerate(refs):
            sim.step(np.clip(dof + plans[:, :, h].reshape(k * s, -1), spec.DOF_LOWER, spec.DOF_UPPER), self.substeps)
            st = sim.body_state()
            nxt = refs[min(h + 1, len(refs) - 1)][1] if h + 1 < len(refs) else pos
            prv = refs[h - 1][1] if h > 0 else pos
            span = (min(h + 1, len(refs) - 1) - max(h - 1, 0)) * dt or dt
            ref_vel = (nxt[:, 0] - prv[:, 0]) / span
            c = local_cost(st.body_pos, st.body_lin_vel[:, 0], pos, ref_vel)
            cost += c * (1.0 + mpc.FALL_COST * fallen(st, self.heights, self.tolerance))
        return cost


cfg = EnvConfig(num_envs=N, num_threads=1); real = MuJoCoBackend(cfg)
heights = termination_heights(cfg)
def ref(f): return lib.state(np.full(len(f), k), np.minimum(f * dt, lib.durations[k]))
starts = (np.arange(N) * lib.durations[k] * 30 / N).astype(int) if F0 < 0 else np.full(N, F0)
q0, v0 = qpos_qvel_from_state(ref(starts))
real.set_state(np.arange(N), q0, v0)
teach = Teacher(cfg, N, SamplingGains(S, H, SIG, IT, cost="pose" if COST == "pose" else "world"), np.random.default_rng(0), capacity=8)
frame = starts.copy(); ids = np.arange(N)
st = real.body_state(); r0 = ref(frame)
teach.anchor.set(ids, st.body_pos[:, 0], st.body_rot[:, 0], r0.root_pos, quat_to_matrix(r0.root_quat))
fell = np.zeros(N, bool); perr, werr, spread = [], [], []; t0 = time.time()
for t in range(T):
    qp, qv = real.qpos_qvel()
    def ahead(ids_, h): s_ = ref(frame[ids_] + 1 + h); return s_.dof_pos, s_.body_pos
    if t % 10 == 5:
        saved, rs = teach.plans.copy(), teach.rng
        teach.rng = np.random.default_rng(1000 + t)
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
    perr.append(np.linalg.norm(local(st.body_pos)[0] - local(placed)[0], axis=-1).mean(-1))
    werr.append(np.linalg.norm(st.body_pos - placed, axis=-1).mean(-1))
    if t % 30 == 29:
        print(f"t={t+1:3d} pose {np.mean(perr[-30:]):.3f} world {np.mean(werr[-30:]):.3f} fell {int(fell.sum())} "
              f"pelvis {np.round(st.body_pos[:, 0, 2], 2)} ref {r.body_pos[0, 0, 2]:.2f} ({time.time()-t0:.0f}s)", flush=True)
print(f"{name} {COST} S{S} H{H} sig{SIG} it{IT} wv{WV} wh{WH} knots{KNOTS} ww{WW} F0={F0}: fell {int(fell.sum())}/{N}, "
      f"pose err {np.mean(perr):.3f} m, world err {np.mean(werr):.3f} m, "
      f"label {LABEL}: two searches from one state differ by {np.mean(spread):.4f} (mean |action|), {time.time()-t0:.0f}s")

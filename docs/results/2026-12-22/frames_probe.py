"""Session 19 probe (docs/results/2026-12-22): the sampling teacher centred on a table of PD-target
offsets per walk frame, learned from its own best plans (each moves the rows it covers toward it by
ALPHA), instead of a plan carried per body. N bodies start at random frames of the walk's first half
(from the reference state) and restart so when they fall or reach the clip's end; PASSES passes of the
clip's length. With SEARCH 0 the spread is 0: the clip's targets plus the (loaded) table alone.
Writes the table to runs/ilc_table_a{ALPHA}_s{SEARCH}.npy. Reads runs/lib6 (`anyskill retarget motions/default --out runs/lib6`).
    python docs/results/2026-12-22/frames_probe.py PASSES ALPHA N [TABLE.npy|-] [SEARCH]"""
import sys, time, numpy as np
from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import MuJoCoBackend
from anyskill_cli.envs.base import fallen, termination_heights
from anyskill_cli.envs.observations import qpos_qvel_from_state
from anyskill_cli.geometry.rotations import quat_to_matrix
from anyskill_cli.humanoid import spec
from anyskill_cli.llc.mpc import SamplingGains, SamplingTeacher
lib_dir = "runs/lib6"
from anyskill_cli.motion.library import MotionLibrary
lib = MotionLibrary.load(lib_dir)
PASSES, ALPHA, N = int(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
LOAD = sys.argv[4] if len(sys.argv) > 4 and sys.argv[4] != "-" else None
SEARCH = int(sys.argv[5]) if len(sys.argv) > 5 else 1
k = list(lib.names).index("walk"); dt = 1 / 30; F = int(lib.num_frames[k])
H = 15
table = np.load(LOAD) if LOAD else np.zeros((F + H + 1, spec.NUM_DOFS))
cfg = EnvConfig(num_envs=N, num_threads=1); real = MuJoCoBackend(cfg); heights = termination_heights(cfg)
teach = SamplingTeacher(cfg, N, SamplingGains(16, H, 0.15 if SEARCH else 0.0, 2), np.random.default_rng(0))
def ref(f): return lib.state(np.full(len(f), k), np.minimum(f * dt, lib.durations[k]))
ids = np.arange(N)
rng = np.random.default_rng(1)
def restart(which):
    f0 = rng.integers(0, F // 2, len(which)) if len(which) < N or True else np.zeros(len(which), int)
    q, v = qpos_qvel_from_state(ref(f0)); real.set_state(which, q, v); frame[which] = f0
    st = real.body_state(); r = ref(f0)
    teach.anchor.set(which, st.body_pos[which, 0], st.body_rot[which, 0], r.root_pos, quat_to_matrix(r.root_quat))
frame = np.zeros(N, int); restart(ids)
falls = 0; steps = 0; t0 = time.time(); errs = []
for p in range(PASSES):
    pf = 0
    for t in range(F):
        qp, qv = real.qpos_qvel()
        teach.plans[:] = table[frame[:, None] + 1 + np.arange(H)[None, :]]
        def ahead(ids_, h): s_ = ref(frame[ids_] + 1 + h); return s_.dof_pos, s_.body_pos
        tgt = teach.targets(ids, qp, qv, ahead)
        best = np.concatenate([(tgt - ref(frame + 1).dof_pos)[:, None], teach.plans[:, :-1]], 1)  # (N, H, 28)
        if ALPHA:
            rows = frame[:, None] + 1 + np.arange(H)[None, :]
            upd = np.zeros_like(table); cnt = np.zeros(len(table))
            np.add.at(upd, rows.reshape(-1), best.reshape(-1, spec.NUM_DOFS)); np.add.at(cnt, rows.reshape(-1), 1)
            m = cnt > 0
            table[m] += ALPHA * (upd[m] / cnt[m, None] - table[m])
        real.step(tgt, 4); frame += 1; steps += N
        st = real.body_state(); r = ref(frame)
        errs.append(np.linalg.norm(st.body_pos - teach.anchor.apply(ids, r.body_pos), axis=-1).mean(-1))
        f = fallen(st, heights, 0.02) | (frame >= F - 1)
        nf = int((fallen(st, heights, 0.02)).sum()); falls += nf; pf += nf
        if f.any():
            restart(np.flatnonzero(f))
    print(f"pass {p}: falls {pf} (per 1k steps {pf / (F * N) * 1000:.1f}), err {np.mean(errs[-F:]):.3f}, |table| {np.abs(table).mean():.3f} ({time.time() - t0:.0f}s)", flush=True)
np.save(f"runs/ilc_table_a{ALPHA}_s{SEARCH}.npy", table)

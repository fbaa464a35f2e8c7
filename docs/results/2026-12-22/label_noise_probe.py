"""Session 20 probe (docs/results/2026-12-22): how much of a sampling-teacher label is the search's
own randomness? N bodies walk the walk under the teacher (from random frames of its first half, from
the clip's state) for STEPS steps; every 5th step each body's state is labelled a second time from
the same carried plan with other random draws. Prints the mean squared difference of the two labels
in action units (twice the label noise's variance), against the labels' own variance over states.
With CENTRE "frames" the search starts from a table of offsets per walk frame that it learns as it
goes (`teacher_sampling_centre`), the second labelling from the same table.
    python docs/results/2026-12-22/label_noise_probe.py N STEPS [ITERATIONS] [SAMPLES] [CENTRE]"""
import sys

import numpy as np

from anyskill_cli.envs.base import fallen, termination_heights
from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import MuJoCoBackend
from anyskill_cli.envs.observations import qpos_qvel_from_state
from anyskill_cli.geometry.rotations import quat_to_matrix
from anyskill_cli.humanoid import spec
from anyskill_cli.llc.mpc import SamplingGains, SamplingTeacher
from anyskill_cli.motion.library import MotionLibrary

N, STEPS = int(sys.argv[1]), int(sys.argv[2])
ITER = int(sys.argv[3]) if len(sys.argv) > 3 else 2
SAMPLES = int(sys.argv[4]) if len(sys.argv) > 4 else 16
CENTRE = sys.argv[5] if len(sys.argv) > 5 else "carried"
lib = MotionLibrary.load("runs/lib_walk")
k = list(lib.names).index("walk")
dt = 1 / 30
F = int(lib.num_frames[k])
cfg = EnvConfig(num_envs=N, num_threads=1)
real = MuJoCoBackend(cfg)
heights = termination_heights(cfg)
teach = SamplingTeacher(cfg, N, SamplingGains(SAMPLES, 15, 0.15, ITER, CENTRE), np.random.default_rng(0),
                        num_rows=F)
ids = np.arange(N)
rng = np.random.default_rng(1)
frame = rng.integers(0, F // 2, N)


def ref(f):
    return lib.state(np.full(len(f), k), np.minimum(f * dt, lib.durations[k]))


def place(which):
    q, v = qpos_qvel_from_state(ref(frame[which]))
    real.set_state(which, q, v)
    st, r = real.body_state(), ref(frame[which])
    teach.forget(which)
    teach.anchor.set(which, st.body_pos[which, 0], st.body_rot[which, 0], r.root_pos, quat_to_matrix(r.root_quat))


def ahead(i, h):
    s = ref(frame[i] + 1 + h)
    return s.dof_pos, s.body_pos


place(ids)
diffs, labels = [], []
for t in range(STEPS):
    qp, qv = real.qpos_qvel()
    carried, table = teach.plans.copy(), teach.table.copy()
    rows = np.minimum(frame[:, None] + 1 + np.arange(15)[None, :], F - 1)
    a = teach.targets(ids, qp, qv, ahead, rows)
    if t % 5 == 0:
        after = teach.plans.copy(), teach.table.copy()
        teach.plans[:], teach.table[:] = carried, table
        b = teach.targets(ids, qp, qv, ahead, rows)
        teach.plans[:], teach.table[:] = after
        diffs.append(((spec.pose_action(a) - spec.pose_action(b)) ** 2).mean(-1))
    labels.append(spec.pose_action(a))
    real.step(a, 4)
    frame += 1
    down = np.flatnonzero(fallen(real.body_state(), heights, 0.02) | (frame >= F - 1))
    if len(down):
        frame[down] = rng.integers(0, F // 2, len(down))
        place(down)
lab = np.concatenate(labels)
print(f"{CENTRE}, iterations {ITER}, samples {SAMPLES}: two labels of one state differ by {np.mean(diffs):.5f} (mean square, "
      f"action units); the labels' variance over states {lab.var(0).mean():.5f}")

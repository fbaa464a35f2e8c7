"""MuJoCo backend: N MjData over one MjModel, stepped by a thread pool (MuJoCo releases the GIL).

Physics: anyskill_cli/assets/humanoid.xml at 120 Hz, `implicitfast`, PD inside the engine
(position actuators with kp and joint damping kd from spec, the actuators force-limited to the torque
limits; see humanoid/mjcf.py for why kd is joint damping). A control step sets
ctrl once and runs `substeps` physics steps.

Why a thread pool and not `mujoco.rollout`: both reach about 1.7x with 2 threads on this model
(measured on 2 cores: rollout 1 -> 2 threads 17.4k -> 29.7k steps/s, pool 16.4k -> 28.9k), but the
pool keeps each MjData alive between control steps, so the solver warm start carries over and the
kinematics MuJoCo already computed can be read back. Each physics step is split as
mj_step2 (actuation, constraints, integration) followed by mj_step1 (kinematics, collision and
velocities of the new state): the same work as mj_step, but afterwards xpos, xmat and cvel describe
the current state, so observations need no numpy forward kinematics and no extra mj_forward.
What a thread does per env besides physics holds the GIL, so it is kept to a few copies: ctrl in,
the divergence warning and six arrays (qpos, qvel, xpos, xmat, cvel, subtree_com) out, through
numpy views of each MjData made once (the bindings build a new view on every attribute access,
which costs more than the copy). Torques are read from the MjData only when asked.

Solver settings (chosen with `anyskill crosscheck` on the retargeted walk / wave / bow clips and
`anyskill bench sim`): Newton, 10 iterations, 10 line-search iterations, the file's defaults.
Newton with 50 iterations gives identical cross-check figures (mean body error 1.199 m over the
three 4 s clips, the same fall times), so 10 is converged; CG with 10 iterations drifts further
(1.263 m, wave and bow lost 0.3 s and 0.13 s earlier) and PGS with 50 iterations lands in between
(1.206 m) at a higher cost. These are EnvConfig fields (mj_solver, mj_iterations,
mj_ls_iterations) applied to model.opt at load time.
"""

from __future__ import annotations

import itertools
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from anyskill_cli.envs import observations as O
from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.humanoid import spec

_SOLVERS = {"pgs": 0, "cg": 1, "newton": 2}
_PARENTS_OF_JOINTS = spec.PARENTS[O.JOINT_BODY_IDS]


def asset_path() -> str:
    from anyskill_cli.humanoid.mjcf import ASSET

    return str(ASSET)


def load_model(cfg: EnvConfig | None = None):
    """The humanoid MjModel with the config's time step and solver settings."""
    import mujoco

    cfg = cfg or EnvConfig()
    model = mujoco.MjModel.from_xml_path(asset_path())
    model.opt.timestep = cfg.physics_dt
    model.opt.solver = _SOLVERS[cfg.mj_solver]
    model.opt.iterations = cfg.mj_iterations
    model.opt.ls_iterations = cfg.mj_ls_iterations
    return model


def default_threads(n: int, requested: int = 0) -> int:
    return max(1, min(n, requested or os.cpu_count() or 1))


class MuJoCoBackend:
    """Steps N humanoids; keeps their state and MuJoCo's kinematics in (N, ...) arrays."""

    def __init__(self, cfg: EnvConfig):
        import mujoco

        self._mj = mujoco
        self.num_envs = n = cfg.num_envs
        self.model = load_model(cfg)
        self.datas = [mujoco.MjData(self.model) for _ in range(n)]
        self.num_threads = default_threads(n, cfg.num_threads)
        bounds = np.linspace(0, n, self.num_threads + 1).round().astype(int)
        self._chunks = [(int(lo), int(hi)) for lo, hi in zip(bounds[:-1], bounds[1:]) if hi > lo]
        self._pool = ThreadPoolExecutor(self.num_threads) if self.num_threads > 1 else None
        nb = spec.NUM_BODIES
        self.qpos = np.zeros((n, O.NQ))
        self.qvel = np.zeros((n, O.NV))
        self._xpos = np.zeros((n, nb, 3))
        self._xmat = np.zeros((n, nb, 9))
        self._cvel = np.zeros((n, nb, 6))
        self._com = np.zeros((n, 3))
        # MuJoCo resets a diverging MjData to the model's default state and counts a warning;
        # such envs are flagged so the env terminates them instead of trusting the teleport.
        self.unstable = np.zeros(n, dtype=bool)
        self._badqacc = int(mujoco.mjtWarning.mjWARN_BADQACC)
        # Views into each MjData and into row i of the (N, ...) arrays, made once: building a view
        # through the bindings costs more than the copy, and these copies run under the GIL.
        self._ctrl = [d.ctrl for d in self.datas]
        self._warnings = [d.warning.number for d in self.datas]
        self._copies = [
            tuple(zip((self.qpos[i], self.qvel[i], self._xpos[i], self._xmat[i], self._cvel[i], self._com[i]),
                      (d.qpos, d.qvel, d.xpos[1:], d.xmat[1:], d.cvel[1:], d.subtree_com[1])))
            for i, d in enumerate(self.datas)
        ]
        for i, d in enumerate(self.datas):
            mujoco.mj_step1(self.model, d)
            self._read(i)

    def _read(self, i: int) -> None:
        for dst, src in self._copies[i]:
            dst[...] = src

    def _map(self, fn) -> None:
        """fn(lo, hi) over the env ranges of the threads; the calling thread takes the first range."""
        if self._pool is None:
            fn(0, self.num_envs)
            return
        futures = [self._pool.submit(fn, lo, hi) for lo, hi in self._chunks[1:]]
        fn(*self._chunks[0])
        for f in futures:
            f.result()

    def step(self, targets: np.ndarray, substeps: int) -> None:
        mj = self._mj
        m, datas, step1, step2, bad = self.model, self.datas, mj.mj_step1, mj.mj_step2, self._badqacc
        ctrl, warnings, unstable, read = self._ctrl, self._warnings, self.unstable, self._read
        middle = substeps - 1

        # Threads take envs one at a time from a shared counter (next() on it is atomic under the
        # GIL) rather than fixed halves: a character lying on the floor has many contacts and
        # costs several times a standing one, and with fixed halves one thread would wait.
        order = itertools.count()
        n = self.num_envs

        def work(*_chunk: int) -> None:  # every thread runs this; the counter hands out the envs
            while (i := next(order)) < n:
                d = datas[i]
                ctrl[i][...] = targets[i]
                # (step2 step1) x substeps, regrouped as step2, mj_step x (substeps - 1), step1:
                # the same sequence of stages, but the middle ones run as mj_step, which scales
                # better across threads (measured 2.0x vs 1.55x on 2 cores).
                step2(m, d)
                if middle > 0:
                    mj.mj_step(m, d, middle)
                step1(m, d)
                unstable[i] = warnings[i][bad] > 0
                read(i)

        self._map(work)

    def set_state(self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> None:
        mj = self._mj
        ids = np.asarray(ids)

        def work(ks: np.ndarray) -> None:
            for k in ks:
                i = ids[k]
                d = self.datas[i]
                mj.mj_resetData(self.model, d)
                d.qpos[:] = qpos[k]
                d.qvel[:] = qvel[k]
                mj.mj_step1(self.model, d)
                self.unstable[i] = False
                self._read(i)

        if self._pool is None or len(ids) < 8:
            work(np.arange(len(ids)))
        else:  # many resets at once (start of training, fall-state collection): use the threads
            half = len(ids) // 2
            future = self._pool.submit(work, np.arange(half, len(ids)))
            work(np.arange(half))
            future.result()

    def get_state(self) -> dict[str, np.ndarray]:
        """Everything the next step depends on (MuJoCo's integration state incl. warm start)."""
        mj = self._mj
        what = mj.mjtState.mjSTATE_INTEGRATION
        size = mj.mj_stateSize(self.model, what)
        out = np.zeros((self.num_envs, size))
        for i, d in enumerate(self.datas):
            mj.mj_getState(self.model, d, out[i], what)
        return {"physics": out, "unstable": self.unstable.copy()}

    def restore_state(self, state: dict[str, np.ndarray]) -> None:
        mj = self._mj
        what = mj.mjtState.mjSTATE_INTEGRATION
        for i, d in enumerate(self.datas):
            mj.mj_setState(self.model, d, np.asarray(state["physics"][i], dtype=np.float64), what)
            mj.mj_step1(self.model, d)  # derived quantities of the restored state, as after a step
            self._read(i)
        self.unstable[:] = state["unstable"]

    def qpos_qvel(self) -> tuple[np.ndarray, np.ndarray]:
        return self.qpos.copy(), self.qvel.copy()

    def torques(self) -> np.ndarray:
        """Actuator torques (N, 28) of the last physics step (PD = kp actuator + kd joint damping).

        Read from the MjData when asked: nothing changes them between steps, resets and restores.
        """
        return np.stack([d.actuator_force + d.qfrc_damper[6:] for d in self.datas])

    def body_state(self, ids: np.ndarray | None = None) -> O.BodyState:
        """Body states of all envs or of `ids`, as new arrays (later steps do not change them)."""
        sel = slice(None) if ids is None else ids
        pos = self._xpos[sel].copy()
        rot = self._xmat[sel].reshape(pos.shape[0], spec.NUM_BODIES, 3, 3)  # a copy where ids select
        if ids is None:
            rot = rot.copy()
        cvel = self._cvel[sel]
        ang = cvel[..., :3].copy()
        # cvel is the spatial velocity at the subtree centre of mass; move it to each body origin:
        # lin = v + ang x (pos - com), the cross product written out (np.cross costs 4x more here).
        r = pos - self._com[sel][:, None]
        lin = cvel[..., 3:].copy()
        lin[..., 0] += ang[..., 1] * r[..., 2] - ang[..., 2] * r[..., 1]
        lin[..., 1] += ang[..., 2] * r[..., 0] - ang[..., 0] * r[..., 2]
        lin[..., 2] += ang[..., 0] * r[..., 1] - ang[..., 1] * r[..., 0]
        rp = rot[:, _PARENTS_OF_JOINTS]
        joint_rot = np.swapaxes(rp, -1, -2) @ rot[:, O.JOINT_BODY_IDS]
        return O.BodyState(pos, rot, lin, ang, joint_rot, self.qpos[sel, 7:].copy(), self.qvel[sel, 6:].copy())

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None


def make_mujoco_env(cfg: EnvConfig, motion_lib=None):
    from anyskill_cli.envs.base import HumanoidVecEnv

    env = HumanoidVecEnv(cfg, MuJoCoBackend(cfg), motion_lib)
    env.model = env.backend.model
    return env

"""PyBullet backend: the same interface, model file, PD gains, limits and observation functions.

Model: `pybullet.loadMJCF` of anyskill_cli/assets/humanoid.xml. PyBullet's MJCF importer ignores
the per-geom `mass` attributes (it uses density 1000), misplaces the centre of mass of bodies whose
geoms are offset (head, torso, feet) and computes wrong capsule inertias. So before loading, each
body gets an explicit <inertial> element with the mass, centre of mass and principal inertia that
MuJoCo compiled from the same file, and after loading the link inertias are set again with
changeDynamics. Joints map one to one (same names, order, axes, zero and sign); the link frames
equal MuJoCo's body frames; parent-child collisions are filtered as in MuJoCo. PyBullet has no joint
armature (MuJoCo: 0.015 on every hinge), the one modelling difference left.

PD: POSITION_CONTROL, the motor solved inside the constraint solver together with the contacts, so
it is implicit like MuJoCo's position actuators. Bullet's motor drives the joint velocity to
    v' = v + Kp (q* - q) / h - Kd v            (h = the internal time step)
while an implicit PD with gains kp, kd on a joint of effective inertia I gives
    v' = (v + h kp / I (q* - q)) / (1 + h kd / I),
so positionGain = h^2 kp / (I + h kd) and velocityGain = h kd / (I + h kd), with I = 1 / (M^-1)_ii
of the standing pose (MuJoCo's mass matrix without armature), and force = the torque limit. An
explicit torque PD per step is not an option here: the ankle-roll inertia is about 1.4e-3 kg m^2, so
kd h / I is far above 2 at any affordable step and the feet oscillate.

Solver settings (chosen with `anyskill crosscheck` on the retargeted walk 07_05, wave and bow
clips, 4 s each): physics_dt 1/120 s with pb_substeps = 1 (the same step as MuJoCo) and 50 solver
iterations. Sweep, mean body-position divergence between the engines: 1 substep 0.36 m, 2 substeps
0.46 m, 4 substeps 0.48 m, 2 substeps with 100 iterations 0.53 m; with one substep both engines
also lose the PD-tracked clips at the same moments (walk 1.37 / 1.43 s, wave 1.87 / 1.87 s), while
finer PyBullet steps keep the wave up and so diverge from MuJoCo at 120 Hz. Finer steps also cost
2-4x. (Pure PD tracking cannot balance a walk in either engine; the divergence figure, not the fall
itself, is what the cross-check watches.)

Each env is its own PyBullet client (an isolated world with its own floor); PyBullet holds the GIL,
so this backend runs on one core.
"""

from __future__ import annotations

import contextlib
import os
import re
import tempfile

import numpy as np

from anyskill_cli.envs import observations as O
from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import asset_path, load_model
from anyskill_cli.geometry.rotations import matrix_to_quat, quat_to_matrix
from anyskill_cli.humanoid import spec

GRAVITY = -9.81


@contextlib.contextmanager
def _quiet():
    """Silence PyBullet's C-level prints (importer warnings) while loading."""
    fd = os.dup(1)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        try:
            yield
        finally:
            os.dup2(fd, 1)
            os.close(fd)


def _fmt(v) -> str:
    return " ".join(f"{float(x):.9g}" for x in np.ravel(v))


def patched_mjcf(model) -> str:
    """The asset with MuJoCo's compiled inertial properties written out as <inertial> elements."""
    text = open(asset_path()).read()

    def add(match: re.Match) -> str:
        b = spec.BODY_NAMES.index(match.group(1)) + 1
        return match.group(0) + (
            f'\n<inertial pos="{_fmt(model.body_ipos[b])}" quat="{_fmt(model.body_iquat[b])}" '
            f'mass="{model.body_mass[b]:.9g}" diaginertia="{_fmt(model.body_inertia[b])}"/>'
        )

    patched = re.sub(r'<body name="(\w+)"[^>]*>', add, text)
    fd, path = tempfile.mkstemp(prefix="anyskill_pybullet_", suffix=".xml")
    with os.fdopen(fd, "w") as fh:
        fh.write(patched)
    return path


def effective_inertia() -> np.ndarray:
    """1 / (M^-1)_ii (28,) for the hinges in the standing pose, without armature."""
    import mujoco

    m = load_model()
    m.dof_armature[:] = 0.0
    d = mujoco.MjData(m)
    d.qpos[2] = spec.SPAWN_HEIGHT
    mujoco.mj_forward(m, d)
    full = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, full)
    return 1.0 / np.diag(np.linalg.inv(full))[6:]


def pd_gains(h: float, inertia: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(positionGain, velocityGain) of Bullet's motor that match an implicit PD (kp, kd) at step h."""
    denom = inertia + h * spec.DOF_KD
    return h * h * spec.DOF_KP / denom, h * spec.DOF_KD / denom


class PyBulletBackend:
    def __init__(self, cfg: EnvConfig):
        import pybullet
        from pybullet_utils.bullet_client import BulletClient

        self._pb = pybullet
        self.num_envs = cfg.num_envs
        mj_model = load_model(cfg)
        path = patched_mjcf(mj_model)
        h = cfg.physics_dt / cfg.pb_substeps
        kp, kd = pd_gains(h, effective_inertia())
        self._kp, self._kd = list(kp), list(kd)
        self._force = list(spec.DOF_TORQUE)
        self.clients, self.bodies = [], []
        try:
            for _ in range(cfg.num_envs):
                with _quiet():
                    c = BulletClient(connection_mode=pybullet.DIRECT)
                c.setPhysicsEngineParameter(
                    fixedTimeStep=cfg.physics_dt, numSubSteps=cfg.pb_substeps, numSolverIterations=cfg.pb_solver_iterations
                )
                c.setGravity(0, 0, GRAVITY)
                with _quiet():
                    ids = c.loadMJCF(path, flags=pybullet.URDF_USE_SELF_COLLISION)
                self.clients.append(c)
                self.bodies.append(ids[1])
        finally:
            os.unlink(path)
        self._setup_links(mj_model)
        self._ipos = np.asarray(mj_model.body_ipos[1])
        self._iquat = np.asarray(mj_model.body_iquat[1])
        self.qpos = np.zeros((cfg.num_envs, O.NQ))
        self.qvel = np.zeros((cfg.num_envs, O.NV))
        self._tau = np.zeros((cfg.num_envs, spec.NUM_DOFS))
        for i in range(cfg.num_envs):
            self._read(i)

    def _setup_links(self, mj_model) -> None:
        c, b = self.clients[0], self.bodies[0]
        names = {}
        joints = []
        for j in range(c.getNumJoints(b)):
            info = c.getJointInfo(b, j)
            names[info[12].decode()] = j
            if info[2] == self._pb.JOINT_REVOLUTE:
                joints.append((info[1].decode(), j))
        if [n for n, _ in joints] != list(spec.DOF_NAMES):
            raise RuntimeError("PyBullet's joints differ from the humanoid's DoF table; regenerate the asset")
        self.joint_ids = [j for _, j in joints]
        self.link_ids = [-1] + [names[n] for n in spec.BODY_NAMES[1:]]
        for c, b in zip(self.clients, self.bodies):
            for k, link in enumerate(self.link_ids):
                c.changeDynamics(b, link, localInertiaDiagonal=list(mj_model.body_inertia[k + 1]), lateralFriction=1.0)
            c.changeDynamics(0, -1, lateralFriction=1.0)
            for k in range(1, spec.NUM_BODIES):  # MuJoCo never collides a body with its parent
                c.setCollisionFilterPair(b, b, self.link_ids[k], self.link_ids[spec.PARENTS[k]], 0)
            c.setJointMotorControlArray(b, self.joint_ids, self._pb.VELOCITY_CONTROL, forces=[0.0] * spec.NUM_DOFS)

    def _read(self, i: int) -> None:
        c, b = self.clients[i], self.bodies[i]
        com, orn = c.getBasePositionAndOrientation(b)
        lin, ang = c.getBaseVelocity(b)
        # The base pose PyBullet reports is the inertial frame's; move it to the pelvis origin.
        r_com = quat_to_matrix(np.array([orn[3], orn[0], orn[1], orn[2]]))
        r_i = quat_to_matrix(self._iquat)
        rot = r_com @ r_i.T
        origin = np.asarray(com) - rot @ self._ipos
        w = np.asarray(ang)
        v = np.asarray(lin) + np.cross(w, origin - np.asarray(com))
        js = c.getJointStates(b, self.joint_ids)
        self.qpos[i, :3] = origin
        self.qpos[i, 3:7] = matrix_to_quat(rot)
        self.qpos[i, 7:] = [s[0] for s in js]
        self.qvel[i, :3] = v
        self.qvel[i, 3:6] = rot.T @ w
        self.qvel[i, 6:] = [s[1] for s in js]
        self._tau[i] = [s[3] for s in js]

    def step(self, targets: np.ndarray, substeps: int) -> None:
        pos_ctrl = self._pb.POSITION_CONTROL
        for i, (c, b) in enumerate(zip(self.clients, self.bodies)):
            c.setJointMotorControlArray(
                b, self.joint_ids, pos_ctrl, targetPositions=list(targets[i]), targetVelocities=[0.0] * spec.NUM_DOFS,
                positionGains=self._kp, velocityGains=self._kd, forces=self._force,
            )
            for _ in range(substeps):
                c.stepSimulation()
            self._read(i)

    def set_state(self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> None:
        for k, i in enumerate(ids):
            c, b = self.clients[i], self.bodies[i]
            rot = quat_to_matrix(qpos[k, 3:7])
            com = qpos[k, :3] + rot @ self._ipos
            qc = matrix_to_quat(rot @ quat_to_matrix(self._iquat))
            c.resetBasePositionAndOrientation(b, com.tolist(), [qc[1], qc[2], qc[3], qc[0]])
            w = rot @ qvel[k, 3:6]
            c.resetBaseVelocity(b, (qvel[k, :3] + np.cross(w, com - qpos[k, :3])).tolist(), w.tolist())
            for j, q, dq in zip(self.joint_ids, qpos[k, 7:], qvel[k, 6:]):
                c.resetJointState(b, j, float(q), float(dq))
            self._read(i)

    def qpos_qvel(self) -> tuple[np.ndarray, np.ndarray]:
        return self.qpos.copy(), self.qvel.copy()

    def torques(self) -> np.ndarray:
        return self._tau.copy()

    def body_state(self, ids: np.ndarray | None = None) -> O.BodyState:
        if ids is None:  # copies: the env keeps a state across the resets that follow a step
            return O.body_state(self.qpos.copy(), self.qvel.copy())
        return O.body_state(self.qpos[ids], self.qvel[ids])

    def close(self) -> None:
        for c in self.clients:
            with contextlib.suppress(Exception):
                c.disconnect()
        self.clients = []


def make_pybullet_env(cfg: EnvConfig, motion_lib=None):
    from anyskill_cli.envs.base import HumanoidVecEnv

    return HumanoidVecEnv(cfg, PyBulletBackend(cfg), motion_lib)

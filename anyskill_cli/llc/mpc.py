"""A sampling teacher for clips the balance teacher cannot perform (walking, jumping).

The balance teacher (llc/balance.py) plays a clip's joint angles as PD targets and moves the ankles
to keep the centre of mass over the feet: enough for standing gestures and squats, not for a walk,
whose balance comes from where the feet land. This teacher is predictive sampling, the simplest
model-predictive controller: at every control step it copies each body's simulator state into
`samples` bodies of a second MuJoCo model, perturbs the clip's PD targets over the next `horizon`
steps by one random offset per plan (plan 0: the previous step's best plan, shifted by a step),
simulates all plans, and scores them by how close their bodies stayed to the clip (`cost`: "world",
body positions in the world; "pose", the pose seen from the pelvis in its heading frame, the
pelvis's horizontal velocity and the heading; either with the pelvis height 4x on top and a fall
10x). With `iterations` > 1 it samples again around the mean of the best quarter, at half the
spread. It applies the first step of the best plan (with `pick = "mean"`, of the mean of the last
round's best quarter: an average of good plans, less at the mercy of one lucky draw) and keeps that
plan as the next step's plan 0 (`centre = "carried"`). With `centre = "frames"` the search starts instead from a table of offsets
per clip frame that every body's best plans teach (each moves the frames it covers toward it by
`rate`): the clip's own feedforward correction, learned while the fit runs, so that the label of a
state depends on the state and the clip frame alone, not on a plan the controller cannot see.
Three centres put a feedback law under the plans, so that the labels are that law's action plus a
correction: "policy", the controller's own targets where it acts, their offset from the clip held
over the horizon; "feedback", the controller itself run in every plan with the plan's offset on its
targets; "balance", the balance teacher's law (ankle and height strategies) run in every plan so.
With `joints` "legs" (or "lower", with the abdomen) the offsets move only the leg joints, where a
standing body's balance is made, and the arms follow the clip or the law: fewer directions for the
same plans to search.
The DAgger fit (llc/teacher.py, `teacher_sampling`) labels the states its rollouts visit with it,
as with the balance teacher.

The clip is followed where the body is: when an env starts a window away from the clip's own
placement (a window drawn without a reset), the clip is moved on the floor and turned about the
vertical so that the window's first frame stands where the body's pelvis stands and faces where it
faces (`Anchor`).

Measured (docs/results/2026-12-22): from the bundled walk's first frame, its PD targets alone fall
in 1.3 s; with 16 plans of 15 steps (0.5 s), offsets of 0.15 rad and 2 iterations, 8 of 8 bodies
walked for 5 s, 11 cm from the clip on average. A 10-step horizon or a single iteration let bodies
fall. It simulates samples x horizon x iterations control steps (480) per step it labels, which is
almost all physics.
On five CMU clips that shift the weight and step (02_05, 02_06, 02_09, 02_10, 13_10; each from 8
starts spread over the clip, 5 s; docs/results/2026-12-23), where the balance teacher fell from 14
of 20 starts within 3 s, 16 plans fell from 5 of 40 starts scored by the world positions and 6 of 40
by the pose (`cost = "pose"`), and kept the pose closer (0.14 m mean error against 0.18 m): the
world cost chases where the clip is, which a body that lags cannot reach within the horizon; the
pose cost lets it lag.
Fitted with the balance law under the plans on the four bundled standing clips and CMU 02_10 (one
seed), labelling the mean of the best quarter (`pick = "mean"`) left 5 held and 10 tracked of 40
rollouts fallen in 10 s against 11 and 13 with the best plan, with retrieval 0.83 against 0.94
(docs/results/2026-12-23, session 27).
With the balance law under the plans, the pose cost and the mean of the best quarter, on the same
five CMU clips for 10 s (8 starts each): a 15-step horizon fell from 28 of 40 starts, a 60-step
(2-s) one from 4, with the pose 0.049 m from the clip's against 0.073 m. Twice the plans or a third
iteration alone changed nothing; plans stepped at half the physics rate fell sooner
(docs/results/2026-12-24).
Taking over a fitted walker after 1.3 s of its drift (16 bodies, 2 s), that teacher let 10 fall;
offsets drawn at 3 knots (`knots`) with twice the spread (0.3 rad) let 5 fall (twice), four times
the plans alone 8 (docs/results/2026-12-24, session 35).
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from anyskill_cli.envs.base import fallen, termination_heights
from anyskill_cli.geometry.rotations import axis_rotation, heading_angle
from anyskill_cli.humanoid import spec
from anyskill_cli.llc.config import SAMPLING_COSTS, SAMPLING_JOINTS, SAMPLING_PICKS

FALL_COST = 10.0  # a plan whose body falls pays its step's cost this many times over
HEIGHT_WEIGHT = 4.0  # the pelvis height error counts this much on top of its share in the positions
VELOCITY_WEIGHT = 0.1  # cost "pose": per (m/s)^2 of the pelvis's horizontal velocity error (heading frame)
HEADING_WEIGHT = 0.1  # cost "pose": per rad^2 of heading error
THIGHS = (spec.BODY_NAMES.index("right_thigh"), spec.BODY_NAMES.index("left_thigh"))


@dataclass(frozen=True)
class SamplingGains:
    samples: int = 16  # plans per body, step and iteration (plan 0: the carried one)
    horizon: int = 15  # control steps each plan is simulated
    sigma: float = 0.15  # rad: spread of a plan's PD-target offset (one offset per plan, all steps)
    iterations: int = 2  # > 1: each further round samples around the mean of the best quarter, spread halved
    centre: str = "carried"  # where each step's search starts: see SamplingTeacher
    rate: float = 0.3  # "frames": how far each best plan moves its frames' offsets toward it
    cost: str = "world"  # how a plan is scored: "world" (tracking_cost) or "pose" (pose_cost)
    joints: str = "all"  # the joints a plan's offsets move: see offset_mask
    pick: str = "best"  # the plan applied and labelled: "best" simulated, or "mean" of the last round's best quarter
    knots: int = 1  # a plan's offset is drawn at this many times spread over the horizon, linear between (1: held)


@dataclass
class Anchor:
    """Per env: the clip is turned by `rot` about the vertical and moved by `shift` on the floor."""

    rot: np.ndarray  # (n, 3, 3)
    shift: np.ndarray  # (n, 3), zero height

    @classmethod
    def identity(cls, n: int) -> "Anchor":
        return cls(np.repeat(np.eye(3)[None], n, 0), np.zeros((n, 3)))

    def set(self, ids: np.ndarray, body_root_pos: np.ndarray, body_root_rot: np.ndarray,
            clip_root_pos: np.ndarray, clip_root_rot: np.ndarray) -> None:
        """Anchor `ids` so that the clip's root (pos, rot) maps onto the body's on the floor."""
        r = axis_rotation("z", heading_angle(body_root_rot) - heading_angle(clip_root_rot))
        moved = np.einsum("nij,nj->ni", r, clip_root_pos)
        self.rot[ids] = r
        self.shift[ids] = np.concatenate([body_root_pos[:, :2] - moved[:, :2], np.zeros((len(ids), 1))], -1)

    def apply(self, ids: np.ndarray, body_pos: np.ndarray) -> np.ndarray:
        """(k, 15, 3) clip body positions of envs `ids`, placed by their anchors."""
        return np.einsum("nij,nbj->nbi", self.rot[ids], body_pos) + self.shift[ids][:, None]


def offset_mask(joints: str) -> np.ndarray:
    """(28,) 1 on the joints a plan's offsets move, 0 elsewhere: "all"; "legs", the hips, knees and
    ankles, where a standing body's balance is made; "lower", those and the abdomen."""
    if joints not in SAMPLING_JOINTS:
        raise ValueError(f"joints must be one of {', '.join(SAMPLING_JOINTS)}")
    parts = {"all": ("",), "legs": ("hip", "knee", "ankle"), "lower": ("hip", "knee", "ankle", "abdomen")}[joints]
    return np.array([any(p in name for p in parts) for name in spec.DOF_NAMES], dtype=np.float64)


def knot_weights(horizon: int, knots: int) -> np.ndarray:
    """(horizon, knots) weights that interpolate values at `knots` times spread evenly from a plan's
    first step to its last linearly onto every step (one knot: the value held throughout)."""
    if knots < 1:
        raise ValueError("knots must be >= 1")
    if knots == 1:
        return np.ones((horizon, 1))
    u = np.linspace(0.0, knots - 1, horizon)
    lo = np.minimum(np.floor(u).astype(int), knots - 2)
    w = np.zeros((horizon, knots))
    w[np.arange(horizon), lo] = 1.0 - (u - lo)
    w[np.arange(horizon), lo + 1] = u - lo
    return w


def tracking_cost(body_pos: np.ndarray, ref_pos: np.ndarray) -> np.ndarray:
    """(n,) mean squared body-position error (m^2) plus the pelvis height's, weighted."""
    d = body_pos - ref_pos
    return (d ** 2).sum(-1).mean(-1) + HEIGHT_WEIGHT * d[:, 0, 2] ** 2


def hip_heading(body_pos: np.ndarray) -> np.ndarray:
    """(n,) heading (rad about the vertical) from body positions (n, 15, 3): the hips' right-to-left
    axis turned a quarter back (a body facing +x has its left hip toward +y)."""
    lr = body_pos[:, THIGHS[1]] - body_pos[:, THIGHS[0]]
    return np.arctan2(lr[:, 1], lr[:, 0]) - np.pi / 2


def pose_cost(body_pos: np.ndarray, pelvis_vel: np.ndarray, ref_pos: np.ndarray, ref_vel: np.ndarray) -> np.ndarray:
    """(n,) cost of body positions (n, 15, 3) and pelvis velocity (n, 3) against the clip's, wherever
    the body stands and whichever way it faces: the mean squared error (m^2) of the positions relative
    to the pelvis in the heading frame, the pelvis height's (weighted), the horizontal pelvis
    velocity's in the heading frame and the heading's (weighted)."""
    hb, hr = hip_heading(body_pos), hip_heading(ref_pos)
    rb, rr = axis_rotation("z", -hb), axis_rotation("z", -hr)
    pose = np.einsum("nij,nbj->nbi", rb, body_pos - body_pos[:, :1])
    want = np.einsum("nij,nbj->nbi", rr, ref_pos - ref_pos[:, :1])
    vel = np.einsum("nij,nj->ni", rb, pelvis_vel)[:, :2] - np.einsum("nij,nj->ni", rr, ref_vel)[:, :2]
    turn = np.angle(np.exp(1j * (hb - hr)))
    return (((pose - want) ** 2).sum(-1).mean(-1) + HEIGHT_WEIGHT * (body_pos[:, 0, 2] - ref_pos[:, 0, 2]) ** 2
            + VELOCITY_WEIGHT * (vel ** 2).sum(-1) + HEADING_WEIGHT * turn ** 2)


class SamplingTeacher:
    """Predictive sampling for up to `capacity` bodies at a time (more are done in chunks).

    Where each step's search starts (`gains.centre`): "carried", each body's best plan of the last
    step shifted by a step (which the controller fitted to the labels cannot see); "frames", a table
    of PD-target offsets per clip frame (`num_rows` rows, a motion library's frames end to end), the
    same for every body: each best plan moves the rows of the frames it covers toward it by `rate`,
    so the table learns the clip's feedforward correction from all bodies and steps, and the labels
    depend on the body's state and its clip frame alone; "policy", the controller's own PD targets
    at the state (`targets`' `own`), their offset from the clip held over the horizon, so that a
    label is the controller's action unless a plan near it scores better (falling back to
    "carried" where no `own` is given); "feedback", the controller itself run in every plan
    (`targets`' `policy`), each plan's offsets added to its PD targets, so that a label is the
    controller's action plus the offset whose closed-loop rollout scores best; "balance", the same
    with the balance teacher's feedback law (llc/balance.py) run in every plan instead of the
    controller, so that a label is the balance teacher's targets plus the best offset."""

    def __init__(self, env_cfg: Any, num_envs: int, gains: SamplingGains, rng: np.random.Generator,
                 capacity: int = 8, num_rows: int = 0):
        if gains.cost not in SAMPLING_COSTS:
            raise ValueError(f"cost must be one of {', '.join(SAMPLING_COSTS)}")
        if gains.pick not in SAMPLING_PICKS:
            raise ValueError(f"pick must be one of {', '.join(SAMPLING_PICKS)}")
        self.gains, self.rng, self.capacity, self.env_cfg = gains, rng, capacity, env_cfg
        self.substeps = env_cfg.substeps
        self._sims: dict[int, Any] = {}  # bodies per chunk -> a MuJoCo model of that many x samples
        self.heights = termination_heights(env_cfg)
        self.tolerance = env_cfg.contact_tolerance
        self.plans = np.zeros((num_envs, gains.horizon, spec.NUM_DOFS))  # carried best plan per env
        self.table = np.zeros((num_rows, spec.NUM_DOFS))  # "frames": offsets per clip frame
        self.anchor = Anchor.identity(num_envs)
        self.mask = offset_mask(gains.joints)
        self.blend = knot_weights(gains.horizon, gains.knots)

    def state_dict(self) -> dict[str, Any]:
        """What a resumed fit needs to go on as before (a round's start forgets every env's plan and
        anchors it again): the random generator and the frame table."""
        import torch

        return {"rng": json.dumps(self.rng.bit_generator.state), "table": torch.from_numpy(self.table.copy())}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.rng.bit_generator.state = json.loads(state["rng"])
        self.table[:] = state["table"].numpy()

    def forget(self, ids: np.ndarray) -> None:
        """Envs that start a new window: no carried plan."""
        self.plans[ids] = 0.0

    def targets(self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray, ref: Any,
                rows: np.ndarray | None = None, own: np.ndarray | None = None, policy: Callable | None = None) -> np.ndarray:
        """PD targets (k, 28) for envs `ids` at states (qpos, qvel) (k rows). `ref(ids, h)` gives the
        clip's (dof_pos (k, 28), body_pos (k, 15, 3)) h + 1 steps ahead of each env's frame (h from -1,
        the frame itself, to the horizon), in the clip's own placement (the anchor moves it here).
        `rows` (k, horizon): the table rows of those frames (needed with centre "frames"). `own`
        (k, 28): the PD targets the controller applies at those states, the search's centre with
        centre "policy" (without it, as in a round where the teacher drives, the carried plan).
        `policy(env_ids, body_state, ref_dof, ref_pos)`: PD targets (m, 28) at simulator states of
        those envs' bodies (m rows) following the clip's (dof_pos, body_pos) of the step, run in
        every plan with centres "feedback" and "balance" (with `own`, its targets at (qpos, qvel))."""
        if self.gains.centre == "frames" and rows is None:
            raise ValueError("centre 'frames' needs the table rows of each env's frames")
        out = np.zeros((len(ids), spec.NUM_DOFS))
        for lo in range(0, len(ids), self.capacity):
            part = slice(lo, min(lo + self.capacity, len(ids)))
            out[part] = self._chunk(ids[part], qpos[part], qvel[part], ref, None if rows is None else rows[part],
                                    None if own is None else own[part], policy)
        return out

    def _sim(self, k: int) -> Any:
        if k not in self._sims:
            from anyskill_cli.envs.mujoco_env import MuJoCoBackend

            self._sims[k] = MuJoCoBackend(dataclasses.replace(self.env_cfg, num_envs=k * self.gains.samples))
        return self._sims[k]

    def _chunk(self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray, ref: Any, rows: np.ndarray | None,
               own: np.ndarray | None, policy: Callable | None = None) -> np.ndarray:
        g, k = self.gains, len(ids)
        s = g.samples
        # the frames from the current one (h = -1) to one past the horizon, for the pelvis velocity
        refs = [ref(ids, h) for h in range(-1, g.horizon + 1)]
        by_frames = g.centre == "frames"
        closed = g.centre in ("feedback", "balance") and own is not None and policy is not None
        if by_frames:
            centre = self.table[rows]
        elif g.centre == "policy" and own is not None:  # the controller's offset from the clip, held
            centre = np.repeat((own - refs[1][0])[:, None], g.horizon, 1)
        elif closed:  # offsets on top of the feedback law's own targets
            centre = np.zeros((k, g.horizon, spec.NUM_DOFS))
        else:
            centre = self.plans[ids]
        refs = [(np.repeat(dof, s, 0), np.repeat(self.anchor.apply(ids, pos), s, 0)) for dof, pos in refs]
        sigma = g.sigma
        best, best_cost = centre, np.full(k, np.inf)
        for _ in range(g.iterations):
            offsets = self.rng.standard_normal((k, s, g.knots, spec.NUM_DOFS)) * (sigma * self.mask)
            offsets[:, 0] = 0.0
            if g.knots > 1:  # (k, s, K, 28) -> (k, s, H, 28)
                offsets = np.einsum("hj,nsjd->nshd", self.blend, offsets)
            plans = centre[:, None] + offsets  # (k, s, H, 28)
            cost = self._rollouts(k, qpos, qvel, plans, refs, (policy, np.repeat(ids, s)) if closed else None).reshape(k, s)
            order = np.argsort(cost, 1)
            top = plans[np.arange(k), order[:, 0]]
            better = cost[np.arange(k), order[:, 0]] < best_cost
            best = np.where(better[:, None, None], top, best)
            best_cost = np.minimum(best_cost, cost[np.arange(k), order[:, 0]])
            elite = order[:, : max(1, s // 4)]
            centre = plans[np.arange(k)[:, None], elite].mean(1)
            sigma = sigma * 0.5
        if g.pick == "mean":
            best = centre
        if by_frames:
            self._learn(rows, best)
        else:
            self.plans[ids] = np.concatenate([best[:, 1:], best[:, -1:]], 1)
        return np.clip((own if closed else refs[1][0][::s]) + best[:, 0], spec.DOF_LOWER, spec.DOF_UPPER)

    def _learn(self, rows: np.ndarray, best: np.ndarray) -> None:
        """Move each table row covered by the best plans (k, H, 28) toward their mean there."""
        flat = rows.reshape(-1)
        total = np.zeros_like(self.table)
        count = np.zeros(len(self.table))
        np.add.at(total, flat, best.reshape(-1, spec.NUM_DOFS))
        np.add.at(count, flat, 1.0)
        hit = count > 0
        self.table[hit] += self.gains.rate * (total[hit] / count[hit, None] - self.table[hit])

    def _rollouts(self, k: int, qpos: np.ndarray, qvel: np.ndarray, plans: np.ndarray, refs: list,
                  closed: tuple[Callable, np.ndarray] | None = None) -> np.ndarray:
        """(k * samples,) cost of each plan simulated from its body's state; `refs` the clip from the
        current frame to one past the horizon. `closed` (policy, env id of each plan's body): the
        plans' offsets are added to the policy's targets at each step instead of the clip's."""
        s = self.gains.samples
        sim = self._sim(k)
        sim.set_state(np.arange(k * s), np.repeat(qpos, s, 0), np.repeat(qvel, s, 0))
        cost = np.zeros(k * s)
        two_steps = 2 * self.env_cfg.control_dt
        st = sim.body_state() if closed is not None else None
        for h in range(self.gains.horizon):
            dof, pos = refs[h + 1]
            if closed is not None:
                dof = closed[0](closed[1], st, dof, pos)
            sim.step(np.clip(dof + plans[:, :, h].reshape(k * s, -1), spec.DOF_LOWER, spec.DOF_UPPER), self.substeps)
            st = sim.body_state()
            if self.gains.cost == "world":
                c = tracking_cost(st.body_pos, pos)
            else:
                c = pose_cost(st.body_pos, st.body_lin_vel[:, 0], pos, (refs[h + 2][1][:, 0] - refs[h][1][:, 0]) / two_steps)
            cost += c * (1.0 + FALL_COST * fallen(st, self.heights, self.tolerance))
        return cost

    def close(self) -> None:
        for sim in self._sims.values():
            sim.close()

"""The engine-independent part of the vectorised humanoid env: actions, observations, histories,
resets, terminations, timeouts and recovery windows. A backend (MuJoCo, PyBullet) only moves
physics: it sets states, steps N characters with PD targets, and reports their body states.

An action is PD targets in [-1, 1] (humanoid/spec.py). With `feedback_kp` or `feedback_kd` the env
adds the ankle strategy (humanoid/ankle.py) at the state before the step, so that a controller
needs to produce only the targets before it (off by default, as in the paper); `action_for` turns
PD targets meant for the servos into the actions that give them.

Termination (docs/method.md section 4): a non-foot body whose geometry touches the floor (lowest point
within `contact_tolerance`) while its origin is below `termination_height` (`head_termination_height`
for the head), after `termination_grace_steps` control steps. It is computed from the kinematic
state, so both engines (and reference motions) are judged by the same rule.

A step: the backend steps, terminations and timeouts are judged on the new body states, done envs
are placed at new initial states, and then the frames of the N stepped characters (which become
info["final_obs"]) and of the k restarted ones are computed in one batched call. Observation arrays
are new each step and never modified once handed out. The histories are shifted into new arrays:
the dict needs an ordered (N, 60, 125) array each step, one full copy from any layout, so a ring
buffer would only swap that copy for a gather.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from anyskill_cli.envs import observations as O
from anyskill_cli.envs import resets
from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.interface import AMP_DIM, DISC_FRAMES, ENC_FRAMES, NUM_ACTIONS, OBS_DIM
from anyskill_cli.humanoid import ankle, spec

FINAL_OBS_KEYS = ("obs", "amp", "amp_hist10")  # info["final_obs"]: what learners bootstrap and score from


class Backend(Protocol):
    num_envs: int

    def set_state(self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> None: ...

    def step(self, targets: np.ndarray, substeps: int) -> None: ...

    def body_state(self, ids: np.ndarray | None = None) -> O.BodyState:
        """States of all envs or of `ids` in new arrays, which later steps and resets leave alone."""
        ...

    def torques(self) -> np.ndarray: ...

    def close(self) -> None: ...


def termination_heights(cfg: EnvConfig) -> np.ndarray:
    """Per-body height thresholds (15,); feet get -inf (they may touch the ground)."""
    h = np.full(spec.NUM_BODIES, cfg.termination_height)
    h[spec.HEAD_ID] = cfg.head_termination_height
    h[list(spec.FOOT_IDS)] = -np.inf
    return h


def fallen(st: O.BodyState, heights: np.ndarray, tolerance: float) -> np.ndarray:
    """(n,) bool: some non-foot body touches the floor below its termination height.

    Geometry is only looked at for characters with a body below its height (few, most steps).
    """
    low = st.body_pos[..., 2] < heights
    out = np.zeros(low.shape[0], dtype=bool)
    cand = np.flatnonzero(low.any(axis=-1))
    if len(cand):
        touching = O.lowest_points(st.body_pos[cand], st.body_rot[cand]) < tolerance
        out[cand] = np.any(touching & low[cand], axis=-1)
    return out


def _concat_states(a: O.BodyState, b: O.BodyState) -> O.BodyState:
    """The states of a's characters followed by b's."""
    return O.BodyState(*(np.concatenate([x, y]) for x, y in zip(vars(a).values(), vars(b).values())))


class HumanoidVecEnv:
    """`interface.VecEnv` over a physics backend. Attributes beyond the interface:
    cfg, motion_lib, rng (np.random.Generator; `seed()` re-seeds), backend, progress (N,) control
    steps into the episode, recovery (N,) steps left in a recovery window, fall_states."""

    num_actions = NUM_ACTIONS
    obs_dim = OBS_DIM
    amp_dim = AMP_DIM

    def __init__(self, cfg: EnvConfig, backend: Backend, motion_lib=None):
        cfg.validate()
        self.cfg = cfg
        self.backend = backend
        self.motion_lib = motion_lib
        self.num_envs = cfg.num_envs
        self.control_dt = cfg.control_dt
        self.episode_length = cfg.episode_length
        self.rng = np.random.default_rng(cfg.seed)
        self.action_scale, self.action_offset = spec.action_scale_offset()
        self._heights = termination_heights(cfg)
        self.fall_states: tuple[np.ndarray, np.ndarray] | None = None
        n = self.num_envs
        self.progress = np.zeros(n, dtype=np.int64)
        self.recovery = np.zeros(n, dtype=np.int64)
        self._had_recovery = np.zeros(n, dtype=bool)
        # Where each env's current episode started: the clip and time of a reference start, or -1.
        self.start_clip = np.full(n, -1, dtype=np.int64)
        self.start_time = np.zeros(n)
        self._obs = np.zeros((n, OBS_DIM), np.float32)
        self._amp = np.zeros((n, AMP_DIM), np.float32)
        self._hist = np.zeros((n, ENC_FRAMES, AMP_DIM), np.float32)
        self._view = self._frames_view()
        self._needs_reset = True

    # --- interface -------------------------------------------------------------------------------
    def seed(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def reset(self) -> dict[str, np.ndarray]:
        if self.cfg.init_fall_prob > 0 and self.fall_states is None:
            self.collect_fall_states()
        self.reset_idx(np.arange(self.num_envs))
        return self.observe()

    def observe(self) -> dict[str, np.ndarray]:
        # The arrays are shared by every dict handed out for the same state and never modified:
        # each step and reset makes new ones.
        return dict(self._view)

    def step(self, actions: np.ndarray) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, dict[str, Any]]:
        if self._needs_reset:
            self.reset()
        self.backend.step(self.targets_of(actions), self.cfg.substeps)
        st = self.backend.body_state()
        self.progress += 1

        fell = fallen(st, self._heights, self.cfg.contact_tolerance) & (self.progress > self.cfg.termination_grace_steps)
        in_recovery = self.recovery > 0
        self.recovery = np.maximum(self.recovery - 1, 0)
        start = np.zeros(self.num_envs, dtype=bool)
        if self.cfg.recovery_steps > 0 and self.cfg.recovery_episode_prob > 0:
            # At most one window per episode: a character still down when it closes terminates.
            lucky = self.rng.random(self.num_envs) < self.cfg.recovery_episode_prob
            start = fell & ~in_recovery & ~self._had_recovery & lucky
            self.recovery[start] = self.cfg.recovery_steps
            self._had_recovery |= start
        terminated = fell & ~in_recovery & ~start if self.cfg.terminate else np.zeros(self.num_envs, dtype=bool)
        unstable = getattr(self.backend, "unstable", None)
        if unstable is not None:
            terminated |= unstable
        timeout = (self.progress >= self.episode_length) & ~terminated
        done = terminated | timeout
        info: dict[str, Any] = {
            "terminated": terminated,
            "timeout": timeout,
            "episode_length": self.progress.copy(),
            "recovering": self.recovery > 0,
            "fallen": fell,  # the termination rule on this step's state, whether or not it ended the episode
        }
        # Envs that are done start their next episode now, and the frames of the N stepped
        # characters and of the k restarted ones come from one batched call: at these sizes a
        # call's cost hardly depends on how many characters it covers.
        ids = np.flatnonzero(done)
        n, k = self.num_envs, len(ids)
        starts = self._start_episodes(ids) if k else None
        if k:
            st = _concat_states(st, self.backend.body_state(ids))
        obs, amp = O.frames_from_body_state(st)
        self._obs, self._amp = obs[:n], amp[:n]
        self._hist = np.concatenate([self._hist[:, 1:], amp[:n, None]], axis=1)
        self._view = self._frames_view()
        # The 60-frame history is left out of final_obs, so restarts can be written into the new
        # history array in place (nothing else has seen it yet), saving a full copy per reset step.
        info["final_obs"] = {key: self._view[key] for key in FINAL_OBS_KEYS}
        if k:
            info["final_obs"]["amp_hist10"] = self._view["amp_hist10"].copy()  # a view of what changes next
            self._write_starts(ids, obs[n:], amp[n:], starts, hist_is_new=True)
        return self.observe(), np.zeros(self.num_envs, np.float32), done, info

    def targets_of(self, actions: np.ndarray, st: O.BodyState | None = None) -> np.ndarray:
        """The PD targets (n, 28) a step applies for actions (n, 28), clipped to [-1, 1]: with
        `feedback_kp` or `feedback_kd`, the ankle strategy at body states `st` (default: now) added at
        the ankles, clipped to their range."""
        t = self.action_offset + self.action_scale * np.clip(np.asarray(actions, dtype=np.float64), -1.0, 1.0)
        if self.cfg.has_feedback:
            j = ankle.ANKLES
            t[:, j] = np.clip(t[:, j] + self._feedback(st), spec.DOF_LOWER[j], spec.DOF_UPPER[j])
        return t

    def action_for(self, targets: np.ndarray, st: O.BodyState | None = None) -> np.ndarray:
        """The actions (n, 28) for which a step applies PD targets `targets` (n, 28) at body states
        `st` (default: now): `targets_of`'s inverse where the targets before the feedback are in
        the action range (a teacher's targets in the controller's terms)."""
        t = np.array(targets, dtype=np.float64)
        if self.cfg.has_feedback:
            t[:, ankle.ANKLES] -= self._feedback(st)
        return spec.pose_action(t)

    def _feedback(self, st: O.BodyState | None) -> np.ndarray:
        st = self.backend.body_state() if st is None else st
        c = self.cfg
        return ankle.ankle_feedback(st, c.feedback_kp, c.feedback_kd, c.feedback_band)[:, ankle.ANKLES]

    def reset_idx(self, ids: np.ndarray) -> None:
        ids = np.asarray(ids, dtype=np.int64)
        if len(ids) == 0:
            return
        starts = self._start_episodes(ids)
        obs, amp = O.frames_from_body_state(self.backend.body_state(ids))
        self._write_starts(ids, obs, amp, starts)

    def _start_episodes(self, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Place characters `ids` (k,) at new initial states and reset their counters.

        Returns is_ref (k,) and, when some start from a reference motion, their histories
        (k, 60, 125) taken from the clip (valid where is_ref).
        """
        k = len(ids)
        p_ref = self.cfg.init_ref_prob if self.motion_lib is not None else 0.0
        p_fall = self.cfg.init_fall_prob if self.fall_states is not None else 0.0
        u = self.rng.random(k)
        is_ref = u < p_ref
        is_fall = (u >= p_ref) & (u < p_ref + p_fall)
        qpos, qvel = resets.standing_states(k, self.rng, self.cfg.random_heading)
        hist = None
        if is_ref.any():
            r = np.flatnonzero(is_ref)
            qp, qv, clips, times = resets.reference_states(self.motion_lib, len(r), self.rng)
            qpos[r], qvel[r] = qp, qv
            self.start_clip[ids[r]], self.start_time[ids[r]] = clips, times
            hist = np.empty((k, ENC_FRAMES, AMP_DIM), np.float32)
            hist[r] = O.demo_windows(self.motion_lib, clips, times, ENC_FRAMES, dt=self.control_dt)
        if is_fall.any():
            f = np.flatnonzero(is_fall)
            pick = self.rng.integers(0, len(self.fall_states[0]), len(f))
            qp, qv = self.fall_states[0][pick], self.fall_states[1][pick]
            yaw = self.rng.uniform(-np.pi, np.pi, len(f)) if self.cfg.random_heading else np.zeros(len(f))
            qpos[f], qvel[f] = resets.rotate_about_z(qp, qv, yaw)
        self.start_clip[ids[~is_ref]] = -1
        self.backend.set_state(ids, qpos, qvel)
        self.progress[ids] = 0
        self.recovery[ids] = np.where(is_fall, self.cfg.recovery_steps, 0)
        self._had_recovery[ids] = is_fall
        self._needs_reset = False
        return is_ref, hist

    def _write_starts(self, ids: np.ndarray, obs: np.ndarray, amp: np.ndarray, starts: tuple,
                      hist_is_new: bool = False) -> None:
        """Put the first frames (k, ...) of restarted envs `ids` into new observation arrays.

        A standing or fall start repeats its first motion frame through the history; a reference
        start keeps the clip's frames from `_start_episodes`. `hist_is_new`: the history array
        has not been handed out yet and is written in place.
        """
        is_ref, hist = starts
        if hist is None:
            hist = np.empty((len(ids), ENC_FRAMES, AMP_DIM), np.float32)
        static = ~is_ref
        hist[static] = amp[static, None]
        self._obs = self._obs.copy()
        self._amp = self._amp.copy()
        if not hist_is_new:
            self._hist = self._hist.copy()
        self._obs[ids], self._amp[ids], self._hist[ids] = obs, amp, hist
        self._view = self._frames_view()

    def _frames_view(self) -> dict[str, np.ndarray]:
        return {
            "obs": self._obs,
            "amp": self._amp,
            "amp_hist10": self._hist[:, -DISC_FRAMES:],  # a view: the history is never modified once out
            "amp_hist60": self._hist,
        }

    def close(self) -> None:
        self.backend.close()

    # --- fall states -----------------------------------------------------------------------------
    def collect_fall_states(self) -> tuple[np.ndarray, np.ndarray]:
        """Drop the characters from random poses under random held PD targets; store where they end up."""
        n, want = self.num_envs, self.cfg.num_fall_states
        qs, vs = [], []
        all_ids = np.arange(n)
        while sum(len(q) for q in qs) < want:
            qpos, qvel = resets.drop_states(n, self.rng)
            self.backend.set_state(all_ids, qpos, qvel)
            # One random pose target per drop, held: the body falls and settles into a random lying
            # pose (new random targets every step would keep it bouncing).
            a = self.rng.uniform(-0.5, 0.5, (n, NUM_ACTIONS))
            for _ in range(self.cfg.fall_drop_steps):
                self.backend.step(self.action_offset + self.action_scale * a, self.cfg.substeps)
            q, v = self.backend.qpos_qvel()
            ok = np.isfinite(q).all(1) & np.isfinite(v).all(1) & ~getattr(self.backend, "unstable", np.zeros(n, bool))
            qs.append(q[ok])
            vs.append(v[ok])
        self.fall_states = (np.concatenate(qs)[:want], np.concatenate(vs)[:want])
        self._needs_reset = True
        return self.fall_states

    # --- checkpointing ---------------------------------------------------------------------------
    def get_state(self) -> dict[str, Any]:
        """A snapshot from which `set_state` continues bit for bit (physics, counters, histories, RNG)."""
        get = getattr(self.backend, "get_state", None)
        if get is None:
            raise NotImplementedError(f"the {type(self.backend).__name__} backend cannot save its state")
        import json

        state = {
            "backend": get(),
            "progress": self.progress.copy(), "recovery": self.recovery.copy(), "had_recovery": self._had_recovery.copy(),
            "obs": self._obs.copy(), "amp": self._amp.copy(), "hist": self._hist.copy(),
            "rng": json.dumps(self.rng.bit_generator.state), "needs_reset": np.array(self._needs_reset),
        }
        if self.fall_states is not None:
            state["fall_qpos"], state["fall_qvel"] = self.fall_states[0].copy(), self.fall_states[1].copy()
        return state

    def set_state(self, state: dict[str, Any]) -> None:
        import json

        self.backend.restore_state(state["backend"])
        self.progress[:] = state["progress"]
        self.recovery[:] = state["recovery"]
        self._had_recovery[:] = state["had_recovery"]
        self._obs, self._amp, self._hist = (np.array(state[k], dtype=np.float32) for k in ("obs", "amp", "hist"))
        self._view = self._frames_view()
        self.rng.bit_generator.state = json.loads(state["rng"])
        self._needs_reset = bool(state["needs_reset"])
        if "fall_qpos" in state:
            self.fall_states = (np.array(state["fall_qpos"]), np.array(state["fall_qvel"]))

    # --- helpers for tests and tools -------------------------------------------------------------
    def qpos(self) -> np.ndarray:
        """(N, 35) generalised positions (root position, root quaternion w,x,y,z, 28 hinges), a copy:
        what renderers and motion files take."""
        return np.array(self.backend.qpos_qvel()[0], dtype=np.float64)

    @property
    def body_states(self) -> O.BodyState:
        """World kinematic state of all N characters after the last step or reset."""
        return self.backend.body_state()

    def set_states(self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray, restart: bool = False) -> None:
        """Place characters kinematically (no physics step) and refresh their observations. With
        `restart` they also start a new episode there (step count 0), so that the episode's
        timeout does not reset them in the middle of what the caller runs next."""
        ids = np.asarray(ids, dtype=np.int64)
        self.backend.set_state(ids, qpos, qvel)
        if restart:  # as reset_idx leaves a standing start: no fall-recovery countdown carried over
            self.progress[ids] = 0
            self.recovery[ids] = 0
            self._had_recovery[ids] = False
        obs, amp = O.frames_from_body_state(self.backend.body_state(ids))
        self._obs, self._amp, self._hist = self._obs.copy(), self._amp.copy(), self._hist.copy()
        self._obs[ids], self._amp[ids] = obs, amp
        self._hist[ids] = np.concatenate([self._hist[ids, 1:], amp[:, None]], axis=1)
        self._view = self._frames_view()
        self._needs_reset = False

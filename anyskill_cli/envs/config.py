"""EnvConfig: every knob of the simulated humanoid environment, with its help text."""

from __future__ import annotations

from dataclasses import dataclass

from anyskill_cli.config import field
from anyskill_cli.errors import AnyskillError

BACKENDS = ("mujoco", "pybullet")


@dataclass
class EnvConfig:
    backend: str = field("mujoco", "physics engine: mujoco | pybullet")
    num_envs: int = field(64, "number of humanoids stepped together")
    seed: int = field(0, "seed of the env's random generator (resets, fall states)")
    num_threads: int = field(0, "physics threads (0 = one per CPU core; 1 = single-threaded)")
    physics_dt: float = field(1.0 / 120.0, "physics time step in seconds (120 Hz)")
    substeps: int = field(4, "physics steps per control step (4 at 120 Hz = 30 Hz control)")
    episode_length: int = field(300, "control steps before an episode times out")
    # Resets (docs/method.md section 4: reference-state init with probability 0.5, else standing).
    init_ref_prob: float = field(0.5, "probability that a reset starts from a random reference motion state")
    init_fall_prob: float = field(0.1, "probability that a reset starts from a stored fall state (the rest: standing pose)")
    random_heading: bool = field(True, "rotate standing and fall resets to a random heading")
    num_fall_states: int = field(64, "fall states collected by random drops (when init_fall_prob > 0)")
    fall_drop_steps: int = field(90, "control steps a random drop runs before its state is stored")
    # Termination.
    termination_height: float = field(0.15, "a non-foot body touching the ground below this height (m) ends the episode")
    head_termination_height: float = field(0.15, "termination height of the head (CALM uses 0.3)")
    contact_tolerance: float = field(0.01, "a body whose geometry is within this distance (m) of the floor touches it")
    termination_grace_steps: int = field(2, "no termination during the first control steps of an episode")
    terminate: bool = field(True, "end episodes on a fall; False (evaluation rollouts): report falls in "
                                  "info['fallen'] and keep going")
    recovery_steps: int = field(60, "length of a recovery window: a fallen env is not reset and must get up")
    recovery_episode_prob: float = field(0.2, "probability that a fall starts a recovery window instead of ending the episode")
    # Balance feedback in the action (humanoid/ankle.py); off (both gains 0) by default, as in the paper.
    feedback_kp: float = field(0.0, "ankle feedback the env adds to every action's PD targets: rad per m of "
                                    "centre-of-mass offset from the feet (0, with feedback_kd 0: off)")
    feedback_kd: float = field(0.0, "ankle feedback: rad per m/s of centre-of-mass velocity")
    feedback_band: float = field(0.0, "ankle feedback: m over which a foot's support fades as it lifts (0: on or off)")
    # Solver settings (chosen with `anyskill crosscheck`; see envs/mujoco_env.py and pybullet_env.py).
    mj_solver: str = field("newton", "MuJoCo constraint solver: newton | cg | pgs")
    mj_iterations: int = field(10, "MuJoCo solver iterations")
    mj_ls_iterations: int = field(10, "MuJoCo line-search iterations")
    pb_substeps: int = field(1, "PyBullet internal substeps per physics step (PD motors re-solved each one)")
    pb_solver_iterations: int = field(50, "PyBullet constraint solver iterations")

    def validate(self) -> None:
        if self.backend not in BACKENDS:
            raise AnyskillError(f"backend {self.backend!r} is not one of {', '.join(BACKENDS)}")
        if self.num_envs < 1 or self.substeps < 1 or self.episode_length < 1:
            raise AnyskillError("num_envs, substeps and episode_length must be at least 1")
        if not (0.0 <= self.init_ref_prob and 0.0 <= self.init_fall_prob and self.init_ref_prob + self.init_fall_prob <= 1.0):
            raise AnyskillError("init_ref_prob and init_fall_prob must be >= 0 and sum to at most 1")
        if self.feedback_band < 0:
            raise AnyskillError(f"feedback_band must be >= 0, not {self.feedback_band}")
        if self.mj_solver not in ("newton", "cg", "pgs"):
            raise AnyskillError(f"mj_solver {self.mj_solver!r} is not newton, cg or pgs")

    @property
    def has_feedback(self) -> bool:
        return bool(self.feedback_kp or self.feedback_kd)

    @property
    def control_dt(self) -> float:
        return self.physics_dt * self.substeps

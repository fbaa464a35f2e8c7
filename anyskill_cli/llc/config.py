"""`TrainLLCConfig`: every setting of `anyskill train-llc`, with its help text.

Defaults are the published values (docs/method.md section 4); `pipelines/llc_paper.toml` spells them
out, `pipelines/llc_cpu.toml` shrinks them for a 2-core CPU, `pipelines/llc_tiny.toml` for tests.
The environment's settings are the nested `env` config (an `[env]` table in TOML, `--set
env.init_fall_prob=0` on the command line); num_envs, seed and backend are the trainer's own.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from anyskill_cli.config import DEVICES, PRECISIONS, field, nested, resolve_device
from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.errors import AnyskillError

# EnvConfig fields the trainer sets from its own (they are not part of its [env] table).
TRAINER_OWNED = ("backend", "num_envs", "seed")


ACTOR_INITS = ("zero", "standing", "motion_mean", "imitate", "teacher")
TEACHER_SAMPLING = ("off", "auto", "all")
TEACHER_WINDOWS = ("all", "balanced")
TEACHER_REDRAWS = ("jump", "restart")
SAMPLING_CENTRES = ("carried", "frames", "policy", "feedback", "balance")
SAMPLING_COSTS = ("world", "pose")  # llc/mpc.py's plan costs
SAMPLING_JOINTS = ("all", "lower", "legs")  # llc/mpc.py: the joints a plan's offsets move
SAMPLING_PICKS = ("best", "mean")  # llc/mpc.py: which plan a step applies and labels
TRACK_MODES = ("nearest", "timed")


@dataclass
class TrainLLCConfig:
    # run
    motions: str = field("", "motion library directory (made by `anyskill retarget ... --out DIR`)")
    out: str = field("", "run directory (default runs/train_llc/<time>)")
    resume: str = field("", "run directory or checkpoint to continue from, bit for bit")
    overwrite: bool = field(False, "replace the run already in --out (without it, an --out holding a run is refused)")
    seed: int = field(0, "random seed (networks, actions, latents, buffers, environment)")
    max_updates: int = field(14500, "number of PPO updates to run (the published run is about 14,500)")
    max_minutes: float = field(0.0, "stop (with a checkpoint, resumable) after this many minutes of this session; 0: no limit")
    threads: int = field(0, "torch CPU threads (0: leave torch's default)")
    backend: str = field("mujoco", "simulation backend passed to make_env")
    device: str = field("auto", "networks and learner: auto (CUDA when present) | cpu | cuda; the envs stay on the CPU")
    precision: str = field("fp32", "the update's encoder, critic and discriminator forwards: fp32 | bf16 (autocast; the "
                                   "actor, rollouts and fits stay fp32) | auto (bf16 on CUDA or where the CPU has native bf16)")
    # rollouts and the environment
    num_envs: int = field(1024, "parallel environments")
    horizon: int = field(32, "control steps per environment per update")
    env: EnvConfig = nested(EnvConfig, "the simulated environment ([env] table; --set env.KEY=VALUE): episode "
                                       "length, resets, fall states, recovery windows, physics threads and solver",
                            exclude=TRAINER_OWNED)
    # networks
    latent_dim: int = field(64, "latent size (unit sphere S^{d-1})")
    enc_hidden: list[int] = field([1024, 1024, 512], "encoder hidden layers (60-frame window -> latent)")
    enc_frame_stride: int = field(1, "the encoder reads every k-th frame of its 60-frame window, counted back "
                                     "from the last (1: all; 3: 20 frames at 10 Hz, a third of its first layer's work)")
    style_hidden: list[int] = field([512, 256], "z-branch hidden layers of actor and discriminator")
    style_dim: int = field(64, "z-branch output (tanh style vector)")
    actor_hidden: list[int] = field([1024, 1024, 512], "actor hidden layers")
    critic_hidden: list[int] = field([1024, 1024, 512], "critic hidden layers")
    disc_hidden: list[int] = field([1024, 1024, 512], "discriminator hidden layers")
    disc_frame_stride: int = field(1, "the discriminator reads every k-th frame of its 10-frame window, counted "
                                      "back from the last (1: all; 2: 5 frames at 15 Hz, half its first layer's work)")
    log_std: float = field(-2.9, "fixed action log standard deviation")
    actor_init: str = field("zero", "initial action means: 'zero' (range centres, as published), 'standing' (PD targets "
                                    "of the rest pose, which stands on its own), 'motion_mean' (the library's mean pose) "
                                    "or 'imitate' (standing, then actor and encoder fitted before the first update: under "
                                    "the latent of a demo window, from any state, the PD targets of the window's mean pose) "
                                    "or 'teacher' (standing, then fitted by DAgger to a balance teacher that performs "
                                    "each window: the clip's PD targets plus ankle feedback; llc/balance.py)")
    imitate_steps: int = field(2000, "actor_init 'imitate': minibatch steps of that fit (new runs only)")
    imitate_lr: float = field(1e-3, "actor_init 'imitate' and 'teacher': the fit's Adam learning rate")
    teacher_rounds: int = field(4, "actor_init 'teacher': DAgger rounds (round 0 rolls out the teacher, later ones the actor)")
    teacher_steps: int = field(300, "actor_init 'teacher': control steps per round, in every env")
    teacher_fit_steps: int = field(1500, "actor_init 'teacher': minibatch steps of the fit after each round")
    teacher_hold_steps: list[int] = field([30, 60], "actor_init 'teacher': an env runs each source window for U[lo, hi) "
                                                     "control steps (from its first frame on along the clip, then its last "
                                                     "frame held) before it draws another")
    teacher_pingpong_prob: float = field(0.0, "actor_init 'teacher': the share of holds (each new window, and each "
                                              "going on along a clip) that last teacher_pingpong_steps instead and "
                                              "play their window back and forth, so that a latent held for seconds "
                                              "stands for its own window's motion, over and over; 0: off")
    teacher_pingpong_steps: list[int] = field([60, 300], "teacher_pingpong_prob: such a hold's length, U[lo, hi) "
                                                          "control steps")
    teacher_mix: float = field(0.0, "actor_init 'teacher': in round r >= 1 each env's action at each step is the "
                                   "teacher's with probability teacher_mix ** r, else the actor's (DAgger's mixture; 0: "
                                   "the actor alone)")
    teacher_blocks: list[int] = field([0, 0], "actor_init 'teacher': [A, T]: in rounds r >= 1 control alternates in "
                                              "each env between the actor for about A steps and the teacher for about T "
                                              "(each block's length drawn from [L/2, 3L/2]), every step labelled by the "
                                              "teacher, so the data shows the teacher bringing the body back from where "
                                              "the actor took it; [0, 0]: the actor drives throughout (or teacher_mix)")
    teacher_noise: float = field(0.0, "actor_init 'teacher': std (action units) of noise added to the teacher's "
                                      "actions where they are executed (round 0, teacher_mix, teacher_blocks), while the labels "
                                      "stay the teacher's own actions (DART): the data then covers the teacher's "
                                      "recoveries from states a little off its path; 0: off")
    teacher_noise_steps: float = field(0.0, "teacher_noise: its correlation time in control steps (AR(1) noise, each "
                                            "step keeping exp(-1/steps) of the last; 0: independent per step)")
    teacher_continue_prob: float = field(0.0, "actor_init 'teacher': the chance that an env whose hold ran out goes on "
                                              "along the same clip, under the latent of the window that starts at its "
                                              "current frame (as a high-level policy or `play-llc --latent track` "
                                              "drives it), instead of drawing a new window")
    teacher_sampling: str = field("off", "actor_init 'teacher': 'auto' gives the clips the balance teacher falls on "
                                         "(walking, jumping) to a sampling teacher that plans PD targets by simulating "
                                         "them (llc/mpc.py), 'all' gives it every clip, 'off' none; MuJoCo only")
    teacher_samples: int = field(16, "teacher_sampling: plans simulated per body, step and iteration")
    teacher_horizon: int = field(15, "teacher_sampling: control steps each plan is simulated (15: 0.5 s; 60, 2 s, "
                                     "stands on CMU clips where 15 falls, at about 3x the time)")
    teacher_sigma: float = field(0.15, "teacher_sampling: spread (rad) of a plan's PD-target offset")
    teacher_iterations: int = field(2, "teacher_sampling: sampling rounds per step, each around the best quarter's mean "
                                       "of the last with half its spread")
    teacher_sampling_centre: str = field("carried", "teacher_sampling: where each step's search starts: 'carried', "
                                                    "each env's best plan of the last step (the controller cannot see it); "
                                                    "'frames', offsets per clip frame learned from all envs' best plans, "
                                                    "so the labels depend on the state and the clip frame alone; "
                                                    "'policy', where the controller acts (DAgger rounds after the "
                                                    "first), its own action held over the horizon, so each label is "
                                                    "the controller's action or a better one found near it; "
                                                    "'feedback', the controller itself run in every plan with the "
                                                    "plan's offsets on its targets; 'balance', the same with the "
                                                    "balance teacher's feedback law run in every plan")
    teacher_sampling_cost: str = field("world", "teacher_sampling: how a plan is scored against the clip: 'world', "
                                                "body positions where the clip is placed; 'pose', the pose seen "
                                                "from the pelvis, its velocity and heading, wherever the body is")
    teacher_sampling_joints: str = field("all", "teacher_sampling: the joints a plan's offsets move: 'all', 'legs' "
                                                "(hips, knees, ankles), or 'lower' (those and the abdomen); the "
                                                "others follow the clip or the law under the plans")
    teacher_sampling_pick: str = field("best", "teacher_sampling: the plan each step applies and labels: 'best', "
                                               "the lowest-cost plan simulated; 'mean', the mean of the last "
                                               "round's best quarter (a label less at the mercy of one lucky draw)")
    teacher_sampling_knots: int = field(1, "teacher_sampling: a plan's PD-target offset is drawn at this many times "
                                           "spread over the horizon and interpolated linearly between them (1: one "
                                           "offset held for the whole plan; more let a plan change what it does, "
                                           "as a recovering step must)")
    teacher_sampling_rate: float = field(0.3, "teacher_sampling_centre 'frames': how far each best plan moves the "
                                              "offsets of the frames it covers toward it")
    teacher_keep_best: bool = field(False, "actor_init 'teacher': after each round's fit, roll the actor out from standing "
                                          "for 10 s under held and tracked latents (play-llc's 'spread' and 'track', 4 "
                                          "rollouts per clip each) and keep the round whose actor fell least (a tie: the "
                                          "later round)")
    teacher_keep_motion: float = field(0.0, "teacher_keep_best: keep only among the rounds whose validation motion "
                                            "(each clip's joint-speed ratio capped at 1, 0 for a rollout that fell) is "
                                            "at least this share of the best round's (0: falls alone decide, and an "
                                            "actor that stands still never falls)")
    teacher_keep_retrieval: float = field(0.0, "teacher_keep_best: keep only among the rounds whose validation "
                                               "latent retrieval (the held rollouts' windows nearest a window of "
                                               "their own clip) is at least this share of the best round's, before "
                                               "teacher_keep_motion and the falls decide (0: off; the first round's "
                                               "actor can fall least while its encoder barely tells the latents apart)")
    teacher_windows: str = field("all", "actor_init 'teacher': the source windows the fit draws: 'all', or 'balanced' "
                                        "(only the 2-s windows the balance teacher performs from their reference "
                                        "states, probed every teacher_window_stride frames before the fit; for "
                                        "libraries where most clips walk, run or jump)")
    teacher_redraw: str = field("jump", "actor_init 'teacher': an env that draws a new window (rather than going on "
                                        "along its clip) 'jump's to its latent where it stands, which teaches switching, "
                                        "or 'restart's at the window's reference state, as after a fall")
    teacher_window_stride: int = field(10, "teacher_windows 'balanced': frames between the probed windows' first frames")
    teacher_kp: float = field(6.0, "actor_init 'teacher': ankle target change (rad) per m of centre-of-mass offset from the soles")
    teacher_kd: float = field(1.0, "actor_init 'teacher': ankle target change (rad) per m/s of centre-of-mass velocity")
    teacher_kh: float = field(0.0, "actor_init 'teacher': the legs' pitch targets scaled toward straight by 1 - kh x the "
                                   "pelvis's height below the clip's (m), so a sagging squat rises (0: off)")
    teacher_sole_band: float = field(0.0, "actor_init 'teacher': metres over which a foot's share of the support "
                                          "fades as it lifts (0: a foot supports below 3 cm and not above, so the "
                                          "balance law's ankle targets jump when a walking foot lifts or lands)")
    teacher_align_coef: float = field(0.0, "actor_init 'teacher': weight of a term in the fit that pulls the encoding of "
                                           "each rollout's last 60 frames toward the encoding of the clip window they "
                                           "followed, so the encoder reads a performed motion as the clip's (0: off)")
    # PPO
    lr: float = field(2e-5, "Adam learning rate (all networks; see actor_desired_kl and disc_lr)")
    gamma: float = field(0.99, "discount")
    gae_lambda: float = field(0.95, "GAE lambda")
    clip: float = field(0.2, "PPO ratio clip")
    epochs: int = field(6, "PPO epochs per update")
    minibatch: int = field(4096, "PPO minibatch size (transitions)")
    critic_coef: float = field(5.0, "critic loss coefficient")
    bound_coef: float = field(10.0, "bound loss coefficient (action means beyond +-1)")
    value_clip: bool = field(True, "clip the value loss around the rollout's values")
    max_grad_norm: float = field(1.0, "gradient norm clip (0: off)")
    actor_desired_kl: float = field(0.0, "adaptive policy learning rate (0: fixed): after each minibatch, divide the "
                                         "lr of actor and encoder by 1.5 when the KL from the rollout's action distribution "
                                         "is above 2x this, multiply it by 1.5 below half of it; critic and discriminator keep `lr`")
    actor_lr_bounds: list[float] = field([1e-6, 1e-3], "limits of the adaptive policy learning rate")
    update_normalizers: bool = field(True, "fold every rollout into the observation and motion-frame normalisers; false "
                                           "keeps the ones the actor_init fit set (as rollouts with falls move them, a "
                                           "fitted actor's inputs and the encoder's latents move too)")
    actor_warmup_updates: int = field(0, "updates at the start during which actor and encoder stay fixed and only the "
                                         "critic and discriminator learn (a fitted first policy meets an untrained critic)")
    task_reward_weight: float = field(0.0, "weight of the env's own task reward (0: pure imitation)")
    track_reward_weight: float = field(0.0, "weight of the optional tracking reward (0: off, the paper's method): how "
                                            "close the agent's last 10 motion frames are to the nearest 10-frame stretch "
                                            "of the 2-s demo window its latent was encoded from")
    track_reward_scale: float = field(2.0, "tracking reward = exp(-scale * distance), distance the weighted mean squared "
                                           "difference of normalised motion features")
    track_velocity_share: float = field(0.5, "share of the tracking distance given to velocity features (the rest: pose)")
    track_mode: str = field("nearest", "which demo stretch the tracking reward compares with: 'nearest' (the closest "
                                       "10-frame stretch anywhere in the latent's 2-s source window) or 'timed' (the "
                                       "stretch at the agent's phase: it starts where the agent's motion best matches "
                                       "the window when the latent is drawn, or at the reference start, and advances one "
                                       "frame per control step along the clip, so holding a pose no longer matches a "
                                       "moving clip)")
    track_terminate: float = field(0.0, "early termination on tracking (0: off, the paper's method): with track_mode "
                                        "'timed', an episode ends as a fall when the hands and feet (relative to the root, "
                                        "heading frame) are on average more than this many metres from the tracked clip "
                                        "frame, once the latent has been held track_terminate_grace steps")
    track_terminate_grace: int = field(30, "control steps after each new latent before track_terminate can end the episode "
                                           "(time to reach the new motion)")
    # discriminator
    disc_loss: str = field("ternary", "'ternary' (paper eq. 1, mismatched-latent negatives) or 'binary' (published code)")
    disc_coef: float = field(5.0, "discriminator loss coefficient (multiplies the BCE terms and the three regularisers below)")
    disc_lr: float = field(0.0, "Adam learning rate of the discriminator (0: `lr`)")
    disc_logit_reg: float = field(0.01, "L2 on the logit layer's weights (inside disc_coef)")
    disc_grad_penalty: float = field(5.0, "gradient penalty on demo windows (inside disc_coef: 5 x 5 = 25 effective)")
    disc_grad_penalty_every: int = field(1, "compute the gradient penalty on every k-th minibatch only, weighted k "
                                            "times (lazy regularisation: the same penalty on average, without its "
                                            "second backward pass on the other minibatches); 1: every minibatch")
    disc_grad_penalty_rows: int = field(0, "compute the gradient penalty on this many of each minibatch's demo windows "
                                           "(their mean: the same penalty in expectation, its second backward pass on "
                                           "fewer rows); 0, or disc_minibatch and more: all of them")
    disc_weight_decay: float = field(1e-4, "L2 on all discriminator weight matrices (inside disc_coef)")
    disc_reward_scale: float = field(2.0, "r = -log(max(1 - sigmoid(D), 1e-4)) * scale")
    disc_minibatch: int = field(4096, "demo (and agent) samples per discriminator minibatch")
    demo_buffer_size: int = field(50000, "demo buffer size (samples)")
    replay_buffer_size: int = field(50000, "replay buffer of past policy windows (samples)")
    replay_fraction: float = field(0.5, "share of agent negatives drawn from the replay buffer")
    # encoder
    enc_align_coef: float = field(0.1, "alignment loss coefficient")
    enc_uniform_coef: float = field(0.05, "uniformity loss coefficient")
    enc_align_max_dt: float = field(0.5, "alignment pairs: windows of a clip ending up to this many seconds apart")
    # latents and exploration
    latent_steps_min: int = field(10, "hold each latent at least this many control steps")
    latent_steps_max: int = field(150, "... and fewer than this many")
    ref_start_latent: bool = field(False, "an episode started from a reference state (clip c at time t) begins with the "
                                          "latent of c's 2-s window from t, not a random one")
    explore_k: float = field(10.0, "env i stochastic with probability 1 - exp(k (i/(N-1) - 1)); 0: all stochastic")
    # output
    log_every: int = field(1, "write a metrics line every this many updates")
    plot_every: int = field(10, "refresh the learning-curve PNG every this many updates")
    checkpoint_every: int = field(50, "save a resumable checkpoint every this many updates")
    snapshot_every: int = field(500, "keep a policy snapshot every this many updates (0: none)")
    progress: bool = field(True, "show a progress bar")

    def validate(self) -> None:
        def need(ok: bool, msg: str) -> None:
            if not ok:
                raise AnyskillError(f"train-llc config: {msg}")

        need(self.actor_init in ACTOR_INITS, f"actor_init must be one of {', '.join(ACTOR_INITS)}, got {self.actor_init!r}")
        need(self.disc_loss in ("ternary", "binary"), f"disc_loss must be 'ternary' or 'binary', got {self.disc_loss!r}")
        need(self.num_envs >= 1 and self.horizon >= 1, "num_envs and horizon must be at least 1")
        need(1 <= self.enc_frame_stride <= 60, f"enc_frame_stride must be 1-60 (frames of the encoder's window), "
                                               f"got {self.enc_frame_stride}")
        need(1 <= self.disc_frame_stride <= 10, f"disc_frame_stride must be 1-10 (frames of the discriminator's "
                                                f"window), got {self.disc_frame_stride}")
        need(self.max_updates >= 0, "max_updates must be >= 0")
        need(self.imitate_steps >= 0 and self.imitate_lr > 0, "imitate_steps >= 0 and imitate_lr > 0")
        need(self.teacher_rounds >= 1 and self.teacher_steps >= 1 and self.teacher_fit_steps >= 0,
             "teacher_rounds >= 1, teacher_steps >= 1 and teacher_fit_steps >= 0")
        need(len(self.teacher_hold_steps) == 2 and 1 <= self.teacher_hold_steps[0] < self.teacher_hold_steps[1],
             "teacher_hold_steps must be [lo, hi] with 1 <= lo < hi")
        need(0.0 <= self.teacher_continue_prob <= 1.0, "teacher_continue_prob must be in [0, 1]")
        need(0.0 <= self.teacher_pingpong_prob <= 1.0, "teacher_pingpong_prob must be in [0, 1]")
        need(len(self.teacher_pingpong_steps) == 2 and 1 <= self.teacher_pingpong_steps[0] < self.teacher_pingpong_steps[1],
             "teacher_pingpong_steps must be [lo, hi] with 1 <= lo < hi")
        need(0.0 <= self.teacher_mix < 1.0, "teacher_mix must be in [0, 1)")
        need(len(self.teacher_blocks) == 2 and min(self.teacher_blocks) >= 0
             and (self.teacher_blocks[0] > 0) == (self.teacher_blocks[1] > 0),
             "teacher_blocks must be [A, T] with A, T >= 1 (steps of actor and teacher), or [0, 0] (off)")
        need(self.teacher_mix == 0.0 or self.teacher_blocks[0] == 0, "use teacher_mix or teacher_blocks, not both")
        need(self.teacher_noise >= 0.0 and self.teacher_noise_steps >= 0.0, "teacher_noise and teacher_noise_steps must be >= 0")
        need(self.teacher_kh >= 0.0, "teacher_kh must be >= 0")
        need(0.0 <= self.teacher_sole_band <= 0.2, "teacher_sole_band must be 0-0.2 (m; 0: off, 0.04 fades a sole out "
                                                   "between 1 and 5 cm above the floor)")
        need(self.teacher_align_coef >= 0.0, "teacher_align_coef must be >= 0")
        need(self.teacher_windows in TEACHER_WINDOWS, f"teacher_windows must be one of {', '.join(TEACHER_WINDOWS)}")
        need(self.teacher_redraw in TEACHER_REDRAWS, f"teacher_redraw must be one of {', '.join(TEACHER_REDRAWS)}")
        need(self.teacher_window_stride >= 1, "teacher_window_stride must be >= 1")
        need(0.0 <= self.teacher_keep_motion <= 1.0, "teacher_keep_motion must be in [0, 1]")
        need(0.0 <= self.teacher_keep_retrieval <= 1.0, "teacher_keep_retrieval must be in [0, 1]")
        need(self.teacher_windows == "all" or self.teacher_sampling == "off",
             "teacher_windows=balanced keeps the fit to what the balance teacher performs: use teacher_sampling=off")
        need(self.teacher_sampling in TEACHER_SAMPLING, f"teacher_sampling must be one of {', '.join(TEACHER_SAMPLING)}")
        need(self.teacher_sampling == "off" or self.backend == "mujoco",
             f"teacher_sampling={self.teacher_sampling} plans in MuJoCo: use backend mujoco or teacher_sampling=off")
        need(self.teacher_sampling_centre in SAMPLING_CENTRES,
             f"teacher_sampling_centre must be one of {', '.join(SAMPLING_CENTRES)}")
        need(self.teacher_sampling_cost in SAMPLING_COSTS, f"teacher_sampling_cost must be one of {', '.join(SAMPLING_COSTS)}")
        need(self.teacher_sampling_joints in SAMPLING_JOINTS,
             f"teacher_sampling_joints must be one of {', '.join(SAMPLING_JOINTS)}")
        need(self.teacher_sampling_pick in SAMPLING_PICKS,
             f"teacher_sampling_pick must be one of {', '.join(SAMPLING_PICKS)}")
        need(0 < self.teacher_sampling_rate <= 1, "teacher_sampling_rate must be in (0, 1]")
        need(self.teacher_sampling_knots >= 1, "teacher_sampling_knots must be >= 1")
        need(self.teacher_samples >= 2 and self.teacher_horizon >= 1 and self.teacher_iterations >= 1 and self.teacher_sigma >= 0,
             "teacher_samples >= 2, teacher_horizon >= 1, teacher_iterations >= 1 and teacher_sigma >= 0")
        need(self.max_minutes >= 0, "max_minutes must be >= 0 (0: no limit)")
        need(self.minibatch >= 1 and self.disc_minibatch >= 2, "minibatch >= 1 and disc_minibatch >= 2")
        need(self.disc_grad_penalty_every >= 1, "disc_grad_penalty_every must be at least 1 (every minibatch)")
        need(self.disc_grad_penalty_rows >= 0, "disc_grad_penalty_rows must be >= 0 (0: every demo window)")
        need(1 <= self.latent_steps_min < self.latent_steps_max, "need 1 <= latent_steps_min < latent_steps_max")
        need(0.0 <= self.replay_fraction <= 1.0, "replay_fraction must be in [0, 1]")
        need(self.lr > 0 and self.epochs >= 1, "lr > 0 and epochs >= 1")
        need(self.disc_lr >= 0, "disc_lr must be >= 0 (0: the same as lr)")
        need(self.track_reward_weight >= 0 and self.track_reward_scale > 0 and 0 <= self.track_velocity_share <= 1,
             "track_reward_weight >= 0, track_reward_scale > 0 and track_velocity_share in [0, 1]")
        need(self.device in DEVICES, f"device must be one of {', '.join(DEVICES)}, got {self.device!r}")
        need(self.precision in PRECISIONS, f"precision must be one of {', '.join(PRECISIONS)}, got {self.precision!r}")
        need(self.track_terminate >= 0 and self.track_terminate_grace >= 0,
             "track_terminate and track_terminate_grace must be >= 0")
        need(self.track_terminate == 0 or self.track_mode == "timed",
             "track_terminate needs track_mode = 'timed' (it compares with the clip frame at the agent's phase)")
        need(self.track_mode in TRACK_MODES, f"track_mode must be one of {', '.join(TRACK_MODES)}, got {self.track_mode!r}")
        need(self.actor_desired_kl >= 0, "actor_desired_kl must be >= 0 (0: fixed learning rate)")
        need(self.actor_warmup_updates >= 0, "actor_warmup_updates must be >= 0")
        need(len(self.actor_lr_bounds) == 2 and 0 < self.actor_lr_bounds[0] <= self.actor_lr_bounds[1],
             "actor_lr_bounds must be [low, high] with 0 < low <= high")
        need(len(self.actor_hidden) > 0 and len(self.disc_hidden) > 0, "actor_hidden and disc_hidden need a layer")

    @classmethod
    def from_saved(cls, saved: dict[str, Any]) -> "TrainLLCConfig":
        """The config a run saved (config.json or a checkpoint's record); keys this version lacks are
        dropped. Runs saved before the [env] table (flat env_* keys and env_extra) are read too."""
        known = {f.name for f in dataclasses.fields(cls)}
        env_known = {f.name for f in dataclasses.fields(EnvConfig)} - set(TRAINER_OWNED)
        env = {k[4:]: v for k, v in saved.items() if k.startswith("env_") and k[4:] in env_known}
        env.update({k: v for k, v in (saved.get("env_extra") or {}).items() if k in env_known})
        env.update({k: v for k, v in (saved.get("env") or {}).items() if k in env_known})
        out = {k: v for k, v in saved.items() if k in known and k != "env"}
        return cls(**out, env=EnvConfig(**env))

    def resolved_device(self) -> str:
        return resolve_device(self.device, "train-llc")

    def with_env(self, **changes: Any) -> "TrainLLCConfig":
        """A copy whose environment settings have `changes`."""
        return dataclasses.replace(self, env=dataclasses.replace(self.env, **changes))

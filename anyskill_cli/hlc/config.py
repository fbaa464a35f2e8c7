"""`TrainHLCConfig`: every setting of `anyskill train-hlc`, with its help text.

Defaults are the published values (docs/method.md section 5); `pipelines/hlc_paper.toml` spells
them out, `pipelines/hlc_cpu.toml` sizes them for a 2-core CPU, `pipelines/hlc_tiny.toml` for tests.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from anyskill_cli.config import DEVICES, field, resolve_device
from anyskill_cli.errors import AnyskillError

REWARDS = ("cosine", "published", "vlmrm", "clip-s", "avgpool")


@dataclass
class TrainHLCConfig:
    # run
    llc: str = field("", "train-llc run directory or checkpoint the high-level policy drives (frozen), or 'default'")
    texts: list[str] = field([], "instructions (--text, repeatable); with several, each env samples one by weight")
    text_file: str = field("", "prompt file (prompts/*.yaml): its texts and weights")
    reward_model: str = field("openclip:ViT-B-32/laion2b_s34b_b79k", "image-text scorer, KIND:SPEC "
                              "(openclip:MODEL/PRETRAINED, humanoid-clip:default, openclip-random:MODEL for tests)")
    clip_weights: str = field("", "OpenCLIP weights file (open_clip_model.safetensors / .bin) for --reward-model openclip:...")
    motions: str = field("", "motion library for the latent bank (default: the one the controller was trained on)")
    out: str = field("", "run directory (default runs/train_hlc/<time>)")
    resume: str = field("", "run directory or checkpoint to continue from, bit for bit")
    overwrite: bool = field(False, "replace the run already in --out (without it, an --out holding a run is refused)")
    seed: int = field(0, "random seed (policy, actions, texts, environment)")
    max_updates: int = field(500, "PPO updates (the paper: about 500, 1e7 control steps per text)")
    max_minutes: float = field(0.0, "stop (with a checkpoint, resumable) after this many minutes; 0: no limit")
    threads: int = field(0, "torch CPU threads (0: leave torch's default)")
    device: str = field("auto", "networks and scorer: auto (CUDA when present) | cpu | cuda; the env stays on the CPU")
    backend: str = field("mujoco", "simulation backend")
    general: bool = field(False, "general multi-text policy: the text feature is appended to the observation")
    # environment and episodes
    num_envs: int = field(1024, "parallel environments")
    horizon: int = field(4, "high-level steps per environment per update")
    llc_steps: int = field(5, "low-level control steps per high-level step (HLC 6 Hz, LLC 30 Hz)")
    episode_steps: int = field(50, "high-level steps per episode")
    text_steps_min: int = field(32, "with several texts: hold each env's text at least this many high-level steps")
    text_steps_max: int = field(96, "... and fewer than this many")
    physics_threads: int = field(0, "physics threads (0: one per core); the rest of the environment is the controller run's")
    # rendering and reward
    image_size: int = field(0, "rendered frame side in pixels (0: the scorer's input size)")
    render_every_llc_step: bool = field(False, "render and score after every low-level step (published), "
                                              "else once per high-level step (5x less rendering)")
    record_states: str = field("", "folder: also record every rendered frame's state and image feature there "
                               "(the collect-states format, one group per episode) for finetune-projection")
    projection_drift_every: int = field(0, "with --reward-model projection:RUN (no rendering): every this many "
                                        "high-level steps, also render and score the frames with the projection's own "
                                        "scorer and log drift/* (predicted vs true similarity to the text); 0: never")
    reward: str = field("cosine", "reward variant: cosine (paper eq. 3) | published | vlmrm | clip-s | avgpool")
    velocity_weight: float = field(0.0, "weight of an added root-velocity reward (the '+velocity' ablation; 0: off)")
    target_speed: float = field(1.0, "velocity reward: target speed (m/s) along the character's heading")
    clip_weight: float = field(0.8, "w_c: weight of the image-text similarity term")
    similarity_offset: float = field(0.0, "added to the similarity before it is weighted: with a scorer whose "
                                          "similarities go negative, an early termination would otherwise end "
                                          "negative rewards and so pay (1.0 for humanoid-clip; CLIP's are positive)")
    latent_weight: float = field(0.4, "w_s: weight of the latent-manifold term (z close to an encoded demo window)")
    latent_bank: int = field(128, "encoded demo windows the latent term compares z with")
    vlmrm_baseline: str = field("a humanoid robot", "vlmrm: the baseline prompt")
    vlmrm_alpha: float = field(0.5, "vlmrm: 0 plain cosine-like distance, 1 only along the goal-baseline direction")
    clip_s_scale: float = field(2.5, "clip-s: reward = scale * max(cosine, 0)")
    avgpool_frames: int = field(5, "avgpool: frames whose features are averaged before the cosine")
    head_termination: bool = field(True, "early termination when the head is below head_height")
    head_height: float = field(0.15, "head height (m) that ends an episode")
    decrease_termination: bool = field(True, "early termination after decrease_patience consecutive decreases of "
                                             "the similarity, with probability decrease_prob (the paper's ET)")
    decrease_patience: int = field(8, "consecutive similarity decreases before the early-termination draw")
    decrease_prob: float = field(0.8, "probability of ending the episode once the patience is used up")
    # networks
    actor_hidden: list[int] = field([1024, 512], "policy hidden layers")
    critic_hidden: list[int] = field([1024, 512], "critic hidden layers")
    action_std: float = field(0.1, "fixed Gaussian noise std on the tanh latent before normalisation")
    start_search_steps: int = field(0, "before training, hold each latent of the latent bank for this many "
                                    "high-level steps (num_envs latents at a time) and start the policy's mean at "
                                    "the one whose frames score highest for the text(s), those that drop the head "
                                    "left out; 0: off, a random start (the paper)")
    # PPO
    lr: float = field(2e-5, "Adam learning rate")
    gamma: float = field(0.99, "discount (per high-level step)")
    gae_lambda: float = field(0.95, "GAE lambda")
    clip: float = field(0.2, "PPO ratio clip")
    epochs: int = field(6, "PPO epochs per update")
    minibatch: int = field(2048, "PPO minibatch size (transitions)")
    critic_coef: float = field(5.0, "critic loss coefficient")
    bound_coef: float = field(10.0, "bound loss coefficient")
    value_clip: bool = field(True, "clip the value loss around the rollout's values")
    max_grad_norm: float = field(1.0, "gradient norm clip (0: off)")
    actor_desired_kl: float = field(0.0, "adaptive learning rate of the policy (0: fixed)")
    actor_lr_bounds: list[float] = field([1e-6, 1e-3], "limits of the adaptive learning rate")
    # output
    log_every: int = field(1, "write a metrics line every this many updates")
    plot_every: int = field(10, "refresh the learning-curve PNG every this many updates")
    checkpoint_every: int = field(25, "save a resumable checkpoint every this many updates")
    snapshot_every: int = field(0, "keep a policy snapshot every this many updates (0: none)")
    play: bool = field(True, "at the end, roll out the final and best policies: motion files, captioned videos, sheet")
    play_videos: int = field(4, "at the end: captioned videos per policy (each rollout is checked and saved either way)")
    progress: bool = field(True, "show a progress bar")

    def validate(self) -> None:
        def need(ok: bool, msg: str) -> None:
            if not ok:
                raise AnyskillError(f"train-hlc config: {msg}")

        need(self.reward in REWARDS, f"reward must be one of {', '.join(REWARDS)}, got {self.reward!r}")
        need(self.device in DEVICES, f"device must be one of {', '.join(DEVICES)}, got {self.device!r}")
        need(self.num_envs >= 1 and self.horizon >= 1 and self.llc_steps >= 1 and self.episode_steps >= 1,
             "num_envs, horizon, llc_steps and episode_steps must be at least 1")
        need(self.max_updates >= 0 and self.max_minutes >= 0, "max_updates and max_minutes must be >= 0")
        need(1 <= self.text_steps_min < self.text_steps_max, "need 1 <= text_steps_min < text_steps_max")
        need(0.0 <= self.decrease_prob <= 1.0 and self.decrease_patience >= 1, "decrease_prob in [0, 1], patience >= 1")
        need(self.action_std > 0 and self.lr > 0 and self.epochs >= 1 and self.minibatch >= 1,
             "action_std > 0, lr > 0, epochs >= 1, minibatch >= 1")
        need(0.0 <= self.vlmrm_alpha <= 1.0, "vlmrm_alpha must be in [0, 1]")
        need(self.avgpool_frames >= 1 and self.latent_bank >= 1, "avgpool_frames and latent_bank must be >= 1")
        need(self.start_search_steps >= 0, "start_search_steps must be >= 0 (0: off)")
        need(self.projection_drift_every >= 0, "projection_drift_every must be >= 0")

    @classmethod
    def from_saved(cls, saved: dict[str, Any]) -> "TrainHLCConfig":
        known = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in saved.items() if k in known})

    def resolved_device(self) -> str:
        return resolve_device(self.device, "train-hlc")

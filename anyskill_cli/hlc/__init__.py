"""The high-level policy (docs/method.md section 5): one policy per instruction whose actions are
latents of a frozen low-level controller, rewarded by the image-text similarity of rendered frames.

Modules: `config` (`TrainHLCConfig`), `networks` (policy, critic), `rewards` (reward variants and
early-termination rules as pure functions), `trainer` (`HLCTrainer`: rollouts, rendering, scoring,
PPO through `rl.ppo`), `policy` (`FrozenHLC`: a trained policy for rollouts, no training code).
The stages are `stages.train_hlc` and `stages.play_hlc`.
"""

"""Reinforcement-learning pieces shared by every learner (docs/method.md sections 4 and 5).

    ppo.py         PPO as pure loss functions (GAE with bootstrapped timeouts, clipped actor and
                   value losses, bound loss, Gaussian KL, KL-adaptive learning rate, exploration
                   masks) and `ppo_update`, the epoch/minibatch loop a learner calls with its own
                   forward pass and extra loss terms
    storage.py     rollout storage whose per-step fields each learner declares
    normalizer.py  running mean/std normalisers (observations, motion frames, values)
    timer.py       wall time per named section

The low-level controller is "PPO + discriminator + encoder terms" on top of this (`llc.trainer`),
the high-level policy "PPO + an image-text reward" (`hlc.trainer`). Nothing here knows a simulator.
"""

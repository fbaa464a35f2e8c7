"""The low-level controller (CALM-style adversarial latent imitation, docs/method.md section 4).

Modules: `networks` (encoder, actor, critic, conditional discriminator), `losses` (pure tensor
functions), `normalizer`, `buffers` (demo table, demo/replay buffers, rollout storage),
`checkpoint` (self-describing save/load, `load_policy`), `config` (`TrainLLCConfig`),
`trainer` (`run(config)`), `play` (`play-llc` core), `plots`, `video`.
"""

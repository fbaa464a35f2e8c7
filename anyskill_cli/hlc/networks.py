"""Networks of the high-level policy (docs/method.md section 5). ReLU MLPs.

    HighLevelPolicy (B, O [+ D]) normalised obs (and the text feature for the general policy)
                    -> (B, Z) tanh latent means; the action adds Gaussian noise (fixed std 0.1)
                    and `to_latent` puts it on the unit sphere for the frozen low-level controller
    HighLevelCritic (B, O [+ D]) -> (B,) normalised value
Both are rebuilt from a plain dict (`arch`) stored in the checkpoint's JSON.
"""

from __future__ import annotations

from typing import Any

import torch
from torch import nn

from anyskill_cli.llc.networks import mlp
from anyskill_cli.rl.ppo import gaussian_log_prob


# The mean's norm a searched start is given (start_at). A freshly initialised policy's mean has a
# norm of about 0.77 at the default widths, and the N(0, 0.1) noise on 64 numbers about 0.8, so
# from a searched start the latents explore closer to the chosen skill than from a random one.
START_NORM = 2.0


class HighLevelPolicy(nn.Module):
    def __init__(self, in_dim: int, hidden: list[int], latent_dim: int, action_std: float):
        super().__init__()
        self.arch = {"in_dim": in_dim, "hidden": list(hidden), "latent_dim": latent_dim, "action_std": action_std}
        self.net = mlp(in_dim, hidden, latent_dim)
        self.register_buffer("log_std", torch.full((latent_dim,), float(torch.log(torch.tensor(action_std)))))

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return torch.tanh(self.net(obs))

    def log_prob(self, mean: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        return gaussian_log_prob(mean, actions, self.log_std)

    @torch.no_grad()
    def start_at(self, z: torch.Tensor, norm: float = START_NORM) -> None:
        """Make the mean about `norm * z` (z a unit latent) for every observation: the output bias
        takes it (through atanh) and the output weights shrink 10x, so the observation still moves
        the mean a little and the gradients stay alive."""
        out = self.net[-1]
        out.weight.mul_(0.1)
        out.bias.copy_(torch.atanh((norm * z.to(out.bias)).clamp(-0.95, 0.95)))

    @staticmethod
    def to_latent(actions: torch.Tensor) -> torch.Tensor:
        """Actions (B, Z) -> unit latents for the low-level controller."""
        return nn.functional.normalize(actions, dim=-1)


class HighLevelCritic(nn.Module):
    def __init__(self, in_dim: int, hidden: list[int]):
        super().__init__()
        self.arch = {"in_dim": in_dim, "hidden": list(hidden)}
        self.net = mlp(in_dim, hidden, 1)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.net(obs).squeeze(-1)


def build(kind: str, arch: dict[str, Any]) -> nn.Module:
    classes = {"policy": HighLevelPolicy, "critic": HighLevelCritic}
    if kind not in classes:
        raise ValueError(f"unknown network kind {kind!r}")
    return classes[kind](**arch)

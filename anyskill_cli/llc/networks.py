"""Networks of the low-level controller (docs/method.md section 4). All ReLU MLPs.

Shapes: B = batch, O = 223 observation, A = 125 motion ("AMP") frame, Z = 64 latent.
    Encoder       (B, 60, A) normalised frames -> (B, Z) unit vectors (every `stride`-th frame read)
    Actor         (B, O) normalised obs, (B, Z) -> (B, 28) action means (fixed log-std)
    Critic        (B, O), (B, Z) -> (B,) normalised value
    Discriminator (B, 10, A) normalised frames, (B, Z) -> (B,) logit

Every network is rebuilt from a plain dict (`arch`), which checkpoints store as JSON.
"""

from __future__ import annotations

from typing import Any

import torch
from torch import nn
from torch.autograd.function import once_differentiable

from anyskill_cli.rl.ppo import gaussian_log_prob


def mlp(in_dim: int, hidden: list[int], out_dim: int | None) -> nn.Sequential:
    """Linear+ReLU layers of sizes `hidden`; a final linear to `out_dim` when given."""
    layers: list[nn.Module] = []
    d = in_dim
    for h in hidden:
        layers += [nn.Linear(d, h), nn.ReLU()]
        d = h
    if out_dim is not None:
        layers.append(nn.Linear(d, out_dim))
    return nn.Sequential(*layers)


class _CatLinear(torch.autograd.Function):
    """cat(parts, -1) @ W^T + b, whose backward computes the input gradient of only the parts that
    need one (autograd's own would compute it for the whole concatenated input: in the actor, all
    223 observation columns for the 32 of the style vector). The weight gradient is one product
    with the concatenated input, as in the plain layer. Not twice differentiable."""

    @staticmethod
    def forward(ctx, weight: torch.Tensor, bias: torch.Tensor, *parts: torch.Tensor) -> torch.Tensor:
        x = torch.cat(parts, dim=-1)
        ctx.save_for_backward(weight, x)
        ctx.widths = [p.shape[-1] for p in parts]
        return torch.addmm(bias, x, weight.t())

    @staticmethod
    @once_differentiable
    def backward(ctx, grad: torch.Tensor) -> tuple[torch.Tensor | None, ...]:
        weight, x = ctx.saved_tensors
        need = ctx.needs_input_grad
        grads: list[torch.Tensor | None] = [grad.t().mm(x) if need[0] else None, grad.sum(0) if need[1] else None]
        start = 0
        for i, width in enumerate(ctx.widths):
            grads.append(grad.mm(weight[:, start:start + width]) if need[2 + i] else None)
            start += width
        return tuple(grads)


def mlp_on_parts(net: nn.Sequential, parts: list[torch.Tensor]) -> torch.Tensor:
    """net(cat(parts, -1)) for inputs (B, ...) of which some need a gradient and some do not (the
    observations beside the latent's style vector): the first layer's backward then skips the
    input gradient of the parts that need none (`_CatLinear`; measured on one layer: 1.1-1.4x
    forward and backward). The plain path when every part or none needs a gradient (the
    discriminator's gradient penalty differentiates its demo windows twice), without autograd,
    and under autocast (which casts inside the plain layer)."""
    needs = [p.requires_grad for p in parts]
    first = net[0] if len(net) else None
    if (not torch.is_grad_enabled() or all(needs) or not any(needs) or not isinstance(first, nn.Linear)
            or first.bias is None or torch.is_autocast_enabled(parts[0].device.type)):
        return net(torch.cat(parts, dim=-1))
    return net[1:](_CatLinear.apply(first.weight, first.bias, *parts))


def read_frames(frames: int, stride: int) -> slice:
    """The frames of a `frames`-long window an encoder of `stride` reads: every stride-th, counted
    back from the last (the newest frame is always read)."""
    return slice((frames - 1) % stride, frames, stride)


def window_offsets(frames: int, stride: int = 1) -> torch.Tensor:
    """Offsets from a window's last frame of the frames read, oldest first: (-(frames - 1) .. 0)
    with every stride-th kept (`read_frames`)."""
    return torch.arange(-(frames - 1), 1)[read_frames(frames, stride)]


class Encoder(nn.Module):
    """Motion encoder E: a 60-frame window (flattened) -> a latent on the unit sphere.

    `stride` > 1 reads every stride-th frame of the window, counted back from its last (3: 20
    frames at 10 Hz), which divides the first layer's work, the largest in the controller's fit,
    by the stride. `forward` takes the whole window, or only the frames it reads (the trainer
    gathers just those: `buffers.DemoTable.windows(..., stride=)`)."""

    def __init__(self, amp_dim: int, frames: int, hidden: list[int], latent_dim: int, stride: int = 1):
        super().__init__()
        self.arch = {"amp_dim": amp_dim, "frames": frames, "hidden": list(hidden), "latent_dim": latent_dim,
                     "stride": stride}
        self.stride, self.read = stride, read_frames(frames, stride)
        self.frames_read = len(range(frames)[self.read])
        self.net = mlp(amp_dim * self.frames_read, hidden, latent_dim)

    def forward(self, windows: torch.Tensor) -> torch.Tensor:
        if windows.shape[1] != self.frames_read:
            windows = windows[:, self.read]
        e = self.net(windows.flatten(1))
        return nn.functional.normalize(e, dim=-1)


def init_for_unit_latents(layer: nn.Linear, columns: slice = slice(None)) -> None:
    """Rescale the weights that read a unit-norm latent so it drives the layer like a normalised input.

    PyTorch's default init assumes inputs whose components have unit variance (|x|^2 = fan_in);
    a latent on the unit sphere has |z| = 1, so without this its components (about 1/sqrt(Z)
    each) would reach the first layer sqrt(Z) times weaker than the observations, and the initial
    policy and critic would barely depend on z.
    """
    with torch.no_grad():
        w = layer.weight[:, columns]
        w.mul_(float(w.shape[1]) ** 0.5)


class StyleBranch(nn.Module):
    """z -> MLP -> tanh "style" vector (shared design of the actor and discriminator z-branches)."""

    def __init__(self, latent_dim: int, hidden: list[int], style_dim: int):
        super().__init__()
        self.net = mlp(latent_dim, hidden, style_dim)
        # Variance-preserving init from the unit latent to the tanh, so the style vector spans
        # roughly (-1, 1) across the sphere from the start (the default init leaves it nearly
        # constant: its spread over z measured 0.01, against 0.5 with this init).
        linears = [m for m in self.net if isinstance(m, nn.Linear)]
        for layer in linears:
            nn.init.kaiming_normal_(layer.weight, nonlinearity="relu")
            nn.init.zeros_(layer.bias)
        init_for_unit_latents(linears[0])

    def forward(self, z: torch.Tensor) -> torch.Tensor:
        return torch.tanh(self.net(z))


class Actor(nn.Module):
    """pi_L(a | s, z): Gaussian with state- and latent-dependent mean and a fixed log-std."""

    def __init__(self, obs_dim: int, latent_dim: int, style_hidden: list[int], style_dim: int,
                 hidden: list[int], num_actions: int, log_std: float):
        super().__init__()
        self.arch = {"obs_dim": obs_dim, "latent_dim": latent_dim, "style_hidden": list(style_hidden),
                     "style_dim": style_dim, "hidden": list(hidden), "num_actions": num_actions, "log_std": log_std}
        self.style = StyleBranch(latent_dim, style_hidden, style_dim)
        self.net = mlp(obs_dim + style_dim, hidden, num_actions)
        # A buffer, not a parameter: the exploration noise is fixed (no entropy bonus either).
        self.register_buffer("log_std", torch.full((num_actions,), float(log_std)))
        # Small initial means keep the first PD targets near the range centres.
        nn.init.uniform_(self.net[-1].weight, -0.01, 0.01)
        nn.init.zeros_(self.net[-1].bias)

    def forward(self, obs: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        return mlp_on_parts(self.net, [obs, self.style(z)])

    def log_prob(self, mean: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """Diagonal Gaussian log-density summed over action dimensions: (B,)."""
        return gaussian_log_prob(mean, actions, self.log_std)


class Critic(nn.Module):
    """V(s, z) in normalised value units."""

    def __init__(self, obs_dim: int, latent_dim: int, hidden: list[int]):
        super().__init__()
        self.arch = {"obs_dim": obs_dim, "latent_dim": latent_dim, "hidden": list(hidden)}
        self.net = mlp(obs_dim + latent_dim, hidden, 1)
        init_for_unit_latents(self.net[0], slice(obs_dim, None))

    def forward(self, obs: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        return mlp_on_parts(self.net, [obs, z]).squeeze(-1)


class Discriminator(nn.Module):
    """D(window | z): a z-branch like the actor's, concatenated with the 10-frame window.

    `stride` > 1 reads every stride-th frame of the window, counted back from its last, as the
    encoder's does (2: 5 frames at 15 Hz; each frame carries its own velocities). `forward` and
    `with_pairs` take the whole window or only the frames read (`frames(windows)`)."""

    def __init__(self, amp_dim: int, frames: int, latent_dim: int, style_hidden: list[int], style_dim: int,
                 hidden: list[int], stride: int = 1):
        super().__init__()
        self.arch = {"amp_dim": amp_dim, "frames": frames, "latent_dim": latent_dim,
                     "style_hidden": list(style_hidden), "style_dim": style_dim, "hidden": list(hidden), "stride": stride}
        self.stride, self.read = stride, read_frames(frames, stride)
        self.frames_read = len(range(frames)[self.read])
        width = amp_dim * self.frames_read + style_dim
        self.style = StyleBranch(latent_dim, style_hidden, style_dim)
        self.trunk = mlp(width, hidden, None)
        self.logit = nn.Linear(hidden[-1] if hidden else width, 1)
        nn.init.zeros_(self.logit.bias)

    def frames(self, windows: torch.Tensor) -> torch.Tensor:
        """The frames of (B, frames, A) windows this discriminator reads (as they are if already only those)."""
        return windows if windows.shape[1] == self.frames_read else windows[:, self.read]

    def forward(self, windows: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        h = mlp_on_parts(self.trunk, [self.frames(windows).flatten(1), self.style(z)])
        return self.logit(h).squeeze(-1)

    def with_pairs(self, windows: torch.Tensor, z: torch.Tensor, rows: torch.Tensor,
                   z_rows: torch.Tensor, split: int = 0) -> tuple[torch.Tensor, torch.Tensor]:
        """(forward(windows, z), forward(windows[rows], z_rows)): the demo windows, then the same
        windows again under other latents (the mismatched pairs; `rows` may be empty).

        The first layer multiplies the window columns once, for both sets: with s = style(z),
        base = W [x, sg(s)] + b (sg: no gradient), the windows' own is base + W_s (s - sg(s)) and
        a pair's base[row] + W_s (s' - sg(s[row])), the same values (s - sg(s) is exactly 0) and
        the same gradients. The style vectors' gradient then comes from the narrow W_s product,
        and the backward leaves out the input gradient of the wide [x, s] (needed only for the
        gradient penalty on x, which autograd.grad takes through `base`). The layers after the
        first see the two sets apart, so the penalty does not pass through the pairs.

        `split` = k > 0 runs the first k windows through the trunk apart from the others, whose
        windows then get no input gradient: a gradient penalty on those k alone (autograd.grad of
        their logits) computes its products on k rows, not on every window."""
        if not len(self.trunk):
            return self(windows, z), self(windows[rows], z_rows)
        b, x = windows.shape[0], self.frames(windows).flatten(1)
        first, rest = self.trunk[0], self.trunk[1:]
        s, s_rows = self.style(torch.cat([z, z_rows])).split([b, rows.numel()])
        fixed = s.detach()
        sizes = [split, b - split] if 0 < split < b else [b]
        xs = [x[:split], x[split:].detach()] if len(sizes) == 2 else [x]
        bases = [first(torch.cat([xi, fi], dim=-1)) for xi, fi in zip(xs, fixed.split(sizes))]
        base = torch.cat(bases) if len(bases) == 2 else bases[0]
        change = torch.cat([s - fixed, s_rows - fixed[rows]]) @ first.weight[:, x.shape[1]:].t()
        own = [self.logit(rest(bi + ci)).squeeze(-1) for bi, ci in zip(bases, change[:b].split(sizes))]
        pos = torch.cat(own) if len(own) == 2 else own[0]
        return pos, self.logit(rest(base[rows] + change[b:])).squeeze(-1)

    def weight_params(self) -> list[torch.Tensor]:
        """Weight matrices (not biases) for the weight-decay term."""
        return [m.weight for m in self.modules() if isinstance(m, nn.Linear)]


def build(kind: str, arch: dict[str, Any]) -> nn.Module:
    """Rebuild a network from its `arch` dict (as stored in a checkpoint's JSON)."""
    classes = {"encoder": Encoder, "actor": Actor, "critic": Critic, "discriminator": Discriminator}
    if kind not in classes:
        raise ValueError(f"unknown network kind {kind!r}")
    return classes[kind](**arch)

"""Running mean / standard deviation normalisers (observations, motion frames, values)."""

from __future__ import annotations

import torch
from torch import nn


class RunningNorm(nn.Module):
    """Normalise the last `len(shape)` dims with running statistics (float64 accumulators).

    `update(x)` folds in a batch (any leading dims: frames of a window count as samples, so the
    motion-frame normaliser is shared across frames); `forward(x)` normalises and clips;
    `denormalize(y)` inverts it (used for values).
    """

    def __init__(self, shape: tuple[int, ...] | int, clip: float = 5.0, eps: float = 1e-5):
        super().__init__()
        shape = (shape,) if isinstance(shape, int) else tuple(shape)
        self.shape = shape
        self.clip = clip
        self.eps = eps
        self.register_buffer("mean", torch.zeros(shape, dtype=torch.float64))
        self.register_buffer("var", torch.ones(shape, dtype=torch.float64))
        self.register_buffer("count", torch.zeros((), dtype=torch.float64))

    @torch.no_grad()
    def update(self, x: torch.Tensor) -> None:
        x = x.reshape(-1, *self.shape).to(torch.float64)
        n = x.shape[0]
        if n == 0:
            return
        b_mean = x.mean(0)
        b_var = x.var(0, unbiased=False)
        total = self.count + n
        delta = b_mean - self.mean
        self.mean += delta * n / total
        self.var.copy_((self.var * self.count + b_var * n + delta**2 * self.count * n / total) / total)
        self.count.copy_(total)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = (x - self.mean.to(x.dtype)) / torch.sqrt(self.var.to(x.dtype) + self.eps)
        return y.clamp(-self.clip, self.clip) if self.clip > 0 else y

    def denormalize(self, y: torch.Tensor) -> torch.Tensor:
        return y * torch.sqrt(self.var.to(y.dtype) + self.eps) + self.mean.to(y.dtype)

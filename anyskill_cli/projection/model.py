"""The state projection network, its loss, and the held-out measures (docs/method.md section 6).

    net = ProjectionNet({"input": "camera", "in_dim": 137, "hidden": [512, 512], "out_dim": 512})
    f = net(x)                       # (N, in_dim) raw inputs -> (N, D) predicted image features

The network normalises its inputs with statistics stored in its own state (`RunningNorm`, set from
the training data before the first step), so a checkpoint is the whole function. Predictions are
compared with the scorer's unit features; `unit_rows(f)` is what a reward uses.
"""

from __future__ import annotations

from typing import Any

import torch
from torch import nn

from anyskill_cli.rl.normalizer import RunningNorm


class ProjectionNet(nn.Module):
    """ReLU MLP from a state input to an image feature; `arch` (JSON) rebuilds it."""

    def __init__(self, arch: dict[str, Any]):
        super().__init__()
        self.arch = {"input": str(arch["input"]), "in_dim": int(arch["in_dim"]),
                     "hidden": [int(h) for h in arch["hidden"]], "out_dim": int(arch["out_dim"])}
        self.norm = RunningNorm(self.arch["in_dim"], clip=10.0)
        layers: list[nn.Module] = []
        d = self.arch["in_dim"]
        for h in self.arch["hidden"]:
            layers += [nn.Linear(d, h), nn.ReLU()]
            d = h
        layers.append(nn.Linear(d, self.arch["out_dim"]))
        self.mlp = nn.Sequential(*layers)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.mlp(self.norm(x))


def unit(x: torch.Tensor) -> torch.Tensor:
    return x / x.norm(dim=-1, keepdim=True).clamp(min=1e-12)


def projection_loss(pred: torch.Tensor, target: torch.Tensor, cos_weight: float) -> tuple[torch.Tensor, dict[str, float]]:
    """Squared error per feature (summed over dimensions, averaged over rows) plus `cos_weight` x
    (1 - cosine): the squared error keeps the scale, the cosine term is what a reward reads."""
    sq = ((pred - target) ** 2).sum(-1).mean()
    cos = (unit(pred) * target).sum(-1).mean()
    total = sq + cos_weight * (1.0 - cos)
    return total, {"loss/total": total.item(), "loss/squared_error": sq.item(), "train/cosine": cos.item()}


class HeldOut:
    """Streaming held-out measures of predicted (N, D) against true unit features (N, D):

    cosine     mean cosine between the unit prediction and the true feature
    mse        mean squared error per dimension of the raw prediction (torch's mse_loss)
    distance   mean Euclidean distance of the unit prediction from the true feature
    top1       within-batch retrieval: the share of predictions whose most similar true feature,
               among the `retrieval_batch` records of its batch, is its own (chance 1 / batch; with
               fewer records than one batch, all of them form the batch)
    sim_corr   what a reward reads: for each text of a prompt set, the Pearson correlation over
               records of predicted and true similarity to the text, averaged over texts
    """

    def __init__(self, text_features: torch.Tensor | None, retrieval_batch: int):
        self.texts = None if text_features is None else text_features.double()
        self.retrieval_batch = int(retrieval_batch)
        self.n = 0
        self.sums = {"cosine": 0.0, "se": 0.0, "distance": 0.0}
        self.top1_hits = 0
        self.top1_n = 0
        t = 0 if self.texts is None else self.texts.shape[0]
        self.moments = torch.zeros(5, t, dtype=torch.float64)  # sum x, y, x^2, y^2, xy per text
        self.dim = 0
        self._short: tuple[torch.Tensor, torch.Tensor] | None = None  # records of a first, short batch

    def add(self, pred: torch.Tensor, true: torch.Tensor) -> None:
        p, y = pred.double(), true.double()
        u = unit(p)
        self.n += len(p)
        self.dim = p.shape[1]
        self.sums["cosine"] += float((u * y).sum(-1).sum())
        self.sums["se"] += float(((p - y) ** 2).sum())
        self.sums["distance"] += float((u - y).norm(dim=-1).sum())
        b = self.retrieval_batch
        for k in range(0, len(p) - b + 1, b):  # whole batches only: a short one is easier
            self.top1_hits += _top1_hits(u[k:k + b], y[k:k + b])
            self.top1_n += b
        if self.top1_n == 0:
            self._short = (u, y) if self._short is None else (torch.cat([self._short[0], u]), torch.cat([self._short[1], y]))
        if self.texts is not None:
            xs, ys = u @ self.texts.T, y @ self.texts.T  # (N, T)
            self.moments += torch.stack([xs.sum(0), ys.sum(0), (xs * xs).sum(0), (ys * ys).sum(0), (xs * ys).sum(0)])

    def result(self) -> dict[str, float]:
        n = max(self.n, 1)
        hits, tried, size = self.top1_hits, self.top1_n, self.retrieval_batch
        if tried == 0 and self._short is not None and len(self._short[0]) >= 2:
            hits, tried = _top1_hits(*self._short), len(self._short[0])
            size = tried
        out = {"records": float(self.n), "cosine": self.sums["cosine"] / n, "mse": self.sums["se"] / (n * max(self.dim, 1)),
               "distance": self.sums["distance"] / n, "top1": hits / tried if tried else float("nan"),
               "top1_chance": 1.0 / size if tried else float("nan")}
        out["sim_corr"] = pearson_mean(self.moments, self.n) if self.texts is not None else float("nan")
        return out


def _top1_hits(u: torch.Tensor, y: torch.Tensor) -> int:
    """How many of the unit predictions u (B, D) are most similar to their own row of y (B, D)."""
    return int(((u @ y.T).argmax(1) == torch.arange(len(u))).sum())


def pearson_mean(m: torch.Tensor, n: int) -> float:
    """Mean over texts of the Pearson correlation from the moments (5, T) of `HeldOut` (texts whose
    true similarity does not vary are left out)."""
    if n < 2:
        return float("nan")
    sx, sy, sxx, syy, sxy = m
    cov = sxy / n - sx * sy / n ** 2
    vx, vy = sxx / n - (sx / n) ** 2, syy / n - (sy / n) ** 2
    ok = (vx > 1e-14) & (vy > 1e-14)
    if not bool(ok.any()):
        return float("nan")
    return float((cov[ok] / torch.sqrt(vx[ok] * vy[ok])).mean())

"""Rollout storage: (T, N, ...) tensors whose fields each learner declares.

    ro = Rollout.empty(T, N, {"obs": ((223,), torch.float32), "done": ((), torch.bool), ...})
    ro.obs[t] = ...          # fields are attributes
    ro.flat("obs")           # (T * N, 223)

Every learner stores what its own update needs (the LLC: latents' source windows and motion
windows; the HLC: image-text similarities and early-termination counters), and nothing else.
"""

from __future__ import annotations

from typing import Any

import torch

FieldSpec = dict[str, tuple[tuple[int, ...], torch.dtype]]

# The fields every PPO learner records.
PPO_FIELDS: FieldSpec = {
    "done": ((), torch.bool),  # episode ended at this step (terminated or timeout)
    "terminated": ((), torch.bool),  # fell: no bootstrap
    "timeout": ((), torch.bool),  # hit the episode length: bootstrap from the final observation
}


class Rollout:
    """Zero-initialised (T, N, *shape) tensors, one per declared field."""

    def __init__(self, tensors: dict[str, torch.Tensor]):
        self.__dict__["_fields"] = dict(tensors)

    @classmethod
    def empty(cls, t: int, n: int, fields: FieldSpec) -> "Rollout":
        return cls({name: torch.zeros((t, n, *shape), dtype=dtype) for name, (shape, dtype) in fields.items()})

    def __getattr__(self, name: str) -> torch.Tensor:
        try:
            return self.__dict__["_fields"][name]
        except KeyError:
            raise AttributeError(f"this rollout has no field {name!r}") from None

    def __setattr__(self, name: str, value: Any) -> None:
        if name not in self._fields:
            raise AttributeError(f"this rollout has no field {name!r} (declare it in the learner's fields)")
        self._fields[name] = value

    @property
    def fields(self) -> tuple[str, ...]:
        return tuple(self._fields)

    @property
    def shape(self) -> tuple[int, int]:
        first = next(iter(self._fields.values()))
        return int(first.shape[0]), int(first.shape[1])

    def flat(self, name: str) -> torch.Tensor:
        """(T, N, ...) -> (T * N, ...)."""
        x = self._fields[name]
        return x.reshape(x.shape[0] * x.shape[1], *x.shape[2:])

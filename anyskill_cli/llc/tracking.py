"""train-llc's tracking term: how far the agent's motion is from the clip its latent came from.

`ClipTracking` measures agent windows against the demo table in the motion normaliser's units,
weighted per feature (`track_velocity_share`), for the trainer's optional tracking reward
(`track_reward_weight`), its phase (`track_mode` 'timed': the clip frame an env's latent is at),
and the hand/foot error of early termination (`track_terminate`). It holds no per-env state:
the trainer passes each env's source window and phase.

Shapes: B windows, A = 125 motion-frame features, 10 = DISC_FRAMES, 60 = ENC_FRAMES.
"""

from __future__ import annotations

from typing import Callable

import torch

from anyskill_cli.envs.interface import DISC_FRAMES, ENC_FRAMES
from anyskill_cli.envs.observations import AMP_KEY_POS, AMP_VELOCITIES
from anyskill_cli.llc import losses as L
from anyskill_cli.llc.buffers import DemoTable
from anyskill_cli.rl.normalizer import RunningNorm

Windows = Callable[[torch.Tensor, torch.Tensor, int], torch.Tensor]


class ClipTracking:
    """`windows(clips, ends, k)` gives normalised demo windows (the trainer's `demo_windows`) and
    `norm` normalises agent frames the same way; `mode` is 'nearest' or 'timed'."""

    def __init__(self, table: DemoTable, windows: Windows, norm: RunningNorm, mode: str, velocity_share: float,
                 device: torch.device):
        self.table, self.windows, self.norm, self.mode, self.device = table, windows, norm, mode, device
        velocity = torch.zeros(table.data.shape[1], dtype=torch.bool)
        for sl in AMP_VELOCITIES:
            velocity[sl] = True
        self.sqrt_w = L.feature_weights(velocity, velocity_share).sqrt().to(device)

    def _stretches(self, clips: torch.Tensor, ends: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Every 10-frame stretch inside each distinct (clip, end) 2-s source window: candidates
        (U, C, 10, A) normalised and weighted, their end frames (U, C) and each input's source (B,)."""
        span = int(self.table.lengths.max()) + 1
        uniq, inverse = torch.unique(clips * span + ends, return_inverse=True)
        u_clips, u_ends = uniq // span, uniq % span
        offsets = torch.arange(0, ENC_FRAMES - DISC_FRAMES + 1)
        lo = torch.clamp(torch.full_like(u_clips, DISC_FRAMES - 1), max=self.table.lengths[u_clips] - 1)
        cand_ends = torch.maximum(u_ends[:, None] - offsets[None, :], lo[:, None])
        cands = self.windows(u_clips.repeat_interleave(offsets.numel()), cand_ends.reshape(-1), DISC_FRAMES)
        cands = (cands * self.sqrt_w).view(uniq.numel(), offsets.numel(), DISC_FRAMES, -1)
        return cands, cand_ends, inverse

    @torch.no_grad()
    def distances(self, amp10: torch.Tensor, clips: torch.Tensor, ends: torch.Tensor,
                  track_end: torch.Tensor | None = None) -> torch.Tensor:
        """Tracking distance (B,) of agent windows amp10 (B, 10, A) (raw) to the demo: with mode
        'nearest' the nearest 10-frame stretch inside each (clip, end) 2-s source window; with
        'timed' the stretch of the clip ending at the agent's phase `track_end`."""
        agent = self.norm(amp10) * self.sqrt_w
        if self.mode == "timed":
            target = self.windows(clips, track_end, DISC_FRAMES) * self.sqrt_w
            return L.timed_distance(agent, target)
        cands, _, inverse = self._stretches(clips, ends)
        return L.window_match_distance(agent, cands, inverse)

    @torch.no_grad()
    def align_phase(self, amp10: torch.Tensor, clips: torch.Tensor, ends: torch.Tensor) -> torch.Tensor:
        """The phase (B,) a newly drawn latent starts at: the end frame of the stretch of its source
        window closest to the agent's last 10 motion frames amp10 (B, 10, A) (raw)."""
        cands, cand_ends, inverse = self._stretches(clips, ends)
        _, best = L.window_match_distance(self.norm(amp10) * self.sqrt_w, cands, inverse, return_index=True)
        return cand_ends[inverse, best]

    @torch.no_grad()
    def key_errors(self, amp: torch.Tensor, clips: torch.Tensor, frames: torch.Tensor) -> torch.Tensor:
        """Mean distance (m) of the hands and feet, relative to the root in the heading frame, from
        motion frames amp (N, A) (raw) to frame `frames` (N,) of clip `clips` (N,): (N,)."""
        ref = self.table.data[(self.table.starts[clips] + frames).to(self.device), AMP_KEY_POS]
        diff = amp[:, AMP_KEY_POS].to(self.device) - ref
        return diff.view(diff.shape[0], -1, 3).norm(dim=-1).mean(dim=-1).cpu()

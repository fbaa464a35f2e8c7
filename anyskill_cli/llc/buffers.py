"""Demo motion table, and the demo and replay buffers of the discriminator.

The demo table holds every clip's motion frames resampled at the control rate, so a window of
K frames ending at frame j is a gather of frames j-K+1..j (clamped at the clip's first frame):
encoder (60-frame) and discriminator (10-frame) demo windows cost one indexing op. Demo buffer
entries are (clip, end of the 60-frame window, end of a 10-frame window inside it).
"""

from __future__ import annotations

import torch

from anyskill_cli.llc.networks import window_offsets


class DemoTable:
    """Per-clip motion frames at the control rate. `frames[k]`: (F_k, A) tensors; weights (K,)."""

    def __init__(self, frames: list[torch.Tensor], weights: torch.Tensor, names: list[str] | None = None):
        if not frames:
            raise ValueError("a demo table needs at least one clip")
        self.data = torch.cat([f.to(torch.float32) for f in frames])
        self.lengths = torch.tensor([f.shape[0] for f in frames], dtype=torch.long)
        self.starts = torch.cat([torch.zeros(1, dtype=torch.long), self.lengths.cumsum(0)[:-1]])
        w = torch.as_tensor(weights, dtype=torch.float64)
        self.weights = w / w.sum()
        self.names = names or [f"clip{i}" for i in range(len(frames))]

    @property
    def num_clips(self) -> int:
        return int(self.lengths.shape[0])

    @property
    def amp_dim(self) -> int:
        return int(self.data.shape[1])

    def windows(self, clips: torch.Tensor, ends: torch.Tensor, k: int, data: torch.Tensor | None = None,
                stride: int = 1) -> torch.Tensor:
        """Windows of k frames ending at frame `ends` of `clips`, oldest first: (B, k, A); with
        `stride` > 1 only the frames a strided encoder reads (`networks.window_offsets`).

        `data`: frames to gather from instead of `self.data` (the same frames transformed, e.g.
        normalised once for many windows)."""
        offs = window_offsets(k, stride)
        idx = (ends[:, None] + offs[None, :]).clamp(min=0)
        idx = torch.minimum(idx, self.lengths[clips][:, None] - 1)
        rows = (self.starts[clips][:, None] + idx).reshape(-1)
        src = self.data if data is None else data
        # index_select copies whole rows: about 5x faster than advanced indexing with a 2-D index
        return torch.index_select(src, 0, rows.to(src.device)).view(clips.shape[0], offs.numel(), src.shape[1])

    def sample_clips(self, n: int, gen: torch.Generator) -> torch.Tensor:
        return torch.multinomial(self.weights, n, replacement=True, generator=gen)

    def sample_ends(self, clips: torch.Tensor, k: int, gen: torch.Generator) -> torch.Tensor:
        """Uniform window ends so the whole k-frame window lies in the clip (when it is long enough)."""
        lo = torch.clamp(torch.full_like(clips, k - 1), max=self.lengths[clips] - 1)
        hi = self.lengths[clips] - 1
        u = torch.rand(clips.shape, generator=gen, dtype=torch.float64)
        return lo + (u * (hi - lo + 1).to(torch.float64)).long().clamp(max=hi - lo)

    def sample_latent_sources(self, n: int, enc_frames: int, gen: torch.Generator) -> tuple[torch.Tensor, torch.Tensor]:
        """(clip, end) of n encoder windows: clip by weight, window uniform."""
        clips = self.sample_clips(n, gen)
        return clips, self.sample_ends(clips, enc_frames, gen)

    def shift_ends(self, clips: torch.Tensor, ends: torch.Tensor, max_shift: int, k: int,
                   gen: torch.Generator) -> torch.Tensor:
        """Ends moved by up to +-max_shift frames, kept inside the clip (alignment pairs)."""
        shift = torch.randint(-max_shift, max_shift + 1, ends.shape, generator=gen)
        lo = torch.clamp(torch.full_like(clips, k - 1), max=self.lengths[clips] - 1)
        return torch.minimum(torch.maximum(ends + shift, lo), self.lengths[clips] - 1)


class DemoBuffer:
    """Fixed-size FIFO of demo samples (clip, end60, end10); refreshed with new draws every update."""

    def __init__(self, table: DemoTable, capacity: int, enc_frames: int, disc_frames: int):
        self.table = table
        self.capacity = capacity
        self.enc_frames = enc_frames
        self.disc_frames = disc_frames
        self.clips = torch.zeros(capacity, dtype=torch.long)
        self.end60 = torch.zeros(capacity, dtype=torch.long)
        self.end10 = torch.zeros(capacity, dtype=torch.long)
        self.pos = 0
        self.size = 0

    def _draw(self, n: int, gen: torch.Generator) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        clips, end60 = self.table.sample_latent_sources(n, self.enc_frames, gen)
        span = self.enc_frames - self.disc_frames  # the 10-frame window lies inside the 60-frame one
        back = torch.randint(0, span + 1, (n,), generator=gen)
        lo = torch.clamp(torch.full_like(clips, self.disc_frames - 1), max=self.table.lengths[clips] - 1)
        end10 = torch.maximum(end60 - back, torch.minimum(lo, end60))
        return clips, end60, end10

    def refresh(self, n: int, gen: torch.Generator) -> None:
        n = min(n, self.capacity)
        c, e60, e10 = self._draw(n, gen)
        idx = (self.pos + torch.arange(n)) % self.capacity
        self.clips[idx], self.end60[idx], self.end10[idx] = c, e60, e10
        self.pos = int((self.pos + n) % self.capacity)
        self.size = min(self.size + n, self.capacity)

    def sample(self, n: int, gen: torch.Generator) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        i = torch.randint(0, self.size, (n,), generator=gen)
        return self.clips[i], self.end60[i], self.end10[i]

    def state_dict(self) -> dict:
        return {"clips": self.clips, "end60": self.end60, "end10": self.end10, "pos": self.pos, "size": self.size}

    def load_state_dict(self, d: dict) -> None:
        self.clips.copy_(d["clips"]), self.end60.copy_(d["end60"]), self.end10.copy_(d["end10"])
        self.pos, self.size = int(d["pos"]), int(d["size"])


class ReplayBuffer:
    """FIFO of past policy windows (raw frames, (cap, 10, A)) with the demo windows their latents
    were encoded from (clip, end frame), not the latents: a stored latent would be the output of
    an older encoder, which the discriminator can tell from the current encoder's demo latents."""

    def __init__(self, capacity: int, frames: int, amp_dim: int, device: str | torch.device = "cpu"):
        self.capacity = capacity
        self.windows = torch.zeros(capacity, frames, amp_dim, device=device)  # indices stay on the CPU
        self.src_clip = torch.zeros(capacity, dtype=torch.long)
        self.src_end = torch.zeros(capacity, dtype=torch.long)
        self.pos = 0
        self.size = 0

    def push(self, windows: torch.Tensor, src_clip: torch.Tensor, src_end: torch.Tensor) -> None:
        n = windows.shape[0]
        if n >= self.capacity:
            windows, src_clip, src_end = windows[-self.capacity:], src_clip[-self.capacity:], src_end[-self.capacity:]
            n = self.capacity
        idx = (self.pos + torch.arange(n)) % self.capacity
        self.windows[idx] = windows
        self.src_clip[idx], self.src_end[idx] = src_clip, src_end
        self.pos = int((self.pos + n) % self.capacity)
        self.size = min(self.size + n, self.capacity)

    def sample(self, n: int, gen: torch.Generator) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """(windows, source clips, source end frames) of n random entries."""
        i = torch.randint(0, self.size, (n,), generator=gen)
        return self.windows[i], self.src_clip[i], self.src_end[i]

    def state_dict(self) -> dict:
        n = self.size
        return {"windows": self.windows[:n].cpu().clone(), "src_clip": self.src_clip[:n].clone(),
                "src_end": self.src_end[:n].clone(), "pos": self.pos, "size": n}

    def load_state_dict(self, d: dict) -> None:
        if "src_clip" not in d:
            raise ValueError("its replay buffer holds latents, not their source windows")
        n = int(d["size"])
        self.windows[:n] = d["windows"]
        self.src_clip[:n], self.src_end[:n] = d["src_clip"], d["src_end"]
        self.pos, self.size = int(d["pos"]), n

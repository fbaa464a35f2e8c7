"""Atomic MCAP shards, shared by the reward-model data (`reward.humanoid_clip.dataset`) and the
state-projection data (`projection.dataset`).

    class MyWriter(AtomicShard):           # register schemas and channels on self.writer in __init__
        ...
    with MyWriter(path, ...) as w:         # written to PATH.partial, zstd chunks
        w.writer.add_message(...)
                                           # renamed to PATH only when the block ends without an error
"""

from __future__ import annotations

import os
from pathlib import Path


class AtomicShard:
    """An MCAP file written to `path`.partial and moved to `path` when closed cleanly; `before_finish`
    is the subclass's chance to add its last metadata."""

    def __init__(self, path: str | Path, profile: str, chunk_bytes: int = 1 << 20):
        from mcap.writer import CompressionType, Writer

        self.path = Path(path)
        self.tmp = self.path.with_name(self.path.name + ".partial")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._fh = open(self.tmp, "wb")
        self.writer = Writer(self._fh, chunk_size=int(chunk_bytes), compression=CompressionType.ZSTD)
        self.writer.start(profile=profile, library="anyskill")

    def before_finish(self) -> None:
        """Called once, before the summary is written, when the block ended without an error."""

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        try:
            if exc_type is None:
                self.before_finish()
                self.writer.finish()
            self._fh.close()
            if exc_type is None:
                os.replace(self.tmp, self.path)
        finally:
            if self.tmp.exists():
                self.tmp.unlink()

"""Freed memory kept in the process for the next allocation of its size (glibc).

glibc's malloc serves a large block (from 128 KiB, its threshold rising with the blocks freed, up
to 32 MiB) with a fresh mapping from the kernel and unmaps it when it is freed, and it returns the
top of its heap to the kernel once enough lies free there. A training update allocates and frees
the same multi-megabyte tensors (gathered windows, activations, gradients) again and again, and
many come back as new pages that the kernel must fault in and zero: 10,000-13,000 page faults per
train-llc update on llc_cpu.toml, at about 3.3 microseconds each on a 2-core VM (40 ms of a 2.2-s
update). With the thresholds raised, freed blocks are reused: 19-134 faults per update, the same
peak memory (1.02-1.06 GB), 1.03x the updates per second (docs/results/2026-12-24, session 38).
Nothing else changes: the same allocations, the same numbers.
"""

from __future__ import annotations

import ctypes
import platform
import sys

M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # mallopt's parameter numbers (malloc.h)
_applied = False


def keep_freed_memory(limit: int = 1 << 30) -> bool:
    """Blocks up to `limit` bytes from the heap, and up to `limit` free bytes kept at its top,
    for the rest of the process (glibc on Linux; elsewhere nothing changes). True when applied."""
    global _applied
    if _applied:
        return True
    if not sys.platform.startswith("linux") or platform.libc_ver()[0] != "glibc":
        return False
    try:
        libc = ctypes.CDLL("libc.so.6")
    except OSError:
        return False
    # some glibc builds refuse a mapping threshold above their own maximum (32 MiB on 64-bit): then that
    mmap_ok = libc.mallopt(M_MMAP_THRESHOLD, limit) == 1 or libc.mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1
    _applied = bool(mmap_ok and libc.mallopt(M_TRIM_THRESHOLD, limit) == 1)
    return _applied

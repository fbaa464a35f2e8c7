"""keep_freed_memory: large blocks from the heap, kept there when freed (glibc)."""

import platform
import subprocess
import sys

import pytest

# mallinfo2's fields (glibc >= 2.33): hblkhd = bytes in separately mapped blocks, fordblks = free
# bytes held in the heap. A 40-MiB tensor is above glibc's largest automatic mapping threshold.
CHILD = r"""
import ctypes, sys, torch
from anyskill_cli.memory import keep_freed_memory
class Info(ctypes.Structure):
    _fields_ = [(n, ctypes.c_size_t) for n in
                ("arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks", "uordblks", "fordblks", "keepcost")]
libc = ctypes.CDLL("libc.so.6")
libc.mallinfo2.restype = Info
applied = keep_freed_memory() if sys.argv[1] == "kept" else False
x = torch.ones(10 << 20)
mapped = libc.mallinfo2().hblkhd
del x
print(applied, mapped >> 20, libc.mallinfo2().fordblks >> 20)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux") or platform.libc_ver()[0] != "glibc", reason="glibc only")
def test_a_large_block_comes_from_the_heap_and_stays_there_when_freed():
    out = {}
    for mode in ("default", "kept"):
        done = subprocess.run([sys.executable, "-c", CHILD, mode], capture_output=True, text=True, check=True)
        applied, mapped_mib, free_mib = done.stdout.split()
        out[mode] = (applied == "True", int(mapped_mib), int(free_mib))
    assert out["default"][1] >= 40  # mapped on its own, and unmapped (returned to the kernel) when freed
    assert out["kept"][0] and out["kept"][1] < 40 and out["kept"][2] >= 40, out  # in the heap, kept free for reuse


def test_applying_twice_is_harmless():
    from anyskill_cli.memory import keep_freed_memory

    first = keep_freed_memory()
    assert keep_freed_memory() == first

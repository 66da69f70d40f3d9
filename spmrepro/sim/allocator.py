"""Return freed particle arrays to the operating system (glibc's malloc; elsewhere nothing is changed).

glibc serves an allocation above its mmap threshold (initially 128 KiB) from fresh pages and returns them
when it is freed, but each such free raises the threshold to the freed size, up to 32 MiB. From then on
the per-step temporaries of a large run (rates, pressures, ghost and cell arrays: a few MiB each at
512^2) come from the heap, and the heap keeps up to twice the threshold of freed memory resident. In the
512^2 blast wave that was ~190 bytes per particle of the peak resident set, held by no array. A fixed
threshold (mallopt M_MMAP_THRESHOLD, which also fixes the trim threshold) keeps every array above it on
its own pages, so the peak resident set is what the run holds. The price is the kernel zeroing the fresh
pages of each large temporary: ~2 % of a 256^2 step (bench/engine.py).
"""
from __future__ import annotations

import ctypes
import ctypes.util

M_MMAP_THRESHOLD = -3  # glibc's mallopt parameter number (malloc.h)
MMAP_THRESHOLD_BYTES = 1 << 20

_done = False


def keep_large_arrays_on_their_own_pages() -> bool:
    """Fix glibc's mmap threshold at 1 MiB, once per process; False where there is no glibc mallopt."""
    global _done
    if _done:
        return True
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    mallopt.restype = ctypes.c_int
    _done = bool(mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES))
    return _done

"""Keep freed memory in the process instead of returning it to the OS, so large tensors reuse warm pages.

glibc serves allocations above its mmap threshold (dynamic, at most 32 MB) with
fresh `mmap`s and unmaps them when freed; PyTorch's CPU allocator passes every
tensor through malloc, so each PPO mini-batch's activations (24,576 x 512
values) page-faulted on first touch again: a tenth of the update measured on
this project's 2-core machine. Raising the thresholds trades that for a process
whose resident memory stays at its peak.
"""

import ctypes
import ctypes.util

_M_TRIM_THRESHOLD, _M_TOP_PAD, _M_MMAP_THRESHOLD = -1, -2, -3


def retain_freed_memory() -> bool:
    """Raise glibc's mmap and trim thresholds (no-op without glibc); True if applied."""
    name = ctypes.util.find_library("c")
    try:
        libc = ctypes.CDLL(name)
        mallopt = libc.mallopt
    except (OSError, AttributeError, TypeError):
        return False
    # 32 MB is the largest mmap threshold glibc accepts on 64-bit; trimming only above 2 GB of free heap
    return all(mallopt(option, value) == 1 for option, value in (
        (_M_MMAP_THRESHOLD, 32 << 20), (_M_TRIM_THRESHOLD, 2**31 - 1), (_M_TOP_PAD, 64 << 20)))

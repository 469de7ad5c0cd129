"""A pool of large float64 arrays that no one references any more, for the real-time model's
parameter arrays (:data:`PARAMETER_ARRAYS`): writing into memory the process already touched is
several times cheaper than a fresh allocation (each new page is zeroed by the kernel, and on a
virtual machine first touches can cost ~3 us per 4 KiB page)."""

from __future__ import annotations

import sys
import threading

import numpy as np

#: arrays smaller than this [bytes] are allocated plainly (pooling pays only for large ones)
POOL_MIN_BYTES = 4 << 20
#: the pool keeps at most this many bytes of arrays
POOL_MAX_BYTES = 256 << 20


def _refcounts_work() -> bool:
    """Whether an unused array can be told by its reference count (CPython with the GIL)."""
    gil = getattr(sys, "_is_gil_enabled", lambda: True)()
    return sys.implementation.name == "cpython" and hasattr(sys, "getrefcount") and gil


class ArrayPool:
    """Large float64 arrays kept for reuse once no one references them.

    :meth:`empty` returns an uninitialised array of ``n`` floats: a kept one whose only reference
    is the pool's (every view of an array references it, so a view still in use keeps it out of
    reuse), else a new one, kept while the pool holds under ``max_bytes``.  Without reliable
    reference counts (not CPython, or without the GIL) it is plain :func:`numpy.empty`."""

    def __init__(self, min_bytes: int = POOL_MIN_BYTES, max_bytes: int = POOL_MAX_BYTES):
        self.min_bytes, self.max_bytes = int(min_bytes), int(max_bytes)
        self._arrays: list[np.ndarray] = []  # least recently handed out first
        self._lock = threading.RLock()
        self.enabled = _refcounts_work()
        self.reused = 0
        self.allocated = 0

    def _free(self, i: int) -> bool:
        # the references: the pool's list and getrefcount's argument
        return sys.getrefcount(self._arrays[i]) <= 2

    def empty(self, n: int) -> np.ndarray:
        """An uninitialised float64 array of ``n`` values, the caller's own until it drops it."""
        n = int(n)
        if not self.enabled or 8 * n < self.min_bytes:
            return np.empty(n)
        with self._lock:
            for i in range(len(self._arrays)):
                if self._arrays[i].size == n and self._free(i):
                    a = self._arrays.pop(i)
                    self._arrays.append(a)
                    self.reused += 1
                    return a
            a = np.empty(n)
            self.allocated += 1
            self._make_room(a.nbytes)
            if self._bytes() + a.nbytes <= self.max_bytes:
                self._arrays.append(a)
            return a

    def copy(self, src: np.ndarray) -> np.ndarray:
        """A copy of the 1-D float64 array ``src`` in a pooled array."""
        out = self.empty(src.size)
        out[:] = src
        return out

    def assemble(self, n: int, placements) -> np.ndarray:
        """An array of ``n`` floats with each ``(offset, block)`` of ``placements`` written at its
        offset (the rest uninitialised)."""
        a = self.empty(n)
        for offset, block in placements:
            a[offset : offset + block.size] = block.ravel()
        return a

    def _bytes(self) -> int:
        return sum(a.nbytes for a in self._arrays)

    def _make_room(self, nbytes: int) -> None:
        """Drop unused arrays, least recently handed out first, until ``nbytes`` more fit."""
        i = 0
        while self._bytes() + nbytes > self.max_bytes and i < len(self._arrays):
            if self._free(i):
                self._arrays.pop(i)
            else:
                i += 1

    def clear(self) -> None:
        """Forget every kept array (those in use stay their users')."""
        with self._lock:
            self._arrays.clear()
            self.reused = self.allocated = 0

    def info(self) -> dict:
        """``{"size", "bytes", "max_bytes", "reused", "allocated"}``."""
        with self._lock:
            return {
                "size": len(self._arrays),
                "bytes": self._bytes(),
                "max_bytes": self.max_bytes,
                "reused": self.reused,
                "allocated": self.allocated,
            }


#: the pool of the real-time model's parameter arrays (the packed model's and each run's own copy)
PARAMETER_ARRAYS = ArrayPool()

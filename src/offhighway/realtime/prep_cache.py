"""What preparing a real-time run keeps for the next one, and how to empty it.

A design study prepares thousands of runs of a few maneuvers with vehicle variants.  Most of a
run's preparation depends on only part of the vehicle, so it is derived once and kept in small
bounded caches (least recently used first out), each keyed on what the result depends on:

* the sampled road grid (:func:`offhighway.maneuvers.corridor.road_grid`): by the maneuver and its
  road (identity), the corridor box and the spacings; a grid sampled anew that equals a kept one bit
  for bit is replaced by it (a maneuver rebuilt by name shares what was derived from its grid);
* an enveloping tyre's effective-road layer (``offhighway.road.grid._enveloped_layer``): by the grid
  (identity), the cams and the tandem base in whole samples;
* the packed road, grid header and both axles' contact layers
  (:func:`offhighway.wheel.tire_on_road.contact_road_block`): by the grid (identity) and each axle's
  :func:`~offhighway.road.grid.layer_spec` (contact model, radius, cams, contact length at the
  static load);
* the default K&C tables (:func:`offhighway.realtime.params.default_kc`): solved by
  :func:`~offhighway.realtime.params.kc_key` (hardpoints, steering, travel range, wheelbase,
  resolution, bench function), and per load their anti-dive curves (CoG height, front brake share)
  derived from the solved tables (identity);
* their packed bicubic coefficients (:func:`offhighway.realtime.params.kc_block`): by the solved
  tables object (identity);
* the linkage's inertia per front corner (travel inertia, coupling mass, angular momentum;
  :func:`offhighway.realtime.params.unsprung_inertia`): by the kinematics and the corner's
  moving bodies' mass, CoG and inertia (a load case's masses on the sprung body share it).

Identity keys hold their objects weakly and are served only while the object is alive (an
``id()`` reused by a new object never hits); the kept values are read-only arrays or objects
treated as immutable.  A spring, damper or strut variant of a vehicle reuses all of them; a mass
variant packs its road anew (its static loads set the enveloping tyres' contact length; an
enveloped layer is recomputed only if the tandem base moves by a whole sample); a hardpoint or
end-stop variant recomputes the K&C tables (once: its load cases share them) and the unsprung
inertia.

The parameter arrays themselves (tens of MB on a rough track: most of it the road) are taken from
:data:`PARAMETER_ARRAYS`, a pool of arrays that no one references any more: writing into memory
the process already touched is several times cheaper than a fresh allocation (each new page is
zeroed by the kernel, and on a virtual machine first touches can cost ~3 us per 4 KiB page).
"""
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
        self._arrays: list[np.ndarray] = []      # least recently handed out first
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
            a[offset:offset + block.size] = block.ravel()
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
            return {"size": len(self._arrays), "bytes": self._bytes(), "max_bytes": self.max_bytes,
                    "reused": self.reused, "allocated": self.allocated}


#: the pool of the real-time model's parameter arrays (the packed model's and each run's own copy)
PARAMETER_ARRAYS = ArrayPool()


def _caches() -> dict:
    """Every preparation cache by name (imported here: this module sits below their modules)."""
    from ..maneuvers import corridor
    from ..road import grid
    from ..wheel import tire_on_road
    from . import params
    return {"road_grids": corridor._GRIDS, "enveloped_layers": grid._LAYERS,
            "road_blocks": tire_on_road._ROAD_BLOCKS, "kc_tables": params._KC_CACHE,
            "kc_loaded": params._KC_LOADED, "kc_blocks": params._KC_BLOCKS, "unsprung_masses": params._UNSPRUNG}


#: entries each preparation cache needs per (load case x scenario) key of a study: a road grid and
#: a packed road per key, an enveloped layer per axle; the K&C caches hold a design's tables and
#: one object per load
PER_KEY = {"road_grids": 1, "road_blocks": 1, "enveloped_layers": 2, "kc_loaded": 1, "unsprung_masses": 1}
#: the most keys a study sizes the caches for (a packed rough road is ~50 MB: the caches' memory is
#: this many roads at most)
MAX_KEYS = 32


def reserve_for(keys: int) -> dict:
    """Size the preparation caches for a study that cycles through ``keys`` (load case x
    scenario) runs per design (at most :data:`MAX_KEYS`; never below their default sizes), so that
    every design after the first finds its roads and layers kept.  Returns ``{cache: maxsize}``."""
    n = max(0, min(int(keys), MAX_KEYS))
    caches = _caches()
    return {name: caches[name].reserve(per * n) for name, per in PER_KEY.items()}


def counters() -> dict:
    """``{cache: (hits, misses)}`` now (a caller takes the difference over what it did)."""
    return {name: (cache.hits, cache.misses) for name, cache in _caches().items()}


def clear_caches() -> None:
    """Empty every preparation cache and the parameter-array pool: the next run derives everything
    anew (a cold preparation)."""
    for cache in _caches().values():
        cache.clear()
    PARAMETER_ARRAYS.clear()


def cache_info() -> dict:
    """Per cache its ``{"size", "maxsize", "hits", "misses"}``, and ``"parameter_arrays"``: the
    pool's ``{"size", "bytes", "max_bytes", "reused", "allocated"}``."""
    info = {name: cache.info() for name, cache in _caches().items()}
    info["parameter_arrays"] = PARAMETER_ARRAYS.info()
    return info

"""A small least-recently-used map for derived data that is expensive to recompute, kept by
identity of the objects it was derived from (:class:`BoundedCache`): the one implementation, used by
the road grid, the maneuvers' corridor, the wheel's contact road and the real-time model's
preparation."""

from __future__ import annotations

import threading
import weakref
from collections import OrderedDict
from collections.abc import Hashable
from typing import Any


class BoundedCache:
    """A small least-recently-used map for derived data that is expensive to recompute.

    ``get(key, *guards)`` / ``put(key, value, *guards)``: ``guards`` are objects whose identity is
    part of the key (their ``id()`` is prepended to ``key``).  An entry holds only weak references to
    them and is served only while each still is the same object, so an ``id()`` reused after its
    object died never returns another object's data.  At most ``maxsize`` entries are kept (the
    least recently used goes first); ``hits``/``misses`` count the lookups.  Values are shared by
    every caller: store read-only arrays or objects treated as immutable."""

    def __init__(self, maxsize: int, name: str = ""):
        self.maxsize = int(maxsize)
        #: the size it was made with (:meth:`reserve` grows it from there, never below)
        self.default_maxsize = self.maxsize
        self.name = name
        self._entries: OrderedDict[tuple[tuple[int, ...], Hashable], tuple[tuple[weakref.ref[Any], ...], Any]] = (
            OrderedDict()
        )
        self._lock = threading.RLock()
        self.hits = 0
        self.misses = 0

    @staticmethod
    def _full_key(key: Hashable, guards: tuple[object, ...]) -> tuple[tuple[int, ...], Hashable]:
        return (tuple(id(g) for g in guards), key)

    def get(self, key: Hashable, *guards: object) -> Any:
        """The value stored under ``key`` for these ``guards``, or None."""
        full = self._full_key(key, guards)
        with self._lock:
            entry = self._entries.get(full)
            if entry is None or any(ref() is not g for ref, g in zip(entry[0], guards)):
                if entry is not None:  # a guard died and its id was reused
                    del self._entries[full]
                self.misses += 1
                return None
            self._entries.move_to_end(full)
            self.hits += 1
            return entry[1]

    def put(self, key: Hashable, value: Any, *guards: object) -> Any:
        """Store ``value`` under ``key`` for these ``guards`` (evicting the least recently used);
        returns ``value``."""
        try:
            refs = tuple(weakref.ref(g) for g in guards)
        except TypeError:  # a guard without weak references: not kept
            return value
        full = self._full_key(key, guards)
        with self._lock:
            self._entries[full] = (refs, value)
            self._entries.move_to_end(full)
            while len(self._entries) > self.maxsize:
                self._entries.popitem(last=False)
        return value

    def reserve(self, n: int) -> int:
        """Hold at least ``n`` entries from now on (a user that knows how many keys it cycles
        through -- a design study's load cases x scenarios -- sizes the cache so that none is
        pushed out before it comes round again); the default size at least.  Returns the size."""
        with self._lock:
            self.maxsize = max(self.default_maxsize, int(n))
            return self.maxsize

    def values(self) -> list[Any]:
        """The stored values, most recently used first."""
        with self._lock:
            return [entry[1] for entry in reversed(self._entries.values())]

    def clear(self) -> None:
        """Drop every entry and reset the counters."""
        with self._lock:
            self._entries.clear()
            self.hits = self.misses = 0

    def __len__(self) -> int:
        return len(self._entries)

    def info(self) -> dict[str, int]:
        """``{"size", "maxsize", "hits", "misses"}``."""
        return {"size": len(self._entries), "maxsize": self.maxsize, "hits": self.hits, "misses": self.misses}

"""FMI 2.0 and 3.0 co-simulation export of the real-time model (3.0 through the native shim).

:func:`export` writes an FMU (built with pythonfmu) whose inputs are a host's rack (or road-wheel
angle), drive and brake torques and road heights, whose parameters are the vehicle file's main
values, and whose outputs are the standard channels; each ``doStep`` advances the same compiled
:class:`~offhighway.realtime.run.RealtimeRun` in its host-input mode.  The FMU embeds the vehicle
data and the road; the host needs Python with offhighway installed (``docs/fmu.md``).
"""
from __future__ import annotations

import importlib

_LAZY = {"export": "exporter", "OffhighwaySlave": "slave"}


def __getattr__(name):
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["export", "OffhighwaySlave"]

"""FMI 2.0 and FMI 3.0 co-simulation export of the real-time model.

:func:`export` writes an FMU (built with pythonfmu; ``fmi_version=3``: an FMI 3.0 one, whose calls
the native C shim answers) whose inputs are a host's rack (or road-wheel angle),
drive and brake torques and road heights, whose parameters are the vehicle file's main values,
and whose outputs are the standard channels; each ``doStep`` advances the same compiled
:class:`~offhighway.realtime.run.RealtimeRun` in its host-input mode.  The FMU embeds the vehicle
data and the road; the host needs Python with offhighway installed (``docs/fmu.md``).
"""

from typing import TYPE_CHECKING

from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {"export": ".exporter", "OffhighwaySlave": ".slave"}
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals())

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from .exporter import export as export
    from .slave import OffhighwaySlave as OffhighwaySlave


__all__ = ["export", "OffhighwaySlave"]

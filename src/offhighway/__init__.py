"""offhighway: off-highway vehicle dynamics -- a multibody reference model, a validated
real-time functional model derived from the same vehicle file, and suspension design.

Quick start::

    import offhighway as oh
    veh = oh.load_vehicle()          # the bundled default 116 kW tractor
    eq = oh.equilibrium(veh)         # static loads and loaded radii (eqs 3.1-3.12)
    print(eq.refined["Fz_tire_f"])   # N, one front tyre

Units are SI everywhere; axes ISO 8855 (x forward, y left, z up).
"""
from __future__ import annotations

from ._version import __version__

from . import comfort, errors, kinematics, maneuvers, road, tire
from .errors import OffhighwayError
from .vehicle import Vehicle, equilibrium, load_vehicle

from .simulate import simulate

#: subpackages imported on first attribute access (``oh.analysis.analyse(...)`` works without an
#: explicit import; the multibody model's Exudyn is loaded only by a user who touches it)
_LAZY_SUBMODULES = ("analysis", "realtime", "multibody", "validation", "wheel", "vehicle", "units", "channels",
                    "result", "fileio", "study", "fmu", "mdf", "surrogate", "tilt", "compare")


def __getattr__(name):
    if name in _LAZY_SUBMODULES:
        import importlib
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY_SUBMODULES))


__all__ = ["__version__", "load_vehicle", "equilibrium", "simulate", "Vehicle", "errors", "OffhighwayError",
           "tire", "road", "kinematics", "maneuvers", "comfort", "analysis", "realtime", "multibody", "validation",
           "wheel", "study", "tilt", "compare"]

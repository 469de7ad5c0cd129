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

from typing import TYPE_CHECKING

from ._version import __version__

from . import errors
from ._lazy import lazy_names
from .errors import OffhighwayError
from .simulate import simulate

#: every other public name and subpackage is imported on first attribute access (``oh.load_vehicle``,
#: ``oh.analysis.analyse(...)`` work without an explicit import): ``import offhighway`` -- and so
#: every command line, ``--help`` included -- loads neither numba nor SciPy, and the multibody
#: model's Exudyn is loaded only by a user who touches it
_LAZY_SUBMODULES = (
    "analysis",
    "realtime",
    "multibody",
    "validation",
    "wheel",
    "vehicle",
    "units",
    "channels",
    "result",
    "fileio",
    "study",
    "fmu",
    "mdf",
    "surrogate",
    "tilt",
    "compare",
    "comfort",
    "kinematics",
    "maneuvers",
    "road",
    "tire",
)
__getattr__, __dir__ = lazy_names(
    __name__,
    {"Vehicle": ".vehicle", "equilibrium": ".vehicle", "load_vehicle": ".vehicle", "Result": ".result"},
    globals(),
    _LAZY_SUBMODULES,
)

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from .result import Result as Result
    from .vehicle import Vehicle as Vehicle, equilibrium as equilibrium, load_vehicle as load_vehicle


__all__ = [
    "__version__",
    "load_vehicle",
    "equilibrium",
    "simulate",
    "Vehicle",
    "Result",
    "errors",
    "OffhighwayError",
    *_LAZY_SUBMODULES,
]

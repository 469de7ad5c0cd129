"""offhighway.multibody: the detailed 3D multibody reference model of the tractor on Exudyn.

>>> import offhighway as oh
>>> res = oh.simulate(oh.load_vehicle(), "bump", model="mb")          # doctest: +SKIP

* :class:`MultibodyModel` -- bodies, joints, struts from a Vehicle (``counts()``,
  ``constraint_residuals()``);
* :func:`kc_bench` -- the virtual K&C bench (static solves at prescribed travel and rack);
* :class:`VehicleSimulation` -- tyres (the shared compiled tyre chain with transient slips),
  torques, static equilibrium (``settle()``);
* :class:`~.hydro.HydroStruts` -- the hydro-pneumatic front struts' states and force user
  function (a vehicle with ``[front_suspension.strut]``);
* :class:`HeldStatics`, :func:`mb_static_loads` -- the held static equilibrium on a (sloped) road,
  the wheel loads as one call, the built model reused across roads (a tilt-table sweep);
* :func:`simulate_mb` -- a maneuver -> :class:`~offhighway.result.Result` (all standard channels).

See ``docs/multibody.md``.
"""

from .bench import BenchResult, kc_bench
from .model import MultibodyModel, StrutLaw
from .simulate import DEFAULT_STEP, MultibodyRun, simulate_mb
from .statics import HeldStatics, mb_static_loads
from .vehicle_sim import MbStaticState, VehicleSimulation

__all__ = [
    "MultibodyModel",
    "StrutLaw",
    "kc_bench",
    "BenchResult",
    "VehicleSimulation",
    "MultibodyRun",
    "simulate_mb",
    "DEFAULT_STEP",
    "HeldStatics",
    "mb_static_loads",
    "MbStaticState",
]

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
* :func:`simulate_mb` -- a maneuver -> :class:`~offhighway.result.Result` (all standard channels).

See ``docs/multibody.md``.
"""
from .bench import BenchResult, kc_bench
from .model import MultibodyModel, StrutLaw
from .simulate import DEFAULT_STEP, MultibodyRun, simulate_mb
from .vehicle_sim import VehicleSimulation

__all__ = ["MultibodyModel", "StrutLaw", "kc_bench", "BenchResult", "VehicleSimulation", "MultibodyRun", "simulate_mb",
           "DEFAULT_STEP"]

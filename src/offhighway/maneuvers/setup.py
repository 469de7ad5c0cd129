"""What both vehicle models share when they run a maneuver: the driver, its inputs, its rate.

* :data:`DRIVER_PERIOD`: the driver is a digital controller sampled every
  10 ms in **both** models, so the models see identical command sequences
  whatever their integration steps.  Torques are held between samples; the
  rack follows a first-order hold (it moves from where it is to the new
  command over one period: a rack step would jerk the steering linkage).
* :func:`rack_per_rad`: the steering gain from the K&C tables (rack travel per
  radian of mean road-wheel steer at zero travel) -- replaces the driver's
  placeholder ratio; negative when a rod moving left steers right.
* :func:`make_driver`: the shared :class:`~offhighway.maneuvers.driver.Driver`.
* The driver sees (x, y) of the **front-axle ground point** (chassis-frame
  origin), the chassis **yaw**, and the chassis reference point's forward
  speed ``chassis.vx``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .driver import Driver

if TYPE_CHECKING:
    from ..kinematics.tables import KCTables
    from ..vehicle.model import Vehicle
    from .standard import Maneuver

#: driver sample period [s], both models
DRIVER_PERIOD = 0.01


def rack_per_rad(vehicle: Vehicle, kc: KCTables | None = None) -> float:
    """Rack travel per radian of mean road-wheel steer angle at zero travel [m/rad].

    From the K&C tables' steer angle (left +) versus rack at zero travel, by a
    central difference over the rack grid's middle cells."""
    if kc is None:
        from ..kinematics import kc_tables

        stroke = vehicle.steering.stroke
        kc = kc_tables(vehicle, travel=np.array([-0.005, 0.0, 0.005]), rack=np.linspace(-0.1, 0.1, 5) * stroke)
    i0 = int(np.argmin(np.abs(kc.travel)))
    j = int(np.argmin(np.abs(kc.rack)))
    j0, j1 = max(j - 1, 0), min(j + 1, len(kc.rack) - 1)
    steer = 0.5 * (kc.get("left", "steer")[i0] + kc.get("right", "steer")[i0])
    slope = (steer[j1] - steer[j0]) / (kc.rack[j1] - kc.rack[j0])
    return float(1.0 / slope)


def make_driver(vehicle: Vehicle, maneuver: Maneuver, kc: KCTables | None = None) -> Driver:
    """The driver both models use for ``maneuver`` (steering gain from the kinematics)."""
    return Driver.for_vehicle(vehicle, maneuver, rack_per_rad=rack_per_rad(vehicle, kc))

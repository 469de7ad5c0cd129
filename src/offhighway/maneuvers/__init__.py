"""Standard maneuvers (as data), reference paths and the shared driver.

``standard(name, vehicle)`` -> :class:`Maneuver`; ``Driver.for_vehicle(vehicle, maneuver)``
-> the driver both vehicle models call at each step.
"""
from .driver import Driver, driver_step, driver_step_compiled
from .path import Lane, Path, iso3888_1_lanes, iso3888_2_lanes, lane_change_path, straight
from .standard import Maneuver, Steer, UnknownManeuverError, describe, names, standard

__all__ = ["Maneuver", "Steer", "standard", "names", "describe", "UnknownManeuverError", "Driver",
           "driver_step", "driver_step_compiled", "Path", "Lane", "straight", "lane_change_path",
           "iso3888_1_lanes", "iso3888_2_lanes"]

"""Standard maneuvers (as data), reference paths and the shared driver.

``standard(name, vehicle)`` -> :class:`Maneuver`; ``Driver.for_vehicle(vehicle, maneuver)``
-> the driver both vehicle models call at each step.
"""

from typing import TYPE_CHECKING

from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "Driver": ".driver",
    "driver_step": ".driver",
    "driver_step_compiled": ".driver",
    "Lane": ".path",
    "Path": ".path",
    "iso3888_1_lanes": ".path",
    "iso3888_2_lanes": ".path",
    "lane_change_path": ".path",
    "straight": ".path",
    "Maneuver": ".standard",
    "Steer": ".standard",
    "UnknownManeuverError": ".standard",
    "describe": ".standard",
    "names": ".standard",
    "standard": ".standard",
}
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals())

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from .driver import Driver as Driver, driver_step as driver_step, driver_step_compiled as driver_step_compiled
    from .path import (
        Lane as Lane,
        Path as Path,
        iso3888_1_lanes as iso3888_1_lanes,
        iso3888_2_lanes as iso3888_2_lanes,
        lane_change_path as lane_change_path,
        straight as straight,
    )
    from .standard import (
        Maneuver as Maneuver,
        Steer as Steer,
        UnknownManeuverError as UnknownManeuverError,
        describe as describe,
        names as names,
        standard as standard,
    )


__all__ = [
    "Maneuver",
    "Steer",
    "standard",
    "names",
    "describe",
    "UnknownManeuverError",
    "Driver",
    "driver_step",
    "driver_step_compiled",
    "Path",
    "Lane",
    "straight",
    "lane_change_path",
    "iso3888_1_lanes",
    "iso3888_2_lanes",
]

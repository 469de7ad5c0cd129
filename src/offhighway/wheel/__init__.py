"""One wheel on the road, shared by both vehicle models: the TYDEX/ISO W-axis geometry
(:mod:`.geometry`), the tyre-on-road chain from the wheel's state to its wrench
(:mod:`.tire_on_road`) and the drive/brake torque law (:mod:`.torques`)."""

from typing import TYPE_CHECKING

from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "radial_contact": ".geometry",
    "slips": ".geometry",
    "w_axis_frame": ".geometry",
    "wrench_on_center": ".geometry",
    "BRAKE_EPS": ".torques",
    "spin_torque": ".torques",
    "wheel_shares": ".torques",
    "AIRBORNE_RATE": ".tire_on_road",
    "RESULT_NAMES": ".tire_on_road",
    "VERTICAL_TABLE": ".tire_on_road",
    "effective_radius": ".tire_on_road",
    "pack_tire": ".tire_on_road",
    "tire_on_grid": ".tire_on_road",
}
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals())

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from .geometry import (
        radial_contact as radial_contact,
        slips as slips,
        w_axis_frame as w_axis_frame,
        wrench_on_center as wrench_on_center,
    )
    from .tire_on_road import (
        AIRBORNE_RATE as AIRBORNE_RATE,
        RESULT_NAMES as RESULT_NAMES,
        VERTICAL_TABLE as VERTICAL_TABLE,
        effective_radius as effective_radius,
        pack_tire as pack_tire,
        tire_on_grid as tire_on_grid,
    )
    from .torques import BRAKE_EPS as BRAKE_EPS, spin_torque as spin_torque, wheel_shares as wheel_shares


__all__ = [
    "radial_contact",
    "slips",
    "w_axis_frame",
    "wrench_on_center",
    "BRAKE_EPS",
    "spin_torque",
    "wheel_shares",
    "AIRBORNE_RATE",
    "RESULT_NAMES",
    "VERTICAL_TABLE",
    "effective_radius",
    "pack_tire",
    "tire_on_grid",
]

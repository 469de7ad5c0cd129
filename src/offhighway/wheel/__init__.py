"""One wheel on the road, shared by both vehicle models: the TYDEX/ISO W-axis geometry
(:mod:`.geometry`), the tyre-on-road chain from the wheel's state to its wrench
(:mod:`.tire_on_road`) and the drive/brake torque law (:mod:`.torques`)."""
from .geometry import radial_contact, slips, w_axis_frame, wrench_on_center
from .torques import BRAKE_EPS, spin_torque, wheel_shares
from .tire_on_road import AIRBORNE_RATE, RESULT_NAMES, VERTICAL_TABLE, effective_radius, pack_tire, tire_on_grid

__all__ = ["radial_contact", "slips", "w_axis_frame", "wrench_on_center", "BRAKE_EPS", "spin_torque",
           "wheel_shares", "AIRBORNE_RATE", "RESULT_NAMES", "VERTICAL_TABLE", "effective_radius", "pack_tire",
           "tire_on_grid"]

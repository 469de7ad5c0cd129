"""The parts a vehicle is made of, as values: rigid bodies, the front suspension's spring,
damper and corner, the steering and the drive (SI units, chassis frame, ISO 8855: x forward,
y left, z up; hardpoints of the left front wheel, the right side mirrored unless the file gives
``hardpoints_right``).

Below the vehicle file's assembly (:mod:`.assembly`), which builds them, and the vehicle
(:mod:`.model`), which holds them; :mod:`.model` names them too (their public path).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, cast

import numpy as np

from .._typing import FloatArray


@dataclass(frozen=True)
class Body:
    """A rigid body: mass [kg], inertia tensor about its CoG in chassis axes [kg m^2], CoG [m]."""

    name: str
    mass: float
    inertia: np.ndarray
    cog: np.ndarray


@dataclass(frozen=True)
class Spring:
    """Suspension spring along R1-R2.  ``force(length)`` is the compression force [N] (pushes R1, R2 apart)."""

    type: str
    design_length: float
    rate: float | None = None
    force_at_design: float | None = None
    table_length: np.ndarray | None = None
    table_force: np.ndarray | None = None

    def force(self, length: float | FloatArray) -> FloatArray | float:
        """Spring force [N], positive in compression, at spring length ``length`` [m]."""
        if self.type == "linear":  # a linear spring has its rate and design force (assembly)
            f0, rate = cast(float, self.force_at_design), cast(float, self.rate)
            out: FloatArray | float = f0 + rate * (self.design_length - np.asarray(length, dtype=float))
            return out
        return np.interp(length, cast(FloatArray, self.table_length), cast(FloatArray, self.table_force))

    def stiffness(self, length: float | None = None) -> float:
        """-dF/dlength [N/m] (the rate); for a table, the local slope at ``length`` (design if None)."""
        if self.type == "linear":
            return float(cast(float, self.rate))
        x = self.design_length if length is None else float(length)
        tl, tf = cast(FloatArray, self.table_length), cast(FloatArray, self.table_force)  # a table spring has both
        i = int(np.clip(np.searchsorted(tl, x) - 1, 0, len(tl) - 2))
        dl = tl[i + 1] - tl[i]
        return float(-(tf[i + 1] - tf[i]) / dl)


@dataclass(frozen=True)
class Damper:
    """Damper along R1-R2.  ``force(v)`` is the force [N] resisting extension velocity ``v`` [m/s]
    (positive in rebound, i.e. the element pulls R1 and R2 together when extending)."""

    type: str
    coefficient: float | None = None
    table_velocity: np.ndarray | None = None
    table_force: np.ndarray | None = None

    def force(self, velocity: float | FloatArray) -> FloatArray | float:
        """Damper force [N] at extension velocity ``velocity`` [m/s] (positive in rebound)."""
        v = np.asarray(velocity, dtype=float)
        if self.type == "linear":  # a linear damper has its coefficient (assembly)
            out: FloatArray | float = cast(float, self.coefficient) * v
        else:
            out = np.interp(v, cast(FloatArray, self.table_velocity), cast(FloatArray, self.table_force))
        return out


@dataclass(frozen=True)
class FrontSuspension:
    type: str
    hardpoints: Mapping[str, np.ndarray]
    hardpoints_right: Mapping[str, np.ndarray]
    travel_min: float
    travel_max: float
    spring: Spring
    damper: Damper
    #: the hydro-pneumatic strut (:class:`offhighway.suspension.hydropneumatic.HydroStrut`), if the
    #: file has ``[front_suspension.strut]``; None: the spring and damper are the strut
    strut: Any = None
    #: the bump and rebound stops (:class:`offhighway.suspension.end_stops.EndStops`)
    end_stops: Any = None
    #: the body the damper's lower point R1 is on (double wishbone: "spindle", "lower_wishbone",
    #: "upper_wishbone"; the McPherson strut's R1 is on the upright)
    damper_mount: str = "spindle"


@dataclass(frozen=True)
class Steering:
    stroke: float
    axis: np.ndarray


@dataclass(frozen=True)
class Drive:
    layout: str
    front_torque_share: float
    engine_power: float
    max_wheel_torque: float
    max_brake_torque: float
    brake_front_share: float

"""In-memory vehicle: validated parameters in SI units, chassis frame.

Chassis frame (ISO 8855): x forward, y left, z up; origin on the ground plane
below the midpoint of the front wheel centres, vehicle in its design (static)
position.  Hardpoints are for the left front wheel; the right side is the
mirror image (y -> -y) unless the file gives ``hardpoints_right``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterable, Mapping

import numpy as np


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

    def force(self, length):
        """Spring force [N], positive in compression, at spring length ``length`` [m]."""
        if self.type == "linear":
            return self.force_at_design + self.rate * (self.design_length - np.asarray(length, dtype=float))
        return np.interp(length, self.table_length, self.table_force)

    def stiffness(self, length=None) -> float:
        """-dF/dlength [N/m] (the rate); for a table, the local slope at ``length`` (design if None)."""
        if self.type == "linear":
            return float(self.rate)
        x = self.design_length if length is None else float(length)
        i = int(np.clip(np.searchsorted(self.table_length, x) - 1, 0, len(self.table_length) - 2))
        dl = self.table_length[i + 1] - self.table_length[i]
        return float(-(self.table_force[i + 1] - self.table_force[i]) / dl)


@dataclass(frozen=True)
class Damper:
    """Damper along R1-R2.  ``force(v)`` is the force [N] resisting extension velocity ``v`` [m/s]
    (positive in rebound, i.e. the element pulls R1 and R2 together when extending)."""

    type: str
    coefficient: float | None = None
    table_velocity: np.ndarray | None = None
    table_force: np.ndarray | None = None

    def force(self, velocity):
        v = np.asarray(velocity, dtype=float)
        if self.type == "linear":
            return self.coefficient * v
        return np.interp(v, self.table_velocity, self.table_force)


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


@dataclass(frozen=True)
class Vehicle:
    """A validated vehicle.  All values SI; positions in the chassis frame.

    ``masses`` and ``geometry`` keep the reference study's nomenclature (``m_sp``,
    ``w_f``, ...), also reachable as attributes (``vehicle.m_sp``).

    With ``[[added_masses]]`` in the file, ``masses["m_sp"]``, ``geometry["w_f"]``,
    ``geometry["h_cog"]`` and ``bodies["sprung"]`` are the sprung body *with* them (what every
    model and the equilibrium use); :attr:`bare_sprung` is the file's body without them.

    A vehicle is a value: :meth:`with_changes` and :meth:`with_masses` return a new validated
    vehicle, :meth:`save` writes one as a vehicle file.
    """

    name: str
    source: str
    masses: Mapping[str, float]
    geometry: Mapping[str, float]
    bodies: Mapping[str, Body]
    front_suspension: FrontSuspension
    steering: Steering
    drive: Drive
    tire_files: Mapping[str, Path]
    rear_wheel_center_z: float
    description: str = ""
    raw: Mapping = field(default_factory=dict, repr=False)
    #: inflation pressure [Pa] per axle set by the vehicle file (None: the tyre file's INFLPRES)
    tire_pressures: Mapping[str, float | None] = field(default_factory=dict)
    #: the file's ``[[added_masses]]`` (:class:`~offhighway.vehicle.masses.AddedMass`, SI)
    added_masses: tuple = ()
    #: the file's sprung body without its added masses (mass, CoG ``(-w_f, 0, h_cog)``, inertia)
    bare_sprung: Body | None = None
    #: the folder the file's relative paths (tyres, a surrogate's weights) are resolved against
    base_dir: Path | None = None
    #: Magic Formula coefficients replacing the tyre files' per axle (the file's ``[tire.front]``,
    #: ``[tire.rear]``; SI): ``{"front": {"LMUY": 0.9}}``
    tire_coefficients: Mapping[str, Mapping[str, float]] = field(default_factory=dict)

    def __getattr__(self, name: str):
        # nomenclature shortcuts: vehicle.m_sp, vehicle.w_f, vehicle.track_f ...
        for table in ("masses", "geometry"):
            d = object.__getattribute__(self, table)
            if name in d:
                return d[name]
        raise AttributeError(name)

    @property
    def hardpoints(self) -> Mapping[str, np.ndarray]:
        """Left-front hardpoints, chassis frame [m]."""
        return self.front_suspension.hardpoints

    def hardpoints_side(self, side: str) -> Mapping[str, np.ndarray]:
        """Hardpoints of ``side`` = ``"left"`` or ``"right"``."""
        if side == "left":
            return self.front_suspension.hardpoints
        if side == "right":
            return self.front_suspension.hardpoints_right
        raise ValueError(f"side must be 'left' or 'right', not {side!r}")

    @property
    def total_mass(self) -> float:
        """Mass of the whole vehicle [kg]: every body, wheels and links on both sides."""
        m = self.masses
        return (m["m_sp"] + m["m_axle"] + m["m_steer_cyl"]
                + 2 * (m["m_wheel_f"] + m["m_wheel_r"] + m["m_strut_f"] + m["m_strut_r"]
                       + m["m_wishbone_up"] + m["m_wishbone_low"] + m["m_steer_link"]))

    @property
    def bare_sprung_fields(self) -> dict[str, float]:
        """The bare sprung body as its vehicle-file fields [SI]: ``masses.m_sp`` [kg],
        ``geometry.w_f``, ``geometry.h_cog`` [m]."""
        b = self.bare_sprung if self.bare_sprung is not None else self.bodies["sprung"]
        return {"masses.m_sp": float(b.mass), "geometry.w_f": float(-b.cog[0]), "geometry.h_cog": float(b.cog[2])}

    def with_changes(self, changes: Mapping[str, Any], masses: Iterable | None = None) -> "Vehicle":
        """A new validated vehicle with the dotted vehicle-file keys of ``changes`` replaced, e.g.
        ``{"front_suspension.strut.precharge_pressure": 3.0e6, "tire.front.LMUY": 0.9}``: values
        as the file would give them (plain numbers in the file's ``[units]``, SI unless it has one,
        or strings with a unit where the key takes one; a Magic Formula coefficient SI), and
        ``masses`` (as :meth:`with_masses` takes them) added in the same step.  Raises
        :class:`~offhighway.errors.InvalidValueError` for a key the file does not have (with the
        nearest one it has) and whatever the file's own validation raises for the new values
        (:func:`offhighway.vehicle.variants.derive`; the keys: :mod:`offhighway.vehicle.changes`)."""
        from .variants import derive
        return derive(self, changes=changes, masses=masses)

    def with_masses(self, masses: Iterable) -> "Vehicle":
        """A new validated vehicle with ``masses`` appended to its ``[[added_masses]]``: mappings
        ``{"name", "mass" [kg], "position" [x, 0, z] m chassis frame, "inertia" [Ixx, Iyy, Izz]
        kg m^2 about its own CoG (optional)}`` or objects with those attributes (a study's
        ``PointMass``).  Checked as the file's entries are."""
        from .variants import derive
        return derive(self, masses=masses)

    def save(self, path) -> Path:
        """Write this vehicle as a vehicle file at ``path`` (atomically) that loads to the same
        vehicle; returns the path (:func:`offhighway.vehicle.variants.save_vehicle`)."""
        from .variants import save_vehicle
        return save_vehicle(self, path)

    def tire(self, axle: str):
        """The :class:`~offhighway.tire.Tire` of ``axle`` = ``"front"`` or ``"rear"`` (read on demand):
        the tyre file's, with the file's ``[tire.<axle>]`` coefficients replacing its own
        (:attr:`tire_coefficients`) and at the file's inflation pressure for it when one is set
        (:attr:`tire_pressures`)."""
        coefficients = self.tire_coefficients.get(axle) or {}
        return _changed_tire(str(self.tire_files[axle]), tuple(sorted(coefficients.items())),
                             self.tire_pressures.get(axle), f"{self.source}: tire.{axle}")


@lru_cache(maxsize=128)
def _changed_tire(path: str, coefficients: tuple, pressure: float | None, source: str):
    """The tyre of the file ``path`` with ``coefficients`` ((name, SI value) pairs) replaced and
    at ``pressure`` [Pa] (None: the file's), one object per distinct set (tyres are treated as
    immutable values)."""
    from ..tire import load_tire
    tire = load_tire(path)
    if coefficients:
        tire = tire.with_coefficients(dict(coefficients), source=source)
    return tire if pressure is None else tire.with_pressure(pressure)

"""In-memory vehicle: validated parameters in SI units, chassis frame, and its construction from
a vehicle file's data (:func:`vehicle_from_dict`).

Chassis frame (ISO 8855): x forward, y left, z up; origin on the ground plane
below the midpoint of the front wheel centres, vehicle in its design (static)
position.  Hardpoints are for the left front wheel; the right side is the
mirror image (y -> -y) unless the file gives ``hardpoints_right``.

The vehicle sits on top of its package's modules: the parts it holds (:mod:`.parts`, named here
too), the assembly of a file's tree into them (:mod:`.assembly`, which knows nothing of this
class), the checks that need the whole vehicle (the tyre files, the strut's static load) and the
file data of its variants (:mod:`.variants`) are all below it, so :meth:`Vehicle.with_changes`,
:meth:`Vehicle.with_masses` and :meth:`Vehicle.save` build their vehicle here.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable, Mapping

import numpy as np

from ..errors import InputError
from .assembly import assemble
from .file_checks import _check_tires
from .file_reader import _brief

# the parts keep their public path here
from .parts import Body, Damper, Drive, FrontSuspension, Spring, Steering
from .variants import derived_data, file_text, save_target

if TYPE_CHECKING:  # pragma: no cover
    from ..tire.model import Tire
    from .masses import AddedMass

__all__ = ["Body", "Damper", "Drive", "FrontSuspension", "Spring", "Steering", "Vehicle", "vehicle_from_dict"]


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
    raw: Mapping[str, Any] = field(default_factory=dict, repr=False)
    #: inflation pressure [Pa] per axle set by the vehicle file (None: the tyre file's INFLPRES)
    tire_pressures: Mapping[str, float | None] = field(default_factory=dict)
    #: the file's ``[[added_masses]]`` (:class:`~offhighway.vehicle.masses.AddedMass`, SI)
    added_masses: tuple[AddedMass, ...] = ()
    #: the file's sprung body without its added masses (mass, CoG ``(-w_f, 0, h_cog)``, inertia)
    bare_sprung: Body | None = None
    #: the folder the file's relative paths (tyres, a surrogate's weights) are resolved against
    base_dir: Path | None = None
    #: Magic Formula coefficients replacing the tyre files' per axle (the file's ``[tire.front]``,
    #: ``[tire.rear]``; SI): ``{"front": {"LMUY": 0.9}}``
    tire_coefficients: Mapping[str, Mapping[str, float]] = field(default_factory=dict)

    def __getattr__(self, name: str) -> float:
        # nomenclature shortcuts: vehicle.m_sp, vehicle.w_f, vehicle.track_f ...
        for table in ("masses", "geometry"):
            d: Mapping[str, float] = object.__getattribute__(self, table)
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
        return (
            m["m_sp"]
            + m["m_axle"]
            + m["m_steer_cyl"]
            + 2
            * (
                m["m_wheel_f"]
                + m["m_wheel_r"]
                + m["m_strut_f"]
                + m["m_strut_r"]
                + m["m_wishbone_up"]
                + m["m_wishbone_low"]
                + m["m_steer_link"]
            )
        )

    @property
    def bare_sprung_fields(self) -> dict[str, float]:
        """The bare sprung body as its vehicle-file fields [SI]: ``masses.m_sp`` [kg],
        ``geometry.w_f``, ``geometry.h_cog`` [m]."""
        b = self.bare_sprung if self.bare_sprung is not None else self.bodies["sprung"]
        return {"masses.m_sp": float(b.mass), "geometry.w_f": float(-b.cog[0]), "geometry.h_cog": float(b.cog[2])}

    def with_changes(self, changes: Mapping[str, Any], masses: Iterable[Any] | None = None) -> Vehicle:
        """A new validated vehicle with the dotted vehicle-file keys of ``changes`` replaced, e.g.
        ``{"front_suspension.strut.precharge_pressure": 3.0e6, "tire.front.LMUY": 0.9}``: values
        as the file would give them (plain numbers in the file's ``[units]``, SI unless it has one,
        or strings with a unit where the key takes one; a Magic Formula coefficient SI), and
        ``masses`` (as :meth:`with_masses` takes them) added in the same step.  Raises
        :class:`~offhighway.errors.InvalidValueError` for a key the file does not have (with the
        nearest one it has) and whatever the file's own validation raises for the new values
        (the file data: :func:`offhighway.vehicle.variants.derived_data`; the keys:
        :mod:`offhighway.vehicle.changes`)."""
        data, source, base_dir = derived_data(self, changes=changes, masses=masses)
        return vehicle_from_dict(data, source=source, base_dir=base_dir)

    def with_masses(self, masses: Iterable[Any]) -> Vehicle:
        """A new validated vehicle with ``masses`` appended to its ``[[added_masses]]``: mappings
        ``{"name", "mass" [kg], "position" [x, 0, z] m chassis frame, "inertia" [Ixx, Iyy, Izz]
        kg m^2 about its own CoG (optional)}`` or objects with those attributes (a study's
        ``PointMass``).  Checked as the file's entries are."""
        data, source, base_dir = derived_data(self, masses=masses)
        return vehicle_from_dict(data, source=source, base_dir=base_dir)

    def save(self, path: str | Path) -> Path:
        """Write this vehicle as a vehicle file at ``path`` (atomically: a temporary beside it, then
        a rename) that loads to the same vehicle; returns the path.  The text is validated before it
        is written: it loads to the same vehicle.  A path inside the bundled data folder
        (:func:`offhighway.vehicle.variants.bundled_data_dir`) or an existing folder is an
        :class:`~offhighway.errors.InvalidValueError`: those files are offhighway's own."""
        import tomllib

        from ..fileio import atomic_write_text

        path = Path(path)
        target = save_target(path)
        text = file_text(self, target)
        vehicle_from_dict(tomllib.loads(text), source=str(path), base_dir=target.parent)
        return atomic_write_text(path, text)

    def tire(self, axle: str) -> Tire:
        """The :class:`~offhighway.tire.Tire` of ``axle`` = ``"front"`` or ``"rear"`` (read on demand):
        the tyre file's, with the file's ``[tire.<axle>]`` coefficients replacing its own
        (:attr:`tire_coefficients`) and at the file's inflation pressure for it when one is set
        (:attr:`tire_pressures`)."""
        coefficients = self.tire_coefficients.get(axle) or {}
        return _changed_tire(
            str(self.tire_files[axle]),
            tuple(sorted(coefficients.items())),
            self.tire_pressures.get(axle),
            f"{self.source}: tire.{axle}",
        )


@lru_cache(maxsize=128)
def _changed_tire(path: str, coefficients: tuple[tuple[str, float], ...], pressure: float | None, source: str) -> Tire:
    """The tyre of the file ``path`` with ``coefficients`` ((name, SI value) pairs) replaced and
    at ``pressure`` [Pa] (None: the file's), one object per distinct set (tyres are treated as
    immutable values)."""
    from ..tire.model import load_tire

    tire: Tire = load_tire(path)
    if coefficients:
        tire = tire.with_coefficients(dict(coefficients), source=source)
    return tire if pressure is None else tire.with_pressure(pressure)


def vehicle_from_dict(data: dict[str, Any], source: str = "<memory>", base_dir: Path | str = ".") -> Vehicle:
    """Validate a vehicle given as a nested dict (as parsed from TOML): the file's tree assembled
    into its parts (:func:`~offhighway.vehicle.assembly.assemble`), then the checks that need the
    whole vehicle (the tyre files; a strut's static load, :mod:`offhighway.vehicle.strut_load`).

    Raises a subclass of :class:`~offhighway.errors.InputError` naming ``source``, the dotted
    field and the value (abbreviated when too long for one line)."""
    try:
        return _vehicle_from_dict(data, source, base_dir)
    except InputError as exc:
        shown = _brief(exc.value)
        if shown is exc.value:
            raise
        try:
            short = type(exc)(exc.source, exc.field, shown, exc.reason)
        except TypeError:  # a subclass with its own signature: keep it
            raise exc from None
        raise short from exc


def _vehicle_from_dict(data: dict[str, Any], source: str, base_dir: Path | str) -> Vehicle:
    veh = Vehicle(**assemble(data, source, base_dir))
    _check_tires(veh)
    if veh.front_suspension.strut is not None:
        from .strut_load import check_strut_load

        check_strut_load(veh)
    return veh

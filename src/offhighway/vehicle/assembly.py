"""The vehicle file's tree assembled into a vehicle's parts: bodies, added masses, spring, damper,
strut, end stops, steering and drive, as the fields of a :class:`~offhighway.vehicle.model.Vehicle`
(:func:`assemble`; reading: :mod:`.file_reader`, checks: :mod:`.file_checks`).  It knows nothing of
the vehicle class: :func:`offhighway.vehicle.model.vehicle_from_dict` builds the vehicle from them."""

from __future__ import annotations

from pathlib import Path
from typing import Any, cast

import numpy as np

from ..errors import GeometryError, InvalidValueError, MissingFieldError
from ..suspension import template_class
from .file_checks import _check_assembles, _check_gyration, _check_hardpoints, _mirror, _read_hardpoints
from .file_reader import _Reader, _brief
from .masses import AddedMass, combined_body
from .parts import Body, Damper, Drive, FrontSuspension, Spring, Steering
from .schema import ADDED_MASS_FIELDS, BODY_MASS_NAMES, MAX_ADDED_MASSES, SCHEMA

#: a point or principal moments, three numbers (the schema's vector3)
Vec3 = tuple[float, float, float]


def assemble(data: dict[str, Any], source: str, base_dir: Path | str) -> dict[str, Any]:
    """The fields of a :class:`~offhighway.vehicle.model.Vehicle` (by name) from a vehicle file's
    tree ``data`` (as parsed from TOML; relative paths against ``base_dir``): every value read and
    checked against the schema, the parts built, the linkage checked to assemble.  The checks that
    need the whole vehicle come once it is built (:func:`offhighway.vehicle.model.vehicle_from_dict`).
    Raises a subclass of :class:`~offhighway.errors.InputError` naming ``source``, the dotted field
    and the value."""
    if not isinstance(data, dict):
        raise InvalidValueError(source, "", data, "a vehicle file is a TOML document of tables")
    file_data = dict(data)  # what the vehicle keeps as its file data: [units] included
    data = dict(data)
    units = data.pop("units", {})
    if not isinstance(units, dict):
        raise InvalidValueError(source, "units", units, "expected a table [units]")
    rd = _Reader(source, Path(base_dir), units)
    v = rd.table("", data, SCHEMA)
    m, g = v["masses"], v["geometry"]
    fs = v["front_suspension"]
    _check_gyration(source, data, v)

    if g["seat_point"] is None:  # on the chassis: from the bare sprung body, not the loaded one
        g["seat_point"] = np.array([-g["w"] + 0.65, 0.0, g["h_cog"] + 0.9])
    if not g["w_f"] < g["w"]:
        raise InvalidValueError(
            source,
            "geometry.w_f",
            data["geometry"]["w_f"],
            f"the sprung-mass CoG must lie between the axles: 0 < w_f < w = {g['w']}",
        )
    bare_sprung = Body("sprung", m["m_sp"], v["inertias"]["I_sp"], np.array([-g["w_f"], 0.0, g["h_cog"]]))
    added = _added_masses(rd, v["added_masses"])
    from .changes import tire_coefficients

    coefficients = tire_coefficients(v["tire"], source)
    if added:
        _combine_added_masses(rd, data["added_masses"], added, bare_sprung, v)
    if not fs["travel_min"] < 0.0 < fs["travel_max"]:
        raise InvalidValueError(
            source,
            "front_suspension.travel_min",
            data["front_suspension"].get("travel_min"),
            "need travel_min < 0 < travel_max (rebound negative, bump positive)",
        )

    stype = fs["type"]
    version = v["meta"]["schema_version"]
    if version not in (1, 2):
        raise InvalidValueError(
            source,
            "meta.schema_version",
            data.get("meta", {}).get("schema_version"),
            "this offhighway reads vehicle files of schema version 1 or 2",
        )
    mount = fs["damper_mount"]
    if stype == "double_wishbone" and mount is None:
        mount = "lower_wishbone" if version == 1 else "spindle"
    elif mount is None:
        mount = "spindle"
    elif stype != "double_wishbone" and mount != "spindle":
        raise InvalidValueError(
            source,
            "front_suspension.damper_mount",
            mount,
            f"a {stype} strut's lower point R1 is on the upright: 'spindle' (or leave it out)",
        )
    hp = _read_hardpoints(rd, "front_suspension.hardpoints", fs["hardpoints"], stype)
    if fs["hardpoints_right"] is None:
        hp_r = _mirror(hp)
    else:
        hp_r = _read_hardpoints(rd, "front_suspension.hardpoints_right", fs["hardpoints_right"], stype)
    _check_hardpoints(rd, "front_suspension.hardpoints", hp, "left", stype)
    _check_hardpoints(rd, "front_suspension.hardpoints_right", hp_r, "right", stype)
    track_hp = float(hp["A"][1] - hp_r["A"][1])
    if abs(track_hp - g["track_f"]) > 1e-3:
        raise GeometryError(
            source,
            "geometry.track_f",
            data["geometry"]["track_f"],
            f"disagrees with the hardpoints: A(left).y - A(right).y = {track_hp:.4f} m",
        )

    design_length = float(np.linalg.norm(hp["R2"] - hp["R1"]))
    spring = _spring(rd, fs["spring"], design_length, data)
    damper = _damper(rd, fs["damper"], data)
    # the strut's design state at the stand-in spring's force; the vehicle's own static load is
    # checked once the vehicle is built (check_strut_load)
    strut = _strut(rd, fs["strut"], float(spring.force(design_length)))
    from ..suspension.end_stops import end_stops_from

    stops = end_stops_from(fs["end_stops"], fs["travel_min"], fs["travel_max"], source)

    st = v["steering"]
    axis = np.asarray(st["axis"], dtype=float)
    n = float(np.linalg.norm(axis))
    if not n > 1e-9 or not np.all(np.isfinite(axis)):
        raise InvalidValueError(source, "steering.axis", axis.tolist(), "must be a non-zero direction")
    _check_assembles(rd, "front_suspension.hardpoints", hp, "left", stype, axis / n, mount)
    _check_assembles(rd, "front_suspension.hardpoints_right", hp_r, "right", stype, axis / n, mount)

    bodies = _bodies(v, hp, g, data)
    return dict(
        name=v["meta"]["name"],
        description=v["meta"]["description"],
        source=source,
        masses=dict(m),
        geometry=dict(g),
        bodies=bodies,
        front_suspension=FrontSuspension(
            stype, hp, hp_r, fs["travel_min"], fs["travel_max"], spring, damper, strut, stops, mount
        ),
        steering=Steering(st["stroke"], axis / n),
        drive=Drive(**v["drive"]),
        tire_files={axle: v["tires"][axle] for axle in ("front", "rear")},
        rear_wheel_center_z=v["rear_axle"]["wheel_center_z"],
        raw=file_data,
        tire_pressures={axle: v["tires"][f"{axle}_pressure"] for axle in ("front", "rear")},
        added_masses=added,
        bare_sprung=bare_sprung,
        base_dir=Path(base_dir),
        tire_coefficients=coefficients,
    )


def _added_masses(rd: _Reader, raw: Any) -> tuple[AddedMass, ...]:
    """The file's ``[[added_masses]]`` (None or absent: none), each entry read against
    :data:`~offhighway.vehicle.schema.ADDED_MASS_FIELDS` (units as any key's), on the centre plane
    (y = 0), with principal moments that a real body can have, under unique names."""
    if raw is None:
        return ()
    if not isinstance(raw, list) or not all(isinstance(e, dict) for e in raw):
        raise InvalidValueError(
            rd.source,
            "added_masses",
            _brief(raw),
            "expected an array of tables [[added_masses]] (name, mass, position, inertia)",
        )
    if len(raw) > MAX_ADDED_MASSES:
        raise InvalidValueError(
            rd.source, "added_masses", _brief(raw), f"{len(raw)} entries: at most {MAX_ADDED_MASSES}"
        )
    out: list[AddedMass] = []
    names: dict[str, int] = {}
    for i, entry in enumerate(raw):
        dotted = f"added_masses[{i}]"
        e = rd.table(dotted, entry, ADDED_MASS_FIELDS)
        name = f"mass {i + 1}" if e["name"] is None else e["name"].strip()
        if not name:
            raise InvalidValueError(rd.source, f"{dotted}.name", entry.get("name"), "expected a non-empty name")
        if name in names:
            raise InvalidValueError(
                rd.source, f"{dotted}.name", name, f"names must be unique (added_masses[{names[name]}] has it)"
            )
        names[name] = i
        pos = e["position"]
        if pos[1] != 0.0:
            raise InvalidValueError(
                rd.source,
                f"{dotted}.position",
                _brief(entry["position"]),
                "y must be 0: both models and the static equilibrium take the sprung CoG on "
                "the centre plane, so a mass off it cannot be placed",
            )
        moments = np.sort(np.asarray(e["inertia"], dtype=float))
        if moments[0] + moments[1] < moments[2] * (1 - 1e-9):
            raise InvalidValueError(
                rd.source,
                f"{dotted}.inertia",
                _brief(entry.get("inertia")),
                "principal moments violate the triangle inequality I1 + I2 >= I3 (no real body has them)",
            )
        out.append(
            AddedMass(
                name,
                float(e["mass"]),
                cast(Vec3, tuple(float(x) for x in pos)),
                cast(Vec3, tuple(float(x) for x in e["inertia"])),
            )
        )
    return tuple(out)


def _combine_added_masses(rd: _Reader, raw: Any, added: tuple[AddedMass, ...], bare: Body, v: dict[str, Any]) -> None:
    """Put the combined sprung body (:func:`~offhighway.vehicle.masses.combined_body`) into the read
    values ``v`` (``masses.m_sp``, ``geometry.w_f``, ``geometry.h_cog``, ``inertias.I_sp``): what
    every model and the equilibrium read.  Its CoG must lie between the axles and above ground."""
    m, c, inertia = combined_body(bare.mass, bare.cog, bare.inertia, added)
    g = v["geometry"]
    w_f, h_cog = float(-c[0]), float(c[2])
    if not 0.0 < w_f < g["w"]:
        raise InvalidValueError(
            rd.source,
            "added_masses",
            _brief(raw),
            f"the loaded sprung CoG lies {w_f:.4g} m behind the front axle: it must lie "
            f"between the axles (0 < w_f < w = {g['w']:g} m)",
        )
    h_lo = SCHEMA["geometry"]["h_cog"].low
    if not h_cog >= h_lo:
        raise InvalidValueError(
            rd.source,
            "added_masses",
            _brief(raw),
            f"the loaded sprung CoG is {h_cog:.4g} m above the ground: at least {h_lo:g} m",
        )
    v["masses"]["m_sp"], g["w_f"], g["h_cog"] = float(m), w_f, h_cog
    v["inertias"]["I_sp"] = inertia


def _strut(rd: _Reader, raw: Any, static_force: float) -> Any:
    """The ``[front_suspension.strut]`` table (None if absent), its design state at the force the
    stand-in spring carries at the design length [N] (values in SI or strings with units)."""
    if raw is None:
        return None
    dotted = "front_suspension.strut"
    if not isinstance(raw, dict):
        raise InvalidValueError(rd.source, dotted, raw, "expected a table [front_suspension.strut]")
    from ..suspension.strut_types import strut_from_table  # the law by its type (a registry)

    return strut_from_table(raw, static_force, rd.base_dir, source=rd.source, prefix=dotted, check_load=False)


def _spring(rd: _Reader, s: dict[str, Any], design_length: float, data: dict[str, Any]) -> Spring:
    src = rd.source
    if s["type"] == "linear":
        for key in ("rate", "force_at_design"):
            if s[key] is None:
                raise MissingFieldError(
                    src, f"front_suspension.spring.{key}", None, "required for a linear spring (type = 'linear')"
                )
        return Spring("linear", design_length, rate=s["rate"], force_at_design=s["force_at_design"])
    for key in ("length", "force"):
        if s[key] is None:
            raise MissingFieldError(
                src, f"front_suspension.spring.{key}", None, "required for a table spring (type = 'table')"
            )
    if len(s["length"]) != len(s["force"]):
        raise InvalidValueError(
            src,
            "front_suspension.spring.force",
            data["front_suspension"]["spring"]["force"],
            f"needs as many values as spring.length ({len(s['length'])})",
        )
    if np.any(np.diff(s["force"]) >= 0):
        raise InvalidValueError(
            src,
            "front_suspension.spring.force",
            data["front_suspension"]["spring"]["force"],
            "compression force must decrease strictly as the spring lengthens",
        )
    return Spring("table", design_length, table_length=s["length"], table_force=s["force"])


def _damper(rd: _Reader, d: dict[str, Any], data: dict[str, Any]) -> Damper:
    src = rd.source
    if d["type"] == "linear":
        if d["coefficient"] is None:
            raise MissingFieldError(
                src, "front_suspension.damper.coefficient", None, "required for a linear damper (type = 'linear')"
            )
        return Damper("linear", coefficient=d["coefficient"])
    for key in ("velocity", "force"):
        if d[key] is None:
            raise MissingFieldError(
                src, f"front_suspension.damper.{key}", None, "required for a table damper (type = 'table')"
            )
    vel, force = d["velocity"], d["force"]
    if len(vel) != len(force):
        raise InvalidValueError(
            src,
            "front_suspension.damper.force",
            data["front_suspension"]["damper"]["force"],
            f"needs as many values as damper.velocity ({len(vel)})",
        )
    if np.any(vel * force < 0):
        raise InvalidValueError(
            src,
            "front_suspension.damper.force",
            data["front_suspension"]["damper"]["force"],
            "a damper dissipates: force must have the sign of velocity (rebound +)",
        )
    return Damper("table", table_velocity=vel, table_force=force)


def _bodies(v: dict[str, Any], hp: dict[str, np.ndarray], g: dict[str, float], data: dict[str, Any]) -> dict[str, Body]:
    """Bodies of the left side (and the centre ones) with their CoGs in the chassis frame."""
    cogs = v["cogs"]
    hp_cog = template_class(v["front_suspension"]["type"]).body_cogs(hp)  # CoGs set by the linkage
    default_cog = {
        "sprung": np.array([-g["w_f"], 0.0, g["h_cog"]]),
        "axle": np.array([g["x_axle_cog"], 0.0, g["z_axle_cog"]]),
        "wheel_f": hp_cog["wheel_f"],
        "wheel_r": np.array([-g["w"], g["track_r"] / 2, v["rear_axle"]["wheel_center_z"]]),
        "strut_f": hp_cog["strut_f"],
        "strut_r": np.array([-g["w"], g["track_r"] / 2, v["rear_axle"]["wheel_center_z"]]),
        "wishbone_up": hp_cog["wishbone_up"],
        "wishbone_low": hp_cog["wishbone_low"],
        "steer_link": hp_cog["steer_link"],
        "steer_cyl": np.array([hp["N"][0], 0.0, hp["N"][2]]),
    }
    out = {}
    for body, mname in BODY_MASS_NAMES.items():
        cog = cogs.get(body) if body in cogs else None
        out[body] = Body(
            body,
            v["masses"][mname],
            v["inertias"][f"I_{mname[2:]}"],
            np.asarray(default_cog[body] if cog is None else cog, dtype=float),
        )
    return out

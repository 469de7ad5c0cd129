"""The vehicle file's checks beyond single values: hardpoints against their template, the
linkage assembling at its design position (solved once per distinct linkage), the bodies' radii of
gyration, the tyre files readable; each raises a one-line typed error naming the file and the dotted
field (:mod:`offhighway.errors`)."""

from __future__ import annotations

import hashlib
import math
import os
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import (
    FileFormatError,
    GeometryError,
    InputError,
    InvalidValueError,
    MissingFieldError,
    OffhighwayError,
    UnknownFieldError,
)
from ..suspension import template_class
from .file_reader import COINCIDENT_TOL, _Reader, _brief, _cut, _join, _suggest, _why
from .schema import (
    BODY_MASS_NAMES,
    Field,
    GYRATION_RADIUS,
    MAX_COORDINATE,
    SUSPENSION_HARDPOINTS,
    TIRE_PARAMETER_RANGES,
)

if TYPE_CHECKING:  # pragma: no cover
    from .model import Vehicle


def _read_hardpoints(rd: _Reader, dotted: str, raw: Any, susp_type: str) -> dict[str, np.ndarray]:
    """One side's hardpoints [m]: finite, within +-``MAX_COORDINATE`` of the origin, none coincident."""
    names = SUSPENSION_HARDPOINTS[susp_type]
    if raw is None:
        raise MissingFieldError(rd.source, dotted, raw, f"a table of hardpoints {list(names)} is required")
    if not isinstance(raw, dict):
        raise InvalidValueError(rd.source, dotted, _brief(raw), f"expected a table of hardpoints {list(names)}")
    for key in raw:
        if key not in names:
            raise UnknownFieldError(
                rd.source,
                _join(dotted, key),
                _brief(raw[key]),
                f"not a {susp_type} hardpoint{_suggest(key, names)[11:]}",
            )
    pts: dict[str, np.ndarray] = {}
    spec = Field("vector3", "length", check=None)
    for name, meaning in names.items():
        if name not in raw:
            raise MissingFieldError(rd.source, f"{dotted}.{name}", None, f"required hardpoint ({meaning})")
        v = rd.array(f"{dotted}.{name}", raw[name], spec, 3)
        if not np.all(np.isfinite(v)):
            raise GeometryError(rd.source, f"{dotted}.{name}", raw[name], "hardpoint coordinates must be finite")
        if np.any(np.abs(v) > MAX_COORDINATE):
            raise GeometryError(
                rd.source,
                f"{dotted}.{name}",
                raw[name],
                f"outside the physical range: each coordinate within +-{MAX_COORDINATE:g} m "
                f"of the chassis origin ({v.tolist()} m in SI)",
            )
        pts[name] = v
    keys = list(pts)
    for i, a in enumerate(keys):
        for b in keys[i + 1 :]:
            d = float(np.linalg.norm(pts[a] - pts[b]))
            if d < COINCIDENT_TOL:
                raise GeometryError(
                    rd.source,
                    f"{dotted}.{b}",
                    raw[b],
                    f"coincides with hardpoint {a} ({d * 1e3:.3f} mm apart; "
                    f"hardpoints must be >= {COINCIDENT_TOL * 1e3:g} mm apart)",
                )
    return pts


def _check_hardpoints(rd: _Reader, dotted: str, hp: dict[str, np.ndarray], side: str, stype: str) -> None:
    """The suspension type's geometry rules (its template's :meth:`check`); the first violation
    raises, naming the hardpoint."""
    for name, value, what in template_class(stype, rd.source).check(hp, side):
        raise GeometryError(rd.source, f"{dotted}.{name}", value, what)


def _check_assembles(
    rd: _Reader, dotted: str, hp: dict[str, np.ndarray], side: str, stype: str, axis: np.ndarray, mount: str
) -> None:
    """The linkage must assemble and move at its design position: a loop Jacobian that is singular
    there (an arm's ball joint on its hinge axis, a tie rod in line with the steering arm) is a
    :class:`~offhighway.kinematics.KinematicsError` (a :class:`GeometryError`) naming ``dotted``."""
    key = (
        stype,
        side,
        mount,
        np.asarray(axis, dtype=float).tobytes(),
        tuple((name, np.asarray(hp[name], dtype=float).tobytes()) for name in sorted(hp)),
    )
    if key in _ASSEMBLES_CHECKED:
        return
    from ..suspension.loop_solver import design_sign

    tpl = template_class(stype, rd.source)(hp, axis, side, mount)
    # all that a loop solve at the design position can raise: the Jacobian singular there
    design_sign(tpl, rd.source, dotted)
    if len(_ASSEMBLES_CHECKED) >= _ASSEMBLES_CHECKED_KEPT:
        _ASSEMBLES_CHECKED.clear()
    _ASSEMBLES_CHECKED.add(key)


#: linkages that passed :func:`_check_assembles` (the check costs ~4 ms a side): variants of a vehicle
#: that keep its hardpoints are not checked again
_ASSEMBLES_CHECKED: set[tuple[str, str, str, bytes, tuple[tuple[str, bytes], ...]]] = set()
_ASSEMBLES_CHECKED_KEPT = 64


def _check_gyration(source: str, data: dict[str, Any], v: dict[str, Any]) -> None:
    """Each body's principal moments [kg m^2] against its mass [kg]: the radius of gyration
    ``sqrt(I/m)`` of each must lie within ``GYRATION_RADIUS`` (a tensor that does not fit its
    mass is a unit or a typing slip: 2100 kg*m^2 written for a 30 kg wishbone)."""
    lo, hi = GYRATION_RADIUS
    for _body, mname in BODY_MASS_NAMES.items():
        iname = f"I_{mname[2:]}"
        mass = v["masses"][mname]
        eig = np.linalg.eigvalsh(v["inertias"][iname])
        k = np.sqrt(np.maximum(eig, 0.0) / mass)
        if np.any(k < lo) or np.any(k > hi):
            raise InvalidValueError(
                source,
                f"inertias.{iname}",
                _brief(data["inertias"][iname]),
                f"principal moments {[float(f'{e:.4g}') for e in eig]} kg*m^2 of a "
                f"{mass:g} kg body (masses.{mname}) give radii of gyration "
                f"{[float(f'{x:.3g}') for x in k]} m; a real body's lie within {lo:g} .. {hi:g} m",
            )


def _mirror(hp: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    return {k: v * np.array([1.0, -1.0, 1.0]) for k, v in hp.items()}


#: tyre files that passed :func:`_check_tires`, by (absolute path, BLAKE2 digest of the bytes): a
#: vehicle variant re-validated from the same files does not parse them again
_TIRES_CHECKED: set[tuple[str, bytes]] = set()
_TIRES_CHECKED_KEPT = 64


def _tire_file_stamp(path: str | os.PathLike[str]) -> tuple[str, bytes] | None:
    """(absolute path, digest of its content) of a tyre file, None if it cannot be read (the
    parser then reports why)."""
    try:
        with open(path, "rb") as fh:
            digest = hashlib.blake2b(fh.read(), digest_size=20).digest()
    except (OSError, TypeError, ValueError):
        return None
    return (os.path.abspath(os.fspath(path)), digest)


def _check_tires(veh: Vehicle) -> None:
    """Each tyre file must be a tyre property file whose parameters of
    :data:`~offhighway.vehicle.schema.TIRE_PARAMETER_RANGES` lie in their ranges.  Its errors
    name the vehicle file and field as well as the tyre file:
    ``vehicle.toml: tires.front = 'x.tir': x.tir: line 3: ...``."""
    raw_tires = veh.raw.get("tires", {}) if isinstance(veh.raw, dict) else {}
    for axle, path in veh.tire_files.items():
        stamp = _tire_file_stamp(path)
        if stamp is not None and stamp in _TIRES_CHECKED:
            continue
        field, raw = f"tires.{axle}", _brief(raw_tires.get(axle, str(path)))
        try:
            _check_tire_file(path)
        except InputError as exc:
            try:
                err = type(exc)(veh.source, field, raw, _cut(str(exc)))
            except TypeError:
                err = FileFormatError(veh.source, field, raw, _cut(str(exc)))
            raise err from exc
        except OffhighwayError as exc:
            raise FileFormatError(veh.source, field, raw, _cut(str(exc))) from exc
        except OSError as exc:  # the file went away or became unreadable since the check
            raise FileFormatError(veh.source, field, raw, f"cannot read tyre property file ({_why(exc)})") from None
        if stamp is not None:
            if len(_TIRES_CHECKED) >= _TIRES_CHECKED_KEPT:
                _TIRES_CHECKED.clear()
            _TIRES_CHECKED.add(stamp)
    from ..tire.model import load_tire

    for axle in veh.tire_coefficients:  # the changed tyre must be a valid one (its error names the key)
        veh.tire(axle)
    for axle, pressure in veh.tire_pressures.items():
        if pressure is None:
            continue
        field = f"tires.{axle}_pressure"
        if load_tire(veh.tire_files[axle]).mf_version == 52:
            raise InvalidValueError(
                veh.source,
                field,
                pressure,
                f"needs an MF 6.x tyre file (FITTYP 61/62); tires.{axle} is MF 5.2, "
                "whose equations have no inflation pressure",
            )
        try:
            veh.tire(axle)
        except InputError as exc:
            raise InvalidValueError(veh.source, field, pressure, _cut(str(exc))) from exc


def _check_tire_file(path: str | os.PathLike[str]) -> None:
    """Read the tyre property file ``path``; its parameters the models need at once must lie in
    their physical ranges (errors name the tyre file and its line)."""
    from ..tire.tir import read_tir

    tir = read_tir(path)
    for name, (lo, hi, unit) in TIRE_PARAMETER_RANGES.items():
        val = tir.get_si(name, required=True)
        if not (math.isfinite(val) and lo <= val <= hi):
            raise InvalidValueError(
                path, f"line {tir.line_of(name)}: {name}", val, f"must lie within {lo:g} .. {hi:g} {unit} (SI)"
            )

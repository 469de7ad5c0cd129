"""Road specs: one string names a road file or a generated road (``offhighway road show SPEC``).

Grammar (generator names and keys are case-insensitive)::

    SPEC  := ROAD[:grade=DEG][:cross=DEG][:ramp=M[:ramp_x=M]]
                                                   any road, with a constant slope laid under it
    ROAD  := flat                                  the level plane z = 0
           | bump                                  the default half-sine bump (see offhighway.road.bump)
           | iso5008[:smooth|rough]                ISO 5008 track, synthetic stand-in (default smooth)
           | iso8608[:CLASS[:SEED]][:KEY=VALUE]... ISO 8608 random road; keys length, dx, seed, class
           | PATH.crg | PATH.rdf                   an OpenCRG or Adams RDF road file
    SPEC  := tilt:beta=DEG[:heading=DEG]            the tilt table's platform (no grade/cross on it)

``grade=DEG`` and ``cross=DEG`` (degrees, each at most once, in any order, after the road's
own options) add the plane ``x tan(grade) + y tan(cross)`` (:func:`offhighway.road.sloped`):
a positive grade rises towards +x, a positive cross slope towards +y (the left of a vehicle
driving along +x).  ``flat:grade=5:cross=10`` is a plane; ``track.crg:cross=5`` a measured road
on a cross slope.  ``ramp=M`` (with a grade or a cross slope) makes the slope ramp in from level
along x over M metres from ``ramp_x=M`` (default 0): ``flat:cross=10:ramp=15:ramp_x=5`` is level
up to x = 5 m and on the full 10 deg cross slope from x = 20 m (:class:`~offhighway.road.slope.SlopedRoad`).
``tilt:beta=30:heading=90`` is :func:`offhighway.road.tilt_plane` (heading
0 left side up, 90 nose up, 180 right side up, 270 nose down; default 0).

ISO 8608 values and their bounds (chosen so that a typo cannot ask for gigabytes; the
library call :func:`~offhighway.road.iso8608.iso8608` has only the looser bound of
:data:`~offhighway.road.iso8608.MAX_PROFILE_POINTS` stations):

* CLASS: one letter A ... H (default C);
* SEED: a decimal integer 0 ... 2**63 - 1 (default 0);
* ``length`` [m]: 1 ... :data:`MAX_SPEC_LENGTH_M` = 100 km (default 200 m);
* ``dx`` [m]: :data:`MIN_SPEC_DX_M` = 1 mm ... :data:`MAX_SPEC_DX_M` = 1 m (default 0.05 m);
* ``length / dx``: 16 ... :data:`~offhighway.road.iso8608.MAX_PROFILE_POINTS` stations.

Slope bounds: ``grade``, ``cross`` with |angle| < :data:`~offhighway.road.slope.MAX_SLOPE_DEG`
= 60 deg; ``ramp`` in (0, :data:`MAX_SPEC_LENGTH_M`] m, |``ramp_x``| <= :data:`MAX_SPEC_LENGTH_M` m; ``beta`` in [0, 60) deg, ``heading`` in [0, 360) deg.

A malformed spec raises :class:`~offhighway.errors.InvalidValueError` with source
``"<argument>"``, naming the spec, the part that is wrong and what would be valid.  A file
that cannot be read raises the reader's error, naming the file path.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import InvalidValueError
from ..checks import finite_number
from .iso8608 import MAX_PROFILE_POINTS, MAX_SEED, check_class
from .slope import MAX_SLOPE_DEG

if TYPE_CHECKING:
    from .base import Road

#: longest ISO 8608 road a spec may ask for [m]
MAX_SPEC_LENGTH_M = 100_000.0
#: shortest ISO 8608 road a spec may ask for [m]
MIN_SPEC_LENGTH_M = 1.0
#: sampling step bounds of an ISO 8608 spec [m]
MIN_SPEC_DX_M, MAX_SPEC_DX_M = 0.001, 1.0

#: the grammar in one line, for messages and help texts
SPEC_SYNTAX = (
    "a .crg/.rdf file, flat, bump, iso5008[:smooth|rough] or "
    "iso8608[:CLASS[:SEED]][:length=M][:dx=M] (CLASS A-H, SEED 0 ... 2**63-1, "
    f"length {MIN_SPEC_LENGTH_M:g} ... {MAX_SPEC_LENGTH_M:g} m, "
    f"dx {MIN_SPEC_DX_M:g} ... {MAX_SPEC_DX_M:g} m), each optionally followed by "
    f":grade=DEG and/or :cross=DEG (|angle| < {MAX_SLOPE_DEG:g} deg) and then "
    f":ramp=M[:ramp_x=M] (ramp-in length and start); or "
    f"tilt:beta=DEG[:heading=DEG] (beta 0 ... <{MAX_SLOPE_DEG:g}, heading 0 ... <360 deg)"
)

_SRC = "<argument>"
_GENERATORS = ("flat", "bump", "iso5008", "iso8608", "tilt")
#: the keys that lay a slope under any road spec
_SLOPE_KEYS = ("grade", "cross", "ramp", "ramp_x")


def _fail(spec: object, part: str, value: object, reason: str) -> InvalidValueError:
    return InvalidValueError(_SRC, f"road spec {spec!r}: {part}", value, f"{reason}; valid: {SPEC_SYNTAX}")


def _number(
    spec: object, part: str, text: object, low: float | None, high: float | None, unit: str, **bounds: bool
) -> float:
    """A number option within ``low`` ... ``high`` [``unit``] (``bounds``: ``low_open``,
    ``high_open`` of :func:`~offhighway.checks.finite_number`), else the spec's typed error."""
    try:
        return finite_number(_SRC, part, text, low, high, unit=unit, **bounds)
    except InvalidValueError as exc:
        raise _fail(spec, part, text, exc.reason) from None


def _seed(spec: object, text: str) -> int:
    t = text.strip()
    if not re.fullmatch(r"[0-9]{1,19}", t) or int(t) > MAX_SEED:
        raise _fail(spec, "SEED", text, f"must be a decimal integer from 0 to {MAX_SEED}")
    return int(t)


def _road_class(spec: object, text: str) -> str:
    try:
        return check_class(text, _SRC)
    except InvalidValueError as exc:
        raise _fail(spec, "CLASS", text, exc.reason) from None


def _angle(
    spec: object, part: str, text: str, low: float = -MAX_SLOPE_DEG, high: float = MAX_SLOPE_DEG, low_open: bool = True
) -> float:
    """An angle option [deg] as radians, bounded (upper bound open)."""
    return math.radians(_number(spec, part, text, low, high, "deg", low_open=low_open, high_open=True))


def _key_value(part: str) -> tuple[str, str] | None:
    """``(key, value)`` of a ``KEY=VALUE`` part (key lower-cased), or None."""
    if "=" not in part:
        return None
    key, value = (s.strip() for s in part.split("=", 1))
    return key.lower(), value


def _split_slope(spec: object, parts: list[str]) -> tuple[list[str], dict[str, float]]:
    """``(parts, slope)``: the trailing ``grade=``/``cross=`` parts taken off ``parts``;
    ``slope`` is ``{}`` or ``{"grade", "cross"}`` [rad] (a key not given is 0)."""
    found: dict[str, float] = {}
    while parts:
        kv = _key_value(parts[-1])
        if kv is None or kv[0] not in _SLOPE_KEYS:
            break
        if kv[0] in found:
            raise _fail(spec, "option", parts[-1], f"{kv[0]} given twice")
        if kv[0] == "ramp":
            found[kv[0]] = _ramp_number(spec, kv[0], kv[1], 0.0, True)
        elif kv[0] == "ramp_x":
            found[kv[0]] = _ramp_number(spec, kv[0], kv[1], -MAX_SPEC_LENGTH_M, False)
        else:
            found[kv[0]] = _angle(spec, kv[0], kv[1])
        parts = parts[:-1]
    if not found:
        return parts, {}
    if "grade" not in found and "cross" not in found:
        raise _fail(
            spec,
            "option",
            ":".join(f"{k}={v}" for k, v in found.items()),
            "ramp and ramp_x need a grade=DEG or cross=DEG to ramp in",
        )
    if "ramp_x" in found and "ramp" not in found:
        raise _fail(spec, "option", f"ramp_x={found['ramp_x']}", "ramp_x needs the ramp length ramp=M")
    out = {"grade": found.get("grade", 0.0), "cross": found.get("cross", 0.0)}
    if "ramp" in found:
        out.update(ramp=found["ramp"], ramp_x=found.get("ramp_x", 0.0))
    return parts, out


def _ramp_number(spec: object, part: str, text: str, low: float, low_open: bool) -> float:
    """A ramp length or start [m] within the spec bounds."""
    return _number(spec, part, text, low, MAX_SPEC_LENGTH_M, "m", low_open=low_open)


def _misplaced_slope(spec: object, part: str) -> None:
    kv = _key_value(part)
    if kv is not None and kv[0] in _SLOPE_KEYS:
        raise _fail(spec, "option", part, "grade and cross come after the road's own options")


def _tilt(spec: object, rest: list[str]) -> tuple[str, dict[str, Any]]:
    args: dict[str, Any] = {}
    for part in rest:
        kv = _key_value(part)
        if kv is None or kv[0] not in ("beta", "heading"):
            raise _fail(
                spec,
                "option",
                part,
                "tilt takes beta=DEG and heading=DEG (a plane with a grade and "
                "a cross slope is flat:grade=DEG:cross=DEG)",
            )
        key, value = kv
        if key in args:
            raise _fail(spec, "option", part, f"{key} given twice")
        if key == "beta":
            args[key] = _angle(spec, "beta", value, 0.0, MAX_SLOPE_DEG, low_open=False)
        else:
            args[key] = _angle(spec, "heading", value, 0.0, 360.0, low_open=False)
    if "beta" not in args:
        raise _fail(spec, "beta", None, "tilt needs the tilt angle beta=DEG")
    args.setdefault("heading", 0.0)
    return "tilt", args


def parse_spec(spec: object) -> tuple[str, dict[str, Any]]:
    """``(kind, arguments)`` of a road spec (see the module doc): kind ``"file"`` (arguments
    ``{"path"}``), ``"flat"``, ``"bump"``, ``"iso5008"`` (``{"track"}``), ``"iso8608"``
    (``{"road_class", "seed", "length", "dx"}``, lengths in m) or ``"tilt"`` (``{"beta",
    "heading"}`` [rad]).  A spec with a slope also has ``{"grade", "cross"}`` [rad] among its
    arguments (the one not given 0), and with a ramp ``{"ramp", "ramp_x"}`` [m].  Reads no file."""
    if not isinstance(spec, str):
        raise _fail(spec, "spec", spec, "must be a string")
    text = spec.strip()
    if not text:
        raise _fail(spec, "spec", spec, "is empty")
    head = text.split(":")[0].strip().lower()
    if head not in _GENERATORS:
        parts, slope = _split_slope(spec, spec.split(":"))
        path = ":".join(parts) if slope else spec
        suffix = Path(path.strip()).suffix.lower()
        if suffix in (".crg", ".rdf"):
            return "file", dict({"path": path}, **slope)
        raise _fail(spec, "spec", spec, "neither a road file (.crg, .rdf) nor a generated road")
    if head == "tilt":
        return _tilt(spec, text.split(":")[1:])
    parts, slope = _split_slope(spec, text.split(":"))
    kind, args = _generated(spec, head, parts[1:])
    args.update(slope)
    return kind, args


def _generated(spec: object, head: str, rest: list[str]) -> tuple[str, dict[str, Any]]:
    """``(kind, arguments)`` of a generated road's own options ``rest`` (slope taken off)."""
    for part in rest:
        _misplaced_slope(spec, part)
    if head in ("flat", "bump"):
        if rest:
            raise _fail(spec, "option", ":".join(rest), f"{head} takes no options but grade=DEG and cross=DEG")
        return head, {}
    if head == "iso5008":
        if len(rest) > 1:
            raise _fail(spec, "option", ":".join(rest), "iso5008 takes one option, smooth or rough")
        track = rest[0].strip().lower() if rest else "smooth"
        if track not in ("smooth", "rough"):
            raise _fail(spec, "TRACK", rest[0], "must be smooth or rough")
        return "iso5008", {"track": track}
    args: dict[str, Any] = {"road_class": "C", "seed": 0, "length": 200.0, "dx": 0.05}
    given = set()
    positional = ("road_class", "seed")
    for k, part in enumerate(rest):
        if "=" in part:
            key, value = (s.strip() for s in part.split("=", 1))
            key = key.lower()
            if key == "class":
                key = "road_class"
            if key not in args:
                raise _fail(
                    spec, "option", part, "unknown; iso8608 options are class, seed, length, dx (then grade, cross)"
                )
        elif k < len(positional) and not any("=" in q for q in rest[:k]):
            key, value = positional[k], part
        else:
            raise _fail(spec, "option", part, "expected KEY=VALUE after CLASS and SEED (length=M, dx=M)")
        if key in given:
            raise _fail(spec, "option", part, f"{key} given twice")
        given.add(key)
        if key == "road_class":
            args[key] = _road_class(spec, value)
        elif key == "seed":
            args[key] = _seed(spec, value)
        elif key == "length":
            args[key] = _number(spec, "length", value, MIN_SPEC_LENGTH_M, MAX_SPEC_LENGTH_M, "m")
        else:
            args[key] = _number(spec, "dx", value, MIN_SPEC_DX_M, MAX_SPEC_DX_M, "m")
    points = args["length"] / args["dx"]
    if not 16 <= points <= MAX_PROFILE_POINTS:
        raise _fail(
            spec,
            "length/dx",
            (args["length"], args["dx"]),
            f"{points:.4g} stations; need 16 ... {MAX_PROFILE_POINTS:,}",
        )
    return "iso8608", args


def with_path(spec: str, path: object) -> str:
    """The file spec ``spec`` naming ``path`` instead of its own file, its slope options kept
    (``with_path("a/track.crg:cross=5", "road.crg")`` -> ``"road.crg:cross=5"``)."""
    kind, args = parse_spec(spec)
    if kind != "file":
        raise _fail(spec, "spec", spec, "is not a road file spec")
    tail = spec.split(":")[len(args["path"].split(":")) :]
    return ":".join([str(path)] + tail)


def from_spec(spec: object, **kw: Any) -> Road:
    """The :class:`~offhighway.road.base.Road` named by ``spec`` (see the module doc).

    ``kw`` go to the file reader (``extension``, ``track`` ...) for a file spec and are
    not allowed otherwise."""
    from . import flat, load
    from .iso5008 import iso5008
    from .iso8608 import iso8608
    from .tracks import bump
    from .slope import SlopedRoad, tilt_plane

    kind, args = parse_spec(spec)
    if kind == "file":
        road = load(args["path"], **kw)
    elif kw:
        raise InvalidValueError(_SRC, f"road spec {spec!r}", sorted(kw), "options are for road files only")
    elif kind == "tilt":
        return tilt_plane(round(math.degrees(args["beta"]), 12), round(math.degrees(args["heading"]), 12) % 360.0)
    elif kind == "flat":
        road = flat()
    elif kind == "bump":
        road = bump()
    elif kind == "iso5008":
        road = iso5008(args["track"])
    else:
        road = iso8608(args["road_class"], length=args["length"], dx=args["dx"], seed=args["seed"])
    if "grade" in args:
        if "ramp" in args:
            return SlopedRoad(road, args["grade"], args["cross"], ramp_start=args["ramp_x"], ramp_length=args["ramp"])
        return SlopedRoad(road, args["grade"], args["cross"])
    return road

"""A measured run as a :class:`~offhighway.result.Result` in the standard channels and SI units.

:func:`read_measurement` reads an ASAM MDF4 file (``.mf4``/``.mdf``: any logger's channel names,
several channel groups at their own rates, a master channel per group) or a CSV file with
``name [unit]`` headers (:meth:`Result.from_csv`), selects and renames its channels by a
**channel map** (:func:`load_channel_map`, a TOML file, see ``docs/validation.md``), converts
them to SI (:mod:`offhighway.units`; on an acceleration channel ``g`` is the standard gravity
9.80665 m/s^2, not the gram) and resamples them onto one time base: the first mapped channel's
(over the span every channel covers), or a uniform one at ``rate`` [Hz].  A channel sampled
finer than that base is anti-aliased first (:func:`offhighway.validation.compare.resample`).

Conversion of a mapped channel, ``x`` as the file holds it (physical values, the file's own
conversion applied): ``value_SI = sign * (factor(unit) * (scale * x + offset) + zero(unit))``,
``offset`` in the channel's (measured) unit, ``zero`` 0 but for a temperature in degC or degF
(the strut's gas temperatures are in K); ``sign = -1`` for a logger whose axis convention is opposite to ours
(ISO 8855: x forward, y left, z up; roll right side down +, pitch nose down +).

Every refusal is typed (:mod:`offhighway.errors`) and names the file, the field (the channel,
or the map's key) and the value: a missing channel, a map naming a channel absent from the file,
an unknown or incompatible unit, a time base that does not increase, a non-finite value.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import FileFormatError, InvalidValueError, MissingFieldError, UnitError, UnknownFieldError
from ..units import ACCELERATION, DIMENSIONLESS, Unit, dim_name, parse_unit

#: largest channel map file read [bytes]
MAX_MAP_BYTES = 1 << 20
#: largest |scale| and |offset| of a channel map entry: a logger's gain or zero is never near
#: it, and a measured value times it stays far from float overflow
MAX_ABS_SCALE = 1e9
#: standard gravity [m/s^2]: what ``g`` means on an acceleration channel
STANDARD_GRAVITY = 9.80665
#: unit spellings of loggers that :func:`offhighway.units.parse_unit` does not read, as (factor, unit)
_SPELLINGS = {
    "%": (0.01, "-"),
    "°": (1.0, "deg"),
    "°/s": (1.0, "deg/s"),
    "m/s²": (1.0, "m/s^2"),
    "m/s2": (1.0, "m/s^2"),
    "rad/s²": (1.0, "rad/s^2"),
    "°/s²": (1.0, "deg/s^2"),
}
#: temperature units (the strut's gas temperatures are in K): ``value_K = factor * x + zero``
_TEMPERATURES = {
    "K": (1.0, 0.0),
    "kelvin": (1.0, 0.0),
    "degC": (1.0, 273.15),
    "°C": (1.0, 273.15),
    "deg C": (1.0, 273.15),
    "celsius": (1.0, 273.15),
    "degF": (5.0 / 9.0, 273.15 - 32.0 * 5.0 / 9.0),
    "°F": (5.0 / 9.0, 273.15 - 32.0 * 5.0 / 9.0),
}
#: names of the standard gravity, on an acceleration channel
_GRAVITY = ("g", "G", "gn", "g0", "g_n")
#: keys of a channel map entry given as a table
ENTRY_KEYS = ("name", "unit", "scale", "offset", "sign", "group")
#: top-level keys of a channel map file
MAP_KEYS = ("channels", "description")


@dataclass(frozen=True)
class ChannelSpec:
    """Where the standard channel ``channel`` comes from: the measured ``name`` (in channel group
    ``group``; None: its first), read in ``unit`` (None: the file's), as
    ``sign * (factor(unit) * (scale * x + offset) + zero(unit))`` (module docstring)."""

    channel: str
    name: str
    unit: str | None = None
    scale: float = 1.0
    offset: float = 0.0
    sign: int = 1
    group: int | None = None


@dataclass
class ChannelMap:
    """Standard channel name -> :class:`ChannelSpec`, in the order given; ``source`` is the map's
    file (or ``"<memory>"``), named by every error about an entry."""

    specs: dict[str, ChannelSpec]
    source: str = "<memory>"
    description: str = ""

    def field(self, channel: str, key: str = "name") -> str:
        return f'channels."{channel}"' + ("" if key is None else f".{key}")


def _standard_units() -> dict[str, str]:
    from ..channels import standard_channels

    return standard_channels(strut=True)


def measurement_unit(expr: str, target: str) -> Unit:
    """The SI factor and dimension of the measured unit ``expr`` for a channel whose SI unit is
    ``target``; ``KeyError`` / ``ValueError`` as :func:`~offhighway.units.parse_unit` (a few
    logger spellings added: ``%``, ``°``, ``m/s²``; ``g`` = standard gravity on an acceleration)."""
    text = str(expr).strip()
    want = parse_unit(target)
    if want.dim == ACCELERATION and text in _GRAVITY:
        return Unit(STANDARD_GRAVITY, ACCELERATION)
    if text in _SPELLINGS:
        f, u = _SPELLINGS[text]
        base = parse_unit(u)
        return Unit(f * base.factor, base.dim)
    return parse_unit(text.replace("°", "deg").replace("²", "^2").replace("³", "^3"))


def _temperature(source, fld: str, expr: str, channel: str) -> tuple[float, float]:
    """``(factor, zero)`` of the temperature unit ``expr``: ``value_K = factor * x + zero``
    (kelvin, degrees Celsius, degrees Fahrenheit), or a :class:`UnitError`."""
    unit = _TEMPERATURES.get(str(expr).strip())
    if unit is None:
        raise UnitError(
            source,
            fld,
            expr,
            f"cannot read the unit as a temperature; {channel} is in K (one of {', '.join(_TEMPERATURES)})",
        )
    return unit


def _converter(source, fld: str, expr: str, channel: str) -> tuple[float, float]:
    """``(factor, zero)`` to SI of unit ``expr`` for standard ``channel`` (``value_SI = factor *
    x + zero``; ``zero`` is 0 but for the affine temperature scales), or a :class:`UnitError`."""
    target = _standard_units()[channel]
    if target == "K":
        return _temperature(source, fld, expr, channel)
    try:
        u = measurement_unit(expr, target)
    except (KeyError, ValueError) as exc:
        what = f"unknown symbol {exc.args[0]!r}" if isinstance(exc, KeyError) else str(exc)
        raise UnitError(source, fld, expr, f"cannot read the unit ({what}); {channel} is in {target}") from None
    want = parse_unit(target).dim
    if u.dim != want:
        got = "dimensionless" if u.dim == DIMENSIONLESS else dim_name(u.dim)
        raise UnitError(
            source,
            fld,
            expr,
            f"is {got}; {channel} needs a unit of {target} "
            f"({dim_name(want) if want != DIMENSIONLESS else 'dimensionless'})",
        )
    return u.factor, 0.0


# ------------------------------------------------------------------------------ the channel map


def load_channel_map(path: str | Path) -> ChannelMap:
    """Read a channel map file (TOML, ``docs/validation.md``)."""
    import tomllib

    from ..fileio import parse_toml, read_input_bytes

    data = read_input_bytes(path, "channel map", MAX_MAP_BYTES)
    try:
        doc = parse_toml(data.decode("utf-8"), path)
    except UnicodeDecodeError as exc:
        raise FileFormatError(path, "file", f"byte {exc.start}", "not UTF-8 text") from None
    except tomllib.TOMLDecodeError as exc:
        raise FileFormatError(path, "TOML", None, f"not a valid TOML file: {exc}") from None
    return channel_map_from_dict(doc, str(path))


def channel_map_from_dict(doc: dict, source: str = "<memory>") -> ChannelMap:
    """A :class:`ChannelMap` from the parsed TOML document ``{"channels": {...}}`` (or from the
    ``channels`` table itself when it has no ``channels`` key)."""
    if not isinstance(doc, dict):
        raise FileFormatError(source, "channel map", type(doc).__name__, "expected a table")
    if "channels" not in doc and all(k not in MAP_KEYS for k in doc):
        doc = {"channels": doc}
    for k in doc:
        if k not in MAP_KEYS:
            raise UnknownFieldError(source, k, doc[k], f"unknown key; a channel map has {', '.join(MAP_KEYS)}")
    table = doc.get("channels")
    if table is None:
        raise MissingFieldError(source, "channels", None, "a channel map needs a [channels] table")
    if not isinstance(table, dict) or not table:
        raise FileFormatError(source, "channels", table, "expected a non-empty table: standard name = measured name")
    units = _standard_units()
    specs: dict[str, ChannelSpec] = {}
    for key, entry in table.items():
        fld = f'channels."{key}"'
        if key not in units:
            close = difflib.get_close_matches(key, list(units), n=1)
            raise UnknownFieldError(
                source,
                fld,
                key,
                "not a standard channel name"
                + (f"; did you mean {close[0]!r}?" if close else " (offhighway.channels)"),
            )
        specs[key] = _entry(source, fld, key, entry)
    desc = doc.get("description", "")
    if not isinstance(desc, str):
        raise InvalidValueError(source, "description", desc, "expected a string")
    return ChannelMap(specs, source, desc)


def _entry(source, fld: str, channel: str, entry: Any) -> ChannelSpec:
    if isinstance(entry, str):
        entry = {"name": entry}
    if not isinstance(entry, dict):
        raise InvalidValueError(
            source,
            fld,
            entry,
            "expected the measured channel's name or a table { name = ..., unit, scale, offset, sign, group }",
        )
    for k in entry:
        if k not in ENTRY_KEYS:
            raise UnknownFieldError(source, f"{fld}.{k}", entry[k], f"unknown key; one of {', '.join(ENTRY_KEYS)}")
    name = entry.get("name")
    if name is None:
        raise MissingFieldError(source, f"{fld}.name", None, "the measured channel's name is required")
    if not isinstance(name, str) or not name.strip():
        raise InvalidValueError(source, f"{fld}.name", name, "expected a non-empty string")
    unit = entry.get("unit")
    if unit is not None:
        if not isinstance(unit, str):
            raise InvalidValueError(source, f"{fld}.unit", unit, 'expected a unit string, e.g. "deg"')
        _converter(source, f"{fld}.unit", unit, channel)
    nums = {}
    for k, default in (("scale", 1.0), ("offset", 0.0)):
        v = entry.get(k, default)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise InvalidValueError(source, f"{fld}.{k}", v, "expected a finite number")
        if abs(v) > MAX_ABS_SCALE:
            raise InvalidValueError(
                source, f"{fld}.{k}", v, f"must be within +-{MAX_ABS_SCALE:g} (the converted samples must stay finite)"
            )
        nums[k] = float(v)
    if nums["scale"] == 0:
        raise InvalidValueError(source, f"{fld}.scale", entry["scale"], "must not be 0")
    sign = entry.get("sign", 1)
    if isinstance(sign, bool) or sign not in (1, -1):
        raise InvalidValueError(source, f"{fld}.sign", sign, "must be 1 or -1")
    group = entry.get("group")
    if group is not None and (isinstance(group, bool) or not isinstance(group, int) or group < 0):
        raise InvalidValueError(source, f"{fld}.group", group, "expected a channel group index >= 0")
    return ChannelSpec(channel, name.strip(), unit, nums["scale"], nums["offset"], int(sign), group)


def as_channel_map(channel_map) -> ChannelMap | None:
    """None, a :class:`ChannelMap`, a path to a map file or a dict -> :class:`ChannelMap` (or None)."""
    if channel_map is None or isinstance(channel_map, ChannelMap):
        return channel_map
    if isinstance(channel_map, dict):
        return channel_map_from_dict(channel_map)
    return load_channel_map(channel_map)


# ------------------------------------------------------------------------------ reading


class _CsvSource:
    """A CSV result (:meth:`Result.from_csv`) seen as a one-group MDF file."""

    def __init__(self, path: Path, text: str):
        from ..result import Result

        self.path = path
        self._res = Result.from_csv(path, text)
        self.meta = self._res.meta or None

    def names(self):
        return list(self._res.channels)

    def groups_of(self, name):
        return [0] if name in self._res.channels else []

    def channel(self, name, group=None):
        from ..mdf import MdfChannel

        if name not in self._res.channels or group not in (None, 0):
            close = difflib.get_close_matches(name, self.names(), n=3)
            raise FileFormatError(
                self.path,
                "channel",
                name,
                "no such column in the file" + (f"; closest: {', '.join(close)}" if close else ""),
            )
        return MdfChannel(name, 0, self._res.units[name], self._res.t, self._res[name])

    def close(self):
        pass


def _open(path: Path):
    """``(source, format, sha256)``: the measurement file read once (capped, a regular file only)."""
    from ..fileio import read_input_bytes, sha256_hex
    from ..mdf import MAX_MDF_BYTES, MdfFile, is_mdf

    if is_mdf(path):
        data = read_input_bytes(path, "measurement", MAX_MDF_BYTES)
        return MdfFile(path, data=data), "mdf4", sha256_hex(data)
    if path.suffix.lower() == ".csv":
        data = read_input_bytes(path, "measurement", MAX_MDF_BYTES)
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise FileFormatError(
                path, f"byte {exc.start}", repr(data[exc.start : exc.start + 8]), "not UTF-8 text"
            ) from None
        return _CsvSource(path, text), "csv", sha256_hex(data)
    raise FileFormatError(
        path, "suffix", path.suffix or "(none)", "unknown measurement format; one of .mf4, .mdf (ASAM MDF4), .csv"
    )


@dataclass
class _Read:
    spec: ChannelSpec
    t: np.ndarray
    values: np.ndarray  # SI
    unit_read: str
    group: int
    rate_hz: float | None = field(default=None)


def _check_time(path, fld: str, t: np.ndarray) -> None:
    if t.size < 2:
        raise InvalidValueError(path, fld, int(t.size), "a channel needs at least 2 samples")
    bad = ~np.isfinite(t)
    if bad.any():
        i = int(np.argmax(bad))
        raise InvalidValueError(path, fld, float(t[i]), f"non-finite time at sample {i}")
    d = np.diff(t)
    if not (d > 0).all():
        i = int(np.argmax(d <= 0)) + 1
        raise InvalidValueError(
            path, fld, float(t[i]), f"the time base does not increase at sample {i} (previous {t[i - 1]:.9g} s)"
        )


def read_measurement(path: str | Path, channel_map=None, *, rate: float | None = None):
    """A measurement as a :class:`~offhighway.result.Result` of standard channels in SI units.

    ``channel_map``: None (the file's channels that carry standard names are taken as they are),
    a map file, a dict or a :class:`ChannelMap`; ``rate`` [Hz]: resample onto a uniform base at
    that rate instead of the first mapped channel's samples.  ``meta`` of the result:
    ``kind = "measurement"``, ``source``, ``format``, ``sha256`` (of the file's bytes), ``channel_map``, per channel where it came
    from (``channels``), and the file's own metadata (``file_meta``; ``synthetic`` copied from it).
    """
    from ..result import Result
    from .compare import resample

    p = Path(path)
    cmap = as_channel_map(channel_map)
    if rate is not None and (
        isinstance(rate, bool) or not isinstance(rate, (int, float)) or not math.isfinite(rate) or not 0 < rate <= 1e6
    ):
        raise InvalidValueError("<argument>", "rate", rate, "must be a sampling rate in (0, 1e6] Hz")
    src, fmt, digest = _open(p)
    try:
        units = _standard_units()
        if cmap is None:
            specs = [ChannelSpec(n, n) for n in src.names() if n in units]
            if not specs:
                raise FileFormatError(
                    p,
                    "channels",
                    ", ".join(src.names()[:5]) or "(none)",
                    "no standard channel names in the file; give a channel map (docs/validation.md)",
                )
            map_source = None
        else:
            specs = list(cmap.specs.values())
            map_source = cmap.source
        reads = [_read_one(p, src, cmap, s) for s in specs]
        file_meta = src.meta
    finally:
        src.close()
    lo = max(r.t[0] for r in reads)
    hi = min(r.t[-1] for r in reads)
    if not hi > lo:
        raise InvalidValueError(p, "time base", (float(lo), float(hi)), "the mapped channels do not overlap in time")
    if rate is None:
        t0 = reads[0].t
        base = t0[(t0 >= lo) & (t0 <= hi)]
    else:
        base = lo + np.arange(int(math.floor((hi - lo) * rate + 1e-9)) + 1) / float(rate)
    if base.size < 2:
        raise InvalidValueError(p, "time base", int(base.size), "fewer than 2 samples where every channel has data")
    channels = {
        r.spec.channel: (
            r.values[(r.t >= lo) & (r.t <= hi)] if r.t is reads[0].t and rate is None else resample(r.t, r.values, base)
        )
        for r in reads
    }
    meta = {
        "kind": "measurement",
        "source": str(p),
        "format": fmt,
        "sha256": digest,
        "channel_map": map_source,
        "channels": {
            r.spec.channel: {
                "name": r.spec.name,
                "group": r.group,
                "unit": r.unit_read,
                "scale": r.spec.scale,
                "offset": r.spec.offset,
                "sign": r.spec.sign,
                "rate_hz": r.rate_hz,
            }
            for r in reads
        },
    }
    if file_meta:
        meta["file_meta"] = file_meta
        if "synthetic" in file_meta:
            meta["synthetic"] = file_meta["synthetic"]
    return Result(base, channels, {r.spec.channel: units[r.spec.channel] for r in reads}, meta)


def _read_one(path: Path, src, cmap: ChannelMap | None, spec: ChannelSpec) -> _Read:
    """One mapped channel, checked and in SI."""

    def where(key="name"):
        return (
            f"channel map {cmap.source}: {cmap.field(spec.channel, key)}"
            if cmap is not None
            else f"channel {spec.name!r}"
        )

    if not src.groups_of(spec.name):
        close = difflib.get_close_matches(spec.name, src.names(), n=3)
        raise FileFormatError(
            path,
            where(),
            spec.name,
            "no such channel in the measurement"
            + (
                f"; closest: {', '.join(close)}"
                if close
                else f"; it has {', '.join(src.names()[:8])}{' ...' if len(src.names()) > 8 else ''}"
            ),
        )
    if spec.group is not None and spec.group not in src.groups_of(spec.name):
        raise FileFormatError(
            path,
            where("group"),
            spec.group,
            f"{spec.name!r} is in channel group(s) {', '.join(map(str, src.groups_of(spec.name)))}",
        )
    ch = src.channel(spec.name, spec.group)
    fld = f"channel {spec.name!r}"
    _check_time(path, f"{fld}: time", ch.t)
    bad = ~np.isfinite(ch.values)
    if bad.any():
        i = int(np.argmax(bad))
        raise InvalidValueError(
            path,
            fld,
            float(ch.values[i]),
            f"non-finite value at t = {ch.t[i]:.6g} s (sample {i}); measurements must be finite (gaps are not filled)",
        )
    unit = spec.unit if spec.unit is not None else ch.unit
    if not unit:
        raise UnitError(
            path,
            f"{fld}: unit",
            "",
            "the channel has no unit in the file; give one in the channel map"
            + (f" ({where('unit')})" if cmap is not None else ""),
        )
    factor, zero = _converter(
        path if spec.unit is None else (cmap.source if cmap else path),
        f"{fld}: unit" if spec.unit is None else where("unit"),
        unit,
        spec.channel,
    )
    with np.errstate(over="ignore", invalid="ignore"):
        values = spec.sign * (factor * (spec.scale * ch.values + spec.offset) + zero)
    bad = ~np.isfinite(values)
    if bad.any():  # a huge sample times the map's scale and the unit's factor
        i = int(np.argmax(bad))
        raise InvalidValueError(
            path if cmap is None else cmap.source,
            where("scale") if cmap is not None else fld,
            spec.scale,
            f"converts sample {i} ({float(ch.values[i]):.6g} {unit}) of "
            f"{spec.name!r} to {float(values[i])}: the converted samples must be finite",
        )
    rate = 1.0 / float(np.median(np.diff(ch.t)))
    return _Read(spec, ch.t, values, unit, ch.group, rate)

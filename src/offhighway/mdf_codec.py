"""The ASAM MDF4 codec (``.mf4``, through asammdf): a result's time base, channels, units and meta
written and read back as those parts, and the numeric channels of any MDF4 file (a logger's
measurement).  It knows the result only by those attributes (the type is imported for type hints
alone): :class:`~offhighway.result.Result` builds itself from :func:`read_result_parts`, and
:mod:`offhighway.mdf` is the public module over both.

**Layout of a file written here** (:func:`write_mdf`): MDF 4.10, one channel group (comment
``offhighway result``) whose master channel is the result's time base ``t`` [s] (float64), then
every channel as float64 with its unit, in the result's order.  The result's metadata
(``Result.meta``) is kept as JSON in an embedded attachment named :data:`META_ATTACHMENT`
(MIME ``application/json``): JSON of any size and nesting round-trips exactly, and other MDF
tools show it as a file attachment.  The file header's comment says in one line what wrote the
file (model, maneuver, the vehicle and its data digest, the package version).  Reading
such a file back (:func:`read_result_parts`) gives the same values bit for bit.

The file is built in memory and written atomically (:func:`offhighway.fileio.atomic_write_bytes`).
Reading goes through :func:`offhighway.fileio.read_input_bytes` (regular files only, size-capped):
a file that is not MDF, or a channel that is not numeric, is a
:class:`~offhighway.errors.FileFormatError` naming the file, the channel and the value.
"""

from __future__ import annotations

import io
import json
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from .errors import FileFormatError
from .fileio import atomic_write_bytes, parse_json, read_input_bytes

if TYPE_CHECKING:  # pragma: no cover
    from types import TracebackType

    from asammdf import MDF, Signal
    from asammdf.blocks.mdf_v3 import Group as Group3
    from asammdf.blocks.mdf_v4 import Group as Group4
    from asammdf.blocks.v2_v3_blocks import Channel as Channel3
    from asammdf.blocks.v4_blocks import Channel as Channel4

    from .result import Result

#: the embedded attachment that holds ``Result.meta`` as JSON
META_ATTACHMENT = "offhighway-meta.json"
#: the comment of the channel group a result is written into
GROUP_COMMENT = "offhighway result"
#: largest MDF file read [bytes] (the whole file is held in memory)
MAX_MDF_BYTES = 1 << 30
#: MDF suffixes read as MDF
MDF_SUFFIXES = (".mf4", ".mdf")


def _mdf_class() -> tuple[type[MDF], type[Signal]]:
    from asammdf import MDF, Signal

    return MDF, Signal


def write_mdf(result: "Result", path: str | Path) -> Path:
    """Write ``result`` to ``path`` as MDF4 (layout: module docstring), atomically."""
    return atomic_write_bytes(path, mdf_bytes(result))


def mdf_bytes(result: "Result") -> bytes:
    """The MDF4 file of ``result``, as bytes."""
    MDF, Signal = _mdf_class()
    t = np.ascontiguousarray(result.t, dtype=np.float64)
    mdf = MDF(version="4.10")
    try:
        signals = [
            Signal(np.ascontiguousarray(v, dtype=np.float64), t, name=n, unit=result.units[n])
            for n, v in result.channels.items()
        ]
        if not signals:  # a time base alone: the master needs a channel beside it
            signals = [Signal(np.zeros_like(t), t, name="__empty__", unit="")]
        mdf.append(signals, comment=GROUP_COMMENT)
        what = ", ".join(f"{k} {result.meta[k]}" for k in ("model", "maneuver") if k in result.meta)
        vehicle = result.meta.get("vehicle")
        if isinstance(vehicle, dict):  # what produced it, readable without the attachment too
            what += (
                f"; vehicle {vehicle.get('name', '')!r} from {vehicle.get('source', '')} "
                f"(data sha256 {str(vehicle.get('data_sha256', ''))[:16]}...)"
            )
        if "version" in result.meta:
            what += f"; offhighway {result.meta['version']}"
        mdf.header.comment = f"offhighway result{': ' + what if what else ''}"
        attach_meta(mdf, result.meta, "offhighway Result.meta (JSON)")
        return saved_bytes(mdf)
    finally:
        mdf.close()


def attach_meta(mdf: MDF, meta: dict[str, Any], comment: str) -> None:
    """Embed ``meta`` as JSON in the asammdf ``MDF`` object ``mdf`` (the :data:`META_ATTACHMENT`)."""
    mdf.attach(
        json.dumps(meta, allow_nan=True).encode("utf-8"),
        file_name=META_ATTACHMENT,
        comment=comment,
        embedded=True,
        mime="application/json",
    )


def saved_bytes(mdf: MDF) -> bytes:
    """The file of the asammdf ``MDF`` object ``mdf``, as bytes (saved in memory, so that the
    caller can write it atomically)."""
    buf = io.BytesIO()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mdf.save(buf, overwrite=True)
    return buf.getvalue()


@dataclass(frozen=True)
class MdfChannel:
    """One numeric channel of an MDF file: its name, channel group, unit (as the file gives it),
    sample times [s] (its group's master) and values (physical values: the file's conversion
    applied)."""

    name: str
    group: int
    unit: str
    t: np.ndarray
    values: np.ndarray
    comment: str = ""


class MdfFile:
    """An MDF file opened for reading: ``names()``, ``groups_of(name)``, ``channel(name, group)``,
    ``meta`` (the offhighway metadata, or None for a file written by another tool).  Use as a
    context manager, or call :meth:`close`."""

    def __init__(self, path: str | Path, data: bytes | None = None):
        """``data``: the file's bytes when the caller has read them already (``path`` then only
        names the file in errors)."""
        self.path = Path(path)
        if data is None:
            data = read_input_bytes(path, "MDF4 file", MAX_MDF_BYTES)
        MDF, _ = _mdf_class()
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                self._mdf = MDF(io.BytesIO(data))
        except Exception as exc:  # noqa: BLE001 (asammdf raises many types on a broken file)
            raise FileFormatError(
                self.path, "file", f"{len(data)} bytes", f"not a readable ASAM MDF file ({_short(exc)})"
            ) from None
        self._masters = dict(self._mdf.masters_db)

    # -------------------------------------------------------------- context
    def __enter__(self) -> "MdfFile":
        return self

    def __exit__(self, *exc: type[BaseException] | BaseException | TracebackType | None) -> None:
        self.close()

    def close(self) -> None:
        self._mdf.close()

    # -------------------------------------------------------------- contents
    def names(self) -> list[str]:
        """The names of the channels that are not a group's master, in file order."""
        out: list[str] = []
        # asammdf types the groups (and a group's channels) as a union of two list types: as one
        # sequence each, so that an item has the attributes both kinds share
        groups: Sequence[Group3 | Group4] = self._mdf.groups
        for gi, grp in enumerate(groups):
            channels: Sequence[Channel3 | Channel4] = grp.channels
            for ci, ch in enumerate(channels):
                if self._masters.get(gi) != ci and ch.name not in out:
                    out.append(ch.name)
        return out

    def groups_of(self, name: str) -> list[int]:
        """The channel groups holding a (non-master) channel ``name``."""
        return [gi for gi, ci in self._mdf.channels_db.get(name, ()) if self._masters.get(gi) != ci]

    @property
    def meta(self) -> dict[str, Any] | None:
        """The offhighway metadata (:data:`META_ATTACHMENT`), None when the file has none."""
        for i, att in enumerate(self._mdf.attachments):
            if getattr(att, "file_name", "") and Path(str(att.file_name)).name == META_ATTACHMENT:
                try:
                    data, _name, _md5 = self._mdf.extract_attachment(i)
                    # an embedded attachment's data is bytes; asammdf's type allows str too, which
                    # bytes() refuses with the TypeError taken below
                    text = bytes(data).decode("utf-8")  # type: ignore[arg-type]
                    meta: dict[str, Any] | None = parse_json(text, self.path, f"attachment {META_ATTACHMENT}")
                    return meta
                except FileFormatError:  # nested too deeply
                    raise
                except (ValueError, UnicodeDecodeError, TypeError) as exc:
                    raise FileFormatError(
                        self.path, f"attachment {META_ATTACHMENT}", None, f"not valid JSON ({exc})"
                    ) from None
        return None

    def channel(self, name: str, group: int | None = None) -> MdfChannel:
        """Channel ``name`` (of ``group``; default its first group) with its master's times [s].

        Raises :class:`FileFormatError` for a channel not in the file (naming the closest ones),
        not in that group, not numeric, or whose time base is not in seconds."""
        groups = self.groups_of(name)
        if not groups:
            import difflib

            close = difflib.get_close_matches(name, self.names(), n=3)
            raise FileFormatError(
                self.path,
                "channel",
                name,
                "no such channel in the file"
                + (f"; closest: {', '.join(close)}" if close else f" ({len(self.names())} channels)"),
            )
        if group is None:
            group = groups[0]
        elif group not in groups:
            raise FileFormatError(
                self.path,
                f"channel {name!r}: group",
                group,
                f"the channel is in group(s) {', '.join(map(str, groups))}",
            )
        ci = next(ci for gi, ci in self._mdf.channels_db[name] if gi == group)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                sig = self._mdf.get(name, group=group, index=ci)
        except Exception as exc:  # noqa: BLE001
            raise FileFormatError(self.path, "channel", name, f"cannot be read ({_short(exc)})") from None
        values = np.asarray(sig.samples)
        if values.ndim != 1 or values.dtype.kind not in "biuf":
            raise FileFormatError(
                self.path,
                "channel",
                name,
                f"not a numeric scalar channel (samples {values.dtype}, shape {values.shape})",
            )
        t = np.asarray(sig.timestamps, dtype=np.float64) * self._master_factor(group)
        return MdfChannel(
            name, group, str(sig.unit or "").strip(), t, values.astype(np.float64, copy=False), str(sig.comment or "")
        )

    def _master_factor(self, group: int) -> float:
        """Seconds per unit of ``group``'s master channel (a master without a unit counts as s)."""
        from .units import TIME, parse_unit

        ci = self._masters.get(group)
        if ci is None:
            raise FileFormatError(self.path, f"group {group}", None, "has no master (time) channel")
        unit = str(self._mdf.groups[group].channels[ci].unit or "").strip()
        if not unit:
            return 1.0
        try:
            u = parse_unit(unit)
        except (KeyError, ValueError):
            u = None
        if u is None or u.dim != TIME:
            raise FileFormatError(
                self.path,
                f"group {group} master channel unit",
                unit,
                "the master channel must be a time in s (or ms, min, h)",
            )
        return u.factor


def read_result_parts(
    path: str | Path, group: int | None = None
) -> tuple[np.ndarray, dict[str, np.ndarray], dict[str, str], dict[str, Any]]:
    """The parts of a :class:`~offhighway.result.Result` -- ``(t, channels, units, meta)`` -- from an
    MDF4 file written by :func:`write_mdf`, or any MDF4 file whose channels share one channel group
    (channel names and units as they are, no conversion).  ``group``: the channel group to read
    from a file with several (its channels only); without it such a file is a
    :class:`FileFormatError` naming the groups, since one time base cannot hold them
    (:func:`offhighway.validation.read_measurement` resamples them).  The ``Result`` itself is
    built by :meth:`Result.from_mdf <offhighway.result.Result.from_mdf>` (this module does not
    import the result type: the result imports its file formats)."""
    with MdfFile(path) as f:
        names = [n for n in f.names() if n != "__empty__"]
        meta = f.meta
        if not names:
            t = f.channel("__empty__").t if f.groups_of("__empty__") else np.zeros(0)
            return t, {}, {}, meta or {}
        by_group: dict[int, list[str]] = {}
        for n in names:
            for gi in f.groups_of(n):
                by_group.setdefault(gi, []).append(n)
        if group is None:
            if len(by_group) > 1:
                shown = "; ".join(
                    f"{gi}: {', '.join(ns[:3])}{', ...' if len(ns) > 3 else ''}" for gi, ns in sorted(by_group.items())
                )
                raise FileFormatError(
                    f.path,
                    "channel groups",
                    len(by_group),
                    f"channels in several groups ({shown}): give group=, or read it as a "
                    "measurement (offhighway.validation.read_measurement resamples them)",
                )
            group = next(iter(by_group))
        if group not in by_group:
            raise FileFormatError(f.path, "group", group, f"no such channel group; the file's: {sorted(by_group)}")
        read = [f.channel(n, group) for n in by_group[group]]  # one group: the first's times are all's
        return read[0].t, {c.name: c.values for c in read}, {c.name: c.unit for c in read}, meta or {}


def is_mdf(path: str | Path) -> bool:
    """Whether ``path`` names an MDF file by its suffix (:data:`MDF_SUFFIXES`)."""
    return Path(path).suffix.lower() in MDF_SUFFIXES


def _short(exc: Exception) -> str:
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    return text[:160]


__all__ = [
    "write_mdf",
    "read_result_parts",
    "mdf_bytes",
    "MdfFile",
    "MdfChannel",
    "META_ATTACHMENT",
    "MAX_MDF_BYTES",
    "is_mdf",
]

"""The result of a simulation: a time base and named channels with units.

``res.t`` [s], ``res["chassis.roll"]``, ``res.units["chassis.roll"]``,
``res.channels`` (dict name -> array), ``res.meta`` (model, maneuver, method,
step, cpu time ...; from both vehicle models also ``"tire_limits"``: per wheel how many output
samples had each Magic Formula input outside its tyre file's validity range,
``{"samples": n, "applied": {wheel: bool}, "counts": {wheel: {"fz_max", "fz_min", "kappa",
"alpha", "gamma"}}}``, see ``docs/tire.md``).  Results round-trip exactly through CSV (a header
row ``name [unit]`` per column, metadata as leading ``# key: value`` lines) and through ASAM MDF4
(``.mf4``: the time base as the master channel, float64 channels with their units, the metadata
as a JSON attachment; :mod:`offhighway.mdf`).  :meth:`Result.write` / :meth:`Result.read` pick
the format by the file's suffix (:data:`FORMATS`).
"""
from __future__ import annotations

import io
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .errors import FileFormatError, InvalidValueError
from .fileio import atomic_write_text, parse_json

#: file suffixes :meth:`Result.write` and :meth:`Result.read` know, lower-case without the dot
FORMATS = ("csv", "mf4")


@dataclass
class Result:
    """Named, unit-tagged time histories on one time base."""

    t: np.ndarray
    channels: dict[str, np.ndarray]
    units: dict[str, str]
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self):
        self.t = np.asarray(self.t, dtype=float)
        for name, values in list(self.channels.items()):
            arr = np.asarray(values, dtype=float)
            if arr.shape != self.t.shape:
                raise InvalidValueError("<result>", name, arr.shape,
                                        f"channel length must equal the time base {self.t.shape}")
            self.channels[name] = arr
            if name not in self.units:
                raise InvalidValueError("<result>", name, None, "every channel needs a unit")

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.channels[name]
        except KeyError:
            raise KeyError(f"no channel {name!r}; available: {', '.join(sorted(self.channels))}") from None

    def __contains__(self, name: str) -> bool:
        return name in self.channels

    def names(self) -> list[str]:
        return list(self.channels)

    def check_finite(self) -> None:
        """Raise :class:`~offhighway.errors.InvalidValueError` naming the first non-finite channel value."""
        for name, arr in self.channels.items():
            bad = ~np.isfinite(arr)
            if bad.any():
                i = int(np.argmax(bad))
                raise InvalidValueError(self.meta.get("model", "<result>"), name, float(arr[i]),
                                        f"non-finite value at t = {self.t[i]:.6g} s")

    def resample(self, t_new) -> "Result":
        """Linear interpolation of every channel onto ``t_new`` (inside the time base)."""
        t_new = np.asarray(t_new, dtype=float)
        return Result(t_new, {k: np.interp(t_new, self.t, v) for k, v in self.channels.items()},
                      dict(self.units), dict(self.meta))

    # ---------------------------------------------------------------- by suffix
    def write(self, path: str | Path) -> Path:
        """Write atomically as CSV (``.csv``) or MDF4 (``.mf4``), by the suffix of ``path``."""
        fmt = _format_of(path)
        return self.to_csv(path) if fmt == "csv" else self.to_mdf(path)

    @classmethod
    def read(cls, path: str | Path) -> "Result":
        """Read a result written by :meth:`write` (``.csv`` or ``.mf4``, by the suffix)."""
        fmt = _format_of(path)
        return cls.from_csv(path) if fmt == "csv" else cls.from_mdf(path)

    # ---------------------------------------------------------------- MDF4
    def to_mdf(self, path: str | Path) -> Path:
        """Write atomically as ASAM MDF4 (:func:`offhighway.mdf.write_mdf`: master channel ``t``
        [s], every channel float64 with its unit, ``meta`` as a JSON attachment)."""
        from .mdf import write_mdf
        return write_mdf(self, path)

    @classmethod
    def from_mdf(cls, path: str | Path, group: int | None = None) -> "Result":
        """Read an MDF4 file written by :meth:`to_mdf` (values, units, time base and meta as written),
        or one channel ``group`` of a file with several (:func:`offhighway.mdf.read_mdf`; a
        measurement from a logger: :func:`offhighway.validation.read_measurement`)."""
        from .mdf import read_mdf
        return read_mdf(path, group)

    # ---------------------------------------------------------------- CSV
    def to_csv(self, path: str | Path) -> Path:
        """Write atomically as CSV with a ``name [unit]`` header and ``# key: value`` metadata lines."""
        buf = io.StringIO()
        for key, value in self.meta.items():
            buf.write(f"# {key}: {json.dumps(value)}\n")
        names = list(self.channels)
        buf.write(",".join(["t [s]"] + [f"{n} [{self.units[n]}]" for n in names]) + "\n")
        data = np.column_stack([self.t] + [self.channels[n] for n in names])
        np.savetxt(buf, data, delimiter=",", fmt="%.17g")
        return atomic_write_text(path, buf.getvalue())

    @classmethod
    def from_csv(cls, path: str | Path, text: str | None = None) -> "Result":
        """Read a CSV written by :meth:`to_csv` (or any CSV with a ``name [unit]`` header and a ``t`` column);
        ``text``: the file's text when the caller has read it already (``path`` then only names the
        file in errors)."""
        p = Path(path)
        if text is None:
            try:
                text = p.read_text(encoding="utf-8")
            except OSError as exc:
                raise FileFormatError(p, "file", str(p), f"cannot read ({exc.strerror})") from None
        lines = text.splitlines()
        meta: dict[str, Any] = {}
        i = 0
        while i < len(lines) and lines[i].startswith("#"):
            key, _, value = lines[i][1:].partition(":")
            try:
                meta[key.strip()] = parse_json(value.strip(), p, f"line {i + 1}: # {key.strip()}")
            except json.JSONDecodeError:
                meta[key.strip()] = value.strip()
            i += 1
        if i >= len(lines):
            raise FileFormatError(p, "header", None, "no header row 'name [unit],...'")
        header = [h.strip() for h in lines[i].split(",")]
        names, units = [], []
        for col, h in enumerate(header):
            if not (h.endswith("]") and " [" in h):
                raise FileFormatError(p, f"header column {col + 1}", h, "expected 'name [unit]'")
            n, _, u = h[:-1].partition(" [")
            names.append(n)
            units.append(u)
        if names[0] != "t":
            raise FileFormatError(p, "header column 1", header[0], "the first column must be 't [s]'")
        t_factor = _time_factor(p, header[0], units[0])
        rows = []
        for k, line in enumerate(lines[i + 1:], start=i + 2):
            if not line.strip():
                continue
            try:
                row = [float(x) for x in line.split(",")]
            except ValueError:
                raise FileFormatError(p, f"line {k}", line[:60], "expected comma-separated numbers") from None
            if len(row) != len(names):
                raise FileFormatError(p, f"line {k}", len(row), f"expected {len(names)} columns")
            rows.append(row)
        data = np.array(rows, dtype=float).reshape(-1, len(names))
        return cls(data[:, 0] * t_factor if t_factor != 1.0 else data[:, 0], {n: data[:, j] for j, n in enumerate(names) if j > 0},
                   {n: u for n, u in zip(names[1:], units[1:])}, meta)


def _time_factor(path, column: str, unit: str) -> float:
    """Seconds per unit of a CSV's time column (``t [s]``, ``t [ms]``, ``t [min]`` ...): the time
    base is in seconds whatever the file's unit; a unit that is not a time is refused."""
    from .units import TIME, parse_unit
    if unit.strip() == "s":
        return 1.0
    try:
        u = parse_unit(unit.strip())
    except (KeyError, ValueError):
        u = None
    if u is None or u.dim != TIME:
        raise FileFormatError(path, "header column 1", column, "the time column's unit must be a time (s, ms, min, h)")
    return float(u.factor)


def _format_of(path) -> str:
    fmt = Path(path).suffix[1:].lower()
    if fmt not in FORMATS:
        raise FileFormatError(path, "suffix", Path(path).suffix or "(none)",
                              f"unknown result format; one of {', '.join('.' + f for f in FORMATS)}")
    return fmt

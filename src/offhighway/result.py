"""The result of a simulation: a time base and named channels with units.

``res.t`` [s], ``res["chassis.roll"]``, ``res.units["chassis.roll"]``,
``res.channels`` (dict name -> array), ``res.meta`` (model, maneuver, method,
step, cpu time ...; from both vehicle models also ``"tire_limits"``: per wheel how many output
samples had each Magic Formula input outside its tyre file's validity range,
``{"samples": n, "applied": {wheel: bool}, "counts": {wheel: {"fz_max", "fz_min", "kappa",
"alpha", "gamma"}}}``, see ``docs/tire.md``).  Results round-trip exactly through CSV and through
ASAM MDF4 (``.mf4``: the time base as the master channel, float64 channels with their units, the
metadata as a JSON attachment; :mod:`offhighway.mdf`).  :meth:`Result.write` /
:meth:`Result.read` pick the format by the file's suffix (:data:`FORMATS`).

The CSV is plain data that ``pandas.read_csv(path)`` reads with no options: one header row
``name [unit]`` per column (the first ``t [s]``), then one row per sample.  The metadata goes
beside it, in the sidecar ``PATH.meta.json`` (:func:`meta_path`: ``run.csv`` ->
``run.csv.meta.json``), written with the CSV as one group (:func:`offhighway.fileio.atomic_write_group`)
and holding the CSV's SHA-256, so a sidecar left beside a CSV that was changed since is refused
rather than trusted.  :meth:`Result.from_csv` also reads the older layout with the metadata as
leading ``# key: JSON`` lines.

For analysis: :meth:`Result.to_pandas` (a DataFrame indexed by ``t``, units and metadata in its
``attrs``), :meth:`Result.from_pandas` and :meth:`Result.plot` (matplotlib, one axis per unit).
"""

from __future__ import annotations

import copy
import io
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike

from .errors import FileFormatError, InvalidValueError, UnitError
from .fileio import atomic_write_group, parse_json, read_input_bytes, sha256_hex

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

#: file suffixes :meth:`Result.write` and :meth:`Result.read` know, lower-case without the dot
FORMATS = ("csv", "mf4")
#: what the CSV's sidecar ``PATH.meta.json`` says it is (its ``"format"`` key)
META_FORMAT = "offhighway result metadata"
#: the sidecar's layout version (its ``"version"`` key)
META_VERSION = 1
#: largest result CSV read [bytes] (as the MDF4 reader's cap)
MAX_CSV_BYTES = 1 << 30
#: largest sidecar read [bytes]
MAX_META_BYTES = 64 << 20


def meta_path(path: str | Path) -> Path:
    """The metadata sidecar of the result CSV ``path``: ``PATH.meta.json`` beside it."""
    p = Path(path)
    return p.with_name(p.name + ".meta.json")


@dataclass
class Result:
    """Named, unit-tagged time histories on one time base."""

    t: np.ndarray
    channels: dict[str, np.ndarray]
    units: dict[str, str]
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.t = np.asarray(self.t, dtype=float)
        for name, values in list(self.channels.items()):
            arr = np.asarray(values, dtype=float)
            if arr.shape != self.t.shape:
                raise InvalidValueError(
                    "<result>", name, arr.shape, f"channel length must equal the time base {self.t.shape}"
                )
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
                raise InvalidValueError(
                    self.meta.get("model", "<result>"),
                    name,
                    float(arr[i]),
                    f"non-finite value at t = {self.t[i]:.6g} s",
                )

    def resample(self, t_new: ArrayLike) -> "Result":
        """Linear interpolation of every channel onto ``t_new`` (inside the time base)."""
        t_new = np.asarray(t_new, dtype=float)
        return Result(
            t_new, {k: np.interp(t_new, self.t, v) for k, v in self.channels.items()}, dict(self.units), dict(self.meta)
        )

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
        """Write atomically as ASAM MDF4 (:func:`offhighway.mdf_codec.write_mdf`: master channel ``t``
        [s], every channel float64 with its unit, ``meta`` as a JSON attachment)."""
        from .mdf_codec import write_mdf

        return write_mdf(self, path)

    @classmethod
    def from_mdf(cls, path: str | Path, group: int | None = None) -> "Result":
        """Read an MDF4 file written by :meth:`to_mdf` (values, units, time base and meta as written),
        or one channel ``group`` of a file with several (:func:`offhighway.mdf_codec.read_result_parts`; a
        measurement from a logger: :func:`offhighway.validation.read_measurement`)."""
        from .mdf_codec import read_result_parts

        return Result(*read_result_parts(path, group))

    # ---------------------------------------------------------------- CSV
    def to_csv(self, path: str | Path) -> Path:
        """Write the CSV (a ``name [unit]`` header row, then the samples; ``pandas.read_csv``
        reads it as it is) and its metadata sidecar ``PATH.meta.json`` (:func:`meta_path`: the
        ``meta`` as JSON with the CSV's SHA-256) as one atomic group; returns the CSV's path."""
        target = Path(path)
        buf = io.StringIO()
        names = list(self.channels)
        buf.write(",".join(["t [s]"] + [f"{n} [{self.units[n]}]" for n in names]) + "\n")
        data = np.column_stack([self.t] + [self.channels[n] for n in names])
        np.savetxt(buf, data, delimiter=",", fmt="%.17g")
        body = buf.getvalue().encode("utf-8")
        side = {
            "format": META_FORMAT,
            "version": META_VERSION,
            "csv": target.name,
            "csv_sha256": sha256_hex(body),
            "meta": self.meta,
        }
        sidecar = meta_path(target)
        # the sidecar last: it names the CSV by its digest
        atomic_write_group(
            target.parent, {target.name: body, sidecar.name: (json.dumps(side, indent=1) + "\n").encode("utf-8")}
        )
        return target

    @classmethod
    def from_csv(cls, path: str | Path, text: str | None = None) -> "Result":
        """Read a CSV written by :meth:`to_csv` (or any CSV with a ``name [unit]`` header and a ``t``
        column) with its metadata: from the sidecar ``PATH.meta.json`` when there is one (refused
        when it names another CSV or a different content), or from leading ``# key: JSON`` lines
        (the older layout).  ``text``: the file's text when the caller has read it already
        (``path`` then names the file in errors and locates the sidecar)."""
        p = Path(path)
        if text is None:
            raw = read_input_bytes(p, "result CSV", MAX_CSV_BYTES)
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError as exc:
                raise FileFormatError(
                    p, f"byte {exc.start}", repr(raw[exc.start : exc.start + 8]), "not UTF-8 text"
                ) from None
        else:
            raw = text.encode("utf-8")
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
        meta.update(_sidecar_meta(p, raw))
        if i >= len(lines):
            raise FileFormatError(p, "header", None, "no header row 'name [unit],...'")
        header = [h.strip() for h in lines[i].split(",")]
        names, units = [], []
        for col, h in enumerate(header):
            n, u = _split_header(h)
            if u is None:
                raise FileFormatError(p, f"header column {col + 1}", h, "expected 'name [unit]'")
            names.append(n)
            units.append(u)
        if names[0] != "t":
            raise FileFormatError(p, "header column 1", header[0], "the first column must be 't [s]'")
        t_factor = _time_factor(p, header[0], units[0])
        rows = []
        for k, line in enumerate(lines[i + 1 :], start=i + 2):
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
        return cls(
            data[:, 0] * t_factor if t_factor != 1.0 else data[:, 0],
            {n: data[:, j] for j, n in enumerate(names) if j > 0},
            {n: u for n, u in zip(names[1:], units[1:])},
            meta,
        )

    # ---------------------------------------------------------------- pandas, plots
    def to_pandas(self) -> pd.DataFrame:
        """The channels as a :class:`pandas.DataFrame` indexed by the time base (index ``"t"``
        [s]), one column per channel named as the channel (SI values as held);
        ``df.attrs["units"]``: column (and ``"t"``) -> unit, ``df.attrs["meta"]``: a copy of
        :attr:`meta`."""
        import pandas as pd

        df = pd.DataFrame(
            {n: np.array(v, dtype=float) for n, v in self.channels.items()},
            index=pd.Index(np.array(self.t, dtype=float), name="t"),
        )
        df.attrs["units"] = {"t": "s", **self.units}
        df.attrs["meta"] = copy.deepcopy(self.meta)
        return df

    @classmethod
    def from_pandas(
        cls, df: pd.DataFrame, units: Mapping[str, str] | None = None, meta: Mapping[str, Any] | None = None
    ) -> "Result":
        """A result from a DataFrame indexed by time: one written by :meth:`to_pandas`, or a result
        CSV read by ``pandas.read_csv(path, index_col=0)`` (columns ``name [unit]``, index
        ``t [s]``/``t [ms]`` ...: the names and units are taken from the headers, the time in
        seconds).  A column's unit: ``units`` (name -> unit), else ``df.attrs["units"]``, else its
        header; ``meta``: else ``df.attrs["meta"]``.  A column without a unit, a column that is not
        numeric or a time index that is not a time is an :class:`~offhighway.errors.InvalidValueError`."""
        src = "<DataFrame>"
        given = dict(df.attrs.get("units", {}) or {})
        given.update(units or {})
        t_name, t_unit = _split_header(str(df.index.name if df.index.name is not None else "t"))
        t_unit = given.get(t_name, t_unit if t_unit is not None else "s")
        try:
            t = np.asarray(df.index, dtype=float) * _time_factor(src, str(df.index.name), t_unit)
        except (TypeError, ValueError):
            raise InvalidValueError(
                src, "index", str(df.index.dtype), "the index must be the time base in numbers"
            ) from None
        except FileFormatError as exc:
            raise InvalidValueError(src, "index", df.index.name, exc.reason) from None
        channels, out_units = {}, {}
        for col in df.columns:
            name, unit = _split_header(str(col))
            unit = given.get(str(col), given.get(name, unit))
            if unit is None:
                raise InvalidValueError(
                    src,
                    str(col),
                    None,
                    "every column needs a unit: name it 'name [unit]', or give units={name: unit} or df.attrs['units']",
                )
            try:
                channels[name] = np.asarray(df[col], dtype=float)
            except (TypeError, ValueError):
                raise InvalidValueError(src, str(col), str(df[col].dtype), "not a numeric column") from None
            out_units[name] = unit
        return cls(
            t, channels, out_units, copy.deepcopy(dict(meta if meta is not None else df.attrs.get("meta", {}) or {}))
        )

    def plot(
        self,
        names: str | Sequence[str],
        *,
        units: Mapping[str, str] | None = None,
        fig: Figure | None = None,
        label: str | None = None,
        **line_kw: Any,
    ) -> Figure:
        """Plot channels against time with matplotlib and return the figure
        (:class:`matplotlib.figure.Figure`, headless: ``fig.savefig("roll.png")``, or shown
        inline by Jupyter).

        One axis per unit, in the order of first appearance, sharing the time axis; its y label
        carries the unit (the channel's name too when it is alone), the legend the names.
        ``units`` converts for the plot only: ``{"rad": "deg"}`` (every channel in rad) or
        ``{"chassis.roll": "deg"}`` (one channel), to a unit of the same dimension
        (:mod:`offhighway.units`).  ``fig``: a figure of an earlier :meth:`plot` of the same
        channels to draw into (another result overlaid: its axes are reused in order);
        ``label``: prefixed to the legend entries; ``line_kw``: passed to ``Axes.plot``."""
        names = [names] if isinstance(names, str) else list(names)
        if not names:
            raise InvalidValueError("<plot>", "names", names, "name at least one channel")
        groups: dict[str, list[tuple[str, np.ndarray]]] = {}
        for n in names:
            values = self[n]  # a KeyError naming the channels there are
            unit, factor = _plot_unit(n, self.units[n], units or {})
            groups.setdefault(unit, []).append((n, values / factor if factor != 1.0 else values))
        if fig is None:
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.figure import Figure

            fig = Figure(figsize=(9.0, 1.0 + 2.4 * len(groups)), layout="constrained")
            FigureCanvasAgg(fig)
            first = None
            for k in range(len(groups)):
                first = fig.add_subplot(len(groups), 1, k + 1, sharex=first)
            new = True
        else:
            new = False
            if len(fig.axes) != len(groups):
                raise InvalidValueError(
                    "<plot>", "fig", f"{len(fig.axes)} axes", f"these channels need {len(groups)} (one per unit)"
                )
        for ax, (unit, items) in zip(fig.axes, groups.items()):
            for n, y in items:
                ax.plot(self.t, y, label=f"{label}: {n}" if label else n, **line_kw)
            if new:
                ax.set_ylabel(f"{items[0][0]} [{unit}]" if len(items) == 1 and not label else f"[{unit}]")
                ax.grid(True, lw=0.3)
            if len(ax.get_lines()) > 1:
                ax.legend(fontsize="small")
        if new:
            fig.axes[-1].set_xlabel("t [s]")
        return fig


def _split_header(h: str) -> tuple[str, str | None]:
    """``("name", "unit")`` of a column header ``name [unit]``; ``(h, None)`` without a unit."""
    h = h.strip()
    if h.endswith("]") and " [" in h:
        n, _, u = h[:-1].rpartition(" [")
        return n, u
    return h, None


def _plot_unit(name: str, unit: str, wanted: Mapping[str, str]) -> tuple[str, float]:
    """The unit a channel is plotted in and the divisor from its values to it."""
    target = wanted.get(name, wanted.get(unit))
    if target is None or target == unit:
        return unit, 1.0
    from .units import dim_name, parse_unit

    try:
        have, want = parse_unit(unit), parse_unit(target)
    except (KeyError, ValueError) as exc:
        raise UnitError("<plot>", name, target, f"cannot convert {unit!r} to {target!r} ({exc})") from None
    if have.dim != want.dim:
        raise UnitError("<plot>", name, target, f"{unit!r} is {dim_name(have.dim)}, {target!r} is {dim_name(want.dim)}")
    return target, want.factor / have.factor


def _sidecar_meta(csv_path: Path, csv_bytes: bytes) -> dict[str, Any]:
    """The metadata of the sidecar beside ``csv_path`` ({} without one), checked against the CSV."""
    side = meta_path(csv_path)
    if not side.exists():
        return {}
    raw = read_input_bytes(side, "result metadata", MAX_META_BYTES)
    try:
        doc = parse_json(raw, side, "meta")
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise FileFormatError(side, "JSON", None, f"not JSON ({exc})") from None
    if not isinstance(doc, dict) or doc.get("format") != META_FORMAT:
        raise FileFormatError(
            side,
            "format",
            doc.get("format") if isinstance(doc, dict) else type(doc).__name__,
            f"not a result's metadata (expected format {META_FORMAT!r})",
        )
    if doc.get("version") != META_VERSION:
        raise FileFormatError(side, "version", doc.get("version"), f"this version reads version {META_VERSION}")
    if doc.get("csv_sha256") != sha256_hex(csv_bytes):
        raise FileFormatError(
            side,
            "csv_sha256",
            doc.get("csv_sha256"),
            f"describes another content of {csv_path.name} (changed since it was written): "
            "delete the sidecar or write both again",
        )
    meta = doc.get("meta", {})
    if not isinstance(meta, dict):
        raise FileFormatError(side, "meta", type(meta).__name__, "expected a JSON object")
    return meta


def _time_factor(path: str | Path, column: str, unit: str) -> float:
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


def _format_of(path: str | Path) -> str:
    fmt = Path(path).suffix[1:].lower()
    if fmt not in FORMATS:
        raise FileFormatError(
            path,
            "suffix",
            Path(path).suffix or "(none)",
            f"unknown result format; one of {', '.join('.' + f for f in FORMATS)}",
        )
    return fmt

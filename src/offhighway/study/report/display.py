"""The study report's units and variables as shown: the page's display units by dimension
(:func:`displayed`), a design variable's plot coordinate and text (:class:`_Var`)."""

from __future__ import annotations

import dataclasses
import math
from typing import Mapping

import numpy as np

from ...errors import UnitError
from ...htmlpage import esc as _e
from ...htmlpage import fmt as _fmt
from ...htmlpage import FS_TICK
from ..rows import ReportData, TrialRow, as_float, unit_header

GREY = "#9a9a9a"
PARETO_COLOR = "#d62728"
BASE_STYLE = dict(marker="*", s=220, color="#1f1f1f", edgecolors="white", linewidths=0.8, zorder=6)
MAX_LABELLED = 20  # Pareto designs labelled with their number in the front plots
MAX_FAILED_LISTED = 20  # trial numbers listed per failure reason
#: the page's units by dimension (a value of any unit of that dimension is shown in these);
#: the files keep the stored units
DISPLAY_UNITS: dict[str, str] = {"Pa": "bar", "m^3": "l", "m^2": "mm^2", "m": "mm", "rad": "deg", "rad/s": "deg/s"}
#: channels whose spectra the report shows (seat and front tyre loads)
SPECTRUM_CHANNELS = ("seat.az", "tire_fl.fz", "tire_fr.fz")


class _Var:
    """A design variable's numeric plot coordinate: categorical -> choice index, log -> log10."""

    def __init__(self, spec: dict):
        self.name = spec["name"]
        self.unit = spec.get("unit") or ""
        self.choices = list(spec["choices"]) if spec.get("choices") is not None else None
        self.log = bool(spec.get("log")) and self.choices is None
        self.low = as_float(spec.get("low"))
        self.high = as_float(spec.get("high"))
        if self.log and not (self.low > 0 and self.high > 0):
            self.log = False

    def coord(self, v) -> float:
        """Plot coordinate of a raw value (NaN when missing or not plottable)."""
        if self.choices is not None:
            for i, c in enumerate(self.choices):
                if v == c or str(v) == str(c):
                    return float(i)
            return math.nan
        f = as_float(v)
        if self.log:
            return math.log10(f) if f > 0 else math.nan
        return f

    def coords(self, rows) -> np.ndarray:
        return np.array([self.coord(r.params.get(self.name)) for r in rows], dtype=float)

    @property
    def label(self) -> str:
        """The name with the unit of its values (``precharge [bar]``)."""
        return unit_header(self.name, self.unit if self.choices is None else "")

    @property
    def axis_label(self) -> str:
        return f"{self.label} (log)" if self.log else self.label

    def bounds(self) -> tuple[float, float]:
        """Coordinate range of the design space (NaN where not declared)."""
        if self.choices is not None:
            return 0.0, float(max(len(self.choices) - 1, 0))
        if self.log:
            return math.log10(self.low), math.log10(self.high)
        return self.low, self.high

    def style_axis(self, ax, which: str = "x") -> None:
        """Categorical: one tick per choice; log-scaled: ticks labelled with the values themselves."""
        if self.log:
            from matplotlib.ticker import FuncFormatter

            (ax.xaxis if which == "x" else ax.yaxis).set_major_formatter(
                FuncFormatter(lambda v, _p=None: f"{10**v:.3g}")
            )
        if self.choices is not None:
            ticks = list(range(len(self.choices)))
            labels = [str(c) for c in self.choices]
            if which == "x":
                ax.set_xticks(ticks)
                ax.set_xticklabels(labels, fontsize=FS_TICK)
            else:
                ax.set_yticks(ticks)
                ax.set_yticklabels(labels, fontsize=FS_TICK)

    def fmt(self, v) -> str:
        if self.choices is not None:
            return "" if v is None else str(v)
        return _fmt(as_float(v), ".4g", "")


def _fmt_param(spec_by_name: dict, name: str, v) -> str:
    var = spec_by_name.get(name)
    if var is not None:
        return var.fmt(v)
    return str(v) if isinstance(v, str) else _fmt(as_float(v), ".4g", "")


class _Units:
    """The page's units: a unit of a dimension in ``display_units`` is shown in that unit."""

    def __init__(self, display_units: Mapping[str, str] | None):
        from ...units import dim_name, parse_unit

        self.by_dim: dict = {}
        for stored, shown in (display_units or {}).items():
            try:
                a, b = parse_unit(str(stored)), parse_unit(str(shown))
            except (KeyError, ValueError) as exc:
                raise UnitError("<display_units>", str(stored), shown, f"not a unit ({exc})") from None
            if a.dim != b.dim:
                raise UnitError(
                    "<display_units>",
                    str(stored),
                    shown,
                    f"{stored!r} is {dim_name(a.dim)}, {shown!r} is {dim_name(b.dim)}",
                )
            self.by_dim[a.dim] = (str(shown), b.factor)

    def of(self, unit) -> tuple[str, float]:
        """``(shown unit, factor)``: a value in ``unit`` times ``factor`` is the shown value."""
        from ...units import DIMENSIONLESS, parse_unit

        if not unit or unit == "-" or not self.by_dim:
            return unit, 1.0
        try:
            u = parse_unit(str(unit))
        except (KeyError, ValueError):
            return unit, 1.0  # a unit the table does not know is shown as it is
        hit = self.by_dim.get(u.dim)
        if hit is None or u.dim == DIMENSIONLESS:
            return unit, 1.0
        return hit[0], u.factor / hit[1]


def _scaled(d: Mapping, factors: Mapping[str, float]) -> dict:
    out = {}
    for k, v in d.items():
        f = factors.get(k, 1.0)
        out[k] = v * f if f != 1.0 and isinstance(v, (int, float, np.floating)) and not isinstance(v, bool) else v
    return out


def displayed(data: ReportData, display_units: Mapping[str, str] | None = None) -> ReportData:
    """``data`` in the page's units (:data:`DISPLAY_UNITS` when None): the variables' bounds and
    values, objectives, constraint bounds, values and quantities, and the channels of the time
    histories, each scaled to its shown unit (a unit the table does not name, or a dimensionless
    one, stays)."""
    units = _Units(DISPLAY_UNITS if display_units is None else display_units)
    if not units.by_dim:
        return data
    vf, of, cf = {}, {}, {}
    variables, objectives, constraints = [], [], []
    for v in data.variables:
        unit, f = units.of(v.get("unit")) if v.get("choices") is None else (v.get("unit"), 1.0)
        vf[v["name"]] = f
        variables.append(
            dict(
                v,
                unit=unit,
                low=as_float(v.get("low")) * f if v.get("low") is not None else None,
                high=as_float(v.get("high")) * f if v.get("high") is not None else None,
            )
        )
    for o in data.objectives:
        unit, f = units.of(o.get("unit"))
        of[o["name"]] = f
        objectives.append(dict(o, unit=unit))
    for c in data.constraints:
        unit, f = units.of(c.get("unit"))
        cf[c["name"]] = f
        new = dict(c, unit=unit)
        for key in ("bound", "lower", "upper"):
            if c.get(key) is not None and math.isfinite(as_float(c[key])):
                new[key] = as_float(c[key]) * f
        constraints.append(new)

    def row(t: TrialRow | None):
        if t is None:
            return None
        return dataclasses.replace(
            t,
            params=_scaled(t.params, vf),
            values=_scaled(t.values, of),
            constraints=_scaled(t.constraints, cf),
            quantities=_scaled(t.quantities, cf),
        )

    wanted = set(data.history_channels) | set(SPECTRUM_CHANNELS)
    histories = {}
    for lab, runs in data.histories.items():
        histories[lab] = {}
        for key, res in runs.items():
            from ...result import Result

            chans, cunits = {}, {}
            for ch in wanted:
                if ch in res:
                    cunits[ch], f = units.of(res.units.get(ch, ""))
                    chans[ch] = np.asarray(res[ch], dtype=float) * f
            histories[lab][key] = Result(res.t, chans, cunits, {})
    return dataclasses.replace(
        data,
        variables=variables,
        objectives=objectives,
        constraints=constraints,
        trials=[row(t) for t in data.trials],
        baseline=row(data.baseline),
        histories=histories,
    )


def _no_figure_note(text: str) -> str:
    return f"<p class=note>{_e(text)}</p>"

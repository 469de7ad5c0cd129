"""The study report's files: ``trials.csv`` (stored units), the trials as a pandas frame, and
:func:`write_report` (``report.html`` and ``trials.csv`` as one atomic group)."""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Mapping

import numpy as np

from ...fileio import atomic_write_group
from ..rows import (
    ReportData,
    TrialRow,
    constraint_names_of,
    label_with_unit,
    unit_header,
    is_feasible,
    margin,
    quantity,
    requirement,
)
from .display import _Var
from .page import render_html


def _csv_value(v) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return str(v)


def trials_table(data: ReportData, rows: list[TrialRow] | None = None) -> tuple[list[str], list[list]]:
    """``(header, rows)`` of the trials (``rows``, default every trial by number) as ``trials.csv``
    and :func:`trials_frame` give them: number, state, each variable ``name [unit]``, each
    objective ``name [unit]``, each constraint's quantity ``name [unit]`` and its margin
    ``name margin to >= bound [unit]``, feasible (complete trials only), failure, duration [s].
    Values as stored (no display units); missing ones None."""
    cnames = constraint_names_of(data)
    header = (
        ["number", "state"] + [_Var(v).label for v in data.variables] + [label_with_unit(o) for o in data.objectives]
    )
    for c in data.constraints:
        header += [label_with_unit(c), unit_header(f"{c['name']} margin to {requirement(c, 'g')}", c.get("unit"))]
    header += ["feasible", "failure", "duration [s]"]
    out = []
    for t in sorted(data.trials, key=lambda t: t.number) if rows is None else rows:
        feas = None if t.state != "COMPLETE" else is_feasible(t, cnames)
        line = [t.number, t.state] + [t.params.get(v["name"]) for v in data.variables]
        line += [t.values.get(o["name"]) for o in data.objectives]
        for c in data.constraints:
            has = c["name"] in t.constraints or c["name"] in (t.quantities or {})
            line += [quantity(t, c) if has else None, margin(t, c) if has else None]
        line += [feas, t.failure or "", t.duration_s]
        out.append(line)
    return header, out


def trials_csv(data: ReportData) -> str:
    """``trials.csv``: :func:`trials_table` as CSV, headers ``name [unit]``; missing values empty,
    NaN as ``nan``."""
    header, rows = trials_table(data)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for line in rows:
        w.writerow([_csv_value(v) for v in line])
    return buf.getvalue()


def trials_frame(data: ReportData, rows: list[TrialRow] | None = None):
    """:func:`trials_table` as a :class:`pandas.DataFrame` indexed by the trial number (the columns
    of ``trials.csv``; missing numbers NaN); ``df.attrs["units"]``: column -> unit."""
    import pandas as pd

    header, lines = trials_table(data, rows)
    df = pd.DataFrame(lines, columns=header)
    for col in header[2:]:
        if col in ("feasible", "failure"):
            continue
        values = df[col].tolist()
        if all(v is None or (isinstance(v, (int, float, np.floating)) and not isinstance(v, bool)) for v in values):
            df[col] = pd.to_numeric(df[col], errors="coerce").astype(float)
    df = df.set_index("number")
    df.attrs["units"] = {h: h[h.rindex(" [") + 2 : -1] for h in header if h.endswith("]") and " [" in h}
    return df


def write_report(data: ReportData, out_dir, display_units: Mapping[str, str] | None = None) -> Path:
    """Write ``report.html`` (in ``display_units``, :data:`DISPLAY_UNITS` when None) and
    ``trials.csv`` (the stored units) into ``out_dir`` (created) as one group (both are complete
    on disk before either replaces an older one); the html path."""
    out = Path(out_dir)
    page = render_html(data, display_units)
    atomic_write_group(out, {"trials.csv": trials_csv(data).encode("utf-8"), "report.html": page.encode("utf-8")})
    return out / "report.html"

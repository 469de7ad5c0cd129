"""``compare(vehicles, maneuvers, models)`` and what it returns, :class:`Comparison`."""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from ..errors import InvalidValueError
from . import export
from .runs import run_all

#: the files :meth:`Comparison.write` writes, in write order (the JSON, which names the set, last)
CSV_NAME, MDF_NAME, REPORT_NAME, JSON_NAME = "kpis.csv", "runs.mf4", "report.html", "kpis.json"
#: exit status of a comparison with a failed run (the model failed at run time)
EXIT_RUN_FAILED = 3


@dataclass
class Comparison:
    """Every run of a comparison and its KPIs.

    ``runs``: :class:`~offhighway.compare.runs.Run` per vehicle x maneuver x model (that nesting);
    ``kpis``: the KPIs per maneuver label; ``vehicles``: ``[(label, Vehicle)]``; ``maneuvers``:
    the built maneuver per label (for the first vehicle); ``models``.
    """

    runs: list
    kpis: dict
    vehicles: list
    maneuvers: dict
    models: tuple
    out_dir: Path | None = None
    written: list = field(default_factory=list)

    # ------------------------------------------------------------------ lookup
    def run(self, vehicle: str, maneuver: str, model: str = "rt"):
        """The run of ``vehicle`` (label), ``maneuver`` (label) and ``model``."""
        for r in self.runs:
            if (r.vehicle, r.maneuver, r.model) == (vehicle, maneuver, model):
                return r
        raise InvalidValueError(
            "<compare>",
            "run",
            (vehicle, maneuver, model),
            "no such run; runs: " + "; ".join(r.label for r in self.runs),
        )

    def result(self, vehicle: str, maneuver: str, model: str = "rt"):
        """The :class:`~offhighway.result.Result` of that run (None when it failed)."""
        return self.run(vehicle, maneuver, model).result

    def value(self, vehicle: str, maneuver: str, model: str, kpi: str):
        """One KPI of one run (its unit: ``offhighway.compare.KPIS[kpi].unit``)."""
        return self.run(vehicle, maneuver, model).kpis.get(kpi)

    @property
    def failed(self) -> list:
        """The runs whose model failed."""
        return [r for r in self.runs if not r.ok]

    @property
    def exit_status(self) -> int:
        """0 when every run ran, 3 when a model failed at run time."""
        return EXIT_RUN_FAILED if self.failed else 0

    # ------------------------------------------------------------------ table
    def to_json(self) -> dict:
        """The KPI table as JSON-ready data (:mod:`offhighway.compare.export`)."""
        return export.table_json(self)

    def to_csv(self) -> str:
        """The KPI table as CSV text (:mod:`offhighway.compare.export`)."""
        return export.table_csv(self)

    def rows(self) -> list[dict]:
        """The table's rows (the JSON's ``rows``)."""
        return self.to_json()["rows"]

    def to_pandas(self):
        """The KPI table as a pandas DataFrame (needs pandas): the CSV's columns, units in the
        column names, one row per run."""
        import io

        try:
            import pandas as pd
        except ModuleNotFoundError:
            raise InvalidValueError("<compare>", "to_pandas", None, "needs pandas (pip install pandas)") from None
        return pd.read_csv(io.StringIO(self.to_csv()), keep_default_na=True)

    def format_table(self) -> str:
        """The KPI table as text: per maneuver a row per KPI, a column per vehicle and model
        (values in the report's display units: bar, mm, deg)."""
        from .report import display

        lines = []
        for label, ks in self.kpis.items():
            runs = [r for r in self.runs if r.maneuver == label]
            width = [max(10, len(r.vehicle) + 1 + len(r.model)) for r in runs]
            lines.append(f"{label}:")
            lines.append(
                "  " + "KPI".ljust(34) + "  ".join(f"{r.vehicle} {r.model}".rjust(w) for r, w in zip(runs, width))
            )
            for k in ks:
                unit, scale = display(k)
                cells = []
                for r, w in zip(runs, width):
                    v = r.kpis.get(k.name) if r.ok else None
                    text = "failed" if not r.ok else ("n/a" if v is None else f"{v * scale:.4g}")
                    cells.append(text.rjust(w))
                lines.append("  " + f"{k.name} [{unit}]"[:33].ljust(34) + "  ".join(cells))
        for r in self.failed:
            lines.append(f"FAILED {r.label}: {r.error}")
        return "\n".join(lines)

    # ------------------------------------------------------------------ figures and files
    def overlay_figure(self, maneuver: str, channels=None):
        """A matplotlib Figure: ``channels`` (default the maneuver's own) of every run of
        ``maneuver`` overlaid (colour: vehicle; line: model)."""
        from .report import overlay_figure

        return overlay_figure(self, maneuver, channels)

    def kpi_figure(self, maneuver: str):
        """A matplotlib Figure: the maneuver's KPIs of each run relative to the first vehicle's."""
        from .report import kpi_figure

        return kpi_figure(self, maneuver)

    def report_html(self) -> str:
        """The self-contained HTML report (:mod:`offhighway.compare.report`)."""
        from .report import render_html

        return render_html(self)

    def mdf_bytes(self) -> bytes:
        """Every run in one MDF4 file, a channel group per run (:mod:`offhighway.compare.export`)."""
        return export.mdf_bytes(self)

    def write(self, out_dir, announce: Callable[[str], None] | None = None) -> list[Path]:
        """Write ``kpis.csv``, ``runs.mf4``, ``report.html`` and ``kpis.json`` into ``out_dir`` (made
        if needed) as a group (:func:`offhighway.fileio.atomic_write_group`); ``announce`` gets
        ``"wrote PATH"`` per file.  Returns the paths."""
        import json

        from ..fileio import atomic_write_group, why_not_writable

        out = Path(out_dir)
        why = why_not_writable(out)
        if why:
            raise InvalidValueError("<argument>", "out", str(out), f"cannot be written: {why}")
        if out.exists() and not out.is_dir():
            raise InvalidValueError("<argument>", "out", str(out), "exists and is not a folder")
        files = {
            CSV_NAME: self.to_csv().encode("utf-8"),
            MDF_NAME: self.mdf_bytes(),
            REPORT_NAME: self.report_html().encode("utf-8"),
            JSON_NAME: (json.dumps(self.to_json(), indent=2) + "\n").encode("utf-8"),
        }
        out.mkdir(parents=True, exist_ok=True)
        paths = atomic_write_group(out, files)
        self.out_dir, self.written = out, paths
        for p in paths:
            if announce is not None:
                announce(f"wrote {p}")
        return paths


def compare(
    vehicles,
    maneuvers,
    models=("rt",),
    *,
    kpis=None,
    t_start: float | None = None,
    duration: float | None = None,
    rt_options: dict | None = None,
    mb_options: dict | None = None,
    out=None,
    progress: bool | Callable[[str], None] = True,
) -> Comparison:
    """Run every vehicle on every maneuver in every model and compute the KPIs.

    ``vehicles``: Vehicles (a variant: ``Vehicle.with_changes``), bundled names, vehicle files,
    :class:`~offhighway.compare.runs.VariantSpec` objects, or a mapping ``{label: vehicle}``; ``maneuvers``: standard names with options
    (``"moose:speed=8.5"``), ``(name, {options})`` pairs or Maneuvers; ``models``: ``"rt"``
    (default), ``"mb"``, ``"both"`` or a sequence (:mod:`offhighway.compare.runs`).
    ``kpis``: KPI or metric names for every maneuver instead of each maneuver's own set
    (:mod:`offhighway.compare.kpis`); ``t_start`` [s]: one KPI window start for all;
    ``duration`` [s]: shorten every maneuver; ``rt_options`` / ``mb_options`` go to
    :func:`offhighway.simulate` (``method``, ``step``); ``out``: a folder to write the files into
    (:meth:`Comparison.write`; None writes nothing); ``progress``: a bar with the ETA on stderr
    (True), None/False, or a callable taking one line per run.

    A model failing at run time is recorded in its run (:attr:`Comparison.failed`); bad input
    raises :class:`~offhighway.errors.InputError` before the first run.
    """
    if kpis is not None:
        if isinstance(kpis, str):
            kpis = [kpis]
        kpis = list(kpis)
        if not kpis:
            raise InvalidValueError(
                "<argument>", "kpis", kpis, "give at least one KPI, or None for each maneuver's own"
            )
    runs, kpi_sets, built, vehs, models = run_all(
        vehicles,
        maneuvers,
        models,
        kpis,
        t_start=t_start,
        duration=duration,
        rt_options=rt_options,
        mb_options=mb_options,
        progress=progress,
    )
    comp = Comparison(runs=runs, kpis=kpi_sets, vehicles=vehs, maneuvers=built, models=models)
    if out is not None:
        comp.write(out, announce=lambda line: print(line, file=sys.stderr))
    return comp

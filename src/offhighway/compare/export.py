"""A comparison's files: the KPI table as CSV and JSON, every run in one ASAM MDF4 file.

* **CSV** (``kpis.csv``): one header row, then a row per run (vehicle x maneuver x model):
  ``vehicle, maneuver, model, status, t_start [s], cpu [s]``, every KPI column ``name [unit]``
  (the union over the maneuvers; empty where a KPI is not the maneuver's or not applicable to the
  run), ``error``.  No comment lines: ``pandas.read_csv(path)`` reads it as it is.
* **JSON** (``kpis.json``, ``--json``): ``{"schema", "vehicles", "maneuvers", "models",
  "columns": [{"key", "kpi", "unit", "definition"}], "rows": [...], "failed_runs"}``; a row holds
  the labels, ``status``, ``error``, ``t_start_s``, ``cpu_s``, ``wall_s`` and each KPI of its maneuver
  under its unit-suffixed key (``roll.peak_deg``; null where not applicable, with the reason in
  ``not_applicable``).
* **MDF4** (``runs.mf4``): MDF 4.10, one channel group per run that produced a result, in the
  table's order; each group's master is its time base ``t`` [s], then every channel as float64
  with its unit (the names are the standard channels', the same in every group); the group's
  comment names the run (``offhighway compare run 3: vehicle ...; maneuver ...; model mb``).  The
  embedded JSON attachment (:data:`offhighway.mdf.META_ATTACHMENT`) holds the table's JSON and
  per run its group and ``Result.meta``.  ``offhighway.mdf.read_mdf(path, group=i)`` reads run i
  back as a :class:`~offhighway.result.Result` (its ``meta`` the whole attachment).
"""

from __future__ import annotations

import csv
import io
import json
import math

import numpy as np

SCHEMA = "offhighway.compare/1"
#: the comment of every channel group starts with this
GROUP_PREFIX = "offhighway compare run"


def columns(kpi_sets) -> list:
    """The KPI columns of the table: the union of the maneuvers' KPIs, in first-seen order."""
    seen, out = set(), []
    for ks in kpi_sets.values():
        for k in ks:
            if k.name not in seen:
                seen.add(k.name)
                out.append(k)
    return out


def _num(v):
    return None if v is None or (isinstance(v, float) and not math.isfinite(v)) else float(v)


def row(run, kpi_set) -> dict:
    """One run's row of the JSON table (module docstring)."""
    d = {
        "vehicle": run.vehicle,
        "maneuver": run.maneuver,
        "model": run.model,
        "status": "ok" if run.ok else "failed",
        "error": run.error,
        "t_start_s": run.t_start,
        "cpu_s": _num(run.cpu_s),
        "wall_s": _num(run.wall_s),
    }
    for k in kpi_set:
        d[k.key] = _num(run.kpis.get(k.name)) if run.ok else None
    if run.na:
        d["not_applicable"] = {k.key: run.na[k.name] for k in kpi_set if k.name in run.na}
    return d


def table_json(comparison) -> dict:
    """The KPI table as JSON-ready data (module docstring)."""
    cols = columns(comparison.kpis)
    vehicles = []
    for label, veh in comparison.vehicles:
        from ..vehicle.provenance import vehicle_provenance

        p = vehicle_provenance(veh)
        vehicles.append(
            {
                "label": label,
                "name": p["name"],
                "source": p["source"],
                "data_sha256": p["data_sha256"],
                "added_masses": p["added_masses"],
            }
        )
    maneuvers = []
    for label, ks in comparison.kpis.items():
        man = comparison.maneuvers.get(label)
        maneuvers.append(
            {
                "label": label,
                "name": getattr(man, "name", label),
                "description": getattr(man, "description", ""),
                "duration_s": None if man is None else float(man.duration),
                "kpis": [k.key for k in ks],
            }
        )
    return {
        "schema": SCHEMA,
        "vehicles": vehicles,
        "maneuvers": maneuvers,
        "models": list(comparison.models),
        "columns": [{"key": k.key, "kpi": k.name, "unit": k.unit, "definition": k.doc} for k in cols],
        "rows": [row(r, comparison.kpis[r.maneuver]) for r in comparison.runs],
        "failed_runs": sum(not r.ok for r in comparison.runs),
    }


def table_csv(comparison) -> str:
    """The KPI table as CSV text (module docstring)."""
    cols = columns(comparison.kpis)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(
        ["vehicle", "maneuver", "model", "status", "t_start [s]", "cpu [s]"] + [k.column for k in cols] + ["error"]
    )
    for r in comparison.runs:
        cells = [
            r.vehicle,
            r.maneuver,
            r.model,
            "ok" if r.ok else "failed",
            f"{r.t_start:.10g}",
            "" if r.cpu_s is None else f"{r.cpu_s:.6g}",
        ]
        for k in cols:
            v = r.kpis.get(k.name) if r.ok else None
            cells.append("" if v is None or not math.isfinite(v) else f"{v:.10g}")
        cells.append(r.error or "")
        w.writerow(cells)
    return buf.getvalue()


def mdf_bytes(comparison) -> bytes:
    """One MDF4 file with a channel group per run (module docstring), as bytes."""
    from asammdf import MDF, Signal

    from ..mdf import attach_meta, saved_bytes

    mdf = MDF(version="4.10")
    try:
        index = []
        group = 0
        for i, r in enumerate(comparison.runs):
            if r.result is None:
                index.append(
                    {
                        "run": i,
                        "group": None,
                        "vehicle": r.vehicle,
                        "maneuver": r.maneuver,
                        "model": r.model,
                        "error": r.error,
                    }
                )
                continue
            res = r.result
            t = np.ascontiguousarray(res.t, dtype=np.float64)
            signals = [
                Signal(np.ascontiguousarray(v, dtype=np.float64), t, name=n, unit=res.units[n])
                for n, v in res.channels.items()
            ]
            mdf.append(
                signals, comment=f"{GROUP_PREFIX} {i}: vehicle {r.vehicle}; maneuver {r.maneuver}; model {r.model}"
            )
            index.append(
                {
                    "run": i,
                    "group": group,
                    "vehicle": r.vehicle,
                    "maneuver": r.maneuver,
                    "model": r.model,
                    "meta": res.meta,
                }
            )
            group += 1
        mdf.header.comment = (
            f"offhighway compare: {len(comparison.vehicles)} vehicles x "
            f"{len(comparison.kpis)} maneuvers x {len(comparison.models)} models, "
            f"{group} runs"
        )
        meta = {"compare": table_json(comparison), "runs": index}
        attach_meta(mdf, json.loads(json.dumps(meta, default=str)), "offhighway compare: KPI table and run meta (JSON)")
        return saved_bytes(mdf)
    finally:
        mdf.close()

"""Validation of the vehicle models against a measured run of a standard maneuver.

:func:`validate_measured` reads the measurement (:func:`.measurement.read_measurement`: channel
map, SI units, one time base), runs the model(s) on the maneuver, estimates the **time offset**
between the measurement and the simulation (:func:`estimate_offset`), shifts the measurement by
it and then compares exactly as the model-against-model validation does
(:func:`.run.compare_results`: common time base, anti-aliased resampling, the metrics of
:mod:`.compare` with the measurement as the reference, e = model - measurement), and writes the
same ``summary.json`` + ``report.html`` pair (:func:`.run.write_outputs`).

**Offset convention.**  ``offset_s`` = (time of an event in the measurement) - (time of the same
event in the simulation): a positive offset means the logger's clock runs behind (the measurement
shows the event later).  The compared measurement is ``t_measured - offset_s`` on the model's
time axis.  The search is bounded (``|offset| <= max_offset``): the logger's time 0 should be
near the maneuver's start.

**Estimate.**  The measurement and the model (the first of ``models``) are put on uniform grids
of the finer of their two steps, sharing the measurement's first sample as origin
(:func:`.compare.resample`, anti-aliased); each channel's linear trend is removed (a position
that grows with the distance driven would correlate at every lag).  For every integer lag k in
the window, each channel's Pearson correlation over the overlapping samples (at least half of
the shorter record) is computed and the channels' correlations are averaged (each channel
normalised, so a force in N does not outweigh a roll angle in rad).  The offset is the lag of
the largest mean correlation, refined below a sample by the vertex of the parabola through it
and its two neighbours.  A peak at the window's edge is refused (the offset lies outside, or
the channels do not match).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ..errors import InvalidValueError
from .compare import GATES, NOISE_FLOORS, resample

#: channels the offset is estimated from by default (those in both results whose model range is
#: above the unit's noise floor): event-like signals, no inertial positions
ALIGN_CHANNELS = (
    "chassis.roll",
    "chassis.pitch",
    "chassis.ay",
    "chassis.az",
    "chassis.yaw_rate",
    "chassis.roll_rate",
    "chassis.pitch_rate",
    "seat.az",
    "susp_fl.travel",
    "susp_fr.travel",
    "wheel_fl.center.z",
    "wheel_fr.center.z",
    "tire_fl.fz",
    "tire_fr.fz",
    "tire_rl.fz",
    "tire_rr.fz",
    "steer_fl.angle",
    "steer_fr.angle",
    "driver.rack",
)
#: default bound of the offset search [s]
MAX_OFFSET_S = 2.0
#: largest bound of the offset search [s] (the CLI's and the library's): the correlation is
#: computed at every sample lag within it, a wider window only costs time and memory
MAX_OFFSET_LIMIT_S = 60.0
#: largest pass threshold [%] (an NRMSE above 100 % is no agreement at all)
MAX_THRESHOLD_PCT = 100.0
#: largest simulated time or given offset [s] (the CLI's duration bound)
MAX_DURATION_S = 3600.0
#: candidate models
MODELS = ("rt", "mb")
#: least share of the shorter record two signals must overlap at a lag to be correlated there
MIN_OVERLAP = 0.5


@dataclass
class Alignment:
    """The estimated time offset (convention: module docstring) and how it was found."""

    offset_s: float
    channels: list
    peak_correlation: float  # mean normalised correlation at the integer peak
    channel_correlation: dict  # channel -> its correlation at that lag
    dt_s: float  # step of the correlation grid
    max_offset_s: float
    against: str = "rt"  # the model the measurement was aligned to
    estimated: bool = True  # False: the offset was given
    lags_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    correlation: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def to_dict(self) -> dict:
        return {
            "offset_s": self.offset_s,
            "estimated": self.estimated,
            "against_model": self.against,
            "method": "mean normalised cross-correlation of the detrended channels, parabolic sub-sample refinement"
            if self.estimated
            else "given",
            "channels": list(self.channels),
            "peak_correlation": self.peak_correlation,
            "channel_correlation": dict(self.channel_correlation),
            "grid_step_s": self.dt_s,
            "max_offset_s": self.max_offset_s,
            "convention": "t_model = t_measured - offset_s (offset > 0: the measurement shows events later)",
        }


def _grid(t_src, y_src, origin, dt, lo, hi):
    """(first index, values) of ``y_src`` on the grid origin + k dt, k integer, within [lo, hi]."""
    k0 = int(math.ceil((lo - origin) / dt - 1e-9))
    k1 = int(math.floor((hi - origin) / dt + 1e-9))
    t = origin + dt * np.arange(k0, k1 + 1)
    y = resample(t_src, y_src, t)
    x = t - t.mean()
    slope = float(np.dot(x, y - y.mean()) / np.dot(x, x)) if x.size > 1 else 0.0
    return k0, y - y.mean() - slope * x


def _lagged_pearson(a, b, shifts, need):
    """Pearson correlation of ``b[j]`` with ``a[j + s]`` over the overlapping ``j``, for each shift
    ``s`` of ``shifts`` (NaN where fewer than ``need`` samples overlap); cross sums by one
    :func:`scipy.signal.correlate`, segment sums by prefix sums."""
    from scipy.signal import correlate

    na, nb = a.size, b.size
    full = correlate(a, b, mode="full")  # full[s + nb - 1] = sum_j a[j + s] b[j]
    A, A2 = np.concatenate(([0.0], np.cumsum(a))), np.concatenate(([0.0], np.cumsum(a * a)))
    B, B2 = np.concatenate(([0.0], np.cumsum(b))), np.concatenate(([0.0], np.cumsum(b * b)))
    out = np.full(len(shifts), np.nan)
    for i, sh in enumerate(shifts):
        j0, j1 = max(0, -sh), min(nb, na - sh)
        n = j1 - j0
        if n < max(need, 3):
            continue
        sa, saa = A[j1 + sh] - A[j0 + sh], A2[j1 + sh] - A2[j0 + sh]
        sb, sbb = B[j1] - B[j0], B2[j1] - B2[j0]
        sab = full[sh + nb - 1]
        va, vb = saa - sa * sa / n, sbb - sb * sb / n
        if va > 0 and vb > 0:
            out[i] = (sab - sa * sb / n) / math.sqrt(va * vb)
    return out


def _check_max_offset(max_offset) -> None:
    if (
        isinstance(max_offset, bool)
        or not isinstance(max_offset, (int, float))
        or not math.isfinite(max_offset)
        or not 0 < max_offset <= MAX_OFFSET_LIMIT_S
    ):
        raise InvalidValueError("<argument>", "max_offset", max_offset, f"must be in (0, {MAX_OFFSET_LIMIT_S:g}] s")


def _real(x) -> bool:
    return not isinstance(x, bool) and isinstance(x, (int, float)) and math.isfinite(x)


def estimate_offset(
    model,
    measured,
    channels: Sequence[str] | None = None,
    max_offset: float = MAX_OFFSET_S,
    dt: float | None = None,
    floors: dict | None = None,
) -> Alignment:
    """The offset [s] of ``measured`` against ``model`` (two :class:`~offhighway.result.Result`,
    standard channels, SI), by cross-correlation (module docstring).  ``channels``: those to
    correlate (default: :data:`ALIGN_CHANNELS` present in both and excited in the model);
    ``max_offset`` [s] bounds the search; ``dt`` [s] the grid step (default: the finer of the two
    steps)."""
    _check_max_offset(max_offset)
    floors = NOISE_FLOORS if floors is None else floors
    if channels is None:
        names = [
            c
            for c in ALIGN_CHANNELS
            if c in model and c in measured and np.ptp(model[c]) >= floors.get(model.units.get(c, ""), 0.0)
        ]
    else:
        names = list(channels)
        for c in names:
            if c not in model or c not in measured:
                raise InvalidValueError(
                    "<argument>",
                    "align_channels",
                    c,
                    f"not in both the {'model result' if c not in model else 'measurement'}",
                )
    if not names:
        raise InvalidValueError(
            "<measurement>",
            "align_channels",
            sorted(measured.channels),
            f"no channel to align on: none of {', '.join(ALIGN_CHANNELS)} is in both the "
            "measurement and the model result and moves in the model",
        )
    if dt is None:
        dt = min(float(np.median(np.diff(model.t))), float(np.median(np.diff(measured.t))))
    origin = float(measured.t[0])
    kmax = int(math.floor(max_offset / dt))
    if kmax < 2:
        raise InvalidValueError("<argument>", "max_offset", max_offset, f"must span at least 2 samples of {dt:g} s")
    lags = np.arange(-kmax, kmax + 1)
    corr = np.zeros((len(names), lags.size))
    for ci, c in enumerate(names):
        ia, a = _grid(model.t, model[c], origin, dt, model.t[0], model.t[-1])
        ib, b = _grid(measured.t, measured[c], origin, dt, measured.t[0], measured.t[-1])
        # measured sample j (time origin + (ib + j) dt) against the model at that time - k dt,
        # which is the model's sample j + ib - ia - k
        corr[ci] = _lagged_pearson(a, b, ib - ia - lags, MIN_OVERLAP * min(a.size, b.size))
    # the channels' mean correlation per lag (NaN where no channel overlaps enough)
    ok = np.isfinite(corr)
    count = ok.sum(axis=0)
    mean = np.where(count > 0, np.where(ok, corr, 0.0).sum(axis=0) / np.maximum(count, 1), np.nan)
    if not np.isfinite(mean).any():
        raise InvalidValueError(
            "<measurement>",
            "time base",
            (float(measured.t[0]), float(measured.t[-1])),
            "the measurement and the model run overlap too little to be aligned",
        )
    kbest = int(np.nanargmax(mean))
    if kbest in (0, lags.size - 1) or not (np.isfinite(mean[kbest - 1]) and np.isfinite(mean[kbest + 1])):
        raise InvalidValueError(
            "<measurement>",
            "offset",
            float(lags[kbest] * dt),
            f"the correlation peaks at the edge of the +-{max_offset:g} s search window: "
            "the offset is larger (widen max_offset) or the channels do not match",
        )
    r_m, r_0, r_p = mean[kbest - 1], mean[kbest], mean[kbest + 1]
    den = r_m - 2 * r_0 + r_p
    delta = 0.5 * (r_m - r_p) / den if den < 0 else 0.0
    offset = float((lags[kbest] + delta) * dt)
    return Alignment(
        offset,
        names,
        float(r_0),
        {c: float(corr[i, kbest]) for i, c in enumerate(names)},
        float(dt),
        float(max_offset),
        lags_s=lags * dt,
        correlation=mean,
    )


def shifted(measured, offset_s: float):
    """``measured`` on the model's time axis: ``t - offset_s``."""
    from ..result import Result

    return Result(
        measured.t - offset_s, dict(measured.channels), dict(measured.units), {**measured.meta, "offset_s": offset_s}
    )


# ------------------------------------------------------------------------------------ the job


def validate_measured(
    vehicle=None,
    maneuver: str = "bump",
    reference=None,
    out_dir="out/validation",
    *,
    channel_map=None,
    models: Sequence[str] = ("rt",),
    threshold: float = 5.0,
    gate: str = "nrmse",
    floors: dict | None = None,
    duration: float | None = None,
    rt_options: dict | None = None,
    mb_options: dict | None = None,
    rate: float | None = None,
    align_channels: Sequence[str] | None = None,
    max_offset: float = MAX_OFFSET_S,
    offset: float | None = None,
    progress: Callable[[str], None] | None | bool = True,
    write: bool = True,
):
    """Validate ``models`` ("rt", "mb" or both) against the measured run ``reference`` of ``maneuver``.

    ``reference``: a measurement file (``.mf4``/``.mdf``/``.csv``, read with ``channel_map`` and
    ``rate``: :func:`.measurement.read_measurement`) or a :class:`~offhighway.result.Result`
    already in standard channels and SI.  ``maneuver``: one standard maneuver's name (or a
    :class:`~offhighway.maneuvers.Maneuver`).  ``duration`` [s]: simulated time (default: the
    maneuver's, cut to the measurement's end + ``max_offset``; the maneuver itself is not
    changed).  ``offset`` [s]: a known offset instead of the estimate; ``align_channels``,
    ``max_offset``: see :func:`estimate_offset`.  ``threshold``, ``gate``, ``floors``: as
    :func:`.run.validate`, with the measurement as the reference.  Returns a
    :class:`.run.Validation` (``summary["alignment"]``, ``summary["reference"]``); writes
    ``out_dir/summary.json`` and ``out_dir/report.html`` as one group when ``write``.
    """
    from ..result import Result
    from ..vehicle import Vehicle, load_vehicle
    from .measurement import read_measurement
    from .run import (
        EXIT_PASS,
        SCHEMA,
        ManeuverValidation,
        Validation,
        _build_maneuver,
        _outputs_and_progress,
        _run_model,
        compare_results,
        exit_status,
        model_json,
        write_outputs,
    )

    if not (_real(threshold) and 0 < threshold <= MAX_THRESHOLD_PCT):
        raise InvalidValueError(
            "<argument>", "threshold", threshold, f"must be a percentage in (0, {MAX_THRESHOLD_PCT:g}]"
        )
    _check_max_offset(max_offset)
    if gate not in GATES:
        raise InvalidValueError("<argument>", "gate", gate, f"one of {GATES}")
    models = tuple([models] if isinstance(models, str) else models)
    if models == ("both",):
        models = MODELS
    if not models or any(m not in MODELS for m in models) or len(set(models)) != len(models):
        raise InvalidValueError("<argument>", "models", models, "one or both of rt, mb")
    if duration is not None and not (_real(duration) and 0 < duration <= MAX_DURATION_S):
        raise InvalidValueError("<argument>", "duration", duration, f"must be in (0, {MAX_DURATION_S:g}] s")
    if offset is not None and not (_real(offset) and abs(offset) <= MAX_DURATION_S):
        raise InvalidValueError(
            "<argument>", "offset", offset, f"must be a number of seconds within +-{MAX_DURATION_S:g}"
        )
    if isinstance(maneuver, str) and ("," in maneuver or maneuver.strip().lower() == "all"):
        raise InvalidValueError("<argument>", "maneuver", maneuver, "a measurement is one run: give one maneuver")
    if reference is None:
        raise InvalidValueError("<argument>", "reference", None, "give the measurement (a file or a Result)")
    emit = _outputs_and_progress(write, out_dir, progress)
    t_start = time.perf_counter()

    if isinstance(reference, Result):
        measured, ref_doc = reference, {"file": None}
    else:
        measured = read_measurement(reference, channel_map, rate=rate)
        ref_doc = {"file": str(reference), "sha256": measured.meta["sha256"]}
    meta = measured.meta
    ref_doc.update(
        {
            "model": "measurement",
            "format": meta.get("format"),
            "channel_map": meta.get("channel_map"),
            "synthetic": bool(meta.get("synthetic", False)),
            "channels": meta.get("channels"),
            "samples": int(measured.t.size),
            "t_start_s": float(measured.t[0]),
            "t_end_s": float(measured.t[-1]),
        }
    )
    if meta.get("file_meta"):
        ref_doc["file_meta"] = meta["file_meta"]
    emit(
        f"measurement: {len(measured.channels)} channels, {measured.t.size} samples over "
        f"{measured.t[-1] - measured.t[0]:.3g} s{' (SYNTHETIC)' if ref_doc['synthetic'] else ''}"
    )

    veh = vehicle if isinstance(vehicle, Vehicle) else load_vehicle(vehicle)
    man = _build_maneuver(maneuver.strip().lower() if isinstance(maneuver, str) else maneuver, veh, None, False)
    sim_duration = (
        duration if duration is not None else min(float(man.duration), float(measured.t[-1]) + float(max_offset))
    )
    if not sim_duration > 0:
        raise InvalidValueError(
            str(reference),
            "time base",
            float(measured.t[-1]),
            "the measurement ends before the maneuver starts (t <= -max_offset)",
        )
    options = {"rt": dict(rt_options or {}), "mb": dict(mb_options or {})}
    runs, cpu, errors = {}, {}, {}
    for m in models:
        emit(f"{man.name}: {m} model running, {sim_duration:.3g} s simulated ...")
        try:
            runs[m], cpu[m], wall = _run_model(m, veh, man, {**options[m], "duration": sim_duration})
        except Exception as exc:  # noqa: BLE001 (a failing model run is a result of the validation)
            errors[m] = f"{type(exc).__name__}: {exc}"
            emit(f"{man.name}: {m} model FAILED: {errors[m]}")
            continue
        emit(f"{man.name}: {m} done, cpu {cpu[m]:.3g} s (wall {wall:.3g} s)")

    alignment = None
    first = next((m for m in models if m in runs), None)
    if first is not None:
        if offset is None:
            alignment = estimate_offset(runs[first], measured, align_channels, max_offset, floors=floors)
        else:
            alignment = Alignment(float(offset), [], math.nan, {}, math.nan, float(max_offset), estimated=False)
        alignment.against = first
        emit(
            f"alignment: offset {alignment.offset_s * 1e3:+.2f} ms"
            + (
                f" (correlation {alignment.peak_correlation:.3f} over {len(alignment.channels)} channels, "
                f"against {first})"
                if alignment.estimated
                else " (given)"
            )
        )
    ref = shifted(measured, alignment.offset_s if alignment else 0.0)

    floors_used = dict(NOISE_FLOORS if floors is None else floors)
    out = []
    for m in models:
        mv = ManeuverValidation(man.name, maneuver=man)
        if m in errors:
            mv.status, mv.errors[m] = "failed", errors[m]
        else:
            mv.results, mv.cpu_s = {"rt": runs[m], "mb": ref}, {"rt": cpu[m]}
            names = [c for c in ref.names() if c in runs[m]]
            try:
                compare_results(mv, threshold, gate, floors_used, channels=names)
            except Exception as exc:  # noqa: BLE001
                mv.status, mv.errors["compare"] = "failed", f"{type(exc).__name__}: {exc}"
            bad = [x.name for x in mv.metrics if not x.passed]
            emit(
                f"{man.name} ({m}): {len(mv.metrics) - len(bad)}/{len(mv.metrics)} channels within "
                f"{threshold:g} %" + (f"; above: {', '.join(bad)}" if bad else "")
            )
        mv.name = f"{man.name}:{m}"
        mv.model = m
        out.append(mv)

    man_docs = {}
    for mv in out:
        d = mv.to_dict()
        d.update({"model": mv.model, "maneuver": man.name, "cpu_s": {mv.model: mv.cpu_s.get("rt")}, "speedup": None})
        man_docs[mv.name] = d
    status = exit_status(man_docs)
    model_desc = {}
    for m in models:
        desc = {"model": m, **{k: v for k, v in options[m].items() if isinstance(v, (int, float, str))}}
        if m in runs:
            desc.update({k: runs[m].meta[k] for k in ("method", "step") if k in runs[m].meta})
        model_desc[m] = desc
    summary = {
        "schema": SCHEMA,
        "kind": "measurement",
        "vehicle": {"name": veh.name, "source": veh.source},
        "threshold_pct": float(threshold),
        "gate": gate,
        "noise_floors": floors_used,
        "metrics": {
            "nrmse_pct": "100 * RMS(model - measured) / (max(measured) - min(measured))",
            "peak_err_pct": "100 * |max|model| - max|measured|| / max|measured|",
            "max_abs_err": "max |model - measured| in the channel's unit",
        },
        "models": {m: model_json(d) for m, d in model_desc.items()},
        "reference": ref_doc,
        "alignment": None if alignment is None else alignment.to_dict(),
        "quick": False,
        "duration_override_s": duration,
        "sim_duration_s": sim_duration,
        "passed": status == EXIT_PASS,
        "exit_status": status,
        "maneuvers": man_docs,
        "kc": None,
        "stability": None,
        "strut_comfort": None,
        "wall_s": time.perf_counter() - t_start,
    }
    val = Validation(summary, out, None, None)
    val.alignment = alignment
    if write:
        emit(f"writing {Path(out_dir) / 'report.html'} ...")
        write_outputs(val, Path(out_dir))
    return val

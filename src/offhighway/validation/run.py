"""``validate(vehicle, maneuvers, out_dir, threshold=5.0, ...)``: the real-time model against the multibody one.

For each maneuver: run both models on the same :class:`~offhighway.maneuvers.Maneuver` (same road,
driver, duration), measure each model's CPU time, put both results on a common time base and
compute the per-channel metrics of :mod:`.compare` on :data:`~offhighway.channels.VALIDATION_CHANNELS`;
on the ISO 5008 tracks also the ISO 2631-1 weighted r.m.s. accelerations at the seat point
(``seat.ax/ay/az``: Wd, Wd, Wk and the total value a_v with k = 1.4, 1.4, 1); on the comfort
bench the frequency responses post -> ``chassis.az`` / ``seat.az``.  Around that: the K&C tables
of the real-time model against the multibody K&C bench, and the fixed-step stability of the
real-time model at its step.  Writes ``DIR/summary.json`` and ``DIR/report.html`` (atomically).

A model run that fails (an exception: Newton failure, divergence ...) is recorded with its
message; the maneuver then counts as failed.  Exit status (:attr:`Validation.exit_status`):
0 = every channel passes, 1 = a channel above its threshold, 3 = a model run failed.
"""

from __future__ import annotations

import json
import math
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..channels import STRUT_VALIDATION_CHANNELS, VALIDATION_CHANNELS, has_strut
from ..errors import FileFormatError, InvalidValueError
from ..fileio import atomic_write_group, sha256_hex, why_not_writable
from .coverage import QUICK_DURATIONS as QUICK_DURATIONS  # the package names it from here
from .coverage import advisory_line, event_coverage, quick_duration
from .compare import (
    GATES,
    LEVEL_FRACTION,
    NOISE_FLOORS,
    align,
    channel_metrics,
    contact_events,
    diagnose,
    resample,
    scalar_metrics,
)

#: the maneuvers ``--maneuver all`` runs, in order
MANEUVERS = ("bump", "iso5008-smooth", "iso5008-rough", "moose", "comfort-bench")
#: and, for a vehicle with hydro-pneumatic struts, after them
STRUT_MANEUVERS = ("load-step",)
#: compared as well on a maneuver that lists them among its channels (the slope maneuvers)
LTR_CHANNELS = ("axle_f.ltr", "axle_r.ltr")
#: seat point ISO 2631-1 scalars compared on these maneuvers
SEAT_MANEUVERS = ("iso5008-smooth", "iso5008-rough")
SCHEMA = "offhighway.validation.summary/1"
#: the two files of a validation folder
SUMMARY_NAME, REPORT_NAME = "summary.json", "report.html"

EXIT_PASS, EXIT_FAIL, EXIT_RUN_FAILED = 0, 1, 3


@dataclass
class ManeuverValidation:
    name: str
    maneuver: Any = None
    status: str = "ok"  # "ok" | "failed"
    errors: dict = field(default_factory=dict)  # model -> message
    results: dict = field(default_factory=dict)  # "rt"/"mb" -> Result
    cpu_s: dict = field(default_factory=dict)
    metrics: list = field(default_factory=list)  # ChannelMetrics
    t: Any = None
    aligned: dict = field(default_factory=dict)  # channel -> (rt, mb) on t
    seat: dict = field(default_factory=dict)  # "rt"/"mb" -> comfort.evaluate dict
    frf: dict = field(default_factory=dict)  # "rt"/"mb" -> bench_responses
    frf_summary: dict = field(default_factory=dict)
    levelling: dict = field(default_factory=dict)  # "rt"/"mb" -> strut.levelling_summary (load step)
    vehicle: Any = None
    sim_time_s: float | None = None
    coverage: dict | None = None  # event_coverage(): whether the run reaches its event

    @property
    def advisory(self) -> bool:
        """The run ends before its event does (a smoke test): its verdict is advisory."""
        return self.coverage is not None and not self.coverage["reached"]

    @property
    def passed(self) -> bool:
        return self.status == "ok" and all(m.passed for m in self.metrics)

    @property
    def speedup(self):
        rt, mb = self.cpu_s.get("rt"), self.cpu_s.get("mb")
        return mb / rt if rt and mb and rt > 0 else None

    def to_dict(self) -> dict:
        d = {
            "status": self.status,
            "passed": self.passed,
            "duration_s": None if self.maneuver is None else float(self.maneuver.duration),
            "sim_time_s": self.sim_time_s,
            "cpu_s": {"rt": self.cpu_s.get("rt"), "mb": self.cpu_s.get("mb")},
            "speedup": self.speedup,
            "channels": {m.name: m.to_dict() for m in self.metrics},
            "failed_channels": [m.name for m in self.metrics if not m.passed],
        }
        if self.errors:
            d["errors"] = dict(self.errors)
        if self.frf_summary:
            d["frequency_response"] = self.frf_summary
        if self.levelling:
            d["levelling"] = self.levelling
        if self.coverage is not None:
            d["event"] = renamed(self.coverage, {"event": "event_s"})
        d["advisory"] = self.advisory
        if self.maneuver is not None:
            d["description"] = self.maneuver.description
            d["notes"] = list(self.maneuver.notes)
        return d


@dataclass
class Validation:
    """Everything :func:`validate` computed (``summary`` is what ``summary.json`` holds)."""

    summary: dict
    maneuvers: list
    kc: dict | None
    stability: dict | None
    out_dir: Path | None = None

    @property
    def passed(self) -> bool:
        return bool(self.summary["passed"])

    @property
    def exit_status(self) -> int:
        return int(self.summary["exit_status"])

    @property
    def summary_path(self):
        return None if self.out_dir is None else self.out_dir / "summary.json"

    @property
    def report_path(self):
        return None if self.out_dir is None else self.out_dir / "report.html"


def exit_status(summary_maneuvers: dict) -> int:
    """0 when every maneuver ran and every channel passed; 3 when a model run failed; else 1."""
    if any(m.get("status") != "ok" for m in summary_maneuvers.values()):
        return EXIT_RUN_FAILED
    if any(not ch.get("pass", False) for m in summary_maneuvers.values() for ch in m.get("channels", {}).values()):
        return EXIT_FAIL
    return EXIT_PASS


def _progress_printer(stream=sys.stderr) -> Callable[[str], None]:
    t0 = time.perf_counter()

    def emit(msg: str) -> None:
        print(f"[{time.perf_counter() - t0:6.1f} s] {msg}", file=stream, flush=True)

    return emit


def _outputs_and_progress(write: bool, out_dir, progress) -> Callable[[str], None]:
    """What a validation (against the multibody model or a measurement) settles before any run:
    ``out_dir`` must be writable where it ``write``s (else an
    :class:`~offhighway.errors.InvalidValueError` naming it), and the progress callback of
    ``progress`` (True: timed lines on stderr; a callable taking one line; False/None: nothing)."""
    if write:
        why = why_not_writable(out_dir)
        if why:
            raise InvalidValueError("<argument>", "out_dir", str(out_dir), f"cannot be written: {why}")
    return _progress_printer() if progress is True else (progress or (lambda msg: None))


def resolve_maneuvers(maneuvers, strut: bool = False) -> list[str]:
    """``"all"``, a name, a comma-separated string or a sequence of names -> list of names
    (``"all"``: :data:`MANEUVERS`, and with ``strut`` :data:`STRUT_MANEUVERS`)."""
    from ..maneuvers.standard import time_history_names as known

    if maneuvers is None:
        maneuvers = "all"
    if isinstance(maneuvers, str):
        maneuvers = [m.strip() for m in maneuvers.split(",") if m.strip()]
    out: list[str] = []
    for m in maneuvers:
        if not isinstance(m, str):  # a Maneuver object
            out.append(m)
            continue
        if m.lower() == "all":
            out.extend(x for x in MANEUVERS + (STRUT_MANEUVERS if strut else ()) if x not in out)
        elif m.lower() in known():
            if m.lower() not in out:
                out.append(m.lower())
        else:
            raise InvalidValueError("<argument>", "maneuver", m, f"one of all, {', '.join(known())}")
    if not out:
        raise InvalidValueError("<argument>", "maneuver", maneuvers, "no maneuver given")
    return out


def _build_maneuver(name, vehicle, duration, quick):
    from ..maneuvers import standard

    if not isinstance(name, str):
        return name
    over = {}
    if duration is not None:
        over["duration"] = float(duration)
    elif quick:
        over["duration"] = quick_duration(name, vehicle)
    if name == "load-step" and "duration" in over:
        over["t_off"] = 0.5 * over["duration"]
    return standard(name, vehicle, **over)


def _run_model(model, vehicle, maneuver, options):
    from ..simulate import simulate

    c0, w0 = time.process_time(), time.perf_counter()
    res = simulate(vehicle, maneuver, model=model, **options)
    cpu_total, wall = time.process_time() - c0, time.perf_counter() - w0
    cpu = res.meta.get("cpu_s")
    if not (isinstance(cpu, (int, float)) and math.isfinite(cpu) and cpu > 0):
        cpu = cpu_total
    return res, float(cpu), wall


def _seat_values(t, res):
    from ..comfort import evaluate

    fs = 1.0 / float(np.median(np.diff(t)))
    ax, ay, az = (resample(res.t, res[f"seat.{c}"], t) for c in ("ax", "ay", "az"))
    return evaluate(ax, ay, az, fs)


SEAT_SCALARS = (
    ("iso2631.seat.aw_x", ("x", "rms")),
    ("iso2631.seat.aw_y", ("y", "rms")),
    ("iso2631.seat.aw_z", ("z", "rms")),
    ("iso2631.seat.a_v", ("a_v",)),
)


def _get(d, path):
    for k in path:
        d = d[k]
    return d


def compare_results(mv: ManeuverValidation, threshold, gate, floors, channels=VALIDATION_CHANNELS, vehicle=None):
    """Fill ``mv`` (metrics, aligned histories, seat values, FRFs; with a strut ``vehicle`` the
    strut channels and, on the load step, the levelling) from its two results."""
    rt, mb = mv.results["rt"], mv.results["mb"]
    strut = vehicle is not None and has_strut(vehicle)
    if strut:
        channels = tuple(channels) + STRUT_VALIDATION_CHANNELS
    if mv.maneuver is not None:
        channels = tuple(channels) + tuple(c for c in LTR_CHANNELS if c in mv.maneuver.channels and c not in channels)
    names = [c for c in channels if c in rt and c in mb]
    missing = [c for c in channels if c not in names]
    if missing:
        mv.errors["compare"] = f"channels missing from a result: {', '.join(missing)}"
    t, al = align(rt, mb, names)
    mv.t, mv.aligned = t, al
    mv.sim_time_s = float(t[-1] - t[0]) if t.size else 0.0
    events = contact_events(t, mb)
    for c in names:
        a, b = al[c]
        unit = mb.units.get(c, rt.units.get(c, ""))
        m = channel_metrics(t, a, b, c, unit, threshold, gate, floors)
        if not m.passed:
            m.cause = diagnose(t, a, b, events)
        mv.metrics.append(m)
    if mv.name in SEAT_MANEUVERS and all(f"seat.{c}" in r for r in (rt, mb) for c in ("ax", "ay", "az")):
        mv.seat = {"rt": _seat_values(t, rt), "mb": _seat_values(t, mb)}
        for name, path in SEAT_SCALARS:
            mv.metrics.append(
                scalar_metrics(_get(mv.seat["rt"], path), _get(mv.seat["mb"], path), name, "m/s^2", threshold, floors)
            )
    if strut and mv.maneuver is not None and getattr(mv.maneuver, "load", None) is not None:
        from .strut import levelling_summary

        mv.levelling = {k: levelling_summary(r, vehicle, mv.maneuver) for k, r in (("rt", rt), ("mb", mb))}
        mv.vehicle = vehicle
        for phase in ("on", "off"):
            a, b = mv.levelling["rt"]["fl"][f"recovery_{phase}_s"], mv.levelling["mb"]["fl"][f"recovery_{phase}_s"]
            # a height that never comes back inside the dead band is a failing (non-finite) value
            mv.metrics.append(
                scalar_metrics(
                    math.nan if a is None else a,
                    math.nan if b is None else b,
                    f"levelling.recovery_{phase}_fl",
                    "s",
                    threshold,
                    floors,
                )
            )
    if mv.maneuver is not None and mv.maneuver.posts is not None:
        from .frf import bench_responses, frf_summary

        mv.frf = {k: bench_responses(t, r, mv.maneuver) for k, r in (("rt", rt), ("mb", mb))}
        mv.frf_summary = frf_summary(mv.frf["rt"], mv.frf["mb"])


# ---------------------------------------------------------------------------------- K&C and stability


def kc_comparison(vehicle, rt_kc=None, n_travel: int = 11, n_rack: int = 5) -> dict:
    """The real-time model's K&C tables (bicubic lookup, as the RT model uses them) against the
    multibody K&C bench on a ``n_travel x n_rack`` grid over the travel and rack ranges."""
    from ..kinematics import kc_tables
    from ..multibody import kc_bench

    fs, st = vehicle.front_suspension, vehicle.steering
    travel = np.linspace(fs.travel_min, fs.travel_max, n_travel)
    rack = np.linspace(-st.stroke, st.stroke, n_rack)
    kc = rt_kc if rt_kc is not None else kc_tables(vehicle)
    bench = kc_bench(vehicle, travel, rack)
    T, R = np.meshgrid(travel, rack, indexing="ij")
    quantities = ("toe", "camber", "caster", "wc_dx", "wc_dy", "damper_length", "steer")
    units = {
        "toe": "rad",
        "camber": "rad",
        "caster": "rad",
        "wc_dx": "m",
        "wc_dy": "m",
        "damper_length": "m",
        "steer": "rad",
    }
    tables, mbv, diff = {}, {}, {}
    for side in ("left", "right"):
        tables[side], mbv[side], diff[side] = {}, {}, {}
        for q in quantities:
            v = kc.evaluate(side, q, T, R)[0]
            b = np.asarray(bench.get(side, q), dtype=float)
            tables[side][q], mbv[side][q] = v, b
            diff[side][q] = float(np.max(np.abs(v - b)))
    return {
        "travel": travel,
        "rack": rack,
        "tables": tables,
        "bench": mbv,
        "max_abs_diff": diff,
        "units": units,
        "bench_residual": float(bench.residual),
        "table_grid": {
            "travel": [float(kc.travel[0]), float(kc.travel[-1]), int(kc.travel.size)],
            "rack": [float(kc.rack[0]), float(kc.rack[-1]), int(kc.rack.size)],
        },
    }


def stability_summary(vehicle, maneuver, method: str, step: float, n: int = 3) -> dict:
    """The largest stable step of each method along ``maneuver`` (``n`` linearisations) and the margin
    of the chosen ``method`` at ``step`` (h_max / step; < 1 = unstable in the linearisation)."""
    from ..analysis import analyse

    rep = analyse(vehicle, maneuver, method=method, n=n, with_sensitivities=False)
    d = rep.to_dict()
    lim = rep.limits[method]
    h = lim.h
    mode = lim.mode
    return {
        "maneuver": maneuver.name,
        "method": method,
        "step": step,
        "linearization_times": d["linearization_times_s"],
        "h_max": d["h_max_s"],
        "h_max_method": h if math.isfinite(h) else None,
        "margin": (h / step) if math.isfinite(h) else None,
        "stable": bool(h >= step),
        "critical_time": lim.t,
        "critical_mode": None
        if mode is None
        else {
            "name": mode.name,
            "freq_hz": float(mode.freq_hz),
            "zeta": float(mode.zeta),
            "eigenvalue": [float(mode.eigenvalue.real), float(mode.eigenvalue.imag)],
        },
    }


# ---------------------------------------------------------------------------------- the main job


def validate(
    vehicle=None,
    maneuvers="all",
    out_dir="out/validation",
    threshold: float = 5.0,
    *,
    duration: float | None = None,
    quick: bool = False,
    gate: str = "nrmse",
    floors: dict | None = None,
    rt_options: dict | None = None,
    mb_options: dict | None = None,
    reference_model: str = "mb",
    reference_vehicle=None,
    kc: bool = True,
    stability: bool = True,
    stability_linearizations: int = 3,
    progress: Callable[[str], None] | None | bool = True,
    write: bool = True,
) -> Validation:
    """Validate the real-time model against the multibody model on ``maneuvers``.

    ``vehicle``: a :class:`~offhighway.vehicle.Vehicle`, a path or None (bundled tractor);
    ``maneuvers``: "all" (:data:`MANEUVERS`), a name, comma-separated names, or a list (names or
    :class:`~offhighway.maneuvers.Maneuver` objects); ``threshold`` [%] per channel (see
    :mod:`.compare` for ``gate`` and ``floors``); ``duration`` [s] shortens every maneuver,
    ``quick`` runs each to the end of its event (:func:`quick_duration`); a maneuver whose run ends
    before its event does (a short ``duration``) is reported as a smoke test whose verdict is
    advisory (``summary["advisory"]``); ``rt_options`` / ``mb_options`` go to ``simulate``
    (``method``, ``step`` ...).  ``reference_model`` / ``reference_vehicle`` replace the reference
    (default the multibody model of the same vehicle) -- e.g. ``"rt"`` with a varied vehicle for a
    fast self-check; the summary's ``"mb"`` keys then hold that reference.  ``kc``: compare the
    K&C tables with the multibody bench; ``stability``: linearise each maneuver's RT run.
    ``progress``: True (lines on stderr), False/None, or a callable taking one line.
    ``write``: write ``out_dir/summary.json`` and ``out_dir/report.html``.
    """
    from ..vehicle import Vehicle, load_vehicle

    if not (isinstance(threshold, (int, float)) and math.isfinite(threshold) and threshold > 0):
        raise InvalidValueError("<argument>", "threshold", threshold, "must be a percentage > 0")
    if gate not in GATES:
        raise InvalidValueError("<argument>", "gate", gate, f"one of {GATES}")
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        raise InvalidValueError("<argument>", "duration", duration, "must be > 0 s")
    emit = _outputs_and_progress(write, out_dir, progress)
    veh = vehicle if isinstance(vehicle, Vehicle) else load_vehicle(vehicle)
    ref_veh = veh if reference_vehicle is None else reference_vehicle
    rt_opts = dict(rt_options or {})
    ref_opts = dict(mb_options or {})
    from ..realtime import DEFAULT_METHOD, DEFAULT_STEP
    from ..realtime.integrators import INTEGRATORS

    rt_method, rt_step = rt_opts.get("method", DEFAULT_METHOD), rt_opts.get("step", DEFAULT_STEP)
    if rt_method not in INTEGRATORS:
        raise InvalidValueError("<argument>", "rt_options.method", rt_method, f"one of {', '.join(INTEGRATORS)}")
    for key, opts in (("rt_options", rt_opts), ("mb_options", ref_opts)):
        h = opts.get("step")
        if h is not None and (
            isinstance(h, bool) or not isinstance(h, (int, float)) or not (math.isfinite(h) and h > 0)
        ):
            raise InvalidValueError("<argument>", f"{key}.step", h, "must be a positive number of seconds")
    rt_step = float(rt_step)
    names = resolve_maneuvers(maneuvers, strut=has_strut(veh))
    floors_used = dict(NOISE_FLOORS if floors is None else floors)
    out = []
    t_start = time.perf_counter()
    n = len(names)
    for i, name in enumerate(names, 1):
        label = name if isinstance(name, str) else name.name
        mv = ManeuverValidation(label)
        out.append(mv)
        try:
            mv.maneuver = _build_maneuver(name, veh, duration, quick)
        except Exception as exc:  # noqa: BLE001 (reported, not raised)
            mv.status, mv.errors["maneuver"] = "failed", f"{type(exc).__name__}: {exc}"
            emit(f"[{i}/{n}] {label}: cannot build the maneuver: {mv.errors['maneuver']}")
            continue
        mv.coverage = event_coverage(mv.maneuver, veh)
        if mv.advisory:
            emit(f"[{i}/{n}] {label}: {advisory_line(mv.coverage)}")
        for key, model, v, opts in (("rt", "rt", veh, rt_opts), ("mb", reference_model, ref_veh, ref_opts)):
            emit(f"[{i}/{n}] {label}: {key} model ({model}) running, {mv.maneuver.duration:.1f} s simulated ...")
            try:
                res, cpu, wall = _run_model(model, v, mv.maneuver, opts)
            except Exception as exc:  # noqa: BLE001 (a failing model run is a result of the validation)
                msg = f"{type(exc).__name__}: {exc}"
                mv.status, mv.errors[key] = "failed", msg
                emit(f"[{i}/{n}] {label}: {key} model FAILED: {msg}")
                continue
            mv.results[key], mv.cpu_s[key] = res, cpu
            emit(f"[{i}/{n}] {label}: {key} done, cpu {cpu:.3g} s (wall {wall:.3g} s)")
        if mv.status == "ok":
            try:
                compare_results(mv, threshold, gate, floors_used, vehicle=veh)
            except Exception as exc:  # noqa: BLE001
                mv.status, mv.errors["compare"] = "failed", f"{type(exc).__name__}: {exc}"
                emit(f"[{i}/{n}] {label}: comparison FAILED: {mv.errors['compare']}\n{traceback.format_exc()}")
            else:
                bad = [m.name for m in mv.metrics if not m.passed]
                emit(
                    f"[{i}/{n}] {label}: {len(mv.metrics) - len(bad)}/{len(mv.metrics)} channels within "
                    f"{threshold:g} %" + (f"; above: {', '.join(bad)}" if bad else "")
                )

    kc_doc = None
    if kc:
        emit("K&C: real-time tables vs multibody bench ...")
        rt_kc = next((getattr(mv.results["rt"], "setup", None) for mv in out if "rt" in mv.results), None)
        rt_kc = getattr(rt_kc, "kc", None)
        try:
            kc_doc = kc_comparison(veh, rt_kc)
        except Exception as exc:  # noqa: BLE001
            kc_doc = {"error": f"{type(exc).__name__}: {exc}"}
            emit(f"K&C comparison FAILED: {kc_doc['error']}")

    stab = None
    if stability:
        stab = {"method": rt_method, "step": rt_step, "maneuvers": {}}
        for mv in out:
            if mv.maneuver is None:
                continue
            emit(
                f"stability: {mv.name}, {rt_method} at {rt_step * 1e3:g} ms, {stability_linearizations} linearisations ..."
            )
            try:
                stab["maneuvers"][mv.name] = stability_summary(
                    veh, mv.maneuver, rt_method, rt_step, stability_linearizations
                )
            except Exception as exc:  # noqa: BLE001
                stab["maneuvers"][mv.name] = {"error": f"{type(exc).__name__}: {exc}"}
                emit(f"stability {mv.name} FAILED: {stab['maneuvers'][mv.name]['error']}")

    strut_comfort = None
    seat_runs = [mv.maneuver for mv in out if mv.name in SEAT_MANEUVERS and mv.maneuver is not None]
    if has_strut(veh) and seat_runs:
        from .strut import comfort_comparison

        emit("comfort: the strut tractor against its linear stand-in (real-time model) ...")
        try:
            strut_comfort = comfort_comparison(veh, seat_runs, rt_options=rt_opts)
        except Exception as exc:  # noqa: BLE001
            strut_comfort = {"error": f"{type(exc).__name__}: {exc}"}
            emit(f"comfort comparison FAILED: {strut_comfort['error']}")

    man_docs = {mv.name: mv.to_dict() for mv in out}
    status = exit_status(man_docs)
    rt_desc = {"model": "rt", "method": rt_method, "step": rt_step}
    ref_desc = {"model": reference_model, **{k: v for k, v in ref_opts.items() if isinstance(v, (int, float, str))}}
    if reference_vehicle is not None:
        ref_desc["vehicle"] = getattr(ref_veh, "source", "variant")
    for mv in out:
        for key, desc in (("rt", rt_desc), ("mb", ref_desc)):
            r = mv.results.get(key)
            if r is not None:
                for k in ("method", "step"):
                    if k in r.meta and k not in desc:
                        desc[k] = r.meta[k]
    summary = {
        "schema": SCHEMA,
        "vehicle": {"name": veh.name, "source": veh.source},
        "threshold_pct": float(threshold),
        "gate": gate,
        "noise_floors": floors_used,
        "metrics": {
            "nrmse_pct": "100 * RMS(rt - mb) / (max(mb) - min(mb))",
            "peak_err_pct": "100 * |max|rt| - max|mb|| / max|mb|",
            "max_abs_err": "max |rt - mb| in the channel's unit",
            "scalar": "for ISO 2631 values: nrmse_pct = peak_err_pct = 100 * |rt - mb| / |mb|",
        },
        "models": {"rt": model_json(rt_desc), "mb": model_json(ref_desc)},
        "quick": bool(quick),
        "duration_override_s": duration,
        "passed": status == EXIT_PASS,
        "exit_status": status,
        "advisory": [mv.name for mv in out if mv.advisory],
        "maneuvers": man_docs,
        "kc": None if kc_doc is None else _kc_json(kc_doc),
        "stability": _stability_json(stab),
        "strut_comfort": strut_comfort,
        "wall_s": time.perf_counter() - t_start,
    }
    val = Validation(summary, out, kc_doc, stab)
    if write:
        d = Path(out_dir)
        emit(f"writing {d / 'report.html'} ...")
        write_outputs(val, d)
    return val


def write_outputs(val: Validation, out_dir) -> None:
    """Write ``report.html`` and ``summary.json`` into ``out_dir`` as one consistent pair.

    Both carry the same ``run_id``; the summary names the report by its SHA-256
    (``summary["report"]``) and is renamed into place last, after both files are complete on disk
    (:func:`~offhighway.fileio.atomic_write_group`).  An error or a kill while writing leaves the
    previous pair untouched; :func:`read_summary` refuses a summary whose report is not its own.
    """
    import uuid
    from .report import render_html

    d = Path(out_dir)
    val.summary["run_id"] = uuid.uuid4().hex
    html = render_html(val).encode("utf-8")
    val.summary["report"] = {"file": REPORT_NAME, "sha256": sha256_hex(html)}
    summary = (json.dumps(_json_clean(val.summary), indent=2) + "\n").encode("utf-8")
    atomic_write_group(d, {REPORT_NAME: html, SUMMARY_NAME: summary})
    val.out_dir = d


def read_summary(out_dir) -> dict:
    """``summary.json`` of a validation folder, checked against the ``report.html`` beside it.

    Raises :class:`~offhighway.errors.FileFormatError` naming the file when the summary is
    missing or unreadable, or when the report is not the one the summary was written with (a run
    interrupted between the two renames, or a file copied in from elsewhere).
    """
    d = Path(out_dir)
    sp, rp = d / SUMMARY_NAME, d / REPORT_NAME
    try:
        summary = json.loads(sp.read_text(encoding="utf-8"))
    except (OSError, ValueError, UnicodeDecodeError) as exc:
        raise FileFormatError(sp, "file", str(sp), f"cannot read the validation summary ({exc})") from None
    report = summary.get("report") if isinstance(summary, dict) else None
    if not isinstance(report, dict) or not isinstance(report.get("sha256"), str):
        raise FileFormatError(
            sp,
            "report",
            report,
            "the summary does not name its report by digest (written by an older version, "
            "or not a validation summary); rerun the validation",
        )
    want = report["sha256"]
    try:
        got = sha256_hex(rp.read_bytes())
    except OSError as exc:
        raise FileFormatError(rp, "file", str(rp), f"the summary's report is missing ({exc.strerror})") from None
    if want != got:
        raise FileFormatError(
            sp,
            "report.sha256",
            want,
            f"{REPORT_NAME} beside it is another run's (sha256 {got[:12]}...); rerun the validation",
        )
    return summary


def renamed(doc, names: dict):
    """``doc`` with its keys renamed by ``names``, recursively into dicts and lists (the summary's
    keys carry their units, docs/cli.md; the report reads the in-memory documents' own names)."""
    if isinstance(doc, dict):
        return {names.get(k, k): renamed(v, names) for k, v in doc.items()}
    if isinstance(doc, list):
        return [renamed(v, names) for v in doc]
    return doc


def model_json(desc: dict) -> dict:
    """A model's description in the summary: ``step_s`` [s]."""
    return renamed(desc, {"step": "step_s"})


#: the unit suffix of a K&C quantity's unit
_SUFFIX = {"rad": "rad", "m": "m"}


def _kc_json(kc_doc):
    if "error" in kc_doc:
        return kc_doc
    units, grid = kc_doc["units"], kc_doc["table_grid"]
    return {
        "max_abs_diff": {
            side: {f"{q}_{_SUFFIX[units[q]]}": v for q, v in diff.items()}
            for side, diff in kc_doc["max_abs_diff"].items()
        },
        "travel_m": kc_doc["travel"].tolist(),
        "rack_m": kc_doc["rack"].tolist(),
        "bench_residual_m": kc_doc["bench_residual"],
        "table_grid": {
            "travel_m": grid["travel"][:2],
            "travel_points": grid["travel"][2],
            "rack_m": grid["rack"][:2],
            "rack_points": grid["rack"][2],
        },
    }


#: the stability section's keys in the summary (the report reads the section as computed)
_STABILITY_KEYS = {
    "step": "step_s",
    "linearization_times": "linearization_times_s",
    "h_max": "h_max_s",
    "h_max_method": "h_max_method_s",
    "critical_time": "critical_time_s",
    "eigenvalue": "eigenvalue_per_s",
}


def _stability_json(stab):
    return None if stab is None else renamed(stab, _STABILITY_KEYS)


def _json_clean(obj):
    """NaN/inf -> None, numpy scalars -> Python (strict JSON)."""
    if isinstance(obj, dict):
        return {str(k): _json_clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _json_clean(obj.tolist())
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return float(obj) if math.isfinite(obj) else None
    return obj


def format_table(summary: dict) -> str:
    """The short stdout table: per maneuver and channel NRMSE, peak error, max error, pass."""
    thr = summary["threshold_pct"]
    if summary.get("kind") == "measurement":  # validate_measured: the models against a measured run
        ref, al = summary["reference"], summary.get("alignment") or {}
        lines = [
            f"validation of {', '.join(summary['models'])} against the "
            f"{'SYNTHETIC ' if ref.get('synthetic') else ''}measurement {ref.get('file')}"
            + (f" (time offset {al['offset_s'] * 1e3:+.2f} ms)" if al.get("offset_s") is not None else "")
            + f" (threshold {thr:g} %, gate {summary['gate']})"
        ]
    else:
        lines = [
            f"validation of the real-time model against {summary['models']['mb']['model']} "
            f"(threshold {thr:g} %, gate {summary['gate']})"
        ]
    for name, m in summary["maneuvers"].items():
        cpu = m.get("cpu_s", {})
        sp = m.get("speedup")
        head = f"{name}: {m['status']}"
        if cpu.get("rt") is not None:
            head += f", cpu rt {cpu['rt']:.3g} s"
        if cpu.get("mb") is not None:
            head += f", {'cpu ' if cpu.get('rt') is None else ''}mb {cpu['mb']:.3g} s"
        if sp:
            head += f", speedup {sp:.0f}x"
        lines.append(head)
        for k, err in m.get("errors", {}).items():
            lines.append(f"    {k} failed: {err.splitlines()[0][:200]}")
        if m.get("advisory") and m.get("event"):
            lines.append(f"    {advisory_line(m['event'])}")
        if m.get("channels"):
            lines.append(
                f"    {'channel':<26} {'NRMSE %':>9} {'peak %':>9} {'max |err|':>12} {'offset':>11} {'unit':<6} result"
            )
        for ch, c in m.get("channels", {}).items():

            def f(v, fmt):
                return format(v, fmt) if v is not None else "n/a"

            res = "pass" if c["pass"] else "FAIL"
            if c.get("excitation") == "level":
                res += (
                    f" (not excited: range {f(c.get('ref_range'), '.3g')} < {100 * LEVEL_FRACTION:g} % of the "
                    f"level {f(c.get('level'), '.4g')}; offset {f(c.get('offset_pct'), '.3g')} % of the level, "
                    f"NRMSE without it {f(c.get('nrmse_dyn_pct'), '.2f')} %)"
                )
            elif c.get("excited") is False:
                res += " (not excited)"
            off = c.get("offset") if c.get("kind", "time-history") == "time-history" else None
            lines.append(
                f"    {ch:<26} {f(c['nrmse_pct'], '9.2f'):>9} {f(c['peak_err_pct'], '9.2f'):>9} "
                f"{f(c['max_abs_err'], '12.4g'):>12} {f(off, '11.4g'):>11} {c['unit']:<6} {res}"
            )
    n_fail = sum(1 for m in summary["maneuvers"].values() for c in m.get("channels", {}).values() if not c["pass"])
    n_run = sum(1 for m in summary["maneuvers"].values() if m["status"] != "ok")
    adv = summary.get("advisory") or []
    lines.append(
        f"result: {'PASS' if summary['passed'] else 'FAIL'} ({n_fail} channel(s) above threshold, "
        f"{n_run} maneuver(s) failed to run; exit status {summary['exit_status']})"
        + (
            f"; ADVISORY: {', '.join(adv)} ended before {'its' if len(adv) == 1 else 'their'} event (smoke test)"
            if adv
            else ""
        )
    )
    return "\n".join(lines)

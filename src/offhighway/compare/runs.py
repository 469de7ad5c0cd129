"""The runs of a comparison: vehicles x maneuvers x models, each simulated once, and its KPIs.

Inputs (:func:`compare`):

* a **vehicle** is a :class:`~offhighway.vehicle.Vehicle` (a variant:
  :meth:`Vehicle.with_changes <offhighway.vehicle.Vehicle.with_changes>`), a bundled name
  (``"hydro"``), a vehicle file, or a :class:`VariantSpec` (the command line's inline variant,
  built through ``with_changes``); a mapping ``{label: vehicle}`` names them;
* a **maneuver** is a standard name with options ``"NAME[:KEY=VALUE:...]"`` (``"moose:speed=8.5"``,
  the options of :func:`offhighway.maneuvers.standard`: SI, speed in m/s), a pair ``(name,
  {options})`` or a :class:`~offhighway.maneuvers.Maneuver`; a standard maneuver is built for each
  vehicle (its lanes follow the vehicle's width), a Maneuver object runs as built on every vehicle;
* **models**: ``"rt"`` (default, as :func:`offhighway.simulate`), ``"mb"``, ``"both"`` or a sequence.

A run that fails in the model (:class:`~offhighway.errors.SimulationError`, a solver's failure) is
recorded with its one-line message and the others go on; bad input (an unknown key, a bad option)
raises before the first run.
"""

from __future__ import annotations

import math
import re
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from ..errors import InputError, InvalidValueError
from . import kpis as _kpis

#: the models, in run order
MODELS = ("rt", "mb")
#: a run's estimated wall time per model, (fixed [s], per simulated second [s/s]), for the
#: progress bar's ETA only: a preparation of a few seconds (the road grid, the static state), then
#: the real-time model at some 100 times real time with its output, the multibody model at about
#: 1.5 s per simulated second (the rough track's 38 s in about a minute)
COST = {"rt": (3.0, 0.01), "mb": (3.0, 1.5)}


def _cost(model: str, duration: float) -> float:
    fixed, per_s = COST[model]
    return fixed + per_s * float(duration)


# ----------------------------------------------------------------------------------- vehicles


@dataclass(frozen=True)
class VariantSpec:
    """A variant as data: ``base`` (bundled name or file), ``changes`` (dotted key -> value, as
    :meth:`Vehicle.with_changes <offhighway.vehicle.Vehicle.with_changes>` takes them), ``masses``
    (``[[added_masses]]`` entries, SI), ``label`` (or None), ``text`` as written (the command
    line's ``--variant``: :func:`offhighway.cli.compare.parse_variant`)."""

    base: str
    changes: tuple[tuple[str, Any], ...]
    masses: tuple[dict, ...]
    label: str | None
    text: str

    def build(self):
        from ..vehicle import load_vehicle

        return load_vehicle(self.base).with_changes(dict(self.changes), masses=list(self.masses) or None)

    def default_label(self) -> str:
        return self.label or f"{_base_label(self.base)} variant"


def _base_label(source: str) -> str:
    from ..vehicle.loader import BUNDLED

    return source if source in BUNDLED else Path(source).stem


def _vehicle_label(vehicle) -> str:
    from ..vehicle.loader import BUNDLED
    from ..vehicle.variants import VARIANT_TAG

    src = str(getattr(vehicle, "source", "") or "")
    variant = src.endswith(VARIANT_TAG)
    stem = Path(src[: -len(VARIANT_TAG)] if variant else src).stem or str(getattr(vehicle, "name", "vehicle"))
    for name, file in BUNDLED.items():
        if stem == Path(file).stem:
            stem = name
    return stem + (" variant" if variant else "")


def resolve_vehicles(vehicles) -> list[tuple[str, Any]]:
    """``vehicles`` (module docstring) -> ``[(label, Vehicle)]``, labels made unique (``#2``)."""
    from ..vehicle import Vehicle, load_vehicle

    if isinstance(vehicles, (str, Path, Vehicle, VariantSpec)):
        vehicles = [vehicles]
    items = list(vehicles.items()) if isinstance(vehicles, Mapping) else [(None, v) for v in vehicles]
    if not items:
        raise InvalidValueError("<argument>", "vehicles", vehicles, "give at least one vehicle")
    out = []
    for label, v in items:
        if isinstance(v, VariantSpec):
            veh, default = v.build(), v.default_label()
        elif isinstance(v, Vehicle):
            veh, default = v, _vehicle_label(v)
        elif isinstance(v, (str, Path)) or v is None:
            veh = load_vehicle(v)
            default = _base_label(str(v)) if v is not None else "default"
        else:
            raise InvalidValueError(
                "<argument>", "vehicles", type(v).__name__, "a Vehicle, a bundled name, a vehicle file or a VariantSpec"
            )
        out.append((str(label) if label is not None else default, veh))
    return _unique(out)


def _unique(pairs):
    seen: dict[str, int] = {}
    out = []
    for label, x in pairs:
        n = seen.get(label, 0) + 1
        seen[label] = n
        out.append((label if n == 1 else f"{label} #{n}", x))
    return out


# ----------------------------------------------------------------------------------- maneuvers


@dataclass(frozen=True)
class ManeuverSpec:
    """A maneuver of a comparison: a standard ``name`` with ``options``, or a built ``maneuver``;
    ``own_label`` tells a repeated one apart (``moose #2``)."""

    name: str
    options: tuple[tuple[str, Any], ...] = ()
    maneuver: Any = None
    own_label: str | None = None

    @property
    def label(self) -> str:
        if self.own_label:
            return self.own_label
        if not self.options:
            return self.name
        return (
            f"{self.name} ("
            + ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in self.options)
            + ")"
        )

    def build(self, vehicle, duration: float | None = None):
        """The maneuver for ``vehicle``; ``duration`` [s] overrides its length."""
        if self.maneuver is not None:
            if duration is None:
                return self.maneuver
            import dataclasses

            return dataclasses.replace(self.maneuver, duration=float(duration))
        from ..maneuvers import standard

        opts = dict(self.options)
        if duration is not None:
            opts["duration"] = float(duration)
            if self.name == "load-step":
                opts.setdefault("t_off", 0.5 * float(duration))
        return standard(self.name, vehicle, **opts)


def _value(text: str):
    try:
        v = float(text)
    except ValueError:
        return text
    if not math.isfinite(v):
        raise InvalidValueError("<maneuver>", "option", text, "must be a finite number")
    return int(v) if re.fullmatch(r"[-+]?\d+", text.strip()) else v


def parse_maneuver(text: str) -> ManeuverSpec:
    """``"NAME[:KEY=VALUE:...]"`` -> :class:`ManeuverSpec` (values: numbers, else text); the
    name must be a standard time-history maneuver."""
    from ..maneuvers.standard import is_static_test, time_history_names

    name, *rest = [p.strip() for p in str(text).split(":")]
    name = name.lower()
    if is_static_test(name):
        raise InvalidValueError(
            "<maneuver>",
            "name",
            name,
            "a static test, not a time history: use offhighway stability-angle (oh.tilt.tilt_table) for the tilt table",
        )
    if name not in time_history_names():
        import difflib

        close = difflib.get_close_matches(name, time_history_names(), n=1)
        raise InvalidValueError(
            "<maneuver>",
            "name",
            name,
            (f"did you mean {close[0]!r}? " if close else "") + f"one of {', '.join(time_history_names())}",
        )
    opts = []
    for part in rest:
        key, sep, value = part.partition("=")
        if not sep or not key.strip() or not value.strip():
            raise InvalidValueError(
                "<maneuver>", "option", part, f"expected KEY=VALUE in {text!r}, e.g. moose:speed=8.5"
            )
        key, value = key.strip(), _value(value.strip())
        if key == "duration":  # the command line's bound on a simulated time
            from ..checks import finite_number

            value = finite_number("<maneuver>", "duration", value, 0.0, None, unit="s", low_open=True)
        opts.append((key, value))
    return ManeuverSpec(name, tuple(opts))


def resolve_maneuvers(maneuvers) -> list[ManeuverSpec]:
    """``maneuvers`` (module docstring) -> specs, labels unique."""
    from ..maneuvers import Maneuver

    if isinstance(maneuvers, (str, Maneuver, ManeuverSpec)):
        maneuvers = [maneuvers]
    out = []
    for m in maneuvers:
        if isinstance(m, ManeuverSpec):
            out.append(m)
        elif isinstance(m, str):
            out.append(parse_maneuver(m))
        elif isinstance(m, Maneuver):
            out.append(ManeuverSpec(m.name, (), m))
        elif isinstance(m, (tuple, list)) and len(m) == 2 and isinstance(m[0], str) and isinstance(m[1], Mapping):
            spec = parse_maneuver(m[0])
            out.append(ManeuverSpec(spec.name, spec.options + tuple(m[1].items())))
        else:
            raise InvalidValueError(
                "<argument>",
                "maneuvers",
                m,
                "a standard name ('moose:speed=8.5'), a (name, {options}) pair or a Maneuver",
            )
    if not out:
        raise InvalidValueError("<argument>", "maneuvers", maneuvers, "give at least one maneuver")
    import dataclasses

    return [
        s if lab == s.label else dataclasses.replace(s, own_label=lab)
        for s, lab in zip(out, (lab for lab, _ in _unique([(s.label, s) for s in out])))
    ]


def resolve_models(models) -> tuple[str, ...]:
    """``"rt"``, ``"mb"``, ``"both"`` or a sequence of them -> the models in run order."""
    if models is None:
        models = ("rt",)
    if isinstance(models, str):
        models = MODELS if models == "both" else (models,)
    models = tuple(models)
    for m in models:
        if m not in MODELS:
            raise InvalidValueError("<argument>", "models", m, f"each one of {', '.join(MODELS)} (or 'both')")
    if not models:
        raise InvalidValueError("<argument>", "models", models, "give at least one model")
    return tuple(m for m in MODELS if m in models)


# ----------------------------------------------------------------------------------- runs


@dataclass
class Run:
    """One simulation of a comparison: its labels, the result (None when it failed), the KPIs
    (name -> value in the KPI's unit, None where not applicable: ``na`` says why), CPU and wall
    time [s]."""

    vehicle: str
    maneuver: str
    model: str
    maneuver_name: str
    result: Any = None
    error: str | None = None
    kpis: dict[str, float | None] = field(default_factory=dict)
    na: dict[str, str] = field(default_factory=dict)
    t_start: float = 0.0
    cpu_s: float | None = None
    wall_s: float | None = None
    description: str = ""

    @property
    def ok(self) -> bool:
        return self.error is None

    @property
    def label(self) -> str:
        return f"{self.vehicle} | {self.maneuver} | {self.model}"


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return f"{type(exc).__name__}: {text}"


def _progress_bar(total: float, n_runs: int, enabled):
    if not enabled:
        return None
    import sys

    from tqdm.auto import tqdm

    return tqdm(
        total=total,
        desc="compare",
        file=sys.stderr,
        dynamic_ncols=True,
        mininterval=0.5,
        bar_format="{desc}: {percentage:3.0f}%|{bar}| [{elapsed}<{remaining}{postfix}]",
        postfix=f"0/{n_runs} runs",
    )


def run_all(
    vehicles,
    maneuvers,
    models,
    kpi_names=None,
    *,
    t_start=None,
    duration=None,
    rt_options=None,
    mb_options=None,
    progress: bool | Callable[[str], None] = True,
):
    """Simulate every vehicle x maneuver x model (in that nesting) and evaluate its KPIs.

    Returns ``(runs, kpis, maneuvers, vehicles, models)``: the :class:`Run` list, the KPIs per
    maneuver label, the built maneuver of the first vehicle per label, ``[(label, Vehicle)]`` and
    the models in run order.  Every maneuver is built for every vehicle
    before the first run, so bad input fails first."""
    from ..simulate import simulate

    vehs = resolve_vehicles(vehicles)
    specs = resolve_maneuvers(maneuvers)
    models = resolve_models(models)
    if duration is not None and not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise InvalidValueError("<argument>", "duration", duration, "must be a time > 0 s")
    if t_start is not None and not (isinstance(t_start, (int, float)) and math.isfinite(t_start) and t_start >= 0):
        raise InvalidValueError("<argument>", "t_start", t_start, "must be a time >= 0 s")
    options = {"rt": dict(rt_options or {}), "mb": dict(mb_options or {})}
    kpi_sets = {s.label: _kpis.kpis_for(s.name, kpi_names) for s in specs}
    plan = []
    for vlabel, veh in vehs:
        for spec in specs:
            man = spec.build(veh, duration)
            for model in models:
                plan.append((vlabel, veh, spec, man, model))
    built = {}
    for vlabel, veh, spec, man, model in plan:
        built.setdefault(spec.label, man)
    total = sum(_cost(p[4], p[3].duration) for p in plan)
    bar = _progress_bar(total, len(plan), progress is True)
    runs = []
    try:
        for i, (vlabel, veh, spec, man, model) in enumerate(plan):
            run = Run(vlabel, spec.label, model, spec.name, description=getattr(man, "description", ""))
            if bar is not None:
                bar.set_postfix_str(f"{i}/{len(plan)} runs; {model} {vlabel} {spec.label}")
            elif callable(progress):
                progress(f"run {i + 1}/{len(plan)}: {model} {vlabel} {spec.label}")
            c0, w0 = time.process_time(), time.perf_counter()
            try:
                res = simulate(veh, man, model=model, **options[model])
            except InputError:
                raise
            except Exception as exc:  # noqa: BLE001 (a model's failure at run time: recorded, the rest go on)
                run.error = _one_line(exc)
                res = None
            run.wall_s = time.perf_counter() - w0
            cpu = None if res is None else res.meta.get("cpu_s")
            run.cpu_s = float(cpu) if isinstance(cpu, (int, float)) and cpu > 0 else time.process_time() - c0
            if res is not None:
                run.result = res
                run.t_start = _kpis.window_start(spec.name, float(res.t[-1]) if len(res.t) else 0.0, t_start)
                try:
                    for k in kpi_sets[spec.label]:
                        value, why = _kpis.evaluate(k, res, run.t_start)
                        run.kpis[k.name] = value
                        if why:
                            run.na[k.name] = why
                except InputError:
                    raise
                except Exception as exc:  # noqa: BLE001 (a non-finite channel: the model failed)
                    run.error = _one_line(exc)
            runs.append(run)
            if bar is not None:
                bar.update(_cost(model, man.duration))
        if bar is not None:
            bar.set_postfix_str(f"{len(plan)}/{len(plan)} runs")
    finally:
        if bar is not None:
            bar.close()
    return runs, kpi_sets, built, vehs, models

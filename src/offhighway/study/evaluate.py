"""Evaluate designs: every (load case, scenario) run of a design on the real-time model, its
metrics, and the objectives and constraints aggregated from them.

This is what a worker runs.  A worker keeps, per study, the base vehicle, the load cases'
vehicles and the scenarios' maneuvers (built once per process), and the vehicles of the design it
is evaluating (one per load case: a hardpoint design's linkage check and its runs share them); the
real-time model's own caches (K&C tables keyed on the geometry, the sampled road grid per
maneuver, the tyre contact layers per load) make a design that changes no hardpoint pay only for
its own vehicle, static state and integration.

A run that reaches a physical limit of the tractor (:func:`physical_limit`: it overturns, it
runs off the road's course, it cannot stand on a slope) ranks its design as **infeasible, with
its values**: the metrics are those of the run up to the limit, and the constraint
:data:`COMPLETES` (always set, feasible at 0) is the share of the run's duration it did not get
through.  A run that cannot go on for a reason of the model (a divergence of a tyre state, a travel
off the K&C tables, an invalid design value) fails the whole design, with the reason; nothing
raises out of :func:`evaluate_designs`.  A tilt-table scenario (maneuver ``"tilt-table"``) is the
static stability test of :mod:`offhighway.tilt`, scored by the ``stability.*`` metrics.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

from ..errors import OffhighwayError
from .design import design_changes
from .spec import Criterion, StudySpec, metric_label, spec_from_dict


#: the constraint every design carries: the largest share [-] of a run's duration it did not get
#: through because the tractor reached a physical limit (0: every run to its end; feasible <= 0)
COMPLETES = "runs to the end"
#: the constraint every design of a study that moves the linkage carries: 1 when its linkage cannot
#: assemble over the travel and steering range, binds (a dead centre, or a damper that does not
#: shorten in bump) or a run leaves its K&C tables' travel range; 0 otherwise
LINKAGE = "linkage assembles"
#: vehicle-file keys the K&C tables depend on (a study varying one checks each design's linkage)
KINEMATIC_KEYS = (
    "front_suspension.hardpoints",
    "front_suspension.end_stops",
    "front_suspension.damper_mount",
    "front_suspension.type",
    "steering.",
)


def moves_linkage(spec: StudySpec) -> bool:
    """Whether the study's variables change what the K&C tables depend on."""
    return any(v.key.startswith(KINEMATIC_KEYS) for v in spec.variables)


def linkage_kinematics(vehicle) -> tuple[str | None, dict]:
    """``(fault, numbers)``: :func:`linkage_fault`'s reason (None when usable) and, for a usable
    linkage, its kinematics numbers (:func:`offhighway.study.kinematics_panel.kinematics_metrics`)."""
    fault = linkage_fault(vehicle)
    if fault is not None:
        return fault, {}
    from ..realtime.params import default_kc
    from .kinematics_panel import kinematics_metrics

    return None, kinematics_metrics(default_kc(vehicle))


def linkage_fault(vehicle) -> str | None:
    """Why ``vehicle``'s front linkage is unusable over its travel (between the end stops, plus the
    K&C margin) and steering stroke, or None: it cannot assemble or locks at a dead centre (the
    bench's :class:`~offhighway.kinematics.KinematicsError`), or the damper does not shorten in bump
    somewhere (motion ratio <= 0 at zero rack).  The tables solved here are the ones the runs use
    (kept by :func:`~offhighway.realtime.params.default_kc`)."""
    from ..kinematics import KinematicsError
    from ..realtime.params import default_kc

    try:
        kc = default_kc(vehicle)
    except KinematicsError as exc:
        return str(exc)
    for side in ("left", "right"):
        rate = kc.get(side, "damper_rate")[:, int(np.argmin(np.abs(kc.rack)))]
        bad = np.flatnonzero(~(rate < 0.0))
        if bad.size:
            return (
                f"{side} damper does not shorten in bump: motion ratio {-rate[bad[0]]:.3g} <= 0 at travel = "
                f"{kc.travel[bad[0]]:+.4f} m (it binds)"
            )
    return None


def infeasible_linkage(spec: StudySpec, reason: str, **kw) -> "Outcome":
    """A design whose linkage is unusable: complete and infeasible (:data:`LINKAGE` = 1), its
    objectives the worst values (+inf when minimised, -inf when maximised) and the other constraints
    unknown (+inf); ``reason`` in ``limits``."""
    values = [math.inf if o.direction == "minimize" else -math.inf for o in spec.objectives]
    cons = {c.name: math.inf for c in spec.constraints}
    cons[COMPLETES] = 1.0
    cons[LINKAGE] = 1.0
    return Outcome(ok=True, values=values, constraints=cons, reason=reason, limits=[f"linkage: {reason}"], **kw)


def physical_limit(exc) -> str | None:
    """What physical limit of the tractor ``exc`` (an error that ended a run) reports, or None
    when it is a limit of the model or of the input: the body overturned (roll or pitch beyond the
    stepper's bound of 1.2 rad, about 69 deg), a wheel left the road's course, or the tractor has
    no static stance on the slope it starts on."""
    from ..errors import OffRoadError, SlidingError, TippingError
    from ..realtime.run import StepDivergedError

    if isinstance(exc, (TippingError, SlidingError)):
        return f"no stance: {exc}"
    if isinstance(exc, StepDivergedError) and exc.state in ("chassis roll", "chassis pitch") and not exc.oscillating:
        return f"overturned: {exc.state} beyond 69 deg at t = {exc.time:.2f} s"
    if isinstance(exc, OffRoadError):
        return f"ran off the course: {exc}"
    return None


@dataclass
class Outcome:
    """What one design scored.  ``metrics``: ``"load case/scenario/metric"`` -> value;
    ``values``: the objectives in the study's order; ``constraints``: name -> value, feasible
    when <= 0 (``lower - x`` or ``x - upper``, the larger; and :data:`COMPLETES`); ``reason``: why it
    failed; ``limits``: the physical limits its runs reached (``"load case/scenario: what"``);
    ``caches``: the preparation caches' hits and misses while it ran."""

    ok: bool
    metrics: dict[str, float] = field(default_factory=dict)
    values: list[float] = field(default_factory=list)
    constraints: dict[str, float] = field(default_factory=dict)
    reason: str = ""
    cpu_s: float = 0.0
    runs: int = 0
    limits: list[str] = field(default_factory=list)
    #: the preparation caches' lookups while this design ran: cache -> [hits, misses]
    caches: dict[str, list[int]] = field(default_factory=dict)


def load_case_masses(lc) -> list:
    """The load case's masses as the vehicle's ``[[added_masses]]`` entries take them, each named
    ``"<load case>: <mass>"`` (apart from the masses the vehicle file carries itself)."""
    return [
        {"name": f"{lc.name}: {m.name}", "mass": m.mass, "position": list(m.position), "inertia": list(m.inertia)}
        for m in lc.masses
    ]


def changes_key(changes: Mapping[str, Any]) -> str | None:
    """An exact key of a design's vehicle changes (dotted key -> value): JSON with the keys sorted,
    floats as their shortest round-trip text (so two keys are equal only when every value is equal
    bit for bit, ``-0.0`` and ``0.0`` apart, and ``1``, ``1.0`` and ``True`` apart), NumPy arrays
    and scalars as their Python values; None when a value has no such text."""
    import json

    def plain(value: Any) -> Any:
        if isinstance(value, np.ndarray):
            return value.tolist()
        if isinstance(value, np.generic):
            return value.item()
        raise TypeError(type(value).__name__)

    try:
        return json.dumps(changes, sort_keys=True, default=plain)
    except (TypeError, ValueError):
        return None


class StudyContext:
    """Per process: the spec, the base vehicle and the scenarios' maneuvers of one study."""

    def __init__(self, spec: StudySpec):
        from ..realtime.prep_cache import reserve_for
        from ..vehicle import load_vehicle

        self.spec = spec
        self.base = load_vehicle(spec.resolved_vehicle())
        self._maneuvers: dict[tuple[str, str], Any] = {}
        self._lc_vehicles: dict[str, Any] = {}
        # the design evaluated last: its changes' key and its vehicles by load case name
        self._design: tuple[str | None, dict[str, Any]] = (None, {})
        # the runs every design makes: the road and layer caches hold them all (a design then
        # pays only for what its own changes touch)
        self.cache_sizes = reserve_for(len(spec.runs()))

    def load_case_vehicle(self, lc):
        """The base vehicle with the load case's masses (what its maneuvers are built for)."""
        if lc.name not in self._lc_vehicles:
            masses = load_case_masses(lc)
            self._lc_vehicles[lc.name] = self.base.with_masses(masses) if masses else self.base
        return self._lc_vehicles[lc.name]

    def maneuver(self, lc, sc):
        """The scenario's standard maneuver for the load case's vehicle (built once)."""
        key = (lc.name, sc.name)
        if key not in self._maneuvers:
            from ..maneuvers import standard

            self._maneuvers[key] = standard(sc.maneuver, self.load_case_vehicle(lc), **sc.options)
        return self._maneuvers[key]

    def vehicle(self, changes: Mapping[str, Any], lc):
        """The design's vehicle with the load case's masses on it (one derivation:
        :meth:`Vehicle.with_changes <offhighway.vehicle.model.Vehicle.with_changes>`), kept for the
        design being evaluated: its linkage check and its runs on the load case share one vehicle
        (a derivation validates the whole file again and, for a moved linkage, checks that it
        assembles and holds the strut's load).  Kept by the changes' values (:func:`changes_key`)
        and the load case's name; a new design's changes drop the previous design's vehicles."""
        if not changes:
            return self.load_case_vehicle(lc)
        key = changes_key(changes)
        if key is None:  # a value with no exact key: derived every time
            return self.base.with_changes(changes, masses=load_case_masses(lc) or None)
        # one (key, vehicles) pair read and replaced whole: threads evaluating two designs at once
        # each keep to their own design's vehicles
        design = self._design
        if design[0] != key:
            design = self._design = (key, {})
        veh = design[1].get(lc.name)
        if veh is None:
            veh = design[1][lc.name] = self.base.with_changes(changes, masses=load_case_masses(lc) or None)
        return veh

    def run(self, changes: Mapping[str, Any], lc, sc):
        """The real-time result of one (design, load case, scenario): a time history (a run that
        ends early has ``error`` and ``meta["ended_early"]``: :meth:`RealtimeRun.run` with
        ``until_failure``), or for a tilt-table scenario the tilt table's result."""
        from ..maneuvers.tilt_table import TiltTable
        from ..realtime.run import DEFAULT_METHOD, DEFAULT_STEP, RealtimeRun

        veh = self.vehicle(changes, lc)
        man = self.maneuver(lc, sc)
        if isinstance(man, TiltTable):
            from ..tilt import tilt_table

            return tilt_table(veh, man, models=("rt",))
        options = dict(method=self.spec.method or DEFAULT_METHOD, step=self.spec.step or DEFAULT_STEP)
        return RealtimeRun(veh, man, **options).run(until_failure=True)


_CONTEXTS: dict[str, StudyContext] = {}


def context(spec: StudySpec) -> StudyContext:
    """This process's context of ``spec`` (built on first use; its inputs hashed once per study
    and process: :meth:`StudySpec.fingerprint` is kept by the spec)."""
    key = spec.fingerprint() + spec.source
    if key not in _CONTEXTS:
        while len(_CONTEXTS) >= 4:
            _CONTEXTS.pop(next(iter(_CONTEXTS)))
        _CONTEXTS[key] = StudyContext(spec)
    return _CONTEXTS[key]


def aggregate(criterion: Criterion, values: Sequence[float], weights: Sequence[float]) -> float:
    """Combine a criterion's per-run values (``max``, ``min``, ``mean`` or ``weighted``: the
    load-case weight x scenario weight weighted mean)."""
    v = np.asarray(values, dtype=float)
    if criterion.aggregate == "max":
        return float(v.max())
    if criterion.aggregate == "min":
        return float(v.min())
    if criterion.aggregate == "mean":
        return float(v.mean())
    w = np.asarray(weights, dtype=float)
    return float((w * v).sum() / w.sum())


def constraint_value(criterion: Criterion, x: float) -> float:
    """Optuna's constraint convention (feasible when <= 0): the larger of ``lower - x`` and
    ``x - upper`` over the bounds given."""
    parts = []
    if criterion.lower is not None:
        parts.append(criterion.lower - x)
    if criterion.upper is not None:
        parts.append(x - criterion.upper)
    return float(max(parts))


def score(spec: StudySpec, metrics: Mapping[str, float]) -> tuple[list[float], dict[str, float]]:
    """Objectives (in order) and constraint values from a design's per-run metrics."""

    def agg(crit):
        pairs = spec.pairs(crit)
        vals = [metrics[f"{lc.name}/{sc.name}/{metric_label(crit.metric)}"] for lc, sc in pairs]
        return aggregate(crit, vals, [lc.weight * sc.weight for lc, sc in pairs])

    values = [agg(o) for o in spec.objectives]
    cons = {c.name: constraint_value(c, agg(c)) for c in spec.constraints}
    return values, cons


def evaluate_design(ctx: StudyContext, params: Mapping[str, Any]) -> Outcome:
    """Run one design on every (load case, scenario) its criteria need and score it (with the
    preparation caches' hits and misses meanwhile)."""
    from ..realtime.prep_cache import counters

    before = counters()
    out = _evaluate_design(ctx, params)
    out.caches = {
        name: [hits - before[name][0], misses - before[name][1]]
        for name, (hits, misses) in counters().items()
        if name in before
    }
    return out


def _evaluate_design(ctx: StudyContext, params: Mapping[str, Any]) -> Outcome:
    from ..errors import GeometryError, KinematicRangeError
    from ..kinematics import KinematicsError

    spec = ctx.spec
    c0 = time.process_time()
    metrics: dict[str, float] = {}
    runs = 0
    limits: list[str] = []
    not_driven = 0.0
    linkage = moves_linkage(spec)
    try:
        changes = design_changes(ctx.base, spec.variables, params, source=spec.source)
        if linkage:
            try:
                fault, numbers = linkage_kinematics(ctx.vehicle(changes, spec.load_cases[0]))
            except GeometryError as exc:  # the hardpoints break the type's rules or lock at design
                fault = str(exc)
            if fault is not None:
                return infeasible_linkage(spec, fault, cpu_s=time.process_time() - c0)
            metrics.update(numbers)
        for (lc_name, sc_name), needed in spec.runs().items():
            lc = next(lc for lc in spec.load_cases if lc.name == lc_name)
            sc = next(sc for sc in spec.scenarios if sc.name == sc_name)
            try:
                res = ctx.run(changes, lc, sc)
            except OffhighwayError as exc:
                if linkage and isinstance(exc, (KinematicRangeError, KinematicsError)):
                    return infeasible_linkage(
                        spec, f"{lc_name}/{sc_name}: {exc}", cpu_s=time.process_time() - c0, runs=runs, metrics=metrics
                    )
                raise _RunFailed(f"{lc_name}/{sc_name}: {type(exc).__name__}: {exc}") from None
            error = getattr(res, "error", None)
            if linkage and isinstance(error, KinematicRangeError):
                return infeasible_linkage(
                    spec,
                    f"{lc_name}/{sc_name}: the travel leaves the K&C tables: {error}",
                    cpu_s=time.process_time() - c0,
                    runs=runs + 1,
                    metrics=metrics,
                )
            if error is not None:
                limit = physical_limit(error)
                if limit is None:
                    raise _RunFailed(f"{lc_name}/{sc_name}: {type(error).__name__}: {error}")
                ended = res.meta["ended_early"]
                limits.append(f"{lc_name}/{sc_name}: {limit}")
                not_driven = max(not_driven, 1.0 - ended["time"] / ended["duration"])
            runs += 1
            for m in needed:
                try:
                    v = float(m.value(res))
                except OffhighwayError as exc:
                    raise _RunFailed(f"{lc_name}/{sc_name}: metric {m.name}: {exc}") from None
                metrics[f"{lc_name}/{sc_name}/{metric_label(m)}"] = v
            del res  # its packed model (tens of MB) goes back to the pool before the next run
        values, cons = score(spec, metrics)
        cons[COMPLETES] = float(not_driven)
        if linkage:
            cons[LINKAGE] = 0.0
        bad = [v for v in list(values) + list(cons.values()) if not math.isfinite(v)]
        if bad:
            raise _RunFailed(f"a non-finite objective or constraint value {bad[0]}")
        return Outcome(
            ok=True,
            metrics=metrics,
            values=values,
            constraints=cons,
            cpu_s=time.process_time() - c0,
            runs=runs,
            limits=limits,
        )
    except _RunFailed as exc:
        return Outcome(
            ok=False, metrics=metrics, reason=str(exc), cpu_s=time.process_time() - c0, runs=runs, limits=limits
        )
    except OffhighwayError as exc:
        return Outcome(
            ok=False,
            metrics=metrics,
            reason=f"design: {type(exc).__name__}: {exc}",
            cpu_s=time.process_time() - c0,
            runs=runs,
        )
    except Exception as exc:  # a defect, not the design's fault: this design fails, the batch goes on
        return Outcome(
            ok=False,
            metrics=metrics,
            reason=f"internal error: {type(exc).__name__}: {exc}",
            cpu_s=time.process_time() - c0,
            runs=runs,
        )


class _RunFailed(Exception):
    pass


def evaluate_designs(spec_raw: dict, source: str, designs: Sequence[Mapping[str, Any]]) -> list[Outcome]:
    """Worker entry point: score each design of ``designs`` (variable name -> value) of the
    study given by its file data ``spec_raw`` (re-validated here once per process)."""
    spec = _spec_cache(spec_raw, source)
    ctx = context(spec)
    return [evaluate_design(ctx, d) for d in designs]


_SPECS: dict[str, StudySpec] = {}


def _spec_cache(raw: dict, source: str) -> StudySpec:
    import json

    key = source + json.dumps(raw, sort_keys=True, default=str)
    if key not in _SPECS:
        _SPECS.clear()
        _SPECS[key] = spec_from_dict(raw, source=source)
    return _SPECS[key]


def warm_up() -> float:
    """Load the compiled real-time model into this process (numba's on-disk cache) with one
    short run; returns the seconds it took."""
    import offhighway as oh

    t0 = time.perf_counter()
    from ..maneuvers import standard

    veh = oh.load_vehicle()
    oh.simulate(veh, standard("bump", veh, duration=0.05))
    return time.perf_counter() - t0

"""Whether a validation run is about its maneuver: the time a run must reach (the end of the
maneuver's event, or both axles on a stationary track), the quick mode's durations, and the
advisory line of a run that ends before its event."""

from __future__ import annotations

#: ``quick=True``: each maneuver runs until its event is over (:attr:`Maneuver.event`, from its
#: geometry and target speed: the rear axle off the bump, out of the last lane-change transition)
#: and :data:`QUICK_SETTLE_S` more; on a stationary track (:data:`STATIONARY`) until both axles have
#: been on it for :data:`QUICK_ON_TRACK_S`; never longer than the full maneuver.  These keep their
#: own quick durations [s]: the comfort bench's sweep keeps its band over this time, the load step
#: takes its ballast off at half the duration (both its changes and recoveries inside it).
QUICK_DURATIONS = {"comfort-bench": 8.0, "load-step": 40.0}
#: after the event [s]: the body modes (1-2 Hz bounce, pitch and roll) ring down over 2-3 periods
QUICK_SETTLE_S = 1.5
#: both axles on a stationary random track [s] in the quick mode (20 body-mode periods at least)
QUICK_ON_TRACK_S = 4.0
#: maneuvers whose event is a stationary random excitation: any stretch of it with both axles on
#: it is a sample of the whole (the others' events must be run to their end)
STATIONARY = ("iso5008-smooth", "iso5008-rough")
#: a quick duration [s] for a maneuver without an event (open-loop steering)
QUICK_DEFAULT = 5.0


def _wheelbase_time(maneuver, vehicle) -> float:
    """The time [s] the rear axle runs behind the front one at the maneuver's target speed."""
    sp = maneuver.speed(0.0) if callable(maneuver.speed) else maneuver.speed
    return float(vehicle.geometry["w"]) / float(sp) if sp and sp > 0 else 0.0


def event_needed(maneuver, vehicle) -> float | None:
    """The time [s] a run of ``maneuver`` must reach for its comparison to be about the maneuver:
    the end of its event (:attr:`Maneuver.event`) or, on a stationary track (:data:`STATIONARY`),
    both axles on the track.  None for a maneuver without an event."""
    ev = getattr(maneuver, "event", None)
    if ev is None:
        return None
    if maneuver.name in STATIONARY:
        return float(ev[0]) + _wheelbase_time(maneuver, vehicle)
    return float(ev[1])


def quick_duration(name: str, vehicle) -> float:
    """The simulated time [s] of ``quick=True`` for the standard maneuver ``name`` (see
    :data:`QUICK_DURATIONS`): its event's end plus :data:`QUICK_SETTLE_S`, or on a stationary track
    both axles on it for :data:`QUICK_ON_TRACK_S`, at most the full maneuver's duration."""
    from ..maneuvers import standard

    if name in QUICK_DURATIONS:
        return QUICK_DURATIONS[name]
    full = standard(name, vehicle)
    need = event_needed(full, vehicle)
    if need is None:
        return min(QUICK_DEFAULT, float(full.duration))
    extra = QUICK_ON_TRACK_S if name in STATIONARY else QUICK_SETTLE_S
    return min(float(full.duration), need + extra)


def event_coverage(maneuver, vehicle) -> dict | None:
    """``{"event": [t0, t1], "needed_s", "duration_s", "reached"}`` of a built maneuver: whether its
    run reaches the time :func:`event_needed` gives.  A run that does not is a smoke test, its
    verdict advisory.  None without an event."""
    need = event_needed(maneuver, vehicle)
    if need is None:
        return None
    return {
        "event": [float(t) for t in maneuver.event],
        "needed_s": need,
        "duration_s": float(maneuver.duration),
        "reached": bool(maneuver.duration >= need - 1e-9),
    }


def advisory_line(coverage: dict) -> str:
    """One line: the run ends before its event, so its verdict is advisory.  ``coverage``: a
    maneuver's :func:`event_coverage`, or its summary's ``event`` (the window as ``event_s``)."""
    t0, t1 = coverage["event_s"] if "event_s" in coverage else coverage["event"]
    return (
        f"ADVISORY: the run ends at {coverage['duration_s']:.3g} s, before its event "
        f"({t0:.3g}-{t1:.3g} s; needed to {coverage['needed_s']:.3g} s): a smoke test, its verdict is advisory"
    )

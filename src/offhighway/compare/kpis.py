"""The KPIs of a comparison: named scalars of one run, each computed from the study's metric
library (:mod:`offhighway.study.metrics`), never re-implemented here.

A KPI is one library metric in the unit an engineer reads it in (an angle in deg, everything else
SI as the library gives it), or the ratio of two library metrics (the roll gradient).  Which KPIs a
maneuver gets is :data:`KPI_SETS` (by the standard maneuver's name; another maneuver gets
:data:`GENERIC`), chosen for what the maneuver excites:

* ride tracks (``iso5008-*``): ISO 2631-1 seat values, the dynamic tyre-load coefficients, the
  wheel-load minima, the travel used, time on the end stops, time airborne, peak strut pressure
  -- no roll gradient (no lateral acceleration to speak of);
* the bump: the peaks of a single event (VDV, roll, travel, wheel load, LTR, strut pressure);
* lane changes and open-loop steering: roll peak, rate and gradient, the axles' peak LTR, the
  wheel-load minima, the yaw-rate gain, time airborne, peak strut pressure;
* the comfort bench: seat values, tyre-load coefficient, travel, strut pressure;
* the load step: travel (the levelling), the rear wheel load, strut pressure;
* slope maneuvers: LTR and wheel-load minima, time airborne, peak roll (the slope's included, so
  no gradient), strut pressure.

A KPI that needs a channel the run lacks (``strut.peak_pressure`` on a vehicle without struts) is
not applicable to that run: its value is None and :func:`evaluate` says why.

The window: every KPI of a ride track ignores the samples before ``t_start`` =
min(:data:`RIDE_RUN_IN_S`, duration / 4) -- the run-in the bundled study uses
(``examples/front_axle_comfort.toml``: ``t_start = 2.0``), so a ride KPI of a full-length run
equals that study's objective; every other KPI is over the whole run (it starts in static
equilibrium).  ``t_start=`` of :func:`offhighway.compare.compare` sets one window for all.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from ..errors import InvalidValueError

#: the run-in [s] ride-track KPIs ignore (a full-length run; shorter runs: a quarter of them)
RIDE_RUN_IN_S = 2.0
#: the maneuvers whose KPIs take the ride run-in
RIDE_MANEUVERS = ("iso5008-smooth", "iso5008-rough")

#: peak |lateral acceleration| [m/s^2] below which a run has no roll gradient (the ratio of two
#: near-zero peaks is noise: a lane change cut short before its first steer, a straight run)
ROLL_GRADIENT_MIN_AY = 0.5

_DEG = 180.0 / math.pi


@dataclass(frozen=True)
class Kpi:
    """One KPI: ``name``; ``unit`` of its value; ``doc`` its definition; ``metrics`` the library
    metrics it is computed from (one: value = metric x ``scale``; two: value = first / second x
    ``scale``, where the second is at least ``min_denominator``)."""

    name: str
    unit: str
    doc: str
    metrics: tuple[str, ...]
    scale: float = 1.0
    #: a ratio KPI is not applicable where the second metric is below this
    min_denominator: float = 0.0

    @property
    def key(self) -> str:
        """The JSON key: the name with its unit as a suffix (``roll.peak_deg``; none for ``-``)."""
        return unit_key(self.name, self.unit)

    @property
    def column(self) -> str:
        """The CSV column: ``name [unit]``."""
        return f"{self.name} [{self.unit}]"


def _from_library(name: str, unit: str | None = None, scale: float = 1.0, doc: str | None = None) -> Kpi:
    from ..study.metrics import METRICS

    lib_unit, lib_doc = METRICS[name]
    return Kpi(name, unit or lib_unit, doc or lib_doc, (name,), scale)


def _deg(name: str, unit: str) -> Kpi:
    from ..study.metrics import METRICS

    return Kpi(name, unit, METRICS[name][1] + ", in deg", (name,), _DEG)


def _library_kpis() -> dict[str, Kpi]:
    out = {
        n: _from_library(n)
        for n in (
            "seat.a_w_x",
            "seat.a_w_y",
            "seat.a_w_z",
            "seat.a_v",
            "seat.vdv_z",
            "seat.vdv_total",
            "tyre_load.dlc_front",
            "tyre_load.dlc_rear",
            "tyre_load.min_ratio_front",
            "tyre_load.min_ratio_rear",
            "tyre_load.min_front",
            "tyre_load.min_rear",
            "ltr.peak_front",
            "ltr.peak_rear",
            "ltr.peak",
            "airborne.time",
            "yaw_rate.gain",
            "travel.max_bump",
            "travel.max_rebound",
            "travel.range",
            "end_stop.contact_time",
            "strut.peak_pressure",
        )
    }
    out["roll.peak"] = _deg("roll.peak", "deg")
    out["roll.peak_rate"] = _deg("roll.peak_rate", "deg/s")
    out["roll.gradient"] = Kpi(
        "roll.gradient",
        "deg/(m/s^2)",
        "roll.peak / channel:chassis.ay:max_abs: peak roll over peak lateral acceleration (chassis axes), in "
        f"deg per m/s^2; in a transient maneuver the ratio of the two peaks, not a steady-state slope; n/a "
        f"below a peak lateral acceleration of {ROLL_GRADIENT_MIN_AY:g} m/s^2",
        ("roll.peak", "channel:chassis.ay:max_abs"),
        _DEG,
        ROLL_GRADIENT_MIN_AY,
    )
    return out


#: every KPI by name
KPIS: dict[str, Kpi] = _library_kpis()

_RIDE = (
    "seat.a_w_z",
    "seat.a_v",
    "seat.vdv_z",
    "tyre_load.dlc_front",
    "tyre_load.dlc_rear",
    "tyre_load.min_ratio_front",
    "tyre_load.min_ratio_rear",
    "travel.max_bump",
    "travel.max_rebound",
    "travel.range",
    "end_stop.contact_time",
    "airborne.time",
    "strut.peak_pressure",
)
_HANDLING = (
    "roll.peak",
    "roll.gradient",
    "roll.peak_rate",
    "ltr.peak_front",
    "ltr.peak_rear",
    "tyre_load.min_ratio_front",
    "tyre_load.min_ratio_rear",
    "yaw_rate.gain",
    "airborne.time",
    "strut.peak_pressure",
)
_BUMP = (
    "seat.vdv_z",
    "roll.peak",
    "travel.max_bump",
    "travel.max_rebound",
    "end_stop.contact_time",
    "tyre_load.min_ratio_front",
    "tyre_load.min_ratio_rear",
    "ltr.peak",
    "airborne.time",
    "strut.peak_pressure",
)
_SLOPE = (
    "ltr.peak_front",
    "ltr.peak_rear",
    "tyre_load.min_ratio_front",
    "tyre_load.min_ratio_rear",
    "airborne.time",
    "roll.peak",
    "travel.range",
    "strut.peak_pressure",
)

#: the KPIs of each standard maneuver (the reasons: module docstring)
KPI_SETS: dict[str, tuple[str, ...]] = {
    "iso5008-smooth": _RIDE,
    "iso5008-rough": _RIDE,
    "bump": _BUMP,
    "moose": _HANDLING,
    "dlc": _HANDLING,
    "step-steer": _HANDLING,
    "ramp-steer": _HANDLING,
    "sine-steer": _HANDLING,
    "comfort-bench": (
        "seat.a_w_z",
        "seat.a_v",
        "tyre_load.dlc_front",
        "tyre_load.min_ratio_front",
        "travel.range",
        "strut.peak_pressure",
    ),
    "load-step": (
        "travel.max_bump",
        "travel.max_rebound",
        "travel.range",
        "tyre_load.min_ratio_rear",
        "strut.peak_pressure",
    ),
    "slope-turn": _SLOPE,
    "slope-bump": _SLOPE,
}
#: the KPIs of a maneuver that is not a standard one
GENERIC = (
    "roll.peak",
    "ltr.peak",
    "tyre_load.min_ratio_front",
    "tyre_load.min_ratio_rear",
    "travel.range",
    "airborne.time",
    "strut.peak_pressure",
)

#: unit -> JSON key suffix (the units the KPIs and the library use)
_UNIT_KEYS = {
    "-": "",
    "m/s^2": "m_per_s2",
    "m/s^1.75": "m_per_s1_75",
    "deg": "deg",
    "deg/s": "deg_per_s",
    "deg/(m/s^2)": "deg_per_m_per_s2",
    "rad": "rad",
    "rad/s": "rad_per_s",
    "1/s": "per_s",
    "s": "s",
    "m": "m",
    "m/s": "m_per_s",
    "N": "n",
    "N*m": "n_m",
    "Pa": "pa",
    "K": "k",
    "m^3": "m3",
}


def unit_key(name: str, unit: str) -> str:
    """``name`` with ``unit`` as a JSON key suffix: ``roll.peak`` + deg -> ``roll.peak_deg``;
    a dimensionless (``-``) value keeps its name."""
    suffix = _UNIT_KEYS.get(unit)
    if suffix is None:  # a unit of a channel: metric; spelled out plainly
        suffix = re.sub(r"_+", "_", re.sub(r"[^a-z0-9]+", "_", unit.lower().replace("/", "_per_"))).strip("_")
    return f"{name}_{suffix}" if suffix else name


def kpi(name: str, source="<compare>", field: str = "kpi") -> Kpi:
    """The KPI ``name``: one of :data:`KPIS`, else any metric of the library
    (:func:`offhighway.study.metrics.parse_metric`: a library name or
    ``channel:<channel>:<reducer>``) in its own unit.  Raises :class:`InvalidValueError` naming the
    valid ones for an unknown name."""
    if name in KPIS:
        return KPIS[name]
    from ..study.metrics import METRICS, parse_metric

    try:
        m = parse_metric(name, source=source, field=field)
    except InvalidValueError:
        import difflib

        close = difflib.get_close_matches(str(name).strip(), list(KPIS) + list(METRICS), n=1)
        raise InvalidValueError(
            source,
            field,
            name,
            (f"did you mean {close[0]!r}? " if close else "")
            + f"not a KPI ({', '.join(KPIS)}) nor a metric of the study library "
            "(offhighway.study.metrics, channel:<channel>:<reducer> included)",
        ) from None
    if m.static:
        raise InvalidValueError(source, field, name, "a tilt-table metric: use offhighway stability-angle")
    return Kpi(name, m.unit or "-", m.doc, (name,))


def kpis_for(maneuver_name: str, names=None) -> tuple[Kpi, ...]:
    """The KPIs of the maneuver ``maneuver_name``: ``names`` (a list of KPI or metric names) when
    given, else its set of :data:`KPI_SETS` (:data:`GENERIC` for a maneuver not in it)."""
    chosen = names if names is not None else KPI_SETS.get(str(maneuver_name).strip().lower(), GENERIC)
    return tuple(kpi(n) for n in chosen)


def window_start(maneuver_name: str, duration: float, t_start: float | None = None) -> float:
    """The KPI window's start [s] of a run of ``maneuver_name`` lasting ``duration`` [s]:
    ``t_start`` when given, else the ride run-in (module docstring) or 0."""
    if t_start is not None:
        return float(t_start)
    if str(maneuver_name).strip().lower() in RIDE_MANEUVERS:
        return min(RIDE_RUN_IN_S, 0.25 * float(duration))
    return 0.0


def evaluate(k: Kpi, result, t_start: float = 0.0) -> tuple[float | None, str | None]:
    """``(value, None)`` of KPI ``k`` on ``result`` over t >= ``t_start`` [s], or ``(None, why)``
    when it is not applicable to the run: a channel it needs is missing (a strut KPI on a vehicle
    without struts) or the library finds it undefined there (the yaw-rate gain of an unsteered
    run, a window of fewer than 2 samples).  A non-finite channel
    (:class:`~offhighway.errors.SimulationError`) propagates: the model failed."""
    from ..study.metrics import parse_metric

    metrics = [parse_metric(m, source="<compare>", field=k.name, t_start=t_start) for m in k.metrics]
    available = set(result.channels)
    for m in metrics:
        missing = [c for c in m.channels if c not in available]
        if missing:
            why = f"the run has no channel {missing[0]}"
            if missing[0].startswith("strut_"):
                why += " (a vehicle without hydro-pneumatic struts)"
            return None, why
    values = []
    for m in metrics:
        try:
            values.append(m.value(result))
        except InvalidValueError as exc:  # undefined for this run (an unsteered run's yaw-rate gain)
            return None, exc.reason
    if len(values) == 1:
        return values[0] * k.scale, None
    num, den = values
    if not (den > 0 and den >= k.min_denominator):
        return None, f"{k.metrics[1]} = {den:.3g}, below {k.min_denominator:g}: no ratio"
    return num / den * k.scale, None


__all__ = [
    "Kpi",
    "KPIS",
    "KPI_SETS",
    "GENERIC",
    "RIDE_RUN_IN_S",
    "kpi",
    "kpis_for",
    "window_start",
    "evaluate",
    "unit_key",
]

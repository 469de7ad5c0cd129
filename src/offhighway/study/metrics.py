"""The design study's metrics: named scalar scores of one simulated run.

A metric is named by a string and evaluated on a :class:`~offhighway.result.Result`::

    m = parse_metric("seat.a_w_z", t_start=5.0)
    m.value(res)                   # -> float [m/s^2]
    parse_metric("channel:chassis.ay:p95").value(res)

Conventions are those of :mod:`offhighway.channels` (ISO 8855 axes; ``susp_fX.travel`` bump +;
``tire_XX.fz`` the tyre's vertical load, compressive +; ``susp_fX.stop_force`` 0 off the stops;
``steer_fX.angle`` left turn +).  Every run starts at rest in static equilibrium, so a channel's
value at t = 0 is its static value.

Time window: a metric with ``t_start`` > 0 ignores the samples before ``t_start`` [s] (a rough
track's run-in), except the static tyre load of the ``tyre_load.*`` metrics, which is always the
t = 0 value.  The comfort metrics pass the windowed seat signals to
:func:`offhighway.comfort.metrics.evaluate`, so the weighting filter starts at rest at ``t_start``.

Statistics over a record are over its samples: ``std`` is the population standard deviation
(``ddof = 0``), ``rms`` = sqrt(mean(x^2)).  A metric never returns NaN: a non-finite sample in a
channel it reads raises :class:`~offhighway.errors.SimulationError` naming the metric and the channel.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..channels import FRONT, standard_channels
from ..comfort.metrics import SEATED_HEALTH_K, evaluate
from ..errors import InvalidValueError, SimulationError

#: |stop_force| [N] above which a wheel counts as on its end stop
STOP_CONTACT_FORCE = 1.0
#: max |mean front steer angle| [rad] up to which a run counts as unsteered (yaw_rate.gain undefined)
STEER_ZERO = 1e-6
#: relative deviation of a time step from the mean step up to which the time base counts as uniform
UNIFORM_STEP_TOL = 1e-3

_CHANNEL_UNITS = standard_channels(strut=True)
_SEAT = ("seat.ax", "seat.ay", "seat.az")
_FZ = {"front": ("tire_fl.fz", "tire_fr.fz"), "rear": ("tire_rl.fz", "tire_rr.fz")}
_TRAVEL = tuple(f"susp_{w}.travel" for w in FRONT)
_STOP = tuple(f"susp_{w}.stop_force" for w in FRONT)
_STEER = tuple(f"steer_{w}.angle" for w in FRONT)
_PRESSURE = tuple(f"strut_{w}.pressure" for w in FRONT)
_LTR = {"front": ("axle_f.ltr",), "rear": ("axle_r.ltr",), "both": ("axle_f.ltr", "axle_r.ltr")}
_AIRBORNE = tuple(f"tire_{w}.airborne" for w in ("fl", "fr", "rl", "rr"))


def _k(k: float, term: str) -> str:
    return term if k == 1 else f"{k:g} {term}"


_KX, _KY, _KZ = SEATED_HEALTH_K


class _Samples:
    """The samples of ``result`` a metric may use: windowed, finite-checked."""

    def __init__(self, metric: "Metric", result):
        metric.check_channels(set(result.channels), metric.source, metric.field)
        self.metric, self.result = metric, result
        t = np.asarray(result.t, dtype=float)
        self.mask = t >= metric.t_start
        if int(self.mask.sum()) < 2:
            end = float(t[-1]) if t.size else float("nan")
            raise InvalidValueError(
                metric.source,
                metric.field,
                metric.name,
                f"the window t >= {metric.t_start:g} s holds fewer than 2 samples (the run ends at t = {end:g} s)",
            )
        self.t = t[self.mask]

    def _finite(self, channel: str, values: np.ndarray, times: np.ndarray) -> np.ndarray:
        bad = ~np.isfinite(values)
        if bad.any():
            i = int(np.argmax(bad))
            raise SimulationError(
                f"metric {self.metric.name!r}: channel {channel!r} is non-finite "
                f"({values[i]!r}) at t = {times[i]:.6g} s"
            )
        return values

    def __call__(self, channel: str) -> np.ndarray:
        """The channel's samples at t >= t_start."""
        return self._finite(channel, np.asarray(self.result[channel], dtype=float)[self.mask], self.t)

    def static(self, channel: str) -> float:
        """The channel's value at t = 0 (the static equilibrium), which must be > 0."""
        v = float(
            self._finite(
                channel, np.asarray(self.result[channel][:1], dtype=float), np.asarray(self.result.t[:1], dtype=float)
            )[0]
        )
        if not v > 0:
            raise SimulationError(
                f"metric {self.metric.name!r}: channel {channel!r} has a static "
                f"(t = 0) value {v!r}, not > 0; the run must start at rest under load"
            )
        return v

    def step(self) -> float:
        """The sample period [s] of the (uniform) time base in the window."""
        d = np.diff(self.t)
        h = float((self.t[-1] - self.t[0]) / (self.t.size - 1))
        if not (h > 0) or np.max(np.abs(d - h)) > UNIFORM_STEP_TOL * h:
            raise InvalidValueError(
                self.metric.source,
                self.metric.field,
                self.metric.name,
                f"needs a uniform time base (steps from {d.min():.6g} s to {d.max():.6g} s); use Result.resample",
            )
        return h


def _comfort(key: str, axis: str | None) -> Callable[[_Samples], float]:
    def f(s: _Samples) -> float:
        fs = 1.0 / s.step()
        ev = evaluate(*(s(c) for c in _SEAT), fs)
        return ev[axis][key] if axis else ev[key]

    return f


def _dlc(axle: str) -> Callable[[_Samples], float]:
    return lambda s: max(float(np.std(s(c))) / s.static(c) for c in _FZ[axle])


def _min_ratio(axle: str) -> Callable[[_Samples], float]:
    return lambda s: min(float(np.min(s(c))) / s.static(c) for c in _FZ[axle])


def _min_fz(axle: str) -> Callable[[_Samples], float]:
    return lambda s: min(float(np.min(s(c))) for c in _FZ[axle])


def _yaw_rate_gain(s: _Samples) -> float:
    steer = np.max(np.abs(0.5 * (s(_STEER[0]) + s(_STEER[1]))))
    if not steer > STEER_ZERO:
        raise InvalidValueError(
            s.metric.source,
            s.metric.field,
            s.metric.name,
            f"the front steer angle is zero throughout (max |mean| = {steer:.3g} rad "
            f"<= {STEER_ZERO:g} rad); yaw_rate.gain needs a steered maneuver",
        )
    return float(np.max(np.abs(s("chassis.yaw_rate")))) / float(steer)


def _contact_time(s: _Samples) -> float:
    h = s.step()
    on = np.zeros(s.t.size, dtype=bool)
    for c in _STOP:
        on |= np.abs(s(c)) > STOP_CONTACT_FORCE
    return float(np.count_nonzero(on)) * h


def _airborne_time(s: _Samples) -> float:
    h = s.step()
    return max(float(np.count_nonzero(s(c) > 0.5)) * h for c in _AIRBORNE)


def _peak_abs(channel: str) -> Callable[[_Samples], float]:
    return lambda s: float(np.max(np.abs(s(channel))))


def _both(reduce: Callable[[np.ndarray], float], channels: tuple[str, ...]) -> Callable[[_Samples], float]:
    return lambda s: float(reduce(np.concatenate([s(c) for c in channels])))


#: name -> (unit, definition, channels read, evaluation)
_LIBRARY: dict[str, tuple[str, str, tuple[str, ...], Callable[[_Samples], float]]] = {
    "seat.a_w_x": (
        "m/s^2",
        "ISO 2631-1 frequency-weighted r.m.s. a_w of seat.ax (Wd), "
        "sqrt(mean(a_w(t)^2)); sample rate from the uniform time base",
        _SEAT,
        _comfort("rms", "x"),
    ),
    "seat.a_w_y": ("m/s^2", "ISO 2631-1 frequency-weighted r.m.s. a_w of seat.ay (Wd)", _SEAT, _comfort("rms", "y")),
    "seat.a_w_z": ("m/s^2", "ISO 2631-1 frequency-weighted r.m.s. a_w of seat.az (Wk)", _SEAT, _comfort("rms", "z")),
    "seat.a_v": (
        "m/s^2",
        f"ISO 2631-1 vibration total value sqrt(({_k(_KX, 'a_w,x')})^2 + "
        f"({_k(_KY, 'a_w,y')})^2 + ({_k(_KZ, 'a_w,z')})^2) (eq. 10, the seated k factors of "
        "comfort.evaluate)",
        _SEAT,
        _comfort("a_v", None),
    ),
    "seat.vdv_x": (
        "m/s^1.75",
        "ISO 2631-1 vibration dose value (int a_w^4 dt)^(1/4) of seat.ax (Wd)",
        _SEAT,
        _comfort("vdv", "x"),
    ),
    "seat.vdv_y": ("m/s^1.75", "ISO 2631-1 vibration dose value of seat.ay (Wd)", _SEAT, _comfort("vdv", "y")),
    "seat.vdv_z": ("m/s^1.75", "ISO 2631-1 vibration dose value of seat.az (Wk)", _SEAT, _comfort("vdv", "z")),
    "seat.vdv_total": (
        "m/s^1.75",
        f"total VDV (({_k(_KX, 'VDV_x')})^4 + ({_k(_KY, 'VDV_y')})^4 + "
        f"({_k(_KZ, 'VDV_z')})^4)^(1/4) (the k factors of comfort.evaluate)",
        _SEAT,
        _comfort("vdv_total", None),
    ),
    "tyre_load.dlc_front": (
        "-",
        "dynamic tyre-load coefficient std(Fz) / static Fz (tire_fX.fz; static = "
        "value at t = 0), the larger of the two front wheels",
        _FZ["front"],
        _dlc("front"),
    ),
    "tyre_load.dlc_rear": (
        "-",
        "dynamic tyre-load coefficient std(Fz) / static Fz, the larger of the two rear wheels (tire_rX.fz)",
        _FZ["rear"],
        _dlc("rear"),
    ),
    "tyre_load.min_ratio_front": (
        "-",
        "min over the front wheels of min(Fz) / static Fz; <= 0 means wheel lift",
        _FZ["front"],
        _min_ratio("front"),
    ),
    "tyre_load.min_ratio_rear": (
        "-",
        "min over the rear wheels of min(Fz) / static Fz; <= 0 means wheel lift",
        _FZ["rear"],
        _min_ratio("rear"),
    ),
    "tyre_load.min_front": (
        "N",
        "minimum tyre vertical load Fz of the two front wheels (compression +)",
        _FZ["front"],
        _min_fz("front"),
    ),
    "tyre_load.min_rear": (
        "N",
        "minimum tyre vertical load Fz of the two rear wheels (compression +)",
        _FZ["rear"],
        _min_fz("rear"),
    ),
    "ltr.peak_front": (
        "-",
        "peak load transfer ratio of the front axle max |axle_f.ltr| "
        "(|Fz_left - Fz_right| / (Fz_left + Fz_right); 1: a wheel lifted)",
        _LTR["front"],
        _both(lambda x: np.max(np.abs(x)), _LTR["front"]),
    ),
    "ltr.peak_rear": (
        "-",
        "peak load transfer ratio of the rear axle max |axle_r.ltr|",
        _LTR["rear"],
        _both(lambda x: np.max(np.abs(x)), _LTR["rear"]),
    ),
    "ltr.peak": (
        "-",
        "peak load transfer ratio of either axle, max |axle_X.ltr|",
        _LTR["both"],
        _both(lambda x: np.max(np.abs(x)), _LTR["both"]),
    ),
    "airborne.time": (
        "s",
        "the longest time any one wheel is off the ground (tire_XX.airborne, Fz <= 0): "
        "its samples off the ground x the sample period, the largest of the four wheels",
        _AIRBORNE,
        _airborne_time,
    ),
    "roll.peak": ("rad", "peak roll angle max |chassis.roll|", ("chassis.roll",), _peak_abs("chassis.roll")),
    "roll.peak_rate": (
        "rad/s",
        "peak roll rate max |chassis.roll_rate|",
        ("chassis.roll_rate",),
        _peak_abs("chassis.roll_rate"),
    ),
    "yaw_rate.gain": (
        "1/s",
        "max |chassis.yaw_rate| / max |(steer_fl.angle + steer_fr.angle) / 2| "
        "(road-wheel angle); undefined for an unsteered run",
        ("chassis.yaw_rate",) + _STEER,
        _yaw_rate_gain,
    ),
    "travel.max_bump": ("m", "max of susp_fl.travel and susp_fr.travel (bump +)", _TRAVEL, _both(np.max, _TRAVEL)),
    "travel.max_rebound": (
        "m",
        "max of -susp_fX.travel over both front wheels (rebound +)",
        _TRAVEL,
        _both(lambda x: np.max(-x), _TRAVEL),
    ),
    "travel.range": (
        "m",
        "max - min of susp_fX.travel over both front wheels together",
        _TRAVEL,
        _both(np.ptp, _TRAVEL),
    ),
    "end_stop.contact_time": (
        "s",
        f"time with either front wheel on an end stop (|susp_fX.stop_force| > "
        f"{STOP_CONTACT_FORCE:g} N): the number of such samples x the sample period",
        _STOP,
        _contact_time,
    ),
    "strut.peak_pressure": (
        "Pa",
        "max of strut_fl.pressure and strut_fr.pressure (piston side; needs a vehicle with hydro-pneumatic struts)",
        _PRESSURE,
        _both(np.max, _PRESSURE),
    ),
}

#: the tilt table's metrics, evaluated on a :class:`~offhighway.tilt.TiltTableResult` (a scenario whose
#: maneuver is ``"tilt-table"``): name -> (unit, definition, evaluation)
STATIC_METRICS: dict[str, tuple[str, str, Callable]] = {
    "stability.angle": (
        "deg",
        "static stability angle on the tilt table: the smallest overturning angle over "
        "the scenario's headings (the real-time model, offhighway.tilt)",
        lambda r: r.stability_angle("rt"),
    ),
    "stability.first_lift": (
        "deg",
        "the smallest tilt at which a wheel lifts, over the tilt table's headings",
        lambda r: r.first_lift_angle("rt"),
    ),
}

#: reducer -> (definition, function of the windowed samples)
REDUCERS: dict[str, tuple[str, Callable[[np.ndarray], float]]] = {
    "max_abs": ("max |x|", lambda x: np.max(np.abs(x))),
    "rms": ("sqrt(mean(x^2))", lambda x: np.sqrt(np.mean(x * x))),
    "p95": ("95th percentile of |x| (linear interpolation)", lambda x: np.percentile(np.abs(x), 95.0)),
    "max": ("max x", np.max),
    "min": ("min x", np.min),
    "mean": ("mean x", np.mean),
    "std": ("population standard deviation of x", np.std),
    "range": ("max x - min x", np.ptp),
}

_GENERIC = "channel:<channel>:<reducer>"

#: the metric library, name -> (unit, definition), in documentation order
METRICS: dict[str, tuple[str, str]] = {name: (u, d) for name, (u, d, _, _) in _LIBRARY.items()}
METRICS.update({name: (u, d) for name, (u, d, _) in STATIC_METRICS.items()})
METRICS[_GENERIC] = (
    "unit of the channel",
    "any channel x of the result reduced over the record by one of: "
    + "; ".join(f"{k} = {d}" for k, (d, _) in REDUCERS.items()),
)


@dataclass(frozen=True)
class Metric:
    """One named scalar score of a run.

    ``name``: the text as the user wrote it; ``unit``: the value's unit (for a ``channel:`` metric
    the standard channel's unit, or ``""`` for a non-standard channel: see :meth:`unit_in`);
    ``doc``: its definition; ``channels``: the result channels it reads; ``t_start`` [s]: samples
    before it are ignored; ``source``/``field``: where the name came from, for error messages.
    """

    name: str
    unit: str
    doc: str
    channels: tuple[str, ...] = ()
    t_start: float = 0.0
    source: str = "<study>"
    field: str = "metric"
    reducer: str | None = None

    @property
    def static(self) -> bool:
        """Whether this is a tilt-table metric (:data:`STATIC_METRICS`), evaluated on a tilt table's result."""
        return self.reducer is None and self._key in STATIC_METRICS

    def value(self, result) -> float:
        """The metric of ``result`` (a finite float in :attr:`unit`): a time history's
        :class:`~offhighway.result.Result`, or for a :attr:`static` metric a tilt table's result."""
        is_tilt = hasattr(result, "sweeps")
        if self.static != is_tilt:
            raise InvalidValueError(
                self.source,
                self.field,
                self.name,
                "a tilt-table metric needs a scenario whose maneuver is 'tilt-table'"
                if self.static
                else "a time-history metric cannot score a tilt-table scenario",
            )
        if self.static:
            out = float(STATIC_METRICS[self._key][2](result))
            if not np.isfinite(out):
                raise SimulationError(f"metric {self.name!r} is non-finite ({out!r})")
            return out
        s = _Samples(self, result)
        if self.reducer is not None:
            out = float(REDUCERS[self.reducer][1](s(self.channels[0])))
        else:
            out = float(_LIBRARY[self._key][3](s))
        if not np.isfinite(out):
            raise SimulationError(
                f"metric {self.name!r} of channels {', '.join(self.channels)} is non-finite ({out!r})"
            )
        return out

    def unit_in(self, result) -> str:
        """The value's unit given ``result`` (a ``channel:`` metric's unit is the result's channel unit)."""
        if self.reducer is not None and self.channels[0] in result.units:
            return result.units[self.channels[0]]
        return self.unit

    def check_channels(self, available, source=None, field=None) -> None:
        """Raise :class:`InvalidValueError` naming the first channel this metric needs that is not in
        ``available`` (a set of channel names)."""
        for c in self.channels:
            if c not in available:
                reason = f"needs the channel {c!r}, which the run does not have"
                if c.startswith("strut_"):
                    reason += " (needs a vehicle with hydro-pneumatic struts)"
                raise InvalidValueError(
                    self.source if source is None else source, self.field if field is None else field, self.name, reason
                )

    @property
    def _key(self) -> str:
        return self.name.strip()


def parse_metric(
    text: str, source="<study>", field: str = "metric", t_start: float = 0.0, t_start_field: str = "t_start"
) -> Metric:
    """The metric named ``text``: a library name (:data:`METRICS`) or ``channel:<channel>:<reducer>``.

    ``t_start`` [s] >= 0: ignore samples before it (the static tyre load stays the t = 0 value).
    Raises :class:`InvalidValueError` (``source``, ``field``, ``text``) for an unknown name or
    reducer, and (``source``, ``t_start_field``) for a bad ``t_start``.
    """
    if not isinstance(text, str):
        raise InvalidValueError(source, field, text, "a metric is named by a string")
    try:
        t0 = float(t_start)
    except (TypeError, ValueError):
        t0 = float("nan")
    if not (np.isfinite(t0) and t0 >= 0) or isinstance(t_start, bool):
        raise InvalidValueError(source, t_start_field, t_start, "the window start must be a time >= 0 s")
    key = text.strip()
    common = dict(t_start=t0, source=str(source), field=field)
    if key.startswith("channel:"):
        channel, sep, reducer = key[len("channel:") :].rpartition(":")
        channel = channel.strip()
        if not sep or not channel:
            raise InvalidValueError(source, field, text, f"expected {_GENERIC}, e.g. 'channel:chassis.ay:max_abs'")
        reducer = reducer.strip()
        if reducer not in REDUCERS:
            raise InvalidValueError(
                source, field, text, f"unknown reducer {reducer!r}; valid reducers: {', '.join(REDUCERS)}"
            )
        return Metric(
            text,
            _CHANNEL_UNITS.get(channel, ""),
            f"{channel}: {REDUCERS[reducer][0]}",
            (channel,),
            reducer=reducer,
            **common,
        )
    if key in STATIC_METRICS:
        unit, doc, _ = STATIC_METRICS[key]
        return Metric(text, unit, doc, (), **common)
    if key not in _LIBRARY:
        close = difflib.get_close_matches(key, list(_LIBRARY) + list(STATIC_METRICS), n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        raise InvalidValueError(
            source,
            field,
            text,
            f"unknown metric; {hint}valid metrics: "
            f"{', '.join(list(_LIBRARY) + list(STATIC_METRICS))}, or {_GENERIC} with reducer one of {', '.join(REDUCERS)}",
        )
    unit, doc, channels, _ = _LIBRARY[key]
    return Metric(text, unit, doc, channels, **common)


def library_markdown() -> str:
    """The metric library as a markdown table (metric | unit | definition)."""

    def cell(s: str) -> str:
        return s.replace("|", "\\|")

    rows = ["| metric | unit | definition |", "|---|---|---|"]
    rows += [f"| `{cell(n)}` | {cell(u)} | {cell(d)} |" for n, (u, d) in METRICS.items()]
    return "\n".join(rows) + "\n"

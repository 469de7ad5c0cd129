"""Standard maneuvers as data: road, speed target, duration, path/steering, channels.

``standard(name, vehicle, **overrides)`` builds one; ``names()`` lists them;
``describe(name, vehicle)`` gives its JSON-ready summary.  Speeds are m/s inside
(km/h only in the table below and in descriptions).

=================  ==========================================================  ===============
name               what                                                        default speed
=================  ==========================================================  ===============
bump               half-sine bump 80 mm x 0.5 m under the left wheels          10 km/h
iso5008-smooth     ISO 5008 100 m smooth track (synthetic stand-in by default)  12 km/h
iso5008-rough      ISO 5008 35 m rough track (synthetic stand-in by default)    5 km/h
moose              ISO 3888-2 obstacle avoidance (written for cars)             25 km/h
dlc                ISO 3888-1 double lane change (written for cars)             25 km/h
comfort-bench      posts under the front wheels, log sine sweep 0.5-15 Hz,      0 (standing)
                   10 mm displacement amplitude, 60 s; held on the parking
                   brake (``parking_brake=False``: free-rolling)
step-steer         open-loop rack step to 25 % stroke at t = 1 s                15 km/h
ramp-steer         open-loop rack ramp 0 -> stroke over 10 s                    10 km/h
sine-steer         open-loop rack sine, 0.5 Hz, 25 % stroke                     15 km/h
load-step          a 600 kg front ballast set on the standing tractor at 2 s,   0 (standing)
                   taken off at 40 s; 80 s (the levelling restores the height)
slope-turn         20 m left-hand turn round the contour of a conical hill,     2.5 -> 9 m/s
                   15 deg cross slope (ramped in from level), centre uphill;    (ramp)
                   speed ramp 0.45 m/s^2, up to the end of the full slope
slope-bump         straight along the contour of a 10 deg cross slope (ramped   10 km/h
                   in from level) over the half-sine bump 80 mm x 0.5 m under
                   the uphill (left) wheels
=================  ==========================================================  ===============

Slope maneuvers start on level ground at speed and the slope ramps in along the path
(:class:`~offhighway.road.slope.SlopedRoad` with a ramp, :class:`~offhighway.road.slope.HillRoad`),
so both models start from their level
static state; ``axle_f.ltr`` / ``axle_r.ltr`` (+1: right wheel lifted) tell the load transfer.

ISO 5008 speeds: 12 km/h on the smooth and 5 km/h on the rough track, our
reading of ISO 5008:2002 (check your copy; pass ``speed=`` to change).
ISO 3888-1/-2 are passenger-car tests (vehicles up to 3.5 t); a 6.9 t tractor
with a 1.05 m CoG height and 40 km/h top speed would roll over or leave the
lane at the car test's 70-80 km/h, so the default is 25 km/h, a fast but
plausible evasive speed for a tractor on tarmac; report the speed you use.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, Sequence, overload

import numpy as np
from numpy.typing import ArrayLike

from .._typing import FloatArray
from ..errors import InvalidValueError
from ..road import FlatRoad, SweptSinePosts, bump as make_bump
from ..road.iso5008 import iso5008
from ..road.slope import SlopedRoad, check_slope_deg
from .path import Lane, circle_path, iso3888_1_lanes, iso3888_2_lanes, lane_change_path, straight
from .tilt_table import TiltTable, tilt_table

if TYPE_CHECKING:
    from ..vehicle.model import Vehicle


class UnknownManeuverError(InvalidValueError):
    """A maneuver name that :func:`standard` does not know."""


KMH = 1 / 3.6

RIDE_CHANNELS = (
    "chassis.az",
    "chassis.pitch",
    "chassis.roll",
    "seat.az",
    "susp_fl.travel",
    "susp_fr.travel",
    "tire_fl.fz",
    "tire_fr.fz",
    "tire_rl.fz",
    "tire_rr.fz",
)
HANDLING_CHANNELS = (
    "chassis.x",
    "chassis.y",
    "chassis.yaw",
    "chassis.yaw_rate",
    "chassis.ay",
    "chassis.roll",
    "chassis.vx",
    "driver.rack",
    "tire_fl.fz",
    "tire_fr.fz",
    "tire_rl.fz",
    "tire_rr.fz",
)


@dataclass
class Maneuver:
    """One test: everything a model needs to run it, both models alike.

    ``speed``: target forward speed [m/s], a number or a callable v(t);
    ``initial_speed`` [m/s]; ``duration`` [s]; ``path`` (closed-loop steering) or
    ``steering`` (open loop, rack travel [m] as a callable of t [s]); ``road_spacing``: (dx, dy)
    [m] the road grid is sampled at (None: 1 m on the level plane, else 10 mm x 50 mm; a smooth
    road over a large area, such as a circle on a slope, is sampled coarser); ``posts``
    (comfort bench, see :class:`~offhighway.road.SweptSinePosts`); ``start``: initial
    (x [m], y [m], yaw [rad]) of the vehicle reference point (front axle centre on the
    ground); ``channels``: the output channels the test is judged on; ``lanes``:
    cone lanes (ISO 3888); ``notes``: caveats (synthetic road, car standard ...); ``event``:
    ``(t_start, t_end)`` [s] of what the test is about, from its geometry and target speed (the
    front axle reaching the bump to the rear axle leaving it; the front axle entering the ISO 5008
    track to the rear axle leaving it; the first lane-change transition to the rear axle leaving
    the last one; the ballast set on to taken off; the posts' sweep), None where it is not defined.
    """

    name: str
    description: str
    road: Any
    speed: float | Callable[[float], float]
    duration: float
    channels: tuple[str, ...]
    initial_speed: float = 0.0
    path: Any = None
    steering: Callable[[float], float] | None = None
    posts: Any = None
    load: Any = None
    start: tuple[float, float, float] = (0.0, 0.0, 0.0)
    lanes: list[Lane] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    driver_options: dict[str, Any] = field(default_factory=dict)
    road_spacing: tuple[float, float] | None = None
    event: tuple[float, float] | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (no arrays except lane data)."""
        # a speed profile with a description reads "v0 -> v1" (m/s), its details in speed_profile
        sp = (
            self.speed
            if not callable(self.speed)
            else (str(self.speed) if hasattr(self.speed, "describe") else "function of time")
        )
        return {
            "name": self.name,
            "description": self.description,
            "road": self.road.describe(),
            "speed": sp,
            "speed_kmh": sp / KMH if isinstance(sp, (int, float)) else sp,
            "speed_profile": getattr(self.speed, "describe", lambda: None)() if callable(self.speed) else None,
            "initial_speed": self.initial_speed,
            "duration": self.duration,
            "channels": list(self.channels),
            "start": list(self.start),
            "path": None if self.path is None else {"name": self.path.name, "length": float(self.path.s[-1])},
            "steering": None if self.steering is None else getattr(self.steering, "describe", lambda: "callable")(),
            "posts": None if self.posts is None else self.posts.describe(),
            "load": None if self.load is None else self.load.describe(),
            "road_spacing": None if self.road_spacing is None else list(self.road_spacing),
            "event": None if self.event is None else [float(t) for t in self.event],
            "lanes": [
                {"name": l.name, "x_start": l.x_start, "x_end": l.x_end, "width": l.width, "center": l.center}
                for l in self.lanes
            ],
            "notes": list(self.notes),
        }


class Steer:
    """Open-loop rack travel r(t) [m]: ``kind`` = "step" | "ramp" | "sine".

    step: 0 before ``t0``, then ``amplitude`` (reached over ``rise`` s, linear);
    ramp: ``rate`` [m/s] from ``t0`` up to ``amplitude``;
    sine: ``amplitude * sin(2 pi f (t - t0))`` for ``cycles`` periods from ``t0``, 0 elsewhere.
    """

    def __init__(
        self,
        kind: str,
        amplitude: float,
        t0: float = 1.0,
        rise: float = 0.2,
        rate: float | None = None,
        frequency: float = 0.5,
        cycles: float = 1.0,
    ) -> None:
        if kind not in ("step", "ramp", "sine"):
            raise InvalidValueError("steering", "kind", kind, "must be 'step', 'ramp' or 'sine'")
        self.kind, self.amplitude, self.t0, self.rise = kind, float(amplitude), float(t0), float(rise)
        self.rate = rate if rate is not None else amplitude / 10.0
        self.frequency, self.cycles = float(frequency), float(cycles)

    @overload
    def __call__(self, t: float) -> float: ...
    @overload
    def __call__(self, t: FloatArray) -> float | FloatArray: ...

    def __call__(self, t: ArrayLike) -> float | FloatArray:
        """The rack travel [m] at ``t`` [s] (a float for a scalar time)."""
        t = np.asarray(t, dtype=float)
        tau = t - self.t0
        if self.kind == "step":
            r = (
                self.amplitude * np.clip(tau / self.rise, 0.0, 1.0)
                if self.rise > 0
                else np.where(tau >= 0, self.amplitude, 0.0)
            )
        elif self.kind == "ramp":
            r = np.sign(self.amplitude) * np.clip(abs(self.rate) * tau, 0.0, abs(self.amplitude))
        else:
            on = (tau >= 0) & (tau <= self.cycles / self.frequency)
            r = np.where(on, self.amplitude * np.sin(2 * np.pi * self.frequency * tau), 0.0)
        return float(r) if r.ndim == 0 else r

    def describe(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "amplitude": self.amplitude,
            "t0": self.t0,
            "rise": self.rise,
            "rate": self.rate,
            "frequency": self.frequency,
            "cycles": self.cycles,
        }


class SpeedRamp:
    """Target speed v(t) [m/s]: ``v0`` until ``t0`` [s], then rising (or falling) at ``accel``
    [m/s^2] > 0 until it reaches ``v1``, then held."""

    def __init__(self, v0: float, v1: float, accel: float, t0: float = 0.0) -> None:
        self.v0, self.v1, self.accel, self.t0 = float(v0), float(v1), float(accel), float(t0)
        #: time [s] at which ``v1`` is reached
        self.t1 = self.t0 + abs(self.v1 - self.v0) / self.accel

    @overload
    def __call__(self, t: float) -> float: ...
    @overload
    def __call__(self, t: FloatArray) -> float | FloatArray: ...

    def __call__(self, t: ArrayLike) -> float | FloatArray:
        """The target speed [m/s] at ``t`` [s] (a float for a scalar time)."""
        t = np.asarray(t, dtype=float)
        tau = np.clip(t - self.t0, 0.0, self.t1 - self.t0)
        v = self.v0 + np.sign(self.v1 - self.v0) * self.accel * tau
        return float(v) if v.ndim == 0 else v

    @overload
    def distance(self, t: float) -> float: ...
    @overload
    def distance(self, t: FloatArray) -> float | FloatArray: ...

    def distance(self, t: ArrayLike) -> float | FloatArray:
        """Distance [m] driven at the target speed from t = 0 to ``t`` [s]."""
        t = np.asarray(t, dtype=float)
        tau = np.clip(t - self.t0, 0.0, self.t1 - self.t0)
        d = (
            self.v0 * np.minimum(t, self.t0)
            + self.v0 * tau
            + 0.5 * np.sign(self.v1 - self.v0) * self.accel * tau**2
            + self.v1 * np.maximum(t - self.t1, 0.0)
        )
        return float(d) if d.ndim == 0 else d

    def time_at(self, s: float) -> float:
        """Time [s] at which the target-speed distance reaches ``s`` [m] (bisection on :meth:`distance`)."""
        lo, hi = 0.0, 1.0
        while self.distance(hi) < s:
            hi *= 2.0
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self.distance(mid) < s else (lo, mid)
        return 0.5 * (lo + hi)

    def __str__(self) -> str:
        return f"{self.v0:g} -> {self.v1:g}"

    def describe(self) -> dict[str, Any]:
        return {"kind": "ramp", "v0": self.v0, "v1": self.v1, "accel": self.accel, "t0": self.t0, "t1": self.t1}


def _positive(name: str, field_: str, value: float, unit: str) -> float:
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise InvalidValueError(f"maneuver {name!r}", field_, value, f"must be a finite number > 0 {unit}")
    return v


@overload
def _speed(name: str, value: float) -> float: ...
@overload
def _speed(name: str, value: Callable[[float], float]) -> Callable[[float], float]: ...


def _speed(name: str, value: float | Callable[[float], float]) -> float | Callable[[float], float]:
    if callable(value):
        return value
    v = float(value)
    if not math.isfinite(v) or v < 0:
        raise InvalidValueError(f"maneuver {name!r}", "speed", value, "target speed must be a finite value >= 0 m/s")
    return v


def _passing(x_on: float, x_off: float, wheelbase: float, speed: float) -> tuple[float, float] | None:
    """``(t_start, t_end)`` [s] of a stretch from ``x_on`` to ``x_off`` [m] ahead of the front axle's
    start, driven at ``speed`` [m/s]: the front axle reaching it to the rear axle leaving it (None at
    standstill)."""
    if not speed > 0:
        return None
    return (float(x_on) / speed, (float(x_off) + float(wheelbase)) / speed)


def _bump(
    vehicle: Vehicle,
    speed: float = 10 * KMH,
    side: str = "left",
    shape: str = "half-sine",
    height: float = 0.08,
    length: float = 0.5,
    width: float = 0.6,
    x_bump: float = 10.0,
    **kw: Any,
) -> Maneuver:
    road = make_bump(side=side, shape=shape, height=height, length=length, width=width, x0=x_bump, vehicle=vehicle)
    sp = _speed("bump", speed)
    w = float(vehicle.geometry["w"])
    dur = kw.pop("duration", (x_bump + w + 10.0) / max(sp, 0.5))
    kw.setdefault("event", _passing(x_bump, x_bump + float(length), w, sp))
    return Maneuver(
        "bump",
        f"{shape} bump {height * 1000:.0f} mm x {length} m under the {side} wheels at {sp / KMH:.1f} km/h",
        road,
        sp,
        dur,
        RIDE_CHANNELS,
        initial_speed=sp,
        path=straight(x0=-20.0, length=x_bump + 200.0),
        **kw,
    )


def _iso5008(kind: str) -> Callable[..., Maneuver]:
    def build(
        vehicle: Vehicle, speed: float | None = None, ordinates: Any = None, x_track: float = 10.0, **kw: Any
    ) -> Maneuver:
        from ..road.iso5008 import TRACKS

        sp = _speed(f"iso5008-{kind}", TRACKS[kind]["speed_kmh"] * KMH if speed is None else speed)
        road = iso5008(kind, vehicle=vehicle, ordinates=ordinates, x0=x_track)
        L = TRACKS[kind]["length"]
        w = float(vehicle.geometry["w"])
        dur = kw.pop("duration", (x_track + L + w + 5.0) / max(sp, 0.5))
        kw.setdefault("event", _passing(x_track, x_track + L, w, sp))
        notes: list[str] = []
        if road.metadata.get("synthetic"):
            notes.append(
                "SYNTHETIC stand-in for the ISO 5008 ordinates (licensed, not bundled): "
                "not valid for reporting ISO 5008 results; pass ordinates= your licensed table"
            )
        return Maneuver(
            f"iso5008-{kind}",
            f"ISO 5008 {kind} track ({L:.0f} m) at {sp / KMH:.1f} km/h [{road.name}]",
            road,
            sp,
            dur,
            RIDE_CHANNELS,
            initial_speed=sp,
            path=straight(x0=-20.0, length=x_track + L + 100.0),
            notes=notes,
            **kw,
        )

    return build


def _lane_change(kind: str) -> Callable[..., Maneuver]:
    def build(vehicle: Vehicle, speed: float = 25 * KMH, **kw: Any) -> Maneuver:
        w = float(vehicle.geometry["overall_width"])
        lanes = (iso3888_2_lanes if kind == "moose" else iso3888_1_lanes)(w, x0=0.0)
        path = lane_change_path(lanes, name=f"ISO 3888-{'2' if kind == 'moose' else '1'} centre line")
        sp = _speed(kind, speed)
        dur = kw.pop("duration", (path.s[-1] - 10.0) / max(sp, 0.5))
        # from the first free (transition) section to the rear axle leaving the last one; the
        # vehicle's front axle starts at the path's start
        free = [ln for ln in lanes if ln.width is None]
        x0 = float(path.x[0])
        kw.setdefault("event", _passing(free[0].x_start - x0, free[-1].x_end - x0, float(vehicle.geometry["w"]), sp))
        std = "ISO 3888-2 obstacle avoidance" if kind == "moose" else "ISO 3888-1 double lane change"
        return Maneuver(
            kind,
            f"{std} for width {w} m at {sp / KMH:.1f} km/h",
            FlatRoad(),
            sp,
            dur,
            HANDLING_CHANNELS,
            initial_speed=sp,
            path=path,
            start=(float(path.x[0]), 0.0, 0.0),
            lanes=lanes,
            notes=[
                f"{std} is written for passenger cars (<= 3.5 t); "
                "default speed chosen for a tractor, not the standard's"
            ],
            **kw,
        )

    return build


#: the comfort bench's parking brake: the held wheels' spin rate B_i / (BRAKE_EPS I_i) [1/s] at most
BENCH_HOLD_RATE = 150.0


def _bench(
    vehicle: Vehicle,
    amplitude: float = 0.01,
    f_start: float = 0.5,
    f_end: float = 15.0,
    duration: float = 60.0,
    wheels: Sequence[str] = ("fl", "fr"),
    constant: str = "displacement",
    parking_brake: bool = True,
    parking_brake_torque: float | None = None,
    **kw: Any,
) -> Maneuver:
    """The comfort bench: posts under ``wheels``, a log sine sweep, the tractor standing.

    ``parking_brake`` (default True): the driver holds the tractor on its brakes (no drive,
    ``parking_brake_torque`` of brake torque while it stands with target speed 0), as a
    four-poster rig does; ``parking_brake=False`` leaves it to the speed controller alone (the
    old free-rolling bench: up to 129 N m of brake torque, the tractor creeps 71 mm in 60 s).

    ``parking_brake_torque`` [N m, all wheels] defaults to ``vehicle.drive.max_brake_torque``
    capped where the smoothed brake law (``wheel/torques.py``: ``B_i tanh(omega_rel / BRAKE_EPS)``,
    a damper ``B_i / BRAKE_EPS`` on a held wheel) gives the stiffest held wheel a spin rate
    ``B_i / (BRAKE_EPS I_i)`` of :data:`BENCH_HOLD_RATE` = 150 1/s: the real-time model's default
    step (RK3, 10 ms) is stable up to ~250 1/s (at the full 60 kN m the bundled tractor's front
    wheels reach 465 1/s, RK3's largest stable step is 5.4 ms and the run chatters).  Bundled
    tractor: 20.6 kN m.  Above a few kN m the hold no longer depends on the torque (the
    remaining drift is the tyres')."""
    if parking_brake_torque is None:
        from ..wheel.torques import BRAKE_EPS, wheel_shares

        b = vehicle.bodies
        spin = {"f": float(b["wheel_f"].inertia[1, 1]), "r": float(b["wheel_r"].inertia[1, 1])}
        shares = wheel_shares(vehicle.drive)[1]  # fl, fr, rl, rr
        cap = min(
            BENCH_HOLD_RATE * BRAKE_EPS * spin["f" if i < 2 else "r"] / shares[i] for i in range(4) if shares[i] > 0
        )
        parking_brake_torque = min(float(vehicle.drive.max_brake_torque), cap)
    posts = SweptSinePosts(
        amplitude=amplitude, f_start=f_start, f_end=f_end, duration=duration, wheels=wheels, constant=constant
    )
    opts = dict(kw.pop("driver_options", {}) or {})
    opts.setdefault("parking_brake", bool(parking_brake))
    held = opts["parking_brake"]
    if held:
        opts.setdefault("parking_brake_torque", float(parking_brake_torque))
    brake = (
        f"held on its parking brake ({opts['parking_brake_torque'] / 1e3:.1f} kN m, no drive)"
        if held
        else "free-rolling: no parking brake, the speed controller holds target speed 0"
    )
    # the posts are the test's input, not a model output: posts.displacement(t, wheel) is known
    # without a run (the validation's frequency responses read it from the maneuver)
    notes = [
        "vehicle stands; models add posts.displacement(t, wheel) to the road height under those wheels",
        (
            f"parking brake on: the driver applies {opts.get('parking_brake_torque', 0) / 1e3:.1f} kN m of brake "
            "torque and no drive while the target speed is 0 and the tractor stands, as a four-poster rig holds "
            "it (vehicle.drive.max_brake_torque capped where the smoothed brake law stays stable at the "
            "real-time model's default step; parking_brake_torque= to change); parking_brake=False for the "
            "free-rolling bench"
        )
        if held
        else (
            "parking brake off: only the speed controller (target speed 0) brakes; the tractor creeps "
            "on the shaking posts (~7 cm in 60 s)"
        ),
    ]
    kw.setdefault("event", (0.0, float(duration)))
    return Maneuver(
        "comfort-bench",
        f"posts under {', '.join(wheels)}: log sine sweep {f_start}-{f_end} Hz, "
        f"{amplitude} ({constant}) amplitude, {duration} s; tractor {brake}",
        FlatRoad(),
        0.0,
        duration,
        RIDE_CHANNELS,
        initial_speed=0.0,
        posts=posts,
        notes=notes,
        driver_options=opts,
        **kw,
    )


SLOPE_CHANNELS = (
    "axle_f.ltr",
    "axle_r.ltr",
    "chassis.roll",
    "chassis.ay",
    "chassis.yaw_rate",
    "chassis.vx",
    "driver.rack",
    "tire_fl.fz",
    "tire_fr.fz",
    "tire_rl.fz",
    "tire_rr.fz",
    "tire_fl.airborne",
    "tire_fr.airborne",
    "tire_rl.airborne",
    "tire_rr.airborne",
)

LOAD_CHANNELS = (
    "chassis.z",
    "chassis.pitch",
    "susp_fl.travel",
    "susp_fr.travel",
    "tire_fl.fz",
    "tire_fr.fz",
    "tire_rl.fz",
    "tire_rr.fz",
)


def _load_step(
    vehicle: Vehicle,
    mass: float = 600.0,
    x: float = 1.2,
    z: float = 0.7,
    t_on: float = 2.0,
    t_off: float = 40.0,
    ramp: float = 1.0,
    duration: float = 80.0,
    **kw: Any,
) -> Maneuver:
    """A front ballast (``mass`` [kg] at ``x`` [m] ahead of the front axle, height ``z``) set on the
    standing tractor at ``t_on`` and taken off at ``t_off``."""
    from .loads import LoadStep

    load = LoadStep(
        float(mass), (float(x), 0.0, float(z)), float(t_on), float(t_off), float(ramp), float(vehicle.geometry["g"])
    )
    kw.setdefault("event", (float(t_on), float(t_off) + float(ramp)))
    return Maneuver(
        "load-step",
        f"{mass:.0f} kg front ballast at x = {x} m set on at {t_on} s, off at {t_off} s",
        FlatRoad(),
        0.0,
        float(duration),
        LOAD_CHANNELS,
        initial_speed=0.0,
        load=load,
        notes=[
            "only the ballast's weight is applied (a force at its point), not its inertia; "
            "brakes hold the tractor (target speed 0)"
        ],
        **kw,
    )


def _open_loop(kind: str) -> Callable[..., Maneuver]:
    defaults = {"step": (15 * KMH, 6.0), "ramp": (10 * KMH, 14.0), "sine": (15 * KMH, 8.0)}

    def build(vehicle: Vehicle, speed: float | None = None, amplitude: float | None = None, **kw: Any) -> Maneuver:
        sp = _speed(f"{kind}-steer", defaults[kind][0] if speed is None else speed)
        stroke = float(vehicle.steering.stroke)
        amp = (stroke if kind == "ramp" else 0.25 * stroke) if amplitude is None else float(amplitude)
        if abs(amp) > stroke:
            raise InvalidValueError(
                f"maneuver '{kind}-steer'", "amplitude", amp, f"rack travel must be within the stroke +-{stroke} m"
            )
        opts = {k: kw.pop(k) for k in ("t0", "rise", "rate", "frequency", "cycles") if k in kw}
        st = Steer(kind, amp, **opts)
        dur = kw.pop("duration", defaults[kind][1])
        return Maneuver(
            f"{kind}-steer",
            f"open-loop rack {kind}, {amp * 1000:.0f} mm, at {sp / KMH:.1f} km/h",
            FlatRoad(),
            sp,
            dur,
            HANDLING_CHANNELS,
            initial_speed=sp,
            steering=st,
            **kw,
        )

    return build


#: the slope maneuvers' smooth road (a plane with its ramp) is sampled at this spacing [m] (bicubic
#: is exact on the plane; the ramp's quintic is represented to ~1e-6 m)
SLOPE_GRID_SPACING = 0.25


def _slope_road(base: Any, cross_deg: float, ramp_start: float, ramp_length: float, name: str) -> SlopedRoad:
    c = check_slope_deg(f"maneuver {name!r}", "cross", cross_deg)
    _positive(name, "ramp_length", ramp_length, "m")
    return SlopedRoad(base, 0.0, math.radians(c), ramp_start=float(ramp_start), ramp_length=float(ramp_length))


def _slope_turn(
    vehicle: Vehicle,
    speed: float = 2.5,
    speed_end: float = 9.0,
    accel: float = 0.45,
    radius: float = 20.0,
    cross: float = 15.0,
    ramp_start: float = 5.0,
    ramp_length: float = 15.0,
    level_behind: float = 10.0,
    **kw: Any,
) -> Maneuver:
    """A left-hand turn of ``radius`` [m] round the contour line of a conical hill (cross slope
    ``cross`` [deg], rising to the left, towards the centre) at a rising speed.

    Why a hill and not a plane: on a plane a circle climbs and descends ``2 radius tan(cross)``
    every lap (10.7 m at 20 m and 15 deg), the speed controller falls behind on the climbs, and the
    slope's direction turns against the vehicle (centre uphill, the critical case, only at the
    circle's lowest point) -- the load transfer swings once a lap.  Round the contour of a hill
    the centre of the turn is uphill all the way, the road stays at z = 0 on the path, and the
    centrifugal force and the downhill component of the weight both unload the inner, uphill
    (left) wheels: the LTR rises steadily towards -1 with the speed.

    The tractor starts on the contour at the origin heading +x at ``speed`` [m/s] on level ground
    (``level_behind`` [m] behind it, ``ramp_start`` [m] ahead); the slope ramps in over
    ``ramp_length`` [m] of arc (:class:`~offhighway.road.slope.HillRoad`).  The target speed rises
    at ``accel`` [m/s^2] from t = 0 to ``speed_end`` and holds; the run ends when the target
    speed's distance reaches the end of the full slope (2 m before its ramp-out)."""
    name = "slope-turn"
    v0, v1 = _speed(name, speed), _speed(name, speed_end)
    R = _positive(name, "radius", radius, "m")
    a = _positive(name, "accel", accel, "m/s^2")
    if v0 <= 0 or v1 <= 0:
        raise InvalidValueError(f"maneuver {name!r}", "speed", (v0, v1), "the turn needs speeds > 0 m/s")
    c = check_slope_deg(f"maneuver {name!r}", "cross", cross)
    from ..road.slope import hill

    road = hill(R, c, ramp_start=ramp_start, ramp_length=ramp_length, level_behind=level_behind)
    sp = SpeedRamp(v0, v1, a)
    s_end = road.metadata["full_slope_arc"][1] - 2.0
    if not s_end > road.metadata["full_slope_arc"][0]:
        raise InvalidValueError(
            f"maneuver {name!r}",
            "radius",
            R,
            "the contour is too short for the level start, the two ramps and a full-slope arc",
        )
    dur = kw.pop("duration", sp.time_at(s_end))
    # the cross slope ramping in under the front axle until it is full under the rear one
    kw.setdefault(
        "event",
        (
            sp.time_at(float(ramp_start)),
            sp.time_at(float(ramp_start) + float(ramp_length) + float(vehicle.geometry["w"])),
        ),
    )
    # a straight lead-in behind the start (over the level ground) keeps the driver's nearest point
    # there at the start -- the rear axle is nearer the lead-in than the lap's end; the arc stops
    # short of a full lap for the same reason
    lead = min(float(level_behind), 10.0)
    laps = min((s_end + 10.0) / (2 * math.pi * R), 1.0 - (lead + 2.0) / (2 * math.pi * R))
    path = circle_path(R, laps=laps, lead_in=lead, x0=-lead, run_out=30.0, name=f"contour circle R {R:g} m")
    return Maneuver(
        name,
        f"{R:g} m left-hand turn round a hill's contour, {c:g} deg cross slope, {v0:g} -> {v1:g} m/s at {a:g} m/s^2",
        road,
        sp,
        dur,
        SLOPE_CHANNELS,
        initial_speed=v0,
        path=path,
        road_spacing=(SLOPE_GRID_SPACING, SLOPE_GRID_SPACING),
        notes=[
            f"level start; the cross slope ramps in over the contour's arc "
            f"{float(ramp_start):g} ... {float(ramp_start) + float(ramp_length):g} m; centre of the "
            f"turn uphill all the way (the critical case: LTR -> -1, the uphill wheels unload); "
            f"target speed {v1:g} m/s from {sp.t1:.1f} s, the run ends at the full slope's end "
            f"(arc {s_end:.1f} m)"
        ],
        **kw,
    )


def _slope_bump(
    vehicle: Vehicle,
    speed: float = 10 * KMH,
    cross: float = 10.0,
    ramp_start: float = 5.0,
    ramp_length: float = 15.0,
    side: str = "left",
    shape: str = "half-sine",
    height: float = 0.08,
    length: float = 0.5,
    width: float = 0.6,
    x_bump: float = 30.0,
    **kw: Any,
) -> Maneuver:
    """Straight along the contour line of a ``cross`` [deg] cross slope (rising to the left, +y,
    ramped in over ``ramp_length`` [m] from ``ramp_start`` [m]) over a one-sided bump at ``x_bump``
    [m] under the ``side`` wheels (``"left"``: uphill, default; ``"right"``: downhill)."""
    name = "slope-bump"
    sp = _speed(name, speed)
    if float(x_bump) < float(ramp_start) + float(ramp_length):
        raise InvalidValueError(
            f"maneuver {name!r}",
            "x_bump",
            x_bump,
            f"the bump must lie beyond the ramp's end ({float(ramp_start) + float(ramp_length):g} m)",
        )
    base = make_bump(side=side, shape=shape, height=height, length=length, width=width, x0=x_bump, vehicle=vehicle)
    road = _slope_road(base, cross, ramp_start, ramp_length, name)
    w = float(vehicle.geometry["w"])
    dur = kw.pop("duration", (float(x_bump) + w + 10.0) / max(sp, 0.5))
    kw.setdefault("event", _passing(float(x_bump), float(x_bump) + float(length), w, sp))
    where = "uphill" if (side == "left") == (float(cross) > 0) else "downhill"
    return Maneuver(
        name,
        f"{shape} bump {height * 1000:.0f} mm x {length} m under the {side} ({where}) wheels on a "
        f"{cross:g} deg cross slope at {sp / KMH:.1f} km/h",
        road,
        sp,
        dur,
        SLOPE_CHANNELS,
        initial_speed=sp,
        path=straight(x0=-20.0, length=float(x_bump) + 60.0),
        notes=[
            f"level start, cross slope ramped in over x = {ramp_start:g} ... "
            f"{float(ramp_start) + float(ramp_length):g} m, along its contour line y = 0"
        ],
        **kw,
    )


_BUILDERS: dict[str, Callable[..., Maneuver | TiltTable]] = {
    "bump": _bump,
    "iso5008-smooth": _iso5008("smooth"),
    "iso5008-rough": _iso5008("rough"),
    "moose": _lane_change("moose"),
    "dlc": _lane_change("dlc"),
    "comfort-bench": _bench,
    "step-steer": _open_loop("step"),
    "ramp-steer": _open_loop("ramp"),
    "sine-steer": _open_loop("sine"),
    "load-step": _load_step,
    "slope-turn": _slope_turn,
    "slope-bump": _slope_bump,
    "tilt-table": tilt_table,
}
#: the standard tests that are no time history (a sequence of static equilibria)
STATIC_TESTS = ("tilt-table",)


def names() -> list[str]:
    """Names :func:`standard` knows."""
    return list(_BUILDERS)


#: options a builder passes on through ``**kw`` (not in its signature), by maneuver
_PASSED_ON = {f"{k}-steer": ("t0", "rise", "rate", "frequency", "cycles") for k in ("step", "ramp", "sine")}


def options(name: str) -> dict[str, object]:
    """The options ``standard(name, vehicle, **options)`` takes, name -> default (``None``: the
    maneuver's own, from the vehicle or its other options); ``duration`` [s] for every time history.
    Raises :class:`UnknownManeuverError` for an unknown name."""
    import inspect

    key = str(name).strip().lower()
    if key not in _BUILDERS:
        raise UnknownManeuverError("<argument>", "maneuver", name, f"known maneuvers: {', '.join(_BUILDERS)}")
    out: dict[str, object] = {}
    for p in list(inspect.signature(_BUILDERS[key]).parameters.values())[1:]:
        if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY):
            out[p.name] = None if p.default is p.empty else p.default
    steer = inspect.signature(Steer).parameters
    for k in _PASSED_ON.get(key, ()):
        out[k] = steer[k].default
    if not is_static_test(key):
        out.setdefault("duration", None)
    return out


def is_static_test(name: str) -> bool:
    """Whether the standard maneuver ``name`` is a static test (:data:`STATIC_TESTS`), not a time history."""
    return str(name).strip().lower() in STATIC_TESTS


def time_history_names() -> list[str]:
    """Names of the standard maneuvers that are time histories (``offhighway simulate``, an FMU's road)."""
    return [n for n in _BUILDERS if not is_static_test(n)]


def standard(name: str, vehicle: Vehicle | None = None, **overrides: Any) -> Maneuver | TiltTable:
    """The standard maneuver ``name`` for ``vehicle`` (default: the bundled tractor); the tilt table
    (:data:`STATIC_TESTS`) is a :class:`~offhighway.maneuvers.tilt_table.TiltTable`.

    ``overrides`` change its parameters (``speed`` [m/s], ``duration`` [s], bump
    ``height``/``length``/``side``/``shape``, bench ``amplitude``/``f_start``/``f_end``,
    ISO 5008 ``ordinates`` ...).  Raises :class:`UnknownManeuverError` for an unknown name
    and :class:`~offhighway.errors.InvalidValueError` for a bad value (negative speed ...).
    """
    key = str(name).strip().lower()
    if key not in _BUILDERS:
        import difflib

        close = difflib.get_close_matches(key, _BUILDERS, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise UnknownManeuverError("<argument>", "maneuver", name, f"known maneuvers: {', '.join(_BUILDERS)}{hint}")
    if vehicle is None:
        from ..vehicle import load_vehicle

        vehicle = load_vehicle()
    if "speed" in overrides and overrides["speed"] is not None:
        _speed(key, overrides["speed"])
    try:
        return _BUILDERS[key](vehicle, **overrides)
    except TypeError as exc:
        raise InvalidValueError(f"maneuver {key!r}", "overrides", sorted(overrides), str(exc)) from None


def describe(name: str, vehicle: Vehicle | None = None, **overrides: Any) -> dict[str, Any]:
    """JSON-ready summary of a standard maneuver."""
    return standard(name, vehicle, **overrides).to_dict()

"""The driver shared by both vehicle models: speed controller + path follower.

One implementation: :func:`driver_step` is a plain function of floats and
numpy arrays (:data:`driver_step_compiled` is its compiled form, the one the
real-time loop runs), and :class:`Driver` is the small stateful
object around it with ``reset()`` and ``command(t, state)``.

Longitudinal: PID on the speed error e = v_target - v [m/s] giving a wheel
torque demand T = Kp e + Ki int(e) + Kd de/dt (all wheels together, N m);
T > 0 is drive torque, limited by ``vehicle.drive.max_wheel_torque`` and by the
engine power, P r / max(v, v_min); T < 0 is brake torque, limited by
``max_brake_torque``.  Anti-windup by conditional integration: the integrator
stops while the output saturates in the direction of the error.  The
derivative acts on the measured speed (no kick on a target step) through a
first-order filter of time constant ``tau_d``.  The proportional term acts on
``b v_target - v`` (set-point weight b, default 0: I-P form).  The integrator
starts preloaded so that the first command is zero torque (bumpless start of a
run that begins at speed).  **Parking brake** (option ``parking_brake``, off by
default; on for the comfort bench): while the target speed is 0 and the tractor
stands (|v| <= ``stand_speed``, default :data:`STAND_SPEED` = 0.3 m/s) the driver
applies the full ``max_brake_torque`` and no drive torque, and holds its
integrator (a four-poster rig holds the tractor on its brakes; the speed
controller alone answers a creep of a few mm/s with a few N m).  Default gains from
the vehicle mass: Kp = m r / T_c, Ki = Kp / (4 T_c), T_c = 1.0 s: on a point mass
the closed loop is then critically damped (double pole at -1/(2 T_c)), and with
b = 0 there is no zero, so a speed step does not overshoot (98 % in ~12 s);
b > 0 speeds it up at the price of overshoot.

Lateral: pure pursuit (about the rear axle, found from the front-axle
reference point x, y, the yaw and the wheelbase) on a speed-scheduled preview point (look-ahead
L_d = L_0 + T_p v, default 2 m + 0.5 s * v; chosen so that a kinematic
bicycle with the tractor wheelbase keeps both axles inside the ISO 3888-2 lanes
at 15-25 km/h).  The target point is found on the
path at arc length s_near + L_d, s_near the nearest path point (searched
forward from the last one, so the driver never jumps back).  Road-wheel angle
delta = atan(2 l sin(alpha) / L_d), alpha = angle from the vehicle heading to the
target, l = wheelbase; rack travel = delta * rack_per_rad, limited to
``vehicle.steering.stroke`` and to the cylinder speed ``rack_rate`` [m/s].
Why pure pursuit: it is geometric (no tyre or mass model inside), so both
vehicle models get exactly the same law; with preview proportional to speed it
behaves like the human preview-point driver models used for closed-loop lane
changes (MacAdam-type single preview point) and stays stable at tractor speeds
on loose-ish tyres where Stanley's front-axle error feedback chatters; its one
tuning knob (preview time) has a physical meaning a test driver understands.
Sign conventions: ISO 8855, yaw positive counter-clockwise from +x, positive
delta steers left, positive rack travel = rod to the left = steer left (see
``vehicle.steering.axis``; flip ``rack_per_rad`` if your linkage is the other way).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Callable

import numpy as np

from .._numba import NO_REFCOUNT, njit
from .._typing import FloatArray
from ..errors import InvalidValueError

if TYPE_CHECKING:
    from ..vehicle.model import Vehicle
    from .path import Path
    from .standard import Maneuver

#: the follower's path is resampled to this vertex spacing [m] (its nearest-point search is by vertex)
PATH_SPACING = 0.05

# parameter vector layout (float64) -------------------------------------------
(
    P_KP,
    P_KI,
    P_KD,
    P_TAUD,
    P_TMAX,
    P_BMAX,
    P_POWER,
    P_RADIUS,
    P_VMIN,
    P_L0,
    P_TP,
    P_WB,
    P_RACKGAIN,
    P_STROKE,
    P_RACKRATE,
    P_OPENLOOP,
    P_BWEIGHT,
    P_PARK,
    P_VSTAND,
    P_PARKTQ,
) = range(20)
N_PARAMS = 20
#: the parking brake engages below this forward speed [m/s] (with a zero target speed)
STAND_SPEED = 0.3
# state vector layout
S_INT, S_VPREV, S_DFILT, S_TPREV, S_IDX, S_RACK, S_INIT = range(7)
N_STATE = 7
#: vertices searched ahead of the last nearest one (after the first call, which searches all)
PATH_WINDOW = 80


def driver_step(
    p: FloatArray,
    st: FloatArray,
    t: float,
    x: float,
    y: float,
    yaw: float,
    v: float,
    v_target: float,
    path_x: FloatArray,
    path_y: FloatArray,
    path_s: FloatArray,
    rack_open: float,
) -> tuple[float, float, float]:
    """One driver update.  Returns (rack [m], drive torque [N m] >= 0, brake torque [N m] >= 0).

    ``p``: parameter vector (see :meth:`Driver.params`), ``st``: state vector (updated in place),
    t [s], x, y [m], yaw [rad], v [m/s] forward speed, v_target [m/s]; path arrays [m]
    (unused when ``p[P_OPENLOOP]`` = 1, then ``rack_open`` [m] is the commanded rack travel).
    """
    first = st[S_INIT] == 0.0
    if first:
        st[S_VPREV] = v
        st[S_TPREV] = t
        st[S_INIT] = 1.0
        # bumpless start: preload the integrator so that the first command is zero torque
        # (a run that starts at speed is not braked by the I-P form's -Kp v term)
        if p[P_KI] > 0.0:
            st[S_INT] = p[P_KP] * (v - p[P_BWEIGHT] * v_target) / p[P_KI]
    dt = t - st[S_TPREV]
    if dt < 0.0:
        dt = 0.0
    # ---- longitudinal PID --------------------------------------------------
    e = v_target - v
    if dt > 0.0:
        dv = (v - st[S_VPREV]) / dt
        a = dt / (p[P_TAUD] + dt)
        st[S_DFILT] = st[S_DFILT] + a * (dv - st[S_DFILT])
    u_unsat = p[P_KP] * (p[P_BWEIGHT] * v_target - v) + p[P_KI] * st[S_INT] - p[P_KD] * st[S_DFILT]
    vv = v if v > p[P_VMIN] else p[P_VMIN]
    tmax = p[P_TMAX]
    tpow = p[P_POWER] * p[P_RADIUS] / vv
    if tpow < tmax:
        tmax = tpow
    u = u_unsat
    if u > tmax:
        u = tmax
    if u < -p[P_BMAX]:
        u = -p[P_BMAX]
    sat_hi = u_unsat > tmax and e > 0.0
    sat_lo = u_unsat < -p[P_BMAX] and e < 0.0
    # parking brake: target 0 and the tractor stands -> full brake, no drive, integrator held
    park = p[P_PARK] != 0.0 and v_target <= 0.0 and abs(v) <= p[P_VSTAND]
    if dt > 0.0 and not sat_hi and not sat_lo and not park:
        st[S_INT] += e * dt
    drive = u if u > 0.0 else 0.0
    brake = -u if u < 0.0 else 0.0
    if park:
        drive = 0.0
        brake = p[P_PARKTQ]
    # ---- lateral -------------------------------------------------------------
    if p[P_OPENLOOP] != 0.0:
        rack_cmd = rack_open
    else:
        # pure pursuit about the rear axle; (x, y) is the front-axle reference point
        x = x - p[P_WB] * math.cos(yaw)
        y = y - p[P_WB] * math.sin(yaw)
        n = path_x.shape[0]
        i0 = int(st[S_IDX])
        best = i0
        bd = 1e300
        # nearest vertex: the whole path at the first call, then a window ahead of the last one
        # (PATH_WINDOW vertices: far more than a driver period's travel on the 5 cm path)
        i_end = n if first else i0 + PATH_WINDOW
        if i_end > n:
            i_end = n
        for i in range(i0, i_end):
            d = (path_x[i] - x) ** 2 + (path_y[i] - y) ** 2
            if d < bd:
                bd = d
                best = i
        st[S_IDX] = best
        ld = p[P_L0] + p[P_TP] * (v if v > 0.0 else 0.0)
        s_t = path_s[best] + ld
        if s_t >= path_s[n - 1]:
            hx = path_x[n - 1] - path_x[n - 2]
            hy = path_y[n - 1] - path_y[n - 2]
            hn = math.sqrt(hx * hx + hy * hy)
            over = s_t - path_s[n - 1]
            tx = path_x[n - 1] + over * hx / hn
            ty = path_y[n - 1] + over * hy / hn
        else:
            # the segment [j, j + 1] holding s_t (path_s[best] <= s_t < path_s[n - 1])
            j = int(np.searchsorted(path_s, s_t, side="right")) - 1
            f = (s_t - path_s[j]) / (path_s[j + 1] - path_s[j])
            tx = path_x[j] + f * (path_x[j + 1] - path_x[j])
            ty = path_y[j] + f * (path_y[j + 1] - path_y[j])
        # the law takes sin(alpha) alone, periodic in alpha: the (unwrapped) yaw needs no wrapping
        alpha = math.atan2(ty - y, tx - x) - yaw
        dist = math.sqrt((tx - x) ** 2 + (ty - y) ** 2)
        if dist < 1e-6:
            dist = 1e-6
        delta = math.atan(2.0 * p[P_WB] * math.sin(alpha) / dist)
        rack_cmd = delta * p[P_RACKGAIN]
    if rack_cmd > p[P_STROKE]:
        rack_cmd = p[P_STROKE]
    if rack_cmd < -p[P_STROKE]:
        rack_cmd = -p[P_STROKE]
    step = p[P_RACKRATE] * dt
    if p[P_RACKRATE] > 0.0 and dt > 0.0:
        if rack_cmd > st[S_RACK] + step:
            rack_cmd = st[S_RACK] + step
        if rack_cmd < st[S_RACK] - step:
            rack_cmd = st[S_RACK] - step
    st[S_RACK] = rack_cmd
    st[S_VPREV] = v
    st[S_TPREV] = t
    return rack_cmd, drive, brake


#: :func:`driver_step` compiled (numba): what both vehicle models' compiled loops call
driver_step_compiled = njit(cache=True, **NO_REFCOUNT)(driver_step)


class Driver:
    """Speed controller + pure-pursuit path follower (or open-loop steering); see module doc.

    Parameters (SI): ``mass`` [kg] and ``wheel_radius`` [m] for the default gains;
    ``max_drive_torque``, ``max_brake_torque`` [N m] (all wheels); ``engine_power`` [W];
    ``wheelbase`` [m]; ``stroke`` [m] rack travel each way; ``rack_per_rad`` [m/rad]
    rack travel per rad of road-wheel angle; ``preview`` = (L_0 [m], T_p [s]);
    ``rack_rate`` [m/s] cylinder speed limit (0: none); ``parking_brake``: full brake
    torque, no drive, while the target speed is 0 and |v| <= ``stand_speed`` [m/s]; ``brake_hold``: the
    vehicle models' brakes hold a standing wheel statically up to their torque (the stick law
    :func:`offhighway.wheel.torques.hold_torque`, for a start at rest on a slope) instead of the
    smoothed sign, which lets a braked wheel creep under a torque; ``speed`` the target
    speed: a number [m/s] or a callable v(t); ``path`` a :class:`~offhighway.maneuvers.path.Path`
    or ``steering`` a callable rack(t) [m] (open loop).
    """

    def __init__(
        self,
        *,
        mass: float,
        wheel_radius: float,
        max_drive_torque: float,
        max_brake_torque: float,
        engine_power: float,
        wheelbase: float,
        stroke: float,
        rack_per_rad: float | None = None,
        max_wheel_angle: float = 0.70,
        speed: float | Callable[[float], float] = 0.0,
        path: Path | None = None,
        steering: Callable[[float], float] | None = None,
        kp: float | None = None,
        ki: float | None = None,
        kd: float = 0.0,
        tau_d: float = 0.05,
        speed_time_constant: float = 1.0,
        setpoint_weight: float = 0.0,
        preview: tuple[float, float] = (2.0, 0.5),
        rack_rate: float = 0.0,
        parking_brake: bool = False,
        stand_speed: float = STAND_SPEED,
        parking_brake_torque: float | None = None,
        brake_hold: bool = False,
    ) -> None:
        src = "Driver"
        for nm, val in (
            ("mass", mass),
            ("wheel_radius", wheel_radius),
            ("max_drive_torque", max_drive_torque),
            ("max_brake_torque", max_brake_torque),
            ("engine_power", engine_power),
            ("wheelbase", wheelbase),
            ("stroke", stroke),
        ):
            if not (val > 0 and math.isfinite(val)):
                raise InvalidValueError(src, nm, val, "must be a finite value > 0 (SI)")
        if not (stand_speed >= 0 and math.isfinite(stand_speed)):
            raise InvalidValueError(src, "stand_speed", stand_speed, "must be a finite speed >= 0 m/s")
        if not callable(speed) and (not math.isfinite(speed) or speed < 0):
            raise InvalidValueError(src, "speed", speed, "target speed must be >= 0 m/s")
        tc = float(speed_time_constant)
        kp = mass * wheel_radius / tc if kp is None else kp
        ki = kp / (4.0 * tc) if ki is None else ki
        if rack_per_rad is None:
            rack_per_rad = stroke / max_wheel_angle
        self.speed, self.path, self.steering = speed, path, steering
        p = np.zeros(N_PARAMS)
        p[P_KP], p[P_KI], p[P_KD], p[P_TAUD] = kp, ki, kd, tau_d
        p[P_TMAX], p[P_BMAX], p[P_POWER], p[P_RADIUS] = max_drive_torque, max_brake_torque, engine_power, wheel_radius
        p[P_VMIN], p[P_L0], p[P_TP], p[P_WB] = 0.5, preview[0], preview[1], wheelbase
        p[P_RACKGAIN], p[P_STROKE], p[P_RACKRATE] = rack_per_rad, stroke, rack_rate
        p[P_OPENLOOP] = 1.0 if path is None else 0.0
        p[P_BWEIGHT] = setpoint_weight
        park_torque = max_brake_torque if parking_brake_torque is None else float(parking_brake_torque)
        if parking_brake and not (0 < park_torque <= max_brake_torque):
            raise InvalidValueError(
                src,
                "parking_brake_torque",
                parking_brake_torque,
                f"must be > 0 and <= max_brake_torque = {max_brake_torque} N m",
            )
        p[P_PARK], p[P_VSTAND], p[P_PARKTQ] = (1.0 if parking_brake else 0.0), stand_speed, park_torque
        self.parking_brake = bool(parking_brake)
        # read by the vehicle models, not by the driver's step: their brakes then follow the static
        # hold law (wheel/torques.py: hold_torque) instead of the smoothed sign
        self.brake_hold = bool(brake_hold)
        self.p = p
        if path is not None:
            # the follower searches the nearest path *vertex*: resample to <= PATH_SPACING
            n = max(int(np.ceil(path.s[-1] / PATH_SPACING)) + 1, path.s.size)
            s_new = np.linspace(0.0, path.s[-1], n)
            self._px, self._py = np.interp(s_new, path.s, path.x), np.interp(s_new, path.s, path.y)
            self._ps = s_new
        else:
            self._px = self._py = self._ps = np.zeros(2)
        self.state = np.zeros(N_STATE)

    @classmethod
    def for_vehicle(cls, vehicle: Vehicle, maneuver: Maneuver | None = None, **kw: Any) -> "Driver":
        """A driver with limits from ``vehicle`` (drive, steering, geometry) and, if given,
        the target speed, path or open-loop steering of ``maneuver``."""
        d = vehicle.drive
        radius = float(getattr(vehicle, "rear_wheel_center_z", 0.88))
        args: dict[str, Any] = dict(
            mass=float(vehicle.total_mass),
            wheel_radius=radius,
            max_drive_torque=d.max_wheel_torque,
            max_brake_torque=d.max_brake_torque,
            engine_power=d.engine_power,
            wheelbase=float(vehicle.geometry["w"]),
            stroke=float(vehicle.steering.stroke),
        )
        if maneuver is not None:
            args.update(speed=maneuver.speed, path=maneuver.path, steering=maneuver.steering)
            args.update(maneuver.driver_options)
        args.update(kw)
        return cls(**args)

    def params(self) -> np.ndarray:
        """The parameter vector passed to :func:`driver_step`."""
        return self.p

    @property
    def path_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The path the follower searches, resampled to vertices at most ``PATH_SPACING`` apart:
        ``(x [m], y [m], arc length [m])`` (zeros of two for open-loop steering); the driver's own
        arrays, set once, passed to :func:`driver_step`."""
        return self._px, self._py, self._ps

    def reset(self) -> None:
        """Forget the integrator, filters, path index and last rack position."""
        self.state[:] = 0.0

    def target_speed(self, t: float) -> float:
        return float(self.speed(t)) if callable(self.speed) else float(self.speed)

    def command(self, t: float, state: Any) -> tuple[float, float, float]:
        """(rack [m], drive torque [N m], brake torque [N m]) at time t [s].

        ``state``: a mapping or object with ``x``, ``y`` [m], ``yaw`` [rad], ``v`` [m/s]
        (forward speed), or a sequence (x, y, yaw, v)."""
        if isinstance(state, dict):
            x, y, yaw, v = state["x"], state["y"], state["yaw"], state["v"]
        elif hasattr(state, "yaw"):
            x, y, yaw, v = state.x, state.y, state.yaw, state.v
        else:
            x, y, yaw, v = state
        rack_open = float(self.steering(t)) if self.steering is not None else 0.0
        r, dr, br = driver_step(
            self.p,
            self.state,
            float(t),
            float(x),
            float(y),
            float(yaw),
            float(v),
            self.target_speed(t),
            self._px,
            self._py,
            self._ps,
            rack_open,
        )
        return float(r), float(dr), float(br)

"""One real-time run object: prepare once, then step, advance, read outputs, get and set the state.

:class:`RealtimeRun` is the only caller of the compiled loop (:mod:`.stepper`): single runs
(:func:`~offhighway.realtime.simulate_rt`), batch runs, paced runs, the SciPy reference, the
stability analyser and the FMU (:mod:`offhighway.fmu`, through the host-input mode:
``inputs="host"``, :meth:`RealtimeRun.set_host_inputs`) all go through it.  Preparation, once per run object:

1. the maneuver's input schedule (:func:`offhighway.maneuvers.schedule.input_schedule`);
2. the packed model (:func:`prepare`: the road sampled over the driven corridor, the K&C tables,
   lumped masses, tyres) unless a prepared ``setup`` is passed in;
3. the shared driver with the K&C steering gain;
4. the static state at rest (Newton on the heave, roll, pitch and travel accelerations,
   :func:`.rest.static_state`; standing on brakes that hold, the held equilibrium of
   :mod:`.statics`), then the initial speed (chassis moving, wheels rolling at their effective radius).

The divergence and oscillation guards are inside the compiled step, so every way of running
has them; a run that trips one raises :class:`StepDivergedError` (or a
:class:`~offhighway.errors.SimulationError` for a wheel leaving the road grid) naming the time.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..channels import has_strut, standard_channels
from ..errors import InvalidValueError, KinematicRangeError, OffRoadError, SimulationError
from ..maneuvers.corridor import road_grid
from ..maneuvers.schedule import InputSchedule, input_schedule
from ..maneuvers.setup import make_driver
from ..result import Result
from ..tire.coefficients import INDEX as TYRE_INDEX
from ..tire.limits import summary as limits_summary
from ..vehicle.provenance import run_provenance
from ..maneuvers.driver import P_PARKTQ
from ..wheel.tire_on_road import effective_radius
from ..wheel.torques import HOLD_RATE
from .integrators import DEFAULT_METHOD, DEFAULT_STEP, integrator
from .layout import (
    P_BRAKE_HOLD,
    N_HOST_INPUTS,
    N_SCALARS,
    P_KC_EXTRAP,
    P_LOAD_PT,
    P_TX,
    P_TY_N,
    P_TY_OFF,
    P_U_BRAKE,
    P_U_DRIVE,
    P_U_HOLD,
    P_U_HOST,
    P_U_NEXT_HOLD,
    P_U_PENDING,
    P_U_RACK_CMD,
    STATE_NAMES,
    X_ANG,
    X_KAP,
    X_S,
    X_VEL,
    X_W,
    n_states,
)
from .model import evaluate, rhs, rotation
from .outputs import COLUMN, N_OUT, O_LIMITS, TYRE_FZ
from .params import build
from .prep_cache import PARAMETER_ARRAYS
from .rest import level_pose as level_pose, static_state as static_state
from .stepper import (
    A_DRV_ST,
    STATUS_DIVERGED,
    STATUS_OFF_ROAD,
    STATUS_OFF_TABLES,
    STATUS_OK,
    STATUS_OSCILLATING,
    RunArrays,
    advance_host,
    advance_n,
    integrate,
    new_guard,
    new_work,
    outputs_at,
    put_host_inputs,
    set_inputs,
    step_into,
    step_row,
    violations,
)

#: default output sample period [s] (a multiple of the step; the step itself when coarser)
OUTPUT_PERIOD = 2e-3
#: where a run's inputs come from: the maneuver's driver and input schedule, or a host
INPUT_MODES = ("driver", "host")
#: largest |road height| [m] a host may put under a wheel (beyond: an error, not a road)
MAX_HOST_ROAD = 1.0


def prepare(vehicle, maneuver, kc=None, combined: bool = True, road_dx: float | None = None):
    """Sample the road and pack the model for ``maneuver`` (reusable across runs of it)."""
    grid = road_grid(vehicle, maneuver, dx=road_dx)
    setup = build(vehicle, grid, kc=kc, combined=combined)
    setup.road_name = grid.name
    return setup


def set_rolling_speed(x, setup, v0: float) -> None:
    """Chassis moving at ``v0`` [m/s] horizontally along its heading -- in chassis axes, so a
    chassis pitched or rolled at rest (a ballasted tractor sits nose down) does not move into the
    ground -- and the wheels rolling at their effective radius (in place)."""
    if v0 == 0:
        return
    R = rotation(x[X_ANG], x[X_ANG + 1], x[X_ANG + 2])
    yaw = x[X_ANG + 2]
    x[X_VEL : X_VEL + 3] = R.T @ np.array([v0 * math.cos(yaw), v0 * math.sin(yaw), 0.0])
    out = np.zeros(N_OUT)
    evaluate(0.0, x, setup.p, out, True, np.zeros(8))
    for i, tire in enumerate(setup.tires.values()):
        fz = out[TYRE_FZ[i]]
        defl = float(tire.static_deflection(max(fz, 0.0)))
        x[X_W + i] = v0 / effective_radius(setup.p[P_TX + 8 * i : P_TX + 8 * i + 8], defl)


def kc_excursions(setup, states) -> dict:
    """Per front wheel, how far [m] its travel went beyond the K&C tables in ``states`` (0: never)."""
    lo, hi = float(setup.kc.travel[0]), float(setup.kc.travel[-1])
    s = np.asarray(states)[:, X_S : X_S + 2]
    return {tag: float(max(0.0, s[:, i].max() - hi, lo - s[:, i].min())) for i, tag in enumerate(("fl", "fr"))}


def kinematic_range_error(setup, x, t) -> KinematicRangeError:
    """The typed error of a front travel in ``x`` beyond the K&C tables of ``setup`` at time ``t``."""
    kc = setup.kc
    lo, hi = float(kc.travel[0]), float(kc.travel[-1])
    side = 0 if not lo <= x[X_S] <= hi else 1
    wheel = ("front-left", "front-right")[side]
    return KinematicRangeError(
        f"real-time model: the {wheel} wheel's travel {x[X_S + side]:+.4f} m left the K&C tables' range "
        f"[{lo:+.3f}, {hi:+.3f}] m at t = {t:.4f} s (its stops are at {setup.info['stops'].rebound_travel:+.3f} / "
        f"{setup.info['stops'].bump_travel:+.3f} m): the wheel went through a stop and past the tables' margin "
        "(docs/realtime.md, End stops)"
    )


class StepDivergedError(SimulationError):
    """The fixed-step integration diverged: names the time, the step and the state out of bounds."""

    def __init__(self, t, step, method, x, state_index=None, oscillating=False):
        if state_index is None:
            ratios = violations(np.asarray(x, dtype=float))
            state_index = max(ratios, key=ratios.get) if ratios else int(np.argmax(np.abs(x)))
        worst = int(state_index)
        self.time, self.step, self.method, self.state = t, step, method, STATE_NAMES[worst]
        self.state_index = worst
        #: True: the state oscillates at the step rate; False: it left its bounds
        self.oscillating = bool(oscillating)
        what = (
            "oscillates at the step rate (an unstable mode held bounded by the tyre's saturation)"
            if oscillating
            else "is out of bounds"
        )
        super().__init__(
            f"real-time model diverged at t = {t:.4f} s with method {method!r} and step {step:g} s; "
            f"the state '{STATE_NAMES[worst]}' {what} (value {float(x[worst])!r}). "
            "Use a smaller step, or see `offhighway stability` for the largest stable step "
            "and the mode that limits it."
        )


def _host_value(name: str, value, bound: float | None = None, unit: str = "N m", low: float | None = None) -> float:
    """A host input as a float: finite, within +-``bound`` (if given) and >= ``low`` (if given), else
    an :class:`~offhighway.errors.InvalidValueError` naming it."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InvalidValueError("<host input>", name, value, "must be a number") from None
    if not math.isfinite(v):
        raise InvalidValueError("<host input>", name, value, "must be finite")
    if bound is not None and abs(v) > bound:
        raise InvalidValueError("<host input>", name, value, f"must be within +-{bound:g} {unit}")
    if low is not None and v < low:
        raise InvalidValueError("<host input>", name, value, f"must be >= {low:g} {unit}")
    return v


def _oscillating_state(states, x_end):
    """Index of the transient-slip state whose last recorded increments alternate most."""
    hist = np.vstack([states[-40:], x_end[None, :]])[:, X_KAP : X_KAP + 8]
    d = np.diff(hist, axis=0)
    alternations = np.sum((d[1:] * d[:-1] < 0) & (np.abs(d[1:]) > 1e-3), axis=0)
    return X_KAP + int(np.argmax(alternations))


_WHEEL_TAGS = ("fl", "fr", "rl", "rr")


def _limit_slots(p) -> list[int]:
    """Where each wheel's ``LIMIT`` switch sits in the packed model ``p`` (fl, fr, rl, rr)."""
    ty_n, ty_off = int(p[P_TY_N]), int(p[P_TY_OFF])
    return [ty_off + i * ty_n + TYRE_INDEX["LIMIT"] for i in range(4)]


def set_tire_limits(p, on: bool) -> None:
    """Switch the four tyres' validity-range limiting of the packed model ``p`` on or off (in place)."""
    for i in _limit_slots(p):
        p[i] = 1.0 if on else 0.0


def tire_limits_meta(outs, p=None) -> dict:
    """``meta["tire_limits"]`` from the output rows ``outs``: per wheel how many samples had each
    MF input outside the tyre file's validity ranges (:func:`offhighway.tire.limits.summary`);
    ``p``: the packed model, for whether the tyres limited them (``applied``)."""
    outs = np.asarray(outs)
    masks = {w: outs[:, O_LIMITS + i] for i, w in enumerate(_WHEEL_TAGS)}
    applied = None if p is None else {w: p[j] != 0.0 for w, j in zip(_WHEEL_TAGS, _limit_slots(p))}
    return limits_summary(masks, applied)


def result_from(outs, times, schedule: InputSchedule, meta: dict, strut: bool = False, p=None) -> Result:
    """A Result of the standard channels (with ``strut``: those of a vehicle with struts) from the
    compiled loop's output rows; ``meta`` gains ``"tire_limits"`` (:func:`tire_limits_meta`, with
    ``p`` the packed model run)."""
    units = standard_channels(strut=strut)
    names = list(units)
    ch = {name: outs[:, COLUMN[name]].copy() for name in names[:-1]}
    ch["driver.speed_target"] = np.interp(times, schedule.t_ctrl, schedule.v_target)
    meta["tire_limits"] = tire_limits_meta(outs, p)
    return Result(np.asarray(times, dtype=float).copy(), ch, {n: units[n] for n in names}, meta)


class RealtimeRun:
    """A maneuver on the real-time model of a vehicle, prepared once.

    ``method``: a name of :data:`~offhighway.realtime.integrators.INTEGRATORS`; ``step`` [s] (the
    driver is sampled every round(10 ms / step) steps); ``duration`` [s] (default the
    maneuver's); ``output_period`` [s] of the recorded outputs; ``setup``: a packed model from
    :func:`prepare` to reuse (else prepared here with ``kc``, ``combined``, ``road_dx``);
    ``limit_inputs``: limit the tyres' MF inputs to their files' validity ranges (True) or
    evaluate the raw fits (False); None: each tyre's own :attr:`~offhighway.tire.Tire.limit_inputs`
    (default True).  The result's ``meta["tire_limits"]`` counts, per wheel, the output samples
    with an input outside its range.

    State: :attr:`k` (steps taken), :attr:`t` [s], :attr:`x` (the 28 states, 34 with
    hydro-pneumatic struts: :attr:`state_names`), :attr:`p` (the parameter array with the
    inputs of the last step); :meth:`reset` goes back to the prepared initial state.

    ``inputs="host"``: the **host-input mode** (an FMU, a test bench): the maneuver still gives
    the road grid, the start and the initial speed, but its driver and input schedule (speed
    targets, open-loop steering, posts, external load) are not used.  Instead the host calls
    :meth:`set_host_inputs` (rack, drive and brake torque, road heights under the wheels) and then
    steps (:meth:`advance`, :meth:`step`, :meth:`step_n`) through the same compiled step with the
    same guards.  The host's values are taken at the next step as the driver's samples are: the
    torques held, the rack and the road heights reached by a first-order hold over ``hold``
    seconds.  Fed the driver's own commands (:meth:`driver_inputs`) at its samples, a host run
    reproduces the driven run bit for bit.
    """

    def __init__(
        self,
        vehicle,
        maneuver,
        *,
        method: str = DEFAULT_METHOD,
        step: float = DEFAULT_STEP,
        duration: float | None = None,
        output_period: float | None = None,
        kc=None,
        combined: bool = True,
        road_dx: float | None = None,
        setup=None,
        kc_extrapolation: bool = False,
        limit_inputs: bool | None = None,
        inputs: str = "driver",
    ):
        t0 = time.perf_counter()
        if inputs not in INPUT_MODES:
            raise InvalidValueError("<argument>", "inputs", inputs, f"one of {', '.join(INPUT_MODES)}")
        self.inputs = inputs
        self.vehicle, self.maneuver = vehicle, maneuver
        self.integrator = integrator(method)
        self.method = method
        self.schedule = input_schedule(maneuver, step, duration, output_period, OUTPUT_PERIOD)
        self.step_size = self.schedule.step
        self.setup = prepare(vehicle, maneuver, kc=kc, combined=combined, road_dx=road_dx) if setup is None else setup
        self.driver = make_driver(vehicle, maneuver, kc=self.setup.kc)
        self.n_states = n_states(self.setup.p)
        self.state_names = tuple(STATE_NAMES[: self.n_states])
        # a run that starts standing on brakes that hold starts from the held equilibrium (the
        # horizontal tyre forces that hold it on a slope, :mod:`.statics`)
        self.held = bool(getattr(self.driver, "brake_hold", False)) and maneuver.initial_speed == 0.0
        self.static = None
        if self.held:
            from .statics import held_static_state

            self.static = held_static_state(self.setup, *maneuver.start, float(self.driver.p[P_PARKTQ]))
            self.x0 = self.static.x.copy()
        else:
            self.x0 = static_state(self.setup, *maneuver.start)
        set_rolling_speed(self.x0, self.setup, maneuver.initial_speed)
        kb, ws = new_work(self.n_states)
        self.prep_s = time.perf_counter() - t0
        # the run's parameter array; the run writes only the inputs' scalar slots of it, so a
        # reset restores those.  A model prepared here belongs to this run alone and is stepped in
        # place (its scalars are put back at the end of run()); a model passed in may be shared,
        # so the run steps a copy (the tables and the road grid behind them can be tens of MB: the
        # copy goes into a pooled array the process has touched before)
        self._owns_setup = setup is None
        self._setup_scalars = self.setup.p[:N_SCALARS].copy()
        self.p = self.setup.p if self._owns_setup else PARAMETER_ARRAYS.copy(self.setup.p)
        if limit_inputs is not None:
            set_tire_limits(self.p, limit_inputs)
        self._scalars0 = self._setup_scalars.copy()
        self.kc_extrapolation = bool(kc_extrapolation)
        self._scalars0[P_KC_EXTRAP] = 1.0 if self.kc_extrapolation else 0.0
        self._scalars0[P_BRAKE_HOLD] = HOLD_RATE if getattr(self.driver, "brake_hold", False) else 0.0
        load = getattr(maneuver, "load", None)
        if load is not None:  # the load's point from the chassis CoG (body axes)
            self._scalars0[P_LOAD_PT : P_LOAD_PT + 3] = np.asarray(load.point, dtype=float) - self.setup.chassis_cog
        self._u = np.zeros(N_HOST_INPUTS)
        if inputs == "host":
            # the host mode's flag, and zero inputs waiting for step 0 (held over a driver period)
            self._scalars0[P_U_HOST] = 1.0
            self._scalars0[P_U_HOLD] = self._scalars0[P_U_NEXT_HOLD] = self.schedule.ctrl_period
            self._scalars0[P_U_PENDING] = 1.0
        s, d = self.schedule, self.driver
        path_x, path_y, path_s = d.path_arrays
        osc_last, osc_count = new_guard()
        self.arrays = RunArrays(
            x=self.x0.copy(),
            xn=np.empty_like(self.x0),
            p=self.p,
            tab=self.integrator.packed(),
            h=self.step_size,
            ctrl_every=s.ctrl_every,
            drv_p=d.p,
            drv_st=d.state.copy(),
            path_x=path_x,
            path_y=path_y,
            path_s=path_s,
            v_target=s.v_target,
            rack_open=s.rack_open,
            posts=s.posts,
            posts_dt=s.posts_dt,
            kb=kb,
            ws=ws,
            row=np.zeros(N_OUT),
            aux=np.zeros(8),
            osc_last=osc_last,
            osc_count=osc_count,
        )
        # what the compiled kernels take: a plain tuple (see RunArrays)
        self._a = tuple(self.arrays)
        self.reset()

    # ------------------------------------------------------------------ state
    @property
    def x(self) -> np.ndarray:
        """The current state (:attr:`n_states` floats, SI; the run's own buffer, changed in place)."""
        return self.arrays.x

    def reset(self) -> None:
        """Back to the prepared initial state at t = 0 (driver and guards reset), in place: the
        run's arrays stay the same objects."""
        a = self.arrays
        self.k = 0
        a.x[:] = self.x0
        self.p[:N_SCALARS] = self._scalars0
        self.driver.reset()
        a.drv_st[:] = self.driver.state
        a.osc_last[:] = 0.0
        a.osc_count[:] = 0

    @property
    def t(self) -> float:
        """Time [s] of the current state."""
        return self.k * self.step_size

    @property
    def n_steps(self) -> int:
        """Steps of the whole run."""
        return self.schedule.n_steps

    @property
    def rack_per_rad(self) -> float:
        """The K&C steering gain [m/rad]: rack travel per radian of mean road-wheel steer angle (left
        +) at zero travel, the driver's (:func:`offhighway.maneuvers.setup.rack_per_rad`)."""
        from ..maneuvers.driver import P_RACKGAIN

        return float(self.driver.p[P_RACKGAIN])

    @property
    def rack_stroke(self) -> float:
        """The rack's travel each way [m] (``vehicle.steering.stroke``)."""
        return float(self.vehicle.steering.stroke)

    def get_state(self) -> np.ndarray:
        """A copy of the current state (:attr:`n_states` floats, SI)."""
        return self.x.copy()

    def set_state(self, x) -> None:
        """Replace the current state (the time, the driver and the inputs carry on)."""
        x = np.asarray(x, dtype=float)
        n = self.n_states
        if x.shape != (n,) or not np.all(np.isfinite(x)):
            raise InvalidValueError(
                "<argument>",
                "state",
                x.shape if x.shape != (n,) else "non-finite",
                f"need {n} finite values in the order of state_names",
            )
        self.x[:] = x

    # ------------------------------------------------------------------ host inputs
    def set_host_inputs(
        self, rack: float = 0.0, drive: float = 0.0, brake: float = 0.0, road=None, *, hold: float | None = None
    ) -> None:
        """The host's inputs for the next steps (host-input mode only), taken at the next step.

        ``rack`` [m]: rack travel, left + (steers left; ``vehicle.steering.axis``), within
        +-:attr:`rack_stroke`: where the rack is ``hold`` seconds after the next step starts,
        reached linearly (a first-order hold, as the driver's rack; at step 0 the rack starts
        there).  A road-wheel angle [rad] converts through :attr:`rack_per_rad`.
        ``drive`` [N m]: drive torque of all wheels together, split by the vehicle's
        ``drive`` section (positive drives forward, negative brakes through the driveline),
        ``brake`` [N m] >= 0: brake torque of all wheels together (it opposes each wheel's spin,
        :mod:`offhighway.wheel.torques`); both held until the next call.  ``road``: the road
        heights [m] (up +) under fl, fr, rl, rr added to the prepared road grid's (the comfort
        bench's post mechanism; None: zeros), within +-:data:`MAX_HOST_ROAD`, reached by the same
        first-order hold (at step 0 they start there).  ``hold`` [s]: the hold period, at least
        one step (default: the driver period,
        :attr:`InputSchedule.ctrl_period <offhighway.maneuvers.schedule.InputSchedule>`).

        Raises :class:`~offhighway.errors.InvalidValueError` naming the input for a non-finite
        value, a rack beyond the stroke, a negative brake torque or a road beyond the bound."""
        u = self.host_vector(rack, drive, brake, road, hold=hold)
        put_host_inputs(self.p, u)

    def host_vector(
        self, rack: float = 0.0, drive: float = 0.0, brake: float = 0.0, road=None, *, hold: float | None = None
    ) -> np.ndarray:
        """The checked inputs of :meth:`set_host_inputs` as the vector the compiled step takes
        (:data:`~.layout.N_HOST_INPUTS` floats: rack, drive, brake, road fl..rr, hold; the run's
        own buffer, overwritten by the next call)."""
        if self.inputs != "host":
            raise InvalidValueError(
                "<argument>", "inputs", self.inputs, "host inputs need a run made with inputs='host'"
            )
        u = self._u
        u[0] = _host_value("rack", rack, self.rack_stroke, "m")
        u[1] = _host_value("drive", drive)
        u[2] = _host_value("brake", brake, low=0.0)
        if road is None:
            u[3:7] = 0.0
        else:
            z = np.asarray(road, dtype=float)
            if z.shape != (4,):
                raise InvalidValueError("<host input>", "road", road, "four heights [m] under fl, fr, rl, rr")
            for i, w in enumerate(_WHEEL_TAGS):
                u[3 + i] = _host_value(f"road.{w}", z[i], MAX_HOST_ROAD, "m")
        u[7] = (
            self.schedule.ctrl_period
            if hold is None
            else _host_value("hold", hold, low=self.step_size * (1 - 1e-9), unit="s")
        )
        return u

    def host_step(self, u, n: int) -> np.ndarray:
        """The host vector ``u`` (from :meth:`host_vector`, or built and checked by the caller the
        same way), ``n`` steps recording nothing, and the outputs at the state reached with the
        inputs held, in one compiled call: the lean path of a host's communication step.  Returns
        those outputs (the run's own row: the next call or step overwrites it; equal to
        :meth:`outputs` while the host sets no new inputs, but for the struts' levelling, which is
        sampled at the next step).  Raises as :meth:`advance`."""
        status, k = advance_host(u, self.k, n, self._a)
        if status != STATUS_OK:
            self.k = k + 1
            self._raise(status, k, np.empty((0, self.n_states)))
        self.k = k
        return self.arrays.row

    def driver_inputs(self) -> tuple[float, float, float]:
        """The inputs the driver has set at its last sample: ``(rack command [m], drive torque
        [N m], brake torque [N m])`` -- what a host gives :meth:`set_host_inputs` (with
        ``hold`` the driver period) at that step to reproduce this run."""
        return float(self.p[P_U_RACK_CMD]), float(self.p[P_U_DRIVE]), float(self.p[P_U_BRAKE])

    # ------------------------------------------------------------------ stepping
    def advance(self, n: int, *, every: int | None = None):
        """Take ``n`` steps; returns ``(outputs [m, N_OUT], times [m], states [m, n_states])`` at the steps
        ``k`` (from the current one) with ``k % every == 0`` (default the schedule's output
        period).  Raises on divergence, oscillation or a wheel off the road grid."""
        return self._advance(n, every, 0)

    def _advance(self, n, every, spare_rows):
        """:meth:`advance` into arrays with ``spare_rows`` more rows (the caller fills them)."""
        n = int(n)
        if n < 0:
            raise InvalidValueError("<argument>", "n", n, "a number of steps >= 0")
        out_every = self.schedule.out_every if every is None else max(1, int(every))
        k0 = self.k
        m = (k0 + n - 1) // out_every - (k0 - 1) // out_every if n > 0 else 0
        outs = np.zeros((m + spare_rows, N_OUT))
        times = np.zeros(m + spare_rows)
        states = np.zeros((m + spare_rows, self.n_states))
        j, status, k = integrate(k0, n, out_every, self._a, outs, times, states)
        if status != STATUS_OK:
            self.k = k + 1
            try:
                self._raise(status, k, states[:j])
            except SimulationError as exc:
                exc.partial = (outs[:j], times[:j], states[:j])  # what the run recorded before
                raise
        self.k = k
        if spare_rows:
            return outs, times, states
        return outs[:j], times[:j], states[:j]

    def step(self) -> np.ndarray:
        """One step; returns the output channels at the step's start (a copy of the row).  The
        lean path of a paced run: one compiled call, nothing allocated but the returned row."""
        status = step_row(self.k, self._a)
        self.k += 1
        if status != STATUS_OK:
            self._raise(status, self.k - 1, np.empty((0, self.n_states)))
        return self.arrays.row.copy()

    def step_n(self, n: int) -> None:
        """Take ``n`` steps recording nothing: the lean path of a host's communication step (one
        compiled call).  Raises as :meth:`advance`; :meth:`outputs` gives the outputs after."""
        status, k = advance_n(self.k, n, self._a)
        if status != STATUS_OK:
            self.k = k + 1
            self._raise(status, k, np.empty((0, self.n_states)))
        self.k = k

    def step_into(self, outs, i: int) -> None:
        """One step, its outputs at the step's start written to ``outs[i]`` (``outs``: a C-ordered
        float array of rows of :data:`~.outputs.N_OUT`): the lean path of a paced run, one compiled
        call and nothing allocated."""
        status = step_into(self.k, self._a, outs, i)
        self.k += 1
        if status != STATUS_OK:
            self._raise(status, self.k - 1, np.empty((0, self.n_states)))

    def outputs(self) -> np.ndarray:
        """The output channels at the current state (the driver sampled here, as the next step
        would; in the host-input mode the host's waiting inputs taken here; it does not move the
        run on)."""
        return self.outputs_row().copy()

    def outputs_row(self) -> np.ndarray:
        """:meth:`outputs` into the run's own row (no copy: the next call or step overwrites it)."""
        inputs = self.p[:N_SCALARS].copy()  # the inputs live in the scalar slots: restore them after
        outputs_at(self.k, self._a[A_DRV_ST].copy(), self._a)
        self.p[:N_SCALARS] = inputs
        return self.arrays.row

    def rhs(self, t: float, x) -> np.ndarray:
        """The state derivative at ``(t, x)`` with the inputs now in :attr:`p`."""
        return rhs(t, np.asarray(x, dtype=float), self.p)

    def sample_driver(self) -> None:
        """Sample the driver at the current state and step (as a fixed-step run does at a
        driver sample) and set its commands in :attr:`p`."""
        set_inputs(self.k, self.x, self._a[A_DRV_ST], self._a)

    def fail(self, status: int, k: int) -> None:
        """Raise the error of a compiled step that returned ``status`` (nonzero) at step ``k``,
        called from outside the run object (an FMU's native step): the run is left after ``k``, as
        the run's own stepping calls leave it."""
        self.k = int(k) + 1
        self._raise(int(status), int(k), np.empty((0, self.n_states)))

    def _raise(self, status, k, states):
        h, method = self.step_size, self.method
        if status == STATUS_OFF_ROAD:
            raise OffRoadError(
                f"real-time model: a wheel left the road grid at t = {k * h:.4f} s "
                f"(maneuver {self.maneuver.name!r}, road {getattr(self.setup, 'road_name', '?')!r})"
            )
        if status == STATUS_DIVERGED:
            raise StepDivergedError(k * h, h, method, self.x)
        if status == STATUS_OFF_TABLES:
            raise kinematic_range_error(self.setup, self.x, k * h)
        if status == STATUS_OSCILLATING:
            hist = states if len(states) else self.x[None, :]
            raise StepDivergedError(
                k * h, h, method, self.x, state_index=_oscillating_state(hist, self.x), oscillating=True
            )
        raise SimulationError(f"real-time model: step {k} ended with status {status}")  # pragma: no cover

    # ------------------------------------------------------------------ whole runs
    #: the stepping paths :meth:`warm_up` can compile, by name
    WARM_UP_PATHS = ("advance", "step", "step_n", "step_into", "host_step")

    def warm_up(self, paths: tuple[str, ...] | None = None) -> None:
        """Compile (or load from numba's cache) outside any timed part the stepping ``paths``
        (names of :data:`WARM_UP_PATHS`; default: the run's own -- ``advance`` for a driven run,
        ``host_step`` and ``step_n`` for a host run) and the outputs, then reset.  Each compiled
        path is a kernel of its own: a fresh process compiles only those it is asked for."""
        if paths is None:
            paths = ("advance",) if self.inputs == "driver" else ("host_step", "step_n")
        ways = {
            "advance": lambda: self.advance(1),
            "step": self.step,
            "step_n": lambda: self.step_n(1),
            "step_into": lambda: self.step_into(np.zeros((1, N_OUT)), 0),
            "host_step": lambda: self.host_step(self.host_vector(), 1),
        }
        for name in paths:
            if name not in ways:
                raise InvalidValueError("<argument>", "paths", name, f"one of {', '.join(self.WARM_UP_PATHS)}")
            ways[name]()  # each from the initial state: step 0 only
            self.reset()
        self.outputs()
        self.reset()

    def run(self, until_failure: bool = False) -> Result:
        """The remaining steps to the end of the schedule, with the outputs at the final time;
        returns the standard channels (``res.states``: the states at ``res.t``).

        ``until_failure``: a run that cannot go on (a :class:`~offhighway.errors.SimulationError`:
        divergence, a wheel off the road grid ...) returns what it recorded up to there, with
        ``meta["ended_early"]`` (time, error type and message) and the error as ``res.error``,
        instead of raising -- for a study that ranks a design by how far it got."""
        if self.k == 0:
            self.warm_up()
        k_start = self.k
        c0, w0 = time.process_time(), time.perf_counter()
        final = 1 if self.n_steps % self.schedule.out_every == 0 else 0
        error = None
        try:
            outs, times, states = self._advance(self.n_steps - self.k, None, final)
            if final:
                outs[-1] = self.outputs()
                times[-1] = self.n_steps * self.step_size
                states[-1] = self.x
        except SimulationError as exc:
            if not until_failure or len(getattr(exc, "partial", ((),))[0]) < 2:
                raise
            error = exc
            outs, times, states = exc.partial
        finally:
            if self._owns_setup:  # the packed model's own inputs back, whether the run ended or failed
                self.setup.p[:N_SCALARS] = self._setup_scalars
        cpu, wall = time.process_time() - c0, time.perf_counter() - w0
        sim = (
            (self.n_steps - k_start) * self.step_size if error is None else float(times[-1]) - k_start * self.step_size
        )
        res = result_from(
            outs,
            times,
            self.schedule,
            {
                "model": "rt",
                "maneuver": self.maneuver.name,
                "method": self.method,
                "step": self.step_size,
                "cpu_s": cpu,
                "wall_s": wall,
                "prep_s": self.prep_s,
                "sim_time_s": float(times[-1]),
                "rtf": sim / cpu if cpu > 0 else math.inf,
                "notes": list(self.maneuver.notes),
                **run_provenance(self.vehicle, self.maneuver),
            },
            strut=has_strut(self.vehicle),
            p=self.p,
        )
        if self.kc_extrapolation:
            res.meta["kc_extrapolated"] = kc_excursions(self.setup, states)
        res.check_finite()
        res.states = states
        res.setup = self.setup
        res.error = error
        if error is not None:
            res.meta["ended_early"] = {
                "time": float(times[-1]),
                "error": type(error).__name__,
                "message": str(error),
                "duration": self.n_steps * self.step_size,
            }
        return res

"""``simulate_rt(vehicle, maneuver, method=..., step=...) -> Result``: a maneuver on the real-time model.

Sequence: sample the maneuver's road over the driven corridor -> pack the
parameters (:mod:`.params`) -> static equilibrium at rest (Newton on the
heave, roll, pitch and travel accelerations) -> initial speed (chassis and
wheels rolling freely) -> the compiled loop (:mod:`.stepper`) with the shared
driver sampled every :data:`~offhighway.maneuvers.setup.DRIVER_PERIOD`.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from ..channels import standard_channels
from ..errors import InvalidValueError, SimulationError
from ..maneuvers.corridor import road_grid as _road_grid
from ..maneuvers.setup import DRIVER_PERIOD, make_driver
from ..result import Result
from .layout import N_STATES, P_TX, X_ANG, X_OMG, X_POS, X_S, X_SD, X_VEL, X_W
from .model import N_OUT, evaluate
from .params import build
from .stepper import METHODS, STATUS_DIVERGED, STATUS_OFF_ROAD, STATUS_OSCILLATING, run

#: default integration method and step of the real-time model (docs/realtime.md, "Choosing the
#: default": the cheapest within 0.5 % NRMSE of RK4 at 0.1 ms on every validation channel)
DEFAULT_METHOD = "rk3"
DEFAULT_STEP = 1e-2
#: output sample period [s] (a multiple of the step)
OUTPUT_PERIOD = 2e-3
#: sample period [s] of the comfort-bench post displacements (linear between samples), the same for
#: every step so that a change of step changes the integration only, not the input
POSTS_PERIOD = 5e-4


def static_state(setup, x_start: float, y_start: float, yaw: float) -> np.ndarray:
    """The state at rest on the road: heave, roll, pitch and the two travels in equilibrium."""
    p = setup.p
    x = np.zeros(N_STATES)
    c, s = math.cos(yaw), math.sin(yaw)
    cog = setup.chassis_cog
    x[X_POS] = x_start + c * cog[0] - s * cog[1]
    x[X_POS + 1] = y_start + s * cog[0] + c * cog[1]
    x[X_POS + 2] = cog[2]
    x[X_ANG + 2] = yaw
    out = np.zeros(N_OUT)
    aux = np.zeros(8)
    idx = [X_POS + 2, X_ANG, X_ANG + 1, X_S, X_S + 1]
    acc = [X_VEL + 2, X_OMG, X_OMG + 1, X_SD, X_SD + 1]

    def residual(q):
        xx = x.copy()
        xx[idx] = q
        d, _st = evaluate(0.0, xx, p, out, False, aux)
        return d[acc]

    sol = optimize.root(residual, x[idx], method="hybr", options={"xtol": 1e-12})
    if not sol.success or np.max(np.abs(residual(sol.x))) > 1e-6:
        raise SimulationError(f"real-time model: no static equilibrium found ({sol.message}); "
                              f"residual accelerations {residual(sol.x)}")
    x[idx] = sol.x
    return x


@dataclass
class RunInputs:
    """The inputs of a fixed-step run, sampled once: step counts, the driver's targets at its
    samples, the comfort-bench posts at every step."""

    n_steps: int
    ctrl_every: int
    out_every: int
    t_ctrl: np.ndarray
    v_target: np.ndarray
    rack_open: np.ndarray
    posts: np.ndarray
    posts_dt: float


def run_inputs(maneuver, step: float, method: str = DEFAULT_METHOD, duration: float | None = None,
               output_period: float | None = None) -> RunInputs:
    """Validate ``method``/``step`` and sample the maneuver's inputs for a fixed-step run.

    The driver is sampled every ``ctrl_every`` steps: exactly DRIVER_PERIOD when the step divides
    it (1, 2, 5 ms ...), else the nearest multiple of the step."""
    if method not in METHODS:
        raise InvalidValueError("<argument>", "method", method, f"one of {list(METHODS)}")
    if not (step > 0 and math.isfinite(step)):
        raise InvalidValueError("<argument>", "step", step, "must be a positive number of seconds")
    ctrl_every = max(1, int(round(DRIVER_PERIOD / step)))
    out_period = max(OUTPUT_PERIOD, step) if output_period is None else output_period
    out_every = max(1, int(round(out_period / step)))
    T = maneuver.duration if duration is None else float(duration)
    n_steps = int(round(T / step))
    n_ctrl = n_steps // ctrl_every + 2
    t_ctrl = np.arange(n_ctrl) * (ctrl_every * step)
    v_target = _sampled(maneuver.speed, t_ctrl)
    rack_open = _sampled(maneuver.steering, t_ctrl) if maneuver.steering is not None else np.zeros(n_ctrl)
    posts_dt = min(POSTS_PERIOD, step)
    if maneuver.posts is not None:
        tp = np.arange(int(math.ceil(n_steps * step / posts_dt)) + 2) * posts_dt
        posts = np.column_stack([np.asarray(maneuver.posts.displacement(tp, w), dtype=float) * np.ones_like(tp)
                                 for w in ("fl", "fr", "rl", "rr")])
    else:
        posts = np.zeros((1, 4))
    return RunInputs(n_steps, ctrl_every, out_every, t_ctrl, v_target, rack_open, posts, posts_dt)


def result_from(outs, times, inputs: RunInputs, meta: dict) -> Result:
    """A Result of the standard channels from the compiled loop's output rows."""
    names = list(standard_channels())
    units = standard_channels()
    ch = {name: outs[:, i].copy() for i, name in enumerate(names[:-1])}
    ch["driver.speed_target"] = np.interp(times, inputs.t_ctrl, inputs.v_target)
    return Result(np.asarray(times, dtype=float).copy(), ch, {n: units[n] for n in names}, meta)


def _sampled(fn_or_value, times):
    if callable(fn_or_value):
        return np.array([float(fn_or_value(t)) for t in times])
    return np.full(times.shape, float(fn_or_value))


def simulate_rt(vehicle, maneuver, *, method: str = DEFAULT_METHOD, step: float = DEFAULT_STEP,
                duration: float | None = None, output_period: float | None = None, kc=None,
                combined: bool = True, road_dx: float | None = None, setup=None) -> Result:
    """Run ``maneuver`` on the real-time model of ``vehicle``; returns the standard channels.

    ``method``: one of :data:`~offhighway.realtime.stepper.METHODS`; ``step`` [s] (the driver is
    sampled every round(10 ms / step) steps).  ``setup`` reuses a packed model from :func:`prepare`.
    The returned Result also carries ``res.states`` (the 28 model states at ``res.t``, order
    :data:`~offhighway.realtime.layout.STATE_NAMES`) and ``res.setup`` (the packed model).
    """
    inp = run_inputs(maneuver, step, method, duration, output_period)
    t_wall = time.perf_counter()
    if setup is None:
        setup = prepare(vehicle, maneuver, kc=kc, combined=combined, road_dx=road_dx)
    p = setup.p.copy()
    driver = make_driver(vehicle, maneuver, kc=setup.kc)
    driver.reset()
    x0 = static_state(setup, *maneuver.start)
    _set_speed(x0, setup, maneuver.initial_speed)
    t_prep = time.perf_counter() - t_wall

    # compile (or load from the cache) outside the timed run: cpu_s is the integration alone
    run(p.copy(), x0.copy(), step, 1, METHODS[method][0], inp.ctrl_every, inp.out_every, driver.p.copy(),
        driver.state.copy(), driver._px, driver._py, driver._ps, inp.v_target, inp.rack_open, inp.posts, inp.posts_dt)
    t_run0 = time.perf_counter()
    c_run0 = time.process_time()
    outs, times, states, x_end, status, k = run(p, x0, step, inp.n_steps, METHODS[method][0], inp.ctrl_every,
                                                inp.out_every, driver.p.copy(), driver.state, driver._px,
                                                driver._py, driver._ps, inp.v_target, inp.rack_open, inp.posts,
                                                inp.posts_dt)
    cpu_run = time.process_time() - c_run0
    wall_run = time.perf_counter() - t_run0
    if status == STATUS_OFF_ROAD:
        raise SimulationError(f"real-time model: a wheel left the road grid at t = {k * step:.4f} s "
                              f"(maneuver {maneuver.name!r}, road {setup.road_name!r})")
    if status == STATUS_DIVERGED:
        raise StepDivergedError(k * step, step, method, x_end)
    if status == STATUS_OSCILLATING:
        raise StepDivergedError(k * step, step, method, x_end, state_index=_oscillating(states, x_end),
                                oscillating=True)
    res = result_from(outs, times, inp, {
        "model": "rt", "maneuver": maneuver.name, "method": method, "step": step,
        "cpu_s": cpu_run, "wall_s": wall_run, "prep_s": t_prep, "sim_time_s": float(times[-1]),
        "rtf": float(times[-1]) / cpu_run if cpu_run > 0 else math.inf,
        "notes": list(maneuver.notes)})
    res.check_finite()
    res.states = states          # model states at the output times (STATE_NAMES order), for analysis
    res.setup = setup
    return res


#: the stepper's divergence bounds, as (state index range, bound) -- see stepper._bad
def _violations(x):
    from .layout import X_ALP, X_ANG, X_KAP, X_S, X_W
    bounds = ([(X_S + i, 0.5) for i in range(2)] + [(X_ANG + i, 1.2) for i in range(2)]
              + [(X_W + i, 1000.0) for i in range(4)] + [(X_KAP + i, 5.0) for i in range(4)]
              + [(X_ALP + i, 2.0) for i in range(4)])
    ratios = {}
    for k in range(x.size):
        if not np.isfinite(x[k]):
            ratios[k] = np.inf
    for k, b in bounds:
        if np.isfinite(x[k]) and abs(x[k]) > b:
            ratios[k] = abs(x[k]) / b
    return ratios


class StepDivergedError(SimulationError):
    """The fixed-step integration diverged: names the time, the step and the state out of bounds."""

    def __init__(self, t, step, method, x, state_index=None, oscillating=False):
        from .layout import STATE_NAMES
        if state_index is None:
            ratios = _violations(np.asarray(x, dtype=float))
            state_index = max(ratios, key=ratios.get) if ratios else int(np.argmax(np.abs(x)))
        worst = int(state_index)
        self.time, self.step, self.method, self.state = t, step, method, STATE_NAMES[worst]
        self.state_index = worst
        what = ("oscillates at the step rate (an unstable mode held bounded by the tyre's saturation)"
                if oscillating else "is out of bounds")
        super().__init__(f"real-time model diverged at t = {t:.4f} s with method {method!r} and step {step:g} s; "
                         f"the state '{STATE_NAMES[worst]}' {what} (value {float(x[worst])!r}). "
                         "Use a smaller step, or see `offhighway stability` for the largest stable step "
                         "and the mode that limits it.")


def _oscillating(states, x_end):
    """Index of the transient-slip state whose last recorded increments alternate most."""
    from .layout import X_KAP
    hist = np.vstack([states[-40:], x_end[None, :]])[:, X_KAP:X_KAP + 8]
    d = np.diff(hist, axis=0)
    alternations = np.sum((d[1:] * d[:-1] < 0) & (np.abs(d[1:]) > 1e-3), axis=0)
    return X_KAP + int(np.argmax(alternations))


def _set_speed(x, setup, v0):
    """Chassis moving forward at ``v0`` [m/s], wheels rolling at their effective radius."""
    if v0 == 0:
        return
    from ..wheel.tyre_on_road import effective_radius
    x[X_VEL] = v0
    out = np.zeros(N_OUT)
    evaluate(0.0, x, setup.p, out, True, np.zeros(8))
    for i, tire in enumerate(setup.tires.values()):
        fz = out[43 + 9 * i + 2]
        defl = float(tire.static_deflection(max(fz, 0.0)))
        x[X_W + i] = v0 / effective_radius(setup.p[P_TX + 8 * i:P_TX + 8 * i + 8], defl)


def prepare(vehicle, maneuver, kc=None, combined: bool = True, road_dx: float | None = None):
    """Sample the road and pack the model for ``maneuver`` (reusable across runs of it)."""
    grid = _road_grid(vehicle, maneuver, dx=road_dx)
    setup = build(vehicle, grid, kc=kc, combined=combined)
    setup.road_name = grid.name
    return setup

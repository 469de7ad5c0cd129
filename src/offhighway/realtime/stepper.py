"""The compiled fixed-step loop of the real-time model: integrator, driver, road posts, outputs.

Methods (the table is data, :data:`METHODS`): explicit Euler, Heun (RK2),
Kutta's third-order method (RK3: stages at t, t + h/2, t + h; weights 1/6, 4/6,
1/6; the default, at 10 ms), classical RK4, and ``semi-implicit``: symplectic
Euler for the mechanics (velocities first, then positions with the new velocities) with the tyre
relaxation states advanced by a linearly implicit Euler step on their own
decay rate ``|Vx|/sigma`` (stable for any step, exact at steady state) -- the
stiff part of the model at low speed.

The loop returns a status: 0 finished; 1 a wheel left the road grid; 2 the
state diverged (non-finite, or beyond the physical bounds: |travel| > 0.5 m,
|roll| or |pitch| > 1.2 rad, |spin| > 1000 rad/s, |kappa'| > 5, |alpha'| > 2); 3 a tyre's
transient slip oscillates at the step rate (its change alternates in sign :data:`OSC_STEPS`
steps in a row by more than :data:`OSC_MIN`: an unstable mode held in a limit cycle by the
tyre's saturation) -- with the step index, so
the caller raises :class:`~offhighway.errors.SimulationError` naming the time.
"""
from __future__ import annotations

import math

import numpy as np

from .._numba import njit
from ..maneuvers.driver import driver_step
from .layout import (N_STATES, P_FRONT_AXLE, P_REF, P_U_BRAKE, P_U_DRIVE, P_U_POST, P_U_POSTV, P_U_RACK,
                     P_U_RACK_CMD, P_U_RACK_PREV, P_U_RACK_RATE, P_U_RACK_T0, X_ALP, X_ANG,
                     X_KAP, X_OMG, X_POS, X_S, X_SD, X_VEL, X_W)
from .model import N_OUT, N_WS, evaluate_into, position_rates, rotation

#: name -> (id, right-hand-side evaluations per step, order)
METHODS: dict[str, tuple[int, int, int]] = {
    "euler": (0, 1, 1),
    "heun": (1, 2, 2),
    "rk4": (2, 4, 4),
    "semi-implicit": (3, 1, 1),
    "rk3": (4, 3, 3),
}

driver_step_jit = njit(cache=True)(driver_step)

STATUS_OK, STATUS_OFF_ROAD, STATUS_DIVERGED, STATUS_OSCILLATING = 0, 1, 2, 3
#: a transient slip whose step-to-step change alternates in sign this many steps in a row, by more
#: than OSC_MIN each time, oscillates at the step rate: the step is too large for the mode (an
#: unstable mode that the tyre's saturation would otherwise hold in a bounded limit cycle)
OSC_STEPS = 20
OSC_MIN = 0.01


#: rows of the stepper's work array (:func:`new_work`): the stage derivatives k1..k4, the stage state
N_WORK_ROWS = 5


@njit(cache=True)
def new_work():
    """The buffers one integration needs (allocated once per run, reused by every step and stage):
    ``(kb [N_WORK_ROWS, N_STATES], ws [N_WS])``."""
    return np.zeros((N_WORK_ROWS, N_STATES)), np.zeros(N_WS)


@njit(cache=True)
def _axpy_into(out, x, a, k):
    """out = x + a k (a stage state or an Euler update), in place."""
    for i in range(x.shape[0]):
        out[i] = x[i] + a * k[i]


@njit(cache=True)
def _bad(x):
    for k in range(x.shape[0]):
        if not math.isfinite(x[k]):
            return True
    if abs(x[X_S]) > 0.5 or abs(x[X_S + 1]) > 0.5:
        return True
    if abs(x[X_ANG]) > 1.2 or abs(x[X_ANG + 1]) > 1.2:
        return True
    for i in range(4):
        if abs(x[X_W + i]) > 1000.0:
            return True
        # transient slips: |kappa'| > 5 or |alpha'| > 2 (63 deg) are far outside any physical run
        if abs(x[X_KAP + i]) > 5.0 or abs(x[X_ALP + i]) > 2.0:
            return True
    return False


@njit(cache=True)
def step_once(method, t, x, xn, h, p, aux, row, want_out, ctrl_period, posts, posts_dt, kb, ws):
    """One step of ``method`` (id) from ``x`` into ``xn``; returns the status.  When ``want_out`` the
    output channels at (t, x) are written to ``row`` by the step's first evaluation (no extra
    evaluation).  ``kb``, ``ws``: the work buffers of :func:`new_work` (nothing is allocated here).

    The inputs that are functions of time -- the rack's first-order hold and the post
    displacements -- are set at each stage's own time (:func:`inputs_at`), so a stage at
    ``t + h/2`` sees the rack at ``t + h/2``; only the driver's samples are held (ZOH) between
    driver periods, as in the multibody model."""
    n = x.shape[0]
    k1, k2, k3, k4, xs = kb[0], kb[1], kb[2], kb[3], kb[4]
    s1 = evaluate_into(t, x, p, row, want_out, aux, k1, ws)
    if method == 0:
        _axpy_into(xn, x, h, k1)
        return s1
    if method == 1:
        inputs_at(t + h, p, ctrl_period, posts, posts_dt)
        _axpy_into(xs, x, h, k1)
        s2 = evaluate_into(t + h, xs, p, row, False, aux, k2, ws)
        for i in range(n):
            xn[i] = x[i] + 0.5 * h * (k1[i] + k2[i])
        return max(s1, s2)
    if method == 2:
        inputs_at(t + 0.5 * h, p, ctrl_period, posts, posts_dt)
        _axpy_into(xs, x, 0.5 * h, k1)
        s2 = evaluate_into(t + 0.5 * h, xs, p, row, False, aux, k2, ws)
        _axpy_into(xs, x, 0.5 * h, k2)
        s3 = evaluate_into(t + 0.5 * h, xs, p, row, False, aux, k3, ws)
        inputs_at(t + h, p, ctrl_period, posts, posts_dt)
        _axpy_into(xs, x, h, k3)
        s4 = evaluate_into(t + h, xs, p, row, False, aux, k4, ws)
        for i in range(n):
            xn[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        return max(max(s1, s2), max(s3, s4))
    if method == 4:
        # Kutta's third-order method: k3 at t + h from x + h (2 k2 - k1)
        inputs_at(t + 0.5 * h, p, ctrl_period, posts, posts_dt)
        _axpy_into(xs, x, 0.5 * h, k1)
        s2 = evaluate_into(t + 0.5 * h, xs, p, row, False, aux, k2, ws)
        inputs_at(t + h, p, ctrl_period, posts, posts_dt)
        for i in range(n):
            xs[i] = x[i] + h * (2.0 * k2[i] - k1[i])
        s3 = evaluate_into(t + h, xs, p, row, False, aux, k3, ws)
        for i in range(n):
            xn[i] = x[i] + (h / 6.0) * (k1[i] + 4.0 * k2[i] + k3[i])
        return max(max(s1, s2), s3)
    # semi-implicit: aux holds the relaxation rates of the first evaluation
    for i in range(n):
        xn[i] = x[i]
    for k in range(3):
        xn[X_VEL + k] = x[X_VEL + k] + h * k1[X_VEL + k]
        xn[X_OMG + k] = x[X_OMG + k] + h * k1[X_OMG + k]
    for k in range(2):
        xn[X_SD + k] = x[X_SD + k] + h * k1[X_SD + k]
    for k in range(4):
        xn[X_W + k] = x[X_W + k] + h * k1[X_W + k]
        xn[X_KAP + k] = x[X_KAP + k] + h * k1[X_KAP + k] / (1.0 + h * aux[k])
        xn[X_ALP + k] = x[X_ALP + k] + h * k1[X_ALP + k] / (1.0 + h * aux[4 + k])
    q = position_rates(xn)
    for k in range(3):
        xn[X_POS + k] = x[X_POS + k] + h * q[k]
        xn[X_ANG + k] = x[X_ANG + k] + h * q[3 + k]
    xn[X_S] = x[X_S] + h * q[6]
    xn[X_S + 1] = x[X_S + 1] + h * q[7]
    return s1


@njit(cache=True)
def inputs_at(t, p, ctrl_period, posts, posts_dt):
    """Set the time-continuous inputs at time ``t`` [s]: the rack [m] and its rate [m/s] by its
    first-order hold from the last driver sample (at ``P_U_RACK_T0``) to the new command over one
    driver period ``ctrl_period`` [s], and the post displacements [m] and velocities [m/s] (``posts`` sampled
    every ``posts_dt`` s, linear between samples, held after the last)."""
    s = (t - p[P_U_RACK_T0]) / ctrl_period
    # the rate of the hold, up to and including the period's end (a stage at the end of a step
    # that ends on the next driver sample belongs to this period)
    p[P_U_RACK_RATE] = (p[P_U_RACK_CMD] - p[P_U_RACK_PREV]) / ctrl_period
    if s > 1.0 + 1e-9:
        s = 1.0
        p[P_U_RACK_RATE] = 0.0
    elif s > 1.0:
        s = 1.0
    elif s < 0.0:
        s = 0.0
    p[P_U_RACK] = p[P_U_RACK_PREV] + s * (p[P_U_RACK_CMD] - p[P_U_RACK_PREV])
    n_posts = posts.shape[0]
    if n_posts > 1:
        u = t / posts_dt
        i0 = int(u)
        if i0 >= n_posts - 1:
            for w in range(4):
                p[P_U_POST + w] = posts[n_posts - 1, w]
                p[P_U_POSTV + w] = 0.0
        else:
            f = u - i0
            for w in range(4):
                p[P_U_POST + w] = posts[i0, w] + f * (posts[i0 + 1, w] - posts[i0, w])
                p[P_U_POSTV + w] = (posts[i0 + 1, w] - posts[i0, w]) / posts_dt


@njit(cache=True)
def driver_view(x, p):
    """(x, y) of the front-axle ground point, yaw, forward speed of the chassis reference point."""
    R = rotation(x[X_ANG], x[X_ANG + 1], x[X_ANG + 2])
    fa = p[P_FRONT_AXLE:P_FRONT_AXLE + 3]
    px = x[X_POS] + R[0, 0] * fa[0] + R[0, 1] * fa[1] + R[0, 2] * fa[2]
    py = x[X_POS + 1] + R[1, 0] * fa[0] + R[1, 1] * fa[1] + R[1, 2] * fa[2]
    ref = p[P_REF:P_REF + 3]
    # forward speed of the reference point: u + (w x ref)_x
    vx = x[X_VEL] + x[X_OMG + 1] * ref[2] - x[X_OMG + 2] * ref[1]
    return px, py, x[X_ANG + 2], vx


@njit(cache=True)
def set_inputs(k, x, p, h, ctrl_every, drv_p, drv_st, path_x, path_y, path_s, v_target, rack_open, posts,
               posts_dt):
    """The inputs at the start of step ``k``: the driver (sampled every ``ctrl_every`` steps, its
    drive and brake torques held between samples, its rack command reached by a first-order hold
    over one driver period) and the posts."""
    t = k * h
    ctrl_period = ctrl_every * h
    inputs_at(t, p, ctrl_period, posts, posts_dt)        # the rack reached at t by the previous hold
    if k % ctrl_every == 0:
        j = k // ctrl_every
        if j >= v_target.shape[0]:
            j = v_target.shape[0] - 1
        px, py, yaw, vx = driver_view(x, p)
        r, dr, br = driver_step_jit(drv_p, drv_st, t, px, py, yaw, vx, v_target[j], path_x, path_y, path_s,
                                    rack_open[j])
        if k == 0:
            p[P_U_RACK] = r
        p[P_U_RACK_PREV] = p[P_U_RACK]
        p[P_U_RACK_CMD] = r
        p[P_U_RACK_T0] = t
        p[P_U_DRIVE] = dr
        p[P_U_BRAKE] = br


@njit(cache=True)
def advance(k, x, xn, p, h, method, ctrl_every, want_out, row, aux, drv_p, drv_st, path_x, path_y, path_s,
            v_target, rack_open, posts, posts_dt, kb, ws):
    """Step ``k`` -> ``k + 1`` from ``x`` into ``xn``: inputs, one integrator step (outputs at step k
    into ``row`` when ``want_out``; ``kb``, ``ws`` from :func:`new_work`).  Returns the status."""
    set_inputs(k, x, p, h, ctrl_every, drv_p, drv_st, path_x, path_y, path_s, v_target, rack_open, posts, posts_dt)
    st = step_once(method, k * h, x, xn, h, p, aux, row, want_out, ctrl_every * h, posts, posts_dt, kb, ws)
    if st != 0:
        return STATUS_OFF_ROAD
    if _bad(xn):
        return STATUS_DIVERGED
    return STATUS_OK


@njit(cache=True)
def run(p, x0, h, n_steps, method, ctrl_every, out_every, drv_p, drv_st, path_x, path_y, path_s,
        v_target, rack_open, posts, posts_dt):
    """Integrate ``n_steps`` steps.

    Returns (outputs [n_out, N_OUT], output times, states at the output times [n_out, N_STATES],
    final x, status, step index).  ``v_target``, ``rack_open``: the driver's inputs at each driver
    sample (every ``ctrl_every`` steps); ``posts`` [n, 4]: post displacements under fl, fr, rl, rr
    sampled every ``posts_dt`` s (or 1 row of zeros).
    """
    n_out = n_steps // out_every + 1
    outs = np.zeros((n_out, N_OUT))
    states = np.zeros((n_out, N_STATES))
    times = np.zeros(n_out)
    aux = np.zeros(8)
    x = x0.copy()
    xn = np.empty_like(x)
    kb, ws = new_work()
    row = np.zeros(N_OUT)
    k_out = 0
    last = np.zeros(8)
    count = np.zeros(8, dtype=np.int64)
    for k in range(n_steps):
        want = k % out_every == 0
        st = advance(k, x, xn, p, h, method, ctrl_every, want, row, aux, drv_p, drv_st, path_x, path_y, path_s,
                     v_target, rack_open, posts, posts_dt, kb, ws)
        if st == STATUS_OK:
            for i in range(8):
                dlt = xn[X_KAP + i] - x[X_KAP + i]
                if abs(dlt) > OSC_MIN and dlt * last[i] < 0.0:
                    count[i] += 1
                    if count[i] >= OSC_STEPS:
                        st = STATUS_OSCILLATING
                else:
                    count[i] = 0
                last[i] = dlt
        if want:
            outs[k_out] = row
            states[k_out] = x
            times[k_out] = k * h
            k_out += 1
        if st != STATUS_OK:
            return outs[:k_out], times[:k_out], states[:k_out], xn, st, k
        x, xn = xn, x                        # the new state; the old buffer takes the next step
    # outputs at the final time
    if n_steps % out_every == 0:
        set_inputs(n_steps, x, p, h, ctrl_every, drv_p, drv_st, path_x, path_y, path_s, v_target, rack_open,
                   posts, posts_dt)
        st = evaluate_into(n_steps * h, x, p, row, True, aux, kb[0], ws)
        outs[k_out] = row
        states[k_out] = x
        times[k_out] = n_steps * h
        k_out += 1
    return outs[:k_out], times[:k_out], states[:k_out], x, STATUS_OK, n_steps

"""The compiled fixed-step loop of the real-time model: integrator, driver, road posts, guards.

The methods are data (:mod:`.integrators`): an explicit Runge-Kutta method arrives as its packed
Butcher tableau and :func:`step_once` evaluates its stages from it; the semi-implicit method has
its own update (:func:`_semi_implicit`).  The inputs follow the shared input schedule
(:mod:`offhighway.maneuvers.schedule`), or in the host-input mode (``p[P_U_HOST]`` set) a host's
values taken as the driver's samples are (:func:`latch_host_inputs`, :func:`host_inputs_at`).
The lean paths -- :func:`advance_n` and :func:`advance_host` (many steps, nothing recorded) and
:func:`step_into` (one step, its outputs into a row of the caller's array) -- keep a paced loop or
an FMU's communication step to one compiled call.

Every entry kernel takes the run's working set whole (:class:`RunArrays`, as a plain tuple) beside
what changes from call to call (the step, counts, the caller's output arrays), unpacks it and runs
the loop on its arrays (the private ``_advance``, ``_integrate`` ... below: the compiled loop
itself, unchanged by the packing).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .._numba import NO_REFCOUNT, REFCOUNT, njit
from ..maneuvers.driver import driver_step_compiled
from ..maneuvers.schedule import posts_into, rack_hold
from ..suspension.hydropneumatic import levelling_step
from . import integrators
from .integrators import (
    KIND_EXPLICIT,
    MAX_STAGES,
    TAB_A_INV_DEN,
    TAB_A_NUM,
    TAB_B_INV_DEN,
    TAB_B_NUM,
    TAB_C,
    TAB_KIND,
    TAB_STAGES,
)
from .layout import (
    N_STATES,
    P_FRONT_AXLE,
    P_KC_DT,
    P_KC_EXTRAP,
    P_KC_NT,
    P_KC_T0,
    P_LV_MEM,
    P_LV_OFF,
    P_Q_LEVEL,
    P_REF,
    P_STRUT_ON,
    P_U_BRAKE,
    P_U_DRIVE,
    P_U_HOLD,
    P_U_HOST,
    P_U_LOAD,
    P_U_NEXT_BRAKE,
    P_U_NEXT_DRIVE,
    P_U_NEXT_HOLD,
    P_U_NEXT_RACK,
    P_U_NEXT_ROAD,
    P_U_PENDING,
    P_U_POST,
    P_U_POSTV,
    P_U_RACK,
    P_U_RACK_CMD,
    P_U_RACK_PREV,
    P_U_RACK_RATE,
    P_U_RACK_T0,
    P_U_ROAD_CMD,
    P_U_ROAD_PREV,
    X_ALP,
    X_ANG,
    X_KAP,
    X_OMG,
    X_POS,
    X_S,
    X_SD,
    X_STRUT,
    X_VEL,
    X_W,
)
from .model import N_WS, evaluate_into, position_rates_s, rotation_entries, strut_compressions

#: the tyre relaxation rule of the explicit methods, compiled from its one definition
relaxation_rate_factor = njit(cache=True)(integrators.relaxation_rate_factor)

STATUS_OK, STATUS_OFF_ROAD, STATUS_DIVERGED, STATUS_OSCILLATING, STATUS_OFF_TABLES = 0, 1, 2, 3, 4
#: a transient slip whose step-to-step change alternates in sign this many steps in a row, by more
#: than OSC_MIN each time, oscillates at the step rate: the step is too large for the mode (an
#: unstable mode that the tyre's saturation would otherwise hold in a bounded limit cycle)
OSC_STEPS = 20
OSC_MIN = 0.01
#: the divergence bounds: (first state index, count, largest plausible |value|) -- two travels
#: [m], roll and pitch [rad], four spins [rad/s], the transient slips kappa' and alpha' [-]
BOUNDS = ((X_S, 2, 0.5), (X_ANG, 2, 1.2), (X_W, 4, 1000.0), (X_KAP, 4, 5.0), (X_ALP, 4, 2.0))
_BOUNDS_ARRAY = np.array(BOUNDS, dtype=np.float64)
#: the struts' gas temperatures [K] a run may reach (beyond: diverged)
STRUT_T_BOUNDS = (100.0, 1000.0)

#: rows of the stepper's work array (:func:`new_work`): the stage derivatives, the stage state and
#: the accumulator of the stage weights
N_WORK_ROWS = MAX_STAGES + 2


class RunArrays(NamedTuple):
    """The working set of one run's compiled loop, owned by the run
    (:attr:`RealtimeRun.arrays <offhighway.realtime.run.RealtimeRun>`) and passed whole to every
    stepping kernel here.  Compiled code takes it as a plain tuple in this field order
    (``tuple(arrays)``: numba dispatches a plain tuple of arrays as fast as loose arguments, a
    named tuple several microseconds slower per call) and reads a field by its index constant
    (``a[A_X]``, :data:`A_FIELDS`).  Every array is C-contiguous float64 (``osc_count`` int64);
    the run changes them in place, never rebinds them, so a holder of the tuple (a paced loop, an
    FMU's native step) stays bound to the run."""

    #: the state [n_states] (SI, :data:`~.layout.STATE_NAMES` order) and the second state buffer
    x: np.ndarray
    xn: np.ndarray
    #: the packed model with the inputs' scalar slots (:mod:`.params`, :mod:`.layout`)
    p: np.ndarray
    #: the method's packed tableau (:meth:`~.integrators.Integrator.packed`)
    tab: np.ndarray
    #: the model step [s] and the driver's period in model steps
    h: float
    ctrl_every: int
    #: the driver's parameters and state (:mod:`offhighway.maneuvers.driver`)
    drv_p: np.ndarray
    drv_st: np.ndarray
    #: the driver's path vertices: x, y [m] and arc length [m]
    path_x: np.ndarray
    path_y: np.ndarray
    path_s: np.ndarray
    #: the schedule's speed target [m/s] and open-loop rack [m] per driver sample, the posts
    #: [samples, 4] [m] and their sample period [s] (:mod:`offhighway.maneuvers.schedule`)
    v_target: np.ndarray
    rack_open: np.ndarray
    posts: np.ndarray
    posts_dt: float
    #: the work buffers (:func:`new_work`), the output row [N_OUT], the evaluation's auxiliaries [8]
    kb: np.ndarray
    ws: np.ndarray
    row: np.ndarray
    aux: np.ndarray
    #: the oscillation guard (:func:`new_guard`)
    osc_last: np.ndarray
    osc_count: np.ndarray


#: :class:`RunArrays`' field names, in order; ``A_<FIELD>``: each field's index (compiled code
#: reads a plain tuple's field by its index; numba freezes these integers as constants)
A_FIELDS = RunArrays._fields
(
    A_X,
    A_XN,
    A_P,
    A_TAB,
    A_H,
    A_CTRL_EVERY,
    A_DRV_P,
    A_DRV_ST,
    A_PATH_X,
    A_PATH_Y,
    A_PATH_S,
    A_V_TARGET,
    A_RACK_OPEN,
    A_POSTS,
    A_POSTS_DT,
    A_KB,
    A_WS,
    A_ROW,
    A_AUX,
    A_OSC_LAST,
    A_OSC_COUNT,
) = range(len(A_FIELDS))


@njit(cache=True)
def new_work(n=N_STATES):
    """The buffers one integration of ``n`` states needs (allocated once per run, reused by every
    step and stage): ``(kb [N_WORK_ROWS, n], ws [N_WS])``."""
    return np.zeros((N_WORK_ROWS, n)), np.zeros(N_WS)


@njit(cache=True, **NO_REFCOUNT)
def _bad(x):
    """True when ``x`` is non-finite or beyond :data:`BOUNDS`."""
    for k in range(x.shape[0]):
        if not math.isfinite(x[k]):
            return True
    for r in range(_BOUNDS_ARRAY.shape[0]):
        i0 = int(_BOUNDS_ARRAY[r, 0])
        for i in range(i0, i0 + int(_BOUNDS_ARRAY[r, 1])):
            if abs(x[i]) > _BOUNDS_ARRAY[r, 2]:
                return True
    if x.shape[0] > X_STRUT:
        for side in range(2):
            for j in range(2):
                T = x[X_STRUT + 3 * side + j]
                if T < STRUT_T_BOUNDS[0] or T > STRUT_T_BOUNDS[1]:
                    return True
    return False


def violations(x) -> dict[int, float]:
    """State index -> |value| / bound of every state beyond :data:`BOUNDS` (inf when non-finite)."""
    ratios = {}
    for k in range(x.size):
        if not np.isfinite(x[k]):
            ratios[k] = np.inf
    for i0, n, bound in BOUNDS:
        for k in range(i0, i0 + n):
            if np.isfinite(x[k]) and abs(x[k]) > bound:
                ratios[k] = abs(x[k]) / bound
    lo, hi = STRUT_T_BOUNDS
    for k in (X_STRUT, X_STRUT + 1, X_STRUT + 3, X_STRUT + 4):
        if k < x.size and np.isfinite(x[k]) and not lo <= x[k] <= hi:
            ratios[k] = max(x[k] / hi, lo / max(x[k], 1e-300))
    return ratios


@njit(cache=True, **NO_REFCOUNT)
def step_once(tab, t, x, xn, h, p, aux, row, want_out, ctrl_period, posts, posts_dt, kb, ws):
    """One step of the method packed in ``tab`` (:meth:`~.integrators.Integrator.packed`) from ``x``
    into ``xn``; returns the status.  When ``want_out`` the output channels at (t, x) are written
    to ``row`` by the step's first evaluation (no extra evaluation).  ``kb``, ``ws``: the work
    buffers of :func:`new_work` (nothing is allocated here).

    The inputs that are functions of time -- the rack's first-order hold and the post
    displacements -- are set at each stage's own time (:func:`inputs_at`), so a stage at
    ``t + h/2`` sees the rack at ``t + h/2``; only the driver's samples are held (ZOH) between
    driver periods, as in the multibody model."""
    xs = kb[MAX_STAGES]
    status = evaluate_into(t, x, p, row, want_out, aux, kb[0], ws)
    if int(tab[TAB_KIND]) != KIND_EXPLICIT:
        _semi_implicit(x, xn, h, kb, aux)
        return status
    _fit_relaxation(kb, 0, aux, h)
    n_st = int(tab[TAB_STAGES])
    c_prev = 0.0
    for st in range(1, n_st):
        c = tab[TAB_C + st]
        if c != c_prev:
            inputs_at(t + c * h, p, ctrl_period, posts, posts_dt)
            c_prev = c
        _combine_into(xs, x, h * tab[TAB_A_INV_DEN + st], tab, TAB_A_NUM + MAX_STAGES * st, st, kb)
        s = evaluate_into(t + c * h, xs, p, row, False, aux, kb[st], ws)
        _fit_relaxation(kb, st, aux, h)
        if s > status:
            status = s
    _combine_into(xn, x, h * tab[TAB_B_INV_DEN], tab, TAB_B_NUM, n_st, kb)
    return status


@njit(cache=True, **NO_REFCOUNT)
def _fit_relaxation(kb, row, aux, h):
    """Scale the tyre relaxation states' derivatives in the stage derivative ``kb[row]`` by
    :func:`~.integrators.relaxation_rate_factor` of their decay per step (``aux``: the decay rates
    |Vx|/sigma of the evaluation that gave it, longitudinal fl..rr then lateral); indexed in
    place, no row view."""
    for i in range(4):
        kb[row, X_KAP + i] *= relaxation_rate_factor(h * aux[i])
        kb[row, X_ALP + i] *= relaxation_rate_factor(h * aux[4 + i])


@njit(cache=True, **NO_REFCOUNT)
def _combine_into(out, x, hs, tab, i_num, n_terms, kb):
    """out = x + hs sum_j num_j k_j over the first ``n_terms`` stage derivatives with a nonzero
    numerator ``tab[i_num + j]`` (integers: the sum is the one a hand-written step computes),
    accumulated term by term in the work row ``kb[MAX_STAGES + 1]`` (indexed in place, no row
    views)."""
    n = x.shape[0]
    acc = MAX_STAGES + 1
    first = True
    for j in range(n_terms):
        w = tab[i_num + j]
        if w == 0.0:
            continue
        if first:
            for i in range(n):
                kb[acc, i] = w * kb[j, i]
            first = False
        else:
            for i in range(n):
                kb[acc, i] += w * kb[j, i]
    for i in range(n):
        out[i] = x[i] + hs * kb[acc, i]


@njit(cache=True, **NO_REFCOUNT)
def _semi_implicit(x, xn, h, kb, aux):
    """The semi-implicit update from the derivative ``kb[0]`` at ``x`` (see :mod:`.integrators`);
    ``aux`` holds the relaxation decay rates of that evaluation."""
    for i in range(x.shape[0]):
        xn[i] = x[i]
    for k in range(3):
        xn[X_VEL + k] = x[X_VEL + k] + h * kb[0, X_VEL + k]
        xn[X_OMG + k] = x[X_OMG + k] + h * kb[0, X_OMG + k]
    for k in range(2):
        xn[X_SD + k] = x[X_SD + k] + h * kb[0, X_SD + k]
    for k in range(4):
        xn[X_W + k] = x[X_W + k] + h * kb[0, X_W + k]
        xn[X_KAP + k] = x[X_KAP + k] + h * kb[0, X_KAP + k] / (1.0 + h * aux[k])
        xn[X_ALP + k] = x[X_ALP + k] + h * kb[0, X_ALP + k] / (1.0 + h * aux[4 + k])
    for k in range(X_STRUT, x.shape[0]):  # the struts' states: explicit
        xn[k] = x[k] + h * kb[0, k]
    q0, q1, q2, q3, q4, q5, q6, q7 = position_rates_s(xn)  # scalars: nothing allocated per step
    xn[X_POS] = x[X_POS] + h * q0
    xn[X_POS + 1] = x[X_POS + 1] + h * q1
    xn[X_POS + 2] = x[X_POS + 2] + h * q2
    xn[X_ANG] = x[X_ANG] + h * q3
    xn[X_ANG + 1] = x[X_ANG + 1] + h * q4
    xn[X_ANG + 2] = x[X_ANG + 2] + h * q5
    xn[X_S] = x[X_S] + h * q6
    xn[X_S + 1] = x[X_S + 1] + h * q7


@njit(cache=True, **NO_REFCOUNT)
def inputs_at(t, p, ctrl_period, posts, posts_dt):
    """Set the time-continuous inputs at time ``t`` [s] in ``p``: the rack [m] and its rate [m/s]
    by the schedule's first-order hold from the last driver sample (at ``P_U_RACK_T0``) over one
    driver period ``ctrl_period`` [s], the post displacements [m] and velocities [m/s] and the
    external chassis load [N].  In the host-input mode (``p[P_U_HOST]`` set) the host's holds
    instead (:func:`host_inputs_at`)."""
    if p[P_U_HOST] != 0.0:
        host_inputs_at(t, p)
        return
    r, rate = rack_hold(t, p[P_U_RACK_T0], p[P_U_RACK_PREV], p[P_U_RACK_CMD], ctrl_period)
    p[P_U_RACK_RATE] = rate
    p[P_U_RACK] = r
    posts_into(t, posts, posts_dt, p, P_U_POST, P_U_POSTV, P_U_LOAD)


@njit(cache=True, **NO_REFCOUNT)
def host_inputs_at(t, p):
    """The host-input mode's time-continuous inputs at time ``t`` [s] into ``p``: the rack [m] and
    the road heights under fl, fr, rl, rr [m] (as post displacements, up +) with their rates, each
    by a first-order hold from its value at the host's last sample (``P_U_RACK_T0``) to the host's
    value over the hold period ``P_U_HOLD`` [s] -- the hold the driver's rack follows."""
    hold = p[P_U_HOLD]
    if hold <= 0.0:  # no host sample yet: the inputs stay where they are
        return
    t0 = p[P_U_RACK_T0]
    r, rate = rack_hold(t, t0, p[P_U_RACK_PREV], p[P_U_RACK_CMD], hold)
    p[P_U_RACK_RATE] = rate
    p[P_U_RACK] = r
    for w in range(4):
        z, v = rack_hold(t, t0, p[P_U_ROAD_PREV + w], p[P_U_ROAD_CMD + w], hold)
        p[P_U_POST + w] = z
        p[P_U_POSTV + w] = v


@njit(cache=True, **NO_REFCOUNT)
def latch_host_inputs(k, t, p):
    """Take the host's waiting inputs (``P_U_NEXT_*``, written by :func:`put_host_inputs`) at step
    ``k``, time ``t`` [s], as the driver's sample takes its commands: the rack and the road heights
    start a first-order hold from where they are now to the host's values over the host's hold
    period (at ``k = 0`` they start at the host's values); the drive and brake torques [N m] are
    held from here (zero-order hold)."""
    if k == 0:
        p[P_U_RACK] = p[P_U_NEXT_RACK]
        for w in range(4):
            p[P_U_POST + w] = p[P_U_NEXT_ROAD + w]
    p[P_U_RACK_PREV] = p[P_U_RACK]
    p[P_U_RACK_CMD] = p[P_U_NEXT_RACK]
    p[P_U_RACK_T0] = t
    p[P_U_HOLD] = p[P_U_NEXT_HOLD]
    p[P_U_DRIVE] = p[P_U_NEXT_DRIVE]
    p[P_U_BRAKE] = p[P_U_NEXT_BRAKE]
    for w in range(4):
        p[P_U_ROAD_PREV + w] = p[P_U_POST + w]
        p[P_U_ROAD_CMD + w] = p[P_U_NEXT_ROAD + w]
    p[P_U_PENDING] = 0.0


@njit(cache=True)
def put_host_inputs(p, u):
    """Write the host's inputs ``u`` (:data:`~.layout.N_HOST_INPUTS` values in that order) into
    ``p``'s waiting slots; the next step takes them (:func:`latch_host_inputs`)."""
    for i in range(u.shape[0]):
        p[P_U_NEXT_RACK + i] = u[i]
    p[P_U_PENDING] = 1.0


@njit(cache=True, **NO_REFCOUNT)
def driver_view(x, p):
    """(x, y) of the front-axle ground point, yaw, forward speed of the chassis reference point."""
    cr, sr = math.cos(x[X_ANG]), math.sin(x[X_ANG])
    cp, sp = math.cos(x[X_ANG + 1]), math.sin(x[X_ANG + 1])
    cy, sy = math.cos(x[X_ANG + 2]), math.sin(x[X_ANG + 2])
    # the first two rows of the chassis rotation, as scalars: nothing allocated per driver sample
    R00, R01, R02, R10, R11, R12, _R20, _R21, _R22 = rotation_entries(cr, sr, cp, sp, cy, sy)
    fa0, fa1, fa2 = p[P_FRONT_AXLE], p[P_FRONT_AXLE + 1], p[P_FRONT_AXLE + 2]
    px = x[X_POS] + R00 * fa0 + R01 * fa1 + R02 * fa2
    py = x[X_POS + 1] + R10 * fa0 + R11 * fa1 + R12 * fa2
    # forward speed of the reference point: u + (w x ref)_x
    vx = x[X_VEL] + x[X_OMG + 1] * p[P_REF + 2] - x[X_OMG + 2] * p[P_REF + 1]
    return px, py, x[X_ANG + 2], vx


@njit(cache=True, **NO_REFCOUNT)
def _set_inputs(k, x, p, h, ctrl_every, drv_p, drv_st, path_x, path_y, path_s, v_target, rack_open, posts, posts_dt):
    """The inputs at the start of step ``k``: the driver (sampled every ``ctrl_every`` steps, its
    drive and brake torques held between samples, its rack command reached by a first-order hold
    over one driver period), the struts' levelling (sampled with the driver: its flow held until
    the next sample; its memory in ``p``) and the posts.  In the host-input mode the host's waiting
    inputs, if any, take the driver's place (:func:`latch_host_inputs`) and the schedule is unused."""
    t = k * h
    ctrl_period = ctrl_every * h
    inputs_at(t, p, ctrl_period, posts, posts_dt)  # the rack reached at t by the previous hold
    if p[P_U_HOST] != 0.0:  # host-input mode: the host's sample, no driver
        if p[P_U_PENDING] != 0.0:
            latch_host_inputs(k, t, p)
    elif k % ctrl_every == 0:
        j = k // ctrl_every
        if j >= v_target.shape[0]:
            j = v_target.shape[0] - 1
        px, py, yaw, vx = driver_view(x, p)
        r, dr, br = driver_step_compiled(
            drv_p, drv_st, t, px, py, yaw, vx, v_target[j], path_x, path_y, path_s, rack_open[j]
        )
        if k == 0:
            p[P_U_RACK] = r
        p[P_U_RACK_PREV] = p[P_U_RACK]
        p[P_U_RACK_CMD] = r
        p[P_U_RACK_T0] = t
        p[P_U_DRIVE] = dr
        p[P_U_BRAKE] = br
    if k % ctrl_every == 0 and p[P_STRUT_ON] != 0.0:  # the levelling: sampled with the driver, in both modes
        _levelling(x, p, ctrl_period)


@njit(cache=True, **REFCOUNT)
def _levelling(x, p, ctrl_period):
    """The struts' levelling sample: the flows it holds until the next sample into ``p`` (its
    memory there too), from the compressions at ``x``.  Allocates its scratch (a strut vehicle's
    driver period only; the caller runs without reference counting)."""
    comp = np.empty(2)
    strut_compressions(x, p, comp)
    lo = int(p[P_LV_OFF])
    for side in range(2):
        m0 = P_LV_MEM + 2 * side
        p[P_Q_LEVEL + side] = levelling_step(p[lo : lo + 6], p[m0 : m0 + 2], comp[side], ctrl_period)


#: guard buffers of a run (:func:`new_guard`): the last change of each transient slip, and how
#: many steps in a row it has alternated in sign
N_GUARD = 8


@njit(cache=True)
def new_guard():
    """Zeroed oscillation-guard buffers ``(last change [8], alternation count [8])``."""
    return np.zeros(N_GUARD), np.zeros(N_GUARD, dtype=np.int64)


@njit(cache=True, **NO_REFCOUNT)
def _advance(
    k,
    x,
    xn,
    p,
    h,
    tab,
    ctrl_every,
    want_out,
    row,
    aux,
    drv_p,
    drv_st,
    path_x,
    path_y,
    path_s,
    v_target,
    rack_open,
    posts,
    posts_dt,
    kb,
    ws,
    osc_last,
    osc_count,
):
    """Step ``k`` -> ``k + 1`` from ``x`` into ``xn``: inputs, one integrator step (outputs at step
    ``k`` into ``row`` when ``want_out``; ``kb``, ``ws`` from :func:`new_work`), the divergence
    and oscillation guards (``osc_last``, ``osc_count`` from :func:`new_guard`, updated).
    Returns the status."""
    _set_inputs(k, x, p, h, ctrl_every, drv_p, drv_st, path_x, path_y, path_s, v_target, rack_open, posts, posts_dt)
    st = step_once(tab, k * h, x, xn, h, p, aux, row, want_out, ctrl_every * h, posts, posts_dt, kb, ws)
    if st != 0:
        return STATUS_OFF_ROAD
    if _bad(xn):
        return STATUS_DIVERGED
    if p[P_KC_EXTRAP] == 0.0:
        lo = p[P_KC_T0]
        hi = lo + (p[P_KC_NT] - 1.0) * p[P_KC_DT]
        for side in range(2):
            if xn[X_S + side] < lo or xn[X_S + side] > hi:
                return STATUS_OFF_TABLES
    status = STATUS_OK
    for i in range(N_GUARD):
        dlt = xn[X_KAP + i] - x[X_KAP + i]
        if abs(dlt) > OSC_MIN and dlt * osc_last[i] < 0.0:
            osc_count[i] += 1
            if osc_count[i] >= OSC_STEPS:
                status = STATUS_OSCILLATING
        else:
            osc_count[i] = 0
        osc_last[i] = dlt
    return status


@njit(cache=True)
def _integrate(
    k0,
    n,
    x,
    p,
    h,
    tab,
    ctrl_every,
    out_every,
    drv_p,
    drv_st,
    path_x,
    path_y,
    path_s,
    v_target,
    rack_open,
    posts,
    posts_dt,
    kb,
    ws,
    row,
    aux,
    osc_last,
    osc_count,
    outs,
    times,
    states,
):
    """Steps ``k0`` .. ``k0 + n - 1`` from the state ``x`` (overwritten by the last state reached).

    At every step ``k`` with ``k % out_every == 0`` the outputs, time and state at step ``k`` are
    written to the next rows of ``outs``, ``times``, ``states``.  Returns ``(rows written,
    status, k)``: with a nonzero status ``x`` is the offending state after step ``k``; else ``k``
    is ``k0 + n``."""
    xn = np.empty_like(x)
    xa = x.copy()
    j = 0
    for k in range(k0, k0 + n):
        want = k % out_every == 0
        st = _advance(
            k,
            xa,
            xn,
            p,
            h,
            tab,
            ctrl_every,
            want,
            row,
            aux,
            drv_p,
            drv_st,
            path_x,
            path_y,
            path_s,
            v_target,
            rack_open,
            posts,
            posts_dt,
            kb,
            ws,
            osc_last,
            osc_count,
        )
        if want:  # element by element: no row views, so no reference counts per step
            for c in range(row.size):
                outs[j, c] = row[c]
            for c in range(xa.size):
                states[j, c] = xa[c]
            times[j] = k * h
            j += 1
        if st != STATUS_OK:
            x[:] = xn
            return j, st, k
        xa, xn = xn, xa  # the new state; the old buffer takes the next step
    x[:] = xa
    return j, STATUS_OK, k0 + n


@njit(cache=True)
def _outputs_at(
    k,
    x,
    p,
    h,
    ctrl_every,
    drv_p,
    drv_st,
    path_x,
    path_y,
    path_s,
    v_target,
    rack_open,
    posts,
    posts_dt,
    kb,
    ws,
    row,
    aux,
):
    """The output channels at step ``k``'s state ``x`` into ``row`` (the driver sampled there, as
    the step would); returns the evaluation's status."""
    _set_inputs(k, x, p, h, ctrl_every, drv_p, drv_st, path_x, path_y, path_s, v_target, rack_open, posts, posts_dt)
    return evaluate_into(k * h, x, p, row, True, aux, kb[0], ws)


@njit(cache=True)
def _advance_n(
    k0,
    n,
    x,
    xn,
    p,
    h,
    tab,
    ctrl_every,
    drv_p,
    drv_st,
    path_x,
    path_y,
    path_s,
    v_target,
    rack_open,
    posts,
    posts_dt,
    kb,
    ws,
    row,
    aux,
    osc_last,
    osc_count,
):
    """Steps ``k0`` .. ``k0 + n - 1`` from ``x`` (the state reached is written back to ``x``; ``xn``
    is the second state buffer), recording nothing: the lean path of a host's communication step.
    Returns ``(status, k)`` as :func:`integrate` (with a nonzero status ``x`` is the offending
    state after step ``k``)."""
    xa = x
    xb = xn
    for k in range(k0, k0 + n):
        st = _advance(
            k,
            xa,
            xb,
            p,
            h,
            tab,
            ctrl_every,
            False,
            row,
            aux,
            drv_p,
            drv_st,
            path_x,
            path_y,
            path_s,
            v_target,
            rack_open,
            posts,
            posts_dt,
            kb,
            ws,
            osc_last,
            osc_count,
        )
        if st != STATUS_OK:
            if (k - k0) % 2 == 1:  # the offending state is in x's buffer: nothing to copy
                return st, k
            x[:] = xb
            return st, k
        xa, xb = xb, xa
    if n % 2 == 1:
        x[:] = xa
    return STATUS_OK, k0 + n


@njit(cache=True)
def _step_into(
    k,
    x,
    xn,
    p,
    h,
    tab,
    ctrl_every,
    drv_p,
    drv_st,
    path_x,
    path_y,
    path_s,
    v_target,
    rack_open,
    posts,
    posts_dt,
    kb,
    ws,
    aux,
    osc_last,
    osc_count,
    outs,
    i,
):
    """Step ``k`` -> ``k + 1`` with its outputs at step ``k`` written to ``outs[i]`` and the new state
    back in ``x`` (``xn``: scratch): the lean path of a paced run, one compiled call per step.
    Returns the status (with a nonzero status ``x`` is the offending state)."""
    st = _advance(
        k,
        x,
        xn,
        p,
        h,
        tab,
        ctrl_every,
        True,
        outs[i],
        aux,
        drv_p,
        drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        osc_last,
        osc_count,
    )
    x[:] = xn
    return st


@njit(cache=True)
def _advance_host(
    u,
    k0,
    n,
    x,
    xn,
    p,
    h,
    tab,
    ctrl_every,
    drv_p,
    drv_st,
    path_x,
    path_y,
    path_s,
    v_target,
    rack_open,
    posts,
    posts_dt,
    kb,
    ws,
    row,
    aux,
    osc_last,
    osc_count,
):
    """The host's inputs ``u`` (:func:`put_host_inputs`, checked by the caller), :func:`advance_n`,
    then the outputs at the state reached into ``row`` (the inputs held there: what the next
    step's first evaluation sees unless the host sets new ones) -- a host's whole communication
    step in one compiled call.  The last evaluation changes nothing the next step uses (it
    recomputes the time-continuous inputs at that instant first).  Returns ``(status, k)``."""
    put_host_inputs(p, u)
    st, k = _advance_n(
        k0,
        n,
        x,
        xn,
        p,
        h,
        tab,
        ctrl_every,
        drv_p,
        drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        row,
        aux,
        osc_last,
        osc_count,
    )
    if st == STATUS_OK:
        t = k * h
        inputs_at(t, p, ctrl_every * h, posts, posts_dt)
        evaluate_into(t, x, p, row, True, aux, kb[0], ws)
    return st, k


# ---------------------------------------------------------------------- the entry kernels
@njit(cache=True)
def set_inputs(k, x, drv_st, a):
    """:func:`_set_inputs` at step ``k`` from the state ``x`` into the run's parameters (``a``:
    the run's :class:`RunArrays` as a plain tuple; ``drv_st``: the driver's state to update, the
    run's own or a scratch copy)."""
    (
        _x,
        _xn,
        p,
        _tab,
        h,
        ctrl_every,
        drv_p,
        _drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        _kb,
        _ws,
        _row,
        _aux,
        _osc_last,
        _osc_count,
    ) = a
    _set_inputs(k, x, p, h, ctrl_every, drv_p, drv_st, path_x, path_y, path_s, v_target, rack_open, posts, posts_dt)


@njit(cache=True)
def integrate(k0, n, out_every, a, outs, times, states):
    """:func:`_integrate`: steps ``k0`` .. ``k0 + n - 1`` from the run's state (``a``: its
    :class:`RunArrays` as a plain tuple; the state is overwritten by the last one reached), the
    outputs, times and states at every ``out_every``-th step into the next rows of ``outs``,
    ``times``, ``states``.  Returns ``(rows written, status, k)``."""
    (
        x,
        _xn,
        p,
        tab,
        h,
        ctrl_every,
        drv_p,
        drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        row,
        aux,
        osc_last,
        osc_count,
    ) = a
    return _integrate(
        k0,
        n,
        x,
        p,
        h,
        tab,
        ctrl_every,
        out_every,
        drv_p,
        drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        row,
        aux,
        osc_last,
        osc_count,
        outs,
        times,
        states,
    )


@njit(cache=True)
def outputs_at(k, drv_st, a):
    """:func:`_outputs_at`: the output channels at step ``k``'s state (the run's ``x``) into the
    run's ``row``, the driver sampled with the state ``drv_st`` (a scratch copy keeps the run's
    own); ``a``: the run's :class:`RunArrays` as a plain tuple.  Returns the evaluation's status."""
    (
        x,
        _xn,
        p,
        _tab,
        h,
        ctrl_every,
        drv_p,
        _drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        row,
        aux,
        _osc_last,
        _osc_count,
    ) = a
    return _outputs_at(
        k,
        x,
        p,
        h,
        ctrl_every,
        drv_p,
        drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        row,
        aux,
    )


@njit(cache=True)
def advance_n(k0, n, a):
    """:func:`_advance_n`: steps ``k0`` .. ``k0 + n - 1`` from the run's state (``a``: its
    :class:`RunArrays` as a plain tuple), recording nothing.  Returns ``(status, k)``."""
    (
        x,
        xn,
        p,
        tab,
        h,
        ctrl_every,
        drv_p,
        drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        row,
        aux,
        osc_last,
        osc_count,
    ) = a
    return _advance_n(
        k0,
        n,
        x,
        xn,
        p,
        h,
        tab,
        ctrl_every,
        drv_p,
        drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        row,
        aux,
        osc_last,
        osc_count,
    )


@njit(cache=True)
def step_into(k, a, outs, i):
    """:func:`_step_into`: step ``k`` -> ``k + 1``, its outputs at step ``k`` into ``outs[i]``, the
    new state back in the run's ``x`` (``a``: its :class:`RunArrays` as a plain tuple).  Returns
    the status."""
    (
        x,
        xn,
        p,
        tab,
        h,
        ctrl_every,
        drv_p,
        drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        _row,
        aux,
        osc_last,
        osc_count,
    ) = a
    return _step_into(
        k,
        x,
        xn,
        p,
        h,
        tab,
        ctrl_every,
        drv_p,
        drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        aux,
        osc_last,
        osc_count,
        outs,
        i,
    )


@njit(cache=True)
def step_row(k, a):
    """Step ``k`` -> ``k + 1`` with its outputs at step ``k`` into the run's ``row`` and the new
    state back in its ``x`` (``a``: its :class:`RunArrays` as a plain tuple): :func:`_advance` into
    the second buffer, then copied.  Returns the status."""
    (
        x,
        xn,
        p,
        tab,
        h,
        ctrl_every,
        drv_p,
        drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        row,
        aux,
        osc_last,
        osc_count,
    ) = a
    # a run-time True, not the literal: the same compiled _advance as :func:`_integrate`'s
    # (whose flag varies by step), so a step here is that one to the bit whatever compiled first
    want = k >= 0
    st = _advance(
        k,
        x,
        xn,
        p,
        h,
        tab,
        ctrl_every,
        want,
        row,
        aux,
        drv_p,
        drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        osc_last,
        osc_count,
    )
    x[:] = xn
    return st


@njit(cache=True)
def advance_host(u, k0, n, a):
    """:func:`_advance_host`: the host's inputs ``u``, ``n`` steps recording nothing, then the
    outputs at the state reached into the run's ``row`` (``a``: its :class:`RunArrays` as a plain
    tuple) -- a host's whole communication step in one compiled call.  Returns ``(status, k)``."""
    (
        x,
        xn,
        p,
        tab,
        h,
        ctrl_every,
        drv_p,
        drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        row,
        aux,
        osc_last,
        osc_count,
    ) = a
    return _advance_host(
        u,
        k0,
        n,
        x,
        xn,
        p,
        h,
        tab,
        ctrl_every,
        drv_p,
        drv_st,
        path_x,
        path_y,
        path_s,
        v_target,
        rack_open,
        posts,
        posts_dt,
        kb,
        ws,
        row,
        aux,
        osc_last,
        osc_count,
    )

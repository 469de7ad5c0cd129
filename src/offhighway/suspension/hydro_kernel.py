"""The hydro-pneumatic strut's compiled law (numba): the orifice law and its inverse, the seal
friction, the end stops, the strut's force and state derivatives (:func:`strut_eval`, which a
surrogate's packed vector sends to its network), one implicit step of its states
(:func:`strut_step`) and the levelling controller's sample (:func:`levelling_step`).  Units, sign
conventions and the model: :mod:`offhighway.suspension.hydropneumatic`; the slots of the packed
parameter vector ``sp``: :mod:`.hydro_tables`."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .._numba import NO_REFCOUNT, njit
from .hydro_tables import (
    I_A_A,
    I_A_AB,
    I_A_P,
    I_CD,
    I_CV_W,
    I_C_V,
    I_DIR_DP,
    I_DOUBLE,
    I_DPT,
    I_F_C,
    I_F_S,
    I_GAMMA,
    I_K_STOP,
    I_MR_A,
    I_MR_P,
    I_P_AB,
    I_RHO,
    I_TAU,
    I_T_WALL,
    I_VG_A,
    I_VG_P,
    I_V_EPS,
    I_V_ST,
    I_X_BUMP,
    I_X_REB,
    LEVEL_DRAIN,
    LEVEL_FILL,
    LEVEL_OFF,
    N_PARAMS,
)
from .surrogate_kernel import state_mlp_eval


# ---------------------------------------------------------------------- compiled kernels
@njit(cache=True)
def _ramp(u: float) -> float:
    """C1 ramp: 0 below 0, 3u^2 - 2u^3 on [0, 1], 1 above."""
    if u <= 0.0:
        return 0.0
    if u >= 1.0:
        return 1.0
    return u * u * (3.0 - 2.0 * u)


@njit(cache=True, **NO_REFCOUNT)
def orifice_flow(sp: NDArray[np.float64], i_block: int, dp: float) -> float:
    """Flow [m^3/s] through an orifice block (``i_block`` = slot of its bump area) at the pressure
    drop ``dp`` [Pa] (chamber minus accumulator; positive flow: chamber -> accumulator, bump)."""
    a_b, a_r = sp[i_block], sp[i_block + 1]
    s = 0.5 * (1.0 + math.tanh(dp / sp[I_DIR_DP]))
    area = a_r + (a_b - a_r) * s
    w = sp[I_CV_W]
    area += sp[i_block + 3] * _ramp((dp - sp[i_block + 2]) / w)  # bump check valve
    area += sp[i_block + 5] * _ramp((-dp - sp[i_block + 4]) / w)  # rebound check valve
    dpt = sp[I_DPT]
    q: float = sp[I_CD] * area * math.sqrt(2.0 / sp[I_RHO]) * dp / math.sqrt(math.sqrt(dp * dp + dpt * dpt))
    return q


@njit(cache=True)
def _single_area_drop(k: float, dpt: float, q: float) -> float:
    """Pressure drop [Pa] of one fixed orifice of conductance ``k = C_d A sqrt(2/rho)`` passing
    ``q`` [m^3/s] (closed form: ``(q/k)^4 (dp^2 + dp_t^2) = dp^4``)."""
    r2 = (q / k) * (q / k)
    r4 = r2 * r2
    dp = math.sqrt(0.5 * (r4 + math.sqrt(r4 * r4 + 4.0 * r4 * dpt * dpt)))
    return dp if q > 0.0 else -dp


@njit(cache=True)
def _ramp_slope(u: float) -> float:
    """d/du of :func:`_ramp`."""
    if u <= 0.0 or u >= 1.0:
        return 0.0
    return 6.0 * u * (1.0 - u)


@njit(cache=True, **NO_REFCOUNT)
def orifice_flow_slope(sp: NDArray[np.float64], i_block: int, dp: float) -> tuple[float, float]:
    """:func:`orifice_flow` and its derivative d Q / d dp [m^3/(s Pa)], analytic."""
    a_b, a_r = sp[i_block], sp[i_block + 1]
    th = math.tanh(dp / sp[I_DIR_DP])
    area = a_r + (a_b - a_r) * 0.5 * (1.0 + th)
    darea = (a_b - a_r) * 0.5 * (1.0 - th * th) / sp[I_DIR_DP]
    w = sp[I_CV_W]
    ub = (dp - sp[i_block + 2]) / w
    ur = (-dp - sp[i_block + 4]) / w
    area += sp[i_block + 3] * _ramp(ub) + sp[i_block + 5] * _ramp(ur)
    darea += (sp[i_block + 3] * _ramp_slope(ub) - sp[i_block + 5] * _ramp_slope(ur)) / w
    dpt = sp[I_DPT]
    r2 = dp * dp + dpt * dpt
    q4 = math.sqrt(math.sqrt(r2))
    g = dp / q4
    dg = (0.5 * dp * dp + dpt * dpt) / (r2 * q4)
    k = sp[I_CD] * math.sqrt(2.0 / sp[I_RHO])
    return k * area * g, k * (darea * g + area * dg)


@njit(cache=True, **NO_REFCOUNT)
def orifice_pressure_drop(sp: NDArray[np.float64], i_block: int, q: float) -> float:
    """The inverse of :func:`orifice_flow`: the pressure drop [Pa] that passes the flow ``q``
    [m^3/s].  The flow law is monotonic in ``dp``: Newton (analytic slope) inside a bracket (0 and
    the drop of the smallest of the block's areas), from the closed-form drop of the fixed area
    of the flow's direction, bisecting whenever a step would leave the bracket."""
    if q == 0.0:
        return 0.0
    root = math.sqrt(2.0 / sp[I_RHO])
    dpt = sp[I_DPT]
    a_min = min(sp[i_block], sp[i_block + 1])
    a_dir = sp[i_block] if q > 0.0 else sp[i_block + 1]
    lo, hi = 0.0, _single_area_drop(sp[I_CD] * a_min * root, dpt, q)
    if q < 0.0:
        lo, hi = hi, 0.0
    dp = hi if q > 0.0 else lo
    if a_dir != a_min:
        dp = _single_area_drop(sp[I_CD] * a_dir * root, dpt, q)
    if not (lo <= dp <= hi):
        dp = 0.5 * (lo + hi)
    for _ in range(100):
        f, df = orifice_flow_slope(sp, i_block, dp)
        f -= q
        if f == 0.0:
            return dp
        if f > 0.0:
            hi = dp
        else:
            lo = dp
        nxt = dp - f / df if df > 0.0 else 0.5 * (lo + hi)
        if not (lo <= nxt <= hi):
            nxt = 0.5 * (lo + hi)
        if abs(nxt - dp) <= 1e-13 * (abs(dp) + dpt):
            return nxt
        dp = nxt
    return dp


@njit(cache=True, **NO_REFCOUNT)
def friction_force(sp: NDArray[np.float64], v: float) -> float:
    """Seal friction [N] opposing the compression rate ``v`` [m/s] (Stribeck, smooth)."""
    fc, fs = sp[I_F_C], sp[I_F_S]
    vs = sp[I_V_ST]
    f: float = (fc + (fs - fc) * math.exp(-((v / vs) ** 2))) * math.tanh(v / sp[I_V_EPS]) + sp[I_C_V] * v
    return f


@njit(cache=True, **NO_REFCOUNT)
def strut_eval(
    sp: NDArray[np.float64],
    x: float,
    v: float,
    state: NDArray[np.float64],
    q_level: float,
    dstate: NDArray[np.float64],
    out: NDArray[np.float64],
) -> float:
    """The strut at compression ``x`` [m] (from design, bump +) and rate ``v`` [m/s] with states
    ``state`` = (T_gp, T_ga, V_oil) and the levelling flow ``q_level`` [m^3/s] (into the cylinder):
    writes the state derivatives into ``dstate`` and :data:`OUTPUTS` into ``out``; returns the
    push-apart force [N] (compression +).

    A packed vector longer than :data:`N_PARAMS` carries a neural surrogate of the hydraulics
    after the physics slots (:mod:`.surrogate_kernel`): the network gives the gas springs' and
    orifices' force, the cylinder pressure and the gas temperatures' rates; the seal friction (a
    near-discontinuity at zero rate that a small network smears) and the end stops stay this
    module's closed-form laws."""
    if sp.shape[0] > N_PARAMS:
        force = state_mlp_eval(sp, N_PARAMS, x, v, state, q_level, sp[I_TAU], sp[I_T_WALL], dstate, out)
        ff = friction_force(sp, v)
        stop = end_stop_force(sp, x)
        out[6] = ff
        out[9] = stop
        return force + ff + stop
    A_p, A_a = sp[I_A_P], sp[I_A_A]
    gm1 = sp[I_GAMMA] - 1.0
    tau, tw = sp[I_TAU], sp[I_T_WALL]
    # piston side: gas volume follows the strut and the added oil
    Vp = sp[I_VG_P] - A_p * x - state[2]
    dVp = -A_p * v - q_level
    Tp = state[0]
    pgp = sp[I_MR_P] * Tp / Vp
    dstate[0] = (tw - Tp) / tau - gm1 * Tp * dVp / Vp
    qp = A_p * v + q_level
    pcyl = pgp + orifice_pressure_drop(sp, I_P_AB, qp)
    force = pcyl * A_p
    pann = 0.0
    pga = 0.0
    Va = 0.0
    qa = 0.0
    if sp[I_DOUBLE] != 0.0:
        Va = sp[I_VG_A] + A_a * x
        dVa = A_a * v
        Ta = state[1]
        pga = sp[I_MR_A] * Ta / Va
        dstate[1] = (tw - Ta) / tau - gm1 * Ta * dVa / Va
        qa = -A_a * v
        pann = pga + orifice_pressure_drop(sp, I_A_AB, qa)
        force -= pann * A_a
    else:
        dstate[1] = (tw - state[1]) / tau
    dstate[2] = q_level
    ff = friction_force(sp, v)
    stop = end_stop_force(sp, x)
    force += ff + stop
    out[0], out[1], out[2] = pcyl, pgp, Vp
    out[3], out[4], out[5] = pann, pga, Va
    out[6], out[7], out[8] = ff, qp, qa
    out[9] = stop
    total: float = force
    return total


@njit(cache=True, **NO_REFCOUNT)
def end_stop_force(sp: NDArray[np.float64], x: float) -> float:
    """Force [N] of the elastic bump (rebound) stop at compression ``x`` [m] beyond the bump
    stroke (below minus the rebound stroke), compression +."""
    if x > sp[I_X_BUMP]:
        bump: float = sp[I_K_STOP] * (x - sp[I_X_BUMP])
        return bump
    if x < -sp[I_X_REB]:
        rebound: float = sp[I_K_STOP] * (x + sp[I_X_REB])
        return rebound
    return 0.0


@njit(cache=True)
def strut_step(
    sp: NDArray[np.float64],
    x: float,
    v: float,
    state0: NDArray[np.float64],
    dstate0: NDArray[np.float64],
    q_level: float,
    h: float,
    state1: NDArray[np.float64],
    dstate1: NDArray[np.float64],
    out: NDArray[np.float64],
) -> float:
    """The strut at the end of a step of ``h`` [s] that ends at compression ``x`` [m] and rate
    ``v`` [m/s]: its states advanced from ``state0`` (derivative ``dstate0`` at the step's start)
    by the trapezoidal rule, ``state1 = state0 + h/2 (dstate0 + f(state1))``, solved by fixed-point
    iteration (it contracts by ``h/2 (1/tau + (gamma-1)|dV/dt|/V)``, far below 1 at an implicit
    solver's millisecond step), into ``state1`` with their derivative in ``dstate1``.  Returns
    the push-apart force [N] at the step's end; ``out`` as :func:`strut_eval`.  For models whose
    own implicit integrator advances the strut's ends (the multibody model)."""
    n = state0.shape[0]
    for j in range(n):
        state1[j] = state0[j] + h * dstate0[j]
    for _ in range(50):
        strut_eval(sp, x, v, state1, q_level, dstate1, out)
        change = 0.0
        for j in range(n):
            nxt = state0[j] + 0.5 * h * (dstate0[j] + dstate1[j])
            scale = abs(nxt) + (1.0 if j < 2 else 1e-6)
            change = max(change, abs(nxt - state1[j]) / scale)
            state1[j] = nxt
        if change < 1e-14:
            break
    return strut_eval(sp, x, v, state1, q_level, dstate1, out)


@njit(cache=True, **NO_REFCOUNT)
def levelling_step(lv: NDArray[np.float64], mem: NDArray[np.float64], error: float, dt: float) -> float:
    """One sample of the ride-height controller (digital, sampled with the driver): ``error`` [m]
    the compression above the design (positive: sitting too low), ``dt`` [s] since the last
    sample, ``mem`` = (valve mode, time the error has been outside the dead band [s]), updated.
    The valve opens to fill (drain) once the error has stayed above (below) the dead band for the
    delay and closes inside the hysteresis band (or if the error changes sign).  Returns the
    levelling flow [m^3/s] into the cylinder, held until the next sample."""
    if lv[0] == 0.0:
        return 0.0
    band, stop, delay = lv[1], lv[2], lv[3]
    if mem[0] == LEVEL_OFF:
        if abs(error) > band:
            mem[1] += dt
        else:
            mem[1] = 0.0
        if mem[1] >= delay:
            mem[0] = LEVEL_FILL if error > 0.0 else LEVEL_DRAIN
            mem[1] = 0.0
    elif abs(error) < stop or (mem[0] == LEVEL_FILL and error < 0.0) or (mem[0] == LEVEL_DRAIN and error > 0.0):
        mem[0] = LEVEL_OFF
    if mem[0] == LEVEL_FILL:
        q_fill: float = lv[4]
        return q_fill
    if mem[0] == LEVEL_DRAIN:
        q_drain: float = -lv[5]
        return q_drain
    return 0.0

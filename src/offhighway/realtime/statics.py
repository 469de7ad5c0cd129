"""The real-time model at rest on a slope: the held static equilibrium.

On a road with grade or cross slope the weight has a component along the road, which only the
tyres' horizontal forces can hold.  At standstill the tyre's transient states are carcass
deflections (``du/dt = -Vsx``, ``dv/dt = Vcy``): the tyre is a spring to the ground, so a state at
rest is any pose plus deflections ``u_i, v_i`` whose forces balance the weight, with every
velocity zero.  That horizontal problem is statically indeterminate (8 deflections, 3
horizontal equations); this module takes the **compatible** solution:

* the *touch-down pose* ``q_ref``: the pose the vertical-only solve gives (heave, roll, pitch and
  the front travels in equilibrium, no horizontal tyre force, :func:`.rest.static_state`), i.e.
  the tractor lowered onto the slope and held there horizontally -- its contact patches glue to
  the ground where they touched;
* released, the chassis moves to ``q`` (all six chassis coordinates and the two travels) and each
  tyre's deflection is the slip displacement of its patch, the model's own slip velocities for the
  pose change ``q - q_ref`` taken over unit time (``u = -Vsx``, ``v = Vcy`` at zero deflection), with
  each wheel locked to its carrier (the parking brake holds it: the wheel turns only with the
  chassis or upright).  This is the deflection the relaxation ODE integrates along the way to first
  order in ``q - q_ref`` (a few mm and mrad here);
* the brakes hold statically (:func:`offhighway.wheel.torques.hold_torque`): each brake supplies
  the torque that holds its wheel, up to its capacity.

The multibody model's held static solve takes the same solution.  With hydro-pneumatic struts each strut is levelled to its
design length at its own load (unequal on a cross slope): the oil volumes are unknowns in place of
the travels, as on a level road.

A three-wheel stance is an equilibrium: on a steep cross slope the uphill wheel of the stiff
(unsuspended) rear axle lifts well before the tractor overturns, which it does only when the
uphill front wheel unloads too.  No equilibrium: two or more wheels below :data:`LIFT_FRACTION`
of the mean wheel load raise :class:`~offhighway.errors.TippingError` (on two wheels the vehicle
balances at best on the line between them: the overturning point); tyres beyond their friction,
or a brake beyond its capacity, raise :class:`~offhighway.errors.SlidingError`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize

from ..errors import NoEquilibriumError, SimulationError, SlidingError, TippingError
from ..road.grid import grid_height_normal_at
from .layout import (
    P_BRAKE_HOLD,
    P_ROAD_NX,
    P_ROAD_NY,
    P_ROAD_OFF,
    P_STRUT_L0,
    P_U_BRAKE,
    P_U_DRIVE,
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
from ..wheel.loads import LIFT_FRACTION, peak_lateral_force
from ..wheel.torques import HOLD_RATE
from .model import evaluate, rotation
from .outputs import COLUMN, N_OUT
from .rest import level_pose, static_state

WHEELS = ("fl", "fr", "rl", "rr")
#: a failed search that ended with two wheels below this share of the mean wheel load: tipping
TIP_FRACTION = 0.02
#: largest residual acceleration [m/s^2, rad/s^2] of an accepted static state
TOL = 1e-7
_POSE = [X_POS, X_POS + 1, X_POS + 2, X_ANG, X_ANG + 1, X_ANG + 2, X_S, X_S + 1]
_ACC = [X_VEL, X_VEL + 1, X_VEL + 2, X_OMG, X_OMG + 1, X_OMG + 2, X_SD, X_SD + 1]
_OMEGA = [COLUMN[f"wheel_{w}.omega"] for w in WHEELS]
_FZ = [COLUMN[f"tire_{w}.fz"] for w in WHEELS]
_FX = [COLUMN[f"tire_{w}.fx"] for w in WHEELS]
_FY = [COLUMN[f"tire_{w}.fy"] for w in WHEELS]
_CENTRE = [(COLUMN[f"wheel_{w}.center.x"], COLUMN[f"wheel_{w}.center.y"]) for w in WHEELS]


@dataclass
class StaticState:
    """A state at rest (held static equilibrium) of the real-time model and what it carries.

    ``x``: the full state (velocities and spins zero); ``fz``, ``fx``, ``fy`` [N]: the tyres' W-axis
    forces per wheel (``fz`` the wheel loads); ``deflection`` [m]: the carcass deflections (u, v)
    per wheel; ``reference``: the touch-down state (no horizontal tyre force);
    ``slope`` [rad]: the road's largest slope at the start (from the road under the wheels);
    ``solve_s`` [s]: wall time; ``residual``: the largest residual acceleration; ``strut``: per side
    the oil volume added [m^3] and the damper length [m] (struts only); ``offset``: the solution's
    unknowns, offsets from the touch-down pose (a neighbour's ``guess``)."""

    x: np.ndarray
    fz: dict
    fx: dict
    fy: dict
    deflection: dict
    reference: np.ndarray
    slope: float
    solve_s: float
    residual: float
    strut: dict | None = field(default=None)
    offset: np.ndarray | None = field(default=None)


def _road_height(p, layer: int, x: float, y: float) -> tuple[float, float, float, float, bool]:
    """:func:`~offhighway.road.grid.grid_height_normal_at` of the packed road's ``layer`` (0 front,
    1 rear; stored x-fastest) at (x, y) [m]."""
    off, nx, ny = int(p[P_ROAD_OFF]), int(p[P_ROAD_NX]), int(p[P_ROAD_NY])
    return grid_height_normal_at(p, off, p, off + 7 + layer * nx * ny, 1, nx, x, y)


def laid_pose(setup, x_start: float, y_start: float, yaw: float) -> tuple[np.ndarray, float]:
    """A start guess laid on the road: the chassis pose (in a zero state) whose body plane follows the
    plane through the road heights under the four wheel centres, and that plane's largest slope [rad]."""
    p = setup.p
    x = level_pose(setup, x_start, y_start, yaw)
    c, s = math.cos(yaw), math.sin(yaw)
    cog = setup.chassis_cog
    out = np.zeros(N_OUT)
    evaluate(0.0, x, p, out, True, np.zeros(8))
    pts = []
    for i, (cx, cy) in enumerate(_CENTRE):
        wx, wy = out[cx], out[cy]
        h, _nx, _ny, _nz, ok = _road_height(p, i // 2, wx, wy)
        if not ok:
            raise SimulationError(
                f"real-time model: wheel {WHEELS[i]} stands off the road grid at x, y = {wx:.3f}, {wy:.3f} m"
            )
        dx, dy = wx - x_start, wy - y_start
        pts.append((c * dx + s * dy, -s * dx + c * dy, h))  # body-heading axes
    pts = np.array(pts)
    A = np.column_stack([np.ones(4), pts[:, 0], pts[:, 1]])
    a, b, cc = np.linalg.lstsq(A, pts[:, 2], rcond=None)[0]
    # angles of a few 1e-17 rad (rounding) would give the solver's finite differences a relative step
    # of that size: clear them
    b, cc = (0.0 if abs(b) < 1e-12 else b), (0.0 if abs(cc) < 1e-12 else cc)
    pitch = -math.atan(b)
    roll = math.atan(cc * math.cos(pitch))
    R = rotation(roll, pitch, yaw)
    x[X_POS : X_POS + 3] = np.array([x_start, y_start, a]) + R @ cog
    x[X_ANG], x[X_ANG + 1] = roll, pitch
    return x, math.atan(math.hypot(b, cc))


def _body_rates(q, dang):
    """Body angular velocity for Cardan (z-y-x) angle rates ``dang`` at the angles of ``q``."""
    r, pt = q[3], q[4]
    sr, cr, sp, cp = math.sin(r), math.cos(r), math.sin(pt), math.cos(pt)
    return np.array([dang[0] - sp * dang[2], cr * dang[1] + sr * cp * dang[2], -sr * dang[1] + cr * cp * dang[2]])


def held_static_state(
    setup, x_start: float, y_start: float, yaw: float, brake_torque: float, guess: np.ndarray | None = None
) -> StaticState:
    """The held static equilibrium on the road of ``setup`` (see the module doc): the vehicle's
    front-axle ground point at (``x_start``, ``y_start``) [m], heading ``yaw`` [rad], the brakes holding
    with ``brake_torque`` [N m, all wheels, split by the vehicle's ``brake_front_share``] of capacity;
    ``guess``: a start for the release from the touch-down pose (a neighbouring state's
    :attr:`StaticState.offset`: a sweep over rising slopes converges in fewer iterations).

    Raises :class:`~offhighway.errors.TippingError` (two wheels unload: the vehicle overturns),
    :class:`~offhighway.errors.SlidingError` (friction or brakes exceeded) or
    :class:`~offhighway.errors.NoEquilibriumError` (otherwise), each naming the slope and loads."""
    t0 = time.perf_counter()
    p = setup.p
    guess, slope = laid_pose(setup, x_start, y_start, yaw)
    deg = math.degrees(slope)
    weight = float(setup.info.get("weight", 0.0)) or None
    try:
        x_ref = static_state(setup, x_start, y_start, yaw, guess=guess)
    except NoEquilibriumError:
        raise
    except SimulationError as exc:
        raise TippingError(
            f"real-time model: no static state on the {deg:.2f} deg slope: even without "
            f"horizontal tyre forces the wheels find no stance ({_one_line(exc)})"
        ) from None
    out = np.zeros(N_OUT)
    aux = np.zeros(8)
    evaluate(0.0, x_ref, p, out, True, aux)
    fz_ref = out[_FZ].copy()
    weight = float(np.sum(fz_ref)) if weight is None else weight
    lift = LIFT_FRACTION * weight / 4.0
    _check_stance(fz_ref, lift, deg, "at touch-down")
    strut = setup.info.get("strut")
    q_ref = x_ref[_POSE].copy()
    base = x_ref.copy()
    base[X_VEL : X_VEL + 6] = 0.0
    base[X_SD : X_SD + 2] = 0.0
    base[X_W : X_W + 4] = 0.0
    base[X_KAP : X_KAP + 8] = 0.0
    oil = [X_STRUT + 2, X_STRUT + 5]
    area = strut.piston_area if strut is not None else 1.0
    lengths = [COLUMN["susp_fl.damper_length"], COLUMN["susp_fr.damper_length"]]
    l0 = p[[P_STRUT_L0, P_STRUT_L0 + 1]].copy()
    saved = p[[P_U_BRAKE, P_U_DRIVE, P_BRAKE_HOLD]].copy()
    xx = base.copy()

    def deflections(q):
        """(u, v) of the four tyres for the pose ``q``: the slip displacement from the touch-down pose."""
        xx[:] = base
        xx[_POSE] = q
        R = rotation(q[3], q[4], q[5])
        xx[X_VEL : X_VEL + 3] = R.T @ (q[0:3] - q_ref[0:3])
        xx[X_OMG : X_OMG + 3] = _body_rates(q, q[3:6] - q_ref[3:6])
        xx[X_SD : X_SD + 2] = q[6:8] - q_ref[6:8]
        evaluate(0.0, xx, p, out, True, aux)
        xx[X_W : X_W + 4] = -out[_OMEGA]  # locked: each wheel turns with its carrier
        d, _st = evaluate(0.0, xx, p, out, False, aux)
        return d[X_KAP : X_KAP + 4].copy(), d[X_ALP : X_ALP + 4].copy()

    def state(z):
        q = q_ref + z[:8]  # offsets from the touch-down pose: the solver's steps are absolute
        u, v = deflections(q)
        xx[:] = base
        xx[_POSE] = q
        xx[X_KAP : X_KAP + 4] = u
        xx[X_ALP : X_ALP + 4] = v
        if strut is not None:
            xx[oil] = x_ref[oil] + z[8:] * area
        return xx.copy()

    def residual(z):
        x = state(z)
        d, _st = evaluate(0.0, x, p, out, True, aux)
        r = d[_ACC]
        if strut is not None:
            r = np.concatenate([r, out[lengths] - l0])
        return r

    z0 = np.zeros(8 if strut is None else 10)
    if guess is not None and np.shape(guess) == z0.shape and np.all(np.isfinite(guess)):
        z0 = np.array(guess, dtype=float)
    try:
        p[P_U_BRAKE], p[P_U_DRIVE], p[P_BRAKE_HOLD] = brake_torque, 0.0, HOLD_RATE
        sol = optimize.root(residual, z0, method="hybr", options={"xtol": 1e-13})
        if np.max(np.abs(residual(sol.x))) > TOL:
            # Powell's hybrid method stalls where a stop or a wheel's lift puts a kink close to the
            # root; Levenberg-Marquardt steps over it, hybr then polishes
            if np.any(z0 != 0.0):  # a guess that misled: from the touch-down pose itself
                retry = optimize.root(residual, np.zeros_like(z0), method="hybr", options={"xtol": 1e-13})
                if np.max(np.abs(residual(retry.x))) < np.max(np.abs(residual(sol.x))):
                    sol = retry
        if np.max(np.abs(residual(sol.x))) > TOL:
            lm = optimize.root(residual, np.zeros_like(z0), method="lm", options={"xtol": 1e-13, "ftol": 1e-14})
            polished = optimize.root(residual, lm.x, method="hybr", options={"xtol": 1e-13})
            if np.max(np.abs(residual(polished.x))) < np.max(np.abs(residual(sol.x))):
                sol = polished
        res = residual(sol.x)
        x = state(sol.x)
        d, _st = evaluate(0.0, x, p, out, True, aux)
        fz, fx, fy = out[_FZ].copy(), out[_FX].copy(), out[_FY].copy()
        spin = d[X_W : X_W + 4].copy()
    finally:
        p[[P_U_BRAKE, P_U_DRIVE, P_BRAKE_HOLD]] = saved
    worst = float(np.max(np.abs(res)))
    _check_stance(fz, lift, deg, "held")
    if worst > TOL:  # (hybr may report no progress from a start at the root)
        # no root found: where the search ended with two wheels all but unloaded, the vehicle is
        # going over (near the overturning point the equilibrium folds and Newton loses it)
        _check_stance(fz, TIP_FRACTION * weight / 4.0, deg, "where the search ended")
        use = _friction_use(setup, fz, fx, fy, TIP_FRACTION * weight / 4.0)
        if np.max(use) > 0.9:
            k = int(np.argmax(use))
            raise SlidingError(
                f"real-time model: no static state on the {deg:.2f} deg slope: the tyres slide "
                f"(wheel {WHEELS[k]} at {use[k]:.0%} of its friction; loads {_fmt(fz)})"
            )
        raise NoEquilibriumError(
            f"real-time model: no static state on the {deg:.2f} deg slope found "
            f"({_one_line(sol.message)}; residual {worst:.2e}; loads {_fmt(fz)})"
        )
    if np.max(np.abs(spin)) > 1e-6:
        k = int(np.argmax(np.abs(spin)))
        raise SlidingError(
            f"real-time model: no static state on the {deg:.2f} deg slope: the brake of wheel "
            f"{WHEELS[k]} slips (capacity {brake_torque:.0f} N m in all; loads {_fmt(fz)})"
        )
    evaluate(0.0, x, p, out, True, aux)
    st = None
    if strut is not None:
        st = {
            tag: {"oil_volume": float(x[oil[k]]), "damper_length": float(out[lengths[k]])}
            for k, tag in enumerate(("fl", "fr"))
        }
    return StaticState(
        x=x,
        fz=dict(zip(WHEELS, map(float, fz))),
        fx=dict(zip(WHEELS, map(float, fx))),
        fy=dict(zip(WHEELS, map(float, fy))),
        deflection={w: (float(x[X_KAP + i]), float(x[X_ALP + i])) for i, w in enumerate(WHEELS)},
        reference=x_ref,
        slope=slope,
        solve_s=time.perf_counter() - t0,
        residual=worst,
        strut=st,
        offset=np.array(sol.x, dtype=float),
    )


def _check_stance(fz, lift: float, deg: float, when: str) -> None:
    """:class:`~offhighway.errors.TippingError` unless at least three wheels carry more than ``lift`` [N]:
    on two wheels (a side, or a diagonal) the vehicle balances at best on the line between them --
    the overturning point itself, an unstable balance the solver may still find."""
    lifted = [WHEELS[i] for i in range(4) if fz[i] < lift]
    if len(lifted) >= 2:
        raise TippingError(
            f"real-time model: no static state on the {deg:.2f} deg slope: the vehicle tips over "
            f"(wheels {' and '.join(lifted)} off the ground {when}; loads {_fmt(fz)})"
        )


def lifted_wheels(state: "StaticState", fraction: float = LIFT_FRACTION) -> list[str]:
    """The wheels of a static state that carry less than ``fraction`` of the mean wheel load."""
    mean = sum(state.fz.values()) / 4.0
    return [w for w in WHEELS if state.fz[w] < fraction * mean]


def _one_line(text) -> str:
    """``text`` with its line breaks folded (SciPy's solver messages carry one): errors are one line."""
    return " ".join(str(text).split())


def _fmt(fz) -> str:
    return ", ".join(f"{w} {f:.0f} N" for w, f in zip(WHEELS, fz))


def _friction_use(setup, fz, fx, fy, lift: float = 0.0) -> np.ndarray:
    """Per wheel, the horizontal tyre force over the tyre's peak lateral force at its load on the
    road's friction [-]."""
    use = np.zeros(4)
    mu = float(setup.p[int(setup.p[P_ROAD_OFF]) + 6])
    for i, tire in enumerate(setup.tires.values()):
        if fz[i] <= lift:  # (all but) off the ground: it holds nothing, and is asked for nothing
            continue
        peak = peak_lateral_force(tire, fz[i]) * mu
        use[i] = math.hypot(fx[i], fy[i]) / peak if peak > 0 else math.inf
    return use

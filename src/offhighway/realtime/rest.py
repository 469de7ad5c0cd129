"""The real-time model at rest on the road without horizontal tyre forces: the level pose and the
static state (heave, roll, pitch and the two front travels in equilibrium; with hydro-pneumatic
struts the levelled state).

A run starts from :func:`static_state` (:class:`~.run.RealtimeRun`); the held equilibrium on a
slope (:mod:`.statics`) starts from it too, as its touch-down pose.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import optimize

from ..errors import SimulationError
from .layout import P_STRUT_L0, X_ANG, X_OMG, X_POS, X_S, X_SD, X_STRUT, X_VEL, n_states
from .model import evaluate
from .outputs import COLUMN, N_OUT


def level_pose(setup, x_start: float, y_start: float, yaw: float) -> np.ndarray:
    """A zero state with the chassis at its design height and level, its front-axle ground point at
    (``x_start``, ``y_start``) [m], heading ``yaw`` [rad]."""
    x = np.zeros(n_states(setup.p))
    c, s = math.cos(yaw), math.sin(yaw)
    cog = setup.chassis_cog
    x[X_POS] = x_start + c * cog[0] - s * cog[1]
    x[X_POS + 1] = y_start + s * cog[0] + c * cog[1]
    x[X_POS + 2] = cog[2]
    x[X_ANG + 2] = yaw
    return x


def static_state(setup, x_start: float, y_start: float, yaw: float, *, guess=None) -> np.ndarray:
    """The state at rest on the road: heave, roll, pitch and the two travels in equilibrium.

    With hydro-pneumatic struts, the levelled state: both struts at their design length, gases
    at the wall temperature, and the oil volumes that hold the static loads there are the
    unknowns in place of the travels (scaled by the piston area, so all unknowns are lengths).
    ``guess``: a state whose chassis pose starts the solve (default: level at the design height;
    :mod:`.statics` passes the pose laid on a sloped road).  The horizontal tyre forces stay zero
    (no carcass deflection): on a slope this is the pose where the tyres touch down, not an
    equilibrium (:func:`.statics.held_static_state` is)."""
    p = setup.p
    x = level_pose(setup, x_start, y_start, yaw)
    if guess is not None:
        x[X_POS : X_POS + 3] = guess[X_POS : X_POS + 3]
        x[X_ANG : X_ANG + 3] = guess[X_ANG : X_ANG + 3]
    out = np.zeros(N_OUT)
    aux = np.zeros(8)
    idx = [X_POS + 2, X_ANG, X_ANG + 1, X_S, X_S + 1]
    acc = [X_VEL + 2, X_OMG, X_OMG + 1, X_SD, X_SD + 1]
    strut = setup.info.get("strut")
    if strut is None:

        def residual(q):
            xx = x.copy()
            xx[idx] = q
            d, _st = evaluate(0.0, xx, p, out, False, aux)  # noqa: F821  (p: the closure's cell, emptied below)
            return d[acc]
    else:
        for side in range(2):
            x[X_STRUT + 3 * side : X_STRUT + 3 * side + 3] = strut.initial_state()
        oil = [X_STRUT + 2, X_STRUT + 5]
        area = strut.piston_area
        lengths = [COLUMN["susp_fl.damper_length"], COLUMN["susp_fr.damper_length"]]
        l0 = p[[P_STRUT_L0, P_STRUT_L0 + 1]]
        idx_s = idx + oil

        def residual(q):
            xx = x.copy()
            xx[idx_s] = np.concatenate([q[:5], q[5:] * area])
            d, _st = evaluate(0.0, xx, p, out, True, aux)  # noqa: F821  (p: the closure's cell, emptied below)
            return np.concatenate([d[acc], out[lengths] - l0])

    q0 = x[idx] if strut is None else np.concatenate([x[idx], np.zeros(2)])
    sol = optimize.root(residual, q0, method="hybr", options={"xtol": 1e-12})
    if guess is not None and np.max(np.abs(residual(sol.x))) <= 1e-6:
        sol.success = True  # a guess at the root: hybr may report no progress from there
    if (not sol.success or np.max(np.abs(residual(sol.x))) > 1e-6) and strut is None:
        # a spring that cannot hold the load puts the equilibrium on a stop, past the stop's kink:
        # start from there (the check below then names it)
        stops = setup.info["stops"]
        for s_start in (stops.bump_travel + 0.01, stops.rebound_travel - 0.01):
            q1 = q0.copy()
            q1[3:5] = s_start
            q1[0] -= s_start * 0.5
            trial = optimize.root(residual, q1, method="hybr", options={"xtol": 1e-12})
            if trial.success and np.max(np.abs(residual(trial.x))) <= 1e-6:
                sol = trial
                break
    if not sol.success or np.max(np.abs(residual(sol.x))) > 1e-6:
        raise SimulationError(
            f"real-time model: no static equilibrium found ({sol.message}); residual accelerations {residual(sol.x)}"
        )
    if strut is None:
        x[idx] = sol.x
    else:
        x[idx + oil] = np.concatenate([sol.x[:5], sol.x[5:] * area])
    # SciPy's root finder leaves the residual in a reference cycle, freed only by the next garbage
    # collection: empty the closure's cell so that it does not hold on to the (large) parameter
    # array, which can then go back to the pool as soon as its run is dropped
    del p
    _check_within_travel(setup, x)
    return x


def _check_within_travel(setup, x) -> None:
    """A wheel resting beyond a bump or rebound stop: a typed error with the numbers."""
    out = np.zeros(N_OUT)
    evaluate(0.0, x, setup.p, out, True, np.zeros(8))
    stops = setup.info["stops"]
    for side, tag in enumerate(("fl", "fr")):
        stops.check_at_rest("real-time model", tag, float(x[X_S + side]), out[COLUMN[f"tire_{tag}.fz"]])

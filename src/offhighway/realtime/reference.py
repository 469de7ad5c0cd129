"""A variable-step reference solution of the real-time model (SciPy), for accuracy checks.

The same right-hand side, driver and inputs as :func:`~offhighway.realtime.simulate_rt`; between
two driver samples the model is integrated by ``scipy.integrate.solve_ivp`` (DOP853 by default)
with tight tolerances, the driver's commands held, and the outputs evaluated at the same output
times.  Slow (Python-level stepping) but independent of the fixed-step integrators.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import SimulationError
from ..maneuvers.schedule import WHEELS
from ..maneuvers.setup import DRIVER_PERIOD
from ..result import Result
from .layout import P_U_POST
from .model import evaluate
from .outputs import N_OUT
from ..vehicle.provenance import run_provenance
from .run import RealtimeRun, result_from
from .stepper import inputs_at


def reference_rt(
    vehicle,
    maneuver,
    *,
    duration: float | None = None,
    output_period: float = 2e-3,
    rtol: float = 1e-9,
    atol: float = 1e-10,
    solver: str = "DOP853",
    setup=None,
) -> Result:
    """Variable-step reference run of ``maneuver`` on the RT model; returns the standard channels."""
    T = maneuver.duration if duration is None else float(duration)
    # the run object prepares the model, the driver and the initial state and samples the driver
    # exactly as a fixed-step run at the driver's period would
    run = RealtimeRun(vehicle, maneuver, method="euler", step=DRIVER_PERIOD, duration=T, setup=setup)
    p = run.p
    x = run.get_state()
    n_ctrl = int(np.floor(T / DRIVER_PERIOD + 1e-9))
    n_out = int(round(T / output_period))
    t_out = np.arange(n_out + 1) * output_period
    outs = np.zeros((t_out.size, N_OUT))
    aux = np.zeros(8)
    posts = maneuver.posts

    def set_posts(t):
        if posts is not None:
            for w, name in enumerate(WHEELS):
                p[P_U_POST + w] = float(posts.displacement(t, name))

    no_posts = np.zeros((1, 4))

    def set_rack(t):
        # the rack and its rate by the fixed-step loop's own first-order hold over one driver period
        inputs_at(t, p, DRIVER_PERIOD, no_posts, 1.0)

    def f(t, y):
        set_posts(t)
        set_rack(t)
        return run.rhs(t, y)

    for j in range(n_ctrl + 1):
        t0 = j * DRIVER_PERIOD
        t1 = min((j + 1) * DRIVER_PERIOD, T)
        run.k = j
        run.set_state(x)
        run.sample_driver()
        # outputs inside [t0, t1)
        sel = (t_out >= t0 - 1e-12) & (t_out < t1 - 1e-12) if t1 < T else (t_out >= t0 - 1e-12)
        ts = t_out[sel]
        if t1 > t0:
            sol = solve_ivp(f, (t0, t1), x, method=solver, rtol=rtol, atol=atol, dense_output=True)
            if not sol.success:
                raise SimulationError(f"reference solver failed at t = {t0:.4f} s: {sol.message}")
        for t in ts:
            y = sol.sol(t) if t1 > t0 else x
            set_posts(t)
            set_rack(t)
            row = np.zeros(N_OUT)
            evaluate(t, y, p, row, True, aux)
            outs[np.searchsorted(t_out, t - 1e-12)] = row
        if t1 > t0:
            x = sol.y[:, -1].copy()
            set_rack(t1)
        if t1 >= T:
            break
    return result_from(
        outs,
        t_out,
        run.schedule,
        {
            "model": "rt",
            "maneuver": maneuver.name,
            "method": f"reference {solver}",
            "rtol": rtol,
            "atol": atol,
            **run_provenance(run.vehicle, maneuver),
        },
        p=p,
    )

"""The formulations in a fixed-step loop: a mass on the strut over a moving base.

The mass ``m = static_force / g`` stands on the strut (vertical, motion ratio 1); the base moves
by band-limited noise ``r(t)`` [m] (up +); the mass's displacement ``z`` [m] (up +) from the
design position gives the compression ``x = r - z`` (bump +) and its rate.  Semi-implicit Euler
at the step ``h`` (the real-time model's 10 ms by default): ``z' += h (F / m - g)``,
``z += h z'``, the strut states explicit, as the real-time model advances them.

* ``physics`` / ``state-mlp``: :func:`~offhighway.suspension.hydropneumatic.strut_eval` of the
  strut's packed vector (a surrogate strut's dispatches to its network);
* ``narx``: the force from the network of the current and lagged (x, v) samples (the lag step
  must be ``h``) and the oil volume, plus the closed-form friction and end stop.

:func:`loop_run` returns the mass's displacement history; :func:`compare_in_loop` the RMS
difference to the physics loop and whether each stayed bounded.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..suspension.hydropneumatic import (
    N_OUT,
    N_STATES,
    N_PARAMS,
    HydroStrut,
    end_stop_force,
    friction_force,
    strut_eval,
)
from .data import _band_noise

if TYPE_CHECKING:
    from ..suspension.surrogate_weights import SurrogateWeights


def base_motion(
    seconds: float, h: float, seed: int = 7, rms: float = 0.008
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Base displacement [m] and its rate at the step ``h`` [s] (band 0.3-12 Hz)."""
    rng = np.random.default_rng(seed)
    return _band_noise(rng, int(seconds / h), h, 0.3, 12.0, rms)


def loop_run(
    strut: HydroStrut,
    r: NDArray[np.float64],
    rd: NDArray[np.float64],
    h: float,
    g: float = 9.81,
    narx: SurrogateWeights | None = None,
) -> NDArray[np.float64]:
    """The mass's displacement [m] per step (NaN once it left +-1 m) on the packed strut of
    ``strut`` or, with ``narx`` (weights of that formulation), on the NARX force law."""
    m = strut.static_force / g
    sp = strut.packed()[:N_PARAMS] if narx is not None else strut.packed()
    st = strut.initial_state()
    ds, out = np.zeros(N_STATES), np.zeros(N_OUT)
    lags = int(narx.header["lags"]) if narx is not None else 0
    hist = np.zeros((lags + 1, 2))
    z = zd = 0.0
    Z = np.full(r.size, np.nan)
    for k in range(r.size):
        x, v = r[k] - z, rd[k] - zd
        if narx is None:
            F = strut_eval(sp, x, v, st, 0.0, ds, out)
            st = st + h * ds
        else:
            hist = np.roll(hist, 1, axis=0)
            hist[0] = x, v
            if k < lags:
                hist[k + 1 :] = hist[0]
            u = np.concatenate([hist.ravel(), [st[2]]])
            F = float(narx.predict(u)[0, 0]) + friction_force(sp, v) + end_stop_force(sp, x)
        zd += h * (F / m - g)
        z += h * zd
        if not (math.isfinite(z) and abs(z) < 1.0):
            break
        Z[k] = z
    return Z


def compare_in_loop(
    physics: HydroStrut,
    surrogate: HydroStrut,
    narx: SurrogateWeights | None = None,
    seconds: float = 30.0,
    h: float = 0.01,
) -> dict[str, dict[str, Any]]:
    """{formulation: {"bounded", "rms_diff_m", "rms_diff_pct"}} against the physics loop
    (``rms_diff_pct``: of the physics displacement's range)."""
    r, rd = base_motion(seconds, h)
    ref = loop_run(physics, r, rd, h)
    out: dict[str, dict[str, Any]] = {
        "physics": {"bounded": bool(np.all(np.isfinite(ref))), "range_m": float(np.ptp(ref))}
    }
    runs = {"state-mlp": loop_run(surrogate, r, rd, h)}
    if narx is not None:
        runs["narx"] = loop_run(physics, r, rd, h, narx=narx)
    for name, z in runs.items():
        ok = bool(np.all(np.isfinite(z)))
        diff = float(np.sqrt(np.mean((z - ref) ** 2))) if ok else math.inf
        out[name] = {"bounded": ok, "rms_diff_m": diff, "rms_diff_pct": 100 * diff / float(np.ptp(ref))}
    return out

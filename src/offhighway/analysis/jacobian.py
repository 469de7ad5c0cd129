"""Jacobians of ``f(x)`` by finite differences: central differences and Richardson extrapolation.

The real-time model's right-hand side is a numba kernel, so neither complex
step nor automatic differentiation can go through it.  Two finite-difference
estimates are offered, and their agreement is the accuracy test:

* :func:`central` -- ``(f(x + h e_j) - f(x - h e_j)) / 2h``, truncation error
  ``O(h^2)``, with a *scaled* step ``h_j = rel * max(|x_j|, scale_j)``;
  ``rel = eps^(1/3) ~ 6e-6`` balances truncation against round-off;
* :func:`richardson` -- two central differences at ``h`` and ``h/2`` combined as
  ``(4 D(h/2) - D(h)) / 3``, error ``O(h^4)``, with a larger ``rel = eps^(1/5)``.

:func:`rt_jacobian` applies either to :func:`offhighway.realtime.model.rhs` at
``(t, x, p)`` with per-state scales :data:`STATE_SCALES` (typical magnitudes:
slips 1e-2, angles 0.1 rad, velocities 1 m/s ...), so that a state near zero
is still perturbed by a meaningful amount.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

EPS = np.finfo(float).eps
#: default relative steps: central O(h^2) -> eps^(1/3); Richardson O(h^4) -> eps^(1/5)
REL_CENTRAL = EPS ** (1.0 / 3.0)
REL_RICHARDSON = EPS ** (1.0 / 5.0)


def _steps(x, rel, scale):
    x = np.asarray(x, dtype=float)
    sc = np.ones_like(x) if scale is None else np.broadcast_to(np.asarray(scale, dtype=float), x.shape)
    h = rel * np.maximum(np.abs(x), sc)
    # make x + h exactly representable so that the divisor is the true step
    return (x + h) - x


def central(f: Callable[[np.ndarray], np.ndarray], x, *, rel: float = REL_CENTRAL, scale=None) -> np.ndarray:
    """Jacobian ``df/dx`` [m x n] by central differences with steps ``rel * max(|x_j|, scale_j)``."""
    x = np.asarray(x, dtype=float)
    h = _steps(x, rel, scale)
    cols = []
    for j in range(x.size):
        xp = x.copy()
        xm = x.copy()
        xp[j] += h[j]
        xm[j] -= h[j]
        cols.append((np.asarray(f(xp), dtype=float) - np.asarray(f(xm), dtype=float)) / (2.0 * h[j]))
    return np.column_stack(cols)


def richardson(f: Callable[[np.ndarray], np.ndarray], x, *, rel: float = REL_RICHARDSON, scale=None) -> np.ndarray:
    """Jacobian by Richardson extrapolation of central differences at ``h`` and ``h/2`` (error O(h^4))."""
    x = np.asarray(x, dtype=float)
    h = _steps(x, rel, scale)
    cols = []
    for j in range(x.size):
        d = []
        for hh in (h[j], 0.5 * h[j]):
            xp = x.copy()
            xm = x.copy()
            xp[j] += hh
            xm[j] -= hh
            d.append((np.asarray(f(xp), dtype=float) - np.asarray(f(xm), dtype=float)) / (2.0 * hh))
        cols.append((4.0 * d[1] - d[0]) / 3.0)
    return np.column_stack(cols)


METHODS = {"central": central, "richardson": richardson}


def jacobian(f, x, method: str = "central", **kw) -> np.ndarray:
    """``df/dx`` at ``x`` by ``method`` = ``"central"`` or ``"richardson"``."""
    if method not in METHODS:
        from ..errors import InvalidValueError

        raise InvalidValueError("<argument>", "jacobian method", method, f"one of {list(METHODS)}")
    return METHODS[method](f, x, **kw)


def _state_scales() -> np.ndarray:
    from ..realtime.layout import N_STATES_STRUT, X_ALP, X_ANG, X_KAP, X_OMG, X_POS, X_S, X_SD, X_STRUT, X_VEL, X_W

    s = np.ones(N_STATES_STRUT)
    s[X_POS : X_POS + 3] = 1.0  # m
    s[X_ANG : X_ANG + 3] = 0.1  # rad
    s[X_VEL : X_VEL + 3] = 1.0  # m/s
    s[X_OMG : X_OMG + 3] = 0.1  # rad/s
    s[X_S : X_S + 2] = 0.01  # m
    s[X_SD : X_SD + 2] = 0.1  # m/s
    s[X_W : X_W + 4] = 1.0  # rad/s
    s[X_KAP : X_KAP + 4] = 0.01  # -
    s[X_ALP : X_ALP + 4] = 0.01  # rad
    for side in range(2):  # struts: gas temperatures [K], oil added [m^3]
        s[X_STRUT + 3 * side : X_STRUT + 3 * side + 3] = (1.0, 1.0, 1e-5)
    return s


#: typical magnitude of each real-time state (the floor of the finite-difference step's scale; the
#: first 28 without struts)
STATE_SCALES = _state_scales()


def rt_jacobian(t: float, x, p, method: str = "central", rel: float | None = None) -> np.ndarray:
    """Jacobian of the real-time model's ``rhs(t, x, p)`` with respect to its states (28, or 34 with
    struts; inputs in ``p`` held)."""
    from ..realtime.model import rhs

    pp = np.array(p, dtype=float)  # rhs must not see a parameter array shared with a running loop
    kw = {"scale": STATE_SCALES[: np.asarray(x).size]}
    if rel is not None:
        kw["rel"] = rel
    return jacobian(lambda xx: rhs(float(t), xx, pp), np.asarray(x, dtype=float), method, **kw)

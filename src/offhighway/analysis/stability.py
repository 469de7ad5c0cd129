"""The largest stable fixed step: method stability regions, ray boundaries, the one-step map.

Definitions
-----------
For the test equation ``x' = lambda x`` an explicit Runge-Kutta method's step is
``x_{n+1} = R(h lambda) x_n`` with the *amplification polynomial* ``R``
(:data:`offhighway.realtime.integrators.AMPLIFICATION`); its stability region
is ``{z : |R(z)| <= 1}``.  For a linearised model ``x' = J x`` with eigenvalues
``lambda_i`` the step ``h`` is stable when every constrained ``h lambda_i``
lies in the region.

Along the ray ``z = r d`` (``d = lambda/|lambda|``, ``r = h |lambda| >= 0``)
``g(r) = |R(r d)|^2 - 1`` is a *real polynomial* in ``r`` of degree ``2p``
(``|R|^2 = R conj(R)``), ``g(0) = 0``.  Its positive real roots are every
crossing of the region's boundary along the ray; the first root where ``g``
changes from ``<= 0`` to ``> 0`` is the **first exit** (the ray may re-enter
further out -- RK4's region has such lobes near the imaginary axis -- and those
re-entries are ignored: every step between 0 and h must be stable).  Then
``h_i = r_exit / |lambda_i|`` and ``h_max = min_i h_i``.

Classification of the eigenvalues (tolerances relative to ``max |lambda|``):

* **neutral**: ``|lambda| ~ 0`` (positions, heading, a free-rolling speed):
  reported, not constraining;
* **unstable**: ``Re lambda > 0`` beyond the tolerance (a physically unstable
  or capsizing linearisation): reported, not constraining -- no step size can
  make the method damp a mode the physics amplifies;
* **undamped**: ``|Re lambda| <= tol |lambda|``, ``Im lambda != 0``: an
  oscillation the method must not amplify; its ray is the imaginary axis
  (explicit Euler: no stable step, ``h = 0``; RK4: ``h = 2 sqrt(2)/|lambda|``);
* **damped**: ``Re lambda < 0``: constrained along its own ray.

The ``semi-implicit`` method has no single polynomial: it treats the
mechanical positions, the velocities and the tyre lag states differently, so
its amplification is a *matrix* ``M(h)`` built from the Jacobian's blocks
(:func:`amplification_matrix`), and :func:`map_stable_step` finds the largest
``h`` with spectral radius ``<= 1`` over the constrained modes -- tracking each
eigenvalue of ``M(h)`` from ``1 + h lambda_i`` by continuation in ``h``.  The
same routine applied to the explicit methods' ``R(hJ)`` cross-checks the ray
result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from ..errors import InvalidValueError

from ..realtime.integrators import AMPLIFICATION, INTEGRATORS, relaxation_rate_factor

#: every method of the real-time stepper (the integrator table's order); those not in
#: AMPLIFICATION (the methods whose stability region is a polynomial of z = h lambda) need the
#: Jacobian (map analysis)
ALL_METHODS = tuple(INTEGRATORS)

#: |lambda| below ZERO_TOL * max|lambda| is neutral; |Re| below MARGINAL_TOL * |lambda| is undamped
ZERO_TOL = 1e-7
MARGINAL_TOL = 1e-9

KIND_DAMPED, KIND_UNDAMPED, KIND_NEUTRAL, KIND_UNSTABLE = "damped", "undamped", "neutral", "unstable"


def _check_method(method: str, need_polynomial: bool = True) -> None:
    if method in AMPLIFICATION:
        return
    if method in ALL_METHODS and need_polynomial:
        raise InvalidValueError(
            "<argument>",
            "method",
            method,
            "the semi-implicit method's stability region is not a function of the "
            "eigenvalues alone (it treats positions, velocities and tyre lags differently); "
            "use offhighway.analysis.map_stable_step(jacobian, 'semi-implicit', lag_rates=...) "
            f"or one of {sorted(AMPLIFICATION)}",
        )
    raise InvalidValueError("<argument>", "method", method, f"one of {list(ALL_METHODS)}")


def amplification(method: str, z):
    """``R(z)`` of an explicit method (array-valued for array ``z``)."""
    _check_method(method)
    z = np.asarray(z, dtype=complex)
    out = np.zeros_like(z)
    for c in reversed(AMPLIFICATION[method]):
        out = out * z + c
    return out


def ray_exit(direction: complex, method: str) -> float:
    """``r = |z|`` of the first exit from the stability region along the ray ``z = r direction`` (|direction| = 1).

    0.0 if the ray leaves at once (e.g. explicit Euler on the imaginary axis),
    ``inf`` if it never leaves (cannot happen for a polynomial region)."""
    _check_method(method)
    d = complex(direction)
    a = np.array([c * d**k for k, c in enumerate(AMPLIFICATION[method])])  # ascending in r
    b = np.real(np.convolve(a, np.conj(a)))  # |R(r d)|^2, ascending
    b[0] -= 1.0
    g = b[1:]  # g(r) / r, ascending
    scale = np.max(np.abs(g))
    g = np.where(np.abs(g) < 1e-14 * scale, 0.0, g)
    nz = np.flatnonzero(g)
    if nz.size == 0:
        return math.inf
    if g[nz[0]] > 0:  # g > 0 right after r = 0: outside immediately
        return 0.0
    roots = np.roots(g[::-1])
    cand = sorted(float(r.real) for r in roots if abs(r.imag) <= 1e-9 * max(1.0, abs(r)) and r.real > 1e-12)
    gfun = np.polynomial.Polynomial(g)
    for k, r in enumerate(cand):
        # exits if g > 0 just beyond r (a tangency -- g touching 0 -- is not an exit)
        nxt = cand[k + 1] if k + 1 < len(cand) else 2.0 * r + 1.0
        probe = r + min(1e-6 * max(r, 1.0), 0.5 * (nxt - r))
        if gfun(probe) > 0:
            return _polish(gfun, r)
    return math.inf


def _polish(gfun, r):
    """Newton-polish a root of g/r (np.roots is accurate to ~1e-12 relative; this makes it exact)."""
    dg = gfun.deriv()
    for _ in range(3):
        d = dg(r)
        if d == 0:
            break
        step = gfun(r) / d
        if abs(step) > 1e-6 * r:
            break
        r -= step
    return float(r)


def classify(eigenvalues, zero_tol: float = ZERO_TOL, marginal_tol: float = MARGINAL_TOL) -> np.ndarray:
    """Kind of each eigenvalue: 'damped', 'undamped', 'neutral' or 'unstable' (see the module docstring)."""
    lam = np.atleast_1d(np.asarray(eigenvalues, dtype=complex))
    big = float(np.max(np.abs(lam))) if lam.size else 0.0
    kinds = np.empty(lam.size, dtype=object)
    for i, l in enumerate(lam):
        if abs(l) <= zero_tol * max(big, 1.0):
            kinds[i] = KIND_NEUTRAL
        elif abs(l.real) <= marginal_tol * abs(l):
            kinds[i] = KIND_UNDAMPED
        elif l.real > 0:
            kinds[i] = KIND_UNSTABLE
        else:
            kinds[i] = KIND_DAMPED
    return kinds


@dataclass
class StepLimit:
    """The largest stable step of ``method`` for a set of eigenvalues, and what sets it.

    ``h``: the largest stable step [s] (``inf`` when no mode constrains it, 0.0 when the
    method cannot integrate a constrained mode at any step); ``index``: the eigenvalue
    that sets it (``None`` if none); ``per_mode``: each eigenvalue's own limit (``nan``
    for neutral and unstable ones); ``kinds``: the classification; ``neutral`` and
    ``unstable``: indices reported separately."""

    method: str
    h: float
    index: int | None
    eigenvalues: np.ndarray
    per_mode: np.ndarray
    kinds: np.ndarray
    neutral: list[int] = field(default_factory=list)
    unstable: list[int] = field(default_factory=list)
    note: str = ""

    @property
    def eigenvalue(self) -> complex | None:
        """The limiting eigenvalue."""
        return None if self.index is None else complex(self.eigenvalues[self.index])

    @property
    def stable_at_any_step(self) -> bool:
        return self.index is None

    def to_dict(self) -> dict:
        lam = self.eigenvalue
        return {
            "method": self.method,
            "h_max_s": None if not math.isfinite(self.h) else self.h,
            "limiting_index": self.index,
            "limiting_eigenvalue_per_s": None if lam is None else [lam.real, lam.imag],
            "neutral": [int(i) for i in self.neutral],
            "unstable": [int(i) for i in self.unstable],
            "note": self.note,
        }


def max_stable_step(
    eigenvalues: Sequence[complex], method: str, *, zero_tol: float = ZERO_TOL, marginal_tol: float = MARGINAL_TOL
) -> StepLimit:
    """The largest ``h`` with ``h lambda`` inside ``method``'s stability region for every constrained eigenvalue.

    A pure function of the eigenvalues (``method`` one of ``"euler"``, ``"heun"``, ``"rk3"``,
    ``"rk4"``).  Each eigenvalue's boundary is found along its own ray
    (:func:`ray_exit`, the first exit); neutral (|lambda| ~ 0) and unstable
    (Re > 0) eigenvalues are listed in ``neutral``/``unstable`` and do not
    constrain ``h``; undamped ones (Re ~ 0) do, along the imaginary axis.
    Returns a :class:`StepLimit` (``.h``, ``.index``, ``.eigenvalue`` ...)."""
    _check_method(method)
    lam = np.atleast_1d(np.asarray(eigenvalues, dtype=complex))
    if lam.ndim != 1 or not np.all(np.isfinite(lam)):
        raise InvalidValueError("<argument>", "eigenvalues", eigenvalues, "a 1-D sequence of finite numbers")
    kinds = classify(lam, zero_tol, marginal_tol)
    per = np.full(lam.size, np.nan)
    cache: dict[complex, float] = {}
    for i, (l, k) in enumerate(zip(lam, kinds)):
        if k == KIND_DAMPED:
            d = l / abs(l)
        elif k == KIND_UNDAMPED:
            d = complex(0.0, math.copysign(1.0, l.imag))
        else:
            continue
        key = complex(round(d.real, 15), round(abs(d.imag), 15))  # the region is symmetric about the real axis
        if key not in cache:
            cache[key] = ray_exit(key, method)
        per[i] = cache[key] / abs(l)
    constrained = np.flatnonzero(np.isfinite(per) | (kinds == KIND_DAMPED) | (kinds == KIND_UNDAMPED))
    constrained = [i for i in constrained if kinds[i] in (KIND_DAMPED, KIND_UNDAMPED)]
    note = ""
    if constrained:
        vals = np.array([per[i] for i in constrained])
        j = int(np.argmin(vals))
        # of equal limits (conjugate pairs) report the one with Im >= 0
        ties = [constrained[k] for k in np.flatnonzero(vals <= vals[j] * (1 + 1e-12))]
        idx = max(ties, key=lambda i: lam[i].imag)
        h = float(per[idx])
        if h == 0.0:
            note = (
                f"{method} has no stable step: eigenvalue {lam[idx]:.6g} ({kinds[idx]}) leaves its "
                f"stability region for every h > 0"
            )
    else:
        idx, h = None, math.inf
        note = "no damped or undamped mode: no stability limit from the linearisation"
    return StepLimit(
        method,
        h,
        idx,
        lam,
        per,
        kinds,
        [int(i) for i in np.flatnonzero(kinds == KIND_NEUTRAL)],
        [int(i) for i in np.flatnonzero(kinds == KIND_UNSTABLE)],
        note,
    )


def region_grid(method: str, re=(-3.5, 1.0), im=(-3.5, 3.5), n: int = 400):
    """(X, Y, |R(X + iY)|) over a grid, for contour plots of the stability region."""
    X, Y = np.meshgrid(np.linspace(*re, n), np.linspace(*im, n))
    return X, Y, np.abs(amplification(method, X + 1j * Y))


# ---------------------------------------------------------------- the one-step map


def _partition(n: int = 28):
    from ..realtime.layout import X_ALP, X_ANG, X_KAP, X_OMG, X_POS, X_S, X_SD, X_STRUT, X_VEL, X_W

    pos = [X_POS, X_POS + 1, X_POS + 2, X_ANG, X_ANG + 1, X_ANG + 2, X_S, X_S + 1]
    vel = [X_VEL + k for k in range(3)] + [X_OMG + k for k in range(3)] + [X_SD, X_SD + 1] + [X_W + k for k in range(4)]
    vel += list(range(X_STRUT, n))  # the struts' states: explicit, as velocities are
    lag = [X_KAP + k for k in range(4)] + [X_ALP + k for k in range(4)]
    return np.array(pos), np.array(vel), np.array(lag)


def amplification_matrix(J: np.ndarray, h: float, method: str, lag_rates=None) -> np.ndarray:
    """The one-step map ``x_{n+1} = M(h) x_n`` of ``method`` applied to ``x' = J x`` (perturbations).

    Explicit methods: ``M = R(hJ)``; with ``lag_rates``, ``M = R(h G J)``, ``G`` scaling the tyre
    lags' rows by the stepper's :func:`~offhighway.realtime.integrators.relaxation_rate_factor`
    ``g(h a)`` (1 where ``h a`` is small).  ``semi-implicit`` (the real-time stepper's): velocities
    (chassis, travel rates, wheel spins) explicit, ``v+ = v + h J_v x``; tyre lags with the
    linearly implicit factor, ``l+ = l + h W J_l x``, ``W = diag(1/(1 + h a))`` with ``a`` the lag
    decay rates ``|Vx|/sigma`` (``lag_rates``, 8 values, :func:`offhighway.realtime.model.evaluate`'s
    ``aux``); positions from the new velocities, ``q+ = q + h J_q (x + dv)`` with ``dv = h J_v x``."""
    J = np.asarray(J, dtype=float)
    n = J.shape[0]
    if method in AMPLIFICATION:
        hJ = h * J
        if lag_rates is not None:
            # the stepper scales the tyre lags' derivatives by g(h a) (relaxation_rate_factor)
            _pos, _vel, lag = _partition(n)
            g = np.array([relaxation_rate_factor(h * a) for a in np.asarray(lag_rates, dtype=float)])
            hJ[lag] *= g[:, None]
        M = np.zeros((n, n))
        for c in reversed(AMPLIFICATION[method]):
            M = M @ hJ + c * np.eye(n)
        return M
    if method != "semi-implicit":
        _check_method(method)
    pos, vel, lag = _partition(n)
    a = np.zeros(8) if lag_rates is None else np.asarray(lag_rates, dtype=float)
    M = np.eye(n)
    M[vel] += h * J[vel]
    M[lag] += (h / (1.0 + h * a))[:, None] * J[lag]
    dv = np.zeros((n, n))
    dv[vel] = h * J[vel]
    M[pos] += h * (J[pos] + J[pos] @ dv)
    return M


@dataclass
class MapLimit:
    """Result of :func:`map_stable_step`: the largest stable ``h`` of the linearised one-step map."""

    method: str
    h: float
    index: int | None  # eigenvalue of J whose branch leaves the unit disk first
    eigenvalues: np.ndarray  # of J
    kinds: np.ndarray
    spectral_radius: float  # over the constrained branches, just above h (>1)
    note: str = ""

    @property
    def eigenvalue(self):
        return None if self.index is None else complex(self.eigenvalues[self.index])

    def to_dict(self) -> dict:
        lam = self.eigenvalue
        return {
            "method": self.method,
            "h_max_s": None if not math.isfinite(self.h) else self.h,
            "limiting_index": self.index,
            "limiting_eigenvalue_per_s": None if lam is None else [lam.real, lam.imag],
            "note": self.note,
        }


def _match(prev, cur):
    from scipy.optimize import linear_sum_assignment

    cost = np.abs(prev[:, None] - cur[None, :])
    r, c = linear_sum_assignment(cost)
    out = np.empty_like(cur)
    out[r] = cur[c]
    return out


def map_stable_step(
    J: np.ndarray,
    method: str,
    lag_rates=None,
    *,
    h_max: float | None = None,
    n_grid: int = 600,
    tol: float = 1e-7,
    zero_tol: float = ZERO_TOL,
    marginal_tol: float = MARGINAL_TOL,
) -> MapLimit:
    """Largest ``h`` for which the linearised one-step map keeps every constrained mode bounded.

    Each eigenvalue ``mu_i(h)`` of :func:`amplification_matrix` is tracked from
    ``1 + h lambda_i`` by continuation on a geometric grid of ``h`` (matched in the
    variable ``nu = (mu - 1)/h``, which tends to ``lambda_i``); the first ``h`` at which a
    branch of a damped or undamped ``lambda_i`` reaches ``|mu| > 1 + tol`` is refined by
    bisection.  Neutral and unstable eigenvalues of ``J`` are tracked but do not constrain."""
    J = np.asarray(J, dtype=float)
    lam = np.linalg.eigvals(J)
    kinds = classify(lam, zero_tol, marginal_tol)
    con = np.array([k in (KIND_DAMPED, KIND_UNDAMPED) for k in kinds])
    if not con.any():
        return MapLimit(method, math.inf, None, lam, kinds, math.nan, "no constrained mode")
    big = float(np.max(np.abs(lam[con])))
    small = float(np.min(np.abs(lam[con])))
    h_lo = 1e-4 / big
    h_hi = h_max if h_max is not None else 50.0 / small
    grid = np.geomspace(h_lo, h_hi, n_grid)

    def branches(h, prev_nu):
        mu = np.linalg.eigvals(amplification_matrix(J, h, method, lag_rates))
        nu = _match(prev_nu, (mu - 1.0) / h)
        return nu, 1.0 + h * nu

    prev = lam.copy()
    h_prev = 0.0
    for h in grid:
        nu, mu = branches(h, prev)
        out = con & (np.abs(mu) > 1.0 + tol)
        if out.any():
            lo, hi, nu_lo = h_prev, h, prev
            for _ in range(50):
                mid = 0.5 * (lo + hi) if lo > 0 else 0.5 * hi
                nu_m, mu_m = branches(mid, nu_lo)
                if (con & (np.abs(mu_m) > 1.0 + tol)).any():
                    hi = mid
                else:
                    lo, nu_lo = mid, nu_m
                if hi - lo <= 1e-10 * hi:
                    break
            nu_h, mu_h = branches(hi, nu_lo)
            bad = np.flatnonzero(con & (np.abs(mu_h) > 1.0 + tol))
            i = int(bad[np.argmax(np.abs(mu_h[bad]))])
            # report the member of a conjugate pair with Im >= 0
            if lam[i].imag < 0:
                j = int(np.argmin(np.abs(lam - np.conj(lam[i]))))
                if con[j]:
                    i = j
            return MapLimit(method, float(lo), i, lam, kinds, float(np.max(np.abs(mu_h[con]))))
        prev, h_prev = nu, h
    return MapLimit(method, math.inf, None, lam, kinds, math.nan, f"stable up to h = {h_hi:g} s (searched)")

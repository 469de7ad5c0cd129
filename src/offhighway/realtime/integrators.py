"""The real-time model's fixed-step integration methods, as data.

Every explicit Runge-Kutta method is one Butcher tableau in :data:`INTEGRATORS` (exact
fractions).  From the tableau are derived, with no second copy anywhere:

* the compiled stepper's stages (:meth:`Integrator.arrays`, read by
  :func:`offhighway.realtime.stepper.step_once`): stage ``i`` is evaluated at ``t + c_i h`` on
  ``x + (h / d_i) sum_j n_ij k_j`` and the step ends at ``x + (h / d_b) sum_j n_bj k_j``, the
  weights written as integer numerators ``n`` over one denominator ``d`` per row -- so that
  ``h / 6 (k1 + 2 k2 + 2 k3 + k4)`` is computed exactly as written by hand;
* the order (:attr:`Integrator.order`, from the order conditions up to order 4);
* the stability polynomial ``R(z) = 1 + sum_k z^k b^T A^(k-1) 1`` (:attr:`Integrator.amplification`)
  of the test equation ``x' = lambda x``, ``z = h lambda``; ``|R(z)| <= 1`` is the method's
  stability region, used by :func:`offhighway.analysis.max_stable_step`.

Stiff tyre relaxation in the explicit methods.  A tyre's carcass-deflection state decays at
``a = |Vx| / sigma`` (:func:`offhighway.tire.kernel.deflection_rhs_rates`); the relaxation length
``sigma`` falls with the load, so an unloading wheel at speed (the inner wheels of an evasive
turn, a wheel about to lift) has ``a h`` well beyond every explicit method's stability limit at
the default step (8 m/s on a 2 cm relaxation length: ``a h = 4`` at 10 ms, RK3's limit is 2.51).
The stepper therefore integrates these eight states with their derivative scaled by
:func:`relaxation_rate_factor` ``g(a h)``: the same equilibrium (the steady-state slip), the
same slow dynamics, and a decay per step no faster than ``z_max = ``:data:`RELAXATION_Z_MAX`
-- a relaxation that is over within one step is resolved as over within about one step.  For
``a h < 1`` the factor is ``1 - (a h)^8 / 8`` (1e-5 at ``a h = 0.32``, the rear tyre at its
static load and 8 m/s; exactly 1 below ``a h = 0.1``): the normal operating range is untouched.  The multibody model needs no
such rule: it integrates the same states exactly (exponentially) inside its implicit step.

``semi-implicit`` is not a tableau: symplectic Euler for the mechanics (velocities first, then
the positions with the new velocities) with the tyre relaxation states advanced by a linearly
implicit Euler step on their own decay rate ``|Vx|/sigma`` (stable for any step, exact at steady
state) -- the stiff part of the model at low speed.  It has no single polynomial: the
stability analyser builds its one-step map from the Jacobian.

Adding an explicit method is adding one entry to :data:`INTEGRATORS` (and a test of its order
and polynomial).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction as F
from math import lcm

import math

import numpy as np

#: kinds of method the stepper knows: an explicit Runge-Kutta tableau, or the semi-implicit scheme
KIND_EXPLICIT, KIND_SEMI_IMPLICIT = 0, 1
#: most stages a tableau may have (the stepper's work buffer holds this many stage derivatives)
MAX_STAGES = 4
#: layout of :meth:`Integrator.packed`: kind, stages, c [4], a numerators [4 x 4, row major],
#: reciprocal a denominators [4], b numerators [4], reciprocal b denominator
TAB_KIND, TAB_STAGES, TAB_C = 0, 1, 2
TAB_A_NUM = TAB_C + MAX_STAGES
TAB_A_INV_DEN = TAB_A_NUM + MAX_STAGES * MAX_STAGES
TAB_B_NUM = TAB_A_INV_DEN + MAX_STAGES
TAB_B_INV_DEN = TAB_B_NUM + MAX_STAGES
TAB_SIZE = TAB_B_INV_DEN + 1


def _row_arrays(row, n):
    """(integer numerators [n], denominator) of a row of fractions."""
    den = lcm(*[f.denominator for f in row]) if row else 1
    num = np.zeros(n)
    for j, f in enumerate(row):
        num[j] = float(f * den)
    return num, float(den)


@dataclass(frozen=True)
class Integrator:
    """One fixed-step method: ``a`` (strictly lower-triangular rows), ``b``, ``c`` as fractions."""

    name: str
    a: tuple[tuple[F, ...], ...] = ()
    b: tuple[F, ...] = ()
    c: tuple[F, ...] = ()
    kind: int = KIND_EXPLICIT
    #: order and evaluations per step of a method that is not a tableau
    fixed_order: int = 0
    fixed_evaluations: int = 0
    description: str = ""

    def __post_init__(self):
        if self.kind != KIND_EXPLICIT:
            return
        s = len(self.b)
        if not (1 <= s <= MAX_STAGES) or len(self.c) != s or len(self.a) != s:
            raise ValueError(f"integrator {self.name!r}: b, c and a need one entry per stage (1..{MAX_STAGES})")
        for i, row in enumerate(self.a):
            if len(row) != i:
                raise ValueError(f"integrator {self.name!r}: row {i} of a must have {i} entries (explicit)")
            if sum(row, F(0)) != self.c[i]:
                raise ValueError(f"integrator {self.name!r}: c[{i}] must equal the sum of row {i} of a")

    @property
    def stages(self) -> int:
        """Right-hand-side evaluations per step."""
        return len(self.b) if self.kind == KIND_EXPLICIT else self.fixed_evaluations

    def _matrix(self):
        s = len(self.b)
        A = [[F(0)] * s for _ in range(s)]
        for i, row in enumerate(self.a):
            for j, v in enumerate(row):
                A[i][j] = F(v)
        return A

    @property
    def order(self) -> int:
        """Order of accuracy: the highest p <= 4 whose order conditions all hold."""
        if self.kind != KIND_EXPLICIT:
            return self.fixed_order
        A, b, c = self._matrix(), [F(v) for v in self.b], [F(v) for v in self.c]
        s = len(b)
        Ac = [sum(A[i][j] * c[j] for j in range(s)) for i in range(s)]
        Ac2 = [sum(A[i][j] * c[j] ** 2 for j in range(s)) for i in range(s)]
        AAc = [sum(A[i][j] * Ac[j] for j in range(s)) for i in range(s)]
        dot = lambda u, v: sum(x * y for x, y in zip(u, v))  # noqa: E731
        conditions = [
            [sum(b) == 1],
            [dot(b, c) == F(1, 2)],
            [dot(b, [x**2 for x in c]) == F(1, 3), dot(b, Ac) == F(1, 6)],
            [
                dot(b, [x**3 for x in c]) == F(1, 4),
                dot(b, [x * y for x, y in zip(c, Ac)]) == F(1, 8),
                dot(b, Ac2) == F(1, 12),
                dot(b, AAc) == F(1, 24),
            ],
        ]
        p = 0
        for conds in conditions:
            if not all(conds):
                break
            p += 1
        return p

    @property
    def amplification(self) -> tuple[float, ...] | None:
        """Coefficients ``(c_0, c_1, ...)`` of ``R(z) = sum c_k z^k`` (None for a method that is not
        a tableau): ``c_0 = 1``, ``c_k = b^T A^(k-1) 1``."""
        if self.kind != KIND_EXPLICIT:
            return None
        A, b = self._matrix(), [F(v) for v in self.b]
        s = len(b)
        v = [F(1)] * s
        coeffs = [F(1)]
        for _ in range(s):
            coeffs.append(sum(bi * vi for bi, vi in zip(b, v)))
            v = [sum(A[i][j] * v[j] for j in range(s)) for i in range(s)]
        while len(coeffs) > 1 and coeffs[-1] == 0:
            coeffs.pop()
        return tuple(float(x) for x in coeffs)

    def packed(self) -> np.ndarray:
        """The compiled stepper's view of the method, one float64 array (layout :data:`TAB_*`):
        kind, stage count, ``c``, the rows of ``a`` as numerators and the reciprocal of their
        common denominator, ``b`` likewise (the step computes ``h * (1/d)``, as a compiled
        ``h / d`` with a constant ``d`` does)."""
        n = MAX_STAGES
        t = np.zeros(TAB_SIZE)
        t[TAB_KIND] = self.kind
        t[TAB_STAGES] = self.stages
        t[TAB_A_INV_DEN : TAB_A_INV_DEN + n] = 1.0
        t[TAB_B_INV_DEN] = 1.0
        if self.kind == KIND_EXPLICIT:
            for i, row in enumerate(self.a):
                t[TAB_C + i] = float(self.c[i])
                num, den = _row_arrays(list(row), n)
                t[TAB_A_NUM + n * i : TAB_A_NUM + n * (i + 1)] = num
                t[TAB_A_INV_DEN + i] = 1.0 / den
            num, den = _row_arrays(list(self.b), n)
            t[TAB_B_NUM : TAB_B_NUM + n], t[TAB_B_INV_DEN] = num, 1.0 / den
        return t


_h = F(1, 2)
#: every method of the real-time stepper, by name
INTEGRATORS: dict[str, Integrator] = {
    m.name: m
    for m in (
        Integrator("euler", a=((),), b=(F(1),), c=(F(0),), description="explicit Euler"),
        Integrator(
            "heun",
            a=((), (F(1),)),
            b=(_h, _h),
            c=(F(0), F(1)),
            description="Heun's method (explicit trapezoidal rule, RK2)",
        ),
        Integrator(
            "rk3",
            a=((), (_h,), (F(-1), F(2))),
            b=(F(1, 6), F(4, 6), F(1, 6)),
            c=(F(0), _h, F(1)),
            description="Kutta's third-order method",
        ),
        Integrator(
            "rk4",
            a=((), (_h,), (F(0), _h), (F(0), F(0), F(1))),
            b=(F(1, 6), F(2, 6), F(2, 6), F(1, 6)),
            c=(F(0), _h, _h, F(1)),
            description="the classical fourth-order Runge-Kutta method",
        ),
        Integrator(
            "semi-implicit",
            kind=KIND_SEMI_IMPLICIT,
            fixed_order=1,
            fixed_evaluations=1,
            description="symplectic Euler, tyre relaxation linearly implicit",
        ),
    )
}

#: the largest decay per step ``h |Vx| / sigma`` the explicit methods integrate a tyre relaxation
#: state with (soft limit, :func:`relaxation_rate_factor`): inside every explicit method's real
#: stability interval (Euler and Heun 2, RK3 2.51, RK4 2.79), and monotone for all of them
#: (amplification per step 0 / 0.5 / 0.33 / 0.38 at the limit)
RELAXATION_Z_MAX = 1.0


def relaxation_rate_factor(z):
    """Factor ``g(z) = 1 / (1 + (z / z_max)^8)^(1/8)`` [-] on a tyre relaxation state's derivative
    in an explicit step, ``z = h |Vx| / sigma`` >= 0 its decay per step: ``z g(z)`` is a smooth
    minimum of ``z`` and :data:`RELAXATION_Z_MAX`, so the integrated decay rate never exceeds
    ``z_max / h``; 1 for ``z <= 0.1 z_max`` (closer than 2e-9), 0.9988 at ``z = 0.56 z_max``.

    Plain Python here (this module is the method table, which the command line reads without
    loading numba); the stepper compiles this same function into its step."""
    r = z / RELAXATION_Z_MAX
    if r <= 0.1:
        return 1.0
    r2 = r * r
    r4 = r2 * r2
    return 1.0 / math.sqrt(math.sqrt(math.sqrt(1.0 + r4 * r4)))  # three roots: cheaper than a pow


#: default integration method and step [s] of the real-time model (docs/realtime.md, "Choosing
#: the default": the cheapest within 0.5 % NRMSE of RK4 at 0.1 ms on every validation channel)
DEFAULT_METHOD = "rk3"
DEFAULT_STEP = 1e-2

#: amplification polynomial coefficients (c_0, c_1, ...) of each explicit method
AMPLIFICATION: dict[str, tuple[float, ...]] = {
    name: m.amplification for name, m in INTEGRATORS.items() if m.amplification is not None
}


def integrator(name: str) -> Integrator:
    """The method ``name``; a typed error naming the known ones otherwise."""
    from ..errors import InvalidValueError

    if name not in INTEGRATORS:
        raise InvalidValueError("<argument>", "method", name, f"one of {list(INTEGRATORS)}")
    return INTEGRATORS[name]

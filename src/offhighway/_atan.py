"""``atan_poly``: the arc tangent as straight-line arithmetic that a compiled caller inlines.

The Magic Formula evaluates 10 to 14 arc tangents per tyre and call, in chains (``sin(C atan(Bx -
E (Bx - atan Bx)))``).  The C library's ``atan`` is an opaque call with its own branches: the
compiled right-hand side waits for each one in turn.  This one is a handful of multiply-adds the
compiler schedules together with the caller's other work.

Method (the classic one; the coefficients are fitted here, see :func:`fit_coefficients`):

* range reduction to ``|t| <= tan(pi/8)`` with one division:
  ``|x| <= tan(pi/8)``: ``t = |x|``; ``|x| <= tan(3 pi/8)``: ``atan|x| = pi/4 + atan((|x|-1)/(|x|+1))``;
  beyond: ``atan|x| = pi/2 - atan(1/|x|)``; the constants ``pi/4``, ``pi/2`` carried as a double
  plus its rounding error;
* ``atan t = t + t z P(z)``, ``z = t^2``, ``P`` of degree 10, the Chebyshev fit on
  ``[0, tan^2(pi/8)]`` of ``(atan t - t) / (t z) = sum_k (-1)^(k+1) z^k / (2k + 3)`` (its Taylor
  series, summed to 1e-17), evaluated by Estrin's scheme (a short dependency chain);
* the sign restored with ``copysign`` (odd; ``atan(-0.0) = -0.0``).

Accuracy: within 2 units in the last place of ``math.atan`` everywhere (identical on 92 % of
random arguments, 2 ulp on under 0.1 %), 4.4e-16 relative at most; ``+-inf`` gives ``+-pi/2``,
NaN gives NaN.  ``tests/test_atan_poly.py`` checks this against ``math.atan`` and re-derives the
coefficients.  Compiled with the package's fast-math options (fused multiply-add contraction), the
last bit may differ between callers.
"""

from __future__ import annotations

import math

from ._numba import njit

#: tan(pi/8) and tan(3 pi/8): the bounds of the three reduction intervals
TAN_PI_8 = math.tan(math.pi / 8.0)
TAN_3PI_8 = 1.0 / TAN_PI_8
#: pi/4 and pi/2 as a double and its rounding error (pi/4 - PI_4 = PI_4_LO to 1e-33)
PI_4 = math.pi / 4.0
PI_4_LO = 3.061616997868383e-17
PI_2 = math.pi / 2.0
PI_2_LO = 6.123233995736766e-17
#: degree of P
DEGREE = 10
#: P's coefficients, lowest power first (:func:`fit_coefficients` ``(DEGREE)``, rounded to double)
COEFFICIENTS = (
    -0.3333333333333335,
    0.19999999999997417,
    -0.14285714285106488,
    0.11111111051965467,
    -0.09090906083182416,
    0.07692218021807053,
    -0.06664997462160971,
    0.05862322458368422,
    -0.05107030076545167,
    0.03984790382401181,
    -0.019923362368717796,
)
_C0, _C1, _C2, _C3, _C4, _C5, _C6, _C7, _C8, _C9, _C10 = COEFFICIENTS


@njit(cache=True, inline="always")
def atan_poly(x: float) -> float:
    """arctan(x) [rad] in (-pi/2, pi/2), within 2 ulp of ``math.atan`` (module docstring)."""
    a = abs(x)
    if a <= TAN_PI_8:
        t = a
        base = 0.0
        lo = 0.0
    elif a <= TAN_3PI_8:
        t = (a - 1.0) / (a + 1.0)
        base = PI_4
        lo = PI_4_LO
    else:
        t = -1.0 / a
        base = PI_2
        lo = PI_2_LO
    z = t * t
    z2 = z * z
    z4 = z2 * z2
    z8 = z4 * z4
    # Estrin's scheme: pairs, then pairs of pairs (a short chain of multiply-adds)
    q0 = _C0 + _C1 * z
    q1 = _C2 + _C3 * z
    q2 = _C4 + _C5 * z
    q3 = _C6 + _C7 * z
    q4 = _C8 + _C9 * z
    r0 = q0 + q1 * z2
    r1 = q2 + q3 * z2
    r2 = q4 + _C10 * z2
    p = (r0 + r1 * z4) + r2 * z8
    return math.copysign(base + (t + (t * z * p + lo)), x)


def fit_coefficients(degree: int = DEGREE) -> tuple[float, ...]:
    """P's coefficients (lowest power first) by the method of the module docstring: the degree-
    ``degree`` Chebyshev interpolant on 400 Chebyshev points of ``[0, tan^2(pi/8)]`` of the Taylor
    series of ``(atan t - t) / (t z)``, converted to powers of ``z``.  NumPy only; what
    :data:`COEFFICIENTS` were made with."""
    import numpy as np
    from numpy.polynomial import chebyshev, polynomial

    z_max = TAN_PI_8 * TAN_PI_8
    n = 400
    nodes = np.cos(np.pi * (np.arange(n) + 0.5) / n)
    z = (nodes + 1.0) / 2.0 * z_max
    series = np.zeros_like(z)
    term = np.ones_like(z)
    for k in range(60):  # z^k / (2k + 3) < 1e-46 at k = 60: summed to the last bit
        series += (-1.0) ** (k + 1) * term / (2 * k + 3)
        term = term * z
    in_nodes = chebyshev.cheb2poly(chebyshev.chebfit(nodes, series, degree))
    # substitute node = 2 z / z_max - 1
    power = np.array([1.0])
    out = np.zeros(1)
    for c in in_nodes:
        out = polynomial.polyadd(out, c * power)
        power = polynomial.polymul(power, np.array([-1.0, 2.0 / z_max]))
    return tuple(float(c) for c in out)

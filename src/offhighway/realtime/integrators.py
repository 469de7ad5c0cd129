"""Stability polynomials of the real-time model's explicit fixed-step methods.

The methods themselves live in :mod:`offhighway.realtime.stepper` (one compiled loop, the method
table :data:`~offhighway.realtime.stepper.METHODS` as data).  For the test equation
``x' = lambda x`` one explicit step multiplies ``x`` by the amplification polynomial
``R(z) = sum c_k z^k`` with ``z = h lambda``; ``|R(z)| <= 1`` is the method's stability region
(used by :func:`offhighway.analysis.max_stable_step`).  The semi-implicit method has no single
polynomial: the analyser builds its one-step map from the Jacobian.
"""
from __future__ import annotations

#: amplification polynomial coefficients (c_0, c_1, ...) of each explicit method
AMPLIFICATION = {
    "euler": (1.0, 1.0),
    "heun": (1.0, 1.0, 0.5),
    "rk3": (1.0, 1.0, 0.5, 1.0 / 6.0),
    "rk4": (1.0, 1.0, 0.5, 1.0 / 6.0, 1.0 / 24.0),
}

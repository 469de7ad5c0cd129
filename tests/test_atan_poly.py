"""``atan_poly`` against the C library's ``math.atan``, and its coefficients re-derived."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from offhighway import _atan
from offhighway._atan import atan_poly


def _ulps(x: float) -> float:
    ref = math.atan(x)
    return abs(atan_poly(x) - ref) / math.ulp(ref)


def test_within_two_ulp_on_a_dense_sweep_and_across_the_reduction_bounds():
    rng = np.random.default_rng(20261224)
    xs = np.concatenate(
        [
            rng.uniform(-3.0, 3.0, 20_000),
            np.sign(rng.uniform(-1, 1, 20_000)) * 10.0 ** rng.uniform(-300, 300, 20_000),
            # the two reduction bounds, from both sides
            _atan.TAN_PI_8 + np.linspace(-1e-6, 1e-6, 2001),
            _atan.TAN_3PI_8 + np.linspace(-1e-6, 1e-6, 2001),
        ]
    )
    worst = max(_ulps(float(x)) for x in xs)
    assert worst <= 2.0, worst


@settings(max_examples=2000, deadline=None)
@given(st.floats(allow_nan=False, allow_infinity=False))
def test_within_two_ulp_of_the_c_library_for_any_finite_double(x):
    assert _ulps(x) <= 2.0


def test_odd_and_exact_where_the_value_is_known():
    assert atan_poly(0.0) == 0.0 and math.copysign(1.0, atan_poly(-0.0)) == -1.0
    assert atan_poly(math.inf) == math.pi / 2 and atan_poly(-math.inf) == -math.pi / 2
    assert math.isnan(atan_poly(math.nan))
    assert atan_poly(1.0) == math.pi / 4  # the middle interval's base, t = 0
    for x in (1e-300, 5e-324, 0.1, 0.41, 0.5, 2.0, 2.5, 1e8):
        assert atan_poly(-x) == -atan_poly(x)
    assert atan_poly(1e-300) == 1e-300  # atan x = x below the first term's rounding


def test_monotone_across_each_reduction_bound():
    for bound in (_atan.TAN_PI_8, _atan.TAN_3PI_8):
        xs = bound + np.arange(-200, 201) * math.ulp(bound)
        ys = [atan_poly(float(x)) for x in xs]
        assert all(b >= a for a, b in zip(ys, ys[1:]))


def test_the_coefficients_are_what_the_documented_fit_gives():
    # the Chebyshev fit of the Taylor series of (atan t - t) / (t z) on [0, tan^2(pi/8)]
    fitted = _atan.fit_coefficients(_atan.DEGREE)
    assert len(fitted) == len(_atan.COEFFICIENTS) == _atan.DEGREE + 1
    np.testing.assert_allclose(fitted, _atan.COEFFICIENTS, rtol=1e-12, atol=0.0)
    # and the series itself: the leading coefficients are -1/3, 1/5, -1/7
    np.testing.assert_allclose(_atan.COEFFICIENTS[:3], (-1 / 3, 1 / 5, -1 / 7), rtol=1e-10)


def test_a_lower_degree_fit_would_not_be_accurate_enough():
    # the degree is the smallest that keeps the error in the last bits: two degrees fewer miss
    def worst_ulps(c):
        worst = 0.0
        for t in np.linspace(0.0, _atan.TAN_PI_8, 2001)[1:]:
            z = t * t
            approx = t + t * z * sum(ci * z**i for i, ci in enumerate(c))
            worst = max(worst, abs(approx - math.atan(t)) / math.ulp(math.atan(t)))
        return worst

    assert worst_ulps(_atan.fit_coefficients(_atan.DEGREE)) <= 2.0
    assert worst_ulps(_atan.fit_coefficients(_atan.DEGREE - 2)) > 4.0

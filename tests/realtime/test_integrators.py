"""Integrators as data: each method's order and stability polynomial are derived from its Butcher
tableau and checked against the textbook values; a tableau added to the table runs in the
compiled stepper without any other change."""

import math
from fractions import Fraction as F

import numpy as np
import pytest

import offhighway as oh
from offhighway.analysis import max_stable_step
from offhighway.analysis.stability import ALL_METHODS, AMPLIFICATION
from offhighway.errors import InvalidValueError
from offhighway.realtime import INTEGRATORS, Integrator, prepare, simulate_rt
from offhighway.realtime import integrators as integ


@pytest.mark.parametrize(
    "name, order, stages", [("euler", 1, 1), ("heun", 2, 2), ("rk3", 3, 3), ("rk4", 4, 4), ("semi-implicit", 1, 1)]
)
def test_order_and_stages_from_the_tableau(name, order, stages):
    m = INTEGRATORS[name]
    assert m.order == order
    assert m.stages == stages


@pytest.mark.parametrize("name", ["euler", "heun", "rk3", "rk4"])
def test_stability_polynomial_is_the_taylor_series_for_p_equals_s(name):
    """An explicit s-stage method of order p = s (s <= 4) has R(z) = sum_{k<=s} z^k / k! -- the
    truncated exponential, whatever its coefficients (a textbook result, independent of the code)."""
    m = INTEGRATORS[name]
    coeffs = m.amplification
    assert len(coeffs) == m.stages + 1
    for k, c in enumerate(coeffs):
        assert c == pytest.approx(1.0 / math.factorial(k), rel=1e-15)
    assert AMPLIFICATION[name] == coeffs


def test_the_analyser_has_no_copy_of_the_table():
    assert ALL_METHODS == tuple(INTEGRATORS)
    assert set(AMPLIFICATION) == {n for n, m in INTEGRATORS.items() if m.amplification is not None}
    # the real-axis stability limits: Euler 2, RK4 2.7853 (textbook)
    assert max_stable_step([-1.0], "euler").h == pytest.approx(2.0)
    assert max_stable_step([-1.0], "rk4").h == pytest.approx(2.785293563405, rel=1e-9)


def test_order_conditions_reject_a_wrong_tableau():
    # Ralston's method: order 2; with a wrong weight it drops to order 1, with a wrong c it is refused
    ralston = Integrator("ralston", a=((), (F(2, 3),)), b=(F(1, 4), F(3, 4)), c=(F(0), F(2, 3)))
    assert ralston.order == 2
    assert Integrator("x", a=((), (F(2, 3),)), b=(F(1, 2), F(1, 2)), c=(F(0), F(2, 3))).order == 1
    with pytest.raises(ValueError, match="c\\[1\\]"):
        Integrator("y", a=((), (F(1, 2),)), b=(F(1, 2), F(1, 2)), c=(F(0), F(1)))
    # the 3/8 rule: a different fourth-order tableau, and Ralston's R(z) is the RK2 polynomial
    rule38 = Integrator(
        "rule38",
        a=((), (F(1, 3),), (F(-1, 3), F(1)), (F(1), F(-1), F(1))),
        b=(F(1, 8), F(3, 8), F(3, 8), F(1, 8)),
        c=(F(0), F(1, 3), F(2, 3), F(1)),
    )
    assert rule38.order == 4
    assert ralston.amplification == pytest.approx((1.0, 1.0, 0.5))


def test_unknown_method_is_a_typed_error():
    with pytest.raises(InvalidValueError, match="rk5"):
        integ.integrator("rk5")


def test_a_new_table_entry_runs_in_the_stepper(monkeypatch):
    """One table entry is all a new explicit method needs: the 3/8 rule (fourth order) runs in the
    compiled stepper and lands on classical RK4's result far closer than RK3 does."""
    rule38 = Integrator(
        "rule38",
        a=((), (F(1, 3),), (F(-1, 3), F(1)), (F(1), F(-1), F(1))),
        b=(F(1, 8), F(3, 8), F(3, 8), F(1, 8)),
        c=(F(0), F(1, 3), F(2, 3), F(1)),
    )
    monkeypatch.setitem(INTEGRATORS, "rule38", rule38)
    veh = oh.load_vehicle()
    man = oh.maneuvers.standard("bump", veh)
    setup = prepare(veh, man)
    runs = {
        m: simulate_rt(veh, man, method=m, step=2.5e-3, duration=0.6, setup=setup).states[-1]
        for m in ("rk4", "rule38", "rk3")
    }
    scale = np.maximum(np.abs(runs["rk4"]), 1e-3)
    d38 = np.max(np.abs(runs["rule38"] - runs["rk4"]) / scale)
    d3 = np.max(np.abs(runs["rk3"] - runs["rk4"]) / scale)
    assert 0 < d38 < 0.1 * d3

"""Analytic stability limits, Jacobians of known functions, modes of a known oscillator (no vehicle)."""

import math

import numpy as np
import pytest

from offhighway.analysis import amplification, map_stable_step, max_stable_step, modes, ray_exit
from offhighway.analysis.jacobian import central, richardson
from offhighway.errors import InvalidValueError


@pytest.mark.parametrize("lam", [-1.0, -37.5, -1e4])
def test_euler_real(lam):
    assert max_stable_step([lam], "euler").h == pytest.approx(2.0 / abs(lam), rel=1e-12)


def test_rk4_real_and_imaginary():
    # closed forms: real exit root of 1 + z + z^2/2 + z^3/6 + z^4/24 = -1 ... |R| = 1 at z = -2.78529356...
    # imaginary: |R(iy)|^2 = 1 - y^6/72 + y^8/576 = 1  ->  y = sqrt(8)
    assert max_stable_step([-10.0], "rk4").h == pytest.approx(2.785293563405 / 10.0, rel=1e-10)
    assert max_stable_step([25j], "rk4").h == pytest.approx(math.sqrt(8.0) / 25.0, rel=1e-12)
    assert abs(amplification("rk4", -2.785293563405)) == pytest.approx(1.0, abs=1e-10)


def test_heun_real():
    # |1 + z + z^2/2| = 1 at z = -2 on the real axis
    assert max_stable_step([-4.0], "heun").h == pytest.approx(0.5, rel=1e-12)


def test_rk3_real_and_imaginary():
    # every 3-stage third-order method has R(z) = 1 + z + z^2/2 + z^3/6.  Real axis: R = -1 where
    # z^3 + 3 z^2 + 6 z + 12 = 0 (one real root, -2.5127...); imaginary axis:
    # |R(iy)|^2 = 1 - y^4/12 + y^6/36 = 1  ->  y = sqrt(3)
    roots = np.roots([1.0, 3.0, 6.0, 12.0])
    z_real = float(roots[np.argmin(np.abs(roots.imag))].real)
    assert z_real == pytest.approx(-2.5127453266, rel=1e-9)
    assert max_stable_step([-5.0], "rk3").h == pytest.approx(-z_real / 5.0, rel=1e-10)
    assert max_stable_step([40j], "rk3").h == pytest.approx(math.sqrt(3.0) / 40.0, rel=1e-12)


@pytest.mark.parametrize("method", ["euler", "heun"])
def test_no_stable_step_on_the_imaginary_axis(method):
    lim = max_stable_step([3j, -3j, -1.0], method)
    assert lim.h == 0.0
    assert "no stable step" in lim.note
    assert lim.eigenvalue == 3j


def test_neutral_and_unstable_do_not_force_zero():
    lim = max_stable_step([0.0, 1e-16, 0.5 + 2j, -4.0], "euler")
    assert lim.h == pytest.approx(0.5)
    assert lim.index == 3
    assert lim.neutral == [0, 1] and lim.unstable == [2]


def test_first_exit_along_a_ray_that_reenters():
    # RK4's region has a thin lobe: along arg z = 0.52 pi (just left of the imaginary axis) the ray leaves near
    # |z| ~ 2.8 ... ; check that what we return is the first root of |R|^2 - 1 by dense sampling
    for ang in np.linspace(0.51, 0.99, 25) * np.pi:
        d = complex(math.cos(ang), math.sin(ang))
        r = ray_exit(d, "rk4")
        rs = np.linspace(1e-6, r * (1 - 1e-6), 4000)
        assert np.all(np.abs(amplification("rk4", rs * d)) <= 1 + 1e-9)
        assert abs(amplification("rk4", r * (1 + 1e-6) * d)) > 1.0


def test_damped_oscillator_closed_form():
    # m x'' + c x' + k x = 0: lambda = -zeta wn +- i wn sqrt(1 - zeta^2)
    m, c, k = 2.0, 6.0, 800.0
    wn, zeta = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    J = np.array([[0.0, 1.0], [-k / m, -c / m]])
    ms = modes(J, ["x", "v"])
    assert len(ms) == 1
    assert ms[0].omega_n == pytest.approx(wn, rel=1e-12)
    assert ms[0].zeta == pytest.approx(zeta, rel=1e-12)
    assert ms[0].damped_freq_hz == pytest.approx(wn * math.sqrt(1 - zeta**2) / (2 * math.pi), rel=1e-12)
    # participation of a symmetric 2-state oscillator: both states 1/2
    assert ms[0].participation == pytest.approx([0.5, 0.5], abs=1e-12)
    # explicit Euler: |1 + h lambda| = 1  ->  h = 2 zeta / wn
    lam = np.linalg.eigvals(J)
    assert max_stable_step(lam, "euler").h == pytest.approx(2 * zeta / wn, rel=1e-12)


@pytest.mark.parametrize("method", ["euler", "heun", "rk3", "rk4"])
def test_map_agrees_with_ray(method):
    rng = np.random.default_rng(1)
    A = rng.normal(size=(6, 6))
    J = A - 4.0 * np.eye(6)
    lam = np.linalg.eigvals(J)
    assert np.all(lam.real < 0)
    assert map_stable_step(J, method).h == pytest.approx(max_stable_step(lam, method).h, rel=1e-5)


def test_semi_implicit_needs_the_jacobian():
    with pytest.raises(InvalidValueError, match="map_stable_step"):
        max_stable_step([-1.0], "semi-implicit")


def test_jacobian_of_known_function():
    def f(x):
        return np.array([math.sin(x[0]) * x[1], x[0] ** 3 + math.exp(x[1]), x[2] / (1 + x[0] ** 2)])

    x = np.array([0.3, -0.7, 2.0])
    exact = np.array(
        [
            [math.cos(x[0]) * x[1], math.sin(x[0]), 0.0],
            [3 * x[0] ** 2, math.exp(x[1]), 0.0],
            [-2 * x[0] * x[2] / (1 + x[0] ** 2) ** 2, 0.0, 1 / (1 + x[0] ** 2)],
        ]
    )
    assert np.max(np.abs(central(f, x) - exact)) < 1e-9
    assert np.max(np.abs(richardson(f, x) - exact)) < 1e-11

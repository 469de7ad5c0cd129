"""The O(1) table kernels: exact on bilinear functions, derivatives consistent with finite differences,
compiled and uncompiled source agree."""

from __future__ import annotations

import numpy as np
import pytest

from offhighway.kinematics import KCTables, interp

T = np.linspace(-0.05, 0.05, 11)
R = np.linspace(-0.12, 0.12, 7)


def _kc(fun) -> KCTables:
    TT, RR = np.meshgrid(T, R, indexing="ij")
    return KCTables(T, R, {"left": {"toe": fun(TT, RR)}})


def bil(t, r):
    return 0.3 - 2.0 * t + 0.7 * r + 5.0 * t * r


def smooth(t, r):
    return np.sin(20 * t) * np.cos(9 * r) + 3 * t * t


RNG = np.random.default_rng(42)
PTS_IN = np.column_stack([RNG.uniform(T[0], T[-1], 300), RNG.uniform(R[0], R[-1], 300)])


@pytest.mark.parametrize("compiled", [True, False])
def test_exact_on_bilinear(compiled):
    kc = _kc(bil)
    f, ft, fr, ftr = kc.flat("left", "toe")
    g = kc.grid
    cub = interp.bicubic if compiled else interp.bicubic.py_func
    lin = interp.bilinear if compiled else interp.bilinear.py_func
    for t, r in PTS_IN:
        exact = (bil(t, r), -2.0 + 5.0 * r, 0.7 + 5.0 * t)
        np.testing.assert_allclose(cub(f, ft, fr, ftr, *g, t, r), exact, atol=1e-12)
        np.testing.assert_allclose(lin(f, *g, t, r), exact, atol=1e-12)
    # on the nodes both return the table
    for i in (0, 4, 10):
        for j in (0, 3, 6):
            assert lin(f, *g, T[i], R[j])[0] == pytest.approx(bil(T[i], R[j]), abs=1e-14)
            assert cub(f, ft, fr, ftr, *g, T[i], R[j])[0] == pytest.approx(bil(T[i], R[j]), abs=1e-14)


def test_outside_the_grid_continues_linearly():
    kc = _kc(bil)
    f, ft, fr, ftr = kc.flat("left", "toe")
    g = kc.grid
    t, r = 0.07, -0.15  # beyond both ends
    v, vt, vr = interp.bicubic(f, ft, fr, ftr, *g, t, r)
    tc, rc = T[-1], R[0]
    expect = bil(tc, rc) + (-2.0 + 5.0 * rc) * (t - tc) + (0.7 + 5.0 * tc) * (r - rc)
    assert v == pytest.approx(expect, abs=1e-12)
    assert interp.bilinear(f, *g, t, r)[0] == pytest.approx(bil(t, r), abs=1e-12)  # edge patch extrapolates


@pytest.mark.parametrize("method", ["bicubic", "bilinear"])
def test_derivatives_match_finite_differences(method):
    kc = _kc(smooth)
    h = 1e-7
    t, r = PTS_IN[:, 0], PTS_IN[:, 1]
    v, vt, vr = kc.evaluate("left", "toe", t, r, method=method)
    # keep the FD stencil inside one cell (the bilinear derivative jumps at cell edges)
    dt, dr = T[1] - T[0], R[1] - R[0]
    inside = (np.abs(((t - T[0]) / dt) % 1 - 0.5) < 0.45) & (np.abs(((r - R[0]) / dr) % 1 - 0.5) < 0.45)
    fd_t = (
        kc.evaluate("left", "toe", t + h, r, method=method)[0] - kc.evaluate("left", "toe", t - h, r, method=method)[0]
    ) / (2 * h)
    fd_r = (
        kc.evaluate("left", "toe", t, r + h, method=method)[0] - kc.evaluate("left", "toe", t, r - h, method=method)[0]
    ) / (2 * h)
    np.testing.assert_allclose(vt[inside], fd_t[inside], rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(vr[inside], fd_r[inside], rtol=1e-6, atol=1e-6)


def test_bicubic_is_c1_across_cell_edges():
    kc = _kc(smooth)
    f, ft, fr, ftr = kc.flat("left", "toe")
    g = kc.grid
    eps = 1e-9
    for t_edge in T[1:-1]:
        for r in (-0.05, 0.013, 0.1):
            a = interp.bicubic(f, ft, fr, ftr, *g, t_edge - eps, r)
            b = interp.bicubic(f, ft, fr, ftr, *g, t_edge + eps, r)
            np.testing.assert_allclose(a, b, atol=1e-6)


def test_interpolates_the_smooth_function_closely():
    kc = _kc(smooth)
    t, r = PTS_IN[:, 0], PTS_IN[:, 1]
    v = kc.evaluate("left", "toe", t, r)[0]
    assert np.max(np.abs(v - smooth(t, r))) < 5e-3
    v_lin = kc.evaluate("left", "toe", t, r, method="bilinear")[0]
    assert np.max(np.abs(v - smooth(t, r))) < np.max(np.abs(v_lin - smooth(t, r)))

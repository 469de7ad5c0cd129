"""Magic Formula 5.2 identities, checked against the equations (not against stored outputs)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from offhighway.tire import Tire

from .helpers import FEDA, FRONT, MAN, REAR, ref_tir, zero_shifts


@pytest.fixture(params=[MAN, FEDA])
def ref(request):
    return Tire.from_tir(ref_tir(request.param))


def _dfy_dalpha(tire, fz, h=1e-7):
    fy = lambda a: tire.steady_state(fz, 0.0, a, 0.0, mode="pure")[1]  # noqa: E731
    return float((fy(h) - fy(-h)) / (2 * h))


@pytest.mark.parametrize("lky,lfzo", [(1.0, 1.0), (1.3, 1.0), (0.8, 1.2)])
def test_cornering_stiffness_identity(ref, lky, lfzo):
    t = zero_shifts(ref)
    t.params["LKY"], t.params["LFZO"] = lky, lfzo
    c = t.params
    fz0 = c["FNOMIN"] * lfzo
    expected = c["PKY1"] * fz0 * math.sin(2 * math.atan(1 / c["PKY2"])) * lky
    assert _dfy_dalpha(t, fz0) == pytest.approx(expected, rel=1e-6)
    # and at another load: PKY1 Fz0' sin(2 atan(Fz/(PKY2 Fz0')))
    fz = 1.7 * fz0
    assert _dfy_dalpha(t, fz) == pytest.approx(
        c["PKY1"] * fz0 * math.sin(2 * math.atan(fz / (c["PKY2"] * fz0))) * lky, rel=1e-6
    )


def test_slip_stiffness_identity(ref):
    t = zero_shifts(ref)
    t.params["LKX"] = 1.1
    c = t.params
    h = 1e-7
    fx = lambda k: t.steady_state(c["FNOMIN"], k, 0.0, 0.0, mode="pure")[0]  # noqa: E731
    assert float((fx(h) - fx(-h)) / (2 * h)) == pytest.approx(c["FNOMIN"] * c["PKX1"] * 1.1, rel=1e-6)


@pytest.mark.parametrize("load,mu", [(1.0, 1.0), (0.6, 1.0), (1.4, 0.5)])
def test_peak_forces_equal_D(ref, load, mu):
    t = zero_shifts(ref)
    c = t.params
    fz = load * c["FNOMIN"]
    dfz = load - 1.0
    a = np.linspace(-1.5, 1.5, 300001)
    fy = t.steady_state(fz, 0.0, a, 0.0, mode="pure", mu=mu)[1]
    dy = (c["PDY1"] + c["PDY2"] * dfz) * c["LMUY"] * mu * fz
    assert np.max(np.abs(fy)) == pytest.approx(abs(dy), rel=1e-6)
    k = np.linspace(-1.5, 1.5, 300001)
    fx = t.steady_state(fz, k, 0.0, 0.0, mode="pure", mu=mu)[0]
    dx = (c["PDX1"] + c["PDX2"] * dfz) * c["LMUX"] * mu * fz
    assert np.max(np.abs(fx)) == pytest.approx(abs(dx), rel=1e-6)


def test_combined_weighting_functions_in_unit_interval(ref):
    t = zero_shifts(ref)
    fz = t.fnomin
    k = np.linspace(-1.0, 1.0, 201)[:, None]
    a = np.linspace(-1.5, 1.5, 301)[None, :]
    fx_c, fy_c = t.steady_state(fz, k, a, 0.0, mode="combined")[:2]
    fx_p = t.steady_state(fz, k, a, 0.0, mode="pure")[0]
    fy_p = t.steady_state(fz, k, a, 0.0, mode="pure")[1]
    for comb, pure in ((fx_c, fx_p), (fy_c, fy_p)):
        m = np.abs(pure) > 1e-6 * fz
        g = comb[m] / pure[m]
        assert np.all(g > 0.0) and np.all(g <= 1.0 + 1e-12)
    # no reduction at the pure-slip axes
    np.testing.assert_allclose(
        t.steady_state(fz, k[:, 0], 0.0, mode="combined")[0],
        t.steady_state(fz, k[:, 0], 0.0, mode="pure")[0],
        rtol=1e-12,
    )
    np.testing.assert_allclose(
        t.steady_state(fz, 0.0, a[0], mode="combined")[1],
        t.steady_state(fz, 0.0, a[0], mode="pure")[1],
        rtol=1e-12,
        atol=1e-9,
    )


@pytest.mark.parametrize("mode", ["pure", "combined"])
def test_odd_symmetry_without_shifts(ref, mode):
    t = zero_shifts(ref)
    fz = np.array([0.5, 1.0, 1.6])[:, None, None] * t.fnomin
    k = np.linspace(-0.6, 0.6, 13)[None, :, None]
    a = np.linspace(-0.4, 0.4, 17)[None, None, :]
    fx, fy, mx, my, mz = t.steady_state(fz, k, a, 0.0, mode=mode)
    fx2, fy2, mx2, my2, mz2 = t.steady_state(fz, -k, -a, 0.0, mode=mode)
    scale = t.fnomin
    np.testing.assert_allclose(fx2, -fx, atol=1e-9 * scale)
    np.testing.assert_allclose(fy2, -fy, atol=1e-9 * scale)
    np.testing.assert_allclose(mz2, -mz, atol=1e-9 * scale)
    # Fy odd in alpha alone, Fx odd in kappa alone
    np.testing.assert_allclose(t.steady_state(fz, k, -a, mode=mode)[1], -fy, atol=1e-9 * scale)
    np.testing.assert_allclose(t.steady_state(fz, -k, a, mode=mode)[0], -fx, atol=1e-9 * scale)


def test_tyreside_mirroring(ref):
    t = Tire.from_tir(ref_tir(MAN))  # TYRESIDE LEFT, with shifts
    fz, k = t.fnomin, np.linspace(-0.3, 0.3, 7)
    a, g = 0.07, 0.03
    left = t.steady_state(fz, k, a, g, mode="combined", side="left")
    right = t.steady_state(fz, k, -a, -g, mode="combined", side="right")
    np.testing.assert_allclose(right[0], left[0], rtol=1e-12)
    np.testing.assert_allclose(right[1], -left[1], rtol=1e-12)
    np.testing.assert_allclose(right[4], -left[4], rtol=1e-12)
    np.testing.assert_allclose(right[3], left[3], rtol=1e-12)
    # a negative USE_MODE mirrors a left tyre on the left
    t.use_mode = -14
    assert t.mirrored("left") and not t.mirrored("right")


def test_use_mode_groups(ref):
    fz, k, a = ref.fnomin, 0.05, 0.05
    full = ref.steady_state(fz, k, a, 0.0, mode="pure")
    ref.use_mode = 1  # Fx, My only
    out = ref.steady_state(fz, k, a, 0.0)
    assert out[0] == pytest.approx(full[0]) and out[1] == 0 and out[2] == 0 and out[4] == 0
    ref.use_mode = 2  # Fy, Mx, Mz only
    out = ref.steady_state(fz, k, a, 0.0)
    assert out[0] == 0 and out[3] == 0 and out[1] == pytest.approx(full[1])
    ref.use_mode = 0
    assert all(np.all(o == 0) for o in ref.steady_state(fz, k, a, 0.0))
    ref.use_mode = 13  # default mode from USE_MODE: pure
    np.testing.assert_allclose(ref.steady_state(fz, k, a), full)
    with pytest.raises(ValueError):
        ref.steady_state(fz, k, a, mode="sideways")


def test_road_friction_scales_peak_only():
    t = zero_shifts(Tire.from_tir(FRONT))
    a = np.linspace(0, 0.8, 8001)
    fy1 = t.steady_state(t.fnomin, 0, a, mode="pure")[1]
    fy5 = t.steady_state(t.fnomin, 0, a, mode="pure", mu=0.5)[1]
    assert np.max(np.abs(fy5)) == pytest.approx(0.5 * np.max(np.abs(fy1)), rel=1e-6)
    # cornering stiffness does not depend on mu (MF 5.2)
    h = 1e-7
    k1 = (t.steady_state(t.fnomin, 0, h, mu=1.0)[1] - t.steady_state(t.fnomin, 0, -h, mu=1.0)[1]) / (2 * h)
    k5 = (t.steady_state(t.fnomin, 0, h, mu=0.5)[1] - t.steady_state(t.fnomin, 0, -h, mu=0.5)[1]) / (2 * h)
    assert float(k5) == pytest.approx(float(k1), rel=1e-6)


def test_low_speed_and_lift_off(ref):
    fz = ref.fnomin
    out0 = ref.steady_state(fz, 0.0, 0.0, 0.02, vx=0.0, mode="combined")
    assert all(float(o) == 0.0 for o in (out0[0], out0[1], out0[3]))  # no force at rest without slip
    v = np.linspace(-3, 3, 601)
    out = ref.steady_state(fz, 0.01, 0.01, 0.0, vx=v, mode="combined")
    assert all(np.all(np.isfinite(o)) for o in out)
    assert np.max(np.abs(np.diff(out[1]))) < 0.02 * abs(out[1]).max()  # continuous through vx = 0
    hi = ref.steady_state(fz, 0.01, 0.01, 0.0, vx=ref.params["VXLOW"] * 1.5, mode="combined")
    full = ref.steady_state(fz, 0.01, 0.01, 0.0, vx=ref.params["LONGVL"], mode="combined")
    assert float(hi[1]) == pytest.approx(float(full[1]), rel=1e-12)
    lifted = ref.steady_state(np.array([0.0, -100.0]), 0.1, 0.1, 0.0)
    assert all(np.all(o == 0.0) for o in lifted)


def test_rolling_resistance_and_overturning_hand_calc():
    t = Tire.from_tir(FRONT)
    c = t.params
    my = float(t.steady_state(c["FNOMIN"], 0.0, 0.0, vx=5.0)[3])
    assert my == pytest.approx(-0.03 * 0.685 * 13500, rel=1e-12)  # QSY1 R0 Fz, opposing forward rolling
    assert float(t.steady_state(c["FNOMIN"], 0.0, 0.0, vx=-5.0)[3]) == pytest.approx(-my)
    t.params["QSX3"] = 0.1
    fz, a = 15000.0, 0.05
    fx, fy, mx, _, _ = t.steady_state(fz, 0.0, a, 0.0, vx=5.0, mode="pure")
    assert float(mx) == pytest.approx(0.685 * fz * 0.1 * float(fy) / 13500, rel=1e-12)


@pytest.mark.parametrize(
    "path,ky,kx,sigma_a,sigma_k,qsy1", [(FRONT, 5.5, 9.0, 0.60, 0.35, 0.03), (REAR, 5.0, 8.0, 0.80, 0.45, 0.025)]
)
def test_bundled_tyres_hit_their_derivation_targets(path, ky, kx, sigma_a, sigma_k, qsy1):
    """The figures README.md derives the coefficients from (hand numbers, not program output)."""
    t = Tire.from_tir(path)
    Kx, Kya = t.slip_stiffness(t.fnomin)
    assert -float(Kya) / t.fnomin == pytest.approx(ky, rel=2e-3)
    assert float(Kx) / t.fnomin == pytest.approx(kx, rel=1e-9)
    a = np.linspace(0, 1.2, 12001)
    k = np.linspace(0, 1.0, 10001)
    assert np.max(np.abs(t.steady_state(t.fnomin, 0, a, mode="pure")[1])) / t.fnomin == pytest.approx(0.80, rel=1e-4)
    assert np.max(t.steady_state(t.fnomin, k, 0, mode="pure")[0]) / t.fnomin == pytest.approx(0.90, rel=1e-4)
    sk, sa = t.relaxation_lengths(t.fnomin)
    assert float(sa) == pytest.approx(sigma_a, rel=3e-3) and float(sk) == pytest.approx(sigma_k, rel=3e-3)
    assert t.params["QSY1"] == qsy1 and 0.02 <= qsy1 <= 0.05

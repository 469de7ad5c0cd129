"""Compiled kernel == numpy path; relaxation = analytic first-order response."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from offhighway.tire import Tire, mf_batch, mf_eval, mf_eval4, pack_params
from offhighway.tire import kernel
from offhighway.tire.coefficients import N_PARAMS

from .helpers import FEDA, FRONT, MAN, REAR, ROOT, ref_tir


def _inputs(tire, n=400, seed=3):
    rng = np.random.default_rng(seed)
    fz = rng.uniform(-0.1, 2.0, n) * tire.fnomin
    kappa = rng.uniform(-1.0, 1.0, n)
    alpha = rng.uniform(-0.7, 0.7, n)
    gamma = rng.uniform(-0.1, 0.1, n)
    vx = rng.uniform(-2.0, 20.0, n)
    mu = rng.uniform(0.3, 1.2, n)
    kappa[:5] = 0.0
    alpha[5:10] = 0.0
    vx[10:15] = 0.0
    return fz, kappa, alpha, gamma, vx, mu


@pytest.fixture(params=[MAN, FEDA, "front", "rear"])
def tire(request):
    if request.param == "front":
        return Tire.from_tir(FRONT)
    if request.param == "rear":
        return Tire.from_tir(REAR)
    return Tire.from_tir(ref_tir(request.param))


@pytest.mark.parametrize("mode", ["pure", "combined"])
@pytest.mark.parametrize("side", ["left", "right"])
def test_kernel_equals_numpy(tire, mode, side):
    fz, kappa, alpha, gamma, vx, mu = _inputs(tire)
    ref = np.stack(tire.steady_state(fz, kappa, alpha, gamma, vx=vx, mode=mode, mu=mu, side=side), axis=1)
    p = pack_params(tire, side)
    assert p.shape == (N_PARAMS,) and p.dtype == np.float64
    out = mf_batch(p, fz, kappa, alpha, gamma, vx, mu, int(mode == "combined"), np.zeros((len(fz), 5)))
    scale = tire.fnomin
    np.testing.assert_allclose(out, ref, rtol=1e-9, atol=1e-9 * scale)
    # the uncompiled top level gives the same
    for i in range(0, len(fz), 37):
        r = mf_eval.py_func(p, fz[i], kappa[i], alpha[i], gamma[i], vx[i], mu[i], int(mode == "combined"))
        np.testing.assert_allclose(r, ref[i], rtol=1e-9, atol=1e-9 * scale)


def test_four_tyre_kernel_matches_single():
    front, rear = Tire.from_tir(FRONT), Tire.from_tir(REAR)
    P = np.stack(
        [pack_params(front, "left"), pack_params(front, "right"), pack_params(rear, "left"), pack_params(rear, "right")]
    )
    fz = np.array([12000.0, 14000.0, 21000.0, 19000.0])
    kappa = np.array([0.02, -0.05, 0.1, 0.0])
    alpha = np.array([0.03, 0.03, -0.02, 0.01])
    gamma = np.array([0.01, -0.01, 0.0, 0.02])
    vx = np.full(4, 8.0)
    mu = np.ones(4)
    out = mf_eval4(P, fz, kappa, alpha, gamma, vx, mu, 1, np.zeros((4, 5)))
    for i in range(4):
        np.testing.assert_allclose(out[i], mf_eval(P[i], fz[i], kappa[i], alpha[i], gamma[i], vx[i], 1.0, 1))


def test_deprecated_names_warn_at_each_use_and_give_the_new_ones():
    """The kernels' former ``mf52_*`` names, on the package and on the kernel module, and the
    label-only ``check_mf52_format`` still resolve: each use warns and gives the function now named
    otherwise (the label: the first item of ``check_mf_format``)."""
    import offhighway.tire as tire_pkg
    from offhighway.tire import tir

    for old, new in (
        ("mf52_eval", mf_eval),
        ("mf52_eval_flags", kernel.mf_eval_flags),
        ("mf52_eval4", mf_eval4),
        ("mf52_batch", mf_batch),
    ):
        for module in (tire_pkg, kernel, tire_pkg):  # twice on the package: never cached there
            with pytest.warns(DeprecationWarning, match=f"{old} is deprecated: use .*{new.__name__}"):
                assert getattr(module, old) is new
    parsed = tir.read_tir(FRONT)
    for module in (tire_pkg, tir):
        with pytest.warns(
            DeprecationWarning, match=r"check_mf52_format is deprecated: use .*check_mf_format\(tir\)\[0\]"
        ):
            label = module.check_mf52_format(parsed)
        assert label == tir.check_mf_format(parsed)[0] == "PAC2002"
    assert "mf52_eval" not in tire_pkg.__all__ and "mf52_eval" not in vars(tire_pkg)
    with pytest.raises(AttributeError):
        _ = kernel.mf52_nothing


def test_kernel_runs_with_jit_disabled():
    code = (
        "import numpy as np; from offhighway.tire import Tire, pack_params, mf_eval;"
        f"t = Tire.from_tir(r'{FRONT}'); p = pack_params(t, 'right');"
        "r = mf_eval(p, 15000.0, 0.1, 0.05, 0.02, 6.0, 0.9, 1);"
        "e = [float(v) for v in t.steady_state(15000.0, 0.1, 0.05, 0.02, vx=6.0, mu=0.9, side='right')];"
        "assert type(mf_eval).__name__ == 'function', type(mf_eval);"
        "assert np.allclose(r, e, rtol=1e-9), (r, e); print('ok')"
    )
    env = dict(os.environ, NUMBA_DISABLE_JIT="1", PYTHONPATH=str(ROOT / "src"))
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and "ok" in res.stdout, res.stderr


def test_relaxation_lengths_hand_values():
    t = Tire.from_tir(ref_tir(MAN))
    c = t.params
    sk, sa = t.relaxation_lengths(c["FNOMIN"])
    assert float(sk) == pytest.approx(c["PTX1"] * c["UNLOADED_RADIUS"], rel=1e-12)  # Fz = Fz0: dfz = 0
    assert float(sa) == pytest.approx(
        c["PTY1"] * math.sin(2 * math.atan(1 / c["PTY2"])) * c["UNLOADED_RADIUS"], rel=1e-12
    )
    assert kernel.relaxation_lengths(pack_params(t), c["FNOMIN"], 0.0) == pytest.approx((float(sk), float(sa)))
    # the FEDA file has no relaxation coefficients: floored
    f = Tire.from_tir(ref_tir(FEDA))
    assert [float(v) for v in f.relaxation_lengths(f.fnomin)] == [kernel.SIGMA_MIN, kernel.SIGMA_MIN]


def test_relaxation_first_order_response():
    t = Tire.from_tir(FRONT)
    fz, vx = t.fnomin, 5.0
    kappa_ss, alpha_ss = 0.01, 0.004  # linear range
    vsx, vcy = -kappa_ss * vx, alpha_ss * vx  # kappa = -vsx/|vx|, alpha ~ vcy/|vx|
    sk, sa = (float(v) for v in t.relaxation_lengths(fz))
    tau_k, tau_a = sk / vx, sa / vx
    sol = solve_ivp(
        lambda _t, s: t.relaxation_rhs(s, vx, vsx, vcy, fz),
        (0, 8 * tau_a),
        [0.0, 0.0],
        rtol=1e-10,
        atol=1e-13,
        dense_output=True,
    )
    for tt in (0.5 * tau_k, tau_k, 3 * tau_k):
        assert sol.sol(tt)[0] == pytest.approx(kappa_ss * (1 - math.exp(-tt / tau_k)), rel=1e-6)
    for tt in (0.5 * tau_a, tau_a, 3 * tau_a):
        assert sol.sol(tt)[1] == pytest.approx(alpha_ss * (1 - math.exp(-tt / tau_a)), rel=1e-6)
    # force through the lagged slips: 63.2 % of the linear steady state at t = tau, steady state at the end
    Kx, Kya = (float(v) for v in t.slip_stiffness(fz))
    fx_tau = float(t.steady_state(fz, sol.sol(tau_k)[0], 0.0, vx=vx, mode="pure")[0])
    assert fx_tau == pytest.approx(Kx * kappa_ss * (1 - math.exp(-1)), rel=2e-2)
    kp, ap = sol.sol(8 * tau_a)
    fss = t.steady_state(fz, kappa_ss, alpha_ss, vx=vx, mode="combined")
    fend = t.steady_state(fz, kp, ap, vx=vx, mode="combined")
    assert float(fend[0]) == pytest.approx(float(fss[0]), rel=2e-3)
    assert float(fend[1]) == pytest.approx(float(fss[1]), rel=2e-3)
    # compiled twin
    p = pack_params(t)
    d = kernel.relaxation_rhs(p, 0.003, 0.001, vx, vsx, vcy, fz, 0.0)
    np.testing.assert_allclose(d, t.relaxation_rhs((0.003, 0.001), vx, vsx, vcy, fz), rtol=1e-12)


def test_relaxation_at_standstill_is_a_spring():
    t = Tire.from_tir(REAR)
    d = t.relaxation_rhs((0.0, 0.0), 0.0, 0.01, -0.02, t.fnomin)
    sk, sa = (float(v) for v in t.relaxation_lengths(t.fnomin))
    np.testing.assert_allclose(d, [-0.01 / sk, -0.02 / sa])
    kap, alp = t.steady_slips(0.0, 0.01, -0.02, t.params["VXLOW"])
    assert np.isfinite(kap) and np.isfinite(alp)

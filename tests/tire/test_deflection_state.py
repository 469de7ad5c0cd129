"""The tyres' transient states are the contact patch's carcass deflections (u, v [m]), the
transient slips derived from them (kappa' = u / sigma): the steady state is the Magic Formula's,
and a load swing -- which changes sigma -- changes the slip without pumping the state, so the
comfort bench at 20 mm of post amplitude runs in both models and they agree."""

import numpy as np
import pytest

import offhighway as oh
from offhighway.maneuvers.standard import standard
from offhighway.tire import load_tire
from offhighway.tire.kernel import deflection_rhs_rates, relaxation_lengths


@pytest.fixture(scope="module")
def packed():
    return load_tire(oh.load_vehicle().tire_files["front"]).pack()


def test_steady_state_is_the_slip_and_the_state_is_the_deflection(packed):
    vx, kappa, alpha, fz, gamma = 5.0, -0.04, 0.03, 12000.0, 0.01
    sk, sa = relaxation_lengths(packed, fz, gamma)
    vsx = -kappa * vx  # kappa = -Vsx / |Vx|
    vcy = alpha * vx  # tan(alpha) ~ Vcy / |Vx| (small angles)
    du, dv, rk, ra, kp, ap, sk2, sa2 = deflection_rhs_rates(packed, sk * kappa, sa * alpha, vx, vsx, vcy, fz, gamma)
    assert du == pytest.approx(0.0, abs=1e-12) and dv == pytest.approx(0.0, abs=1e-12)
    assert kp == pytest.approx(kappa) and ap == pytest.approx(alpha)
    assert (rk, ra) == pytest.approx((vx / sk, vx / sa)) and (sk2, sa2) == (sk, sa)


def test_a_load_change_changes_the_slip_not_the_deflection(packed):
    """u is the state: at a new load the same deflection is a different slip (u / sigma), and the
    deflection's rate has no d(sigma)/dt term (the slip-state form's pump)."""
    u, vx, vsx = 0.01, 5.0, 0.2
    out = [deflection_rhs_rates(packed, u, 0.0, vx, vsx, 0.0, fz, 0.0) for fz in (8000.0, 16000.0)]
    sig = [relaxation_lengths(packed, fz, 0.0)[0] for fz in (8000.0, 16000.0)]
    assert sig[0] != pytest.approx(sig[1])
    for (du, _dv, _rk, _ra, kp, _ap, _sk, _sa), s in zip(out, sig):
        assert kp == pytest.approx(u / s)
        assert du == pytest.approx(-vsx - vx * u / s)


@pytest.mark.slow
def test_the_bench_at_20_mm_runs_in_both_models_and_they_agree():
    from offhighway.validation.run import validate

    veh = oh.load_vehicle()
    man = standard("comfort-bench", veh, amplitude=0.02)
    val = validate(veh, [man], None, kc=False, stability=False, progress=False, write=False)
    m = val.summary["maneuvers"]["comfort-bench"]
    assert m["status"] == "ok", m.get("errors")
    assert not m["failed_channels"], {c: m["channels"][c]["nrmse_pct"] for c in m["failed_channels"]}
    rt, mb = val.maneuvers[0].results["rt"], val.maneuvers[0].results["mb"]
    # held on its brakes the tractor does not creep on the shaking posts (a few mm in 60 s)
    for r in (rt, mb):
        assert abs(r["chassis.x"][-1] - r["chassis.x"][0]) < 0.01
    # the front longitudinal tyre force stays what the brake reaction needs: no burst
    rms = [float(np.sqrt(np.mean(r["tire_fl.fx"] ** 2))) for r in (rt, mb)]
    assert rms[0] == pytest.approx(rms[1], rel=0.25)

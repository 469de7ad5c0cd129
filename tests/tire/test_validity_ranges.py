"""The .tir validity ranges as input limits (MF-Tyre / MFeval rules) and how often runs hit them."""

from __future__ import annotations

import re

import numpy as np
import pytest

from offhighway.tire import Tire, mf52, mf_common
from offhighway.tire.kernel import mf_batch, mf_eval_flags
from offhighway.tire.limits import BITS, LIM_ALPHA, LIM_FZ_MAX, LIM_FZ_MIN, LIM_GAMMA, LIM_KAPPA, counts

from .helpers import FRONT, REAR

# the bundled front tyre's ranges: KPU +-1, ALP +-0.6 rad, CAM +-0.1 rad, FZ 1350 .. 33750 N
FZ = 13500.0


@pytest.fixture(scope="module")
def front():
    return Tire.from_tir(FRONT)


def _copy_with(tmp_path, replace: dict[str, str | None], src=FRONT, name="t.tir") -> Tire:
    """A copy of ``src`` with the lines ``KEY = ...`` of ``replace`` set to the new value (None:
    the line removed)."""
    text = src.read_text()
    for key, value in replace.items():
        pat = re.compile(rf"^{key}\s*=.*$", re.M)
        assert pat.search(text), key
        text = pat.sub("" if value is None else f"{key} = {value}", text)
    p = tmp_path / name
    p.write_text(text)
    return Tire.from_tir(p)


def _same(a, b):
    np.testing.assert_array_equal(np.asarray(a), np.asarray(b))


@pytest.mark.parametrize("point", ["scalar", "vector"])
def test_kappa_beyond_kpumax_equals_kpumax(front, point):
    wrap = (lambda v: v) if point == "scalar" else (lambda v: np.array([v]))
    at_max = front.steady_state(wrap(FZ), wrap(1.0), wrap(0.05), wrap(0.02), vx=8.0)
    for k in (1.2, 3.0):
        _same(front.steady_state(wrap(FZ), wrap(k), wrap(0.05), wrap(0.02), vx=8.0), at_max)
    at_min = front.steady_state(wrap(FZ), wrap(-1.0), wrap(0.05), 0.0)
    _same(front.steady_state(wrap(FZ), wrap(-1.7), wrap(0.05), 0.0), at_min)
    # the raw fit carries on beyond the range
    raw = front.steady_state(wrap(FZ), wrap(1.2), wrap(0.05), wrap(0.02), vx=8.0, limit_inputs=False)
    assert abs(float(np.ravel(raw[0])[0]) - float(np.ravel(at_max[0])[0])) > 1.0


@pytest.mark.parametrize("point", ["scalar", "vector"])
def test_fz_above_fzmax_equals_fzmax(front, point):
    wrap = (lambda v: v) if point == "scalar" else (lambda v: np.array([v, v]))
    at_max = front.steady_state(wrap(33750.0), wrap(0.1), wrap(0.1), wrap(0.03))
    _same(front.steady_state(wrap(45000.0), wrap(0.1), wrap(0.1), wrap(0.03)), at_max)
    raw = front.steady_state(wrap(45000.0), wrap(0.1), wrap(0.1), wrap(0.03), limit_inputs=False)
    for r, m in zip(raw[:2], at_max[:2]):
        assert np.all(np.abs(np.asarray(r) - np.asarray(m)) > 100.0)


def test_alpha_and_gamma_clipped(front):
    _same(front.steady_state(FZ, 0.0, 0.9, 0.0), front.steady_state(FZ, 0.0, 0.6, 0.0))
    _same(front.steady_state(FZ, 0.0, -1.2, 0.0), front.steady_state(FZ, 0.0, -0.6, 0.0))
    _same(front.steady_state(FZ, 0.02, 0.05, 0.3), front.steady_state(FZ, 0.02, 0.05, 0.1))
    _same(front.steady_state(FZ, 0.02, 0.05, -0.3), front.steady_state(FZ, 0.02, 0.05, -0.1))
    fy_raw = front.steady_state(FZ, 0.0, 0.0, 0.3, limit_inputs=False)[1]
    fy_lim = front.steady_state(FZ, 0.0, 0.0, 0.3)[1]
    # camber thrust PVY3 Fz gamma (the only camber term of the bundled file): 0.3 vs 0.1 rad
    assert float(fy_raw) == pytest.approx(3.0 * float(fy_lim), rel=1e-9)


def test_below_fzmin_only_the_aligning_moment_uses_fzmin(front):
    """0 < Fz < FZMIN: forces at the real load (they vanish with it); the trail at FZMIN.  The
    bundled file has no residual torque and no Fx moment arm, so in pure slip
    Mz = -t Fy0 with t proportional to the trail's load: Mz scales by FZMIN / Fz."""
    fz, fzmin = 500.0, 1350.0
    lim = front.steady_state(fz, 0.05, 0.08, 0.0, mode="pure")
    raw = front.steady_state(fz, 0.05, 0.08, 0.0, mode="pure", limit_inputs=False)
    _same(lim[0], raw[0])
    _same(lim[1], raw[1])
    assert float(lim[4]) == pytest.approx(float(raw[4]) * fzmin / fz, rel=1e-12)
    assert front.limited(fz, 0.05, 0.08)["fz_min"]


def test_lift_off_stays_zero_and_unflagged(front):
    for fz in (0.0, -100.0):
        assert all(float(v) == 0.0 for v in front.steady_state(fz, 3.0, 1.0, 0.5))
        assert not any(bool(v) for v in front.limited(fz, 3.0, 1.0, 0.5).values())
    p = front.pack()
    assert mf_eval_flags(p, 0.0, 3.0, 1.0, 0.5, 8.0, 1.0, 1)[5] == 0.0


def test_limited_names_each_input(front):
    lim = front.limited(
        [45000.0, 500.0, FZ, FZ, FZ, FZ],
        [0.0, 0.0, 1.5, 0.0, 0.0, 0.5],
        [0.0, 0.0, 0.0, -0.7, 0.0, 0.5],
        [0.0, 0.0, 0.0, 0.0, 0.2, 0.05],
    )
    assert set(lim) == set(BITS)
    expected = {
        "fz_max": [1, 0, 0, 0, 0, 0],
        "fz_min": [0, 1, 0, 0, 0, 0],
        "kappa": [0, 0, 1, 0, 0, 0],
        "alpha": [0, 0, 0, 1, 0, 0],
        "gamma": [0, 0, 0, 0, 1, 0],
    }
    for name, want in expected.items():
        np.testing.assert_array_equal(lim[name], np.array(want, dtype=bool), err_msg=name)


def test_ranges_belong_to_the_fitted_side(tmp_path):
    """A LEFT-fitted tyre on the right evaluates -F(-alpha): its ALPMIN/ALPMAX act on -alpha."""
    t = _copy_with(tmp_path, {"ALPMIN": "-0.3", "ALPMAX": "0.5"})
    # right side: alpha = +0.45 is -0.45 for the fit, below ALPMIN = -0.3 -> limited to alpha = +0.3
    _same(t.steady_state(FZ, 0.0, 0.45, 0.0, side="right"), t.steady_state(FZ, 0.0, 0.3, 0.0, side="right"))
    assert t.limited(FZ, 0.0, 0.45, side="right")["alpha"] and not t.limited(FZ, 0.0, 0.45, side="left")["alpha"]
    # and -0.45 on the right is +0.45 for the fit: inside
    assert not t.limited(FZ, 0.0, -0.45, side="right")["alpha"]
    _same(
        t.steady_state(FZ, 0.0, -0.45, 0.0, side="right"),
        t.steady_state(FZ, 0.0, -0.45, 0.0, side="right", limit_inputs=False),
    )


def test_a_range_the_file_omits_is_no_limit(tmp_path, front):
    t = _copy_with(tmp_path, {"KPUMIN": None, "KPUMAX": None, "FZMAX": None})
    assert t.ranges()["KPUMAX"] is None and t.ranges()["FZMAX"] is None
    for args in ((FZ, 1.5, 0.05, 0.0), (45000.0, 0.1, 0.05, 0.0)):
        _same(t.steady_state(*args), t.steady_state(*args, limit_inputs=False))
    # the ranges it still gives act
    _same(t.steady_state(FZ, 0.0, 0.9, 0.0), t.steady_state(FZ, 0.0, 0.6, 0.0))


def test_switch_on_the_tyre_and_with_limits(front):
    raw = front.with_limits(False)
    assert front.limit_inputs and not raw.limit_inputs
    _same(raw.steady_state(FZ, 1.5, 0.0, 0.0), front.steady_state(FZ, 1.5, 0.0, 0.0, limit_inputs=False))
    assert raw.pack()[pack_index("LIMIT")] == 0.0 and front.pack()[pack_index("LIMIT")] == 1.0
    assert front.pack(limit_inputs=False)[pack_index("LIMIT")] == 0.0


def pack_index(name):
    from offhighway.tire.coefficients import INDEX

    return INDEX[name]


@pytest.mark.parametrize("limit", [True, False])
@pytest.mark.parametrize("tir,side", [(FRONT, "left"), (FRONT, "right"), (REAR, "right")])
def test_numpy_and_kernel_agree(tir, side, limit):
    """Random points, a third of each input beyond its range: forces and masks agree."""
    t = Tire.from_tir(tir)
    rng = np.random.default_rng(7)
    n = 3000
    r = t.ranges()
    fz = rng.uniform(-0.1, 1.4, n) * r["FZMAX"]
    fz[:200] = rng.uniform(1.0, 0.99 * r["FZMIN"], 200)  # below FZMIN, still loaded
    kappa = rng.uniform(-1.5, 1.5, n)
    alpha = rng.uniform(-0.9, 0.9, n)
    gamma = rng.uniform(-0.15, 0.15, n)
    vx = rng.uniform(-2.0, 20.0, n)
    mu = rng.uniform(0.3, 1.2, n)
    mirror = t.mirrored(side)
    ref = mf52.forces(t.params, fz, kappa, alpha, gamma, vx=vx, mu=mu, combined=True, mirror=mirror, limit=limit)
    out = mf_batch(t.pack(side, limit_inputs=limit), fz, kappa, alpha, gamma, vx, mu, 1, np.zeros((n, 5)))
    scale = np.array([1.0, 1.0, t.unloaded_radius, t.unloaded_radius, t.unloaded_radius]) * t.fnomin
    for c in range(5):
        np.testing.assert_allclose(out[:, c], ref[c], rtol=1e-9, atol=1e-9 * scale[c])
    p = t.pack(side, limit_inputs=limit)
    masks = np.array([mf_eval_flags(p, *a, 1.0, 1)[5] for a in zip(fz, kappa, alpha, gamma, vx)])
    np.testing.assert_array_equal(masks.astype(int), mf_common.limit_flags(t.params, fz, kappa, alpha, gamma, mirror))
    for bit in (LIM_FZ_MAX, LIM_FZ_MIN, LIM_KAPPA, LIM_ALPHA, LIM_GAMMA):
        assert np.any(masks.astype(int) & bit)  # every limit was exercised


def test_counts_of_a_mask_history():
    m = np.array([0, LIM_KAPPA, LIM_KAPPA | LIM_ALPHA, LIM_FZ_MAX, 0], dtype=float)
    assert counts(m) == {"fz_max": 1, "fz_min": 0, "kappa": 2, "alpha": 1, "gamma": 0}


# ---------------------------------------------------------------- in a vehicle run


@pytest.fixture(scope="module")
def tractor():
    import offhighway as oh

    return oh.load_vehicle()


def test_rt_run_counts_are_zero_on_a_gentle_maneuver(tractor):
    from offhighway.maneuvers.standard import standard
    from offhighway.realtime import simulate_rt

    res = simulate_rt(tractor, standard("sine-steer", tractor))
    lim = res.meta["tire_limits"]
    assert lim["samples"] == res.t.size
    assert lim["applied"] == {"fl": True, "fr": True, "rl": True, "rr": True}
    assert all(n == 0 for wheel in lim["counts"].values() for n in wheel.values())


def test_rt_run_counts_a_narrow_slip_angle_range(tractor, tmp_path):
    """A front tyre valid only to 0.01 rad of slip angle: the moose test exceeds it on both front
    wheels (not on the rear ones); limited, the front side forces stay at their 0.01 rad value."""
    from offhighway.maneuvers.standard import standard
    from offhighway.realtime import simulate_rt

    narrow = _copy_with(tmp_path, {"ALPMIN": "-0.01", "ALPMAX": "0.01"}, name="narrow.tir")
    veh = tractor.with_changes({"tires.front": str(narrow.path)})
    man = standard("moose", veh)
    res = simulate_rt(veh, man)
    lim = res.meta["tire_limits"]
    for w in ("fl", "fr"):
        assert 0 < lim["counts"][w]["alpha"] < lim["samples"]
        assert lim["counts"][w]["kappa"] == 0
    assert lim["counts"]["rl"]["alpha"] == 0 and lim["counts"]["rr"]["alpha"] == 0
    # each sample's side force stays within what +-0.01 rad gives at its load and camber
    for w, side in (("fl", "left"), ("fr", "right")):
        fz, gamma = res[f"tire_{w}.fz"], res[f"tire_{w}.gamma"]
        cap = np.maximum(
            *(np.abs(narrow.steady_state(fz, 0.0, a, gamma, side=side, mode="pure")[1]) for a in (-0.01, 0.01))
        )
        assert np.all(np.abs(res[f"tire_{w}.fy"]) <= 1.001 * cap + 1.0), w
    # unlimited: the samples out of range are still counted, and the forces are the raw fit's
    raw = simulate_rt(veh, man, limit_inputs=False)
    lr = raw.meta["tire_limits"]
    assert lr["applied"]["fl"] is False and lr["counts"]["fl"]["alpha"] > 0
    assert np.abs(raw["tire_fl.fy"]).max() > 3.0 * np.abs(res["tire_fl.fy"]).max()


@pytest.mark.slow
def test_multibody_counts_like_the_rt_model(tractor, tmp_path):
    """The same narrow front tyre on the step steer: the multibody run counts the front slip
    angles out of range over about the same fraction of the run as the RT model."""
    from offhighway.maneuvers.standard import standard
    from offhighway.multibody import simulate_mb
    from offhighway.realtime import simulate_rt

    narrow = _copy_with(tmp_path, {"ALPMIN": "-0.01", "ALPMAX": "0.01"}, name="narrow.tir")
    veh = tractor.with_changes({"tires.front": str(narrow.path)})
    man = standard("step-steer", veh)
    mb = simulate_mb(veh, man, duration=2.0).meta["tire_limits"]
    rt = simulate_rt(veh, man, duration=2.0).meta["tire_limits"]
    assert mb["applied"] == rt["applied"] == {"fl": True, "fr": True, "rl": True, "rr": True}
    for w in ("fl", "fr"):
        f_mb, f_rt = (m["counts"][w]["alpha"] / m["samples"] for m in (mb, rt))
        assert 0.2 < f_mb < 1.0 and f_mb == pytest.approx(f_rt, abs=0.05)
    for w in ("rl", "rr"):
        assert mb["counts"][w] == {"fz_max": 0, "fz_min": 0, "kappa": 0, "alpha": 0, "gamma": 0}

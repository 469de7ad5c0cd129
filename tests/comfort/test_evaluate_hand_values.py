"""``comfort.evaluate`` (the seat evaluation) against hand values from ISO 2631-1's tables.

Inputs: pure sines, one per axis, at exact one-third-octave band centres f = 10^(k/10) Hz, where
ISO 2631-1:1997 Table 3 tabulates the weighting factors (x 1000):

* x: 1.000 Hz (band 0),  Wd = 1.011   (Wk there would be 0.482)
* y: 1.995 Hz (band 3),  Wd = 0.890   (Wk 0.531)
* z: 7.943 Hz (band 9),  Wk = 1.036   (Wd 0.253)

Hand values for a sine of amplitude A through a weighting of gain W (steady state, whole periods):
a_w = A W / sqrt(2); VDV = A W (3 T / 8)^(1/4) (the mean of sin^4 is 3/8); MTVV = a_w (bounded -2 %/+10 %) and crest factor sqrt(2)
(lower bound only): the weighting filter's start-up overshoot lifts the peak and the first running r.m.s.;
a_v = sqrt(sum (k_i a_wi)^2) (eq. 10, seated health k = 1.4, 1.4, 1); VDV total
(sum (k_i VDV_i)^4)^(1/4).  Tolerance 2 %: the table's three digits, the digital realisation of the
analog weighting (within 1.5 % of Table 3, ``test_weighting.py``) and the filter's start-up
transient (2 s of 60 s).  Wd instead of Wk on z changes a_w,z by -76 %.
"""

import numpy as np
import pytest

from offhighway.comfort import evaluate

FS = 400.0
T = 60.0
CASES = {"x": (10**0.0, 1.0, "Wd", 1.011), "y": (10**0.3, 0.5, "Wd", 0.890), "z": (10**0.9, 1.5, "Wk", 1.036)}
K = (1.4, 1.4, 1.0)


def _signals():
    t = np.arange(int(T * FS)) / FS
    return {ax: A * np.sin(2 * np.pi * f * t) for ax, (f, A, _, _) in CASES.items()}


def test_evaluate_per_axis_and_totals_against_iso_table_values():
    s = _signals()
    out = evaluate(s["x"], s["y"], s["z"], FS, k=K)
    aw, vd = {}, {}
    for ax, (_f, A, name, W) in CASES.items():
        aw[ax] = A * W / np.sqrt(2.0)
        vd[ax] = A * W * (3.0 * T / 8.0) ** 0.25
        assert out[ax]["rms"] == pytest.approx(aw[ax], rel=0.02), ax
        assert out[ax]["weighting"] == name
        assert out[ax]["vdv"] == pytest.approx(vd[ax], rel=0.02), ax
        # the 1 s running r.m.s. of a steady sine is a_w; the weighting filter's start-up overshoot
        # (first second) may raise the maximum a little (+5.5 % at 1 Hz here), never lower it
        assert 0.98 * aw[ax] <= out[ax]["mtvv"] <= 1.10 * aw[ax], ax
        assert out[ax]["crest_factor"] >= 0.98 * np.sqrt(2.0), ax  # the overshoot lifts the peak (up to +14 % here)
    a_v = np.sqrt(sum((k * aw[ax]) ** 2 for k, ax in zip(K, "xyz")))
    vdv_total = sum((k * vd[ax]) ** 4 for k, ax in zip(K, "xyz")) ** 0.25
    assert out["a_v"] == pytest.approx(a_v, rel=0.02)
    assert out["vdv_total"] == pytest.approx(vdv_total, rel=0.02)


def test_comfort_k_factors_are_applied():
    s = _signals()
    out = evaluate(s["x"], s["y"], s["z"], FS, k=(1.0, 1.0, 1.0))
    a_v = np.sqrt(sum((A * W / np.sqrt(2.0)) ** 2 for (_, A, _, W) in CASES.values()))
    assert out["a_v"] == pytest.approx(a_v, rel=0.02)

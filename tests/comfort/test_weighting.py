"""ISO 2631-1 weightings against the standard's tabulated values, and the metrics.

Independent values:
* ISO 2631-1:1997 Table 3 (weighting factors x 1000 at one-third-octave band
  centres, exact frequencies 10^(k/10) Hz) for Wk, Wd and Wf;
* ISO 8041 reference values at 100 rad/s (15.915 Hz): Wc 0.5145, Wd 0.1261,
  We 0.06287, Wj 1.019 (as quoted by the ZETLAB weighting-filter page, which cites ISO 8041);
* analytic results for sine signals (RMS = A |W(f)| / sqrt 2; VDV of a sine).
"""

import numpy as np
import pytest

from offhighway.comfort import (
    combine_axes,
    crest_factor,
    frequency_weighting,
    mtvv,
    running_rms,
    vdv,
    weight,
    weighted_rms,
)
from offhighway.errors import InvalidValueError

TABLE3 = {  # band number k (f = 10^(k/10) Hz) -> factor x 1000
    "Wk": {-10: 31.2, 0: 482, 3: 531, 6: 967, 7: 1039, 8: 1054, 9: 1036, 10: 988, 12: 768, 15: 405},
    "Wd": {-10: 62.4, -5: 530, -4: 713, 0: 1011, 3: 890, 6: 512, 9: 253, 12: 125},
    "Wf": {-10: 695, -8: 1006, -7: 992, -6: 854, -4: 384},
}


@pytest.mark.parametrize("name", sorted(TABLE3))
def test_table3_values(name):
    for k, val in TABLE3[name].items():
        f = 10 ** (k / 10)
        assert 1000 * frequency_weighting(name, f) == pytest.approx(val, rel=0.015), (name, f)


def test_iso8041_reference_values():
    f = 100 / (2 * np.pi)
    for name, val in (("Wc", 0.5145), ("Wd", 0.1261), ("We", 0.06287), ("Wj", 1.019)):
        assert frequency_weighting(name, f) == pytest.approx(val, rel=2e-3)


@pytest.mark.parametrize("f0", [0.8, 2.0, 5.0, 12.5])
def test_digital_filter_rms_of_sine(f0):
    fs = 500.0
    t = np.arange(0, 30, 1 / fs)
    a = 1.3 * np.sin(2 * np.pi * f0 * t)
    expect = 1.3 * frequency_weighting("Wk", f0) / np.sqrt(2)
    aw = weight(a, fs, "Wk")
    steady = aw[int(10 * fs) :]
    assert np.sqrt(np.mean(steady**2)) == pytest.approx(expect, rel=0.02)
    assert weighted_rms(a, fs, "Wk", method="fft") == pytest.approx(expect, rel=0.01)


def test_metrics_on_sine():
    fs, A = 400.0, 2.0
    t = np.arange(0, 20, 1 / fs)
    aw = A * np.sin(2 * np.pi * 4.0 * t)
    # VDV of a sine: (int A^4 sin^4)^(1/4) = A (3T/8)^(1/4)
    assert vdv(aw, fs) == pytest.approx(A * (3 * 20 / 8) ** 0.25, rel=1e-3)
    assert crest_factor(aw) == pytest.approx(np.sqrt(2), rel=1e-3)
    assert mtvv(aw, fs) == pytest.approx(A / np.sqrt(2), rel=1e-3)
    burst = np.where((t > 5) & (t < 6), aw, 0.0)
    assert mtvv(burst, fs) == pytest.approx(A / np.sqrt(2), rel=0.01)
    assert running_rms(burst, fs)[int(3 * fs)] == 0.0
    assert combine_axes(1.0, 1.0, 1.0) == pytest.approx(np.sqrt(1.4**2 * 2 + 1))


def test_bad_input():
    with pytest.raises(InvalidValueError, match="Wz"):
        frequency_weighting("Wz", 1.0)
    with pytest.raises(InvalidValueError, match="fs"):
        weighted_rms(np.ones(10), -1.0, "Wk")
    with pytest.raises(InvalidValueError, match="NaN"):
        weighted_rms(np.array([1.0, np.nan, 2.0]), 100.0, "Wk")

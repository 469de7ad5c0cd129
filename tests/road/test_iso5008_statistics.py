"""The synthetic ISO 5008 stand-in tracks against their documented construction statistics.

Documented (``road/iso5008.py`` docstring, ``docs/roads-maneuvers-comfort.md``, "ISO 5008 --
synthetic stand-in"): ISO 8608 displacement PSD Gd(n) = Gd(n0) (n / n0)^-w with w = 2, n0 = 0.1
cycles/m, Gd(n0) = 512e-6 m^3 (smooth, 100 m) and 4096e-6 m^3 (rough, 35 m); band 0.1-6.25
cycles/m; ordinates every 0.08 m; 0.5 m level taper at both ends; lowest point at 0; left and
right uncorrelated.

Hand values from that definition (not from the generator):

* variance = int_{0.1}^{6.25} Gd(n0) (n/n0)^-2 dn = Gd(n0) n0^2 (1/0.1 - 1/6.25):
  sigma = 7.10 mm (smooth), 20.07 mm (rough).  Checked on the untapered interior, 5 % (a finite
  track holds the spectrum as lines k/L, a Riemann sum of the integral: 2.5 % here at most);
* the PSD slope: a least-squares line through the log periodogram over 0.15-5 cycles/m, -2 +- 0.3
  (one realisation: every line has the nominal amplitude, the scatter is the periodogram's own);
* no content above 6.25 cycles/m: < 1 % of the variance above 7 cycles/m (the taper leaks a little);
* the documented statistics table (RMS, peak-to-peak, correlation) to its printed digits.
"""

import numpy as np
import pytest

from offhighway.road.iso5008 import iso5008, synthetic_profile

N0 = 0.1
DOC = {  # docs/roads-maneuvers-comfort.md, "Statistics of the bundled stand-ins"
    "smooth": dict(length=100.0, Gd=512e-6, rms=(7.3, 7.5), p2p=(52, 45), corr=-0.12),
    "rough": dict(length=35.0, Gd=4096e-6, rms=(20.9, 20.9), p2p=(113, 100), corr=0.25),
}


@pytest.mark.parametrize("kind", sorted(DOC))
def test_synthetic_track_statistics(kind):
    d = DOC[kind]
    x, zl, zr = synthetic_profile(kind)
    L = d["length"]
    assert x[0] == 0.0 and x[-1] == pytest.approx(L)
    assert np.diff(x) == pytest.approx(0.08, rel=0.01)
    assert min(zl.min(), zr.min()) == 0.0 and zl[0] == zl[-1] == zr[0] == zr[-1] == 0.0
    sigma = np.sqrt(d["Gd"] * N0**2 * (1 / 0.1 - 1 / 6.25))
    interior = (x >= 0.5) & (x <= L - 0.5)
    dx = x[1] - x[0]
    for z in (zl, zr):
        zi = z[interior] - z[interior].mean()
        assert zi.std() == pytest.approx(sigma, rel=0.05), kind
        P = np.abs(np.fft.rfft(zi)) ** 2
        n = np.fft.rfftfreq(zi.size, dx)
        band = (n >= 0.15) & (n <= 5.0)
        slope = np.polyfit(np.log(n[band]), np.log(P[band]), 1)[0]
        assert slope == pytest.approx(-2.0, abs=0.3), kind
        assert P[n > 7.0].sum() < 0.01 * P[1:].sum(), kind
    road = iso5008(kind)
    st = road.statistics()
    assert road.metadata["synthetic"] is True and "SYNTHETIC" in road.name
    for side, rms, p2p in zip(("left", "right"), d["rms"], d["p2p"]):
        assert 1000 * st[side]["rms"] == pytest.approx(rms, abs=0.05)
        assert 1000 * st[side]["peak_to_peak"] == pytest.approx(p2p, abs=0.5)
    assert st["left_right_correlation"] == pytest.approx(d["corr"], abs=0.005)
    assert abs(st["left_right_correlation"]) < 0.5  # uncorrelated tracks (one realisation)

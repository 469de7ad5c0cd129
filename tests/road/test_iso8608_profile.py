"""One ISO 8608 profile (``random_profile``): stations and heights pair up, the profile closes on
itself, and its variance is the PSD's integral over the band (Parseval, and the closed form)."""

import numpy as np
import pytest

from offhighway.road.iso8608 import N0, random_profile


@pytest.mark.parametrize("length, dx", [(10.0, 0.05), (200.0, 0.1), (101.0, 0.5)])
def test_one_height_per_station_and_a_closed_profile(length, dx):
    x, z = random_profile(length, dx, 64e-6, seed=3)
    assert x.shape == z.shape == (int(round(length / dx)) + 1,)
    assert x[0] == 0.0 and x[-1] == pytest.approx(length)
    assert z[-1] == z[0]
    assert np.all(np.isfinite(z))


def test_variance_is_the_psd_integral_over_the_band():
    """Each FFT line n_k in [n_min, n_max] is a cosine of amplitude sqrt(2 Gd(n_k) dn), so over
    the profile's period the variance is sum Gd(n_k) dn exactly; with w = 2 that Riemann sum is
    close to the integral Gd(n0) n0^2 (1/n_min - 1/n_max)."""
    length, dx, gd, n_min, n_max = 2000.0, 0.1, 256e-6, 0.05, 2.0
    x, z = random_profile(length, dx, gd, seed=11, n_min=n_min, n_max=n_max)
    dn = 1.0 / length
    n = np.arange(1, int(round(length / dx)) // 2) * dn
    band = n[(n >= n_min) & (n <= n_max)]
    parseval = float(np.sum(gd * (band / N0) ** -2.0 * dn))
    assert np.var(z[:-1]) == pytest.approx(parseval, rel=1e-9)
    closed_form = gd * N0**2 * (1.0 / n_min - 1.0 / n_max)
    assert np.var(z[:-1]) == pytest.approx(closed_form, rel=0.02)

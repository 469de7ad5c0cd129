"""MF 5.2 on third-party property files against a third-party evaluator (MFeval), not against our equations.

Reference values: ``tests/data/mfeval/mfeval_reference.csv``, steady-state Fx, Fy, Mx, My, Mz of the
two third-party PAC2002 files in ``shared/reference/tir/`` (read in place, never copied here) --
``MAN_5t_pacejka.tir`` (full coefficient set incl. every camber term: PHY3, PVY3, PVY4, PKY3, PDY3,
QBZ4, QDZ3, QDZ8, QHZ3, SSZ3/4) and ``335_65R22_5_G275MSA_60psi.tir`` -- over a grid of loads
(0.5-1.6 FNOMIN), longitudinal slip, slip angle and inclination (-0.06, 0, +0.04 rad), combined
slip, vx = 15 m/s.  They were computed with **MFeval** (Marco Furlan, MATLAB File Exchange 63618,
validated by its author against the TNO MF-Tyre solver; the copy in github.com/LHRIC/Vogel_SIM at
commit f65d838e, a 4.3.x release) run in GNU Octave 7.3 by ``generate_mfeval_reference.m`` beside
the CSV (that script says how, and the two settings it aligns: useMode 211 -- combined, no
alpha_star, no input clamping -- and FITTYP 6 = MF 5.2 with the MF-Tyre defaults for coefficients a
file omits).  So ours run with the validity-range limiting off (``limit_inputs=False``): the
Goodyear file's ranges (KPUMAX = 0, FZMIN = FNOMIN/2, ALPMAX = 0.2 rad) would clip most of the grid.

Tolerances:

* Fx, Fy everywhere, and Mz at kappa = 0 (pure cornering with camber): 1e-7 relative to the file's
  largest |value| -- the CSV holds 10 significant digits; our values agree to ~1e-10.  A flipped
  camber-thrust sign (SVy's PVY3/PVY4 term, or PHY3) moves Fy by several percent of Fz.
* Mz under combined slip: 5 % of the largest |Mz| of the file.  Published MF 5.2 variants differ
  here: MFeval uses alpha_eq = atan(sqrt(tan^2 alpha + (Kx/Ky)^2 kappa^2)) and Mzr without
  cos(alpha) (paper eqs A54-A56, 4.E75), we use the book's sqrt(alpha^2 + ...) (4.E77/78) with the
  cos(alpha) factor; the largest difference on this grid is 1.4 % (MAN) and 3.3 % (Goodyear) of
  max |Mz|, at kappa = -0.3 / 0.2 with alpha = 0.15-0.2.
* Mx, My: 1e-7 relative (Mx is zero for both files: QSX1-3 = 0; My is checked on the MAN file).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from offhighway.tire import Tire, mf_batch, pack_params

from .helpers import FEDA, MAN, ref_tir

CSV = Path(__file__).resolve().parents[1] / "data" / "mfeval" / "mfeval_reference.csv"
NAMES = ("Fx", "Fy", "Mx", "My", "Mz")


def _reference(name):
    rows = [r for r in csv.DictReader(CSV.open()) if r["file"] == name]
    assert len(rows) >= 100, name
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "file"}


def _ours(tire, ref, compiled):
    args = (ref["fz"], ref["kappa"], ref["alpha"], ref["gamma"])
    if not compiled:
        return dict(zip(NAMES, tire.steady_state(*args, vx=ref["vx"], mode="combined", limit_inputs=False)))
    n = len(ref["fz"])
    out = mf_batch(pack_params(tire, "left", limit_inputs=False), *args, ref["vx"], np.ones(n), 1, np.zeros((n, 5)))
    return dict(zip(NAMES, out.T))


@pytest.mark.parametrize("compiled", [False, True], ids=["numpy", "kernel"])
@pytest.mark.parametrize("name", [MAN, FEDA])
def test_forces_and_moments_match_mfeval(name, compiled):
    tire = Tire.from_tir(ref_tir(name))
    ref = _reference(name)
    ours = _ours(tire, ref, compiled)
    pure = ref["kappa"] == 0.0
    for ch in NAMES:
        scale = max(np.abs(ref[ch]).max(), 1.0)
        err = np.abs(ours[ch] - ref[ch])
        if ch == "Mz":
            assert err[pure].max() <= 1e-7 * scale, (ch, err[pure].max())
            assert err.max() <= 0.05 * scale, (ch, err.max() / scale)
        else:
            i = int(np.argmax(err))
            assert err[i] <= 1e-7 * scale, (ch, err[i], {k: ref[k][i] for k in ("fz", "kappa", "alpha", "gamma")})


@pytest.mark.parametrize("name", [MAN, FEDA])
def test_camber_thrust_against_mfeval(name):
    """Fy(gamma) - Fy(0) at zero slip angle and zero longitudinal slip, as MFeval gives it: the camber
    thrust alone (sign and size), 1e-7 of the largest camber thrust on the grid."""
    tire = Tire.from_tir(ref_tir(name))
    ref = _reference(name)
    sel = (ref["kappa"] == 0.0) & (ref["alpha"] == 0.0)
    fz, gamma, fy = ref["fz"][sel], ref["gamma"][sel], ref["Fy"][sel]
    fy0 = {f: fy[(fz == f) & (gamma == 0.0)][0] for f in np.unique(fz)}
    thrust_ref = np.array([y - fy0[f] for f, y in zip(fz, fy)])
    thrust = (
        tire.steady_state(fz, 0.0, 0.0, gamma, vx=15.0, mode="combined", limit_inputs=False)[1]
        - tire.steady_state(fz, 0.0, 0.0, 0.0, vx=15.0, mode="combined", limit_inputs=False)[1]
    )
    assert np.abs(thrust_ref).max() > 0.005 * fz.max()  # the grid holds a real camber thrust
    np.testing.assert_allclose(thrust, thrust_ref, rtol=0, atol=1e-7 * np.abs(thrust_ref).max() + 1e-6)

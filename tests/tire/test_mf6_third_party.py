"""A third-party MF 6.1 file: MFeval's sample ``MagicFormula61_Parameters.tir``.

The file is not stored in this repository (its copy states no licence; ``tests/data/tir/README.md``):
the tests run when it is placed in ``tests/data/tir/third_party/`` or ``shared/reference/tir/`` and
are skipped otherwise.  They check that it parses and evaluates finite over its validity ranges
(loads, slips, cambers and pressures, both mounting sides, pure and combined slip, numpy and the
compiled kernel), and compare the results with **MFeval**'s for the same file
(``tests/data/tir/mfeval/mfeval61_reference.csv``, made by ``generate_mfeval61_reference.m``: MFeval
4.3.x in GNU Octave, useMode 211 -- combined slip, no alpha_star, no input limiting -- at 220, 260
and 340 kPa, vx = 15 m/s).

Tolerances against MFeval: Fx, Fy, Mx, My 1e-9 of the largest |value| (the CSV has 12 significant
digits; measured ~3e-11); Mz at kappa = 0 1e-6 (measured 7e-8: MFeval's cos(alpha') carries its
1e-6 m/s speed epsilon); Mz under combined slip 2 % of max |Mz| (measured 0.74 %): MFeval uses the
paper's alpha_eq = atan(sqrt(tan^2 alpha + ...)) where this model uses the book's sqrt(alpha^2 + ...),
the same difference the MF 5.2 comparison (test_mf52_mfeval.py) documents.
"""

from __future__ import annotations

import csv
import itertools
from pathlib import Path

import numpy as np
import pytest

from offhighway.tire import Tire, mf_batch, pack_params

from .helpers import REFERENCE

NAME = "MagicFormula61_Parameters.tir"
HERE = Path(__file__).resolve().parents[1] / "data"
CSV = HERE / "tir" / "mfeval" / "mfeval61_reference.csv"
OUT = ("Fx", "Fy", "Mx", "My", "Mz")


def _path() -> Path:
    for folder in (HERE / "tir" / "third_party", REFERENCE / "tir"):
        if (folder / NAME).is_file():
            return folder / NAME
    pytest.skip(f"third-party MF 6.1 file {NAME} not present (see tests/data/tir/README.md)")


@pytest.fixture(scope="module")
def tire():
    return Tire.from_tir(_path())


def test_parses_as_mf61_with_its_pressure(tire):
    assert tire.mf_version == 61 and tire.pressure == 260000.0
    assert (tire.params["PRESMIN"], tire.params["PRESMAX"]) == (200000.0, 400000.0)


def test_finite_over_its_validity_ranges(tire):
    r = tire.ranges()
    fz = np.linspace(0.0, 1.2 * r["FZMAX"], 7)
    k = np.linspace(r["KPUMIN"], r["KPUMAX"], 9)
    a = np.linspace(r["ALPMIN"], r["ALPMAX"], 9)
    g = np.array([r["CAMMIN"], 0.0, r["CAMMAX"]])
    F, K, A, G = (x.ravel() for x in np.meshgrid(fz, k, a, g, indexing="ij"))
    for pres, side, mode in itertools.product((1.5e5, 2.0e5, 2.6e5, 4.0e5), ("left", "right"), ("pure", "combined")):
        t = tire.with_pressure(pres)
        ours = np.stack(t.steady_state(F, K, A, G, vx=16.6, side=side, mode=mode), -1)
        assert np.all(np.isfinite(ours)), (pres, side, mode)
        out = np.zeros((F.size, 5))
        mf_batch(pack_params(t, side), F, K, A, G, np.full(F.size, 16.6), np.ones(F.size), int(mode == "combined"), out)
        np.testing.assert_allclose(out, ours, rtol=1e-9, atol=1e-9 * t.fnomin)
        sk, sa = t.relaxation_lengths(fz)
        assert np.all(np.isfinite(sk)) and np.all(np.isfinite(sa))


def test_matches_mfeval(tire):
    rows = list(csv.DictReader(CSV.open()))
    assert len(rows) == 540 and {r["file"] for r in rows} == {NAME}
    ref = {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "file"}
    raw = tire.with_limits(False)  # MFeval ran without its limit checks
    ours = {n: np.zeros(len(rows)) for n in OUT}
    for pres in np.unique(ref["p"]):
        m = ref["p"] == pres
        out = raw.with_pressure(pres).steady_state(
            ref["fz"][m], ref["kappa"][m], ref["alpha"][m], ref["gamma"][m], vx=ref["vx"][m], mode="combined"
        )  # fitted side: no mirroring
        for n, o in zip(OUT, out):
            ours[n][m] = o
    for n in ("Fx", "Fy", "Mx", "My"):
        err = np.max(np.abs(ours[n] - ref[n])) / np.max(np.abs(ref[n]))
        assert err < 1e-9, (n, err)
    k0 = ref["kappa"] == 0.0
    mz_max = np.max(np.abs(ref["Mz"]))
    assert np.max(np.abs(ours["Mz"][k0] - ref["Mz"][k0])) / mz_max < 1e-6
    assert np.max(np.abs(ours["Mz"] - ref["Mz"])) / mz_max < 0.02

"""MF 6.1 on repository-owned property files against a third-party evaluator (MFeval), not against our equations.

Runs in CI: both the files and the reference values are stored here.

Reference values: ``tests/data/tir/mfeval/mfeval61_owned_reference.csv``, steady-state Fx, Fy, Mx,
My, Mz of

* ``tests/data/tir/mf61_front_540_65R28.tir`` (the MF 6.1 test file of the front tyre size) and
* ``tests/data/tir/mf61_allterms_540_65R28.tir`` (a copy of it with every steady-state coefficient
  non-zero: the camber terms of Mz QDZ3 = -0.5, QDZ4, QBZ4, QBZ5, QDZ8-QDZ11, the pressure terms
  PPX1-4, PPY1-5, PPZ1-2, PPMX1, QSY1-8, the combined-slip, shift and SSZ terms ...),

over loads 0.3 / 1.0 / 1.8 FNOMIN, kappa -0.15 ... 0.2, alpha -0.12 ... 0.2 rad, inclination -0.08,
0, +0.05 rad, inflation pressure 100 / 160 / 220 kPa (NOMPRES 160 kPa), vx = 15 m/s, combined slip:
540 rows a file.  They were computed with **MFeval** (Marco Furlan, MATLAB File Exchange 63618,
validated by its author against the TNO MF-Tyre solver; the copy in github.com/LHRIC/Vogel_SIM at
commit f65d838e, a 4.3.x release) in GNU Octave 7.3 by ``generate_mfeval61_owned_reference.m``
beside the CSV (its header says exactly how), useMode 211 (combined, no alpha_star, no input
limiting) -- so ours run with the validity-range limiting off, on the fitted (left) side.

Tolerances, relative to the file's largest |value| of the channel:

* Fx, Fy, Mx, My everywhere: 1e-9 (the CSV holds 15 significant digits; measured <= 2.3e-11).
* Mz at kappa = 0 (pure cornering with camber and pressure): 1e-6 (measured 6.4e-8; MFeval's
  cos(alpha') carries its 1e-6 m/s speed epsilon).
* Mz under combined slip: 5 % (measured 4.05 % front file, 3.76 % all-terms file, at kappa = 0.2,
  alpha = 0.2, 1.8 FNOMIN).  MFeval uses the paper's alpha_eq = atan(sqrt(tan^2 alpha + (Kxk/Kya')^2
  kappa^2)) (A54/A55), this model the book's sqrt(alpha^2 + ...) (4.E77/4.E78), the difference the
  MF 5.2 comparison (test_mf52_mfeval.py) documents.  ``test_mz_difference_is_the_alpha_eq_form``
  shows it is the only one: with the paper's form substituted (in a private copy of mf6.py) every
  Mz agrees to 1e-6 (measured 6.4e-8).

Dt's camber term: MFeval evaluates ``1 + QDZ3 gamma + QDZ4 gamma^2`` (paper eq. A60; its source
notes that the book's ``QDZ3 |gamma*|`` of 4.E43 did not match the TNO solver), as this model does;
``test_dt_camber_term_is_signed`` shows that the grid tells the two forms apart.
"""

from __future__ import annotations

import csv
import inspect
from pathlib import Path

import numpy as np
import pytest

from offhighway.tire import Tire, mf_batch, mf6, pack_params

DATA = Path(__file__).resolve().parents[1] / "data" / "tir"
CSV = DATA / "mfeval" / "mfeval61_owned_reference.csv"
FILES = ("mf61_front_540_65R28.tir", "mf61_allterms_540_65R28.tir")
NAMES = ("Fx", "Fy", "Mx", "My", "Mz")


def _reference(name):
    rows = [r for r in csv.DictReader(CSV.open()) if r["file"] == name]
    assert len(rows) == 540, name
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "file"}


def _tire(name):
    return Tire.from_tir(DATA / name).with_limits(False)  # MFeval ran without its limit checks


def _ours(tire, ref, compiled=False, forces=None):
    out = {n: np.zeros(ref["fz"].size) for n in NAMES}
    for pres in np.unique(ref["p"]):
        m = ref["p"] == pres
        t = tire.with_pressure(pres)
        args = (ref["fz"][m], ref["kappa"][m], ref["alpha"][m], ref["gamma"][m])
        if forces is not None:
            res = forces(t.params, *args, vx=ref["vx"][m], combined=True, limit=False, pressure=pres)
        elif compiled:
            n = int(m.sum())
            res = mf_batch(
                pack_params(t, "left", limit_inputs=False), *args, ref["vx"][m], np.ones(n), 1, np.zeros((n, 5))
            ).T
        else:
            res = t.steady_state(*args, vx=ref["vx"][m], mode="combined")  # fitted side: no mirroring
        for n, o in zip(NAMES, res):
            out[n][m] = o
    return out


def test_the_owned_files_exercise_every_term():
    t = Tire.from_tir(DATA / FILES[1])
    assert t.mf_version == 61
    for n in (
        "QDZ3",
        "QDZ4",
        "QBZ4",
        "QBZ5",
        "QDZ8",
        "QDZ9",
        "QDZ10",
        "QDZ11",
        "PPZ1",
        "PPZ2",
        "PPMX1",
        "PPX1",
        "PPX2",
        "PPX3",
        "PPX4",
        "PPY1",
        "PPY2",
        "PPY3",
        "PPY4",
        "PPY5",
        "QSY7",
        "QSY8",
    ):
        assert t.params[n] != 0.0, n
    ref = _reference(FILES[1])
    assert set(np.unique(ref["gamma"])) == {-0.08, 0.0, 0.05}
    assert len(np.unique(ref["p"])) == 3


@pytest.mark.parametrize("compiled", [False, True], ids=["numpy", "kernel"])
@pytest.mark.parametrize("name", FILES)
def test_forces_and_moments_match_mfeval(name, compiled):
    ref = _reference(name)
    ours = _ours(_tire(name), ref, compiled)
    pure = ref["kappa"] == 0.0
    for ch in NAMES:
        scale = np.abs(ref[ch]).max()
        err = np.abs(ours[ch] - ref[ch])
        if ch == "Mz":
            assert err[pure].max() <= 1e-6 * scale, (ch, err[pure].max() / scale)
            assert err.max() <= 0.05 * scale, (ch, err.max() / scale)
        else:
            i = int(np.argmax(err))
            at = {k: ref[k][i] for k in ("fz", "kappa", "alpha", "gamma", "p")}
            assert err[i] <= 1e-9 * scale, (ch, err[i] / scale, at)


@pytest.mark.parametrize("name", FILES)
def test_mz_difference_is_the_alpha_eq_form(name):
    """With the paper's alpha_eq (A54/A55) put in a private copy of mf6.forces, Mz agrees with MFeval
    everywhere: the combined-slip tolerance above covers that documented difference and nothing else."""
    src = inspect.getsource(mf6)
    paper = src.replace(
        "at_eq = np.sqrt(at**2 + r2) * np.sign(at)", "at_eq = np.arctan(np.sqrt(np.tan(at) ** 2 + r2)) * np.sign(at)"
    ).replace(
        "ar_eq = np.sqrt(ar**2 + r2) * np.sign(ar)", "ar_eq = np.arctan(np.sqrt(np.tan(ar) ** 2 + r2)) * np.sign(ar)"
    )
    assert paper.count("np.tan(") == src.count("np.tan(") + 2
    ns = {"__name__": "offhighway.tire._mf6_paper_alpha_eq", "__package__": "offhighway.tire"}
    exec(compile(paper, "<mf6 with paper alpha_eq>", "exec"), ns)
    ref = _reference(name)
    ours = _ours(_tire(name), ref, forces=ns["forces"])
    assert np.abs(ours["Mz"] - ref["Mz"]).max() <= 1e-6 * np.abs(ref["Mz"]).max()


def test_dt_camber_term_is_signed():
    """Dt = ... (1 + QDZ3 gamma + QDZ4 gamma^2) as MFeval (paper A60), not the book's QDZ3 |gamma|:
    for gamma < 0 the |gamma| form equals the signed one with -QDZ3, which MFeval's Mz rejects."""
    name = FILES[1]
    ref = _reference(name)
    sel = (ref["kappa"] == 0.0) & (ref["gamma"] < 0.0) & (ref["alpha"] != 0.0)
    ref = {k: v[sel] for k, v in ref.items()}
    tire = _tire(name)
    assert tire.params["QDZ3"] != 0.0
    signed = _ours(tire, ref)["Mz"]
    tire.params["QDZ3"] = -tire.params["QDZ3"]
    absolute = _ours(tire, ref)["Mz"]
    scale = np.abs(ref["Mz"]).max()
    assert np.abs(signed - ref["Mz"]).max() <= 1e-6 * scale
    assert np.abs(absolute - ref["Mz"]).max() >= 0.01 * scale

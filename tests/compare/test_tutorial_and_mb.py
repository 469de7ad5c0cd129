"""The tutorial runs as a plain script (quick mode) and does the ballast task; a comparison in both
models gives the multibody rows too, with the two models' KPIs close."""

from __future__ import annotations

import re
import runpy
from pathlib import Path

import pytest

TUTORIAL = Path(__file__).resolve().parents[2] / "examples" / "tutorial.py"


def test_tutorial_is_a_jupytext_percent_script():
    text = TUTORIAL.read_text()
    assert "format_name: percent" in text
    cells = re.findall(r"^# %%", text, re.M)
    assert len(cells) >= 8
    compile(text, str(TUTORIAL), "exec")


@pytest.mark.slow
def test_tutorial_runs_quick(tmp_path, monkeypatch):
    """About 30 s of CPU: 8 runs (4 of the multibody model) of 2 and 7.5 s."""
    monkeypatch.setenv("OFFHIGHWAY_TUTORIAL_QUICK", "1")
    monkeypatch.setenv("OFFHIGHWAY_TUTORIAL_OUT", str(tmp_path / "tut"))
    monkeypatch.chdir(tmp_path)
    ns = runpy.run_path(str(TUTORIAL), run_name="__main__")
    comp = ns["comp"]
    assert len(comp.runs) == 8 and not comp.failed
    out = tmp_path / "tut"
    for name in (
        "ballasted.toml",
        "moose_overlay.png",
        "rough_kpis.png",
        "compare/report.html",
        "compare/runs.mf4",
        "compare/kpis.csv",
        "compare/kpis.json",
    ):
        assert (out / name).is_file(), name
    # the ballast loads the front struts: the static pressure rises with the front axle load
    rough = list(comp.kpis)[0]
    for model in ("rt", "mb"):
        assert comp.value("ballasted", rough, model, "strut.peak_pressure") > comp.value(
            "hydro", rough, model, "strut.peak_pressure"
        )
    # the saved variant loads to the same vehicle
    import offhighway as oh
    from offhighway.vehicle.provenance import data_sha256

    saved = oh.load_vehicle(out / "ballasted.toml")
    assert oh.equilibrium(saved).total_mass == pytest.approx(oh.equilibrium(ns["ballasted"]).total_mass)
    assert data_sha256(saved.raw["added_masses"]) == data_sha256(ns["ballasted"].raw["added_masses"])


@pytest.mark.slow
def test_both_models_on_a_step_steer(tmp_path):
    """RT and MB rows of the same vehicle and maneuver; their peak roll and rear LTR agree within
    5 % (the validation's per-channel threshold, docs/validation.md)."""
    import offhighway as oh

    comp = oh.compare("hydro", "step-steer", models="both", duration=2.5, progress=False, out=tmp_path)
    assert [(r.model, r.ok) for r in comp.runs] == [("rt", True), ("mb", True)]
    rt, mb = comp.runs
    assert rt.kpis["roll.peak"] > 0.1
    for k in ("roll.peak", "ltr.peak_rear", "strut.peak_pressure"):
        assert rt.kpis[k] == pytest.approx(mb.kpis[k], rel=0.05), k
    from asammdf import MDF

    with MDF(str(tmp_path / "runs.mf4")) as mdf:
        assert len(mdf.groups) == 2

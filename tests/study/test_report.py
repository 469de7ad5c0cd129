"""The study report: a self-contained HTML page plus trials.csv, edge cases, headless Chromium."""

from __future__ import annotations

import base64
import csv
import io
import math
import re

import numpy as np
import pytest

from ..helpers.browser import NO_CHROMIUM, check_renders, chromium

from offhighway.result import Result
from offhighway.study.pareto import pareto_mask
from offhighway.study.report import (
    ReportData,
    TrialRow,
    is_feasible,
    knee_trial,
    pareto_trials,
    render_html,
    trials_csv,
    write_report,
)

VARIABLES = [
    {"name": "k_front", "low": 0.0, "high": 1.0, "log": False, "choices": None},
    {"name": "c_cab", "low": 0.1, "high": 10.0, "log": True, "choices": None},
    {"name": "tyre", "low": None, "high": None, "log": False, "choices": ["soft", "hard"]},
]
OBJECTIVES = [
    {"name": "seat_aw", "direction": "minimize", "unit": "m/s^2", "doc": "weighted seat r.m.s."},
    {"name": "dlc", "direction": "minimize", "unit": "-", "doc": "dynamic load coefficient"},
]
CONSTRAINTS = [{"name": "travel_margin", "unit": "m", "doc": "Suspension travel used.", "bound": 0.1, "sense": "<="}]
CHANNELS = ["seat.az", "tire_fl.fz", "chassis.roll"]
KEYS = ["field/iso5008-smooth", "road/bump"]


def _objectives(x1, x2, cat):
    lx = math.log10(x2)
    f1 = x1**2 + 0.2 * (lx - 0.3) ** 2 + (0.05 if cat == "hard" else 0.0)
    f2 = (1.0 - x1) ** 2 + 0.3 * (lx + 0.2) ** 2 + (0.0 if cat == "hard" else 0.03)
    g = 0.1 * (x1 - 0.85) + 0.02 * lx  # > 0 (violated) for large k_front
    return f1, f2, g


def _result(scale, t_end=2.0):
    t = np.linspace(0.0, t_end, 201)
    ch = {
        "seat.az": scale * np.sin(2 * np.pi * 1.5 * t),
        "tire_fl.fz": 12e3 + scale * 800 * np.cos(2 * np.pi * t),
        "chassis.roll": scale * 0.01 * np.sin(np.pi * t),
    }
    return Result(t, ch, {"seat.az": "m/s^2", "tire_fl.fz": "N", "chassis.roll": "rad"})


def _seat(scale):
    ax = {"weighting": "Wd", "rms": 0.2 * scale, "mtvv": 0.5 * scale, "vdv": 0.6 * scale, "crest_factor": 3.0}
    az = {"weighting": "Wk", "rms": 0.5 * scale, "mtvv": 1.1 * scale, "vdv": 1.4 * scale, "crest_factor": 3.2}
    return {
        "x": ax,
        "y": dict(ax, rms=0.15 * scale),
        "z": az,
        "a_v": 0.7 * scale,
        "vdv_total": 1.5 * scale,
        "k": [1.4, 1.4, 1.0],
    }


def _trials(n=40):
    rng = np.random.default_rng(7)
    rows = []
    for i in range(n):
        x1, x2 = float(rng.uniform(0, 1)), float(10 ** rng.uniform(-1, 1))
        cat = ["soft", "hard"][i % 2]
        params = {"k_front": x1, "c_cab": x2, "tyre": cat}
        if i in (5, 17, 29):
            rows.append(TrialRow(i, "FAIL", params, {}, {}, {}, failure="solver diverged at t = 1.2 s", duration_s=0.4))
        elif i == 23:
            rows.append(TrialRow(i, "FAIL", params, {}, {}, {}, failure="timeout after 600 s", duration_s=600.0))
        elif i == 38:
            rows.append(TrialRow(i, "RUNNING", params, {}, {}, {}))
        elif i == 39:
            rows.append(TrialRow(i, "PRUNED", params, {}, {}, {}, duration_s=1.0))
        else:
            f1, f2, g = _objectives(x1, x2, cat)
            if i == 11:
                f2 = float("nan")  # a complete trial with a NaN objective
            rows.append(
                TrialRow(
                    i,
                    "COMPLETE",
                    params,
                    {"seat_aw": f1, "dlc": f2},
                    {"travel_margin": g},
                    {f"{KEYS[0]}/seat_aw": f1, f"{KEYS[1]}/dlc": f2},
                    duration_s=2.0 + 0.01 * i,
                )
            )
    return rows


def _data(**over) -> ReportData:
    trials = over.pop("trials") if "trials" in over else _trials()
    f1, f2, g = _objectives(0.5, 1.0, "soft")
    baseline = TrialRow(
        -1,
        "COMPLETE",
        {"k_front": 0.5, "c_cab": 1.0, "tyre": "soft"},
        {"seat_aw": f1, "dlc": f2},
        {"travel_margin": g},
        {},
        duration_s=2.0,
    )
    front = [t for t in trials if t.state == "COMPLETE"][:2]
    kw = dict(
        title="Front axle suspension study",
        study_name="front-axle-1",
        storage="postgresql://designer:***@db.example/optuna",
        variables=VARIABLES,
        objectives=OBJECTIVES,
        constraints=CONSTRAINTS,
        trials=trials,
        baseline=baseline,
        importances={
            "seat_aw": {"k_front": 0.6, "c_cab": 0.3, "tyre": 0.1},
            "dlc": {"k_front": 0.5, "c_cab": 0.45, "tyre": 0.05},
        },
        histories={
            "baseline": {k: _result(1.0) for k in KEYS},
            **{f"trial {t.number}": {k: _result(0.7 + 0.1 * j) for k in KEYS} for j, t in enumerate(front)},
        },
        history_channels=CHANNELS,
        seat_values={
            "baseline": {k: _seat(1.0) for k in KEYS},
            **{f"trial {t.number}": {k: _seat(0.8) for k in KEYS} for t in front},
        },
        notes=["Synthetic study for the tests.", "Second note <with markup>."],
    )
    kw.update(over)
    return ReportData(**kw)


def _expected_front(data):
    comp = [t for t in data.trials if t.state == "COMPLETE" and is_feasible(t, [c["name"] for c in data.constraints])]
    v = np.array([[t.values.get(o["name"], np.nan) for o in data.objectives] for t in comp], dtype=float)
    mask = pareto_mask(v, [o["direction"] for o in data.objectives])
    return {t.number for t, m in zip(comp, mask) if m}


def _images(html):
    return re.findall(r"<img[^>]*\ssrc=\"([^\"]+)\"", html)


def _check_self_contained(html):
    assert html.startswith("<!DOCTYPE html>") and html.rstrip().endswith("</html>")
    assert not re.search(r"(src|href)\s*=\s*['\"]?(https?:|//|file:)", html, re.I)
    assert "<link" not in html and not re.search(r"<script[^>]+src", html, re.I)
    assert "@import" not in html and "url(" not in html
    import matplotlib.image as mpimg

    for s in _images(html):
        assert s.startswith("data:image/png;base64,")
        raw = base64.b64decode(s.split(",", 1)[1], validate=True)
        assert raw[:8] == b"\x89PNG\r\n\x1a\n"
        img = mpimg.imread(io.BytesIO(raw), format="png")
        assert img.shape[0] > 100 and img.shape[1] > 100 and float(np.std(img)) > 0.01


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    data = _data()
    out = tmp_path_factory.mktemp("study")
    path = write_report(data, out)
    return data, out, path, path.read_text(encoding="utf-8")


def test_write_report_files_and_no_temp_left(written):
    data, out, path, html = written
    assert path == out / "report.html"
    assert sorted(p.name for p in out.iterdir()) == ["report.html", "trials.csv"]
    _check_self_contained(html)
    # pareto pairs (1) + parallel (1) + importances (1) + one constraint (1) + one per history key (2)
    # + the spectra of each history key (2)
    assert len(_images(html)) == 8


def test_summary(written):
    data, _, _, html = written
    summary = html.split("id=summary", 1)[1].split("id=setup", 1)[0]
    assert "<td class=l>COMPLETE</td><td>34</td>" in summary
    assert "<td class=l>FAIL</td><td>4</td>" in summary
    assert "<td class=l>RUNNING</td><td>1</td>" in summary and "<td class=l>PRUNED</td><td>1</td>" in summary
    nfeas = sum(is_feasible(t, ["travel_margin"]) for t in data.trials if t.state == "COMPLETE")
    assert 0 < nfeas < 34
    assert f"<td class=l>complete and feasible</td><td>{nfeas}</td>" in summary
    assert f"<td class=l>Pareto set</td><td>{len(_expected_front(data))}</td>" in summary
    assert re.search(r"solver diverged at t = 1\.2 s</td><td>3</td><td class=l>5, 17, 29<", summary)
    assert re.search(r"timeout after 600 s</td><td>1</td><td class=l>23<", summary)


def test_pareto_table_has_every_pareto_design_and_the_baseline_first(written):
    data, _, _, html = written
    expected = _expected_front(data)
    assert len(expected) >= 3
    assert {t.number for t in pareto_trials(data)} == expected
    assert 11 not in expected  # the NaN objective never enters the front
    table = re.search(r"<table id=pareto-table>(.*?)</table>", html, re.S).group(1)
    rows = re.findall(r"<tr class='([^']*)'><td class=l>([^<]+)</td>", table)
    assert rows[0] == ("base", "baseline")
    numbers = [int(re.match(r"trial (\d+)", lab).group(1)) for _, lab in rows[1:]]
    assert set(numbers) == expected and len(numbers) == len(expected)
    knee = knee_trial(data)
    assert knee.number in expected
    assert f"trial {knee.number} (knee)" in table
    assert "knee point is <b>trial" in html


def test_sections_present(written):
    _, _, _, html = written
    for anchor in (
        "summary",
        "setup",
        "front",
        "parallel",
        "importance",
        "constraints",
        "histories",
        "seat",
        "trials",
        "notes",
        "defs",
    ):
        assert f"id={anchor}>" in html, anchor
    for text in (
        "Pareto designs",
        "Parallel coordinates",
        "Parameter importances",
        "Constraint boundaries",
        "field/iso5008-smooth",
        "road/bump",
        "ISO 2631 seat values",
        "a_v [m/s^2]",
        "VDV total",
        "Second note &lt;with markup&gt;.",
        "postgresql://designer:***@db.example/optuna",
        "Knee point",
    ):
        assert text in html, text
    seat = html.split("id=seat>", 1)[1].split("id=trials>", 1)[0]
    assert "<td>-20.0</td>" not in seat and "-20.0" in seat  # 0.8 x baseline: -20 % everywhere
    assert "<script>" in html and "data-images-decoded" in html


def test_trials_csv_round_trip(written):
    data, out, _, _ = written
    rows = list(csv.DictReader(io.StringIO((out / "trials.csv").read_text(encoding="utf-8"))))
    assert len(rows) == len(data.trials)
    assert list(rows[0]) == [
        "number",
        "state",
        "k_front",
        "c_cab",
        "tyre",
        "seat_aw [m/s^2]",
        "dlc [-]",
        "travel_margin [m]",
        "travel_margin margin to <= 0.1 [m]",
        "feasible",
        "failure",
        "duration [s]",
    ]
    by_num = {int(r["number"]): r for r in rows}
    for t in data.trials:
        r = by_num[t.number]
        assert r["state"] == t.state
        assert float(r["k_front"]) == t.params["k_front"] and float(r["c_cab"]) == t.params["c_cab"]
        assert r["tyre"] == t.params["tyre"]
        assert r["failure"] == t.failure
        if t.state == "COMPLETE":
            assert float(r["seat_aw [m/s^2]"]) == t.values["seat_aw"]
            if t.number == 11:
                assert math.isnan(float(r["dlc [-]"]))
            else:
                assert float(r["dlc [-]"]) == t.values["dlc"]
            # the quantity itself (g = x - upper, so x = g + 0.1) and its margin -g
            assert float(r["travel_margin [m]"]) == pytest.approx(t.constraints["travel_margin"] + 0.1, abs=1e-15)
            assert float(r["travel_margin margin to <= 0.1 [m]"]) == -t.constraints["travel_margin"]
            assert r["feasible"] == ("true" if t.constraints["travel_margin"] <= 0 else "false")
        else:
            assert r["seat_aw [m/s^2]"] == "" and r["feasible"] == ""
        if math.isnan(t.duration_s):
            assert math.isnan(float(r["duration [s]"]))
        else:
            assert float(r["duration [s]"]) == t.duration_s
    assert trials_csv(data) == (out / "trials.csv").read_text(encoding="utf-8")


def test_rewrite_replaces_atomically(tmp_path):
    data = _data(importances={}, histories={}, seat_values={})
    (tmp_path / "report.html").write_text("old")
    write_report(data, tmp_path)
    write_report(data, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.html", "trials.csv"]
    assert (tmp_path / "report.html").read_text().startswith("<!DOCTYPE html>")


def test_failed_write_leaves_no_temp_files(tmp_path, monkeypatch):
    import offhighway.fileio as fileio

    def boom(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(fileio.os, "replace", boom)
    with pytest.raises(OSError):
        write_report(_data(importances={}, histories={}, seat_values={}), tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_zero_complete_trials(tmp_path):
    trials = [
        TrialRow(0, "FAIL", {"k_front": 0.1, "c_cab": 1.0, "tyre": "soft"}, {}, {}, {}, failure="boom"),
        TrialRow(1, "RUNNING", {"k_front": 0.2}, {}, {}, {}),
    ]
    data = _data(trials=trials)
    html = write_report(data, tmp_path).read_text()
    _check_self_contained(html)
    assert "No trial has completed" in html and "No complete trials" in html
    assert "<td class=l>Pareto set</td><td>0</td>" in html
    rows = list(csv.DictReader(io.StringIO((tmp_path / "trials.csv").read_text())))
    assert [r["number"] for r in rows] == ["0", "1"] and rows[0]["failure"] == "boom"
    data = _data(trials=[], baseline=None, histories={}, seat_values={})  # not even a trial
    assert "No trial has completed" in render_html(data)


def test_single_objective(tmp_path):
    trials = _trials()
    for t in trials:
        t.values.pop("dlc", None)
    data = _data(trials=trials, objectives=OBJECTIVES[:1], importances={"seat_aw": {"k_front": 1.0}})
    html = render_html(data)
    _check_self_contained(html)
    assert "Objective history" in html and "Best design" in html
    best = min(
        (t for t in trials if t.state == "COMPLETE" and t.constraints["travel_margin"] <= 0),
        key=lambda t: t.values["seat_aw"],
    )
    assert f"trial {best.number} (best)" in html
    assert "best design is <b>trial" in html
    assert [t.number for t in pareto_trials(data)] == [best.number]


def test_no_constraints_no_baseline_nan_and_maximize():
    trials = _trials()
    for t in trials:
        t.constraints.clear()
        if t.number == 3:
            t.values["seat_aw"] = float("inf")
    objectives = [OBJECTIVES[0], dict(OBJECTIVES[1], direction="maximize")]
    data = _data(
        trials=trials,
        constraints=[],
        baseline=None,
        importances={},
        objectives=objectives,
        histories={"trial 0": {KEYS[0]: _result(1.0)}},
        seat_values={"trial 0": {KEYS[0]: _seat(1.0)}},
        notes=[],
    )
    html = render_html(data)
    _check_self_contained(html)
    assert "no constraints" in html and "No baseline evaluation" in html and "No baseline seat values" in html
    assert "id=constraints>" not in html and "id=importance>" not in html and "id=notes>" not in html
    expected = _expected_front(data)
    assert {t.number for t in pareto_trials(data)} == expected and 3 not in expected
    assert len(_images(html)) == 4  # pairs, parallel, one history, its spectra


def test_three_objectives_categorical_only_and_missing_channels():
    trials = _trials(20)
    for t in trials:
        if t.state == "COMPLETE":
            t.values["third"] = t.params["k_front"] * 2
    objectives = OBJECTIVES + [{"name": "third", "direction": "maximize", "unit": "", "doc": ""}]
    data = _data(
        trials=trials,
        objectives=objectives,
        variables=[VARIABLES[2]],
        importances={},
        history_channels=CHANNELS + ["not.there"],
    )
    html = render_html(data)
    _check_self_contained(html)
    assert "Not recorded: not.there" in html
    # 3 pairs in one figure, parallel, constraint, 2 histories, their 2 spectra
    assert len(_images(html)) == 7


def test_degenerate_constraint_geometry():
    # every trial on one line in the variable plane: the contour gives up, the points still show
    trials = _trials(15)
    for t in trials:
        t.params["c_cab"] = 1.0
    html = render_html(_data(trials=trials, importances={}))
    _check_self_contained(html)


@pytest.mark.skipif(chromium() is None, reason=NO_CHROMIUM)
def test_renders_in_headless_chromium(written, tmp_path):
    # the top of this page is mostly tables and text: fewer dark pixels than the validation report's
    _, _, path, html = written
    check_renders(path, tmp_path, len(_images(html)), min_non_white=0.02)

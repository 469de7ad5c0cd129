"""A comparison's files: the CSV and JSON table read back (units in the names), the MDF4 file read
back with asammdf (a channel group per run, each run's channels bit for bit), the HTML report in
headless Chromium (a row per run, a KPI table per maneuver, no NaN text)."""

from __future__ import annotations

import csv
import json
import re

import numpy as np
import pytest

from offhighway.compare.report import n_images

from .conftest import MANEUVERS, VEHICLES

N_RUNS = len(VEHICLES) * len(MANEUVERS)


def test_the_four_files_are_written(written):
    assert sorted(p.name for p in written.iterdir()) == ["kpis.csv", "kpis.json", "report.html", "runs.mf4"]


def test_csv_has_units_in_its_header_and_the_runs_values(rt_comp, written):
    with open(written / "kpis.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == N_RUNS
    assert "roll.peak [deg]" in rows[0] and "strut.peak_pressure [Pa]" in rows[0] and "t_start [s]" in rows[0]
    for row, run in zip(rows, rt_comp.runs):
        assert (row["vehicle"], row["maneuver"], row["model"], row["status"]) == (
            run.vehicle,
            run.maneuver,
            run.model,
            "ok",
        )
        assert float(row["roll.peak [deg]"]) == pytest.approx(run.kpis["roll.peak"], rel=1e-9)
    # a KPI not applicable (no strut on the default tractor) is an empty cell
    plain = [r for r in rows if r["vehicle"] == "default"]
    assert plain and all(r["strut.peak_pressure [Pa]"] == "" for r in plain)


def test_csv_reads_with_plain_pandas(written):
    pd = pytest.importorskip("pandas")
    df = pd.read_csv(written / "kpis.csv")
    assert len(df) == N_RUNS and "roll.peak [deg]" in df.columns


def test_json_keys_carry_units_and_no_nan(rt_comp, written):
    text = (written / "kpis.json").read_text()
    doc = json.loads(text, parse_constant=lambda c: pytest.fail(f"non-JSON constant {c}"))
    assert doc["schema"] == "offhighway.compare/1" and len(doc["rows"]) == N_RUNS
    keys = {c["key"]: c for c in doc["columns"]}
    assert keys["roll.peak_deg"]["unit"] == "deg" and keys["strut.peak_pressure_pa"]["unit"] == "Pa"
    assert keys["roll.gradient_deg_per_m_per_s2"]["unit"] == "deg/(m/s^2)"
    row = next(r for r in doc["rows"] if r["vehicle"] == "default" and r["maneuver"].startswith("bump"))
    assert row["strut.peak_pressure_pa"] is None and "strut.peak_pressure_pa" in row["not_applicable"]
    assert doc == rt_comp.to_json() | {"rows": doc["rows"]}


def test_mdf4_has_one_group_per_run(rt_comp, written):
    from asammdf import MDF

    from offhighway.mdf import read_mdf

    path = written / "runs.mf4"
    with MDF(str(path)) as mdf:
        assert len(mdf.groups) == N_RUNS
        comments = [str(g.channel_group.comment) for g in mdf.groups]
    for i, (run, comment) in enumerate(zip(rt_comp.runs, comments)):
        assert f"run {i}:" in comment and run.vehicle in comment and run.maneuver in comment
        back = read_mdf(path, group=i)
        assert np.array_equal(back.t, run.result.t)
        assert np.array_equal(back["chassis.roll"], run.result["chassis.roll"])
        assert back.units["chassis.roll"] == "rad"
        assert back.meta["runs"][i]["group"] == i and back.meta["runs"][i]["model"] == run.model


def test_report_renders_in_chromium_with_a_row_per_run(rt_comp, written, tmp_path):
    from ..helpers.browser import NO_CHROMIUM, check_renders, chromium

    if chromium() is None:
        pytest.skip(NO_CHROMIUM)
    page = written / "report.html"
    check_renders(page, tmp_path, n_images(rt_comp), min_non_white=0.02)
    import subprocess

    from ..helpers.browser import CHROMIUM_FLAGS

    dom = subprocess.run(
        [chromium(), *CHROMIUM_FLAGS, f"--user-data-dir={tmp_path / 'p2'}", "--dump-dom", page.resolve().as_uri()],
        capture_output=True,
        text=True,
        timeout=120,
    ).stdout
    runs_table = re.search(r"<table class=\"runs\">(.*?)</table>", dom, re.S).group(1)
    assert runs_table.count("<tr") == 1 + N_RUNS  # the header and a row per run
    assert dom.count('<table class="kpis"') == len(MANEUVERS)
    text = re.sub(r"<[^>]+>", " ", re.sub(r"<(script|style)\b.*?</\1>", " ", dom, flags=re.S))
    text = re.sub(r"data:image/png;base64,\S+", " ", text)
    assert not re.search(r"\bnan\b", text, re.I)
    assert "n/a" in text  # the default tractor's strut pressure
    assert "bar" in text and "deg" in text  # display units shown

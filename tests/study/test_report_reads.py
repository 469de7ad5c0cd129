"""The study report reads right: constraints as the physical quantity with its bound and margin,
variables with units, engineering display units on the page and SI in trials.csv, spectra,
the significance note, legible figures, and the frames of a study; checked on a tiny version of
the bundled example study in headless Chromium."""

from __future__ import annotations

import math
import re
import subprocess
import tomllib
from html.parser import HTMLParser
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from ..helpers.browser import CHROMIUM_FLAGS, NO_CHROMIUM, check_renders, chromium

from offhighway.errors import UnitError
from offhighway.result import Result
from offhighway.study.report import (
    ReportData,
    TrialRow,
    displayed,
    margin,
    psd,
    quantity,
    render_html,
    significance_notes,
    trials_csv,
)

ROOT = Path(__file__).resolve().parents[2]

PRESSURE = {
    "name": "strut pressure",
    "unit": "Pa",
    "doc": "",
    "lower": None,
    "upper": 2.0e7,
    "bound": 2.0e7,
    "sense": "<=",
}
LIFT = {"name": "wheel load", "unit": "-", "doc": "", "lower": 0.3, "upper": None, "bound": 0.3, "sense": ">="}
RANGE = {"name": "travel", "unit": "m", "doc": "", "lower": 0.01, "upper": 0.05}
VARS = [
    {"name": "precharge", "low": 1.5e6, "high": 2.8e6, "log": False, "choices": None, "unit": "Pa"},
    {"name": "gas volume", "low": 1e-3, "high": 3e-3, "log": True, "choices": None, "unit": "m^3"},
    {"name": "bump orifice", "low": 2e-5, "high": 9e-5, "log": True, "choices": None, "unit": "m^2"},
]
OBJS = [
    {"name": "seat a_v", "direction": "minimize", "unit": "m/s^2", "doc": ""},
    {"name": "roll", "direction": "minimize", "unit": "rad", "doc": ""},
]


def _row(n, p, v, q, state="COMPLETE"):
    """A trial with the quantities ``q`` (name -> value) and the solver's constraint values."""
    cons = {"strut pressure": q["strut pressure"] - 2.0e7, "wheel load": 0.3 - q["wheel load"]}
    return TrialRow(
        n,
        state,
        {"precharge": p, "gas volume": v, "bump orifice": 4.5e-5},
        {"seat a_v": 1.6 + 0.01 * n, "roll": 0.05 - 0.001 * n},
        cons,
        {},
        quantities=dict(q),
    )


def _data(**over):
    rows = [
        _row(0, 2.0e6, 1.4e-3, {"strut pressure": 1.2e7, "wheel load": 0.42}),
        _row(1, 2.5e6, 2.0e-3, {"strut pressure": 2.3e7, "wheel load": 0.31}),  # over the pressure bound
        _row(2, 1.7e6, 2.6e-3, {"strut pressure": 0.9e7, "wheel load": 0.25}),
    ]  # a wheel near lifting
    kw = dict(
        title="t",
        study_name="s",
        storage="sqlite:///x.db",
        variables=VARS,
        objectives=OBJS,
        constraints=[PRESSURE, LIFT],
        trials=rows,
        baseline=_row(-1, 2.5e6, 1.4e-3, {"strut pressure": 1.5e7, "wheel load": 0.40}),
        importances={},
        histories={},
        history_channels=[],
        seat_values={},
        notes=[],
    )
    kw.update(over)
    return ReportData(**kw)


# ------------------------------------------------------------------------------ quantities


def test_quantity_and_margin_from_stored_values_and_from_one_bound():
    stored = TrialRow(0, "COMPLETE", {}, {}, {"wheel load": 0.3 - 0.42}, {}, quantities={"wheel load": 0.42})
    assert quantity(stored, LIFT) == 0.42 and margin(stored, LIFT) == pytest.approx(0.12)
    # without stored quantities: x = upper + g, x = lower - g (g = x - upper, g = lower - x)
    bare = TrialRow(0, "COMPLETE", {}, {}, {"strut pressure": -8.0e6, "wheel load": -0.12}, {})
    assert quantity(bare, PRESSURE) == 1.2e7 and margin(bare, PRESSURE) == 8.0e6
    assert quantity(bare, LIFT) == pytest.approx(0.42)
    # two bounds: only a stored quantity tells the value; the margin is the nearer bound's distance
    both = TrialRow(0, "COMPLETE", {}, {}, {}, {}, quantities={"travel": 0.028})
    assert quantity(both, RANGE) == 0.028 and margin(both, RANGE) == pytest.approx(0.018)
    assert math.isnan(quantity(TrialRow(0, "COMPLETE", {}, {}, {"travel": -0.018}, {}), RANGE))
    on = TrialRow(0, "COMPLETE", {}, {}, {"strut pressure": 0.0}, {})
    assert str(margin(on, PRESSURE)) == "0.0"  # never "-0.0"


def test_trials_csv_holds_the_quantity_and_its_margin_in_si():
    import csv
    import io

    rows = list(csv.DictReader(io.StringIO(trials_csv(_data()))))
    assert [float(r["strut pressure [Pa]"]) for r in rows] == [1.2e7, 2.3e7, 0.9e7]
    assert [float(r["strut pressure margin to <= 2e+07 [Pa]"]) for r in rows] == [8.0e6, -3.0e6, 1.1e7]
    assert [float(r["wheel load [-]"]) for r in rows] == [0.42, 0.31, 0.25]
    assert [r["feasible"] for r in rows] == ["true", "false", "false"]
    assert [float(r["precharge [Pa]"]) for r in rows] == [2.0e6, 2.5e6, 1.7e6]
    assert "gas volume [m^3]" in rows[0] and "bump orifice [m^2]" in rows[0]


def test_page_shows_bar_l_mm2_and_the_files_keep_si():
    data = _data()
    shown = displayed(data)  # DISPLAY_UNITS
    v = {d["name"]: d for d in shown.variables}
    assert v["precharge"]["unit"] == "bar" and v["precharge"]["low"] == pytest.approx(15.0)  # 1 bar = 1e5 Pa
    assert v["gas volume"]["unit"] == "l" and v["gas volume"]["high"] == pytest.approx(3.0)  # 1 l = 1e-3 m^3
    assert v["bump orifice"]["unit"] == "mm^2" and v["bump orifice"]["low"] == pytest.approx(20.0)
    t0 = shown.trials[0]
    assert t0.params["precharge"] == pytest.approx(20.0) and t0.params["gas volume"] == pytest.approx(1.4)
    assert t0.params["bump orifice"] == pytest.approx(45.0)
    assert quantity(t0, shown.constraints[0]) == pytest.approx(120.0) and shown.constraints[0]["unit"] == "bar"
    assert margin(t0, shown.constraints[0]) == pytest.approx(80.0)  # 200 bar - 120 bar
    assert shown.objectives[1]["unit"] == "deg" and t0.values["roll"] == pytest.approx(math.degrees(0.05))
    assert shown.objectives[0]["unit"] == "m/s^2" and t0.values["seat a_v"] == 1.6  # no entry: as it is
    assert data.trials[0].params["precharge"] == 2.0e6  # the data itself is untouched
    assert displayed(data, {}) is data
    assert displayed(data, {"Pa": "MPa"}).trials[0].params["precharge"] == pytest.approx(2.0)
    with pytest.raises(UnitError, match="Pa"):
        displayed(data, {"Pa": "mm"})
    with pytest.raises(UnitError):
        displayed(data, {"Pa": "furlong"})


def test_variable_units_come_from_the_vehicle_file_and_the_strut_table():
    import offhighway as oh
    from offhighway.study.outputs import variable_unit
    from offhighway.study.spec import Variable

    hyd = oh.load_vehicle("hydro")

    def unit(path, veh=hyd):
        return variable_unit(veh, Variable(name=path, path=path, low=0.0, high=1.0))

    assert unit("front_suspension.strut.precharge_pressure") == "Pa"
    assert unit("front_suspension.strut.accumulator_volume") == "m^3"
    assert unit("front_suspension.strut.piston_orifice.bump_area") == "m^2"
    assert unit("front_suspension.strut.piston_orifice.bump_cracking_pressure") == "Pa"
    assert unit("front_suspension.hardpoints.R1.z") == "m"
    assert unit("tire.front.LMUY") == "-"
    assert unit("front_suspension.end_stops.stiffness") == "N/m"
    # a file in mm and kN gives its keys in those units (the strut's table stays SI)
    mm = SimpleNamespace(raw={"units": {"length": "mm", "force": "kN"}})
    assert unit("front_suspension.end_stops.stiffness", mm) == "kN/mm"
    assert unit("front_suspension.hardpoints.R1.z", mm) == "mm"
    assert unit("front_suspension.strut.precharge_pressure", mm) == "Pa"


# ------------------------------------------------------------------------------ page pieces


def test_significance_note_when_the_front_barely_moves_an_objective():
    data = _data()
    front = [
        _row(5, 2e6, 1e-3, {"strut pressure": 1e7, "wheel load": 0.4}),
        _row(6, 2e6, 1e-3, {"strut pressure": 1e7, "wheel load": 0.4}),
    ]
    front[0].values = {"seat a_v": 1.600, "roll": 0.040}
    front[1].values = {"seat a_v": 1.6048, "roll": 0.050}  # 0.3 % of 1.6; 20 % of 0.05
    data.baseline.values = {"seat a_v": 1.6, "roll": 0.05}
    notes = significance_notes(data, front)
    assert len(notes) == 1 and "seat a_v by 0.3 %" in notes[0] and "within the noise" in notes[0]
    front[1].values["seat a_v"] = 1.70  # 6 %: a real trade-off
    assert significance_notes(data, front) == []
    data.objectives = OBJS[:1]  # one objective: best against baseline
    notes = significance_notes(data, [TrialRow(7, "COMPLETE", {}, {"seat a_v": 1.6048}, {}, {})])
    assert len(notes) == 1 and "changes seat a_v by 0.3 %" in notes[0]


def test_psd_integrates_to_the_variance_and_peaks_at_the_tone():
    fs, a, f0 = 100.0, 0.7, 2.5
    t = np.arange(0.0, 60.0, 1.0 / fs)
    y = a * np.sin(2 * np.pi * f0 * t) + 3.0  # the mean is removed
    f, p = psd(t, y)
    assert f[np.argmax(p)] == pytest.approx(f0, abs=f[1] - f[0])
    assert np.trapezoid(p, f) == pytest.approx(a**2 / 2, rel=0.02)  # Parseval: the variance of a sine
    _, p_half = psd(t, 0.5 * (y - 3.0))
    k = np.argmax(p)
    assert math.sqrt(p_half[k] / p[k]) == pytest.approx(0.5, rel=1e-9)  # transmissibility of a scaled output


def test_histories_draw_spectra_and_convert_channels():
    t = np.linspace(0.0, 4.0, 401)

    def res(s):
        return Result(
            t,
            {
                "seat.az": s * np.sin(2 * np.pi * 3 * t),
                "tire_fl.fz": 1.2e4 + s * 500 * np.sin(t),
                "chassis.roll": s * 0.01 * np.sin(t),
                "susp_fl.travel": s * 0.02 * np.sin(t),
            },
            {"seat.az": "m/s^2", "tire_fl.fz": "N", "chassis.roll": "rad", "susp_fl.travel": "m"},
        )

    data = _data(
        histories={"baseline": {"a/b": res(1.0)}, "trial 0": {"a/b": res(0.8)}},
        history_channels=["seat.az", "chassis.roll", "susp_fl.travel"],
    )
    shown = displayed(data)
    r = shown.histories["trial 0"]["a/b"]
    assert r.units["chassis.roll"] == "deg" and r.units["susp_fl.travel"] == "mm"
    assert np.allclose(r["susp_fl.travel"], 1000 * data.histories["trial 0"]["a/b"]["susp_fl.travel"])
    html = render_html(data)
    spectra = html.split("id=spectra>", 1)[1].split("id=trials>", 1)[0]
    assert spectra.count("<img") == 1 and "transmissibility" in spectra
    hist = html.split("id=histories>", 1)[1].split("id=spectra>", 1)[0]
    assert "the baseline (black) on top" in hist and hist.count("<img") == 1


def test_figures_state_their_smallest_fonts_and_fit_the_page():
    html = render_html(_data())
    imgs = re.findall(r"<img [^>]*>", html)
    assert imgs
    for tag in imgs:
        tick = float(re.search(r'data-min-tick-px="([\d.]+)"', tag).group(1))
        text = float(re.search(r'data-min-text-px="([\d.]+)"', tag).group(1))
        assert tick >= 10.0 and text >= 10.0, tag[:120]
        import base64
        import io

        import matplotlib.image as mpimg

        png = base64.b64decode(re.search(r'src="data:image/png;base64,([^"]+)"', tag).group(1))
        assert mpimg.imread(io.BytesIO(png), format="png").shape[1] <= 1200  # no wider than the page


# ------------------------------------------------------------------------------ a real tiny study


def _tiny_study(tmp_path, trials=3):
    """The bundled example study, cut to ``trials`` trials of 2 s maneuvers and a coarse tilt table."""
    import tomli_w

    raw = tomllib.loads((ROOT / "examples" / "front_axle_comfort.toml").read_text())
    raw["study"].update(name="tiny-demo", trials=trials, startup_trials=2, population=2, seed=3)
    for sc in raw["scenarios"]:
        if sc["maneuver"] == "tilt-table":
            sc["options"] = {"headings": [0.0], "step": 10.0, "resolution": 1.0}
        else:
            sc.setdefault("options", {})["duration"] = 2.0
    for o in raw["objectives"]:
        o["t_start"] = 0.5
    path = tmp_path / "tiny.toml"
    path.write_text(tomli_w.dumps(raw))
    return path


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    import offhighway as oh

    tmp = tmp_path_factory.mktemp("tiny")
    st = oh.study.load(_tiny_study(tmp), storage=f"sqlite:///{tmp / 'study.db'}")
    st.run(trials=3, workers=0, progress=False)
    report = st.report(tmp / "report")
    return st, tmp, report


class _Tables(HTMLParser):
    """Every table of a page by id: its header texts (with the th classes) and its rows' cell texts."""

    def __init__(self):
        super().__init__()
        self.tables: dict[str, dict] = {}
        self._t = None
        self._cell = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table" and a.get("id"):
            self._t = self.tables.setdefault(a["id"], {"head": [], "rows": []})
        elif self._t is not None and tag == "tr":
            self._t["rows"].append([])
        elif self._t is not None and tag in ("th", "td"):
            self._cell = {"tag": tag, "cls": a.get("class") or "", "text": ""}

    def handle_endtag(self, tag):
        if tag == "table":
            self._t = None
        elif self._t is not None and tag in ("th", "td") and self._cell is not None:
            cell, self._cell = self._cell, None
            if cell["tag"] == "th":
                self._t["head"].append((" ".join(cell["text"].split()), cell["cls"]))
            else:
                self._t["rows"][-1].append(" ".join(cell["text"].split()))

    def handle_data(self, data):
        if self._cell is not None:
            self._cell["text"] += data + " "


def _number(text: str) -> float:
    m = re.match(r"[-+]?\d[\d.]*(?:e[-+]?\d+)?", text.strip())
    return float(m.group(0)) if m else math.nan


def _dom(path, tmp_path, width=1400):
    exe = chromium()
    flags = CHROMIUM_FLAGS + [f"--user-data-dir={tmp_path / 'profile'}", f"--window-size={width},2000"]
    r = subprocess.run(
        [exe, *flags, "--virtual-time-budget=10000", "--dump-dom", path.resolve().as_uri()],
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    return r.stdout


@pytest.mark.slow
@pytest.mark.skipif(chromium() is None, reason=NO_CHROMIUM)
def test_tiny_demo_report_in_chromium_shows_no_negative_quantity(tiny, tmp_path):
    st, out, report = tiny
    dom = _dom(report, tmp_path)
    tables = _Tables()
    tables.feed(dom)
    for tid in ("pareto-table", "trials-table"):
        t = tables.tables[tid]
        heads = [h for h, _ in t["head"]]
        classes = [c for _, c in t["head"]]
        rows = [r for r in t["rows"] if len(r) == len(heads)]
        assert rows, tid
        # units shown: the strut's variables in bar, l and mm^2, the pressure constraint in bar
        for needed in (
            "precharge [bar]",
            "gas volume [l]",
            "bump orifice [mm^2]",
            "rebound orifice [mm^2]",
            "strut pressure [bar]",
            "front wheel load in moose [-]",
            "static stability angle [deg]",
        ):
            assert any(h.startswith(needed) for h in heads), (tid, needed, heads)
        # every quantity of this study is one that cannot be negative: pressures, volumes, areas, load
        # ratios, angles, seat values; only a margin may be
        for j, (h, cls) in enumerate(zip(heads, classes)):
            if "margin" in cls:
                continue
            for r in rows:
                v = _number(r[j])
                assert not (v < 0), (tid, h, r[j])
        col = {h.split(" [")[0]: j for j, h in enumerate(heads)}
        for r in rows:
            p_strut, p_pre = _number(r[col["strut pressure"]]), _number(r[col["precharge"]])
            if math.isfinite(p_strut):
                # the cylinder's peak pressure is above the gas precharge: the static pressure alone is
                assert p_strut > p_pre
                lo = _number(r[col["front wheel load in moose"] + 1])  # its margin: value - 0.3
                assert lo == pytest.approx(_number(r[col["front wheel load in moose"]]) - 0.3, abs=2e-3)
    # the page's bar is the file's Pa / 1e5
    import pandas as pd

    csv = pd.read_csv(out / "report" / "trials.csv", index_col="number")
    t = tables.tables["trials-table"]
    heads = [h for h, _ in t["head"]]
    jp, jn = next(j for j, h in enumerate(heads) if h.startswith("strut pressure [bar]")), heads.index("#")
    for r in (r for r in t["rows"] if len(r) == len(heads)):
        pa = csv.loc[int(r[jn]), "strut pressure [Pa]"]
        if math.isfinite(pa):
            assert _number(r[jp]) == pytest.approx(pa / 1e5, rel=1e-3)
    # legible figures: every tick label at >= 10 px as the browser draws the page 1400 px wide
    imgs = re.findall(r"<img [^>]*>", dom)
    assert len(imgs) >= 8
    for tag in imgs:
        scale = float(re.search(r'data-shown-scale="([\d.]+)"', tag).group(1))
        tick = float(re.search(r'data-min-tick-px="([\d.]+)"', tag).group(1))
        assert tick * scale >= 10.0, (tick, scale, tag[:100])
    check_renders(report, tmp_path, len(imgs), min_non_white=0.02)


@pytest.mark.slow
def test_tiny_demo_frames_match_the_csv_and_the_stored_metrics(tiny):
    import pandas as pd

    st, out, _ = tiny
    df = st.trials_frame()
    csv = pd.read_csv(out / "report" / "trials.csv", index_col="number")
    assert list(df.columns) == list(csv.columns) and list(df.index) == list(csv.index)
    num = [c for c in df.columns if c not in ("state", "feasible", "failure")]
    assert np.allclose(df[num].to_numpy(float), csv[num].to_numpy(float), equal_nan=True, rtol=0, atol=0)
    assert df.attrs["units"]["strut pressure [Pa]"] == "Pa" and df.attrs["units"]["precharge [Pa]"] == "Pa"
    # the constraint's quantity is the metric itself: the largest peak pressure over its six runs
    for t in st.trials():
        if t.state != "COMPLETE":
            continue
        runs = [v for k, v in t.metrics.items() if k.endswith("/strut.peak_pressure")]
        assert len(runs) == 6 and df.loc[t.number, "strut pressure [Pa]"] == max(runs)
        assert df.loc[t.number, "strut pressure margin to <= 2e+07 [Pa]"] == pytest.approx(2e7 - max(runs))
        lift = min(v for k, v in t.metrics.items() if k.endswith("/moose/tyre_load.min_ratio_front"))
        assert df.loc[t.number, "front wheel load in moose [-]"] == lift
    front = st.pareto()
    pf = st.pareto_frame()
    assert list(pf.index) == [r.number for r in front] and pf["knee"].tolist() == [True] + [False] * (len(front) - 1)
    assert (pf["state"] == "COMPLETE").all() and pf["feasible"].all()

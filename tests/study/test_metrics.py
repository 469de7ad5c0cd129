"""The design-study metrics against hand-computed values on synthetic signals.

Every case builds a :class:`Result` of the standard channels (units from ``standard_channels``),
all zero except the static tyre loads and the signals under test, whose metric is known by hand:

* Fz = F0 + A sin(2 pi f t) over whole periods: std = A / sqrt(2) (the mean of sin^2 is 1/2), so
  dlc = A / (sqrt(2) F0); min Fz = F0 - A; static Fz = F0 (sin 0 = 0 at t = 0);
* a rectangular stop-force pulse of n samples at period h: contact time n h;
* a roll triangle of height 0.05 rad: roll.peak 0.05, roll.peak_rate its slope;
* the ramp x_k = -0.01 k, k = 0..200: p95 of |x| = 1.9 (index 0.95 * 200 = 190), rms^2 = 1e-4 * 200 * 401 / 6,
  std^2 = 1e-4 * (201^2 - 1) / 12 (a uniform grid);
* seat sines through ISO 2631-1's analog weightings, |W(f)| evaluated by hand from the Annex A
  factors below (Wk at 10^0.7 Hz = 1.039, ISO 2631-1 Table 3): a_w = A |W| / sqrt(2),
  VDV = A |W| (3 T / 8)^(1/4) (the mean of sin^4 is 3/8), a_v = sqrt((1.4 a_wx)^2 + (1.4 a_wy)^2 + a_wz^2).
  Tolerance 2 %: the digital realisation of the weighting and its start-up transient.
"""

import math

import numpy as np
import pytest

from offhighway.channels import standard_channels
from offhighway.comfort.weighting import frequency_weighting
from offhighway.errors import InvalidValueError, SimulationError
from offhighway.result import Result
from offhighway.study.metrics import METRICS, REDUCERS, Metric, library_markdown, parse_metric

F0 = {"fl": 9000.0, "fr": 9200.0, "rl": 12000.0, "rr": 12500.0}


def _result(t, strut=False, **signals):
    """A standard-channel Result on time base ``t``: zeros, static tyre loads F0, ``signals`` on top
    (keyword names with ``__`` for ``.``: ``tire_fl__fz``)."""
    units = standard_channels(strut=strut)
    ch = {name: np.zeros_like(t) for name in units}
    for w, f0 in F0.items():
        ch[f"tire_{w}.fz"] = np.full_like(t, f0)
    for key, values in signals.items():
        name = key.replace("__", ".")
        assert name in units, name
        ch[name] = np.asarray(values, dtype=float) * np.ones_like(t)
    return Result(t, ch, dict(units), {"model": "synthetic"})


def _t(duration, fs):
    return np.arange(int(round(duration * fs))) / fs


def _value(name, res, **kw):
    return parse_metric(name, **kw).value(res)


# ------------------------------------------------------------------------------------------ tyre load
def test_dynamic_tyre_load_coefficient_and_min_ratio_of_a_sine():
    t = _t(2.0, 1000.0)  # 2 s = 10 whole periods of 5 Hz
    A = 3000.0
    res = _result(
        t,
        tire_fl__fz=F0["fl"] + A * np.sin(2 * np.pi * 5.0 * t),
        tire_fr__fz=F0["fr"] + 0.5 * A * np.sin(2 * np.pi * 5.0 * t),
        tire_rr__fz=F0["rr"] + 1.2 * F0["rr"] * np.sin(2 * np.pi * 5.0 * t),
    )
    assert _value("tyre_load.dlc_front", res) == pytest.approx(A / math.sqrt(2) / F0["fl"], rel=1e-9)
    assert _value("tyre_load.min_ratio_front", res) == pytest.approx((F0["fl"] - A) / F0["fl"], rel=1e-6)
    assert _value("tyre_load.min_front", res) == pytest.approx(F0["fl"] - A, rel=1e-6)
    # rear: rl constant, rr swings to -0.2 F0 (wheel lift)
    assert _value("tyre_load.dlc_rear", res) == pytest.approx(1.2 / math.sqrt(2), rel=1e-9)
    assert _value("tyre_load.min_ratio_rear", res) == pytest.approx(-0.2, abs=1e-6)
    assert _value("tyre_load.min_rear", res) == pytest.approx(-0.2 * F0["rr"], rel=1e-5)


def test_tyre_load_static_value_stays_at_t0_under_a_window():
    fs = 1000.0
    t = _t(3.0, fs)
    A = 2000.0
    # per front wheel: F0 until t = 1 s, then 1.5 F0 + A sin over 2 whole seconds (10 periods);
    # fl (the smaller F0) has the larger dlc and the smaller ratio
    fz = {w: np.where(t < 1.0, F0[w], 1.5 * F0[w] + A * np.sin(2 * np.pi * 5.0 * (t - 1.0))) for w in ("fl", "fr")}
    res = _result(t, tire_fl__fz=fz["fl"], tire_fr__fz=fz["fr"])
    assert _value("tyre_load.dlc_front", res, t_start=1.0) == pytest.approx(A / math.sqrt(2) / F0["fl"], rel=1e-9)
    assert _value("tyre_load.min_ratio_front", res, t_start=1.0) == pytest.approx(
        (1.5 * F0["fl"] - A) / F0["fl"], rel=1e-6
    )
    # without the window the run-in at F0 is the minimum: ratio 1
    assert _value("tyre_load.min_ratio_front", res, t_start=0.0) == pytest.approx(1.0)


def test_zero_static_tyre_load_is_a_simulation_error():
    t = _t(1.0, 100.0)
    with pytest.raises(SimulationError, match="tire_rl.fz"):
        _value("tyre_load.dlc_rear", _result(t, tire_rl__fz=0.0))


# ------------------------------------------------------------------------------------ handling, travel
def test_roll_triangle_peak_and_rate():
    fs = 100.0
    t = _t(4.0, fs)
    roll = -0.05 * np.clip(1.0 - np.abs(t - 2.0), 0.0, None)  # peak -0.05 rad at t = 2 s
    rate = np.where((t > 1.0) & (t < 2.0), -0.05, np.where((t > 2.0) & (t < 3.0), 0.05, 0.0))
    rate[(t > 1.5) & (t < 1.6)] = -0.07
    res = _result(t, chassis__roll=roll, chassis__roll_rate=rate)
    assert _value("roll.peak", res) == pytest.approx(0.05, rel=1e-12)
    assert _value("roll.peak_rate", res) == pytest.approx(0.07, rel=1e-12)


def test_yaw_rate_gain():
    t = _t(2.0, 100.0)
    ramp = np.clip(t, 0.0, 1.0)
    res = _result(t, steer_fl__angle=0.10 * ramp, steer_fr__angle=0.08 * ramp, chassis__yaw_rate=-0.45 * ramp)
    assert _value("yaw_rate.gain", res) == pytest.approx(0.45 / 0.09, rel=1e-12)


def test_yaw_rate_gain_without_steering_is_a_typed_error():
    t = _t(2.0, 100.0)
    with pytest.raises(InvalidValueError, match="steer angle is zero"):
        _value("yaw_rate.gain", _result(t, chassis__yaw_rate=0.1))


def test_travel_metrics():
    t = _t(1.0, 1000.0)
    res = _result(
        t,
        susp_fl__travel=0.05 * np.sin(2 * np.pi * t) + 0.01,  # +0.06 .. -0.04
        susp_fr__travel=-0.08 * np.sin(2 * np.pi * 2.0 * t) ** 2,
    )  # 0 .. -0.08
    assert _value("travel.max_bump", res) == pytest.approx(0.06, rel=1e-9)
    assert _value("travel.max_rebound", res) == pytest.approx(0.08, rel=1e-9)
    assert _value("travel.range", res) == pytest.approx(0.14, rel=1e-9)


def test_end_stop_contact_time_of_overlapping_pulses():
    fs = 1000.0
    t = _t(2.0, fs)
    fl = np.where((t >= 1.0 - 1e-9) & (t < 1.25 - 1e-9), -500.0, 0.0)  # 250 samples on the bump stop
    fr = np.where((t >= 1.2 - 1e-9) & (t < 1.5 - 1e-9), 300.0, 0.5)  # rebound stop; 0.5 N is "off"
    res = _result(t, susp_fl__stop_force=fl, susp_fr__stop_force=fr)
    assert np.count_nonzero(fl) == 250
    assert _value("end_stop.contact_time", res) == pytest.approx(0.5, rel=1e-9)  # union [1.0, 1.5)
    assert _value("end_stop.contact_time", res, t_start=1.3) == pytest.approx(0.2, rel=1e-9)


def test_strut_peak_pressure_and_its_missing_channels():
    t = _t(1.0, 100.0)
    res = _result(t, strut=True, strut_fl__pressure=8e6 + 1e6 * np.sin(2 * np.pi * t), strut_fr__pressure=8.5e6)
    assert _value("strut.peak_pressure", res) == pytest.approx(9e6, rel=1e-9)
    m = parse_metric("strut.peak_pressure", source="study.toml", field="objectives[0].metric")
    with pytest.raises(InvalidValueError, match="hydro-pneumatic struts") as exc:
        m.check_channels(set(_result(t).channels), "study.toml", "objectives[0].metric")
    assert exc.value.source == "study.toml" and exc.value.field == "objectives[0].metric"
    assert "strut_fl.pressure" in exc.value.reason
    with pytest.raises(InvalidValueError, match="hydro-pneumatic struts"):
        m.value(_result(t))


# ------------------------------------------------------------------------------------------- generic
def test_generic_channel_reducers_on_a_ramp():
    t = _t(2.01, 100.0)  # 201 samples
    assert t.size == 201
    res = _result(t, chassis__ay=-0.01 * np.arange(201))  # 0 .. -2
    expected = {
        "max_abs": 2.0,
        "p95": 1.9,
        "max": 0.0,
        "min": -2.0,
        "mean": -1.0,
        "range": 2.0,
        "rms": math.sqrt(1e-4 * 200 * 401 / 6),
        "std": math.sqrt(1e-4 * (201**2 - 1) / 12),
    }
    assert set(expected) == set(REDUCERS)
    for reducer, value in expected.items():
        m = parse_metric(f"channel:chassis.ay:{reducer}")
        assert m.value(res) == pytest.approx(value, rel=1e-9, abs=1e-12), reducer
        assert m.unit == "m/s^2" and m.unit_in(res) == "m/s^2"
    # window: samples t >= 1 s are -1 .. -2
    assert _value("channel:chassis.ay:max", res, t_start=1.0) == pytest.approx(-1.0)


def test_generic_channel_unit_comes_from_the_result():
    t = _t(1.0, 10.0)
    res = Result(t, {"custom.q": 2.0 * np.ones_like(t)}, {"custom.q": "kg"})
    m = parse_metric("channel:custom.q:mean")
    assert m.unit_in(res) == "kg"
    assert m.value(res) == pytest.approx(2.0)


# ------------------------------------------------------------------------------------------- comfort
def _iso_weight(f, f1, f2, f3, f4, q4, step=None):
    """|W(f)| from ISO 2631-1 Annex A: high-pass, low-pass, a-v transition, upward step."""
    s = 2j * math.pi * f
    w = lambda x: 2 * math.pi * x  # noqa: E731
    hh = 1 / (1 + math.sqrt(2) * w(f1) / s + (w(f1) / s) ** 2)
    hl = 1 / (1 + math.sqrt(2) * s / w(f2) + (s / w(f2)) ** 2)
    ht = (1 + s / w(f3)) / (1 + s / (q4 * w(f4)) + (s / w(f4)) ** 2)
    hs = 1.0
    if step:
        f5, q5, f6, q6 = step
        hs = (1 + s / (q5 * w(f5)) + (s / w(f5)) ** 2) / (1 + s / (q6 * w(f6)) + (s / w(f6)) ** 2) * (f5 / f6) ** 2
    return abs(hh * hl * ht * hs)


def _wk(f):
    return _iso_weight(f, 0.4, 100.0, 12.5, 12.5, 0.63, (2.37, 0.91, 3.35, 0.91))


def _wd(f):
    return _iso_weight(f, 0.4, 100.0, 2.0, 2.0, 0.63)


def test_hand_weights_match_iso_table_and_library():
    assert _wk(10**0.7) == pytest.approx(1.039, abs=1.5e-3)  # ISO 2631-1 Table 3, 5 Hz band
    assert _wd(1.0) == pytest.approx(1.011, abs=1.5e-3)  # 1 Hz band
    assert _wk(5.0) == pytest.approx(float(frequency_weighting("Wk", 5.0)), rel=1e-9)


FS, T = 400.0, 40.0
SINES = {"x": (1.0, 1.0, _wd), "y": (2.0, 0.5, _wd), "z": (5.0, 1.5, _wk)}  # axis: (f [Hz], A [m/s^2], weight)


def _seat(t, t0=0.0):
    on = t >= t0
    return {f"seat__a{ax}": np.where(on, A * np.sin(2 * np.pi * f * (t - t0)), 0.0) for ax, (f, A, _) in SINES.items()}


def test_seat_comfort_metrics_of_sines():
    t = _t(T, FS)
    res = _result(t, **_seat(t))
    aw = {ax: A * W(f) / math.sqrt(2) for ax, (f, A, W) in SINES.items()}
    vdv = {ax: A * W(f) * (3 * T / 8) ** 0.25 for ax, (f, A, W) in SINES.items()}
    for ax in "xyz":
        assert _value(f"seat.a_w_{ax}", res) == pytest.approx(aw[ax], rel=0.02), ax
        assert _value(f"seat.vdv_{ax}", res) == pytest.approx(vdv[ax], rel=0.02), ax
    f, A, _ = SINES["z"]
    assert _value("seat.a_w_z", res) == pytest.approx(float(frequency_weighting("Wk", f)) * A / math.sqrt(2), rel=0.02)
    assert _value("seat.a_v", res) == pytest.approx(
        math.sqrt((1.4 * aw["x"]) ** 2 + (1.4 * aw["y"]) ** 2 + aw["z"] ** 2), rel=0.02
    )
    assert _value("seat.vdv_total", res) == pytest.approx(
        ((1.4 * vdv["x"]) ** 4 + (1.4 * vdv["y"]) ** 4 + vdv["z"] ** 4) ** 0.25, rel=0.02
    )
    assert parse_metric("seat.a_w_z").unit == "m/s^2" and parse_metric("seat.vdv_total").unit == "m/s^1.75"


def test_seat_comfort_window_ignores_the_run_in():
    t0, dur = 5.0, 30.0
    t = _t(t0 + dur, FS)
    seat = _seat(t, t0)
    seat["seat__az"] = np.where(t < t0, 20.0 * np.sin(2 * np.pi * 4.0 * t), seat["seat__az"])  # a violent run-in
    res = _result(t, **seat)
    f, A, W = SINES["z"]
    assert _value("seat.a_w_z", res, t_start=t0) == pytest.approx(A * W(f) / math.sqrt(2), rel=0.02)
    assert _value("seat.vdv_z", res, t_start=t0) == pytest.approx(A * W(f) * (3 * dur / 8) ** 0.25, rel=0.02)
    assert _value("seat.a_w_z", res) > 3 * A * W(f) / math.sqrt(2)


def test_comfort_needs_a_uniform_time_base():
    t = _t(2.0, 100.0)
    t[100:] += 0.5 / 100.0
    with pytest.raises(InvalidValueError, match="uniform time base"):
        _value("seat.a_w_z", _result(t))


# -------------------------------------------------------------------------------------------- errors
def test_unknown_metric_lists_the_valid_names():
    with pytest.raises(InvalidValueError) as exc:
        parse_metric("roll.peek", source="study.toml", field="objectives[1].metric")
    e = exc.value
    assert (e.source, e.field, e.value) == ("study.toml", "objectives[1].metric", "roll.peek")
    assert "'roll.peak'" in e.reason and "seat.a_w_z" in e.reason and "channel:<channel>:<reducer>" in e.reason


@pytest.mark.parametrize("text", ["channel:chassis.ay:median", "channel:chassis.ay", "channel::max"])
def test_bad_generic_form(text):
    with pytest.raises(InvalidValueError) as exc:
        parse_metric(text)
    assert exc.value.value == text
    if text.endswith("median"):
        assert "median" in exc.value.reason and "p95" in exc.value.reason and "max_abs" in exc.value.reason


@pytest.mark.parametrize("bad", [-1.0, float("nan"), "soon"])
def test_bad_t_start(bad):
    with pytest.raises(InvalidValueError) as exc:
        parse_metric("roll.peak", t_start=bad, t_start_field="objectives[0].t_start")
    assert exc.value.field == "objectives[0].t_start"


def test_window_past_the_end_of_the_run():
    with pytest.raises(InvalidValueError, match="fewer than 2 samples"):
        _value("roll.peak", _result(_t(1.0, 100.0)), t_start=5.0)


def test_missing_generic_channel():
    m = parse_metric("channel:chassis.no_such:max")
    assert m.unit == ""
    with pytest.raises(InvalidValueError, match="chassis.no_such"):
        m.check_channels(set(standard_channels()), "study.toml", "metric")
    with pytest.raises(InvalidValueError, match="chassis.no_such"):
        m.value(_result(_t(1.0, 10.0)))


@pytest.mark.parametrize(
    "name,channel",
    [
        ("roll.peak", "chassis.roll"),
        ("seat.a_v", "seat.ay"),
        ("tyre_load.dlc_front", "tire_fr.fz"),
        ("channel:chassis.roll:rms", "chassis.roll"),
    ],
)
def test_non_finite_channel_raises_simulation_error_naming_metric_and_channel(name, channel):
    t = _t(2.0, 100.0)
    x = np.zeros_like(t) + (9000.0 if channel.startswith("tire") else 0.0)
    x[150] = np.nan
    res = _result(t, **{channel.replace(".", "__"): x})
    with pytest.raises(SimulationError) as exc:
        parse_metric(name).value(res)
    assert name in str(exc.value) and channel in str(exc.value) and "1.5" in str(exc.value)
    if name == "roll.peak":  # a NaN before the window is ignored
        assert parse_metric(name, t_start=1.6).value(res) == 0.0


# -------------------------------------------------------------------------------------------- library
def test_library_table_lists_every_metric_and_each_parses():
    md = library_markdown()
    lines = md.strip().splitlines()
    assert lines[0] == "| metric | unit | definition |"
    assert len(lines) == 2 + len(METRICS)
    for name, (unit, doc) in METRICS.items():
        assert f"`{name}`" in md
        if not name.startswith("channel:"):
            m = parse_metric(name)
            assert isinstance(m, Metric) and (m.unit, m.doc) == (unit, doc) and m.name == name
    for line in lines[2:]:  # '|' inside a definition is escaped: exactly 4 cell separators
        assert line.replace("\\|", "").count("|") == 4, line
    assert {
        "seat.a_w_x",
        "seat.a_v",
        "seat.vdv_total",
        "tyre_load.dlc_front",
        "tyre_load.min_ratio_rear",
        "roll.peak_rate",
        "yaw_rate.gain",
        "travel.range",
        "end_stop.contact_time",
        "strut.peak_pressure",
    } <= set(METRICS)


def test_metric_keeps_the_name_as_written_and_is_frozen():
    m = parse_metric("  roll.peak ", t_start=2.0)
    assert m.name == "  roll.peak " and m.t_start == 2.0 and m.unit == "rad"
    with pytest.raises(AttributeError):
        m.unit = "deg"

"""The KPIs of a comparison against values computed independently on each run's result: the study
metric evaluated directly, and hand calculations from the channels (peak roll, roll gradient,
peak strut pressure)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from offhighway.compare import KPI_SETS, KPIS, kpi, kpis_for, parse_maneuver
from offhighway.cli.compare import parse_variant
from offhighway.compare.kpis import ROLL_GRADIENT_MIN_AY, evaluate, unit_key, window_start
from offhighway.errors import InvalidValueError
from offhighway.study.metrics import parse_metric

from .conftest import MANEUVERS, VEHICLES


def test_a_row_per_vehicle_maneuver_model(rt_comp):
    got = [(r.vehicle, r.maneuver, r.model) for r in rt_comp.runs]
    labels = [parse_maneuver(m).label for m in MANEUVERS]
    assert got == [(v, m, "rt") for v in VEHICLES for m in labels]
    assert all(r.ok for r in rt_comp.runs), [r.error for r in rt_comp.runs]
    assert len(rt_comp.rows()) == len(VEHICLES) * len(MANEUVERS)


def test_each_kpi_is_the_study_metric_of_its_run(rt_comp):
    """A one-metric KPI = the library metric evaluated on the run's own result (times the unit
    factor: rad -> deg for the angles, 1 otherwise)."""
    checked = 0
    for r in rt_comp.runs:
        for k in rt_comp.kpis[r.maneuver]:
            if len(k.metrics) != 1 or r.kpis[k.name] is None:
                continue
            m = parse_metric(k.metrics[0], t_start=r.t_start)
            factor = 180.0 / math.pi if k.unit.startswith("deg") else 1.0
            assert r.kpis[k.name] == pytest.approx(m.value(r.result) * factor, rel=1e-12), (r.label, k.name)
            checked += 1
    assert checked >= 30


def test_peak_roll_and_roll_gradient_by_hand(rt_comp):
    r = rt_comp.run("hydro", "step-steer", "rt")
    roll = np.asarray(r.result["chassis.roll"])
    ay = np.asarray(r.result["chassis.ay"])
    peak_deg = np.degrees(np.max(np.abs(roll)))
    assert peak_deg > 0.1  # the step steer does roll the tractor
    assert r.kpis["roll.peak"] == pytest.approx(peak_deg, rel=1e-12)
    assert np.max(np.abs(ay)) > ROLL_GRADIENT_MIN_AY
    assert r.kpis["roll.gradient"] == pytest.approx(peak_deg / np.max(np.abs(ay)), rel=1e-12)
    # a roll gradient of deg per m/s^2 within what tractors show (about 0.3 to 1.5 deg/(m/s^2))
    assert 0.1 < r.kpis["roll.gradient"] < 3.0


def test_strut_pressure_by_hand_and_not_applicable_without_struts(rt_comp):
    hyd = rt_comp.run("hydro", "bump (x_bump=2)", "rt")
    p = max(np.max(hyd.result["strut_fl.pressure"]), np.max(hyd.result["strut_fr.pressure"]))
    assert hyd.kpis["strut.peak_pressure"] == pytest.approx(p, rel=1e-12)
    plain = rt_comp.run("default", "bump (x_bump=2)", "rt")
    assert plain.kpis["strut.peak_pressure"] is None
    assert "strut_fl.pressure" in plain.na["strut.peak_pressure"]


def test_the_left_bump_lifts_the_left_wheel_more(rt_comp):
    """A bump under the left wheels compresses the left front: max bump travel = the left
    wheel's (computed from the channel), above the right's."""
    r = rt_comp.run("hydro", "bump (x_bump=2)", "rt")
    left, right = np.max(r.result["susp_fl.travel"]), np.max(r.result["susp_fr.travel"])
    assert left > right
    assert r.kpis["travel.max_bump"] == pytest.approx(left, rel=1e-12)


def test_kpi_sets_name_library_metrics_only():
    from offhighway.study.metrics import METRICS

    for name, _ks in KPI_SETS.items():
        for k in kpis_for(name):
            assert all(m in METRICS or m.startswith("channel:") for m in k.metrics), (name, k.name)
    assert "roll.gradient" in KPI_SETS["moose"] and "roll.gradient" not in KPI_SETS["iso5008-rough"]
    assert "seat.a_v" in KPI_SETS["iso5008-rough"] and "seat.a_v" not in KPI_SETS["moose"]


def test_a_metric_of_the_library_is_a_kpi_and_a_typo_is_named():
    k = kpi("channel:chassis.ay:max_abs")
    assert k.unit == "m/s^2" and k.key == "channel:chassis.ay:max_abs_m_per_s2"
    with pytest.raises(InvalidValueError, match="did you mean 'roll.peak'"):
        kpi("roll.peek")


def test_unit_keys():
    assert unit_key("roll.peak", "deg") == "roll.peak_deg"
    assert unit_key("strut.peak_pressure", "Pa") == "strut.peak_pressure_pa"
    assert unit_key("tyre_load.dlc_front", "-") == "tyre_load.dlc_front"
    assert KPIS["seat.a_v"].key == "seat.a_v_m_per_s2"


def test_window_start():
    assert window_start("iso5008-rough", 38.0) == 2.0  # the bundled study's run-in
    assert window_start("iso5008-rough", 2.0) == 0.5  # a quarter of a short run
    assert window_start("moose", 16.0) == 0.0
    assert window_start("moose", 16.0, t_start=3.0) == 3.0


def test_undefined_kpi_is_not_applicable(rt_comp):
    """The yaw-rate gain of an unsteered run is undefined: n/a with the library's reason (the
    bump's result with its steer angles set to zero)."""
    from offhighway.result import Result

    r = rt_comp.run("hydro", "bump (x_bump=2)", "rt").result
    channels = dict(r.channels)
    for c in ("steer_fl.angle", "steer_fr.angle"):
        channels[c] = np.zeros_like(r.t)
    value, why = evaluate(KPIS["yaw_rate.gain"], Result(r.t, channels, dict(r.units), dict(r.meta)))
    assert value is None and "steer" in why
    assert evaluate(KPIS["yaw_rate.gain"], r)[0] > 0  # the driver's small corrections


def test_variant_text():
    v = parse_variant("ballast=hydro+front_suspension.strut.precharge_pressure=3e+6+mass=front weights,800,0.9,0,0.75")
    assert v.label == "ballast" and v.base == "hydro"
    assert v.changes == (("front_suspension.strut.precharge_pressure", 3.0e6),)
    assert v.masses[0]["mass"] == 800.0 and v.masses[0]["position"] == [0.9, 0.0, 0.75]
    import offhighway as oh
    from offhighway.vehicle.provenance import data_sha256

    same = oh.load_vehicle("hydro").with_changes(
        {"front_suspension.strut.precharge_pressure": 3.0e6}, masses=[v.masses[0]]
    )
    assert data_sha256(v.build().raw) == data_sha256(same.raw)
    with pytest.raises(InvalidValueError):
        parse_variant("hydro")  # no change at all
    with pytest.raises(InvalidValueError, match="y must be 0"):
        parse_variant("hydro+mass=w,800,0.9,0.2,0.75")


def test_maneuver_text():
    s = parse_maneuver("moose:speed=8.5:duration=4")
    assert s.name == "moose" and dict(s.options) == {"speed": 8.5, "duration": 4}
    with pytest.raises(InvalidValueError, match="tilt"):
        parse_maneuver("tilt-table")
    with pytest.raises(InvalidValueError, match="did you mean 'moose'"):
        parse_maneuver("mose")

"""The tilt-table test on the real-time model (offhighway.tilt): checks against independent references.

* Normal-load balance: at every tilt the four wheel loads (W-axis ``fz``, normal to the platform)
  carry the weight's component normal to the platform, ``m g cos(beta)`` -- the vehicle file's
  total mass, nothing of the model's.
* Symmetry: the tractor is symmetric left-right, so heading 0 (left side up) and 180 (right side
  up) give the same angles, mirrored wheels; 45 and 135 likewise.
* The rigid limit: the rigid ISO 16231-2 style calculation (pure geometry of the vehicle file,
  tests/vehicle/test_stability_angle.py checks it by hand) is what the model tends to as its
  compliances vanish: with the front spring and the tyres' vertical stiffness 20 times stiffer the
  model's lateral overturning angle is within 0.6 deg of the rigid angle of that stiffened vehicle
  (the compliances left, 1/20 of the original, account for ~0.5 deg: the bundled tractor is 3.8 deg
  below its rigid angle).
* Physics of the order: the unsuspended rear axle is much stiffer in roll than the sprung front, so
  the rear uphill wheel lifts first, and the tractor stands on three wheels for several degrees
  before it overturns.
"""

import math
import tempfile
from pathlib import Path

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError, NoEquilibriumError
from offhighway.maneuvers.tilt_table import TiltTable
from offhighway.tilt import tilt_table


@pytest.fixture(scope="module")
def veh():
    return oh.load_vehicle()


@pytest.fixture(scope="module")
def lateral(veh):
    return tilt_table(veh, TiltTable(headings=(0.0, 45.0, 135.0, 180.0)))


def test_wheel_loads_carry_the_normal_weight(veh, lateral):
    weight = veh.total_mass * float(veh.geometry["g"])
    for s in lateral.sweeps["rt"]:
        for k, beta in enumerate(s.beta):
            total = sum(s.fz[w][k] for w in ("fl", "fr", "rl", "rr"))
            assert total == pytest.approx(weight * math.cos(math.radians(beta)), rel=5e-3), (s.heading, beta)


def test_left_and_right_mirror(lateral):
    a, b = lateral.sweeps["rt"][0], lateral.sweeps["rt"][3]  # 0 and 180
    assert a.beta_tip == pytest.approx(b.beta_tip, abs=0.05)
    assert a.beta_lift == pytest.approx(b.beta_lift, abs=0.05)
    assert (a.lift_wheel, b.lift_wheel) == ("rl", "rr")  # the uphill wheel of the rear axle
    c, d = lateral.sweeps["rt"][1], lateral.sweeps["rt"][2]  # 45 and 135
    assert c.beta_tip == pytest.approx(d.beta_tip, abs=0.05)


def test_three_wheel_stance_before_overturning(lateral):
    s = lateral.sweeps["rt"][0]
    assert s.limit == "tipping" and s.tip_wheels == ("fl", "rl")  # both uphill wheels off
    assert s.beta_tip - s.beta_lift > 4.0  # the rear lifts first, long before
    k = [i for i, b in enumerate(s.beta) if s.beta_lift + 0.5 < b < s.beta_tip - 0.5]
    assert k and all(s.fz["rl"][i] == 0.0 and s.fz["fl"][i] > 0.0 for i in k)
    assert all("\n" not in x.message and x.message for x in lateral.sweeps["rt"])  # one-line reasons
    # the stability angle is the smallest overturning angle over the headings, and below the rigid one
    assert lateral.stability_angle("rt") == pytest.approx(min(x.beta_tip for x in lateral.sweeps["rt"]))
    assert lateral.stability_angle("rt") < lateral.rigid_angle()


def test_stiffened_model_tends_to_the_rigid_angle(veh):
    from offhighway.analysis.along import modified_vehicle

    with tempfile.TemporaryDirectory() as wd:
        v = modified_vehicle(veh, ("toml", "front_suspension", "spring", "rate"), 20.0, Path(wd))
        for axle in ("front", "rear"):
            v = modified_vehicle(v, ("tir", axle, "VERTICAL_STIFFNESS"), 20.0, Path(wd))
        res = tilt_table(v, TiltTable(headings=(0.0,), resolution=0.01))
    s, rigid = res.sweeps["rt"][0], res.rigid[0].angle_deg
    assert s.limit == "tipping"
    assert abs(s.beta_tip - rigid) < 0.6
    base = tilt_table(veh, TiltTable(headings=(0.0,))).sweeps["rt"][0]
    assert base.beta_tip < s.beta_tip - 1.5  # the compliances cost degrees


def test_bad_input_is_typed(veh):
    with pytest.raises(InvalidValueError, match="heading"):
        oh.maneuvers.standard("tilt-table", veh, headings=(0.0, 360.0))
    with pytest.raises(InvalidValueError, match="heading"):
        TiltTable(headings=(float("nan"),))
    with pytest.raises(InvalidValueError, match="step"):
        TiltTable(step=0.0)
    with pytest.raises(InvalidValueError, match="models"):
        tilt_table(veh, TiltTable(headings=(0.0,)), models=("xx",))


def test_a_vehicle_that_cannot_stand_is_typed(veh):
    """Rear tyres a hundred times too soft: the tractor does not stand on them, level or tilted."""
    from offhighway.analysis.along import modified_vehicle

    with tempfile.TemporaryDirectory() as wd:
        with pytest.raises(NoEquilibriumError) as info:
            soft = modified_vehicle(veh, ("tir", "rear", "VERTICAL_STIFFNESS"), 1e-2, Path(wd))
            tilt_table(soft, TiltTable(headings=(0.0,)))
    assert "\n" not in str(info.value) and "tires.rear" in str(info.value)


def test_simulate_dispatches_and_summary_is_finite(veh, tmp_path):
    from offhighway.tilt.report import write_report

    res = oh.simulate(veh, oh.maneuvers.standard("tilt-table", veh, headings=(0.0,)), model="rt")
    doc = res.to_dict()
    assert doc["stability_angle_deg"]["rt"] == pytest.approx(res.sweeps["rt"][0].beta_tip)
    write_report(res, tmp_path)
    import json

    back = json.loads((tmp_path / "summary.json").read_text())
    assert back["rows"][0]["rt_limit"] == "tipping"
    assert all(np.isfinite(v) for v in back["sweeps"]["rt"][0]["fz_n"]["fl"])
    html = (tmp_path / "report.html").read_text()
    assert html.count("<img") == 2 and "data:image/png;base64," in html


@pytest.mark.slow
def test_real_time_and_multibody_tilt_within_one_degree(veh):
    """Both models on the tilt table, left side up and nose up: the first lift-off and the
    overturning angle within 1 deg of each other (they are within 0.1 deg on this tractor), the
    wheel loads at every angle both solved within 1 % of the mean wheel load."""
    res = tilt_table(veh, TiltTable(headings=(0.0, 90.0)), models=("rt", "mb"))
    for rt, mb in zip(res.sweeps["rt"], res.sweeps["mb"]):
        assert rt.limit == mb.limit == "tipping"
        assert abs(rt.beta_tip - mb.beta_tip) < 1.0
        assert abs(rt.beta_lift - mb.beta_lift) < 1.0
        mean = veh.total_mass * float(veh.geometry["g"]) / 4.0
        common = sorted(set(rt.beta) & set(mb.beta))
        assert len(common) >= 3
        for b in common:
            i, j = rt.beta.index(b), mb.beta.index(b)
            for w in ("fl", "fr", "rl", "rr"):
                assert abs(rt.fz[w][i] - mb.fz[w][j]) < 0.01 * mean, (rt.heading, b, w)
    assert abs(res.stability_angle("rt") - res.stability_angle("mb")) < 1.0


def test_report_renders_in_headless_chromium(veh, tmp_path):
    from ..helpers.browser import NO_CHROMIUM, check_renders, chromium

    if chromium() is None:
        pytest.skip(NO_CHROMIUM)
    from offhighway.tilt.report import write_report

    res = tilt_table(veh, TiltTable(headings=(0.0, 90.0)))
    write_report(res, tmp_path / "tilt")
    check_renders(tmp_path / "tilt" / "report.html", tmp_path, n_images=3, min_non_white=0.02)

"""Studies at the tractor's limits: the load-transfer, airborne and tilt-table metrics, and a run
that reaches a physical limit ranking its design as infeasible with its values.

* ``ltr.*`` and ``airborne.time`` on hand-made records (the definitions by hand: |LTR| peaks, the
  time a wheel's ``airborne`` flag is set);
* ``stability.angle`` of a tilt-table scenario equals the tilt table run directly
  (``offhighway.tilt``) on the same vehicle;
* a metric and its scenarios of different kinds are refused when the study file is read;
* the default tractor in a turn round a 26 deg hill slides off the hill's contour before the end
  (the real-time model leaves the road's course: ``OffRoadError``): the design is scored on the
  record up to there, and the constraint ``runs to the end`` carries the share not driven.
"""

import tomllib

import numpy as np
import pytest

import offhighway as oh
from offhighway.channels import standard_channels
from offhighway.errors import InvalidValueError
from offhighway.result import Result
from offhighway.study.evaluate import COMPLETES, StudyContext, evaluate_design
from offhighway.study.metrics import parse_metric
from offhighway.study.spec import spec_from_dict


def _record(t, **channels):
    units = standard_channels()
    ch = {name: np.zeros_like(t) for name in units}
    for w in ("fl", "fr", "rl", "rr"):
        ch[f"tire_{w}.fz"] = np.full_like(t, 10e3)
    for key, values in channels.items():
        ch[key.replace("__", ".")] = np.asarray(values, dtype=float)
    return Result(t, ch, dict(units), {"model": "synthetic"})


def test_ltr_and_airborne_metrics_by_hand():
    t = np.arange(1000) * 0.01  # 10 s at 100 Hz
    ltr_r = 0.9 * np.sin(2 * np.pi * 0.5 * t)
    air = ((t >= 2.0) & (t < 2.35)).astype(float)  # 35 samples: 0.35 s off the ground
    air2 = ((t >= 5.0) & (t < 5.1)) | ((t >= 6.0) & (t < 6.25))  # 0.35 s in two hops
    res = _record(
        t,
        axle_f__ltr=-0.4 * np.ones_like(t),
        axle_r__ltr=ltr_r,
        tire_rl__airborne=air,
        tire_fr__airborne=air2.astype(float),
    )
    assert parse_metric("ltr.peak_front").value(res) == pytest.approx(0.4)
    assert parse_metric("ltr.peak_rear").value(res) == pytest.approx(np.max(np.abs(ltr_r)))
    assert parse_metric("ltr.peak").value(res) == pytest.approx(np.max(np.abs(ltr_r)))
    assert parse_metric("airborne.time").value(res) == pytest.approx(0.35)
    assert parse_metric("airborne.time", t_start=2.2).value(res) == pytest.approx(0.35)  # fr's hops
    assert parse_metric("airborne.time", t_start=7.0).value(res) == 0.0


SPEC = """
[study]
name = "limits"
vehicle = "default"
sampler = "random"
trials = 2

[[variables]]
path = "front_suspension.spring.rate"
low = 100000.0
high = 160000.0

[[load_cases]]
name = "as built"

[[scenarios]]
name = "hill"
maneuver = "slope-turn"
options = { cross = 26.0, speed_end = 7.0 }

[[scenarios]]
name = "tilt"
maneuver = "tilt-table"
options = { headings = [0.0], step = 5.0, resolution = 0.25 }

[[objectives]]
name = "roll"
metric = "roll.peak"
scenarios = ["hill"]

[[constraints]]
name = "rear wheel load"
metric = "tyre_load.min_ratio_rear"
aggregate = "min"
scenarios = ["hill"]
lower = 0.05

[[constraints]]
name = "stability"
metric = "stability.angle"
aggregate = "min"
scenarios = ["tilt"]
lower = 35.0
"""


@pytest.fixture(scope="module")
def spec():
    return spec_from_dict(tomllib.loads(SPEC), source="limits.toml")


def test_a_physical_limit_is_infeasible_with_its_values(spec):
    ctx = StudyContext(spec)
    out = evaluate_design(ctx, {})
    assert out.ok, out.reason
    assert len(out.limits) == 1 and out.limits[0].startswith("as built/hill: ran off the course")
    # the run got most of the way: the share not driven is small and positive
    assert 0.0 < out.constraints[COMPLETES] < 0.3
    assert out.constraints["rear wheel load"] == pytest.approx(
        0.05 - out.metrics["as built/hill/tyre_load.min_ratio_rear"]
    )
    assert np.isfinite(out.values[0]) and out.values[0] > np.radians(20.0)  # the roll on the 26 deg hill
    # the tilt-table scenario: the static stability angle, as the tilt table gives it directly
    direct = oh.tilt.tilt_table(
        ctx.vehicle({}, spec.load_cases[0]), ctx.maneuver(spec.load_cases[0], spec.scenarios[1])
    )
    assert out.metrics["as built/tilt/stability.angle"] == pytest.approx(direct.stability_angle("rt"))
    assert out.constraints["stability"] == pytest.approx(35.0 - direct.stability_angle("rt"))


def test_metric_kinds_must_match_their_scenarios():
    raw = tomllib.loads(SPEC)
    raw["constraints"][1]["scenarios"] = ["hill", "tilt"]
    with pytest.raises(InvalidValueError, match="tilt-table metric"):
        spec_from_dict(raw, source="limits.toml")
    raw = tomllib.loads(SPEC)
    del raw["objectives"][0]["scenarios"]  # all scenarios: the tilt one too
    with pytest.raises(InvalidValueError, match="time-history metric"):
        spec_from_dict(raw, source="limits.toml")

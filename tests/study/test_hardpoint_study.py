"""Hardpoint studies as users write them: bounds about the design value, a linkage that cannot
assemble or binds is an infeasible design with its reason, the report's kinematics panel, and the
bundled example run at small size."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError
from offhighway.study import kinematics_panel
from offhighway.study.evaluate import LINKAGE, StudyContext, evaluate_design, moves_linkage
from offhighway.study.report import ReportData, TrialRow, render_html
from offhighway.study.spec import spec_from_dict

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "front_axle_kinematics.toml"


def _raw(variables, vehicle="default"):
    return {
        "study": {"name": "hp", "vehicle": vehicle, "sampler": "random", "trials": 2},
        "variables": variables,
        "scenarios": [{"name": "bump", "maneuver": "bump", "options": {"duration": 0.3}}],
        "objectives": [{"metric": "seat.a_w_z"}],
    }


def test_relative_bounds_are_about_the_base_value():
    hp = oh.load_vehicle().front_suspension.hardpoints
    spec = spec_from_dict(
        _raw(
            [
                {"path": "front_suspension.hardpoints.R1.z", "delta": 0.02},
                {"path": "front_suspension.damper.coefficient", "low": 3000.0, "high": 9000.0},
            ]
        )
    )
    r1z, damper = spec.variables
    assert r1z.base == float(hp["R1"][2])
    assert (r1z.low, r1z.high) == (pytest.approx(hp["R1"][2] - 0.02), pytest.approx(hp["R1"][2] + 0.02))
    assert (damper.low, damper.high, damper.delta) == (3000.0, 9000.0, None)
    assert moves_linkage(spec)


@pytest.mark.parametrize(
    "var, why",
    [
        ({"path": "front_suspension.hardpoints.R1.z", "delta": 0.02, "low": 0.4}, "not both"),
        ({"path": "front_suspension.hardpoints.R1.z", "delta": 0.0}, "> 0"),
        ({"path": "front_suspension.hardpoints.R1.z", "delta": -0.01}, "> 0"),
        ({"path": "front_suspension.hardpoints.R1", "delta": 0.01}, "need a number"),
        ({"path": "front_suspension.damper.coefficient", "delta": 1e9, "log": True}, "log-scale"),
    ],
)
def test_bad_relative_bounds_are_refused_naming_the_field(var, why):
    with pytest.raises(InvalidValueError, match=why) as info:
        spec_from_dict(_raw([var]))
    assert info.value.field.startswith("variables[0]")


def _ctx(variables):
    return StudyContext(spec_from_dict(_raw(variables)))


def test_a_linkage_that_cannot_assemble_is_infeasible_with_its_reason():
    """A tie rod of 5 cm (inner joint moved next to the outer one) passes its dead centre within
    the rack stroke: the design is complete, infeasible and says why."""
    ctx = _ctx([{"path": "front_suspension.hardpoints.N.y", "low": 0.3, "high": 0.76}])
    out = evaluate_design(ctx, {"front_suspension.hardpoints.N.y": 0.75})
    assert out.ok and out.runs == 0
    assert out.constraints[LINKAGE] == 1.0 and out.values == [math.inf]
    assert "cannot assemble" in out.reason and "rack" in out.reason
    good = evaluate_design(ctx, {"front_suspension.hardpoints.N.y": 0.34})
    assert good.ok and good.constraints[LINKAGE] == 0.0 and math.isfinite(good.values[0])


def test_a_damper_that_lengthens_in_bump_binds():
    """The damper's lower mount above its upper one (R2 at z = 1.02 m): bump lengthens it."""
    ctx = _ctx([{"path": "front_suspension.hardpoints.R1.z", "low": 0.4, "high": 1.3}])
    out = evaluate_design(ctx, {"front_suspension.hardpoints.R1.z": 1.25})
    assert out.ok and out.constraints[LINKAGE] == 1.0
    assert "does not shorten in bump" in out.reason


def test_design_metrics_carry_the_kinematics():
    """The stored numbers are the bench's own: the motion ratio equals -d(damper length)/d(travel)
    solved at +-1 mm of travel."""
    from offhighway.kinematics import solve, template_for

    ctx = _ctx([{"path": "front_suspension.hardpoints.R1.z", "delta": 0.02}])
    out = evaluate_design(ctx, {})
    assert out.ok
    km = {k[len(kinematics_panel.PREFIX) :]: v for k, v in out.metrics.items() if k.startswith(kinematics_panel.PREFIX)}
    assert set(km) == set(kinematics_panel.QUANTITIES)
    tpl = template_for(ctx.base, "left")
    h = 1e-3
    lengths = tpl.damper_length(solve(tpl, [-h, h], [0.0, 0.0]).q)
    assert km["motion_ratio"] == pytest.approx(-(lengths[1] - lengths[0]) / (2 * h), rel=1e-5)


def _report(kin):
    base = TrialRow(
        number=-1,
        state="COMPLETE",
        params={"x": 0.45},
        values={"f": 1.0},
        constraints={},
        metrics={kinematics_panel.PREFIX + n: v for n, v in kin.items()},
    )
    rows = [
        TrialRow(
            number=i,
            state="COMPLETE",
            params={"x": 0.44 + 0.01 * i},
            values={"f": 1.0 - 0.1 * i},
            constraints={},
            metrics={kinematics_panel.PREFIX + n: v * (1 + 0.1 * i) for n, v in kin.items()},
        )
        for i in range(3)
    ]
    return ReportData(
        title="t",
        study_name="t",
        storage="sqlite:///x.db",
        variables=[{"name": "x", "low": 0.4, "high": 0.5, "log": False, "choices": None}],
        objectives=[{"name": "f", "direction": "minimize", "unit": "-", "doc": ""}],
        constraints=[],
        trials=rows,
        baseline=base,
        importances={},
        histories={},
        history_channels=[],
        seat_values={},
        notes=[],
    )


def test_report_panel_shows_each_pareto_design_against_the_baseline():
    kin = {"motion_ratio": 0.8, "roll_centre_height": 0.3, "camber_gain": -5.0, "bump_steer": 0.4, "anti_dive": 0.2}
    page = render_html(_report(kin))
    assert "Kinematics of the Pareto designs" in page
    section = page[page.index("id=kinematics") :]
    assert "motion ratio" in section and "anti-dive [%]" in section and "<td>trial 2</td>" in section
    assert "data:image/png;base64," in section
    # trial 2 (the best) is 20 % above the baseline in every number: its roll-centre height in mm
    assert "<td>360 <small>(+60)</small></td>" in section
    plain = _report(kin)
    plain.baseline.metrics = {}
    assert "id=kinematics" not in render_html(plain)  # no linkage moved: no panel


@pytest.mark.slow
def test_the_example_runs_at_small_size(tmp_path):
    """examples/front_axle_kinematics.toml with 3 trials, its maneuvers cut short."""
    from offhighway.fileio import parse_toml
    from offhighway.study import Study

    raw = parse_toml(EXAMPLE.read_text(), str(EXAMPLE))
    raw = copy.deepcopy(raw)
    raw["study"].update(trials=3, startup_trials=2, population=2)
    for sc in raw["scenarios"]:
        sc.setdefault("options", {})["duration"] = 2.0
    for o in raw["objectives"]:
        o["t_start"] = 0.5
    spec = spec_from_dict(raw, source=str(tmp_path / "kin.toml"))
    assert [v.delta for v in spec.variables] == [0.03, 0.02, 0.015]
    st = Study(spec, f"sqlite:///{tmp_path / 'kin.db'}")
    summary = st.run(workers=0, progress=False)
    assert summary["finished"] == 3 and summary["failed"] == 0
    rows = [r for r in st.trials() if r.state == "COMPLETE"]
    assert len(rows) == 3 and all(kinematics_panel.PREFIX + "motion_ratio" in r.metrics for r in rows)
    assert summary["caches"]["kc_tables"]["misses"] <= 3  # one solve per design, not per load case
    page = st.report(tmp_path / "report").read_text()
    assert "Kinematics of the Pareto designs" in page
    for v in spec.variables:
        assert all(v.low <= r.params[v.name] <= v.high for r in rows)
    assert np.isfinite([r.values["seat a_v"] for r in rows]).all()

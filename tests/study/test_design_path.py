"""A design reaches the model by one path: ``Vehicle.with_changes`` with the load case's masses.
Each (design, load case, scenario) result is the plain single run of that vehicle, bit for bit; a
Magic Formula coefficient is a study variable like any key; the worker hashes its inputs once."""

import numpy as np
import pytest

import offhighway as oh
from offhighway.study import evaluate as ev
from offhighway.study.spec import load_spec

from .conftest import small_study_text

TYRE_VARIABLE = """
[[variables]]
name = "front grip"
path = "tire.front.LMUY"
low = 0.7
high = 1.0
"""


@pytest.fixture
def spec(tmp_path):
    text = small_study_text(name="path")
    head, sep, tail = text.partition("[[load_cases]]")
    path = tmp_path / "path.toml"
    path.write_text(head + TYRE_VARIABLE + "\n" + sep + tail)
    return load_spec(path)


def test_a_design_run_is_the_single_run_of_its_vehicle(spec):
    ctx = ev.context(spec)
    params = {
        "front_suspension.damper.coefficient": 5000.0,
        "front_suspension.spring.rate": 140000.0,
        "front grip": 0.8,
    }
    changes = ev.design_changes(ctx.base, spec.variables, params, source=spec.source)
    assert changes["tire.front.LMUY"] == 0.8
    lc = spec.load_cases[1]  # the rear implement
    sc = spec.scenarios[0]
    res = ctx.run(changes, lc, sc)
    # built by hand from the public API: the file's vehicle, the design, the implement
    base = oh.load_vehicle("default")
    implement = lc.masses[0]
    veh = base.with_changes(changes).with_masses(
        [
            {
                "name": "implement",
                "mass": implement.mass,
                "position": list(implement.position),
                "inertia": list(implement.inertia),
            }
        ]
    )
    assert veh.tire("front").params["LMUY"] == 0.8
    man = oh.maneuvers.standard(sc.maneuver, base.with_masses(lc.masses), **sc.options)
    single = oh.simulate(veh, man, model="rt")
    for name in single.names():
        assert np.array_equal(single[name], res[name]), name


def test_the_baseline_value_of_a_tyre_variable_is_the_tyres(spec):
    from offhighway.study.design import base_value

    ctx = ev.context(spec)
    var = next(v for v in spec.variables if v.name == "front grip")
    assert base_value(ctx.base, var) == ctx.base.tire("front").params["LMUY"]


def test_the_worker_hashes_its_inputs_once_per_study(spec, monkeypatch):
    from offhighway.study import spec as spec_module

    calls = []
    real = spec_module._vehicle_digests
    monkeypatch.setattr(spec_module, "_vehicle_digests", lambda v: calls.append(v) or real(v))
    ev._SPECS.clear()
    ev._CONTEXTS.clear()
    design = {"front_suspension.damper.coefficient": 5000.0}
    small = {**spec.raw, "scenarios": [{"name": "rough", "maneuver": "bump", "options": {"duration": 0.2}}]}
    for _ in range(3):  # three batches of one study in one worker
        out = ev.evaluate_designs(small, spec.source, [design])
        assert out[0].runs > 0 or out[0].reason
    assert len(calls) == 1

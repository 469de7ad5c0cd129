"""A design's vehicle is derived once per load case: the linkage check and the runs of a design
share it, kept by the exact values of the design's changes and the load case (derivations
counted, not timed)."""

from __future__ import annotations

import numpy as np
import pytest

import offhighway as oh
from offhighway.study.evaluate import StudyContext, changes_key, evaluate_design
from offhighway.study.spec import spec_from_dict
from offhighway.vehicle.model import Vehicle

R1Z = "front_suspension.hardpoints.R1.z"
LOAD_CASES = [
    {"name": "as built"},
    {"name": "front ballast", "masses": [{"mass": 500.0, "position": [0.9, 0.0, 0.75]}]},
]


def _ctx() -> StudyContext:
    return StudyContext(
        spec_from_dict(
            {
                "study": {"name": "design vehicles", "vehicle": "default", "sampler": "random", "trials": 2},
                "variables": [{"path": R1Z, "delta": 0.01}],
                "load_cases": LOAD_CASES,
                "scenarios": [{"name": "bump", "maneuver": "bump", "options": {"duration": 0.2}}],
                "objectives": [{"metric": "seat.a_w_z"}],
            }
        )
    )


@pytest.fixture
def derivations(monkeypatch) -> list:
    """The changes of every :meth:`Vehicle.with_changes` call while the test runs."""
    calls: list = []
    original = Vehicle.with_changes

    def counting(self, changes, masses=None):
        calls.append(dict(changes))
        return original(self, changes, masses=masses)

    monkeypatch.setattr(Vehicle, "with_changes", counting)
    return calls


def _r1(z) -> dict:
    x, y, _z = (float(v) for v in oh.load_vehicle().front_suspension.hardpoints["R1"])
    return {"front_suspension.hardpoints.R1": [x, y, z]}


def test_a_design_vehicle_is_kept_by_its_changes_and_load_case(derivations):
    ctx = _ctx()
    lc0, lc1 = ctx.spec.load_cases
    z = float(oh.load_vehicle().front_suspension.hardpoints["R1"][2]) + 0.004
    veh = ctx.vehicle(_r1(z), lc0)
    assert len(derivations) == 1
    # the same values (a fresh dict, NumPy floats) hit
    assert ctx.vehicle(_r1(np.float64(z)), lc0) is veh and len(derivations) == 1
    # another load case of the same design misses, then hits
    ballasted = ctx.vehicle(_r1(z), lc1)
    assert len(derivations) == 2 and ballasted is not veh
    assert ballasted.total_mass == pytest.approx(veh.total_mass + 500.0)
    assert ctx.vehicle(_r1(z), lc1) is ballasted and len(derivations) == 2
    # a value one ulp away is another design: derived anew, on the moved hardpoint
    z2 = float(np.nextafter(z, 1.0))
    other = ctx.vehicle(_r1(z2), lc0)
    assert len(derivations) == 3 and other is not veh
    assert other.front_suspension.hardpoints["R1"][2] == z2
    # the base design is no derivation at all
    assert ctx.vehicle({}, lc0) is ctx.load_case_vehicle(lc0) and len(derivations) == 3


def test_changes_key_is_exact():
    assert changes_key({"a": 0.1, "b": [1.0, 2.0]}) == changes_key({"b": np.array([1.0, 2.0]), "a": np.float64(0.1)})
    assert changes_key({"a": 0.1}) != changes_key({"a": float(np.nextafter(0.1, 1.0))})
    assert changes_key({"a": 0.0}) != changes_key({"a": -0.0})
    assert len({changes_key({"a": v}) for v in (1, 1.0, True)}) == 3
    assert changes_key({"a": object()}) is None


def test_a_hardpoint_design_derives_one_vehicle_per_load_case(derivations):
    """The linkage check (on the first load case's vehicle) and the runs share the vehicles."""
    ctx = _ctx()
    z = float(oh.load_vehicle().front_suspension.hardpoints["R1"][2]) - 0.003
    out = evaluate_design(ctx, {R1Z: z})
    assert out.ok and out.runs == 2, out.reason
    assert len(derivations) == 2
    assert all(c["front_suspension.hardpoints.R1"][2] == z for c in derivations)

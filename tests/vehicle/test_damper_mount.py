"""Where the double wishbone's damper is mounted: the study's template (R1 on the spindle) is
the default of schema-version-2 files, version-1 files keep R1 on the lower wishbone, and the
two K&C solvers (the loop solver and the multibody bench) agree on every mount."""

import copy
from pathlib import Path

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError
from offhighway.kinematics import kc_tables
from offhighway.realtime import simulate_rt
from offhighway.vehicle.loader import vehicle_from_dict

DATA = Path(oh.load_vehicle().source).parent


def _vehicle(data):
    return vehicle_from_dict(data, source="<test>", base_dir=DATA)


def test_the_bundled_tractor_follows_the_studys_template_and_old_files_keep_their_mount():
    assert oh.load_vehicle().front_suspension.damper_mount == "spindle"
    hydro = oh.load_vehicle("hydro")  # a schema-version-1 file
    assert hydro.raw["meta"]["schema_version"] == 1 and hydro.front_suspension.damper_mount == "lower_wishbone"
    assert oh.load_vehicle("mcpherson").front_suspension.damper_mount == "spindle"


def test_a_version_1_file_runs_exactly_as_the_same_file_with_the_mount_spelled_out():
    v1 = oh.load_vehicle("hydro").raw
    data = copy.deepcopy(dict(v1))
    data["front_suspension"].pop("strut")
    a = _vehicle(data)
    data2 = copy.deepcopy(data)
    data2["meta"]["schema_version"] = 2
    data2["front_suspension"]["damper_mount"] = "lower_wishbone"
    b = _vehicle(data2)
    man = oh.maneuvers.standard("bump", a, duration=2.0)
    ra, rb = simulate_rt(a, man), simulate_rt(b, man)
    for name in ("susp_fl.travel", "susp_fl.damper_length", "tire_fl.fz", "chassis.pitch"):
        assert np.array_equal(ra[name], rb[name]), name


@pytest.mark.parametrize("mount", ["spindle", "lower_wishbone", "upper_wishbone"])
def test_both_kc_solvers_agree_on_the_damper_for_every_mount(mount):
    data = copy.deepcopy(dict(oh.load_vehicle().raw))
    data["front_suspension"]["damper_mount"] = mount
    veh = _vehicle(data)
    grid = dict(travel=(-0.04, 0.04, 5), rack=(-0.05, 0.05, 3))
    loop, mb = kc_tables(veh, **grid), kc_tables(veh, solver="multibody", **grid)
    for side in ("left", "right"):
        np.testing.assert_allclose(loop.get(side, "damper_length"), mb.get(side, "damper_length"), atol=1e-7)
    if mount == "spindle":
        # the spindle point moves with the wheel: the strut shortens by ~0.9 of the travel
        L = loop.get("left", "damper_length")[:, 1]
        assert 0.85 < -(L[-1] - L[0]) / 0.08 < 0.95


def test_a_mcpherson_strut_refuses_a_wishbone_mount_and_versions_are_checked():
    data = copy.deepcopy(dict(oh.load_vehicle("mcpherson").raw))
    data["front_suspension"]["damper_mount"] = "lower_wishbone"
    with pytest.raises(InvalidValueError, match=r"front_suspension\.damper_mount.*upright"):
        _vehicle(data)
    data = copy.deepcopy(dict(oh.load_vehicle().raw))
    data["meta"]["schema_version"] = 3
    with pytest.raises(InvalidValueError, match=r"meta\.schema_version"):
        _vehicle(data)

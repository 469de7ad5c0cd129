"""What produced a result: both models record the vehicle (name, source, digests of its data and
of its tyre files), the maneuver's description with its options and the package version; a
result read back from CSV or MDF4 gives them back, and two variants differ in their data digest.

The digests are checked against hashlib on the files' own bytes (independent of the code's cache);
the data digest changes with a one-field change and with an added mass, and a saved copy names
its own file as the source."""

import hashlib
import json

import pytest

import offhighway as oh
from offhighway.result import Result


@pytest.fixture(scope="module")
def runs():
    veh = oh.load_vehicle()
    man = oh.maneuvers.standard("bump", veh, duration=0.3)
    return veh, oh.simulate(veh, man, model="rt"), oh.simulate(veh, man, model="mb")


def test_both_models_record_the_vehicle_and_the_maneuver(runs):
    veh, rt, mb = runs
    for res in (rt, mb):
        v = res.meta["vehicle"]
        assert v["name"] == veh.name and v["source"] == veh.source
        assert v["file_sha256"] == hashlib.sha256(open(veh.source, "rb").read()).hexdigest()
        for axle in ("front", "rear"):
            path = veh.tire_files[axle]
            assert v["tires"][axle] == {
                "path": str(path),
                "sha256": hashlib.sha256(open(path, "rb").read()).hexdigest(),
            }
        assert res.meta["maneuver_spec"]["name"] == "bump" and res.meta["maneuver_spec"]["duration"] == 0.3
        assert res.meta["version"] == oh.__version__
    assert rt.meta["vehicle"] == mb.meta["vehicle"]


def test_results_read_back_with_their_provenance(runs, tmp_path):
    _veh, rt, _mb = runs
    for name in ("r.csv", "r.mf4"):
        rt.write(tmp_path / name)
        back = Result.read(tmp_path / name)
        assert back.meta["vehicle"] == json.loads(json.dumps(rt.meta["vehicle"]))
        assert back.meta["maneuver_spec"]["name"] == "bump"


def test_the_data_digest_follows_the_data(runs, tmp_path):
    from offhighway.vehicle.provenance import vehicle_provenance

    veh = runs[0]
    saved = oh.load_vehicle(veh.save(tmp_path / "copy.toml"))
    a, b = vehicle_provenance(veh), vehicle_provenance(saved)
    assert a["source"] != b["source"]
    changed = vehicle_provenance(veh.with_changes({"front_suspension.damper.coefficient": 9000.0}))
    assert changed["data_sha256"] != a["data_sha256"]
    heavier = vehicle_provenance(veh.with_masses([{"name": "w", "mass": 300.0, "position": [0.9, 0.0, 0.7]}]))
    assert heavier["added_masses"] == ["w"] and heavier["data_sha256"] != a["data_sha256"]

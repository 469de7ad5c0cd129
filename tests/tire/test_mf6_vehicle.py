"""Both vehicle models on MF 6.1 tyres: the bundled tractor with its tyres replaced (through the
vehicle file's ``tires.front`` / ``tires.rear``) by the MF 6.1 test files of its size
(``tests/data/tir/README.md``)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

import offhighway as oh
from offhighway.tire.coefficients import INDEX as TYRE_INDEX
from offhighway.vehicle.changes import with_changes
from offhighway.vehicle.loader import default_vehicle_path, vehicle_from_dict

DATA = Path(__file__).resolve().parents[1] / "data" / "tir"
FRONT61 = DATA / "mf61_front_540_65R28.tir"
REAR61 = DATA / "mf61_rear_650_65R38.tir"


def _tractor(front=FRONT61, rear=REAR61):
    base = oh.vehicle.load_vehicle()
    data = with_changes(base.raw, {"tires.front": str(front), "tires.rear": str(rear)})
    return vehicle_from_dict(data, source="tractor on MF 6.1 tyres", base_dir=default_vehicle_path().parent)


def _at_pressure(tmp_path, src, pres):
    """A copy of the MF 6.1 file ``src`` inflated to ``pres`` [Pa] (INFLPRES)."""
    text = src.read_text()
    old = next(l for l in text.splitlines() if l.startswith("INFLPRES"))
    out = tmp_path / src.name
    out.write_text(text.replace(old, f"INFLPRES = {pres:g}"))
    return out


def test_rt_model_runs_on_mf61_tyres(tmp_path):
    veh = _tractor()
    assert veh.tire("front").mf_version == 61 and veh.tire("rear").pressure == 140000.0
    man = oh.maneuvers.standard("step-steer", veh, duration=1.5)
    res = oh.simulate(veh, man, model="rt", duration=1.5)
    res.check_finite()
    assert len(res.t) > 100 and np.ptp(res["chassis.yaw_rate"]) > 0.05
    # the packed parameters carry the tyre's pressure: a softer rear tyre changes the run
    soft = _tractor(rear=_at_pressure(tmp_path, REAR61, 8.0e4))
    assert soft.tire("rear").pressure == 8.0e4
    res2 = oh.simulate(soft, oh.maneuvers.standard("step-steer", soft, duration=1.5), model="rt", duration=1.5)
    res2.check_finite()
    assert not np.allclose(res2["chassis.yaw_rate"], res["chassis.yaw_rate"], rtol=1e-6, atol=1e-9)


def test_both_models_pack_the_mf6_tyre():
    """The per-wheel pack both models build (wheel.tire_on_road.pack_tire) carries the MF 6.x slots."""
    from offhighway.wheel.tire_on_road import pack_tire

    veh = _tractor()
    for axle, pres in (("front", 160000.0), ("rear", 140000.0)):
        for side in ("left", "right"):
            tp, vt, extra = pack_tire(veh.tire(axle), side)
            assert tp[TYRE_INDEX["MFVER"]] == 61 and tp[TYRE_INDEX["PRES"]] == pres
            assert np.all(np.isfinite(vt)) and np.all(np.isfinite(extra))


@pytest.mark.skipif(importlib.util.find_spec("exudyn") is None, reason="Exudyn (multibody model) not installed")
def test_mb_model_runs_on_mf61_tyres():
    veh = _tractor()
    man = oh.maneuvers.standard("step-steer", veh, duration=0.5)
    res = oh.simulate(veh, man, model="mb", duration=0.5)
    res.check_finite()
    assert len(res.t) > 10


def _at_front_pressure(pressure):
    import copy

    data = copy.deepcopy(_tractor().raw)
    data["tires"]["front_pressure"] = pressure
    return vehicle_from_dict(data, source=f"tractor at {pressure:g} Pa front", base_dir=default_vehicle_path().parent)


@pytest.mark.skipif(importlib.util.find_spec("exudyn") is None, reason="Exudyn (multibody model) not installed")
def test_both_models_sit_lower_on_softer_front_tyres():
    """``tires.front_pressure`` reaches both models: at 120 kPa (PFZ1 = 0.7: 17.5 % softer) the
    chassis starts lower, by a part of the front tyres' extra static deflection that the
    equilibrium gives by hand (Fz (1/k_soft - 1/k); the rear tyres are unchanged, so the chassis
    reference point drops by less than that)."""
    from offhighway.vehicle.equilibrium import equilibrium

    base, soft = _tractor(), _at_front_pressure(1.2e5)
    extra = equilibrium(base).refined["R_w_load_f"] - equilibrium(soft).refined["R_w_load_f"]
    assert 5e-3 < extra < 2e-2
    for model in ("rt", "mb"):
        z = [
            oh.simulate(v, oh.maneuvers.standard("step-steer", v, duration=0.1), model=model, duration=0.1)[
                "chassis.z"
            ][0]
            for v in (base, soft)
        ]
        assert 0.2 * extra < z[0] - z[1] < extra, model


def test_the_vehicle_file_sets_the_tyre_pressure():
    """``tires.front_pressure`` inflates the front MF 6.1 tyres: the tyre pack and the real-time
    model's parameter array carry it, and the static equilibrium's vertical stiffness is the file's at that pressure, by hand:
    380 kN/m x (1 + PFZ1 dpi) with PFZ1 = 0.7, dpi = (120 - 160) / 160 -> 313.5 kN/m."""
    from offhighway.vehicle.equilibrium import equilibrium
    from offhighway.wheel.tire_on_road import pack_tire
    import copy

    base = _tractor()
    data = copy.deepcopy(base.raw)
    data["tires"]["front_pressure"] = 1.2e5
    veh = vehicle_from_dict(data, source="tractor at 1.2 bar front", base_dir=default_vehicle_path().parent)
    assert veh.tire("front").pressure == 1.2e5 and veh.tire("rear").pressure == 140000.0
    assert pack_tire(veh.tire("front"), "left")[0][TYRE_INDEX["PRES"]] == 1.2e5
    # the real-time model's parameter array: fl, fr, rl, rr tyre packs in its tyre block
    from offhighway.realtime.layout import P_TY_N, P_TY_OFF
    from offhighway.realtime.run import prepare

    p = prepare(veh, oh.maneuvers.standard("step-steer", veh, duration=0.2)).p
    off, n = int(p[P_TY_OFF]), int(p[P_TY_N])
    assert [p[off + i * n + TYRE_INDEX["PRES"]] for i in range(4)] == [1.2e5, 1.2e5, 140000.0, 140000.0]
    k = equilibrium(veh).inputs["k_z_tire_f"]
    assert k == pytest.approx(380000.0 * (1 + 0.7 * (1.2e5 - 1.6e5) / 1.6e5), rel=1e-12)
    assert equilibrium(base).inputs["k_z_tire_f"] == 380000.0
    # softer front tyres sit lower: the loaded radius follows (eq. 3.5 at the lower stiffness)
    assert equilibrium(veh).refined["R_w_load_f"] < equilibrium(base).refined["R_w_load_f"]


def test_a_pressure_for_an_mf52_tyre_is_refused():
    import copy

    from offhighway.errors import InvalidValueError

    data = copy.deepcopy(oh.vehicle.load_vehicle().raw)
    data["tires"]["rear_pressure"] = 1.2e5
    with pytest.raises(InvalidValueError, match="tires.rear_pressure") as info:
        vehicle_from_dict(data, source="bundled at 1.2 bar", base_dir=default_vehicle_path().parent)
    assert "MF 5.2" in str(info.value)


def test_a_vehicle_with_a_tyre_pressure_goes_through_the_sensitivity_and_design_helpers(tmp_path):
    """The [tires] table's pressures are numbers, not tyre paths: the stability sensitivity's and
    the design study's vehicle rewrites keep them and resolve only the tyre files."""
    import copy

    from offhighway.analysis.along import PARAMETERS, modified_vehicle
    from offhighway.study.design import design_file_data

    data = copy.deepcopy(_tractor().raw)
    data["tires"]["front_pressure"] = 1.2e5
    veh = vehicle_from_dict(data, source=str(default_vehicle_path()), base_dir=default_vehicle_path().parent)
    spec = PARAMETERS["front tyre VERTICAL_STIFFNESS"]
    varied = modified_vehicle(veh, spec, 1.1, tmp_path)
    assert varied.tire("front").pressure == 1.2e5 and varied.tire_pressures["rear"] is None
    rewritten = design_file_data(veh, {"masses.m_sp": 4600.0})
    assert rewritten["tires"]["front_pressure"] == 1.2e5 and Path(rewritten["tires"]["front"]).is_absolute()

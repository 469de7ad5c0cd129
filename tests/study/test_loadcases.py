"""Load cases against hand calculations: the combined sprung body (parallel-axis theorem) for
round numbers, and the static axle loads of the loaded tractor against a moment balance."""
import numpy as np
import pytest

import offhighway as oh
from offhighway.realtime.batch import vary_vehicle
from offhighway.study.loadcases import combined_sprung_body, load_case_changes
from offhighway.study.spec import LoadCase, PointMass


def test_round_numbers_by_hand():
    # 1000 kg at (-1, 0, 1) with diag(100, 200, 300); + 1000 kg point at (1, 0, 1)
    # -> 2000 kg at (0, 0, 1); Iyy = 200 + 1000*1 + 1000*1 = 2200, Izz = 300 + 2000 = 2300, Ixx = 100
    m, c, inertia = combined_sprung_body(1000.0, [-1.0, 0.0, 1.0], np.diag([100.0, 200.0, 300.0]),
                                         [PointMass("p", 1000.0, (1.0, 0.0, 1.0))])
    assert m == 2000.0
    np.testing.assert_allclose(c, [0.0, 0.0, 1.0])
    np.testing.assert_allclose(inertia, np.diag([100.0, 2200.0, 2300.0]), atol=1e-9)
    # a mass above: xz products appear with the right sign (-m dx dz)
    m, c, inertia = combined_sprung_body(1000.0, [0.0, 0.0, 0.0], np.zeros((3, 3)),
                                         [PointMass("p", 1000.0, (2.0, 0.0, 2.0), (10.0, 20.0, 30.0))])
    # CoG (1, 0, 1); each part at distance (+-1, 0, +-1): Ixz = -sum m dx dz = -2000
    np.testing.assert_allclose(c, [1.0, 0.0, 1.0])
    np.testing.assert_allclose(inertia, [[2010.0, 0.0, -2000.0], [0.0, 4020.0, 0.0], [-2000.0, 0.0, 2030.0]])


@pytest.mark.parametrize("mass, x, z", [(800.0, 0.9, 0.75), (1200.0, -3.9, 0.9)])
def test_axle_loads_follow_the_moment_balance(mass, x, z):
    veh = oh.load_vehicle()
    loaded = vary_vehicle(veh, load_case_changes(veh, LoadCase("lc", masses=(PointMass("m", mass, (x, 0.0, z)),))))
    eq0, eq1 = oh.equilibrium(veh).refined, oh.equilibrium(loaded).refined
    w, g = veh.geometry["w"], veh.geometry["g"]
    # the mass m at x (ahead of the front axle +) shares m g (w + x)/w onto the front axle
    d_front = 2 * (eq1["Fz_tire_f"] - eq0["Fz_tire_f"])
    d_rear = 2 * (eq1["Fz_tire_r_refined"] - eq0["Fz_tire_r_refined"])
    assert d_front == pytest.approx(mass * g * (w + x) / w, rel=1e-9)
    assert d_front + d_rear == pytest.approx(mass * g, rel=1e-9)


def test_no_masses_no_changes():
    assert load_case_changes(oh.load_vehicle(), LoadCase("empty")) == {}


def test_a_vehicle_file_in_other_units_is_refused_with_the_field(tmp_path):
    import shutil
    from offhighway.errors import InvalidValueError
    from offhighway.vehicle.loader import bundled_vehicle_path
    src = bundled_vehicle_path("default")
    text = src.read_text().replace("w_f = 1.775 ", 'w_f = "1775 mm" ', 1)
    assert 'w_f = "1775 mm"' in text
    path = tmp_path / "mm.toml"
    path.write_text(text)
    for f in (src.parent / "tires").iterdir():
        (tmp_path / "tires").mkdir(exist_ok=True)
        shutil.copy(f, tmp_path / "tires" / f.name)
    veh = oh.load_vehicle(path)
    with pytest.raises(InvalidValueError) as exc:
        load_case_changes(veh, LoadCase("lc", masses=(PointMass("m", 500.0, (0.5, 0.0, 0.8)),)))
    assert exc.value.field == "geometry.w_f"

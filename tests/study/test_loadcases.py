"""Load cases against hand calculations: the combined sprung body (parallel-axis theorem) for
round numbers, and the static axle loads of the loaded tractor (a load case's masses put on the
vehicle by ``Vehicle.with_masses``, as a study's context does) against a moment balance."""

import numpy as np
import pytest

import offhighway as oh
from offhighway.vehicle.masses import combined_body as combined_sprung_body
from offhighway.study.spec import LoadCase, PointMass


def test_round_numbers_by_hand():
    # 1000 kg at (-1, 0, 1) with diag(100, 200, 300); + 1000 kg point at (1, 0, 1)
    # -> 2000 kg at (0, 0, 1); Iyy = 200 + 1000*1 + 1000*1 = 2200, Izz = 300 + 2000 = 2300, Ixx = 100
    m, c, inertia = combined_sprung_body(
        1000.0, [-1.0, 0.0, 1.0], np.diag([100.0, 200.0, 300.0]), [PointMass("p", 1000.0, (1.0, 0.0, 1.0))]
    )
    assert m == 2000.0
    np.testing.assert_allclose(c, [0.0, 0.0, 1.0])
    np.testing.assert_allclose(inertia, np.diag([100.0, 2200.0, 2300.0]), atol=1e-9)
    # a mass above: xz products appear with the right sign (-m dx dz)
    m, c, inertia = combined_sprung_body(
        1000.0, [0.0, 0.0, 0.0], np.zeros((3, 3)), [PointMass("p", 1000.0, (2.0, 0.0, 2.0), (10.0, 20.0, 30.0))]
    )
    # CoG (1, 0, 1); each part at distance (+-1, 0, +-1): Ixz = -sum m dx dz = -2000
    np.testing.assert_allclose(c, [1.0, 0.0, 1.0])
    np.testing.assert_allclose(inertia, [[2010.0, 0.0, -2000.0], [0.0, 4020.0, 0.0], [-2000.0, 0.0, 2030.0]])


@pytest.mark.parametrize("mass, x, z", [(800.0, 0.9, 0.75), (1200.0, -3.9, 0.9)])
def test_axle_loads_follow_the_moment_balance(mass, x, z):
    veh = oh.load_vehicle()
    loaded = veh.with_masses(LoadCase("lc", masses=(PointMass("m", mass, (x, 0.0, z)),)).masses)
    eq0, eq1 = oh.equilibrium(veh).refined, oh.equilibrium(loaded).refined
    w, g = veh.geometry["w"], veh.geometry["g"]
    # the mass m at x (ahead of the front axle +) shares m g (w + x)/w onto the front axle
    d_front = 2 * (eq1["Fz_tire_f"] - eq0["Fz_tire_f"])
    d_rear = 2 * (eq1["Fz_tire_r_refined"] - eq0["Fz_tire_r_refined"])
    assert d_front == pytest.approx(mass * g * (w + x) / w, rel=1e-9)
    assert d_front + d_rear == pytest.approx(mass * g, rel=1e-9)


def test_a_vehicle_file_in_other_units_takes_a_load_case_all_the_same(tmp_path):
    """A file giving w_f in mm loads a load case's masses (SI) to the same tractor as the SI file."""
    import shutil
    from offhighway.vehicle.loader import bundled_vehicle_path

    src = bundled_vehicle_path("default")
    text = src.read_text().replace("w_f = 1.775 ", 'w_f = "1775 mm" ', 1)
    assert 'w_f = "1775 mm"' in text
    path = tmp_path / "mm.toml"
    path.write_text(text)
    for f in (src.parent / "tires").iterdir():
        (tmp_path / "tires").mkdir(exist_ok=True)
        shutil.copy(f, tmp_path / "tires" / f.name)
    masses = LoadCase("lc", masses=(PointMass("m", 500.0, (0.5, 0.0, 0.8)),)).masses
    in_mm = oh.load_vehicle(path).with_masses(masses)
    in_si = oh.load_vehicle().with_masses(masses)
    assert in_mm.masses["m_sp"] == in_si.masses["m_sp"]
    assert in_mm.geometry["w_f"] == pytest.approx(in_si.geometry["w_f"], rel=1e-14)
    assert in_mm.geometry["h_cog"] == pytest.approx(in_si.geometry["h_cog"], rel=1e-14)

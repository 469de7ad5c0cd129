"""The bundled hydro tractor: its strut holds the design position, gives a 1.5-2 Hz front ride
frequency, is reported by the CLI; bad strut values in the file are typed errors."""

import copy
import json
import subprocess
import sys

import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError
from offhighway.vehicle.loader import vehicle_from_dict


@pytest.fixture(scope="module")
def hydro():
    return oh.load_vehicle("hydro")


def test_hydro_tractor_strut_design_state_is_the_stand_in_spring_force(hydro):
    strut = hydro.front_suspension.strut
    assert strut is not None and strut.double_acting
    # the design state (the reference) is what the file's spring carries at the design length;
    # the ride frequency with the tyre in series is in tests/vehicle/test_strut_load.py
    fs = hydro.front_suspension
    assert strut.static_force == pytest.approx(float(fs.spring.force(fs.spring.design_length)))


def test_a_bad_strut_value_in_the_file_names_the_field(hydro):
    data = copy.deepcopy(dict(hydro.raw))
    data["front_suspension"]["strut"]["precharge_pressure"] = 6.0e6
    with pytest.raises(InvalidValueError, match=r"front_suspension\.strut\.precharge_pressure.*bottom"):
        vehicle_from_dict(data, source="hydro-variant.toml", base_dir=oh.vehicle.loader.default_vehicle_path().parent)
    data = copy.deepcopy(dict(hydro.raw))
    data["front_suspension"]["strut"]["piston_orifice"]["bump_aera"] = 1e-5
    with pytest.raises(InvalidValueError, match="bump_aera"):
        vehicle_from_dict(data, source="hydro-variant.toml", base_dir=oh.vehicle.loader.default_vehicle_path().parent)


def test_cli_strut_show_test_and_vehicle_show(tmp_path):
    def run(*args):
        out = subprocess.run([sys.executable, "-m", "offhighway", *args], capture_output=True, text=True, timeout=300)
        assert out.returncode == 0, out.stderr[-2000:]
        return out.stdout

    show = json.loads(run("strut", "show", "--vehicle", "hydro", "--json"))["strut"]
    assert show["piston_pressure_pa"] > show["annulus_pressure_pa"] > 0
    test = json.loads(
        run(
            "strut",
            "test",
            "--vehicle",
            "hydro",
            "--stroke-amplitude",
            "0.01",
            "--frequencies",
            "0.5,2",
            "--plot",
            str(tmp_path / "loops.png"),
            "--json",
        )
    )["results"]
    assert [r["frequency_hz"] for r in test] == [0.5, 2.0]
    assert test[1]["dynamic_stiffness_n_per_m"] > test[0]["dynamic_stiffness_n_per_m"] > 0
    assert (tmp_path / "loops.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    vshow = json.loads(run("vehicle", "show", "--vehicle", "hydro", "--json"))
    # levelled under the vehicle's own load: the equilibrium's front-corner load over the motion ratio
    from offhighway.kinematics import motion_ratio

    corner = oh.equilibrium(oh.load_vehicle("hydro")).refined["Fz_susp_f_corner"]
    assert vshow["strut"]["static_force_n"] == pytest.approx(corner / motion_ratio(oh.load_vehicle("hydro")))


@pytest.mark.parametrize(
    "path, value",
    [
        (("piston_diameter",), True),
        (("piston_diameter",), "eighty mm"),
        (("double_acting",), 1),
        (("piston_orifice", "bump_area"), "large"),
        (("piston_orifice", "rebound_area"), True),
    ],
)
def test_a_value_of_the_wrong_kind_names_the_field(hydro, path, value):
    data = copy.deepcopy(dict(hydro.raw))
    node = data["front_suspension"]["strut"]
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    with pytest.raises(InvalidValueError, match=r"front_suspension\.strut\." + r"\.".join(path)):
        vehicle_from_dict(data, source="hydro-variant.toml", base_dir=oh.vehicle.loader.default_vehicle_path().parent)

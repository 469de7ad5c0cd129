"""Added masses and the vehicle as a value: the parallel-axis combination against hand
calculations, `with_masses` against the study's load cases, a saved variant against the in-memory
one (bit-identical real-time runs), bad input typed, and `offhighway vehicle derive`."""

from __future__ import annotations

import contextlib
import io
import shutil

import numpy as np
import pytest

import offhighway as oh
from offhighway.cli import main
from offhighway.errors import InputError, InvalidValueError, UnitError, UnknownFieldError
from offhighway.study.spec import LoadCase, PointMass
from offhighway.vehicle.loader import bundled_vehicle_path
from offhighway.vehicle.masses import AddedMass, combined_body

FRONT_WEIGHTS = {"name": "front weights", "mass": 800, "position": [0.9, 0, 0.75], "inertia": [150, 40, 150]}
PRECHARGE = {"front_suspension.strut.precharge_pressure": 3.0e6}


@pytest.fixture(scope="module")
def hydro():
    return oh.load_vehicle("hydro")


@pytest.fixture(scope="module")
def ballasted(hydro):
    return hydro.with_masses([FRONT_WEIGHTS]).with_changes(PRECHARGE)


# ----------------------------------------------------------------------------- hand calculations
def test_two_point_masses_by_hand():
    # 2 kg at the origin, 6 kg at d = (4, 0, 3): CoG at 6/8 d = (3, 0, 2.25); about it the pair is
    # a point of the reduced mass mu = 2*6/8 = 1.5 kg at distance d:
    # Ixx = mu dz^2 = 13.5, Iyy = mu (dx^2 + dz^2) = 37.5, Izz = mu dx^2 = 24, Ixz = -mu dx dz = -18
    m, c, inertia = combined_body(2.0, [0.0, 0.0, 0.0], np.zeros(3), [AddedMass("b", 6.0, (4.0, 0.0, 3.0))])
    assert m == 8.0
    np.testing.assert_allclose(c, [3.0, 0.0, 2.25])
    np.testing.assert_allclose(inertia, [[13.5, 0.0, -18.0], [0.0, 37.5, 0.0], [-18.0, 0.0, 24.0]], atol=1e-12)


def test_two_half_boxes_make_the_whole_box():
    # a solid box a x b x c of mass M: I = M/12 (b^2 + c^2, a^2 + c^2, a^2 + b^2) about its centre;
    # its two halves along x are boxes a/2 x b x c of M/2 centred at x = -+a/4
    a, b, c, M = 1.2, 0.5, 0.3, 800.0

    def box(m, lx, ly, lz):
        return (m / 12 * (ly**2 + lz**2), m / 12 * (lx**2 + lz**2), m / 12 * (lx**2 + ly**2))

    centre = np.array([0.9, 0.0, 0.75])
    half = box(M / 2, a / 2, b, c)
    m, cog, inertia = combined_body(
        M / 2,
        centre - [a / 4, 0, 0],
        np.diag(half),
        [AddedMass("front half", M / 2, tuple(centre + [a / 4, 0, 0]), half)],
    )
    assert m == pytest.approx(M)
    np.testing.assert_allclose(cog, centre, atol=1e-12)
    np.testing.assert_allclose(inertia, np.diag(box(M, a, b, c)), atol=1e-9)


def test_vehicle_file_masses_give_the_hand_combined_body(hydro, ballasted):
    # 4490 kg at x = -1.775, z = 1.05 plus 800 kg at x = 0.9, z = 0.75
    m = 4490.0 + 800.0
    x = (4490.0 * -1.775 + 800.0 * 0.9) / m
    z = (4490.0 * 1.05 + 800.0 * 0.75) / m
    assert ballasted.masses["m_sp"] == pytest.approx(m, rel=1e-15)
    assert ballasted.geometry["w_f"] == pytest.approx(-x, rel=1e-14)
    assert ballasted.geometry["h_cog"] == pytest.approx(z, rel=1e-14)
    np.testing.assert_allclose(ballasted.bodies["sprung"].cog, [x, 0.0, z], rtol=1e-14)
    # Iyy: the file's 6500 + 4490 (dx^2 + dz^2) + 40 + 800 (dx^2 + dz^2) about the new CoG
    d_sp, d_fw = np.array([-1.775 - x, 1.05 - z]), np.array([0.9 - x, 0.75 - z])
    iyy = 6500.0 + 4490.0 * (d_sp @ d_sp) + 40.0 + 800.0 * (d_fw @ d_fw)
    ixz = -250.0 - 4490.0 * d_sp[0] * d_sp[1] - 800.0 * d_fw[0] * d_fw[1]
    inertia = ballasted.bodies["sprung"].inertia
    assert inertia[1, 1] == pytest.approx(iyy, rel=1e-12) and inertia[0, 2] == pytest.approx(ixz, rel=1e-12)
    # the file keeps the bare body; the seat (on the chassis) stays where the bare file puts it
    assert ballasted.bare_sprung.mass == hydro.masses["m_sp"] == 4490.0
    assert ballasted.raw["masses"]["m_sp"] == 4490.0
    np.testing.assert_array_equal(ballasted.geometry["seat_point"], hydro.geometry["seat_point"])
    assert ballasted.total_mass == pytest.approx(hydro.total_mass + 800.0)
    # the static loads follow the moment balance: m g (w + x)/w onto the front axle
    e0, e1 = oh.equilibrium(hydro).refined, oh.equilibrium(ballasted).refined
    w, g = hydro.geometry["w"], hydro.geometry["g"]
    assert 2 * (e1["Fz_tire_f"] - e0["Fz_tire_f"]) == pytest.approx(800.0 * g * (w + 0.9) / w, rel=1e-9)


def test_with_masses_takes_a_study_load_case_as_it_takes_a_table(hydro):
    """A study's load-case masses (PointMass objects) and the same mass as a table give the same
    vehicle; its sprung body is the hand parallel-axis sum: m' = m + 800, x' = (m x + 800 x_i)/m'."""
    lc = LoadCase("ballast", masses=(PointMass("weights", 800.0, (0.9, 0.0, 0.75), (150.0, 40.0, 150.0)),))
    a, b = hydro.with_masses([FRONT_WEIGHTS]), hydro.with_masses(lc.masses)
    assert a.masses["m_sp"] == b.masses["m_sp"] and a.geometry["w_f"] == b.geometry["w_f"]
    np.testing.assert_array_equal(a.bodies["sprung"].inertia, b.bodies["sprung"].inertia)
    m0, w_f0, h0 = hydro.masses["m_sp"], hydro.geometry["w_f"], hydro.geometry["h_cog"]
    m1 = m0 + 800.0
    assert a.masses["m_sp"] == pytest.approx(m1, rel=1e-15)
    assert a.geometry["w_f"] == pytest.approx(-(m0 * -w_f0 + 800.0 * 0.9) / m1, rel=1e-13)
    assert a.geometry["h_cog"] == pytest.approx((m0 * h0 + 800.0 * 0.75) / m1, rel=1e-13)
    # a load case on a vehicle that already carries masses adds to them (its bare body is the file's)
    both = a.with_masses(lc.masses)
    twice = hydro.with_masses([FRONT_WEIGHTS, dict(FRONT_WEIGHTS, name="again")])
    assert both.masses["m_sp"] == pytest.approx(twice.masses["m_sp"], rel=1e-15)
    assert both.geometry["w_f"] == pytest.approx(twice.geometry["w_f"], rel=1e-13)


# ----------------------------------------------------------------------------- save and reload
def test_saved_variant_runs_bit_identical(ballasted, tmp_path):
    path = ballasted.save(tmp_path / "ballasted.toml")
    text = path.read_text()
    assert text.splitlines()[0].startswith("# offhighway vehicle file derived from ") and "hydro_tractor.toml" in text
    assert "[[added_masses]]" in text
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
    again = oh.load_vehicle(path)
    assert again.added_masses == ballasted.added_masses
    assert again.front_suspension.strut.precharge_pressure == 3.0e6
    assert oh.equilibrium(again).to_dict() == oh.equilibrium(ballasted).to_dict()
    r1, r2 = oh.simulate(ballasted, "bump", model="rt"), oh.simulate(again, "bump", model="rt")
    assert r1.channels.keys() == r2.channels.keys()
    np.testing.assert_array_equal(r1.t, r2.t)
    for name in r1.channels:
        np.testing.assert_array_equal(r1[name], r2[name], err_msg=name)
    # and the variant is really another vehicle
    base = oh.simulate(oh.load_vehicle("hydro"), "bump", model="rt")
    assert not np.array_equal(base["chassis.pitch"], r1["chassis.pitch"])


def test_saved_tyre_paths_relative_below_the_file_else_absolute(hydro, tmp_path):
    src = bundled_vehicle_path("hydro").parent / "tires"
    (tmp_path / "tires").mkdir()
    for axle in ("front", "rear"):
        shutil.copy(hydro.tire_files[axle], tmp_path / "tires" / hydro.tire_files[axle].name)
    local = hydro.with_changes(
        {f"tires.{axle}": str(tmp_path / "tires" / hydro.tire_files[axle].name) for axle in ("front", "rear")}
    )
    text = local.save(tmp_path / "local.toml").read_text()
    assert f'front = "tires/{hydro.tire_files["front"].name}"' in text
    (tmp_path / "elsewhere").mkdir()
    text = hydro.save(tmp_path / "elsewhere" / "copy.toml").read_text()
    assert f'front = "{(src / hydro.tire_files["front"].name).resolve()}"' in text
    assert oh.load_vehicle(tmp_path / "elsewhere" / "copy.toml").tire_files == hydro.tire_files


def test_bundled_files_are_never_written(hydro):
    target = bundled_vehicle_path("hydro")
    before = target.read_bytes()
    with pytest.raises(InvalidValueError, match="bundled data folder"):
        hydro.with_masses([FRONT_WEIGHTS]).save(target)
    with pytest.raises(InvalidValueError, match="bundled data folder"):
        hydro.save(target.parent / "new.toml")
    assert target.read_bytes() == before and not (target.parent / "new.toml").exists()


def test_with_masses_takes_si_numbers_in_a_file_in_tonnes(tmp_path):
    # the default tractor rewritten with [units] mass = "t": its masses and inertias / 1000
    import copy

    base = oh.load_vehicle()
    d = copy.deepcopy(dict(base.raw))
    d["units"] = {"mass": "t"}
    d["masses"] = {k: (v if k == "perc_sprung" else v / 1000) for k, v in d["masses"].items()}
    d["inertias"] = {k: (np.asarray(v) / 1000).tolist() for k, v in d["inertias"].items()}
    tonnes = oh.vehicle.vehicle_from_dict(d, source="t.toml", base_dir=bundled_vehicle_path("default").parent)
    assert tonnes.masses["m_sp"] == pytest.approx(4490.0, rel=1e-12)
    loaded = tonnes.with_masses([FRONT_WEIGHTS])  # 800 kg, not 800 t
    assert loaded.masses["m_sp"] == pytest.approx(5290.0, rel=1e-12)
    assert loaded.geometry["w_f"] == pytest.approx(base.with_masses([FRONT_WEIGHTS]).geometry["w_f"], rel=1e-12)
    again = oh.load_vehicle(loaded.save(tmp_path / "t.toml"))
    assert again.masses["m_sp"] == loaded.masses["m_sp"] and again.raw["units"] == {"mass": "t"}


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "entry, field, error",
    [
        ({"mass": float("nan"), "position": [0.9, 0, 0.75]}, "added_masses[0].mass", InvalidValueError),
        ({"mass": -800, "position": [0.9, 0, 0.75]}, "added_masses[0].mass", InvalidValueError),
        ({"mass": 0, "position": [0.9, 0, 0.75]}, "added_masses[0].mass", InvalidValueError),
        ({"mass": 800, "position": [60.0, 0, 0.75]}, "added_masses[0].position[0]", InvalidValueError),
        ({"mass": 800, "position": [0.9, 0.75]}, "added_masses[0].position", InvalidValueError),
        ({"mass": 800, "position": [0.9, 0.3, 0.75]}, "added_masses[0].position", InvalidValueError),
        ({"mass": "800 m", "position": [0.9, 0, 0.75]}, "added_masses[0].mass", UnitError),
        ({"mass": 800, "position": [0.9, 0, 0.75], "inertia": [1, 1, 5]}, "added_masses[0].inertia", InvalidValueError),
        (
            {"mass": 800, "position": [0.9, 0, 0.75], "inertia": [-1, 1, 1]},
            "added_masses[0].inertia[0]",
            InvalidValueError,
        ),
        ({"mas": 800, "position": [0.9, 0, 0.75]}, "added_masses[0].mas", UnknownFieldError),
        ({"mass": 1e5, "position": [-40.0, 0, 0.75]}, "added_masses", InvalidValueError),  # CoG behind the rear axle
    ],
)
def test_bad_masses_are_typed_one_line_errors(hydro, entry, field, error):
    with pytest.raises(error) as exc:
        hydro.with_masses([entry])
    assert exc.value.field == field and "\n" not in str(exc.value)
    assert "(variant)" in exc.value.source


def test_unit_strings_and_names(hydro):
    a = hydro.with_masses([{"name": "ballast", "mass": "0.8 t", "position": ["900 mm", 0, "75 cm"]}])
    b = hydro.with_masses([{"name": "ballast", "mass": 800.0, "position": [0.9, 0.0, 0.75]}])
    assert a.masses["m_sp"] == b.masses["m_sp"] and a.geometry["w_f"] == pytest.approx(b.geometry["w_f"], rel=1e-15)
    assert hydro.with_masses([{"mass": 75, "position": [-2.0, 0, 2.0]}]).added_masses[0].name == "mass 1"
    with pytest.raises(InvalidValueError, match="unique"):
        hydro.with_masses([FRONT_WEIGHTS, FRONT_WEIGHTS])
    with pytest.raises(InvalidValueError):
        hydro.with_masses(FRONT_WEIGHTS)  # one mapping, not a list of them


def test_bad_changes_name_the_nearest_key(hydro):
    with pytest.raises(InvalidValueError, match=r"did you mean 'front_suspension\.strut\.precharge_pressure'\?"):
        hydro.with_changes({"front_suspension.strut.precharge_presure": 3e6})
    with pytest.raises(InvalidValueError, match=r"no table 'front_suspensio'.*did you mean 'front_suspension'"):
        hydro.with_changes({"front_suspensio.spring.rate": 3e5})
    with pytest.raises(InvalidValueError, match=r"not a Magic Formula coefficient; did you mean 'tire\.front\.LMUY'\?"):
        hydro.with_changes({"tire.front.LMUYY": 0.8})
    with pytest.raises(InvalidValueError, match="no axle 'middle'"):
        hydro.with_changes({"tire.middle.LMUY": 0.8})
    with pytest.raises(InputError, match="precharge_pressure"):  # the strut's own range check
        hydro.with_changes({"front_suspension.strut.precharge_pressure": -1.0})
    assert hydro.with_changes({}).masses == hydro.masses


# ----------------------------------------------------------------------------- the command line
def _cli(*args):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(list(args))
    return rc, out.getvalue(), err.getvalue()


def test_cli_derive_round_trip(ballasted, tmp_path):
    out = tmp_path / "ballasted.toml"
    rc, stdout, err = _cli(
        "vehicle",
        "derive",
        "hydro",
        "--set",
        "front_suspension.strut.precharge_pressure=3e6",
        "--add-mass",
        "front weights,800,0.9,0,0.75,150,40,150",
        "--out",
        str(out),
    )
    assert rc == 0, err
    veh = oh.load_vehicle(out)
    assert oh.equilibrium(veh).to_dict() == oh.equilibrium(ballasted).to_dict()
    assert veh.added_masses == ballasted.added_masses
    rc, stdout, _ = _cli("vehicle", "show", "--vehicle", str(out))
    assert rc == 0 and "front weights" in stdout and "combined sprung body" in stdout and "5290.0 kg" in stdout


@pytest.mark.parametrize(
    "args, says",
    [
        (("--set", "front_suspension.strut.precharge_presure=3e6"), "did you mean"),
        (("--set", "nothing"), "KEY=VALUE"),
        (("--add-mass", "w,800,0.9,0.5,0.75"), "y must be 0"),
        (("--add-mass", "w,-800,0.9,0,0.75"), "--add-mass"),
        (("--add-mass", "w,800,0.9,0"), "NAME,m,x,y,z"),
    ],
)
def test_cli_derive_refuses_bad_arguments(tmp_path, args, says):
    out = tmp_path / "x.toml"
    rc, _, err = _cli("vehicle", "derive", "hydro", *args, "--out", str(out))
    assert rc == 2 and says in err and len(err.strip().splitlines()) == 1 and not out.exists()


def test_cli_derive_dry_run_and_bundled_target(tmp_path):
    out = tmp_path / "x.toml"
    assert _cli("vehicle", "derive", "hydro", "--out", str(out), "--dry-run")[0] == 0 and not out.exists()
    target = bundled_vehicle_path("default")
    before = target.read_bytes()
    rc, _, err = _cli("vehicle", "derive", "hydro", "--out", str(target))
    assert rc == 2 and "bundled data folder" in err and target.read_bytes() == before


# ----------------------------------------------------------------------------- the README's example
def _readme_variant_block() -> str:
    """The README's Python block that derives the ballasted variant (the one calling with_changes)."""
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    blocks = [b for b in re.findall(r"```python\n(.*?)```", text, re.S) if "with_changes" in b and "masses=" in b]
    assert len(blocks) == 1, "the README has one variant example"
    return blocks[0]


class _ShortRuns:
    """``offhighway`` as the README's block sees it, with every maneuver shortened to 2 s (the
    code runs as written; only the simulated time is cut)."""

    def __init__(self):
        self.calls = []

    def __getattr__(self, name):
        return getattr(oh, name)

    def simulate(self, veh, maneuver, model="rt"):
        self.calls.append((veh.source, maneuver, model))
        return oh.simulate(veh, oh.maneuvers.standard(maneuver, veh, duration=2.0), model=model)


@pytest.mark.slow
def test_readme_variant_example_runs_as_written(tmp_path, monkeypatch):
    """The README's five-line task: the variant, both maneuvers in both models for both vehicles,
    the variant saved; the variant rolls differently from the baseline and both models agree on
    the roll to 10 % (over 2 s: the approach of the lane change)."""
    monkeypatch.chdir(tmp_path)
    short = _ShortRuns()
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(_readme_variant_block(), "README.md", "exec"), {"oh": short})
    rows = [line.split() for line in out.getvalue().splitlines()]
    assert len(rows) == 4 and len(short.calls) == 8
    peaks = {(" ".join(r[:-3]), r[-3]): (float(r[-2]), float(r[-1])) for r in rows}  # the source has spaces
    (base_rt, var_rt), (base_mb, var_mb) = [
        [v for (src, m), v in peaks.items() if m == model] for model in ("rt", "mb")
    ]
    assert all(np.isfinite(x) and x > 0 for v in peaks.values() for x in v)
    assert base_rt != var_rt
    assert var_rt[0] == pytest.approx(var_mb[0], rel=0.1) and base_rt[0] == pytest.approx(base_mb[0], rel=0.1)
    saved = oh.load_vehicle(tmp_path / "ballasted.toml")
    assert saved.masses["m_sp"] == pytest.approx(oh.load_vehicle("hydro").masses["m_sp"] + 800.0)

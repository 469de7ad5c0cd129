"""Magic Formula coefficients as vehicle changes: ``tire.front.NAME`` is the vehicle file's
``[tire.front]`` key, applied when the vehicle reads its tyre, so every model, a saved file and a
batch variant see the same tyre."""

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InputError, InvalidValueError


@pytest.fixture(scope="module")
def tractor():
    return oh.load_vehicle()


def _peak_fy(tire, fz):
    """Largest |Fy| [N] of the pure lateral slip curve at load ``fz`` (alpha 0 .. 0.6 rad)."""
    alpha = np.linspace(0.0, 0.6, 6001)
    fy = tire.steady_state(np.full_like(alpha, fz), np.zeros_like(alpha), alpha, np.zeros_like(alpha), mode="pure")[1]
    return float(np.max(np.abs(fy)))


def test_a_coefficient_change_is_the_tyre_of_that_axle(tractor):
    """LMUY scales the friction coefficient, so the peak of the pure lateral force (D + Sv, both
    proportional to LMUY at zero camber) scales by the same factor; the rear tyre is untouched."""
    v = tractor.with_changes({"tire.front.LMUY": 0.8})
    front0, front1 = tractor.tire("front"), v.tire("front")
    assert front1.params["LMUY"] == 0.8 and front0.params["LMUY"] != 0.8
    assert v.tire("rear") is tractor.tire("rear")
    assert v.raw["tire"] == {"front": {"LMUY": 0.8}} and "tire" not in tractor.raw
    fz = front0.fnomin
    ratio = _peak_fy(front1, fz) / _peak_fy(front0, fz)
    assert ratio == pytest.approx(0.8 / front0.params["LMUY"], rel=1e-4)


def test_lfzo_moves_the_nominal_load_everything_derives_from(tractor):
    """LFZO scales FNOMIN in the load increment dfz = (Fz - FNOMIN LFZO) / (FNOMIN LFZO): the new
    tyre at a load c x FNOMIN x LFZO' gives what the old gives at c x FNOMIN x LFZO, scaled by the
    ratio of loads where the curve is proportional to Fz (the peak D = mu(dfz) Fz)."""
    base = tractor.tire("front")
    lfzo0 = base.params["LFZO"]
    changed = tractor.with_changes({"tire.front.LFZO": 1.25 * lfzo0}).tire("front")
    fz0 = base.fnomin * lfzo0
    # mu depends on dfz only: at loads that have the same dfz, the peak forces are in the ratio of the loads
    p0, p1 = _peak_fy(base, 1.2 * fz0), _peak_fy(changed, 1.2 * 1.25 * fz0)
    mu0, mu1 = p0 / (1.2 * fz0), p1 / (1.2 * 1.25 * fz0)
    assert mu1 == pytest.approx(mu0, rel=2e-3)


def test_saved_file_keeps_the_coefficients_and_runs_bit_identical(tractor, tmp_path):
    v = tractor.with_changes(
        {
            "tire.front.LMUY": 0.85,
            "tire.rear.PDY1": 0.9 * tractor.tire("rear").params["PDY1"],
            "front_suspension.spring.rate": 1.1 * tractor.front_suspension.spring.rate,
        }
    )
    path = v.save(tmp_path / "grip.toml")
    assert "[tire.front]" in path.read_text()
    again = oh.load_vehicle(path)
    assert again.tire_coefficients == v.tire_coefficients
    man = oh.maneuvers.standard("moose", v, duration=2.0)
    a, b = oh.simulate(v, man, model="rt"), oh.simulate(again, man, model="rt")
    for name in a.names():
        assert np.array_equal(a[name], b[name]), name
    base = oh.simulate(tractor, man, model="rt")
    assert not np.array_equal(base["tire_fl.fy"], a["tire_fl.fy"])


def test_a_batch_variant_is_the_vehicle_with_the_change(tractor):
    """simulate_batch takes the same dotted keys and gives the single run of with_changes, bit for bit."""
    man = oh.maneuvers.standard("moose", tractor, duration=1.5)
    variants = [{"tire.front.LKY": 1.2}, {"tire.rear.LFZO": 1.1, "masses.m_sp": tractor.masses["m_sp"] + 200.0}]
    batch = oh.realtime.simulate_batch(tractor, man, variants)
    for changes, res in zip(variants, batch):
        single = oh.simulate(tractor.with_changes(changes), man, model="rt")
        for name in ("tire_fl.fy", "tire_rl.fz", "chassis.roll"):
            assert np.array_equal(single[name], res[name]), (changes, name)


@pytest.mark.parametrize(
    "changes, match",
    [
        ({"tire.front.LMUYY": 0.9}, r"not a Magic Formula coefficient; did you mean 'tire\.front\.LMUY'\?"),
        ({"tire.middle.LMUY": 0.9}, "no axle 'middle'"),
        ({"tire.front": 0.9}, "expected tire.front.NAME"),
        ({"tire.front.LMUY": float("nan")}, "finite number"),
        ({"tire.front.LMUY": "0.9"}, "finite number"),
        ({"tire.front.LMUY": True}, "finite number"),
        ({"tire.front.LMUY": 1.0e6}, "plausible range"),
        ({"tire.front.LFZO": 0.0}, "plausible range"),
    ],
)
def test_bad_coefficient_changes_are_one_line_errors(tractor, changes, match):
    with pytest.raises(InvalidValueError, match=match) as info:
        tractor.with_changes(changes)
    assert "\n" not in str(info.value)


def test_a_bad_coefficient_in_the_file_names_the_file_and_key(tractor, tmp_path):
    path = tractor.save(tmp_path / "t.toml")
    path.write_text(path.read_text() + "\n[tire.front]\nLFZO = 500.0\n")
    with pytest.raises(InputError) as info:
        oh.load_vehicle(path)
    assert str(path) in str(info.value) and "tire.front" in str(info.value) and "LFZO" in str(info.value)


def test_study_design_with_a_tyre_variable_writes_a_loadable_file(tractor, tmp_path):
    """A design's file data (what ``study best`` writes) carries the coefficient: it loads to the
    design's vehicle."""
    import tomli_w
    from offhighway.study.design import design_file_data

    changes = {"tire.front.LKY": 0.9, "front_suspension.damper.coefficient": 5000.0}
    data = design_file_data(tractor, changes)
    path = tmp_path / "best.toml"
    path.write_text(tomli_w.dumps(data))
    loaded = oh.load_vehicle(path)
    assert loaded.tire("front").params["LKY"] == 0.9
    assert loaded.front_suspension.damper.coefficient == pytest.approx(5000.0)

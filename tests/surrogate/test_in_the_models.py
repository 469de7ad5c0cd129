"""The bundled surrogate in the real-time model: finite, close to the physics strut, guarded."""

import numpy as np
import pytest

import offhighway as oh
from offhighway.suspension.hydropneumatic import N_PARAMS
from offhighway.suspension.surrogate_strut import SurrogateRangeError, SurrogateStrut, range_report
from offhighway.surrogate.checks import compare_models, with_surrogate, worst
from offhighway.cli.surrogate import default_weights


@pytest.fixture(scope="module")
def sur(hydro):
    return with_surrogate(hydro, default_weights())


def test_the_vehicle_file_type_keeps_the_physics_table(hydro, sur):
    s = sur.front_suspension.strut
    assert isinstance(s, SurrogateStrut)
    assert s.piston_area == hydro.front_suspension.strut.piston_area
    assert np.array_equal(s.packed()[:N_PARAMS], hydro.front_suspension.strut.packed())
    assert s.packed().size > N_PARAMS


def test_a_short_rt_run_is_finite_and_close_to_the_physics_run(hydro, sur):
    ref = oh.simulate(hydro, "bump", model="rt")
    res = oh.simulate(sur, "bump", model="rt")
    for name in ("strut_fl.force", "strut_fl.pressure", "strut_fl.gas_temperature", "chassis.az"):
        assert np.all(np.isfinite(res[name]))
    met = compare_models(res, ref)
    ch, pct = worst(met)
    assert pct < 2.0, (ch, pct)
    rng = res.meta["surrogate_range"]
    assert set(rng) == {"fl", "fr"} and rng["fl"]["samples"] == len(res.t)


def test_the_range_guard_counts_and_raises(hydro, sur, tmp_path):
    from offhighway.suspension.surrogate_weights import load_weights

    w = load_weights(default_weights())
    # a narrowed envelope: the compression only within +-1 mm
    k = w.inputs.index("compression")
    w.envelope_min[k], w.envelope_max[k] = -1e-3, 1e-3
    narrow = tmp_path / "narrow.npz"
    w.save(narrow)
    rep = range_report({"compression": np.array([0.0, 0.002, -0.0005, -0.004])}, w)
    assert rep["samples_outside"] == 2 and rep["worst_input"] == "compression"
    assert rep["worst_excursion"] == pytest.approx(1.5)
    counted = oh.simulate(with_surrogate(hydro, narrow), "bump", model="rt", duration=2.0)
    assert counted.meta["surrogate_range"]["fl"]["samples_outside"] > 0
    with pytest.raises(SurrogateRangeError) as ei:
        oh.simulate(with_surrogate(hydro, narrow, on_range="raise"), "bump", model="rt", duration=2.0)
    assert "compression" in str(ei.value) and str(narrow) in str(ei.value)


def test_a_bad_on_range_is_a_typed_error(hydro):
    from offhighway.errors import InvalidValueError

    with pytest.raises(InvalidValueError) as ei:
        with_surrogate(hydro, default_weights(), on_range="ignore")
    assert ei.value.field.endswith("on_range") and ei.value.value == "ignore"


def test_the_levelled_oil_holds_the_load_with_the_network(hydro, sur):
    """At rest at the design position, gases at the wall temperature, the network's force with
    the surrogate's levelled oil is the load (the physics strut's oil holds it with physics)."""
    from offhighway.suspension.hydropneumatic import N_OUT, N_STATES, strut_eval

    s, phys = sur.front_suspension.strut, hydro.front_suspension.strut
    ds, out = np.zeros(N_STATES), np.zeros(N_OUT)
    tw = s.wall_temperature
    for frac in (0.7, 1.0, 1.4):
        load = frac * s.static_force
        for strut in (s, phys):
            st = np.array([tw, tw, strut.levelled_oil(load)])
            assert strut_eval(strut.packed(), 0.0, 0.0, st, 0.0, ds, out) == pytest.approx(load, rel=1e-8)
    assert np.allclose(s.initial_state(), [tw, tw, s.levelled_oil(s.static_force)])
    assert phys.initial_state()[2] == 0.0


def test_the_multibody_model_settles_the_surrogate_at_the_design_position(sur):
    res = oh.simulate(sur, "bump", model="mb", duration=0.02)
    settle = res.meta["strut"]
    assert all(abs(x) < 1e-6 for x in settle["settle_x"].values()), settle


def test_the_rig_loops_up_to_5_hz_stay_in_the_envelope_and_on_the_physics(hydro, sur):
    """20 mm at 0.5-5 Hz (peak rate 2 pi f A, 0.63 m/s at 5 Hz): inside the rate envelope, and
    the surrogate's force loop within the models' 2 % NRMSE gate of the physics loop."""
    import math

    from offhighway.surrogate.checks import LOOP_AMPLITUDE, LOOP_FREQUENCIES, rig_loops
    from offhighway.validation.compare import nrmse_pct

    w = sur.front_suspension.strut.surrogate
    k = w.inputs.index("rate")
    assert max(LOOP_FREQUENCIES) >= 5.0
    peak = 2 * math.pi * max(LOOP_FREQUENCIES) * LOOP_AMPLITUDE
    assert w.envelope_min[k] < -peak and peak < w.envelope_max[k]
    for p, s in zip(*rig_loops(hydro.front_suspension.strut, sur.front_suspension.strut)):
        assert np.abs(p.loop_v).max() == pytest.approx(2 * math.pi * p.frequency * LOOP_AMPLITUDE, rel=1e-3)
        assert nrmse_pct(s.loop_force, p.loop_force) < 2.0, p.frequency

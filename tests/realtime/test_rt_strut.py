"""The real-time model with the hydro-pneumatic front struts: the levelled static state, the load
step and its levelling, the strut's modes, the default step's accuracy, batch variants of the
strut.  References: weight balance (conservation), the strut's closed-form levelled oil volume,
the thermal time constant, a fine RK4 run."""

import numpy as np
import pytest

import offhighway as oh
from offhighway.analysis.along import linearize_run
from offhighway.analysis.modes import modes
from offhighway.maneuvers.standard import standard
from offhighway.realtime.batch import simulate_batch
from offhighway.realtime.layout import N_STATES_STRUT, X_STRUT
from offhighway.realtime.run import RealtimeRun
from offhighway.validation.compare import nrmse_pct

STRUT_CHANNELS = [
    f"strut_{s}.{c}" for s in ("fl", "fr") for c in ("force", "pressure", "gas_temperature", "oil_volume")
]


@pytest.fixture(scope="module")
def hydro():
    return oh.load_vehicle("hydro")


@pytest.fixture(scope="module")
def load_step(hydro):
    return RealtimeRun(hydro, standard("load-step", hydro)).run()


def test_the_levelled_static_state_holds_the_design_length_and_the_weight(hydro):
    strut = hydro.front_suspension.strut
    run = RealtimeRun(hydro, standard("load-step", hydro, duration=0.1))  # standing, before the ballast
    assert run.n_states == N_STATES_STRUT and "front-left strut oil volume" in run.state_names
    out = dict(zip(oh.realtime.outputs.COLUMNS, run.outputs()))
    hp = {s: hydro.hardpoints_side(s) for s in ("left", "right")}
    for tag, side in (("fl", "left"), ("fr", "right")):
        # at the design length, gases at the wall temperature ...
        assert out[f"susp_{tag}.damper_length"] == pytest.approx(
            np.linalg.norm(hp[side]["R2"] - hp[side]["R1"]), abs=1e-9
        )
        assert out[f"strut_{tag}.gas_temperature"] == strut.wall_temperature
        # ... with the oil the closed form gives for the force it holds
        assert out[f"strut_{tag}.oil_volume"] == pytest.approx(
            strut.levelled_oil(out[f"strut_{tag}.force"]), rel=1e-6, abs=1e-12
        )
    # conservation: the four tyres carry the whole vehicle's weight
    fz = sum(out[f"tire_{w}.fz"] for w in ("fl", "fr", "rl", "rr"))
    assert fz == pytest.approx(hydro.total_mass * hydro.geometry["g"], rel=1e-6)


def test_a_ballast_set_on_and_taken_off_is_levelled_out(hydro, load_step):
    strut = hydro.front_suspension.strut
    res, man = load_step, standard("load-step", hydro)
    t = res.t
    band = strut.levelling_dead_band
    L0 = res.channels["susp_fl.damper_length"][0]
    x = L0 - res.channels["susp_fl.damper_length"]  # strut compression from the design length
    oil = res.channels["strut_fl.oil_volume"]
    on, off = man.load.t_on, man.load.t_off
    # the ballast compresses the strut beyond the dead band, then the levelling brings it back
    assert x[(t > on) & (t < on + 3)].max() > 1.5 * band
    settled_on = (t > off - 2) & (t < off)
    assert np.all(np.abs(x[settled_on]) < band)
    # the oil then in the strut is what the closed form needs to hold the new load at design
    # length, give or take the gas the dead band leaves compressed
    need = strut.levelled_oil(res.channels["strut_fl.force"][settled_on][-1])
    assert oil[settled_on][-1] == pytest.approx(need, abs=strut.piston_area * band)
    assert oil[settled_on][-1] > oil[0] + 0.5 * strut.piston_area * band
    # taken off: the strut extends beyond the band, is drained back, and settles
    assert x[(t > off) & (t < off + 3)].min() < -1.5 * band
    assert np.all(np.abs(x[t > t[-1] - 2]) < band)
    # no limit cycle: the valve fills and drains only a few times
    q = np.sign(np.round(np.diff(oil) / np.diff(t) / strut.pump_flow, 3))
    switches = np.count_nonzero(np.diff(q[q != 0]))
    assert switches <= 4


def test_the_struts_thermal_modes_relax_with_the_thermal_time_constant(hydro):
    lin = linearize_run(hydro, standard("bump", hydro), n=1)[0]
    thermal = [m for m in modes(lin.J) if "strut gas temperature" in m.name]
    assert len(thermal) >= 2
    tau = hydro.front_suspension.strut.thermal_time_constant
    # the gas temperatures relax to the wall at 1/tau; the adiabatic coupling to the moving strut
    # shifts that a little at rest
    slowest_fast = max(abs(m.eigenvalue.real) for m in thermal)
    assert slowest_fast == pytest.approx(1.0 / tau, rel=0.2)


@pytest.mark.parametrize("maneuver", ["bump", "iso5008-rough"])
def test_the_default_step_is_within_half_a_percent_of_a_fine_rk4_run(hydro, maneuver):
    man = standard(maneuver, hydro, duration=6.0)
    run = RealtimeRun(hydro, man)
    default = run.run()
    fine = RealtimeRun(
        hydro, man, method="rk4", step=1e-3, output_period=default.meta["step"] * 5, setup=run.setup
    ).run()
    for name in (
        "susp_fl.travel",
        "tire_fl.fz",
        "chassis.az",
        "strut_fl.force",
        "strut_fl.pressure",
        "strut_fl.gas_temperature",
    ):
        a = np.interp(fine.t, default.t, default.channels[name])
        assert nrmse_pct(a, fine.channels[name]) < 0.5, name


def test_batch_varies_strut_parameters_and_each_variant_equals_its_single_run(hydro):
    man = standard("bump", hydro, duration=3.0)
    variants = [{}, {"front_suspension.strut.precharge_pressure": 2.0e6}]
    batch = simulate_batch(hydro, man, variants)
    assert set(STRUT_CHANNELS) <= set(batch[0].channels)
    single = RealtimeRun(hydro.with_changes(variants[1]), man).run()
    for name in STRUT_CHANNELS:
        np.testing.assert_array_equal(batch[1].channels[name], single.channels[name])
    # a lower precharge in the same accumulator is less gas: at the design pressure a smaller gas
    # volume, a stiffer spring (k = n p A^2 / V, V ~ precharge), so the pressure swings more
    p0 = [np.ptp(r.channels["strut_fl.pressure"]) for r in batch]
    assert p0[1] > p0[0]


def test_a_vehicle_without_struts_keeps_its_28_states_and_channels():
    veh = oh.load_vehicle()
    run = RealtimeRun(veh, standard("bump", veh, duration=0.2))
    res = run.run()
    assert run.n_states == 28 and res.states.shape[1] == 28
    assert not any(name.startswith("strut_") for name in res.channels)
    assert set(res.channels) == set(oh.channels.standard_channels())


def test_strut_states_out_of_bounds_name_the_state(hydro):
    run = RealtimeRun(hydro, standard("bump", hydro, duration=0.5))
    x = run.get_state()
    x[X_STRUT] = 5000.0  # a gas temperature no strut reaches
    run.set_state(x)
    with pytest.raises(oh.realtime.StepDivergedError, match="front-left strut gas temperature"):
        run.run()

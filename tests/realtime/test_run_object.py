"""The real-time run object: one prepared run that single, paced, batch and reference runs and the
stability analyser share -- stepping in pieces equals one run, the state can be read and set,
the guards act in every mode, and preparation derives each thing once."""

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError
from offhighway.realtime import RealtimeRun, StepDivergedError, run_paced, simulate_rt
from offhighway.realtime.layout import N_STATES, X_POS
from offhighway.realtime.outputs import COLUMN


@pytest.fixture(scope="module")
def bump(tractor):
    man = oh.maneuvers.standard("bump", tractor, x_bump=1.0)
    return man, oh.realtime.prepare(tractor, man)


def test_advance_in_pieces_equals_one_run(tractor, bump):
    man, setup = bump
    whole = simulate_rt(tractor, man, duration=1.0, setup=setup, output_period=1e-2)
    run = RealtimeRun(tractor, man, duration=1.0, setup=setup, output_period=1e-2)
    pieces = [run.advance(n) for n in (7, 1, 30, 62)]
    assert run.k == run.n_steps == 100 and run.t == pytest.approx(1.0)
    outs = np.vstack([p[0] for p in pieces])
    times = np.concatenate([p[1] for p in pieces])
    assert np.array_equal(times, whole.t[:-1])
    for name in whole.names()[:-1]:
        assert np.array_equal(outs[:, COLUMN[name]], whole[name][:-1]), name
    # the final row: the outputs at the end state, as the whole run reports them
    assert np.array_equal(run.outputs()[:5], [whole[n][-1] for n in whole.names()[:5]])
    assert np.array_equal(run.get_state(), whole.states[-1])


def test_step_equals_advance_and_reset_restarts(tractor, bump):
    man, setup = bump
    run = RealtimeRun(tractor, man, duration=0.3, setup=setup)
    rows = np.array([run.step() for _ in range(30)])
    x_end = run.get_state()
    run.reset()
    assert run.k == 0 and np.array_equal(run.get_state(), run.x0)
    outs, _t, _s = run.advance(30, every=1)
    assert np.array_equal(rows, outs)
    assert np.array_equal(run.get_state(), x_end)


def test_set_state_moves_the_run_and_rejects_bad_states(tractor):
    man = oh.maneuvers.standard("step-steer", tractor, amplitude=0.0, duration=3.0)  # straight, flat
    run = RealtimeRun(tractor, man)
    x = run.get_state()
    x[X_POS + 2] += 0.02  # drop the chassis from 20 mm above equilibrium
    run.set_state(x)
    _o, _t, states = run.advance(150, every=1)
    heave = states[:, X_POS + 2] - run.x0[X_POS + 2]
    assert heave[0] == pytest.approx(0.02)
    assert np.min(heave) < 0.0 < heave[0]  # it falls through equilibrium ...
    assert abs(heave[-1]) < 0.25 * 0.02  # ... and the suspension damps it out
    with pytest.raises(InvalidValueError, match="state"):
        run.set_state(np.zeros(N_STATES - 1))
    bad = run.get_state()
    bad[3] = np.nan
    with pytest.raises(InvalidValueError, match="non-finite"):
        run.set_state(bad)


def test_paced_run_has_the_divergence_guard(tractor):
    """The guards live in the step: a paced run with too large a step (RK4 at 90 ms: the travel's
    hop mode) stops as the offline run does, naming the same state at the same time."""
    man = oh.maneuvers.standard("step-steer", tractor, amplitude=0.0, duration=3.0)
    with pytest.raises(StepDivergedError) as offline:
        simulate_rt(tractor, man, method="rk4", step=0.09)
    with pytest.raises(StepDivergedError) as paced:
        run_paced(tractor, man, method="rk4", step=0.09, speedup=1e4)
    assert "wheel travel" in paced.value.state
    assert paced.value.state == offline.value.state
    assert paced.value.time == pytest.approx(offline.value.time)


def test_preparation_derives_the_equilibrium_and_kc_once(tractor, monkeypatch):
    """A run derives the static equilibrium once; a second run of the same vehicle reuses its
    K&C tables."""
    import importlib
    import offhighway.realtime.params as params

    eq_mod = importlib.import_module("offhighway.vehicle.equilibrium")
    calls = {"eq": 0, "kc": 0}
    real_eq = eq_mod.equilibrium
    import offhighway.kinematics as kin

    real_kc = kin.kc_tables

    def counting_eq(v):
        calls["eq"] += 1
        return real_eq(v)

    def counting_kc(*a, **k):
        calls["kc"] += 1
        return real_kc(*a, **k)

    monkeypatch.setattr(params, "equilibrium", counting_eq)
    monkeypatch.setattr(eq_mod, "equilibrium", counting_eq)
    monkeypatch.setattr(kin, "kc_tables", counting_kc)
    veh = oh.load_vehicle()  # a fresh object: nothing cached for it yet
    man = oh.maneuvers.standard("bump", veh)
    simulate_rt(veh, man, duration=0.05)
    assert calls == {"eq": 1, "kc": 1}
    simulate_rt(veh, oh.maneuvers.standard("moose", veh), duration=0.05)
    assert calls == {"eq": 2, "kc": 1}


def test_negative_step_count_is_a_typed_error(tractor, bump):
    man, setup = bump
    run = RealtimeRun(tractor, man, duration=0.1, setup=setup)
    with pytest.raises(InvalidValueError, match="n"):
        run.advance(-1)


def test_kc_tables_are_not_served_stale_after_an_in_place_change(monkeypatch):
    import offhighway.kinematics as kin
    import offhighway.realtime.params as params

    calls = []
    real = kin.kc_tables
    monkeypatch.setattr(kin, "kc_tables", lambda *a, **k: calls.append(1) or real(*a, **k))
    veh = oh.load_vehicle()
    a = params.default_kc(veh, 5, 3)
    assert params.default_kc(veh, 5, 3) is a and len(calls) == 1
    veh.front_suspension.hardpoints["N"][2] += 0.01  # tie-rod inner point moved in place
    b = params.default_kc(veh, 5, 3)
    assert len(calls) == 2 and not np.array_equal(a.get("left", "toe"), b.get("left", "toe"))

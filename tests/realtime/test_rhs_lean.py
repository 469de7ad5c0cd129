"""The lean right-hand side: a scratch workspace that is really scratch, steps that allocate
nothing, and a warm-up that leaves a run as it found it."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import offhighway as oh
from offhighway.realtime import RealtimeRun
from offhighway.realtime.model import N_WS, evaluate_into
from offhighway.realtime.outputs import N_OUT

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module", params=["default", "hydro"])
def moving_run(request):
    """A run 1.5 s into the moose maneuver (tyres slipping, travels and rack moving)."""
    veh = oh.load_vehicle(request.param)
    run = RealtimeRun(veh, oh.maneuvers.standard("moose", veh), duration=2.0)
    run.step_n(150)
    return run


def _evaluate(run, ws_fill, dxdt_fill):
    x = run.get_state()
    out = np.full(N_OUT, dxdt_fill)
    aux = np.full(8, dxdt_fill)
    dxdt = np.full(x.size, dxdt_fill)
    ws = np.full(N_WS, ws_fill)
    status = evaluate_into(run.t, x, run.p, out, True, aux, dxdt, ws)
    return status, dxdt, out, aux


def test_the_evaluation_reads_no_workspace_value_it_did_not_write(moving_run):
    """Whatever the workspace and the output buffers hold on entry (zeros, NaN, noise), the
    derivatives, the outputs and the relaxation rates are the same, bit for bit: every entry
    read is written first, and every derivative and output is written."""
    ref = _evaluate(moving_run, 0.0, 0.0)
    assert ref[0] == 0 and np.all(np.isfinite(ref[1])) and np.all(np.isfinite(ref[2]))
    rng = np.random.default_rng(3)
    for ws_fill, buf_fill in ((np.nan, np.nan), (1e300, -7.0), (float(rng.normal()), np.inf)):
        got = _evaluate(moving_run, ws_fill, buf_fill)
        assert got[0] == ref[0]
        for a, b in zip(got[1:], ref[1:]):
            assert np.array_equal(a, b)


STEP_ALLOCATIONS = """
import json, sys
import numpy as np
import offhighway as oh
from numba.core.runtime import rtsys
from offhighway.realtime import RealtimeRun
counts = {}
for name in ("default",):
    veh = oh.load_vehicle(name)
    man = oh.maneuvers.standard("moose", veh)
    for method, step in (("semi-implicit", 1e-3), ("euler", 1e-3), ("rk4", 1e-3)):
        run = RealtimeRun(veh, man, method=method, step=step, duration=1.0)
        run.warm_up(("step_n",))
        run.step_n(5)
        before = rtsys.get_allocation_stats().alloc
        run.step_n(200)
        counts[f"{name} {method}"] = rtsys.get_allocation_stats().alloc - before
json.dump(counts, sys.stdout)
"""


def test_the_integrators_allocate_nothing_per_step():
    """Over 200 steps at 1 ms the semi-implicit method, Euler and RK4 make the same heap
    allocations -- the driver's, once per 10 ms sample, none of the integrator's (numba's runtime
    counts them: NUMBA_NRT_STATS); the semi-implicit step used to allocate three arrays per step."""
    env = dict(os.environ, NUMBA_NRT_STATS="1", PYTHONPATH=str(ROOT / "src"))
    res = subprocess.run(
        [sys.executable, "-c", STEP_ALLOCATIONS], capture_output=True, text=True, env=env, timeout=900, cwd=ROOT
    )
    assert res.returncode == 0, res.stderr[-2000:]
    import json

    counts = json.loads(res.stdout.strip().splitlines()[-1])
    assert len(set(counts.values())) == 1 and counts["default euler"] < 200, counts


def test_warm_up_compiles_a_run_and_leaves_nothing_behind():
    from offhighway.realtime.warm import warm_up

    seconds = warm_up(vehicles=("default",))
    assert seconds > 0.0
    veh = oh.load_vehicle()
    a = RealtimeRun(veh, oh.maneuvers.standard("bump", veh), duration=0.2).run()
    b = RealtimeRun(veh, oh.maneuvers.standard("bump", veh), duration=0.2).run()
    assert np.array_equal(a["chassis.z"], b["chassis.z"])

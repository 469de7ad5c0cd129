"""Values pinned from a run of the real-time model made *before* it was restructured (one shared
physics layer, the run object, integrators as Butcher tables): the restructuring must not move a
single result.  The refactoring was checked bit for bit over every channel of every method on
every standard maneuver; these few values keep that promise in the suite.

The tolerance is 1e-11 of the channel's range over the run, not zero: numba's on-disk cache and
a fresh compile of the same source can differ in the last bits (fused multiply-adds chosen
differently when a cached kernel is linked), and so can the same arithmetic compiled beside new
code in the same kernel (the hydro-pneumatic strut's branch of the compiled step moved every
channel of the default tractor by at most 1.4e-12 of its range); that grows over a run, most
visibly in a value near a zero crossing.  Any change of the physics, the inputs or the
integrators shows up many orders of magnitude above that.
"""
import numpy as np
import pytest

import offhighway as oh
from offhighway.realtime import simulate_rt

#: (maneuver, method, step [s], channel, time [s], value before the restructuring)
PINNED = [
    ("bump", "rk3", 1e-2, "tire_fl.fz", 2.0, 13253.654636083895),
    ("bump", "rk3", 1e-2, "chassis.pitch", 3.0, -0.0014297677965995554),
    ("bump", "euler", 1e-3, "wheel_fl.omega", 2.5, 3.874362765172259),
    ("moose", "rk3", 1e-2, "chassis.yaw", 9.0, -0.028088825258737377),
    ("moose", "rk3", 1e-2, "chassis.ay", 8.0, -2.048219080683531),
    ("moose", "rk4", 1e-2, "tire_fr.fy", 8.5, -4155.847609665784),
    ("iso5008-rough", "heun", 5e-3, "seat.az", 4.0, 0.0008407341964781833),
    ("iso5008-smooth", "semi-implicit", 2e-3, "tire_rl.fz", 5.0, 19312.55474364226),
    ("comfort-bench", "rk4", 1e-2, "susp_fl.travel", 6.0, 0.0002987357057720802),
    ("comfort-bench", "rk3", 1e-2, "seat.az", 6.0, 0.021062779394294854),
]


@pytest.fixture(scope="module")
def runs(tractor):
    out = {}
    for name, method, step, _ch, t, _v in PINNED:
        key = (name, method, step)
        dur = max(t, out[key][1]) if key in out else t
        out[key] = (None, dur + 0.05)
    results = {}
    for (name, method, step), (_r, dur) in out.items():
        man = oh.maneuvers.standard(name, tractor)
        results[(name, method, step)] = simulate_rt(tractor, man, method=method, step=step, duration=dur)
    return results


@pytest.mark.parametrize("name, method, step, channel, t, value", PINNED)
def test_value_unchanged_by_the_restructuring(runs, name, method, step, channel, t, value):
    res = runs[(name, method, step)]
    i = int(abs(res.t - t).argmin())
    assert res.t[i] == pytest.approx(t, abs=1e-12)
    assert res[channel][i] == pytest.approx(value, abs=1e-11 * float(np.ptp(res[channel])))

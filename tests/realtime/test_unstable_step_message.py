"""A real-time run that fails with a step beyond its method's stability limit at the start state
says so, with the numbers; the message suggests no option the command line does not have.

Explicit Euler is stable for an eigenvalue ``lam`` of the linearised model while
``|1 + h lam| <= 1``, i.e. up to ``h = -2 Re(lam) / |lam|^2``: the limit is the smallest of those
over the start state's eigenvalues (the marginal, neutral ones -- position, heading -- excepted)."""

from __future__ import annotations

import re

import numpy as np
import pytest

import offhighway as oh
from offhighway.analysis import rt_jacobian
from offhighway.analysis.along import RunSampler
from offhighway.errors import SimulationError
from offhighway.maneuvers import standard


@pytest.fixture(scope="module")
def tractor():
    return oh.load_vehicle()


def euler_limit(veh, man):
    """The closed form above on the eigenvalues at the start state (zero and neutral ones skipped)."""
    t, x, p = RunSampler(veh, man).state_at(0.0)
    lam = np.linalg.eigvals(rt_jacobian(t, x, p))
    lam = lam[lam.real < -1e-6 * max(1.0, float(np.abs(lam).max()))]
    return float(np.min(-2 * lam.real / np.abs(lam) ** 2))


def test_an_unstable_euler_step_is_named_as_the_likely_cause(tractor):
    man = standard("bump", tractor, duration=3.0)
    with pytest.raises(SimulationError) as ei:
        oh.simulate(tractor, man, model="rt", method="euler", step=0.05)
    msg = str(ei.value)
    m = re.match(
        r"step 50 ms exceeds the largest stable step ([\d.]+) ms for euler at the start state: "
        r"real-time model",
        msg,
    )
    assert m, msg
    assert float(m.group(1)) == pytest.approx(1e3 * euler_limit(tractor, man), rel=0.01)
    # no Python and no option the command line lacks
    assert "kc_extrapolation" not in msg and "=True" not in msg and "\n" not in msg


def test_a_failure_within_the_stable_step_keeps_its_own_message(tractor):
    """A spring a hundredth as stiff, a stop that does not stop and tables of +-50 mm: the bump takes
    the wheel off the tables at the default step, which is stable."""
    import copy
    from pathlib import Path
    from offhighway.vehicle.loader import vehicle_from_dict

    data = copy.deepcopy(dict(tractor.raw))
    data["front_suspension"]["spring"]["rate"] = 0.01 * tractor.front_suspension.spring.rate
    data["front_suspension"]["end_stops"] = {"stiffness": 1e2, "damping": 0.0}
    data["front_suspension"]["travel_min"], data["front_suspension"]["travel_max"] = -0.02, 0.02
    v = vehicle_from_dict(data, source="soft tractor", base_dir=Path(tractor.source).parent)
    man = standard("bump", v, duration=4.0)
    with pytest.raises(SimulationError) as ei:
        oh.simulate(v, man, model="rt")
    assert str(ei.value).startswith("real-time model: the front-")
    assert "kc_extrapolation" not in str(ei.value)

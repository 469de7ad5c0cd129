"""Every standard maneuver's declared channels (``Maneuver.channels``, what the test is judged on)
are in both models' results."""

from __future__ import annotations

import pytest

import offhighway as oh
from offhighway.maneuvers import standard
from offhighway.maneuvers.standard import time_history_names

#: a few driver samples: enough for a result, short for the multibody model
DURATION = 0.1


@pytest.fixture(scope="module")
def vehicles():
    return {"default": oh.load_vehicle(), "hydro": oh.load_vehicle("hydro")}


def _missing(veh, name, model):
    man = standard(name, veh, duration=DURATION)
    res = oh.simulate(veh, man, model=model)
    return [c for c in man.channels if c not in res]


@pytest.mark.parametrize("name", time_history_names())
def test_declared_channels_in_the_real_time_result(vehicles, name):
    for veh in vehicles.values():
        assert _missing(veh, name, "rt") == []


@pytest.mark.slow
@pytest.mark.parametrize("name", time_history_names())
def test_declared_channels_in_the_multibody_result(vehicles, name):
    assert _missing(vehicles["default"], name, "mb") == []

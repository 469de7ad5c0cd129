"""Shared fixtures: the default tractor and packed RT models (the numba compile happens once)."""

import pytest

import offhighway as oh


@pytest.fixture(scope="session")
def tractor():
    return oh.load_vehicle()


@pytest.fixture(scope="session")
def bump_setup(tractor):
    man = oh.maneuvers.standard("bump", tractor)
    return man, oh.realtime.prepare(tractor, man)

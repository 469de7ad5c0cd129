"""A small comparison shared by the tests: two vehicles (the hydro tractor, with struts, and the
default one, without) x two short maneuvers (a bump reached at once, a step steer) on the
real-time model: four runs of 3 s simulated each."""

from __future__ import annotations

import pytest

#: the maneuvers: the bump 2 m ahead (reached at once at 10 km/h), the rack step at 1 s
MANEUVERS = ("bump:x_bump=2", "step-steer")
VEHICLES = ("hydro", "default")
DURATION_S = 3.0


@pytest.fixture(scope="package")
def rt_comp():
    import offhighway as oh

    return oh.compare(list(VEHICLES), list(MANEUVERS), models="rt", duration=DURATION_S, progress=False)


@pytest.fixture(scope="package")
def written(rt_comp, tmp_path_factory):
    out = tmp_path_factory.mktemp("compare")
    rt_comp.write(out)
    return out

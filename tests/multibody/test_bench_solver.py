"""The multibody model as a second solver behind the kinematics bench's interface: the K&C
tables from Exudyn static solves of the bench model agree with the hardpoint loop solver's --
two independent solutions of the same closed loops -- for both suspension templates."""

from pathlib import Path

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError

DATA = Path(oh.__file__).parent / "data"


@pytest.mark.parametrize("vehicle_file", [None, DATA / "mcpherson_tractor.toml"], ids=["double_wishbone", "mcpherson"])
def test_multibody_solver_reproduces_the_hardpoint_tables(vehicle_file):
    veh = oh.load_vehicle(vehicle_file)
    grid = dict(travel=(-0.04, 0.04, 5), rack=(-0.05, 0.05, 3))
    hp = oh.kinematics.kc_tables(veh, **grid)
    mb = oh.kinematics.kc_tables(veh, **grid, solver="multibody")
    assert mb.meta["solver"] == "multibody" and mb.meta["max_closure"] < 1e-9
    for side in ("left", "right"):
        for q in hp.quantities:
            a, b = hp.get(side, q), mb.get(side, q)
            scale = max(np.ptp(a), 1e-3)
            assert np.max(np.abs(a - b)) < 1e-6 * scale, (side, q)
    for c in hp.curves:  # metres, radians, percent; NaN where undefined (Ackermann at zero steer)
        assert np.allclose(hp.curve(c), mb.curve(c), rtol=1e-6, atol=1e-7, equal_nan=True), c


def test_unknown_bench_solver_is_a_typed_error():
    with pytest.raises(InvalidValueError, match="hardpoints"):
        oh.kinematics.kc_tables(oh.load_vehicle(), travel=3, rack=3, solver="adams")

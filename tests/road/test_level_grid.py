"""The level road's shortcut gives what the interpolation gives, bit for bit, signed zeros included."""

import math
import struct

import numpy as np
from hypothesis import given, settings, strategies as st

from offhighway.road import flat
from offhighway.road.grid import all_zero, grid_height_normal_at, level_grid_at, sample_road


def _bits(values):
    return tuple(struct.pack("<d", float(v)) if not isinstance(v, (bool, np.bool_)) else bool(v) for v in values)


GRID = sample_road(flat(), -20.0, 60.0, -6.0, 6.0, dx=0.5, dy=0.25)
Z = np.concatenate([np.zeros(3), GRID.z.T.ravel()])  # x-fastest, at an offset, as the pack holds it
HEAD = np.concatenate([np.full(2, np.nan), GRID.header])


@settings(max_examples=300, deadline=None)
@given(x=st.floats(-30.0, 70.0), y=st.floats(-9.0, 9.0))
def test_level_grid_equals_the_interpolation_on_zero_heights(x, y):
    nx = GRID.z.shape[0]
    full = grid_height_normal_at(HEAD, 2, Z, 3, 1, nx, x, y)
    short = level_grid_at(HEAD, 2, x, y)
    assert _bits(short) == _bits(full)  # (0, -0, -0, 1) and the same in-grid flag, inside and outside
    assert math.copysign(1.0, short[1]) == -1.0 and short[3] == 1.0


def test_all_zero_takes_either_sign_and_stops_at_the_first_height():
    a = np.zeros(10)
    a[3] = -0.0
    assert all_zero(a, 0, 10)
    a[7] = 1e-300
    assert not all_zero(a, 0, 10) and all_zero(a, 0, 7) and all_zero(a, 8, 2)

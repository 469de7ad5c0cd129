"""A measured strut record (CSV or MDF4) becomes training rows; a bad one is a typed error."""

import numpy as np
import pytest

from offhighway.errors import InvalidValueError
from offhighway.result import Result
from offhighway.surrogate.data import drive, measured_rows, rig_segments


def _record(strut, path, drop=None, unit_of_force="N"):
    name, x, v, q, st0 = rig_segments(strut, seed=2, scale=0.05)[1]
    U, Y = drive(strut, x, v, np.zeros_like(q), strut.initial_state(), sample=0.01)
    t = np.arange(len(U)) * 0.01
    from offhighway.suspension.hydropneumatic import N_PARAMS, end_stop_force, friction_force

    sp = strut.packed()[:N_PARAMS]
    force = Y[:, 0] + np.array([end_stop_force(sp, a) + friction_force(sp, b) for a, b in U[:, :2]])
    ch = {"compression": U[:, 0], "rate": U[:, 1], "force": force, "pressure": Y[:, 1]}
    units = {"compression": "m", "rate": "m/s", "force": unit_of_force, "pressure": "Pa"}
    if drop:
        ch.pop(drop), units.pop(drop)
    Result(t, ch, units, {}).write(path)
    return U, Y


@pytest.mark.parametrize("suffix", ["csv", "mf4"])
def test_a_record_of_the_physics_gives_the_physics_rows(hydro, tmp_path, suffix):
    strut = hydro.front_suspension.strut
    U, Y = _record(strut, tmp_path / f"rec.{suffix}")
    Um, Ym = measured_rows(strut, tmp_path / f"rec.{suffix}")
    assert Um.shape == U.shape
    assert np.allclose(Ym[:, 0], Y[:, 0], atol=1e-6 * np.ptp(Y[:, 0]))
    assert np.allclose(Um[:, 2], U[:, 2], atol=1.0)  # the states, reconstructed from a 100 Hz record


@pytest.mark.parametrize("drop, unit, field", [("force", "N", "force"), (None, "kN", "force unit")])
def test_a_bad_record_names_the_file_and_the_column(hydro, tmp_path, drop, unit, field):
    strut = hydro.front_suspension.strut
    path = tmp_path / "rec.csv"
    _record(strut, path, drop=drop, unit_of_force=unit)
    with pytest.raises(InvalidValueError) as ei:
        measured_rows(strut, path)
    assert ei.value.source == str(path) and ei.value.field == field

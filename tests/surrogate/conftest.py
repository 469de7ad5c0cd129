"""A small strut data set and surrogate, made once per session (the rig only: seconds)."""

import pytest

import offhighway as oh
from offhighway.surrogate.data import rig_dataset


@pytest.fixture(scope="session")
def hydro():
    return oh.load_vehicle("hydro")


@pytest.fixture(scope="session")
def rig_data(hydro):
    strut = hydro.front_suspension.strut
    ds = rig_dataset(strut, seed=1, scale=0.02)
    ds.header = {
        "strut": {"thermal_time_constant": strut.thermal_time_constant, "wall_temperature": strut.wall_temperature}
    }
    return ds


@pytest.fixture(scope="session")
def tiny(rig_data):
    """(weights, curve, sklearn model) of a small state-mlp, 3 epochs."""
    from offhighway.surrogate.train import fit, formulation_arrays

    X, Y, split, inputs, outputs = formulation_arrays(rig_data, "state-mlp")
    return fit(
        X,
        Y,
        inputs=inputs,
        outputs=outputs,
        formulation="state-mlp",
        hidden=(12, 12),
        seed=3,
        epochs=3,
        return_model=True,
    )

"""Shared, session-scoped validation runs on fast inputs (the real-time model as its own reference)."""

from __future__ import annotations

import pytest

import offhighway as oh

from offhighway.validation import validate

#: the maneuvers the fast end-to-end run covers (a drive over the bump, a track with the seat values,
#: the post rig with its frequency responses)
FAST_MANEUVERS = ("bump", "iso5008-smooth", "comfort-bench")


@pytest.fixture(scope="session")
def tractor():
    return oh.load_vehicle()


@pytest.fixture(scope="session")
def stiff_tractor(tractor):
    """The tractor with a 40 % stiffer front strut: a reference that differs in a known place."""
    rate = float(tractor.raw["front_suspension"]["spring"]["rate"])
    return tractor.with_changes({"front_suspension.spring.rate": 1.4 * rate})


@pytest.fixture(scope="session")
def fast_validation(tractor, stiff_tractor, tmp_path_factory):
    """RT (the default method and step) against RT of the stiffer tractor (RK4, 1 ms) on quick maneuvers, everything on."""
    out = tmp_path_factory.mktemp("validation")
    lines: list[str] = []
    val = validate(
        tractor,
        list(FAST_MANEUVERS),
        out,
        5.0,
        quick=True,
        reference_model="rt",
        reference_vehicle=stiff_tractor,
        mb_options={"method": "rk4", "step": 1e-3},
        stability=True,
        stability_linearizations=2,
        kc=True,
        progress=lines.append,
    )
    val.progress_lines = lines
    return val

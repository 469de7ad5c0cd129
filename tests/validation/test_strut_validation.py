"""Validation of the hydro tractor: both models with the strut agree on a post test (the
quarter-car-like bench) and on the load step's levelling; the report shows the levelling and the
ride comparison against the linear stand-in."""

import math

import pytest

import offhighway as oh
from offhighway.validation.run import resolve_maneuvers, validate
from offhighway.validation.strut import linear_stand_in, ride_values


@pytest.fixture(scope="module")
def hydro():
    return oh.load_vehicle("hydro")


@pytest.fixture(scope="module")
def strut_validation(hydro, tmp_path_factory):
    out = tmp_path_factory.mktemp("hydro-validation")
    return validate(
        hydro, "comfort-bench,load-step,iso5008-smooth", out, quick=True, kc=False, stability=False, progress=False
    )


def test_all_includes_the_load_step_for_a_strut_vehicle_only():
    assert "load-step" in resolve_maneuvers("all", strut=True)
    assert "load-step" not in resolve_maneuvers("all")


def test_both_models_agree_with_the_strut_on_the_post_test_and_the_load_step(strut_validation):
    s = strut_validation.summary
    for name in ("comfort-bench", "load-step"):
        m = s["maneuvers"][name]
        assert m["status"] == "ok", m.get("errors")
        for ch in ("strut_fl.force", "strut_fl.pressure", "strut_fl.gas_temperature", "susp_fl.travel", "tire_fl.fz"):
            assert m["channels"][ch]["pass"], (name, ch, m["channels"][ch])
    lv = s["maneuvers"]["load-step"]["levelling"]
    for model in ("rt", "mb"):
        fl = lv[model]["fl"]
        assert fl["peak_compression_on_m"] > lv[model]["dead_band_m"]
        assert fl["recovery_on_s"] is not None and fl["recovery_off_s"] is not None
        assert abs(fl["final_compression_m"]) < lv[model]["dead_band_m"]
    # the two models level out within a few controller samples of each other (5 samples of the
    # 10 ms driver period; 28 ms apart here)
    assert lv["rt"]["fl"]["recovery_on_s"] == pytest.approx(lv["mb"]["fl"]["recovery_on_s"], abs=0.05)
    assert s["maneuvers"]["comfort-bench"]["passed"] and s["maneuvers"]["load-step"]["passed"]


def test_the_report_shows_the_levelling_and_the_ride_comparison(strut_validation):
    html = strut_validation.report_path.read_text()
    for text in (
        "Levelling",
        "back inside the dead band",
        "hydro-pneumatic strut against the linear stand-in",
        "strut_fl.pressure",
        "tyre-load coefficient",
    ):
        assert text in html
    sc = strut_validation.summary["strut_comfort"]
    assert set(sc) == {"iso5008-smooth"} and set(sc["iso5008-smooth"]) == {"hydro", "linear"}


def test_the_linear_stand_in_is_the_same_tractor_without_the_strut(hydro):
    lin = linear_stand_in(hydro)
    assert lin.front_suspension.strut is None
    assert lin.front_suspension.spring.rate == hydro.front_suspension.spring.rate
    assert lin.raw["masses"] == hydro.raw["masses"]


class _Record:
    """A minimal result: time and channels by name."""

    def __init__(self, t, channels):
        self.t, self._ch = t, channels

    def __getitem__(self, name):
        return self._ch[name]


def test_ride_values_of_a_known_signal():
    # a pure 4 Hz vertical sine of 1 m/s^2 amplitude at the seat: ISO 2631-1's Wk is within a few
    # per cent of 1 at 4 Hz, so a_w z is close to the r.m.s. 1/sqrt(2); constant tyre loads: 0
    import numpy as np

    t = np.arange(0, 20, 1e-3)
    ch = {"seat.ax": 0 * t, "seat.ay": 0 * t, "seat.az": np.sin(2 * np.pi * 4 * t)}
    ch.update({f"tire_{w}.fz": 1e4 + 0 * t for w in ("fl", "fr", "rl", "rr")})
    v = ride_values(_Record(t, ch))
    assert v["aw_z"] == pytest.approx(1 / math.sqrt(2), rel=0.06)
    assert v["dlc_fl"] == 0.0 and v["aw_x"] == 0.0

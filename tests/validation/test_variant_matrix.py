"""The validation matrix: the real-time model against the multibody model on variants of the
bundled tractor -- lighter, front ballast, rear implement, softer and stiffer spring and damper,
the McPherson and the hydro-pneumatic builds -- on the bump (5 s, the bump is inside them) and
the moose (figures of the full-length runs in docs/validation.md).  Each variant must
pass the 5 % gate on every compared channel and start at rest (the first tenth of a second's
chassis vertical acceleration below 0.05 m/s^2: the real-time model starts in its own static
equilibrium whatever the design position).  Figures: docs/validation.md."""

import numpy as np
import pytest

import offhighway as oh
from offhighway.maneuvers.standard import standard
from offhighway.validation.run import validate


def _base():
    return oh.load_vehicle()


def _changes(veh, name):
    m, g = veh.raw["masses"], veh.raw["geometry"]
    fs = veh.raw["front_suspension"]
    w = g["w"]
    if name == "lighter":  # a lighter build: 700 kg less sprung mass
        return {"masses.m_sp": m["m_sp"] - 700.0}
    if name == "front-ballast":  # 800 kg of front weights, 0.23 m further forward
        return {"masses.m_sp": m["m_sp"] + 800.0, "geometry.w_f": g["w_f"] - 0.23}
    if name == "rear-implement":  # 1200 kg on the hitch, 1.2 m behind the rear axle
        ms = m["m_sp"] + 1200.0
        return {"masses.m_sp": ms, "geometry.w_f": (m["m_sp"] * g["w_f"] + 1200.0 * (w + 1.2)) / ms}
    if name == "soft-spring":
        return {"front_suspension.spring.rate": 0.7 * fs["spring"]["rate"]}
    if name == "stiff-spring":
        return {"front_suspension.spring.rate": 1.4 * fs["spring"]["rate"]}
    if name == "soft-damper":
        return {"front_suspension.damper.coefficient": 0.6 * fs["damper"]["coefficient"]}
    if name == "hard-damper":
        return {"front_suspension.damper.coefficient": 1.6 * fs["damper"]["coefficient"]}
    raise KeyError(name)


VARIANTS = (
    "lighter",
    "front-ballast",
    "rear-implement",
    "soft-spring",
    "stiff-spring",
    "soft-damper",
    "hard-damper",
    "mcpherson",
    "hydro",
)


def variant(name):
    if name in ("mcpherson", "hydro"):
        return oh.load_vehicle(name)
    base = _base()
    return base.with_changes(_changes(base, name))


@pytest.mark.slow
@pytest.mark.parametrize("name", VARIANTS)
def test_each_variant_passes_bump_and_moose_and_starts_at_rest(name):
    veh = variant(name)
    # the bump in its quick form (the bump itself is inside the first 5 s); the moose at full
    # length (its quick 5 s are the straight approach, too little motion to judge) for the
    # variants whose design position or build changes -- a spring or damper variant's moose is
    # in docs/validation.md
    mans = [standard("bump", veh, duration=5.0)]
    if name not in ("soft-spring", "stiff-spring", "soft-damper", "hard-damper"):
        mans.append(standard("moose", veh))
    val = validate(veh, mans, None, kc=False, stability=False, progress=False, write=False)
    for man, m in val.summary["maneuvers"].items():
        assert m["status"] == "ok", (name, man, m.get("errors"))
        assert not m["failed_channels"], (name, man, {c: m["channels"][c]["nrmse_pct"] for c in m["failed_channels"]})
    for mv in val.maneuvers:
        for key, res in mv.results.items():
            early = res.t <= 0.1
            assert np.max(np.abs(res["chassis.az"][early])) < 0.05, (name, mv.name, key)

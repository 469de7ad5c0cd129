"""The compiled, warm-started loop solver against the reference batch solver, and the K&C tables
solved once per design with the anti-dive curves derived per load."""

from __future__ import annotations

import numpy as np
import pytest

import offhighway as oh
from offhighway.kinematics import KinematicsError, compiled, kc_tables, solver, template_for
from offhighway.kinematics.bench import CURVES, HardpointSolver

from .conftest import PARALLEL, make_vehicle

GRID = dict(travel=(-0.06, 0.06, 25), rack=(-0.1, 0.1, 11))
#: the smallest range a curve is compared on, by unit: a curve that stays at one value (the roll
#: centre's y on a symmetric axle is 0 up to rounding) against a tenth of the half track, 10 mrad,
#: 1 % ...
FLOOR = {"m": 0.1, "rad": 0.01, "1": 0.01, "%": 1.0}


def _worst(a, b) -> dict:
    """Per table and curve: max |a - b| over 1e-9 x the reference's range (NaN positions equal)."""
    out = {}
    for side in b.tables:
        for q, ref in b.tables[side].items():
            out[f"{side}/{q}"] = np.max(np.abs(a.tables[side][q] - ref)) / (1e-9 * max(np.ptp(ref), 1e-12))
    for c, ref in b.curves.items():
        got = a.curves[c]
        assert np.array_equal(np.isnan(got), np.isnan(ref)), c
        ok = np.isfinite(ref)
        scale = max(np.ptp(ref[ok]), FLOOR[CURVES[c][1]])
        out[c] = np.max(np.abs(got[ok] - ref[ok])) / (1e-9 * scale)
    return out


@pytest.mark.parametrize("name", ["default", "hydro", "mcpherson", "moved hardpoints"])
def test_fast_tables_equal_the_reference(name):
    """Every table and curve to 1e-9 of its range (a curve that stays at one value: of
    :data:`FLOOR`)."""
    if name == "moved hardpoints":
        veh = oh.load_vehicle().with_changes(
            {"front_suspension.hardpoints.R1": [0.02, 0.76, 0.47], "front_suspension.hardpoints.E1": [0.24, 0.32, 0.40]}
        )
    else:
        veh = oh.load_vehicle(name)
    fast = kc_tables(veh, solver=HardpointSolver(compiled=True), **GRID)
    ref = kc_tables(veh, solver=HardpointSolver(compiled=False), **GRID)
    worst = _worst(fast, ref)
    assert max(worst.values()) < 1.0, {k: v for k, v in worst.items() if v >= 1.0}


def test_residual_kernels_are_the_templates():
    """The compiled loop equations equal each template's residual at random configurations."""
    rng = np.random.default_rng(3)
    for veh in (oh.load_vehicle(), oh.load_vehicle("mcpherson")):
        for side in ("left", "right"):
            tpl = template_for(veh, side)
            q = rng.normal(0.0, 0.2, (50, tpl.n_unknowns))
            t, r = rng.normal(0.0, 0.05, 50), rng.normal(0.0, 0.05, 50)
            got = compiled.residuals(compiled.KINDS[tpl.type_name], compiled.pack(tpl), q, t, r)
            np.testing.assert_allclose(got, tpl.residual(q, t, r), rtol=0, atol=1e-14)


def test_chain_reaches_every_configuration_from_a_neighbour():
    """Each configuration's node follows the two legs: its parent has the same rack (or, at zero
    travel, the next rack towards 0), one step nearer to zero travel."""
    t = np.array([0.02, -0.01, 0.0, 0.02, 0.03, -0.02, 0.01])
    r = np.array([0.0, 0.05, 0.05, -0.05, 0.05, 0.0, -0.05])
    parent, tn, rn, node = compiled.chain(t, r)
    assert parent[0] == -1 and tn[0] == 0.0 and rn[0] == 0.0
    np.testing.assert_array_equal(tn[node], t)
    np.testing.assert_array_equal(rn[node], r)
    for b in range(1, parent.size):
        a = parent[b]
        assert a < b
        if tn[b] == 0.0:
            assert tn[a] == 0.0 and abs(rn[a]) < abs(rn[b]) and np.sign(rn[a]) in (0, np.sign(rn[b]))
        else:
            assert rn[a] == rn[b] and abs(tn[a]) < abs(tn[b]) and np.sign(tn[a]) in (0, np.sign(tn[b]))


def test_a_failing_path_raises_the_reference_error():
    """Beyond the arms' reach the compiled path fails and the reference names the configuration."""
    veh = make_vehicle(PARALLEL)
    tpl = template_for(veh, "left")
    with pytest.raises(KinematicsError) as fast:
        compiled.solve(tpl, [0.0, 0.45], [0.0, 0.0])
    with pytest.raises(KinematicsError) as ref:
        solver.solve(tpl, [0.0, 0.45], [0.0, 0.0])
    assert str(fast.value) == str(ref.value)


def test_anti_dive_derived_per_load_equals_a_fresh_bench():
    """The load cases of a design share one solve; each one's anti-dive (tan(angle) w / h_cog x
    brake share) equals the bench run on the loaded vehicle from scratch."""
    from offhighway.realtime import params
    from offhighway.realtime.prep_cache import clear_caches

    clear_caches()
    base = oh.load_vehicle()
    loaded = base.with_masses([{"name": "ballast", "mass": 900.0, "position": [0.9, 0.0, 1.1]}])
    assert loaded.geometry["h_cog"] != pytest.approx(base.geometry["h_cog"])
    a = params.default_kc(base)
    b = params.default_kc(loaded)
    assert params._KC_CACHE.info()["misses"] == 1 and params._KC_CACHE.info()["hits"] == 1
    assert b.tables is a.tables and b.geometry_tables is a
    assert params.kc_block(b) is params.kc_block(a)
    fs, st = loaded.front_suspension, loaded.steering
    fresh = kc_tables(
        loaded,
        travel=(
            fs.end_stops.rebound_travel - params.KC_MARGIN,
            fs.end_stops.bump_travel + params.KC_MARGIN,
            params.KC_POINTS[0],
        ),
        rack=(-st.stroke, st.stroke, params.KC_POINTS[1]),
    )
    for side in ("left", "right"):
        np.testing.assert_allclose(b.curve(f"anti_dive_{side}"), fresh.curve(f"anti_dive_{side}"), rtol=1e-12)
        assert not np.allclose(b.curve(f"anti_dive_{side}"), a.curve(f"anti_dive_{side}"))
    assert b.summary()["design"]["anti_dive"] == pytest.approx(fresh.summary()["design"]["anti_dive"], rel=1e-12)
    assert params.default_kc(loaded) is b  # one object per load: its packed block is kept

"""The preparation caches sized by the study: a study with more (load case x scenario) runs per
design than the caches' default size finds every road kept from the second design on."""

from __future__ import annotations

from offhighway.realtime import prep_cache
from offhighway.study.evaluate import StudyContext, evaluate_design
from offhighway.study.spec import spec_from_dict

LOAD_CASES = [
    {"name": "as built"},
    {"name": "front ballast", "masses": [{"mass": 500.0, "position": [0.9, 0.0, 0.75]}]},
    {"name": "rear implement", "masses": [{"mass": 600.0, "position": [-3.6, 0.0, 0.9]}]},
]


def _spec():
    return spec_from_dict(
        {
            "study": {"name": "caches", "vehicle": "default", "sampler": "random", "trials": 2},
            "variables": [{"path": "front_suspension.damper.coefficient", "low": 3000.0, "high": 14000.0}],
            "load_cases": LOAD_CASES,
            "scenarios": [
                {"name": "low bump", "maneuver": "bump", "options": {"duration": 0.3, "height": 0.03}},
                {"name": "high bump", "maneuver": "bump", "options": {"duration": 0.3, "height": 0.06}},
            ],
            "objectives": [{"metric": "seat.a_w_z"}],
        }
    )


def test_six_keys_hit_after_the_first_design():
    default = prep_cache._caches()["road_blocks"].default_maxsize
    spec = _spec()
    keys = len(spec.runs())
    assert keys == 6 > default  # more keys than the caches held before the study
    prep_cache.clear_caches()
    ctx = StudyContext(spec)
    assert ctx.cache_sizes["road_grids"] >= keys and ctx.cache_sizes["road_blocks"] >= keys
    first = evaluate_design(ctx, {"front_suspension.damper.coefficient": 5000.0})
    second = evaluate_design(ctx, {"front_suspension.damper.coefficient": 9000.0})
    assert first.ok and second.ok and second.runs == keys
    assert first.caches["road_blocks"][1] == keys  # each run packs its road once ...
    for name in ("road_grids", "road_blocks"):  # ... and the next design finds all of them
        assert second.caches[name] == [keys, 0], (name, second.caches[name])
    assert second.caches["kc_tables"][1] == 0  # a damper design solves no K&C


def test_reserve_never_shrinks_below_the_default():
    cache = prep_cache._caches()["road_grids"]
    assert cache.reserve(1) == cache.default_maxsize
    assert cache.reserve(10) == 10
    assert prep_cache.reserve_for(10**6)["road_grids"] == prep_cache.MAX_KEYS
    cache.reserve(0)

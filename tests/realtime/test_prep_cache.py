"""What preparing a real-time run keeps for the next one: a cached run is bit-equal to a cold one,
each kept thing is reused when what it depends on is unchanged and recomputed when it changes, and
every cache is bounded."""

import gc

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError
from offhighway.maneuvers.corridor import road_grid
from offhighway.realtime import prepare, simulate_rt
from offhighway.realtime.layout import P_ROAD_LEVEL
from offhighway.realtime.params import default_kc
from offhighway.realtime.prep_cache import ArrayPool, cache_info, clear_caches
from offhighway.road.grid import BoundedCache
from offhighway.wheel.tire_on_road import contact_road_block, vehicle_contact_layers

#: short runs: long enough to cross the rough track's first ordinates, short enough to stay fast
DURATION = {"moose": 1.5, "iso5008-rough": 2.0}


def _assert_bit_equal(a, b):
    assert a.names() == b.names()
    assert np.array_equal(a.t, b.t)
    for name in a.names():
        assert np.array_equal(a[name], b[name]), name
    assert np.array_equal(a.states, b.states)


def _cold_run(vehicle_or_changes, name):
    """A run with every preparation cache emptied first: a new vehicle object (or a variant of a
    new one), a new maneuver object."""
    clear_caches()
    veh = oh.load_vehicle()
    if isinstance(vehicle_or_changes, dict):
        veh = veh.with_changes(vehicle_or_changes)
    return simulate_rt(veh, oh.maneuvers.standard(name, veh, duration=DURATION[name]))


@pytest.fixture(scope="module")
def cold():
    """Cold runs of the base vehicle, one per maneuver (computed once for the module)."""
    return {name: _cold_run({}, name) for name in DURATION}


@pytest.mark.parametrize("name", list(DURATION))
def test_cached_runs_are_bit_equal_to_a_cold_run(cold, name):
    first = cold[name]
    veh = oh.load_vehicle()
    man = oh.maneuvers.standard(name, veh, duration=DURATION[name])
    second = simulate_rt(veh, man)
    third = simulate_rt(veh, man)  # the same maneuver object
    rebuilt = simulate_rt(veh, oh.maneuvers.standard(name, veh, duration=DURATION[name]))
    for res in (second, third, rebuilt):
        _assert_bit_equal(first, res)
        assert res.setup.p.tobytes() == first.setup.p.tobytes()
    # the later runs share the kept grid, K&C tables and road
    assert third.setup.info["grid"] is second.setup.info["grid"] is rebuilt.setup.info["grid"]
    assert third.setup.kc is second.setup.kc


def test_a_spring_variant_reuses_the_kc_tables_and_a_hardpoint_variant_does_not():
    veh = oh.load_vehicle()
    kc = default_kc(veh)
    spring = veh.with_changes({"front_suspension.spring.rate": 2.6e5, "front_suspension.damper.coefficient": 8000.0})
    assert spring is not veh and default_kc(spring) is kc
    mass = veh.with_changes({"masses.m_sp": veh.masses["m_sp"] + 300.0})
    assert default_kc(mass) is kc
    n = list(veh.raw["front_suspension"]["hardpoints"]["N"])
    moved = veh.with_changes({"front_suspension.hardpoints.N": [n[0], n[1], n[2] + 0.01]})
    kc_moved = default_kc(moved)
    assert kc_moved is not kc
    assert not np.array_equal(kc_moved.get("left", "toe"), kc.get("left", "toe"))
    assert default_kc(moved.with_changes({"front_suspension.spring.rate": 2.6e5})) is kc_moved


def test_a_spring_variant_run_reuses_everything_and_equals_its_cold_run(cold):
    changes = {"front_suspension.spring.rate": 2.6e5}
    veh = oh.load_vehicle()
    man = oh.maneuvers.standard("iso5008-rough", veh, duration=DURATION["iso5008-rough"])
    base = simulate_rt(veh, man)
    variant = simulate_rt(veh.with_changes(changes), man)
    assert variant.setup.kc is base.setup.kc and variant.setup.info["grid"] is base.setup.info["grid"]
    grid = base.setup.info["grid"]
    assert contact_road_block(veh.with_changes(changes), grid) is contact_road_block(veh, grid)
    assert not np.array_equal(variant["susp_fl.travel"], base["susp_fl.travel"])
    _assert_bit_equal(variant, _cold_run(changes, "iso5008-rough"))


def test_a_mass_variant_recomputes_the_contact_layers_and_equals_its_cold_run(cold):
    veh = oh.load_vehicle()
    man = oh.maneuvers.standard("iso5008-rough", veh, duration=DURATION["iso5008-rough"])
    simulate_rt(veh, man)
    grid = road_grid(veh, man)
    base_block = contact_road_block(veh, grid)
    changes = {"masses.m_sp": veh.masses["m_sp"] + 600.0}
    heavy = veh.with_changes(changes)
    misses = cache_info()["road_blocks"]["misses"]
    heavy_block = contact_road_block(heavy, grid)
    assert heavy_block is not base_block and cache_info()["road_blocks"]["misses"] == misses + 1
    assert not np.array_equal(heavy_block, base_block)  # a longer contact patch: other layers
    assert contact_road_block(heavy, grid) is heavy_block  # and kept for the next run
    assert not heavy_block.flags.writeable
    layers = vehicle_contact_layers(heavy, grid)  # the caller's own copy
    assert layers.flags.writeable and np.array_equal(layers.transpose(0, 2, 1).ravel(), heavy_block[7:])  # x-fastest
    cached = simulate_rt(heavy, man)
    _assert_bit_equal(cached, _cold_run(changes, "iso5008-rough"))


def test_bounded_cache_is_lru_bounded_and_guards_identity():
    cache = BoundedCache(3)
    for i in range(5):
        cache.put(i, f"v{i}")
    assert len(cache) == 3 and cache.get(0) is None and cache.get(1) is None
    assert cache.get(2) == "v2"  # now the most recently used
    cache.put(5, "v5")
    assert cache.get(3) is None and cache.get(2) == "v2" and len(cache) == 3

    class Thing:
        pass

    guard = Thing()
    cache.put("k", "data of the first thing", guard)
    assert cache.get("k", guard) == "data of the first thing"
    del guard
    gc.collect()
    for _ in range(50):  # ids of dead objects are reused
        assert cache.get("k", Thing()) is None


def test_the_preparation_caches_are_bounded():
    veh = oh.load_vehicle()
    for n in range(3, 3 + 20):  # more resolutions than the cache keeps
        default_kc(veh, n, 3)
    for name, info in cache_info().items():
        if name != "parameter_arrays":
            assert info["size"] <= info["maxsize"], name
    assert cache_info()["kc_tables"]["size"] == cache_info()["kc_tables"]["maxsize"]
    pool = cache_info()["parameter_arrays"]
    assert pool["bytes"] <= pool["max_bytes"]


def test_the_array_pool_reuses_only_arrays_no_one_references():
    pool = ArrayPool(min_bytes=0, max_bytes=1 << 20)
    if not pool.enabled:
        pytest.skip("no reliable reference counts here: the pool allocates plainly")
    a = pool.empty(1000)
    address = a.ctypes.data
    view = a[10:20]
    del a
    b = pool.empty(1000)
    assert b.ctypes.data != address  # a view still uses the first one
    del view
    c = pool.empty(1000)
    assert c.ctypes.data == address and c.shape == (1000,)
    del b, c
    big = pool.empty(200_000)  # 1.6 MB: over the pool's bound
    assert pool.info()["bytes"] <= pool.info()["max_bytes"] and big.size == 200_000


def test_a_changed_tyre_file_is_validated_again(tmp_path):
    veh = oh.load_vehicle()
    src = veh.tire_files["front"]
    tir = tmp_path / "front.tir"
    text = open(src, encoding="utf-8").read()
    tir.write_text(text, encoding="utf-8")
    veh.with_changes({"tires.front": str(tir)})
    bad = [("FNOMIN = -1" if line.split("=")[0].strip() == "FNOMIN" else line) for line in text.splitlines()]
    tir.write_text("\n".join(bad) + "\n", encoding="utf-8")
    with pytest.raises(InvalidValueError, match="FNOMIN"):
        veh.with_changes({"tires.front": str(tir)})


def test_a_level_road_takes_the_shortcut_and_gives_the_interpolations_bits():
    """A flat road's layers are all zero: the packed model flags them, and a run with the flags
    cleared (every tyre interpolating its 16 nodes) gives the same results, bit for bit."""
    veh = oh.load_vehicle()
    flat_man = oh.maneuvers.standard("moose", veh, duration=2.0)
    setup = prepare(veh, flat_man)
    assert setup.p[P_ROAD_LEVEL] == 1.0 and setup.p[P_ROAD_LEVEL + 1] == 1.0
    rough = prepare(veh, oh.maneuvers.standard("iso5008-rough", veh, duration=DURATION["iso5008-rough"]))
    assert rough.p[P_ROAD_LEVEL] == 0.0 and rough.p[P_ROAD_LEVEL + 1] == 0.0
    short = simulate_rt(veh, flat_man, setup=setup)
    setup.p[P_ROAD_LEVEL : P_ROAD_LEVEL + 2] = 0.0
    try:
        full = simulate_rt(veh, flat_man, setup=setup)
    finally:
        setup.p[P_ROAD_LEVEL : P_ROAD_LEVEL + 2] = 1.0
    _assert_bit_equal(short, full)

"""What preparing a real-time run keeps for the next one, and how to empty it.

A design study prepares thousands of runs of a few maneuvers with vehicle variants.  Most of a
run's preparation depends on only part of the vehicle, so it is derived once and kept in small
bounded caches (least recently used first out), each keyed on what the result depends on:

* the sampled road grid (:func:`offhighway.maneuvers.corridor.road_grid`): by the maneuver and its
  road (identity), the corridor box and the spacings; a grid sampled anew that equals a kept one bit
  for bit is replaced by it (a maneuver rebuilt by name shares what was derived from its grid);
* an enveloping tyre's effective-road layer (``offhighway.road.grid._enveloped_layer``): by the grid
  (identity), the cams and the tandem base in whole samples;
* the packed road, grid header and both axles' contact layers
  (:func:`offhighway.wheel.tire_on_road.contact_road_block`): by the grid (identity) and each axle's
  :func:`~offhighway.road.grid.layer_spec` (contact model, radius, cams, contact length at the
  static load);
* the default K&C tables (:func:`offhighway.realtime.params.default_kc`): solved by
  :func:`~offhighway.realtime.params.kc_key` (hardpoints, steering, travel range, wheelbase,
  resolution, bench function), and per load their anti-dive curves (CoG height, front brake share)
  derived from the solved tables (identity);
* their packed bicubic coefficients (:func:`offhighway.realtime.params.kc_block`): by the solved
  tables object (identity);
* the linkage's inertia per front corner (travel inertia, coupling mass, angular momentum;
  :func:`offhighway.realtime.params.unsprung_inertia`): by the kinematics and the corner's
  moving bodies' mass, CoG and inertia (a load case's masses on the sprung body share it).

Identity keys hold their objects weakly and are served only while the object is alive (an
``id()`` reused by a new object never hits); the kept values are read-only arrays or objects
treated as immutable.  A spring, damper or strut variant of a vehicle reuses all of them; a mass
variant packs its road anew (its static loads set the enveloping tyres' contact length; an
enveloped layer is recomputed only if the tandem base moves by a whole sample); a hardpoint or
end-stop variant recomputes the K&C tables (once: its load cases share them) and the unsprung
inertia.

The parameter arrays themselves (tens of MB on a rough track: most of it the road) are taken from
:data:`~offhighway.realtime.array_pool.PARAMETER_ARRAYS` (named here too), a pool of arrays that no
one references any more.  Each module that keeps a cache names it in its ``CACHES``; this module
reports, sizes and empties them.
"""

from __future__ import annotations

from .array_pool import PARAMETER_ARRAYS, POOL_MAX_BYTES, POOL_MIN_BYTES, ArrayPool  # noqa: F401 (its public names)


def _caches() -> dict:
    """Every preparation cache by name: the ``CACHES`` each module that keeps one names."""
    from ..maneuvers import corridor
    from ..road import grid
    from ..wheel import tire_on_road
    from . import params

    return {**corridor.CACHES, **grid.CACHES, **tire_on_road.CACHES, **params.CACHES}


#: entries each preparation cache needs per (load case x scenario) key of a study: a road grid and
#: a packed road per key, an enveloped layer per axle; the K&C caches hold a design's tables and
#: one object per load
PER_KEY = {"road_grids": 1, "road_blocks": 1, "enveloped_layers": 2, "kc_loaded": 1, "unsprung_masses": 1}
#: the most keys a study sizes the caches for (a packed rough road is ~50 MB: the caches' memory is
#: this many roads at most)
MAX_KEYS = 32


def reserve_for(keys: int) -> dict:
    """Size the preparation caches for a study that cycles through ``keys`` (load case x
    scenario) runs per design (at most :data:`MAX_KEYS`; never below their default sizes), so that
    every design after the first finds its roads and layers kept.  Returns ``{cache: maxsize}``."""
    n = max(0, min(int(keys), MAX_KEYS))
    caches = _caches()
    return {name: caches[name].reserve(per * n) for name, per in PER_KEY.items()}


def counters() -> dict:
    """``{cache: (hits, misses)}`` now (a caller takes the difference over what it did)."""
    return {name: (cache.hits, cache.misses) for name, cache in _caches().items()}


def clear_caches() -> None:
    """Empty every preparation cache and the parameter-array pool: the next run derives everything
    anew (a cold preparation)."""
    for cache in _caches().values():
        cache.clear()
    PARAMETER_ARRAYS.clear()


def cache_info() -> dict:
    """Per cache its ``{"size", "maxsize", "hits", "misses"}``, and ``"parameter_arrays"``: the
    pool's ``{"size", "bytes", "max_bytes", "reused", "allocated"}``."""
    info = {name: cache.info() for name, cache in _caches().items()}
    info["parameter_arrays"] = PARAMETER_ARRAYS.info()
    return info

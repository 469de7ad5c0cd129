"""Compile the real-time model's kernels into numba's on-disk cache once, ahead of the first run.

numba compiles a kernel the first time it is called and keeps the machine code in its cache (the
``__pycache__`` folders next to the sources, or numba's user-wide cache where those are not
writable); a process that finds the cache loads the code instead of compiling it.  Without a warm
cache the first run after an install compiles every kernel of the step -- minutes on a loaded
two-core machine -- inside whatever the user asked for.  :func:`warm_up` makes that happen once,
at install time: ``make`` runs ``python -m offhighway.realtime.warm`` after installing the package
(the Makefile's install stamp), so ``make demo`` and every run after it start from the cache.

What it compiles: a short run of the default vehicle with and without hydro-pneumatic struts
(the strut path is part of the same kernels), through every stepping path of
:class:`~offhighway.realtime.run.RealtimeRun` (offline ``advance``, ``step``, ``step_n``,
``step_into`` and the host's ``host_step``), with the default method -- the stepper is one
compiled loop for every method (the tableau is data), so this covers them all.  A second call in a
process, and a call in a later process, only loads the cache.
"""

from __future__ import annotations

import time

#: the stepping paths compiled (:data:`~offhighway.realtime.run.RealtimeRun.WARM_UP_PATHS`)
PATHS = ("advance", "step", "step_n", "step_into", "host_step")
#: the bundled vehicles whose runs are compiled: without and with hydro-pneumatic struts
VEHICLES = ("default", "hydro")


def warm_up(vehicles=VEHICLES, maneuver: str = "bump", verbose: bool = False) -> float:
    """Compile (or load from numba's cache) the kernels of a real-time run; returns the seconds
    it took.  ``vehicles``: vehicle files or bundled names (:func:`~offhighway.vehicle.load_vehicle`)
    whose runs are compiled; ``maneuver``: the standard maneuver used (0.05 s of it)."""
    from ..maneuvers.standard import standard
    from ..vehicle.loader import load_vehicle
    from .run import RealtimeRun

    t0 = time.perf_counter()
    for name in vehicles:
        veh = load_vehicle(name)
        man = standard(maneuver, veh)
        for inputs, paths in (("driver", PATHS[:4]), ("host", PATHS[4:])):
            t1 = time.perf_counter()
            run = RealtimeRun(veh, man, duration=0.05, inputs=inputs)
            run.warm_up(paths)
            if verbose:
                print(
                    f"  {name} vehicle, {inputs} inputs ({', '.join(paths)}): {time.perf_counter() - t1:.1f} s",
                    flush=True,
                )
    return time.perf_counter() - t0


def main() -> int:
    """``python -m offhighway.realtime.warm``: warm the cache and say how long it took."""
    print("offhighway: compiling the real-time model's kernels into numba's cache (once per install)...", flush=True)
    seconds = warm_up(verbose=True)
    print(f"offhighway: real-time kernels ready ({seconds:.1f} s)")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())

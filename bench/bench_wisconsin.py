"""Our real-time model against the University of Wisconsin's open low-fidelity vehicle models, one run.

The Library of Low-Fidelity Vehicle Models (Unjhawala, Mahajan, Serban, Negrut; JOSS,
doi:10.21105/joss.06548; sources: https://github.com/uwsbel/low-fidelity-dynamic-models) has 18- and
24-DOF double-track models (TMeasy tyres, half-implicit integrator) in C++.  This script builds
their CPU models from a checkout of those sources with the compiler flags of their CMake release
build (``g++ -O3 -std=c++17``), links a small timing harness of ours against them (constant
throttle and a sine steer on the HMMWV parameter set from rest, stepped through their public
``IntegrateStep``, no output written), and prints the CPU
seconds per simulated second of each beside ours at our default method and step (moose), measured
in the same run, and the ratio ours / theirs (ours ahead: ratio <= 1).

The sources are not bundled and this script downloads nothing: point ``OFFHIGHWAY_LFDM_SRC`` at a
checkout (``git clone https://github.com/uwsbel/low-fidelity-dynamic-models``); without it, or
without a C++ compiler, the script says so and exits 0 (``make bench`` runs every script).

Usage: ``OFFHIGHWAY_LFDM_SRC=/path/to/low-fidelity-dynamic-models python bench/bench_wisconsin.py
[--step 1e-3] [--seconds 20] [--repeat 5]``.  ``--step``: their integration step [s] (the paper's
real-time figures use 1 ms).  Run on a quiet machine, or compare only the ratios of one run.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ENV = "OFFHIGHWAY_LFDM_SRC"
SOURCE_URL = "https://github.com/uwsbel/low-fidelity-dynamic-models"

#: the timing harness: MODEL (18 or 24), the solver's header, class and Initialize arguments
HARNESS = r"""
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include "dof@N@_halfImplicit.h"
int main(int argc, char** argv) {
    std::string dir = argv[1];
    double step = std::atof(argv[2]), seconds = std::atof(argv[3]);
    int repeat = std::atoi(argv[4]);
    double best = 1e300;
    for (int r = 0; r < repeat; ++r) {
        d@N@SolverHalfImplicit solver;
        solver.Construct(dir + "/vehicle.json", dir + "/tmeasy.json"@SUS@);
        solver.SetTimeStep(step);
        d@N@::VehicleState veh; d@N@::TMeasyState lf, rf, lr, rr;
        @SUSDECL@
        solver.Initialize(veh, lf, rf, lr, rr@SUSARGS@);
        std::clock_t c0 = std::clock();
        double t = 0.0;
        long n = (long)std::llround(seconds / step);
        for (long k = 0; k < n; ++k)
            t = solver.IntegrateStep(t, 0.3, 0.3 * std::sin(0.5 * t), 0.0);
        double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
        if (cpu < best) best = cpu;
        if (!std::isfinite(t)) { std::printf("non-finite time\n"); return 1; }
    }
    std::printf("%.9g\n", best / seconds);
    return 0;
}
"""


def _harness(dof: int) -> str:
    src = HARNESS.replace("@N@", str(dof))
    if dof == 24:
        return (
            src.replace("@SUS@", ', dir + "/suspension.json"')
            .replace("@SUSDECL@", "d24::SuspensionState slf, srf, slr, srr;")
            .replace("@SUSARGS@", ", slf, srf, slr, srr")
        )
    return src.replace("@SUS@", "").replace("@SUSDECL@", "").replace("@SUSARGS@", "")


def build(src: Path, dof: int, out: Path) -> Path | str:
    """The harness executable for the ``dof`` model, or why it could not be built."""
    model = src / "wheeled_vehicle_models" / f"{dof}dof"
    files = [model / f"dof{dof}.cpp", model / f"dof{dof}_halfImplicit.cpp", model.parent / "utils" / "utils.cpp"]
    missing = [str(f) for f in files if not f.is_file()]
    if missing:
        return f"missing {', '.join(missing)}"
    harness = out / f"harness{dof}.cpp"
    harness.write_text(_harness(dof))
    exe = out / f"harness{dof}"
    cxx = os.environ.get("CXX") or shutil.which("g++") or shutil.which("c++")
    if cxx is None:
        return "no C++ compiler (set CXX)"
    cmd = [
        cxx,
        "-O3",
        "-std=c++17",
        f"-I{model}",
        f"-I{model.parent / 'utils'}",
        f"-I{model.parent / 'third_party'}",
        str(harness),
        *map(str, files),
        "-o",
        str(exe),
    ]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        return f"build failed: {res.stderr.strip().splitlines()[-1] if res.stderr.strip() else res.returncode}"
    return exe


def theirs(exe: Path, src: Path, dof: int, step: float, seconds: float, repeat: int) -> float | str:
    """CPU seconds per simulated second of their model (best of ``repeat``), or why not."""
    data = src / "wheeled_vehicle_models" / f"{dof}dof" / "data" / "json" / "HMMWV"
    needed = ["vehicle.json", "tmeasy.json"] + (["suspension.json"] if dof == 24 else [])
    if not all((data / n).is_file() for n in needed):
        return f"missing the HMMWV parameter files in {data}"
    res = subprocess.run(
        [str(exe), str(data), repr(step), repr(seconds), str(repeat)], capture_output=True, text=True, timeout=600
    )
    if res.returncode != 0:
        return f"run failed: {(res.stdout + res.stderr).strip()[-200:]}"
    return float(res.stdout.strip().splitlines()[-1])


def ours(repeat: int) -> float:
    """Our CPU seconds per simulated second: moose, default method and step (best of ``repeat``)."""
    import offhighway as oh
    from offhighway.realtime import prepare, simulate_rt

    veh = oh.load_vehicle()
    man = oh.maneuvers.standard("moose", veh)
    setup = prepare(veh, man)
    simulate_rt(veh, man, setup=setup, duration=0.1)  # compile or load the cache
    return min(1.0 / simulate_rt(veh, man, setup=setup).meta["rtf"] for _ in range(repeat))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--step", type=float, default=1e-3, help="their integration step [s]")
    ap.add_argument("--seconds", type=float, default=20.0, help="simulated seconds of each of their runs")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    where = os.environ.get(ENV)
    if not where or not Path(where, "wheeled_vehicle_models").is_dir():
        print(
            f"bench_wisconsin: skipped -- set {ENV} to a checkout of {SOURCE_URL} "
            f"(JOSS doi:10.21105/joss.06548){'; ' + where + ' has no wheeled_vehicle_models/' if where else ''}"
        )
        return 0
    src = Path(where)
    with tempfile.TemporaryDirectory(prefix="lfdm-") as tmp:
        exes = {dof: build(src, dof, Path(tmp)) for dof in (18, 24)}
        for dof, exe in exes.items():
            if isinstance(exe, str):
                print(f"  {dof}-DOF: {exe}")
        t0 = time.process_time()
        mine = ours(args.repeat)
        print(
            f"offhighway real-time model, moose at its default step: {mine * 1e3:.3f} ms CPU per simulated s "
            f"({time.process_time() - t0:.1f} s to measure)"
        )
        for dof, exe in exes.items():
            if isinstance(exe, str):
                continue
            other = theirs(exe, src, dof, args.step, args.seconds, args.repeat)
            if isinstance(other, str):
                print(f"  {dof}-DOF: {other}")
                continue
            print(
                f"  Wisconsin {dof}-DOF (half-implicit, {args.step * 1e3:g} ms): {other * 1e3:.3f} ms CPU per "
                f"simulated s; ours / theirs = {mine / other:.2f} (<= 1: ours ahead)"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())

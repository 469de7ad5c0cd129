"""Start-up: the package and its subpackages load their names on first use, so that importing
offhighway (every command line does, ``--help`` included) loads neither numba nor SciPy, and every
public name still resolves."""
import importlib
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

LAZY_PACKAGES = ("offhighway", "offhighway.comfort", "offhighway.kinematics", "offhighway.maneuvers",
                 "offhighway.road", "offhighway.tire", "offhighway.vehicle", "offhighway.suspension",
                 "offhighway.validation", "offhighway.wheel", "offhighway.analysis", "offhighway.tilt",
                 "offhighway.fmu", "offhighway.realtime")

LIGHT = """
import json, sys
import offhighway as oh
v = oh.__version__
import offhighway.cli, offhighway.realtime
methods = offhighway.realtime.METHODS
from offhighway.tire import Tire
from offhighway.vehicle import load_vehicle
from offhighway.comfort import weighted_rms
json.dump({m: m in sys.modules for m in ("numba", "scipy", "scipy.signal", "scipy.ndimage")}, sys.stdout)
"""


def test_importing_the_package_loads_neither_numba_nor_scipy():
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    res = subprocess.run([sys.executable, "-c", LIGHT], capture_output=True, text=True, env=env, timeout=300,
                         cwd=ROOT)
    assert res.returncode == 0, res.stderr[-2000:]
    loaded = json.loads(res.stdout.strip().splitlines()[-1])
    assert not any(loaded.values()), loaded


@pytest.mark.parametrize("package", LAZY_PACKAGES)
def test_every_public_name_resolves(package):
    mod = importlib.import_module(package)
    for name in mod.__all__:
        assert getattr(mod, name) is not None, (package, name)
    assert set(mod.__all__) <= set(dir(mod))
    with pytest.raises(AttributeError):
        getattr(mod, "no_such_name")  # noqa: B009  (the lazy loader's __getattr__, as a name lookup)


@pytest.mark.parametrize("package", LAZY_PACKAGES)
def test_no_future_import_among_the_public_names(package):
    assert "annotations" not in dir(importlib.import_module(package))


def test_the_top_level_names_every_subpackage_and_the_result_type():
    import offhighway as oh
    from offhighway.result import Result
    assert set(oh._LAZY_SUBMODULES) <= set(oh.__all__) and len(set(oh.__all__)) == len(oh.__all__)
    assert oh.Result is Result


def test_a_name_stays_a_name_when_its_module_of_the_same_name_loads_first():
    """``maneuvers.standard`` is the function even when ``maneuvers/standard.py`` is imported by
    name before anyone asks the package for it (as an eager import in the package made it)."""
    code = ("import offhighway.maneuvers.standard as m, offhighway.vehicle.equilibrium, offhighway.analysis.modes\n"
            "import offhighway.maneuvers as M, offhighway.vehicle as V, offhighway.analysis as A\n"
            "assert callable(M.standard) and callable(V.equilibrium) and callable(A.modes)\n"
            "from offhighway.maneuvers import standard; assert callable(standard)\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300,
                         cwd=ROOT)
    assert res.returncode == 0, res.stderr[-2000:]

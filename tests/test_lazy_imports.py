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

LAZY_PACKAGES = (
    "offhighway",
    "offhighway.comfort",
    "offhighway.kinematics",
    "offhighway.maneuvers",
    "offhighway.road",
    "offhighway.tire",
    "offhighway.vehicle",
    "offhighway.suspension",
    "offhighway.validation",
    "offhighway.wheel",
    "offhighway.analysis",
    "offhighway.tilt",
    "offhighway.fmu",
    "offhighway.realtime",
)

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
    res = subprocess.run([sys.executable, "-c", LIGHT], capture_output=True, text=True, env=env, timeout=300, cwd=ROOT)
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
    code = (
        "import offhighway.maneuvers.standard as m, offhighway.vehicle.equilibrium, offhighway.analysis.modes\n"
        "import offhighway.maneuvers as M, offhighway.vehicle as V, offhighway.analysis as A\n"
        "assert callable(M.standard) and callable(V.equilibrium) and callable(A.modes)\n"
        "from offhighway.maneuvers import standard; assert callable(standard)\n"
    )
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300, cwd=ROOT)
    assert res.returncode == 0, res.stderr[-2000:]


def _lazy_table_and_type_imports(package: str) -> tuple[dict[str, str], dict[str, str]]:
    """A lazy package's table (name -> its module, as ``lazy_names`` gets it) and the names its
    ``if TYPE_CHECKING:`` block imports (name -> the module it imports it from), read from the source."""
    import ast

    path = ROOT / "src" / Path(*package.split(".")) / "__init__.py"
    tree = ast.parse(path.read_text())
    call = next(n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", None) == "lazy_names")
    table = call.args[1]
    if isinstance(table, ast.Name):
        table = next(
            n.value
            for n in tree.body
            if isinstance(n, ast.Assign) and any(getattr(t, "id", None) == call.args[1].id for t in n.targets)
        )
    lazy = ast.literal_eval(table)
    typed = {}
    for node in tree.body:
        if isinstance(node, ast.If) and getattr(node.test, "id", None) == "TYPE_CHECKING":
            for imp in node.body:
                assert isinstance(imp, ast.ImportFrom), ast.dump(imp)
                for alias in imp.names:
                    assert alias.asname == alias.name, f"{package}: {alias.name} re-exported as {alias.asname}"
                    typed[alias.name] = "." * imp.level + (imp.module or "")
    return lazy, typed


@pytest.mark.parametrize("package", LAZY_PACKAGES)
def test_a_type_checker_sees_every_lazy_name_where_it_loads(package):
    """Each name loaded on first use is imported, for a type checker only, from the module it is
    loaded from (``from .model import Tire as Tire``): ``mypy`` sees ``offhighway.tire.Tire`` as the
    class, not as the ``object`` a module ``__getattr__`` returns."""
    lazy, typed = _lazy_table_and_type_imports(package)
    assert typed == lazy


def test_the_type_check_view_check_can_fail(tmp_path, monkeypatch):
    """A package whose lazy table and type-checking imports disagree is found."""
    pkg = tmp_path / "src" / "fakepkg"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text(
        "from typing import TYPE_CHECKING\nfrom offhighway._lazy import lazy_names\n"
        "__getattr__, __dir__ = lazy_names(__name__, {'A': '.a', 'B': '.b'}, globals())\n"
        "if TYPE_CHECKING:\n    from .a import A as A\n"
    )
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    lazy, typed = _lazy_table_and_type_imports("fakepkg")
    assert lazy == {"A": ".a", "B": ".b"} and typed == {"A": ".a"}

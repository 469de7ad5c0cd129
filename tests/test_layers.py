"""The layering of docs/architecture.md holds: the shared layer imports neither vehicle model, the
two models do not import each other, and the models and tools load lazily (Exudyn only for a user
who touches the multibody model)."""
import ast
import subprocess
import sys
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "src" / "offhighway"
SHARED = ("tire", "road", "suspension", "vehicle", "kinematics", "wheel", "maneuvers", "comfort")
ABOVE = ("realtime", "multibody", "analysis", "validation")


def _imports(path: Path) -> set[str]:
    """offhighway subpackages a module imports (absolute or relative), by first name."""
    tree = ast.parse(path.read_text())
    rel_base = path.relative_to(PKG).parts[:-1]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(rel_base)[:len(rel_base) - (node.level - 1)] if node.level > 1 else list(rel_base)
                parts = base + (node.module.split(".") if node.module else [])
            elif node.module and node.module.startswith("offhighway"):
                parts = node.module.split(".")[1:]
            else:
                continue
            if parts:
                out.add(parts[0])
            elif node.level:
                out.update(a.name for a in node.names)
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("offhighway."):
                    out.add(a.name.split(".")[1])
    # module-name strings of lazy registries ("offhighway.multibody.bench:...") are references too
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value.startswith("offhighway."):
            out.add(node.value.split(".")[1].split(":")[0])
    return out


def _modules(package):
    return sorted((PKG / package).rglob("*.py"))


@pytest.mark.parametrize("package", SHARED)
def test_shared_layer_imports_no_model(package):
    for path in _modules(package):
        bad = _imports(path) & set(ABOVE)
        # the kinematics bench names the multibody solver in its registry, loaded only when asked for
        if path.name == "bench.py" and package == "kinematics":
            bad -= {"multibody"}
        assert not bad, f"{path.relative_to(PKG)} imports {sorted(bad)}"


@pytest.mark.parametrize("package, other", [("realtime", "multibody"), ("multibody", "realtime")])
def test_the_models_do_not_import_each_other(package, other):
    for path in _modules(package):
        assert other not in _imports(path), f"{path.relative_to(PKG)} imports {other}"


def test_submodules_load_lazily_without_exudyn():
    code = ("import sys, offhighway as oh\n"
            "assert 'exudyn' not in sys.modules and 'offhighway.realtime' not in sys.modules\n"
            "h = oh.analysis.max_stable_step([-1.0], 'rk4').h\n"
            "assert abs(h - 2.785293563405) < 1e-9\n"
            "assert callable(oh.analysis.analyse) and callable(oh.realtime.simulate_rt)\n"
            "assert callable(oh.validation.nrmse_pct)\n"
            "assert 'exudyn' not in sys.modules\n"
            "assert oh.multibody.MultibodyModel and 'exudyn' in sys.modules\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]


def test_design_studies_use_the_real_time_model_only():
    """A study runs the real-time model; the multibody model (Exudyn) is the user's separate
    validation step (``offhighway validate --vehicle best.toml``), never loaded by a worker."""
    for path in _modules("study"):
        assert not _imports(path) & {"multibody", "validation"} - ({"validation"} if path.name == "report.py" else set()), \
            f"{path.relative_to(PKG)} imports a model other than the real-time one"

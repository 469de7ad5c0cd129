"""The layering of docs/architecture.md holds: the shared layer imports neither vehicle model, the
two models do not import each other, the models and tools load lazily (Exudyn only for a user
who touches the multibody model), the command line is its own layer on top (no other package
imports it), the import graph of the subpackages has no cycle and no module imports, even inside a
function, a module that imports it back (the file circles left are named, each with its reason)."""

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
                base = list(rel_base)[: len(rel_base) - (node.level - 1)] if node.level > 1 else list(rel_base)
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


def _import_statements(path: Path) -> set[str]:
    """offhighway subpackages and top-level modules a module names in its import statements (not
    in strings: a lazy registry's module name is no import edge)."""
    tree = ast.parse(path.read_text())
    rel_base = path.relative_to(PKG).parts[:-1]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(rel_base)[: len(rel_base) - (node.level - 1)]
                parts = base + (node.module.split(".") if node.module else [])
                if not parts:  # ``from . import x`` in the top-level package
                    out.update(a.name for a in node.names)
                    continue
            elif node.module and (node.module == "offhighway" or node.module.startswith("offhighway.")):
                parts = node.module.split(".")[1:] or [a.name for a in node.names]
            else:
                continue
            out.add(parts[0])
        elif isinstance(node, ast.Import):
            out.update(a.name.split(".")[1] for a in node.names if a.name.startswith("offhighway."))
    return out


SUBPACKAGES = sorted(p.name for p in PKG.iterdir() if (p / "__init__.py").is_file())


def package_graph() -> dict[str, set[str]]:
    """Import edges between the top-level subpackages (``road -> tire``: a module of road/ imports
    tire/), the command line (``cli/``) left out as a source."""
    graph = {name: set() for name in SUBPACKAGES if name != "cli"}
    for name in graph:
        for path in _modules(name):
            graph[name] |= {d for d in _import_statements(path) if d in graph and d != name}
    return graph


def test_the_package_graph_has_no_cycle():
    import graphlib

    graph = package_graph()
    try:
        order = list(graphlib.TopologicalSorter(graph).static_order())
    except graphlib.CycleError as exc:
        pytest.fail(f"import cycle between subpackages: {' -> '.join(exc.args[1])}")
    assert set(order) == set(graph)


def test_the_cycle_check_finds_a_cycle():
    """The check above can fail: a made-up edge from tire/ up to road/ closes a cycle."""
    import graphlib

    graph = package_graph()
    assert "tire" in graph["road"]
    graph["tire"].add("road")
    with pytest.raises(graphlib.CycleError):
        list(graphlib.TopologicalSorter(graph).static_order())


def test_no_package_imports_the_command_line():
    """The command line is the top layer: only ``python -m offhighway`` (``__main__.py``) names it."""
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(PKG)
        if rel.parts[0] == "cli" or rel == Path("__main__.py"):
            continue
        assert "cli" not in _imports(path) | _import_statements(path), f"{rel} imports offhighway.cli"


def test_every_verb_module_lives_in_cli():
    """No argument parser outside cli/: a verb group is a module there."""
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(PKG)
        if rel.parts[0] != "cli":
            text = path.read_text()
            assert "add_parser(" not in text and "import argparse" not in text, f"{rel} defines CLI verbs"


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
    code = (
        "import sys, offhighway as oh\n"
        "assert 'exudyn' not in sys.modules and 'offhighway.realtime' not in sys.modules\n"
        "h = oh.analysis.max_stable_step([-1.0], 'rk4').h\n"
        "assert abs(h - 2.785293563405) < 1e-9\n"
        "assert callable(oh.analysis.analyse) and callable(oh.realtime.simulate_rt)\n"
        "assert callable(oh.validation.nrmse_pct)\n"
        "assert 'exudyn' not in sys.modules\n"
        "assert oh.multibody.MultibodyModel and 'exudyn' in sys.modules\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]


def test_design_studies_use_the_real_time_model_only():
    """A study runs the real-time model; the multibody model (Exudyn) is the user's separate
    validation step (``offhighway validate --vehicle best.toml``), never loaded by a worker."""
    for path in _modules("study"):
        assert not _imports(path) & {"multibody", "validation"}, (
            f"{path.relative_to(PKG)} imports a model other than the real-time one"
        )


# ------------------------------------------------------------------------------------- file circles
def _module_name(path: Path) -> str:
    """``offhighway.road.spec`` for road/spec.py, ``offhighway.road`` for road/__init__.py."""
    parts = ("offhighway",) + path.relative_to(PKG).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _type_checking_only(tree: ast.AST) -> set[int]:
    """ids of the import nodes under ``if TYPE_CHECKING:`` (never run, so no load-order edge)."""
    out = set()
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.If)
            and isinstance(node.test, (ast.Name, ast.Attribute))
            and (getattr(node.test, "id", None) or getattr(node.test, "attr", None)) == "TYPE_CHECKING"
        ):
            out.update(id(n) for stmt in node.body for n in ast.walk(stmt))
    return out


def module_graph() -> dict[str, set[str]]:
    """Import edges between offhighway's modules (files): every import statement, at module level
    or inside a function, absolute or relative; ``from X import name`` is an edge to the submodule
    ``X.name`` when that is a module, else to ``X`` itself (a package's ``__init__.py``)."""
    paths = {_module_name(p): p for p in PKG.rglob("*.py")}

    def resolve(name: str) -> str | None:
        parts = name.split(".")
        while parts and ".".join(parts) not in paths:
            parts.pop()
        return ".".join(parts) if parts else None

    graph: dict[str, set[str]] = {}
    for mod, path in paths.items():
        tree = ast.parse(path.read_text())
        skip = _type_checking_only(tree)
        package = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
        edges = set()
        for node in ast.walk(tree):
            if id(node) in skip:
                continue
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                    full = ".".join(base + ([node.module] if node.module else []))
                elif node.module and node.module.split(".")[0] == "offhighway":
                    full = node.module
                else:
                    continue
                for alias in node.names:
                    target = f"{full}.{alias.name}" if f"{full}.{alias.name}" in paths else resolve(full)
                    if target:
                        edges.add(target)
            elif isinstance(node, ast.Import):
                edges.update(t for a in node.names if a.name.split(".")[0] == "offhighway" and (t := resolve(a.name)))
        edges.discard(mod)
        graph[mod] = edges
    return graph


def file_circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


#: file circles a change has to leave for now, each with its reason (none are left); a circle not
#: named here fails the test below, and an entry that no longer closes a circle fails the next one
KNOWN_CIRCLES: dict[frozenset[str], str] = {}


def _unexplained(circles: list[list[str]]) -> list[list[str]]:
    return [c for c in circles if frozenset(c) not in KNOWN_CIRCLES]


def test_no_file_circle():
    """No module imports, directly or through others, a module that imports it back (inside a
    function too): the shared piece of two such modules lives in one of them or below both."""
    bad = _unexplained(file_circles(module_graph()))
    assert not bad, "file circles: " + "; ".join(" <-> ".join(c) for c in bad)


def test_every_known_circle_is_still_one():
    """The allow-list holds only circles that exist (one broken is taken off it)."""
    found = {frozenset(c) for c in file_circles(module_graph())}
    assert set(KNOWN_CIRCLES) <= found, sorted(sorted(c) for c in set(KNOWN_CIRCLES) - found)


def test_the_circle_check_finds_a_made_up_circle():
    """The check can fail: a made-up edge from the shared layer's errors module to the tables'
    module that imports it closes a circle, and a three-module ring is found whole."""
    graph = module_graph()
    assert "offhighway.errors" in graph["offhighway.kinematics.tables"]
    graph["offhighway.errors"] = graph["offhighway.errors"] | {"offhighway.kinematics.tables"}
    bad = _unexplained(file_circles(graph))
    assert any({"offhighway.errors", "offhighway.kinematics.tables"} <= set(c) for c in bad), bad
    ring = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert file_circles(ring) == [["a", "b", "c"]]


def test_the_module_graph_sees_function_level_and_relative_imports():
    """The edges the circle check relies on: a relative import inside a function (the result's
    MDF reader) and ``from package import submodule`` (the top-level package's ``errors``)."""
    graph = module_graph()
    assert "offhighway.mdf_codec" in graph["offhighway.result"]
    assert "offhighway.errors" in graph["offhighway"]


# ---------------------------------------------------------------------- private attributes
#: the classes whose private attributes no other module reads: (module file, class name).  The
#: run owns its compiled loop's working set and hands it out whole (``RealtimeRun.arrays``); the
#: driver its resampled path (``Driver.path_arrays``)
PRIVATE_OWNERS = (("realtime/run.py", "RealtimeRun"), ("maneuvers/driver.py", "Driver"))


def private_names(path: Path, cls: str) -> set[str]:
    """The private attributes (``_x``, not dunders) class ``cls`` of ``path`` sets on ``self`` or
    defines as methods."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    node = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == cls)
    names = set()
    for n in ast.walk(node):
        if (
            isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))
            and n.name.startswith("_")
            and not n.name.startswith("__")
        ):
            names.add(n.name)
        if (
            isinstance(n, ast.Attribute)
            and isinstance(n.ctx, ast.Store)
            and isinstance(n.value, ast.Name)
            and n.value.id == "self"
            and n.attr.startswith("_")
            and not n.attr.startswith("__")
        ):
            names.add(n.attr)
    return names


def foreign_private_reads(source: str, names: set[str]) -> list[tuple[int, str]]:
    """``(line, text)`` of each ``<object>._name`` in ``source`` with ``_name`` in ``names`` and the
    object not ``self`` or ``cls`` (a class's own private attributes are its own business)."""
    hits = []
    for n in ast.walk(ast.parse(source)):
        if (
            isinstance(n, ast.Attribute)
            and n.attr in names
            and not (isinstance(n.value, ast.Name) and n.value.id in ("self", "cls"))
        ):
            hits.append((n.lineno, ast.unparse(n)))
    return hits


def test_no_module_reads_the_private_attributes_of_the_run_or_the_driver():
    """Outside its own module nothing reads a private attribute of the real-time run or of the
    driver (their arrays go out whole through public names: ``RealtimeRun.arrays``,
    ``Driver.path_arrays``), in the package and in the benchmarks."""
    bad = []
    for rel, cls in PRIVATE_OWNERS:
        owner = PKG / rel
        names = private_names(owner, cls)
        assert names, (rel, cls)
        for path in sorted(PKG.rglob("*.py")) + sorted((PKG.parents[1] / "bench").glob("*.py")):
            if path == owner:
                continue
            for line, text in foreign_private_reads(path.read_text(encoding="utf-8"), names):
                bad.append(f"{path.relative_to(PKG.parents[1])}:{line}: {text} ({cls})")
    assert not bad, "\n".join(bad)


def test_the_private_read_check_finds_a_made_up_read():
    """The check can fail: the run's output row read from outside is found, its own ``self._row``
    and a dunder are not."""
    names = private_names(PKG / "realtime" / "run.py", "RealtimeRun")
    assert {"_a", "_raise", "_owns_setup"} <= names and not any(n.startswith("__") for n in names)
    src = "def f(run, d):\n    x = run._a\n    return self._a, d.__class__, run._raise(1, 2, 3)\n"
    assert foreign_private_reads(src, names) == [(2, "run._a"), (3, "run._raise")]

"""Names of a package loaded from its submodules on first use (PEP 562), written once.

A package ``__init__`` that imported every submodule at import time made ``import offhighway``
(and with it every command line, ``offhighway --help`` included) pay for numba, SciPy and the
compiled kernels' caches before doing anything.  With :func:`lazy_names` the package lists where
each public name lives and imports that module the first time the name is asked for
(``from offhighway.tire import Tire``, ``oh.tire.Tire``, ``oh.tire.kernel``, ``dir()`` and
``__all__`` keep working).
"""

from __future__ import annotations

import __future__
import importlib
import importlib.util
import sys
import types
from typing import Any, Callable


def lazy_names(
    package: str, names: dict[str, str], namespace: dict[str, Any], submodules: tuple[str, ...] = ()
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` for the package ``package`` whose module dict is ``namespace``:
    each key of ``names`` is the attribute of that name of the module given as its value (a
    relative module name: ``".model"`` in the package, ``"..suspension"`` beside it); each name in
    ``submodules``, and any other name that is a submodule of the package, is that submodule.  A
    loaded name is kept in the package's namespace, so it is looked up once.

    A name defined in a submodule of the same name (``standard`` in ``maneuvers/standard.py``) stays
    the name, not the submodule, however the submodule is first imported: the import system's
    binding of a newly loaded submodule on its package is ignored for those names (as an eager
    ``from .standard import standard`` in the package overrode it)."""
    if isinstance(namespace.get("annotations"), __future__._Feature):
        del namespace["annotations"]  # ``from __future__ import annotations`` is no public name
    shadowed = frozenset(name for name, where in names.items() if where == "." + name)
    if shadowed:
        module = sys.modules[package]

        class _Package(types.ModuleType):
            def __setattr__(self, name: str, value: Any) -> None:
                if name in shadowed and isinstance(value, types.ModuleType) and name not in self.__dict__:
                    return  # the submodule's binding: the name keeps its own value
                super().__setattr__(name, value)

        module.__class__ = _Package

    def __getattr__(name: str) -> Any:
        if name in names:
            value = getattr(importlib.import_module(names[name], package), name)
        elif name in submodules or (
            not name.startswith("__") and importlib.util.find_spec(f"{package}.{name}") is not None
        ):
            value = importlib.import_module(f"{package}.{name}")
        else:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(names) | set(submodules))

    return __getattr__, __dir__

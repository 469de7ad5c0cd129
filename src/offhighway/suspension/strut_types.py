"""Strut laws by name: the registry behind a vehicle file's ``[front_suspension.strut] type``.

A strut law registers itself with :func:`register` when its module is imported: its name (the
file's ``type``), the function that reads its table, and a line for the docs.  The strut objects it
returns answer three questions every model and tool asks in the same words, so no other package
names a strut type:

* ``packed()`` -- the compiled force element's parameter vector (both models);
* ``annotate_result(result, vehicle, strut_states)`` -- what the law adds to a finished run's
  meta, or the error it raises (the surrogate's input-range guard; a physics strut adds nothing);
* ``files()`` -- the files its table names (key -> resolved path: the surrogate's ``weights``),
  which a saved vehicle file and an FMU carry with it.

Adding a law touches this package only: a module with its dataclass (usually a subclass of
:class:`~offhighway.suspension.hydropneumatic.HydroStrut`) and a ``register(...)`` call, and its
module path in :data:`BUILTIN` (see ``docs/hydropneumatic.md``, "Adding a strut law").
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any, Callable

from ..errors import InvalidValueError

#: the modules of the strut laws offhighway ships (each registers itself when imported)
BUILTIN = ("offhighway.suspension.hydropneumatic", "offhighway.suspension.surrogate_strut")


@dataclass(frozen=True)
class StrutType:
    """A registered strut law: ``name`` (the vehicle file's ``type``), ``from_table(raw,
    static_force, base_dir, source, prefix, check_load)`` -> the strut, ``doc`` (one line) and
    ``reference``: its table's section of the vehicle-file reference (Markdown; '' for none)."""

    name: str
    from_table: Callable[..., Any]
    doc: str
    reference: str = ""


_TYPES: dict[str, StrutType] = {}


def register(name: str, from_table: Callable[..., Any], doc: str, reference: str = "") -> None:
    """Register the strut law ``name`` (a module calls this once, when it is imported)."""
    _TYPES[name] = StrutType(name, from_table, doc, reference)


def strut_types() -> dict[str, StrutType]:
    """Every registered law by name (the built-in ones imported first)."""
    for module in BUILTIN:
        importlib.import_module(module)
    return dict(_TYPES)


def strut_from_table(
    raw: dict[str, Any], static_force: float, base_dir: Any, source: str, prefix: str, check_load: bool = True
) -> Any:
    """The strut of a vehicle file's strut table ``raw`` by its ``type``; an unknown type is an
    :class:`~offhighway.errors.InvalidValueError` naming ``prefix.type`` and the known ones."""
    types = strut_types()
    kind = raw.get("type")
    if kind not in types:
        raise InvalidValueError(source, f"{prefix}.type", kind, " or ".join(repr(n) for n in sorted(types)))
    return types[kind].from_table(raw, static_force, base_dir, source=source, prefix=prefix, check_load=check_load)

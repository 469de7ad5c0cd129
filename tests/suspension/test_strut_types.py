"""Strut laws as a registry: the file's ``type`` picks the law, a new law needs this package only."""

from dataclasses import dataclass, fields

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError
from offhighway.suspension import strut_types
from offhighway.suspension.hydropneumatic import HydroStrut, strut_from_dict


def test_the_builtin_laws_are_registered():
    types = strut_types.strut_types()
    assert {"hydropneumatic", "surrogate"} <= set(types)
    assert all(t.doc for t in types.values())


def test_an_unknown_type_names_the_known_ones():
    hyd = oh.load_vehicle("hydro")
    with pytest.raises(InvalidValueError, match=r"front_suspension\.strut\.type.*'hydropneumatic'.*'surrogate'"):
        hyd.with_changes({"front_suspension.strut.type": "magnetorheological"})


@dataclass(frozen=True)
class _TaggedStrut(HydroStrut):
    """The physics strut under another name that marks every run it took part in."""

    def annotate_result(self, result, vehicle, strut_states=None) -> None:
        result.meta["tagged_strut"] = float(np.max(result["strut_fl.force"]))


def _tagged_from_table(raw, static_force, base_dir, source, prefix, check_load=True):
    phys = strut_from_dict(
        {k: v for k, v in raw.items() if k != "type"} | {"type": "hydropneumatic"},
        static_force,
        source=source,
        prefix=prefix,
        check_load=check_load,
    )
    return _TaggedStrut(**{f.name: getattr(phys, f.name) for f in fields(HydroStrut)})


def test_a_registered_law_is_used_by_the_loader_and_both_models(monkeypatch):
    """A law registered from outside the models runs in the RT model with the physics strut's
    forces (the same packed vector) and its own result hook."""
    monkeypatch.setattr(strut_types, "_TYPES", dict(strut_types._TYPES))
    strut_types.register("tagged", _tagged_from_table, "a test law")
    hyd = oh.load_vehicle("hydro")
    tagged = hyd.with_changes({"front_suspension.strut.type": "tagged"})
    assert isinstance(tagged.front_suspension.strut, _TaggedStrut)
    man = oh.maneuvers.standard("bump", hyd, duration=1.0)
    a, b = oh.simulate(hyd, man, model="rt"), oh.simulate(tagged, man, model="rt")
    assert np.array_equal(a["strut_fl.force"], b["strut_fl.force"])
    assert b.meta["tagged_strut"] == float(np.max(a["strut_fl.force"])) and "tagged_strut" not in a.meta


def test_no_other_package_names_a_strut_type():
    """Outside suspension/ (and the surrogate's own tooling, surrogate/ and its verb), no module names a strut
    law's module or its type string: the models, the loader and the exporters ask the strut."""
    import re
    from pathlib import Path

    root = Path(oh.__file__).resolve().parent
    # a type string in any quoting: 'x', "x", or escaped inside another string (\"x\")
    pattern = re.compile(r"surrogate_strut|SurrogateStrut|\\?[\"'](hydropneumatic|surrogate)\\?[\"']")
    offenders = []
    for path in root.rglob("*.py"):
        rel = path.relative_to(root).as_posix()
        if rel.startswith(("suspension/", "surrogate/")) or rel in ("__init__.py", "cli/surrogate.py"):
            continue
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if pattern.search(line):
                offenders.append(f"{rel}:{n}: {line.strip()}")
    assert not offenders, offenders

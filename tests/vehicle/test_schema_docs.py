"""The vehicle-file reference documents every key the loader accepts."""

from pathlib import Path

from offhighway.vehicle.schema import SCHEMA, SUSPENSION_HARDPOINTS, describe_markdown

DOC = Path(__file__).resolve().parents[2] / "docs" / "vehicle-file.md"


def _keys(table, prefix=""):
    for key, spec in table.items():
        if isinstance(spec, dict):
            yield from _keys(spec, f"{prefix}{key}.")
        else:
            yield prefix, key


def test_every_schema_key_is_documented():
    text = DOC.read_text()
    for prefix, key in _keys(SCHEMA):
        assert f"`{key}`" in text, f"{prefix}{key} missing from docs/vehicle-file.md"
    for names in SUSPENSION_HARDPOINTS.values():
        for name in names:
            assert f"`{name}`" in text


def test_doc_is_current():
    """docs/vehicle-file.md is generated: `offhighway vehicle schema > docs/vehicle-file.md`."""
    assert DOC.read_text() == describe_markdown()


def _sections(text):
    """Heading (e.g. "`[masses]`") -> its table rows."""
    out, head = {}, None
    for line in text.splitlines():
        if line.startswith("### "):
            head = line[4:].split(" (")[0].strip()
            out[head] = []
        elif head and line.startswith("| `"):
            out[head].append(line)
    return out


def test_every_number_has_its_physical_range_in_the_doc():
    """Each numeric key's row shows its range (SI) as the reader enforces it."""
    from offhighway.vehicle.schema import Field, range_text
    from offhighway.suspension.hydropneumatic import PARAMETER_RANGES

    sections = _sections(DOC.read_text())

    def walk(table, prefix):
        for key, spec in table.items():
            if isinstance(spec, dict):
                yield from walk(spec, f"{prefix}.{key}" if prefix else key)
            elif isinstance(spec, Field) and spec.kind in ("number", "vector3", "array", "tensor3"):
                yield prefix, key, spec

    checked = 0
    for prefix, key, spec in walk(SCHEMA, ""):
        assert spec.low is not None and spec.high is not None, f"{prefix}.{key} has no physical range"
        rows = [r for r in sections[f"`[{prefix}]`"] if r.startswith(f"| `{key}` |")]
        assert len(rows) == 1 and f"| {range_text(spec)} |" in rows[0], (prefix, key, rows)
        checked += 1
    assert checked > 60
    strut = sections["`[front_suspension.strut]`"]
    for name, (lo, hi) in PARAMETER_RANGES.items():
        if name == "static_force":  # not a file key: the equilibrium's
            continue
        assert any(r.startswith(f"| `{name}` |") and f"| {lo:g} .. {hi:g} |" in r for r in strut), name

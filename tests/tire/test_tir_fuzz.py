"""Property-based fuzzing of the .tir reader and Tire construction.

Start from real files -- the bundled tyres in ``src/offhighway/data/tires/`` and the third-party
ones in ``shared/reference/tir/`` (read in place, never copied into the repository; absent ones
are left out) -- mutate them (a value replaced by a random float, int, string, inf, NaN, a huge or
an empty one; a line deleted or duplicated; the file truncated; random bytes inserted; a unit
changed), write the result to a temporary file and require: either :meth:`Tire.from_tir`
succeeds and the tyre evaluates finite at a few points, or it raises an
:class:`~offhighway.errors.OffhighwayError` -- never any other exception.

The examples are derandomized (the same ones every run, so that CI is reproducible); set
``OFFHIGHWAY_FUZZ_EXAMPLES`` to run more, and ``OFFHIGHWAY_FUZZ_RANDOM=1`` to draw new ones.
"""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from offhighway.errors import OffhighwayError
from offhighway.tire import Tire
from offhighway.tire.tir import UNIT_NAMES

from .helpers import REFERENCE, TIRES

SOURCES = sorted(TIRES.glob("*.tir")) + sorted((REFERENCE / "tir").glob("*.tir"))
TEXTS = [p.read_bytes() for p in SOURCES]
_SCALE = int(os.environ.get("OFFHIGHWAY_FUZZ_EXAMPLES", "1"))
_RANDOM = os.environ.get("OFFHIGHWAY_FUZZ_RANDOM") == "1"
_ASSIGN = re.compile(rb"^(\s*[A-Za-z_][A-Za-z0-9_]*\s*=\s*)([^$\r\n]*)(.*)$")


def _settings(n):
    return settings(
        max_examples=n * _SCALE,
        deadline=None,
        derandomize=not _RANDOM,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )


#: replacement values: numbers of every size and sign, specials, strings, nothing
VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.floats(min_value=-1e6, max_value=1e6).map(lambda v: f"{v:.6g}"),
    st.integers(min_value=-(10**30), max_value=10**30).map(str),
    st.sampled_from(
        [
            "1e400",
            "-1e400",
            "1e308",
            "-1e308",
            "1e-320",
            "1e300",
            "1e-300",
            "0",
            "-0",
            "nan",
            "inf",
            "-inf",
            "",
            "''",
            "'",
            "'x",
            "1.5D+03",
            "9" * 400,
            "1e",
            ".",
            "-",
            "LEFT",
            "'PAC2002'",
            "1_0",
            "0x10",
            "1,5",
            "{",
            "[X]",
            "=",
            "$",
            "!",
        ]
    ),
    st.text(max_size=12).map(lambda s: s.replace("\n", " ")),
)


def _lines(data: bytes) -> list[bytes]:
    return data.split(b"\n")


#: parameters that divide, are exponents, select a mode or scale everything: drawn more often
SENSITIVE = (
    b"USE_MODE",
    b"FITTYP",
    b"FNOMIN",
    b"UNLOADED_RADIUS",
    b"VERTICAL_STIFFNESS",
    b"LONGVL",
    b"VXLOW",
    b"LFZO",
    b"PKY1",
    b"PKY2",
    b"PKX1",
    b"PKX3",
    b"PTX3",
    b"PTY1",
    b"PTY2",
    b"RIM_RADIUS",
    b"FZMIN",
    b"FZMAX",
    b"CAMMIN",
    b"ELLIPS_ORDER",
    b"ELLIPS_LENGTH",
    b"BREFF",
    b"DREFF",
    b"LMUY",
    b"PCY1",
    b"PDX1",
    b"QBZ1",
    b"LENGTH",
    b"FORCE",
)


def _replace_value(data: bytes, pick: int, value: str, sensitive: bool) -> bytes:
    lines = _lines(data)
    idx = [i for i, line in enumerate(lines) if _ASSIGN.match(line)]
    if sensitive:
        idx = [i for i in idx if _ASSIGN.match(lines[i]).group(1).strip(b" \t=").upper() in SENSITIVE] or idx
    if not idx:  # (an earlier mutation left no assignment)
        return data
    i = idx[pick % len(idx)]
    m = _ASSIGN.match(lines[i])
    lines[i] = m.group(1) + value.encode("utf-8", "surrogatepass") + b" " + m.group(3)
    return b"\n".join(lines)


def _delete_line(data: bytes, pick: int) -> bytes:
    lines = _lines(data)
    del lines[pick % len(lines)]
    return b"\n".join(lines)


def _duplicate_line(data: bytes, pick: int, where: int) -> bytes:
    lines = _lines(data)
    lines.insert(where % (len(lines) + 1), lines[pick % len(lines)])
    return b"\n".join(lines)


def _change_unit(data: bytes, base: str, unit: str) -> bytes:
    new, n = re.subn(
        rb"(?mi)^(\s*" + base.encode() + rb"\s*=\s*)[^$\r\n]*", lambda m: m.group(1) + unit.encode(), data, count=1
    )
    return new if n else data


class Case:
    """A mutated file; its repr (what hypothesis prints for a failing example) says what was done."""

    def __init__(self, name: str, data: bytes, done: list[str]):
        self.name, self.data, self.done = name, data, done

    def __repr__(self) -> str:
        return f"Case({self.name!r}, {self.done!r})"


@st.composite
def mutated(draw):
    """A :class:`Case`: a source file with one to three mutations."""
    k = draw(st.integers(0, len(TEXTS) - 1))
    data = TEXTS[k]
    done = []
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["value", "value", "value", "delete", "duplicate", "units", "truncate", "bytes"]))
        if kind == "value":
            pick, value, sensitive = draw(st.integers(0, 10**6)), draw(VALUES), draw(st.booleans())
            data = _replace_value(data, pick, value, sensitive)
            done.append(f"{'sensitive ' if sensitive else ''}value #{pick} = {value!r}")
        elif kind == "delete":
            pick = draw(st.integers(0, 10**6))
            data = _delete_line(data, pick)
            done.append(f"delete line #{pick}")
        elif kind == "duplicate":
            pick, where = draw(st.integers(0, 10**6)), draw(st.integers(0, 10**6))
            data = _duplicate_line(data, pick, where)
            done.append(f"duplicate line #{pick} at #{where}")
        elif kind == "units":
            base = draw(st.sampled_from(sorted(UNIT_NAMES)))
            unit = draw(
                st.one_of(
                    st.sampled_from(sorted(UNIT_NAMES[base])).map(lambda u: f"'{u}'"),
                    st.sampled_from(["'furlong'", "''", "1e400", "'KM'", "meter"]),
                )
            )
            data = _change_unit(data, base, unit)
            done.append(f"[UNITS] {base} = {unit}")
        elif kind == "truncate":
            at = draw(st.integers(0, len(data)))
            data = data[:at]
            done.append(f"truncate at {at}")
        else:
            at = draw(st.integers(0, len(data)))
            junk = draw(st.binary(min_size=1, max_size=24))
            data = data[:at] + junk + data[at:]
            done.append(f"insert {junk!r} at {at}")
    return Case(SOURCES[k].name, data, done)


#: the evaluation points of a tyre that loaded: loads around FNOMIN, slips, camber
_LOADS = np.array([0.25, 1.0, 1.75])[:, None, None]
_KAPPA = np.array([-0.3, -0.1, 0.0, 0.1, 0.3])[None, :, None]
_ALPHA = np.array([-0.2, -0.1, 0.0, 0.1, 0.2])[None, None, :]


def _check(data: bytes, what) -> None:
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "fuzzed.tir"
        path.write_bytes(data)
        try:
            tire = Tire.from_tir(path)
        except OffhighwayError as exc:
            assert "\n" not in str(exc), what  # one line
            return
        with np.errstate(all="ignore"):
            fz = _LOADS * tire.fnomin
            for mode in ("pure", "combined"):
                for gamma in (0.0, 0.03):
                    out = tire.steady_state(fz, _KAPPA, _ALPHA, gamma, mode=mode)
                    assert all(np.all(np.isfinite(o)) for o in out), (what, mode, gamma)
            assert np.all(np.isfinite(tire.relaxation_lengths(fz[:, 0, 0]))), what
            assert np.isfinite(tire.static_deflection(tire.fnomin)), what
            assert np.isfinite(tire.effective_rolling_radius(fz=tire.fnomin)), what


@pytest.mark.skipif(not SOURCES, reason="no .tir files to start from")
@_settings(200)
@given(mutated())
def test_mutated_files_load_finite_or_raise_typed_errors(case):
    _check(case.data, case)


@pytest.mark.skipif(not SOURCES, reason="no .tir files to start from")
@_settings(60)
@given(st.data())
def test_numbers_scaled_far_out_load_finite_or_raise_typed_errors(data):
    """Every number of a file scaled by one random factor (a wrong unit, a lost exponent)."""
    k = data.draw(st.integers(0, len(TEXTS) - 1))
    factor = data.draw(st.sampled_from([1e-300, 1e-30, 1e-6, 1e-3, -1.0, 0.0, 1e3, 1e6, 1e30, 1e300]))
    share = data.draw(st.integers(1, 8))  # every share-th number only

    counter = iter(range(10**9))

    def scale(m):
        v = float(m.group(2).replace(b"D", b"e").replace(b"d", b"e"))
        return m.group(1) + (repr(v * factor).encode() if next(counter) % share == 0 else m.group(2))

    text = re.sub(rb"(?m)^(\s*[A-Za-z_][A-Za-z0-9_]*\s*=\s*)([+-]?\d+\.?\d*(?:[eEdD][+-]?\d+)?)", scale, TEXTS[k])
    _check(text, (SOURCES[k].name, factor, share))

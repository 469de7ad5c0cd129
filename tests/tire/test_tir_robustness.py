"""The .tir reader and Tire construction on broken input: typed errors naming file, field and value.

Each test pins one kind of bad input (one that would end in a raw Python exception, an inf/NaN
accepted, a hang) or one plausibility limit of ``coefficients.VALIDITY`` to its typed error; the property-based fuzzing itself is in
``test_tir_fuzz.py``.
"""

from __future__ import annotations

import math
import os
import re
import threading

import numpy as np
import pytest

from offhighway.errors import FileFormatError, InvalidValueError, OffhighwayError
from offhighway.tire import Tire, load_tire, read_tir
from offhighway.tire.coefficients import VALIDITY, validity_table_markdown
from offhighway.tire.contact import enveloped_profile, enveloping_contact
from offhighway.tire.tir import MAX_FILE_BYTES, read_tir_cached

from .helpers import FRONT, ROOT, PlaneRoad
from ..helpers.scratch import write_input

#: a small complete PAC2002 file (SI); {extra} lands at the end, in [LATERAL_COEFFICIENTS] unless
#: it opens its own section
BASE = """[MDI_HEADER]
FILE_TYPE = 'tir'
[UNITS]
LENGTH = '{length}'
FORCE = '{force}'
ANGLE = 'radians'
MASS = 'kg'
TIME = 'second'
[MODEL]
PROPERTY_FILE_FORMAT = 'PAC2002'
USE_MODE = 4
[DIMENSION]
UNLOADED_RADIUS = {r0}
RIM_RADIUS = 0.3
[VERTICAL]
VERTICAL_STIFFNESS = {cz}
FNOMIN = {fz0}
[VERTICAL_FORCE_RANGE]
FZMIN = 100
FZMAX = {fzmax}
[LONGITUDINAL_COEFFICIENTS]
PCX1 = 1.5
PDX1 = 1.0
PKX1 = 20
PKX3 = {pkx3}
[LATERAL_COEFFICIENTS]
PCY1 = 1.3
PDY1 = 1.0
PKY1 = -15
PKY2 = 2
{extra}
"""

DEFAULTS = dict(length="meter", force="newton", r0=0.5, cz=2.0e5, fz0=4000, fzmax=8000, pkx3=0.0, extra="")


def _text(**kw):
    return BASE.format(**{**DEFAULTS, **kw})


def _write(tmp_path, text, name="t.tir"):
    return write_input(tmp_path, text, name)


def _set(text, name, value):
    """``text`` with the first ``NAME = ...`` line's value replaced by ``value``."""
    new, n = re.subn(rf"(?m)^({name}\s*=\s*)[^$\n]*", lambda m: m.group(1) + value + " ", text, count=1)
    assert n == 1, name
    return new


def _line_of(text, name):
    return next(i for i, line in enumerate(text.splitlines(), 1) if re.match(rf"\s*{name}\s*=", line))


def _one_line(exc):
    msg = str(exc.value)
    assert "\n" not in msg
    return msg


def test_base_file_is_valid(tmp_path):
    tire = Tire.from_tir(_write(tmp_path, _text()))
    assert all(np.isfinite(o) for o in tire.steady_state(4000, 0.1, 0.1))


# ---------------------------------------------------------------- numbers that overflow a double
@pytest.mark.parametrize("name", ["USE_MODE", "PKY1", "FNOMIN", "FZMAX", "PDX1"])
def test_number_overflowing_to_inf_is_rejected(tmp_path, name):
    text = _set(_text(), name, "1e400")
    with pytest.raises(InvalidValueError) as exc:
        Tire.from_tir(_write(tmp_path, text))
    msg = _one_line(exc)
    assert f"line {_line_of(text, name)}: {name}" in msg and "1e400" in msg and "t.tir" in msg


def test_fittyp_overflow_is_a_typed_error(tmp_path):
    text = _text().replace("USE_MODE = 4", "USE_MODE = 4\nFITTYP = 1e400")
    with pytest.raises(InvalidValueError, match=r"line \d+: FITTYP"):
        Tire.from_tir(_write(tmp_path, text))


def test_inf_use_mode_and_fittyp_in_a_tirfile_built_in_memory(tmp_path):
    for name in ("USE_MODE", "FITTYP"):
        tir = read_tir(_write(tmp_path, _text()))
        tir.sections["MODEL"][name] = math.inf  # not from the reader: still no OverflowError
        with pytest.raises(OffhighwayError, match=name):
            Tire(tir)
    tir = read_tir(_write(tmp_path, _text()))
    tir.sections["LATERAL_COEFFICIENTS"]["PKY1"] = math.nan
    with pytest.raises(InvalidValueError, match="PKY1"):
        Tire(tir)


def test_unit_conversion_overflow_is_rejected(tmp_path):
    text = _text(force="kN", cz=200, fz0=4.0, fzmax="1e306").replace("FZMIN = 100", "FZMIN = 0.1")
    with pytest.raises(InvalidValueError) as exc:
        Tire.from_tir(_write(tmp_path, text))
    msg = _one_line(exc)
    assert "FZMAX" in msg and "[UNITS]" in msg
    with pytest.raises(InvalidValueError, match="UNITS"):
        read_tir(_write(tmp_path, text)).get_si("FZMAX")


# ---------------------------------------------------------------- enveloping contact values
@pytest.mark.parametrize(
    "name, value",
    [
        ("ELLIPS_ORDER", "0"),
        ("ELLIPS_ORDER", "-2"),
        ("ELLIPS_LENGTH", "-0.5"),
        ("ELLIPS_LENGTH", "0"),
        ("ELLIPS_HEIGHT", "0"),
        ("ELLIPS_SHIFT", "-1"),
        ("Q_A1", "-1"),
        ("Q_A2", "1e5"),
    ],
)
def test_contact_values_are_checked_at_construction(tmp_path, name, value):
    extra = f"[CONTACT_COEFFICIENTS]\nCONTACT_MODEL = 'ENVELOPING'\n{name} = {value}"
    text = _text(extra=extra)
    with pytest.raises(InvalidValueError) as exc:
        Tire.from_tir(_write(tmp_path, text))
    assert f"line {_line_of(text, name)}: {name}" in _one_line(exc)


def test_contact_functions_reject_broken_cams():
    road = PlaneRoad()
    for kw in (dict(order=0.0), dict(length=-1.0), dict(height=0.0), dict(shift=math.nan)):
        with pytest.raises(InvalidValueError):
            enveloping_contact(road, [0.0, 0.0, 0.45], [0.0, 1.0, 0.0], 0.5, **kw)
        with pytest.raises(InvalidValueError):
            enveloped_profile(np.zeros((50, 2)), 0.01, 0.5, 0.1, **kw)


# ---------------------------------------------------------------- plausibility limits
@pytest.mark.parametrize(
    "name, value",
    [
        ("FNOMIN", "1e-300"),
        ("FNOMIN", "1e300"),
        ("FNOMIN", "5"),
        ("FNOMIN", "3e6"),
        ("PKY1", "1e300"),
        ("PKY1", "-2e4"),
        ("UNLOADED_RADIUS", "0.01"),
        ("UNLOADED_RADIUS", "5"),
        ("VERTICAL_STIFFNESS", "1e12"),
        ("PKX3", "50"),
        ("LONGVL", "0"),
        ("LFZO", "1e-6"),
        ("LMUY", "-1"),
        ("CAMMAX", "3"),
    ],
)
def test_values_outside_their_plausible_range_are_rejected(tmp_path, name, value):
    text = _text()
    if name not in ("FNOMIN", "PKY1", "UNLOADED_RADIUS", "VERTICAL_STIFFNESS", "PKX3"):
        section = {
            "LONGVL": "MODEL",
            "LFZO": "SCALING_COEFFICIENTS",
            "LMUY": "SCALING_COEFFICIENTS",
            "CAMMAX": "INCLINATION_ANGLE_RANGE",
        }[name]
        text = text + f"[{section}]\n{name} = {value}\n"
    else:
        text = _set(text, name, value)
    with pytest.raises(InvalidValueError) as exc:
        Tire.from_tir(_write(tmp_path, text))
    msg = _one_line(exc)
    assert f"line {_line_of(text, name)}: {name}" in msg and "plausible range" in msg


def test_limits_are_checked_in_si_after_units(tmp_path):
    # 500 mm is fine, 500 m is not
    ok = _text(length="mm", r0=500, cz=200.0).replace("RIM_RADIUS = 0.3", "RIM_RADIUS = 300")
    assert Tire.from_tir(_write(tmp_path, ok, "ok.tir")).unloaded_radius == pytest.approx(0.5)
    bad = _text(r0=500)
    with pytest.raises(InvalidValueError, match="UNLOADED_RADIUS"):
        Tire.from_tir(_write(tmp_path, bad, "bad.tir"))


def test_rules_between_values(tmp_path):
    cases = [
        (_set(_text(), "PKY2", "0"), "PKY2"),
        (_set(_text(), "FZMAX", "50"), "FZMIN"),
        (_set(_text(), "RIM_RADIUS", "0.6"), "RIM_RADIUS"),
    ]
    for text, name in cases:
        with pytest.raises(InvalidValueError) as exc:
            Tire.from_tir(_write(tmp_path, text))
        assert f"line {_line_of(text, name)}: {name}" in _one_line(exc)
    # a lateral group that is all zeros (not fitted) keeps PKY2 = 0 legal
    Tire.from_tir(_write(tmp_path, _set(_set(_text(), "PKY1", "0"), "PKY2", "0")))


def test_absurd_static_deflection_is_rejected(tmp_path):
    # both values within their own limits, the deflection at FNOMIN would be 2000 m
    text = _text(cz=1e3, fz0=2e6, fzmax=4e6)
    with pytest.raises(InvalidValueError, match="static deflection"):
        Tire.from_tir(_write(tmp_path, text))


def test_nan_forces_are_caught_at_construction(tmp_path):
    # each value within its limits, but exp(PKX3 dfz) overflows at FZMAX = 1e6 FNOMIN
    text = _text(fz0=10, cz=1e4, fzmax=1e7, pkx3=10).replace("FZMIN = 100", "FZMIN = 1")
    with pytest.raises(InvalidValueError) as exc:
        Tire.from_tir(_write(tmp_path, text))
    msg = _one_line(exc)
    assert "[LONGITUDINAL_COEFFICIENTS]" in msg and "non-finite Fx" in msg and "t.tir" in msg


def test_inertia_mass_is_not_the_units_mass(tmp_path):
    tir = read_tir(_write(tmp_path, _text(extra="[INERTIA]\nMASS = 45")))
    assert tir.get_si("MASS") == 45.0 and tir.units["MASS"] == 1.0
    with pytest.raises(InvalidValueError, match="MASS"):
        Tire.from_tir(_write(tmp_path, _text(extra="[INERTIA]\nMASS = 1e9")))


def test_vendor_carcass_damping_must_be_a_number(tmp_path):
    with pytest.raises(FileFormatError, match="CARCASS_DAMPING_TX"):
        Tire.from_tir(_write(tmp_path, _text(extra="[OFFHIGHWAY]\nCARCASS_DAMPING_TX = 'fast'")))


# ---------------------------------------------------------------- file level
def test_latin1_file_reads_as_latin1(tmp_path):
    text = _text(extra="[MYVENDOR]\nOWNER = 'M\u00fcller'\n$ temperature 20 \u00b0C")
    tire = Tire.from_tir(_write(tmp_path, text.encode("latin-1")))
    assert tire.tir.sections["MYVENDOR"]["OWNER"] == "M\u00fcller"
    utf8 = Tire.from_tir(_write(tmp_path, text, "u.tir"))
    assert utf8.tir.sections["MYVENDOR"]["OWNER"] == "M\u00fcller" and utf8.params == tire.params


def test_utf8_byte_order_mark_is_skipped(tmp_path):
    tire = Tire.from_tir(_write(tmp_path, b"\xef\xbb\xbf" + _text().encode()))
    assert tire.fnomin == 4000


def test_utf16_and_binary_files(tmp_path):
    with pytest.raises(FileFormatError, match="UTF-16"):
        read_tir(_write(tmp_path, _text().encode("utf-16")))
    with pytest.raises(FileFormatError, match="binary"):
        read_tir(_write(tmp_path, bytes(range(256)) * 40))
    garbage = os.urandom(4000).replace(b"\x00", b"")
    with pytest.raises(FileFormatError):
        read_tir(_write(tmp_path, garbage))


def test_paths_that_are_not_tyre_files(tmp_path):
    (tmp_path / "dir.tir").mkdir()
    for path in (
        tmp_path / "dir.tir",
        tmp_path / ("x" * 300 + ".tir"),
        tmp_path / "missing.tir",
        str(tmp_path / "a\0b.tir"),
    ):
        for reader in (read_tir, read_tir_cached, Tire.from_tir, load_tire):
            with pytest.raises(FileFormatError) as exc:
                reader(path)
            assert "cannot read tyre property file" in _one_line(exc)


def test_huge_file_is_rejected_unread(tmp_path):
    p = tmp_path / "huge.tir"
    with open(p, "wb") as fh:
        fh.truncate(MAX_FILE_BYTES + 1)  # sparse: no disk used
    for reader in (read_tir, read_tir_cached):
        with pytest.raises(FileFormatError, match="too large"):
            reader(p)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_fifo_is_not_opened(tmp_path):
    p = tmp_path / "pipe.tir"
    os.mkfifo(p)
    result = []

    def read():
        try:
            read_tir(p)
        except FileFormatError as exc:
            result.append(exc)

    t = threading.Thread(target=read, daemon=True)
    t.start()
    t.join(10.0)
    assert result and "not a regular file" in str(result[0])  # (before: blocked for ever)


def test_long_garbage_line_is_quoted_short(tmp_path):
    text = _text().replace("PKY2 = 2", "PKY2 = 2 x" + "#" * 100_000)
    with pytest.raises(FileFormatError) as exc:
        read_tir(_write(tmp_path, text))
    assert len(_one_line(exc)) < 400


def test_long_digit_run_is_rejected_in_linear_time(tmp_path):
    # a number pattern that backtracks quadratically took minutes on one such line
    text = _set(_text(), "PKY2", "1" * 200_000 + "x")
    result = []
    t = threading.Thread(
        target=lambda: result.append(pytest.raises(FileFormatError, read_tir, _write(tmp_path, text))), daemon=True
    )
    t.start()
    t.join(20.0)
    assert result and "PKY2" in str(result[0].value)


def test_only_ascii_numbers(tmp_path):
    with pytest.raises(FileFormatError, match="FNOMIN"):
        read_tir(_write(tmp_path, _set(_text(), "FNOMIN", "\u0664\u0660\u0660\u0660")))  # Arabic-Indic 4000
    curve = "[DEFLECTION_LOAD_CURVE]\n{pen fz}\n0 0\n0.02 1_000\n"
    with pytest.raises(FileFormatError, match="line"):
        read_tir(_write(tmp_path, _text(extra=curve)))
    for word in ("nan", "inf", "Infinity"):
        with pytest.raises(FileFormatError, match="line"):
            read_tir(_write(tmp_path, _text(extra=f"[DEFLECTION_LOAD_CURVE]\n0 0\n0.02 {word}\n")))
        with pytest.raises(FileFormatError, match="expected a number"):
            Tire.from_tir(_write(tmp_path, _set(_text(), "PKY1", word)))


def test_parameter_given_twice_with_different_values(tmp_path):
    text = _text().replace("PKY2 = 2", "PKY2 = 2\nPKY2 = 3")
    with pytest.raises(FileFormatError) as exc:
        read_tir(_write(tmp_path, text))
    line = _line_of(text, "PKY2")
    assert f"line {line + 1}: PKY2" in _one_line(exc) and f"line {line}" in str(exc.value)
    same = _text().replace("PKY2 = 2", "PKY2 = 2\nPKY2 = 2.0")  # the same value again is harmless
    assert Tire.from_tir(_write(tmp_path, same)).params["PKY2"] == 2.0


# ---------------------------------------------------------------- load-deflection tables
CURVE = "[DEFLECTION_LOAD_CURVE]\n{{pen fz}}\n{rows}"


@pytest.mark.parametrize(
    "rows, cls, what",
    [
        ("", FileFormatError, "without rows"),
        ("0.0 0.0\n", FileFormatError, "at least two rows"),
        ("0.0 0.0\n0.02 4000\n0.01 6000\n", FileFormatError, "increase strictly"),
        ("0.0 0.0\n0.02 4000\n0.02 6000\n", FileFormatError, "increase strictly"),
        ("0.0 0.0\n0.02 4000\n0.03 3000\n", FileFormatError, "must not decrease"),
        ("0.0 0.0\n0.02 nan\n", FileFormatError, "row of numbers"),
        ("-0.01 0.0\n0.02 4000\n", InvalidValueError, "deflection"),
        ("0.0 -5\n0.02 4000\n", InvalidValueError, "must be >= 0"),
        ("0.0 0.0\n0.02 4000\n0.7 9000\n", InvalidValueError, "UNLOADED_RADIUS"),
        ("0.0 0.0\n1e-320 4000\n", InvalidValueError, "slope"),
        ("0.0 0.0 1\n0.02 4000 1\n", FileFormatError, "columns"),
    ],
)
def test_broken_load_deflection_tables(tmp_path, rows, cls, what):
    text = _text(extra=CURVE.format(rows=rows))
    with pytest.raises(cls, match=what) as exc:
        Tire.from_tir(_write(tmp_path, text))
    assert "line" in _one_line(exc) and "t.tir" in str(exc.value)


def test_broken_tables_without_header_and_bottoming(tmp_path):
    for extra, what in (
        ("[BOTTOMING_CURVE]\n0.0 0.0\n0.1 5e5\n0.2 1e5\n", "must not decrease"),
        ("[BOTTOMING_CURVE]\n", "no table rows"),
        ("[DEFLECTION_LOAD_CURVE]\n0.0 0.0 0.0\n0.1 5e5 0.0\n", "two columns"),
        ("[DEFLECTION_LOAD_CURVE]\n0 0\n0.01 1e306\n", "overflow"),
    ):
        text = _text(
            extra=extra,
            force="kN" if "1e306" in extra else "newton",
            cz=200 if "1e306" in extra else 2e5,
            fz0=4.0 if "1e306" in extra else 4000,
            fzmax=8.0 if "1e306" in extra else 8000,
        ).replace("FZMIN = 100", "FZMIN = 0.1" if "1e306" in extra else "FZMIN = 100")
        with pytest.raises(OffhighwayError, match=what):
            Tire.from_tir(_write(tmp_path, text))


def test_valid_tables_still_read(tmp_path):
    rows = "0.0 0.0\n0.01 2000\n0.02 4200\n0.05 11000\n"
    t = Tire.from_tir(_write(tmp_path, _text(extra=CURVE.format(rows=rows))))
    assert t.vertical_force(0.01) == pytest.approx(2000.0)


# ---------------------------------------------------------------- the documented table
def test_docs_list_the_validity_table():
    doc = (ROOT / "docs" / "tire.md").read_text(encoding="utf-8")
    m = re.search(r"<!-- validity-table:start -->\n(.*?)<!-- validity-table:end -->", doc, re.S)
    assert m, "docs/tire.md lacks the validity table markers"
    assert m.group(1) == validity_table_markdown(), (
        "docs/tire.md's validity table differs from coefficients.VALIDITY_ROWS: paste validity_table_markdown()"
    )


def test_bundled_files_are_inside_every_limit():
    t = Tire.from_tir(FRONT)
    for name in t.given:
        if name in VALIDITY:
            lo, hi, _unit = VALIDITY[name]
            assert lo <= t.params[name] <= hi, name

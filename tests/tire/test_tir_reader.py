"""The .tir reader on real third-party files, units, and malformed input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from offhighway.errors import FileFormatError, MissingFieldError, UnitError
from offhighway.tire import Tire, read_tir

from .helpers import FEDA, FRONT, MAN, REAR, ref_tir


@pytest.mark.parametrize("name", [MAN, FEDA])
def test_reference_files_parse_and_evaluate(name):
    tire = Tire.from_tir(ref_tir(name))
    fz = np.array([0.5, 1.0, 1.5])[:, None] * tire.fnomin
    kappa = np.linspace(-0.5, 0.5, 11)
    for mode in ("pure", "combined"):
        out = tire.steady_state(fz, kappa, 0.08, 0.02, vx=15.0, mode=mode)
        assert all(o.shape == (3, 11) and np.all(np.isfinite(o)) for o in out)
    assert tire.format == "PAC2002"


def test_feda_file_fittyp5_missing_groups_vendor_section_tables():
    path = ref_tir(FEDA)
    tire = Tire.from_tir(path)
    tir = tire.tir
    assert tir.get("FITTYP") == 5.0
    # vendor section kept as written
    assert tir.sections["GOODYEAR"]["CONSTRUCTION"] == "0L5001"
    assert tir.sections["GOODYEAR"]["TEST_NUMBER"] == ""
    # coefficients the file lacks default per MF-Tyre: 0, scalings 1
    for name in ("QSY3", "QSY4", "REX1", "REX2", "REY1", "RHY2", "PDX3", "QBZ10"):
        assert name not in tire.given and tire.params[name] == 0.0
    for name in ("LGAX", "LVMX"):
        assert name not in tire.given and tire.params[name] == 1.0
    # tables: {pen fz} header; [SHAPE] rows without header
    curve = tir.tables["DEFLECTION_LOAD_CURVE"]
    assert curve.columns == ["pen", "fz"] and len(curve.rows) == 21
    assert curve.rows[8] == [0.040, 21124.160]
    assert tir.tables["SHAPE"].columns is None and len(tir.tables["SHAPE"].rows) == 10
    assert tir.tables["BOTTOMING_CURVE"].rows[-1] == [0.30546, 563080.0]
    assert tire.tyreside == "UNKNOWN" and not tire.mirrored("right")


def test_man_file_comments_shape_header_and_commented_contact_section():
    tire = Tire.from_tir(ref_tir(MAN))
    tir = tire.tir
    assert tir.get("USE_MODE") == 14.0 and tire.relaxation and tire.combined
    assert tir.tables["SHAPE"].columns == ["radial", "width"]
    assert tir.get("TYRESIDE") == "LEFT"
    # '![CONTACT_COEFFICIENTS]' is commented out: CONTACT_MODEL belongs to the section before it
    assert "CONTACT_COEFFICIENTS" not in tir.sections
    assert tire.contact_model == "point"
    assert tire.params["PKY1"] == -21.92 and tire.params["QTZ1"] == 0.2


def test_bundled_files_keep_vertical_and_dimension_values():
    front, rear = Tire.from_tir(FRONT), Tire.from_tir(REAR)
    for t, vals in (
        (
            front,
            dict(
                UNLOADED_RADIUS=0.685,
                WIDTH=0.540,
                ASPECT_RATIO=0.65,
                RIM_RADIUS=0.356,
                RIM_WIDTH=0.406,
                VERTICAL_STIFFNESS=380000,
                VERTICAL_DAMPING=2500,
                FNOMIN=13500,
            ),
        ),
        (
            rear,
            dict(
                UNLOADED_RADIUS=0.925,
                WIDTH=0.650,
                ASPECT_RATIO=0.65,
                RIM_RADIUS=0.483,
                RIM_WIDTH=0.508,
                VERTICAL_STIFFNESS=480000,
                VERTICAL_DAMPING=3000,
                FNOMIN=20500,
            ),
        ),
    ):
        for k, v in vals.items():
            assert t.tir.get(k) == v, k
        assert t.format == "PAC2002" and t.use_mode == 14
        # every MF coefficient is written in the file (no silent defaults in our own data)
        assert t.summary()["defaulted"] == []


def _write(tmp_path, text, name="t.tir"):
    p = tmp_path / name
    p.write_text(text)
    return p


MINIMAL = """[MDI_HEADER]
FILE_TYPE = 'tir'
[UNITS]
LENGTH = '{length}'
FORCE = '{force}'
ANGLE = '{angle}'
MASS = 'kg'
TIME = 'second'
[MODEL]
PROPERTY_FILE_FORMAT = 'PAC2002'
USE_MODE = 4
TYRESIDE = LEFT            $ unquoted word accepted
[DIMENSION]
UNLOADED_RADIUS = {r0}
[VERTICAL]
VERTICAL_STIFFNESS = {cz}
FNOMIN = {fz0}
[SLIP_ANGLE_RANGE]
ALPMAX = {alp}
[LATERAL_COEFFICIENTS]
PCY1 = 1.3
PDY1 = 1.0
PKY1 = -15
PKY2 = 2
[MYVENDOR]
NOTE = 'a $ inside quotes is text'
"""


def test_units_are_converted(tmp_path):
    si = Tire.from_tir(
        _write(
            tmp_path,
            MINIMAL.format(length="meter", force="newton", angle="radians", r0=0.5, cz=2.0e5, fz0=4000, alp=0.2),
            "si.tir",
        )
    )
    other = Tire.from_tir(
        _write(
            tmp_path,
            MINIMAL.format(length="mm", force="kN", angle="degrees", r0=500, cz=0.2, fz0=4.0, alp=math.degrees(0.2)),
            "mm.tir",
        )
    )
    assert other.unloaded_radius == pytest.approx(0.5)
    assert other.fnomin == pytest.approx(4000)
    assert other.vertical_stiffness == pytest.approx(2.0e5)  # kN/mm -> N/m
    assert other.params["ALPMAX"] == pytest.approx(0.2)
    a = np.linspace(-0.3, 0.3, 7)
    np.testing.assert_allclose(other.steady_state(4000, 0, a)[1], si.steady_state(4000, 0, a)[1], rtol=1e-12)
    assert si.tyreside == "LEFT"
    assert si.tir.sections["MYVENDOR"]["NOTE"] == "a $ inside quotes is text"


def _man_text():
    return ref_tir(MAN).read_text()


def test_bad_number_names_line(tmp_path):
    lines = _man_text().splitlines()
    i = next(k for k, l in enumerate(lines) if l.startswith("PDX1"))
    lines[i] = "PDX1                     = 1.17x39   $broken"
    with pytest.raises(FileFormatError) as exc:
        read_tir(_write(tmp_path, "\n".join(lines)))
    assert f"line {i + 1}" in str(exc.value) and "PDX1" in str(exc.value) and "t.tir" in str(exc.value)


def test_missing_fnomin_is_rejected(tmp_path):
    text = "\n".join(l for l in _man_text().splitlines() if not l.startswith("FNOMIN"))
    with pytest.raises(MissingFieldError) as exc:
        Tire.from_tir(_write(tmp_path, text))
    assert "FNOMIN" in str(exc.value) and "[VERTICAL]" in str(exc.value)


def test_unknown_unit_names_line(tmp_path):
    lines = _man_text().splitlines()
    i = next(k for k, l in enumerate(lines) if l.startswith("FORCE"))
    lines[i] = "FORCE                    ='furlong'"
    with pytest.raises(UnitError) as exc:
        read_tir(_write(tmp_path, "\n".join(lines)))
    assert f"line {i + 1}" in str(exc.value) and "furlong" in str(exc.value)


def test_mf6_labels_on_an_mf52_file(tmp_path):
    """MF 6.x files are read (tests/tire/test_mf6.py): an MF 5.2 file relabelled 'MF_62' loads as
    MF 6.2; a FITTYP of 61 contradicting its 'PAC2002' label is refused, naming the line."""
    text = _man_text()
    relabelled = text.replace("PROPERTY_FILE_FORMAT     ='PAC2002'", "PROPERTY_FILE_FORMAT ='MF_62'")
    assert Tire.from_tir(_write(tmp_path, relabelled)).mf_version == 62
    with pytest.raises(FileFormatError) as exc:
        Tire.from_tir(_write(tmp_path, text.replace("[MODEL]", "[MODEL]\nFITTYP = 61", 1)))
    assert "FITTYP" in str(exc.value) and "line" in str(exc.value) and "PAC2002" in str(exc.value)


def test_value_outside_section_and_bad_table_row(tmp_path):
    with pytest.raises(FileFormatError, match="line 1"):
        read_tir(_write(tmp_path, "FNOMIN = 3\n[VERTICAL]\n", "a.tir"))
    with pytest.raises(FileFormatError, match="line 3"):
        read_tir(_write(tmp_path, "[DEFLECTION_LOAD_CURVE]\n0.0 0.0\n0.01 abc\n", "b.tir"))

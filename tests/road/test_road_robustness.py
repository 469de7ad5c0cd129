"""Bad road files, road specs and road arguments end in a typed OffhighwayError naming the file
path, the line and the value -- never a raw exception, never a NaN height.

Each test pins one kind of bad input (a value that would reach numpy or scipy unchecked, or make
NaN heights) to its typed error; ``test_road_fuzz.py`` looks for more.
"""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from offhighway.errors import FileFormatError, InvalidValueError, MissingFieldError, OffhighwayError, UnitError
from offhighway.road import (
    FlatRoad,
    RoadExtentError,
    TrackRoad,
    bump,
    from_spec,
    iso8608,
    load,
    load_crg,
    load_rdf,
    parse_spec,
)
from offhighway.road.crg import MIN_INCREMENT
from offhighway.road.grid import MAX_GRID_CELLS, sample_road
from offhighway.road.iso8608 import MAX_PROFILE_POINTS

REF = Path(__file__).resolve().parents[2] / ".." / "shared" / "reference" / "roads"
CRG = REF / "handmade_straight_NaN.crg"
RDF = REF / "Plateau_Road.rdf"


def _text(p: Path) -> str:
    if not p.exists():
        pytest.skip(f"reference file {p} absent (the shared reference folder is not checked out)")
    return p.read_text()


def _write(tmp_path, name, text):
    f = tmp_path / name
    if isinstance(text, bytes):
        f.write_bytes(text)
    else:
        f.write_text(text)
    return f


def _line_of(text: str, fragment: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if fragment in line)


def _raises_at(exc, f, line, fragment, call):
    """``call()`` raises ``exc`` whose one-line message names the full path, the line and ``fragment``."""
    with pytest.raises(exc) as ei:
        call()
    msg = str(ei.value)
    assert "\n" not in msg
    assert str(f) in msg, msg
    if line is not None:
        assert f"line {line}" in msg, msg
    assert fragment in msg, msg
    return ei.value


# ----------------------------------------------------------------------------- OpenCRG header values
@pytest.mark.parametrize("value", ["nan", "0", "inf", "-1", "1e308", "0.0001"])
def test_crg_reference_line_increment_bad(tmp_path, value):
    # nan/inf/1e308 and 0 are not increments: a typed error, not scipy's or numpy's
    text = _text(CRG).replace("REFERENCE_LINE_INCREMENT = 1.0", f"REFERENCE_LINE_INCREMENT = {value}")
    f = _write(tmp_path, "uinc.crg", text)
    _raises_at(
        InvalidValueError,
        f,
        _line_of(text, "REFERENCE_LINE_INCREMENT"),
        "REFERENCE_LINE_INCREMENT",
        lambda: load_crg(f),
    )


@pytest.mark.parametrize("value", ["0", "nan", "-0.5", "1e308"])
def test_crg_long_section_v_increment_bad(tmp_path, value):
    # 0 would make a zero-width grid (NaN heights on its centre line)
    text = _text(CRG).replace("LONG_SECTION_V_INCREMENT = 0.50", f"LONG_SECTION_V_INCREMENT = {value}")
    f = _write(tmp_path, "vinc.crg", text)
    _raises_at(
        InvalidValueError,
        f,
        _line_of(text, "LONG_SECTION_V_INCREMENT"),
        "LONG_SECTION_V_INCREMENT",
        lambda: load_crg(f),
    )


@pytest.mark.parametrize(
    "key,value", [("GRID_NAN_MODE", "nan"), ("GRID_NAN_MODE", "inf"), ("GRID_NAN_MODE", "1.5"), ("GRID_NAN_MODE", "3")]
)
def test_crg_grid_nan_mode_bad(tmp_path, key, value):
    # nan: "cannot convert float NaN to integer" (ValueError), inf: OverflowError
    text = _text(CRG).replace("$KD_Definition", f"$ROAD_CRG_MODS\n{key} = {value}\n$\n$KD_Definition")
    f = _write(tmp_path, "gnan.crg", text)
    _raises_at(InvalidValueError, f, _line_of(text, key), key, lambda: load_crg(f))


@pytest.mark.parametrize("value", ["nan", "inf", "5", "-1"])
def test_crg_border_mode_bad(tmp_path, value):
    text = _text(CRG).replace("$KD_Definition", f"$ROAD_CRG_OPTS\nBORDER_MODE_U = {value}\n$\n$KD_Definition")
    f = _write(tmp_path, "bdm.crg", text)
    _raises_at(
        InvalidValueError, f, _line_of(text, "BORDER_MODE_U"), "BORDER_MODE_U", lambda: load_crg(f, extension="file")
    )


def _mode0(tmp_path, extra=""):
    text = _text(CRG).replace("$KD_Definition", f"$ROAD_CRG_MODS\nGRID_NAN_MODE = 0\n{extra}$\n$KD_Definition")
    return _write(tmp_path, "mode0.crg", text)


def test_crg_grid_nan_mode_0_keeps_cells_off_the_road(tmp_path):
    # OpenCRG mode 0 keeps *missing* cells undefined: a query there follows the off-extent policy
    f = _mode0(tmp_path)
    ref = load_crg(CRG)  # mode 2 (default): last valid value of the cross section
    road = load_crg(f)
    assert road.height(1.0, 0.0) == pytest.approx(ref.height(1.0, 0.0), abs=1e-12)  # a defined cell
    # cross section 3 (u = 2 m, line 37) is missing at v = 1.0 and 1.5 m
    with pytest.raises(RoadExtentError, match="GRID_NAN_MODE = 0"):
        road.height(2.0, 1.5)
    with pytest.raises(RoadExtentError):  # between a defined and an undefined node
        road.height(2.0, 0.75)
    assert road.height(2.0, 0.5) == pytest.approx(ref.height(2.0, 0.5), abs=1e-12)  # on the last defined node
    held = load_crg(f, extension="hold")  # continues the last valid value, like mode 2
    assert held.height(2.0, 1.5) == pytest.approx(ref.height(2.0, 1.5), abs=1e-12)
    flat = load_crg(f, extension="flat")
    assert flat.height(2.0, 1.5) == pytest.approx(flat.flat_level())
    for r in (held, flat):
        U, V = np.meshgrid(np.linspace(0, 22, 45), np.linspace(-1.5, 1.5, 13), indexing="ij")
        assert np.all(np.isfinite(r.height(U, V)))
    assert road.metadata["undefined_cells"] == road.metadata["missing_cells"] > 0
    stats = road.statistics()
    assert all(math.isfinite(v) for v in stats.values())
    x, y, z = road.grid_points()
    assert np.isnan(z).sum() == road.metadata["undefined_cells"]


def test_crg_grid_nan_mode_0_with_offset_is_refused(tmp_path):
    f = _mode0(tmp_path, "GRID_NAN_OFFSET = 0.1\n")
    _raises_at(InvalidValueError, f, _line_of(f.read_text(), "GRID_NAN_OFFSET"), "GRID_NAN_OFFSET", lambda: load_crg(f))


# ----------------------------------------------------------------------------- OpenCRG grid and channels
HEAD = """$ROAD_CRG
REFERENCE_LINE_INCREMENT = 1.0
{extra}$
$KD_Definition
#:LRFI
{chans}
$
$$$$
"""
TWO = "D:long section 1,m\nD:long section 2,m"
ROWS2 = " 0.0000000 0.1000000\n 0.0000000 0.1000000\n"


def test_crg_many_cross_sections_query_at_the_end(tmp_path):
    # at 16384 cross sections and more, nu - 1 - 1e-12 rounds to nu - 1: IndexError at u_end
    n = 20000
    rows = "\n".join(f"{0.001 * i:10.7f}{0.0:10.7f}" for i in range(n))
    f = _write(tmp_path, "long.crg", HEAD.format(extra="", chans=TWO) + rows + "\n")
    road = load_crg(f)
    assert road.height(n - 1.0, 0.0) == pytest.approx(0.5 * 0.001 * (n - 1), rel=1e-9)
    assert road.height(n - 1.5, 0.0) == pytest.approx(0.5 * 0.001 * (n - 1.5), rel=1e-9)


@pytest.mark.parametrize(
    "chans,rows,exc,fragment,line",
    [
        # two long sections at the same v: 0/0 in the interpolation, NaN heights
        ("D:long section at v = 0.5,m\nD:long section at v = 0.5,m", ROWS2, InvalidValueError, "0.001 m apart", 7),
        # "at v = abc": a raw ValueError from float()
        ("D:long section at v = abc,m\nD:long section at v = 1,m", ROWS2, FileFormatError, "at v = abc", 6),
        # a NaN increment in the virtual u channel reached scipy
        ("U:reference line u,m,0,nan\n" + TWO, ROWS2, InvalidValueError, "U:reference line u", 6),
        # a *missing* heading reached scipy as NaN
        (
            "D:reference line phi,rad\n" + TWO,
            " 0.0 0.0 0.0\n *missing* 0.0 0.0\n 0.0 0.0 0.0\n",
            FileFormatError,
            "reference line phi",
            12,
        ),
        # a reference line that folds back (heading 0 then pi): the bisector normal is 0/0
        (
            "D:reference line phi,rad\n" + TWO,
            " 0.0 0.0 0.0\n 0.0 0.0 0.0\n 3.1415927 0.0 0.0\n",
            InvalidValueError,
            "folds back",
            13,
        ),
        # literal nan/inf cells (the text formats write *missing*)
        (TWO, " 0.0000000       nan\n 0.0000000 0.1000000\n", InvalidValueError, "*missing*", 10),
        (TWO, " 0.0000000       inf\n 0.0000000 0.1000000\n", InvalidValueError, "long section 2", 10),
        (TWO, " 0.0000000    1e+308\n 0.0000000 0.1000000\n", InvalidValueError, "long section 2", 10),
        # inconsistent column counts, an all-missing grid, a hole inside a cross section
        (TWO, " 0.0000000 0.1000000\n 0.0000000\n", FileFormatError, "expected 2 values", 11),
        (TWO, " *missing* *missing*\n *missing* *missing*\n", FileFormatError, "cross section 1", 10),
        (
            "D:long section 1,m\nD:long section 2,m\nD:long section 3,m",
            " 0.0000000 *missing* 0.0000000\n 0.0 0.0 0.0\n",
            FileFormatError,
            "*missing* inside",
            11,
        ),
    ],
)
def test_crg_bad_channels_and_cells(tmp_path, chans, rows, exc, fragment, line):
    f = _write(tmp_path, "bad.crg", HEAD.format(extra="", chans=chans) + rows)
    _raises_at(exc, f, line, fragment, lambda: load_crg(f))


@pytest.mark.parametrize(
    "extra,exc,fragment,line",
    [
        ("REFERENCE_LINE_START_U = 0\nREFERENCE_LINE_END_U = 7\n", InvalidValueError, "REFERENCE_LINE_END_U", 4),
        ("REFERENCE_LINE_END_U = 1\n", MissingFieldError, "REFERENCE_LINE_START_U", 3),
        ("LONG_SECTION_V_LEFT = 1\n", MissingFieldError, "LONG_SECTION_V_RIGHT", 3),
        ("LONG_SECTION_V_RIGHT = 1\nLONG_SECTION_V_LEFT = -1\n", InvalidValueError, "LONG_SECTION_V_LEFT", 4),
        ("$\n$ROAD_CRG_MODS\nSCALE_Z_GRID = 1e300\n", InvalidValueError, "SCALE_Z_GRID", 5),
        ("$\n$ROAD_CRG_MODS\nSCALE_LENGTH = 1e-6\n", InvalidValueError, "SCALE_LENGTH", 5),
        ("$\n$ROAD_CRG_MODS\nSCALE_WIDTH = 0\n", InvalidValueError, "SCALE_WIDTH", 5),
    ],
)
def test_crg_bad_header_combinations(tmp_path, extra, exc, fragment, line):
    f = _write(tmp_path, "bad.crg", HEAD.format(extra=extra, chans=TWO) + ROWS2)
    _raises_at(exc, f, line, fragment, lambda: load_crg(f))


def test_crg_end_u_gives_the_increment(tmp_path):
    f = _write(
        tmp_path,
        "end.crg",
        HEAD.format(extra="", chans=TWO).replace(
            "REFERENCE_LINE_INCREMENT = 1.0", "REFERENCE_LINE_START_U = 0\nREFERENCE_LINE_END_U = 4"
        )
        + ROWS2,
    )
    road = load_crg(f)
    assert road.u[-1] == pytest.approx(4.0) and MIN_INCREMENT <= road.uinc


# ----------------------------------------------------------------------------- files that are not road files
@pytest.mark.parametrize("loader,suffix", [(load_crg, ".crg"), (load_rdf, ".rdf")])
def test_unreadable_paths(tmp_path, loader, suffix):
    for path in (tmp_path, tmp_path / f"missing{suffix}", tmp_path / ("x" * 300 + suffix)):
        _raises_at(FileFormatError, path, None, "cannot read", lambda: loader(path))  # noqa: B023  (called here)
    nul = str(tmp_path / f"a\0b{suffix}")  # an embedded NUL: ValueError inside open()
    with pytest.raises(FileFormatError, match="cannot read"):
        loader(nul)


@pytest.mark.parametrize("loader,suffix", [(load_crg, ".crg"), (load_rdf, ".rdf")])
def test_empty_and_random_files(tmp_path, loader, suffix):
    for content in (b"", b"\x00" * 64, bytes(range(256)) * 8, b"\xff\xfe garbage \x80\x81\n" * 20):
        f = _write(tmp_path, f"junk{suffix}", content)
        _raises_at(FileFormatError, f, None, "", lambda: loader(f))  # noqa: B023  (called here)


def test_truncated_and_non_utf8_files(tmp_path):
    crg = _text(CRG).encode()
    f = _write(tmp_path, "cut.crg", crg[:1500])
    _raises_at(FileFormatError, f, 46, "expected 7 values", lambda: load_crg(f))
    rdf = _text(RDF)
    line = _line_of(rdf, "43.500 0.036 0.036")
    f = _write(tmp_path, "latin.rdf", rdf.encode().replace(b"43.500 0.036 0.036", b"43.500 0.0\xe96 0.036"))
    _raises_at(FileFormatError, f, line, "not a number", lambda: load_rdf(f))


# ----------------------------------------------------------------------------- Adams RDF
@pytest.mark.parametrize(
    "old,new,exc,fragment",
    [
        ("43.500 0.036 0.036", "nan 0.036 0.036", InvalidValueError, "X"),  # was an IndexError
        ("43.500 0.036 0.036", "43.500 nan 0.036", InvalidValueError, "Z_LEFT"),  # named the stem and z_left[3]
        ("43.500 0.036 0.036", "43.500 0.036 inf", InvalidValueError, "Z_RIGHT"),
        ("43.500 0.036 0.036", "43.500 1e308 -1e308", InvalidValueError, "Z_LEFT"),  # inf - inf between the tracks
        ("MU                      =  1.0", "MU = nan", InvalidValueError, "MU"),  # NaN friction
        ("MU                      =  1.0", "MU = -1", InvalidValueError, "MU"),
        (
            "ROTATION_ANGLE_XY_PLANE =    0",
            "ROTATION_ANGLE_XY_PLANE = inf",
            InvalidValueError,
            "ROTATION",
        ),  # math domain error
        ("OFFSET                  =    0", "OFFSET = 1e300", InvalidValueError, "OFFSET"),
        ("LENGTH             = 'meter'", "LENGTH = 'mm^-400'", UnitError, "LENGTH"),  # OverflowError in the unit
    ],
)
def test_rdf_bad_values(tmp_path, old, new, exc, fragment):
    text = _text(RDF)
    assert old in text
    line = _line_of(text, old)
    f = _write(tmp_path, "bad.rdf", text.replace(old, new))
    _raises_at(exc, f, line, fragment, lambda: load_rdf(f))


def test_rdf_single_row(tmp_path):
    text = _text(RDF)
    k = text.index("(XZ_DATA)")
    first = text[k:].splitlines()[1]
    f = _write(tmp_path, "one.rdf", text[:k] + "(XZ_DATA)\n" + first + "\n")
    _raises_at(FileFormatError, f, _line_of(text, "(XZ_DATA)") + 1, "at least 2 rows", lambda: load_rdf(f))


# ----------------------------------------------------------------------------- ISO 5008 ordinate tables
@pytest.mark.parametrize(
    "data,exc,line,fragment",
    [
        (
            b"x [m], z_left [mm], z_right [mm]\n0,0,0\n1,\xff\xfe,0\n",
            FileFormatError,
            3,
            "z_left",
        ),  # UnicodeDecodeError
        (b"x [mm^-400], z_left [mm], z_right [mm]\n0,0,0\n1,1,0\n", UnitError, 1, "mm^-400"),  # OverflowError
        (b"x [m], z_left [m], z_right [m]\n0,1e308,0\n1,-1e308,0\n", InvalidValueError, 2, "z_left"),  # inf heights
    ],
)
def test_ordinate_tables(tmp_path, data, exc, line, fragment):
    from offhighway.road.iso5008 import load_ordinates

    f = _write(tmp_path, "track.csv", data)
    _raises_at(exc, f, line, fragment, lambda: load_ordinates(f))


# ----------------------------------------------------------------------------- queries
def test_non_finite_query_points_raise():
    roads = [FlatRoad(), bump(), iso8608("C", length=20.0, seed=1), TrackRoad([0, 1, 2], [0, 0.1, 0])]
    if CRG.exists():
        roads += [load_crg(CRG), load_crg(CRG, extension="hold")]
    if RDF.exists():
        roads.append(load_rdf(RDF))
    for road in roads:
        for p in ((math.nan, 0.0), (1.0, math.nan), (math.inf, 0.0)):
            with pytest.raises(InvalidValueError, match="finite"):
                road.height(*p)


# ----------------------------------------------------------------------------- road specs
@pytest.mark.parametrize(
    "spec,part",
    [
        ("iso8608:C:abc", "SEED"),
        ("iso8608:C:-1", "SEED"),
        ("iso8608:C:1e3", "SEED"),
        ("iso8608:C:99999999999999999999", "SEED"),
        ("iso8608:Z", "CLASS"),
        ("iso8608:AB", "CLASS"),
        ("iso8608:", "CLASS"),
        ("iso8608:C:1:length=abc", "length"),
        ("iso8608:C:1:length=1e9", "length"),
        ("iso8608:C:1:length=nan", "length"),
        ("iso8608:C:1:dx=0", "dx"),
        ("iso8608:C:1:dx=inf", "dx"),
        ("iso8608:C:1:length=1:dx=0.1", "length/dx"),
        ("iso8608:C:1:speed=3", "option"),
        ("iso8608:length=10:C", "option"),
        ("iso8608:C:1:seed=2", "option"),
        ("iso5008:wet", "TRACK"),
        ("iso5008:smooth:x", "option"),
        ("bump:left", "option"),
        ("flat:1", "option"),
        ("", "spec"),
        ("   ", "spec"),
        ("road", "spec"),
        ("iso8608x:C", "spec"),
    ],
)
def test_malformed_specs(spec, part):
    # "iso8608:C:abc": a seed that is not an integer, named in a one-line error
    with pytest.raises(InvalidValueError) as ei:
        from_spec(spec)
    e = ei.value
    assert e.source == "<argument>" and part in e.field and repr(spec) in str(e)
    assert "valid:" in e.reason and "\n" not in str(e)


def test_good_specs():
    assert parse_spec("iso8608") == ("iso8608", {"road_class": "C", "seed": 0, "length": 200.0, "dx": 0.05})
    assert parse_spec("ISO8608:h:7:dx=0.1:length=50") == (
        "iso8608",
        {"road_class": "H", "seed": 7, "length": 50.0, "dx": 0.1},
    )
    assert parse_spec("iso5008:rough") == ("iso5008", {"track": "rough"})
    assert parse_spec("some/dir/road.CRG") == ("file", {"path": "some/dir/road.CRG"})
    r = from_spec("iso8608:D:3:length=40")
    assert r.name == "iso8608-D-seed3" and r.x[-1] == pytest.approx(40.0)
    assert from_spec("flat").height(3.0, 1.0) == 0.0


def test_spec_bound_on_profile_points():
    with pytest.raises(InvalidValueError, match=f"{MAX_PROFILE_POINTS:,}"):
        from_spec("iso8608:C:1:length=100000:dx=0.001")


def test_spec_file_errors_name_the_path(tmp_path):
    f = tmp_path / "none.rdf"
    _raises_at(FileFormatError, f, None, "cannot read", lambda: from_spec(str(f)))
    with pytest.raises(FileFormatError, match="suffix"):
        load(tmp_path / "road.txt")


# ----------------------------------------------------------------------------- grids and constructors
@pytest.mark.parametrize("box", [(-1e308, 1e308, -1.0, 1.0), (0.0, math.inf, -1.0, 1.0), (0.0, 1.0, math.nan, 1.0)])
def test_sample_road_non_finite_or_overflowing_box(box):
    # +-1e308 was accepted and overflowed in int(ceil(inf))
    with pytest.raises(InvalidValueError, match="<road grid>"):
        sample_road(FlatRoad(), *box, dx=1.0, dy=1.0)


def test_sample_road_cell_limit():
    with pytest.raises(InvalidValueError, match="MAX_GRID_CELLS") as ei:
        sample_road(FlatRoad(), 0.0, 1e5, -500.0, 500.0, dx=0.01, dy=0.05)
    assert "2e+11" in str(ei.value)  # names the size asked for
    nx = 1000
    ok = sample_road(FlatRoad(), 0.0, nx - 1.0, 0.0, 1.0, dx=1.0, dy=1.0, max_cells=2 * nx)
    assert ok.z.shape == (nx, 2) and 2 * nx <= MAX_GRID_CELLS
    with pytest.raises(InvalidValueError):
        sample_road(FlatRoad(), 0.0, nx - 1.0, 0.0, 1.0, dx=1.0, dy=1.0, max_cells=2 * nx - 1)


def test_vehicle_of_absurd_size_gives_a_typed_grid_error():
    # a wheelbase/width w = 1e308 made the corridor overflow while the grid was built
    from offhighway.maneuvers import standard
    from offhighway.maneuvers.corridor import road_grid
    from offhighway.vehicle import load_vehicle

    veh = load_vehicle(None)
    man = standard("bump", veh)
    huge = SimpleNamespace(geometry=dict(veh.geometry, w=1e308))
    with pytest.raises(InvalidValueError, match="<road grid>"):
        road_grid(huge, man)


@pytest.mark.parametrize(
    "make",
    [
        lambda: TrackRoad([0.0, math.nan, 2.0], [0, 0, 0]),  # was an IndexError
        lambda: TrackRoad([0.0, 1.0, 2.0], [0, 1e308, 0], [0, -1e308, 0]),
        lambda: TrackRoad([0.0, 1.0], [0, 0], mu=math.nan),
        lambda: TrackRoad([0.0, 1.0], [0, 0], extension="sideways"),
        lambda: TrackRoad([0.0, 1.0], [0, 0], track=math.inf),
        lambda: FlatRoad(z0=math.nan),
        lambda: bump(x0=math.nan),
        lambda: bump(height=1e308),
        lambda: iso8608("C", length=math.inf),
        lambda: iso8608("C", length=1e9, dx=1e-3),  # 1e12 stations: refused before allocating
        lambda: iso8608("C", seed=-1),  # a raw ValueError from numpy
        lambda: iso8608("C", n_min=math.nan),
        lambda: iso8608("C", gd_n0=-1.0),
    ],
)
def test_constructors_refuse_bad_arguments(make):
    with pytest.raises(InvalidValueError):
        make()


def test_errors_are_offhighway_errors():
    assert issubclass(RoadExtentError, OffhighwayError) and issubclass(InvalidValueError, OffhighwayError)


def test_documented_bounds_match_the_code():
    from offhighway.road.base import MAX_ABS_M
    from offhighway.road.spec import MAX_SPEC_DX_M, MAX_SPEC_LENGTH_M, MIN_SPEC_DX_M

    doc = (Path(__file__).resolve().parents[2] / "docs" / "roads-maneuvers-comfort.md").read_text()
    assert MAX_GRID_CELLS == 50_000_000 and "50 million nodes" in doc
    assert MAX_PROFILE_POINTS == 5_000_000 and "5 million stations" in doc
    assert MAX_ABS_M == 1e9 and "1e9 m" in doc
    assert (MIN_SPEC_DX_M, MAX_SPEC_DX_M, MAX_SPEC_LENGTH_M) == (0.001, 1.0, 100_000.0)
    assert "dx 0.001 ... 1 m" in doc and "length 1 ... 100 000 m" in doc
    assert MIN_INCREMENT == 0.001 and "below 1 mm" in doc

"""Reference road files (read in place from ../shared/reference/roads) and malformed input."""

from pathlib import Path

import numpy as np
import pytest

from offhighway.errors import FileFormatError, UnitError
from offhighway.road import RoadExtentError, load_crg, load_rdf
from offhighway.road.iso5008 import load_ordinates

REF = Path(__file__).resolve().parents[2] / ".." / "shared" / "reference" / "roads"
CRG = REF / "handmade_straight_NaN.crg"
RDF = REF / "Plateau_Road.rdf"


def _need(p):
    if not p.exists():
        pytest.skip(f"reference file {p} absent (the shared reference folder is not checked out)")


def _crg_grid_from_text(path):
    """Independent read of the file's data block: 10-character fields, '*missing*' -> NaN."""
    lines = path.read_text().splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("$$$$"))
    rows = []
    for l in lines[k + 1 :]:
        if l.strip():
            rows.append(
                [
                    np.nan if "*missing*" in l[j : j + 10] else float(l[j : j + 10])
                    for j in range(0, len(l.rstrip()), 10)
                ]
            )
    return np.array(rows)


def test_crg_heights_at_grid_points_and_missing_cells():
    _need(CRG)
    road = load_crg(CRG)
    z = _crg_grid_from_text(CRG)
    nu, nv = z.shape
    assert (nu, nv) == (23, 7)
    # header: REFERENCE_LINE_INCREMENT 1.0, LONG_SECTION_V_INCREMENT 0.5, sections centred (OpenCRG crg_read)
    u = np.arange(nu) * 1.0
    v = (np.arange(nv) - (nv - 1) / 2) * 0.5
    U, V = np.meshgrid(u, v, indexing="ij")
    h = road.height(U, V)  # straight refline from the origin, heading 0: x = u, y = v
    ok = ~np.isnan(z)
    np.testing.assert_allclose(h[ok], z[ok], atol=1e-9)
    # OpenCRG default GRID_NAN_MODE 2: a missing cell takes the last valid value of its cross section
    for i in range(nu):
        valid = np.flatnonzero(ok[i])
        for j in np.flatnonzero(~ok[i]):
            nearest = valid[0] if j < valid[0] else valid[-1]
            assert h[i, j] == pytest.approx(z[i, nearest], abs=1e-9)
    assert road.metadata["missing_cells"] == int((~ok).sum())
    # bilinear between nodes
    assert road.height(0.5, 0.0) == pytest.approx(0.5 * (z[0, 3] + z[1, 3]))


def test_crg_off_grid_raises_and_policies():
    _need(CRG)
    road = load_crg(CRG)
    with pytest.raises(RoadExtentError, match=r"30"):
        road.height(30.0, 0.0)
    with pytest.raises(RoadExtentError):
        road.height(5.0, 2.0)
    held = load_crg(CRG, extension="hold")
    assert held.height(30.0, 0.0) == pytest.approx(held.height(22.0, 0.0))


CURVED = """$ROAD_CRG
REFERENCE_LINE_INCREMENT = 1.0
LONG_SECTION_V_RIGHT = -1.0
LONG_SECTION_V_LEFT = 1.0
$
$ROAD_CRG_MODS
GRID_NAN_MODE = 1
$
$KD_Definition
#:LRFI
D:reference line phi,rad
D:long section 1,m
D:long section 2,m
D:long section 3,m
$
$$$$
"""


def test_crg_curved_reference_line(tmp_path):
    # constant curvature kappa: phi between nodes i, i+1 = (i + 0.5) * kappa * du
    kappa, n = 0.02, 41
    rows = []
    for i in range(n):
        phi = 0.0 if i == 0 else (i - 0.5) * kappa
        zc = 0.001 * i
        rows.append(f"{phi:10.7f}{-0.01:10.7f}{zc:10.7f}" + ("*missing*".rjust(10) if i == 3 else f"{0.01:10.7f}"))
    f = tmp_path / "arc.crg"
    f.write_text(CURVED + "\n".join(rows) + "\n")
    road = load_crg(f)
    # heading after the polygon: node i at sum of unit chords; centre line heights = 0.001 u
    phis = np.array([(i + 0.5) * kappa for i in range(n - 1)])
    rx = np.concatenate([[0], np.cumsum(np.cos(phis))])
    ry = np.concatenate([[0], np.cumsum(np.sin(phis))])
    for i in (0, 10, 25, 40):
        assert road.height(rx[i], ry[i]) == pytest.approx(0.001 * i, abs=1e-9)
    # missing cell with GRID_NAN_MODE = 1 -> 0
    u, v = road.xy_to_uv(*road.uv_to_xy(3.0, 1.0))
    assert (float(u), float(v)) == pytest.approx((3.0, 1.0), abs=1e-9)
    x, y = road.uv_to_xy(3.0, 1.0)
    assert road.height(x, y) == pytest.approx(0.0, abs=1e-12)
    # a point 0.5 m left of the middle of segment 20 (midway between nodes) maps back to v = 0.5
    x, y = road.uv_to_xy(20.5, 0.5)
    u, v = road.xy_to_uv(x, y)
    assert float(u) == pytest.approx(20.5, abs=1e-6) and float(v) == pytest.approx(0.5, abs=1e-6)


@pytest.mark.parametrize(
    "text,match",
    [
        (
            "$ROAD_CRG\nREFERENCE_LINE_INCREMENT = abc\n$KD_Definition\n#:LRFI\nD:long section 1,m\nD:long section 2,m\n$$$$\n 0.0 0.0\n 0.0 0.0\n",
            "REFERENCE_LINE_INCREMENT",
        ),
        (
            "$KD_Definition\n#:LRFI\nD:long section 1,m\nD:long section 2,m\n$$$$\n 0.0000000 0.0000000\n 0.0000000 x.0000000\n",
            "line 7",
        ),
        ("$KD_Definition\n#:KRBI\nD:long section 1,m\n$$$$\n", "KRBI"),
        ("$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n", "KD_Definition"),
    ],
)
def test_crg_malformed(tmp_path, text, match):
    f = tmp_path / "bad.crg"
    f.write_text(text)
    with pytest.raises(FileFormatError, match=match) as ei:
        load_crg(f)
    assert str(f) in str(ei.value)


def test_rdf_heights_units_and_extent():
    _need(RDF)
    road = load_rdf(RDF)
    # independent read of (XZ_DATA): X Z_left Z_right in metres
    lines = RDF.read_text().splitlines()
    k = next(i for i, l in enumerate(lines) if l.strip() == "(XZ_DATA)")
    data = np.array([[float(t) for t in l.split()] for l in lines[k + 1 :] if l.strip()])
    np.testing.assert_allclose(road.height(data[:, 0], 0.5), data[:, 1], atol=1e-12)
    np.testing.assert_allclose(road.height(data[:, 0], -0.5), data[:, 2], atol=1e-12)
    assert road.height(45.25, 0.0) == pytest.approx(0.5 * (0.036 + 0.137))
    assert road.mu == 1.0
    with pytest.raises(RoadExtentError, match="10001"):
        road.height(10001.0, 0.0)


RDF_MM = """[UNITS]
LENGTH = 'mm'
ANGLE = 'degree'
[MODEL]
METHOD = '2D'
ROAD_TYPE = 'poly_line'
[PARAMETERS]
OFFSET = 10
ROTATION_ANGLE_XY_PLANE = 90
(XZ_DATA)
0 0 0
1000 100 50
2000 0 0
"""


def test_rdf_units_offset_rotation(tmp_path):
    f = tmp_path / "mm.rdf"
    f.write_text(RDF_MM)
    road = load_rdf(f, track=0.2)
    # road x axis = inertial +y (90 deg); lengths in mm; offset 10 mm
    assert road.height(0.0, 1.0) == pytest.approx(0.01 + 0.5 * (0.1 + 0.05), abs=1e-12)
    assert road.height(-0.3, 1.0) == pytest.approx(0.01 + 0.1)  # x_road = 1 m, y_road = +0.3 (left)
    assert road.height(0.3, 1.0) == pytest.approx(0.01 + 0.05)


@pytest.mark.parametrize(
    "patch,exc,match",
    [
        (("LENGTH = 'mm'", "LENGTH = 'furlong'"), UnitError, "LENGTH"),
        (("1000 100 50", "1000 1x0 50"), FileFormatError, "line 12"),
        (("2000 0 0", "500 0 0"), FileFormatError, "line 13"),
        (("ROAD_TYPE = 'poly_line'", "ROAD_TYPE = 'flat'"), FileFormatError, "ROAD_TYPE"),
    ],
)
def test_rdf_malformed(tmp_path, patch, exc, match):
    f = tmp_path / "bad.rdf"
    f.write_text(RDF_MM.replace(*patch))
    with pytest.raises(exc, match=match) as ei:
        load_rdf(f)
    assert str(f) in str(ei.value)


def test_ordinate_csv(tmp_path):
    f = tmp_path / "track.csv"
    f.write_text("# my licensed track\nx [m], z_left [mm], z_right [mm]\n0, 0, 0\n0.08, 20, 10\n0.16, 0, 5\n")
    x, zl, zr = load_ordinates(f)
    np.testing.assert_allclose(zl, [0, 0.02, 0])
    np.testing.assert_allclose(zr, [0, 0.01, 0.005])
    f.write_text("x [m], z_left [mm], z_right [mm]\n0, 0, 0\n0.08, twenty, 10\n")
    with pytest.raises(FileFormatError, match=r"line 3: z_left") as ei:
        load_ordinates(f)
    assert ei.value.value == "twenty"
    f.write_text("x [m], z_left [kg], z_right [mm]\n0, 0, 0\n")
    with pytest.raises(UnitError):
        load_ordinates(f)

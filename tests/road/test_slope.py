"""Sloped roads and the tilt plane: heights and normals against hand values, sums over base
roads, the sampled grid, the spec grammar."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from offhighway.errors import InvalidValueError
from offhighway.road import SlopedRoad, bump, flat, from_spec, iso8608, parse_spec, plane, sloped, tilt_plane
from offhighway.road.grid import grid_height_normal_s, sample_road
from offhighway.road.spec import with_path

T5, T10 = math.tan(math.radians(5.0)), math.tan(math.radians(10.0))


def test_plane_height_and_normal_by_hand():
    p = plane(grade_deg=5.0, cross_deg=10.0)
    # z = x tan 5 + y tan 10: at (10, 2) 0.874887 + 0.352654
    assert p.height(10.0, 2.0) == pytest.approx(10 * T5 + 2 * T10, rel=1e-14)
    assert p.height(0.0, 0.0) == 0.0
    n = p.normal(3.0, -1.0)
    expect = np.array([-T5, -T10, 1.0]) / math.sqrt(T5**2 + T10**2 + 1)
    np.testing.assert_allclose(n, expect, rtol=1e-14)
    # signs: positive grade rises forward, positive cross rises to the left (+y)
    assert p.height(1.0, 0.0) > 0 and p.height(0.0, 1.0) > 0
    assert p.normal(0.0, 0.0)[0] < 0 and p.normal(0.0, 0.0)[1] < 0


def test_200_m_at_10_percent_reaches_20_m():
    r = sloped(flat(), grade_deg=math.degrees(math.atan(0.10)))
    assert r.height(200.0, 0.0) == pytest.approx(20.0, rel=1e-13)
    assert r.extent == (-math.inf, math.inf, -math.inf, math.inf)


def test_slope_over_a_bump_and_iso8608_is_the_sum():
    rng = np.random.default_rng(4)
    for base in (bump(side="left", height=0.08, x0=2.0, track=1.9), iso8608("C", length=60.0, seed=3)):
        r = sloped(base, grade_deg=-3.0, cross_deg=8.0)
        x = rng.uniform(0.5, 55.0, 300)
        y = rng.uniform(-1.5, 1.5, 300)
        plane_z = x * math.tan(math.radians(-3.0)) + y * math.tan(math.radians(8.0))
        np.testing.assert_allclose(r.height(x, y), base.height(x, y) + plane_z, rtol=0, atol=1e-13)
        # normal: the base's gradient plus the plane's
        nb = base.normal(x, y)
        g = np.stack(
            [-nb[:, 0] / nb[:, 2] + math.tan(math.radians(-3.0)), -nb[:, 1] / nb[:, 2] + math.tan(math.radians(8.0))],
            axis=-1,
        )
        n = np.concatenate([-g, np.ones((x.size, 1))], axis=1)
        np.testing.assert_allclose(r.normal(x, y), n / np.linalg.norm(n, axis=1, keepdims=True), atol=1e-12)
        assert r.extent == base.extent and r.extension == base.extension
        assert r.friction(1.0, 0.0) == base.friction(1.0, 0.0)


def test_base_extent_and_metadata_carry_over():
    base = iso8608("B", length=40.0, seed=1)
    r = sloped(base, cross_deg=5.0)
    with pytest.raises(Exception, match="extent"):
        r.height(45.0, 0.0)
    d = r.describe()
    assert d["type"] == "SlopedRoad" and d["metadata"]["cross_deg"] == pytest.approx(5.0)
    assert d["metadata"]["base"]["name"] == base.name and r.name == base.name + "+slope"
    held = SlopedRoad(iso8608("B", length=40.0, seed=1, extension="hold"), 0.0, math.radians(5.0))
    # the base holds its end value beyond x = 40 m; the plane continues
    assert held.height(50.0, 1.0) == pytest.approx(held.base.height(40.0, 1.0) + math.tan(math.radians(5.0)))


def test_tilt_plane_heading_convention():
    beta = 30.0
    t = math.tan(math.radians(beta))
    cases = {0.0: (0.0, 1.0), 90.0: (1.0, 0.0), 180.0: (0.0, -1.0), 270.0: (-1.0, 0.0)}
    for psi, (sx, sy) in cases.items():
        p = tilt_plane(beta, psi)
        assert p.height(1.0, 0.0) == pytest.approx(t * sx, abs=1e-15)
        assert p.height(0.0, 1.0) == pytest.approx(t * sy, abs=1e-15)
    # 0: left side (+y) up; 90: nose up; 180: right side up; 270: nose down
    assert tilt_plane(beta, 0).height(0, 1) > 0 and tilt_plane(beta, 90).height(1, 0) > 0
    assert tilt_plane(beta, 180).height(0, -1) > 0 and tilt_plane(beta, 270).height(-1, 0) > 0
    p = tilt_plane(20.0, 45.0)
    # the steepest slope is beta, along (sin psi, cos psi)
    n = p.normal(0.0, 0.0)
    assert math.degrees(math.acos(n[2])) == pytest.approx(20.0, rel=1e-12)
    assert p.metadata["beta_deg"] == 20.0 and p.metadata["heading_deg"] == 45.0


@pytest.mark.parametrize(
    "call,field",
    [
        (lambda: sloped(flat(), grade_deg=60.0), "grade_deg"),
        (lambda: sloped(flat(), cross_deg=-75), "cross_deg"),
        (lambda: sloped(flat(), grade_deg=math.nan), "grade_deg"),
        (lambda: plane(cross_deg="x"), "cross_deg"),
        (lambda: tilt_plane(-1.0, 0.0), "beta_deg"),
        (lambda: tilt_plane(10.0, 360.0), "heading_deg"),
        (lambda: tilt_plane(10.0, math.inf), "heading_deg"),
        (lambda: SlopedRoad("flat"), "base"),
    ],
)
def test_bad_slopes_are_typed(call, field):
    with pytest.raises(InvalidValueError) as ei:
        call()
    assert ei.value.field == field and "\n" not in str(ei.value)


def test_query_points_checked():
    p = plane(50.0, 50.0)
    with pytest.raises(InvalidValueError, match="finite"):
        p.height(math.nan, 0.0)
    with pytest.raises(InvalidValueError, match="overflows"):
        p.height(1.7e308, 1.7e308)


def test_grid_reproduces_the_plane_and_the_sum():
    # Catmull-Rom is exact on a linear road inside the grid (edge cells clamp their outer
    # nodes, so stay one cell inside); and linear in the heights: grid(base + plane) =
    # grid(base) + plane to rounding
    p = plane(grade_deg=math.degrees(math.atan(0.10)), cross_deg=8.0)
    g = sample_road(p, 0.0, 200.0, -4.0, 4.0, dx=0.5, dy=0.5)
    assert g.z.max() == pytest.approx(20.0 + 4.0 * math.tan(math.radians(8.0)))
    rng = np.random.default_rng(7)
    for x, y in zip(rng.uniform(0.5, 199.5, 200), rng.uniform(-3.5, 3.5, 200)):
        h, nx, ny, nz, ok = grid_height_normal_s(g.header, g.z, x, y)
        assert ok and h == pytest.approx(float(p.height(x, y)), abs=1e-11)
        np.testing.assert_allclose((nx, ny, nz), p.normal(x, y), atol=1e-12)
    base = iso8608("C", length=60.0, seed=2)
    r = sloped(base, grade_deg=4.0, cross_deg=-6.0)
    gb = sample_road(base, 0.0, 50.0, -2.0, 2.0)
    gs = sample_road(r, 0.0, 50.0, -2.0, 2.0)
    for x, y in zip(rng.uniform(0.1, 49.9, 200), rng.uniform(-1.9, 1.9, 200)):
        hb = grid_height_normal_s(gb.header, gb.z, x, y)[0]
        hs = grid_height_normal_s(gs.header, gs.z, x, y)[0]
        plane_z = x * math.tan(math.radians(4.0)) + y * math.tan(math.radians(-6.0))
        assert hs == pytest.approx(hb + plane_z, abs=1e-10)


@settings(max_examples=60, deadline=None)
@given(g=st.floats(-59.9, 59.9), c=st.floats(-59.9, 59.9), x=st.floats(-1e3, 1e3), y=st.floats(-1e3, 1e3))
def test_plane_properties(g, c, x, y):
    p = plane(g, c)
    tg, tc = math.tan(math.radians(g)), math.tan(math.radians(c))
    assert p.height(x, y) == pytest.approx(x * tg + y * tc, rel=1e-12, abs=1e-9)
    n = p.normal(x, y)
    assert np.linalg.norm(n) == pytest.approx(1.0) and n[2] > 0
    # the normal is perpendicular to both in-plane directions
    assert np.dot(n, [1.0, 0.0, tg]) == pytest.approx(0.0, abs=1e-12)
    assert np.dot(n, [0.0, 1.0, tc]) == pytest.approx(0.0, abs=1e-12)


# ----------------------------------------------------------------------------- specs
def test_slope_specs_parse():
    rad = math.radians
    assert parse_spec("flat:grade=5:cross=10") == ("flat", {"grade": rad(5), "cross": rad(10)})
    assert parse_spec("FLAT:Cross=10:GRADE=5") == ("flat", {"grade": rad(5), "cross": rad(10)})
    assert parse_spec("iso8608:C:3:cross=8") == (
        "iso8608",
        {"road_class": "C", "seed": 3, "length": 200.0, "dx": 0.05, "grade": 0.0, "cross": rad(8)},
    )
    assert parse_spec("iso5008:rough:grade=-2") == ("iso5008", {"track": "rough", "grade": rad(-2), "cross": 0.0})
    assert parse_spec("bump:cross=3") == ("bump", {"grade": 0.0, "cross": rad(3)})
    assert parse_spec("roads/track.crg:cross=5") == ("file", {"path": "roads/track.crg", "grade": 0.0, "cross": rad(5)})
    assert parse_spec(r"C:\roads\a.rdf:grade=1") == ("file", {"path": r"C:\roads\a.rdf", "grade": rad(1), "cross": 0.0})
    assert parse_spec("tilt:beta=30:heading=90") == ("tilt", {"beta": rad(30), "heading": rad(90)})
    assert parse_spec("tilt:beta=30") == ("tilt", {"beta": rad(30), "heading": 0.0})
    # without a slope the arguments are as before
    assert parse_spec("flat") == ("flat", {})
    assert with_path("a/b/track.crg:cross=5", "road.crg") == "road.crg:cross=5"
    assert with_path("a/b/track.crg", "road.crg") == "road.crg"


def test_slope_specs_build():
    r = from_spec("flat:grade=5:cross=10")
    assert isinstance(r, SlopedRoad) and r.height(10.0, 2.0) == pytest.approx(10 * T5 + 2 * T10)
    s = from_spec("iso8608:D:2:length=40:cross=8")
    base = from_spec("iso8608:D:2:length=40")
    assert s.height(12.0, 0.5) == pytest.approx(base.height(12.0, 0.5) + 0.5 * math.tan(math.radians(8)))
    t = from_spec("tilt:beta=30:heading=90")
    assert t.height(1.0, 0.0) == pytest.approx(math.tan(math.radians(30))) and t.metadata["beta_deg"] == 30.0
    assert from_spec("flat").__class__.__name__ == "FlatRoad"


@pytest.mark.parametrize(
    "spec,part",
    [
        ("flat:grade=60", "grade"),
        ("flat:cross=-60", "cross"),
        ("flat:grade=abc", "grade"),
        ("flat:grade=nan", "grade"),
        ("flat:grade=5:grade=3", "option"),
        ("flat:slope=3", "option"),
        ("iso8608:C:grade=5:3", "option"),
        ("iso5008:grade=2:rough", "option"),
        ("bump:left:cross=3", "option"),
        ("tilt", "beta"),
        ("tilt:heading=90", "beta"),
        ("tilt:beta=30:grade=2", "option"),
        ("tilt:beta=60", "beta"),
        ("tilt:beta=-1", "beta"),
        ("tilt:beta=10:heading=360", "heading"),
        ("tilt:30", "option"),
        ("track.crg:grade=61", "grade"),
        ("track.txt:grade=1", "spec"),
    ],
)
def test_malformed_slope_specs(spec, part):
    with pytest.raises(InvalidValueError) as ei:
        from_spec(spec)
    e = ei.value
    assert e.source == "<argument>" and part in e.field and repr(spec) in str(e)
    assert "valid:" in e.reason and "\n" not in str(e)


def test_cli_road_show_takes_a_sloped_spec(capsys):
    from offhighway.cli.args import road_spec
    from offhighway.cli.road import road_summary

    assert road_spec("iso8608:C:cross=8") == "iso8608:C:cross=8"
    doc = road_summary("iso8608:C:1:length=30:grade=3:cross=8")
    assert doc["type"] == "SlopedRoad" and doc["metadata"]["cross_deg"] == pytest.approx(8.0)
    assert doc["statistics"]["length"] == pytest.approx(30.0)

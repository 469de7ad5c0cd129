"""The reports' shared figure parts (offhighway.htmlpage): display units, the reference drawn under
the candidate, envelopes of long histories, fonts measured in the PNG, the strut rig's loops."""

from __future__ import annotations

import math
import types

import numpy as np
import pytest

from offhighway import htmlpage as hp


def test_display_units_of_channels():
    assert hp.display_unit("chassis.roll", "rad") == ("deg", pytest.approx(180.0 / math.pi))
    assert hp.display_unit("chassis.yaw_rate", "rad/s") == ("deg/s", pytest.approx(180.0 / math.pi))
    assert hp.display_unit("susp_fl.travel", "m") == ("mm", 1e3)
    assert hp.display_unit("strut_fl.pressure", "Pa") == ("bar", 1e-5)
    # positions stay in metres; a unit the table does not name stays as it is
    assert hp.display_unit("chassis.z", "m") == ("m", 1.0)
    assert hp.display_unit("wheel_fl.center.y", "m") == ("m", 1.0)
    assert hp.display_unit("tire_fl.fz", "N") == ("N", 1.0)


def test_the_reference_is_drawn_first_wider_and_dashed_under_the_candidate():
    fig = hp.figure(6, 3)
    ax = fig.add_subplot(1, 1, 1)
    t = np.linspace(0.0, 5.0, 501)
    y = np.sin(t)
    # given candidate first: the reference still comes out underneath
    dense = hp.overlay(ax, [(t, y, "rt", "r", "RT"), (t, y, "mb", "k", "MB")])
    assert not dense
    ref, cand = ax.lines
    assert ref.get_label() == "MB" and cand.get_label() == "RT"
    assert ref.get_zorder() < cand.get_zorder()
    assert ref.get_linewidth() > cand.get_linewidth() and ref.get_linestyle() == "--"
    np.testing.assert_array_equal(cand.get_ydata(), y)


def test_a_dense_history_is_drawn_as_its_envelope():
    fig = hp.figure(6, 3)
    ax = fig.add_subplot(1, 1, 1)
    t = np.arange(0.0, 60.0, 0.005)
    y = 2.0 * np.sin(2 * np.pi * 10.0 * t)  # 600 cycles, 1200 mean crossings
    assert hp.is_dense(y) and not hp.is_dense(2.0 * np.sin(2 * np.pi * 0.5 * t))
    assert hp.overlay(ax, [(t, y, "mb", "k", "MB"), (t, 1.1 * y, "rt", "r", "RT")])
    assert len(ax.collections) == 1  # the reference's band
    hi, lo = ax.lines  # the candidate's bounds: +-2.2 in every window
    assert hp.ENVELOPE_WINDOWS / 2 <= len(hi.get_xdata()) <= hp.ENVELOPE_WINDOWS
    np.testing.assert_allclose(hi.get_ydata(), 2.2, rtol=1e-3)
    np.testing.assert_allclose(lo.get_ydata(), -2.2, rtol=1e-3)


def test_envelope_windows_hold_whole_cycles_and_a_drift_keeps_its_shape():
    """A chirp's windows each span at least one whole cycle (two crossings of the mean) and the
    shortest length; a ramp without a cycle is cut every 10 x the shortest window."""
    t = np.arange(0.0, 60.0, 0.01)
    y = np.sin(2 * np.pi * (0.5 * t + 0.5 * (19.5 / 60.0) * t**2))
    edges = hp.envelope_edges(y)
    assert edges[0] == 0 and edges[-1] == len(y) and np.all(np.diff(edges) > 0)
    shortest = len(y) // hp.ENVELOPE_WINDOWS
    s = np.signbit(y - y.mean())
    crossings = np.flatnonzero(s[1:] != s[:-1]) + 1  # between samples c - 1 and c
    for a, b in zip(edges[:-1], edges[1:]):
        assert b - a >= shortest
        assert np.count_nonzero((crossings > a) & (crossings <= b)) >= 2 or b == len(y)
    ramp = hp.envelope_edges(np.linspace(0.0, 1.0, 6000))
    assert np.all(np.diff(ramp) <= 10 * (6000 // hp.ENVELOPE_WINDOWS))
    _tm, lo, hi = hp.envelope(np.arange(6000.0), np.linspace(0.0, 1.0, 6000))
    assert np.all(np.diff(lo) > 0) and np.all(hi > lo)  # the ramp still rises window by window


def test_png_knows_its_smallest_fonts_and_its_drawn_axes():
    fig = hp.figure(8, 3)
    a, b, c = (fig.add_subplot(1, 3, k) for k in (1, 2, 3))
    a.plot([0, 1], [0, 1])
    a.set_label("overlay:x")
    hp.error_trace(b, np.linspace(0, 1, 11), np.zeros(11), "mm", "error")
    b.set_label("error:x")
    c.set_label("empty")  # nothing drawn: not listed
    hp.plain_axes(a)
    uri = hp.png_data_uri(fig)
    assert uri.startswith("data:image/png;base64,")
    assert uri.axes == ("overlay:x", "error:x")
    assert uri.tick_px == pytest.approx(hp.FS_TICK * hp.DPI / 72.0) and uri.tick_px >= 10.0
    tag = hp.img(uri, "a & b")
    assert 'data-axes="overlay:x error:x"' in tag and 'alt="a &amp; b"' in tag and "data-min-tick-px" in tag


def test_loops_figure_draws_each_loop_closed_in_mm_and_kn():
    """A linear spring of k = 120 kN/m (no damping) on a 20 mm stroke: the force-displacement line
    has the slope k = 0.12 kN/mm; two series of two frequencies give four loops per panel."""
    k = 120e3
    phase = np.linspace(0, 2 * np.pi, 64, endpoint=False)

    def res(f):
        x = 0.02 * np.sin(phase)
        return types.SimpleNamespace(
            frequency=f, loop_x=x, loop_v=2 * np.pi * f * 0.02 * np.cos(phase), loop_force=k * x
        )

    runs = [res(1.0), res(3.0)]
    fig = hp.loops_figure([("physics", runs, "-"), ("surrogate", runs, "--")], "rig")
    fd, fv = fig.axes
    assert len(fd.lines) == 4 and len(fv.lines) == 4
    for ln in fd.lines:
        x, y = ln.get_xdata(), ln.get_ydata()
        assert x[0] == x[-1] and y[0] == y[-1]  # closed
        assert np.max(np.abs(x)) == pytest.approx(20.0, rel=1e-3)  # mm
        np.testing.assert_allclose(y[np.abs(x) > 1], 0.12 * x[np.abs(x) > 1], rtol=1e-12)
    assert [ln.get_label() for ln in fd.lines] == ["1 Hz physics", "3 Hz physics", "1 Hz surrogate", "3 Hz surrogate"]
    assert hp.loops_png([("", runs, "-")], "rig")[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_surrogate_check_draws_the_shared_loops_figure():
    from offhighway.surrogate.checks import loops_png

    phase = np.linspace(0, 2 * np.pi, 32, endpoint=False)
    r = types.SimpleNamespace(
        frequency=2.0, loop_x=0.02 * np.sin(phase), loop_v=0.25 * np.cos(phase), loop_force=1e3 * np.sin(phase)
    )
    assert loops_png([r], [r], "tractor")[:8] == b"\x89PNG\r\n\x1a\n"

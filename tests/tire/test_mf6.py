"""Magic Formula 6.1 / 6.2: the reader, the pressure, and the numpy and compiled evaluations against
the independent plain-Python oracle ``mf61_reference`` (written from the published equations)."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

from offhighway.errors import FileFormatError, InvalidValueError, MissingFieldError, OffhighwayError
from offhighway.tire import Tire, mf_batch, pack_params
from offhighway.tire.coefficients import INDEX, MF6_ONLY
from offhighway.tire.kernel import relaxation_lengths

from . import mf61_reference
from .helpers import FRONT

DATA = Path(__file__).resolve().parents[1] / "data" / "tir"
MF61_FRONT = DATA / "mf61_front_540_65R28.tir"
MF61_REAR = DATA / "mf61_rear_650_65R38.tir"
MF61_ALL = DATA / "mf61_allterms_540_65R28.tir"  # every steady-state coefficient non-zero
NAMES = ("Fx", "Fy", "Mx", "My", "Mz")


def _write(tmp_path, text, name="t.tir"):
    p = tmp_path / name
    p.write_text(text)
    return p


def _text(path=MF61_FRONT):
    return Path(path).read_text()


def _replace(text, old, new):
    assert old in text, old
    return text.replace(old, new, 1)


@pytest.fixture(scope="module")
def front():
    return Tire.from_tir(MF61_FRONT)


# ------------------------------------------------------------------------------------------ reader
def test_mf61_file_reads_as_mf61(front):
    assert front.mf_version == 61 and front.format == "MF_61"
    assert front.pressure == 160000.0 and front.params["NOMPRES"] == 160000.0
    assert (front.params["PRESMIN"], front.params["PRESMAX"]) == (60000.0, 240000.0)
    assert MF6_ONLY <= front.given | {"LKYC", "LKZC"}  # every 6.x term is in the test file
    p = pack_params(front, "left")
    assert p[INDEX["MFVER"]] == 61 and p[INDEX["PRES"]] == 160000.0 and p[INDEX["NOMPRES"]] == 160000.0


def test_mf52_file_packs_as_mf52():
    t = Tire.from_tir(FRONT)
    p = pack_params(t, "left")
    assert t.mf_version == 52 and t.pressure is None
    assert p[INDEX["MFVER"]] == 0 and p[INDEX["PRES"]] == 0 and p[INDEX["NOMPRES"]] == 0
    assert not set(t.summary()["defaulted"]) & MF6_ONLY


@pytest.mark.parametrize("spelling", ["FITTYP = 62", "PROPERTY_FILE_FORMAT = 'MF_62'\nFITTYP = 62"])
def test_mf62_evaluates_the_same_steady_state(tmp_path, front, spelling):
    text = _replace(_text(), "PROPERTY_FILE_FORMAT     = 'MF_61'\nFITTYP                   = 61", spelling)
    t62 = Tire.from_tir(_write(tmp_path, text))
    assert t62.mf_version == 62
    args = (np.array([5e3, 13.5e3, 30e3]), np.array([-0.2, 0.03, 0.3]), np.array([0.1, -0.05, 0.2]), 0.04)
    for a, b in zip(front.steady_state(*args, side="right"), t62.steady_state(*args, side="right")):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("fmt", ["'USER'", "'MF-TYRE'"])
def test_generic_format_takes_the_version_from_fittyp(tmp_path, fmt):
    text = _replace(_text(), "PROPERTY_FILE_FORMAT     = 'MF_61'", f"PROPERTY_FILE_FORMAT     = {fmt}")
    assert Tire.from_tir(_write(tmp_path, text)).mf_version == 61
    text = _replace(text, "FITTYP                   = 61            $Magic Formula version number", "")
    with pytest.raises(FileFormatError, match=r"line \d+: PROPERTY_FILE_FORMAT.*give FITTYP"):
        Tire.from_tir(_write(tmp_path, text))


@pytest.mark.parametrize("fittyp", ["7", "63", "60", "21", "0"])
def test_unknown_fittyp_is_a_typed_error_naming_file_line_field_value(tmp_path, fittyp):
    text = _replace(_text(), "FITTYP                   = 61 ", f"FITTYP                   = {fittyp} ")
    path = _write(tmp_path, text)
    line = next(i for i, l in enumerate(text.splitlines(), 1) if l.startswith("FITTYP"))
    with pytest.raises(FileFormatError) as exc:
        Tire.from_tir(path)
    msg = str(exc.value)
    assert str(path) in msg and f"line {line}: FITTYP" in msg and fittyp in msg and "unknown FITTYP" in msg


def test_fittyp_and_format_must_agree(tmp_path):
    text = _replace(_text(), "FITTYP                   = 61 ", "FITTYP                   = 52 ")
    with pytest.raises(FileFormatError, match=r"line \d+: FITTYP.*MF 5\.2.*MF_61"):
        Tire.from_tir(_write(tmp_path, text))


def test_pressure_coefficients_in_an_mf52_file_are_refused(tmp_path):
    text = FRONT.read_text().replace("PCX1                     = 1.5", "PCX1                     = 1.5\nPPX1 = -0.3")
    with pytest.raises(FileFormatError, match=r"line \d+: PPX1.*6\.x.*FITTYP = 61 or 62"):
        Tire.from_tir(_write(tmp_path, text))


def test_pressure_terms_need_nompres(tmp_path):
    text = _replace(_text(), "NOMPRES                  = 160000", "")
    with pytest.raises(MissingFieldError, match=r"NOMPRES.*PPX1"):
        Tire.from_tir(_write(tmp_path, text))


@pytest.mark.parametrize(
    "edit, field",
    [
        (("NOMPRES                  = 160000", "NOMPRES                  = 1.6"), "NOMPRES"),  # bar, no unit
        (("PRESMIN                  = 60000", "PRESMIN                  = 300000"), "PRESMIN"),  # above PRESMAX
        (("QSY7                     = 0.9", "QSY7                     = 40"), "QSY7"),
        (("QSY7                     = 0.9", "QSY7                     = -0.5"), "QSY7"),  # My -> inf as Fz -> 0
        (("LATERAL_STIFFNESS        = 123738", "LATERAL_STIFFNESS        = -5"), "LATERAL_STIFFNESS"),
    ],
)
def test_implausible_mf6_values_name_the_field(tmp_path, edit, field):
    with pytest.raises(InvalidValueError, match=rf"line \d+: {field}"):
        Tire.from_tir(_write(tmp_path, _replace(_text(), *edit)))


def test_pressure_unit_is_read(tmp_path, front):
    text = _replace(
        _text(), "TIME                     = 'second'", "TIME                     = 'second'\nPRESSURE = 'kPa'"
    )
    for n, v in (("INFLPRES", 160000), ("NOMPRES", 160000), ("PRESMIN", 60000), ("PRESMAX", 240000)):
        text = text.replace(f"{n:<24} = {v:<12g}", f"{n:<24} = {v / 1000:<12g}")
    t = Tire.from_tir(_write(tmp_path, text))
    assert t.pressure == pytest.approx(160000.0) and t.params["PRESMAX"] == pytest.approx(240000.0)


# ------------------------------------------------------------------------------------------ pressure
def test_with_pressure_copies_and_changes_the_forces(front):
    low = front.with_pressure(1.0e5)
    assert front.pressure == 160000.0 and low.pressure == 1.0e5
    a, b = front.steady_state(13500.0, 0.05, 0.05, 0.0), low.steady_state(13500.0, 0.05, 0.05, 0.0)
    assert all(math.isfinite(float(x)) for x in a + b) and float(a[1]) != float(b[1])
    assert pack_params(low, "left")[INDEX["PRES"]] == 1.0e5
    # PFZ1 > 0: a softer tyre at the lower pressure, bottoming and damping unchanged
    assert low.vertical_stiffness == pytest.approx(front.vertical_stiffness * (1 + 0.7 * (1e5 - 1.6e5) / 1.6e5))
    assert low.vertical_damping == front.vertical_damping
    assert Tire.from_tir(MF61_FRONT, pressure=1.0e5).pressure == 1.0e5


@pytest.mark.parametrize("bad", [0.0, -1e5, math.nan, math.inf, "2 bar", None])
def test_bad_pressure_is_refused(front, bad):
    with pytest.raises(InvalidValueError, match="pressure"):
        front.with_pressure(bad)


def test_mf52_tyre_has_no_pressure():
    with pytest.raises(InvalidValueError, match="MF 5.2.*no inflation-pressure"):
        Tire.from_tir(FRONT).with_pressure(2e5)


@pytest.mark.parametrize("pres, edge", [(3.0e5, 2.4e5), (4.0e4, 6.0e4)])
def test_pressure_is_limited_to_presmin_presmax(front, pres, edge):
    out, at_edge = front.with_pressure(pres), front.with_pressure(edge)
    pts = (np.array([6e3, 13.5e3]), np.array([0.05, -0.1]), np.array([0.1, 0.02]), 0.03)
    for a, b in zip(out.steady_state(*pts), at_edge.steady_state(*pts)):
        np.testing.assert_allclose(a, b, rtol=1e-13)
    for a, b in zip(out.steady_state(13.5e3, 0.05, 0.1, 0.03), at_edge.steady_state(13.5e3, 0.05, 0.1, 0.03)):
        assert float(a) == pytest.approx(float(b), rel=1e-12)
    raw = out.steady_state(*pts, limit_inputs=False)
    assert not np.allclose(raw[1], at_edge.steady_state(*pts)[1])
    assert out.effective_pressure() == edge and out.effective_pressure(limit_inputs=False) == pres


# ------------------------------------------------------------------------------------------ equations
_FZ = (0.3, 1.0, 1.8)
_KAPPA = (-0.4, -0.05, 0.0, 0.03, 0.25)
_ALPHA = (-0.25, -0.03, 0.0, 0.06, 0.3)
_GAMMA = (-0.08, 0.0, 0.05)
_PRES = (0.7, 1.0, 1.4)


def _grid(tire):
    pts = list(itertools.product(_FZ, _KAPPA, _ALPHA, _GAMMA, _PRES))
    a = np.array(pts).T
    return a[0] * tire.fnomin, a[1], a[2], a[3], a[4] * tire.params["NOMPRES"]


def _oracle(tire, fz, k, a, g, vx, p, combined):
    return np.array([mf61_reference.evaluate(tire.params, *x, combined=combined) for x in zip(fz, k, a, g, vx, p)])


def _tol(tire):
    r0 = tire.unloaded_radius
    return 1e-9 * tire.fnomin * np.array([1.0, 1.0, r0, r0, r0])


@pytest.mark.parametrize("path", [MF61_FRONT, MF61_REAR, MF61_ALL])
@pytest.mark.parametrize("combined", [True, False])
def test_numpy_and_kernel_match_the_independent_reference(path, combined):
    """Every MF 6.x term non-zero (MF61_ALL: every steady-state coefficient, QDZ3/QDZ4/QBZ4/QBZ5
    too), over loads 0.3-1.8 FNOMIN, slips, slip angles, cambers of both
    signs and pressures 0.7-1.4 NOMPRES (raw fit: limiting off; vx above VXLOW and below it)."""
    tire = Tire.from_tir(path).with_limits(False)
    fz, k, a, g, p = _grid(tire)
    for vx in (12.0, 0.4):
        v = np.full(fz.shape, vx)
        ref = _oracle(tire, fz, k, a, g, v, p, combined)
        scale = np.maximum(np.abs(ref), _tol(tire) * 1e9 * 1e-3)  # relative, floored at 1e-3 FNOMIN (R0)
        mode = "combined" if combined else "pure"
        for pres in np.unique(p):
            m = p == pres
            t = tire.with_pressure(pres)
            ours = np.stack(t.steady_state(fz[m], k[m], a[m], g[m], vx=v[m], mode=mode), -1)
            rel = np.abs(ours - ref[m]) / scale[m]
            assert rel.max() < 1e-9, (NAMES[int(np.argmax(rel.max(0)))], rel.max())
            out = np.zeros((int(m.sum()), 5))
            mf_batch(pack_params(t), fz[m], k[m], a[m], g[m], v[m], np.ones(int(m.sum())), int(combined), out)
            rel = np.abs(out - ref[m]) / scale[m]
            assert rel.max() < 1e-9, (NAMES[int(np.argmax(rel.max(0)))], rel.max())


def test_kernel_matches_numpy_with_limits_mirroring_modes_and_low_speed(front):
    """Random points beyond every range (pressure too), both sides, each USE_MODE, mu, low and
    negative speeds, lift-off: the compiled kernel against the numpy path."""
    rng = np.random.default_rng(61)
    n = 400
    r = front.ranges()
    fz = rng.uniform(-0.1, 1.3, n) * r["FZMAX"]
    fz[::7] = rng.uniform(1.0, r["FZMIN"], fz[::7].size)
    k, a, g = rng.uniform(-1.5, 1.5, n), rng.uniform(-0.9, 0.9, n), rng.uniform(-0.2, 0.2, n)
    vx, mu = rng.choice([-2.0, 0.0, 0.3, 0.9, 5.0, 12.0], n), rng.uniform(0.3, 1.2, n)
    scale = _tol(front)
    for pres, side, use_mode, limit in itertools.product(
        (3e4, 1.6e5, 3e5), ("left", "right"), (4, 3, 2, 1, -4), (True, False)
    ):
        t = front.with_pressure(pres)
        t.use_mode = use_mode
        for combined in (0, 1):
            out = np.zeros((n, 5))
            mf_batch(pack_params(t, side, limit), fz, k, a, g, vx, mu, combined, out)
            ref = np.stack(
                t.steady_state(
                    fz, k, a, g, vx=vx, mu=mu, side=side, limit_inputs=limit, mode="combined" if combined else "pure"
                ),
                -1,
            )
            assert np.all(np.isfinite(out))
            np.testing.assert_allclose(
                out, ref, rtol=1e-9, atol=scale.max(), err_msg=str((pres, side, use_mode, limit))
            )


def test_scalar_call_follows_the_pressure(front):
    """The scalar path's packed arrays are kept per pressure: a copy at another pressure is not
    served the first copy's array."""
    a = front.steady_state(13500.0, 0.05, 0.1, 0.0)
    b = front.with_pressure(2.2e5).steady_state(13500.0, 0.05, 0.1, 0.0)
    vec = front.with_pressure(2.2e5).steady_state(np.array([13500.0]), 0.05, 0.1, 0.0)
    assert float(a[1]) != float(b[1]) and float(b[1]) == pytest.approx(float(vec[1][0]), rel=1e-12)


def test_mf52_limit_of_mf6_equations(tmp_path):
    """An MF 6.1 file with the MF 5.2 coefficients of the bundled front tyre and no 6.x-only terms
    (PKY4 = 2, QSY7 = 1 by default; no camber, pressure at NOMPRES) gives the MF 5.2 forces."""
    text = FRONT.read_text().replace("PROPERTY_FILE_FORMAT     = 'PAC2002'", "FITTYP = 61")
    t6, t5 = Tire.from_tir(_write(tmp_path, text)), Tire.from_tir(FRONT)
    assert t6.mf_version == 61 and t6.params["PKY4"] == 2.0 and t6.params["QSY7"] == 1.0
    pts = (np.array([3e3, 13.5e3, 25e3]), np.array([-0.3, 0.0, 0.08]), np.array([0.2, -0.04, 0.0]), 0.0)
    for a, b in zip(t6.steady_state(*pts), t5.steady_state(*pts)):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9)


def test_relaxation_lengths_kernel_numpy_and_definition(front):
    fz = np.array([2e3, 13.5e3, 30e3])
    for pres in (1e5, 1.6e5, 2.2e5):
        t = front.with_pressure(pres)
        sk, sa = t.relaxation_lengths(fz, 0.03)
        kx, ky = t.slip_stiffness(fz, 0.03)
        c = t.params
        dfz = (fz - c["FNOMIN"]) / c["FNOMIN"]
        dpi = (pres - c["NOMPRES"]) / c["NOMPRES"]
        cx = c["LONGITUDINAL_STIFFNESS"] * (1 + c["PCFX1"] * dfz + c["PCFX2"] * dfz**2) * (1 + c["PCFX3"] * dpi)
        cy = c["LATERAL_STIFFNESS"] * (1 + c["PCFY1"] * dfz + c["PCFY2"] * dfz**2) * (1 + c["PCFY3"] * dpi)
        np.testing.assert_allclose(sk, np.abs(kx / cx), rtol=1e-12)
        np.testing.assert_allclose(sa, np.abs(ky / cy), rtol=1e-12)
        p = pack_params(t)
        ker = np.array([relaxation_lengths(p, f, 0.03) for f in fz])
        np.testing.assert_allclose(ker, np.stack([sk, sa], -1), rtol=1e-12)


def test_fuzzed_mf6_file_loads_finite_or_raises_typed(tmp_path):
    """A few random edits of the MF 6.1 file: each loads and evaluates finite or raises an
    OffhighwayError (the full fuzz of the 5.2 files is test_tir_fuzz.py)."""
    rng = np.random.default_rng(6)
    lines = _text().splitlines()
    mf6_lines = [
        i
        for i, l in enumerate(lines)
        if l.split("=")[0].strip() in MF6_ONLY | {"INFLPRES", "NOMPRES", "PRESMIN", "PRESMAX"}
    ]
    for _trial in range(25):
        edited = list(lines)
        i = int(rng.choice(mf6_lines))
        name = edited[i].split("=")[0].strip()
        edited[i] = f"{name} = {rng.choice(['1e5', '-3', '0', '1e300', 'abc', '7.5'])}"
        try:
            t = Tire.from_tir(_write(tmp_path, "\n".join(edited)))
        except OffhighwayError:
            continue
        out = t.steady_state(np.array([0.5, 1.0]) * t.fnomin, 0.05, 0.05, 0.02)
        assert all(np.all(np.isfinite(o)) for o in out), edited[i]


def test_qsy7_bound_keeps_my_finite_at_vanishing_load(tmp_path):
    """QSY7 >= 0 (VALIDITY): at its bound My stays within |R0 FNOMIN (QSY1 + ...)| as Fz -> 0, where
    QSY7 = -0.5 gave My = -1e4 N m at Fz = 10 N on this tyre."""
    t = Tire.from_tir(
        _write(tmp_path, _replace(_text(), "QSY7                     = 0.9", "QSY7                     = 0"))
    ).with_limits(False)
    fz = np.array([10.0, 100.0, 1000.0])
    my = t.steady_state(fz, 0.0, 0.0, 0.0, vx=10.0)[3]
    assert np.all(np.isfinite(my)) and np.abs(my).max() < 0.1 * t.unloaded_radius * t.fnomin

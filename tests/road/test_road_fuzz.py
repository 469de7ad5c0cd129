"""Property-based fuzzing of the road readers and road specs (hypothesis).

Property: a mutated OpenCRG or Adams RDF file, loaded with any extension policy and queried
at points inside its extent, gives finite heights or raises an OffhighwayError -- never
another exception, never NaN, never a hang.  Mutations: a value replaced by a random
float/int/string/inf/nan/huge/empty token, lines deleted, duplicated or swapped, the file
truncated, random bytes spliced in or the whole file random.  Road specs: the same for random
and near-valid spec strings.

Seeds: the third-party reference files (read in place, skipped when absent) and small
inline files that use the keys the reference files do not (heading channel, modifiers,
options, units, rotation).  About 300 examples in all, a few seconds.
"""

from __future__ import annotations

import math
import re
import signal
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from offhighway.errors import OffhighwayError
from offhighway.road import load_crg, load_rdf, parse_spec
from offhighway.road.spec import from_spec

REF = Path(__file__).resolve().parents[2] / ".." / "shared" / "reference" / "roads"

CURVED_CRG = """$CT
a short curved, banked road with modifiers and options
$ROAD_CRG
REFERENCE_LINE_START_U = 0.0
REFERENCE_LINE_END_U = 6.0
REFERENCE_LINE_INCREMENT = 1.0
LONG_SECTION_V_RIGHT = -1.0
LONG_SECTION_V_LEFT = 1.0
REFERENCE_LINE_START_B = 0.01
REFERENCE_LINE_END_B = -0.01
$
$ROAD_CRG_MODS
GRID_NAN_MODE = 2
GRID_NAN_OFFSET = 0.0
SCALE_Z_GRID = 1.0
SCALE_LENGTH = 1.0
REFPOINT_U_FRACTION = 0.5
REFPOINT_X = 10.0
REFPOINT_PHI = 0.3
$
$ROAD_CRG_OPTS
BORDER_MODE_U = 2
BORDER_MODE_V = 2
$
$KD_Definition
#:LRFI
D:reference line phi,rad
D:reference line slope,m/m
D:long section 1,m
D:long section 2,m
D:long section 3,m
$
$$$$
 0.0000000 0.0000000 *missing* 0.0000000 0.0100000
 0.0200000 0.0100000-0.0100000 0.0010000 0.0100000
 0.0400000 0.0100000 0.0000000 0.0020000 *missing*
 0.0600000 0.0000000 0.0100000 0.0030000 0.0000000
 0.0800000-0.0100000 0.0000000 0.0040000 0.0100000
 0.1000000 0.0000000 0.0200000 0.0050000 0.0000000
 0.1200000 0.0000000 0.0000000 0.0060000 0.0000000
"""

POSITIONED_CRG = """$ROAD_CRG
REFERENCE_LINE_INCREMENT = 0.5
$
$ROAD_CRG_MODS
GRID_NAN_MODE = 0
$
$KD_Definition
#:LDFI
U:reference line u,m,2.0,0.5
D:long section at v = -0.8,m
D:long section at v = 0.1,m
D:long section at v = 0.9,m
$
$$$$
           *missing*          0.01000000          0.02000000
          0.00000000          0.01500000          0.02000000
          0.00500000          0.01000000           *missing*
          0.00000000          0.00000000          0.00000000
"""

UNITS_RDF = """[UNITS]
LENGTH = 'mm'
ANGLE = 'degree'
[MODEL]
METHOD = '2D'
ROAD_TYPE = 'poly_line'
[PARAMETERS]
MU = 0.8
OFFSET = 10
ROTATION_ANGLE_XY_PLANE = 30
(XZ_DATA)
0 0 0
1000 100 50
2000 0 0
3500 -20 10
"""


def _seeds():
    out = []
    for name, suffix in (("handmade_straight_NaN.crg", ".crg"), ("Plateau_Road.rdf", ".rdf")):
        p = REF / name
        if p.exists():
            out.append((name, suffix, p.read_bytes()))
    out += [
        ("curved", ".crg", CURVED_CRG.encode()),
        ("positioned", ".crg", POSITIONED_CRG.encode()),
        ("units", ".rdf", UNITS_RDF.encode()),
    ]
    return out


SEEDS = _seeds()
CRG_SEEDS = [s for s in SEEDS if s[1] == ".crg"]
RDF_SEEDS = [s for s in SEEDS if s[1] == ".rdf"]

# ----------------------------------------------------------------------------- mutations
NUMBER_RE = re.compile(rb"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")

special = st.sampled_from(
    [
        b"nan",
        b"NaN",
        b"inf",
        b"-inf",
        b"1e308",
        b"-1e308",
        b"1e-308",
        b"0",
        b"-0",
        b"0.0",
        b"1e9",
        b"1e10",
        b"",
        b"*missing*",
        b"abc",
        b"1,5",
        b"--1",
        b"1e",
        b".",
        b"2.000000000+e00",
        b"\xff\xfe",
        b"9" * 400,
    ]
)
finite_floats = st.floats(allow_nan=True, allow_infinity=True).map(lambda v: repr(v).encode())
ints = st.integers(min_value=-(10**30), max_value=10**30).map(lambda v: str(v).encode())
words = st.text(alphabet=st.characters(codec="latin-1"), max_size=12).map(lambda s: s.encode("latin-1"))
token = st.one_of(special, finite_floats, ints, words)


@st.composite
def mutation(draw, data: bytes) -> bytes:
    kind = draw(
        st.sampled_from(["number", "number", "number", "delete", "duplicate", "swap", "truncate", "splice", "random"])
    )
    lines = data.split(b"\n")
    if kind == "number":
        spans = [m.span() for m in NUMBER_RE.finditer(data)]
        if not spans:
            return data
        a, b = draw(st.sampled_from(spans))
        return data[:a] + draw(token) + data[b:]
    if kind == "delete":
        i = draw(st.integers(0, len(lines) - 1))
        return b"\n".join(lines[:i] + lines[i + 1 :])
    if kind == "duplicate":
        i = draw(st.integers(0, len(lines) - 1))
        return b"\n".join(lines[: i + 1] + lines[i:])
    if kind == "swap":
        i, j = draw(st.integers(0, len(lines) - 1)), draw(st.integers(0, len(lines) - 1))
        lines[i], lines[j] = lines[j], lines[i]
        return b"\n".join(lines)
    if kind == "truncate":
        return data[: draw(st.integers(0, len(data)))]
    if kind == "splice":
        k = draw(st.integers(0, len(data)))
        return data[:k] + draw(st.binary(min_size=1, max_size=16)) + data[k:]
    return draw(st.binary(max_size=512))


@st.composite
def mutated_file(draw, seeds):
    name, suffix, data = draw(st.sampled_from(seeds))
    for _ in range(draw(st.integers(1, 3))):
        data = draw(mutation(data))
    return name, suffix, data


@contextmanager
def time_limit(seconds: float):
    """Fail (instead of hanging) when the body takes longer than ``seconds``."""

    def alarm(signum, frame):
        raise TimeoutError(f"road reader ran past {seconds} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def _query_points(road):
    """A few (x, y) [m] inside the road's extent: its x-y box, or for a track road its stations
    and |y_road| <= 1 m (a rotated RDF road's extent is unbounded in x-y: rotate them)."""
    f = np.array([0.0, 0.13, 0.5, 0.77, 1.0])
    if hasattr(road, "x"):
        xr, yr = np.meshgrid(road.x[0] + f * (road.x[-1] - road.x[0]), -1.0 + 2.0 * f, indexing="ij")
        c, s = math.cos(getattr(road, "rotation", 0.0)), math.sin(getattr(road, "rotation", 0.0))
        return (c * xr - s * yr).ravel(), (s * xr + c * yr).ravel()
    x0, x1, y0, y1 = road.extent
    if not all(math.isfinite(v) for v in road.extent):
        x0, x1, y0, y1 = -10.0, 10.0, -2.0, 2.0
    X, Y = np.meshgrid(x0 + f * (x1 - x0), y0 + f * (y1 - y0), indexing="ij")
    return X.ravel(), Y.ravel()


def _check(tmp_path, name, suffix, data, extension):
    f = tmp_path / f"fuzz_{name}{suffix}"
    f.write_bytes(data)
    with time_limit(10.0):
        try:
            road = (
                load_crg(f, extension=extension)
                if suffix == ".crg"
                else load_rdf(f, extension="error" if extension == "file" else extension)
            )
        except OffhighwayError as exc:
            msg = str(exc)
            assert "\n" not in msg and str(f) in msg, msg
            return
        X, Y = _query_points(road)
        for x, y in zip(X, Y):  # one by one: an error at one point must not hide others
            try:
                z = road.height(x, y)
            except OffhighwayError:
                continue
            assert np.all(np.isfinite(z)), (x, y, z)
        try:
            z = road.height(X, Y)  # and all at once
        except OffhighwayError:
            return
        assert z.shape == X.shape and np.all(np.isfinite(z))
        assert math.isfinite(road.mu)


FUZZ = settings(
    max_examples=120,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow, HealthCheck.data_too_large],
)


@FUZZ
@given(case=mutated_file(CRG_SEEDS), extension=st.sampled_from(["error", "hold", "flat", "file"]))
def test_fuzz_crg(tmp_path, case, extension):
    _check(tmp_path, *case, extension)


@settings(FUZZ, max_examples=80)
@given(case=mutated_file(RDF_SEEDS), extension=st.sampled_from(["error", "hold", "flat"]))
def test_fuzz_rdf(tmp_path, case, extension):
    _check(tmp_path, *case, extension)


# ----------------------------------------------------------------------------- road specs
spec_head = st.sampled_from(
    ["iso8608", "ISO8608", "iso5008", "bump", "flat", "iso8608x", "", "road.crg", "nowhere/road.rdf"]
)
spec_part = st.one_of(
    st.sampled_from(
        [
            "A",
            "C",
            "H",
            "Z",
            "c",
            "AB",
            "smooth",
            "rough",
            "wet",
            "0",
            "7",
            "-1",
            "abc",
            "1e3",
            "99999999999999999999",
            "length=50",
            "length=1e9",
            "length=nan",
            "length=",
            "dx=0.1",
            "dx=0",
            "dx=inf",
            "dx=1e-9",
            "seed=3",
            "class=B",
            "speed=3",
            "=",
            "",
            " ",
        ]
    ),
    st.text(alphabet="0123456789.e-+=:abcdxlngthsC ", max_size=10),
)


@st.composite
def spec_string(draw):
    if draw(st.booleans()):
        return draw(st.text(max_size=30))
    return ":".join([draw(spec_head)] + draw(st.lists(spec_part, max_size=4)))


@settings(FUZZ, max_examples=100)
@given(spec=spec_string())
def test_fuzz_spec(spec):
    with time_limit(10.0):
        try:
            kind, args = parse_spec(spec)
        except OffhighwayError as exc:
            assert "\n" not in str(exc)
            return
        if kind == "iso8608" and args["length"] / args["dx"] > 20_000:
            return  # valid, only slow to build; the bounds are tested elsewhere
        try:
            road = from_spec(spec)
        except OffhighwayError:
            assert kind == "file"  # a file that does not exist
            return
        X, Y = _query_points(road)
        assert np.all(np.isfinite(road.height(X, Y)))


def test_seeds_load(tmp_path):
    """Every seed itself loads and gives finite heights (the fuzzer starts from valid files)."""
    for name, suffix, data in SEEDS:
        p = tmp_path / f"seed{suffix}"
        p.write_bytes(data)
        r = (load_crg if suffix == ".crg" else load_rdf)(p, extension="hold")
        X, Y = _query_points(r)
        assert np.all(np.isfinite(r.height(X, Y))), name

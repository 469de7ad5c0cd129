"""Property-based: whatever a vehicle file holds, ``load_vehicle`` returns a vehicle whose static
equilibrium is finite, or raises an OffhighwayError -- never another exception, never a hang.

The files start from the bundled vehicles (their tyre paths made absolute, pointing at the
bundled tyre files) and are mutated two ways: on the parsed TOML tree (a leaf or a table replaced
by a random number, bool, string with a unit, NaN/inf, huge integer, date, nested list or table;
a key deleted; an unknown key added; a number scaled) and on the bytes of the text (random bytes,
truncation, a line dropped or repeated, deep nesting, another encoding).  Each example loads a
~10 kB file in ~5 ms; about 200 examples run in a few seconds.
"""

from __future__ import annotations

import copy
import datetime
import math
import signal
import threading
import tomllib
from contextlib import contextmanager

import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import offhighway as oh
from offhighway.errors import OffhighwayError
from offhighway.vehicle.loader import BUNDLED

from .helpers import DATA

TIRES = DATA / "tires"
#: bundled vehicle name -> its text with absolute tyre paths
TEXTS = {
    name: (DATA / file).read_text(encoding="utf-8").replace('"tires/', f'"{TIRES.as_posix()}/')
    for name, file in BUNDLED.items()
}
TREES = {name: tomllib.loads(text) for name, text in TEXTS.items()}
#: seconds one example may take before it counts as a hang (a load takes milliseconds)
HANG_S = 20

UNITS = [
    "",
    "m",
    "mm",
    "km",
    "kg",
    "t",
    "N",
    "kN",
    "N/mm",
    "N*s/m",
    "kg*m^2",
    "deg",
    "rad",
    "W",
    "hp",
    "s",
    "km^200",
    "mm^-9",
    "m^10",
    "parsec",
    "N/deg",
    "1/s",
    "m/s^2",
    "kg m^2",
    "**",
    "m^",
    "-",
]

NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0, -0.0, 1e308, -1e308, 1e-308, 5e-324, 10**400, -(10**400), 2**63, -1, 1]),
    st.integers(-(10**6), 10**6),
    st.integers(-(10**500), 10**500),
)
WITH_UNIT = st.builds(
    lambda x, u: f"{x} {u}".strip(),
    st.one_of(st.floats(allow_nan=False), st.integers(-(10**30), 10**30)),
    st.sampled_from(UNITS),
)
DATES = st.one_of(st.dates(), st.datetimes(), st.times())
SCALARS = st.one_of(NUMBERS, st.booleans(), WITH_UNIT, st.sampled_from(UNITS), st.text(max_size=12), DATES)


def _nest(depth: int, leaf):
    for _ in range(depth):
        leaf = [leaf]
    return leaf


VALUES = st.one_of(
    SCALARS,
    st.lists(NUMBERS, max_size=12),
    st.lists(st.floats(-10.0, 10.0), min_size=3, max_size=3),  # a plausible vector
    st.recursive(
        SCALARS,
        lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(min_size=1, max_size=4), inner, max_size=3),
        max_leaves=8,
    ),
    st.builds(_nest, st.integers(1, 120), NUMBERS),  # nested deep (but writable)
    st.sampled_from(
        [
            str(TIRES),
            str(DATA / "default_tractor.toml"),
            str(TIRES / "README.md"),
            "nope.tir",
            "a" * 300 + ".tir",
            "",
            ".",
            str(TIRES / "rear_650_65R38.tir"),
        ]
    ),  # paths for [tires]
)


def _nodes(node, path=()):
    """Paths of every table, list and leaf below ``node`` (not ``node`` itself)."""
    if isinstance(node, dict):
        for key, value in node.items():
            yield path + (key,)
            yield from _nodes(value, path + (key,))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield path + (i,)
            yield from _nodes(value, path + (i,))


def _get(tree, path):
    for part in path:
        tree = tree[part]
    return tree


@st.composite
def mutated_trees(draw):
    name = draw(st.sampled_from(sorted(TREES)))
    tree = copy.deepcopy(TREES[name])
    for _ in range(draw(st.integers(1, 3))):
        nodes = list(_nodes(tree))
        if not nodes:
            break
        kind = draw(st.sampled_from(["replace", "replace", "scale", "scale", "delete", "add"]))
        if kind == "scale":  # a number a little or far off: the vehicle often still loads
            nodes = [n for n in nodes if isinstance(_get(tree, n), float)]
            if not nodes:
                continue
        # a uniform pick (sampled_from would favour the first nodes: [meta])
        path = draw(st.randoms(use_true_random=False)).choice(nodes)
        parent, key = _get(tree, path[:-1]), path[-1]
        if kind == "replace":
            parent[key] = draw(VALUES)
        elif kind == "scale":
            parent[key] = parent[key] * draw(st.sampled_from([0.5, 2, 1.1, 10, -1, 0, 1e-3, 1e3, 1e300, 10**300]))
        elif kind == "delete":
            del parent[key]
        else:
            table = parent if isinstance(parent, dict) else tree
            table[draw(st.sampled_from(["m_spp", "extra", "w", "type", "A"]) | st.text(min_size=1, max_size=8))] = draw(
                VALUES
            )
    return name, tree


@st.composite
def mutated_bytes(draw):
    name = draw(st.sampled_from(sorted(TEXTS)))
    data = TEXTS[name].encode("utf-8")
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["bytes", "insert", "truncate", "drop_line", "repeat_line", "text_line", "nest"]))
        pos = draw(st.integers(0, len(data)))
        if kind == "bytes":
            chunk = draw(st.binary(min_size=1, max_size=8))
            data = data[:pos] + chunk + data[pos + len(chunk) :]
        elif kind == "insert":
            data = data[:pos] + draw(st.binary(min_size=1, max_size=16)) + data[pos:]
        elif kind == "truncate":
            data = data[:pos]
        elif kind in ("drop_line", "repeat_line", "text_line", "nest"):
            lines = data.split(b"\n")
            i = draw(st.integers(0, len(lines) - 1))
            if kind == "drop_line":
                del lines[i]
            elif kind == "repeat_line":
                lines.insert(i, lines[i])
            elif kind == "text_line":
                lines.insert(i, draw(st.text(max_size=30)).encode("utf-8"))
            else:
                depth = draw(st.integers(1, 6000))
                lines.insert(i, b"x = " + b"[" * depth + b"1" + b"]" * depth)
            data = b"\n".join(lines)
    encoding = draw(st.sampled_from(["utf-8", "utf-8", "utf-8", "utf-16", "latin-1", "cp1252", "utf-8-sig"]))
    if encoding != "utf-8":
        data = data.decode("utf-8", errors="replace").encode(encoding, errors="replace")
    return name, data


class Hang(Exception):
    pass


@contextmanager
def no_hang(seconds: int = HANG_S):
    """Fail an example that runs longer than ``seconds`` instead of stalling the suite (an alarm
    needs the main thread; elsewhere the example just runs)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_alarm(signum, frame):
        raise Hang(f"loading took more than {seconds} s")

    old = signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def check_loads_or_raises_typed(path) -> None:
    with no_hang():
        try:
            veh = oh.load_vehicle(path)
        except OffhighwayError as exc:
            msg = str(exc)
            assert "\n" not in msg, msg
            return
        for value in list(veh.masses.values()) + [veh.w, veh.w_f, veh.h_cog, veh.g]:
            assert math.isfinite(value), value
        try:
            eq = oh.equilibrium(veh)
        except OffhighwayError:
            return
        values = list(eq.simple.values()) + list(eq.refined.values()) + list(eq.lumping.values())
        assert all(math.isfinite(v) for v in values), eq.refined
        assert all(math.isfinite(float(x)) for x in [*eq.sprung_cog, *eq.total_cog, *eq.sprung_inertia.ravel()])


@pytest.fixture(scope="module")
def fuzz_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("vehicle_fuzz")


def test_the_bundled_files_load_from_elsewhere(fuzz_dir):
    for name, text in TEXTS.items():
        p = fuzz_dir / f"{name}.toml"
        p.write_text(text, encoding="utf-8")
        assert math.isfinite(oh.equilibrium(oh.load_vehicle(p)).refined["Fz_tire_f"])


@settings(max_examples=140, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(case=mutated_trees())
def test_a_mutated_vehicle_tree_loads_or_raises_a_typed_error(fuzz_dir, case):
    name, tree = case
    try:
        text = tomli_w.dumps(tree)
    except (TypeError, ValueError, RecursionError):  # a tree TOML cannot hold: nothing to load
        return
    p = fuzz_dir / "tree.toml"
    p.write_text(text, encoding="utf-8")
    check_loads_or_raises_typed(p)


@settings(max_examples=70, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=mutated_bytes())
def test_a_mutated_vehicle_file_loads_or_raises_a_typed_error(fuzz_dir, case):
    name, data = case
    p = fuzz_dir / "bytes.toml"
    p.write_bytes(data)
    check_loads_or_raises_typed(p)


def test_dates_and_booleans_survive_the_writer():
    """The tree mutations reach the loader: tomli_w writes every kind of value they make."""
    tree = {"masses": {"m_sp": datetime.date(2020, 1, 1), "m_axle": True, "x": [[[1]]], "y": 10**400}}
    assert tomllib.loads(tomli_w.dumps(tree)) == tree

"""The command line refuses bad arguments and unwritable outputs up front: exit 2, one line, no traceback."""

from __future__ import annotations

import math
import os
import warnings
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from offhighway.cli import build_parser, main
from offhighway.errors import InvalidValueError

ROOT = Path(__file__).resolve().parents[1]
TIR = str(ROOT / "src" / "offhighway" / "data" / "tires" / "front_540_65R28.tir")
STUDY = str(ROOT / "examples" / "front_axle_comfort.toml")
IS_ROOT = hasattr(os, "geteuid") and os.geteuid() == 0


def run(argv, capsys):
    rc = main(argv)
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def assert_one_line_refusal(rc, err, *words):
    assert rc == 2, err
    assert "Traceback" not in err
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert len(lines) == 1, err
    for w in words:
        assert w in err, (w, err)


# ----------------------------------------------------------------------------- the reproducers
@pytest.mark.parametrize(
    "argv, words",
    [
        (["validate", "--duration", "-1"], ["--duration", "-1"]),
        (["validate", "--duration", "nan"], ["--duration", "nan"]),
        (["validate", "--duration", "1e9"], ["--duration", "1e9"]),
        (["validate", "--duration", "0"], ["--duration"]),
        (["validate", "--rt-step", "-1"], ["--rt-step"]),
        (["validate", "--rt-step", "inf"], ["--rt-step"]),
        (["validate", "--threshold", "nan"], ["--threshold"]),
        (["simulate", "--model", "rt", "--maneuver", "bump", "--duration", "0"], ["--duration"]),
        (["simulate", "--model", "rt", "--maneuver", "bump", "--step", "-0.01"], ["--step"]),
        (["simulate", "--model", "xx", "--maneuver", "bump"], ["--model"]),
        (["simulate", "--model", "rt", "--maneuver", "bumpy"], ["--maneuver", "bumpy"]),
        (["kc", "--travel=-0.05:0.05:5000000"], ["--travel", "5000000"]),
        (["kc", "--rack=0.05:-0.05:5"], ["--rack"]),
        (["kc", "--travel=a:b:c"], ["--travel"]),
        (["stability", "--maneuver", "bump", "--linearizations", "0"], ["--linearizations"]),
        (["stability", "--maneuver", "bump", "--method", "euler9"], ["--method"]),
        (["strut", "test", "--stroke-amplitude", "nan", "--frequencies", "1"], ["--stroke-amplitude"]),
        (["strut", "test", "--stroke-amplitude", "0.01", "--frequencies", "1,x"], ["--frequencies"]),
        (["strut", "test", "--stroke-amplitude", "0.01", "--frequencies", ","], ["--frequencies"]),
        (["study", "run", STUDY, "--trials", "-5"], ["--trials"]),
        (["study", "run", STUDY, "--workers", "1e3"], ["--workers"]),
        # --set KEY=VALUE: a vehicle-file key (vehicle derive) and a maneuver option (simulate)
        (["vehicle", "derive", "hydro", "--set", "nothing"], ["--set", "KEY=VALUE", "front_suspension.spring.rate="]),
        (["vehicle", "derive", "hydro", "--set", "a b.c=1"], ["--set", "a dotted vehicle-file key"]),
        (["vehicle", "derive", "hydro", "--set", "a.b=nan"], ["--set", "finite number"]),
        (["simulate", "--maneuver", "bump", "--set", "speed="], ["--set", "KEY=VALUE", "speed=5"]),
        (["simulate", "--maneuver", "bump", "--set", "front.speed=5"], ["--set", "an option name"]),
        (["simulate", "--maneuver", "bump", "--set", "speed=inf"], ["--set", "finite number"]),
    ],
)
def test_bad_arguments_are_refused_in_one_line(argv, words, tmp_path, capsys):
    if argv[0] in ("validate", "kc"):
        argv = argv + ["--out", str(tmp_path / "new")]
    elif argv[0] == "simulate":
        argv = argv + ["--out", str(tmp_path / "r.csv")]
    rc, _out, err = run(argv, capsys)
    assert_one_line_refusal(rc, err, *words)
    assert not (tmp_path / "new").exists() and not (tmp_path / "r.csv").exists()


@pytest.mark.parametrize("loads", [["nan"], ["inf"], ["0"], ["-1"], ["1e400"]])
def test_tire_curves_refuses_bad_loads(loads, tmp_path, capsys):
    rc, _out, err = run(["tire", "curves", TIR, "--loads", *loads, "--out", str(tmp_path / "f.png")], capsys)
    assert_one_line_refusal(rc, err, "--loads")
    assert not (tmp_path / "f.png").exists()


def test_road_spec_with_a_bad_seed(capsys):
    rc, _out, err = run(["road", "show", "iso8608:C:abc"], capsys)
    assert_one_line_refusal(rc, err, "iso8608:C:abc", "SEED")


def unwritable_places(tmp_path):
    """Outputs that cannot be written, as (file path, folder path, what)."""
    a_file = tmp_path / "plain.txt"
    a_file.write_text("x")
    places = [
        (str(tmp_path), str(a_file), "existing folder / existing file"),
        ("", "", "empty"),
        (str(a_file / "x.csv"), str(a_file / "sub"), "below a file"),
        ("/proc/offhighway/x.csv", "/proc/offhighway", "a read-only file system"),
    ]
    if not IS_ROOT:  # permission bits do not stop root
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o555)
        places.append((str(ro / "x.csv"), str(ro / "sub"), "a read-only folder"))
    return places


@pytest.mark.parametrize(
    "command",
    [
        lambda f, d: ["simulate", "--model", "rt", "--maneuver", "bump", "--out", f],
        lambda f, d: ["tire", "curves", TIR, "--out", f.replace(".csv", ".png") if f.endswith(".csv") else f],
        lambda f, d: ["tire", "show", TIR, "--json", f.replace(".csv", ".json") if f.endswith(".csv") else f],
        lambda f, d: [
            "stability",
            "--maneuver",
            "bump",
            "--plot",
            f.replace(".csv", ".png") if f.endswith(".csv") else f,
        ],
        lambda f, d: ["validate", "--out", d],
        lambda f, d: ["kc", "--out", d],
        lambda f, d: ["study", "report", STUDY, "--out", d],
        lambda f, d: ["study", "best", STUDY, "--out", f.replace(".csv", ".toml") if f.endswith(".csv") else f],
    ],
    ids=["simulate", "tire-curves", "tire-show-json", "stability-plot", "validate", "kc", "study-report", "study-best"],
)
def test_unwritable_outputs_are_refused_before_any_work(command, tmp_path, capsys):
    for f, d, what in unwritable_places(tmp_path):
        rc, _out, err = run(command(f, d), capsys)
        assert_one_line_refusal(rc, err, "--")
        assert "cannot" in err or "empty" in err or "folder" in err, (what, err)


@pytest.mark.parametrize(
    "argv",
    [
        ["tire", "curves", TIR, "--out", "fig.xyz"],
        ["simulate", "--model", "rt", "--maneuver", "bump", "--out", "r.txt"],
        ["stability", "--maneuver", "bump", "--plot", "fig.jpg"],
        ["tire", "show", TIR, "--json", "doc.yaml"],
        ["study", "best", STUDY, "--out", "best.json"],
    ],
)
def test_unknown_output_formats_are_refused(argv, capsys):
    rc, _out, err = run(argv, capsys)
    assert_one_line_refusal(rc, err, "format")


def test_dry_run_checks_and_stops(tmp_path, capsys):
    out = tmp_path / "v"
    rc, stdout, _err = run(["validate", "--maneuver", "bump,moose", "--out", str(out), "--dry-run"], capsys)
    assert rc == 0 and "nothing run" in stdout and not out.exists()
    rc, _out, err = run(["--dry-run", "validate", "--maneuver", "bump,mooze", "--out", str(out)], capsys)
    assert_one_line_refusal(rc, err, "mooze")


# ----------------------------------------------------------------------------- output period
def test_output_period_below_the_step_is_an_error(tractor_for_cli):
    from offhighway.maneuvers import standard
    from offhighway.realtime import simulate_rt

    man = standard("bump", tractor_for_cli)
    with pytest.raises(InvalidValueError, match="output_period"):
        simulate_rt(tractor_for_cli, man, step=0.01, duration=0.1, output_period=0.004)
    from offhighway.maneuvers.schedule import OutputPeriodWarning, output_every

    with pytest.warns(OutputPeriodWarning, match="every 3 steps = 0.03 s"):
        assert output_every(0.027, 0.01) == 3
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert output_every(0.03, 0.01) == 3 and output_every(0.01, 0.01) == 1 and output_every(None, 0.01) == 1
        assert output_every(None, 1e-3) == 2
    for bad in (0.0, -1.0, math.nan, math.inf, True, "1"):
        with pytest.raises(InvalidValueError):
            output_every(bad, 0.01)


@pytest.fixture(scope="module")
def tractor_for_cli():
    import offhighway as oh

    return oh.load_vehicle()


# ----------------------------------------------------------------------------- fuzz
#: nasty argument values
TOKENS = [
    "",
    "-1",
    "0",
    "1",
    "0.5",
    "nan",
    "inf",
    "-inf",
    "1e400",
    "1e9",
    "1e-300",
    "abc",
    "1,2,x",
    ",",
    "-0.05:0.05:5000000",
    "1:0:3",
    "0.1:0.2:3",
    "/proc/x/y.csv",
    "/tmp",
    "a.xyz",
    "x" * 300 + ".csv",
    "iso8608:C:abc",
    "iso8608:Z",
    "iso8608:C:1:length=1e9",
    "iso5008:bumpy",
    "bump",
    "flat",
    TIR,
    str(ROOT / "pyproject.toml"),
    str(ROOT),
    "all",
    "bump,moose",
    "moose,,",
    "hydro",
    "rk4",
    "é",
    "-",
]


def _options(parser):
    """(option string, takes a value) of a parser, without help/dry-run."""
    out = []
    for a in parser._actions:
        if a.option_strings and a.dest not in ("help", "dry_run", "version"):
            out.append((a.option_strings[-1], a.nargs != 0))
    return out


def _leaf_parsers(parser, path=()):
    for a in parser._actions:
        if a.__class__.__name__ == "_SubParsersAction":
            for name, sub in a.choices.items():
                yield from _leaf_parsers(sub, path + (name,)) or []
            return
    if path:
        yield path, parser


LEAVES = list(_leaf_parsers(build_parser()))
#: commands cheap enough to run for real on any arguments
RUN_FOR_REAL = {("tire", "show"), ("road", "show"), ("maneuver", "list"), ("maneuver", "show"), ("vehicle", "schema")}


@st.composite
def command_lines(draw):
    path, parser = draw(st.sampled_from(LEAVES))
    argv = list(path)
    positionals = [a for a in parser._actions if not a.option_strings and a.dest != "help"]
    for _p in positionals:
        argv.append(draw(st.sampled_from(TOKENS)))
    options = _options(parser)
    for opt, takes in draw(st.lists(st.sampled_from(options), max_size=4)) if options else []:
        argv.append(opt)
        if takes:
            argv.append(draw(st.sampled_from(TOKENS)))
    if path not in RUN_FOR_REAL:
        argv.append("--dry-run")
    return argv


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(argv=command_lines())
def test_fuzz_the_command_line(argv, tmp_path, capsys, monkeypatch):
    """Any command line ends in status 0 (those that run: cheap commands, or a --dry-run) or in a
    one-line refusal with status 2 -- never in a traceback."""
    monkeypatch.chdir(tmp_path)
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc in (0, 2), (argv, rc, err)
    if rc == 2:
        assert "Traceback" not in err and len(err.strip().splitlines()) <= 1, (argv, err)

"""``offhighway compare``: the dry run checks and stops, bad input is exit 2 with one line before
any run, --json prints the table, every file written is announced on stderr, a model failing at
run time is exit 3 with the other files still written; ``oh.compare`` is callable."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from offhighway.cli import main

DOC = Path(__file__).resolve().parents[2] / "docs" / "compare.md"
SHORT = ["--vehicle", "hydro", "--maneuver", "bump:x_bump=2", "--duration", "1.5", "--no-progress"]


def _one_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    return lines[0]


def test_dry_run_checks_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "cmp"
    assert main(["compare", *SHORT, "--model", "both", "--out", str(out), "--dry-run"]) == 0
    assert "nothing run" in capsys.readouterr().out
    assert not out.exists()


@pytest.mark.parametrize(
    "args, says",
    [
        (
            [
                "--vehicle",
                "hydro",
                "--variant",
                "hydro+front_suspension.strut.precharge_presure=3e6",
                "--maneuver",
                "moose",
            ],
            "did you mean 'front_suspension.strut.precharge_pressure'",
        ),
        (["--vehicle", "nope.toml", "--maneuver", "moose"], "no such vehicle file"),
        (["--vehicle", "hydro", "--maneuver", "tilt-table"], "stability-angle"),
        (["--vehicle", "hydro", "--maneuver", "moose:speed=-3"], "speed"),
        (["--vehicle", "hydro", "--maneuver", "moose", "--kpi", "roll.peek"], "did you mean 'roll.peak'"),
        (["--vehicle", "hydro"], "at least one --maneuver"),
        (["--maneuver", "moose"], "at least one --vehicle"),
        (["--vehicle", "hydro", "--maneuver", "moose", "--model", "xx"], "invalid choice"),
    ],
)
def test_bad_input_is_exit_2_with_one_line(args, says, capsys):
    assert main(["compare", *args, "--dry-run"]) == 2
    line = _one_line(capsys.readouterr().err)
    assert line.startswith("offhighway compare: error:") and says in line


def test_json_to_stdout(capsys):
    assert main(["compare", *SHORT, "--json"]) == 0
    cap = capsys.readouterr()
    doc = json.loads(cap.out)
    assert [(r["vehicle"], r["model"], r["status"]) for r in doc["rows"]] == [("hydro", "rt", "ok")]
    assert doc["rows"][0]["roll.peak_deg"] > 0
    assert "wrote" not in cap.err  # nothing written without --out


def test_out_writes_and_announces_every_file(tmp_path, capsys):
    out = tmp_path / "cmp"
    assert main(["compare", *SHORT, "--out", str(out), "--json", str(tmp_path / "t.json")]) == 0
    err = capsys.readouterr().err
    for name in ("kpis.csv", "kpis.json", "runs.mf4", "report.html"):
        assert (out / name).is_file() and f"wrote {out / name}" in err
    assert f"wrote {tmp_path / 't.json'}" in err
    assert json.loads((tmp_path / "t.json").read_text()) == json.loads((out / "kpis.json").read_text())


def test_a_model_failing_at_run_time_is_exit_3(tmp_path, capsys):
    """Explicit Euler at 50 ms over the bump: the front wheel leaves the K&C tables' range."""
    out = tmp_path / "cmp"
    rc = main(["compare", *SHORT, "--rt-method", "euler", "--rt-step", "0.05", "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 3, err
    assert "run failed: hydro | bump (x_bump=2) | rt" in err
    doc = json.loads((out / "kpis.json").read_text())
    assert doc["failed_runs"] == 1 and doc["rows"][0]["status"] == "failed" and doc["rows"][0]["error"]


def test_the_documented_ballast_command_is_one_valid_line(capsys, tmp_path, monkeypatch):
    """docs/compare.md's ballast command (both vehicles, rough ride and moose, both models) passes
    the dry run as written."""
    import shlex

    block = re.search(r"```sh\n(offhighway compare .*?)```", DOC.read_text(), re.S).group(1)
    argv = shlex.split(block.replace("\\\n", " "))
    assert argv[:2] == ["offhighway", "compare"] and "both" in argv and "iso5008-rough" in argv
    monkeypatch.chdir(tmp_path)
    assert main(argv[1:] + ["--dry-run"]) == 0, capsys.readouterr().err


def test_oh_compare_is_callable_after_the_cli_imported_the_package():
    import offhighway as oh
    import offhighway.cli.compare  # noqa: F401  (imports the compare package, binding it to oh.compare)

    assert callable(oh.compare) and oh.compare.compare is not None
    comp = oh.compare("hydro", "bump:x_bump=2", duration=1.0, progress=False)
    assert isinstance(comp, oh.compare.Comparison) and comp.runs[0].ok

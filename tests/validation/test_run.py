"""validate(): summary.json schema, exit-status logic, failing runs, the CLI."""

from __future__ import annotations

import json
import sys
import math

import pytest

import offhighway as oh
from offhighway.channels import VALIDATION_CHANNELS, standard_channels
from offhighway.validation import exit_status, validate
from offhighway.validation.run import EXIT_FAIL, EXIT_PASS, EXIT_RUN_FAILED, resolve_maneuvers
from offhighway.realtime import DEFAULT_METHOD

from .conftest import FAST_MANEUVERS

CHANNEL_KEYS = {"nrmse_pct", "peak_err_pct", "max_abs_err", "unit", "pass"}


def _strict_json(path):
    def bad(x):
        raise ValueError(f"non-standard JSON constant {x}")

    return json.loads(path.read_text(encoding="utf-8"), parse_constant=bad)


# ------------------------------------------------------------------ exit status logic (pure)


def _ch(ok):
    return {"nrmse_pct": 1.0, "peak_err_pct": 1.0, "max_abs_err": 0.1, "unit": "m", "pass": ok}


def test_exit_status_logic():
    assert exit_status({"a": {"status": "ok", "channels": {"x": _ch(True), "y": _ch(True)}}}) == EXIT_PASS == 0
    assert (
        exit_status(
            {"a": {"status": "ok", "channels": {"x": _ch(True)}}, "b": {"status": "ok", "channels": {"x": _ch(False)}}}
        )
        == EXIT_FAIL
        == 1
    )
    assert (
        exit_status({"a": {"status": "failed", "channels": {}}, "b": {"status": "ok", "channels": {"x": _ch(False)}}})
        == EXIT_RUN_FAILED
        == 3
    )


def test_resolve_maneuvers():
    assert resolve_maneuvers("all") == ["bump", "iso5008-smooth", "iso5008-rough", "moose", "comfort-bench"]
    assert resolve_maneuvers("moose,bump") == ["moose", "bump"]
    assert resolve_maneuvers(["bump", "all"])[0] == "bump" and len(resolve_maneuvers(["bump", "all"])) == 5
    with pytest.raises(oh.errors.InvalidValueError):
        resolve_maneuvers("moon-landing")


# ------------------------------------------------------------------ the fast end-to-end run


def test_summary_schema(fast_validation):
    s = _strict_json(fast_validation.summary_path)
    assert s["threshold_pct"] == 5.0 and isinstance(s["passed"], bool) and s["exit_status"] in (0, 1, 3)
    assert list(s["maneuvers"]) == list(FAST_MANEUVERS)
    units = standard_channels()
    for _name, m in s["maneuvers"].items():
        assert m["status"] == "ok", m.get("errors")
        assert set(m["cpu_s"]) == {"rt", "mb"} and m["cpu_s"]["rt"] > 0 and m["cpu_s"]["mb"] > 0
        assert m["speedup"] == pytest.approx(m["cpu_s"]["mb"] / m["cpu_s"]["rt"])
        assert m["sim_time_s"] == pytest.approx(m["duration_s"], abs=0.01)
        assert set(VALIDATION_CHANNELS) <= set(m["channels"])
        for ch, c in m["channels"].items():
            assert CHANNEL_KEYS <= set(c), ch
            assert isinstance(c["pass"], bool)
            if ch in units:
                assert c["unit"] == units[ch]
        assert m["failed_channels"] == [c for c, v in m["channels"].items() if not v["pass"]]
    seat = s["maneuvers"]["iso5008-smooth"]["channels"]
    assert {"iso2631.seat.aw_x", "iso2631.seat.aw_y", "iso2631.seat.aw_z", "iso2631.seat.a_v"} <= set(seat)
    assert seat["iso2631.seat.aw_z"]["unit"] == "m/s^2" and seat["iso2631.seat.aw_z"]["mb"] > 0
    assert "frequency_response" in s["maneuvers"]["comfort-bench"]
    assert "chassis.az" in s["maneuvers"]["comfort-bench"]["frequency_response"]
    # exit status consistent with the channels
    any_fail = any(not c["pass"] for m in s["maneuvers"].values() for c in m["channels"].values())
    assert s["exit_status"] == (1 if any_fail else 0) and s["passed"] == (not any_fail)
    # K&C and stability are present; no temporary files left behind
    assert set(s["kc"]["max_abs_diff"]) == {"left", "right"}
    assert s["stability"]["method"] == DEFAULT_METHOD and set(s["stability"]["maneuvers"]) == set(FAST_MANEUVERS)
    assert sorted(p.name for p in fast_validation.out_dir.iterdir()) == ["report.html", "summary.json"]


def test_stiffer_reference_shows_up_in_the_front_suspension(fast_validation):
    """A 40 % stiffer front strut in the reference: non-zero errors in the front travel on every
    maneuver, and the pass flag follows the threshold."""
    s = fast_validation.summary
    for m in s["maneuvers"].values():
        for ch in ("susp_fl.travel", "susp_fr.travel"):
            assert m["channels"][ch]["nrmse_pct"] > 0.1 and m["channels"][ch]["max_abs_err"] > 1e-5
    bench = s["maneuvers"]["comfort-bench"]["channels"]
    assert bench["susp_fl.travel"]["pass"] == (bench["susp_fl.travel"]["nrmse_pct"] <= 5.0)


def test_progress_lines(fast_validation):
    lines = fast_validation.progress_lines
    for name in FAST_MANEUVERS:
        assert any(name in ln and "rt done" in ln for ln in lines)
        assert any(name in ln and "mb done" in ln for ln in lines)


def test_identical_reference_passes_with_zero_error(tractor, tmp_path):
    val = validate(
        tractor, "bump", tmp_path, 5.0, duration=2.0, reference_model="rt", kc=False, stability=False, progress=False
    )
    m = val.summary["maneuvers"]["bump"]
    assert val.exit_status == 0 and val.passed
    for c in m["channels"].values():
        assert c["nrmse_pct"] == 0.0 and c["max_abs_err"] == 0.0 and c["pass"]


def test_a_failing_model_run_is_reported(tractor, tmp_path):
    # a step the reference model refuses (10^12 steps for the second): its run fails, the RT run is kept
    val = validate(
        tractor,
        ["bump"],
        tmp_path,
        duration=1.0,
        reference_model="rt",
        mb_options={"step": 1e-12},
        kc=False,
        stability=False,
        progress=False,
    )
    s = _strict_json(tmp_path / "summary.json")
    m = s["maneuvers"]["bump"]
    assert m["status"] == "failed" and "step" in m["errors"]["mb"]
    assert s["exit_status"] == 3 == val.exit_status
    html = (tmp_path / "report.html").read_text(encoding="utf-8")
    assert "reference model run failed" in html and "step" in html


def test_bad_arguments(tractor, tmp_path):
    with pytest.raises(oh.errors.InvalidValueError):
        validate(tractor, "bump", tmp_path, threshold=-1)
    with pytest.raises(oh.errors.InvalidValueError):
        validate(tractor, "bump", tmp_path, duration=0.0)
    for opts in (
        {"rt_options": {"step": -1.0}},
        {"mb_options": {"step": math.nan}},
        {"rt_options": {"method": "euler-ish"}},
    ):
        with pytest.raises(oh.errors.InvalidValueError):
            validate(tractor, "bump", tmp_path, **opts)
    assert list(tmp_path.iterdir()) == []  # refused before any work: nothing written
    a_file = tmp_path / "plain.txt"
    a_file.write_text("x")
    for where in (a_file, a_file / "sub"):
        with pytest.raises(oh.errors.InvalidValueError, match="cannot be written"):
            validate(tractor, "bump", where, progress=False)


# ------------------------------------------------------------------ the CLI


def stiff_rt(vehicle, maneuver, **options):
    """A stand-in reference model: the real-time model of the tractor with a doubled strut rate."""
    from offhighway.realtime import simulate_rt

    rate = float(vehicle.raw["front_suspension"]["spring"]["rate"])
    return simulate_rt(vehicle.with_changes({"front_suspension.spring.rate": 2 * rate}), maneuver, **options)


@pytest.mark.parametrize(
    "reference, threshold, status",
    [("offhighway.realtime:simulate_rt", "5", 0), ("tests.validation.test_run:stiff_rt", "0.5", 1)],
)
def test_cli_exit_status_and_table(monkeypatch, tmp_path, capsys, reference, threshold, status):
    sim = sys.modules["offhighway.simulate"]
    from offhighway.cli import main

    monkeypatch.setitem(sim.MODELS, "mb", reference)
    rc = main(
        [
            "validate",
            "--maneuver",
            "bump",
            "--duration",
            "6",
            "--no-kc",
            "--no-stability",
            "--threshold",
            threshold,
            "--out",
            str(tmp_path),
        ]
    )
    cap = capsys.readouterr()
    out = cap.out
    assert rc == status
    assert "susp_fl.travel" in out and "NRMSE %" in out and f"exit status {status}" in out
    assert f"wrote {tmp_path / 'report.html'}" in cap.err.splitlines()
    s = _strict_json(tmp_path / "summary.json")
    assert s["exit_status"] == status


def test_cli_rejects_bad_threshold(tmp_path, capsys):
    from offhighway.cli import main

    assert main(["validate", "--maneuver", "bump", "--threshold", "0", "--out", str(tmp_path)]) == 2
    assert "--threshold" in capsys.readouterr().err


@pytest.mark.parametrize(
    "args, where",
    [
        (["--rt-step", "-1"], "--rt-step"),
        (["--mb-step", "nan"], "--mb-step"),
        (["--duration", "0"], "--duration"),
        (["--duration", "1e9"], "--duration"),
        (["--maneuver", "bump,mooze"], "mooze"),
        (["--rt-method", "x"], "--rt-method"),
    ],
)
def test_cli_rejects_bad_arguments_before_any_work(tmp_path, capsys, args, where):
    from offhighway.cli import main

    out = tmp_path / "new"
    assert main(["validate", *args, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert where in err and "Traceback" not in err and len(err.strip().splitlines()) <= 3
    assert not out.exists()


def test_cli_comma_separated_and_repeated_maneuvers(monkeypatch, tmp_path):
    """``--maneuver bump,moose`` (as docs/validation.md says) and the repeated flag give the same list."""
    from offhighway.cli import build_parser

    p = build_parser()
    a = p.parse_args(["validate", "--maneuver", "bump,moose", "--out", str(tmp_path)])
    b = p.parse_args(["validate", "--maneuver", "bump", "--maneuver", "moose", "--out", str(tmp_path)])
    assert a.maneuver == b.maneuver == ["bump", "moose"]
    from offhighway.validation.run import resolve_maneuvers

    assert resolve_maneuvers(a.maneuver) == ["bump", "moose"]


def test_validation_outputs_are_a_consistent_pair(fast_validation, tmp_path, monkeypatch):
    """summary.json names report.html by digest and run id; an interruption between the two
    renames is detected by read_summary, a clean write is accepted."""
    import hashlib
    from offhighway import fileio
    from offhighway.validation.run import read_summary, write_outputs

    d = fast_validation.out_dir
    s = read_summary(d)
    html = (d / "report.html").read_bytes()
    assert s["report"]["sha256"] == hashlib.sha256(html).hexdigest()
    assert f"content='{s['run_id']}'".encode() in html
    # a second write of the same validation into a copy, stopped after the report's rename
    import shutil

    shutil.copytree(d, tmp_path / "v")
    real = fileio.os.replace
    calls = []

    def stop_after_first(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(src, dst)

    monkeypatch.setattr(fileio.os, "replace", stop_after_first)
    with pytest.raises(KeyboardInterrupt):
        write_outputs(fast_validation, tmp_path / "v")
    monkeypatch.setattr(fileio.os, "replace", real)
    assert sorted(p.name for p in (tmp_path / "v").iterdir()) == ["report.html", "summary.json"]
    with pytest.raises(oh.errors.FileFormatError, match="another run"):
        read_summary(tmp_path / "v")
    write_outputs(fast_validation, tmp_path / "v")
    assert read_summary(tmp_path / "v")["run_id"] != s["run_id"]


# ------------------------------------------------------------------ the real multibody model


@pytest.mark.slow
def test_real_multibody_quick(tractor, tmp_path):
    """RT against the Exudyn model on the shortened bump and comfort bench (a failing MB run is reported)."""
    val = validate(tractor, ["bump", "comfort-bench"], tmp_path, quick=True, kc=False, stability=False, progress=False)
    s = _strict_json(tmp_path / "summary.json")
    assert s["models"]["mb"]["model"] == "mb"
    for _name, m in s["maneuvers"].items():
        if m["status"] == "ok":
            assert m["speedup"] > 1.0  # the RT model is the faster one
            assert set(VALIDATION_CHANNELS) <= set(m["channels"])
            assert all(math.isfinite(c["max_abs_err"]) for c in m["channels"].values())
        else:
            assert m["errors"]
    assert val.exit_status == exit_status(s["maneuvers"])

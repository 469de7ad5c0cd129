"""Validation against a measurement: the time offset is recovered, the metrics agree with the direct
comparison within what the sensor noise allows, bad input is refused in one typed line.

The measurements are made here, from real-time model runs, with the shipped generator
(``examples/make_synthetic_measurement.py``: logger names and units, opposite roll sign, two groups
at 200 and 100 Hz, seeded noise, a known clock offset), so the truth is known exactly; the
shipped synthetic file (from a multibody run) is checked the same way against its own truth.
"""

from __future__ import annotations

import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest

import offhighway as oh
from offhighway.cli import main
from offhighway.errors import FileFormatError, InvalidValueError
from offhighway.result import Result
from offhighway.validation import (
    align,
    channel_metrics,
    estimate_offset,
    read_measurement,
    read_summary,
    validate_measured,
)

from ..helpers.browser import NO_CHROMIUM, check_renders, chromium

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "src" / "offhighway" / "data" / "measurements"
SHIPPED, SHIPPED_MAP, SHIPPED_TRUTH = (
    DATA / "synthetic_bump.mf4",
    DATA / "synthetic_bump.map.toml",
    DATA / "synthetic_bump_truth.mf4",
)


def _generator():
    spec = importlib.util.spec_from_file_location(
        "make_synthetic_measurement", ROOT / "examples" / "make_synthetic_measurement.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


MK = _generator()
#: the logger's sample period of the channels the offset is estimated from (IMU group) [s]
DT_LOG = 1.0 / MK.GROUPS["IMU"]


def noise_si(channel: str) -> float:
    """The generator's noise standard deviation of ``channel``, in SI."""
    _g, _n, _u, factor, _s, sd = MK.CHANNELS[channel]
    return sd / factor


def write_measurement(folder: Path, truth: Result, offset_s: float, seed: int = 7) -> tuple[Path, Path]:
    folder.mkdir(parents=True, exist_ok=True)
    meta = {"synthetic": True, "source_model": "rt", "maneuver": "bump", "offset_s": offset_s}
    (folder / "m.mf4").write_bytes(MK.mdf_file(MK.logged(truth, seed, offset_s=offset_s), meta))
    (folder / "m.map.toml").write_text(MK.channel_map_text())
    return folder / "m.mf4", folder / "m.map.toml"


@pytest.fixture(scope="module")
def truth_same(tractor):
    """The tractor's bump run, RK4 at 1 ms (2 ms output): the 'vehicle' behind the measurement."""
    return oh.simulate(tractor, "bump", model="rt", method="rk4", step=1e-3)


@pytest.fixture(scope="module")
def truth_stiff(stiff_tractor):
    """The same run of a tractor with a 40 % stiffer front spring: a model that differs in a known place."""
    return oh.simulate(stiff_tractor, "bump", model="rt", method="rk4", step=1e-3)


# ----------------------------------------------------------------------------- the offset
@pytest.mark.parametrize("offset_s", [0.137, -0.25])
def test_the_injected_offset_is_recovered(tractor, truth_same, tmp_path, offset_s):
    f, m = write_measurement(tmp_path, truth_same, offset_s)
    # against the run the measurement was made from: within a twentieth of the logger's sample period
    exact = estimate_offset(truth_same, read_measurement(f, m))
    assert abs(exact.offset_s - offset_s) < 0.05 * DT_LOG, exact.offset_s
    # against the model (RT, RK3 at 10 ms; the 'vehicle' ran RK4 at 1 ms, a model difference of its
    # own of a fraction of a millisecond): within a fifth of the sample period
    val = validate_measured(tractor, "bump", f, tmp_path, channel_map=m, progress=False, write=False)
    al = val.alignment
    assert abs(al.offset_s - offset_s) < 0.2 * DT_LOG, al.offset_s
    assert al.peak_correlation > 0.9 and "chassis.roll" in al.channels
    # the roll's sign convention was undone by the map: it correlates positively
    assert al.channel_correlation["chassis.roll"] > 0.9
    assert val.summary["alignment"]["offset_s"] == al.offset_s


def test_alignment_on_a_known_signal_and_its_window():
    t = np.arange(0, 6, 0.01)
    pulse = lambda tt: np.exp(-(((tt - 2.0) / 0.15) ** 2))  # noqa: E731
    model = Result(
        t,
        {"chassis.az": pulse(t), "chassis.roll": 1e-2 * pulse(t - 0.3)},
        {"chassis.az": "m/s^2", "chassis.roll": "rad"},
    )
    tm = np.arange(0, 6, 0.004)
    for tau in (0.0, 0.0123, -0.6071):
        meas = Result(tm, {"chassis.az": pulse(tm - tau), "chassis.roll": 1e-2 * pulse(tm - tau - 0.3)}, model.units)
        al = estimate_offset(model, meas, max_offset=1.0)
        assert abs(al.offset_s - tau) < 0.1 * 0.004, (tau, al.offset_s)
    with pytest.raises(InvalidValueError, match="edge of the"):
        estimate_offset(model, meas, max_offset=0.3)
    with pytest.raises(InvalidValueError, match="align_channels"):
        estimate_offset(model, meas, channels=["chassis.pitch"])


# ----------------------------------------------------------------------------- the metrics
def direct_metrics(model: Result, truth: Result, names):
    t, al = align(model, truth, names)
    return {c: channel_metrics(t, *al[c], c, truth.units[c]) for c in names}, t, al


def noise_tolerance_pct(channel: str, direct, truth_range: float, offset_err: float, ref_rate_rms: float) -> float:
    """How far the NRMSE against the noisy, re-aligned measurement may be from the direct one:
    RMS(e + n) is within RMS(n) <= sigma of RMS(e) (the comparison's filter only lowers the noise),
    the alignment error d moves e by about d * RMS(dy/dt), and the noisy range is within 8 sigma of
    the clean one (4 sigma at either end)."""
    sigma = noise_si(channel)
    return 100 * (sigma + offset_err * ref_rate_rms) / truth_range + direct.nrmse_pct * 8 * sigma / truth_range


@pytest.mark.parametrize("which", ["same", "stiff"])
def test_metrics_agree_with_the_direct_comparison_within_the_noise(tractor, truth_same, truth_stiff, tmp_path, which):
    truth = truth_same if which == "same" else truth_stiff
    offset = 0.137
    f, m = write_measurement(tmp_path, truth, offset)
    val = validate_measured(tractor, "bump", f, tmp_path, channel_map=m, progress=False, write=False)
    mv = val.maneuvers[0]
    model = mv.results["rt"]
    names = list(MK.CHANNELS)
    direct, t, al = direct_metrics(model, truth, names)
    err = abs(val.alignment.offset_s - offset)
    got = {x.name: x for x in mv.metrics}
    assert sorted(got) == sorted(names)
    for c in names:
        ref = al[c][1]
        rate_rms = float(np.sqrt(np.mean(np.gradient(ref, t) ** 2)))
        tol = noise_tolerance_pct(c, direct[c], direct[c].ref_range, err, rate_rms)
        assert abs(got[c].nrmse_pct - direct[c].nrmse_pct) <= tol, (c, got[c].nrmse_pct, direct[c].nrmse_pct, tol)
        assert got[c].unit == truth.units[c]


# ----------------------------------------------------------------------------- the shipped file
@pytest.fixture(scope="module")
def shipped_run(tmp_path_factory):
    """``offhighway validate --reference`` of the shipped synthetic file: (exit status, folder, stdout JSON)."""
    out = tmp_path_factory.mktemp("shipped") / "v"
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = main(
            [
                "validate",
                "--reference",
                str(SHIPPED),
                "--channel-map",
                str(SHIPPED_MAP),
                "--maneuver",
                "bump",
                "--json",
                "--out",
                str(out),
            ]
        )
    return rc, out, json.loads(buf.getvalue())


def test_the_shipped_synthetic_measurement(tractor, shipped_run):
    assert SHIPPED.stat().st_size < 300_000 and SHIPPED_TRUTH.stat().st_size < 300_000
    meas = read_measurement(SHIPPED, SHIPPED_MAP)
    assert meas.meta["synthetic"] is True and meas.meta["file_meta"]["offset_s"] == MK.OFFSET_S
    assert {c["group"] for c in meas.meta["channels"].values()} == {0, 1}
    truth = Result.from_mdf(SHIPPED_TRUTH)
    assert truth.meta["synthetic"] is True
    rc, _out, s = shipped_run
    # every channel within the 5 % threshold (docs/validation.md: the RT model against this
    # multibody-made measurement), so the command's status is 0
    assert rc == 0 and s["kind"] == "measurement" and s["reference"]["synthetic"] is True
    import hashlib

    assert s["reference"]["sha256"] == meas.meta["sha256"] == hashlib.sha256(SHIPPED.read_bytes()).hexdigest()
    # the RT model against a multibody 'vehicle': the offset within a fifth of a sample
    offset = s["alignment"]["offset_s"]
    assert abs(offset - MK.OFFSET_S) < 0.2 * DT_LOG
    # the metrics against the direct comparison with the noise-free run (the same RT run as the CLI's)
    model = oh.simulate(tractor, "bump", model="rt", duration=s["sim_duration_s"])
    direct, t, al = direct_metrics(model, truth, list(MK.CHANNELS))
    channels = s["maneuvers"]["bump:rt"]["channels"]
    assert sorted(channels) == sorted(MK.CHANNELS)
    for c, m in channels.items():
        rate_rms = float(np.sqrt(np.mean(np.gradient(al[c][1], t) ** 2)))
        tol = noise_tolerance_pct(c, direct[c], direct[c].ref_range, abs(offset - MK.OFFSET_S), rate_rms)
        assert abs(m["nrmse_pct"] - direct[c].nrmse_pct) <= tol, (c, m["nrmse_pct"], direct[c].nrmse_pct, tol)


def test_the_measurement_report(shipped_run):
    """The same writer pair as the model-against-model validation, self-contained, with the measurement."""
    _rc, out, s = shipped_run
    summary = read_summary(out)
    assert summary["run_id"] == s["run_id"]
    html = (out / "report.html").read_text()
    assert "SYNTHETIC" in html and "Time alignment" in html and f"{s['alignment']['offset_s'] * 1e3:+.2f} ms" in html
    assert "IMU_Roll" in html and "http://" not in html and "https://" not in html and "<script src" not in html
    # the error bars, the correlation curve, the overlays
    assert html.count("data:image/png;base64,") == 3


@pytest.mark.skipif(chromium() is None, reason=NO_CHROMIUM)
def test_the_measurement_report_renders(shipped_run, tmp_path):
    check_renders(shipped_run[1] / "report.html", tmp_path, 3, min_non_white=0.05)


@pytest.mark.slow
def test_both_models(tractor, tmp_path):
    val = validate_measured(
        tractor, "bump", SHIPPED, tmp_path, channel_map=SHIPPED_MAP, models="both", duration=6.0, progress=False
    )
    assert sorted(val.summary["maneuvers"]) == ["bump:mb", "bump:rt"]
    assert val.summary["maneuvers"]["bump:mb"]["status"] == "ok"


# ----------------------------------------------------------------------------- bad input
def test_library_refusals(tractor, truth_same, tmp_path):
    f, m = write_measurement(tmp_path, truth_same, 0.1)
    for kwargs, field in (
        ({"maneuver": "all"}, "maneuver"),
        ({"maneuver": "bump,moose"}, "maneuver"),
        ({"models": ("rt", "xx")}, "models"),
        ({"threshold": math.nan}, "threshold"),
        ({"offset": math.inf}, "offset"),
    ):
        args = {"maneuver": "bump", **kwargs}
        with pytest.raises(InvalidValueError) as info:
            validate_measured(
                tractor, args.pop("maneuver"), f, tmp_path, channel_map=m, progress=False, write=False, **args
            )
        assert field in str(info.value)
    bad = tmp_path / "bad.toml"
    bad.write_text('[channels]\n"chassis.roll" = { name = "NoSuchChannel" }\n')
    with pytest.raises(FileFormatError) as info:
        validate_measured(tractor, "bump", f, tmp_path, channel_map=bad, progress=False, write=False)
    assert str(bad) in str(info.value) and "NoSuchChannel" in str(info.value) and str(f) in str(info.value)


def _one_line(rc, err, *words):
    assert rc == 2, err
    lines = [x for x in err.strip().splitlines() if x.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    for w in words:
        assert w in err, (w, err)


@pytest.mark.parametrize(
    "extra, words",
    [
        (["--maneuver", "all"], ["--reference", "one --maneuver"]),
        (["--maneuver", "bump,moose"], ["--reference", "one --maneuver"]),
        ([], ["--reference", "one --maneuver"]),
        (["--maneuver", "bump", "--quick"], ["--quick"]),
        (["--maneuver", "bump", "--no-kc"], ["--no-kc", "not with --reference"]),
        (["--maneuver", "bump", "--no-stability"], ["--no-stability", "not with --reference"]),
        (["--maneuver", "bump", "--model", "xx"], ["--model"]),
        (["--maneuver", "bump", "--max-offset", "-1"], ["--max-offset"]),
    ],
)
def test_cli_refuses_bad_combinations(extra, words, tmp_path, capsys):
    rc = main(["validate", "--reference", str(SHIPPED), "--out", str(tmp_path / "v"), *extra, "--dry-run"])
    _one_line(rc, capsys.readouterr().err, *words)


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--reference", "nope.mf4", "--maneuver", "bump"], ["--reference", "no such measurement"]),
        (["--reference", str(ROOT / "pyproject.toml"), "--maneuver", "bump"], ["--reference", "unknown format"]),
        (["--channel-map", str(SHIPPED_MAP), "--maneuver", "bump"], ["--channel-map", "only with --reference"]),
        (["--model", "mb"], ["--model", "only with --reference"]),
        (
            ["--reference", str(SHIPPED), "--channel-map", str(SHIPPED), "--maneuver", "bump"],
            ["--channel-map", "format"],
        ),
    ],
)
def test_cli_refuses_bad_files(argv, words, tmp_path, capsys):
    rc = main(["validate", *argv, "--out", str(tmp_path / "v")])
    _one_line(rc, capsys.readouterr().err, *words)
    assert not (tmp_path / "v").exists()


def test_cli_a_bad_map_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('[channels]\n"chassis.roll" = { name = "IMU_Roll", unit = "furlong" }\n')
    rc = main(
        [
            "validate",
            "--reference",
            str(SHIPPED),
            "--channel-map",
            str(bad),
            "--maneuver",
            "bump",
            "--out",
            str(tmp_path / "w"),
        ]
    )
    _one_line(rc, capsys.readouterr().err, str(bad), 'channels."chassis.roll".unit', "furlong")
    assert not (tmp_path / "w").exists()

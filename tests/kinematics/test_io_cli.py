"""Table files round-trip; the CLI writes tables and plots; a second solver compares on the same grid."""

from __future__ import annotations

import json

import numpy as np
import pytest

from offhighway.cli import main
from offhighway.errors import FileFormatError
from offhighway.kinematics import HardpointSolver, KCTables, compare, kc_tables, read_kc


@pytest.fixture(scope="module")
def small_kc(tractor):
    return kc_tables(tractor, travel=(-0.05, 0.05, 9), rack=(-0.12, 0.12, 5))


@pytest.mark.parametrize("suffix", [".npz", ".csv"])
def test_round_trip(small_kc, tmp_path, suffix):
    path = small_kc.write(tmp_path / f"kc{suffix}")
    back = KCTables.read(path)
    np.testing.assert_array_equal(back.travel, small_kc.travel)
    np.testing.assert_array_equal(back.rack, small_kc.rack)
    for side in ("left", "right"):
        for q in small_kc.quantities:
            np.testing.assert_array_equal(back.get(side, q), small_kc.get(side, q))
    for c in small_kc.curves:
        np.testing.assert_array_equal(back.curve(c), small_kc.curve(c))
    assert back.meta["suspension_type"] == "double_wishbone"
    assert [p.name for p in tmp_path.iterdir()] == [f"kc{suffix}"]  # no temporary left over


def test_bad_files(tmp_path):
    with pytest.raises(FileFormatError):
        read_kc(tmp_path / "missing.npz")
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip")
    with pytest.raises(FileFormatError, match="npz"):
        read_kc(bad)
    csv = tmp_path / "bad.csv"
    csv.write_text("side,travel\n")
    with pytest.raises(FileFormatError, match="line 1"):
        read_kc(csv)


def test_cli_writes_tables_and_plots(tmp_path, capsys):
    out = tmp_path / "kc"
    rc = main(["kc", "--out", str(out), "--travel=-0.05:0.05:5", "--rack=-0.1:0.1:3", "--json"])
    assert rc == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["grid"]["travel_m"] == [-0.05, 0.05] and doc["grid"]["travel_points"] == 5
    assert 0.85 < doc["design"]["motion_ratio"] < 0.95  # the strut on the spindle
    kc = read_kc(out / "kc_tables.npz")
    assert kc.get("left", "toe").shape == (5, 3)
    for q in ("toe", "camber", "caster", "wc_dx", "wc_dy", "damper_length", "damper_rate"):
        png = out / f"kc_{q}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (out / "kc_curves.png").is_file()


def test_cli_bad_range(tmp_path, capsys):
    assert main(["kc", "--out", str(tmp_path), "--travel", "0.05:x:5"]) == 2
    assert "--travel" in capsys.readouterr().err


class _Shifted(HardpointSolver):
    """A stand-in second solver: the hardpoint poses with the wheel centre moved 0.1 mm."""

    name = "shifted"

    def poses(self, vehicle, side, travel, rack):
        p = super().poses(vehicle, side, travel, rack)
        p.origin = p.origin + np.array([1e-4, 0.0, 0.0])
        return p


def test_second_solver_on_the_same_grid(tractor, small_kc):
    other = kc_tables(tractor, travel=(-0.05, 0.05, 9), rack=(-0.12, 0.12, 5), solver=_Shifted())
    diff = compare(small_kc, other)
    assert diff["left"]["wc_dx"] == pytest.approx(1e-4, abs=1e-12)
    assert diff["left"]["camber"] < 1e-12 and diff["right"]["damper_length"] == 0.0
    with pytest.raises(ValueError):
        compare(small_kc, kc_tables(tractor, travel=(-0.05, 0.05, 5), rack=(-0.12, 0.12, 5)))

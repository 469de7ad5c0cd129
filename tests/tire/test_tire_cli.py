"""``offhighway tire show`` / ``tire curves``."""

from __future__ import annotations

import json

from offhighway.cli import main

from .helpers import FEDA, FRONT, ref_tir


def test_show_text_and_json(tmp_path, capsys):
    assert main(["tire", "show", str(ref_tir(FEDA))]) == 0
    out = capsys.readouterr().out
    assert "validity ranges" in out and "FITTYP" not in out and "GOODYEAR" in out and "FZ" in out
    target = tmp_path / "t.json"
    assert main(["tire", "show", str(FRONT), "--json", str(target)]) == 0
    doc = json.loads(target.read_text())
    assert doc["vertical"]["FNOMIN"] == 13500 and doc["ranges"]["ALPMAX"] == 0.6
    assert doc["coefficients"]["LATERAL_COEFFICIENTS"]["PKY1"] < 0


def test_curves_writes_png_atomically(tmp_path):
    out = tmp_path / "sub" / "fig.png"
    assert main(["tire", "curves", str(FRONT), "--out", str(out), "--loads", "0.5", "1", "--cambers", "0", "3"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in out.parent.iterdir()] == ["fig.png"]  # no temporary left behind


def test_bad_file_is_a_clean_error(tmp_path, capsys):
    bad = tmp_path / "bad.tir"
    bad.write_text("[VERTICAL]\nFNOMIN = 4x\n")
    assert main(["tire", "show", str(bad)]) == 2
    assert "line 2" in capsys.readouterr().err

"""``offhighway vehicle show`` and ``--version`` as a user runs them."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

import offhighway as oh
from offhighway.cli import main

INPUT_NAMES = [
    "m_sp",
    "m_wheel_f",
    "m_wheel_r",
    "m_strut_f",
    "m_strut_r",
    "m_axle",
    "m_wishbone_up",
    "m_wishbone_low",
    "m_steer_link",
    "m_steer_cyl",
    "w",
    "w_f",
    "x_axle_CoG",
    "perc_sprung",
    "g",
    "R_w_f",
    "R_w_r",
    "k_z_tire_f",
    "k_z_tire_r",
]
EQ_NAMES = ["Fz_susp_f", "Fz_susp_r", "Fz_tire_f", "R_w_load_f", "R_w_load_r", "Fz_susp_f_corner", "Fz_susp_r_corner"]


def run(*args):
    return subprocess.run([sys.executable, "-m", "offhighway", *args], capture_output=True, text=True, timeout=120)


def test_version():
    r = run("--version")
    assert r.returncode == 0 and oh.__version__ in r.stdout


def test_vehicle_show_json_has_the_nomenclature():
    r = run("vehicle", "show", "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    for name in INPUT_NAMES:
        assert name in doc["inputs"], name
    for name in EQ_NAMES:
        assert name in doc["equilibrium"] and f"{name}_simple" in doc["equilibrium"]
    assert len(doc["sprung"]["cog"]) == 3 and len(doc["sprung"]["inertia"]) == 3
    # consistent with the library call it wraps
    eq = oh.equilibrium(oh.load_vehicle())
    assert doc["equilibrium"]["Fz_tire_f"] == pytest.approx(eq.refined["Fz_tire_f"])
    # the study's names: axle loads (3.1, 3.10), per tyre (3.3, 3.12); ours under their own names
    e = doc["equilibrium"]
    assert e["Fz_susp_f_simple"] == pytest.approx(15090.14, abs=0.01)
    assert e["Fz_susp_f_corner_simple"] == pytest.approx(e["Fz_susp_f_simple"] / 2)
    assert e["Fz_susp_f"] == pytest.approx(2 * e["Fz_susp_f_corner"])
    assert "Fz_tire_r_simple" in e and "Fz_tire_r_refined" in e and "Fz_tire_r" not in e
    assert doc["equations"]["Fz_susp_f"].startswith("eq 3.10") and doc["equations"]["Fz_tire_f_simple"].startswith(
        "eq 3.3"
    )
    assert doc["inputs"]["x_axle_CoG"] == pytest.approx(0.05)
    assert doc["lumping"]["m_lump"] == pytest.approx(doc["lumping"]["m_lump_study"] + doc["inputs"]["m_steer_cyl"])


def test_vehicle_show_writes_json_file(tmp_path, capsys):
    out = tmp_path / "sub" / "eq.json"
    assert main(["vehicle", "show", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["inputs"]["m_sp"] == 4490.0
    assert not [p for p in out.parent.iterdir() if p.name.endswith(".tmp")]  # atomic: no leftovers


def test_vehicle_show_text():
    r = run("vehicle", "show")
    assert r.returncode == 0 and "Fz_tire_f" in r.stdout
    row = next(line for line in r.stdout.splitlines() if line.split()[:1] == ["Fz_susp_f"])
    assert "20060.3" in row and "3.10" in row and "15090.1" in row and "3.1" in row


def test_bad_vehicle_file_gives_clean_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[masses]\nm_sp = 1.0\n")
    r = run("vehicle", "show", "--vehicle", str(bad))
    assert r.returncode == 2
    assert "bad.toml" in r.stderr and "Traceback" not in r.stderr


def test_outputs_get_normal_permissions(tmp_path):
    import os
    import stat
    from offhighway.fileio import atomic_write_text

    p = atomic_write_text(tmp_path / "a.txt", "x")
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(p.stat().st_mode) == 0o666 & ~umask

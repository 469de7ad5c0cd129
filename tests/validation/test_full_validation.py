"""The documented result of the full validation: RT against the Exudyn model on every maneuver passes.

``docs/validation.md`` ("Findings on the default tractor") states: *PASS: every channel of every
maneuver within 5 %, exit status 0* for ``offhighway validate --maneuver all`` on the bundled tractor.
This is the test of that sentence.  It runs both models over the full maneuvers (several minutes of
CPU on the project's 2-core machine), so it is marked ``slow`` (``make test`` runs it,
``make test-fast`` skips it).
"""

from __future__ import annotations

import json

import pytest

from offhighway.validation import MANEUVERS, validate


@pytest.mark.slow
def test_full_validation_passes_as_documented(tmp_path):
    val = validate(None, "all", tmp_path, progress=False)
    s = json.loads((tmp_path / "summary.json").read_text())
    ran = s["maneuvers"]
    # every maneuver of "all" ran, in both models, and was compared
    assert set(ran) == set(MANEUVERS), sorted(ran)
    not_ok = {name: m.get("errors") for name, m in ran.items() if m["status"] != "ok"}
    assert not not_ok, not_ok
    for name, m in ran.items():
        assert m["channels"], name  # something was compared
    failed = {
        name: {ch: round(c["nrmse_pct"], 2) for ch, c in m["channels"].items() if not c["pass"]}
        for name, m in ran.items()
        if m["failed_channels"]
    }
    assert not failed, failed
    assert val.passed and val.exit_status == 0

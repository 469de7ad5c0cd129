"""Shared test fixtures: paths to the bundled data and the third-party reference files."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "src" / "offhighway" / "data"
REFERENCE = ROOT.parent / "shared" / "reference"


@pytest.fixture
def data_dir() -> Path:
    return DATA


@pytest.fixture
def reference_dir() -> Path:
    if not REFERENCE.is_dir():
        pytest.skip(f"third-party reference files not found at {REFERENCE}")
    return REFERENCE

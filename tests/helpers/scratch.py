"""Writing test inputs into a scratch folder (text as UTF-8, or raw bytes)."""

from __future__ import annotations

from pathlib import Path


def write_input(folder: Path, text: str | bytes, name: str) -> Path:
    """``folder/name`` holding ``text`` (a str is written as UTF-8, bytes as they are)."""
    p = folder / name
    if isinstance(text, bytes):
        p.write_bytes(text)
    else:
        p.write_text(text, encoding="utf-8")
    return p

"""What produced a result: the vehicle (name, file, digests of its data and of its tyre files).

:func:`vehicle_provenance` is what both models put into a result's ``meta["vehicle"]``, so two
results can be told apart by what they ran, not by their file names:

* ``name``, ``source``: the vehicle's name and where it came from (a file path, or ``"BASE
  (variant)"`` for a vehicle derived in memory);
* ``data_sha256``: the SHA-256 of the vehicle's file data as canonical JSON (sorted keys): it
  follows the data, not the file's formatting or comments (a variant made in memory has one too);
* ``file_sha256``: the SHA-256 of the vehicle file's bytes, when ``source`` is a readable file;
* ``tires``: per axle the tyre file's path and SHA-256;
* ``added_masses``: the names of the masses added to the sprung body.

File digests are kept per (path, size, modification time): a study's thousands of runs read
each file once.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any

#: (path, size, mtime_ns) -> SHA-256 of the file's bytes
_FILE_DIGESTS: dict[tuple[str, int, int], str] = {}
#: at most this many file digests are kept
MAX_DIGESTS = 256


def file_sha256(path: str | os.PathLike[str]) -> str | None:
    """The SHA-256 of the regular file ``path``'s bytes, or None if it is not one."""
    try:
        p = Path(path)
        st = os.stat(p)
    except (OSError, TypeError, ValueError):
        return None
    if not p.is_file():
        return None
    key = (str(p.resolve()), st.st_size, st.st_mtime_ns)
    hit = _FILE_DIGESTS.get(key)
    if hit is None:
        h = hashlib.sha256()
        with open(p, "rb") as f:
            for chunk in iter(lambda: f.read(1 << 20), b""):
                h.update(chunk)
        hit = h.hexdigest()
        if len(_FILE_DIGESTS) >= MAX_DIGESTS:
            _FILE_DIGESTS.pop(next(iter(_FILE_DIGESTS)))
        _FILE_DIGESTS[key] = hit
    return hit


def data_sha256(raw: Any) -> str:
    """The SHA-256 of a vehicle's file data as canonical JSON (sorted keys, values as written)."""
    text = json.dumps(raw, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def vehicle_provenance(vehicle: Any) -> dict[str, Any]:
    """The JSON-ready provenance of ``vehicle`` (see the module doc)."""
    tires = {}
    for axle, path in dict(getattr(vehicle, "tire_files", {}) or {}).items():
        tires[axle] = {"path": str(path), "sha256": file_sha256(path)}
    source = str(getattr(vehicle, "source", ""))
    return {
        "name": str(getattr(vehicle, "name", "")),
        "source": source,
        "data_sha256": data_sha256(dict(getattr(vehicle, "raw", {}) or {})),
        "file_sha256": file_sha256(source) if source else None,
        "tires": tires,
        "added_masses": [m.name for m in getattr(vehicle, "added_masses", ()) or ()],
    }


def run_provenance(vehicle: Any, maneuver: Any) -> dict[str, Any]:
    """``meta`` entries both models add to a result: ``vehicle`` (:func:`vehicle_provenance`),
    ``maneuver_spec`` (the maneuver's own JSON-ready description, every option it was built with)
    and ``version`` (the package's)."""
    from .._version import __version__

    spec = maneuver.to_dict() if hasattr(maneuver, "to_dict") else {"name": str(getattr(maneuver, "name", ""))}
    return {
        "vehicle": vehicle_provenance(vehicle),
        "maneuver_spec": json.loads(json.dumps(spec, default=_plain)),
        "version": __version__,
    }


def _plain(value: Any) -> Any:
    """JSON for the numpy values a maneuver's description may hold."""
    tolist = getattr(value, "tolist", None)
    return tolist() if callable(tolist) else str(value)

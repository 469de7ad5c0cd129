"""ISO 5008 tractor ride-vibration test tracks: smooth (100 m) and rough (35 m).

The standard's ordinates are licensed by ISO and are NOT bundled.  Two choices:

* ``iso5008("smooth"|"rough")`` -- a SYNTHETIC STAND-IN, labelled so in its name
  (``iso5008-smooth-SYNTHETIC``) and metadata (``synthetic: True``): a seeded
  ISO 8608 (w = 2) two-track profile of the standard track's length, sampled
  every 0.08 m, band 0.1 ... 6.25 cycles/m (wavelengths 10 m ... 0.16 m), with a 0.5 m level lead-in and lead-out, left and right tracks
  uncorrelated (gamma = 0, like two separately specified ordinate lists).  Its
  level, Gd(n0), is an engineering choice meant to be of the order of published
  spectral analyses of the tracks (smooth: Gd(n0) = 512e-6 m^3, the ISO 8608 class
  C/D boundary; rough: 4096e-6 m^3, class E); we could not check it against the licensed ordinates; see
  docs/roads-maneuvers-comfort.md.  Use it to exercise models, never to report
  ISO 5008 results.
* ``iso5008(kind, ordinates="my_track.csv")`` -- the user's own ordinate table
  (CSV or Adams RDF, see :func:`load_ordinates`), labelled ``synthetic: False``.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import FileFormatError, InvalidValueError, UnitError
from ..units import LENGTH, parse_unit
from .base import MAX_ABS_M, read_road_text
from .iso8608 import _spectrum
from .tracks import TrackRoad

#: per track: length [m], default test speed [m/s], synthetic Gd(n0) [m^3], seed
TRACKS: dict[str, dict[str, Any]] = {
    "smooth": {"length": 100.0, "speed_kmh": 12.0, "Gd_n0": 512e-6, "seed": 5008_1},
    "rough": {"length": 35.0, "speed_kmh": 5.0, "Gd_n0": 4096e-6, "seed": 5008_2},
}
SPACING = 0.08  #: ordinate spacing of the synthetic tracks [m]
N_MIN = 0.1  #: lowest roughness spatial frequency of the synthetic tracks [cycles/m]


def _check_kind(kind: object) -> str:
    k = str(kind).lower().replace("iso5008-", "")
    if k not in TRACKS:
        raise InvalidValueError("iso5008()", "track", kind, "must be 'smooth' or 'rough'")
    return k


def synthetic_profile(
    kind: str,
) -> tuple[NDArray[np.floating[Any]], NDArray[np.floating[Any]], NDArray[np.floating[Any]]]:
    """(x [m], z_left [m], z_right [m]) of the synthetic stand-in of ``kind``."""
    k = _check_kind(kind)
    spec = TRACKS[k]
    L = spec["length"]
    N = int(round(L / SPACING))
    dx = L / N
    rng = np.random.default_rng(spec["seed"])
    out = []
    for _ in range(2):
        s, _n = _spectrum(N, dx, spec["Gd_n0"], N_MIN, 6.25, 2.0, rng)
        z = np.fft.irfft(s, n=N) * N
        out.append(np.append(z, z[0]))
    x = np.arange(N + 1) * dx
    taper = np.clip(np.minimum(x, L - x) / 0.5, 0.0, 1.0)  # level 0.5 m at both ends
    zl, zr = (z * taper for z in out)
    # put the lowest ordinate at 0 (tracks are built up from a base)
    base = min(zl.min(), zr.min())
    return x, zl - base * taper, zr - base * taper


def iso5008(
    track: str = "smooth",
    vehicle: Any = None,
    track_width: float | None = None,
    ordinates: str | Path | None = None,
    extension: str = "flat",
    x0: float = 0.0,
) -> TrackRoad:
    """ISO 5008 track ``"smooth"`` (100 m) or ``"rough"`` (35 m) as a :class:`TrackRoad`.

    ``track_width`` [m]: spacing of the left and right tracks, default the vehicle's
    rear track (the heavier axle; the standard sets the tracks to the tractor's wheel
    track), else 1.9 m.  ``ordinates``: a CSV/RDF file of the real ordinates (see
    :func:`load_ordinates`); without it the synthetic stand-in is used.  ``x0`` [m]:
    station of the track's start.  Outside the track the ground is flat (policy
    ``"flat"``, at the mean height of the track ends).
    """
    k = _check_kind(track)
    if track_width is None:
        track_width = float(vehicle.geometry["track_r"]) if vehicle is not None else 1.9
    if ordinates is None:
        x, zl, zr = synthetic_profile(k)
        name = f"iso5008-{k}-SYNTHETIC"
        meta = {
            "standard": "ISO 5008 (synthetic stand-in, NOT the standard's ordinates)",
            "synthetic": True,
            "track": k,
            "Gd_n0": TRACKS[k]["Gd_n0"],
            "spacing": SPACING,
            "seed": TRACKS[k]["seed"],
            "default_speed": TRACKS[k]["speed_kmh"] / 3.6,
        }
    else:
        x, zl, zr = load_ordinates(ordinates)
        name = f"iso5008-{k}-{Path(ordinates).stem}"
        meta = {
            "standard": "ISO 5008 (user ordinates)",
            "synthetic": False,
            "track": k,
            "source": str(ordinates),
            "default_speed": TRACKS[k]["speed_kmh"] / 3.6,
        }
    road = TrackRoad(np.asarray(x) + x0, zl, zr, track=track_width, extension=extension, name=name, metadata=meta)
    meta["statistics"] = road.statistics()
    return road


def load_ordinates(path: str | Path) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Read a two-track ordinate table: (x [m], z_left [m], z_right [m]).

    * ``.rdf``: an Adams 2D poly_line file (its [UNITS] honoured);
    * ``.csv`` (or ``.txt``): a header row naming three columns ``x``, ``z_left``,
      ``z_right``, each optionally with a unit in brackets, e.g.
      ``x [m], z_left [mm], z_right [mm]`` (default m); ``#`` starts a comment line.
    """
    p = Path(path)
    if p.suffix.lower() == ".rdf":
        from .rdf import load_rdf

        rdf = load_rdf(path)
        return rdf.x, rdf.z_left, rdf.z_right
    p, text = read_road_text(path, "ordinate table", "utf-8")
    try:
        rows = [
            (i, r)
            for i, r in enumerate(csv.reader(text.splitlines()), 1)
            if r and not r[0].strip().startswith("#") and any(c.strip() for c in r)
        ]
    except csv.Error as exc:
        raise FileFormatError(path, "table", None, f"not a CSV table ({exc})") from None
    if not rows:
        raise FileFormatError(path, "line 1", None, "empty table; expected header 'x [m], z_left [m], z_right [m]'")
    hl, header = rows[0]
    names: list[str] = []
    factors: list[float] = []
    for cell in header:
        c = cell.strip()
        unit = "m"
        if "[" in c and c.endswith("]"):
            c, unit = c[: c.index("[")].strip(), c[c.index("[") + 1 : -1].strip()
        try:
            u = parse_unit(unit)
        except (KeyError, ValueError, ArithmeticError):  # ArithmeticError: a power like mm^-400
            raise UnitError(path, f"line {hl}: column {c!r}", unit, "unknown length unit (m, mm, cm, in, ft)") from None
        if u.dim != LENGTH or not (math.isfinite(u.factor) and u.factor > 0):
            raise UnitError(path, f"line {hl}: column {c!r}", unit, "must be a length")
        names.append(c.lower())
        factors.append(u.factor)
    need = ["x", "z_left", "z_right"]
    if [n for n in names[:3]] != need:
        raise FileFormatError(path, f"line {hl}", ",".join(header), "header must name the columns x, z_left, z_right")
    data: list[list[float]] = []
    for ln, r in rows[1:]:
        if len(r) < 3:
            raise FileFormatError(path, f"line {ln}", ",".join(r), "expected 3 values: x, z_left, z_right")
        vals: list[float] = []
        for c, nm in zip(r[:3], need):
            try:
                v = float(c)
            except ValueError:
                raise FileFormatError(path, f"line {ln}: {nm}", c.strip(), "not a number") from None
            if not abs(v * factors[len(vals)]) <= MAX_ABS_M:
                raise InvalidValueError(
                    path, f"line {ln}: {nm}", c.strip(), f"must be finite, |value| <= {MAX_ABS_M:g} m"
                )
            vals.append(v)
        data.append(vals)
    if len(data) < 2:
        raise FileFormatError(path, "data", len(data), "need at least 2 rows")
    a = np.array(data) * np.array(factors[:3])
    d = np.diff(a[:, 0])
    if np.any(d <= 0):
        i = int(np.flatnonzero(d <= 0)[0])
        raise FileFormatError(path, f"line {rows[i + 2][0]}: x", rows[i + 2][1][0].strip(), "x must increase strictly")
    return a[:, 0], a[:, 1], a[:, 2]

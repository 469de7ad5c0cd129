"""Roads: the shared protocol (height, normal, friction, extent) and road types.

``load_crg(path)``, ``load_rdf(path)``, ``iso8608(...)``, ``bump(...)``,
``iso5008(...)`` each return a :class:`Road`; ``sloped(road, grade_deg, cross_deg)`` lays a
constant grade and cross slope under any of them, ``plane(...)`` and ``tilt_plane(beta_deg,
heading_deg)`` are inclined planes, ``hill(radius, slope_deg)`` a conical hill whose contour
circle is driven round (:mod:`offhighway.road.slope`); ``road.height(x, y)`` [m] at
inertial (x, y) [m], ISO 8855 axes (x forward, y left, z up).  ``from_spec(text)``
builds one from a road spec such as ``iso8608:C:3`` (grammar and bounds:
:mod:`offhighway.road.spec`).
"""
from .base import FlatRoad, Road, RoadExtentError
from .crg import CrgRoad, load_crg, read_crg
from .iso5008 import iso5008, load_ordinates
from .iso8608 import CLASS_GD, class_limits, classify, estimate_psd, fit_gd_n0, iso8608
from .posts import SweptSinePosts
from .rdf import RdfRoad, load_rdf
from .slope import MAX_SLOPE_DEG, HillRoad, SlopedRoad, hill, plane, sloped, tilt_plane, tilt_slopes
from .spec import SPEC_SYNTAX, from_spec, parse_spec
from .tracks import BumpRoad, TrackRoad, bump


def flat(z0: float = 0.0, mu: float = 1.0) -> FlatRoad:
    """A horizontal, unbounded road at height ``z0`` [m]."""
    return FlatRoad(z0=z0, mu=mu)


def load(path, **kw) -> Road:
    """Load a road file by its suffix: ``.crg`` (OpenCRG) or ``.rdf`` (Adams 2D poly_line)."""
    from pathlib import Path
    from ..errors import FileFormatError
    suffix = Path(path).suffix.lower()
    if suffix == ".crg":
        return load_crg(path, **kw)
    if suffix == ".rdf":
        return load_rdf(path, **kw)
    raise FileFormatError(path, "suffix", suffix, "road files are .crg (OpenCRG) or .rdf (Adams 2D poly_line)")


__all__ = ["Road", "FlatRoad", "RoadExtentError", "TrackRoad", "BumpRoad", "CrgRoad", "RdfRoad",
           "SweptSinePosts", "flat", "bump", "iso8608", "iso5008", "load_crg", "read_crg", "load_rdf",
           "load_ordinates", "load", "CLASS_GD", "class_limits", "classify", "estimate_psd", "fit_gd_n0",
           "from_spec", "parse_spec", "SPEC_SYNTAX", "SlopedRoad", "sloped", "plane", "tilt_plane",
           "tilt_slopes", "MAX_SLOPE_DEG", "HillRoad", "hill"]

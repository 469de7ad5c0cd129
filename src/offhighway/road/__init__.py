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

from typing import TYPE_CHECKING
import typing as _typing

from .._lazy import lazy_names

if _typing.TYPE_CHECKING:
    from pathlib import Path
    from typing import Any

    from .base import FlatRoad, Road

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "FlatRoad": ".base",
    "Road": ".base",
    "RoadExtentError": ".base",
    "CrgRoad": ".crg",
    "load_crg": ".crg",
    "read_crg": ".crg_parse",
    "iso5008": ".iso5008",
    "load_ordinates": ".iso5008",
    "CLASS_GD": ".iso8608",
    "class_limits": ".iso8608",
    "classify": ".iso8608",
    "estimate_psd": ".iso8608",
    "fit_gd_n0": ".iso8608",
    "iso8608": ".iso8608",
    "SweptSinePosts": ".posts",
    "RdfRoad": ".rdf",
    "load_rdf": ".rdf",
    "MAX_SLOPE_DEG": ".slope",
    "HillRoad": ".slope",
    "SlopedRoad": ".slope",
    "hill": ".slope",
    "plane": ".slope",
    "sloped": ".slope",
    "tilt_plane": ".slope",
    "tilt_slopes": ".slope",
    "SPEC_SYNTAX": ".spec",
    "from_spec": ".spec",
    "parse_spec": ".spec",
    "BumpRoad": ".tracks",
    "TrackRoad": ".tracks",
    "bump": ".tracks",
}
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals())

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from .base import FlatRoad as FlatRoad, Road as Road, RoadExtentError as RoadExtentError
    from .crg import CrgRoad as CrgRoad, load_crg as load_crg
    from .crg_parse import read_crg as read_crg
    from .iso5008 import iso5008 as iso5008, load_ordinates as load_ordinates
    from .iso8608 import (
        CLASS_GD as CLASS_GD,
        class_limits as class_limits,
        classify as classify,
        estimate_psd as estimate_psd,
        fit_gd_n0 as fit_gd_n0,
        iso8608 as iso8608,
    )
    from .posts import SweptSinePosts as SweptSinePosts
    from .rdf import RdfRoad as RdfRoad, load_rdf as load_rdf
    from .slope import (
        HillRoad as HillRoad,
        MAX_SLOPE_DEG as MAX_SLOPE_DEG,
        SlopedRoad as SlopedRoad,
        hill as hill,
        plane as plane,
        sloped as sloped,
        tilt_plane as tilt_plane,
        tilt_slopes as tilt_slopes,
    )
    from .spec import SPEC_SYNTAX as SPEC_SYNTAX, from_spec as from_spec, parse_spec as parse_spec
    from .tracks import BumpRoad as BumpRoad, TrackRoad as TrackRoad, bump as bump


def flat(z0: float = 0.0, mu: float = 1.0) -> "FlatRoad":
    """A horizontal, unbounded road at height ``z0`` [m] (a :class:`~.base.FlatRoad`)."""
    from .base import FlatRoad

    return FlatRoad(z0=z0, mu=mu)


def load(path: "str | Path", **kw: "Any") -> "Road":
    """Load a road file by its suffix: ``.crg`` (OpenCRG) or ``.rdf`` (Adams 2D poly_line); a :class:`Road`."""
    from pathlib import Path
    from ..errors import FileFormatError
    from .crg import load_crg
    from .rdf import load_rdf

    suffix = Path(path).suffix.lower()
    if suffix == ".crg":
        return load_crg(path, **kw)
    if suffix == ".rdf":
        return load_rdf(path, **kw)
    raise FileFormatError(path, "suffix", suffix, "road files are .crg (OpenCRG) or .rdf (Adams 2D poly_line)")


__all__ = [
    "Road",
    "FlatRoad",
    "RoadExtentError",
    "TrackRoad",
    "BumpRoad",
    "CrgRoad",
    "RdfRoad",
    "SweptSinePosts",
    "flat",
    "bump",
    "iso8608",
    "iso5008",
    "load_crg",
    "read_crg",
    "load_rdf",
    "load_ordinates",
    "load",
    "CLASS_GD",
    "class_limits",
    "classify",
    "estimate_psd",
    "fit_gd_n0",
    "from_spec",
    "parse_spec",
    "SPEC_SYNTAX",
    "SlopedRoad",
    "sloped",
    "plane",
    "tilt_plane",
    "tilt_slopes",
    "MAX_SLOPE_DEG",
    "HillRoad",
    "hill",
]

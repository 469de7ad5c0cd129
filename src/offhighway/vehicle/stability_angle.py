"""The rigid static stability angle on a tilt table (ISO 16231-2 style), from the vehicle file.

Pure geometry, no model run: the vehicle is one rigid body on rigid wheels.  Its support
points are the four static contact points, on the ground under the wheel centres at the
static tyre deflection (wheel centre minus the refined loaded radius of
:func:`~offhighway.vehicle.equilibrium.equilibrium`); its mass point is the whole vehicle's
CoG (sprung body, axle housing, steering-cylinder rod, wheels, hubs and links on both sides:
``Equilibrium.total_cog``).  Full derivation, assumptions and what is left out:
``docs/stability-angle.md``.

Heading convention (the tilt table's, shared with :func:`offhighway.road.tilt_plane`): the
vehicle stands at the origin heading along +x (ISO 8855: x forward, y left, z up); the heading
``psi`` is the angle of the vehicle's x axis from the platform's tilt axis, and the platform
is the plane ``z = tan(beta) (x sin(psi) + y cos(psi))``.  ``psi = 0``: left side up (the
right side downhill); 90 deg: nose up; 180 deg: right side up; 270 deg: nose down.

Method (vectors, one formula for every heading).  In the ground plane of the contact points
(axes e_x forward, e_y left, normal n up) the uphill direction of the platform is
``u = (sin psi, cos psi)``.  Tilted by ``beta``, gravity in the platform's frame is
``-g (cos(beta) n + sin(beta) u)``, so the line of gravity through the CoG ``G`` (height
``h`` above the plane, ground point ``G'``) pierces the plane at ``G' - h tan(beta) u``: it
walks downhill from ``G'`` by ``h tan(beta)``.  The vehicle tips when that point reaches the
support polygon's boundary; with ``s`` the distance from ``G'`` to the boundary along
``-u``::

    tan(beta) = s / h

For each polygon edge with outward unit normal ``m`` at distance ``c`` from ``G'`` the ray
reaches it at ``s = c / (m . (-u))`` (edges with ``m . (-u) <= 0`` face uphill); ``s`` is the
smallest.  An edge square to the tilt direction gives the textbook ``tan(beta) = c / h``;
lateral (psi = 0, 180) is the side line through the downhill front and rear contact points,
longitudinal (90, 270) an axle line.

Front suspension: both front suspension types of the schema (``double_wishbone``,
``mcpherson``) are independent, so the tipping line runs through the downhill front and
rear contact points.  A pendulum (oscillating) front axle would instead let the body roll
about the axle's pivot: the lateral tipping line then runs from the downhill rear contact
point to the pivot (projected along the pivot axis onto the ground), a triangle of support
and a smaller angle until the axle reaches its stop (docs/stability-angle.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Iterable

import numpy as np
from numpy.typing import ArrayLike

from ..checks import finite_number
from ..errors import NoEquilibriumError
from .equilibrium import Equilibrium, equilibrium

if TYPE_CHECKING:  # pragma: no cover
    from .model import Vehicle

#: the wheels in the support polygon's counter-clockwise order seen from above
WHEELS = ("fl", "rl", "rr", "fr")
#: each polygon edge (a pair of neighbouring wheels) by name
EDGE_NAMES = {
    ("fl", "rl"): "left side",
    ("rl", "rr"): "rear axle",
    ("rr", "fr"): "right side",
    ("fr", "fl"): "front axle",
}
#: the suspension types whose front wheels move independently (the tipping line through the
#: downhill front contact point)
INDEPENDENT_FRONT = ("double_wishbone", "mcpherson")


@dataclass(frozen=True)
class Support:
    """The rigid vehicle's support: contact points and CoG in the chassis frame [m], and the
    ground plane through the contacts (origin, unit axes e_x forward, e_y left, n up)."""

    contacts: dict[str, np.ndarray]
    cog: np.ndarray
    mass: float
    origin: np.ndarray
    axes: np.ndarray  # rows e_x, e_y, n
    polygon: np.ndarray  # contacts in the ground plane, rows in WHEELS order [m]
    cog_ground: np.ndarray  # G' in the ground plane [m]
    cog_height: float  # h: G above the ground plane [m]
    planarity: float  # largest distance of a contact point from the plane [m]
    front_suspension: str
    source: str


@dataclass(frozen=True)
class StabilityAngle:
    """Result of :func:`rigid_stability_angle` (angles in deg and rad, lengths in m).

    ``edge``: the two wheels of the tipping line (``("rr", "fr")`` = the right side), ``edge_name``
    its name; ``corner``: the wheel when the line of gravity reaches the polygon at a corner
    (two edges at once), else None.  ``distance``: ``s``, from the CoG's ground point to the
    tipping line along the downhill direction; ``cog_height``: ``h``; ``tan_beta = s / h``.
    ``cog``: the CoG used, chassis frame; ``cog_ground``: its ground point in the plane of the
    contacts (x forward, y left, origin at the contacts' mean)."""

    heading_deg: float
    angle_deg: float
    angle: float
    tan_beta: float
    edge: tuple[str, str]
    edge_name: str
    corner: str | None
    distance: float
    cog_height: float
    cog: np.ndarray
    cog_ground: np.ndarray
    contacts: dict[str, np.ndarray] = field(repr=False)
    mass: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form, each number's unit the suffix of its key (docs/cli.md)."""
        return {
            "heading_deg": self.heading_deg,
            "angle_deg": self.angle_deg,
            "angle_rad": self.angle,
            "tan_beta": self.tan_beta,
            "edge": list(self.edge),
            "edge_name": self.edge_name,
            "corner": self.corner,
            "distance_m": self.distance,
            "cog_height_m": self.cog_height,
            "cog_m": self.cog.tolist(),
            "cog_ground_m": self.cog_ground.tolist(),
            "mass_kg": self.mass,
            "contacts_m": {k: v.tolist() for k, v in self.contacts.items()},
            "method": "rigid (ISO 16231-2 style): tan(beta) = s / h",
        }


def _cannot_stand(src: str, what: str) -> NoEquilibriumError:
    return NoEquilibriumError(f"{src}: the vehicle cannot stand on its wheels: {what}")


def support(vehicle: Vehicle, eq: Equilibrium | None = None) -> Support:
    """The contact points, CoG and ground plane of ``vehicle`` (``eq``: its
    :func:`~offhighway.vehicle.equilibrium.equilibrium`, computed when None).

    Raises :class:`~offhighway.errors.NoEquilibriumError` when the vehicle cannot stand: no
    static equilibrium, a support polygon that is not a convex quadrilateral, a CoG not above
    the ground plane or not above the polygon."""
    src = getattr(vehicle, "source", "<vehicle>")
    eq = equilibrium(vehicle) if eq is None else eq
    r = eq.refined
    left, right = vehicle.hardpoints_side("left")["A"], vehicle.hardpoints_side("right")["A"]
    w, t_r, z_r = float(vehicle.geometry["w"]), float(vehicle.geometry["track_r"]), float(vehicle.rear_wheel_center_z)
    down_f, down_r = np.array([0.0, 0.0, r["R_w_load_f"]]), np.array([0.0, 0.0, r["R_w_load_r"]])
    contacts = {
        "fl": np.asarray(left, dtype=float) - down_f,
        "fr": np.asarray(right, dtype=float) - down_f,
        "rl": np.array([-w, 0.5 * t_r, z_r]) - down_r,
        "rr": np.array([-w, -0.5 * t_r, z_r]) - down_r,
    }
    return support_from(contacts, eq.total_cog, float(eq.total_mass), src, str(vehicle.front_suspension.type))


def support_from(
    contacts: dict[str, np.ndarray],
    cog: ArrayLike,
    mass: float = 0.0,
    source: str = "<argument>",
    front_suspension: str = "",
) -> Support:
    """The :class:`Support` of four contact points ``contacts`` (``{"fl", "fr", "rl", "rr"}``,
    chassis frame [m]) and a CoG ``cog`` [m]: the ground plane through the contacts (e_x from
    the rear axle's midpoint to the front's, e_y to the left, n = e_x x e_y up), the polygon and
    the CoG in it.  Raises :class:`~offhighway.errors.NoEquilibriumError` when it cannot stand."""
    src = source
    contacts = {k: np.asarray(contacts[k], dtype=float) for k in WHEELS}
    P = np.array([contacts[k] for k in WHEELS])
    origin = P.mean(axis=0)
    ex = 0.5 * (contacts["fl"] + contacts["fr"]) - 0.5 * (contacts["rl"] + contacts["rr"])
    ey = (contacts["fl"] - contacts["fr"]) + (contacts["rl"] - contacts["rr"])
    if not (np.linalg.norm(ex) > 0 and np.linalg.norm(ey) > 0):
        raise _cannot_stand(src, "the contact points do not span a plane (zero wheelbase or track)")
    ex = ex / np.linalg.norm(ex)
    ey = ey - (ey @ ex) * ex
    ey = ey / np.linalg.norm(ey)
    n = np.cross(ex, ey)
    axes = np.array([ex, ey, n])
    local = (P - origin) @ axes.T
    polygon, planarity = local[:, :2], float(np.max(np.abs(local[:, 2])))
    cog = np.asarray(cog, dtype=float)
    g = axes @ (cog - origin)
    cog_ground, h = g[:2], float(g[2])
    for k in range(4):
        a, b, c = polygon[k], polygon[(k + 1) % 4], polygon[(k + 2) % 4]
        turn = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])
        if not turn > 0:
            raise _cannot_stand(
                src,
                f"the contact points {', '.join(WHEELS)} do not form a convex "
                f"quadrilateral (turn at {WHEELS[(k + 1) % 4]}: {turn:.4g} m^2)",
            )
    if not h > 0:
        raise _cannot_stand(
            src, f"the CoG is {h:.4g} m above the ground plane of the contact points; it must be above it"
        )
    for k, (dist, _m) in enumerate(_edges(polygon, cog_ground)):
        if not dist > 0:
            edge = (WHEELS[k], WHEELS[(k + 1) % 4])
            raise _cannot_stand(
                src,
                f"the CoG's ground point lies {-dist:.4g} m outside the {EDGE_NAMES[edge]} "
                f"({edge[0]}-{edge[1]}) of the support polygon",
            )
    return Support(
        contacts=contacts,
        cog=cog,
        mass=float(mass),
        origin=origin,
        axes=axes,
        polygon=polygon,
        cog_ground=cog_ground,
        cog_height=h,
        planarity=planarity,
        front_suspension=front_suspension,
        source=src,
    )


def _edges(polygon: np.ndarray, point: np.ndarray) -> list[tuple[float, np.ndarray]]:
    """For each edge k (wheel k to wheel k+1): (distance of ``point`` inside it [m], outward unit normal)."""
    out = []
    for k in range(len(polygon)):
        a, b = polygon[k], polygon[(k + 1) % len(polygon)]
        t = (b - a) / np.linalg.norm(b - a)
        m = np.array([t[1], -t[0]])  # outward for a counter-clockwise polygon
        out.append((float(m @ (a - point)), m))
    return out


def tipping(sup: Support, heading_deg: float) -> StabilityAngle:
    """The rigid stability angle of the support ``sup`` at ``heading_deg`` (see the module doc)."""
    psi = math.radians(heading_deg)
    down = -np.array([math.sin(psi), math.cos(psi)])
    hits = []
    for k, (dist, m) in enumerate(_edges(sup.polygon, sup.cog_ground)):
        rate = float(m @ down)
        if rate > 1e-15:
            hits.append((dist / rate, k))
    hits.sort()
    s, k = hits[0]
    scale = max(float(np.max(np.abs(sup.polygon))), 1.0)
    corner = None
    if len(hits) > 1 and hits[1][0] - s <= 1e-9 * scale:
        k2 = hits[1][1]
        corner = WHEELS[k2] if (k2 - k) % 4 == 3 else WHEELS[(k + 1) % 4]  # the shared wheel
    edge = (WHEELS[k], WHEELS[(k + 1) % 4])
    tan_beta = s / sup.cog_height
    beta = math.atan(tan_beta)
    return StabilityAngle(
        heading_deg=float(heading_deg),
        angle_deg=math.degrees(beta),
        angle=beta,
        tan_beta=tan_beta,
        edge=edge,
        edge_name=EDGE_NAMES[edge],
        corner=corner,
        distance=s,
        cog_height=sup.cog_height,
        cog=sup.cog.copy(),
        cog_ground=sup.cog_ground.copy(),
        contacts=dict(sup.contacts),
        mass=sup.mass,
    )


def check_heading(heading_deg: Any) -> float:
    """``heading_deg`` [deg] as a float in [0, 360), else a typed
    :class:`~offhighway.errors.InvalidValueError` naming it."""
    return finite_number("<argument>", "heading_deg", heading_deg, 0.0, 360.0, unit="deg", high_open=True)


def rigid_stability_angle(vehicle: Vehicle, heading_deg: float) -> StabilityAngle:
    """The tilt-table angle [deg] at which the rigid ``vehicle`` at heading ``heading_deg`` [deg]
    (0 left side up, 90 nose up, 180 right side up, 270 nose down; in [0, 360)) starts to tip.

    Raises :class:`~offhighway.errors.InvalidValueError` for a heading that is not a finite
    number in [0, 360) and :class:`~offhighway.errors.NoEquilibriumError` for a vehicle that
    cannot stand (see :func:`support`)."""
    psi = check_heading(heading_deg)
    return tipping(support(vehicle), psi)


def rigid_stability_angles(
    vehicle: Vehicle, headings_deg: Iterable[float] = (0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0)
) -> list[StabilityAngle]:
    """:func:`rigid_stability_angle` at each heading [deg] (the support computed once)."""
    psis = [check_heading(h) for h in headings_deg]
    sup = support(vehicle)
    return [tipping(sup, p) for p in psis]

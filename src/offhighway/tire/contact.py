"""Road contact: where the tyre touches the road, the contact frame, deflection and camber.

Two models, switchable per tyre (:attr:`offhighway.tire.Tire.contact_model`):

``"point"``
    single-point contact: the road is replaced by the plane through the road
    point under the wheel centre, with the local road normal there.
``"enveloping"``
    effective road of a two-point tandem of elliptical cams (after the MF-Swift
    idea of Schmeitz): two cams of semi-axes ``ae = ELLIPS_LENGTH*R0``,
    ``be = ELLIPS_HEIGHT*R0`` and order ``ce = ELLIPS_ORDER``
    (``|x/ae|^ce + |z/be|^ce = 1``) rest on the road profile at a distance
    ``ls = 2*ELLIPS_SHIFT*a`` (``a`` the contact half length) ahead and behind
    the wheel centre along the heading.  The effective road height under the
    centre is the mean of the two cam heights, its longitudinal slope their
    difference over ``ls``; the lateral slope is the road's own.  On a smooth
    road both models agree; on a step the effective height ramps up over about
    a contact length instead of jumping, on a short cleat it is lower and
    longer than the cleat (the tyre swallows it).

Frames: inertial ISO 8855 (x forward, y left, z up), metres.  ``spin_axis`` is
the unit wheel spin axis (pointing to the wheel's left, y_W at zero camber).
The contact frame is TYDEX W: ``x_dir = spin_axis x n`` normalised, ``y_dir = n x x_dir``,
``n`` the (effective) road normal; camber ``gamma = asin(spin_axis . n)`` [rad].
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InvalidValueError
from ._types import FloatArray


class RoadSurface(Protocol):
    """What the contact search asks of a road (:class:`offhighway.road.base.Road` answers it): the
    height [m], the unit normal and the friction factor [-] at the ground coordinates ``x``, ``y``
    [m] (numbers or arrays)."""

    def height(self, x: Any, y: Any) -> Any: ...

    def normal(self, x: Any, y: Any) -> Any: ...

    def friction(self, x: Any, y: Any) -> Any: ...


@dataclass(frozen=True)
class Contact:
    """Result of a contact search (all SI, inertial frame).

    ``deflection`` rho [m] = R0 - ``loaded_radius``; ``rho <= 0`` means no contact
    (``in_contact`` False; the tyre then produces no force).
    """

    model: str
    in_contact: bool
    point: np.ndarray
    normal: np.ndarray
    x_dir: np.ndarray
    y_dir: np.ndarray
    deflection: float
    loaded_radius: float
    camber: float
    road_height: float
    slope: float
    friction: float


def _unit(v: FloatArray) -> FloatArray:
    n = np.linalg.norm(v)
    return v / n if n > 0 else v


def plane_contact(
    center: ArrayLike,
    spin_axis: ArrayLike,
    p0: Any,
    n: ArrayLike,
    r0: float,
    friction: float = 1.0,
    model: str = "point",
    slope: float = 0.0,
) -> Contact:
    """Contact of a wheel (centre ``center``, ``spin_axis``, free radius ``r0`` [m]) with the plane
    through ``p0`` with unit normal ``n``: the contact point is where the wheel-plane radius
    perpendicular to the spin axis, pointing towards the road, meets the plane."""
    c = np.asarray(center, dtype=float)
    a = _unit(np.asarray(spin_axis, dtype=float))
    n = _unit(np.asarray(n, dtype=float))
    x_dir = _unit(np.cross(a, n))
    y_dir = np.cross(n, x_dir)
    rdir = _unit(-(n - np.dot(n, a) * a))
    denom = float(np.dot(rdir, n))
    t = float(np.dot(np.asarray(p0, dtype=float) - c, n)) / denom if abs(denom) > 1e-12 else math.inf
    point = c + t * rdir
    rho = r0 - t
    gamma = math.asin(max(-1.0, min(1.0, float(np.dot(a, n)))))
    return Contact(
        model,
        bool(rho > 0.0),
        point,
        n,
        x_dir,
        y_dir,
        float(rho),
        float(t),
        gamma,
        float(p0[2]),
        float(slope),
        float(friction),
    )


def point_contact(road: RoadSurface, center: Any, spin_axis: ArrayLike, r0: float) -> Contact:
    """Single-point contact on ``road`` (an :class:`offhighway.road.base.Road`)."""
    cx, cy = float(center[0]), float(center[1])
    h = float(np.asarray(road.height(cx, cy)))
    n = np.asarray(road.normal(cx, cy), dtype=float).reshape(3)
    mu = float(np.asarray(road.friction(cx, cy)))
    slope = -n[0] / n[2] if n[2] != 0 else 0.0
    return plane_contact(center, spin_axis, (cx, cy, h), n, r0, mu, "point", slope)


def contact_half_length(rho: float, r0: float, q_a1: float | None = None, q_a2: float | None = None) -> float:
    """Contact patch half length ``a`` [m] at deflection ``rho`` [m]: MF-Swift
    ``R0 (Q_A2 rho/R0 + Q_A1 sqrt(rho/R0))`` when Q_A1/Q_A2 are given, else the
    geometric chord ``sqrt(2 R0 rho - rho^2)`` of the undeformed circle."""
    rho = max(float(rho), 0.0)
    if q_a1 is not None or q_a2 is not None:
        q1 = q_a1 or 0.0
        q2 = q_a2 or 0.0
        return r0 * (q2 * rho / r0 + q1 * math.sqrt(rho / r0))
    rho = min(rho, r0)
    return math.sqrt(max(2.0 * r0 * rho - rho * rho, 0.0))


def check_cams(source: str, shift: Any, length: Any, height: Any, order: Any, r0: Any = None) -> None:
    """Raise :class:`~offhighway.errors.InvalidValueError` for tandem-cam parameters that break
    the cams: ``shift`` [-] must be finite and >= 0, ``length``, ``height`` [-] finite and > 0,
    ``order`` [-] finite and >= 1 (the superellipse exponent, a divisor), ``r0`` [m] finite and
    > 0 when given.  ``source`` names the caller in the message."""
    checks: tuple[tuple[str, Any, Callable[[float], bool], str], ...] = (
        ("ELLIPS_SHIFT", shift, lambda v: v >= 0.0, ">= 0"),
        ("ELLIPS_LENGTH", length, lambda v: v > 0.0, "> 0"),
        ("ELLIPS_HEIGHT", height, lambda v: v > 0.0, "> 0"),
        ("ELLIPS_ORDER", order, lambda v: v >= 1.0, ">= 1"),
    )
    if r0 is not None:
        checks += (("r0", r0, lambda v: v > 0.0, "> 0 m"),)
    for name, value, ok, rule in checks:
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise InvalidValueError(source, name, value, f"must be a number {rule}") from None
        if not (math.isfinite(v) and ok(v)):
            raise InvalidValueError(source, name, value, f"must be finite and {rule}")


def cam_offsets(u: ArrayLike, be: float, ce: float) -> FloatArray:
    """Height [m] of a superellipse cam's lower boundary above its lowest point at
    normalised position ``u = x/ae`` in [-1, 1]: ``be (1 - (1 - |u|^ce)^(1/ce))``."""
    w: FloatArray = np.clip(np.abs(u), 0.0, 1.0)
    return be * (1.0 - (1.0 - w**ce) ** (1.0 / ce))


def enveloping_contact(
    road: RoadSurface,
    center: Any,
    spin_axis: ArrayLike,
    r0: float,
    *,
    shift: float = 0.8,
    length: float = 1.0,
    height: float = 1.0,
    order: float = 1.8,
    q_a1: float | None = None,
    q_a2: float | None = None,
    deflection_hint: float | None = None,
    step: float = 0.005,
) -> Contact:
    """Tandem elliptical-cam effective road contact (see the module docstring).

    ``deflection_hint`` [m] sets the contact length (and so the tandem base);
    default: the single-point deflection, limited to 0.3 R0.  ``step`` [m] is the
    spacing of the road samples under each cam.
    """
    check_cams("enveloping_contact()", shift, length, height, order, r0)
    base = point_contact(road, center, spin_axis, r0)
    cx, cy = float(center[0]), float(center[1])
    heading = np.array([base.x_dir[0], base.x_dir[1]])
    heading = heading / np.linalg.norm(heading) if np.linalg.norm(heading) > 0 else np.array([1.0, 0.0])
    lateral = np.array([-heading[1], heading[0]])
    rho = base.deflection if deflection_hint is None else float(deflection_hint)
    rho = min(max(rho, 0.0), 0.3 * r0)
    a = contact_half_length(rho, r0, q_a1, q_a2)
    ls = max(2.0 * shift * a, 1e-3)
    ae, be = length * r0, height * r0
    n = int(math.ceil(2.0 * ae / step)) + 1
    u = np.linspace(-1.0, 1.0, n)
    off = cam_offsets(u, be, order)
    zs = []
    for d in (0.5 * ls, -0.5 * ls):
        s = d + u * ae
        h = np.asarray(road.height(cx + s * heading[0], cy + s * heading[1]), dtype=float)
        zs.append(float(np.max(h - off)))
    zf, zr = zs
    w = 0.5 * (zf + zr)
    tan_b = (zf - zr) / ls
    n0 = np.asarray(road.normal(cx, cy), dtype=float).reshape(3)
    s_lat = -(n0[0] * lateral[0] + n0[1] * lateral[1]) / n0[2]
    grad = tan_b * heading + s_lat * lateral
    n_eff = _unit(np.array([-grad[0], -grad[1], 1.0]))
    return plane_contact(center, spin_axis, (cx, cy, w), n_eff, r0, base.friction, "enveloping", tan_b)


def enveloped_profile(
    z: ArrayLike,
    dx: float,
    r0: float,
    half_length: float,
    *,
    shift: float = 0.8,
    length: float = 1.0,
    height: float = 1.0,
    order: float = 1.8,
) -> FloatArray:
    """The tandem-cam effective road height of profiles sampled every ``dx`` [m] along axis 0 of ``z``
    [m] (axis 1: independent profiles, e.g. the lateral columns of a road grid driven along +x).

    At every sample the two cams of :func:`enveloping_contact` (semi-axes ``length*r0`` and
    ``height*r0``, order ``order``) rest on the profile ``ls/2 = shift*half_length`` ahead and
    behind; the result is the mean of their heights.  The tandem base is rounded to whole samples
    and the profile is held at its ends.  A flat or slowly varying profile is returned unchanged
    (to the cam's curvature); a step becomes a ramp about a contact length long; a cleat shorter
    than the contact patch comes out lower and longer.  ``half_length`` [m]: the contact half
    length ``a`` at the load the effective road is computed for (:func:`contact_half_length`).
    """
    z = np.ascontiguousarray(z, dtype=float)
    for name, value, ok in (("dx", dx, dx > 0), ("r0", r0, r0 > 0), ("half_length", half_length, half_length >= 0)):
        if not (ok and math.isfinite(value)):
            raise InvalidValueError("enveloped_profile()", name, value, "must be finite and > 0 (half_length >= 0) [m]")
    check_cams("enveloped_profile()", shift, length, height, order)
    ae, be = length * r0, height * r0
    m = int(math.floor(ae / dx))
    offs = np.arange(-m, m + 1)
    lift = cam_offsets(offs * dx / ae, be, order)
    half_base = int(round(shift * half_length / dx))
    z2 = z.reshape(z.shape[0], -1)
    # one cam centred on every sample: a grey-scale dilation by the cam's (symmetric) lower boundary
    from scipy import ndimage  # here, not at import: SciPy takes ~1 s to load

    cam: FloatArray = ndimage.grey_dilation(z2, structure=(-lift)[:, None], mode="nearest")
    idx = np.arange(z2.shape[0])
    front = cam[np.clip(idx + half_base, 0, z2.shape[0] - 1)]
    rear = cam[np.clip(idx - half_base, 0, z2.shape[0] - 1)]
    return (0.5 * (front + rear)).reshape(z.shape)

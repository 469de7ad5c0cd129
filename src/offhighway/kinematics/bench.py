"""The virtual K&C bench: kinematic tables over wheel travel x steering-rack travel.

Definitions (chassis frame, ISO 8855: x forward, y left, z up; design = the
vehicle file's hardpoints):

* **travel** [m]: vertical (chassis z) displacement of the wheel centre A from its
  design position, positive in bump (wheel up towards the chassis);
* **rack** [m]: displacement of the tie-rod inner point N along ``steering.axis``
  from design (the one steering rod moves both N's by the same vector);
* **toe** [rad]: angle in the ground plane between the chassis x axis and the
  wheel's heading, positive toe-in (front of the wheel towards the vehicle centre);
  road-wheel **steer** angle = yaw of the heading, positive to the left
  (left wheel: steer = -toe, right wheel: steer = +toe);
* **camber** [rad]: inclination of the wheel plane from the chassis z axis,
  positive with the wheel top leaning outward;
* **caster** [rad]: steering axis (D->K, McPherson D->R2) from z in the side view,
  positive with its top rearward; **kpi** [rad] the same in the front view,
  positive with its top inboard;
* **wc_dx**, **wc_dy** [m]: wheel-centre displacement from design in chassis x and y
  (y is the chassis y on both sides: left outward = +y, right outward = -y);
* **damper_length** [m]: |R2 - R1|; **damper_rate** [m/m]: d damper_length / d travel
  at constant rack (negative: the damper shortens in bump; motion ratio = -damper_rate);
* **scrub_radius** [m]: lateral distance, in the ground plane and the wheel's axes,
  from the steering-axis ground point to the contact point, positive when the axis
  meets the ground inboard of the contact point; **trail** [m]: longitudinal distance
  from the contact point forward to the steering-axis ground point (mechanical trail,
  positive ahead).  The contact point is the lowest point of the wheel circle of
  radius |A0 - B0| (a disc tyre); the ground is the horizontal plane through it.

The solver hands the bench :class:`Poses` of the upright; every quantity is computed
from them by the same code, so a second solver (the multibody model run as a
virtual bench) is compared on the same grid with :func:`compare`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InvalidValueError
from ..suspension.geometry import unit

# the motion ratio lives with the upright's motion, below the vehicle package that needs it too
from ..suspension.motion import motion_ratio, upright_motion  # noqa: F401
from ..suspension import template_for

# the table names, units and curves and the tables themselves live with their file format (tables.py);
# the bench's module path keeps naming them
from .tables import (
    CURVES,  # noqa: F401
    EXTRA_QUANTITIES,  # noqa: F401
    QUANTITIES,  # noqa: F401
    SIDES,
    TABLE_QUANTITIES,  # noqa: F401
    KCTables,
    _anti_dive,
)

if TYPE_CHECKING:  # pragma: no cover
    from ..vehicle.model import Vehicle


# ---------------------------------------------------------------------------------------
# what a solver gives the bench
# ---------------------------------------------------------------------------------------
@dataclass
class Poses:
    """Upright poses from a solver, flat over configurations (first axis N).

    A body point of the upright with design position ``P0`` is at
    ``origin + R @ (P0 - A0)`` (``A0`` = design wheel centre): ``origin`` is the wheel
    centre.  ``*_dtravel`` are derivatives with respect to travel at constant rack.
    """

    R: np.ndarray  # (N, 3, 3) rotation from design, chassis axes
    origin: np.ndarray  # (N, 3) wheel centre A
    dR_dtravel: np.ndarray  # (N, 3, 3)
    dorigin_dtravel: np.ndarray  # (N, 3)
    kingpin_low: np.ndarray  # (N, 3) steering-axis lower point
    kingpin_up: np.ndarray  # (N, 3) steering-axis upper point
    damper_length: np.ndarray  # (N,)
    damper_rate: np.ndarray  # (N,) d damper_length / d travel
    closure: np.ndarray | None = None  # (N,) largest loop violation [m], if the solver has one


class BenchSolver(Protocol):
    """A solver the bench can drive: the hardpoint solver here, the multibody model's bench
    (``offhighway.multibody.bench.MultibodyBenchSolver``)."""

    name: str

    def poses(self, vehicle: Vehicle, side: str, travel: np.ndarray, rack: np.ndarray) -> Poses:
        """Poses at the flat configurations ``(travel[k], rack[k])`` [m]."""
        ...  # pragma: no cover


class HardpointSolver:
    """The kinematic loop solver on the vehicle's hardpoints
    (:func:`offhighway.suspension.motion.upright_motion`): compiled and warm-started along the
    sweep (:mod:`offhighway.suspension.loop_compiled`), or with ``compiled=False`` the reference
    batch solver of :mod:`offhighway.suspension.loop_solver` (the same tables to the Newton
    tolerance)."""

    name = "hardpoints"

    def __init__(self, compiled: bool = True) -> None:
        self.compiled = bool(compiled)

    def poses(self, vehicle: Vehicle, side: str, travel: np.ndarray, rack: np.ndarray) -> Poses:
        return Poses(**upright_motion(vehicle, side, travel, rack, self.compiled)._asdict())


#: solver name -> class, or ``"module:class"`` of a solver in a package above this one (loaded when
#: asked for: the kinematics package does not import the vehicle models)
SOLVERS: dict[str, type | str] = {
    HardpointSolver.name: HardpointSolver,
    "multibody": "offhighway.multibody.bench:MultibodyBenchSolver",
}


def bench_solver(name: str) -> BenchSolver:
    """A new solver of :data:`SOLVERS` by name; a typed error naming the known ones otherwise."""
    if name not in SOLVERS:
        raise InvalidValueError("<argument>", "solver", name, f"one of {sorted(SOLVERS)}")
    cls: Any = SOLVERS[name]
    if isinstance(cls, str):
        import importlib

        module, attr = cls.split(":")
        cls = getattr(importlib.import_module(module), attr)
    made: BenchSolver = cls()
    return made


# ---------------------------------------------------------------------------------------
# quantities from poses
# ---------------------------------------------------------------------------------------
def _body_point(p: Poses, P0: ArrayLike, A0: np.ndarray) -> np.ndarray:
    point: np.ndarray = p.origin + np.einsum("nij,j->ni", p.R, np.asarray(P0, float) - A0)
    return point


def quantities(vehicle: Vehicle, side: str, p: Poses) -> dict[str, np.ndarray]:
    """Every grid quantity (see :data:`QUANTITIES`) and the contact point's material velocity."""
    hp = vehicle.hardpoints_side(side)
    sgn = 1.0 if side == "left" else -1.0
    A0, W0, B0 = (np.asarray(hp[k], float) for k in ("A", "W", "B"))
    A = p.origin
    W = _body_point(p, W0, A0)
    s = unit(A - W)  # spin axis, outward on both sides
    sx, sy, sz = s[:, 0], s[:, 1], s[:, 2]
    toe = np.arctan2(sx, sgn * sy)
    camber = np.arctan2(-sz, np.hypot(sx, sy))
    k = unit(p.kingpin_up - p.kingpin_low)
    caster = np.arctan2(-k[:, 0], k[:, 2])
    kpi = np.arctan2(-sgn * k[:, 1], k[:, 2])
    radius = float(np.linalg.norm(A0 - B0))
    down = unit(np.array([0.0, 0.0, -1.0]) + sz[:, None] * s)
    c = A + radius * down  # contact point (lowest point of the wheel)
    lam = (c[:, 2] - p.kingpin_low[:, 2]) / k[:, 2]
    g = p.kingpin_low + lam[:, None] * k  # steering axis meets the ground
    hxy = np.hypot(sx, sy)
    lat = np.stack([sx / hxy, sy / hxy, np.zeros_like(sx)], axis=1)  # outward
    fwd = sgn * np.stack([sy / hxy, -sx / hxy, np.zeros_like(sx)], axis=1)  # heading
    scrub = np.einsum("ni,ni->n", c - g, lat)
    trail = np.einsum("ni,ni->n", g - c, fwd)
    # material velocity (per unit travel) of the upright's point at the contact point
    v_c = p.dorigin_dtravel + np.einsum("nij,nkj,nk->ni", p.dR_dtravel, p.R, c - A)
    return {
        "toe": toe,
        "camber": camber,
        "caster": caster,
        "wc_dx": A[:, 0] - A0[0],
        "wc_dy": A[:, 1] - A0[1],
        "damper_length": np.asarray(p.damper_length, float),
        "damper_rate": np.asarray(p.damper_rate, float),
        "steer": -sgn * toe,
        "kpi": kpi,
        "scrub_radius": scrub,
        "trail": trail,
        "_contact": c,
        "_contact_velocity": v_c,
    }


def _roll_centre(cl: np.ndarray, vl: np.ndarray, cr: np.ndarray, vr: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Intersection, in the front (y-z) view, of the lines through each contact point normal
    to its material velocity.  Returns (y, z)."""
    dl = np.stack([-vl[:, 2], vl[:, 1]], axis=1)
    dr = np.stack([-vr[:, 2], vr[:, 1]], axis=1)
    rhs = cr[:, 1:3] - cl[:, 1:3]
    det = dl[:, 0] * (-dr[:, 1]) - dl[:, 1] * (-dr[:, 0])
    with np.errstate(divide="ignore", invalid="ignore"):  # parallel lines: at infinity (NaN/inf)
        a = (rhs[:, 0] * (-dr[:, 1]) - rhs[:, 1] * (-dr[:, 0])) / det
    return cl[:, 1] + a * dl[:, 0], cl[:, 2] + a * dl[:, 1]


# ---------------------------------------------------------------------------------------
# the tables
# ---------------------------------------------------------------------------------------
def _grid(spec: Any, lo: float, hi: float, n_default: int, name: str) -> np.ndarray:
    """A regular grid from None (defaults), N, (min, max, N) or an array of equally spaced values."""
    src = "<argument>"
    if spec is None:
        spec = (lo, hi, n_default)
    elif isinstance(spec, (int, np.integer)) and not isinstance(spec, bool):
        spec = (lo, hi, int(spec))
    if isinstance(spec, tuple) and len(spec) == 3:
        a, b, n = spec
        if not (isinstance(n, (int, np.integer)) and n >= 2):
            raise InvalidValueError(src, name, spec, "the number of points must be an integer >= 2")
        if not (math.isfinite(a) and math.isfinite(b) and a < b):
            raise InvalidValueError(src, name, spec, "need finite min < max")
        return np.linspace(float(a), float(b), int(n))
    arr = np.asarray(spec, dtype=float).ravel()
    if arr.size < 2 or not np.all(np.isfinite(arr)) or np.any(np.diff(arr) <= 0):
        raise InvalidValueError(src, name, spec, "need >= 2 finite, strictly increasing values")
    d = np.diff(arr)
    if np.max(np.abs(d - d.mean())) > 1e-9 * max(1.0, abs(arr).max()):
        raise InvalidValueError(src, name, spec, "the grid must be regular (equally spaced) for O(1) lookup")
    return np.linspace(arr[0], arr[-1], arr.size)


def kc_tables(
    vehicle: Vehicle,
    travel: Any = None,
    rack: Any = None,
    *,
    solver: BenchSolver | str | None = None,
    sides: tuple[str, ...] = SIDES,
) -> KCTables:
    """Run the virtual K&C bench on ``vehicle``.

    ``travel``/``rack``: None (default: ``travel_min..travel_max`` in 41 points,
    ``-stroke..+stroke`` in 21), a number of points over that range, ``(min, max, N)``,
    or an array of equally spaced values [m].  ``solver``: a :class:`BenchSolver` (or
    its name in :data:`SOLVERS`); default the hardpoint solver.
    Raises :class:`~offhighway.kinematics.KinematicsError` for a configuration that
    cannot assemble, naming side, travel and rack.
    """
    fs, st = vehicle.front_suspension, vehicle.steering
    tg = _grid(travel, fs.travel_min, fs.travel_max, 41, "travel")
    rg = _grid(rack, -st.stroke, st.stroke, 21, "rack")
    if solver is None:
        solver = HardpointSolver()
    elif isinstance(solver, str):
        solver = bench_solver(solver)
    T, Rk = np.meshgrid(tg, rg, indexing="ij")
    m, n = T.shape
    tables: dict[str, dict[str, np.ndarray]] = {}
    closure = 0.0
    zr = np.zeros(n)
    bounce: dict[str, dict[str, np.ndarray]] = {}
    roll: dict[str, dict[str, np.ndarray]] = {}
    steer: dict[str, dict[str, np.ndarray]] = {}
    mn = m * n
    # the grid, then the 1-D sweeps (bounce and roll at rack 0, steer at travel 0: solved directly,
    # not interpolated), in one batch per side
    trav = np.concatenate([T.ravel(), tg, -tg, zr])
    racks = np.concatenate([Rk.ravel(), np.zeros(2 * m), rg])
    for side in sides:
        p = solver.poses(vehicle, side, trav, racks)
        qs = quantities(vehicle, side, p)
        tables[side] = {k: v[:mn].reshape(m, n) for k, v in qs.items() if not k.startswith("_")}
        if p.closure is not None:
            closure = max(closure, float(np.max(p.closure[:mn])))
        bounce[side] = {k: v[mn : mn + m] for k, v in qs.items()}
        roll[side] = {k: v[mn + m : mn + 2 * m] for k, v in qs.items()}
        steer[side] = {k: v[mn + 2 * m :] for k, v in qs.items()}
    curves: dict[str, np.ndarray] = {}
    if set(sides) == set(SIDES):
        curves = _curves(vehicle, bounce, roll, steer)
    meta: dict[str, Any] = {
        "vehicle": vehicle.name,
        "source": vehicle.source,
        "suspension_type": fs.type,
        "solver": getattr(solver, "name", type(solver).__name__),
        "max_closure": closure,
    }
    kc = KCTables(tg, rg, tables, curves, meta)
    if set(sides) == set(SIDES):
        meta["summary"] = _summary(vehicle, bounce, steer, curves, tg, rg)
        meta["anti_dive_basis"] = [
            float(vehicle.geometry["h_cog"]),
            float(vehicle.geometry["w"]),
            float(vehicle.drive.brake_front_share),
        ]
    return kc


def _curves(
    vehicle: Vehicle,
    bounce: dict[str, dict[str, np.ndarray]],
    roll: dict[str, dict[str, np.ndarray]],
    steer: dict[str, dict[str, np.ndarray]],
) -> dict[str, np.ndarray]:
    out = {}
    L, R = bounce["left"], bounce["right"]
    y, z = _roll_centre(L["_contact"], L["_contact_velocity"], R["_contact"], R["_contact_velocity"])
    out["roll_centre_height"] = z - 0.5 * (L["_contact"][:, 2] + R["_contact"][:, 2])
    out["roll_centre_y"] = y
    # pure roll: left at +travel (bounce sweep), right at -travel (roll sweep)
    Rr = roll["right"]
    y, z = _roll_centre(L["_contact"], L["_contact_velocity"], Rr["_contact"], Rr["_contact_velocity"])
    out["roll_centre_height_roll"] = z - 0.5 * (L["_contact"][:, 2] + Rr["_contact"][:, 2])
    out["roll_centre_y_roll"] = y
    g = vehicle.geometry
    share = vehicle.drive.brake_front_share
    for side in SIDES:
        v = bounce[side]["_contact_velocity"]
        ang = np.arctan2(v[:, 0], v[:, 2])
        out[f"anti_dive_angle_{side}"] = ang
        out[f"anti_dive_{side}"] = _anti_dive(ang, g["h_cog"], g["w"], share)
    dl, dr = steer["left"]["steer"], steer["right"]["steer"]
    out["steer_left"], out["steer_right"] = dl, dr
    # Ackermann: cot(outer) - cot(inner) = kingpin track / wheelbase
    t_kp = _kingpin_track(vehicle)
    left_turn = (dl + dr) > 0
    inner = np.where(left_turn, dl, -dr)
    outer = np.where(left_turn, dr, -dl)
    with np.errstate(divide="ignore", invalid="ignore"):
        ideal = np.arctan(1.0 / (1.0 / np.tan(inner) + t_kp / g["w"]))
        err = outer - ideal
        pct = (inner - outer) / (inner - ideal) * 100.0
    small = np.abs(inner) < 1e-3
    out["ackermann_error"] = np.where(small, np.nan, err)
    out["ackermann_percent"] = np.where(small, np.nan, pct)
    return out


def _kingpin_track(vehicle: Vehicle) -> float:
    """Distance between the two steering axes' ground points at design [m]."""
    ys = []
    for side in SIDES:
        tpl: Any = template_for(vehicle, side)  # a SuspensionTemplate of the corner's type
        low, up = tpl.kingpin(np.zeros((1, tpl.n_unknowns)))
        k = unit(up - low)[0]
        lam = (vehicle.hardpoints_side(side)["B"][2] - low[0, 2]) / k[2]
        ys.append(low[0, 1] + lam * k[1])
    return float(ys[0] - ys[1])


def _summary(
    vehicle: Vehicle,
    bounce: dict[str, dict[str, np.ndarray]],
    steer: dict[str, dict[str, np.ndarray]],
    curves: dict[str, np.ndarray],
    tg: np.ndarray,
    rg: np.ndarray,
) -> dict[str, Any]:
    i0 = int(np.argmin(np.abs(tg)))
    L = bounce["left"]
    deg = 180.0 / math.pi

    def slope(y: np.ndarray) -> float:
        return float(np.polyfit(tg, y, 1)[0])

    doc = {
        "design": {
            "damper_length_m": float(L["damper_length"][i0]),
            "motion_ratio": float(-L["damper_rate"][i0]),
            "camber_deg": float(L["camber"][i0] * deg),
            "toe_deg": float(L["toe"][i0] * deg),
            "caster_deg": float(L["caster"][i0] * deg),
            "kpi_deg": float(L["kpi"][i0] * deg),
            "scrub_radius_m": float(L["scrub_radius"][i0]),
            "trail_m": float(L["trail"][i0]),
            "roll_centre_height_m": float(curves["roll_centre_height"][i0]),
            "anti_dive": float(curves["anti_dive_left"][i0]),
            "at_travel_m": float(tg[i0]),
        },
        "bounce_range_m": [float(tg[0]), float(tg[-1])],
        "camber_change_deg": [
            float((L["camber"][0] - L["camber"][i0]) * deg),
            float((L["camber"][-1] - L["camber"][i0]) * deg),
        ],
        "toe_change_deg": [float((L["toe"][0] - L["toe"][i0]) * deg), float((L["toe"][-1] - L["toe"][i0]) * deg)],
        "camber_gain_deg_per_m": slope(L["camber"]) * deg,
        "bump_steer_deg_per_m": slope(L["toe"]) * deg,
        "wc_dy_range_m": [float(L["wc_dy"].min()), float(L["wc_dy"].max())],
        "wc_dx_range_m": [float(L["wc_dx"].min()), float(L["wc_dx"].max())],
        "motion_ratio_range": [float(-L["damper_rate"].max()), float(-L["damper_rate"].min())],
        "steer_range_deg": [float(steer["left"]["steer"].min() * deg), float(steer["left"]["steer"].max() * deg)],
        "ackermann_percent_at_full_rack": [
            float(curves["ackermann_percent"][0]),
            float(curves["ackermann_percent"][-1]),
        ],
    }
    return doc


def compare(a: KCTables, b: KCTables, quantities_: tuple[str, ...] | None = None) -> dict[str, dict[str, float]]:
    """Largest absolute difference of each table between two benches on the same grid
    (e.g. the hardpoint solver and the multibody model): ``{side: {quantity: max|a-b|}}``."""
    if (
        a.travel.shape != b.travel.shape
        or not np.allclose(a.travel, b.travel)
        or a.rack.shape != b.rack.shape
        or not np.allclose(a.rack, b.rack)
    ):
        raise ValueError("the two tables are not on the same travel x rack grid")
    qs = quantities_ or tuple(TABLE_QUANTITIES)
    return {
        side: {q: float(np.max(np.abs(a.get(side, q) - b.get(side, q)))) for q in qs}
        for side in a.tables
        if side in b.tables
    }

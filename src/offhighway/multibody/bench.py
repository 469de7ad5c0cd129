"""The virtual K&C bench on the multibody model's suspension.

The bench variant of :class:`~offhighway.multibody.model.MultibodyModel` fixes the chassis to
the ground, drops the wheels and gravity, and adds per side a generic joint that prescribes
the **travel**: the chassis-z displacement of the wheel centre A (a point of the upright)
from its design position, bump + -- exactly the kinematics package's travel equation
``A_z(q) - A0_z - travel``.  The rack (steering-cylinder rod travel along
``steering.axis``) is prescribed by the rod's rheonomic joint.  Every configuration of the
grid is one Exudyn static solve (the model then has 0 DOF: the solve is the Newton closure of
the loops), reached by continuation from the previous grid point along a serpentine path.

Quantities per side (same conventions as ``offhighway.kinematics`` and DESIGN.md):

* ``toe`` [rad]: toe-in +; the wheel's forward direction (spin axis x chassis z) projected on
  the chassis xy plane, angle toward the vehicle centre;
* ``camber`` [rad]: wheel top leaning outward +;
* ``caster`` [rad]: steering axis (double wishbone D->K, McPherson D->R2) top leaning rearward +;
* ``wc_dx``, ``wc_dy`` [m]: wheel-centre displacement in chassis x and y (y outward + is
  *not* used: plain chassis y, as the kinematics package reports it unless it says otherwise);
* ``damper_length`` [m]: |R1 - R2| between the strut's force-element ends; ``damper_rate`` [-]:
  d length / d travel (central differences on the grid, one-sided at its edges);
* ``steer`` [rad]: road-wheel angle about chassis z, left turn + (= -toe on the left,
  +toe on the right, plus the design angle);
* ``points``: the upright points of the corner template (``upright_points``: double wishbone
  A, W, K, D, M; McPherson A, W, D, M, R1) [m], ``kingpin_low`` / ``kingpin_up``: the steering
  axis' points [m], and ``R``: upright rotation (chassis axes).
"""

from __future__ import annotations

from dataclasses import dataclass

import exudyn as exu
import numpy as np

from ..errors import GeometryError
from .model import FRONT_CORNERS, SIDES, MultibodyModel


@dataclass
class BenchResult:
    travel: np.ndarray  # (m,)
    rack: np.ndarray  # (n,)
    data: dict  # side -> quantity -> array (m, n) (points: (m, n, 3), R: (m, n, 3, 3))
    residual: float  # largest joint residual over the grid [m]

    def get(self, side: str, quantity: str) -> np.ndarray:
        return self.data[side][quantity]


def _static_settings():
    ss = exu.SimulationSettings()
    ss.staticSolver.verboseMode = 0
    ss.staticSolver.newton.relativeTolerance = 1e-13
    ss.staticSolver.newton.absoluteTolerance = 1e-13
    ss.staticSolver.newton.maxIterations = 30
    ss.staticSolver.useLoadFactor = False
    ss.staticSolver.numberOfLoadSteps = 1
    ss.staticSolver.adaptiveStep = False
    ss.staticSolver.stepInformation = 0
    ss.linearSolver.solverType = exu.LinearSolverType.EigenDense
    ss.show.statistics = False
    ss.show.computationTime = False
    ss.solution.file.write = False
    ss.solution.file.writeInitialValues = False
    return ss


def _solve_to(mdl, ss, vehicle, t_target, r_target):
    """Static solves of the bench model from its current travel and rack to the targets [m], in
    sub-steps of at most 10 mm (continuation: each solve starts from the previous solution)."""
    mbs = mdl.mbs
    t_now, r_now = mdl.travel["left"], mdl.rack
    k = max(1, int(np.ceil(max(abs(t_target - t_now), abs(r_target - r_now)) / 0.01)))
    for s in np.linspace(0, 1, k + 1)[1:]:
        mdl.travel["left"] = mdl.travel["right"] = t_now + s * (t_target - t_now)
        mdl.rack = r_now + s * (r_target - r_now)
        try:
            ok = mbs.SolveStatic(ss, updateInitialValues=True)
        except Exception:  # exudyn.SolverError (singular / no convergence)
            ok = False
        if not ok:
            raise GeometryError(
                vehicle.source,
                "front_suspension.hardpoints",
                {"travel": mdl.travel["left"], "rack": mdl.rack},
                "the suspension does not assemble on the K&C bench (static Newton "
                f"failed; worst joint {mdl.max_residual()})",
            )


#: the bench's default travels [m] and rack positions [m]
DEFAULT_TRAVEL = np.linspace(-0.05, 0.05, 11)
DEFAULT_RACK = np.linspace(-0.1, 0.1, 5)


def kc_bench(vehicle, travel=DEFAULT_TRAVEL, rack=DEFAULT_RACK, model: MultibodyModel | None = None) -> BenchResult:
    """Static solves of the bench model at every (travel[i], rack[j]) [m]; see the module docstring."""
    travel = np.asarray(travel, dtype=float)
    rack = np.asarray(rack, dtype=float)
    mdl = model if model is not None else MultibodyModel(vehicle, bench=True)
    ss = _static_settings()
    m, n = travel.size, rack.size
    names = mdl.corner_template.upright_points
    data = {
        s: {
            "points": {p: np.zeros((m, n, 3)) for p in names},
            "R": np.zeros((m, n, 3, 3)),
            "kingpin_low": np.zeros((m, n, 3)),
            "kingpin_up": np.zeros((m, n, 3)),
            "damper_length": np.zeros((m, n)),
        }
        for s in SIDES
    }
    worst = 0.0
    # continuation: design -> rack sweep at zero travel is not needed; walk the grid from the
    # design point in small steps (the static solve converges from the previous solution)
    order = []
    for j in range(n):
        rows = range(m) if j % 2 == 0 else range(m - 1, -1, -1)
        order.extend((i, j) for i in rows)
    for i, j in order:
        _solve_to(mdl, ss, vehicle, travel[i], rack[j])
        _name, r = mdl.max_residual()
        worst = max(worst, r)
        for side in SIDES:
            tag = FRONT_CORNERS[side]
            c = mdl.corners[tag]
            upr = c.carrier
            p, R = mdl.node_pose(upr)
            d = data[side]
            d["R"][i, j] = R
            for pn in names:
                d["points"][pn][i, j] = p + R @ (c.hp[pn] - upr.cog)
            (b_low, P_low), (b_up, P_up) = c.kingpin
            d["kingpin_low"][i, j] = mdl.point(b_low, P_low)
            d["kingpin_up"][i, j] = mdl.point(b_up, P_up)
            d["damper_length"][i, j] = mdl.strut_length(tag)
    for side in SIDES:
        _derive(data[side], side, travel, vehicle.hardpoints_side(side))
    mdl.travel["left"] = mdl.travel["right"] = 0.0
    mdl.rack = 0.0
    return BenchResult(travel, rack, data, worst)


def _derive(d, side, travel, hp):
    s = 1.0 if side == "left" else -1.0
    A, W = d["points"]["A"], d["points"]["W"]
    a = A - W
    a /= np.linalg.norm(a, axis=-1, keepdims=True)  # outward spin axis
    # toe-in +: forward direction f = z x a_out (left: z x +y = -x ... use outward axis)
    # wheel heading angle psi of the rolling direction in the xy plane, left turn +
    a_left = a * s  # spin axis pointing +y
    steer = np.arctan2(-a_left[..., 0], a_left[..., 1])
    d["steer"] = steer
    d["toe"] = -s * steer  # toe-in: left wheel turned right (-), right wheel left (+)
    d["camber"] = np.arcsin(np.clip(-a[..., 2], -1, 1))  # top outward: outward axis tips down
    kp = d["kingpin_up"] - d["kingpin_low"]
    d["caster"] = np.arctan2(-kp[..., 0], kp[..., 2])
    d["wc_dx"] = A[..., 0] - hp["A"][0]
    d["wc_dy"] = A[..., 1] - hp["A"][1]
    L = d["damper_length"]
    d["damper_rate"] = np.gradient(L, travel, axis=0) if travel.size > 1 else np.zeros_like(L)


class MultibodyBenchSolver:
    """The multibody model's suspension behind the kinematics bench's solver interface
    (:class:`offhighway.kinematics.bench.BenchSolver`): ``kc_tables(vehicle, solver="multibody")``
    derives every K&C quantity from Exudyn static solves of the bench model instead of the
    hardpoint loop solver -- an independent second solver for the same tables.

    Each configuration is a static solve (continuation from the previous one); the travel
    derivatives are central differences over +-``dtravel`` [m] (two more solves).  Both sides
    are set to the same travel on the bench; the side asked for is read."""

    name = "multibody"

    def __init__(self, dtravel: float = 1e-5):
        self.dtravel = float(dtravel)
        self._model = None

    def _bench(self, vehicle):
        if self._model is None or self._model.vehicle is not vehicle:
            self._model = MultibodyModel(vehicle, bench=True)
        return self._model

    def poses(self, vehicle, side, travel, rack):
        from ..kinematics.bench import Poses

        mdl = self._bench(vehicle)
        ss = _static_settings()
        tag = FRONT_CORNERS[side]
        c = mdl.corners[tag]
        A0 = c.A0
        travel = np.asarray(travel, dtype=float)
        rack = np.asarray(rack, dtype=float)
        n = travel.size
        out = {k: np.zeros((3, n, 3)) for k in ("origin", "low", "up")}
        R = np.zeros((3, n, 3, 3))
        length = np.zeros((3, n))
        closure = np.zeros(n)
        for k in range(n):
            for d, dt in enumerate((0.0, self.dtravel, -self.dtravel)):
                _solve_to(mdl, ss, vehicle, travel[k] + dt, rack[k])
                p, Rk = mdl.node_pose(c.carrier)
                R[d, k] = Rk
                out["origin"][d, k] = p + Rk @ (A0 - c.carrier.cog)
                (b_low, P_low), (b_up, P_up) = c.kingpin
                out["low"][d, k] = mdl.point(b_low, P_low)
                out["up"][d, k] = mdl.point(b_up, P_up)
                length[d, k] = mdl.strut_length(tag)
                if d == 0:
                    closure[k] = mdl.max_residual()[1]
        h2 = 2.0 * self.dtravel
        return Poses(
            R=R[0],
            origin=out["origin"][0],
            dR_dtravel=(R[1] - R[2]) / h2,
            dorigin_dtravel=(out["origin"][1] - out["origin"][2]) / h2,
            kingpin_low=out["low"][0],
            kingpin_up=out["up"][0],
            damper_length=length[0],
            damper_rate=(length[1] - length[2]) / h2,
            closure=closure,
        )

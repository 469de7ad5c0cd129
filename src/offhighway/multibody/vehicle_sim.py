"""The full-vehicle simulation on the multibody model: tyres, drive/brake torques, static
equilibrium, the standard output channels.

Loads: per wheel an Exudyn force (tyre force at the wheel centre) and torque (tyre moment about
the centre + drive/brake torque about the spin axis), and per carrier (front upright / chassis)
the reaction of the drive/brake torque.  One Python ``PreNewtonResidualUserFunction`` reads the
ODE2 coordinates and velocities once and calls the compiled :func:`.tires.tires_eval` (the shared
:func:`offhighway.wheel.tire_on_road.tire_on_grid` per wheel, transient slips integrated over the step),
then writes the twelve load vectors; a ``SystemJacobianUserFunction`` adds the tyres' vertical
stiffness, the slip damping of the relaxation step and the brake's viscous term to Newton's
matrix (compiled :func:`.tires.jacobian_triplets`; convergence only, the residual is exact).

Hydro-pneumatic front struts (:mod:`.hydro`): their states (gas temperatures, oil volume) are
advanced by the strut's force user function over the step by the trapezoidal rule at every Newton
iterate and committed in :meth:`VehicleSimulation.commit` at the converged state, like the
transient slips; :meth:`VehicleSimulation.settle` levels them (oil) to hold the design position.
An external chassis load (``load_point``): one Exudyn force on the chassis, vertical (inertial),
set by :meth:`VehicleSimulation.set_chassis_load`.

Drive and brake torques: the shared law of :mod:`offhighway.wheel.torques` (4WD split, brake
smoothed on the spin relative to the carrier), acting between the wheel and its carrier (upright
in front, chassis at the rear).
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

import exudyn as exu
import numpy as np

from ..channels import AXLES, has_strut, standard_channels
from ..errors import NoEquilibriumError, SimulationError, SlidingError, TippingError
from ..result import Result
from ..road.base import RoadExtentError, is_level_plane
from ..road.grid import RoadGrid, grid_height_normal_s, sample_road
from ..wheel.torques import BRAKE_EPS, HOLD_RATE, hold_torque, spin_torque, wheel_shares
from ..wheel.loads import LIFT_FRACTION, airborne, load_transfer_ratio, peak_lateral_force
from ..wheel.tire_on_road import vehicle_contact_layers
from .euler_parameters import g_matrices, rotation_matrices
from .model import CORNERS, MultibodyModel
from .tires import COL, MODE_DYNAMIC, MODE_HELD, MODE_VERTICAL, N_OUT, TireSet, jacobian_triplets, tires_eval

#: stiffness [N/m, N m/rad] of the touch-down "crane" that holds the chassis in the road plane (its
#: two in-plane directions and the rotation about the road normal) while the tyres carry no
#: horizontal force: ~1e3 x the tyres' vertical stiffness, so the chassis yields micrometres
CRANE_STIFFNESS = 1e9
#: the crane's stiffness steps [N/m, N m/rad] of the held solve's continuation (used where Newton
#: finds no equilibrium straight from the touch-down pose: steep slopes, a wheel lifting): the crane
#: hands the downhill weight over to the tyres in steps, each solve starting from the last
CRANE_RAMP = (CRANE_STIFFNESS, 1e7, 3e6, 1e6, 3e5, 1e5, 3e4, 1e4, 3e3, 0.0)
#: with one wheel lifted, a second one below this share of the mean wheel load where Newton finds no
#: equilibrium means the vehicle tips (not slides)
SLIGHT_FRACTION = 0.05


@dataclass
class MbStaticState:
    """The multibody model's held static equilibrium (:meth:`VehicleSimulation.settle` with
    ``held=True``) and what it carries.

    ``fz``, ``fx``, ``fy`` [N]: the tyres' W-axis forces per wheel (``fz`` the wheel loads, 0.0 for a
    lifted wheel); ``deflection`` [m]: the carcass deflections (u, v) per wheel; ``brake`` [N m]: the
    torque each brake holds (the tyre's moment about the spin axis, + forward); ``touchdown``: the
    wheel loads of the touch-down pose [N]; ``q``, ``anchor``: total ODE2 coordinates of the held
    state and of the touch-down pose; ``slope`` [rad]: the road's largest slope under the wheels;
    ``lifted``: the wheels below :data:`LIFT_FRACTION` of the mean load; ``solve_s`` [s]: wall time
    of the whole settle; ``strut``: per side the oil volume added [m^3] and the strut length [m]
    (hydro-pneumatic struts only)."""

    fz: dict
    fx: dict
    fy: dict
    deflection: dict
    brake: dict
    touchdown: dict
    q: np.ndarray
    anchor: np.ndarray
    slope: float
    lifted: tuple
    solve_s: float
    strut: dict | None = field(default=None)


def _fmt(fz: dict) -> str:
    return "loads " + ", ".join(f"{t} {f:.0f} N" for t, f in fz.items())


def _quat_mul(a, b):
    """Product a * b of two quaternions (scalar first)."""
    return np.array(
        [
            a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
        ]
    )


def default_grid(road, extent=(-30.0, 60.0, -6.0, 6.0)) -> RoadGrid:
    """``road`` sampled around the vehicle at rest (for settling and bench use without a maneuver)."""
    d = (1.0, 1.0) if is_level_plane(road) else (0.01, 0.05)
    return sample_road(road, *extent, dx=d[0], dy=d[1])


class VehicleSimulation:
    """A :class:`MultibodyModel` with tyres and torques, ready to settle and run.

    ``road``: a :class:`~offhighway.road.grid.RoadGrid` (the maneuver's sampled road,
    shared with the real-time model) or any Road (sampled by :func:`default_grid`); ``shift``:
    (x, y) of the model origin in the grid's frame.  ``tires``: ``"mf"`` (MF 5.2 with transient
    slips) or ``"vertical"`` (vertical force only -- a conservative tyre for energy checks when
    ``tire_damping=False``).  ``step`` [s]: the integration step (the slip states are advanced
    over it).
    """

    def __init__(
        self,
        vehicle,
        road,
        *,
        step: float = 1e-3,
        shift=(0.0, 0.0),
        combined: bool = True,
        strut_impl="auto",
        tires="mf",
        tire_damping: bool = True,
        model: MultibodyModel | None = None,
        strut=None,
        load_point=None,
    ):
        if tires not in ("mf", "vertical"):
            raise ValueError("tires must be 'mf' or 'vertical'")
        self.vehicle = vehicle
        self.model = model or MultibodyModel(vehicle, strut_impl=strut_impl, strut=strut)
        self.mbs = self.model.mbs
        self.grid = road if isinstance(road, RoadGrid) else default_grid(road)
        self.tire_kind = tires
        self.static_mode = False
        self.regularize = 0.0
        self.h = float(step)
        m = self.model
        self.hydro = m.hydro  # the hydro-pneumatic struts' states (None: spring + damper)
        if self.hydro is not None:
            self.hydro.h = self.h
        self.strut_settle = None
        tags = [t for t in CORNERS]
        self.tags = tags
        pairs = []
        for tag in tags:
            c = m.corners[tag]
            pairs.append((vehicle.tire("front" if c.front else "rear"), c.side))
        self._tire_args = (pairs, combined, tire_damping)
        self.tires = TireSet.build(
            pairs,
            self.grid,
            combined=combined,
            x_shift=shift[0],
            y_shift=shift[1],
            vertical_damping=tire_damping,
            layers=vehicle_contact_layers(vehicle, self.grid),
        )
        self.drive_split, self.brake_split = wheel_shares(vehicle.drive)
        self.brake_eps = BRAKE_EPS
        self.drive_split_l, self.brake_split_l = self.drive_split.tolist(), self.brake_split.tolist()
        self.drive_torque = 0.0
        self.brake_torque = 0.0
        self.post = np.zeros(4)  # post lift under each wheel [m] at the step's end time
        self.vpost = np.zeros(4)  # and its rate [m/s]
        self.st0 = np.zeros((4, 6))  # transient slips and their inputs/rates at the step start
        self._unloaded = np.zeros(4, dtype=bool)
        # the static brake hold law (the driver's brake_hold): in a run, hold_torque with the damping
        # HOLD_RATE * I_spin; in the held static solve the same law on the rotation angle relative
        # to the carrier (a spring HOLD_RATE * I_spin [N m/rad] that makes the spin determinate)
        self.brake_hold = False
        self.held = False  # the held static solve is running (MODE_HELD)
        self.q_anchor = None  # total coordinates of the touch-down pose (MODE_HELD's origin)
        self.hold_brake_torque = 0.0  # brake capacity [N m, all wheels] of the held static solve
        self.crane = None  # (p0 [3], R0 [3x3], n0 [3]) while the touch-down crane holds
        self.crane_k = CRANE_STIFFNESS  # its stiffness [N/m, N m/rad]
        self.static = None  # the last held static state (:class:`.statics.MbStaticState`)
        self.slope = 0.0  # the road's largest slope under the wheels at the last settle [rad]
        mbs = self.mbs
        self.loads = []
        for tag in tags:
            c = m.corners[tag]
            w = c.wheel
            lf = mbs.CreateForce(
                itemNumber=w.obj, localPosition=(c.A0 - w.cog).tolist(), loadVector=[0, 0, 0], show=False
            )
            lt = mbs.CreateTorque(itemNumber=w.obj, loadVector=[0, 0, 0], show=False)
            lr = mbs.CreateTorque(itemNumber=c.carrier.obj, loadVector=[0, 0, 0], show=False)
            self.loads.append((lf, lt, lr))
        # the touch-down crane's force and torque on the chassis (zero unless it holds)
        self.crane_loads = (
            mbs.CreateForce(itemNumber=m.chassis.obj, loadVector=[0.0, 0.0, 0.0], show=False),
            mbs.CreateTorque(itemNumber=m.chassis.obj, loadVector=[0.0, 0.0, 0.0], show=False),
        )
        # an external chassis load (a ballast): vertical force at a chassis point, global frame
        self.chassis_load = None
        if load_point is not None:
            ch = m.chassis
            self.chassis_load = mbs.CreateForce(
                itemNumber=ch.obj,
                loadVector=[0.0, 0.0, 0.0],
                show=False,
                localPosition=(np.asarray(load_point, dtype=float) - ch.cog).tolist(),
            )
        mbs.SetPreNewtonResidualUserFunction(self._pre_newton)
        mbs.SetSystemJacobianUserFunction(self._jacobian)
        mbs.Assemble()
        for b in m.bodies.values():
            b.ode2 = int(mbs.GetNodeODE2Index(b.node))
        self.n_ode2 = mbs.systemData.GetODE2Coordinates().size
        self.qref = np.asarray(
            mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Reference), dtype=float
        ).copy()
        self.widx = np.array([m.corners[t].wheel.ode2 for t in tags], dtype=np.int64)
        self.cidx = np.array([m.corners[t].carrier.ode2 for t in tags], dtype=np.int64)
        self.loc = np.array([m.corners[t].A0 - m.corners[t].wheel.cog for t in tags], dtype=float)
        self.ax0 = np.array([m.corners[t].axis0 for t in tags], dtype=float)
        # spin inertia of each wheel about its axis [kg m^2] (the hold law's damping scale)
        self.i_spin = np.array([float(a @ m.corners[t].wheel.inertia @ a) for t, a in zip(tags, self.ax0)])
        self.hold_k = HOLD_RATE * self.i_spin
        # the coordinates the held tyre chain reads: the wheel nodes and their carriers' rotations
        self.held_index = np.unique(
            np.concatenate(
                [
                    np.concatenate([np.arange(iw, iw + 7), np.arange(ic + 3, ic + 7)])
                    for iw, ic in zip(self.widx, self.cidx)
                ]
            )
        )
        self.q_design = np.asarray(
            mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Initial), dtype=float
        ).copy()
        self.out = np.zeros((4, N_OUT))
        self.error = None
        self.n_eval = 0
        self.t_eval = 0.0
        self.t_kernel = 0.0
        self.n_jac = 0

    # ------------------------------------------------------------------ user functions
    @property
    def tyres(self) -> TireSet:
        """The four tyres' set, by its former name: deprecated, :attr:`tires` is the one spelling
        of identifiers (a :class:`DeprecationWarning`)."""
        warnings.warn(
            "VehicleSimulation.tyres is deprecated: use VehicleSimulation.tires", DeprecationWarning, stacklevel=2
        )
        return self.tires

    def evaluate(self, q, qt, out, *, mode=None, stiff=False) -> int:
        """The four tyres at total coordinates ``q`` and velocities ``qt`` into ``out``; returns the
        number of wheels off the road grid."""
        if mode is None:
            if self.held:
                mode = MODE_HELD
            else:
                mode = MODE_VERTICAL if (self.static_mode or self.tire_kind == "vertical") else MODE_DYNAMIC
        if mode == MODE_HELD:
            qt = q - self.q_anchor  # the pose change from touch-down, as velocities over unit time
        ty = self.tires
        return tires_eval(
            q,
            qt,
            self.widx,
            self.cidx,
            self.loc,
            self.ax0,
            ty.tp,
            ty.vt,
            ty.extra,
            ty.rhead,
            ty.rz,
            self.post,
            self.vpost,
            self.st0,
            self.h,
            mode,
            ty.combined,
            stiff,
            out,
        )

    def _apply(self, out):
        mbs = self.mbs
        set_load = mbs.SetLoadParameter
        o = out[:, :11].tolist()
        if self.crane is not None:
            self._apply_crane()
        if self.static_mode and not self.held:
            for i, (lf, lt, lr) in enumerate(self.loads):
                set_load(lf, "loadVector", o[i][0:3])
                set_load(lt, "loadVector", o[i][3:6])
                set_load(lr, "loadVector", [0.0, 0.0, 0.0])  # no torques (a held solve may have left some)
            return
        td, tb, eps = self.drive_torque, self.brake_torque, self.brake_eps
        if self.held:
            td, tb = 0.0, self.hold_brake_torque
        hold = self.held or self.brake_hold
        ds, bs, hk = self.drive_split_l, self.brake_split_l, self.hold_k.tolist()
        for i, (lf, lt, lr) in enumerate(self.loads):
            w = o[i]
            if hold:
                # the brake holds statically; held solve: w[10] is the angle relative to the carrier
                tq = hold_torque(td, tb, ds[i], bs[i], w[10], w[3] * w[6] + w[4] * w[7] + w[5] * w[8], hk[i])
            else:
                tq = spin_torque(td, tb, ds[i], bs[i], w[10], eps)
            sx, sy, sz = w[6] * tq, w[7] * tq, w[8] * tq
            set_load(lf, "loadVector", w[0:3])
            set_load(lt, "loadVector", [w[3] + sx, w[4] + sy, w[5] + sz])
            set_load(lr, "loadVector", [-sx, -sy, -sz])

    def _pre_newton(self, mbs, t, newtonIt, discontinuousIt):
        t0 = time.perf_counter()
        try:
            sd = mbs.systemData
            q = sd.GetODE2Coordinates() + self.qref
            qt = sd.GetODE2Coordinates_t()
            t1 = time.perf_counter()
            off = self.evaluate(q, qt, self.out)
            self.t_kernel += time.perf_counter() - t1
            if off:
                bad = [self.tags[i] for i in range(4) if self.out[i, COL["ok"]] == 0.0]
                k = self.tags.index(bad[0])
                when = "in the static equilibrium" if self.static_mode else f"at t = {t:.6g} s"
                raise SimulationError(
                    f"multibody: wheel {', '.join(bad)} left the road (its sampled grid) {when}, at x, y = {self.out[k, COL['c_x']]:.3f}, "
                    f"{self.out[k, COL['c_y']]:.3f} m (model frame)"
                )
            self._apply(self.out)
        except Exception as exc:  # kept and re-raised as a SimulationError by the caller
            if self.error is None:
                tag = ", ".join(self.tags[i] for i in range(4) if self.out[i, COL["ok"]] == 0.0) or "?"
                self.error = (t, tag, exc)
            raise
        self.n_eval += 1
        self.t_eval += time.perf_counter() - t0

    def _jacobian(self, mbs, t, fODE2, fODE2_t, fODE1):
        """Tyre and brake terms of Newton's matrix (:func:`.tires.jacobian_triplets`)."""
        self.n_jac += 1
        n = self.n_ode2
        q = mbs.systemData.GetODE2Coordinates() + self.qref
        dyn = not (self.static_mode or self.tire_kind == "vertical")
        if self.held:
            trip = self._held_triplets(q, fODE2)
        else:
            if dyn:
                qt = mbs.systemData.GetODE2Coordinates_t()
                out = np.zeros((4, N_OUT))
                self.evaluate(q, qt, out, stiff=True)
                if self.brake_hold:
                    brake_c = self.hold_k * self._holding(out, self.drive_torque, self.brake_torque)
                else:
                    th = np.tanh(out[:, COL["omega_rel"]] / self.brake_eps)
                    brake_c = self.brake_split * self.brake_torque / self.brake_eps * (1.0 - th * th)
            else:
                out = self.out
                brake_c = np.zeros(4)
            trip = jacobian_triplets(q, self.widx, self.cidx, out, self.tires.cz, brake_c, fODE2, fODE2_t, dyn)
        if self.crane is not None:
            trip = np.vstack([trip, self._crane_triplets(q, fODE2)])
        if self.regularize > 0.0:
            reg = np.zeros((n, 3))
            reg[:, 0] = reg[:, 1] = np.arange(n)
            reg[:, 2] = -self.regularize * fODE2
            trip = np.vstack([trip, reg])
        mc = exu.MatrixContainer()
        mc.SetWithSparseMatrix(trip, n, n, useDenseMatrix=False)
        return mc

    def _held_loads(self, q) -> np.ndarray:
        """The generalized forces of the tyres and the holding brakes in the held static solve at
        total coordinates ``q``, on the coordinates :attr:`held_index` (wheel nodes, carrier
        rotations): force on the wheel, ``2 G^T M`` of the moments on wheel and carrier."""
        out = np.zeros((4, N_OUT))
        self.evaluate(q, None, out)
        tb, bs, hk = self.hold_brake_torque, self.brake_split, self.hold_k
        Q = np.zeros(q.shape[0])
        for i in range(4):
            o = out[i]
            s = o[6:9]
            tq = hold_torque(0.0, tb, 0.0, bs[i], o[10], o[3:6] @ s, hk[i])
            iw, ic = self.widx[i], self.cidx[i]
            Q[iw : iw + 3] += o[0:3]
            Q[iw + 3 : iw + 7] += 2.0 * g_matrices(q[None, iw + 3 : iw + 7])[0].T @ (o[3:6] + tq * s)
            Q[ic + 3 : ic + 7] -= 2.0 * g_matrices(q[None, ic + 3 : ic + 7])[0].T @ (tq * s)
        return Q[self.held_index]

    def _held_triplets(self, q, fODE2):
        """Newton's matrix terms of the tyres and brakes in the held static solve: the forward
        differences of :meth:`_held_loads` over the coordinates they depend on (the held tyre chain
        couples the wheel, its carrier, the load and the road's slope: a few hundred microseconds
        per Jacobian, and Newton converges quadratically)."""
        idx = self.held_index
        q = np.asarray(q, dtype=float)
        Q0 = self._held_loads(q)
        J = np.empty((idx.size, idx.size))
        d = 1e-7
        qp = q.copy()
        for k, j in enumerate(idx):
            qp[j] = q[j] + d
            J[:, k] = (self._held_loads(qp) - Q0) / d
            qp[j] = q[j]
        r, c = np.meshgrid(idx, idx, indexing="ij")
        return np.column_stack([r.ravel(), c.ravel(), J.ravel() * fODE2])

    def _holding(self, out, drive_torque, brake_torque) -> np.ndarray:
        """Per wheel 1.0 where the hold law holds (the torque it needs is below the brake's
        capacity), 0.0 where the brake slips or is off."""
        want = np.empty(4)
        for i in range(4):
            o = out[i]
            other = o[3:6] @ o[6:9]  # the tyre moment about the spin axis
            want[i] = other + drive_torque * self.drive_split[i] + self.hold_k[i] * o[COL["omega_rel"]]
        return (np.abs(want) < brake_torque * self.brake_split).astype(float)

    # ------------------------------------------------------------------ touch-down crane
    def _crane_state(self, q):
        """The chassis CoG [3] and rotation matrix of total coordinates ``q``."""
        i = self.model.chassis.ode2
        e = q[i + 3 : i + 7] / np.linalg.norm(q[i + 3 : i + 7])
        return q[i : i + 3], rotation_matrices(e[None])[0]

    def _apply_crane(self):
        """The crane's force and torque on the chassis: springs on the in-plane CoG displacement and on
        the rotation about the road normal from the laid pose (the normal direction and the two
        tilts stay free)."""
        p0, R0, n0 = self.crane
        q = self.mbs.systemData.GetODE2Coordinates() + self.qref
        p, R = self._crane_state(q)
        d = p - p0
        d -= (d @ n0) * n0
        Rr = R @ R0.T
        th = 0.5 * np.array([Rr[2, 1] - Rr[1, 2], Rr[0, 2] - Rr[2, 0], Rr[1, 0] - Rr[0, 1]])
        lf, lt = self.crane_loads
        self.mbs.SetLoadParameter(lf, "loadVector", (-self.crane_k * d).tolist())
        self.mbs.SetLoadParameter(lt, "loadVector", (-self.crane_k * (th @ n0) * n0).tolist())

    def _crane_triplets(self, q, fODE2):
        """The crane's stiffness in Newton's matrix (RHS convention)."""
        _p0, _R0, n0 = self.crane
        i = self.model.chassis.ode2
        P = np.eye(3) - np.outer(n0, n0)
        G = g_matrices((q[i + 3 : i + 7])[None])[0]
        Kr = -self.crane_k * 4.0 * G.T @ np.outer(n0, n0) @ G
        rows = []
        for blk, off in ((-self.crane_k * P, i), (Kr, i + 3)):
            r, c = np.meshgrid(np.arange(blk.shape[0]) + off, np.arange(blk.shape[1]) + off, indexing="ij")
            rows.append(np.column_stack([r.ravel(), c.ravel(), blk.ravel() * fODE2]))
        return np.vstack(rows)

    def _set_crane(self, on: bool):
        """Hold the chassis in the road plane at its current (laid) pose, or let it go."""
        self.crane_k = CRANE_STIFFNESS
        if not on:
            self.crane = None
            for ld in self.crane_loads:
                self.mbs.SetLoadParameter(ld, "loadVector", [0.0, 0.0, 0.0])
            return
        CT = exu.ConfigurationType
        q = np.asarray(self.mbs.systemData.GetODE2Coordinates(configuration=CT.Initial)) + self.qref
        p, R = self._crane_state(q)
        self.crane = (p.copy(), R.copy(), R[:, 2].copy())

    def set_chassis_load(self, force: float):
        """The external chassis load's vertical force [N] (inertial z, up +)."""
        self.mbs.SetLoadParameter(self.chassis_load, "loadVector", [0.0, 0.0, float(force)])

    def commit(self, out=None):
        """End of a converged step: evaluate the tyres at the converged state and make its
        transient slips (and their inputs and rates) the next step's start values; the same for the
        hydro-pneumatic struts' states (gas temperatures, oil volume: advanced over the step at the
        converged compression and rate).  Returns the tyre evaluation (4, N_OUT)."""
        hy = self.hydro
        if hy is not None:
            for tag in hy.tags:
                hy.commit(tag, *self.model.strut_motion(tag))
        sd = self.mbs.systemData
        if out is None:
            out = np.zeros((4, N_OUT))
        self.evaluate(sd.GetODE2Coordinates() + self.qref, sd.GetODE2Coordinates_t(), out)
        # an unloaded (airborne) tyre's transient slips decay to zero inside tire_on_grid (shared
        # with the real-time model), so a wheel lands undeflected
        self.st0[:, 0] = out[:, COL["defl_x"]]
        self.st0[:, 1] = out[:, COL["defl_y"]]
        self.st0[:, 2] = out[:, COL["u_kappa"]]
        self.st0[:, 3] = out[:, COL["u_alpha"]]
        self.st0[:, 4] = out[:, COL["rate_kappa"]]
        self.st0[:, 5] = out[:, COL["rate_alpha"]]
        return out

    # ------------------------------------------------------------------ static equilibrium
    def settle(
        self,
        tol: float = 1e-9,
        strut_tol: float = 1e-6,
        max_passes: int = 6,
        *,
        held: bool = False,
        brake_torque: float | None = None,
    ) -> dict:
        """Static equilibrium at rest; returns the tyre loads [N] per corner (W-axis ``fz``).

        Default (``held=False``): gravity, struts and vertical tyre forces (no horizontal tyre forces
        and no torques).  On a level road the free directions (chassis x, y, yaw, wheel spins) carry
        zero load; a tiny Jacobian regularisation keeps Newton's matrix regular (the residual is
        exact).  On a sloped road this is the *touch-down pose* (the real-time model's
        ``static_state``): the bodies are first laid on the plane through the road under the wheels
        (:meth:`lay_on_road`), and a stiff "crane" (:data:`CRANE_STIFFNESS`) holds the chassis CoG in
        the road plane and its rotation about the road normal while heave, roll, pitch and the front
        travels settle -- the downhill weight component, which no vertical tyre force can hold,
        goes into the crane.

        ``held=True``: the **held static equilibrium** (the real-time model's
        the real-time model's held static state, the same compatible solution): from the
        touch-down pose, the crane released, every wheel locked to its carrier by the brakes (the
        static hold law :func:`offhighway.wheel.torques.hold_torque` with ``brake_torque`` [N m, all
        wheels, split by ``brake_front_share``] of capacity) and each tyre's carcass deflections
        the slip displacements of the pose change from touch-down (:data:`.tires.MODE_HELD`).  The
        result is kept in :attr:`static` (:class:`MbStaticState`) and as the tyres' starting slip
        states, so a run started from it at zero speed stays at rest.  A wheel may lift (zero load:
        a three-wheel stance).  No equilibrium raises :class:`~offhighway.errors.TippingError`
        (two wheels lift, or Newton finds none with a wheel unloading),
        :class:`~offhighway.errors.SlidingError` (tyres beyond their friction, a brake beyond its
        capacity) or :class:`~offhighway.errors.NoEquilibriumError`, each with one line of numbers.

        With hydro-pneumatic struts the levelled state at rest holds the design position: settle
        with the strut's design state (no oil added, states held), set each strut's oil to hold the
        force it carries there at the design position (:meth:`HydroStrut.levelled_oil`), settle
        again, until both compressions are below ``strut_tol`` [m] (at most ``max_passes``
        solves; the passes and compressions in :attr:`strut_settle`).  The held solve levels again
        from the touch-down's oil, so each strut holds its design length at its own load.  The
        controller starts idle, the start derivatives are evaluated at the settled state."""
        t0 = time.perf_counter()
        self.static = None
        self.held = False
        self.slope = self.lay_on_road()
        self._set_crane(self.slope > 0.0)
        try:
            fz = self._levelled(tol, strut_tol, max_passes, fresh=True, settle_once=self._settle_once)
        finally:
            self._set_crane(False)
        if not held:
            self._check_within_travel(fz)
            return fz
        if brake_torque is None:
            brake_torque = float(self.vehicle.drive.max_brake_torque)
        if not (brake_torque > 0.0 and np.isfinite(brake_torque)):
            from ..errors import InvalidValueError

            raise InvalidValueError(
                "<argument>", "brake_torque", brake_torque, "the held static solve needs a brake capacity > 0 N m"
            )
        return self._held_settle(tol, strut_tol, max_passes, float(brake_torque), fz, t0)

    def _levelled(self, tol, strut_tol, max_passes, *, fresh, settle_once):
        """One static solve, or the hydro struts' levelling loop of solves (see :meth:`settle`);
        ``fresh``: start the struts from their design state (else from their present oil)."""
        hy = self.hydro
        if hy is None:
            return settle_once(tol)
        strut = hy.strut
        h = hy.h
        hy.h = 0.0  # states held in the static solve
        hy.q[:] = 0.0
        hy.mem[:] = 0.0
        try:
            for tag in hy.tags:
                state = strut.initial_state() if fresh else hy.state0[hy.index[tag]].copy()
                hy.set_state(tag, state, self.model.strut_motion(tag)[0])
            history = []
            for n in range(1, max_passes + 1):
                fz = settle_once(tol)
                x = {tag: self.model.strut_motion(tag)[0] for tag in hy.tags}
                history.append(x)
                if all(abs(v) < strut_tol for v in x.values()) or n == max_passes:
                    break
                for tag in hy.tags:
                    F = hy.static_force(tag, x[tag])
                    hy.set_state(tag, strut.initial_state(force=F), x[tag])
        finally:
            hy.h = h
        for tag in hy.tags:
            hy.set_state(tag, hy.state0[hy.index[tag]].copy(), x[tag], 0.0)
        self.strut_settle = {
            "passes": len(history),
            "x": history[-1],
            "history": history,
            "force": {tag: float(hy.force[hy.index[tag]]) for tag in hy.tags},
            "oil_volume": {tag: float(hy.state0[hy.index[tag], 2]) for tag in hy.tags},
        }
        return fz

    def _held_levelled(self, tol, strut_tol, settle_once, max_solves: int = 16):
        """The held solve; with hydro-pneumatic struts, the oil volumes that bring both struts to
        their design length at their held loads, by Broyden's method on (oil) -> (compression): the
        first step is the level road's (each strut's oil for its present force at the design
        position), the next ones use the secant information (on a cross slope the struts interact
        through the held tyres, and the plain fixed-point step converges slowly, ~0.8 per solve).
        Each solve starts from the last one; the states are held in the static solve."""
        hy = self.hydro
        if hy is None:
            return settle_once(tol)
        strut = hy.strut
        h = hy.h
        hy.h = 0.0
        hy.q[:] = 0.0
        hy.mem[:] = 0.0
        tags = hy.tags
        state = {tag: hy.state0[hy.index[tag]].copy() for tag in tags}
        history = []

        def solve(oil):
            for k, tag in enumerate(tags):
                st = state[tag].copy()
                st[2] = oil[k]
                hy.set_state(tag, st, self.model.strut_motion(tag)[0])
            fz = settle_once(tol)
            x = np.array([self.model.strut_motion(tag)[0] for tag in tags])
            history.append(dict(zip(tags, x.tolist())))
            return fz, x

        try:
            oil = np.array([state[tag][2] for tag in tags])
            fz, x = solve(oil)
            J = None
            while np.max(np.abs(x)) >= strut_tol and len(history) < max_solves:
                if J is None:
                    new = np.array(
                        [strut.initial_state(force=hy.static_force(tag, x[k]))[2] for k, tag in enumerate(tags)]
                    )
                    d = new - oil
                    J = np.diag(np.where(d != 0.0, -x / np.where(d != 0.0, d, 1.0), 1.0))
                else:
                    d = -np.linalg.solve(J, x)
                fz, x_new = solve(oil + d)
                J = J + np.outer((x_new - x) - J @ d, d) / (d @ d)
                oil, x = oil + d, x_new
        finally:
            hy.h = h
        for tag in tags:
            hy.set_state(tag, hy.state0[hy.index[tag]].copy(), self.model.strut_motion(tag)[0], 0.0)
        self.strut_settle = {
            "passes": len(history),
            "x": history[-1],
            "history": history,
            "force": {tag: float(hy.force[hy.index[tag]]) for tag in tags},
            "oil_volume": {tag: float(hy.state0[hy.index[tag], 2]) for tag in tags},
        }
        return fz

    def _held_settle(self, tol, strut_tol, max_passes, brake_torque, fz_ref, t0):
        """The held solve from the touch-down pose just settled (see :meth:`settle`)."""
        CT = exu.ConfigurationType
        sd = self.mbs.systemData
        q_ref = np.asarray(sd.GetODE2Coordinates(configuration=CT.Initial), dtype=float) + self.qref
        self.q_anchor = q_ref.copy()
        self.hold_brake_torque = brake_torque
        deg = np.degrees(self.slope)
        lift = LIFT_FRACTION * sum(fz_ref.values()) / 4.0
        self._touch_out = self.out.copy()
        self.held = True
        self._last_good = None
        try:
            try:
                fz = self._held_levelled(tol, strut_tol, self._static_solve)
            except SimulationError:
                # Newton found no equilibrium straight from touch-down: hand the downhill weight over
                # from the crane in steps
                self.error = None
                fz = self._held_levelled(tol, strut_tol, self._ramped_solve)
            out = self.out.copy()
            self.evaluate(
                np.asarray(sd.GetODE2Coordinates(configuration=CT.Initial)) + self.qref, None, out, stiff=False
            )
        except SimulationError as exc:
            raise self._no_hold(exc, deg, lift) from None
        finally:
            self.held = False
        if not np.all(np.isfinite(out)):
            raise NoEquilibriumError(
                f"multibody: no static state on the {deg:.2f} deg slope: non-finite tyre forces in the held solve"
            )
        lifted = [t for t, f in fz.items() if f < lift]
        if len(lifted) >= 2:
            raise TippingError(
                f"multibody: no static state on the {deg:.2f} deg slope: wheels {', '.join(lifted)} lift ({_fmt(fz)})"
            )
        # the tyres' starting slip states: the held deflections, at rest
        self.st0[:] = 0.0
        self.st0[:, 0] = out[:, COL["defl_x"]]
        self.st0[:, 1] = out[:, COL["defl_y"]]
        # (a front wheel may rest on a stop here: on a steep slope the stop carries part of the load)
        st = None
        if self.hydro is not None:
            st = {
                tag: {
                    "oil_volume": float(self.hydro.state0[self.hydro.index[tag], 2]),
                    "damper_length": float(self.model.strut_length(tag)),
                }
                for tag in self.hydro.tags
            }
        tags = self.tags
        self.static = MbStaticState(
            fz=dict(fz),
            fx={t: float(out[i, COL["fx"]]) for i, t in enumerate(tags)},
            fy={t: float(out[i, COL["fy"]]) for i, t in enumerate(tags)},
            deflection={t: (float(out[i, COL["defl_x"]]), float(out[i, COL["defl_y"]])) for i, t in enumerate(tags)},
            brake={t: float(out[i, 3:6] @ out[i, 6:9]) for i, t in enumerate(tags)},
            touchdown=dict(fz_ref),
            q=np.asarray(sd.GetODE2Coordinates(configuration=CT.Initial)) + self.qref,
            anchor=q_ref,
            slope=self.slope,
            lifted=tuple(lifted),
            solve_s=time.perf_counter() - t0,
            strut=st,
        )
        return fz

    def _ramped_solve(self, tol):
        """The held solve by continuation from the touch-down pose: static solves with the crane's
        stiffness stepped down :data:`CRANE_RAMP` to zero, each from the last."""
        CT = exu.ConfigurationType
        sd = self.mbs.systemData
        sd.SetODE2Coordinates((self.q_anchor - self.qref).tolist(), configuration=CT.Initial)
        self._set_crane(True)
        try:
            for k in CRANE_RAMP:
                if k == 0.0:
                    self._set_crane(False)
                else:
                    self.crane_k = k
                fz = self._static_solve(tol)
                q = np.asarray(sd.GetODE2Coordinates(configuration=CT.Initial)) + self.qref
                # the last equilibrium reached (the crane still carrying a little): what tells
                # sliding from tipping when the next step finds none
                good = np.zeros((4, N_OUT))
                self.evaluate(q, None, good)
                crane = 0.0
                if self.crane is not None:
                    p, _R = self._crane_state(q)
                    d = p - self.crane[0]
                    crane = self.crane_k * float(np.linalg.norm(d - (d @ self.crane[2]) * self.crane[2]))
                self._last_good = (good, crane)
        finally:
            self._set_crane(False)
        return fz

    def _no_hold(self, exc, deg, lift):
        """The typed error of a held solve that found no equilibrium, from the last iterate."""
        cap = self.hold_brake_torque * self.brake_split
        if self._last_good is None:
            # not even the first step held: the brakes' estimate from touch-down (the grade's weight
            # component shared by the wheel loads, times the rolling radius)
            t = self._touch_out
            _p, R = self._crane_state(self.q_anchor)
            w_x = abs(R[2, 0]) * self.model.g * sum(b.mass for b in self.model.bodies.values())
            need = w_x * t[:, COL["fz"]] / max(t[:, COL["fz"]].sum(), 1e-9) * t[:, COL["r_eff"]]
            if np.any(need > cap):
                k = int(np.argmax(need / cap))
                return SlidingError(
                    f"multibody: no static state on the {deg:.2f} deg slope: the brake of wheel "
                    f"{self.tags[k]} slips (about {need[k]:.0f} N m needed, {cap[k]:.0f} N m "
                    f"capacity)"
                )
            return NoEquilibriumError(f"multibody: no static state on the {deg:.2f} deg slope found ({exc})")
        # the last equilibrium of the continuation: the tyres carry the share ``f`` of the downhill
        # weight there (the crane the rest); the brake torques and friction it needs scale with f
        out, crane = self._last_good
        fz = {t: float(out[i, COL["fz"]]) for i, t in enumerate(self.tags)}
        horiz = float(np.hypot(out[:, COL["fx"]].sum(), out[:, COL["fy"]].sum()))
        share = horiz / (horiz + crane) if horiz + crane > 0.0 else 1.0
        need = np.array([abs(out[i, 3:6] @ out[i, 6:9]) for i in range(4)]) / max(share, 1e-3)
        mean = sum(fz.values()) / 4.0
        loaded = out[:, COL["fz"]] > SLIGHT_FRACTION * mean
        mu = float(self.tires.rhead[6])
        force = np.hypot(out[:, COL["fx"]], out[:, COL["fy"]])
        # each tyre's horizontal force over its grip at its load (inf without load), scaled to the
        # whole downhill weight and the road's friction
        grip = np.array(
            [
                peak_lateral_force(t, out[i, COL["fz"]]) if out[i, COL["fz"]] > 0.0 else 0.0
                for i, t in enumerate(self.tires.tires)
            ]
        )
        use = np.full(4, np.inf)
        np.divide(force, grip, out=use, where=grip > 0.0)
        use = use / mu / max(share, 1e-3)
        use[~loaded] = 0.0  # a (nearly) lifted wheel does not slide
        peak = np.where(loaded, force / np.maximum(use * share, 1e-12), 0.0)
        total = horiz / share / max(float(peak.sum()), 1e-12)
        lifted = [t for t, f in fz.items() if f < lift]
        slight = [t for t, f in fz.items() if f < SLIGHT_FRACTION * mean]
        if np.any(need > cap):
            k = int(np.argmax(need / cap))
            return SlidingError(
                f"multibody: no static state on the {deg:.2f} deg slope: the brake of wheel "
                f"{self.tags[k]} slips (about {need[k]:.0f} N m needed, {cap[k]:.0f} N m capacity; "
                f"{_fmt(fz)})"
            )
        if lifted and len(slight) >= 2:
            return TippingError(
                f"multibody: no static state on the {deg:.2f} deg slope: it tips (wheel "
                f"{', '.join(lifted)} lifted, {', '.join(t for t in slight if t not in lifted)} "
                f"unloading; {_fmt(fz)})"
            )
        if total > 0.95 or np.max(use) > 1.05:
            k = int(np.argmax(use))
            return SlidingError(
                f"multibody: no static state on the {deg:.2f} deg slope: the tyres slide "
                f"({total:.0%} of their friction in all, wheel {self.tags[k]} {use[k]:.0%}; "
                f"{_fmt(fz)})"
            )
        if lifted:
            return TippingError(
                f"multibody: no static state on the {deg:.2f} deg slope: wheel "
                f"{', '.join(lifted)} lifted and the rest find no stance ({_fmt(fz)})"
            )
        return NoEquilibriumError(f"multibody: no static state on the {deg:.2f} deg slope found ({exc}; {_fmt(fz)})")

    def lay_on_road(self) -> float:
        """Lay the vehicle, in its design pose, on the plane through the road heights under the four
        wheel centres (a rigid rotation of every body about the front-axle ground point, heading
        kept, then lifted to the road there), so that Newton starts close to the stance on a sloped
        road.  Returns that plane's largest slope [rad]; on a level road (slope below 1e-12 rad)
        nothing moves and 0.0 is returned."""
        CT = exu.ConfigurationType
        q = self.q_design + self.qref
        out = np.zeros((4, N_OUT))
        self.evaluate(q, np.zeros_like(q), out, mode=MODE_VERTICAL)
        ty = self.tires
        pts = np.zeros((4, 3))
        for i in range(4):
            cx, cy = out[i, COL["c_x"]], out[i, COL["c_y"]]
            h, _nx, _ny, _nz, ok = grid_height_normal_s(ty.rhead, ty.rz[i // 2], cx, cy)
            if not ok:
                raise SimulationError(
                    f"multibody: wheel {self.tags[i]} stands off the road grid at x, y = "
                    f"{cx:.3f}, {cy:.3f} m (model frame)"
                )
            pts[i] = cx, cy, h
        A = np.column_stack([np.ones(4), pts[:, 0], pts[:, 1]])
        a, b, c = np.linalg.lstsq(A, pts[:, 2], rcond=None)[0]
        slope = float(np.arctan(np.hypot(b, c)))
        if slope < 1e-12:
            return 0.0
        pitch = -np.arctan(b)
        roll = np.arctan(c * np.cos(pitch))
        cp, sp, cr, sr = np.cos(pitch / 2), np.sin(pitch / 2), np.cos(roll / 2), np.sin(roll / 2)
        rq = np.array([cp * cr, cp * sr, cr * sp, -sp * sr])  # Ry(pitch) Rx(roll)
        R = rotation_matrices(rq[None])[0]
        lift = np.array([0.0, 0.0, a])
        qn = q.copy()
        for body in self.model.bodies.values():
            i = body.ode2
            qn[i : i + 3] = lift + R @ q[i : i + 3]
            qn[i + 3 : i + 7] = _quat_mul(rq, q[i + 3 : i + 7])
        sd = self.mbs.systemData
        sd.SetODE2Coordinates((qn - self.qref).tolist(), configuration=CT.Initial)
        sd.SetODE2Coordinates_t(np.zeros_like(qn).tolist(), configuration=CT.Initial)
        return slope

    def set_road(self, road, shift=(0.0, 0.0)):
        """Put the built model on another road: ``road`` a :class:`~offhighway.road.grid.RoadGrid`
        (or any Road, sampled by :func:`default_grid`), ``shift`` (x, y) [m] of the model origin in
        its frame.  The tyres' packed parameters (and their validity-range limiting) are kept."""
        pairs, combined, damping = self._tire_args
        limit = self.tires.tp[:, :].copy()
        self.grid = road if isinstance(road, RoadGrid) else default_grid(road)
        self.tires = TireSet.build(
            pairs,
            self.grid,
            combined=combined,
            x_shift=shift[0],
            y_shift=shift[1],
            vertical_damping=damping,
            layers=vehicle_contact_layers(self.vehicle, self.grid),
        )
        self.tires.tp[:, :] = limit

    def reset_pose(self):
        """Back to the design pose at rest (the coordinates the model was built with), tyres
        undeflected -- before a new static solve on another road."""
        CT = exu.ConfigurationType
        sd = self.mbs.systemData
        sd.SetODE2Coordinates(self.q_design.tolist(), configuration=CT.Initial)
        sd.SetODE2Coordinates_t(np.zeros_like(self.q_design).tolist(), configuration=CT.Initial)
        self.st0[:] = 0.0
        self.static = None

    def _check_within_travel(self, fz) -> None:
        """A wheel resting beyond a bump or rebound stop: a typed error with the numbers."""
        stops = self.vehicle.front_suspension.end_stops
        for tag in ("fl", "fr"):
            stops.check_at_rest("multibody", tag, self.model.wheel_travel(tag), fz[tag])

    def _settle_once(self, tol):
        """One static solve from the current state (see :meth:`settle`).  A failure names what
        to check: Newton starts from the design position, and a spring too weak for the static
        load puts the equilibrium far from it (on a stop, which the real-time model's static solve
        then names with the numbers)."""
        try:
            return self._static_solve(tol)
        except SimulationError as exc:
            raise SimulationError(
                f"{exc}. Check that the front spring (or strut) holds the static load within "
                "the travel: the real-time model's static solve names the travel and the stop "
                "when it does not (offhighway simulate --model rt)"
            ) from None

    def _static_solve(self, tol):
        """One Exudyn static solve."""
        mbs = self.mbs
        ss = exu.SimulationSettings()
        st = ss.staticSolver
        st.verboseMode = 0
        st.newton.relativeTolerance = 1e-12
        st.newton.absoluteTolerance = tol
        st.newton.maxIterations = 50
        st.useLoadFactor = False
        st.numberOfLoadSteps = 1
        st.adaptiveStep = False
        st.computeLoadsJacobian = False
        st.stepInformation = 0
        ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        ss.show.statistics = False
        ss.show.computationTime = False
        ss.solution.file.write = False
        self.static_mode = True
        self.regularize = 1e2
        self.model.rack = 0.0
        self.model.rack_fn = None
        console = exu.config.printToConsole
        if self.held:
            exu.config.printToConsole = False  # a failed try is answered by the caller, not the console
        try:
            ok = mbs.SolveStatic(ss, updateInitialValues=True)
        except Exception as exc:
            raise self._wrap(exc, 0.0, "static equilibrium") from exc
        finally:
            self.static_mode = False
            self.regularize = 0.0
            exu.config.printToConsole = console
        if not ok:
            raise self._err(0.0, "static equilibrium: Newton did not converge")
        return {tag: float(self.out[i, COL["fz"]]) for i, tag in enumerate(self.tags)}

    def set_initial_speed(self, v0: float):
        """Give every body the forward velocity ``v0`` [m/s] (inertial x) and the wheels their
        rolling spin ``v0 / Re`` (Re at the static deflection); the transient slips start at 0
        with their inputs evaluated at this state -- except at ``v0 = 0`` after a held settle, where
        they keep the held carcass deflections."""
        mbs = self.mbs
        CT = exu.ConfigurationType
        q = np.asarray(mbs.systemData.GetODE2Coordinates(configuration=CT.Initial)) + self.qref
        qt = np.zeros_like(q)
        out = np.zeros((4, N_OUT))
        self.evaluate(q, qt, out, mode=MODE_VERTICAL)
        wheel_nodes = {c.wheel.node: i for i, c in enumerate(self.model.corners[t] for t in self.tags)}
        for b in self.model.bodies.values():
            i = b.ode2
            qt[i] = v0
            if b.node in wheel_nodes and v0 != 0.0:
                k = wheel_nodes[b.node]
                e = q[i + 3 : i + 7]
                omega = out[k, 6:9] * v0 / out[k, COL["r_eff"]]
                G = g_matrices(e[None])[0]
                qt[i + 3 : i + 7] = 0.5 * G.T @ omega / (e @ e)
        mbs.systemData.SetODE2Coordinates_t(qt.tolist(), configuration=CT.Initial)
        if self.static is not None and v0 == 0.0:
            # a start at rest from the held equilibrium keeps its carcass deflections (at rest their
            # inputs and decay rates are zero): the tyres go on holding the downhill weight
            return
        self.st0[:] = 0.0
        self.evaluate(q, qt, out, mode=MODE_VERTICAL)
        self.st0[:, 2] = out[:, COL["u_kappa"]]
        self.st0[:, 3] = out[:, COL["u_alpha"]]
        self.st0[:, 4] = out[:, COL["rate_kappa"]]
        self.st0[:, 5] = out[:, COL["rate_alpha"]]

    # ------------------------------------------------------------------ errors
    def _err(self, t, what):
        try:
            name, r = self.model.max_residual()
        except Exception:  # pragma: no cover
            name, r = "?", float("nan")
        return SimulationError(f"multibody: {what} at t = {t:.6g} s; worst joint {name}, residual {r:.3e} m")

    def _wrap(self, exc, t, what):
        if self.error is not None:
            te, tag, inner = self.error
            if isinstance(inner, RoadExtentError):
                return SimulationError(f"multibody: wheel {tag} left the road at t = {te:.6g} s: {inner}")
            if isinstance(inner, SimulationError):
                return inner
            return SimulationError(
                f"multibody: tyre/load evaluation of wheel {tag} failed at t = {te:.6g} s: "
                f"{type(inner).__name__}: {inner}"
            )
        if isinstance(exc, SimulationError):
            return exc
        return self._err(t, f"{what} failed ({type(exc).__name__}: {exc})")

    # ------------------------------------------------------------------ outputs
    def channels_from(self, T, Q, QT, QTT, tire_log, driver_log, strut_log=None, stop_log=None) -> Result:
        """Standard channels (see :mod:`offhighway.channels`) from recorded coordinates; with
        hydro-pneumatic struts ``strut_log`` = {tag: {name: array}} of the ``strut_fX.*`` channels
        (:data:`offhighway.channels.STRUT_CHANNELS`)."""
        m, veh = self.model, self.vehicle
        CT = exu.ConfigurationType
        qref = np.asarray(self.mbs.systemData.GetODE2Coordinates(configuration=CT.Reference))
        Q = Q + qref[None, :]

        def kin(b):
            i = b.ode2
            p, v, a = Q[:, i : i + 3], QT[:, i : i + 3], QTT[:, i : i + 3]
            e, et, ett = Q[:, i + 3 : i + 7], QT[:, i + 3 : i + 7], QTT[:, i + 3 : i + 7]
            en = e / np.linalg.norm(e, axis=1, keepdims=True)
            R = rotation_matrices(en)
            G = g_matrices(en)
            om = 2 * np.einsum("nij,nj->ni", G, et)
            al = 2 * np.einsum("nij,nj->ni", G, ett)
            return p, R, v, om, a, al

        def point(k, b, P):
            p, R, v, om, a, al = k
            r = np.einsum("nij,j->ni", R, np.asarray(P) - b.cog)
            return (p + r, v + np.cross(om, r), a + np.cross(al, r) + np.cross(om, np.cross(om, r)))

        ch = m.chassis
        kc = kin(ch)
        Rc = kc[1]
        RcT = np.transpose(Rc, (0, 2, 1))
        to_ch = lambda x: np.einsum("nij,nj->ni", RcT, x)  # noqa: E731
        out = {}
        pref, vref, aref = point(kc, ch, veh.bodies["sprung"].cog)
        for j, cname in enumerate("xyz"):
            out[f"chassis.{cname}"] = pref[:, j]
        roll = np.arctan2(Rc[:, 2, 1], Rc[:, 2, 2])
        pitch = -np.arcsin(np.clip(Rc[:, 2, 0], -1, 1))
        yaw = np.unwrap(np.arctan2(Rc[:, 1, 0], Rc[:, 0, 0]))
        out["chassis.roll"], out["chassis.pitch"], out["chassis.yaw"] = roll, pitch, yaw
        vl, wl, al = to_ch(vref), to_ch(kc[3]), to_ch(aref)
        for j, cname in enumerate(("vx", "vy", "vz")):
            out[f"chassis.{cname}"] = vl[:, j]
        for j, cname in enumerate(("roll_rate", "pitch_rate", "yaw_rate")):
            out[f"chassis.{cname}"] = wl[:, j]
        for j, cname in enumerate(("ax", "ay", "az")):
            out[f"chassis.{cname}"] = al[:, j]
        out["chassis.speed"] = np.hypot(vl[:, 0], vl[:, 1])  # as the RT model: chassis-axes x, y
        _, _, aseat = point(kc, ch, veh.geometry["seat_point"])
        aseat = to_ch(aseat)
        for j, cname in enumerate(("ax", "ay", "az")):
            out[f"seat.{cname}"] = aseat[:, j]
        for tag in CORNERS:
            c = m.corners[tag]
            kw = kin(c.wheel)
            pw, _, _ = point(kw, c.wheel, c.A0)
            for j, cname in enumerate("xyz"):
                out[f"wheel_{tag}.center.{cname}"] = pw[:, j]
            kcar = kc if c.carrier is ch else kin(c.carrier)
            axis = np.einsum("nij,j->ni", kw[1], c.axis0)
            out[f"wheel_{tag}.omega"] = np.einsum("ni,ni->n", kw[3] - kcar[3], axis)
            if c.front:
                pA, _, _ = point(kcar, c.carrier, c.A0)
                pc0 = kc[0] + np.einsum("nij,j->ni", Rc, -ch.cog)  # chassis-frame origin
                out[f"susp_{tag}.travel"] = to_ch(pA - pc0)[:, 2] - c.A0[2]
                # the strut's force-element ends (the corner template's R1 and R2 bodies)
                (b1, P1), (b2, P2) = c.damper
                r1, v1, _ = point(kc if b1 is ch else kin(b1), b1, P1)
                r2, v2, _ = point(kc if b2 is ch else kin(b2), b2, P2)
                d = r2 - r1
                L = np.linalg.norm(d, axis=1)
                out[f"susp_{tag}.damper_length"] = L
                out[f"susp_{tag}.damper_velocity"] = np.einsum("ni,ni->n", d, v2 - v1) / L
                a_ch = to_ch(axis)
                out[f"steer_{tag}.angle"] = np.arctan2(-a_ch[:, 0], a_ch[:, 1])
                out[f"susp_{tag}.stop_force"] = (
                    np.zeros(len(T)) if stop_log is None else np.asarray(stop_log[tag], dtype=float)
                )
            for k in ("fx", "fy", "fz", "mx", "my", "mz", "kappa", "alpha", "gamma"):
                out[f"tire_{tag}.{k}"] = tire_log[tag][k]
        for tag in self.tags:
            out[f"tire_{tag}.airborne"] = np.array([airborne(f) for f in out[f"tire_{tag}.fz"]])
        for axle in AXLES:
            left, right = out[f"tire_{axle}l.fz"], out[f"tire_{axle}r.fz"]
            out[f"axle_{axle}.ltr"] = np.array([load_transfer_ratio(a, b) for a, b in zip(left, right)])
        for k in ("rack", "drive_torque", "brake_torque", "speed_target"):
            out[f"driver.{k}"] = driver_log[k]
        if strut_log is not None:
            for tag, log in strut_log.items():
                for k, arr in log.items():
                    out[f"strut_{tag}.{k}"] = arr
        units = standard_channels(strut=has_strut(veh) and self.hydro is not None)
        missing = [k for k in units if k not in out]
        if missing:  # pragma: no cover - a programming error
            raise AssertionError(f"channels not filled: {missing}")
        return Result(np.asarray(T), {k: np.asarray(out[k], dtype=float) for k in units}, dict(units))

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

import exudyn as exu
import numpy as np

from ..channels import AXLES, has_strut, standard_channels
from ..errors import SimulationError
from ..result import Result
from ..road.base import RoadExtentError
from ..road.grid import RoadGrid, sample_road
from ..wheel.torques import BRAKE_EPS, spin_torque, wheel_shares
from ..wheel.loads import airborne, load_transfer_ratio
from ..wheel.tire_on_road import vehicle_contact_layers
from .euler_parameters import g_matrices, rotation_matrices
from .model import CORNERS, MultibodyModel
from .tires import COL, MODE_DYNAMIC, MODE_VERTICAL, N_OUT, TireSet, jacobian_triplets, tires_eval

def default_grid(road, extent=(-30.0, 60.0, -6.0, 6.0)) -> RoadGrid:
    """``road`` sampled around the vehicle at rest (for settling and bench use without a maneuver)."""
    flat = getattr(road, "name", "") == "flat" or type(road).__name__ == "FlatRoad"
    d = (1.0, 1.0) if flat else (0.01, 0.05)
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

    def __init__(self, vehicle, road, *, step: float = 1e-3, shift=(0.0, 0.0), combined: bool = True,
                 strut_impl="auto", tires="mf", tire_damping: bool = True, model: MultibodyModel | None = None,
                 strut=None, load_point=None):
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
        self.hydro = m.hydro               # the hydro-pneumatic struts' states (None: spring + damper)
        if self.hydro is not None:
            self.hydro.h = self.h
        self.strut_settle = None
        tags = [t for t in CORNERS]
        self.tags = tags
        pairs = []
        for tag in tags:
            c = m.corners[tag]
            pairs.append((vehicle.tire("front" if c.front else "rear"), c.side))
        self.tyres = TireSet.build(pairs, self.grid, combined=combined, x_shift=shift[0], y_shift=shift[1],
                                   vertical_damping=tire_damping, layers=vehicle_contact_layers(vehicle, self.grid))
        self.drive_split, self.brake_split = wheel_shares(vehicle.drive)
        self.brake_eps = BRAKE_EPS
        self.drive_split_l, self.brake_split_l = self.drive_split.tolist(), self.brake_split.tolist()
        self.drive_torque = 0.0
        self.brake_torque = 0.0
        self.post = np.zeros(4)          # post lift under each wheel [m] at the step's end time
        self.vpost = np.zeros(4)         # and its rate [m/s]
        self.st0 = np.zeros((4, 6))      # transient slips and their inputs/rates at the step start
        self._unloaded = np.zeros(4, dtype=bool)
        mbs = self.mbs
        self.loads = []
        for tag in tags:
            c = m.corners[tag]
            w = c.wheel
            lf = mbs.CreateForce(itemNumber=w.obj, localPosition=(c.A0 - w.cog).tolist(), loadVector=[0, 0, 0],
                                 show=False)
            lt = mbs.CreateTorque(itemNumber=w.obj, loadVector=[0, 0, 0], show=False)
            lr = mbs.CreateTorque(itemNumber=c.carrier.obj, loadVector=[0, 0, 0], show=False)
            self.loads.append((lf, lt, lr))
        # an external chassis load (a ballast): vertical force at a chassis point, global frame
        self.chassis_load = None
        if load_point is not None:
            ch = m.chassis
            self.chassis_load = mbs.CreateForce(itemNumber=ch.obj, loadVector=[0.0, 0.0, 0.0], show=False,
                                                localPosition=(np.asarray(load_point, dtype=float) - ch.cog).tolist())
        mbs.SetPreNewtonResidualUserFunction(self._pre_newton)
        mbs.SetSystemJacobianUserFunction(self._jacobian)
        mbs.Assemble()
        for b in m.bodies.values():
            b.ode2 = int(mbs.GetNodeODE2Index(b.node))
        self.n_ode2 = mbs.systemData.GetODE2Coordinates().size
        self.qref = np.asarray(mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Reference),
                               dtype=float).copy()
        self.widx = np.array([m.corners[t].wheel.ode2 for t in tags], dtype=np.int64)
        self.cidx = np.array([m.corners[t].carrier.ode2 for t in tags], dtype=np.int64)
        self.loc = np.array([m.corners[t].A0 - m.corners[t].wheel.cog for t in tags], dtype=float)
        self.ax0 = np.array([m.corners[t].axis0 for t in tags], dtype=float)
        self.out = np.zeros((4, N_OUT))
        self.error = None
        self.n_eval = 0
        self.t_eval = 0.0
        self.t_kernel = 0.0
        self.n_jac = 0

    # ------------------------------------------------------------------ user functions
    def evaluate(self, q, qt, out, *, mode=None, stiff=False) -> int:
        """The four tyres at total coordinates ``q`` and velocities ``qt`` into ``out``; returns the
        number of wheels off the road grid."""
        if mode is None:
            mode = MODE_VERTICAL if (self.static_mode or self.tire_kind == "vertical") else MODE_DYNAMIC
        ty = self.tyres
        return tires_eval(q, qt, self.widx, self.cidx, self.loc, self.ax0, ty.tp, ty.vt, ty.extra, ty.rhead, ty.rz,
                          self.post, self.vpost, self.st0, self.h, mode, ty.combined, stiff, out)

    def _apply(self, out):
        mbs = self.mbs
        set_load = mbs.SetLoadParameter
        o = out[:, :11].tolist()
        if self.static_mode:
            for i, (lf, lt, lr) in enumerate(self.loads):
                set_load(lf, "loadVector", o[i][0:3])
                set_load(lt, "loadVector", o[i][3:6])
            return
        td, tb, eps = self.drive_torque, self.brake_torque, self.brake_eps
        ds, bs = self.drive_split_l, self.brake_split_l
        for i, (lf, lt, lr) in enumerate(self.loads):
            w = o[i]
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
                raise SimulationError(f"multibody: wheel {', '.join(bad)} left the road (its sampled grid) {when}, at x, y = {self.out[k, COL['c_x']]:.3f}, "
                                      f"{self.out[k, COL['c_y']]:.3f} m (model frame)")
            self._apply(self.out)
        except Exception as exc:   # kept and re-raised as a SimulationError by the caller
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
        if dyn:
            qt = mbs.systemData.GetODE2Coordinates_t()
            out = np.zeros((4, N_OUT))
            self.evaluate(q, qt, out, stiff=True)
            th = np.tanh(out[:, COL["omega_rel"]] / self.brake_eps)
            brake_c = self.brake_split * self.brake_torque / self.brake_eps * (1.0 - th * th)
        else:
            out = self.out
            brake_c = np.zeros(4)
        trip = jacobian_triplets(q, self.widx, self.cidx, out, self.tyres.cz, brake_c, fODE2, fODE2_t, dyn)
        if self.regularize > 0.0:
            reg = np.zeros((n, 3))
            reg[:, 0] = reg[:, 1] = np.arange(n)
            reg[:, 2] = -self.regularize * fODE2
            trip = np.vstack([trip, reg])
        mc = exu.MatrixContainer()
        mc.SetWithSparseMatrix(trip, n, n, useDenseMatrix=False)
        return mc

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
    def settle(self, tol: float = 1e-9, strut_tol: float = 1e-6, max_passes: int = 6) -> dict:
        """Static equilibrium at rest (gravity, struts, vertical tyre forces; no horizontal tyre forces
        and no torques).  The free directions (chassis x, y, yaw, wheel spins) carry zero load
        there; a tiny Jacobian regularisation keeps Newton's matrix regular (the residual is exact).
        Returns the tyre loads [N] per corner.

        With hydro-pneumatic struts the levelled state at rest holds the design position: settle
        with the strut's design state (no oil added, states held), set each strut's oil to hold the
        force it carries there at the design position (:meth:`HydroStrut.levelled_oil`), settle
        again, until both compressions are below ``strut_tol`` [m] (at most ``max_passes``
        solves; the passes and compressions in :attr:`strut_settle`).  The controller starts
        idle, the start derivatives are evaluated at the settled state."""
        hy = self.hydro
        if hy is None:
            fz = self._settle_once(tol)
            self._check_within_travel(fz)
            return fz
        strut = hy.strut
        h = hy.h
        hy.h = 0.0                        # states held in the static solve
        hy.q[:] = 0.0
        hy.mem[:] = 0.0
        try:
            for tag in hy.tags:
                hy.set_state(tag, strut.initial_state(), 0.0)
            history = []
            for n in range(1, max_passes + 1):
                fz = self._settle_once(tol)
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
        self.strut_settle = {"passes": len(history), "x": history[-1], "history": history,
                             "force": {tag: float(hy.force[hy.index[tag]]) for tag in hy.tags},
                             "oil_volume": {tag: float(hy.state0[hy.index[tag], 2]) for tag in hy.tags}}
        self._check_within_travel(fz)
        return fz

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
            raise SimulationError(f"{exc}. Check that the front spring (or strut) holds the static load within "
                                  "the travel: the real-time model's static solve names the travel and the stop "
                                  "when it does not (offhighway simulate --model rt)") from None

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
        try:
            ok = mbs.SolveStatic(ss, updateInitialValues=True)
        except Exception as exc:
            raise self._wrap(exc, 0.0, "static equilibrium") from exc
        finally:
            self.static_mode = False
            self.regularize = 0.0
        if not ok:
            raise self._err(0.0, "static equilibrium: Newton did not converge")
        return {tag: float(self.out[i, COL["fz"]]) for i, tag in enumerate(self.tags)}

    def set_initial_speed(self, v0: float):
        """Give every body the forward velocity ``v0`` [m/s] (inertial x) and the wheels their
        rolling spin ``v0 / Re`` (Re at the static deflection); the transient slips start at 0
        with their inputs evaluated at this state."""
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
                e = q[i + 3:i + 7]
                omega = out[k, 6:9] * v0 / out[k, COL["r_eff"]]
                G = g_matrices(e[None])[0]
                qt[i + 3:i + 7] = 0.5 * G.T @ omega / (e @ e)
        mbs.systemData.SetODE2Coordinates_t(qt.tolist(), configuration=CT.Initial)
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
            return SimulationError(f"multibody: tyre/load evaluation of wheel {tag} failed at t = {te:.6g} s: "
                                   f"{type(inner).__name__}: {inner}")
        if isinstance(exc, SimulationError):
            return exc
        return self._err(t, f"{what} failed ({type(exc).__name__}: {exc})")

    # ------------------------------------------------------------------ outputs
    def channels_from(self, T, Q, QT, QTT, tyre_log, driver_log, strut_log=None, stop_log=None) -> Result:
        """Standard channels (see :mod:`offhighway.channels`) from recorded coordinates; with
        hydro-pneumatic struts ``strut_log`` = {tag: {name: array}} of the ``strut_fX.*`` channels
        (:data:`offhighway.channels.STRUT_CHANNELS`)."""
        m, veh = self.model, self.vehicle
        CT = exu.ConfigurationType
        qref = np.asarray(self.mbs.systemData.GetODE2Coordinates(configuration=CT.Reference))
        Q = Q + qref[None, :]

        def kin(b):
            i = b.ode2
            p, v, a = Q[:, i:i + 3], QT[:, i:i + 3], QTT[:, i:i + 3]
            e, et, ett = Q[:, i + 3:i + 7], QT[:, i + 3:i + 7], QTT[:, i + 3:i + 7]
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
        out["chassis.speed"] = np.hypot(vl[:, 0], vl[:, 1])      # as the RT model: chassis-axes x, y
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
                pc0 = kc[0] + np.einsum("nij,j->ni", Rc, -ch.cog)      # chassis-frame origin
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
                out[f"susp_{tag}.stop_force"] = (np.zeros(len(T)) if stop_log is None
                                                 else np.asarray(stop_log[tag], dtype=float))
            for k in ("fx", "fy", "fz", "mx", "my", "mz", "kappa", "alpha", "gamma"):
                out[f"tire_{tag}.{k}"] = tyre_log[tag][k]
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

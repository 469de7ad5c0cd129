"""``simulate_mb(vehicle, maneuver, **options) -> Result``: a standard maneuver on the multibody model.

Sequence: sample the maneuver's road over its corridor (:func:`offhighway.maneuvers.corridor.road_grid`,
the very grid the real-time model drives on) -> build the model and the tyres -> static
equilibrium at rest (:meth:`VehicleSimulation.settle`) -> initial forward speed (every body
``maneuver.initial_speed``, wheels rolling) -> implicit generalized-alpha integration with a fixed
step.  Inputs shared with the real-time model (:mod:`offhighway.maneuvers.setup`):

* the driver (:func:`~offhighway.maneuvers.setup.make_driver`, K&C-based steering gain) is a
  sample-and-hold controller sampled every :data:`~offhighway.maneuvers.setup.DRIVER_PERIOD`
  (10 ms) at the start of a step, from the front-axle ground point (chassis-frame origin) x, y,
  the chassis yaw and the forward speed of the chassis reference point; its rack command moves
  the steering-cylinder rod (prescribed joint offset) within the first step after the sample,
  then holds; drive and brake torques are held;
* comfort-bench posts: ``maneuver.posts.displacement(t, wheel)`` added to the road height under
  the wheel (at the step's end time, where the implicit step balances the forces);
* an external chassis load (``maneuver.load``, a :class:`~offhighway.maneuvers.loads.LoadStep`):
  a vertical force at its chassis point, set at the step's end time like the posts;
* a start at rest with brakes that hold (driver ``parking_brake=True, brake_hold=True``, initial
  speed 0): the run starts from the held static equilibrium (:meth:`VehicleSimulation.settle` with
  ``held=True``: on a slope the tyres' carcass deflections hold the downhill weight) and the brakes
  follow the static hold law :func:`offhighway.wheel.torques.hold_torque` (``meta["static"]``);
* hydro-pneumatic front struts: the levelling controller is sampled with the driver (same
  instants, error = the committed strut compression), its flow held until the next sample; the
  strut states (gas temperatures, oil volume) are integrated by the trapezoidal rule over the
  implicit step and committed after convergence, like the tyres' transient slips; the
  ``strut_fX.*`` channels are recorded at the committed state.

Every output sample records the coordinates and the tyre evaluation at the converged state; the
channels are derived after the run.  Joint residuals are checked after every step (compiled).

The maneuver's ``start`` (x, y) places the vehicle reference point (front-axle centre on the
ground); the model is built at the origin and the road grid, path and output positions are
shifted.

Options: ``step`` [s] (default :data:`DEFAULT_STEP`; a divisor of the 10 ms driver period keeps
the driver's sampling identical to the RT model's), ``duration`` [s] (default the maneuver's),
``spectral_radius`` (numerical damping of generalized-alpha, default 0.8), ``tire_mode``
("combined"/"pure"), ``strut_impl``, ``output_period`` [s] (default 2 ms, as the RT model),
``check_residuals`` (default True: raise if a joint residual exceeds ``residual_tol`` = 1e-8 m
after any step), ``newton_tol``, ``road_dx``, ``limit_inputs`` (the tyres' validity-range limiting:
True/False, None each tyre's own setting, default on; ``meta["tire_limits"]`` counts per wheel
the output samples with an MF input outside its range, as the real-time model's does), ``progress``
(a callable taking the simulated time reached [s], called at every output sample; the command
line's progress bar).
"""

from __future__ import annotations

import math
import time

import exudyn as exu
import numpy as np

from ..errors import InvalidValueError, SimulationError
from ..maneuvers.corridor import road_grid
from ..maneuvers.driver import P_PARKTQ, P_RACKGAIN
from ..maneuvers.schedule import load_history, output_every, post_histories, rack_hold
from ..maneuvers.setup import DRIVER_PERIOD, make_driver
from ..result import Result
from ..tire.coefficients import INDEX as TIRE_INDEX
from ..tire.limits import summary as limits_summary
from ..vehicle.provenance import run_provenance
from .euler_parameters import g_matrices, rotation_matrices
from .hydro import RECORD as HYDRO_RECORD
from .model import CORNERS, joint_residuals
from .tires import COL, N_OUT
from .vehicle_sim import VehicleSimulation

TIRE_KEYS = ("fx", "fy", "fz", "mx", "my", "mz", "kappa", "alpha", "gamma")
#: default integration step [s] of the multibody model
DEFAULT_STEP = 2e-3
#: default output sample period [s]
OUTPUT_PERIOD = 2e-3


#: most steps one multibody run takes (its records hold every step: about 8 bytes per step and
#: recorded quantity; 10^7 steps are over 5 h simulated at the default 2 ms step)
MAX_STEPS = 10**7


class MultibodyRun:
    """One maneuver on the multibody model, prepared by the constructor and run by :meth:`run`
    (see the module docstring for the sequence and the options)."""

    def __init__(
        self,
        vehicle,
        maneuver,
        *,
        step: float = DEFAULT_STEP,
        duration: float | None = None,
        spectral_radius: float = 0.8,
        tire_mode=None,
        strut_impl: str = "auto",
        output_period: float | None = None,
        check_residuals: bool = True,
        residual_tol: float = 1e-8,
        driver=None,
        verbose: bool = False,
        newton_tol: float = 1e-7,
        modified_newton: bool = True,
        road_dx: float | None = None,
        kc=None,
        grid=None,
        newton_options: dict | None = None,
        limit_inputs: bool | None = None,
        progress=None,
    ):
        if not (step > 0 and math.isfinite(step)):
            raise InvalidValueError("<argument>", "step", step, "the time step must be > 0 s")
        T_end = float(maneuver.duration if duration is None else duration)
        if not (T_end > 0 and math.isfinite(T_end)):
            raise InvalidValueError("<argument>", "duration", T_end, "must be a finite number > 0 s")
        if T_end / step > MAX_STEPS:
            raise InvalidValueError(
                "<argument>",
                "step",
                step,
                f"a run of {T_end:g} s would take {T_end / step:.3g} steps of this size; "
                f"the multibody model takes at most {MAX_STEPS:.0e} (a larger step, or a "
                f"shorter run)",
            )
        x0, y0, yaw0 = (tuple(maneuver.start) + (0.0, 0.0, 0.0))[:3]
        if abs(yaw0) > 1e-12:
            raise InvalidValueError(
                f"maneuver {maneuver.name!r}", "start.yaw", yaw0, "the multibody model starts heading along +x (yaw 0)"
            )
        self.cpu0, self.wall0 = time.process_time(), time.perf_counter()
        self.vehicle, self.maneuver, self.step = vehicle, maneuver, float(step)
        self.offset = (x0, y0)
        self.spectral_radius, self.verbose = spectral_radius, verbose
        self.progress = progress
        self.check_residuals, self.residual_tol = check_residuals, residual_tol
        self.newton = dict(tol=newton_tol, modified=modified_newton, options=newton_options or {})
        self.grid = road_grid(vehicle, maneuver, dx=road_dx, clip_to_extent=True) if grid is None else grid
        combined = True if tire_mode is None else (tire_mode == "combined")
        self.load = getattr(maneuver, "load", None)
        self.sim = sim = VehicleSimulation(
            vehicle,
            self.grid,
            step=step,
            shift=(x0, y0),
            strut_impl=strut_impl,
            combined=combined,
            load_point=None if self.load is None else self.load.point,
        )
        if limit_inputs is not None:  # before the static settle, which evaluates the tyres
            sim.tires.tp[:, TIRE_INDEX["LIMIT"]] = 1.0 if limit_inputs else 0.0
        self.model, self.mbs = sim.model, sim.mbs
        self.hydro = sim.hydro
        self.n_steps = int(round(T_end / step))
        # the external chassis load at every step's end time (index k + 1 for step k)
        self.load_f = load_history(self.load, np.arange(self.n_steps + 2) * step) if self.load is not None else None
        if self.load is not None:
            sim.set_chassis_load(self.load_f[0])
        self.driver = make_driver(vehicle, maneuver, kc=kc) if driver is None else driver
        # brakes that hold statically (the driver's brake_hold): the hold law in the run, and a start
        # at rest from the held equilibrium (the tyres' horizontal forces hold it on a slope)
        sim.brake_hold = bool(getattr(self.driver, "brake_hold", False))
        self.held = sim.brake_hold and float(maneuver.initial_speed) == 0.0
        if self.held:
            sim.settle(held=True, brake_torque=float(self.driver.p[P_PARKTQ]))
        else:
            sim.settle()
        sim.set_initial_speed(float(maneuver.initial_speed))
        self.driver.reset()
        self.ctrl_every = max(1, int(round(DRIVER_PERIOD / step)))
        self.out_every = output_every(output_period, step, OUTPUT_PERIOD)
        self.post_z, self.post_v = post_histories(maneuver.posts, np.arange(self.n_steps + 2) * step)
        sim.post[:], sim.vpost[:] = self.post_z[0], self.post_v[0]
        ch = self.model.chassis
        self.ref_local = np.asarray(vehicle.bodies["sprung"].cog, dtype=float) - ch.cog
        self.joint_names, self.joint_table, self.rod = self.model.residual_table()
        self.res_buf = np.zeros(len(self.joint_names))
        n_out = self.n_steps // self.out_every + 1
        n_coord = sim.n_ode2
        self.rec = {
            "t": np.zeros(n_out),
            "q": np.zeros((n_out, n_coord)),
            "qt": np.zeros((n_out, n_coord)),
            "qtt": np.zeros((n_out, n_coord)),
            "tyres": np.zeros((n_out, 4, N_OUT)),
            "driver": np.zeros((n_out, 4)),
        }
        if self.hydro is not None:
            self.rec["strut"] = np.zeros((n_out, len(self.hydro.tags), 4))
        self.rec["stops"] = np.zeros((n_out, 2))
        self.worst = {"r": 0.0, "name": None}
        # the driver's last sample: the rack's first-order hold from rack_prev at t_s to rack
        self.cmd = {"rack": 0.0, "rack_prev": 0.0, "t_s": -1.0, "target": self.driver.target_speed(0.0)}
        self.k = 0
        self.j = 0
        self.first = (0.0, 0.0, 0.0)
        self.model.rack_fn = self.rack

    # ------------------------------------------------------------------ inputs
    def rack(self, t: float) -> float:
        """Rack travel [m] at ``t`` [s]: the shared first-order hold over one driver period (a
        step within one integration step would jerk the rack's mass)."""
        c = self.cmd
        return rack_hold(t, c["t_s"], c["rack_prev"], c["rack"], DRIVER_PERIOD)[0]

    def driver_view(self):
        """What the driver sees: (x, y) of the front-axle ground point, yaw, forward speed of the
        chassis reference point (road frame)."""
        sd = self.mbs.systemData
        q = sd.GetODE2Coordinates() + self.sim.qref
        qt = sd.GetODE2Coordinates_t()
        ch = self.model.chassis
        i = ch.ode2
        e = q[i + 3 : i + 7]
        e = e / np.linalg.norm(e)
        R = rotation_matrices(e[None])[0]
        om = 2.0 * g_matrices(e[None])[0] @ qt[i + 3 : i + 7]
        po = q[i : i + 3] - R @ ch.cog  # chassis-frame origin (front-axle centre, ground)
        vref = qt[i : i + 3] + np.cross(om, R @ self.ref_local)
        yaw = math.atan2(R[1, 0], R[0, 0])
        return po[0] + self.offset[0], po[1] + self.offset[1], yaw, float(vref @ R[:, 0])

    # ------------------------------------------------------------------ per step
    def _record(self, t, tires):
        j, sd, rec = self.j, self.mbs.systemData, self.rec
        rec["t"][j] = t
        rec["q"][j] = sd.GetODE2Coordinates()
        rec["qt"][j] = sd.GetODE2Coordinates_t()
        rec["qtt"][j] = sd.GetODE2Coordinates_tt()
        rec["tyres"][j] = tires
        rec["driver"][j] = (self.rack(t), self.sim.drive_torque, self.sim.brake_torque, self.cmd["target"])
        if self.hydro is not None:
            rec["strut"][j] = self.hydro.record()
        rec["stops"][j] = [self.model.stop_force["fl"], self.model.stop_force["fr"]]
        self.j = j + 1

    def _check_joints(self, t):
        ich, irod, d0, axis = self.rod
        n_joints = len(self.joint_names) - 1
        joint_residuals(
            self.mbs.systemData.GetODE2Coordinates() + self.sim.qref,
            self.joint_table,
            n_joints,
            ich,
            irod,
            d0 + axis * self.rack(t),
            axis,
            self.res_buf,
        )
        jw = int(np.argmax(self.res_buf))
        r = float(self.res_buf[jw])
        if r > self.worst["r"]:
            self.worst["r"], self.worst["name"] = r, self.joint_names[jw]
        if not r < self.residual_tol:
            raise SimulationError(
                f"multibody: joint {self.joint_names[jw]} residual {r:.3e} m exceeds "
                f"{self.residual_tol:g} m at t = {t:.6g} s"
            )

    def _pre_step(self, mbs_, t):
        k, sim = self.k, self.sim
        tk = k * self.step
        if k % self.ctrl_every == 0:
            rack, drive, brake = self.driver.command(tk, self.driver_view())
            if k == 0:
                self.first = (rack, drive, brake)
            self.cmd["rack_prev"] = self.rack(tk)
            self.cmd["rack"], self.cmd["t_s"] = rack, tk
            self.cmd["target"] = self.driver.target_speed(tk)
            sim.drive_torque, sim.brake_torque = drive, brake
            if self.hydro is not None:
                # the levelling, sampled with the driver on the committed strut compression
                self.hydro.level(self.ctrl_every * self.step)
        sim.post[:], sim.vpost[:] = self.post_z[k + 1], self.post_v[k + 1]
        if self.load_f is not None:
            sim.set_chassis_load(self.load_f[k + 1])
        return True

    def _post_step(self, mbs_, t):
        # Exudyn calls it once at the initial state (t = 0) too; t is the end time of the step
        if t < 0.5 * self.step:
            return True
        self.k += 1
        tk = self.k * self.step
        try:
            tires = self.sim.commit()
            if self.check_residuals:
                self._check_joints(tk)
            if self.k % self.out_every == 0:
                self._record(tk, tires)
                if self.progress is not None:
                    self.progress(tk)
        except SimulationError as exc:
            self.sim.error = (tk, "joints", exc)
            return False
        return True

    # ------------------------------------------------------------------ the run
    def _settings(self):
        ss = exu.SimulationSettings()
        ti = ss.timeIntegration
        ti.numberOfSteps = self.n_steps
        ti.endTime = self.n_steps * self.step
        ti.verboseMode = 1 if self.verbose else 0
        ti.stepInformation = 0
        ti.adaptiveStep = False
        ti.automaticStepSize = False
        ti.generalizedAlpha.spectralRadius = self.spectral_radius
        ti.generalizedAlpha.computeInitialAccelerations = True
        ti.newton.useModifiedNewton = self.newton["modified"]
        ti.newton.relativeTolerance = self.newton["tol"]
        ti.newton.absoluteTolerance = 1e-10
        ti.newton.maxIterations = 25
        ti.reuseConstantMassMatrix = False
        ti.newton.modifiedNewtonContractivity = 0.05  # refresh the Jacobian early: fewer residual calls
        for key, val in self.newton["options"].items():
            setattr(ti.newton, key, val)
        ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        ss.solution.file.write = False
        ss.solution.file.writeInitialValues = False
        ss.show.statistics = False
        ss.show.computationTime = False
        return ss

    def run(self) -> Result:
        """Integrate to the end; returns every standard channel."""
        sim, mbs, rec = self.sim, self.mbs, self.rec
        # the initial record: the settled state at speed (its accelerations come from the
        # central differences below)
        init_ty = np.zeros((4, N_OUT))
        CT = exu.ConfigurationType
        q_init = np.asarray(mbs.systemData.GetODE2Coordinates(configuration=CT.Initial))
        qt_init = np.asarray(mbs.systemData.GetODE2Coordinates_t(configuration=CT.Initial))
        sim.evaluate(q_init + sim.qref, qt_init, init_ty)
        mbs.SetPreStepUserFunction(self._pre_step)
        mbs.SetPostStepUserFunction(self._post_step)
        ss = self._settings()
        solver = exu.MainSolverImplicitSecondOrder()
        rec["t"][0], rec["q"][0], rec["qt"][0], rec["tyres"][0] = 0.0, q_init, qt_init, init_ty
        if self.hydro is not None:
            rec["strut"][0] = self.hydro.record()
        rec["stops"][0] = [self.model.stop_force["fl"], self.model.stop_force["fr"]]
        self.j = 1
        sim.n_eval = 0
        sim.t_eval = sim.t_kernel = 0.0
        sim.n_jac = 0
        t_run0, c_run0 = time.perf_counter(), time.process_time()
        try:
            ok = solver.SolveSystem(mbs, ss)
        except Exception as exc:
            raise sim._wrap(exc, float(mbs.systemData.GetTime()), "time integration") from exc
        wall, cpu_run = time.perf_counter() - t_run0, time.process_time() - c_run0
        t_now = float(mbs.systemData.GetTime())
        if sim.error is not None and isinstance(sim.error[2], SimulationError):
            raise sim.error[2]
        if not ok or t_now < ss.timeIntegration.endTime - 0.5 * self.step:
            raise sim._err(t_now, "Newton failure (no convergence of the implicit step)")
        return self._result(cpu_run, wall)

    def _result(self, cpu_run, wall) -> Result:
        J, rec, sim = self.j, self.rec, self.sim
        rec["driver"][0] = (0.0, self.first[1], self.first[2], self.driver.target_speed(0.0))
        T = rec["t"][:J]
        if J > 2:
            # accelerations for the outputs: central differences of the recorded velocities.  The
            # generalized-alpha solver's own acceleration variables carry a period-two oscillation
            # (index-3 constraints; +-4 m/s^2 on chassis.ay in the moose test) that the velocities
            # do not have; the central difference over two steps removes it (second order in h).
            rec["qtt"][:J] = np.gradient(rec["qt"][:J], T, axis=0)
        elif J > 1:
            rec["qtt"][0] = rec["qtt"][1]
        tire_log = {tag: {k: rec["tyres"][:J, i, COL[k]] for k in TIRE_KEYS} for i, tag in enumerate(CORNERS)}
        drv = {k: rec["driver"][:J, c] for c, k in enumerate(("rack", "drive_torque", "brake_torque", "speed_target"))}
        strut_log = None
        if self.hydro is not None:
            strut_log = {
                tag: {k: rec["strut"][:J, i, c] for c, k in enumerate(HYDRO_RECORD)}
                for i, tag in enumerate(self.hydro.tags)
            }
        stop_log = {tag: rec["stops"][:J, i] for i, tag in enumerate(("fl", "fr"))}
        res = sim.channels_from(T, rec["q"][:J], rec["qt"][:J], rec["qtt"][:J], tire_log, drv, strut_log, stop_log)
        x0, y0 = self.offset
        if x0 or y0:
            for name in list(res.channels):
                if name.endswith(".x") and (name.startswith("chassis") or name.startswith("wheel_")):
                    res.channels[name] = res.channels[name] + x0
                if name.endswith(".y") and (name.startswith("chassis") or name.startswith("wheel_")):
                    res.channels[name] = res.channels[name] + y0
        try:
            res.check_finite()
        except Exception as exc:
            raise SimulationError(f"multibody: non-finite output: {exc}") from None
        counts = self.model.counts()
        sim_time = self.n_steps * self.step
        veh = self.vehicle
        res.meta.update(
            {
                "model": "mb",
                "maneuver": self.maneuver.name,
                "method": "generalized-alpha",
                "spectral_radius": self.spectral_radius,
                "step": self.step,
                "cpu_total_s": time.process_time() - self.cpu0,
                "wall_total_s": time.perf_counter() - self.wall0,
                "cpu_s": cpu_run,
                "wall_s": wall,
                "sim_time_s": sim_time,
                "rtf": sim_time / cpu_run if cpu_run > 0 else math.inf,
                "bodies": counts["bodies"],
                "joint_constraint_equations": counts["joint_constraint_equations"],
                "dof": counts["dof"],
                "max_joint_residual": self.worst["r"] if self.check_residuals else None,
                "worst_joint": self.worst["name"],
                "tire_evaluations": sim.n_eval,
                "tire_callback_s": sim.t_eval,
                "tire_kernel_s": sim.t_kernel,
                "jacobian_updates": sim.n_jac,
                "contact": {
                    axle: getattr(veh.tire(axle), "contact_model", "point") + " (shared road grid)"
                    for axle in ("front", "rear")
                },
                "road_grid": [float(v) for v in self.grid.header[:6]],
                "rack_per_rad": float(self.driver.p[P_RACKGAIN]),
                "driver_period": DRIVER_PERIOD,
                "notes": list(self.maneuver.notes),
                **run_provenance(veh, self.maneuver),
            }
        )
        res.meta["tire_limits"] = limits_summary(
            {tag: rec["tyres"][:J, i, COL["limited"]] for i, tag in enumerate(CORNERS)},
            {tag: sim.tires.tp[i, TIRE_INDEX["LIMIT"]] != 0.0 for i, tag in enumerate(CORNERS)},
        )
        if self.hydro is not None:
            st = sim.strut_settle
            res.meta["strut"] = {
                "settle_passes": st["passes"],
                "settle_x": st["x"],
                "settle_force": st["force"],
                "settle_oil_volume": st["oil_volume"],
                "integration": "trapezoidal over the implicit step, committed after convergence",
            }
        if self.load is not None:
            res.meta["load"] = self.load.describe()
        if sim.static is not None:
            st = sim.static
            res.meta["static"] = {
                "held": True,
                "fz": st.fz,
                "fx": st.fx,
                "fy": st.fy,
                "touchdown_fz": st.touchdown,
                "lifted": list(st.lifted),
                "slope_deg": math.degrees(st.slope),
                "solve_s": st.solve_s,
            }
        return res


def simulate_mb(vehicle, maneuver, **options) -> Result:
    """Run ``maneuver`` on the multibody model of ``vehicle``; returns a :class:`~offhighway.result.Result`
    with every standard channel (see the module docstring for the options; :class:`MultibodyRun`
    takes the same)."""
    res = MultibodyRun(vehicle, maneuver, **options).run()
    strut = getattr(vehicle.front_suspension, "strut", None)
    if strut is not None:  # what the strut's law adds to the run (a surrogate's range guard)
        strut.annotate_result(res, vehicle)
    return res

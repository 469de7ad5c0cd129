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
  the wheel (at the step's end time, where the implicit step balances the forces).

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
after any step), ``newton_tol``, ``road_dx``.
"""
from __future__ import annotations

import math
import time

import exudyn as exu
import numpy as np

from ..errors import InvalidValueError, SimulationError
from ..maneuvers.corridor import road_grid
from ..maneuvers.setup import DRIVER_PERIOD, make_driver
from .euler_parameters import g_matrices, rotation_matrices
from .model import CORNERS, joint_residuals
from .tires import COL, N_OUT
from .vehicle_sim import VehicleSimulation

TYRE_KEYS = ("fx", "fy", "fz", "mx", "my", "mz", "kappa", "alpha", "gamma")
#: default integration step [s] of the multibody model
DEFAULT_STEP = 2e-3
#: default output sample period [s]
OUTPUT_PERIOD = 2e-3


def _post_arrays(posts, times):
    """Post lift [m] and its rate [m/s] (central difference, 10 us) under fl, fr, rl, rr at ``times``."""
    z = np.zeros((len(times), 4))
    v = np.zeros((len(times), 4))
    if posts is None:
        return z, v
    d = 1e-5
    for i, w in enumerate(CORNERS):
        z[:, i] = np.asarray(posts.displacement(times, w), dtype=float) * np.ones_like(times)
        v[:, i] = (np.asarray(posts.displacement(times + d, w), dtype=float)
                   - np.asarray(posts.displacement(times - d, w), dtype=float)) / (2 * d) * np.ones_like(times)
    return z, v


def simulate_mb(vehicle, maneuver, *, step: float = DEFAULT_STEP, duration: float | None = None,
                spectral_radius: float = 0.8, tire_mode=None, strut_impl: str = "auto",
                output_period: float | None = None, check_residuals: bool = True, residual_tol: float = 1e-8,
                driver=None, verbose: bool = False, newton_tol: float = 1e-7, modified_newton: bool = True,
                road_dx: float | None = None, kc=None, grid=None, newton_options: dict | None = None):
    """Run ``maneuver`` on the multibody model of ``vehicle``; returns a :class:`~offhighway.result.Result`
    with every standard channel (see the module docstring for the options)."""
    if not (step > 0 and math.isfinite(step)):
        raise InvalidValueError("<argument>", "step", step, "the time step must be > 0 s")
    T_end = float(maneuver.duration if duration is None else duration)
    if not T_end > 0:
        raise InvalidValueError("<argument>", "duration", T_end, "must be > 0 s")
    x0, y0, yaw0 = (tuple(maneuver.start) + (0.0, 0.0, 0.0))[:3]
    if abs(yaw0) > 1e-12:
        raise InvalidValueError(f"maneuver {maneuver.name!r}", "start.yaw", yaw0,
                                "the multibody model starts heading along +x (yaw 0)")
    cpu0 = time.process_time()
    wall0 = time.perf_counter()
    if grid is None:
        grid = road_grid(vehicle, maneuver, dx=road_dx, clip_to_extent=True)
    combined = None if tire_mode is None else (tire_mode == "combined")
    sim = VehicleSimulation(vehicle, grid, step=step, shift=(x0, y0), strut_impl=strut_impl,
                            combined=True if combined is None else combined)
    model, mbs = sim.model, sim.mbs
    sim.settle()
    v0 = float(maneuver.initial_speed)
    sim.set_initial_speed(v0)
    if driver is None:
        driver = make_driver(vehicle, maneuver, kc=kc)
    driver.reset()
    n_steps = int(round(T_end / step))
    ctrl_every = max(1, int(round(DRIVER_PERIOD / step)))
    out_every = max(1, int(round((OUTPUT_PERIOD if output_period is None else output_period) / step)))
    t_steps = np.arange(n_steps + 2) * step
    post_z, post_v = _post_arrays(maneuver.posts, t_steps)
    sim.post[:], sim.vpost[:] = post_z[0], post_v[0]

    ch = model.chassis
    ref_local = np.asarray(vehicle.bodies["sprung"].cog, dtype=float) - ch.cog
    names, tab, (ich, irod, d0, axis) = model.residual_table()
    n_joints = len(names) - 1
    res_buf = np.zeros(n_joints + 1)
    qref = sim.qref
    n_out = n_steps // out_every + 1
    n_coord = sim.n_ode2
    rec_t = np.zeros(n_out)
    rec_q = np.zeros((n_out, n_coord))
    rec_qt = np.zeros((n_out, n_coord))
    rec_qtt = np.zeros((n_out, n_coord))
    rec_ty = np.zeros((n_out, 4, N_OUT))
    rec_drv = np.zeros((n_out, 4))
    worst = {"r": 0.0, "name": None}
    cmd = {"rack": 0.0, "rack_prev": 0.0, "t_s": -1.0, "target": driver.target_speed(0.0)}
    state = {"k": 0, "j": 0}
    first = [0.0, 0.0, 0.0]

    def rack_fn(t):
        # first-order hold (both models): the rod travels from where it is to the new command
        # over one driver period -- a step within one integration step would jerk the rack's mass
        if t <= cmd["t_s"]:
            return cmd["rack_prev"]
        s = min((t - cmd["t_s"]) / DRIVER_PERIOD, 1.0)
        return cmd["rack_prev"] + s * (cmd["rack"] - cmd["rack_prev"])

    model.rack_fn = rack_fn

    def driver_view():
        sd = mbs.systemData
        q = sd.GetODE2Coordinates() + qref
        qt = sd.GetODE2Coordinates_t()
        i = ch.ode2
        e = q[i + 3:i + 7]
        e = e / np.linalg.norm(e)
        R = rotation_matrices(e[None])[0]
        om = 2.0 * g_matrices(e[None])[0] @ qt[i + 3:i + 7]
        po = q[i:i + 3] - R @ ch.cog                  # chassis-frame origin (front-axle centre, ground)
        r = R @ ref_local
        vref = qt[i:i + 3] + np.cross(om, r)
        yaw = math.atan2(R[1, 0], R[0, 0])
        return po[0] + x0, po[1] + y0, yaw, float(vref @ R[:, 0])

    def record(k, t, tyres):
        j = state["j"]
        sd = mbs.systemData
        rec_t[j] = t
        rec_q[j] = sd.GetODE2Coordinates()
        rec_qt[j] = sd.GetODE2Coordinates_t()
        rec_qtt[j] = sd.GetODE2Coordinates_tt()
        rec_ty[j] = tyres
        rec_drv[j] = (rack_fn(t), sim.drive_torque, sim.brake_torque, cmd["target"])
        state["j"] = j + 1

    def check(t):
        joint_residuals(mbs.systemData.GetODE2Coordinates() + qref, tab, n_joints, ich, irod,
                        d0 + axis * rack_fn(t), axis, res_buf)
        jw = int(np.argmax(res_buf))
        r = float(res_buf[jw])
        if r > worst["r"]:
            worst["r"], worst["name"] = r, names[jw]
        if not r < residual_tol:
            raise SimulationError(f"multibody: joint {names[jw]} residual {r:.3e} m exceeds {residual_tol:g} m "
                                  f"at t = {t:.6g} s")

    def pre_step(mbs_, t):
        k = state["k"]
        tk = k * step
        if k % ctrl_every == 0:
            rack, drive, brake = driver.command(tk, driver_view())
            if k == 0:
                first[:] = (rack, drive, brake)
            cmd["rack_prev"] = rack_fn(tk)
            cmd["rack"], cmd["t_s"] = rack, tk
            cmd["target"] = driver.target_speed(tk)
            sim.drive_torque, sim.brake_torque = drive, brake
        sim.post[:], sim.vpost[:] = post_z[k + 1], post_v[k + 1]
        return True

    def post_step(mbs_, t):
        # Exudyn calls it once at the initial state (t = 0) too; t is the end time of the step
        if t < 0.5 * step:
            return True
        k = state["k"] + 1
        state["k"] = k
        tk = k * step
        try:
            tyres = sim.commit()
            if check_residuals:
                check(tk)
            if k % out_every == 0:
                record(k, tk, tyres)
        except SimulationError as exc:
            sim.error = (tk, "joints", exc)
            return False
        return True

    # initial sample: the settled state at speed
    init_ty = np.zeros((4, N_OUT))
    q_init = np.asarray(mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Initial))
    qt_init = np.asarray(mbs.systemData.GetODE2Coordinates_t(configuration=exu.ConfigurationType.Initial))
    sim.evaluate(q_init + qref, qt_init, init_ty)

    mbs.SetPreStepUserFunction(pre_step)
    mbs.SetPostStepUserFunction(post_step)
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.numberOfSteps = n_steps
    ti.endTime = n_steps * step
    ti.verboseMode = 1 if verbose else 0
    ti.stepInformation = 0
    ti.adaptiveStep = False
    ti.automaticStepSize = False
    ti.generalizedAlpha.spectralRadius = spectral_radius
    ti.generalizedAlpha.computeInitialAccelerations = True
    ti.newton.useModifiedNewton = modified_newton
    ti.newton.relativeTolerance = newton_tol
    ti.newton.absoluteTolerance = 1e-10
    ti.newton.maxIterations = 25
    ti.reuseConstantMassMatrix = False
    ti.newton.modifiedNewtonContractivity = 0.05     # refresh the Jacobian early: fewer residual calls
    for key, val in (newton_options or {}).items():
        setattr(ti.newton, key, val)
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    ss.solution.file.write = False
    ss.solution.file.writeInitialValues = False
    ss.show.statistics = False
    ss.show.computationTime = False
    solver = exu.MainSolverImplicitSecondOrder()
    # the initial record: state at t = 0 (accelerations from the solver's first evaluation are
    # not available yet: the t = 0 row takes those of the first step's start, see below)
    rec_t[0] = 0.0
    rec_q[0] = q_init
    rec_qt[0] = qt_init
    rec_ty[0] = init_ty
    state["j"] = 1
    sim.n_eval = 0
    sim.t_eval = sim.t_kernel = 0.0
    sim.n_jac = 0
    t_run0 = time.perf_counter()
    c_run0 = time.process_time()
    try:
        ok = solver.SolveSystem(mbs, ss)
    except Exception as exc:
        raise sim._wrap(exc, float(mbs.systemData.GetTime()), "time integration") from exc
    wall = time.perf_counter() - t_run0
    cpu_run = time.process_time() - c_run0
    t_now = float(mbs.systemData.GetTime())
    if sim.error is not None and isinstance(sim.error[2], SimulationError):
        raise sim.error[2]
    if not ok or t_now < ti.endTime - 0.5 * step:
        raise sim._err(t_now, "Newton failure (no convergence of the implicit step)")
    J = state["j"]
    rec_drv[0] = (0.0, first[1], first[2], driver.target_speed(0.0))
    T = rec_t[:J]
    if J > 2:
        # accelerations for the outputs: central differences of the recorded velocities.  The
        # generalized-alpha solver's own acceleration variables carry a period-two oscillation
        # (index-3 constraints; +-4 m/s^2 on chassis.ay in the moose test) that the velocities
        # do not have; the central difference over two steps removes it (second order in h).
        rec_qtt[:J] = np.gradient(rec_qt[:J], T, axis=0)
    elif J > 1:
        rec_qtt[0] = rec_qtt[1]
    tyre_log = {tag: {k: rec_ty[:J, i, COL[k]] for k in TYRE_KEYS} for i, tag in enumerate(CORNERS)}
    drv = {k: rec_drv[:J, c] for c, k in enumerate(("rack", "drive_torque", "brake_torque", "speed_target"))}
    res = sim.channels_from(T, rec_q[:J], rec_qt[:J], rec_qtt[:J], tyre_log, drv)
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
    cpu = time.process_time() - cpu0
    counts = model.counts()
    sim_time = n_steps * step
    res.meta.update({"model": "mb", "maneuver": maneuver.name, "method": "generalized-alpha",
                     "spectral_radius": spectral_radius, "step": step, "cpu_total_s": cpu,
                     "wall_total_s": time.perf_counter() - wall0, "cpu_s": cpu_run, "wall_s": wall,
                     "sim_time_s": sim_time, "rtf": sim_time / cpu_run if cpu_run > 0 else math.inf,
                     "bodies": counts["bodies"], "joint_constraint_equations": counts["joint_constraint_equations"],
                     "dof": counts["dof"], "max_joint_residual": worst["r"] if check_residuals else None,
                     "worst_joint": worst["name"], "tyre_evaluations": sim.n_eval, "tyre_callback_s": sim.t_eval,
                     "tyre_kernel_s": sim.t_kernel, "jacobian_updates": sim.n_jac,
                     "contact": {axle: getattr(vehicle.tire(axle), "contact_model", "point") + " (shared road grid)"
                                 for axle in ("front", "rear")}, "road_grid": [float(v) for v in grid.header[:6]],
                     "rack_per_rad": float(driver.p[12]), "driver_period": DRIVER_PERIOD,
                     "notes": list(maneuver.notes)})
    return res


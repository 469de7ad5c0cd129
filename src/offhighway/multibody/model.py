"""The detailed 3D multibody model of the tractor on Exudyn, built from one :class:`~offhighway.vehicle.Vehicle`.

Structure (see ``docs/multibody.md``)::

    chassis   = sprung mass + front axle housing + both rear hubs, merged rigidly
                (exact: combined mass, CoG and Huygens-Steiner inertia), 6 DOF
    steer_rod = steering-cylinder through-rod, generic joint to the chassis with all
                six axes locked and the translation along ``steering.axis`` prescribed
                (rheonomic offset = rack travel from the driver)
    per front side: the corner of the vehicle's ``front_suspension.type``, built by its
                template in :mod:`.corners` (double wishbone or McPherson strut: arms/strut,
                upright, wheel on its revolute, tie rod, the strut force element)
    rear wheels: revolute to the chassis about the y axis at the rear wheel centres.

Frames: the Exudyn inertial frame is ISO 8855 (x forward, y left, z up) and coincides
with the vehicle's chassis frame in the design position (origin on the ground below the
midpoint of the front wheel centres).  Every body node sits at the body's CoG with the
reference rotation = identity, so the vehicle file's inertia tensors (about the CoG,
chassis axes) go in unchanged.  Bodies use Euler-parameter nodes (one algebraic
normalisation equation each).

Every joint between two bodies is created through :meth:`MultibodyModel.revolute`,
:meth:`~MultibodyModel.spherical`, :meth:`~MultibodyModel.universal` or
:meth:`~MultibodyModel.prismatic`, which register its independent residual check
(:class:`~.parts.JointCheck`): :meth:`MultibodyModel.constraint_residuals` and the compiled
per-step check (:meth:`MultibodyModel.residual_table`, :func:`joint_residuals`) read that one list.

Front struts: the vehicle's spring and damper (native Exudyn spring-damper for linear laws), a
custom ``strut=`` law, or -- for a vehicle with ``[front_suspension.strut]`` (not on the K&C
bench) -- the hydro-pneumatic strut (:mod:`.hydro`): a Python ``springForceUserFunction`` on the
shared compiled kernel ``strut_step``, its states (gas temperatures, oil volume) integrated by the
trapezoidal rule over the implicit step and committed after convergence
(:meth:`VehicleSimulation.commit <offhighway.multibody.vehicle_sim.VehicleSimulation.commit>`),
like the tyres' transient slips.

External forces on the wheels (tyres, drive and brake torques) are written into Exudyn
loads by one Python ``PreNewtonResidualUserFunction`` per residual evaluation
(:mod:`offhighway.multibody.tires`); their vertical stiffness enters the Newton
Jacobian through a ``SystemJacobianUserFunction``.
"""

from __future__ import annotations

import math

import exudyn as exu
import numpy as np
from exudyn.utilities import RigidBodyInertia

from .._numba import njit
from ..errors import GeometryError
from ..vehicle.equilibrium import combine
from .corners import corner_template
from .hydro import HydroStruts
from .euler_parameters import rotation_matrix
from .parts import CORNERS, FRONT_CORNERS, REAR_CORNERS, SIDES, BodyInfo, Corner, JointCheck, mirror_body, unit

__all__ = [
    "MultibodyModel",
    "StrutLaw",
    "joint_residuals",
    "BodyInfo",
    "Corner",
    "JointCheck",
    "CORNERS",
    "FRONT_CORNERS",
    "REAR_CORNERS",
    "SIDES",
]

#: equations of the Exudyn joint types without a ``constrainedAxes`` list
JOINT_EQUATIONS = {"JointRevoluteZ": 5, "JointPrismaticX": 5}


class StrutLaw:
    """The vehicle's spring + damper along R1-R2: ``force(length, velocity)`` compression + [N].

    Any object with that method can replace it (e.g. a hydro-pneumatic strut)."""

    def __init__(self, spring, damper):
        self.spring, self.damper = spring, damper

    def force(self, length, velocity):
        # spring: compression +; damper: rebound (extension) + pulls ends together -> compression -
        return self.spring.force(length) - self.damper.force(velocity)


class MultibodyModel:
    """Exudyn model of ``vehicle``.

    Parameters
    ----------
    vehicle: the :class:`~offhighway.vehicle.Vehicle`.
    strut: force law of the front struts (``force(length, velocity)``, compression +);
        default the vehicle's hydro-pneumatic strut if it has one (:attr:`hydro`, off the
        bench; ``strut_impl`` ``"hydro"``), else its spring and damper.  ``strut_impl``: ``"native"`` (Exudyn's
        compiled linear spring-damper, only for linear laws), ``"python"`` (a Python
        ``springForceUserFunction`` calling ``strut.force``), ``"symbolic"`` (Exudyn symbolic
        user function, linear laws only); ``"auto"`` = native when both laws are linear.
    bench: build the K&C-bench variant: chassis fixed to the ground, no gravity, no
        wheels, the wheel-centre travel of each side prescribed (see :mod:`.bench`).
    gravity: include gravity (default True).
    """

    def __init__(
        self,
        vehicle,
        *,
        strut=None,
        strut_impl: str = "auto",
        bench: bool = False,
        gravity: bool = True,
        fix_chassis: bool = False,
    ):
        self.vehicle = vehicle
        hydro = getattr(vehicle.front_suspension, "strut", None)
        # the hydro-pneumatic strut (a vehicle with [front_suspension.strut]) unless a custom law
        # replaces it or on the K&C bench (kinematic: the file's linear stand-in spring and damper)
        self.hydro = None
        if hydro is not None and strut is None and not bench:
            self.hydro = HydroStruts(hydro, tuple(FRONT_CORNERS[s] for s in SIDES))
        if self.hydro is not None:
            if strut_impl not in ("auto", "hydro"):
                raise ValueError(
                    f"strut_impl={strut_impl!r}: the hydro-pneumatic strut has its own user function; use 'auto'"
                )
            strut_impl = "hydro"
        self.corner_template = corner_template(vehicle)  # the front-corner builder of its suspension type
        self.bench = bench
        self.fix_chassis = fix_chassis or bench
        self.strut = (
            strut if strut is not None else StrutLaw(vehicle.front_suspension.spring, vehicle.front_suspension.damper)
        )
        fs = vehicle.front_suspension
        linear = fs.spring.type == "linear" and fs.damper.type == "linear" and strut is None
        if strut_impl == "hydro" and self.hydro is None:
            raise ValueError("strut_impl='hydro' needs a vehicle with [front_suspension.strut] (not on the bench)")
        if strut_impl == "auto":
            strut_impl = "native" if linear else "python"
        if strut_impl in ("native", "symbolic") and not linear:
            raise ValueError(f"strut_impl={strut_impl!r} needs linear spring and damper laws; use 'python'")
        self.strut_impl = strut_impl
        self.g = float(vehicle.geometry["g"]) if gravity and not bench else 0.0
        if strut is not None and strut_impl == "auto":
            strut_impl = "python"
        self.SC = exu.SystemContainer()
        self.mbs = self.SC.AddSystem()
        self.bodies: dict[str, BodyInfo] = {}
        self.corners: dict[str, Corner] = {}
        self.joints: dict[str, int] = {}
        self.struts: dict[str, int] = {}
        self.stops: dict[str, int] = {}  # the end stops' force elements per front corner
        self.stop_force: dict[str, float] = {}  # their last force [N] (on the wheel, along its travel)
        self.checks: list[JointCheck] = []  # every two-body joint's residual check, in build order
        self.rack = 0.0  # prescribed rack travel [m] (steer rod along steering.axis)
        self.rack_fn = None  # optional callable t -> rack (overrides self.rack)
        self.travel = {"left": 0.0, "right": 0.0}  # bench only
        self._build()
        self.mbs.Assemble()
        for b in self.bodies.values():
            b.ode2 = int(self.mbs.GetNodeODE2Index(b.node))
        self._check_assembly()

    # ------------------------------------------------------------------ build
    def add_body(self, name, mass, cog, inertia) -> BodyInfo:
        """A rigid body with its node at ``cog`` (chassis frame) and the inertia about the CoG."""
        inert = RigidBodyInertia(mass=float(mass), inertiaTensor=np.asarray(inertia, dtype=float), com=[0.0, 0.0, 0.0])
        res = self.mbs.CreateRigidBody(
            name=name,
            referencePosition=np.asarray(cog, dtype=float).tolist(),
            inertia=inert,
            gravity=[0.0, 0.0, -self.g],
            returnDict=True,
            show=False,
        )
        info = BodyInfo(
            name,
            res["bodyNumber"],
            res["nodeNumber"],
            float(mass),
            np.asarray(cog, dtype=float),
            np.asarray(inertia, dtype=float),
        )
        self.bodies[name] = info
        return info

    def side_body(self, key, side):
        """(mass, CoG, inertia) of the vehicle body ``key`` (given for the left) on ``side``."""
        body = self.vehicle.bodies[key]
        if side == "left":
            return body.mass, body.cog, body.inertia
        return mirror_body(body.mass, body.cog, body.inertia)

    # joints between two bodies, each with its residual check (design points, chassis frame)
    def revolute(self, name, a: BodyInfo, b: BodyInfo, position, axis, check_points):
        """Revolute joint about ``axis`` through ``position``; checked at ``check_points`` (two points
        of the axis: their distance is the axis misalignment times the lever)."""
        self.joints[name] = self.mbs.CreateRevoluteJoint(
            itemNumbers=[a.obj, b.obj], position=position.tolist(), axis=axis.tolist(), show=False
        )
        self.checks.append(JointCheck(name, a, b, tuple(check_points)))

    def spherical(self, name, a: BodyInfo, b: BodyInfo, position):
        self.joints[name] = self.mbs.CreateSphericalJoint(
            itemNumbers=[a.obj, b.obj], position=position.tolist(), show=False
        )
        self.checks.append(JointCheck(name, a, b, (position,)))

    def universal(self, name, a: BodyInfo, b: BodyInfo, position, frame):
        """Universal joint at ``position``: rotation about ``frame``'s z locked, about x (on ``a``)
        and y (on ``b``) free; checked at the joint point."""
        self.joints[name] = self.mbs.CreateGenericJoint(
            itemNumbers=[a.obj, b.obj],
            position=position.tolist(),
            rotationMatrixAxes=frame,
            constrainedAxes=[1, 1, 1, 0, 0, 1],
            show=False,
        )
        self.checks.append(JointCheck(name, a, b, (position,)))

    def prismatic(self, name, a: BodyInfo, b: BodyInfo, position, axis, check_points):
        """Prismatic joint: ``b`` slides on ``a`` along ``axis`` (unit, fixed to ``a``) through
        ``position``, rotation locked; checked by the lateral gap at ``check_points`` (two on the
        axis for its alignment, one off it for the locked rotation)."""
        self.joints[name] = self.mbs.CreatePrismaticJoint(
            itemNumbers=[a.obj, b.obj], position=position.tolist(), axis=axis.tolist(), show=False
        )
        self.checks.append(JointCheck(name, a, b, tuple(check_points), axis=np.asarray(axis, dtype=float)))

    def _build(self):
        veh, mbs = self.vehicle, self.mbs
        b = veh.bodies
        self.ground = mbs.CreateGround(show=False)
        # chassis: sprung mass + axle housing + both rear hubs, exact rigid merging
        parts = [
            (b["sprung"].mass, b["sprung"].cog, b["sprung"].inertia),
            (b["axle"].mass, b["axle"].cog, b["axle"].inertia),
            (b["strut_r"].mass, b["strut_r"].cog, b["strut_r"].inertia),
            mirror_body(b["strut_r"].mass, b["strut_r"].cog, b["strut_r"].inertia),
        ]
        m, cog, inertia = combine(parts)
        ch = self.add_body("chassis", m, cog, inertia)
        self.chassis = ch
        if self.fix_chassis:
            self.joints["chassis_fix"] = mbs.CreateGenericJoint(
                itemNumbers=[self.ground, ch.obj], position=cog.tolist(), constrainedAxes=[1] * 6, show=False
            )
        # steering-cylinder rod, prescribed along steering.axis
        sc = b["steer_cyl"]
        rod = self.add_body("steer_rod", sc.mass, sc.cog, sc.inertia)
        self.steer_axis = unit(veh.steering.axis)
        ax = self.steer_axis

        # all six axes locked; the offset moves the rod by rack * axis in CHASSIS axes.  Exudyn's
        # generic joint takes the translational offset in the global frame (checked: a joint on a
        # body yawed by 0.3 rad keeps p1 - p0 = offset globally), so the chassis-frame offset is
        # rotated by the chassis' current orientation (fixed-point in Newton: the rotation's
        # derivative is not in the Jacobian; the residual is exact)
        OV, CT = exu.OutputVariableType, exu.ConfigurationType
        ch_node = ch.node

        def rack_offset(mbs_, t, itemNumber, par):
            r = self.rack_fn(t) if self.rack_fn is not None else self.rack
            if r == 0.0:
                return [0.0] * 6
            R = mbs_.GetNodeOutput(ch_node, OV.RotationMatrix, configuration=CT.Current)
            return [
                r * (R[0] * ax[0] + R[1] * ax[1] + R[2] * ax[2]),
                r * (R[3] * ax[0] + R[4] * ax[1] + R[5] * ax[2]),
                r * (R[6] * ax[0] + R[7] * ax[1] + R[8] * ax[2]),
                0.0,
                0.0,
                0.0,
            ]

        self._rack_offset = rack_offset
        self.joints["steer_rod"] = mbs.CreateGenericJoint(
            itemNumbers=[ch.obj, rod.obj],
            position=sc.cog.tolist(),
            constrainedAxes=[1] * 6,
            offsetUserFunction=rack_offset,
            show=False,
        )
        for side in SIDES:
            corner = self.corner_template(self, side, rod).build()
            self.corners[corner.name] = corner
        if not self.bench:
            for side in SIDES:
                self._build_rear(side)

    def _build_rear(self, side):
        veh = self.vehicle
        tag = REAR_CORNERS[side]
        s = 1.0 if side == "left" else -1.0
        A = np.array([-veh.geometry["w"], s * veh.geometry["track_r"] / 2, veh.rear_wheel_center_z])
        wheel = self.add_body(f"wheel_{tag}", *self.side_body("wheel_r", side))
        y = np.array([0.0, 1.0, 0.0])
        self.revolute(f"rev_wheel_{tag}", self.chassis, wheel, A, y, (A, A - 0.5 * y))
        self.corners[tag] = Corner(tag, side, False, wheel, self.chassis, A, y.copy(), {})

    # ------------------------------------------------------------------ checks and counts
    def _check_assembly(self):
        res = self.constraint_residuals()
        worst = max(res, key=res.get)
        if res[worst] > 1e-9:
            raise GeometryError(
                self.vehicle.source,
                "front_suspension.hardpoints",
                worst,
                f"joint {worst} does not assemble in the design position (residual {res[worst]:.3e} m)",
            )

    def joint_equations(self) -> dict[str, int]:
        """Active constraint equations of each joint (generic joints keep a Lagrange multiplier
        for their free axes too, so the algebraic-coordinate count overstates them)."""
        out = {}
        for name, j in self.joints.items():
            d = self.mbs.GetObject(j)
            typ = d["objectType"]
            if typ in JOINT_EQUATIONS:
                out[name] = JOINT_EQUATIONS[typ]
            elif "constrainedAxes" in d:
                out[name] = int(sum(d["constrainedAxes"]))
            else:  # pragma: no cover
                raise AssertionError(f"unknown joint type {typ}")
        return out

    def counts(self) -> dict:
        """Bodies, joints, constraint equations and degrees of freedom of the assembled model."""
        mbs = self.mbs
        n_ode2 = mbs.systemData.GetODE2Coordinates().size
        n_ae = mbs.systemData.GetAECoordinates().size
        n_nodes = len(self.bodies)
        joint_eqs = sum(self.joint_equations().values())
        return {
            "bodies": n_nodes,
            "joints": len(self.joints),
            "force_elements": len(self.struts),
            "ode2_coordinates": n_ode2,
            "algebraic_equations": n_ae,
            "joint_constraint_equations": joint_eqs,
            "euler_parameter_constraints": n_nodes,
            "dof": 6 * n_nodes - joint_eqs,
        }

    # ------------------------------------------------------------------ state access
    def node_pose(self, body: BodyInfo, config=exu.ConfigurationType.Current):
        """(position of the node = CoG, rotation matrix) of ``body``."""
        mbs = self.mbs
        p = np.asarray(mbs.GetNodeOutput(body.node, exu.OutputVariableType.Position, configuration=config))
        R = np.asarray(
            mbs.GetNodeOutput(body.node, exu.OutputVariableType.RotationMatrix, configuration=config)
        ).reshape(3, 3)
        return p, R

    def point(self, body: BodyInfo, design_point, config=exu.ConfigurationType.Current) -> np.ndarray:
        """Current inertial position of the material point of ``body`` whose design position is given."""
        p, R = self.node_pose(body, config)
        return p + R @ (np.asarray(design_point, dtype=float) - body.cog)

    def constraint_residuals(self, config=exu.ConfigurationType.Current) -> dict[str, float]:
        """Independent check of every joint [m] (:attr:`checks`): the largest distance between the
        two bodies' copies of the joint's points -- for a revolute joint two points of its axis
        (axis misalignment x lever), for the universal joint its centre, for a prismatic joint the
        gap lateral to the sliding axis -- and the steering rod's offset from its axis."""
        out = {}
        for c in self.checks:
            Ra = self.node_pose(c.a, config)[1] if c.axis is not None else None
            worst = 0.0
            for P in c.points:
                d = self.point(c.a, P, config) - self.point(c.b, P, config)
                if Ra is not None:
                    u = Ra @ c.axis
                    d = d - u * float(d @ u)
                worst = max(worst, float(np.linalg.norm(d)))
            out[c.name] = worst
        # the steer rod: on its axis through the design point, not rotated
        B = self.bodies
        ch = self.chassis
        rod = B["steer_rod"]
        pr, Rr = self.node_pose(rod, config)
        pc, Rc = self.node_pose(ch, config)
        d = Rc.T @ (pr - pc) - (rod.cog - ch.cog)
        lateral = d - self.steer_axis * float(d @ self.steer_axis)
        out["steer_rod"] = float(max(np.linalg.norm(lateral), np.linalg.norm(Rc.T @ Rr - np.eye(3))))
        return {k: float(v) for k, v in out.items()}

    def residual_table(self):
        """The joint checks of :meth:`constraint_residuals` as arrays for the compiled
        :func:`joint_residuals`: per joint point a row (joint id, ODE2 index of body a, of body b,
        point - CoG of a (3), of b (3), sliding axis fixed to a (3; zero = no sliding)); the steer
        rod separately.  Returns (names, table, steer-rod info)."""
        names, rows = [], []
        for j, c in enumerate(self.checks):
            names.append(c.name)
            axis = np.zeros(3) if c.axis is None else c.axis
            for P in c.points:
                P = np.asarray(P, dtype=float)
                rows.append((j, c.a.ode2, c.b.ode2, *(P - c.a.cog), *(P - c.b.cog), *axis))
        names.append("steer_rod")
        tab = np.array(rows, dtype=float)
        ch, rod = self.chassis, self.bodies["steer_rod"]
        rod_info = (ch.ode2, rod.ode2, rod.cog - ch.cog, self.steer_axis.copy())
        return names, tab, rod_info

    def max_residual(self, config=exu.ConfigurationType.Current) -> tuple[str, float]:
        res = self.constraint_residuals(config)
        k = max(res, key=res.get)
        return k, res[k]

    def chassis_point(self, design_point, config=exu.ConfigurationType.Current):
        return self.point(self.chassis, design_point, config)

    def local_in_chassis(self, p_inertial, config=exu.ConfigurationType.Current):
        """Inertial point -> chassis-frame coordinates (the design chassis frame moving with the chassis)."""
        pc, Rc = self.node_pose(self.chassis, config)
        return Rc.T @ (np.asarray(p_inertial) - pc) + self.chassis.cog

    def wheel_travel(self, tag, config=exu.ConfigurationType.Current) -> float:
        """Suspension travel [m] of a front corner: chassis-z displacement of the wheel centre A
        (on the upright) from the design position, bump + (as the kinematics package defines it)."""
        c = self.corners[tag]
        A = self.point(c.carrier, c.A0, config)
        return float(self.local_in_chassis(A, config)[2] - c.A0[2])

    def strut_motion(self, tag, config=exu.ConfigurationType.Current) -> tuple[float, float]:
        """Compression ``x = L_design - L`` [m] (bump +) and its rate ``v = -dL/dt`` [m/s] of the
        front strut ``tag`` (the force element's own ``-deltaL``, ``-deltaL_t``)."""
        (b1, P1), (b2, P2) = self.corners[tag].damper
        OV = exu.OutputVariableType
        mbs = self.mbs
        r1, r2 = self.point(b1, P1, config), self.point(b2, P2, config)
        v1, v2 = (
            np.asarray(
                mbs.GetObjectOutputBody(b.obj, OV.Velocity, localPosition=(P - b.cog).tolist(), configuration=config)
            )
            for b, P in ((b1, P1), (b2, P2))
        )
        d = r2 - r1
        L = float(np.linalg.norm(d))
        L0 = float(np.linalg.norm(np.asarray(P2, dtype=float) - np.asarray(P1, dtype=float)))
        return L0 - L, -float(d @ (v2 - v1)) / L

    def strut_length(self, tag, config=exu.ConfigurationType.Current) -> float:
        """Length [m] of the front strut ``tag`` between its force-element ends (|R2 - R1|)."""
        (b1, P1), (b2, P2) = self.corners[tag].damper
        return float(np.linalg.norm(self.point(b1, P1, config) - self.point(b2, P2, config)))


@njit(cache=True)
def joint_residuals(q, tab, n_joints, ich, irod, d0, axis, res):
    """Compiled :meth:`MultibodyModel.constraint_residuals` at total coordinates ``q``: per joint
    the largest distance between the two bodies' copies of its points [m] (lateral to the sliding
    axis for a prismatic joint) into ``res``
    (``n_joints`` + 1 entries, the last the steer rod's lateral offset / rotation error)."""
    for j in range(n_joints + 1):
        res[j] = 0.0
    gap = np.empty(3)
    u = np.empty(3)
    for k in range(tab.shape[0]):
        j = int(tab[k, 0])
        ia = int(tab[k, 1])
        ib = int(tab[k, 2])
        Ra = rotation_matrix(q, ia + 3)
        Rb = rotation_matrix(q, ib + 3)
        for c in range(3):
            pa = q[ia + c] + Ra[c, 0] * tab[k, 3] + Ra[c, 1] * tab[k, 4] + Ra[c, 2] * tab[k, 5]
            pb = q[ib + c] + Rb[c, 0] * tab[k, 6] + Rb[c, 1] * tab[k, 7] + Rb[c, 2] * tab[k, 8]
            gap[c] = pa - pb
        if tab[k, 9] != 0.0 or tab[k, 10] != 0.0 or tab[k, 11] != 0.0:
            # sliding joint: drop the gap's component along the axis (fixed to body a)
            along = 0.0
            for c in range(3):
                u[c] = Ra[c, 0] * tab[k, 9] + Ra[c, 1] * tab[k, 10] + Ra[c, 2] * tab[k, 11]
                along += gap[c] * u[c]
            for c in range(3):
                gap[c] -= along * u[c]
        d = math.sqrt(gap[0] ** 2 + gap[1] ** 2 + gap[2] ** 2)
        if d > res[j]:
            res[j] = d
    Rc = rotation_matrix(q, ich + 3)
    Rr = rotation_matrix(q, irod + 3)
    dv = np.empty(3)
    for c in range(3):
        dv[c] = (
            Rc[0, c] * (q[irod] - q[ich])
            + Rc[1, c] * (q[irod + 1] - q[ich + 1])
            + Rc[2, c] * (q[irod + 2] - q[ich + 2])
        ) - d0[c]
    a = dv[0] * axis[0] + dv[1] * axis[1] + dv[2] * axis[2]
    lat = math.sqrt((dv[0] - a * axis[0]) ** 2 + (dv[1] - a * axis[1]) ** 2 + (dv[2] - a * axis[2]) ** 2)
    rot = 0.0
    for r in range(3):
        for c in range(3):
            v = Rc[0, r] * Rr[0, c] + Rc[1, r] * Rr[1, c] + Rc[2, r] * Rr[2, c] - (1.0 if r == c else 0.0)
            rot += v * v
    res[n_joints] = max(lat, math.sqrt(rot))

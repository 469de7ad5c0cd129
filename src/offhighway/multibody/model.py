"""The detailed 3D multibody model of the tractor on Exudyn, built from one :class:`~offhighway.vehicle.Vehicle`.

Structure (see ``docs/multibody.md``)::

    chassis   = sprung mass + front axle housing + both rear hubs, merged rigidly
                (exact: combined mass, CoG and Huygens-Steiner inertia), 6 DOF
    steer_rod = steering-cylinder through-rod, generic joint to the chassis with all
                six axes locked and the translation along ``steering.axis`` prescribed
                (rheonomic offset = rack travel from the driver)
    per front side:
      wishbone_up   revolute to the chassis about C2->C1
      wishbone_low  revolute to the chassis about E2->E1
      upright       spherical to wishbone_up at K, spherical to wishbone_low at D
      wheel         revolute to the upright about W->A (spin axis)
      tie_rod       spherical to the upright at M, universal (spin about M-N locked)
                    to the steer rod at N -- one constraint less than 2 spherical
                    joints would give, so no free spin of the rod
      strut         force element R1 (lower wishbone) - R2 (chassis) from the vehicle's
                    spring and damper laws (replaceable by any ``strut`` object)
    rear wheels: revolute to the chassis about the y axis at the rear wheel centres.

Frames: the Exudyn inertial frame is ISO 8855 (x forward, y left, z up) and coincides
with the vehicle's chassis frame in the design position (origin on the ground below the
midpoint of the front wheel centres).  Every body node sits at the body's CoG with the
reference rotation = identity, so the vehicle file's inertia tensors (about the CoG,
chassis axes) go in unchanged.  Bodies use Euler-parameter nodes (one algebraic
normalisation equation each).

External forces on the wheels (tyres, drive and brake torques) are written into Exudyn
loads by one Python ``PreNewtonResidualUserFunction`` per residual evaluation
(:mod:`offhighway.multibody.tires`); their vertical stiffness enters the Newton
Jacobian through a ``SystemJacobianUserFunction``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import math

import exudyn as exu
import numpy as np
from exudyn.utilities import RigidBodyInertia

from .._numba import njit
from ..errors import GeometryError
from ..vehicle.equilibrium import combine
from .euler_parameters import rotation_matrix

MIRROR = np.array([1.0, -1.0, 1.0])
SIDES = ("left", "right")
FRONT_CORNERS = {"left": "fl", "right": "fr"}
REAR_CORNERS = {"left": "rl", "right": "rr"}
CORNERS = ("fl", "fr", "rl", "rr")


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def frame_with_axis(axis, index: int = 2) -> np.ndarray:
    """A rotation matrix whose column ``index`` is the unit vector ``axis``."""
    a = unit(axis)
    helper = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    b = unit(np.cross(a, helper))
    c = np.cross(a, b)
    cols = [None, None, None]
    cols[index] = a
    cols[(index + 1) % 3] = b
    cols[(index + 2) % 3] = c
    return np.column_stack(cols)


def _mirror_body(mass, cog, inertia):
    M = np.diag(MIRROR)
    return mass, np.asarray(cog) * MIRROR, M @ np.asarray(inertia) @ M


@dataclass
class BodyInfo:
    """An Exudyn body of the model: its indices and the design CoG (chassis frame)."""

    name: str
    obj: int
    node: int
    mass: float
    cog: np.ndarray
    inertia: np.ndarray
    ode2: int = -1          # first ODE2 coordinate index of the node (set after Assemble)


@dataclass
class Corner:
    """Per-wheel bookkeeping."""

    name: str               # fl, fr, rl, rr
    side: str
    front: bool
    wheel: BodyInfo
    carrier: BodyInfo       # upright (front) or chassis (rear)
    A0: np.ndarray          # design wheel centre (chassis frame)
    axis0: np.ndarray       # design spin axis, unit, pointing left (+y): forward rolling = + rotation
    hp: dict = field(default_factory=dict)
    loads: dict = field(default_factory=dict)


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
        default the vehicle's spring and damper.  ``strut_impl``: ``"native"`` (Exudyn's
        compiled linear spring-damper, only for linear laws), ``"python"`` (a Python
        ``springForceUserFunction`` calling ``strut.force``), ``"symbolic"`` (Exudyn symbolic
        user function, linear laws only); ``"auto"`` = native when both laws are linear.
    bench: build the K&C-bench variant: chassis fixed to the ground, no gravity, no
        wheels, the wheel-centre travel of each side prescribed (see :mod:`.bench`).
    gravity: include gravity (default True).
    """

    def __init__(self, vehicle, *, strut=None, strut_impl: str = "auto", bench: bool = False,
                 gravity: bool = True, fix_chassis: bool = False):
        self.vehicle = vehicle
        self.bench = bench
        self.fix_chassis = fix_chassis or bench
        self.strut = strut if strut is not None else StrutLaw(vehicle.front_suspension.spring,
                                                                vehicle.front_suspension.damper)
        fs = vehicle.front_suspension
        linear = fs.spring.type == "linear" and fs.damper.type == "linear" and strut is None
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
        self.rack = 0.0                       # prescribed rack travel [m] (steer rod along steering.axis)
        self.rack_fn = None                   # optional callable t -> rack (overrides self.rack)
        self.travel = {"left": 0.0, "right": 0.0}  # bench only
        self._build()
        self.mbs.Assemble()
        for b in self.bodies.values():
            b.ode2 = int(self.mbs.GetNodeODE2Index(b.node))
        self._check_assembly()

    # ------------------------------------------------------------------ build
    def _body(self, name, mass, cog, inertia):
        inert = RigidBodyInertia(mass=float(mass), inertiaTensor=np.asarray(inertia, dtype=float),
                                 com=[0.0, 0.0, 0.0])
        res = self.mbs.CreateRigidBody(name=name, referencePosition=np.asarray(cog, dtype=float).tolist(),
                                       inertia=inert, gravity=[0.0, 0.0, -self.g], returnDict=True,
                                       show=False)
        info = BodyInfo(name, res["bodyNumber"], res["nodeNumber"], float(mass), np.asarray(cog, dtype=float),
                        np.asarray(inertia, dtype=float))
        self.bodies[name] = info
        return info

    def _build(self):
        veh, mbs = self.vehicle, self.mbs
        b = veh.bodies
        self.ground = mbs.CreateGround(show=False)
        # chassis: sprung mass + axle housing + both rear hubs, exact rigid merging
        parts = [(b["sprung"].mass, b["sprung"].cog, b["sprung"].inertia),
                 (b["axle"].mass, b["axle"].cog, b["axle"].inertia),
                 (b["strut_r"].mass, b["strut_r"].cog, b["strut_r"].inertia),
                 _mirror_body(b["strut_r"].mass, b["strut_r"].cog, b["strut_r"].inertia)]
        m, cog, inertia = combine(parts)
        ch = self._body("chassis", m, cog, inertia)
        self.chassis = ch
        if self.fix_chassis:
            self.joints["chassis_fix"] = mbs.CreateGenericJoint(
                itemNumbers=[self.ground, ch.obj], position=cog.tolist(), constrainedAxes=[1] * 6, show=False)
        # steering-cylinder rod, prescribed along steering.axis
        sc = b["steer_cyl"]
        rod = self._body("steer_rod", sc.mass, sc.cog, sc.inertia)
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
            return [r * (R[0] * ax[0] + R[1] * ax[1] + R[2] * ax[2]), r * (R[3] * ax[0] + R[4] * ax[1] + R[5] * ax[2]),
                    r * (R[6] * ax[0] + R[7] * ax[1] + R[8] * ax[2]), 0.0, 0.0, 0.0]

        self._rack_offset = rack_offset
        self.joints["steer_rod"] = mbs.CreateGenericJoint(
            itemNumbers=[ch.obj, rod.obj], position=sc.cog.tolist(),
            constrainedAxes=[1] * 6, offsetUserFunction=rack_offset, show=False)
        for side in SIDES:
            self._build_front(side, rod)
        if not self.bench:
            for side in SIDES:
                self._build_rear(side)

    def _side_body(self, key, side):
        body = self.vehicle.bodies[key]
        if side == "left":
            return body.mass, body.cog, body.inertia
        return _mirror_body(body.mass, body.cog, body.inertia)

    def _build_front(self, side, rod):
        veh, mbs = self.vehicle, self.mbs
        hp = {k: np.asarray(v, dtype=float) for k, v in veh.hardpoints_side(side).items()}
        tag = FRONT_CORNERS[side]
        ch = self.chassis
        up = self._body(f"wishbone_up_{tag}", *self._side_body("wishbone_up", side))
        low = self._body(f"wishbone_low_{tag}", *self._side_body("wishbone_low", side))
        upr = self._body(f"upright_{tag}", *self._side_body("strut_f", side))
        tie = self._body(f"tie_rod_{tag}", *self._side_body("steer_link", side))
        J = self.joints
        J[f"rev_up_{tag}"] = mbs.CreateRevoluteJoint(itemNumbers=[ch.obj, up.obj], position=hp["C1"].tolist(),
                                                     axis=unit(hp["C1"] - hp["C2"]).tolist(), show=False)
        J[f"rev_low_{tag}"] = mbs.CreateRevoluteJoint(itemNumbers=[ch.obj, low.obj], position=hp["E1"].tolist(),
                                                      axis=unit(hp["E1"] - hp["E2"]).tolist(), show=False)
        J[f"sph_K_{tag}"] = mbs.CreateSphericalJoint(itemNumbers=[up.obj, upr.obj], position=hp["K"].tolist(),
                                                     show=False)
        J[f"sph_D_{tag}"] = mbs.CreateSphericalJoint(itemNumbers=[low.obj, upr.obj], position=hp["D"].tolist(),
                                                     show=False)
        J[f"sph_M_{tag}"] = mbs.CreateSphericalJoint(itemNumbers=[upr.obj, tie.obj], position=hp["M"].tolist(),
                                                     show=False)
        # universal joint at N: frame z along the rod; x (on the steer rod) and y (on the tie rod) free
        J[f"univ_N_{tag}"] = mbs.CreateGenericJoint(itemNumbers=[rod.obj, tie.obj], position=hp["N"].tolist(),
                                                    rotationMatrixAxes=frame_with_axis(hp["M"] - hp["N"], 2),
                                                    constrainedAxes=[1, 1, 1, 0, 0, 1], show=False)
        axis_left = unit(hp["A"] - hp["W"]) * (1.0 if side == "left" else -1.0)
        if self.bench:
            # travel: wheel-centre z of the upright point A relative to the (fixed) chassis, prescribed
            def travel_offset(mbs_, t, itemNumber, par, side=side):
                return [0.0, 0.0, self.travel[side], 0.0, 0.0, 0.0]
            setattr(self, f"_travel_offset_{side}", travel_offset)
            J[f"travel_{tag}"] = mbs.CreateGenericJoint(itemNumbers=[self.ground, upr.obj], position=hp["A"].tolist(),
                                                        constrainedAxes=[0, 0, 1, 0, 0, 0],
                                                        offsetUserFunction=travel_offset, show=False)
            wheel = None
        else:
            wheel = self._body(f"wheel_{tag}", *self._side_body("wheel_f", side))
            J[f"rev_wheel_{tag}"] = mbs.CreateRevoluteJoint(itemNumbers=[upr.obj, wheel.obj],
                                                            position=hp["A"].tolist(),
                                                            axis=axis_left.tolist(), show=False)
        # strut R1 (lower wishbone) - R2 (chassis / axle housing)
        self.struts[tag] = self._strut(low, ch, hp["R1"], hp["R2"], tag)
        self.corners[tag] = Corner(tag, side, True, wheel, upr, hp["A"].copy(), axis_left, hp)

    def _strut(self, low, ch, R1, R2, tag):
        mbs = self.mbs
        L0 = float(np.linalg.norm(R2 - R1))
        fs = self.vehicle.front_suspension
        kw = dict(itemNumbers=[low.obj, ch.obj], localPosition0=(R1 - low.cog).tolist(),
                  localPosition1=(R2 - ch.cog).tolist(), referenceLength=L0, show=False)
        if self.strut_impl == "native":
            # Exudyn: tension force = k (L - L0) + d L_t + force; the vehicle's law:
            # compression = F0 + k (L0 - L) - c L_t  ->  force = -F0
            return mbs.CreateSpringDamper(stiffness=fs.spring.rate, damping=fs.damper.coefficient,
                                          force=-fs.spring.force_at_design, **kw)
        if self.strut_impl == "python":
            law = self.strut

            def strut_force(mbs_, t, itemNumber, deltaL, deltaL_t, stiffness, damping, force, L0=L0):
                return -float(law.force(L0 + deltaL, deltaL_t))

            setattr(self, f"_strut_fn_{tag}", strut_force)
            return mbs.CreateSpringDamper(springForceUserFunction=strut_force, **kw)
        if self.strut_impl == "symbolic":
            from exudyn.advancedUtilities import CreateSymbolicUserFunction
            k, c, F0 = fs.spring.rate, fs.damper.coefficient, fs.spring.force_at_design

            def sym_force(mbs_, t, itemNumber, deltaL, deltaL_t, stiffness, damping, force):
                return k * deltaL + c * deltaL_t - F0

            uf = CreateSymbolicUserFunction(mbs, sym_force, "springForceUserFunction",
                                            itemTypeName="ObjectConnectorSpringDamper")
            self.__dict__.setdefault("_sym_ufs", []).append(uf)   # keep the expression tree alive
            return mbs.CreateSpringDamper(springForceUserFunction=uf, **kw)
        raise ValueError(f"strut_impl must be 'auto', 'native', 'python' or 'symbolic', not {self.strut_impl!r}")

    def _build_rear(self, side):
        veh, mbs = self.vehicle, self.mbs
        tag = REAR_CORNERS[side]
        s = 1.0 if side == "left" else -1.0
        A = np.array([-veh.geometry["w"], s * veh.geometry["track_r"] / 2, veh.rear_wheel_center_z])
        wheel = self._body(f"wheel_{tag}", *self._side_body("wheel_r", side))
        self.joints[f"rev_wheel_{tag}"] = mbs.CreateRevoluteJoint(itemNumbers=[self.chassis.obj, wheel.obj],
                                                                  position=A.tolist(), axis=[0.0, 1.0, 0.0],
                                                                  show=False)
        self.corners[tag] = Corner(tag, side, False, wheel, self.chassis, A, np.array([0.0, 1.0, 0.0]), {})

    # ------------------------------------------------------------------ checks and counts
    def _check_assembly(self):
        res = self.constraint_residuals()
        worst = max(res, key=res.get)
        if res[worst] > 1e-9:
            raise GeometryError(self.vehicle.source, "front_suspension.hardpoints", worst,
                                f"joint {worst} does not assemble in the design position "
                                f"(residual {res[worst]:.3e} m)")

    def joint_equations(self) -> dict[str, int]:
        """Active constraint equations of each joint (generic joints keep a Lagrange multiplier
        for their free axes too, so the algebraic-coordinate count overstates them)."""
        out = {}
        for name, j in self.joints.items():
            d = self.mbs.GetObject(j)
            typ = d["objectType"]
            if typ == "JointRevoluteZ":
                out[name] = 5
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
        return {"bodies": n_nodes, "joints": len(self.joints), "force_elements": len(self.struts),
                "ode2_coordinates": n_ode2, "algebraic_equations": n_ae,
                "joint_constraint_equations": joint_eqs, "euler_parameter_constraints": n_nodes,
                "dof": 6 * n_nodes - joint_eqs}

    # ------------------------------------------------------------------ state access
    def node_pose(self, body: BodyInfo, config=exu.ConfigurationType.Current):
        """(position of the node = CoG, rotation matrix) of ``body``."""
        mbs = self.mbs
        p = np.asarray(mbs.GetNodeOutput(body.node, exu.OutputVariableType.Position, configuration=config))
        R = np.asarray(mbs.GetNodeOutput(body.node, exu.OutputVariableType.RotationMatrix,
                                         configuration=config)).reshape(3, 3)
        return p, R

    def point(self, body: BodyInfo, design_point, config=exu.ConfigurationType.Current) -> np.ndarray:
        """Current inertial position of the material point of ``body`` whose design position is given."""
        p, R = self.node_pose(body, config)
        return p + R @ (np.asarray(design_point, dtype=float) - body.cog)

    def constraint_residuals(self, config=exu.ConfigurationType.Current) -> dict[str, float]:
        """Independent check of every joint [m]: distance between the two bodies' copies of each
        joint point, plus the axis misalignment of revolute joints times 1 m and the universal
        joint's cross-axis error times the tie-rod length (rad*m -> m)."""
        out = {}
        B = self.bodies
        pt = lambda b, P: self.point(b, P, config)  # noqa: E731
        rot = lambda b: self.node_pose(b, config)[1]  # noqa: E731
        ch = self.chassis
        for side in SIDES:
            tag = FRONT_CORNERS[side]
            c = self.corners[tag]
            hp = c.hp
            up, low, upr, tie = (B[f"wishbone_up_{tag}"], B[f"wishbone_low_{tag}"], B[f"upright_{tag}"],
                                 B[f"tie_rod_{tag}"])
            for name, b0, b1, P, Q in ((f"rev_up_{tag}", ch, up, hp["C1"], hp["C2"]),
                                       (f"rev_low_{tag}", ch, low, hp["E1"], hp["E2"])):
                out[name] = max(np.linalg.norm(pt(b0, P) - pt(b1, P)), np.linalg.norm(pt(b0, Q) - pt(b1, Q)))
            out[f"sph_K_{tag}"] = float(np.linalg.norm(pt(up, hp["K"]) - pt(upr, hp["K"])))
            out[f"sph_D_{tag}"] = float(np.linalg.norm(pt(low, hp["D"]) - pt(upr, hp["D"])))
            out[f"sph_M_{tag}"] = float(np.linalg.norm(pt(upr, hp["M"]) - pt(tie, hp["M"])))
            out[f"univ_N_{tag}"] = float(np.linalg.norm(pt(B["steer_rod"], hp["N"]) - pt(tie, hp["N"])))
            if c.wheel is not None:
                out[f"rev_wheel_{tag}"] = max(np.linalg.norm(pt(upr, hp["A"]) - pt(c.wheel, hp["A"])),
                                              np.linalg.norm(pt(upr, hp["W"]) - pt(c.wheel, hp["W"])))
        for tag in ("rl", "rr"):
            c = self.corners.get(tag)
            if c is None:
                continue
            A, W = c.A0, c.A0 - np.array([0.0, 0.5, 0.0])
            out[f"rev_wheel_{tag}"] = max(np.linalg.norm(pt(ch, A) - pt(c.wheel, A)),
                                          np.linalg.norm(pt(ch, W) - pt(c.wheel, W)))
        # the steer rod: on its axis through the design point, not rotated
        rod = B["steer_rod"]
        pr, Rr = self.node_pose(rod, config)
        pc, Rc = self.node_pose(ch, config)
        d = Rc.T @ (pr - pc) - (rod.cog - ch.cog)
        lateral = d - self.steer_axis * float(d @ self.steer_axis)
        out["steer_rod"] = float(max(np.linalg.norm(lateral), np.linalg.norm(Rc.T @ Rr - np.eye(3))))
        return {k: float(v) for k, v in out.items()}

    def residual_table(self):
        """The joint checks of :meth:`constraint_residuals` as arrays for the compiled
        :func:`joint_residuals`: per joint point, (joint id, ODE2 index of body a, of body b,
        point - CoG of a, of b, design axes); the steer rod separately.  Returns (names, table)."""
        names, rows = [], []
        B = self.bodies
        ch = self.chassis

        def add(name, b0, b1, *points):
            if name not in names:
                names.append(name)
            j = names.index(name)
            for P in points:
                P = np.asarray(P, dtype=float)
                rows.append((j, b0.ode2, b1.ode2, *(P - b0.cog), *(P - b1.cog)))

        for side in SIDES:
            tag = FRONT_CORNERS[side]
            c = self.corners[tag]
            hp = c.hp
            up, low, upr, tie = (B[f"wishbone_up_{tag}"], B[f"wishbone_low_{tag}"], B[f"upright_{tag}"],
                                 B[f"tie_rod_{tag}"])
            add(f"rev_up_{tag}", ch, up, hp["C1"], hp["C2"])
            add(f"rev_low_{tag}", ch, low, hp["E1"], hp["E2"])
            add(f"sph_K_{tag}", up, upr, hp["K"])
            add(f"sph_D_{tag}", low, upr, hp["D"])
            add(f"sph_M_{tag}", upr, tie, hp["M"])
            add(f"univ_N_{tag}", B["steer_rod"], tie, hp["N"])
            if c.wheel is not None:
                add(f"rev_wheel_{tag}", upr, c.wheel, hp["A"], hp["W"])
        for tag in ("rl", "rr"):
            c = self.corners.get(tag)
            if c is not None:
                add(f"rev_wheel_{tag}", ch, c.wheel, c.A0, c.A0 - np.array([0.0, 0.5, 0.0]))
        names.append("steer_rod")
        tab = np.array(rows, dtype=float)
        rod = B["steer_rod"]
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

    def strut_length(self, tag, config=exu.ConfigurationType.Current) -> float:
        c = self.corners[tag]
        low = self.bodies[f"wishbone_low_{tag}"]
        return float(np.linalg.norm(self.point(low, c.hp["R1"], config) - self.chassis_point(c.hp["R2"], config)))


@njit(cache=True)
def joint_residuals(q, tab, n_joints, ich, irod, d0, axis, res):
    """Compiled :meth:`MultibodyModel.constraint_residuals` at total coordinates ``q``: per joint
    the largest distance between the two bodies' copies of its points [m] into ``res``
    (``n_joints`` + 1 entries, the last the steer rod's lateral offset / rotation error)."""
    for j in range(n_joints + 1):
        res[j] = 0.0
    for k in range(tab.shape[0]):
        j = int(tab[k, 0])
        ia = int(tab[k, 1])
        ib = int(tab[k, 2])
        Ra = rotation_matrix(q, ia + 3)
        Rb = rotation_matrix(q, ib + 3)
        d2 = 0.0
        for c in range(3):
            pa = q[ia + c] + Ra[c, 0] * tab[k, 3] + Ra[c, 1] * tab[k, 4] + Ra[c, 2] * tab[k, 5]
            pb = q[ib + c] + Rb[c, 0] * tab[k, 6] + Rb[c, 1] * tab[k, 7] + Rb[c, 2] * tab[k, 8]
            d2 += (pa - pb) ** 2
        d = math.sqrt(d2)
        if d > res[j]:
            res[j] = d
    Rc = rotation_matrix(q, ich + 3)
    Rr = rotation_matrix(q, irod + 3)
    dv = np.empty(3)
    for c in range(3):
        dv[c] = (Rc[0, c] * (q[irod] - q[ich]) + Rc[1, c] * (q[irod + 1] - q[ich + 1])
                 + Rc[2, c] * (q[irod + 2] - q[ich + 2])) - d0[c]
    a = dv[0] * axis[0] + dv[1] * axis[1] + dv[2] * axis[2]
    lat = math.sqrt((dv[0] - a * axis[0]) ** 2 + (dv[1] - a * axis[1]) ** 2 + (dv[2] - a * axis[2]) ** 2)
    rot = 0.0
    for r in range(3):
        for c in range(3):
            v = Rc[0, r] * Rr[0, c] + Rc[1, r] * Rr[1, c] + Rc[2, r] * Rr[2, c] - (1.0 if r == c else 0.0)
            rot += v * v
    res[n_joints] = max(lat, math.sqrt(rot))


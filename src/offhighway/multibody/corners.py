"""Front-corner templates of the multibody model: one class per suspension type.

As in Chrono::Vehicle (``ChDoubleWishbone``, ``ChMacPhersonStrut`` and their data-driven
classes), a template holds the topology and physics of one suspension type and takes all its
numbers from the vehicle: the hardpoints of ``vehicle.hardpoints_side(side)`` (names as the
suspension templates' ``HARDPOINTS``, :mod:`offhighway.suspension`), the bodies'
masses, CoGs and inertias from ``vehicle.bodies``.

A template builds one front corner on a :class:`~offhighway.multibody.model.MultibodyModel`:
its bodies, its joints (each registered with its independent residual check, see
:class:`~offhighway.multibody.parts.JointCheck`), and returns the
:class:`~offhighway.multibody.parts.Corner` record.  Shared by every type (the base class):

* the **tie rod**: spherical to the upright at M, universal to the steering rod at N (spin
  about M-N locked), so the rod has no free spin;
* the **wheel**: revolute to the upright about W->A -- or, on the K&C bench, no wheel and a
  generic joint prescribing the chassis-z travel of the upright point A;
* the **strut force element** between the type's two damper ends, from the model's strut law
  (:class:`~offhighway.multibody.model.StrutLaw`, native / Python / symbolic implementation).

Each type defines its bodies, the joints between chassis, arms and upright, its damper ends
(whose distance is the kinematics package's ``damper_length`` |R2 - R1|) and its steering axis.
Adding a suspension type: a class here, registered in :data:`CORNER_TEMPLATES` under its
``front_suspension.type`` (beside its kinematics template in
``suspension/templates.py``, which owns its hardpoints, checks, body CoGs and kinematic loop).
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidValueError
from ..suspension import DoubleWishbone, McPherson
from .parts import BodyInfo, Corner, FRONT_CORNERS, frame_with_axis, unit


class CornerTemplate:
    """Base of the front-corner templates (see the module docstring)."""

    #: ``front_suspension.type`` the template builds (the kinematics template's name)
    type_name = ""
    #: hardpoints of the upright whose positions the K&C bench reports
    upright_points: tuple[str, ...] = ()

    def __init__(self, model, side: str, steer_rod: BodyInfo):
        self.model = model
        self.side = side
        self.tag = FRONT_CORNERS[side]
        self.steer_rod = steer_rod
        self.chassis = model.chassis
        self.hp = {k: np.asarray(v, dtype=float) for k, v in model.vehicle.hardpoints_side(side).items()}

    # -- what each type defines --------------------------------------------------------
    def bodies(self) -> tuple[BodyInfo, BodyInfo]:  # pragma: no cover - abstract
        """Create the corner's bodies (wheel excluded); return (upright, tie rod)."""
        raise NotImplementedError

    def linkage(self) -> None:  # pragma: no cover - abstract
        """The joints between the chassis, the arms/strut and the upright."""
        raise NotImplementedError

    def damper_ends(self) -> tuple:  # pragma: no cover - abstract
        """((body, design point), (body, design point)) of the spring/damper: R1 end, R2 end."""
        raise NotImplementedError

    def kingpin_ends(self) -> tuple:  # pragma: no cover - abstract
        """((body, design point) lower, (body, design point) upper) of the steering axis."""
        raise NotImplementedError

    # -- shared ------------------------------------------------------------------------
    def body(self, name: str, vehicle_body: str) -> BodyInfo:
        """Create the side's copy of ``vehicle.bodies[vehicle_body]`` named ``{name}_{tag}``."""
        m = self.model
        return m.add_body(f"{name}_{self.tag}", *m.side_body(vehicle_body, self.side))

    def build(self) -> Corner:
        m, hp, tag = self.model, self.hp, self.tag
        upr, tie = self.bodies()
        self.linkage()
        self.tie_rod(upr, tie)
        wheel, axis_left = self.wheel(upr)
        ends = self.damper_ends()
        m.struts[tag] = strut_element(m, ends, tag)
        if not m.bench:
            m.stops[tag] = stop_element(m, upr, hp["A"], tag)
        return Corner(
            tag, self.side, True, wheel, upr, hp["A"].copy(), axis_left, hp, damper=ends, kingpin=self.kingpin_ends()
        )

    def tie_rod(self, upr: BodyInfo, tie: BodyInfo) -> None:
        """Spherical at M (upright - tie rod); universal at N (steering rod - tie rod): joint frame
        z along the rod, x (on the steering rod) and y (on the tie rod) free."""
        m, hp, tag = self.model, self.hp, self.tag
        m.spherical(f"sph_M_{tag}", upr, tie, hp["M"])
        m.universal(f"univ_N_{tag}", self.steer_rod, tie, hp["N"], frame_with_axis(hp["M"] - hp["N"], 2))

    def wheel(self, upr: BodyInfo):
        """The wheel on its revolute about W->A, or (bench) the prescribed travel of A.
        Returns (wheel body or None, design spin axis pointing left)."""
        m, hp, tag, side = self.model, self.hp, self.tag, self.side
        axis_left = unit(hp["A"] - hp["W"]) * (1.0 if side == "left" else -1.0)
        if m.bench:
            # travel: chassis-z of the upright point A relative to the (fixed) chassis, prescribed
            def travel_offset(mbs_, t, itemNumber, par, side=side):
                return [0.0, 0.0, m.travel[side], 0.0, 0.0, 0.0]

            setattr(m, f"_travel_offset_{side}", travel_offset)  # keep the user function alive
            m.joints[f"travel_{tag}"] = m.mbs.CreateGenericJoint(
                itemNumbers=[m.ground, upr.obj],
                position=hp["A"].tolist(),
                constrainedAxes=[0, 0, 1, 0, 0, 0],
                offsetUserFunction=travel_offset,
                show=False,
            )
            return None, axis_left
        wheel = self.body("wheel", "wheel_f")
        m.revolute(f"rev_wheel_{tag}", upr, wheel, hp["A"], axis_left, (hp["A"], hp["W"]))
        return wheel, axis_left


class DoubleWishboneCorner(CornerTemplate):
    """Double wishbone: upper / lower wishbone revolute to the chassis about C2->C1 / E2->E1,
    upright spherical to them at K and D; strut R1 (on the upright, or the wishbone
    ``front_suspension.damper_mount`` names) - R2 (chassis)."""

    type_name = DoubleWishbone.type_name
    upright_points = ("A", "W", "K", "D", "M")

    def bodies(self):
        self.up = self.body("wishbone_up", "wishbone_up")
        self.low = self.body("wishbone_low", "wishbone_low")
        self.upr = self.body("upright", "strut_f")
        self.tie = self.body("tie_rod", "steer_link")
        return self.upr, self.tie

    def linkage(self):
        m, hp, tag, ch = self.model, self.hp, self.tag, self.chassis
        m.revolute(f"rev_up_{tag}", ch, self.up, hp["C1"], unit(hp["C1"] - hp["C2"]), (hp["C1"], hp["C2"]))
        m.revolute(f"rev_low_{tag}", ch, self.low, hp["E1"], unit(hp["E1"] - hp["E2"]), (hp["E1"], hp["E2"]))
        m.spherical(f"sph_K_{tag}", self.up, self.upr, hp["K"])
        m.spherical(f"sph_D_{tag}", self.low, self.upr, hp["D"])

    def damper_ends(self):
        mount = getattr(self.model.vehicle.front_suspension, "damper_mount", None) or "spindle"
        body = {"spindle": self.upr, "lower_wishbone": self.low, "upper_wishbone": self.up}[mount]
        return (body, self.hp["R1"]), (self.chassis, self.hp["R2"])

    def kingpin_ends(self):
        return (self.upr, self.hp["D"]), (self.upr, self.hp["K"])


class McPhersonCorner(CornerTemplate):
    """McPherson strut: lower control arm revolute to the chassis about E2->E1, spherical to the
    upright at D; the strut tube is part of the upright (axis R1->R2, R1 its lower point), the
    strut rod (the vehicle's ``wishbone_up`` body, CoG at the middle of R1-R2) slides in it on a
    prismatic joint along R1->R2 (rotation locked: the rod turns with the upright) and is mounted
    to the chassis at the top mount R2 by a spherical joint (the top-mount bearing lets the
    upright steer).  Spring and damper act along the strut axis between the top mount R2
    (chassis) and R1 (upright); the steering axis is D -> R2.

    Constraint count per corner: revolute 5 + spherical D 3 + top mount 3 + prismatic 5
    (+ tie rod 3 + 4) on 4 bodies (arm, upright, rod, tie rod: 24 coordinates) leaves one
    travel DOF, as the double wishbone's 5 + 5 + 3 + 3 (+ 3 + 4) on 4 bodies."""

    type_name = McPherson.type_name
    upright_points = ("A", "W", "D", "M", "R1")

    def bodies(self):
        self.low = self.body("lower_arm", "wishbone_low")
        self.upr = self.body("upright", "strut_f")
        self.rod = self.body("strut_rod", "wishbone_up")
        self.tie = self.body("tie_rod", "steer_link")
        return self.upr, self.tie

    def linkage(self):
        m, hp, tag, ch = self.model, self.hp, self.tag, self.chassis
        m.revolute(f"rev_low_{tag}", ch, self.low, hp["E1"], unit(hp["E1"] - hp["E2"]), (hp["E1"], hp["E2"]))
        m.spherical(f"sph_D_{tag}", self.low, self.upr, hp["D"])
        m.spherical(f"top_mount_{tag}", ch, self.rod, hp["R2"])
        # the rod slides in the tube along R1->R2; checked at both strut ends and at a point off
        # the axis by the strut length (the locked spin shows there as a lateral gap)
        u = unit(hp["R2"] - hp["R1"])
        lever = float(np.linalg.norm(hp["R2"] - hp["R1"])) * frame_with_axis(u, 2)[:, 0]
        m.prismatic(f"strut_{tag}", self.upr, self.rod, hp["R1"], u, (hp["R1"], hp["R2"], hp["R2"] + lever))

    def damper_ends(self):
        return (self.upr, self.hp["R1"]), (self.chassis, self.hp["R2"])

    def kingpin_ends(self):
        return (self.upr, self.hp["D"]), (self.chassis, self.hp["R2"])


#: ``front_suspension.type`` -> corner template of the multibody model
CORNER_TEMPLATES: dict[str, type[CornerTemplate]] = {
    DoubleWishboneCorner.type_name: DoubleWishboneCorner,
    McPhersonCorner.type_name: McPhersonCorner,
}


def corner_template(vehicle) -> type[CornerTemplate]:
    """The corner template for ``vehicle.front_suspension.type``; raises
    :class:`~offhighway.errors.InvalidValueError` (file, ``front_suspension.type``, value and the
    types the multibody model builds) for a type without one."""
    stype = vehicle.front_suspension.type
    try:
        return CORNER_TEMPLATES[stype]
    except KeyError:
        raise InvalidValueError(
            vehicle.source,
            "front_suspension.type",
            stype,
            "the multibody model has no corner template for this suspension type; "
            f"it builds: {', '.join(sorted(CORNER_TEMPLATES))}",
        ) from None


#: length [m] of the end stops' force element: from the wheel centre up along the chassis z axis
#: to a chassis point (long, so that the wheel centre's few millimetres of lateral motion with
#: travel change its length by micrometres: its length change is the wheel travel)
STOP_ELEMENT_LENGTH = 1.0


def stop_element(model, upr: BodyInfo, A, tag: str) -> int:
    """The bump and rebound stops of corner ``tag`` (:mod:`offhighway.suspension.end_stops`, the
    element the real-time model adds to its travel equation): an Exudyn spring-damper from the
    wheel centre ``A`` on the upright to the chassis point :data:`STOP_ELEMENT_LENGTH` above it,
    whose shortening is the wheel travel; the stops' force (on the wheel along its travel) is its
    tension.  The last force is kept in ``model.stop_force[tag]``."""
    from ..suspension.end_stops import end_stop_force

    mbs, ch = model.mbs, model.chassis
    sp = model.vehicle.front_suspension.end_stops.packed()
    top = np.asarray(A, dtype=float) + np.array([0.0, 0.0, STOP_ELEMENT_LENGTH])
    model.stop_force[tag] = 0.0

    def stop_force(mbs_, t, itemNumber, deltaL, deltaL_t, stiffness, damping, force):
        f = float(end_stop_force(sp, -deltaL, -deltaL_t))
        model.stop_force[tag] = f
        return f

    setattr(model, f"_stop_fn_{tag}", stop_force)  # keep the user function alive
    return mbs.CreateSpringDamper(
        itemNumbers=[upr.obj, ch.obj],
        localPosition0=(np.asarray(A) - upr.cog).tolist(),
        localPosition1=(top - ch.cog).tolist(),
        referenceLength=STOP_ELEMENT_LENGTH,
        springForceUserFunction=stop_force,
        show=False,
    )


def strut_element(model, ends, tag: str) -> int:
    """The front strut's Exudyn spring-damper between ``ends`` = ((body, R1), (body, R2)), reference
    length = the design |R2 - R1|, force from ``model.strut`` as ``model.strut_impl`` selects --
    or, for a vehicle with a hydro-pneumatic strut (``strut_impl == "hydro"``), the Python
    ``springForceUserFunction`` of :class:`~offhighway.multibody.hydro.HydroStruts` (compression
    ``x = -deltaL``, rate ``v = -deltaL_t``, states advanced over the step; returns ``-F``)."""
    (b1, R1), (b2, R2) = ends
    mbs = model.mbs
    L0 = float(np.linalg.norm(R2 - R1))
    fs = model.vehicle.front_suspension
    kw = dict(
        itemNumbers=[b1.obj, b2.obj],
        localPosition0=(R1 - b1.cog).tolist(),
        localPosition1=(R2 - b2.cog).tolist(),
        referenceLength=L0,
        show=False,
    )
    impl = model.strut_impl
    if impl == "hydro":
        # the hydro-pneumatic strut: compiled kernel with its states (see .hydro)
        return mbs.CreateSpringDamper(springForceUserFunction=model.hydro.user_function(tag), **kw)
    if impl == "native":
        # Exudyn: tension force = k (L - L0) + d L_t + force; the vehicle's law:
        # compression = F0 + k (L0 - L) - c L_t  ->  force = -F0
        return mbs.CreateSpringDamper(
            stiffness=fs.spring.rate, damping=fs.damper.coefficient, force=-fs.spring.force_at_design, **kw
        )
    if impl == "python":
        law = model.strut

        def strut_force(mbs_, t, itemNumber, deltaL, deltaL_t, stiffness, damping, force, L0=L0):
            return -float(law.force(L0 + deltaL, deltaL_t))

        setattr(model, f"_strut_fn_{tag}", strut_force)  # keep the user function alive
        return mbs.CreateSpringDamper(springForceUserFunction=strut_force, **kw)
    if impl == "symbolic":
        from exudyn.advancedUtilities import CreateSymbolicUserFunction

        k, c, F0 = fs.spring.rate, fs.damper.coefficient, fs.spring.force_at_design

        def sym_force(mbs_, t, itemNumber, deltaL, deltaL_t, stiffness, damping, force):
            return k * deltaL + c * deltaL_t - F0

        uf = CreateSymbolicUserFunction(
            mbs, sym_force, "springForceUserFunction", itemTypeName="ObjectConnectorSpringDamper"
        )
        model.__dict__.setdefault("_sym_ufs", []).append(uf)  # keep the expression tree alive
        return mbs.CreateSpringDamper(springForceUserFunction=uf, **kw)
    raise ValueError(f"strut_impl must be 'auto', 'native', 'python' or 'symbolic', not {impl!r}")

"""Suspension templates: one class per suspension type, shared by the vehicle file, the
kinematics bench and the multibody model.

A template owns everything that depends on the type: its **hardpoint names** and their meanings
(:attr:`SuspensionTemplate.HARDPOINTS`, which the vehicle file requires), the **geometry checks**
a hardpoint set must pass before anything is solved (:meth:`~SuspensionTemplate.check`), the
default **CoGs of the bodies** whose position depends on the linkage
(:meth:`~SuspensionTemplate.body_cogs`), and the **closed kinematic loop** below, from which the
kinematics bench derives every K&C quantity.  The multibody model builds the same type's bodies
and joints in ``multibody/corners.py``, keyed by :attr:`~SuspensionTemplate.type_name`.

The closed kinematic loop of each suspension type:

A template turns one side's hardpoints into a small nonlinear system
``F(q; travel, rack) = 0`` for the generalised coordinates ``q`` of the loop,
batched over configurations (``q`` has shape (N, n)).  The upright (wheel
carrier) pose follows from ``q``: a body point with design position ``P0``
is at ``x_D(q) + R(q) (P0 - D0)`` where ``D`` is the lower ball joint (on the
lower control arm in both templates).

Common to every template (the bench relies on it):

* ``q[:, 0]`` is the lower-arm rotation about its chassis axis E2->E1 [rad];
* the upright rotation is the rotation vector ``w = q[:, -3:]`` (``R = exp([w]x)``,
  relative to design, chassis axes);
* the last residual is the *travel* equation ``A_z(q) - A0_z - travel`` and
  the tie-rod length ``|M - N(rack)| - |M0 - N0|`` is one of the others, with
  ``N(rack) = N0 + rack * steering.axis``.

Templates are looked up by the vehicle's ``front_suspension.type`` in
:data:`TEMPLATES` (a table, not an if-chain): adding a suspension type is adding a class here
(and its multibody corner in ``multibody/corners.py``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .geometry import rodrigues, rotate_about_axis, unit


class SuspensionTemplate:
    """Base of the templates: the lower arm, the upright pose, the tie rod, the travel equation."""

    type_name = ""
    #: hardpoint name -> meaning (left side, chassis frame); every one is required in the file
    HARDPOINTS: dict[str, str] = {}
    #: number of generalised coordinates (= number of residuals)
    n_unknowns = 0
    #: names of the residual equations (for messages)
    equations: tuple[str, ...] = ()

    #: the bodies the damper's lower point R1 may be on, the first the default
    DAMPER_MOUNTS: tuple[str, ...] = ("spindle",)

    def __init__(
        self, hardpoints: Mapping[str, ArrayLike], rack_axis: ArrayLike, side: str, damper_mount: str | None = None
    ) -> None:
        self.damper_mount = damper_mount or self.DAMPER_MOUNTS[0]
        if self.damper_mount not in self.DAMPER_MOUNTS:
            from ..errors import InvalidValueError

            raise InvalidValueError(
                "<template>",
                "front_suspension.damper_mount",
                self.damper_mount,
                f"a {self.type_name} damper mounts on: {', '.join(self.DAMPER_MOUNTS)}",
            )
        self.hp: dict[str, NDArray[np.float64]] = {k: np.asarray(v, dtype=float) for k, v in hardpoints.items()}
        self.side = side
        self.sign = 1.0 if side == "left" else -1.0
        self.rack_axis = unit(np.asarray(rack_axis, dtype=float))
        hp = self.hp
        self.D0 = hp["D"]
        self.E1 = hp["E1"]
        self.e_low = unit(hp["E1"] - hp["E2"])
        self.L_tie = float(np.linalg.norm(hp["M"] - hp["N"]))

    # -- the hardpoint set, before anything is solved -------------------------------------
    @classmethod
    def check(cls, hp: dict[str, NDArray[np.float64]], side: str) -> list[tuple[str, list[float], str]]:
        """Violations of the type's hardpoint rules as ``(hardpoint, value, what is wrong)``
        (empty when the set is plausible).  Shared: the wheel centre on its side, W inboard of A,
        B below A."""
        sign = 1.0 if side == "left" else -1.0
        A, W, B = hp["A"], hp["W"], hp["B"]
        out: list[tuple[str, list[float], str]] = []
        if sign * A[1] <= 0:
            out.append(
                (
                    "A",
                    A.tolist(),
                    f"the {side} wheel centre must have y {'>' if sign > 0 else '<'} 0 (ISO 8855: y left)",
                )
            )
        if sign * W[1] >= sign * A[1]:
            out.append(("W", W.tolist(), "the spin-axis point W must lie inboard of A"))
        if B[2] >= A[2]:
            out.append(("B", B.tolist(), "the contact-patch centre must lie below A"))
        return out

    @classmethod
    def body_cogs(cls, hp: dict[str, NDArray[np.float64]]) -> dict[str, NDArray[np.float64]]:
        """Default CoGs [m] of the bodies whose position depends on the linkage (the vehicle file
        may give its own): ``strut_f`` (the upright), ``wishbone_up``, ``wishbone_low``,
        ``steer_link`` (tie rod), ``wheel_f``."""
        return {
            "wheel_f": hp["A"],
            "wishbone_low": (hp["E1"] + hp["E2"] + hp["D"]) / 3.0,
            "steer_link": (hp["M"] + hp["N"]) / 2.0,
        }

    # -- pieces shared by the templates ---------------------------------------------------
    def lower_ball_joint(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        return rotate_about_axis(self.D0, self.E1, self.e_low, q[:, 0])

    def upright(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(R, x_D)``: rotation (N, 3, 3) and lower-ball-joint position (N, 3) of the upright."""
        return rodrigues(q[:, -3:]), self.lower_ball_joint(q)

    def point(self, R: NDArray[np.float64], xD: NDArray[np.float64], name: str) -> NDArray[np.float64]:
        """Position (N, 3) of the upright's hardpoint ``name``."""
        p: NDArray[np.float64] = xD + np.einsum("nij,j->ni", R, self.hp[name] - self.D0)
        return p

    def rack_point(self, rack: ArrayLike) -> NDArray[np.float64]:
        r = np.asarray(rack, dtype=np.float64)
        return self.hp["N"] + r[:, None] * self.rack_axis

    def tie_rod_error(self, R: NDArray[np.float64], xD: NDArray[np.float64], rack: ArrayLike) -> NDArray[np.float64]:
        M = self.point(R, xD, "M")
        err: NDArray[np.float64] = np.linalg.norm(M - self.rack_point(rack), axis=-1) - self.L_tie
        return err

    def travel_error(self, R: NDArray[np.float64], xD: NDArray[np.float64], travel: ArrayLike) -> NDArray[np.float64]:
        err: NDArray[np.float64] = self.point(R, xD, "A")[:, 2] - self.hp["A"][2] - travel
        return err

    # -- what each template defines -----------------------------------------------------
    def residual(
        self, q: NDArray[np.float64], travel: ArrayLike, rack: ArrayLike
    ) -> NDArray[np.float64]:  # pragma: no cover - abstract
        raise NotImplementedError

    def damper_ends(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(R1, R2)`` positions (N, 3) of the damper/strut ends."""
        raise NotImplementedError  # pragma: no cover

    def damper_length(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        r1, r2 = self.damper_ends(q)
        length: NDArray[np.float64] = np.linalg.norm(r2 - r1, axis=-1)
        return length

    def kingpin(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(lower, upper)`` points (N, 3) of the steering (kingpin) axis."""
        raise NotImplementedError  # pragma: no cover

    def closure(self, q: NDArray[np.float64], rack: ArrayLike) -> NDArray[np.float64]:
        """Largest joint-constraint violation per configuration [m] (independent of the residual's form)."""
        raise NotImplementedError  # pragma: no cover

    def body_frames(
        self, q: NDArray[np.float64], rack: ArrayLike
    ) -> dict[str, tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]]:
        """Where each moving body of the corner is at ``q``: name (the vehicle file's body) ->
        ``(R (N, 3, 3), origin (N, 3), ref0 (3,))``, a body point of design position ``P`` being at
        ``origin + R (P - ref0)``.  Shared: the upright and the wheel on the upright's pose, the tie
        rod by the translation of its midpoint (its rotation neglected: a 9 kg rod)."""
        R, xD = self.upright(q)
        M = self.point(R, xD, "M")
        mid = 0.5 * (M + self.rack_point(rack))
        eye = np.broadcast_to(np.eye(3), R.shape)
        return {
            "strut_f": (R, xD, self.D0),
            "wheel_f": (R, xD, self.D0),
            "steer_link": (eye, mid, 0.5 * (self.hp["M"] + self.hp["N"])),
        }

    def lower_arm_frame(
        self, q: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """``(R, origin, ref0)`` of the lower arm turned by ``q[:, 0]`` about E2->E1."""
        R = rodrigues(q[:, :1] * self.e_low)
        return R, np.broadcast_to(self.E1, (q.shape[0], 3)), self.E1


class DoubleWishbone(SuspensionTemplate):
    """Double wishbone: upper arm revolute about C2->C1, lower about E2->E1, ball joints K and D,
    tie rod M-N of constant length, damper R1 to R2 (chassis).  R1 is on the spindle (the
    study's template: "damper lower link with spindle") or, as ``damper_mount`` chooses, on the
    lower or the upper wishbone.

    ``q = (theta_lower, theta_upper, w_x, w_y, w_z)``; residuals: the upper ball joint of the
    upright meets the upper arm's (3), tie-rod length (1), travel (1).
    """

    type_name = "double_wishbone"
    HARDPOINTS = {
        "A": "wheel centre",
        "B": "contact-patch centre",
        "C1": "upper wishbone to chassis, front pivot",
        "C2": "upper wishbone to chassis, rear pivot",
        "D": "spindle to lower wishbone (lower ball joint)",
        "E1": "lower wishbone to chassis, front pivot",
        "E2": "lower wishbone to chassis, rear pivot",
        "K": "spindle to upper wishbone (upper ball joint)",
        "M": "spindle to tie rod (steering arm ball joint)",
        "N": "tie rod to steering cylinder rod",
        "R1": "damper lower mount (on the spindle; on a wishbone with front_suspension.damper_mount)",
        "R2": "damper upper mount (on the chassis / axle housing)",
        "W": "a point on the wheel spin axis, inboard of A",
    }
    n_unknowns = 5
    equations = ("upper ball joint x", "upper ball joint y", "upper ball joint z", "tie rod length", "travel")
    DAMPER_MOUNTS = ("spindle", "lower_wishbone", "upper_wishbone")

    def __init__(
        self, hardpoints: Mapping[str, ArrayLike], rack_axis: ArrayLike, side: str, damper_mount: str | None = None
    ) -> None:
        super().__init__(hardpoints, rack_axis, side, damper_mount)
        self.C1 = self.hp["C1"]
        self.e_up = unit(self.hp["C1"] - self.hp["C2"])

    @classmethod
    def check(cls, hp: dict[str, NDArray[np.float64]], side: str) -> list[tuple[str, list[float], str]]:
        out = super().check(hp, side)
        for a, b, what in (("C1", "C2", "upper"), ("E1", "E2", "lower")):
            if hp[a][0] <= hp[b][0]:
                out.append(
                    (a, hp[a].tolist(), f"{a} is the front pivot of the {what} wishbone: its x must exceed {b}'s")
                )
        if hp["K"][2] <= hp["D"][2]:
            out.append(("K", hp["K"].tolist(), "the upper ball joint K must lie above the lower ball joint D"))
        return out

    @classmethod
    def body_cogs(cls, hp: dict[str, NDArray[np.float64]]) -> dict[str, NDArray[np.float64]]:
        return {
            **super().body_cogs(hp),
            "strut_f": (hp["K"] + hp["D"] + hp["A"]) / 3.0,
            "wishbone_up": (hp["C1"] + hp["C2"] + hp["K"]) / 3.0,
        }

    def upper_arm_joint(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        return rotate_about_axis(self.hp["K"], self.C1, self.e_up, q[:, 1])

    def residual(self, q: NDArray[np.float64], travel: ArrayLike, rack: ArrayLike) -> NDArray[np.float64]:
        R, xD = self.upright(q)
        F = np.empty((q.shape[0], 5))
        F[:, 0:3] = self.point(R, xD, "K") - self.upper_arm_joint(q)
        F[:, 3] = self.tie_rod_error(R, xD, rack)
        F[:, 4] = self.travel_error(R, xD, travel)
        return F

    def damper_ends(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        if self.damper_mount == "lower_wishbone":
            r1 = rotate_about_axis(self.hp["R1"], self.E1, self.e_low, q[:, 0])
        elif self.damper_mount == "upper_wishbone":
            r1 = rotate_about_axis(self.hp["R1"], self.C1, self.e_up, q[:, 1])
        else:
            R, xD = self.upright(q)
            r1 = self.point(R, xD, "R1")
        return r1, np.broadcast_to(self.hp["R2"], r1.shape)

    def kingpin(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        R, xD = self.upright(q)
        return xD, self.point(R, xD, "K")

    def body_frames(
        self, q: NDArray[np.float64], rack: ArrayLike
    ) -> dict[str, tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]]:
        out = super().body_frames(q, rack)
        out["wishbone_low"] = self.lower_arm_frame(q)
        out["wishbone_up"] = (rodrigues(q[:, 1:2] * self.e_up), np.broadcast_to(self.C1, (q.shape[0], 3)), self.C1)
        return out

    def closure(self, q: NDArray[np.float64], rack: ArrayLike) -> NDArray[np.float64]:
        R, xD = self.upright(q)
        k_err = np.linalg.norm(self.point(R, xD, "K") - self.upper_arm_joint(q), axis=-1)
        # the lower ball joint is shared by construction; check the arm radius anyway
        d_err = np.abs(
            np.linalg.norm(np.cross(xD - self.E1, self.e_low), axis=-1)
            - np.linalg.norm(np.cross(self.D0 - self.E1, self.e_low))
        )
        worst: NDArray[np.float64] = np.maximum.reduce([k_err, d_err, np.abs(self.tie_rod_error(R, xD, rack))])
        return worst


class McPherson(SuspensionTemplate):
    """McPherson strut: lower control arm revolute about E2->E1 with ball joint D, the strut
    fixed to the upright along R1->R2 (R1 = strut lower point on the upright) sliding through
    the chassis top mount R2 (spherical), tie rod M-N.

    ``q = (theta_lower, w_x, w_y, w_z)``; residuals: the top mount lies on the upright's strut
    axis (2), tie-rod length (1), travel (1).  The steering axis is D -> R2; the damper length
    is |R2 - R1| (the strut's length between its lower point and the top mount).
    """

    type_name = "mcpherson"
    # Adams/Car template names in brackets
    HARDPOINTS = {
        "A": "wheel centre [wheel_center]",
        "B": "contact-patch centre",
        "D": "lower control arm ball joint on the upright [lca_outer]",
        "E1": "lower control arm to chassis, front pivot [lca_front]",
        "E2": "lower control arm to chassis, rear pivot [lca_rear]",
        "M": "spindle to tie rod (steering arm ball joint) [tierod_outer]",
        "N": "tie rod to steering cylinder rod / rack [tierod_inner]",
        "R1": "strut lower point, fixed to the upright; the strut axis is R1->R2 [lwr_strut_mount]",
        "R2": "strut top mount on the chassis (spherical) [top_mount]",
        "W": "a point on the wheel spin axis, inboard of A",
    }
    n_unknowns = 4
    equations = ("strut axis through top mount (1)", "strut axis through top mount (2)", "tie rod length", "travel")

    def __init__(
        self, hardpoints: Mapping[str, ArrayLike], rack_axis: ArrayLike, side: str, damper_mount: str | None = None
    ) -> None:
        super().__init__(hardpoints, rack_axis, side, damper_mount)
        u0 = unit(self.hp["R2"] - self.hp["R1"])
        helper = np.array([1.0, 0.0, 0.0]) if abs(u0[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        self.p1 = unit(np.cross(u0, helper))
        self.p2 = np.cross(u0, self.p1)
        self.u0 = u0

    @classmethod
    def check(cls, hp: dict[str, NDArray[np.float64]], side: str) -> list[tuple[str, list[float], str]]:
        out = super().check(hp, side)
        if hp["E1"][0] <= hp["E2"][0]:
            out.append(
                ("E1", hp["E1"].tolist(), "E1 is the front pivot of the lower control arm: its x must exceed E2's")
            )
        if hp["R2"][2] <= hp["R1"][2]:
            out.append(("R2", hp["R2"].tolist(), "the strut top mount R2 must lie above the strut lower point R1"))
        if hp["R1"][2] <= hp["D"][2]:
            out.append(("R1", hp["R1"].tolist(), "the strut lower point R1 must lie above the lower ball joint D"))
        return out

    @classmethod
    def body_cogs(cls, hp: dict[str, NDArray[np.float64]]) -> dict[str, NDArray[np.float64]]:
        # the upright carries the strut tube; the file's "wishbone_up" body stands for the strut rod
        return {
            **super().body_cogs(hp),
            "strut_f": (hp["R1"] + hp["D"] + hp["A"]) / 3.0,
            "wishbone_up": (hp["R1"] + hp["R2"]) / 2.0,
        }

    def residual(self, q: NDArray[np.float64], travel: ArrayLike, rack: ArrayLike) -> NDArray[np.float64]:
        R, xD = self.upright(q)
        d = self.hp["R2"] - self.point(R, xD, "R1")
        F = np.empty((q.shape[0], 4))
        F[:, 0] = np.einsum("ni,ni->n", d, R @ self.p1)
        F[:, 1] = np.einsum("ni,ni->n", d, R @ self.p2)
        F[:, 2] = self.tie_rod_error(R, xD, rack)
        F[:, 3] = self.travel_error(R, xD, travel)
        return F

    def damper_ends(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        R, xD = self.upright(q)
        r1 = self.point(R, xD, "R1")
        return r1, np.broadcast_to(self.hp["R2"], r1.shape)

    def kingpin(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        R, xD = self.upright(q)
        return xD, np.broadcast_to(self.hp["R2"], xD.shape)

    def body_frames(
        self, q: NDArray[np.float64], rack: ArrayLike
    ) -> dict[str, tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]]:
        out = super().body_frames(q, rack)
        out["wishbone_low"] = self.lower_arm_frame(q)
        # the strut rod (the file's "wishbone_up" body) hangs from the top mount R2 along the
        # strut axis, which turns with the upright
        R, _xD = self.upright(q)
        out["wishbone_up"] = (R, np.broadcast_to(self.hp["R2"], (q.shape[0], 3)), self.hp["R2"])
        return out

    def closure(self, q: NDArray[np.float64], rack: ArrayLike) -> NDArray[np.float64]:
        R, xD = self.upright(q)
        d = self.hp["R2"] - self.point(R, xD, "R1")
        line = np.linalg.norm(np.cross(d, R @ self.u0), axis=-1)  # distance of the top mount from the strut axis
        worst: NDArray[np.float64] = np.maximum(line, np.abs(self.tie_rod_error(R, xD, rack)))
        return worst


#: suspension type (``front_suspension.type``) -> template class
TEMPLATES: dict[str, type[SuspensionTemplate]] = {
    DoubleWishbone.type_name: DoubleWishbone,
    McPherson.type_name: McPherson,
}


def template_for(vehicle: Any, side: str) -> SuspensionTemplate:
    """The template of ``vehicle``'s front suspension for ``side``."""
    fs = vehicle.front_suspension
    return template_class(fs.type, getattr(vehicle, "source", "<vehicle>"))(
        vehicle.hardpoints_side(side), vehicle.steering.axis, side, getattr(fs, "damper_mount", None)
    )


def template_class(type_name: str, source: str = "<vehicle>") -> type[SuspensionTemplate]:
    """The template class of suspension type ``type_name``; a typed error naming the known ones."""
    if type_name not in TEMPLATES:
        from ..errors import InvalidValueError

        raise InvalidValueError(source, "front_suspension.type", type_name, f"one of {sorted(TEMPLATES)}")
    return TEMPLATES[type_name]

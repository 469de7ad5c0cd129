"""Newton solver with continuation for the suspension loops of :mod:`offhighway.suspension` (here,
beside the templates, so that the vehicle file's check that a linkage assembles and the K&C bench
in :mod:`offhighway.kinematics` both use it from below; ``offhighway.kinematics.solver`` names it
too).

Every configuration (travel, rack) is reached from the design position along a
path in two legs: first the rack is moved at zero travel, then the travel at
that rack.  Along each leg the whole batch of configurations advances together
by a step ``ds`` of the leg parameter ``s`` in [0, 1]: a tangent predictor
(``dq/ds = -J^-1 dF/ds``) and a Newton corrector with a central-difference
Jacobian.  A step that fails (no convergence, a singular or sign-changed
Jacobian, a jump of the solution) is halved; when it cannot be made to
work, :class:`KinematicsError` names the side, the travel and the rack.

A sign change of ``det J`` along the path means the loop went through a
singular (toggle) configuration -- a tie rod or an arm at dead centre -- so
the solution would be on another assembly branch: that is reported as a
locked configuration, never silently returned.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import GeometryError
from .templates import SuspensionTemplate

#: Newton: converged when max |F| [m] is below this
TOL = 1e-12
MAX_ITER = 20
#: central-difference step of the Jacobian [rad]
FD_STEP = 1e-6
#: largest continuation step [m] of travel and of rack
MAX_STEP = 0.04
#: smallest continuation step [m] before giving up
MIN_STEP = 1e-7
#: a Newton update larger than this [rad] is a jump to another branch
MAX_UPDATE = 0.3
#: Hadamard ratio |det J| / prod |columns| below this = singular
SINGULAR = 1e-9


class KinematicsError(GeometryError):
    """A suspension configuration that cannot assemble (unreachable travel, locked linkage).

    Attributes: ``side``, ``travel`` [m], ``rack`` [m] (the requested configuration),
    plus those of :class:`~offhighway.errors.GeometryError` (source, field, value, reason).
    """

    def __init__(self, source: object, field: str, side: str, travel: float, rack: float, reason: str) -> None:
        self.side = side
        self.travel = float(travel)
        self.rack = float(rack)
        super().__init__(
            source,
            field,
            {"side": side, "travel": self.travel, "rack": self.rack},
            f"{side} suspension cannot assemble at travel = {self.travel:+.4f} m, rack = {self.rack:+.4f} m: {reason}",
        )


@dataclass
class Solution:
    """Solved loop for a batch of configurations (all arrays have the batch as first axis)."""

    travel: NDArray[np.float64]
    rack: NDArray[np.float64]
    q: NDArray[np.float64]  # (N, n) generalised coordinates
    dq_dtravel: NDArray[np.float64]  # (N, n)
    dq_drack: NDArray[np.float64]  # (N, n)
    residual: NDArray[np.float64]  # (N,) max |F| at the solution
    closure: NDArray[np.float64]  # (N,) largest joint violation [m]
    iterations: int  # Newton iterations in all (the whole batch counts once per iteration)


def jacobian(
    tpl: SuspensionTemplate,
    q: NDArray[np.float64],
    travel: NDArray[np.float64],
    rack: NDArray[np.float64],
    F0: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """Finite-difference Jacobian dF/dq, shape (N, n, n): central (error ~1e-12), or forward
    from ``F0 = F(q)`` when given (error ~1e-7: enough for the Newton corrector)."""
    n = q.shape[1]
    J = np.empty((q.shape[0], n, n))
    for k in range(n):
        dq = np.zeros(n)
        if F0 is None:
            dq[k] = FD_STEP
            J[:, :, k] = (tpl.residual(q + dq, travel, rack) - tpl.residual(q - dq, travel, rack)) / (2 * FD_STEP)
        else:
            dq[k] = 1e-7
            J[:, :, k] = (tpl.residual(q + dq, travel, rack) - F0) / 1e-7
    return J


def _hadamard(J: NDArray[np.float64]) -> NDArray[np.float64]:
    det = np.linalg.det(J)
    cols = np.prod(np.linalg.norm(J, axis=1), axis=-1)
    ratio: NDArray[np.float64] = det / np.where(cols > 0, cols, 1.0)
    return ratio


def _dF_dparams(
    tpl: SuspensionTemplate, q: NDArray[np.float64], travel: NDArray[np.float64], rack: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """dF/dtravel and dF/drack, shape (N, n) each."""
    n = q.shape[1]
    dFt = np.zeros((q.shape[0], n))
    dFt[:, -1] = -1.0  # F_last = A_z - A0_z - travel
    h = 1e-6
    dFr = (tpl.residual(q, travel, rack + h) - tpl.residual(q, travel, rack - h)) / (2 * h)
    return dFt, dFr


def _safe_solve(J: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Solve J x = b batchwise; singular systems give NaN."""
    out = np.full(b.shape, np.nan)
    ok = np.isfinite(J).all(axis=(1, 2)) & (np.abs(_hadamard(J)) > SINGULAR * 1e-3)
    if ok.any():
        out[ok] = np.linalg.solve(J[ok], b[ok][..., None])[..., 0]
    return out


def _newton(
    tpl: SuspensionTemplate, q: NDArray[np.float64], travel: NDArray[np.float64], rack: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.bool_], NDArray[np.int8], int]:
    """Corrector.  Returns (q, converged, why, iterations); why: 0 ok, 1 no convergence,
    2 singular Jacobian, 3 jump (a point that stops is frozen and reported)."""
    alive = np.ones(q.shape[0], dtype=bool)
    why = np.zeros(q.shape[0], dtype=np.int8)
    q = q.copy()
    it = 0
    for it in range(1, MAX_ITER + 1):
        F = tpl.residual(q, travel, rack)
        err = np.max(np.abs(F), axis=1)
        todo = alive & ~(err < TOL)
        if not todo.any():
            break
        idx = np.flatnonzero(todo)
        J = jacobian(tpl, q[idx], travel[idx], rack[idx], F[idx])
        dq = _safe_solve(J, -F[idx])
        bad = ~np.isfinite(dq).all(axis=1)
        jump = ~bad & (np.max(np.abs(np.nan_to_num(dq)), axis=1) > MAX_UPDATE)
        why[idx[bad]] = 2
        why[idx[jump]] = 3
        alive[idx[bad | jump]] = False
        go = ~(bad | jump)
        q[idx[go]] += dq[go]
    err = np.max(np.abs(tpl.residual(q, travel, rack)), axis=1)
    conv = alive & np.isfinite(err) & (err < 10 * TOL)
    why[~conv & (why == 0)] = 1
    return q, conv, why, it


_WHY = {
    1: "no closed loop found (the travel or rack is beyond what the linkage can reach)",
    2: "the loop Jacobian is singular (locked: a tie rod or an arm at dead centre)",
    3: "the solution jumped (the linkage passes a dead centre or changes assembly branch)",
    4: "the loop passed a singular configuration (det J changed sign: locked tie rod or arm "
    "at dead centre; the solution would be on another assembly branch)",
}


def solve(
    tpl: SuspensionTemplate,
    travel: ArrayLike,
    rack: ArrayLike,
    *,
    source: str = "<memory>",
    field: str = "front_suspension.hardpoints",
) -> Solution:
    """Solve the loop of ``tpl`` at each configuration ``(travel[k], rack[k])`` [m].

    Raises :class:`KinematicsError` (naming side, travel and rack) for a configuration
    that cannot be reached from the design position without locking.
    """
    travel = np.atleast_1d(np.asarray(travel, dtype=float)).ravel()
    rack = np.atleast_1d(np.asarray(rack, dtype=float)).ravel()
    if travel.shape != rack.shape:
        raise ValueError("travel and rack must have the same number of configurations")
    N, n = travel.size, tpl.n_unknowns
    q = np.zeros((N, n))
    zero = np.zeros(N)
    det_sign = design_sign(tpl, source, field)
    iters = 0
    legs = (((zero, zero), (zero, rack)), ((zero, rack), (travel, rack)))
    for (t_a, r_a), (t_b, r_b) in legs:
        span = max(np.max(np.abs(t_b - t_a)), np.max(np.abs(r_b - r_a)))
        if span == 0.0:
            continue
        s, ds = 0.0, min(1.0, MAX_STEP / span)
        while s < 1.0:
            s_new = min(1.0, s + ds)
            t0, r0 = t_a + s * (t_b - t_a), r_a + s * (r_b - r_a)
            t1, r1 = t_a + s_new * (t_b - t_a), r_a + s_new * (r_b - r_a)
            # tangent predictor
            J = jacobian(tpl, q, t0, r0, tpl.residual(q, t0, r0))
            dFt, dFr = _dF_dparams(tpl, q, t0, r0)
            rhs = -(dFt * (t1 - t0)[:, None] + dFr * (r1 - r0)[:, None])
            dq = _safe_solve(J, rhs)
            q_pred = q + np.nan_to_num(dq)
            q_new, conv, why, it = _newton(tpl, q_pred, t1, r1)
            iters += it
            if conv.all():
                h_new = _hadamard(jacobian(tpl, q_new, t1, r1, tpl.residual(q_new, t1, r1)))
                flipped = np.sign(h_new) != det_sign
                if not flipped.any():
                    q, s = q_new, s_new
                    ds = min(ds * 2.0, MAX_STEP / span)
                    continue
                conv = ~flipped
                why = np.where(flipped, 4, why)
            if ds * span <= MIN_STEP:
                k = int(np.flatnonzero(~conv)[0])
                where = ""
                if abs(t1[k] - travel[k]) > 1e-9 or abs(r1[k] - rack[k]) > 1e-9:
                    where = f" (the path from design stopped at travel = {t0[k]:+.4f} m, rack = {r0[k]:+.4f} m)"
                raise KinematicsError(source, field, tpl.side, travel[k], rack[k], _WHY[int(why[k]) or 1] + where)
            ds *= 0.5
    return finish(tpl, q, travel, rack, iters)


def design_sign(tpl: SuspensionTemplate, source: str = "<memory>", field: str = "front_suspension.hardpoints") -> float:
    """The sign of the loop Jacobian's determinant at the design position (a path that changes
    it went through a dead centre); :class:`KinematicsError` when it is singular there."""
    q = np.zeros((1, tpl.n_unknowns))
    zero = np.zeros(1)
    F0 = tpl.residual(q, zero, zero)
    if np.max(np.abs(F0)) > 1e-9:  # pragma: no cover - templates are exact at design
        raise AssertionError(f"design residual {F0}")
    h = _hadamard(jacobian(tpl, q, zero, zero))[0]
    if not abs(h) > SINGULAR:
        raise KinematicsError(source, field, tpl.side, 0.0, 0.0, _WHY[2] + " at the design position")
    return float(np.sign(h))


#: step of the five-point derivatives of a solution (:func:`derivative5`): truncation ~h^4/30,
#: rounding ~1e-16/h, both ~1e-13 -- so that two solvers whose roots agree to the Newton tolerance
#: give the same derivatives (a two-point difference at 1e-6 carries ~1e-10 of rounding noise,
#: which moves with the last bits of the root)
FINE_STEP = 1e-3


def derivative5(f: Callable[[float], NDArray[np.float64]], h: float = FINE_STEP) -> NDArray[np.float64]:
    """``df/ds`` at ``s = 0`` by the five-point central difference of ``f(s)`` with step ``h``."""
    return (f(-2.0 * h) - 8.0 * f(-h) + 8.0 * f(h) - f(2.0 * h)) / (12.0 * h)


def fine_jacobian(
    tpl: SuspensionTemplate, q: NDArray[np.float64], travel: NDArray[np.float64], rack: NDArray[np.float64]
) -> NDArray[np.float64]:
    """dF/dq, shape (N, n, n), by :func:`derivative5` (error ~1e-13)."""
    n = q.shape[1]
    J = np.empty((q.shape[0], n, n))
    for k in range(n):
        e = np.zeros(n)
        e[k] = 1.0
        J[:, :, k] = derivative5(lambda s: tpl.residual(q + s * e, travel, rack))  # noqa: B023  (called here)
    return J


def finish(
    tpl: SuspensionTemplate,
    q: NDArray[np.float64],
    travel: NDArray[np.float64],
    rack: NDArray[np.float64],
    iterations: int = 0,
) -> Solution:
    """The :class:`Solution` at the solved coordinates ``q``: the derivatives from the five-point
    Jacobian, the residual and the closure (every solver's result is made here)."""
    J = fine_jacobian(tpl, q, travel, rack)
    dFt = np.zeros_like(q)
    dFt[:, -1] = -1.0  # F_last = A_z - A0_z - travel
    dFr = derivative5(lambda s: tpl.residual(q, travel, rack + s))
    dq_dt = _safe_solve(J, -dFt)
    dq_dr = _safe_solve(J, -dFr)
    res = np.max(np.abs(tpl.residual(q, travel, rack)), axis=1)
    return Solution(travel, rack, q, dq_dt, dq_dr, res, tpl.closure(q, rack), int(iterations))

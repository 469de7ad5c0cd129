"""The loop solver of :mod:`.loop_solver`, compiled and warm-started along the sweep.

The reference solver (:func:`.loop_solver.solve`) moves a whole batch of configurations from the
design position together: rack first at zero travel, then travel at that rack, in continuation
steps of at most :data:`~.loop_solver.MAX_STEP`.  This solver follows the same two-leg paths, point
by point, in one compiled loop: the configurations are chained along the sweep (the racks at zero
travel outward from the design, then at each rack the travels outward from zero), so each
configuration starts from its neighbour's solution, one grid spacing away, with a tangent
predictor.  Every step applies the reference's tests (Newton tolerance, the largest update, a
singular or sign-changed Jacobian) and halves on failure like it.

Only the generalised coordinates ``q`` come from here; the derivatives, residuals and closure of
:class:`~.loop_solver.Solution` are computed from them by the reference's own code
(:func:`.loop_solver.finish`), so both solvers give the same tables to the Newton tolerance.  A path
that fails anywhere hands the whole batch to the reference solver, which either succeeds (its
result is returned) or raises its :class:`~.loop_solver.KinematicsError` naming side, travel and rack.

The loop equations are the templates' (:mod:`.templates`), written here as
scalar kernels on the packed hardpoints (:func:`pack`); ``tests/kinematics/test_compiled.py``
checks them against the templates' residuals.  A template without a kernel here (a type added
later) is solved by the reference solver.
"""

from __future__ import annotations

import math

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._numba import HAVE_NUMBA, njit
from . import loop_solver as ref

from .._typing import FloatArray

IntArray = NDArray[np.int64]

#: template type name -> kernel number
KINDS = {"double_wishbone": 0, "mcpherson": 1}

# packed hardpoints (see pack): offsets
_D0, _E1, _ELOW, _N, _RAX, _LTIE, _DA, _AZ, _DM, _X1, _X2, _X3, _X4 = 0, 3, 6, 9, 12, 15, 16, 19, 20, 23, 26, 29, 32
_NP = 35


def available(tpl: Any) -> bool:
    """Whether ``tpl`` is solved here (its type has a kernel, and numba compiles)."""
    if not HAVE_NUMBA or type(tpl).__name__ not in ("DoubleWishbone", "McPherson"):
        return False
    import numba

    disabled: bool = numba.config.DISABLE_JIT  # type: ignore[attr-defined]  # set at import by numba
    return not disabled and tpl.type_name in KINDS


def pack(tpl: Any) -> np.ndarray:
    """The template's hardpoints as the kernels read them (:data:`_NP` floats)."""
    hp = tpl.hp
    P = np.zeros(_NP)
    P[_D0 : _D0 + 3] = tpl.D0
    P[_E1 : _E1 + 3] = tpl.E1
    P[_ELOW : _ELOW + 3] = tpl.e_low
    P[_N : _N + 3] = hp["N"]
    P[_RAX : _RAX + 3] = tpl.rack_axis
    P[_LTIE] = tpl.L_tie
    P[_DA : _DA + 3] = hp["A"] - tpl.D0
    P[_AZ] = hp["A"][2]
    P[_DM : _DM + 3] = hp["M"] - tpl.D0
    if tpl.type_name == "double_wishbone":
        P[_X1 : _X1 + 3] = hp["K"] - tpl.D0
        P[_X2 : _X2 + 3] = hp["K"]
        P[_X3 : _X3 + 3] = tpl.C1
        P[_X4 : _X4 + 3] = tpl.e_up
    else:
        P[_X1 : _X1 + 3] = hp["R1"] - tpl.D0
        P[_X2 : _X2 + 3] = hp["R2"]
        P[_X3 : _X3 + 3] = tpl.p1
        P[_X4 : _X4 + 3] = tpl.p2
    return P


# ---------------------------------------------------------------------------------------------
# the loop equations (the templates' residuals, one configuration)
# ---------------------------------------------------------------------------------------------
@njit(cache=True)
def _rodrigues(wx: float, wy: float, wz: float, R: FloatArray) -> None:
    """``R = exp([w]x)`` (as :func:`offhighway.suspension.geometry.rodrigues`)."""
    th2 = wx * wx + wy * wy + wz * wz
    th = math.sqrt(th2)
    if th < 1e-4:
        a = 1.0 - th2 / 6.0 + th2 * th2 / 120.0
        b = 0.5 - th2 / 24.0 + th2 * th2 / 720.0
    else:
        a = math.sin(th) / th
        h = math.sin(0.5 * th) / (0.5 * th)
        b = 0.5 * h * h
    d = 1.0 - b * th2
    R[0, 0] = d + b * wx * wx
    R[1, 1] = d + b * wy * wy
    R[2, 2] = d + b * wz * wz
    R[0, 1] = b * wx * wy - a * wz
    R[1, 0] = b * wx * wy + a * wz
    R[0, 2] = b * wx * wz + a * wy
    R[2, 0] = b * wx * wz - a * wy
    R[1, 2] = b * wy * wz - a * wx
    R[2, 1] = b * wy * wz + a * wx


@njit(cache=True)
def _rotate(P: FloatArray, p0: int, base: int, axis: int, angle: float, out: FloatArray) -> None:
    """The point ``P[p0:p0+3]`` turned by ``angle`` about the line through ``P[base:]`` along the
    unit ``P[axis:]`` (as :func:`offhighway.suspension.geometry.rotate_about_axis`)."""
    r0 = P[p0] - P[base]
    r1 = P[p0 + 1] - P[base + 1]
    r2 = P[p0 + 2] - P[base + 2]
    a0, a1, a2 = P[axis], P[axis + 1], P[axis + 2]
    dot = a0 * r0 + a1 * r1 + a2 * r2
    c, s = math.cos(angle), math.sin(angle)
    out[0] = P[base] + dot * a0 + c * (r0 - dot * a0) + s * (a1 * r2 - a2 * r1)
    out[1] = P[base + 1] + dot * a1 + c * (r1 - dot * a1) + s * (a2 * r0 - a0 * r2)
    out[2] = P[base + 2] + dot * a2 + c * (r2 - dot * a2) + s * (a0 * r1 - a1 * r0)


@njit(cache=True)
def _body(R: FloatArray, xD: FloatArray, P: FloatArray, off: int, out: FloatArray) -> None:
    """The upright's point of design offset ``P[off:off+3]`` from D: ``xD + R d``."""
    for i in range(3):
        out[i] = xD[i] + R[i, 0] * P[off] + R[i, 1] * P[off + 1] + R[i, 2] * P[off + 2]


@njit(cache=True)
def residual(
    kind: int,
    P: FloatArray,
    q: FloatArray,
    travel: float,
    rack: float,
    F: FloatArray,
    R: FloatArray,
    xD: FloatArray,
    tmp: FloatArray,
    tmp2: FloatArray,
) -> None:
    """``F(q; travel, rack)`` of the template ``kind`` into ``F`` (``R`` 3x3, ``xD``, ``tmp``,
    ``tmp2`` scratch of 3)."""
    n = q.size
    _rodrigues(q[n - 3], q[n - 2], q[n - 1], R)
    _rotate(P, _D0, _E1, _ELOW, q[0], xD)
    # the tie rod: |M - N(rack)| - L
    _body(R, xD, P, _DM, tmp)
    e0 = tmp[0] - (P[_N] + rack * P[_RAX])
    e1 = tmp[1] - (P[_N + 1] + rack * P[_RAX + 1])
    e2 = tmp[2] - (P[_N + 2] + rack * P[_RAX + 2])
    tie = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2) - P[_LTIE]
    # the travel: A_z - A0_z - travel
    trav = xD[2] + R[2, 0] * P[_DA] + R[2, 1] * P[_DA + 1] + R[2, 2] * P[_DA + 2] - P[_AZ] - travel
    if kind == 0:  # double wishbone: upper ball joint K on the upper arm
        _body(R, xD, P, _X1, tmp)
        _rotate(P, _X2, _X3, _X4, q[1], tmp2)
        F[0] = tmp[0] - tmp2[0]
        F[1] = tmp[1] - tmp2[1]
        F[2] = tmp[2] - tmp2[2]
        F[3] = tie
        F[4] = trav
    else:  # McPherson: the top mount on the strut axis
        _body(R, xD, P, _X1, tmp)
        d0, d1, d2 = P[_X2] - tmp[0], P[_X2 + 1] - tmp[1], P[_X2 + 2] - tmp[2]
        f0 = 0.0
        f1 = 0.0
        for i in range(3):
            rp1 = R[i, 0] * P[_X3] + R[i, 1] * P[_X3 + 1] + R[i, 2] * P[_X3 + 2]
            rp2 = R[i, 0] * P[_X4] + R[i, 1] * P[_X4 + 1] + R[i, 2] * P[_X4 + 2]
            di = d0 if i == 0 else (d1 if i == 1 else d2)
            f0 += di * rp1
            f1 += di * rp2
        F[0] = f0
        F[1] = f1
        F[2] = tie
        F[3] = trav


@njit(cache=True)
def residuals(kind: int, P: FloatArray, q: FloatArray, travel: FloatArray, rack: FloatArray) -> FloatArray:
    """:func:`residual` over a batch (``q`` (N, n)): for the tests against the templates."""
    N, n = q.shape
    out = np.empty((N, n))
    R = np.empty((3, 3))
    xD, tmp, tmp2 = np.empty(3), np.empty(3), np.empty(3)
    F = np.empty(n)
    for k in range(N):
        residual(kind, P, q[k].copy(), travel[k], rack[k], F, R, xD, tmp, tmp2)
        out[k] = F
    return out


# ---------------------------------------------------------------------------------------------
# Newton and continuation, one configuration
# ---------------------------------------------------------------------------------------------
@njit(cache=True)
def _solve_lu(J: FloatArray, b: FloatArray, x: FloatArray, A: FloatArray) -> float:
    """Solve ``J x = b`` (n <= 5) by Gaussian elimination with partial pivoting into ``x``;
    returns the Hadamard ratio ``det J / prod |columns|`` (0 for a non-finite system)."""
    n = b.size
    cols = 1.0
    for k in range(n):
        s = 0.0
        for i in range(n):
            s += J[i, k] * J[i, k]
        cols *= math.sqrt(s)
    for i in range(n):
        for j in range(n):
            A[i, j] = J[i, j]
        A[i, n] = b[i]
    det = 1.0
    for k in range(n):
        p = k
        for i in range(k + 1, n):
            if abs(A[i, k]) > abs(A[p, k]):
                p = i
        if p != k:
            for j in range(n + 1):
                t = A[k, j]
                A[k, j] = A[p, j]
                A[p, j] = t
            det = -det
        piv = A[k, k]
        det *= piv
        if piv == 0.0 or not math.isfinite(piv):
            return 0.0
        for i in range(k + 1, n):
            f = A[i, k] / piv
            for j in range(k, n + 1):
                A[i, j] -= f * A[k, j]
    for i in range(n - 1, -1, -1):
        s = A[i, n]
        for j in range(i + 1, n):
            s -= A[i, j] * x[j]
        x[i] = s / A[i, i]
    h = det / cols if cols > 0.0 else det
    return h if math.isfinite(h) else 0.0


@njit(cache=True)
def _jac_forward(
    kind: int,
    P: FloatArray,
    q: FloatArray,
    travel: float,
    rack: float,
    F0: FloatArray,
    J: FloatArray,
    F: FloatArray,
    qq: FloatArray,
    R: FloatArray,
    xD: FloatArray,
    tmp: FloatArray,
    tmp2: FloatArray,
) -> None:
    """Forward-difference Jacobian from ``F0 = F(q)`` (the reference's step 1e-7)."""
    n = q.size
    for k in range(n):
        for i in range(n):
            qq[i] = q[i]
        qq[k] += 1e-7
        residual(kind, P, qq, travel, rack, F, R, xD, tmp, tmp2)
        for i in range(n):
            J[i, k] = (F[i] - F0[i]) / 1e-7


@njit(cache=True)
def _maxabs(v: FloatArray) -> float:
    m = 0.0
    for i in range(v.size):
        a = abs(v[i])
        if not a <= m:  # NaN propagates
            m = a
    return m


@njit(cache=True)
def _newton(
    kind: int,
    P: FloatArray,
    q: FloatArray,
    travel: float,
    rack: float,
    J: FloatArray,
    F: FloatArray,
    F2: FloatArray,
    dq: FloatArray,
    qq: FloatArray,
    A: FloatArray,
    R: FloatArray,
    xD: FloatArray,
    tmp: FloatArray,
    tmp2: FloatArray,
) -> tuple[int, int]:
    """The reference's corrector on one configuration, ``q`` updated in place.  Returns
    (why, iterations): 0 converged, 1 no convergence, 2 singular Jacobian, 3 jump."""
    n = q.size
    it = 0
    for it in range(1, ref.MAX_ITER + 1):
        residual(kind, P, q, travel, rack, F, R, xD, tmp, tmp2)
        if _maxabs(F) < ref.TOL:
            break
        _jac_forward(kind, P, q, travel, rack, F, J, F2, qq, R, xD, tmp, tmp2)
        for i in range(n):
            F2[i] = -F[i]
        h = _solve_lu(J, F2, dq, A)
        if not abs(h) > ref.SINGULAR * 1e-3:
            return 2, it
        m = _maxabs(dq)
        if not math.isfinite(m):
            return 2, it
        if m > ref.MAX_UPDATE:
            return 3, it
        for i in range(n):
            q[i] += dq[i]
    residual(kind, P, q, travel, rack, F, R, xD, tmp, tmp2)
    err = _maxabs(F)
    if math.isfinite(err) and err < 10 * ref.TOL:
        return 0, it
    return 1, it


@njit(cache=True)
def _path(
    kind: int,
    P: FloatArray,
    qa: FloatArray,
    Ja: FloatArray,
    t0: float,
    r0: float,
    t1: float,
    r1: float,
    det_sign: float,
    qout: FloatArray,
    Jout: FloatArray,
) -> tuple[int, int]:
    """Continuation from the solution ``qa`` at ``(t0, r0)`` to ``(t1, r1)`` [m] along the straight
    line, steps of at most MAX_STEP, halved on failure to MIN_STEP.  ``Ja``: the forward-difference
    Jacobian at ``qa`` (the predictor's; ``Jout`` gets the one at the end, which the next path from
    there starts with).  Returns (why, iterations): why 0 = ``qout`` holds the solution, else the
    reference's reason code."""
    n = qa.size
    J = np.empty((n, n))
    Jq = Ja.copy()
    A = np.empty((n, n + 1))
    F, F2, Fp, Fm = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    dq, qq, q, qp = np.empty(n), np.empty(n), qa.copy(), np.empty(n)
    R = np.empty((3, 3))
    xD, tmp, tmp2 = np.empty(3), np.empty(3), np.empty(3)
    iters = 0
    span = max(abs(t1 - t0), abs(r1 - r0))
    if span == 0.0:
        qout[:] = q
        Jout[:, :] = Jq
        return 0, 0
    s = 0.0
    ds = min(1.0, ref.MAX_STEP / span)
    hr = 1e-6
    while s < 1.0:
        s_new = min(1.0, s + ds)
        ta, ra = t0 + s * (t1 - t0), r0 + s * (r1 - r0)
        tb, rb = t0 + s_new * (t1 - t0), r0 + s_new * (r1 - r0)
        # tangent predictor: dq = -J^-1 (dF/dtravel dt + dF/drack dr)
        residual(kind, P, q, ta, ra + hr, Fp, R, xD, tmp, tmp2)
        residual(kind, P, q, ta, ra - hr, Fm, R, xD, tmp, tmp2)
        for i in range(n):
            F2[i] = -((Fp[i] - Fm[i]) / (2 * hr) * (rb - ra))
        F2[n - 1] += tb - ta  # dF_last/dtravel = -1
        h = _solve_lu(Jq, F2, dq, A)
        ok = abs(h) > ref.SINGULAR * 1e-3
        for i in range(n):
            d = dq[i] if ok and math.isfinite(dq[i]) else 0.0
            qp[i] = q[i] + d
        why, it = _newton(kind, P, qp, tb, rb, J, F, F2, dq, qq, A, R, xD, tmp, tmp2)
        iters += it
        if why == 0:
            # no dead centre passed: det J keeps its sign at the new point
            residual(kind, P, qp, tb, rb, F, R, xD, tmp, tmp2)
            _jac_forward(kind, P, qp, tb, rb, F, J, F2, qq, R, xD, tmp, tmp2)
            h = _solve_lu(J, F, dq, A)
            if (h > 0.0) == (det_sign > 0.0) and h != 0.0:
                for i in range(n):
                    q[i] = qp[i]
                Jq[:, :] = J
                s = s_new
                ds = min(ds * 2.0, ref.MAX_STEP / span)
                continue
            why = 4
        if ds * span <= ref.MIN_STEP:
            return why, iters
        ds *= 0.5
    qout[:] = q
    Jout[:, :] = Jq
    return 0, iters


@njit(cache=True)
def _run(
    kind: int, P: FloatArray, n: int, parent: IntArray, tn: FloatArray, rn: FloatArray, det_sign: float
) -> tuple[FloatArray, int, int, int]:
    """Solve every node of the chain from its parent's solution (node 0 = the design, q = 0).
    Returns (Q (nodes, n), why, failing node, Newton iterations)."""
    m = parent.size
    Q = np.zeros((m, n))
    Js = np.empty((m, n, n))
    F, F2, qq = np.empty(n), np.empty(n), np.empty(n)
    R = np.empty((3, 3))
    xD, tmp, tmp2 = np.empty(3), np.empty(3), np.empty(3)
    residual(kind, P, Q[0], 0.0, 0.0, F, R, xD, tmp, tmp2)
    _jac_forward(kind, P, Q[0], 0.0, 0.0, F, Js[0], F2, qq, R, xD, tmp, tmp2)
    iters = 0
    for b in range(1, m):
        a = parent[b]
        why, it = _path(kind, P, Q[a], Js[a], tn[a], rn[a], tn[b], rn[b], det_sign, Q[b], Js[b])
        iters += it
        if why != 0:
            return Q, why, b, iters
    return Q, 0, -1, iters


@njit(cache=True)
def design_hadamard(kind: int, P: FloatArray, n: int, h: float) -> float:
    """The Hadamard ratio of the five-point Jacobian at the design position (q = 0)."""
    q = np.zeros(n)
    J = np.empty((n, n))
    A = np.empty((n, n + 1))
    F, qq, x = np.empty(n), np.empty(n), np.empty(n)
    Fs = np.empty((4, n))
    R = np.empty((3, 3))
    xD, tmp, tmp2 = np.empty(3), np.empty(3), np.empty(3)
    steps = (-2.0 * h, -h, h, 2.0 * h)
    for c in range(n):
        for m in range(4):
            for i in range(n):
                qq[i] = q[i]
            qq[c] += steps[m]
            residual(kind, P, qq, 0.0, 0.0, F, R, xD, tmp, tmp2)
            for i in range(n):
                Fs[m, i] = F[i]
        for i in range(n):
            J[i, c] = (Fs[0, i] - 8.0 * Fs[1, i] + 8.0 * Fs[2, i] - Fs[3, i]) / (12.0 * h)
    return _solve_lu(J, F, x, A)


@njit(cache=True)
def _finish(
    kind: int, P: FloatArray, Q: FloatArray, travel: FloatArray, rack: FloatArray, h: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per configuration: dq/dtravel and dq/drack from the five-point Jacobian (step ``h``, as
    :func:`.loop_solver.finish`) and max |F| at ``Q``."""
    N, n = Q.shape
    dq_dt, dq_dr, res = np.empty((N, n)), np.empty((N, n)), np.empty(N)
    J = np.empty((n, n))
    A = np.empty((n, n + 1))
    F, b, x, qq = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    Fs = np.empty((4, n))
    R = np.empty((3, 3))
    xD, tmp, tmp2 = np.empty(3), np.empty(3), np.empty(3)
    steps = (-2.0 * h, -h, h, 2.0 * h)
    for k in range(N):
        q = Q[k]
        for c in range(n):
            for m in range(4):
                for i in range(n):
                    qq[i] = q[i]
                qq[c] += steps[m]
                residual(kind, P, qq, travel[k], rack[k], F, R, xD, tmp, tmp2)
                for i in range(n):
                    Fs[m, i] = F[i]
            for i in range(n):
                J[i, c] = (Fs[0, i] - 8.0 * Fs[1, i] + 8.0 * Fs[2, i] - Fs[3, i]) / (12.0 * h)
        for m in range(4):
            residual(kind, P, q, travel[k], rack[k] + steps[m], F, R, xD, tmp, tmp2)
            for i in range(n):
                Fs[m, i] = F[i]
        for i in range(n):
            b[i] = -(Fs[0, i] - 8.0 * Fs[1, i] + 8.0 * Fs[2, i] - Fs[3, i]) / (12.0 * h)
        hd = _solve_lu(J, b, x, A)
        ok = abs(hd) > ref.SINGULAR * 1e-3
        for i in range(n):
            dq_dr[k, i] = x[i] if ok else np.nan
            b[i] = 0.0
        b[n - 1] = 1.0  # -dF/dtravel
        _solve_lu(J, b, x, A)
        for i in range(n):
            dq_dt[k, i] = x[i] if ok else np.nan
        residual(kind, P, q, travel[k], rack[k], F, R, xD, tmp, tmp2)
        res[k] = _maxabs(F)
    return dq_dt, dq_dr, res


@njit(cache=True)
def chain(travel: FloatArray, rack: FloatArray) -> tuple[IntArray, FloatArray, FloatArray, IntArray]:
    """The sweep's chain: ``(parent, node travel, node rack, node of each configuration)``.

    Node 0 is the design; the racks at zero travel follow outward from it (ascending above 0,
    descending below), then at each rack its configurations' travels outward from zero travel:
    the reference's two legs, each configuration one neighbour away from its parent."""
    N = travel.size
    order = np.argsort(travel, kind="mergesort")
    order = order[np.argsort(rack[order], kind="mergesort")]  # by rack, then travel
    m_max = 1 + 2 * N
    parent = np.empty(m_max, dtype=np.int64)
    tn, rn = np.zeros(m_max), np.zeros(m_max)
    parent[0] = -1
    m = 1
    # the racks at zero travel, outward from the design
    racks = np.unique(rack)
    rack_node = np.zeros(racks.size, dtype=np.int64)
    i0 = np.searchsorted(racks, 0.0)  # first rack >= 0
    prev = 0
    for j in range(i0, racks.size):
        if racks[j] != 0.0:
            parent[m], tn[m], rn[m] = prev, 0.0, racks[j]
            prev = m
            m += 1
        rack_node[j] = prev
    prev = 0
    for j in range(i0 - 1, -1, -1):
        parent[m], tn[m], rn[m] = prev, 0.0, racks[j]
        prev = m
        m += 1
        rack_node[j] = prev
    # at each rack, the travels outward from zero
    node = np.empty(N, dtype=np.int64)
    start = 0
    while start < N:
        r = rack[order[start]]
        stop = start
        while stop < N and rack[order[stop]] == r:
            stop += 1
        base = rack_node[np.searchsorted(racks, r)]
        first_up = start
        while first_up < stop and travel[order[first_up]] < 0.0:
            first_up += 1
        prev = base
        for i in range(first_up, stop):
            k = order[i]
            if not (travel[k] == 0.0 and prev == base):
                parent[m], tn[m], rn[m] = prev, travel[k], r
                prev = m
                m += 1
            node[k] = prev
        prev = base
        for i in range(first_up - 1, start - 1, -1):
            k = order[i]
            parent[m], tn[m], rn[m] = prev, travel[k], r
            prev = m
            m += 1
            node[k] = prev
        start = stop
    return parent[:m].copy(), tn[:m].copy(), rn[:m].copy(), node


def solve(
    tpl: Any,
    travel: ArrayLike,
    rack: ArrayLike,
    *,
    source: str = "<memory>",
    field: str = "front_suspension.hardpoints",
) -> ref.Solution:
    """:func:`.loop_solver.solve`'s result, the loop solved by the compiled chain (the reference
    solver when the template has no kernel, or when any path fails: its result or its
    :class:`~.loop_solver.KinematicsError`)."""
    travel = np.atleast_1d(np.asarray(travel, dtype=float)).ravel()
    rack = np.atleast_1d(np.asarray(rack, dtype=float)).ravel()
    if travel.shape != rack.shape:
        raise ValueError("travel and rack must have the same number of configurations")
    if not available(tpl) or not (np.all(np.isfinite(travel)) and np.all(np.isfinite(rack))):
        return ref.solve(tpl, travel, rack, source=source, field=field)
    kind, P, n = KINDS[tpl.type_name], pack(tpl), tpl.n_unknowns
    h = design_hadamard(kind, P, n, ref.FINE_STEP)
    if not abs(h) > ref.SINGULAR:
        return ref.solve(tpl, travel, rack, source=source, field=field)  # its error at the design
    # each distinct configuration once
    pairs, inverse = np.unique(np.stack([travel, rack], axis=1), axis=0, return_inverse=True)
    inverse = inverse.ravel()
    tu, ru = np.ascontiguousarray(pairs[:, 0]), np.ascontiguousarray(pairs[:, 1])
    parent, tn, rn, node = chain(tu, ru)
    Q, why, _bad, iters = _run(kind, P, n, parent, tn, rn, float(np.sign(h)))
    if why != 0:
        return ref.solve(tpl, travel, rack, source=source, field=field)
    qu = np.ascontiguousarray(Q[node])
    dq_dt, dq_dr, res = _finish(kind, P, qu, tu, ru, ref.FINE_STEP)
    q = qu[inverse]
    return ref.Solution(travel, rack, q, dq_dt[inverse], dq_dr[inverse], res[inverse], tpl.closure(q, rack), int(iters))

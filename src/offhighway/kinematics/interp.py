"""O(1) lookup in the K&C tables: plain-Python kernels, numba-compiled for the real-time model.

A table is a flat C-order array ``f[i * n_rack + j]`` = value at
``travel = t0 + i * dt``, ``rack = r0 + j * dr``.  Each kernel returns
``(value, d/dtravel, d/drack)``.

* :func:`bilinear` -- continuous, exact on bilinear functions; its derivatives jump
  across cell edges.  Outside the grid the edge cell's bilinear patch extrapolates.
* :func:`bicubic` -- bicubic Hermite on the value and the derivative tables
  ``ft = df/dtravel``, ``fr = df/drack``, ``ftr = d2f/dtravel drack`` (see
  :meth:`KCTables.flat <offhighway.kinematics.KCTables.flat>`): C1 (continuous
  derivatives, what a fixed-step integrator wants), exact on bicubic polynomials
  whose derivative tables are exact (so on every bilinear function).  Outside the
  grid the input is clamped to the boundary and continued linearly with the
  boundary slope.

The compiled kernels are ``bilinear``, ``bicubic`` (and the array loops
``bilinear_many``, ``bicubic_many``); the uncompiled source of each is its
``.py_func`` (also when numba is absent).
"""

from __future__ import annotations

from typing import Any, Callable, TypeVar

import numpy as np

from .._numba import JIT_ENABLED, NO_REFCOUNT, njit_default
from .._typing import FloatArray

F = TypeVar("F", bound=Callable[..., Any])
#: a point's value and its two partial derivatives (d/dt, d/dr)
Value3 = tuple[float, float, float]


def _jit(fn: F, options: dict[str, Any] | None = None) -> F:
    """``fn`` compiled with numba's own defaults (no fused multiply-add: the bits of the NumPy
    reference), cached, without the GIL; the function itself under ``NUMBA_DISABLE_JIT=1`` or without
    numba, with ``py_func`` set either way."""
    out: Any = njit_default(cache=True, nogil=True, **(options or {}))(fn)
    if not hasattr(out, "py_func"):  # NUMBA_DISABLE_JIT=1 or no numba: the function itself
        out.py_func = fn
    jitted: F = out
    return jitted


#: whether the kernels run compiled (not under NUMBA_DISABLE_JIT=1)
COMPILED = JIT_ENABLED


def _cell(x: float, x0: float, dx: float, n: int) -> tuple[int, float]:
    """Cell index i in [0, n-2] and local coordinate u = (x - x_i)/dx (not clamped)."""
    s = (x - x0) / dx
    i = int(np.floor(s))
    if i < 0:
        i = 0
    elif i > n - 2:
        i = n - 2
    return i, s - i


def _bilinear(
    f: FloatArray, nt: int, nr: int, t0: float, dt: float, r0: float, dr: float, t: float, r: float
) -> Value3:
    i, u = _cell(t, t0, dt, nt)
    j, v = _cell(r, r0, dr, nr)
    k = i * nr + j
    f00 = f[k]
    f01 = f[k + 1]
    f10 = f[k + nr]
    f11 = f[k + nr + 1]
    a = f00 + (f10 - f00) * u
    b = f01 + (f11 - f01) * u
    val = a + (b - a) * v
    dval_du = (f10 - f00) * (1.0 - v) + (f11 - f01) * v
    return val, dval_du / dt, (b - a) / dr


def _hermite(u: float) -> tuple[float, float, float, float, float, float, float, float]:
    """Cubic Hermite basis (h00, h10, h01, h11) and their derivatives at u."""
    u2 = u * u
    u3 = u2 * u
    return (
        2.0 * u3 - 3.0 * u2 + 1.0,
        u3 - 2.0 * u2 + u,
        -2.0 * u3 + 3.0 * u2,
        u3 - u2,
        6.0 * u2 - 6.0 * u,
        3.0 * u2 - 4.0 * u + 1.0,
        -6.0 * u2 + 6.0 * u,
        3.0 * u2 - 2.0 * u,
    )


def _bicubic_at(
    f: FloatArray,
    ft: FloatArray,
    fr: FloatArray,
    ftr: FloatArray,
    i: int,
    j: int,
    nr: int,
    dt: float,
    dr: float,
    ha: tuple[float, ...],
    hb: tuple[float, ...],
) -> Value3:
    """Bicubic Hermite patch of cell (i, j) with basis values ``ha`` (in u) and ``hb`` (in v):
    (value, d/du, d/dv) in cell coordinates."""
    a00, a10, a01, a11, da00, da10, da01, da11 = ha
    b00, b10, b01, b11, db00, db10, db01, db11 = hb
    val = 0.0
    dval_u = 0.0
    dval_v = 0.0
    for ci in range(2):
        if ci == 0:
            av, asl, dav, dasl = a00, a10, da00, da10
        else:
            av, asl, dav, dasl = a01, a11, da01, da11
        for cj in range(2):
            if cj == 0:
                bv, bsl, dbv, dbsl = b00, b10, db00, db10
            else:
                bv, bsl, dbv, dbsl = b01, b11, db01, db11
            k = (i + ci) * nr + (j + cj)
            g = f[k]
            gt = ft[k] * dt
            gr = fr[k] * dr
            gtr = ftr[k] * dt * dr
            val += av * bv * g + asl * bv * gt + av * bsl * gr + asl * bsl * gtr
            dval_u += dav * bv * g + dasl * bv * gt + dav * bsl * gr + dasl * bsl * gtr
            dval_v += av * dbv * g + asl * dbv * gt + av * dbsl * gr + asl * dbsl * gtr
    return val, dval_u, dval_v


def _clamped_cell(
    nt: int, nr: int, t0: float, dt: float, r0: float, dr: float, t: float, r: float
) -> tuple[float, float, int, float, int, float]:
    """(tc, rc, i, u, j, v): the point clamped to the grid, its cell and cell coordinates."""
    tc = min(max(t, t0), t0 + (nt - 1) * dt)
    rc = min(max(r, r0), r0 + (nr - 1) * dr)
    i, u = _cell(tc, t0, dt, nt)
    j, v = _cell(rc, r0, dr, nr)
    return tc, rc, i, u, j, v


def _bicubic(
    f: FloatArray,
    ft: FloatArray,
    fr: FloatArray,
    ftr: FloatArray,
    nt: int,
    nr: int,
    t0: float,
    dt: float,
    r0: float,
    dr: float,
    t: float,
    r: float,
) -> Value3:
    tc, rc, i, u, j, v = _clamped_cell(nt, nr, t0, dt, r0, dr, t, r)
    val, dval_u, dval_v = _bicubic_at(f, ft, fr, ftr, i, j, nr, dt, dr, _hermite(u), _hermite(v))
    d_t = dval_u / dt
    d_r = dval_v / dr
    # linear continuation outside the grid
    val += d_t * (t - tc) + d_r * (r - rc)
    return val, d_t, d_r


_cell = _jit(_cell)
_clamped_cell = _jit(_clamped_cell)
_hermite = _jit(_hermite)
_bicubic_at = _jit(_bicubic_at)
bilinear = _jit(_bilinear)
bicubic = _jit(_bicubic)


def _bilinear_many(
    f: FloatArray, nt: int, nr: int, t0: float, dt: float, r0: float, dr: float, t: FloatArray, r: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    n = t.shape[0]
    v = np.empty(n)
    vt = np.empty(n)
    vr = np.empty(n)
    for k in range(n):
        v[k], vt[k], vr[k] = bilinear(f, nt, nr, t0, dt, r0, dr, t[k], r[k])
    return v, vt, vr


def _bicubic_many(
    f: FloatArray,
    ft: FloatArray,
    fr: FloatArray,
    ftr: FloatArray,
    nt: int,
    nr: int,
    t0: float,
    dt: float,
    r0: float,
    dr: float,
    t: FloatArray,
    r: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    n = t.shape[0]
    v = np.empty(n)
    vt = np.empty(n)
    vr = np.empty(n)
    for k in range(n):
        v[k], vt[k], vr[k] = bicubic(f, ft, fr, ftr, nt, nr, t0, dt, r0, dr, t[k], r[k])
    return v, vt, vr


bilinear_many = _jit(_bilinear_many)
bicubic_many = _jit(_bicubic_many)


# ---------------------------------------------------------------------------------------------
# the same bicubic Hermite patches as polynomial coefficients per cell (the real-time model's
# form: 16 coefficients per cell and quantity, contiguous, evaluated by two power vectors)

#: Hermite basis (h00, h01, h10, h11) in the monomials (1, u, u^2, u^3): h = _HM @ (1, u, u^2, u^3)
_HM = np.array(
    [
        [1.0, 0.0, -3.0, 2.0],  # h00: value at 0
        [0.0, 0.0, 3.0, -2.0],  # h01: value at 1
        [0.0, 1.0, -2.0, 1.0],  # h10: slope at 0
        [0.0, 0.0, -1.0, 1.0],
    ]
)  # h11: slope at 1


def cell_coefficients(
    f: FloatArray, ft: FloatArray, fr: FloatArray, ftr: FloatArray, nt: int, nr: int, dt: float, dr: float
) -> FloatArray:
    """Monomial coefficients ``A[i, j, 4*a + b]`` of the bicubic Hermite patch of every cell (i, j):
    ``value(u, v) = sum_ab A[.., 4a+b] u^a v^b`` with u, v the cell coordinates in [0, 1] -- the
    very polynomial :func:`bicubic` evaluates, rearranged.  Inputs as for :func:`bicubic`."""
    F = np.asarray(f, float).reshape(nt, nr)
    Ft = np.asarray(ft, float).reshape(nt, nr) * dt
    Fr = np.asarray(fr, float).reshape(nt, nr) * dr
    Ftr = np.asarray(ftr, float).reshape(nt, nr) * dt * dr
    G = np.empty((nt - 1, nr - 1, 4, 4))
    # rows: basis in u (value 0, value 1, slope 0, slope 1); columns: the same in v
    for a, (di, kind_t) in enumerate(((0, 0), (1, 0), (0, 1), (1, 1))):
        for b, (dj, kind_r) in enumerate(((0, 0), (1, 0), (0, 1), (1, 1))):
            src = (F, Fr, Ft, Ftr)[kind_t * 2 + kind_r]
            G[:, :, a, b] = src[di : nt - 1 + di, dj : nr - 1 + dj]
    if COMPILED:  # the same sums, compiled (numpy's three-operand einsum is ~10x slower)
        A = np.empty((nt - 1, nr - 1, 16))
        patch_monomials(G, _HM, A)
        return A
    A = np.einsum("pa,xypq,qb->xyab", _HM, G, _HM)  # A = HM^T G HM, per cell
    return np.ascontiguousarray(A.reshape(nt - 1, nr - 1, 16))


def _patch_monomials(G: FloatArray, hm: FloatArray, out: FloatArray) -> None:
    """``out[x, y, 4a + b] = sum_pq (hm[p, a] G[x, y, p, q]) hm[q, b]`` (``HM^T G HM`` per cell):
    each sum from +0 over p, then q, each product left to right -- the order and rounding of
    ``numpy.einsum("pa,xypq,qb->xyab", hm, G, hm)``, so that both give the same bits (compiled
    without fused multiply-adds)."""
    acc = np.empty(16)
    for x in range(G.shape[0]):
        for y in range(G.shape[1]):
            acc[:] = 0.0
            for p in range(4):
                for q in range(4):
                    g = G[x, y, p, q]
                    for a in range(4):
                        t = hm[p, a] * g
                        for b in range(4):
                            acc[4 * a + b] = t * hm[q, b] + acc[4 * a + b]
            out[x, y, :] = acc


patch_monomials = _jit(_patch_monomials)


def _poly_block_at(
    coef: FloatArray,
    o_coef: int,
    nq: int,
    nt: int,
    nr: int,
    t0: float,
    dt: float,
    r0: float,
    dr: float,
    t: float,
    r: float,
    out: FloatArray,
    o_out: int,
) -> None:
    """Evaluate ``nq`` quantities from per-cell coefficients at one point, read and written in place
    (no array views, so no reference counting in a compiled caller): the coefficients at
    ``coef[o_coef:]`` (flat, cell-major: ``[(i * (nr-1) + j) * nq + q] * 16 + 4a + b``), the results
    ``(value, d/dt, d/dr)`` of quantity ``q`` at ``out[o_out + 3 q : o_out + 3 q + 3]``.  Outside
    the grid the input is clamped and continued linearly (as :func:`bicubic`)."""
    tc, rc, i, u, j, v = _clamped_cell(nt, nr, t0, dt, r0, dr, t, r)
    u2 = u * u
    v2 = v * v
    U0, U1, U2, U3 = 1.0, u, u2, u2 * u
    D1, D2, D3 = 1.0, 2.0 * u, 3.0 * u2
    V1, V2, V3 = v, v2, v2 * v
    E1, E2, E3 = 1.0, 2.0 * v, 3.0 * v2
    base = o_coef + (i * (nr - 1) + j) * nq * 16
    for q in range(nq):
        k = base + 16 * q
        # row polynomials in v for each power of u
        r0_ = coef[k] + coef[k + 1] * V1 + coef[k + 2] * V2 + coef[k + 3] * V3
        r1_ = coef[k + 4] + coef[k + 5] * V1 + coef[k + 6] * V2 + coef[k + 7] * V3
        r2_ = coef[k + 8] + coef[k + 9] * V1 + coef[k + 10] * V2 + coef[k + 11] * V3
        r3_ = coef[k + 12] + coef[k + 13] * V1 + coef[k + 14] * V2 + coef[k + 15] * V3
        s0 = coef[k + 1] * E1 + coef[k + 2] * E2 + coef[k + 3] * E3
        s1 = coef[k + 5] * E1 + coef[k + 6] * E2 + coef[k + 7] * E3
        s2 = coef[k + 9] * E1 + coef[k + 10] * E2 + coef[k + 11] * E3
        s3 = coef[k + 13] * E1 + coef[k + 14] * E2 + coef[k + 15] * E3
        val = r0_ * U0 + r1_ * U1 + r2_ * U2 + r3_ * U3
        d_t = (r1_ * D1 + r2_ * D2 + r3_ * D3) / dt
        d_r = (s0 * U0 + s1 * U1 + s2 * U2 + s3 * U3) / dr
        w = o_out + 3 * q
        out[w] = val + d_t * (t - tc) + d_r * (r - rc)
        out[w + 1] = d_t
        out[w + 2] = d_r


poly_block_at = _jit(_poly_block_at, NO_REFCOUNT)

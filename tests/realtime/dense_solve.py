"""The dense in-place LDL^T solve of an 8 x 8 system: the reference that the model's structured
solve (:func:`offhighway.realtime.model._solve8_mass`) is checked against bit for bit."""

from offhighway._numba import njit


@njit
def solve8_dense(ws, o, b):
    """Solve A y = b for a symmetric positive definite 8 x 8 matrix A, stored row major at
    ``ws[o:o + 64]``, its right-hand side at ``ws[b:b + 8]``, by an in-place LDL^T factorisation
    (no square roots; only A's lower triangle is read, and overwritten; the solution replaces b).
    Compiled with the package's options, so a bitwise comparison with the model's kernel compares
    the order of the operations only."""
    n = 8
    for j in range(n):
        d = ws[o + 8 * j + j]
        for k in range(j):
            d -= ws[o + 8 * j + k] * ws[o + 8 * j + k] * ws[o + 8 * k + k]
        ws[o + 8 * j + j] = d
        for i in range(j + 1, n):
            s = ws[o + 8 * i + j]
            for k in range(j):
                s -= ws[o + 8 * i + k] * ws[o + 8 * j + k] * ws[o + 8 * k + k]
            ws[o + 8 * i + j] = s / d
    for i in range(n):  # L z = b
        s = ws[b + i]
        for k in range(i):
            s -= ws[o + 8 * i + k] * ws[b + k]
        ws[b + i] = s
    for i in range(n):  # D w = z
        ws[b + i] /= ws[o + 8 * i + i]
    for i in range(n - 1, -1, -1):  # L^T y = w
        s = ws[b + i]
        for k in range(i + 1, n):
            s -= ws[o + 8 * k + i] * ws[b + k]
        ws[b + i] = s

"""The structured solve of the real-time model's mass matrix, against NumPy's dense solve and, bit
for bit, against the dense in-place LDL^T it leaves products out of."""

import numpy as np

from offhighway.realtime.model import WS_B, WS_M, _solve8_mass

from .dense_solve import solve8_dense


def _mass_like(rng):
    """A symmetric positive definite 8 x 8 matrix shaped like the model's: m I in the translations,
    a coupling block, a full rotational block and two travel rows without a mutual term."""
    m = 10.0 ** rng.uniform(3, 4)
    B = rng.normal(size=(8, 8)) * np.array([1, 1, 1, 30, 30, 30, 10, 10])[:, None]
    A = B @ B.T
    A[:3, :3] = 0.0
    A[6, 7] = A[7, 6] = 0.0
    A[:3, :3] += np.eye(3) * m
    # diagonally dominant so the shaped matrix stays positive definite
    A += np.diag(np.abs(A).sum(axis=1) + 10.0 ** rng.uniform(1, 3, size=8))
    return A


def _solve_with(fn, A, b):
    ws = np.full(WS_B + 8, np.nan)
    ws[WS_M : WS_M + 64] = np.tril(A).ravel()
    ws[WS_M : WS_M + 64][np.triu_indices(8, 1)[0] * 8 + np.triu_indices(8, 1)[1]] = np.nan  # never read
    ws[WS_B : WS_B + 8] = b
    fn(ws, WS_M, WS_B)
    return ws[WS_B : WS_B + 8].copy()


def test_structured_solve_solves_the_model_shaped_system():
    rng = np.random.default_rng(31)
    for _ in range(20):
        A = _mass_like(rng)
        b = rng.normal(size=8) * 1e4
        y = np.linalg.solve(A, b)
        got = _solve_with(_solve8_mass, A, b)
        assert np.allclose(got, y, rtol=1e-10, atol=1e-12 * np.max(np.abs(y)))


def test_structured_solve_is_the_dense_solve_to_the_bit():
    rng = np.random.default_rng(5)
    for _ in range(50):
        A = _mass_like(rng)
        b = rng.normal(size=8) * 1e3
        assert np.array_equal(_solve_with(_solve8_mass, A, b), _solve_with(solve8_dense, A, b))


def test_structured_solve_never_reads_the_translations_off_diagonal():
    # the entries it leaves out hold NaN: a read would spread it
    rng = np.random.default_rng(7)
    A = _mass_like(rng)
    b = rng.normal(size=8)
    ws = np.full(WS_B + 8, np.nan)
    ws[WS_M : WS_M + 64] = np.tril(A).ravel()
    for i, k in ((1, 0), (2, 0), (2, 1)):
        ws[WS_M + 8 * i + k] = np.nan
    ws[WS_M : WS_M + 64][np.triu_indices(8, 1)[0] * 8 + np.triu_indices(8, 1)[1]] = np.nan
    ws[WS_B : WS_B + 8] = b
    _solve8_mass(ws, WS_M, WS_B)
    assert np.allclose(ws[WS_B : WS_B + 8], np.linalg.solve(A, b), rtol=1e-10)


def test_the_dense_reference_solves_the_system():
    """The dense in-place LDL^T reference against NumPy's dense solve on symmetric positive definite
    systems (only the lower triangle is given, as the model fills it), conditioned like the
    model's (masses of 1e1..1e4 kg, inertias of 1e2..1e4 kg m^2)."""
    rng = np.random.default_rng(11)
    for _ in range(20):
        B = rng.normal(size=(8, 8))
        A = B @ B.T + np.diag(10.0 ** rng.uniform(1, 4, size=8))
        b = rng.normal(size=8) * 1e4
        ws = np.full(WS_B + 8, np.nan)
        ws[WS_M : WS_M + 64] = np.tril(A).ravel()
        ws[WS_M : WS_M + 64][np.triu_indices(8, 1)[0] * 8 + np.triu_indices(8, 1)[1]] = np.nan  # never read
        ws[WS_B : WS_B + 8] = b
        solve8_dense(ws, WS_M, WS_B)
        y = np.linalg.solve(A, b)
        assert np.allclose(ws[WS_B : WS_B + 8], y, rtol=1e-10, atol=1e-12 * np.max(np.abs(y)))

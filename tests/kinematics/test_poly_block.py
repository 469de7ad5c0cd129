"""The per-cell polynomial form of the K&C tables (the real-time model's) is the bicubic patch."""

import numpy as np

from offhighway.kinematics import interp

#: leading padding of the coefficient and output arrays: the kernel reads and writes at offsets
PAD = 5


def _poly_block(coef, nq, *grid_and_point):
    """interp.poly_block_at on padded copies: the (nq, 3) results."""
    flat = np.full(PAD + 3 * nq, np.nan)
    interp.poly_block_at(np.concatenate([np.full(PAD, np.nan), coef]), PAD, nq, *grid_and_point, flat, PAD)
    return flat[PAD:].reshape(nq, 3)


def test_poly_block_equals_bicubic_inside_and_outside_the_grid():
    nt, nr, t0, dt, r0, dr = 7, 5, -0.05, 0.02, -0.1, 0.05
    T, R = np.meshgrid(t0 + dt * np.arange(nt), r0 + dr * np.arange(nr), indexing="ij")
    tables = []
    for f in (np.sin(30 * T) * np.cos(8 * R), T**3 - 2 * T * R + R**2):
        ft = np.gradient(f, dt, axis=0)
        fr = np.gradient(f, dr, axis=1)
        ftr = np.gradient(ft, dr, axis=1)
        tables.append(tuple(a.ravel() for a in (f, ft, fr, ftr)))
    coef = np.stack([interp.cell_coefficients(*tb, nt, nr, dt, dr) for tb in tables], axis=2).ravel()
    rng = np.random.default_rng(0)
    for t, r in zip(rng.uniform(-0.08, 0.1, 300), rng.uniform(-0.15, 0.15, 300)):
        out = _poly_block(coef, 2, nt, nr, t0, dt, r0, dr, t, r)
        for q, tb in enumerate(tables):
            ref = interp.bicubic(*tb, nt, nr, t0, dt, r0, dr, t, r)
            assert np.allclose(out[q], ref, rtol=1e-10, atol=1e-12)


def test_poly_block_reproduces_a_bicubic_polynomial_exactly():
    """A polynomial of degree <= 3 in each variable with exact derivative tables is reproduced."""
    nt, nr, t0, dt, r0, dr = 5, 4, 0.0, 0.1, 0.0, 0.2
    T, R = np.meshgrid(t0 + dt * np.arange(nt), r0 + dr * np.arange(nr), indexing="ij")
    f = 1 + 2 * T - T**3 + 0.5 * R**2 * T + R**3
    ft = 2 - 3 * T**2 + 0.5 * R**2
    fr = R * T + 3 * R**2
    ftr = R
    coef = interp.cell_coefficients(f.ravel(), ft.ravel(), fr.ravel(), ftr.ravel(), nt, nr, dt, dr).ravel()
    for t, r in ((0.05, 0.1), (0.33, 0.55), (0.4, 0.6)):
        out = _poly_block(coef, 1, nt, nr, t0, dt, r0, dr, t, r)
        exact = (1 + 2 * t - t**3 + 0.5 * r**2 * t + r**3, 2 - 3 * t**2 + 0.5 * r**2, r * t + 3 * r**2)
        assert np.allclose(out[0], exact, rtol=1e-12, atol=1e-12)


def test_compiled_patch_coefficients_are_numpys_einsum_bit_for_bit(monkeypatch):
    """The compiled per-cell coefficients are ``HM^T G HM`` summed as numpy.einsum sums it: every
    bit equal (signed zeros included) over values spanning twelve decades and grids down to one
    cell; and :func:`cell_coefficients` gives the same bits compiled and not."""
    rng = np.random.default_rng(5)
    hm = interp._HM
    for shape in ((1, 1), (2, 9), (30, 20), (40, 20)):
        G = rng.standard_normal(shape + (4, 4)) * 10.0 ** rng.uniform(-6, 6, shape + (4, 4))
        G[0, 0, 1, 2] = -0.0
        ref = np.einsum("pa,xypq,qb->xyab", hm, G, hm).reshape(shape + (16,))
        out = np.empty(shape + (16,))
        interp.patch_monomials(G, hm, out)
        assert np.array_equal(out.view(np.int64), ref.view(np.int64)), shape
    nt, nr, dt, dr = 9, 6, 0.01, 0.03
    f, ft, fr, ftr = (rng.standard_normal(nt * nr) for _ in range(4))
    compiled = interp.cell_coefficients(f, ft, fr, ftr, nt, nr, dt, dr)
    monkeypatch.setattr(interp, "COMPILED", False)
    plain = interp.cell_coefficients(f, ft, fr, ftr, nt, nr, dt, dr)
    assert compiled.shape == plain.shape == (nt - 1, nr - 1, 16)
    assert np.array_equal(compiled.view(np.int64), plain.view(np.int64))

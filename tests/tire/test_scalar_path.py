"""Tire.steady_state for one point (the compiled-kernel path) against the numpy path for arrays."""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

from offhighway.tire import Tire

from .helpers import FRONT, REAR


def _vector(t, fz, kappa, alpha, gamma, **kw):
    """The same point through the numpy path (one-element arrays), as floats."""
    out = t.steady_state(np.array([fz]), np.array([kappa]), np.array([alpha]), np.array([gamma]), **kw)
    return np.array([o[0] for o in out])


def _scale(t):
    r0 = t.unloaded_radius
    return np.array([1.0, 1.0, r0, r0, r0]) * t.fnomin


@pytest.mark.parametrize("use_mode", [14, 4, 13, 11, 12, 10, -14])
@pytest.mark.parametrize("tir", [FRONT, REAR])
def test_scalar_equals_vector_on_random_points(tir, use_mode):
    t = Tire.from_tir(tir)
    t.use_mode = use_mode
    rng = np.random.default_rng(abs(use_mode))
    r = t.ranges()
    scale = _scale(t)
    for i in range(150):
        fz = float(rng.choice([rng.uniform(-0.2, 1.5) * r["FZMAX"], rng.uniform(1.0, r["FZMIN"]), 0.0]))
        kappa, alpha = rng.uniform(-1.4, 1.4), rng.uniform(-0.9, 0.9)
        gamma, mu = rng.uniform(-0.15, 0.15), rng.uniform(0.2, 1.3)
        vx = [None, 0.0, 0.3, -0.5, 5.0, 15.0][i % 6]
        kw = dict(
            vx=vx,
            mu=mu,
            side=[None, "left", "right"][i % 3],
            mode=[None, "combined", "pure"][i % 3],
            limit_inputs=[None, True, False][(i // 3) % 3],
        )
        got = t.steady_state(fz, kappa, alpha, gamma, **kw)
        assert all(isinstance(g, np.ndarray) and g.shape == () for g in got)
        np.testing.assert_allclose(
            np.array([float(g) for g in got]),
            _vector(t, fz, kappa, alpha, gamma, **kw),
            rtol=1e-9,
            atol=1e-9 * scale.max(),
            err_msg=str((fz, kappa, alpha, gamma, kw)),
        )


def test_numpy_scalars_and_0d_arrays_take_the_scalar_path():
    t = Tire.from_tir(FRONT)
    ref = t.steady_state(13500.0, 0.05, -0.04, 0.01, vx=6.0, side="right")
    for args in (
        (np.float64(13500.0), np.float32(0.05), np.array(-0.04), 0.01),
        (13500, np.array(0.05), -0.04, np.float64(0.01)),
    ):
        got = t.steady_state(*args, vx=np.array(6.0), side="right")
        np.testing.assert_allclose([float(g) for g in got], [float(r) for r in ref], rtol=1e-6)
        assert all(g.shape == () for g in got)


def test_array_inputs_keep_their_shape():
    t = Tire.from_tir(FRONT)
    out = t.steady_state(np.full((2, 3), 13500.0), 0.05, np.linspace(-0.1, 0.1, 3), 0.0)
    assert all(o.shape == (2, 3) for o in out)


def test_parameter_changes_take_effect():
    t = Tire.from_tir(FRONT)
    before = t.steady_state(13500.0, 0.0, 0.05, 0.0)[1]
    t.params["LKY"] = 1.3
    after = t.steady_state(13500.0, 0.0, 0.05, 0.0)[1]
    assert float(after) != float(before)
    assert float(after) == pytest.approx(_vector(t, 13500.0, 0.0, 0.05, 0.0)[1], rel=1e-12)
    t.params.update({"LKY": 1.0})
    assert float(t.steady_state(13500.0, 0.0, 0.05, 0.0)[1]) == pytest.approx(float(before), rel=1e-12)
    t.use_mode = 11  # Fx and My only
    assert float(t.steady_state(13500.0, 0.0, 0.05, 0.0)[1]) == 0.0


def test_non_finite_input_goes_the_vector_way():
    t = Tire.from_tir(FRONT)
    for args in ((np.nan, 0.1, 0.0, 0.0), (13500.0, np.nan, 0.0, 0.0), (13500.0, 0.1, np.inf, 0.0)):
        got = np.array([float(g) for g in t.steady_state(*args)])
        np.testing.assert_array_equal(got, _vector(t, *args))


def test_copies_and_pickles_evaluate_alike():
    t = Tire.from_tir(FRONT)
    ref = [float(v) for v in t.steady_state(13500.0, 0.1, 0.1, 0.0)]
    for other in (copy.deepcopy(t), pickle.loads(pickle.dumps(t)), t.with_contact("point")):
        assert [float(v) for v in other.steady_state(13500.0, 0.1, 0.1, 0.0)] == ref
    d = copy.deepcopy(t)
    d.params["LMUY"] = 0.5  # a deep copy's change stays its own
    assert [float(v) for v in t.steady_state(13500.0, 0.1, 0.1, 0.0)] == ref

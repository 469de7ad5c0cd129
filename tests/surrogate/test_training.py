"""Training is seeded and reproducible; the compiled inference equals scikit-learn's; a known law is recovered."""

import numpy as np

from offhighway.suspension.surrogate_kernel import mlp_forward
from offhighway.surrogate.train import fit, formulation_arrays, train


def test_same_data_and_seed_give_identical_weights(rig_data):
    a, _ = train(rig_data, "state-mlp", hidden=(8,), seed=5, epochs=2)
    b, _ = train(rig_data, "state-mlp", hidden=(8,), seed=5, epochs=2)
    c, _ = train(rig_data, "state-mlp", hidden=(8,), seed=6, epochs=2)
    for wa, wb in zip(a.weights + a.biases, b.weights + b.biases):
        assert np.array_equal(wa, wb)
    assert not np.array_equal(a.weights[0], c.weights[0])


def test_numba_inference_equals_sklearn_prediction(tiny, rig_data):
    w, _curve, model = tiny
    X, _Y, _s, _i, _o = formulation_arrays(rig_data, "state-mlp")
    rows = X[::50]
    ref = model.predict((rows - w.in_mean) / w.in_scale) * w.out_scale + w.out_mean
    blk = w.packed_block()
    y = np.zeros(len(w.outputs))
    for r, u in zip(ref, rows):
        mlp_forward(blk, np.ascontiguousarray(u), y)
        assert np.all(np.abs(y - r) <= 1e-6 * (1.0 + np.abs(r)))
    assert np.allclose(w.predict(rows), ref, rtol=1e-9, atol=1e-9)


def test_a_tiny_network_recovers_an_analytic_spring_damper():
    """F = k x + c v on |x| <= 0.05 m, |v| <= 0.5 m/s: the plane through the network's predictions
    over that domain (least squares) gives k and c to 2 %, the slopes at the origin to 5 %."""
    k, c = 1.2e5, 4.0e3
    rng = np.random.default_rng(0)
    X = np.column_stack([rng.uniform(-0.05, 0.05, 4000), rng.uniform(-0.5, 0.5, 4000)])
    Y = (k * X[:, 0] + c * X[:, 1])[:, None]
    w, _ = fit(
        X,
        Y,
        inputs=("compression", "rate"),
        outputs=("force",),
        formulation="state-mlp",
        hidden=(6,),
        seed=0,
        epochs=80,
        lr=1e-2,
    )
    g = np.column_stack([rng.uniform(-0.05, 0.05, 2000), rng.uniform(-0.5, 0.5, 2000)])
    coef = np.linalg.lstsq(np.column_stack([g, np.ones(len(g))]), w.predict(g)[:, 0], rcond=None)[0]
    assert abs(coef[0] / k - 1) < 0.02, coef
    assert abs(coef[1] / c - 1) < 0.02, coef
    h = 1e-3
    k0 = (w.predict([[h, 0.0]]) - w.predict([[-h, 0.0]]))[0, 0] / (2 * h)
    c0 = (w.predict([[0.0, 10 * h]]) - w.predict([[0.0, -10 * h]]))[0, 0] / (20 * h)
    assert abs(k0 / k - 1) < 0.05 and abs(c0 / c - 1) < 0.05, (k0, c0)


def test_rate_weights_halve_at_the_weighting_rate_and_are_recorded(rig_data):
    import pytest

    from offhighway.errors import InvalidValueError
    from offhighway.surrogate.train import rate_weights

    assert np.allclose(rate_weights([0.0, 0.2, -0.2, 0.6], 0.2), [1.0, 0.5, 0.5, 0.1])
    assert rate_weights([0.1], None) is None
    with pytest.raises(InvalidValueError):
        rate_weights([0.1], 0.0)
    w, _ = train(rig_data, "state-mlp", hidden=(4,), seed=1, epochs=1, rate_weight=0.2)
    u, _ = train(rig_data, "state-mlp", hidden=(4,), seed=1, epochs=1)
    assert w.header["rate_weight"] == 0.2 and "rate_weight" not in u.header
    assert not np.array_equal(w.weights[0], u.weights[0])
    with pytest.raises(InvalidValueError):
        train(rig_data, "narx", hidden=(4,), epochs=1, rate_weight=0.2)

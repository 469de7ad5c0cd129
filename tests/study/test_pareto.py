"""Pareto utilities: known fronts by hand, and the defining properties on random sets (hypothesis)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from offhighway.study.pareto import as_minimization, dominates, knee_point, pareto_mask


def test_known_two_objective_front():
    v = np.array([[1, 5], [2, 3], [3, 4], [4, 1], [2, 2], [5, 5]], dtype=float)
    # [1,5], [2,2], [4,1] non-dominated; [2,3] and [3,4] dominated by [2,2]; [5,5] by all
    assert pareto_mask(v, ["minimize", "minimize"]).tolist() == [True, False, False, True, True, False]


def test_maximize_flips_the_column():
    v = np.array([[1, 5], [2, 3], [3, 4], [4, 1]], dtype=float)
    # minimise the first, maximise the second: [1,5] dominates every other row
    assert pareto_mask(v, ["minimize", "maximize"]).tolist() == [True, False, False, False]
    assert pareto_mask(v, ["maximize", "maximize"]).tolist() == [True, False, True, True]


def test_identical_rows_are_all_kept():
    v = np.array([[1, 2], [1, 2], [2, 1], [2, 2], [2, 1]], dtype=float)
    assert pareto_mask(v, ["minimize"] * 2).tolist() == [True, True, True, False, True]


def test_weakly_dominated_row_is_excluded():
    v = np.array([[1, 1], [1, 2], [2, 1]], dtype=float)
    assert pareto_mask(v, ["minimize"] * 2).tolist() == [True, False, False]


def test_three_objectives():
    v = np.array([[1, 1, 9], [9, 1, 1], [1, 9, 1], [5, 5, 5], [2, 2, 9], [0.5, 6, 6]], dtype=float)
    assert pareto_mask(v, ["minimize"] * 3).tolist() == [True, True, True, True, False, True]


def test_single_objective_and_ties():
    v = np.array([[3.0], [1.0], [2.0], [1.0]])
    assert pareto_mask(v, ["minimize"]).tolist() == [False, True, False, True]
    assert pareto_mask(v, ["maximize"]).tolist() == [True, False, False, False]
    assert knee_point(v, ["minimize"]) == 1
    assert knee_point(v, ["maximize"]) == 0
    assert pareto_mask(np.array([3.0, 1.0, 2.0]), "minimize").tolist() == [False, True, False]


def test_non_finite_rows_are_excluded_and_dominate_nothing():
    v = np.array([[np.nan, 0.0], [1.0, 1.0], [np.inf, 5.0], [0.5, -np.inf]])
    assert pareto_mask(v, ["minimize"] * 2).tolist() == [False, True, False, False]


def test_empty_and_validation():
    assert pareto_mask(np.zeros((0, 2)), ["minimize"] * 2).shape == (0,)
    with pytest.raises(ValueError):
        pareto_mask(np.zeros((3, 2)), ["minimize"])
    with pytest.raises(ValueError):
        pareto_mask(np.zeros((3, 1)), ["smallest"])
    with pytest.raises(ValueError):
        knee_point(np.full((2, 2), np.nan), ["minimize"] * 2)


def test_optuna_direction_members_are_accepted():
    optuna = pytest.importorskip("optuna")
    v = np.array([[1, 5], [2, 3]], dtype=float)
    d = [optuna.study.StudyDirection.MINIMIZE, optuna.study.StudyDirection.MAXIMIZE]
    assert pareto_mask(v, d).tolist() == [True, False]


def test_knee_of_a_convex_front():
    # front of x + y = 1 bent inwards: the middle point is nearest to the utopia point
    v = np.array([[0.0, 1.0], [0.2, 0.2], [1.0, 0.0], [0.9, 0.9], [0.5, 0.6]])
    assert knee_point(v, ["minimize", "minimize"]) == 1


def test_knee_normalises_over_the_pareto_set():
    # objective 2 on a scale 1000x larger: without normalisation the knee would be the last point
    v = np.array([[0.0, 1000.0], [0.3, 300.0], [1.0, 0.0], [5.0, 5000.0]])
    assert knee_point(v, ["minimize", "minimize"]) == 1
    # maximising: same geometry mirrored
    assert knee_point(-v, ["maximize", "maximize"]) == 1


def test_knee_returns_index_into_the_given_rows_and_ignores_dominated_ones():
    v = np.array([[9.0, 9.0], [0.0, 1.0], [0.1, 0.1], [1.0, 0.0], [0.1, 0.1]])
    assert knee_point(v, ["minimize"] * 2) == 2  # ties: the lowest index


def test_dominates():
    assert dominates([1, 1], [1, 2], ["minimize"] * 2)
    assert not dominates([1, 2], [1, 2], ["minimize"] * 2)
    assert dominates([1, 2], [1, 1], ["minimize", "maximize"])
    assert not dominates([np.nan, 0], [1, 1], ["minimize"] * 2)


def test_as_minimization():
    assert as_minimization([[1.0, 2.0]], ["minimize", "maximize"]).tolist() == [[1.0, -2.0]]


def _dominates_min(a, b):
    return bool(np.all(a <= b) and np.any(a < b))


values_strategy = st.integers(1, 4).flatmap(
    lambda k: st.tuples(
        arrays(
            np.float64,
            st.tuples(st.integers(0, 30), st.just(k)),
            elements=st.sampled_from([0.0, 1.0, 2.0, 3.0, -1.5, 0.25, 7.0]) | st.floats(-100, 100),
        ),
        st.lists(st.sampled_from(["minimize", "maximize"]), min_size=k, max_size=k),
    )
)


@settings(max_examples=150, deadline=None)
@given(values_strategy)
def test_property_front_is_exactly_the_non_dominated_set(case):
    values, directions = case
    mask = pareto_mask(values, directions)
    m = as_minimization(values, directions)
    n = len(values)
    assert mask.shape == (n,) and mask.dtype == bool
    if n:
        assert mask.any()
    kept = np.flatnonzero(mask)
    for i in kept:  # no returned point is dominated by any other point
        assert not any(_dominates_min(m[j], m[i]) for j in range(n))
    for i in np.flatnonzero(~mask):  # every excluded point is dominated by some returned one
        assert any(_dominates_min(m[j], m[i]) for j in kept)
    if n:
        kp = knee_point(values, directions)
        assert mask[kp]


@settings(max_examples=50, deadline=None)
@given(arrays(np.float64, st.tuples(st.integers(1, 40), st.just(2)), elements=st.floats(-10, 10)))
def test_property_order_invariance(values):
    perm = np.random.default_rng(0).permutation(len(values))
    d = ["minimize", "maximize"]
    assert pareto_mask(values[perm], d).tolist() == pareto_mask(values, d)[perm].tolist()

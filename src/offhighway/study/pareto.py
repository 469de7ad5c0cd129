"""Pareto utilities for multi-objective design studies.

* :func:`pareto_mask` -- which rows of an ``(n, k)`` table of objective values are non-dominated;
* :func:`knee_point` -- the Pareto design closest to the utopia point (objectives normalised over the
  Pareto set);
* :func:`dominates` -- the dominance relation itself.

Directions are ``"minimize"`` or ``"maximize"`` per column (Optuna's ``StudyDirection`` members are
accepted too).  A row with a non-finite value (NaN, inf) is never part of the Pareto set and does not
dominate anything: it is a failed or unusable evaluation, not a design.

Dominance (all objectives turned to minimisation): ``a`` dominates ``b`` when ``a <= b`` in every
objective and ``a < b`` in at least one.  Identical rows do not dominate each other, so ties on the
front are all kept.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

__all__ = ["pareto_mask", "knee_point", "dominates", "as_minimization"]


def _direction_signs(directions: Sequence, k: int) -> np.ndarray:
    if isinstance(directions, str):
        directions = [directions]
    directions = list(directions)
    if len(directions) != k:
        raise ValueError(f"{len(directions)} directions given for {k} objective column(s)")
    signs = []
    for d in directions:
        name = str(getattr(d, "name", d)).strip().lower()
        if name in ("minimize", "min", "minimise"):
            signs.append(1.0)
        elif name in ("maximize", "max", "maximise"):
            signs.append(-1.0)
        else:
            raise ValueError(f"unknown direction {d!r}: expected 'minimize' or 'maximize'")
    return np.asarray(signs, dtype=float)


def _as_2d(values) -> np.ndarray:
    v = np.asarray(values, dtype=float)
    if v.ndim == 1:
        v = v.reshape(-1, 1)
    if v.ndim != 2:
        raise ValueError(f"values must be an (n, k) array, got shape {v.shape}")
    return v


def as_minimization(values, directions: Sequence) -> np.ndarray:
    """``values`` (n, k) with the maximised columns negated, so that smaller is better everywhere."""
    v = _as_2d(values)
    return v * _direction_signs(directions, v.shape[1])


def dominates(a, b, directions: Sequence) -> bool:
    """Whether design ``a`` dominates design ``b`` (1-d objective vectors)."""
    m = as_minimization(np.vstack([np.asarray(a, float).ravel(), np.asarray(b, float).ravel()]), directions)
    if not np.all(np.isfinite(m)):
        return False
    return bool(np.all(m[0] <= m[1]) and np.any(m[0] < m[1]))


def pareto_mask(values, directions: Sequence) -> np.ndarray:
    """Boolean mask of the non-dominated rows of ``values`` (n, k).

    Identical rows on the front are all kept; rows with a non-finite value are excluded.  An empty
    table gives an empty mask.
    """
    m = as_minimization(values, directions)
    n = m.shape[0]
    mask = np.zeros(n, dtype=bool)
    if n == 0:
        return mask
    finite = np.all(np.isfinite(m), axis=1)
    cand = np.flatnonzero(finite)
    if cand.size == 0:
        return mask
    if m.shape[1] == 0:
        mask[cand] = True
        return mask
    # process candidates in lexicographic order (good designs first: they remove many others early)
    order = np.lexsort(m[cand].T[::-1])
    cand = cand[order]
    i = 0
    while i < cand.size:
        p = m[cand[i]]
        rest = m[cand]
        dominated = np.all(rest >= p, axis=1) & np.any(rest > p, axis=1)
        # p does not dominate itself, so it stays, and so does every candidate before it
        # (lexicographically earlier rows cannot be dominated by a later one), so p keeps position i
        cand = cand[~dominated]
        i += 1
    mask[cand] = True
    return mask


def knee_point(values, directions: Sequence) -> int:
    """Index (into the rows given) of the knee of the Pareto front.

    The Pareto set's objectives are normalised to [0, 1] over the set itself (0 = the set's best value,
    1 = its worst; a column constant over the set normalises to 0); the knee is the Pareto design
    nearest (Euclidean) to the utopia point, the origin.  With a single objective it is the best row.
    Ties go to the lowest index.  Raises :class:`ValueError` when no row is fully finite.
    """
    m = as_minimization(values, directions)
    mask = pareto_mask(m, ["minimize"] * m.shape[1])
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        raise ValueError("no row with finite objective values: there is no Pareto front")
    if m.shape[1] == 1:
        return int(idx[np.argmin(m[idx, 0])])
    front = m[idx]
    lo = front.min(axis=0)
    span = front.max(axis=0) - lo
    safe = np.where(span > 0, span, 1.0)
    norm = np.where(span > 0, (front - lo) / safe, 0.0)
    dist = np.sqrt(np.sum(norm**2, axis=1))
    return int(idx[int(np.argmin(dist))])

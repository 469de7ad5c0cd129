"""Training a strut surrogate (scikit-learn ``MLPRegressor``, CPU, seeded) and its learning curve.

Two formulations (:data:`FORMULATIONS`):

* ``state-mlp`` -- a continuous-time law with the physics strut's interface: (compression, rate,
  both gas temperatures, oil added, levelling flow) -> (hydraulic force, cylinder pressure, both
  gas temperatures' rates).  The vehicle models integrate its states as the physics strut's;
* ``narx`` -- a discrete-time law on the current and ``lags`` past samples (at the data's sample
  step) of compression and rate, and the current oil volume (the load the levelling has set) ->
  the hydraulic force.  It has no states the models could carry (its memory is the lag window
  at one fixed step; the gas temperatures' seconds-long memory is beyond it): offline
  comparison only.

Inputs and outputs are normalised to zero mean and unit standard deviation over the training
rows; the normalisation, the training envelope per input (min / max over the training rows: a
held-out maneuver may leave it, and the guard says so) and the data file's hash are written with
the weights (:mod:`offhighway.suspension.surrogate_weights`).  Training is reproducible: the same
data, formulation, layers, seed and epochs give the same weights (one process, one BLAS thread
count).  The learning rate decays geometrically from ``lr`` to ``lr / 30`` over the epochs.

**Rate weighting** (``rate_weight`` [m/s], optional): each row's squared error counts
``1 / (1 + (v / rate_weight)^2)`` (``v``: its compression rate), so that the network's accuracy is
spent where the vehicle maneuvers keep the strut (rates of a few 0.1 m/s: the quasi-static gas
spring sets the ride height, which the levelling controller's dead band reads), while the
high-rate rows (the orifices' blow-off, tens of kN) still set the envelope and are fitted to a
looser, relative accuracy.  The normalisation stays that of the unweighted rows.
"""

from __future__ import annotations

import io
import math
import platform
from collections.abc import Sequence
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidValueError
from ..suspension.surrogate_kernel import STATE_MLP_INPUTS, STATE_MLP_OUTPUTS
from ..suspension.surrogate_weights import SurrogateWeights
from .data import SAMPLE_STEP, Dataset

from .formulations import FORMULATIONS  # noqa: F401  (the names, with the training code)

#: the NARX formulation's default lag count (samples of SAMPLE_STEP)
NARX_LAGS = 8


def formulation_arrays(
    ds: Dataset, formulation: str, lags: int = NARX_LAGS
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int_], tuple[str, ...], tuple[str, ...]]:
    """(X, Y, split, input names, output names) of ``ds`` for ``formulation`` (the module
    docstring); for ``narx`` only rows with ``lags`` earlier samples in their segment."""
    if formulation == "state-mlp":
        # the temperature rates less the wall heat transfer, which the kernel adds (surrogate_kernel)
        th = ds.header.get("strut", {})
        tau, tw = th.get("thermal_time_constant"), th.get("wall_temperature")
        if tau is None or tw is None:
            raise InvalidValueError(
                ds.header.get("source", "<data>"),
                "header.strut",
                th,
                "the data's strut thermal_time_constant and wall_temperature are needed",
            )
        Y = ds.Y.copy()
        Y[:, 2:4] -= (tw - ds.U[:, 2:4]) / tau
        return ds.U, Y, ds.split, STATE_MLP_INPUTS, STATE_MLP_OUTPUTS
    if formulation != "narx":
        raise InvalidValueError("<argument>", "formulation", formulation, f"one of {', '.join(FORMULATIONS)}")
    names = tuple(f"{q}[k-{j}]" for j in range(lags + 1) for q in ("compression", "rate")) + ("V_oil",)
    runs: list[NDArray[np.intp]] = []
    for k in np.unique(ds.segment):
        idx = np.flatnonzero(ds.segment == k)
        if idx.size > lags:
            runs.append(idx[lags:])
    rows: NDArray[np.int_] = np.concatenate(runs) if runs else np.zeros(0, int)
    X = np.column_stack([ds.U[rows - j, c] for j in range(lags + 1) for c in (0, 1)] + [ds.U[rows, 4]])
    return X, ds.Y[rows, :1], ds.split[rows], names, ("force_hydraulic",)


def _versions() -> dict[str, str]:
    import numba
    import sklearn

    return {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scikit-learn": sklearn.__version__,
        "numba": numba.__version__,
    }


#: a learning curve: ``epoch``, ``train_mse``, ``val_mse`` per epoch
Curve = dict[str, list[float]]


@overload
def fit(
    X: ArrayLike,
    Y: ArrayLike,
    *,
    inputs: Sequence[str],
    outputs: Sequence[str],
    formulation: str,
    hidden: Sequence[int] = ...,
    seed: int = ...,
    epochs: int = ...,
    lr: float = ...,
    batch: int = ...,
    activation: str = ...,
    X_val: NDArray[np.float64] | None = ...,
    Y_val: NDArray[np.float64] | None = ...,
    envelope: tuple[ArrayLike, ArrayLike] | None = ...,
    sample_weight: ArrayLike | None = ...,
    progress: bool = ...,
    header: dict[str, Any] | None = ...,
    return_model: Literal[False] = ...,
) -> tuple[SurrogateWeights, Curve]: ...
@overload
def fit(
    X: ArrayLike,
    Y: ArrayLike,
    *,
    inputs: Sequence[str],
    outputs: Sequence[str],
    formulation: str,
    hidden: Sequence[int] = ...,
    seed: int = ...,
    epochs: int = ...,
    lr: float = ...,
    batch: int = ...,
    activation: str = ...,
    X_val: NDArray[np.float64] | None = ...,
    Y_val: NDArray[np.float64] | None = ...,
    envelope: tuple[ArrayLike, ArrayLike] | None = ...,
    sample_weight: ArrayLike | None = ...,
    progress: bool = ...,
    header: dict[str, Any] | None = ...,
    return_model: Literal[True],
) -> tuple[SurrogateWeights, Curve, Any]: ...
def fit(
    X: ArrayLike,
    Y: ArrayLike,
    *,
    inputs: Sequence[str],
    outputs: Sequence[str],
    formulation: str,
    hidden: Sequence[int] = (32, 32),
    seed: int = 0,
    epochs: int = 150,
    lr: float = 3e-3,
    batch: int = 256,
    activation: str = "tanh",
    X_val: NDArray[np.float64] | None = None,
    Y_val: NDArray[np.float64] | None = None,
    envelope: tuple[ArrayLike, ArrayLike] | None = None,
    sample_weight: ArrayLike | None = None,
    progress: bool = False,
    header: dict[str, Any] | None = None,
    return_model: bool = False,
) -> tuple[SurrogateWeights, Curve] | tuple[SurrogateWeights, Curve, Any]:
    """Train an MLP on rows ``X`` -> ``Y`` (raw, SI).  Returns (:class:`SurrogateWeights`,
    learning curve ``{"epoch", "train_mse", "val_mse"}`` in normalised units, unweighted), and
    with ``return_model`` the fitted ``MLPRegressor`` (on normalised rows) third.  ``envelope``:
    (min, max) per input (default the training rows' range); ``sample_weight``: per row, the
    weight of its squared error in the loss (default all 1)."""
    import warnings

    from sklearn.exceptions import ConvergenceWarning
    from sklearn.neural_network import MLPRegressor

    X, Y = np.asarray(X, float), np.asarray(Y, float)
    if X.shape[0] < 2:
        raise InvalidValueError("<data>", "rows", X.shape[0], "at least 2 training rows")
    in_mean, in_scale = X.mean(0), X.std(0)
    in_scale = np.where(in_scale > 0, in_scale, 1.0)
    out_mean, out_scale = Y.mean(0), Y.std(0)
    out_scale = np.where(out_scale > 0, out_scale, 1.0)
    Xn, Yn = (X - in_mean) / in_scale, (Y - out_mean) / out_scale
    sw = None
    if sample_weight is not None:
        sw = np.asarray(sample_weight, float)
        if sw.shape != (X.shape[0],) or not np.all(np.isfinite(sw) & (sw > 0)):
            raise InvalidValueError("<argument>", "sample_weight", sw.shape, f"{X.shape[0]} positive weights")
    has_val = X_val is not None and len(X_val) > 0
    if has_val:
        Xv, Yv = (np.asarray(X_val, float) - in_mean) / in_scale, (np.asarray(Y_val, float) - out_mean) / out_scale
    model = MLPRegressor(
        hidden_layer_sizes=tuple(hidden),
        activation=activation,
        solver="adam",
        learning_rate_init=lr,
        batch_size=min(batch, X.shape[0]),
        alpha=1e-7,
        random_state=seed,
        shuffle=True,
        tol=0.0,
        n_iter_no_change=10**9,
    )
    curve: Curve = {"epoch": [], "train_mse": [], "val_mse": []}
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=epochs, unit="epoch", desc=f"training {formulation}", dynamic_ncols=True)
    try:
        for e in range(epochs):
            if hasattr(model, "_optimizer") and model._optimizer is not None:
                model._optimizer.learning_rate_init = lr * 30.0 ** (-e / max(epochs - 1, 1))
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ConvergenceWarning)
                model.partial_fit(Xn, Yn if Yn.shape[1] > 1 else Yn[:, 0], sample_weight=sw)
            tr = float(np.mean((model.predict(Xn).reshape(Yn.shape) - Yn) ** 2))
            va = float(np.mean((model.predict(Xv).reshape(Yv.shape) - Yv) ** 2)) if has_val else math.nan
            curve["epoch"].append(e + 1)
            curve["train_mse"].append(tr)
            curve["val_mse"].append(va)
            if bar is not None:
                bar.set_postfix(train=f"{tr:.2e}", val=f"{va:.2e}")
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    lo, hi = (
        (X.min(0), X.max(0)) if envelope is None else (np.asarray(envelope[0], float), np.asarray(envelope[1], float))
    )
    head = {
        "seed": int(seed),
        "epochs": int(epochs),
        "learning_rate": lr,
        "batch": int(batch),
        "libraries": _versions(),
        "final_train_mse": curve["train_mse"][-1],
        "final_val_mse": curve["val_mse"][-1],
        **(header or {}),
    }
    w = SurrogateWeights(
        formulation,
        tuple(inputs),
        tuple(outputs),
        activation,
        [np.array(c, float) for c in model.coefs_],
        [np.array(b, float) for b in model.intercepts_],
        in_mean,
        in_scale,
        out_mean,
        out_scale,
        lo,
        hi,
        head,
    )
    return (w, curve, model) if return_model else (w, curve)


def rate_weights(rate: ArrayLike, rate_weight: float | None) -> NDArray[np.float64] | None:
    """Per row ``1 / (1 + (rate / rate_weight)^2)`` (``rate`` [m/s], ``rate_weight`` [m/s] > 0;
    the module docstring), or None without ``rate_weight``."""
    if rate_weight is None:
        return None
    if not (isinstance(rate_weight, (int, float)) and math.isfinite(rate_weight) and rate_weight > 0):
        raise InvalidValueError("<argument>", "rate_weight", rate_weight, "a rate > 0 [m/s]")
    w: NDArray[np.float64] = 1.0 / (1.0 + (np.asarray(rate, float) / rate_weight) ** 2)
    return w


def train(
    ds: Dataset,
    formulation: str = "state-mlp",
    *,
    hidden: Sequence[int] = (32, 32),
    seed: int = 0,
    epochs: int = 150,
    lags: int = NARX_LAGS,
    data_sha256: str = "",
    progress: bool = False,
    lr: float = 3e-3,
    max_rows: int = 40000,
    rate_weight: float | None = None,
) -> tuple[SurrogateWeights, Curve]:
    """Train ``formulation`` on the training rows of ``ds`` (every k-th, at most ``max_rows``;
    the held-out rows, as many at most, give the learning curve's validation error); with
    ``rate_weight`` [m/s] the rows weighted by their compression rate (:func:`rate_weights`,
    ``state-mlp`` only); see :func:`fit`."""
    X, Y, split, inputs, outputs = formulation_arrays(ds, formulation, lags)
    tr, va = np.flatnonzero(split == 0), np.flatnonzero(split == 1)
    envelope = (X[tr].min(0), X[tr].max(0))  # every training row, before the thinning
    tr = tr[:: max(1, int(math.ceil(tr.size / max_rows)))]
    va = va[:: max(1, int(math.ceil(va.size / max_rows)))]
    header: dict[str, Any] = {
        "data_sha256": data_sha256,
        "data_rows": int(tr.size),
        "held_out_rows": int(va.size),
        "data_sources": sorted({s.split(":")[0] for s in ds.sources}),
        "max_rows": int(max_rows),
    }
    sw = None
    if rate_weight is not None:
        if formulation != "state-mlp":
            raise InvalidValueError("<argument>", "rate_weight", rate_weight, "for the state-mlp formulation only")
        sw = rate_weights(X[tr, 1], rate_weight)
        header["rate_weight"] = float(rate_weight)
    if formulation == "narx":
        header.update({"lags": int(lags), "lag_step_s": SAMPLE_STEP})
    return fit(
        X[tr],
        Y[tr],
        inputs=inputs,
        outputs=outputs,
        formulation=formulation,
        hidden=hidden,
        seed=seed,
        epochs=epochs,
        lr=lr,
        X_val=X[va],
        Y_val=Y[va],
        envelope=envelope,
        sample_weight=sw,
        progress=progress,
        header=header,
    )


def learning_curve_png(curve: Curve, title: str) -> bytes:
    """The training and held-out mean squared errors (normalised) per epoch, log scale (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 4.0), constrained_layout=True)
    ax = fig.subplots()
    ax.semilogy(curve["epoch"], curve["train_mse"], label="training rows")
    if np.any(np.isfinite(curve["val_mse"])):
        ax.semilogy(curve["epoch"], curve["val_mse"], label="held-out rows")
    ax.set_xlabel("epoch")
    ax.set_ylabel("mean squared error (normalised outputs)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax.set_title(title, fontsize=9)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return buf.getvalue()

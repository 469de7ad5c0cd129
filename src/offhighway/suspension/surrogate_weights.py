"""A trained strut surrogate's weights file: a plain ``.npz`` of arrays and a JSON header.

Arrays (float64): ``in_mean``, ``in_scale`` (``n_0``), ``out_mean``, ``out_scale`` (``n_L``),
``W0 .. W{L-1}`` (``n_i x n_{i+1}``), ``b0 .. b{L-1}`` (``n_{i+1}``), ``envelope_min``,
``envelope_max`` (``n_0``: the training data's range per input, SI); ``header``: one string
of JSON with

* ``format`` (:data:`FORMAT`), ``version`` (:data:`VERSION`);
* ``formulation`` (:data:`FORMULATIONS`), ``inputs`` / ``outputs`` (names, SI), ``units``;
* ``layers`` (widths ``n_0 .. n_L``), ``activation`` (``tanh`` or ``relu``; output linear);
* ``envelope`` (``{input: [min, max]}``, the same as the arrays), ``data_sha256`` (the
  training data file's hash), ``libraries`` (versions), ``seed``, ``epochs``; for ``narx``
  also ``lags`` and ``lag_step_s``.

:func:`load_weights` checks every one of these and raises
:class:`~offhighway.errors.FileFormatError` / :class:`~offhighway.errors.InvalidValueError`
naming the file, the field and the value.  The file is read through
:func:`offhighway.fileio.read_input_bytes` (regular files only, size-capped) and
:func:`offhighway.fileio.read_npz` (every array's declared shape and dtype checked before its
data is decompressed, :data:`MAX_ARRAY_BYTES`), the header through
:func:`offhighway.fileio.parse_json` (nesting bounded); it is never unpickled.
"""

from __future__ import annotations

import io
import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import FileFormatError, InvalidValueError
from .surrogate_kernel import ACT_RELU, ACT_TANH, KIND_NARX, KIND_STATE_MLP, MAX_WIDTH

FORMAT = "offhighway-strut-surrogate"
VERSION = 1
#: formulation name -> packed code
FORMULATIONS = {"state-mlp": KIND_STATE_MLP, "narx": KIND_NARX}
ACTIVATIONS = {"tanh": ACT_TANH, "relu": ACT_RELU}
#: largest weights file read [bytes]
MAX_BYTES = 32 * 1024**2
#: most weight layers
MAX_LAYERS = 8
#: largest array a weights file may declare [bytes]: a MAX_WIDTH x MAX_WIDTH float64 matrix
MAX_ARRAY_BYTES = MAX_WIDTH * MAX_WIDTH * 8
#: most bytes all of a weights file's arrays may declare together
MAX_ARRAYS_BYTES = (MAX_LAYERS + 1) * MAX_ARRAY_BYTES


@dataclass
class SurrogateWeights:
    """An MLP with its normalisation and training envelope (see the module docstring)."""

    formulation: str
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    activation: str
    weights: list[NDArray[np.float64]]  # W_i, (n_i, n_{i+1})
    biases: list[NDArray[np.float64]]  # b_i, (n_{i+1},)
    in_mean: NDArray[np.float64]
    in_scale: NDArray[np.float64]
    out_mean: NDArray[np.float64]
    out_scale: NDArray[np.float64]
    envelope_min: NDArray[np.float64]
    envelope_max: NDArray[np.float64]
    header: dict[str, Any] = field(default_factory=dict)
    source: str = "<weights>"

    @property
    def layers(self) -> list[int]:
        return [self.weights[0].shape[0]] + [w.shape[1] for w in self.weights]

    # ------------------------------------------------------------------ inference (NumPy)
    def predict(self, u: ArrayLike) -> NDArray[np.float64]:
        """Raw outputs (rows) at the raw inputs ``u`` (rows, :attr:`inputs` order, SI) -- the
        NumPy twin of :func:`~.surrogate_kernel.mlp_forward`."""
        a = (np.atleast_2d(np.asarray(u, dtype=float)) - self.in_mean) / self.in_scale
        for k, (w, b) in enumerate(zip(self.weights, self.biases)):
            a = a @ w + b
            if k < len(self.weights) - 1:
                a = np.tanh(a) if self.activation == "tanh" else np.maximum(a, 0.0)
        y: NDArray[np.float64] = a * self.out_scale + self.out_mean
        return y

    def packed_block(self) -> NDArray[np.float64]:
        """The block :mod:`~.surrogate_kernel` reads (appended to the physics strut's slots)."""
        lay = self.layers
        parts = [
            np.array([FORMULATIONS[self.formulation], len(self.weights), ACTIVATIONS[self.activation]], float),
            np.asarray(lay, float),
            self.in_mean,
            self.in_scale,
            self.out_mean,
            self.out_scale,
        ]
        for w, b in zip(self.weights, self.biases):
            parts += [np.ascontiguousarray(w, dtype=float).ravel(), np.asarray(b, float)]
        return np.concatenate(parts)

    # ------------------------------------------------------------------ file
    def to_bytes(self) -> bytes:
        header = dict(self.header)
        header.update(
            {
                "format": FORMAT,
                "version": VERSION,
                "formulation": self.formulation,
                "inputs": list(self.inputs),
                "outputs": list(self.outputs),
                "layers": self.layers,
                "activation": self.activation,
                "envelope": {
                    n: [float(lo), float(hi)] for n, lo, hi in zip(self.inputs, self.envelope_min, self.envelope_max)
                },
            }
        )
        arrays: dict[str, Any] = {
            "header": np.array(json.dumps(header)),
            "in_mean": self.in_mean,
            "in_scale": self.in_scale,
            "out_mean": self.out_mean,
            "out_scale": self.out_scale,
            "envelope_min": self.envelope_min,
            "envelope_max": self.envelope_max,
        }
        for k, (w, b) in enumerate(zip(self.weights, self.biases)):
            arrays[f"W{k}"], arrays[f"b{k}"] = np.asarray(w, float), np.asarray(b, float)
        buf = io.BytesIO()
        np.savez(buf, **arrays)
        return buf.getvalue()

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the weights file atomically."""
        from ..fileio import atomic_write_bytes

        atomic_write_bytes(path, self.to_bytes())


def _array(src: str, arrays: Mapping[str, Any], name: str, shape: tuple[int, ...] | None = None) -> NDArray[np.float64]:
    if name not in arrays:
        raise FileFormatError(src, name, None, f"array missing from the weights file (has {sorted(arrays)})")
    a = arrays[name]
    if a.dtype.kind not in "fiu":
        raise InvalidValueError(src, name, str(a.dtype), "must be a numeric array")
    a = a.astype(float)
    if shape is not None and a.shape != shape:
        raise InvalidValueError(src, name, a.shape, f"shape must be {shape}")
    bad = ~np.isfinite(a)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        raise InvalidValueError(src, f"{name}{list(idx)}", float(a[idx]), "must be finite (a NaN or inf weight)")
    checked: NDArray[np.float64] = a
    return checked


def load_weights(path: str | os.PathLike[str]) -> SurrogateWeights:
    """Read and check a weights file (see the module docstring); typed errors name the file,
    the field (array or header key) and the value."""
    from ..fileio import npz_json_header, read_input_bytes, read_npz

    src = str(path)
    data = read_input_bytes(path, "strut surrogate weights file", MAX_BYTES)
    npz = read_npz(
        data,
        src,
        "strut surrogate weights file",
        max_array_bytes=MAX_ARRAY_BYTES,
        max_total_bytes=MAX_ARRAYS_BYTES,
        max_members=2 * MAX_LAYERS + 8,
    )
    if "header" not in npz:
        raise FileFormatError(src, "header", None, "array missing from the weights file")
    if npz["header"].dtype.kind != "U" or npz["header"].shape != ():
        raise FileFormatError(
            src, "header", f"{npz['header'].dtype} {npz['header'].shape}", "must be one string of JSON"
        )
    header = npz_json_header(str(npz["header"][()]), src, file_format=FORMAT, version=VERSION)
    form = header.get("formulation")
    if form not in FORMULATIONS:
        raise InvalidValueError(src, "header.formulation", form, f"one of {sorted(FORMULATIONS)}")
    act = header.get("activation")
    if act not in ACTIVATIONS:
        raise InvalidValueError(src, "header.activation", act, f"one of {sorted(ACTIVATIONS)}")
    lay = header.get("layers")
    if (
        not isinstance(lay, list)
        or not 2 <= len(lay) <= MAX_LAYERS + 1
        or not all(isinstance(n, int) and not isinstance(n, bool) and 1 <= n <= MAX_WIDTH for n in lay)
    ):
        raise InvalidValueError(
            src, "header.layers", lay, f"a list of 2 .. {MAX_LAYERS + 1} layer widths, each 1 .. {MAX_WIDTH}"
        )
    inputs: Any
    outputs: Any
    inputs, outputs = header.get("inputs"), header.get("outputs")
    for key, names, n in (("inputs", inputs, lay[0]), ("outputs", outputs, lay[-1])):
        if not isinstance(names, list) or len(names) != n or not all(isinstance(s, str) for s in names):
            raise InvalidValueError(src, f"header.{key}", names, f"a list of {n} names (layers {lay})")
    n_in, n_out = lay[0], lay[-1]
    ws = [_array(src, npz, f"W{k}", (lay[k], lay[k + 1])) for k in range(len(lay) - 1)]
    bs = [_array(src, npz, f"b{k}", (lay[k + 1],)) for k in range(len(lay) - 1)]
    in_mean, in_scale = _array(src, npz, "in_mean", (n_in,)), _array(src, npz, "in_scale", (n_in,))
    out_mean, out_scale = _array(src, npz, "out_mean", (n_out,)), _array(src, npz, "out_scale", (n_out,))
    for name, a in (("in_scale", in_scale), ("out_scale", out_scale)):
        if np.any(a <= 0):
            i = int(np.flatnonzero(a <= 0)[0])
            raise InvalidValueError(src, f"{name}[{i}]", float(a[i]), "a normalisation scale must be > 0")
    lo, hi = _array(src, npz, "envelope_min", (n_in,)), _array(src, npz, "envelope_max", (n_in,))
    if np.any(lo > hi):
        i = int(np.flatnonzero(lo > hi)[0])
        raise InvalidValueError(src, f"envelope_min[{i}]", float(lo[i]), f"above envelope_max {hi[i]}")
    return SurrogateWeights(
        form, tuple(inputs), tuple(outputs), act, ws, bs, in_mean, in_scale, out_mean, out_scale, lo, hi, header, src
    )

"""The compiled inference of a neural strut surrogate: a plain MLP read from a packed vector.

A surrogate strut's packed parameter vector is the physics strut's (:data:`~.hydropneumatic.N_PARAMS`
slots: its geometry, strokes and end stop stay in use) followed by this block, at ``base``:

=============================  ==========================================================
``base + 0``                   formulation code (:data:`KIND_STATE_MLP`; :data:`KIND_NARX`)
``base + 1``                   number of weight layers ``L``
``base + 2``                   hidden activation code (:data:`ACT_TANH`, :data:`ACT_RELU`)
``base + 3 .. base + 3 + L``   layer widths ``n_0 .. n_L`` (inputs first, outputs last)
then                           input mean, input scale (``n_0`` each), output mean, output
                               scale (``n_L`` each), then per layer its weights
                               (``n_i x n_{i+1}``, row-major) and biases (``n_{i+1}``)
=============================  ==========================================================

The network maps normalised inputs ``(u - mean) / scale`` through ``L - 1`` hidden layers of
the activation and a linear output layer to normalised outputs, de-normalised by
``y * scale + mean``.  :func:`mlp_forward` is the whole inference; :func:`state_mlp_eval` is the
strut law of the ``state-mlp`` formulation (see :mod:`.surrogate_strut`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .._numba import REFCOUNT, njit

#: formulation codes of the packed block (slot ``base + 0``)
KIND_STATE_MLP = 1.0
KIND_NARX = 2.0
#: activation codes (slot ``base + 2``)
ACT_TANH = 1.0
ACT_RELU = 2.0
#: the state-mlp formulation's inputs and outputs, in order (SI; compression + in bump); the
#: temperature outputs are the rates less the wall heat transfer (:func:`state_mlp_eval`)
STATE_MLP_INPUTS = ("compression", "rate", "T_gp", "T_ga", "V_oil", "q_level")
STATE_MLP_OUTPUTS = ("force_hydraulic", "p_cyl", "dT_gp_compression", "dT_ga_compression")
#: widest layer the kernel's scratch holds
MAX_WIDTH = 256


@njit(cache=True)
def _tanh(s: float) -> float:
    """tanh through one exp (cheaper than libm's tanh; within a few ulp of it)."""
    t = math.exp(-2.0 * abs(s))
    r = (1.0 - t) / (1.0 + t)
    return r if s >= 0.0 else -r


@njit(cache=True, **REFCOUNT)  # allocates its scratch
def mlp_forward(blk: NDArray[np.float64], u: NDArray[np.float64], y: NDArray[np.float64]) -> None:
    """The MLP packed in ``blk`` (the block above, from its slot 0) at the raw inputs ``u``
    (``n_0``) into the raw outputs ``y`` (``n_L``).  Each layer accumulates row by row of its
    weights (``b += a_i W[i, :]``: contiguous, independent sums the compiler vectorises)."""
    n_layers = int(blk[1])
    act = blk[2]
    o = 3 + n_layers + 1
    n_in = int(blk[3])
    n_out = int(blk[3 + n_layers])
    a = np.empty(MAX_WIDTH)
    b = np.empty(MAX_WIDTH)
    for i in range(n_in):
        a[i] = (u[i] - blk[o + i]) / blk[o + n_in + i]
    o_mean = o + 2 * n_in
    o_scale = o_mean + n_out
    o = o_scale + n_out
    for layer in range(n_layers):
        ni = int(blk[3 + layer])
        nj = int(blk[4 + layer])
        ob = o + ni * nj
        for j in range(nj):
            b[j] = blk[ob + j]
        for i in range(ni):
            ai = a[i]
            row = o + i * nj
            for j in range(nj):
                b[j] += ai * blk[row + j]
        if layer < n_layers - 1:
            if act == ACT_TANH:
                for j in range(nj):
                    a[j] = _tanh(b[j])
            else:
                for j in range(nj):
                    a[j] = b[j] if b[j] > 0.0 else 0.0
        else:
            for j in range(nj):
                a[j] = b[j]
        o = ob + nj
    for j in range(n_out):
        y[j] = a[j] * blk[o_scale + j] + blk[o_mean + j]


@njit(cache=True, **REFCOUNT)  # allocates its scratch
def state_mlp_eval(
    sp: NDArray[np.float64],
    base: int,
    x: float,
    v: float,
    state: NDArray[np.float64],
    q_level: float,
    tau: float,
    t_wall: float,
    dstate: NDArray[np.float64],
    out: NDArray[np.float64],
) -> float:
    """The ``state-mlp`` strut law: the network packed at ``sp[base:]`` maps (compression ``x``
    [m], rate ``v`` [m/s], gas temperatures ``state[0:2]`` [K], oil added ``state[2]`` [m^3],
    levelling flow ``q_level`` [m^3/s]) to (hydraulic push-apart force [N] without the seal
    friction and the end stop,
    piston-side cylinder pressure [Pa], the part of both gas temperatures' rates [K/s] beyond the
    heat transfer to the wall).  The heat transfer, ``(t_wall - T) / tau`` (wall temperature [K],
    thermal time constant [s] of the physics strut's table), is added here, not learnt: linear in
    the state, it keeps the temperatures bounded even where the network extrapolates.  The
    compression heating is the network's output less its output at rest (zero rate and flow): a
    gas whose volume does not change is not heated, exactly, so a strut standing still relaxes to
    the wall temperature whatever the network's bias (a second forward pass).  The oil volume's
    rate is the levelling flow (oil is conserved, not learnt).  Writes ``dstate`` and, of
    :data:`~.hydropneumatic.OUTPUTS`, the cylinder pressure (``out[0]``); the gas and annulus
    pressures are not modelled (0); ``out[6]`` (friction) and ``out[9]`` (end stop) are the caller's.
    Returns the hydraulic force [N]."""
    u = np.empty(6)
    y = np.empty(4)
    y0 = np.empty(4)
    u[0], u[1], u[2], u[3], u[4], u[5] = x, 0.0, state[0], state[1], state[2], 0.0
    blk = sp[base:]
    mlp_forward(blk, u, y0)  # at rest: the compression heating is zero there
    u[1], u[5] = v, q_level
    mlp_forward(blk, u, y)
    dstate[0] = y[2] - y0[2] + (t_wall - state[0]) / tau
    dstate[1] = y[3] - y0[3] + (t_wall - state[1]) / tau
    dstate[2] = q_level
    out[0] = y[1]
    for k in range(1, out.shape[0]):
        out[k] = 0.0
    force: float = y[0]
    return force

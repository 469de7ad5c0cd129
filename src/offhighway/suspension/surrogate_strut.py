"""A hydro-pneumatic strut whose hydraulics are a trained neural surrogate.

In the vehicle file::

    [front_suspension.strut]
    type = "surrogate"
    weights = "strut.npz"      # relative to the vehicle file
    on_range = "count"         # or "raise"
    piston_diameter = 0.080    # ... the physics strut's table, unchanged

The physics strut's table stays: its geometry (piston area, strokes), its levelling controller,
its end stops and its design state (the static equilibrium's unknowns, the initial gas
temperatures), its seal friction (closed form) are still used.  The surrogate replaces the
hydraulic **force law** only: the push-apart force of the gas springs and orifices, the
piston-side cylinder pressure and the compression heating of the two gases (:mod:`.surrogate_kernel`, formulation ``state-mlp``).
The states stay the physics strut's three (gas temperatures [K], oil added [m^3]; the oil's rate
is the levelling flow), so the real-time model (its state vector) and the multibody model
(:func:`~.hydropneumatic.strut_step`) integrate it unchanged: :meth:`SurrogateStrut.packed`
appends the network to the physics slots and :func:`~.hydropneumatic.strut_eval` dispatches on
the longer vector.

**Input-range guard.**  The weights carry their training envelope (min / max per input).
:func:`range_report` counts the samples of a run whose inputs leave it and the worst excursion
(in units of the envelope's width); the models' results carry it as
``meta["surrogate_range"]`` (:func:`annotate`, called by ``simulate_rt`` and ``simulate_mb``;
batch, paced and FMU runs carry no guard).  With ``on_range = "raise"`` a run that left the
envelope raises :class:`SurrogateRangeError` when it ends.

**Start.**  The levelled oil (:meth:`SurrogateStrut.levelled_oil`) is solved with the network's
force law, so both models' static solves start the strut on the network's own equilibrium at
the design position (the physics strut's checks of a load the strut cannot hold still apply).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidValueError, SimulationError
from .hydropneumatic import N_OUT, N_STATES, HydroStrut, strut_eval, strut_from_dict
from .surrogate_kernel import STATE_MLP_INPUTS, STATE_MLP_OUTPUTS
from .surrogate_weights import SurrogateWeights, load_weights

ON_RANGE = ("count", "raise")
#: the keys ``type = "surrogate"`` adds to the physics strut's table
SURROGATE_KEYS = ("weights", "on_range")


class SurrogateRangeError(SimulationError):
    """A run took a surrogate strut outside its training envelope (``on_range = "raise"``)."""

    def __init__(self, source: object, report: dict[str, dict[str, Any]]) -> None:
        self.source, self.report = str(source), report
        worst = max(report.values(), key=lambda r: r["worst_excursion"])
        super().__init__(
            f"{source}: the strut surrogate left its training envelope: "
            f"{worst['samples_outside']} samples outside, worst {worst['worst_input']} = "
            f"{worst['worst_value']:.6g} (envelope {worst['worst_envelope']}); "
            'on_range = "raise"'
        )


@dataclass(frozen=True)
class SurrogateStrut(HydroStrut):
    """A :class:`~.hydropneumatic.HydroStrut` whose force law is the trained network
    ``surrogate`` (read from ``weights_file``); ``on_range``: ``"count"`` or ``"raise"``."""

    weights_file: str = ""
    on_range: str = "count"
    #: the network, required: its None default is only there because the fields before it have defaults
    #: (:meth:`__post_init__` refuses a strut without one)
    surrogate: SurrogateWeights = field(default=cast(SurrogateWeights, None), compare=False, repr=False)

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.on_range not in ON_RANGE:
            self._bad("on_range", self.on_range, f"one of {', '.join(ON_RANGE)}")
        w = self.surrogate
        if w is None:
            self._bad("weights", self.weights_file, "a surrogate strut needs its weights file")
        if w.formulation != "state-mlp" or tuple(w.inputs) != STATE_MLP_INPUTS or tuple(w.outputs) != STATE_MLP_OUTPUTS:
            raise InvalidValueError(
                w.source,
                "header.formulation",
                w.formulation,
                "a vehicle's strut needs the 'state-mlp' formulation with inputs "
                f"{list(STATE_MLP_INPUTS)} and outputs {list(STATE_MLP_OUTPUTS)} "
                "(a 'narx' network has no strut states: offline comparison only)",
            )

    def packed(self) -> NDArray[np.float64]:
        """The physics slots, then the network (:mod:`.surrogate_kernel`)."""
        return np.concatenate([super().packed(), self.surrogate.packed_block()])

    def levelled_oil(self, force: float) -> float:
        """The oil volume [m^3] (added since the design state; negative: drained) with which the
        network holds ``force`` [N] (push-apart +) at rest at the design position, both gases at
        the wall temperature: the root of the network's hydraulic force there (the seal friction
        is zero at rest, the end stops are not touched), by Newton's method from the physics
        strut's levelled oil, whose checks give the typed errors of a load the strut cannot hold.
        The models' static solves then put the strut on the network's own equilibrium, not off it
        by the network's static force error.  Where the network's force does not rise with the
        oil there (no root Newton can follow), the physics strut's value is returned."""
        oil0 = super().levelled_oil(force)
        sp = self.packed()
        ds, out = np.zeros(N_STATES), np.zeros(N_OUT)
        st = np.array([self.wall_temperature, self.wall_temperature, oil0])

        def residual(oil: float) -> float:
            st[2] = oil
            return strut_eval(sp, 0.0, 0.0, st, 0.0, ds, out) - force

        # a finite-difference step of 0.01 mm of the piston's travel
        d = 1e-5 * self.piston_area
        oil, r = oil0, residual(oil0)
        for _ in range(30):
            slope = (residual(oil + d) - r) / d
            if not (np.isfinite(slope) and slope > 0.0):
                return oil0
            oil -= r / slope
            r = residual(oil)
            if not np.isfinite(r):
                return oil0
            if abs(r) <= 1e-9 * abs(force) + 1e-6:
                return float(oil)
        return oil0

    def initial_state(self, force: float | None = None) -> NDArray[np.float64]:
        """The levelled state at rest at the design position: both gases at the wall temperature
        and the oil with which the network holds ``force`` [N] there (:meth:`levelled_oil`;
        default :attr:`static_force`)."""
        oil = self.levelled_oil(self.static_force if force is None else force)
        return np.array([self.wall_temperature, self.wall_temperature, oil])

    def annotate_result(self, result: Any, vehicle: Any, strut_states: Any = None) -> None:
        """The input-range guard's report in ``result.meta["surrogate_range"]`` (:func:`annotate`)."""
        annotate(result, vehicle, strut_states)

    def files(self) -> dict[str, str]:
        """The weights file, as the table's ``weights`` key names it (resolved)."""
        return {"weights": self.weights_file}

    def physics(self) -> HydroStrut:
        """The same strut with its physics force law."""
        return HydroStrut(**{f.name: getattr(self, f.name) for f in fields(HydroStrut)})


def surrogate_from_dict(
    data: dict[str, Any],
    static_force: float,
    base_dir: str | Path,
    source: str = "<strut>",
    prefix: str = "front_suspension.strut",
    check_load: bool = True,
) -> SurrogateStrut:
    """A :class:`SurrogateStrut` from a ``type = "surrogate"`` table: ``weights`` (a path relative
    to ``base_dir``, the vehicle file's folder), optional ``on_range``, and the physics strut's
    keys (:func:`~.hydropneumatic.strut_from_dict`, which ``check_load`` is passed to)."""
    weights = data.get("weights")
    if not isinstance(weights, str) or not weights:
        raise InvalidValueError(source, f"{prefix}.weights", weights, "the surrogate's weights file (.npz), a path")
    on_range = data.get("on_range", "count")
    if on_range not in ON_RANGE:
        raise InvalidValueError(source, f"{prefix}.on_range", on_range, f"one of {', '.join(ON_RANGE)}")
    path = Path(weights)
    path = path if path.is_absolute() else Path(base_dir) / path
    w = load_weights(path)
    phys = strut_from_dict(
        {k: v for k, v in data.items() if k not in SURROGATE_KEYS}, static_force, source, prefix, check_load=check_load
    )
    return SurrogateStrut(
        **{f.name: getattr(phys, f.name) for f in fields(HydroStrut)},
        weights_file=str(path),
        on_range=on_range,
        surrogate=w,
    )


# ---------------------------------------------------------------------- input-range guard
def range_report(inputs: Mapping[str, ArrayLike], weights: SurrogateWeights) -> dict[str, Any]:
    """Against the envelope of ``weights``: ``inputs`` = {input name: samples (SI)} (any subset
    of the network's inputs).  Returns ``samples``, ``samples_outside`` (any input outside),
    ``worst_excursion`` (the largest distance outside, in envelope widths; 0 inside), its
    ``worst_input``, ``worst_value``, ``worst_envelope`` and per input the count outside."""
    n = 0
    outside: NDArray[np.bool_] | None = None
    worst = 0.0
    worst_name: str | None = None
    worst_value: float | None = None
    worst_env: list[float] | None = None
    per: dict[str, int] = {}
    for k, name in enumerate(weights.inputs):
        if name not in inputs:
            continue
        u = np.asarray(inputs[name], dtype=float)
        lo, hi = float(weights.envelope_min[k]), float(weights.envelope_max[k])
        width = max(hi - lo, 1e-300)
        exc = np.maximum(lo - u, u - hi) / width
        exc = np.where(np.isfinite(u), exc, np.inf)
        mask = exc > 1e-9  # a rounding's width inside
        per[name] = int(mask.sum())
        outside = mask if outside is None else outside | mask
        n = u.size
        if u.size and float(exc.max()) > worst:
            i = int(np.argmax(exc))
            worst, worst_name, worst_value, worst_env = float(exc[i]), name, float(u[i]), [lo, hi]
    return {
        "samples": int(n),
        "samples_outside": int(outside.sum()) if outside is not None else 0,
        "worst_excursion": worst,
        "worst_input": worst_name,
        "worst_value": worst_value,
        "worst_envelope": worst_env,
        "outside_per_input": per,
    }


def strut_inputs_of(
    result: Any, vehicle: Any, tag: str, strut_states: ArrayLike | None = None
) -> dict[str, NDArray[np.float64]]:
    """The surrogate's inputs of front strut ``tag`` (fl, fr) along a model's ``result``: from
    its channels the compression from the design length [m], the rate [m/s], the piston-side gas
    temperature [K], the oil added [m^3] and the levelling flow (the oil volume's rate, m^3/s);
    with ``strut_states`` (samples x 6: the struts' states fl then fr, as the real-time model
    keeps them) the annulus-side gas temperature too."""
    hp = vehicle.hardpoints_side("left" if tag == "fl" else "right")
    l0 = float(np.linalg.norm(hp["R2"] - hp["R1"]))
    t = np.asarray(result.t, dtype=float)
    out = {
        "compression": l0 - np.asarray(result[f"susp_{tag}.damper_length"]),
        "rate": -np.asarray(result[f"susp_{tag}.damper_velocity"]),
        "T_gp": np.asarray(result[f"strut_{tag}.gas_temperature"]),
        "V_oil": np.asarray(result[f"strut_{tag}.oil_volume"]),
    }
    if strut_states is not None:
        out["T_ga"] = np.asarray(strut_states)[:, (0 if tag == "fl" else 3) + 1]
    if t.size > 1:
        out["q_level"] = np.gradient(out["V_oil"], t)
    return out


def annotate(result: Any, vehicle: Any, strut_states: ArrayLike | None = None) -> None:
    """``result.meta["surrogate_range"]`` for a vehicle with a surrogate strut (per front side,
    :func:`range_report` of :func:`strut_inputs_of`); raises :class:`SurrogateRangeError` if the
    strut says ``on_range = "raise"`` and a side left the envelope.  Nothing for other vehicles."""
    strut = getattr(vehicle.front_suspension, "strut", None)
    if not isinstance(strut, SurrogateStrut):
        return
    rep = {
        tag: range_report(strut_inputs_of(result, vehicle, tag, strut_states), strut.surrogate) for tag in ("fl", "fr")
    }
    result.meta["surrogate_range"] = rep
    if strut.on_range == "raise" and any(r["samples_outside"] for r in rep.values()):
        raise SurrogateRangeError(strut.weights_file, rep)


from .strut_types import register as _register  # noqa: E402  (the registry sits beside this module)

_REFERENCE = "\n".join(
    [
        '### `[front_suspension.strut]` with `type = "surrogate"`',
        "",
        "The table above (geometry, design state, levelling, seal friction and end stops stay "
        "physical) and a trained network in place of the hydraulic force law (docs/surrogate.md):",
        "",
        "| key | unit | default | meaning |",
        "| --- | --- | --- | --- |",
        "| `weights` | - | required | the surrogate's weights file (`.npz` of `offhighway surrogate train`), "
        "a path relative to the vehicle file |",
        "| `on_range` | - | `count` | leaving the training envelope: `count` (reported in the result's "
        '`meta["surrogate_range"]`) or `raise` (`SurrogateRangeError` after the run) |',
        "",
    ]
)

_register(
    "surrogate",
    surrogate_from_dict,
    "the physics strut's table with a trained network in place of the hydraulic force law (docs/surrogate.md)",
    _REFERENCE,
)

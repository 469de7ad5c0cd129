"""The real-time functional model: K&C tables, lumped masses, Magic Formula (5.2, 6.x) tyres, compiled fixed-step loop.

:class:`RealtimeRun` (one prepared run: step, advance, outputs, state), ``simulate_rt`` (one
run to the end), ``simulate_batch`` (N variants in parallel, each bit-equal to its single run),
``run_paced`` (paced to the wall clock), ``reference_rt`` (variable-step SciPy reference); the
integration methods are the table :data:`INTEGRATORS`.

The names load on first use (the integrator table alone imports no compiled code).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_names
from .integrators import DEFAULT_METHOD, DEFAULT_STEP, INTEGRATORS, Integrator

#: the method names, for messages and command-line help
METHODS = tuple(INTEGRATORS)

__getattr__, __dir__ = lazy_names(
    __name__,
    {
        "simulate_batch": ".batch",
        "PacingStats": ".pacing",
        "run_paced": ".pacing",
        "reference_rt": ".reference",
        "RealtimeRun": ".run",
        "StepDivergedError": ".run",
        "prepare": ".run",
        "static_state": ".rest",
        "simulate_rt": ".simulate",
    },
    globals(),
)

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from .batch import simulate_batch as simulate_batch
    from .pacing import PacingStats as PacingStats, run_paced as run_paced
    from .reference import reference_rt as reference_rt
    from .rest import static_state as static_state
    from .run import RealtimeRun as RealtimeRun, StepDivergedError as StepDivergedError, prepare as prepare
    from .simulate import simulate_rt as simulate_rt


__all__ = [
    "RealtimeRun",
    "simulate_rt",
    "simulate_batch",
    "run_paced",
    "PacingStats",
    "reference_rt",
    "prepare",
    "static_state",
    "INTEGRATORS",
    "Integrator",
    "METHODS",
    "DEFAULT_METHOD",
    "DEFAULT_STEP",
    "StepDivergedError",
]

"""The input schedule both vehicle models follow: when the driver is sampled, how its commands
are held, how the comfort-bench posts are sampled.

* The driver is a digital controller sampled every
  :data:`~offhighway.maneuvers.setup.DRIVER_PERIOD` (10 ms) in both models, at the start of a
  step: every ``ctrl_every`` steps, exactly the period when the step divides it, else the nearest
  multiple of the step.  Its drive and brake torques are held (zero-order hold) until the next
  sample.
* The rack follows a **first-order hold** (:func:`rack_hold`): from where it is at the sample to
  the new command over one driver period, then holds -- a rack step would jerk the linkage.
* An external chassis load (a ballast set on and taken off, :mod:`.loads`) is sampled with the
  posts, as their fifth column.
* Post displacements (comfort bench) are sampled every :data:`POSTS_PERIOD` (or the step, if
  finer) for a fixed-step run, linear between samples (:func:`posts_into`), the same for every
  step so that a change of step changes the integration only; :func:`post_histories` samples them
  at given instants with a central-difference rate, for a model that needs them only there.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np
from numpy.typing import ArrayLike

from .._numba import NO_REFCOUNT, njit
from .._typing import FloatArray
from ..errors import InvalidValueError
from .setup import DRIVER_PERIOD

if TYPE_CHECKING:
    from ..road.posts import SweptSinePosts
    from .loads import LoadStep
    from .standard import Maneuver

#: sample period [s] of the comfort-bench post displacements of a fixed-step run
POSTS_PERIOD = 5e-4
#: the most steps one fixed-step run may take (1e8 steps of the real-time model: ~15 min of CPU)
MAX_STEPS = 10**8
#: the smallest step [s] a run may take (a nanosecond: far below any vehicle dynamics, far above
#: the subnormal numbers whose reciprocals overflow)
MIN_STEP = 1e-9
#: the longest run [s] (about four months of simulated time; a longer one means nothing for a
#: vehicle maneuver, and absurd values overflow the schedule's time arithmetic)
MAX_DURATION = 1e7
#: the wheels, in the order of every per-wheel array
WHEELS = ("fl", "fr", "rl", "rr")


@dataclass
class InputSchedule:
    """A maneuver's inputs for a fixed-step run, sampled once.

    ``step`` [s]; ``n_steps``; the driver sampled every ``ctrl_every`` steps at ``t_ctrl`` [s]
    with its speed targets ``v_target`` [m/s] and open-loop rack ``rack_open`` [m] there; outputs
    every ``out_every`` steps; ``posts`` [n, 5] the post displacements [m] under fl, fr, rl, rr and
    the external chassis load's vertical force [N] every ``posts_dt`` s (one row of zeros without
    posts or load)."""

    step: float
    n_steps: int
    ctrl_every: int
    out_every: int
    t_ctrl: np.ndarray
    v_target: np.ndarray
    rack_open: np.ndarray
    posts: np.ndarray
    posts_dt: float

    @property
    def ctrl_period(self) -> float:
        """The driver's sample period in this run [s]."""
        return self.ctrl_every * self.step


def sampled(fn_or_value: float | Callable[[float], float], times: FloatArray) -> FloatArray:
    """A number, or a callable of time, at ``times``."""
    if callable(fn_or_value):
        return np.array([float(fn_or_value(t)) for t in times])
    return np.full(np.shape(times), float(fn_or_value))


def output_every(output_period: float | None, step: float, default_output_period: float = 2e-3) -> int:
    """Steps between recorded outputs for ``output_period`` [s] at fixed ``step`` [s] (None:
    ``max(default_output_period, step)``).

    A period below the step is an :class:`~offhighway.errors.InvalidValueError` (the model has
    nothing to record between steps); a period that is not a whole number of steps is rounded to
    the nearest one, with an :class:`OutputPeriodWarning` stating the period used.
    """
    if output_period is None:
        return max(1, int(round(max(default_output_period, step) / step)))
    if isinstance(output_period, bool) or not (
        isinstance(output_period, numbers.Real) and math.isfinite(output_period) and output_period > 0
    ):
        raise InvalidValueError("<argument>", "output_period", output_period, "must be a positive number of seconds")
    if output_period < step * (1.0 - 1e-9):
        raise InvalidValueError(
            "<argument>",
            "output_period",
            output_period,
            f"is shorter than the step {step:g} s; the outputs can be recorded at most "
            f"once per step (give output_period >= {step:g} s)",
        )
    every = max(1, int(round(output_period / step)))
    if abs(every * step - output_period) > 1e-9 * output_period:
        import warnings

        warnings.warn(
            f"output_period {output_period:g} s is not a whole number of steps of {step:g} s; "
            f"recording every {every} steps = {every * step:g} s",
            OutputPeriodWarning,
            stacklevel=3,
        )
    return every


class OutputPeriodWarning(UserWarning):
    """The output period asked for was rounded to a whole number of steps."""


def input_schedule(
    maneuver: Maneuver,
    step: float,
    duration: float | None = None,
    output_period: float | None = None,
    default_output_period: float = 2e-3,
) -> InputSchedule:
    """Sample ``maneuver``'s inputs for a run with fixed ``step`` [s] over ``duration`` [s] (default
    the maneuver's), outputs every ``output_period`` s (default ``max(default_output_period,
    step)``)."""
    if isinstance(step, bool) or not (isinstance(step, numbers.Real) and step > 0 and math.isfinite(step)):
        raise InvalidValueError("<argument>", "step", step, "must be a positive number of seconds")
    if step < MIN_STEP:
        raise InvalidValueError("<argument>", "step", step, f"must be at least {MIN_STEP:g} s")
    try:
        T = float(maneuver.duration if duration is None else duration)
    except (TypeError, ValueError):
        T = math.nan
    if not (T > 0 and math.isfinite(T)):
        raise InvalidValueError("<argument>", "duration", duration, "must be a positive number of seconds")
    if T > MAX_DURATION:
        raise InvalidValueError("<argument>", "duration", duration, f"must be at most {MAX_DURATION:g} s")
    ratio = T / step
    n_steps = round(ratio) if math.isfinite(ratio) else MAX_STEPS + 1
    if not 1 <= n_steps <= MAX_STEPS:
        raise InvalidValueError(
            "<argument>",
            "step",
            step,
            f"a run of {T:g} s needs between 1 and {MAX_STEPS:.0e} steps of this size (it would take {T / step:.3g})",
        )
    ctrl_every = max(1, int(round(DRIVER_PERIOD / step)))
    out_every = output_every(output_period, step, default_output_period)
    n_ctrl = n_steps // ctrl_every + 2
    t_ctrl = np.arange(n_ctrl) * (ctrl_every * step)
    v_target = sampled(maneuver.speed, t_ctrl)
    rack_open = sampled(maneuver.steering, t_ctrl) if maneuver.steering is not None else np.zeros(n_ctrl)
    posts_dt = min(POSTS_PERIOD, step)
    load = getattr(maneuver, "load", None)
    if maneuver.posts is not None or load is not None:
        tp = np.arange(int(math.ceil(n_steps * step / posts_dt)) + 2) * posts_dt
        posts, _v = post_histories(maneuver.posts, tp, velocities=False)
        posts = np.column_stack([posts, load_history(load, tp)])
    else:
        posts = np.zeros((1, 5))
    return InputSchedule(float(step), n_steps, ctrl_every, out_every, t_ctrl, v_target, rack_open, posts, posts_dt)


@njit(cache=True)
def rack_hold(t: float, t0: float, previous: float, command: float, period: float) -> tuple[float, float]:
    """Rack travel [m] and its rate [m/s] at time ``t`` [s] of the first-order hold that left
    ``previous`` at the sample time ``t0`` for ``command``, reached one ``period`` later.  The
    rate is the hold's up to and including the period's end (a stage at the end of a step that
    ends on the next sample belongs to this period), zero after."""
    s = (t - t0) / period
    rate = (command - previous) / period
    if s > 1.0 + 1e-9:
        s = 1.0
        rate = 0.0
    elif s > 1.0:
        s = 1.0
    elif s < 0.0:
        s = 0.0
    return previous + s * (command - previous), rate


@njit(cache=True, **NO_REFCOUNT)
def posts_into(
    t: float, posts: FloatArray, posts_dt: float, out: FloatArray, i_disp: int, i_vel: int, i_load: int
) -> None:
    """Post displacements [m] and velocities [m/s] of fl, fr, rl, rr at ``t`` [s] into
    ``out[i_disp:i_disp+4]`` and ``out[i_vel:i_vel+4]``, the external chassis load [N] into
    ``out[i_load]``: ``posts`` sampled every ``posts_dt`` s, linear between samples, held after
    the last (a single row: no posts, nothing written)."""
    n_posts = posts.shape[0]
    if n_posts > 1:
        u = t / posts_dt
        i0 = int(u)
        if i0 >= n_posts - 1:
            for w in range(4):
                out[i_disp + w] = posts[n_posts - 1, w]
                out[i_vel + w] = 0.0
            out[i_load] = posts[n_posts - 1, 4]
        else:
            f = u - i0
            for w in range(4):
                out[i_disp + w] = posts[i0, w] + f * (posts[i0 + 1, w] - posts[i0, w])
                out[i_vel + w] = (posts[i0 + 1, w] - posts[i0, w]) / posts_dt
            out[i_load] = posts[i0, 4] + f * (posts[i0 + 1, 4] - posts[i0, 4])


def post_histories(
    posts: SweptSinePosts | None, times: ArrayLike, velocities: bool = True
) -> tuple[FloatArray, FloatArray]:
    """Post lift [m] and its rate [m/s] (central difference over +-10 us; zeros unless
    ``velocities``) under fl, fr, rl, rr at ``times`` [s], each (len(times), 4); zeros without
    posts."""
    times = np.asarray(times, dtype=float)
    z = np.zeros((len(times), 4))
    v = np.zeros((len(times), 4))
    if posts is None:
        return z, v
    d = 1e-5
    for i, w in enumerate(WHEELS):
        z[:, i] = np.asarray(posts.displacement(times, w), dtype=float) * np.ones_like(times)
        if velocities:
            v[:, i] = (
                (
                    np.asarray(posts.displacement(times + d, w), dtype=float)
                    - np.asarray(posts.displacement(times - d, w), dtype=float)
                )
                / (2 * d)
                * np.ones_like(times)
            )
    return z, v


def load_history(load: LoadStep | None, times: ArrayLike) -> FloatArray:
    """The external chassis load's vertical force [N] (inertial z, up +) at ``times`` [s]; zeros
    without one."""
    times = np.asarray(times, dtype=float)
    if load is None:
        return np.zeros(len(times))
    force: FloatArray = np.asarray(load.force(times), dtype=float) * np.ones_like(times)
    return force

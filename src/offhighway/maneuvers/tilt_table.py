"""The tilt-table test as data: a platform tilted quasi-statically under the standing vehicle.

The vehicle stands at rest on a plane platform, its parking brake holding, heading ``psi`` to
the platform's tilt axis (:func:`offhighway.road.tilt_plane`: ``z = tan(beta) (x sin psi + y cos
psi)`` in the vehicle's start frame; ``psi`` = 0 left side up, 90 deg nose up, 180 deg right side
up, 270 deg nose down).  The platform tilts by ``beta`` in small steps, each a static equilibrium
of the model (quasi-static: no dynamics between the steps), until there is none.  Two angles per
heading:

* **first lift-off** ``beta_lift``: the first wheel's load reaches zero (on this tractor the
  uphill wheel of the stiff, unsuspended rear axle); the vehicle stands on three wheels beyond;
* **static overturning angle** ``beta_tip``: the last uphill wheel unloads -- there is no static
  equilibrium beyond it (ISO 16231-2's static stability angle, computed on the model with its
  tyre deflections and suspension, where the standard's calculation takes the vehicle rigid:
  :func:`offhighway.vehicle.rigid_stability_angle`).

The platform's friction is raised (``mu`` = :data:`PLATFORM_MU` by default): a test platform's
stop bar keeps the downhill wheels from sliding, so the test measures tipping, not the tyres'
grip; a run with ``mu=1`` reports where the tractor would slide instead (``SlidingError``).  The
wheels are chocked (a holding torque of :data:`CHOCK_TORQUE`, the static brake law's capacity);
``brake_torque=`` the vehicle's parking brake instead, to find where it gives.

:class:`TiltTable` is what :func:`offhighway.maneuvers.standard` returns for ``"tilt-table"``;
:func:`offhighway.tilt.tilt_table` runs it on a model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Sequence

from ..errors import InvalidValueError

if TYPE_CHECKING:
    from ..vehicle.model import Vehicle

#: headings [deg] of the default test: both sides, the ends and the diagonals
DEFAULT_HEADINGS = (0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0)
#: the platform's friction scaling of the tyres' grip (a stop bar holds the downhill wheels)
PLATFORM_MU = 3.0
#: the tilt steps [deg] before the limits are refined by bisection
DEFAULT_STEP_DEG = 2.0
#: the angles' resolution [deg] of the bisection
DEFAULT_RESOLUTION_DEG = 0.02
#: largest tilt [deg] the test goes to (the platform's own limit; sloped roads stop short of 60 deg)
MAX_TILT_DEG = 59.0
#: the holding torque [N m, all wheels] of chocked wheels: nothing this tractor's weight can turn
CHOCK_TORQUE = 1.0e7


@dataclass(frozen=True)
class TiltTable:
    """One tilt-table test: ``headings`` [deg] in [0, 360), the tilt ``step`` and the limits'
    ``resolution`` [deg], the platform friction ``mu`` [-], the wheels' holding torque
    ``brake_torque`` [N m, all wheels; None: chocked, :data:`CHOCK_TORQUE`]."""

    headings: tuple[float, ...] = DEFAULT_HEADINGS
    step: float = DEFAULT_STEP_DEG
    resolution: float = DEFAULT_RESOLUTION_DEG
    mu: float = PLATFORM_MU
    brake_torque: float | None = None
    name: str = "tilt-table"
    description: str = field(default="")

    def __post_init__(self) -> None:
        src = "tilt-table"
        try:
            heads = tuple(float(h) for h in self.headings)
        except (TypeError, ValueError):
            raise InvalidValueError(src, "headings", self.headings, "a list of angles in degrees") from None
        if not heads:
            raise InvalidValueError(src, "headings", self.headings, "at least one heading")
        for h in heads:
            if not (math.isfinite(h) and 0.0 <= h < 360.0):
                raise InvalidValueError(src, "headings", h, "each heading a finite angle in [0, 360) deg")
        object.__setattr__(self, "headings", heads)
        for name, low, high in (("step", 0.1, 10.0), ("resolution", 1e-3, 1.0), ("mu", 0.1, 10.0)):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and low <= v <= high):
                raise InvalidValueError(src, name, v, f"a number from {low:g} to {high:g}")
        if self.brake_torque is not None and not (math.isfinite(self.brake_torque) and self.brake_torque > 0):
            raise InvalidValueError(src, "brake_torque", self.brake_torque, "a positive torque [N m] or None")
        if not self.description:
            object.__setattr__(
                self,
                "description",
                (
                    f"tilt table: the standing vehicle on a platform tilted in {self.step:g} deg steps at headings "
                    f"{', '.join(f'{h:g}' for h in heads)} deg, limits to {self.resolution:g} deg"
                ),
            )

    def holding_torque(self, vehicle: Vehicle) -> float:
        """The wheels' holding torque [N m, all wheels] on ``vehicle``."""
        return float(self.brake_torque if self.brake_torque is not None else CHOCK_TORQUE)

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "description": self.description,
            "headings_deg": list(self.headings),
            "step_deg": self.step,
            "resolution_deg": self.resolution,
            "platform_mu": self.mu,
            "brake_torque_n_m": self.brake_torque,
            "max_tilt_deg": MAX_TILT_DEG,
        }


def tilt_table(
    vehicle: Vehicle | None = None,
    headings: float | Sequence[float] = DEFAULT_HEADINGS,
    step: float = DEFAULT_STEP_DEG,
    resolution: float = DEFAULT_RESOLUTION_DEG,
    mu: float = PLATFORM_MU,
    brake_torque: float | None = None,
    **unknown: object,
) -> TiltTable:
    """The builder :func:`offhighway.maneuvers.standard` calls for ``"tilt-table"``."""
    if unknown:
        raise InvalidValueError(
            "tilt-table", "overrides", sorted(unknown), "known: headings, step, resolution, mu, brake_torque"
        )
    if isinstance(headings, (int, float)):
        headings = (headings,)
    return TiltTable(headings=tuple(headings), step=step, resolution=resolution, mu=mu, brake_torque=brake_torque)

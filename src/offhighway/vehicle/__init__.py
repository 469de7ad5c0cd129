"""Vehicle description: file schema, loading and validation, static equilibrium, the rigid
static stability angle (:mod:`offhighway.vehicle.stability_angle`), masses added to the sprung body
(:mod:`offhighway.vehicle.masses`), variants and saving (:mod:`offhighway.vehicle.variants`)."""

from typing import TYPE_CHECKING

from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "Equilibrium": ".equilibrium",
    "equilibrium": ".equilibrium",
    "default_vehicle_path": ".loader",
    "load_vehicle": ".loader",
    "vehicle_from_dict": ".model",
    "StabilityAngle": ".stability_angle",
    "rigid_stability_angle": ".stability_angle",
    "rigid_stability_angles": ".stability_angle",
    "AddedMass": ".masses",
    "combined_body": ".masses",
    "Body": ".model",
    "Damper": ".model",
    "Drive": ".model",
    "FrontSuspension": ".model",
    "Spring": ".model",
    "Steering": ".model",
    "Vehicle": ".model",
}
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals())

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from .equilibrium import Equilibrium as Equilibrium, equilibrium as equilibrium
    from .loader import default_vehicle_path as default_vehicle_path, load_vehicle as load_vehicle
    from .masses import AddedMass as AddedMass, combined_body as combined_body
    from .model import (
        Body as Body,
        Damper as Damper,
        Drive as Drive,
        FrontSuspension as FrontSuspension,
        Spring as Spring,
        Steering as Steering,
        Vehicle as Vehicle,
        vehicle_from_dict as vehicle_from_dict,
    )
    from .stability_angle import (
        StabilityAngle as StabilityAngle,
        rigid_stability_angle as rigid_stability_angle,
        rigid_stability_angles as rigid_stability_angles,
    )


__all__ = [
    "Vehicle",
    "Body",
    "Spring",
    "Damper",
    "FrontSuspension",
    "Steering",
    "Drive",
    "load_vehicle",
    "vehicle_from_dict",
    "default_vehicle_path",
    "equilibrium",
    "Equilibrium",
    "rigid_stability_angle",
    "rigid_stability_angles",
    "StabilityAngle",
    "AddedMass",
    "combined_body",
]

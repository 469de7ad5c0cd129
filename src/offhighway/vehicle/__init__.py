"""Vehicle description: file schema, loading and validation, static equilibrium, the rigid
static stability angle (:mod:`offhighway.vehicle.stability_angle`), masses added to the sprung body
(:mod:`offhighway.vehicle.masses`), variants and saving (:mod:`offhighway.vehicle.variants`)."""
from .equilibrium import Equilibrium, equilibrium
from .loader import default_vehicle_path, load_vehicle, vehicle_from_dict
from .stability_angle import StabilityAngle, rigid_stability_angle, rigid_stability_angles
from .masses import AddedMass, combined_body
from .model import Body, Damper, Drive, FrontSuspension, Spring, Steering, Vehicle

__all__ = ["Vehicle", "Body", "Spring", "Damper", "FrontSuspension", "Steering", "Drive",
           "load_vehicle", "vehicle_from_dict", "default_vehicle_path", "equilibrium", "Equilibrium",
           "rigid_stability_angle", "rigid_stability_angles", "StabilityAngle", "AddedMass", "combined_body"]

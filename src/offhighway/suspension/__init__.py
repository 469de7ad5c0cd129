"""Suspension types, shared by the vehicle file, the kinematics bench and the multibody model:
one template class per type (hardpoints, geometry checks, body CoGs, the closed kinematic loop),
looked up by ``front_suspension.type`` in :data:`TEMPLATES`.  See :mod:`.templates`."""
from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "TEMPLATES": ".templates", "DoubleWishbone": ".templates", "McPherson": ".templates",
    "SuspensionTemplate": ".templates", "template_class": ".templates", "template_for": ".templates",
}
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals())

__all__ = ["TEMPLATES", "DoubleWishbone", "McPherson", "SuspensionTemplate", "template_class", "template_for"]

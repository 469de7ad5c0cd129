"""Suspension types, shared by the vehicle file, the kinematics bench and the multibody model:
one template class per type (hardpoints, geometry checks, body CoGs, the closed kinematic loop),
looked up by ``front_suspension.type`` in :data:`TEMPLATES`.  See :mod:`.templates`."""
from .templates import TEMPLATES, DoubleWishbone, McPherson, SuspensionTemplate, template_class, template_for

__all__ = ["TEMPLATES", "DoubleWishbone", "McPherson", "SuspensionTemplate", "template_class", "template_for"]

"""Suspension types, shared by the vehicle file, the kinematics bench and the multibody model:
one template class per type (hardpoints, geometry checks, body CoGs, the closed kinematic loop),
looked up by ``front_suspension.type`` in :data:`TEMPLATES`.  See :mod:`.templates`."""

from typing import TYPE_CHECKING

from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "TEMPLATES": ".templates",
    "DoubleWishbone": ".templates",
    "McPherson": ".templates",
    "SuspensionTemplate": ".templates",
    "template_class": ".templates",
    "template_for": ".templates",
}
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals())

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from .templates import (
        DoubleWishbone as DoubleWishbone,
        McPherson as McPherson,
        SuspensionTemplate as SuspensionTemplate,
        TEMPLATES as TEMPLATES,
        template_class as template_class,
        template_for as template_for,
    )


__all__ = ["TEMPLATES", "DoubleWishbone", "McPherson", "SuspensionTemplate", "template_class", "template_for"]

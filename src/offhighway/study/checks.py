"""Checks of a study against its base vehicle, before any trial runs: every variable names a
key the vehicle file has (and accepts the bounds' values), every scenario builds, every metric
reads channels the model returns.  Each failure is a typed error naming the study file's field."""

from __future__ import annotations

from ..channels import has_strut, standard_channels
from ..errors import InputError, InvalidValueError
from .design import base_value, design_changes
from .spec import StudySpec


def check_spec(spec: StudySpec, ctx) -> None:
    """Raise :class:`~offhighway.errors.InputError` for the first problem found."""
    base = ctx.base
    for i, var in enumerate(spec.variables):
        try:
            value = base_value(base, var, source=spec.source)
        except InvalidValueError as exc:
            raise InvalidValueError(spec.source, f"variables[{i}].path", var.path, exc.reason) from None
        if var.component is None and (isinstance(value, (dict, list)) or isinstance(value, bool)):
            raise InvalidValueError(
                spec.source,
                f"variables[{i}].path",
                var.path,
                "names a table or a vector; give a scalar key (a vector component as .x/.y/.z)",
            )
    for i, var in enumerate(spec.variables):
        picks = (
            (("low", var.low), ("high", var.high))
            if var.choices is None
            else tuple((f"choices[{j}]", c) for j, c in enumerate(var.choices))
        )
        for label, value in picks:
            try:
                ctx.vehicle(
                    design_changes(base, spec.variables, {var.name: value}, source=spec.source), spec.load_cases[0]
                )
            except (InputError, ValueError, TypeError) as exc:
                raise InvalidValueError(
                    spec.source, f"variables[{i}].{label}", value, f"the vehicle does not accept it: {exc}"
                ) from None
    channels = set(standard_channels(strut=has_strut(base)))
    for kind, crits in (("objectives", spec.objectives), ("constraints", spec.constraints)):
        for i, crit in enumerate(crits):
            crit.metric.check_channels(channels, spec.source, f"{kind}[{i}].metric")
    for lc in spec.load_cases:
        for j, sc in enumerate(spec.scenarios):
            try:
                ctx.maneuver(lc, sc)
            except (InputError, ValueError, TypeError) as exc:
                raise InvalidValueError(spec.source, f"scenarios[{j}]", sc.maneuver, str(exc)) from None
    for i, lc in enumerate(spec.load_cases):
        try:
            ctx.load_case_vehicle(lc)
        except InputError as exc:
            raise InvalidValueError(spec.source, f"load_cases[{i}]", lc.name, str(exc)) from None

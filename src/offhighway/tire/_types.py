"""Type names of the tyre package's annotations: the shared array alias, and a coefficient set."""

from __future__ import annotations

from collections.abc import Mapping

from .._typing import FloatArray as FloatArray

#: a coefficient mapping, name -> SI value (:attr:`offhighway.tire.Tire.params`)
Coefficients = Mapping[str, float]

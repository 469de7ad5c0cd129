"""Type names of the tyre package's annotations."""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

#: a float64 array (in the SI unit of the quantity it holds)
FloatArray = NDArray[np.float64]
#: a coefficient mapping, name -> SI value (:attr:`offhighway.tire.Tire.params`)
Coefficients = Mapping[str, float]

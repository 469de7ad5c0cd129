"""Type aliases the package's annotations share (for the type checker; no runtime role).

``FloatArray``: a NumPy array of float64 (SI values, time bases, packed parameters);
``IntArray``: a NumPy array of the platform's default integer (indices).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int_]

"""The array types of the package's annotations (one definition each)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

#: float64 arrays: points (N, 2), segments, samples, coefficients
FloatArray = NDArray[np.float64]
#: int64 arrays: indices, counts
IntArray = NDArray[np.int64]
#: bool arrays: masks
BoolArray = NDArray[np.bool_]

__all__ = ["BoolArray", "FloatArray", "IntArray"]

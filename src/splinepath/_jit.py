"""The numba decorator every compiled kernel uses, and its cache policy."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba

_F = TypeVar("_F", bound=Callable[..., Any])


def jit(fn: _F) -> _F:
    """Compile ``fn`` with numba: nopython mode, machine code cached on disk
    (``__pycache__`` beside the source, or ``NUMBA_CACHE_DIR``), and numpy's
    floating-point rules (division by zero gives inf, not an exception)."""
    return cast(_F, numba.njit(cache=True, nogil=True, error_model="numpy")(fn))


def jit_inline(fn: _F) -> _F:
    """As :func:`jit`, and inlined into its callers at numba's IR level (for small per-item
    kernels called in hot loops with many array arguments, whose call overhead dominates)."""
    return cast(_F, numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")(fn))

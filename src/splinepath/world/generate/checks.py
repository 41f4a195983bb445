"""Parameter checks of the world generators: seeds, sizes, shares, counts and the clearance.

Each check returns the value as a plain ``float`` or ``int`` and raises a
:class:`~splinepath.errors.ScenarioError` naming the parameter otherwise.
"""

from __future__ import annotations

import math
from typing import Any, TypeGuard

import numpy as np

from ...errors import ScenarioError

#: what a generator takes as ``seed``: a whole number >= 0, or a numpy Generator used as it is
Seed = int | np.random.Generator

__all__ = [
    "Seed",
    "check_clearance",
    "check_count",
    "check_fraction",
    "check_positive",
    "check_share",
    "check_size",
    "make_rng",
    "seed_label",
]


def _is_real(value: Any) -> bool:
    """A real number (Python or numpy), not a bool."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def _is_whole(value: Any) -> TypeGuard[int | np.integer[Any]]:
    """A whole number (Python or numpy), not a bool."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def make_rng(seed: Seed) -> np.random.Generator:
    """The Generator every random choice of one world goes through.

    Parameters
    ----------
    seed : int or numpy.random.Generator
        A whole number >= 0 (``numpy.random.default_rng(seed)``), or a Generator, taken as it is.

    Returns
    -------
    numpy.random.Generator
    """
    if isinstance(seed, np.random.Generator):
        return seed
    if not _is_whole(seed) or seed < 0:
        raise ScenarioError(f"seed must be a whole number >= 0 or a numpy Generator, got {seed!r}")
    return np.random.default_rng(int(seed))


def seed_label(seed: Seed) -> str:
    """How a scenario's name and description show ``seed``: the number, or ``Generator``."""
    return "Generator" if isinstance(seed, np.random.Generator) else str(int(seed))


def check_positive(value: Any, what: str) -> float:
    """``value`` as a float, a finite number > 0."""
    if not _is_real(value) or not math.isfinite(float(value)) or float(value) <= 0:
        raise ScenarioError(f"{what} must be a finite number > 0, got {value!r}")
    return float(value)


def check_share(value: Any, what: str, *, upper: float, of: str) -> float:
    """``value`` as a float, a finite number > 0 and at most ``upper``: a fraction of ``of``."""
    share = check_positive(value, what)
    if share > upper:
        raise ScenarioError(f"{what} must be at most {upper} (a fraction of {of}), got {share}")
    return share


def check_size(value: Any) -> float:
    """The side of the square domain, in metres: a number in [1e-6, 1e6]."""
    size = check_positive(value, "size")
    if not 1e-6 <= size <= 1e6:
        raise ScenarioError(f"size must be between 1e-6 and 1e6 metres, got {size:g}")
    return size


def check_fraction(value: Any, what: str, *, upper: float = 1.0) -> float:
    """``value`` as a float, a number in ``[0, upper]``."""
    if not _is_real(value) or not (0.0 <= float(value) <= upper):
        raise ScenarioError(f"{what} must be a number in [0, {upper}], got {value!r}")
    return float(value)


def check_count(value: Any, what: str, *, at_least: int = 1) -> int:
    """``value`` as an int, a whole number >= ``at_least``."""
    if not _is_whole(value) or value < at_least:
        raise ScenarioError(f"{what} must be a whole number >= {at_least}, got {value!r}")
    return int(value)


def check_clearance(value: Any, size: float) -> float:
    """The robot radius, in metres: a finite number >= 0 and below a tenth of ``size``."""
    if not _is_real(value) or not math.isfinite(float(value)) or float(value) < 0:
        raise ScenarioError(f"clearance must be a finite number >= 0, got {value!r}")
    if float(value) >= 0.1 * size:
        raise ScenarioError(f"clearance {value} is too large for a world of size {size} (keep it below {0.1 * size:g})")
    return float(value)

"""Argument checks at the library's edge: one sentence for every bad input.

:func:`as_seed` and :func:`as_clearance` normalize what :func:`splinepath.plan`
is given (numpy scalars are accepted where numbers are meant; bools, strings
and arrays are not); :func:`require_settings` checks the fields of a settings
dataclass; :func:`check_precision` refuses worlds whose coordinates leave too
little floating-point resolution for their size. Nothing here knows a
:class:`~splinepath.world.scenario.Scenario` (it checks the fields one is made of).

Errors about a value are :class:`~splinepath.errors.SettingsError` (or
:class:`~splinepath.errors.PrecisionError`), both ``ValueError``; errors about
a type are :class:`~splinepath.errors.InputTypeError`, a ``TypeError``.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import os
from collections.abc import Iterable, Mapping

import numpy as np

from ..errors import InputTypeError, PrecisionError, SettingsError, SplinepathError

#: Seeds are whole numbers in [0, 2**63).
SEED_LIMIT = 2**63

#: The spacing of floats at the largest coordinate (``|c| * 2**-52``) may be at
#: most this fraction of the domain's diagonal: the certificate and the
#: checkers resolve about 1e-9 of the diagonal.
RESOLUTION = 1e-9

#: The domain's diagonal must lie in this range, metres (a micrometre to a
#: million kilometres): outside it squared distances and the planner's
#: relative tolerances lose their meaning.
DIAGONAL_RANGE = (1e-6, 1e12)


def type_name(value: object) -> str:
    """The name of ``value``'s type, for messages."""
    return type(value).__name__


def is_integer(value: object) -> bool:
    """True for Python and numpy integers, never for bools."""
    return isinstance(value, (numbers.Integral, np.integer)) and not isinstance(value, (bool, np.bool_))


def is_real(value: object) -> bool:
    """True for Python and numpy real scalars (ints and floats), never for bools or 0-d arrays."""
    if isinstance(value, (bool, np.bool_)):
        return False
    return isinstance(value, (numbers.Real, np.integer, np.floating))


def as_seed(seed: object) -> int | None:
    """``seed`` as a Python int in [0, 2**63), or None.

    Raises
    ------
    InputTypeError
        ``seed`` is not a whole number (a bool, float or str).
    SettingsError
        ``seed`` is negative or too large.
    """
    if seed is None:
        return None
    if not is_integer(seed):
        raise InputTypeError(
            f"seed must be a whole number >= 0 (an int), got {seed!r} of type {type_name(seed)}"
        )
    value: int = int(seed)  # type: ignore[call-overload]
    if not 0 <= value < SEED_LIMIT:
        raise SettingsError(f"seed must be a whole number >= 0 and < 2**63, got {value}")
    return value


def as_clearance(clearance: object) -> float:
    """``clearance`` as a finite Python float >= 0, metres.

    Raises
    ------
    InputTypeError
        ``clearance`` is not a real number (a str, None, an array, a bool).
    SettingsError
        ``clearance`` is negative, NaN or infinite.
    """
    if not is_real(clearance):
        raise InputTypeError(
            f"clearance must be a number of metres >= 0, got {clearance!r} of type {type_name(clearance)}"
        )
    try:
        value = float(clearance)  # type: ignore[arg-type]
    except OverflowError:
        value = math.inf
    if not math.isfinite(value) or value < 0:
        raise SettingsError(f"clearance must be a finite number of metres >= 0, got {clearance!r}")
    return value


def short_repr(value: object, limit: int = 60) -> str:
    """``repr(value)``, cut to ``limit`` characters, for messages."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


# -- scenario fields -------------------------------------------------------------
def check_scenario_fields(domain: object, start: object, goal: object, obstacles: object) -> None:
    """Refuse, with a sentence, fields of a :class:`~splinepath.world.scenario.Scenario` of the wrong shape.

    For direct construction (``Scenario(name, domain, start, goal,
    obstacles)``): ``domain`` 4 numbers, ``start`` and ``goal`` 2 numbers each
    (numpy scalars fine, bools and strings not), ``obstacles`` a sequence
    (each obstacle is checked by :func:`splinepath.world.shapes.as_obstacle`).

    Raises
    ------
    ScenarioError
        A field has the wrong number of values.
    InputTypeError
        A field is not a sequence of numbers, or an obstacle is a plain container.
    """
    from ..errors import ScenarioError

    for what, value, count in (("domain", domain, 4), ("start", start, 2), ("goal", goal, 2)):
        if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, Iterable):
            raise InputTypeError(
                f"{what} must be {count} numbers, got {short_repr(value)} of type {type_name(value)}"
            )
        values = list(value)
        if len(values) != count:
            raise ScenarioError(f"{what} must have {count} numbers, got {len(values)}: {short_repr(values)}")
        for v in values:
            if not is_real(v):
                raise InputTypeError(f"{what} must hold numbers, got {v!r} of type {type_name(v)}")
    if isinstance(obstacles, (str, bytes, Mapping)) or not isinstance(obstacles, Iterable):
        raise InputTypeError(f"obstacles must be a sequence of obstacles, got {short_repr(obstacles)}")


# -- settings dataclasses --------------------------------------------------------
def require_settings(
    settings: object,
    *,
    positive: tuple[str, ...] = (),
    non_negative: tuple[str, ...] = (),
    at_least_two: tuple[str, ...] = (),
) -> None:
    """Check the fields of a frozen settings dataclass; raise a sentence naming the first bad one.

    Every field annotated ``int`` must hold a whole number (numpy integers are
    turned into Python ints in place; ``1.5`` and bools are refused); fields
    annotated ``float`` take any real number (turned into a Python float);
    ``... | None`` fields may be None. Then the names in ``positive``,
    ``non_negative`` and ``at_least_two`` must be finite and in range, and
    ``rrt_time_limit`` (when present and not None) > 0.

    Raises
    ------
    InputTypeError
        A field of the wrong type.
    SettingsError
        A field out of its range.
    """
    if dataclasses.is_dataclass(settings):
        for f in dataclasses.fields(settings):
            _check_field_type(settings, f.name, str(f.type))
    for names, low, strict in ((positive, 0.0, True), (non_negative, 0.0, False), (at_least_two, 2.0, False)):
        for name in names:
            value = getattr(settings, name)
            if value is None:
                continue
            if not is_real(value) or not math.isfinite(value) or value < low or (strict and value == low):
                what = f"> {low:g}" if strict else f">= {low:g}"
                raise SettingsError(f"setting {name} must be a finite number {what}, got {value!r}")
    limit = getattr(settings, "rrt_time_limit", None)
    if limit is not None and not (is_real(limit) and limit > 0):
        raise SettingsError(f"setting rrt_time_limit must be > 0 seconds or None, got {limit!r}")


def _check_field_type(settings: object, name: str, annotation: str) -> None:
    value = getattr(settings, name)
    kinds = {part.strip() for part in annotation.split("|")}
    if value is None and "None" in kinds:
        return
    if "int" in kinds and "float" not in kinds:
        if not is_integer(value):
            raise InputTypeError(
                f"setting {name} must be a whole number, got {value!r} of type {type_name(value)}"
            )
        object.__setattr__(settings, name, int(value))
    elif "float" in kinds:
        if not is_real(value):
            raise InputTypeError(
                f"setting {name} must be a number, got {value!r} of type {type_name(value)}"
            )
        try:
            object.__setattr__(settings, name, float(value))
        except OverflowError:
            raise SettingsError(f"setting {name} is too large for a float") from None


# -- precision -------------------------------------------------------------------
def check_precision(
    domain: Iterable[float], points: Iterable[Iterable[float]] = ()
) -> None:
    """Refuse a world whose coordinates leave too little resolution for its size.

    The rule: the domain's diagonal ``D`` lies in :data:`DIAGONAL_RANGE`, and
    the spacing of floats at the largest coordinate magnitude ``M`` (over the
    domain and ``points``) is at most :data:`RESOLUTION` of it:
    ``M * 2**-52 <= 1e-9 * D``, i.e. ``M <= 4.5e6 * D`` (a 1 m domain may lie
    up to 4 500 km from the origin; a 1 km one up to 4.5 million km).

    Parameters
    ----------
    domain : (xmin, ymin, xmax, ymax), metres
    points : iterable of (x, y), or an (N, 2) array, metres
        Start, goal, obstacle corners: every coordinate the planner computes with.

    Raises
    ------
    PrecisionError
    """
    xmin, ymin, xmax, ymax = (float(v) for v in domain)
    width, height = xmax - xmin, ymax - ymin
    diag = math.hypot(width, height) if math.isfinite(width) and math.isfinite(height) else math.inf
    low, high = DIAGONAL_RANGE
    if not low <= diag <= high:
        raise PrecisionError(
            f"the domain {[xmin, ymin, xmax, ymax]} has a diagonal of {diag:.3g} m; splinepath works with "
            f"domains from {low:g} m to {high:g} m across: rescale the units"
        )
    coords = [abs(xmin), abs(ymin), abs(xmax), abs(ymax)]
    if isinstance(points, np.ndarray):  # (N, 2) in one numpy call
        coords.append(float(np.abs(points).max(initial=0.0)))
    else:
        for p in points:
            coords.extend(abs(float(v)) for v in p)
    largest = max(coords)
    spacing = largest * 2.0**-52
    if spacing > RESOLUTION * diag:
        raise PrecisionError(
            f"coordinates as large as {largest:.6g} leave a floating-point resolution of {spacing:.3g} m, "
            f"too coarse for a domain {diag:.3g} m across (need {RESOLUTION:g} of it): "
            "shift the coordinates so that the domain lies near the origin"
        )


def read_text(path: str | os.PathLike[str], what: str, error: type[SplinepathError]) -> str:
    """The text of the file ``path`` (a ``what``: "mesh file", ...), or ``error`` in one sentence
    when it cannot be read or is not text."""
    name = os.fspath(path)
    try:
        with open(name, encoding="utf-8") as f:
            return f.read()
    except OSError as exc:
        raise error(f"cannot read {what} {name}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise error(f"{what} {name} is not text") from None

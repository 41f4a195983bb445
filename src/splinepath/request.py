"""What a plan is asked to do, checked once at the library's edge.

:func:`validate_plan_args` normalizes and checks what :func:`splinepath.plan`
is given (numpy scalars are accepted where numbers are meant; bools, strings
and arrays are not). Errors about a value are
:class:`~splinepath.errors.SettingsError` (or
:class:`~splinepath.errors.PrecisionError`), both ``ValueError``; errors about
a type are :class:`~splinepath.errors.InputTypeError`, a ``TypeError``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from .errors import InputTypeError
from .world.scenario import Scenario
from .world.validation import as_clearance, as_seed, short_repr, type_name

def as_name(value: object, what: str) -> str:
    """``value`` if it is a str, else an InputTypeError naming ``what``."""
    if not isinstance(value, str):
        raise InputTypeError(f"{what} must be a str, got {value!r} of type {type_name(value)}")
    return value


def normalize_settings(settings: Mapping[str, Any]) -> dict[str, Any]:
    """The keyword settings with numpy scalars turned into Python numbers.

    Range and type checks happen in the settings dataclasses
    (:func:`require_settings`), which name the setting.
    """
    out: dict[str, Any] = {}
    for name, value in settings.items():
        if isinstance(value, np.generic) and not isinstance(value, np.bool_):
            value = value.item()
        out[name] = value
    return out


def validate_plan_args(
    scenario: Scenario,
    method: object,
    seed: object,
    clearance: object,
    clearance_shape: object,
    settings: Mapping[str, Any],
    *,
    obstacles_checked: bool = False,
) -> tuple[Scenario, str, int | None, float, str, dict[str, Any]]:
    """Check and normalize the arguments of :func:`splinepath.plan`.

    ``obstacles_checked``: the scenario's obstacles already passed the precision
    check in its domain (a prepared world's, planned before), so only the domain
    and the ends are checked again (the obstacles cost ~25 ms at 10 000).

    Returns
    -------
    scenario : Scenario
    method : str
    seed : int or None
    clearance : float, metres
    clearance_shape : str
    settings : dict of str to Python numbers

    Raises
    ------
    InputTypeError
        An argument of the wrong type (a dict or path as the scenario, a
        float seed, a str clearance, ...).
    SettingsError
        A seed or clearance out of its range.
    PrecisionError
        The scenario's coordinates are too large for its size (or its size
        lies outside :data:`DIAGONAL_RANGE`).
    """
    checked = (
        scenario,
        as_name(method, "method"),
        as_seed(seed),
        as_clearance(clearance),
        as_name(clearance_shape, "clearance_shape"),
        normalize_settings(settings),
    )
    scenario.check_precision(obstacles=not obstacles_checked)
    return checked


def require_scenario(scenario: object) -> None:
    """An InputTypeError with a hint unless ``scenario`` is a :class:`Scenario`."""
    if not isinstance(scenario, Scenario):
        hint = (
            "build one with Scenario.from_dict(mapping)" if isinstance(scenario, Mapping)
            else "load one with load_scenario(path or bundled name) or Scenario.from_dict(mapping)"
        )
        raise InputTypeError(f"plan() needs a Scenario, got {type_name(scenario)} {short_repr(scenario)}: {hint}")

"""Drawn worlds and the redraw loop every family ends with.

A family's ``draw(rng)`` returns a :class:`Draft`; :func:`finish` draws from
one Generator until a draft's start and goal are valid (and proven connected,
see :mod:`~splinepath.world.generate.connectivity`), at most
:data:`MAX_ATTEMPTS` times, and makes it a :class:`~splinepath.world.scenario.Scenario`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from ...errors import ScenarioError
from ..scenario import Scenario
from ..shapes import Shape
from .builders import FloatArray, box_point_distance
from .checks import Seed, make_rng, seed_label
from .connectivity import CONNECTIVITY_LIMIT, ends_clear, prove_connected

#: draws of one world before a generator gives up on connecting start and goal
MAX_ATTEMPTS = 10

__all__ = ["MAX_ATTEMPTS", "Draft", "Drawer", "clear_of_ends", "corner_ends", "finish"]


@dataclass(frozen=True)
class Draft:
    """One drawn world before it becomes a Scenario."""

    obstacles: list[Shape]
    start: tuple[float, float]
    goal: tuple[float, float]


class Drawer(Protocol):
    """A family's drawing of one world from the Generator it is given."""

    def __call__(self, rng: np.random.Generator) -> Draft: ...


def finish(
    kind: str,
    seed: Seed,
    params: dict[str, Any],
    draw: Drawer,
    *,
    size: float,
    clearance: float,
    connected: bool,
) -> Scenario:
    """Draw until start and goal are valid (and connected), at most MAX_ATTEMPTS times.

    Parameters
    ----------
    kind : str
        The family, for the scenario's name and description.
    seed : int or numpy.random.Generator
    params : dict
        The family's own parameters, shown in the description in this order.
    draw : Drawer
    size : float, metres
        Side of the square domain ``[0, size]^2``.
    clearance : float, metres
    connected : bool
        Require start and goal proven connected.

    Returns
    -------
    Scenario

    Raises
    ------
    ScenarioError
        No valid world within :data:`MAX_ATTEMPTS` draws.
    """
    rng = make_rng(seed)
    label = ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in params.items())
    domain = (0.0, 0.0, size, size)
    why = "start or goal not valid"
    for attempt in range(MAX_ATTEMPTS):
        d = draw(rng)
        if not ends_clear(d.obstacles, size, np.array([d.start, d.goal]), clearance):
            why = f"start or goal within the clearance {clearance:g} of an obstacle or the border"
            continue
        if not connected:
            note = "connectivity not required"
        else:
            verdict = prove_connected(domain, d.start, d.goal, d.obstacles, clearance)
            if verdict is None:
                why = f"connection not proven by the grid test, and over {CONNECTIVITY_LIMIT} obstacles for the exact one"
                continue
            if not verdict:
                why = "start and goal not connected"
                continue
            note = "start and goal connected"
        redraw = f", draw {attempt + 1}" if attempt else ""
        description = (
            f"{kind}(seed={seed_label(seed)}, size={size:g}, {label}, clearance={clearance:g}{redraw}): "
            f"{len(d.obstacles)} obstacles; {note}"
        )
        name = f"{kind}-seed{seed_label(seed)}"
        return Scenario(domain, d.start, d.goal, tuple(d.obstacles), name=name, description=description)
    raise ScenarioError(
        f"{kind}: no valid world in {MAX_ATTEMPTS} draws from seed {seed_label(seed)} ({why}); "
        "lower the density or the clearance"
    )


def clear_of_ends(
    bounds: FloatArray, start: Sequence[float], goal: Sequence[float], clearance: float, size: float
) -> NDArray[np.bool_]:
    """Mask of the boxes ``bounds`` (M, 4) farther than ``clearance + 0.02 size`` from both start and goal."""
    keep = clearance + 0.02 * size
    out: NDArray[np.bool_] = (box_point_distance(bounds, start) > keep) & (box_point_distance(bounds, goal) > keep)
    return out


def corner_ends(rng: np.random.Generator, size: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Start near the lower-left corner, goal near the upper-right one."""
    s = size * (0.04 + 0.03 * rng.random(2))
    g = size * (0.96 - 0.03 * rng.random(2))
    return (float(s[0]), float(s[1])), (float(g[0]), float(g[1]))

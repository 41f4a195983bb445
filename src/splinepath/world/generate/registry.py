"""The registry of world families and :func:`generate`, the entry point that looks a family up in it."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ...errors import ScenarioError
from ..scenario import Scenario
from .checks import Seed
from .forests import forest
from .mazes import maze
from .offices import office
from .paper import balls_and_walls, branching_corridors, narrow_tunnels

__all__ = ["GENERATORS", "generate"]

#: kind -> generator function (all take ``seed``, ``size``, ``n``, ``clearance``, ``connected``)
GENERATORS: dict[str, Callable[..., Scenario]] = {
    "balls_and_walls": balls_and_walls,
    "narrow_tunnels": narrow_tunnels,
    "branching_corridors": branching_corridors,
    "forest": forest,
    "maze": maze,
    "office": office,
}


def generate(kind: str, *, seed: Seed, size: float | None = None, n: int | None = None, **params: Any) -> Scenario:
    """A world of family ``kind`` from ``seed``: the same seed gives the same scenario.

    Parameters
    ----------
    kind : str
        One of :data:`GENERATORS` (``-`` may stand for ``_``).
    seed : int or numpy.random.Generator
    size : float, metres, optional
        Side of the square domain; the family's default when None.
    n : int, optional
        The family's count (obstacles, walls, segments, cells a side or rooms).
    **params
        Further keywords of the family's function (``clearance``,
        ``connected``, ``coverage``, ...).

    Raises
    ------
    ScenarioError
        Unknown kind or parameter, a value out of range, or no valid world
        within :data:`MAX_ATTEMPTS` draws.
    """
    import inspect

    key = str(kind).replace("-", "_")
    fn = GENERATORS.get(key)
    if fn is None:
        raise ScenarioError(f"unknown generator {kind!r}; choose one of {', '.join(GENERATORS)}")
    if size is not None:
        params["size"] = size
    if n is not None:
        params["n"] = n
    accepted = set(inspect.signature(fn).parameters)
    unknown = sorted(set(params) - accepted)
    if unknown:
        raise ScenarioError(
            f"{key} has no parameter {', '.join(map(repr, unknown))}; "
            f"it takes {', '.join(sorted(accepted - {'seed'}))}"
        )
    return fn(seed=seed, **params)

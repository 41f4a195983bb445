"""Obstacle shapes, one module each; scenario files name them by ``"type"``.

=============  ==============================================  ==========================
type           fields                                          class
=============  ==============================================  ==========================
rectangle      ``bounds [x0, y0, x1, y1]``                     :class:`Rectangle`
circle         ``center [x, y]``, ``radius r``                 :class:`Circle`
polygon        ``vertices [[x, y], ...]``, optional ``holes``  :class:`Polygon`
=============  ==============================================  ==========================

A new kind is one module with a frozen dataclass that follows
:class:`~splinepath.world.shapes.base.Shape`, added to :data:`KINDS`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ...errors import InputTypeError, ScenarioError
from .base import PrimitiveSink, Shape, ShapeReader
from .circle import Circle
from .polygon import Polygon
from .rectangle import Rectangle

#: scenario-file ``"type"`` -> shape class
KINDS: dict[str, type[ShapeReader]] = {cls.kind: cls for cls in (Rectangle, Circle, Polygon)}


def obstacle_from_dict(data: Any, index: int) -> Shape:
    """Build obstacle ``index`` from its JSON/YAML mapping; errors name the index and kind."""
    if not isinstance(data, Mapping):
        raise InputTypeError(
            f"obstacle {index} must be a shape (Rectangle, Circle, Polygon) or a mapping with a 'type', got {data!r}"
        )
    kind = data.get("type", "rectangle")
    cls = KINDS.get(kind) if isinstance(kind, str) else None
    if cls is None:
        raise ScenarioError(
            f"obstacle {index} has unsupported type {kind!r} (supported: {', '.join(map(repr, KINDS))})"
        )
    what = f"obstacle {index} ({kind})"
    try:
        return cls.from_dict(data, what)
    except ScenarioError as exc:
        message = str(exc).removeprefix(f"{kind} ")
        raise ScenarioError(message if message.startswith(what) else f"{what}: {message}") from None


#: the bundled shape classes: told at once (a Protocol's isinstance costs ~80 us, 0.9 s for a map)
_BUNDLED: tuple[type, ...] = (Rectangle, Circle, Polygon)


def as_obstacle(obj: Any, index: int) -> Shape:
    """A shape as it is, or one built from its mapping."""
    if type(obj) in _BUNDLED:
        shape: Shape = obj
        return shape
    if isinstance(obj, Shape) and not isinstance(obj, Mapping):
        return obj
    return obstacle_from_dict(obj, index)


__all__ = ["KINDS", "Circle", "Polygon", "PrimitiveSink", "Rectangle", "Shape", "as_obstacle", "obstacle_from_dict"]

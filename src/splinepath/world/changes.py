"""What a change of a prepared world's obstacles changed (:class:`WorldChange`), and what changed
since some earlier world, folded from such changes (:class:`ChangesSince`): the caches that keep
answers of earlier worlds read them to decide what still holds."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from .._types import FloatArray

__all__ = ["ChangesSince", "WorldChange", "shape_key"]


#: no boxes (read-only: the default of every change's ``added``)
_NO_BOXES: FloatArray = np.zeros((0, 4))
_NO_BOXES.setflags(write=False)


class WorldChange(NamedTuple):
    """What :meth:`PreparedWorld.update` changed: ``boxes`` (x0, y0, x1, y1), shape (K, 4), of the
    obstacles removed, replaced and added; ``freed``: some were removed or replaced (free space may
    have grown: distances may have shrunk), else obstacles were only added; ``added``: the boxes
    of the obstacles added and of the replacements (the new shapes; shape (A, 4), the last rows of
    ``boxes``), with their ids."""

    boxes: FloatArray
    freed: bool
    added: FloatArray = _NO_BOXES
    #: the ids of the obstacles removed or moved (their old boxes: the first rows of ``boxes``)
    removed_ids: tuple[int, ...] = ()
    #: the ids of the rows of ``added`` (the moved obstacles keep theirs)
    added_ids: tuple[int, ...] = ()
    #: those of ``added_ids`` back exactly as they were when removed (same shape, their old id)
    restored_ids: tuple[int, ...] = ()


@dataclass
class ChangesSince:
    """What changed since some world, folded from :class:`WorldChange` s (:meth:`fold`): the
    obstacles added since and still there (id -> box; an obstacle of that world moved counts as
    removed there and added here), and the boxes of that world's obstacles removed or moved. An
    obstacle added since and removed again leaves no trace: the world is that world again there."""

    added: dict[int, FloatArray] = field(default_factory=dict)
    #: the boxes of that world's obstacles removed or moved (id -> box; unnamed ones keyed apart)
    gone: dict[int, FloatArray] = field(default_factory=dict)

    @property
    def removed(self) -> list[FloatArray]:
        """The boxes of that world's obstacles removed or moved."""
        return list(self.gone.values())

    def fold(self, change: WorldChange) -> None:
        boxes = np.asarray(change.boxes, dtype=float).reshape(-1, 4)
        added = np.asarray(change.added, dtype=float).reshape(-1, 4)
        removed = boxes[: boxes.shape[0] - added.shape[0]]  # the change lists the added last
        named = len(change.removed_ids) == removed.shape[0] and len(change.added_ids) == added.shape[0]
        for k, box in enumerate(removed):
            i = change.removed_ids[k] if named else -next(_UNNAMED)
            if i in self.added:
                del self.added[i]
            else:
                self.gone[i] = box
        if change.freed and not removed.shape[0]:  # freed, but no box to say where
            self.gone[-next(_UNNAMED)] = np.array([-math.inf, -math.inf, math.inf, math.inf])
        restored = set(change.restored_ids) if named else set()
        for k, box in enumerate(added):
            i = change.added_ids[k] if named else -next(_UNNAMED)  # (unnamed: a key of its own)
            if i in restored and i in self.gone:
                del self.gone[i]  # back as it was in that world
            else:
                self.added[i] = box

    def added_boxes(self) -> FloatArray:
        """The boxes of the obstacles added since, shape (A, 4)."""
        return np.asarray(list(self.added.values()), dtype=float).reshape(-1, 4)

    def removed_boxes(self) -> FloatArray:
        """The boxes of that world's obstacles removed or moved, shape (R, 4)."""
        return np.asarray(self.removed, dtype=float).reshape(-1, 4)


#: keys for added boxes of a change that names no ids (each one new)
_UNNAMED = itertools.count(1)


def shape_key(ob: Any) -> Any:
    """A shape as a dictionary key: itself when hashable (equal shapes, equal keys), else its repr."""
    try:
        hash(ob)
        return ob
    except TypeError:
        return repr(ob)

"""Curves: natural cubic splines through knots (:class:`PathSpline`; their algebra in :mod:`.cubic`),
piecewise cubics, motions of several drives joined at rest (:class:`Stretches`), and paths of
segments and arcs (the exact shortest paths).

The names below are loaded on first use (PEP 562).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_names

if TYPE_CHECKING:
    from .arcs import Arc, ArcPath, polyline_length
    from .cubic import chord_parameters, heading_tangent, sample_splines
    from .piecewise import PiecewiseCubic
    from .spline import LengthSamples, PathSpline
    from .stretches import Stretches


#: public name -> the module of this package that defines it
_LAZY = {
    "PathSpline": "spline", "LengthSamples": "spline", "heading_tangent": "cubic",
    "polyline_length": "arcs", "chord_parameters": "cubic", "sample_splines": "cubic",
    "Arc": "arcs", "ArcPath": "arcs",
    "PiecewiseCubic": "piecewise", "Stretches": "stretches",
}

__getattr__, __dir__ = lazy_names(__name__, globals(), _LAZY)
__all__ = [
    "Arc", "ArcPath", "LengthSamples", "PathSpline", "PiecewiseCubic", "Stretches", "chord_parameters", "heading_tangent",
    "polyline_length", "sample_splines",
]

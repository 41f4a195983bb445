"""Curves: natural cubic splines through knots (:class:`PathSpline`), piecewise cubics, polylines.

The names below are loaded on first use (PEP 562).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_names

if TYPE_CHECKING:
    from .piecewise import PiecewiseCubic
    from .spline import LengthSamples, PathSpline, chord_parameters, heading_tangent, polyline_length


#: public name -> the module of this package that defines it
_LAZY = {
    "PathSpline": "spline", "LengthSamples": "spline", "heading_tangent": "spline",
    "polyline_length": "spline", "chord_parameters": "spline",
    "PiecewiseCubic": "piecewise",
}

__getattr__, __dir__ = lazy_names(__name__, globals(), _LAZY)
__all__ = [
    "LengthSamples", "PathSpline", "PiecewiseCubic", "chord_parameters", "heading_tangent", "polyline_length",
]

"""An independent check of a planned path: ``splinepath check SCENARIO RESULT.json``.

Independent of the planner: the scenario file is parsed here with ``json`` /
``yaml`` (not through :class:`~splinepath.world.scenario.Scenario`), the obstacles
become shapely geometries, the curve is rebuilt with scipy from the result's
``knots`` and ``knot_params`` (the natural cubic spline through the knots at
those parameters), and distances come from shapely (GEOS), never from the
planner's collision kernels.

What is checked
---------------
1. The continuous curve, by branch and bound on its parameter: on a
   parameter interval of width ``h`` inside one cubic piece the curve stays
   within ``e = h**2 / 8 * |(max |x''|, max |y''|)|`` of its chord (``c''`` is
   linear on a piece, so its maxima sit at the interval's ends). An interval
   is proven safe when its chord keeps ``clearance + e`` (minus a tolerance
   of 1e-9 of the domain's diagonal); otherwise it is halved. A curve point
   deeper than the tolerance inside the clearance zone is a violation; the
   halving then goes on until the curve's deepest point is found, its
   clearance bracketed within the tolerance (the clearance is 1-Lipschitz:
   on a chord ``a b`` of length ``d`` the curve keeps at least
   ``(f(a) + f(b) - d) / 2 - e``). An interval still unproven after the
   budget makes the check fail too (undecided is never passed).
2. The ``dense_path`` polyline, chord by chord, exactly.
3. Both start at the start and end at the goal (within 1e-6 of the diagonal).

Clearance model (read from the result's ``clearance`` and
``clearance_shape`` unless given): ``"square"`` grows each rectangle by R into
a larger rectangle (mitred corners) and keeps the Euclidean distance R from
circles and polygons; ``"disc"`` (also ``"euclidean"``) keeps the Euclidean
distance R from every obstacle. The domain is shrunk by R either way.
Obstacles: ``rectangle {"bounds"}``, ``circle {"center", "radius"}``,
``polygon {"vertices", "holes"?}``.
"""

from __future__ import annotations

import json
import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..errors import ScenarioError, SettingsError
from .._types import FloatArray

if TYPE_CHECKING:
    from .check_footprint import FootprintCheck


#: accepted names of the two clearance models
SQUARE = "square"
EUCLIDEAN_NAMES = ("disc", "euclidean")

#: tolerance, x the domain's diagonal (the same as the certificate's resolution)
TOL = 1e-9
#: the ends must lie this close to start and goal, x the diagonal
END_TOL = 1e-6


class CheckInputError(ScenarioError):
    """The scenario or result file cannot be read or is malformed."""


@dataclass(frozen=True)
class CheckReport:
    """Outcome of :func:`check_result`.

    Attributes
    ----------
    ok : bool
        True when every check passed (the curve is proven to keep the clearance).
    problems : tuple of str
        One sentence per failed check.
    clearance : float, metres
    shape : {"square", "disc"}
    min_clearance : float, metres
        Smallest clearance seen at a point of the curve, in the clearance
        model (distance to the grown rectangles + R for "square"); negative
        inside an obstacle or outside the domain. For a curve that violates
        the clearance, its deepest point's: the curve's minimum, within the
        tolerance (the figure ``splinepath plan``'s warning and its JSON's
        ``certificate.min_clearance`` give).
    min_clearance_lower : float, metres
        Proven lower bound of the curve's clearance (over the proven
        intervals; -inf when some interval could not be proven).
    dense_min_clearance : float, metres
        The same for the ``dense_path`` polyline, exact per chord (0 where it
        touches or enters an obstacle).
    violation : tuple (x, y) or None
        The curve's deepest point when it violates the clearance, else a point of the
        dense path that does.
    length : float, metres
        Length of the dense path.
    n_intervals : int
        Curve intervals examined.
    """

    ok: bool
    problems: tuple[str, ...]
    clearance: float
    shape: str
    min_clearance: float
    min_clearance_lower: float
    dense_min_clearance: float
    violation: tuple[float, float] | None
    length: float
    n_intervals: int
    #: with a footprint: its swept hulls' check (:mod:`.check_footprint`), else None
    footprint: Any = None
    #: with a turn radius or a car: the drives' check (:mod:`.check_motion`), else None
    drives: Any = None

    def summary(self) -> str:
        """One line: verdict, figures, and the violation point if any."""
        head = "ok" if self.ok else "FAIL: " + "; ".join(self.problems)
        lower = "-inf" if not math.isfinite(self.min_clearance_lower) else f"{self.min_clearance_lower:.4g}"
        return (
            f"{head} | clearance {self.clearance:g} ({self.shape}) | curve min clearance "
            f"{self.min_clearance:.4g} (proven >= {lower}) | dense path min clearance "
            f"{self.dense_min_clearance:.4g} | length {self.length:.4f} | {self.n_intervals} intervals"
            + ("" if self.footprint is None else f" | footprint swept min clearance {self.footprint.min_clearance:.4g} "
               f"({self.footprint.n_poses} poses, step {self.footprint.step:.2g} m)")
            + ("" if self.drives is None else f" | {len(self.drives.directions)} drives, {len(self.drives.cusps)} cusps, "
               f"max curvature {self.drives.max_curvature:.4g} 1/m"
               + ("" if not self.drives.min_turn_radius else f" (1/R {1.0 / self.drives.min_turn_radius:.4g})"))
        )


# -- reading ---------------------------------------------------------------------
def _read_mapping(source: str | Path, what: str) -> dict[str, Any]:
    import os
    import stat

    path = Path(source)
    try:
        mode = os.stat(path).st_mode
    except OSError:
        mode = None
    if mode is None:
        if what == "scenario":
            text = _bundled_text(str(source))
            if text is not None:
                return _parse(text, "json", what, str(source))
        raise CheckInputError(f"no {what} file {str(source)!r}")
    if not stat.S_ISREG(mode):
        raise CheckInputError(f"{path} is not a regular file")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise CheckInputError(f"cannot read {path}: {exc}") from None
    fmt = "yaml" if path.suffix.lower() in (".yaml", ".yml") else "json"
    return _parse(text, fmt, what, str(path))


def _bundled_text(key: str) -> str | None:
    from ..world.scenario import resolve_bundled  # names only: no geometry

    name = resolve_bundled(key)
    if name is None:
        return None
    return (resources.files("splinepath.world") / "scenarios" / f"{name}.json").read_text(encoding="utf-8")


def _parse(text: str, fmt: str, what: str, where: str) -> dict[str, Any]:
    import yaml

    try:
        data = json.loads(text) if fmt == "json" else yaml.safe_load(text)
    except (ValueError, yaml.YAMLError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise CheckInputError(f"{where}: malformed {fmt.upper()}: {first}") from None
    if not isinstance(data, Mapping):
        raise CheckInputError(f"{where}: a {what} must be a mapping")
    return dict(data)


def _numbers(value: Any, shape: tuple[int, ...] | None, what: str) -> FloatArray:
    """``value`` as a finite float array of ``shape`` (None: any (N, 2))."""
    try:
        if isinstance(value, (str, bytes)) or isinstance(value, bool):
            raise TypeError
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise CheckInputError(f"{what} must hold numbers, got {str(value)[:60]}") from None
    if shape is None:
        ok = arr.ndim == 2 and arr.shape[1] == 2 and arr.shape[0] >= 2
    else:
        ok = arr.shape == shape
    if not ok:
        want = "a list of at least 2 [x, y] points" if shape is None else f"shape {shape}"
        raise CheckInputError(f"{what} must be {want}, got shape {arr.shape}")
    if not np.isfinite(arr).all():
        raise CheckInputError(f"{what} holds a non-finite number")
    return arr


@dataclass(frozen=True)
class _World:
    domain: tuple[float, float, float, float]
    start: FloatArray
    goal: FloatArray
    geoms: list[Any]  # shapely geometries G
    offsets: FloatArray  # required distance from each G (before the tolerance)
    labels: list[str]

    @property
    def diagonal(self) -> float:
        x0, y0, x1, y1 = self.domain
        return math.hypot(x1 - x0, y1 - y0)


def _world(sc: Mapping[str, Any], clearance: float, shape: str) -> _World:
    import shapely

    for key in ("domain", "start", "goal"):
        if key not in sc:
            raise CheckInputError(f"scenario has no {key!r}")
    d = _numbers(sc["domain"], (4,), "domain")
    if not (d[2] > d[0] and d[3] > d[1]):
        raise CheckInputError(f"domain {d.tolist()} is empty or inverted")
    square = shape == SQUARE
    geoms: list[Any] = []
    offsets: list[float] = []
    labels: list[str] = []
    obstacles = sc.get("obstacles") or []
    if not isinstance(obstacles, Sequence) or isinstance(obstacles, (str, bytes)):
        raise CheckInputError("'obstacles' must be a list")
    for i, ob in enumerate(obstacles):
        if not isinstance(ob, Mapping):
            raise CheckInputError(f"obstacle {i} must be a mapping")
        kind = ob.get("type", "rectangle")
        what = f"obstacle {i} ({kind})"
        if kind == "rectangle":
            x0, y0, x1, y1 = _numbers(ob.get("bounds"), (4,), f"{what} bounds")
            if square:
                r = clearance
                geoms.append(shapely.box(x0 - r, y0 - r, x1 + r, y1 + r))
                offsets.append(0.0)
            else:
                geoms.append(shapely.box(x0, y0, x1, y1))
                offsets.append(clearance)
        elif kind == "circle":
            cx, cy = _numbers(ob.get("center"), (2,), f"{what} center")
            radius = _numbers([ob.get("radius")], (1,), f"{what} radius")[0]
            if radius < 0:
                raise CheckInputError(f"{what} has a negative radius")
            geoms.append(shapely.Point(cx, cy))  # exact: distance to the centre - radius
            offsets.append(radius + clearance)
        elif kind == "polygon":
            shell = _numbers(ob.get("vertices"), None, f"{what} vertices")
            holes = [_numbers(h, None, f"{what} hole") for h in ob.get("holes") or []]
            poly = shapely.Polygon(shell, holes)
            if not poly.is_valid:
                poly = shapely.make_valid(poly)
            geoms.append(poly)
            offsets.append(clearance)
        else:
            raise CheckInputError(f"obstacle {i} has unknown type {kind!r} (rectangle, circle, polygon)")
        labels.append(what)
    return _World(
        domain=(float(d[0]), float(d[1]), float(d[2]), float(d[3])),
        start=_numbers(sc["start"], (2,), "start"),
        goal=_numbers(sc["goal"], (2,), "goal"),
        geoms=geoms,
        offsets=np.asarray(offsets, dtype=float),
        labels=labels,
    )


# -- distances -------------------------------------------------------------------
class _Distances:
    """Clearance of points and segments in one world, by shapely (GEOS) only."""

    def __init__(self, world: _World, clearance: float, tol: float) -> None:
        import shapely

        self.world = world
        self.clearance = clearance
        self.tol = tol
        self.geoms = np.array(world.geoms, dtype=object)
        self.tree = shapely.STRtree(self.geoms) if len(self.geoms) else None
        self.offsets = world.offsets
        self.reach = float(self.offsets.max()) if self.offsets.size else 0.0
        # for points inside a solid G: the distance to its boundary
        self.boundaries = shapely.boundary(self.geoms) if len(self.geoms) else self.geoms
        # solid obstacles (circles are centre points with an offset) and their
        # shrunk copies: a segment must enter one past the tolerance to fail
        self.solid = np.array([not isinstance(g, shapely.Point) for g in self.geoms], dtype=bool)
        self.shrunk = np.array(
            [g.buffer(-tol, join_style="mitre") if s else g for g, s in zip(self.geoms, self.solid)], dtype=object
        )

    def _border(self, pts: FloatArray) -> FloatArray:
        """Signed distance to the domain's border (negative outside), shape (N,)."""
        x0, y0, x1, y1 = self.world.domain
        out: FloatArray = np.minimum.reduce(
            [pts[:, 0] - x0, x1 - pts[:, 0], pts[:, 1] - y0, y1 - pts[:, 1]]
        )
        return out

    def _pairs(self, geoms: NDArray[Any], search: float) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        if self.tree is None or len(geoms) == 0:
            empty = np.zeros(0, dtype=np.intp)
            return empty, empty
        i, k = self.tree.query(geoms, predicate="dwithin", distance=search)
        return np.asarray(i, dtype=np.intp), np.asarray(k, dtype=np.intp)

    def points(self, pts: FloatArray, search: float) -> FloatArray:
        """Clearance of each point in the model (signed: negative inside), shape (N,).

        Obstacles farther than ``search`` beyond their offset are not looked at:
        the value is then capped at ``search``.
        """
        import shapely

        out = self._border(pts)
        obst = np.full(len(pts), search)
        geoms = shapely.points(pts)
        i, k = self._pairs(geoms, search + self.reach)
        if i.size:
            dist = shapely.distance(geoms[i], self.geoms[k])
            inside = dist == 0.0
            if inside.any():  # depth inside a solid G (points G have no inside)
                dist[inside] = -shapely.distance(geoms[i[inside]], self.boundaries[k[inside]])
            np.minimum.at(obst, i, dist - self.offsets[k])
        value: FloatArray = np.minimum(out - self.clearance, obst) + self.clearance
        return value

    def segments(self, a: FloatArray, b: FloatArray, search: float) -> FloatArray:
        """Smallest clearance over each segment in the model, shape (N,); capped at ``search``.

        Exact where the segment stays out of every solid obstacle (GEOS
        distance); a segment that touches one counts as inside it by the
        tolerance, and one that enters it deeper than the tolerance gets the
        clearance of its deepest of 33 evenly spaced points (negative, and
        below minus the tolerance), so it is never passed.
        """
        return self.segments_exact(a, b, search)[0]

    def segments_exact(self, a: FloatArray, b: FloatArray, search: float) -> tuple[FloatArray, NDArray[np.bool_]]:
        """:meth:`segments`, and for each segment whether its value is exact (it touches no solid obstacle)."""
        import shapely

        border = np.minimum(self._border(a), self._border(b))  # the domain is convex
        obst = np.full(len(a), search)
        exact = np.ones(len(a), dtype=bool)
        lines = shapely.linestrings(np.stack([a, b], axis=1))
        i, k = self._pairs(lines, search + self.reach)
        if i.size:
            dist = shapely.distance(lines[i], self.geoms[k])
            touch = (dist == 0.0) & self.solid[k]
            if touch.any():
                exact[i[touch]] = False
                # touching: inside by at most the tolerance, unless it enters the shrunk copy
                d = np.full(int(touch.sum()), -self.tol)
                enters = shapely.intersects(lines[i[touch]], self.shrunk[k[touch]])
                rows = i[touch][enters]
                if rows.size:
                    s = np.linspace(0.0, 1.0, 33)
                    pts = (a[rows, None, :] * (1 - s)[None, :, None] + b[rows, None, :] * s[None, :, None])
                    depth = self.points(pts.reshape(-1, 2), search).reshape(len(rows), -1).min(axis=1)
                    d[enters] = np.minimum(depth - self.clearance + self.offsets[k[touch][enters]], -self.tol)
                dist[touch] = d
            np.minimum.at(obst, i, dist - self.offsets[k])
        value: FloatArray = np.minimum(border - self.clearance, obst) + self.clearance
        return value, exact


# -- the curve -------------------------------------------------------------------
def _curve(result: Mapping[str, Any]) -> tuple[Any, FloatArray]:
    from scipy.interpolate import CubicSpline

    knots = _numbers(result.get("knots"), None, "result 'knots'")
    if "knot_params" not in result:
        raise CheckInputError("the result has no 'knot_params': write it with a newer splinepath")
    params = _numbers(result.get("knot_params"), (len(knots),), "result 'knot_params'")
    if not (np.diff(params) > 0).all():
        raise CheckInputError("result 'knot_params' must increase")
    ends = result.get("knot_end_tangents") or [None, None]
    if not isinstance(ends, (list, tuple)) or len(ends) != 2:
        raise CheckInputError("result 'knot_end_tangents' must be [start, end], each [dx, dy] or null")
    bc = tuple((2, np.zeros(2)) if e is None else (1, _numbers(e, (2,), "result 'knot_end_tangents'")) for e in ends)
    return CubicSpline(params, knots, bc_type=bc), params


def _curves(result: Mapping[str, Any]) -> list[tuple[Any, FloatArray, int]]:
    """The plan's curve: one spline (:func:`_curve`), or with ``stretches`` (a motion of several drives)
    each drive's own, in turn, with its direction (+1 forward, -1 reverse)."""
    parts = result.get("stretches")
    if parts is None:
        return [(*_curve(result), 1)]
    if not isinstance(parts, list) or not parts or not all(isinstance(p, Mapping) for p in parts):
        raise CheckInputError("result 'stretches' must be a non-empty list of drives, each with its knots")
    if any(p.get("direction", 1) not in (1, -1) for p in parts):
        raise CheckInputError("result 'stretches': each 'direction' must be 1 (forward) or -1 (reverse)")
    return [(*_curve(p), int(p.get("direction", 1))) for p in parts]


def _heading_at_end(spline: Any, params: FloatArray) -> float:
    d = spline(params[-1], 1)
    return float(math.atan2(d[1], d[0]))


def _check_curve(
    spline: Any, params: FloatArray, dist: _Distances, tol: float, *, max_intervals: int = 1 << 20
) -> tuple[float, float, tuple[float, float] | None, int, bool]:
    """Branch and bound; returns (min seen, proven lower, violation, intervals, decided).

    On an interval with chord ``a b`` (length ``d``, the curve within ``e`` of it) every point of
    the curve has clearance at least ``(f(a) + f(b) - d) / 2 - e`` (the clearance is 1-Lipschitz),
    and at least the chord's clearance minus ``e`` where that is exact. Until a point violates the
    clearance, intervals are halved until proven to keep it; once one does, until the curve's
    minimum clearance is bracketed within ``tol``: the violation is then the deepest point seen.
    """
    diag = dist.world.diagonal
    search = 0.05 * diag + dist.clearance
    need = dist.clearance - tol
    # first split: chord sag at most 1e-3 x diagonal on every interval
    acc = np.abs(spline(params, 2))  # c'' at the knots; linear in between
    peak = np.hypot(*np.maximum(acc[:-1], acc[1:]).T)
    widths = np.diff(params)
    counts = np.maximum(1, np.ceil(widths * np.sqrt(peak / (8 * 1e-3 * diag)))).astype(int)
    counts = np.minimum(counts, 4096)
    ta = np.concatenate([p0 + w * np.arange(n) / n for p0, w, n in zip(params[:-1], widths, counts)])
    tb = np.concatenate([p0 + w * np.arange(1, n + 1) / n for p0, w, n in zip(params[:-1], widths, counts)])
    tb[np.cumsum(counts) - 1] = params[1:]
    seen, lower, n_done = math.inf, math.inf, 0
    deepest: tuple[float, float] | None = None
    while ta.size:
        n_done += ta.size
        a, b = spline(ta), spline(tb)
        fa, fb = dist.points(a, search), dist.points(b, search)
        for f, pts in ((fa, a), (fb, b)):
            k = int(np.argmin(f))
            if f[k] < seen:
                seen, deepest = float(f[k]), (float(pts[k, 0]), float(pts[k, 1]))
        violated = seen < need
        acc_a, acc_b = np.abs(spline(ta, 2)), np.abs(spline(tb, 2))
        sag = (tb - ta) ** 2 / 8 * np.hypot(*np.maximum(acc_a, acc_b).T)
        seg, exact = dist.segments_exact(a, b, search)
        low = 0.5 * (fa + fb - np.hypot(*(b - a).T)) - sag
        low[exact] = np.maximum(low[exact], seg[exact] - sag[exact])
        keep = low < (seen - tol if violated else need)  # may hold a deeper point / not proven yet
        if (~keep).any():
            lower = min(lower, float(low[~keep].min()))
        ta, tb = ta[keep], tb[keep]
        if ta.size and (n_done + 2 * ta.size > max_intervals or np.any(tb - ta <= 1e-15 * (1 + np.abs(ta)))):
            if violated:  # the violation decides; the bracket is as far as the budget took it
                return seen, min(lower, float(low[keep].min()), seen), deepest, n_done, True
            return seen, -math.inf, None, n_done, False
        mid = 0.5 * (ta + tb)
        ta, tb = np.concatenate([ta, mid]), np.concatenate([mid, tb])
    return seen, min(lower, seen), deepest if seen < need else None, n_done, True


def _check_polyline(pts: FloatArray, dist: _Distances, tol: float) -> tuple[float, tuple[float, float] | None]:
    """Check of a polyline's chords; returns (min clearance, a violating point or None)."""
    search = 0.05 * dist.world.diagonal + dist.clearance
    seg = dist.segments(pts[:-1], pts[1:], search)
    at_pts = dist.points(pts, search)
    low = float(min(seg.min(), at_pts.min()))
    need = dist.clearance - tol
    if at_pts.min() < need:
        p = pts[int(np.argmin(at_pts))]
        return low, (float(p[0]), float(p[1]))
    j = int(np.argmin(seg))
    if seg[j] < need:
        p = 0.5 * (pts[j] + pts[j + 1])
        return low, (float(p[0]), float(p[1]))
    return low, None


# -- the check ---------------------------------------------------------------------
def resolve_shape(shape: str) -> str:
    """``"square"`` or ``"disc"`` (``"euclidean"`` is read as ``"disc"``)."""
    s = str(shape).lower()
    if s == SQUARE:
        return SQUARE
    if s in EUCLIDEAN_NAMES:
        return "disc"
    raise SettingsError(f"unknown clearance shape {shape!r}; choose 'square' or 'disc'")


def check_result(
    scenario: Mapping[str, Any],
    result: Mapping[str, Any],
    *,
    clearance: float | None = None,
    shape: str | None = None,
    footprint: Any = None,
    start_yaw: float | None = None,
    goal_yaw: float | None = None,
) -> CheckReport:
    """Check a result mapping (``splinepath plan --output``'s JSON) against a scenario mapping.

    Parameters
    ----------
    scenario, result : mapping
        As read from the files.
    clearance : float, metres, optional
        Default: the result's ``"clearance"`` (0 if absent).
    shape : {"square", "disc"}, optional
        Default: the result's ``"clearance_shape"`` ("square" if absent).
    footprint : list of [x, y] or Nav2's string form, optional
        A robot footprint (robot frame): its area swept along the curve, heading the tangent, is
        checked too (:func:`~splinepath.verify.check_footprint.check_swept_footprint`), with the
        in-place turns from ``start_yaw`` and to ``goal_yaw`` (radians) when given. Default: the
        footprint and headings of the result's own request (a plan for a footprint), if any.

    Raises
    ------
    CheckInputError
        A malformed scenario or result.
    """
    if clearance is None:
        clearance = float(result.get("clearance", 0.0) or 0.0)
    if not (isinstance(clearance, (int, float)) and math.isfinite(clearance) and clearance >= 0):
        raise SettingsError(f"clearance must be a finite number >= 0, got {clearance!r}")
    shape = resolve_shape(shape if shape is not None else str(result.get("clearance_shape", SQUARE)))
    world = _world(scenario, float(clearance), shape)
    diag = world.diagonal
    tol = TOL * diag
    dist = _Distances(world, float(clearance), tol)
    problems: list[str] = []

    curves = _curves(result)
    dense = _numbers(result.get("dense_path"), None, "result 'dense_path'")
    ends = np.vstack([curves[0][0](curves[0][1][0]), curves[-1][0](curves[-1][1][-1])])
    for label, pts in (("curve", ends), ("dense path", dense[[0, -1]])):
        if math.dist(pts[0], world.start) > END_TOL * diag:
            problems.append(f"the {label} does not start at the start")
        if math.dist(pts[-1], world.goal) > END_TOL * diag:
            problems.append(f"the {label} does not end at the goal")
    for i in range(len(curves) - 1):
        (a, pa, _), (b, pb, _) = curves[i], curves[i + 1]
        if math.dist(a(pa[-1]), b(pb[0])) > END_TOL * diag:
            problems.append(f"drive {i + 1} does not start where drive {i} ends")

    checked = [_check_curve(spline, params, dist, tol) for spline, params, _ in curves]
    seen, lower = min(c[0] for c in checked), min(c[1] for c in checked)
    violation = next((c[2] for c in checked if c[2] is not None), None)
    n_int, decided = sum(c[3] for c in checked), all(c[4] for c in checked)
    word = "comes within the clearance of" if clearance > 0 else "enters"
    if violation is not None:
        problems.append(
            f"the curve {word} an obstacle or leaves the domain, deepest at ({violation[0]:.6g}, "
            f"{violation[1]:.6g}) (clearance there {seen:.4g} m, required {clearance:g})"
        )
    elif not decided:
        problems.append("the curve could not be proven to keep the clearance within the interval budget")
    dense_min, dense_bad = _check_polyline(dense, dist, tol)
    if dense_bad is not None:
        problems.append(f"the dense path {word} an obstacle or leaves the domain near ({dense_bad[0]:.6g}, {dense_bad[1]:.6g})")
        violation = violation or dense_bad
    swept = None
    robot = result.get("request", {}).get("robot", {}) if isinstance(result.get("request"), Mapping) else {}
    robot = robot if isinstance(robot, Mapping) else {}
    drives = None
    car = robot.get("model") == "car"
    if car or robot.get("min_turn_radius"):  # the turn radius on every drive; a car's headings at joins and ends
        from .check_motion import check_drives

        drives = check_drives(curves, min_turn_radius=robot.get("min_turn_radius") or None, car=car,
                              start_yaw=robot.get("start_yaw"), goal_yaw=robot.get("goal_yaw"),
                              max_curvature_rate=robot.get("max_curvature_rate"))
        problems.extend(drives.problems)
    if footprint is None:  # a footprint plan's own footprint and headings, from its request
        if robot.get("footprint") is not None:
            footprint = robot["footprint"]
            start_yaw = robot.get("start_yaw") if start_yaw is None else start_yaw
            goal_yaw = robot.get("goal_yaw") if goal_yaw is None else goal_yaw
    if footprint is not None:
        from ..motion.footprint import Footprint
        from .check_footprint import check_swept_footprint

        verts = Footprint.parse(footprint).points
        sweeps = []
        before = start_yaw  # the robot's heading
        for i, (spline, params, d) in enumerate(curves):  # each drive with the turn in place before it
            flip = 0.0 if d > 0 else math.pi  # in reverse the robot heads the tangent turned by pi
            last = i == len(curves) - 1
            sweeps.append(check_swept_footprint(world, dist, spline, params, verts if d > 0 else -verts,
                                                start_yaw=None if before is None else before - flip,
                                                goal_yaw=None if goal_yaw is None or not last else goal_yaw - flip))
            before = _heading_at_end(spline, params) + flip
        swept = dataclasses.replace(sweeps[0], ok=all(w.ok for w in sweeps),
                                    min_clearance=min(w.min_clearance for w in sweeps),
                                    violation=next((w.violation for w in sweeps if w.violation is not None), None),
                                    n_poses=sum(w.n_poses for w in sweeps))
        if swept.violation is not None:
            x, y, yaw = swept.violation
            problems.append(f"the footprint {word} an obstacle or leaves the domain near the pose ({x:.6g}, {y:.6g}, "
                            f"yaw {yaw:.4g} rad)")
    seg = np.diff(dense, axis=0)
    return CheckReport(
        ok=not problems,
        problems=tuple(problems),
        clearance=float(clearance),
        shape=shape,
        min_clearance=seen,
        min_clearance_lower=lower,
        dense_min_clearance=dense_min,
        violation=violation,
        length=float(np.hypot(seg[:, 0], seg[:, 1]).sum()),
        n_intervals=n_int,
        footprint=swept,
        drives=drives,
    )


def check_footprint_poses(
    scenario: Mapping[str, Any], poses: Any, footprint: Any, *, clearance: float = 0.0, shape: str | None = None,
    step: float | None = None,
) -> FootprintCheck:
    """The footprint moved between consecutive ``poses`` (K, 3: x, y, yaw) by SE(2) linear
    interpolation (a holonomic motion, as OMPL's SE(2) paths), checked against a scenario mapping
    (``Scenario.to_dict()``'s or a file's) by shapely
    (:func:`~splinepath.verify.check_footprint.check_swept_poses`; ``step`` its resolution,
    default 1e-3 x the domain's diagonal). Returns its
    :class:`~splinepath.verify.check_footprint.FootprintCheck`: a check, not a proof."""
    from ..motion.footprint import Footprint
    from .check_footprint import check_swept_poses

    if not (isinstance(clearance, (int, float)) and math.isfinite(clearance) and clearance >= 0):
        raise SettingsError(f"clearance must be a finite number >= 0, got {clearance!r}")
    try:
        p = np.asarray(poses, dtype=float)
    except (TypeError, ValueError):
        raise CheckInputError(f"poses must hold numbers, got {str(poses)[:60]}") from None
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < 1 or not np.isfinite(p).all():
        raise CheckInputError(f"poses must be finite rows of (x, y, yaw), got shape {p.shape}")
    world = _world(scenario, float(clearance), resolve_shape(shape if shape is not None else SQUARE))
    dist = _Distances(world, float(clearance), TOL * world.diagonal)
    return check_swept_poses(world, dist, p, Footprint.parse(footprint).points, step=step)


def check_files(
    scenario: str | Path, result: str | Path, *, clearance: float | None = None, shape: str | None = None,
    start: Sequence[float] | None = None, goal: Sequence[float] | None = None, allow_unknown: bool | None = None,
    costmap: bool | None = None, keepout: Sequence[str | Path] = (), footprint: Any = None,
    start_yaw: float | None = None, goal_yaw: float | None = None,
) -> CheckReport:
    """:func:`check_result` on a scenario file (or bundled name/number) and a result JSON file.

    The scenario may be a ROS map's YAML (then ``start`` and ``goal`` are needed) or a scenario
    naming one with ``"map"`` (see :func:`map_scenario`); ``start``, ``goal``, ``allow_unknown`` and
    ``costmap`` override the file's. ``keepout``: Nav2 keep-out masks (map_server YAMLs) whose zones
    the path must keep out of as it keeps out of obstacles (:func:`keepout_obstacles`).
    """
    sc = _read_mapping(scenario, "scenario")
    if "image" in sc or "map" in sc:
        sc = map_scenario(Path(scenario), sc, start=start, goal=goal, allow_unknown=allow_unknown, costmap=costmap)
    elif start is not None or goal is not None:
        sc = {**sc, **({"start": list(start)} if start is not None else {}),
              **({"goal": list(goal)} if goal is not None else {})}
    if keepout:
        zones = [ob for mask in keepout for ob in keepout_obstacles(mask)]
        own = sc.get("obstacles") or []
        if isinstance(own, Sequence) and not isinstance(own, (str, bytes)):  # else _world's error names it
            sc = {**sc, "obstacles": list(own) + zones}
    return check_result(sc, _read_mapping(result, "result"), clearance=clearance, shape=shape, footprint=footprint,
                        start_yaw=start_yaw, goal_yaw=goal_yaw)


def keepout_obstacles(mask: str | Path) -> list[dict[str, Any]]:
    """A keep-out mask's zones (its lethal cells, read by the planner's mask reader
    :func:`splinepath.world.masks.load_keepout`) as rectangles, verified here to cover exactly the
    zones' cells, each once."""
    from ..world.masks import load_keepout

    zones = load_keepout(mask)
    rects = zones.rectangles()
    _verify_cover(zones.occupied, rects, zones.resolution, zones.origin)
    return [{"type": "rectangle", "bounds": [float(v) for v in r]} for r in rects]


def map_scenario(
    path: Path, data: Mapping[str, Any], *, start: Sequence[float] | None = None,
    goal: Sequence[float] | None = None, allow_unknown: bool | None = None, costmap: bool | None = None,
) -> dict[str, Any]:
    """A map scenario as the plain scenario this module checks: the map's obstacle cells as
    rectangles, plus the scenario's own obstacles; the domain the map's extent unless given.

    The map is read by :func:`splinepath.world.maps.load_map` (the planner's reader: the conventions
    are one), and its merged rectangles are verified here, independently of the merge, to cover
    exactly the obstacle cells, each once.
    """
    from ..world.maps import load_map

    if "image" in data:  # the map's own YAML
        map_path, extra, domain = path, [], None
    else:
        if not isinstance(data["map"], str):
            raise CheckInputError("'map' must be the path of a map_server YAML, relative to the scenario file")
        map_path, extra, domain = path.parent / data["map"], list(data.get("obstacles") or []), data.get("domain")
        start = start if start is not None else data.get("start")
        goal = goal if goal is not None else data.get("goal")
    if start is None or goal is None:
        raise CheckInputError("a map needs a start and a goal: give --start X Y --goal X Y (or them in the scenario)")
    unknown_free = bool(data.get("allow_unknown", False)) if allow_unknown is None else allow_unknown
    if costmap is None and "map" in data and "costmap" in data:
        costmap = bool(data["costmap"])
    occupancy = load_map(map_path, allow_unknown=unknown_free, costmap=costmap)
    rects = occupancy.rectangles()
    _verify_cover(occupancy.occupied, rects, occupancy.resolution, occupancy.origin)
    from ..world.masks import keepout_masks

    zones = [ob for mask in keepout_masks(path, data) for ob in keepout_obstacles(mask)]
    return {
        "domain": list(occupancy.extent if domain is None else domain),
        "start": list(start), "goal": list(goal),
        "obstacles": [{"type": "rectangle", "bounds": [float(v) for v in r]} for r in rects] + extra + zones,
    }


def _verify_cover(cells: NDArray[np.bool_], rects: FloatArray, resolution: float, origin: tuple[float, float]) -> None:
    """Raise unless the rectangles lie on the cell grid and cover every obstacle cell exactly once
    and no other (so that checking them is checking the cells)."""
    rows, cols = cells.shape
    count = np.zeros(cells.shape, dtype=np.int64)
    grid = (np.asarray(rects, dtype=float).reshape(-1, 4) - np.array([*origin, *origin])) / resolution
    idx = np.rint(grid).astype(np.int64)
    if rects.size and (np.abs(grid - idx).max() > 1e-6 or idx.min() < 0 or idx[:, 2].max(initial=0) > cols or idx[:, 3].max(initial=0) > rows):
        raise CheckInputError("the map's merged rectangles do not lie on its cell grid")
    for c0, r0, c1, r1 in idx:
        count[r0:r1, c0:c1] += 1
    if not np.array_equal(count, cells.astype(np.int64)):
        raise CheckInputError("the map's merged rectangles do not cover its obstacle cells exactly once")

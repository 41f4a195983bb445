"""``splinepath check --footprint``: a footprint's swept area checked independently of the planner.

Shapely (GEOS) and scipy only, as :mod:`.check`: the curve rebuilt from the result's knots and
parameters (scipy's natural cubic spline), the robot heading its tangent, with the in-place
turns at the ends when ``start_yaw`` / ``goal_yaw`` are given. The motion is posed at parameters
dense enough that no footprint point moves more than ``step`` between two of them (bounded from
the curve's derivatives at the samples, then checked on the poses themselves), and for every
consecutive pair the convex hull of each convex part of the footprint (its constrained Delaunay
triangles) at both poses must keep the clearance from every obstacle and stay in the domain. A
rotation bulges out of that hull by at most ``rho (1 - cos(dtheta / 2))`` (``rho`` the footprint's
largest radius, ``dtheta`` the turn between the poses), so a hull must keep the clearance plus
that bulge. This is a check at a stated resolution, not the planner's proof: its own
certificate is :func:`splinepath.verify.footprint.certify_footprint`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._types import FloatArray

__all__ = ["FootprintCheck", "check_swept_footprint"]


@dataclass(frozen=True)
class FootprintCheck:
    """The outcome: ``ok``; ``min_clearance`` the smallest clearance of a hull (metres, minus its
    bulge allowance; below the required clearance by the tolerance when it meets an obstacle); ``violation`` the pose
    (x, y, yaw) before the first hull that fails, or None; ``n_poses`` and ``step``."""

    ok: bool
    min_clearance: float
    violation: tuple[float, float, float] | None
    n_poses: int
    step: float


def _convex_parts(vertices: FloatArray) -> list[FloatArray]:
    import shapely

    poly = shapely.Polygon(vertices)
    if poly.convex_hull.area - poly.area <= 1e-12 * max(poly.area, 1e-300):
        return [np.asarray(vertices, dtype=float)]
    tris = shapely.get_parts(shapely.constrained_delaunay_triangles(poly))
    return [np.asarray(t.exterior.coords)[:-1] for t in tris]


def _poses(spline: Any, params: FloatArray, rho: float, step: float,
           start_yaw: float | None, goal_yaw: float | None) -> FloatArray:
    """(x, y, yaw) rows along the motion, consecutive ones within ``step`` of footprint motion."""
    fine = np.concatenate([np.linspace(a, b, 65)[:-1] for a, b in zip(params[:-1], params[1:])] + [params[-1:]])
    for _ in range(6):  # refine until the poses themselves move no point more than the step
        xy, v = spline(fine), spline(fine, 1)
        yaw = np.unwrap(np.arctan2(v[:, 1], v[:, 0]))
        move = np.hypot(*np.diff(xy, axis=0).T) + rho * np.abs(np.diff(yaw))
        if move.max() <= step:
            break
        n = np.ceil(move / step * 1.25).astype(np.int64)
        fine = np.concatenate([np.linspace(a, b, k + 1)[:-1] for a, b, k in zip(fine[:-1], fine[1:], n)]
                              + [fine[-1:]])
    xy, v = spline(fine), spline(fine, 1)
    yaw = np.unwrap(np.arctan2(v[:, 1], v[:, 0]))
    rows = [np.column_stack([xy, yaw])]
    for where, fr, to, first in ((0, start_yaw, yaw[0], True), (-1, yaw[-1], goal_yaw, False)):
        if fr is None or to is None:
            continue
        d = math.remainder(float(to) - float(fr), 2.0 * math.pi)
        d = math.pi if d == -math.pi else d  # a half turn goes counter-clockwise, as the certificate's
        k = max(2, int(math.ceil(abs(d) * rho / step)) + 1)
        # the turn meets the drive at the drive's own heading, not 2 pi away from it (that jump
        # would count as a half turn's bulge between two equal poses)
        ang = (float(to) - d if first else float(fr)) + d * np.linspace(0.0, 1.0, k)
        turn = np.column_stack([np.repeat(xy[where][None], k, axis=0), ang])
        rows.insert(0, turn) if first else rows.append(turn)
    return np.vstack(rows)


def check_swept_footprint(world: Any, dist: Any, spline: Any, params: FloatArray, vertices: FloatArray, *,
                          start_yaw: float | None = None, goal_yaw: float | None = None,
                          step: float | None = None) -> FootprintCheck:
    """Check the footprint ``vertices`` (robot frame, shape (n, 2)) swept along ``spline`` in
    ``world`` (:mod:`.check`'s shapely world and its distances ``dist``); ``step`` default 1e-3 x
    the domain's diagonal."""
    import shapely

    verts = np.asarray(vertices, dtype=float)
    rho = float(np.hypot(*verts.T).max())
    step = 1e-3 * world.diagonal if step is None else float(step)
    poses = _poses(spline, params, rho, step, start_yaw, goal_yaw)
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    turned = np.abs(np.remainder(np.diff(poses[:, 2]) + math.pi, 2.0 * math.pi) - math.pi)
    bulge = rho * (1.0 - np.cos(0.5 * turned))
    x0, y0, x1, y1 = world.domain
    worst, bad = math.inf, None
    for part in _convex_parts(verts):
        px = poses[:, 0:1] + c[:, None] * part[:, 0] - s[:, None] * part[:, 1]  # (K, m)
        py = poses[:, 1:2] + s[:, None] * part[:, 0] + c[:, None] * part[:, 1]
        pts = np.stack([px, py], axis=-1)
        pairs = np.concatenate([pts[:-1], pts[1:]], axis=1)  # (K-1, 2m, 2)
        hulls = shapely.convex_hull(shapely.multipoints(pairs))
        border = np.minimum.reduce([pairs[..., 0].min(axis=1) - x0, x1 - pairs[..., 0].max(axis=1),
                                    pairs[..., 1].min(axis=1) - y0, y1 - pairs[..., 1].max(axis=1)])
        search = 0.05 * world.diagonal  # farther than this beyond the clearance: capped there
        clear = np.minimum(border - dist.clearance, search)
        if dist.tree is not None:
            i, k = dist.tree.query(hulls, predicate="dwithin", distance=dist.clearance + dist.reach + search)
            if len(i):
                d = shapely.distance(hulls[i], dist.geoms[k])
                gap = d - dist.offsets[k]
                touch = (d == 0.0) & dist.solid[k]  # meets a solid obstacle: inside it, by the tolerance at least
                gap[touch] = -dist.offsets[k[touch]] - 4.0 * dist.tol
                np.minimum.at(clear, i, gap)
        clear = clear - bulge
        k_min = int(np.argmin(clear))
        if clear[k_min] < worst:
            worst = float(clear[k_min])
        fails = np.flatnonzero(clear < -dist.tol)
        if fails.size and (bad is None or fails[0] < bad):
            bad = int(fails[0])
    violation = None if bad is None else (float(poses[bad, 0]), float(poses[bad, 1]), float(poses[bad, 2]))
    return FootprintCheck(ok=bad is None, min_clearance=worst + dist.clearance, violation=violation,
                          n_poses=int(poses.shape[0]),
                          step=step)

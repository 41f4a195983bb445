"""Tables of motion: how long each plan takes to drive."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Protocol

import numpy as np

from ..errors import MotionError
from ..curves.spline import PathSpline
from ..curves.stretches import Stretches
from .robot import RobotModel
from .trajectory import trajectory_of


class _Named(Protocol):
    @property
    def name(self) -> str: ...


class _PlanLike(Protocol):
    @property
    def spline(self) -> PathSpline | Stretches: ...
    @property
    def method(self) -> str: ...
    @property
    def scenario(self) -> _Named: ...


def durations_table(
    results: Iterable[_PlanLike], robot: RobotModel, *, fmt: str = "markdown", ds: float = 0.005
) -> str:
    """Driving time of each plan under ``robot``, one row a scenario, methods side by side.

    With several results for one scenario and method (seeds), the cell is
    their median (and ``n`` says how many). A plan whose motion fails
    (e.g. too tight for ``min_turn_radius``) shows ``-``.

    Parameters
    ----------
    results : iterable of PlanResult
    robot : RobotModel
        e.g. :data:`~splinepath.motion.robot.TURTLEBOT3_BURGER`.
    fmt : {"markdown", "csv"}
    ds : float, metres
        The profile's first grid step (it is refined until the duration is
        within :data:`~splinepath.motion.profile.PROFILE_RTOL` of the
        optimum, so the figures do not depend on it).

    Returns
    -------
    str
        Columns: scenario, then per method (in order of first appearance,
        ``paper`` before ``certified``): duration (s), length (m), n.
    """
    if fmt not in ("markdown", "csv"):
        raise ValueError(f"fmt must be 'markdown' or 'csv', got {fmt!r}")
    cells: dict[tuple[str, str], list[tuple[float, float]]] = {}
    scenarios: list[str] = []
    methods: list[str] = []
    for r in results:
        name, method = r.scenario.name, r.method
        if name not in scenarios:
            scenarios.append(name)
        if method not in methods:
            methods.append(method)
        try:
            traj = trajectory_of(r.spline, robot, ds=ds)
            cells.setdefault((name, method), []).append((traj.duration, traj.length))
        except MotionError:
            cells.setdefault((name, method), [])
    methods.sort(key=lambda m: {"paper": 0, "certified": 1}.get(m, 2))
    header = ["scenario"]
    for m in methods:
        header += [f"{m} duration (s)", f"{m} length (m)", f"{m} n"]
    rows = []
    for name in scenarios:
        row = [name]
        for m in methods:
            got = cells.get((name, m), [])
            if got:
                d, length = np.median(np.array(got), axis=0)
                row += [f"{d:.3f}", f"{length:.4f}", str(len(got))]
            else:
                row += ["-", "-", "0"]
        rows.append(row)
    if fmt == "csv":
        return "\n".join(",".join(r) for r in [header, *rows]) + "\n"
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(["---"] * len(header)) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines) + "\n"

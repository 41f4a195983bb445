"""The car benchmarks' worlds (``benchmarks/car_search.py``, issue 26).

**Parallel parking**, built from the issue's words ("a 4.0 x 1.8 m car, R = 4 m, parks between cars
9 m apart along a curb, from a lane 3.1 m out"), read as:

* x along the curb, y away from it; the curb is the domain's lower border ``y = 0``, the road's
  far side its upper border ``y = 7``.
* **The car**: a 4.0 x 1.8 m rectangle, its origin (the point whose path has curvature <= 1/R) at
  the **rear axle's centre**, 0.7 m ahead of the rear bumper (a 2.5 m wheelbase, 0.8 m front
  overhang): a car's rear axle centre is the point that moves without side slip, so it is the
  point whose path is a Reeds–Shepp curve of radius R (a centre origin would slide sideways).
* **Parked cars**: two 4.0 x 1.8 m boxes 0.1 m off the curb (``0.1 <= y <= 1.9``), their bumpers
  ``gap`` = 9 m apart ("cars 9 m apart" read as the free space between them: 2.25 car lengths).
* **Goal**: parked in the middle of the gap, as the parked cars are (its centreline at y = 1.0),
  heading +x.
* **Start**: in the lane, its centreline ``lane`` = 3.1 m out from the curb (0.3 m beside the parked
  cars), heading +x, its rear bumper 0.5 m ahead of the front parked car's rear bumper: where a
  driver begins a parallel park, beside the car in front of the gap.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

#: the car (robot frame, the rear axle's centre at the origin): 4.0 x 1.8 m
REAR, FRONT, HALF_WIDTH = 0.7, 3.3, 0.9
CAR = [[FRONT, HALF_WIDTH], [-REAR, HALF_WIDTH], [-REAR, -HALF_WIDTH], [FRONT, -HALF_WIDTH]]
RADIUS = 4.0


@dataclass(frozen=True)
class CarWorld:
    """A car benchmark's world: the scenario, footprint, start and goal poses, turn radius."""

    name: str
    scenario: Any
    footprint: list[list[float]]
    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    radius: float


def parking(gap: float = 9.0, lane: float = 3.1, curb_gap: float = 0.1) -> CarWorld:
    """The parallel-parking world (module notes): parked cars ``gap`` apart, the start ``lane`` out."""
    import splinepath as sp

    length, width = REAR + FRONT, 2 * HALF_WIDTH
    y0, y1 = curb_gap, curb_gap + width
    rear_car = sp.Rectangle(-length, y0, 0.0, y1)
    front_car = sp.Rectangle(gap, y0, gap + length, y1)
    centre = 0.5 * (y0 + y1)
    goal = (0.5 * gap - 0.5 * length + REAR, centre, 0.0)
    start = (gap + 0.5 + REAR, lane, 0.0)
    sc = sp.Scenario((-length - 2.0, 0.0, gap + length + 3.0, 7.0), start[:2], goal[:2],
                     [rear_car, front_car], name=f"parallel parking, {gap:g} m gap")
    return CarWorld(sc.name or "parking", sc, CAR, start, goal, RADIUS)


def sideways(shift: float = 1.5) -> CarWorld:
    """Free space: the car moves ``shift`` metres sideways, keeping its heading."""
    import splinepath as sp

    sc = sp.Scenario((-12.0, -12.0, 12.0, 12.0), (0.0, 0.0), (0.0, shift), [], name=f"{shift:g} m sideways")
    return CarWorld(sc.name or "sideways", sc, CAR, (0.0, 0.0, 0.0), (0.0, shift, 0.0), RADIUS)


def free_pairs(n: int, seed: int = 0, half: float = 8.0) -> list[tuple[tuple[float, float, float], tuple[float, float, float]]]:
    """``n`` random start/goal pose pairs in a free square of side ``2 half`` (seeded)."""
    import numpy as np

    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        a = rng.uniform(-0.6 * half, 0.6 * half, 2)
        b = rng.uniform(-0.6 * half, 0.6 * half, 2)
        out.append(((float(a[0]), float(a[1]), float(rng.uniform(-math.pi, math.pi))),
                    (float(b[0]), float(b[1]), float(rng.uniform(-math.pi, math.pi)))))
    return out


def free_world(half: float = 8.0) -> Any:
    import splinepath as sp

    return sp.Scenario((-half - 16.0, -half - 16.0, half + 16.0, half + 16.0), (0.0, 0.0), (1.0, 0.0), [], name="free")

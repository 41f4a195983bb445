"""Small worlds shared by the tests, and an independent exact geometry oracle (shapely)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, settings

from splinepath import CollisionChecker, Rectangle, Scenario

# Bounded, deterministic property tests: a fixed number of examples, no deadline
# (a 2-core CI machine under load must not turn slowness into failures).
settings.register_profile(
    "splinepath",
    max_examples=60,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("splinepath")


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--run-slow", action="store_true", help="also run the tests marked slow (CI does)")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Tests marked ``slow`` run only with ``--run-slow`` (as ``.ci/run`` gives it); else they are skipped, said why."""
    if config.getoption("--run-slow"):
        return
    skip = pytest.mark.skip(reason="slow: runs with --run-slow, as in CI (.ci/run)")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)

UNIT = (0.0, 0.0, 1.0, 1.0)


def make_scenario(
    obstacles: Sequence[tuple[float, float, float, float]] = (),
    *,
    start: tuple[float, float] = (0.1, 0.1),
    goal: tuple[float, float] = (0.9, 0.9),
    domain: tuple[float, float, float, float] = UNIT,
    name: str = "test-world",
) -> Scenario:
    """A scenario from plain bounds tuples."""
    return Scenario(
        name=name,
        domain=domain,
        start=start,
        goal=goal,
        obstacles=tuple(Rectangle(*b) for b in obstacles),
    )


# -- worlds ---------------------------------------------------------------
#: one 0.1 m thick wall rising from the bottom border to y = 0.7
WALL = (0.45, 0.0, 0.55, 0.7)

#: a 0.02 m thick box of four overlapping walls around the goal (0.8, 0.8)
GOAL_BOX = (
    (0.7, 0.7, 0.9, 0.72),
    (0.7, 0.88, 0.9, 0.9),
    (0.7, 0.7, 0.72, 0.9),
    (0.88, 0.7, 0.9, 0.9),
)


@pytest.fixture
def open_world() -> Scenario:
    """The unit square without obstacles."""
    return make_scenario(name="open")


@pytest.fixture
def wall_world() -> Scenario:
    """The unit square with one 0.1 m wall between start (0.1, 0.1) and goal (0.9, 0.1)."""
    return make_scenario([WALL], start=(0.1, 0.1), goal=(0.9, 0.1), name="wall")


@pytest.fixture
def walled_goal_world() -> Scenario:
    """The goal is enclosed by four overlapping walls: no path exists."""
    return make_scenario(GOAL_BOX, start=(0.1, 0.1), goal=(0.8, 0.8), name="walled-goal")


@pytest.fixture
def two_walls_world() -> Scenario:
    """Two walls from opposite borders (an S-bend), touching the border."""
    return make_scenario(
        [(0.3, 0.0, 0.4, 0.6), (0.6, 0.4, 0.7, 1.0)], start=(0.1, 0.1), goal=(0.9, 0.9), name="s-bend"
    )


@pytest.fixture
def wall_checker(wall_world: Scenario) -> CollisionChecker:
    return CollisionChecker(wall_world)


# -- an independent oracle ---------------------------------------------------
def obstacle_distance(ob: object, geoms: np.ndarray) -> np.ndarray:
    """Exact Euclidean distance by shapely from each geometry to a closed obstacle (0 inside)."""
    if getattr(ob, "kind") == "circle":
        center = shapely.points(ob.center)  # type: ignore[attr-defined]
        return np.maximum(np.asarray(shapely.distance(center, geoms)) - ob.radius, 0.0)  # type: ignore[attr-defined]
    return np.asarray(shapely.distance(ob.to_shapely(), geoms))  # type: ignore[attr-defined]


def obstacle_signed_distance(ob: object, points: np.ndarray) -> np.ndarray:
    """Exact signed distance by shapely from each point to a closed obstacle (negative inside)."""
    geoms = shapely.points(np.asarray(points, dtype=float))
    if getattr(ob, "kind") == "circle":
        center = shapely.points(ob.center)  # type: ignore[attr-defined]
        return np.asarray(shapely.distance(center, geoms)) - ob.radius  # type: ignore[attr-defined]
    g = ob.to_shapely()  # type: ignore[attr-defined]
    inside = np.asarray(shapely.covers(g, geoms))
    to_boundary = np.asarray(shapely.distance(g.boundary, geoms))
    return np.where(inside, -to_boundary, to_boundary)


def polyline_collides(scenario: Scenario, path: np.ndarray, clearance: float = 0.0) -> bool:
    """Exact check by shapely: does the polyline leave the domain or come within ``clearance`` of an obstacle?

    With ``clearance = 0`` touching a closed obstacle counts as a collision.
    """
    path = np.asarray(path, dtype=float)
    line = shapely.linestrings(path) if len(path) >= 2 else shapely.points(path[0])
    xmin, ymin, xmax, ymax = scenario.domain
    domain = shapely.box(xmin + clearance, ymin + clearance, xmax - clearance, ymax - clearance)
    if not shapely.covers(domain, line):
        return True
    for ob in scenario.obstacles:
        if obstacle_distance(ob, np.asarray([line]))[0] <= clearance:
            return True
    return False


def points_clearance(scenario: Scenario, points: np.ndarray) -> np.ndarray:
    """Clearance of each point by shapely: distance to the nearest obstacle, and to the border inside."""
    points = np.asarray(points, dtype=float)
    xmin, ymin, xmax, ymax = scenario.domain
    x, y = points[:, 0], points[:, 1]
    c = np.minimum(np.minimum(x - xmin, xmax - x), np.minimum(y - ymin, ymax - y))
    geoms = shapely.points(points)
    for ob in scenario.obstacles:
        c = np.minimum(c, obstacle_distance(ob, geoms))
    return np.asarray(c, dtype=float)


def points_in_collision(scenario: Scenario, points: np.ndarray, clearance: float = 0.0) -> np.ndarray:
    """Bool (N,): the point is outside the shrunk domain or within ``clearance`` of a closed obstacle."""
    points = np.asarray(points, dtype=float)
    xmin, ymin, xmax, ymax = scenario.domain
    x, y = points[:, 0], points[:, 1]
    c = clearance
    bad = (x < xmin + c) | (x > xmax - c) | (y < ymin + c) | (y > ymax - c)
    geoms = shapely.points(points)
    for ob in scenario.obstacles:
        bad |= obstacle_distance(ob, geoms) <= c
    return np.asarray(bad, dtype=bool)


def random_mixed_world(
    rng: np.random.Generator, n: int, *, size: float = 1.0, holes: bool = True
) -> Scenario:
    """``n`` random obstacles of every kind (rectangles, circles, concave polygons, some with a hole)."""
    from splinepath import Circle, Polygon

    obstacles: list[object] = []
    scale = 0.5 / np.sqrt(max(n, 1)) * size
    for i in range(n):
        cx, cy = rng.uniform(-0.05, 1.05, 2) * size
        kind = i % 3
        if kind == 0:
            w, h = rng.uniform(0.1, 1.0, 2) * scale
            obstacles.append(Rectangle(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2))
        elif kind == 1:
            obstacles.append(Circle((cx, cy), float(rng.uniform(0.1, 0.6) * scale)))
        else:
            k = int(rng.integers(5, 9))
            ang = np.sort(rng.uniform(0, 2 * np.pi, k))
            rad = rng.uniform(0.3, 1.0, k) * scale
            ring = np.column_stack([cx + rad * np.cos(ang), cy + rad * np.sin(ang)])
            if shapely.LinearRing(ring).is_simple and shapely.Polygon(ring).area > 0:
                hole: list[np.ndarray] = []
                if holes and i % 2 == 0:
                    hole_ring = np.column_stack(
                        [cx + 0.1 * scale * np.cos(ang[:3] * 0 + [0, 2.1, 4.2]),
                         cy + 0.1 * scale * np.sin(ang[:3] * 0 + [0, 2.1, 4.2])]
                    )
                    if shapely.Polygon(ring).contains(shapely.Polygon(hole_ring)):
                        hole = [hole_ring]
                if i % 4 == 2:  # either orientation
                    ring = ring[::-1]
                obstacles.append(Polygon(ring, tuple(hole)))
    world = Scenario((0.0, 0.0, size, size), (0.0, 0.0), (size, size), (), name="random-mixed")
    free = [tuple(p) for p in rng.uniform(0, size, (400, 2))
            if not any(ob.contains(tuple(p)) for ob in obstacles)]  # type: ignore[attr-defined]
    return world.replace(start=free[0], goal=free[1], obstacles=tuple(obstacles))

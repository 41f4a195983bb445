"""scenario.py: the world, validated on construction; bundled scenarios by name or number."""

from __future__ import annotations

import math

import numpy as np
import pytest

from splinepath import (
    GoalInCollision,
    Rectangle,
    Scenario,
    ScenarioError,
    SplinepathError,
    StartInCollision,
    bundled,
    bundled_names,
)
from splinepath.world.scenario import resolve_bundled

from .conftest import make_scenario


def test_rectangle_corners_and_dict() -> None:
    r = Rectangle(0.1, 0.2, 0.4, 0.8)
    np.testing.assert_array_equal(r.corners, [[0.1, 0.2], [0.4, 0.2], [0.4, 0.8], [0.1, 0.8]])
    assert r.to_dict() == {"type": "rectangle", "bounds": [0.1, 0.2, 0.4, 0.8]}


@pytest.mark.parametrize(
    "bounds", [(0.5, 0.0, 0.5, 1.0), (0.0, 0.5, 1.0, 0.5), (0.6, 0.0, 0.4, 1.0), (0.0, 0.6, 1.0, 0.4)]
)
def test_empty_or_inverted_rectangle_raises(bounds: tuple[float, float, float, float]) -> None:
    with pytest.raises(ScenarioError, match="empty or inverted"):
        Rectangle(*bounds)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_rectangle_raises(bad: float) -> None:
    with pytest.raises(ScenarioError, match="non-finite"):
        Rectangle(0.0, 0.0, bad, 1.0)


def test_scenario_arrays() -> None:
    sc = make_scenario([(0.1, 0.2, 0.3, 0.4), (0.5, 0.5, 0.9, 0.6)], start=(0.05, 0.05), goal=(0.95, 0.95))
    np.testing.assert_array_equal(sc.rects, [[0.1, 0.2, 0.3, 0.4], [0.5, 0.5, 0.9, 0.6]])
    assert sc.corners.shape == (8, 2)
    np.testing.assert_array_equal(sc.corners[:4], Rectangle(0.1, 0.2, 0.3, 0.4).corners)
    with pytest.raises(ValueError):
        sc.bounds[0, 0] = 9.0  # read-only
    assert sc.diagonal == pytest.approx(math.sqrt(2))
    assert make_scenario().rects.shape == (0, 4) and make_scenario().corners.shape == (0, 2)


def test_start_and_goal_validation() -> None:
    ob = [(0.4, 0.4, 0.6, 0.6)]
    with pytest.raises(StartInCollision, match="outside the domain"):
        make_scenario(ob, start=(1.1, 0.5))
    with pytest.raises(GoalInCollision, match="outside the domain"):
        make_scenario(ob, goal=(0.5, -0.01))
    with pytest.raises(StartInCollision, match="inside obstacle 0"):
        make_scenario(ob, start=(0.5, 0.5))
    with pytest.raises(GoalInCollision, match="inside obstacle 0"):
        make_scenario(ob, goal=(0.4, 0.55))  # on its edge: obstacles are closed
    # on the domain's border is fine: the domain is closed
    assert make_scenario(ob, start=(0.0, 0.0), goal=(1.0, 0.5)).start == (0.0, 0.0)
    with pytest.raises(ScenarioError, match="non-finite"):
        make_scenario(ob, start=(math.nan, 0.5))


@pytest.mark.parametrize("domain", [(0.0, 0.0, 0.0, 1.0), (1.0, 0.0, 0.0, 1.0), (0.0, 0.0, math.inf, 1.0)])
def test_bad_domain_raises(domain: tuple[float, float, float, float]) -> None:
    with pytest.raises(ScenarioError, match="domain"):
        make_scenario(domain=domain)


def test_obstacles_may_touch_overlap_and_meet_the_border() -> None:
    sc = make_scenario(
        [(0.0, 0.3, 0.5, 0.4), (0.5, 0.3, 1.0, 0.4), (0.4, 0.35, 0.6, 0.9)], start=(0.1, 0.1), goal=(0.9, 0.95)
    )
    assert len(sc.obstacles) == 3


def test_errors_form_one_hierarchy() -> None:
    for err in (ScenarioError, StartInCollision, GoalInCollision):
        assert issubclass(err, SplinepathError) and issubclass(err, ValueError)


def test_six_bundled_scenarios() -> None:
    names = bundled_names()
    assert names == [
        "scenario-1-bent", "scenario-2-spiral", "scenario-3-serpentine",
        "scenario-4-slit", "scenario-5-zigzag", "scenario-6-gap",
    ]
    for i, name in enumerate(names, start=1):
        sc = bundled(i)
        assert sc.name == name and bundled(name) == sc
        assert sc.domain == (0.0, 0.0, 1.0, 1.0)
        assert sc.obstacles and sc.description


def test_resolve_bundled() -> None:
    assert resolve_bundled("6") == resolve_bundled("gap") == resolve_bundled("scenario-6") == "scenario-6-gap"
    assert resolve_bundled("7") is None and resolve_bundled("spiral-x") is None
    with pytest.raises(ScenarioError, match="unknown scenario '0'"):
        bundled(0)


def test_from_dict_rejects_bad_shapes() -> None:
    base = {"domain": [0, 0, 1, 1], "start": [0.1, 0.1], "goal": [0.9, 0.9]}
    for change, match in (
        ({"start": [0.1, True]}, "start must hold numbers, got True"),
        ({"goal": [0.1, "0.2"]}, "goal must hold numbers, got '0.2'"),
        ({"domain": [0, 0, 1]}, "must have 4 numbers"),
        ({"obstacles": [[0.1, 0.1, 0.2, 0.2]]}, "obstacle 0 must be a shape"),
        ({"obstacles": [{"bounds": [0.1, 0.1, 0.2]}]}, r"obstacle 0 \(rectangle\) bounds must have 4 numbers"),
        ({"obstacles": [{"type": "circle", "center": [0.5, 0.5], "radius": 0}]}, r"obstacle 0 \(circle\).*radius must be > 0"),
        ({"obstacles": [{"type": "circle", "center": [0.5, 0.5]}]}, r"obstacle 0 \(circle\) has no 'radius'"),
        ({"obstacles": [{"type": "polygon", "vertices": [[0.2, 0.2], [0.3, 0.3]]}]}, r"obstacle 0 \(polygon\).*at least 3"),
        ({"obstacles": [{"type": "polygon", "vertices": [[0.2, 0.2], [0.3, 0.3], [0.4, 0.4]]}]}, "zero area"),
        ({"obstacles": [{"type": "polygon", "vertices": [[0.2, 0.2], [0.4, 0.4], [0.4, 0.2], [0.2, 0.4]]}]}, "self-intersecting"),
        ({"obstacles": [{"type": "polygon", "vertices": [[0.2, 0.2], [0.4, 0.2], [0.3, 0.4]],
                         "holes": [[[0.5, 0.5], [0.6, 0.5], [0.55, 0.6]]]}]}, "hole 0 does not lie inside"),
        ({"obstacles": [{"type": "polygon", "vertices": [[0.2, 0.2], [0.4, 0.2], [float("nan"), 0.4]]}]}, "non-finite"),
        ({"obstacles": [{"type": "blob"}]}, "unsupported type 'blob'"),
        ({"domain": [0, 0, 10**400, 1]}, "too large"),
    ):
        with pytest.raises(SplinepathError, match=match):
            Scenario.from_dict({**base, **change})
    with pytest.raises(ScenarioError, match="must be a mapping"):
        Scenario.from_dict(None)


def test_numpy_numbers_become_plain_floats() -> None:
    import yaml

    arr = np.array([0.1, 0.2, 0.9, 0.8])
    sc = Scenario(
        name="np", domain=tuple(np.array([0.0, 0.0, 1.0, 1.0])), start=tuple(arr[:2]), goal=tuple(arr[2:]),  # type: ignore[arg-type]
        obstacles=[Rectangle(*np.array([0.4, 0.4, 0.6, 0.6]))],  # type: ignore[arg-type]
    )
    assert all(type(v) is float for v in (*sc.domain, *sc.start, *sc.goal, *sc.obstacles[0].bounds))
    assert isinstance(sc.obstacles, tuple)
    assert Scenario.from_dict(yaml.safe_load(yaml.safe_dump(sc.to_dict()))) == sc

"""Replanning from a moving robot, with hysteresis (issue 24)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import splinepath as sp
from splinepath.errors import SettingsError

UNIT = (0.0, 0.0, 1.0, 1.0)


def _world() -> tuple[sp.Scenario, sp.PreparedWorld]:
    sc = sp.Scenario(UNIT, (0.1, 0.5), (0.9, 0.5), [sp.Rectangle(0.45, 0.2, 0.55, 0.6)])
    return sc, sp.prepare(sc)


def _along(result: sp.PlanResult, fraction: float) -> tuple[tuple[float, float], float]:
    s = fraction * result.spline.length()
    at = result.spline.at_length(np.array([s]))
    return (float(at.xy[0, 0]), float(at.xy[0, 1])), float(at.yaw[0])


def test_the_current_path_is_kept_while_nothing_better_appears() -> None:
    sc, world = _world()
    first = sp.plan(sc, seed=1, world=world)
    here, yaw = _along(first, 0.3)
    again = sp.replan(first, here, world=world, yaw=yaw)
    assert again.kept and again.result is first and "kept" in again.reason
    assert again.from_s == pytest.approx(0.3 * first.spline.length(), rel=1e-6)
    assert again.remaining == pytest.approx(0.7 * first.spline.length(), rel=1e-6)


def test_an_obstacle_on_the_rest_of_the_path_makes_a_new_one() -> None:
    sc, world = _world()
    first = sp.plan(sc, seed=1, world=world)
    here, yaw = _along(first, 0.2)
    ahead, _ = _along(first, 0.8)
    world.update(add=[sp.Circle(ahead, 0.03)])
    again = sp.replan(first, here, world=world, yaw=yaw)
    assert not again.kept and "not collision-free" in again.reason
    assert again.result.status.value == "collision_free" and again.result.scenario.start == here
    assert len(again.result.scenario.obstacles) == 2


def test_a_much_shorter_path_replaces_the_current_one_past_the_hysteresis() -> None:
    sc = sp.Scenario(UNIT, (0.1, 0.5), (0.9, 0.5), [sp.Rectangle(0.45, 0.05, 0.55, 0.9)])
    world = sp.prepare(sc)
    first = sp.plan(sc, seed=1, world=world)  # round the wall's end
    here, _ = _along(first, 0.05)
    world.update(remove=[0])  # the wall is gone: straight ahead is much shorter
    again = sp.replan(first, here, world=world)
    assert not again.kept and again.new_length < 0.95 * again.remaining and "shorter" in again.reason
    # with a hysteresis wider than the gain the current path stays
    stay = sp.replan(first, here, world=world, hysteresis=0.99)
    assert stay.kept


def test_off_the_path_and_bad_arguments() -> None:
    sc, world = _world()
    first = sp.plan(sc, seed=1, world=world)
    away = sp.replan(first, (0.2, 0.9), world=world)
    assert not away.kept and "off the current path" in away.reason
    with pytest.raises(SettingsError, match="hysteresis"):
        sp.replan(first, (0.2, 0.9), world=world, hysteresis=1.5)


def test_the_new_plan_starts_at_the_robot_speed() -> None:
    sc, world = _world()
    first = sp.plan(dataclasses.replace(sc), seed=1, world=world, v_max=0.5, a_max=0.5)
    here, yaw = _along(first, 0.5)
    world.update(add=[sp.Circle(_along(first, 0.8)[0], 0.03)])
    again = sp.replan(first, here, world=world, yaw=yaw, speed=0.3)
    assert again.result.trajectory is not None and again.result.trajectory.profile.v[0] == pytest.approx(0.3)

"""A car through ``plan`` (issue 26): stretches between cusps, each C2 and certified under the turn
radius, the swept area of reverse stretches too, the JSON's directions and cusps, the trajectory's
stops, and ``splinepath check`` on all of it."""

from __future__ import annotations

import copy
import math
import sys
from pathlib import Path

import numpy as np
import pytest

import splinepath as sp
from splinepath.curves.stretches import Stretches
from splinepath.errors import SettingsError
from splinepath.io.files import result_to_dict
from splinepath.planners.se2.reeds_shepp import dubins_lengths, reeds_shepp_lengths
from splinepath.verify.check import check_result

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from _car_worlds import parking, sideways  # noqa: E402


def car_plan(world, **kw):  # type: ignore[no-untyped-def]
    return sp.plan(world.scenario, footprint=world.footprint, model="car", min_turn_radius=world.radius,
                   start_yaw=world.start[2], goal_yaw=world.goal[2], seed=0, **kw)


def test_a_car_moves_sideways_by_reversing_certified_near_the_reeds_shepp_optimum() -> None:
    w = sideways()
    res = car_plan(w, v_max=1.0, a_max=0.5)
    optimum = float(reeds_shepp_lengths(np.array([w.start]), np.array([w.goal]), w.radius)[0])
    assert res.certified and res.curvature is not None and res.curvature.met
    assert isinstance(res.spline, Stretches) and min(res.spline.directions) == -1
    length = res.metrics.length
    assert optimum <= length <= max(1.03 * optimum, optimum + 0.05 * w.radius)
    data = result_to_dict(res)
    n_cusps = sum(a != b for a, b in zip(res.spline.directions, res.spline.directions[1:]))
    assert len(data["cusps"]) == n_cusps >= 1
    assert len(data["directions"]) == len(data["poses"]) and set(data["directions"]) == {1, -1}
    assert [s["direction"] for s in data["stretches"]] == list(res.spline.directions)
    # at each cusp the heading goes on: no turn in place
    joins = res.spline.joins
    np.testing.assert_allclose(np.cos(joins[:, 2] - joins[:, 3]), 1.0, atol=1e-9)
    report = check_result(w.scenario.to_dict(), data)
    assert report.ok, report.problems
    assert report.drives is not None and len(report.drives.cusps) == n_cusps
    assert report.drives.max_curvature <= 1.0 / w.radius + 1e-9
    # the trajectory: negative speed in reverse, at rest at every cusp, no turns in place
    traj = res.trajectory
    assert traj is not None and not traj.turns
    smp = traj.stream(50.0)
    assert smp.v.min() < -0.1 and smp.v.max() > 0.1 and np.abs(smp.v).max() <= 1.0 + 1e-9
    at_cusp = traj.at(traj.profile.t[np.flatnonzero(np.isin(traj.profile.s, res.spline.length_offsets[1:-1]))])
    np.testing.assert_allclose(at_cusp.v, 0.0, atol=1e-9)


def test_a_car_parks_between_two_cars_certified() -> None:
    w = parking()
    res = car_plan(w)
    assert res.certified and res.curvature is not None and res.curvature.met
    optimum = float(reeds_shepp_lengths(np.array([w.start]), np.array([w.goal]), w.radius)[0])
    assert optimum <= res.metrics.length <= 1.03 * optimum
    report = check_result(w.scenario.to_dict(), result_to_dict(res))
    assert report.ok, report.problems
    assert report.footprint is not None and report.footprint.min_clearance > 0


def test_forward_only_is_dubins() -> None:
    w = sideways()
    res = car_plan(w, reverse=False)
    optimum = float(dubins_lengths(np.array([w.start]), np.array([w.goal]), w.radius)[0])
    directions = res.spline.directions if isinstance(res.spline, Stretches) else (1,)
    assert res.certified and set(directions) == {1}
    assert optimum <= res.metrics.length <= max(1.03 * optimum, optimum + 0.05 * w.radius)


def test_the_check_finds_a_car_turning_at_a_cusp() -> None:
    w = sideways()
    data = result_to_dict(car_plan(w))
    bad = copy.deepcopy(data)
    tangent = bad["stretches"][1]["knot_end_tangents"][0]
    c, s = math.cos(0.3), math.sin(0.3)
    bad["stretches"][1]["knot_end_tangents"][0] = [c * tangent[0] - s * tangent[1], s * tangent[0] + c * tangent[1]]
    report = check_result(w.scenario.to_dict(), bad)
    assert not report.ok and any("cannot turn in place" in p for p in report.problems)


def test_a_car_needs_what_its_motion_needs() -> None:
    w = sideways()
    with pytest.raises(SettingsError, match="start_yaw"):
        sp.plan(w.scenario, footprint=w.footprint, model="car", min_turn_radius=4.0)
    with pytest.raises(SettingsError, match="min_turn_radius"):
        sp.plan(w.scenario, footprint=w.footprint, model="car", start_yaw=0.0, goal_yaw=0.0)
    with pytest.raises(SettingsError, match="a car.s"):
        sp.plan(w.scenario, footprint=w.footprint, reverse=False)
    with pytest.raises(SettingsError, match="does not turn in place"):
        car_plan(w, turn_in_place="anywhere")


def test_a_steering_rate_limit_is_kept_and_certified_or_reported_not_met() -> None:
    w = sideways()
    res = car_plan(w, max_curvature_rate=0.5)
    c = res.curvature
    assert res.certified and c is not None and c.met and c.rate_status is not None and c.rate_status.value == "met"
    assert c.max_curvature_rate <= 0.5 + 1e-9
    data = result_to_dict(res)
    assert data["curvature"]["rate_limit"] == 0.5 and data["curvature"]["rate_status"] == "met"
    report = check_result(w.scenario.to_dict(), data)
    assert report.ok, report.problems
    assert report.drives.max_curvature_rate <= 0.5 * (1 + 1e-6)
    free = car_plan(w)  # without the limit the curve steers faster
    assert free.curvature is not None and free.curvature.max_curvature_rate > 0.5
    tight = car_plan(w, max_curvature_rate=0.1)  # too tight for these stretches: said so, not passed off
    assert not tight.certified and tight.status.value == "curvature_bound_not_achieved"
    bad = check_result(w.scenario.to_dict(), {**data, "request": {**data["request"], "robot": {
        **data["request"]["robot"], "max_curvature_rate": 0.4}}})
    assert not bad.ok and any("steers faster" in p for p in bad.problems)

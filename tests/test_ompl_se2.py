"""Issue 25's OMPL peer: BIT* on SE(2) asking our footprint checker, and the independent check of
a holonomic motion's swept area (shapely hulls between SE(2)-interpolated poses)."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

import splinepath as sp
from splinepath.errors import SplinepathError
from splinepath.planners.base import PlannerStatus
from splinepath.verify.check import CheckInputError, check_footprint_poses
from splinepath.verify.check_footprint import se2_poses
from splinepath.world.collision import CollisionChecker
from splinepath.motion.footprint import Footprint

RECT = [[0.45, 0.25], [-0.45, 0.25], [-0.45, -0.25], [0.45, -0.25]]  # 0.9 x 0.5 m


def slot(width: float) -> sp.Scenario:
    return sp.Scenario((0, 0, 4, 4), (2.0, 0.8), (2.0, 3.2),
                       [sp.Rectangle(0, 1.9, 2 - width / 2, 2.1), sp.Rectangle(2 + width / 2, 1.9, 4, 2.1)])


def test_se2_interpolation_keeps_the_rows_turns_the_shorter_way_and_bounds_the_motion() -> None:
    poses = np.array([[0.0, 0.0, 3.0], [1.0, 0.0, -3.0], [1.0, 0.0, -3.0 + math.pi]])
    dense = se2_poses(poses, 0.01, 0.5)
    assert np.allclose(dense[[0, -1], :2], poses[[0, -1], :2])
    turns = np.diff(dense[:, 2])
    assert np.all(turns >= 0.0)  # 3 -> -3 goes up through pi (0.28 rad), not down 6 rad; +pi keeps its sign
    assert abs(dense[-1, 2] - dense[0, 2] - (2 * math.pi - 6.0) - math.pi) < 1e-9
    move = np.hypot(*np.diff(dense[:, :2], axis=0).T) + 0.5 * np.abs(turns)
    assert move.max() <= 0.01 + 1e-12
    assert np.isclose(np.abs(dense - [1.0, 0.0, 3.0 + 2 * math.pi - 6.0]).sum(axis=1), 0.0).any()  # the row kept


def test_the_independent_check_sees_a_sideways_slide_through_a_wall_and_passes_a_clear_one() -> None:
    sc = slot(0.62)
    d = sc.to_dict()
    # upright (yaw pi/2: 0.5 m wide across the slot), straight through the slot's middle: clear
    through = np.array([[2.0, 0.8, math.pi / 2], [2.0, 3.2, math.pi / 2]])
    ok = check_footprint_poses(d, through, RECT, shape="disc", step=1e-3)
    assert ok.ok and 0.05 < ok.min_clearance < 0.07  # (0.62 - 0.5) / 2 on each side
    # the same slide 0.1 m to the side: its edge enters the wall; the end poses are clear
    aside = through + [0.1, 0.0, 0.0]
    fp = Footprint(RECT)
    assert CollisionChecker(sc).polygons_valid(fp.posed(*aside.T)).all()
    bad = check_footprint_poses(d, aside, RECT, shape="disc", step=1e-3)
    assert not bad.ok and bad.violation is not None and 1.4 < bad.violation[1] < 2.2
    # a half turn while sliding through: flat (0.9 m across) in the slot, between two upright poses
    turn = np.array([[2.0, 0.8, math.pi / 2], [2.0, 3.2, -math.pi / 2]])
    assert CollisionChecker(sc).polygons_valid(fp.posed(*turn.T)).all()
    assert not check_footprint_poses(d, turn, RECT, shape="disc", step=1e-3).ok
    with pytest.raises(CheckInputError, match="rows of"):
        check_footprint_poses(d, through[:, :2], RECT)


def test_the_peer_needs_its_extra_or_says_so(monkeypatch: pytest.MonkeyPatch) -> None:
    from splinepath.planners.peers.ompl_se2 import ompl_se2_bit_star

    monkeypatch.setitem(sys.modules, "ompl", None)  # as if not installed
    sc = slot(0.62)
    with pytest.raises(SplinepathError, match=r"splinepath\[compare\]"):
        ompl_se2_bit_star(CollisionChecker(sc), RECT, sc.start, sc.goal, start_yaw=0.0, goal_yaw=math.pi)


def test_bit_star_on_se2_through_the_slot_asks_our_checker() -> None:
    pytest.importorskip("ompl")
    from splinepath.planners.peers.ompl_se2 import ompl_se2_bit_star

    sc = slot(0.8)  # 0.62 takes OMPL a second or more; 0.8 some tenths (under load, budget twice that)
    checker = CollisionChecker(sc)
    fp = Footprint(RECT)
    res = ompl_se2_bit_star(checker, RECT, sc.start, sc.goal, start_yaw=0.0, goal_yaw=math.pi, budget=1.0, rng=3)
    assert res.status is PlannerStatus.FOUND, res.reason
    assert np.allclose(res.poses[0], [2.0, 0.8, 0.0]) and np.allclose(res.poses[-1, :2], sc.goal)
    assert abs(math.remainder(res.poses[-1, 2] - math.pi, 2 * math.pi)) < 1e-9
    assert checker.polygons_valid(fp.posed(*res.poses.T)).all()  # every state valid per our checker
    assert res.info["states"] > 0 and res.info["motions"] > 0
    swept = check_footprint_poses(sc.to_dict(), res.poses, RECT, shape="disc", step=0.01)
    assert swept.n_poses > res.poses.shape[0]  # its motions posed between OMPL's states (free or not: reported)
    assert res.length >= 2.4 - 1e-9 and np.isclose(res.cost, res.length + 0.5 * res.turn)
    # the shut slot: the body cannot pass upright; OMPL finds nothing (it proves nothing)
    shut = slot(0.45)
    none = ompl_se2_bit_star(CollisionChecker(shut), RECT, shut.start, shut.goal, start_yaw=0.0, goal_yaw=math.pi,
                             budget=0.2)
    assert none.status is PlannerStatus.BUDGET_EXHAUSTED and none.poses.shape == (0, 3)
    inside = ompl_se2_bit_star(checker, RECT, (2.0, 2.0), sc.goal, start_yaw=0.0, goal_yaw=0.0, budget=0.2)
    assert inside.status is PlannerStatus.INVALID_START
    with pytest.raises(SplinepathError, match="step of ompl_se2_bit_star"):
        ompl_se2_bit_star(checker, RECT, sc.start, sc.goal, start_yaw=0.0, goal_yaw=0.0, step=0.0)

"""Turns in place mid-path (issue 25): the search's turn moves, a motion of several drives
(:class:`splinepath.curves.stretches.Stretches`), its certificate, trajectory, JSON and check."""

from __future__ import annotations

import math

import numpy as np
import pytest

import splinepath as sp
from splinepath.curves.spline import PathSpline
from splinepath.curves.stretches import Stretches
from splinepath.errors import NoPathFound, SettingsError
from splinepath.io.files import result_to_dict
from splinepath.motion.footprint import Footprint
from splinepath.planners.base import PlannerStatus
from splinepath.planners.se2.hybrid_astar import pose_search
from splinepath.verify.certificate import CertificateStatus
from splinepath.verify.check import check_result
from splinepath.verify.footprint import certify_footprint, certify_stretches, stretches_poses
from splinepath.world.collision import CollisionChecker
from tests.test_pose_search import RECT, oracle_distance


def room() -> sp.Scenario:
    """A 0.62 m corridor north into a 1.12 m square room, out east by another 0.62 m corridor: a
    0.9 x 0.5 m body cannot take the corner driving, only by turning on the spot in the room."""
    walls = [(0.0, 0.0, 1.69, 2.44), (2.31, 0.0, 5.5, 2.44), (0.0, 2.44, 1.44, 4.5), (1.44, 3.56, 5.5, 4.5),
             (2.56, 2.44, 5.5, 2.69), (2.56, 3.31, 5.5, 3.56)]
    return sp.Scenario((0, 0, 5.5, 4.5), (2.0, 0.8), (4.6, 3.0), [sp.Rectangle(*w) for w in walls], name="room")


YAWS = {"start_yaw": math.pi / 2, "goal_yaw": 0.0}


def two_drives(turn: float = math.pi / 2) -> Stretches:
    """East 1 m to (2, 1), then, after turning by ``turn``, 1 m that way."""
    a = PathSpline(np.array([[1.0, 1.0], [1.5, 1.0], [2.0, 1.0]]))
    end = np.array([2.0, 1.0]) + np.array([math.cos(turn), math.sin(turn)])
    b = PathSpline(np.array([[2.0, 1.0], 0.5 * (np.array([2.0, 1.0]) + end), end]))
    return Stretches((a, b))


def test_stretches_read_as_one_curve_through_the_drives() -> None:
    m = two_drives()
    assert m.length() == pytest.approx(2.0, rel=1e-12)
    np.testing.assert_allclose(m.length_offsets, [0.0, 1.0, 2.0], atol=1e-12)
    smp = m.at_length(np.array([0.5, 1.5]))
    np.testing.assert_allclose(smp.xy, [[1.5, 1.0], [2.0, 1.5]], atol=1e-12)
    np.testing.assert_allclose(smp.yaw, [0.0, math.pi / 2], atol=1e-12)
    np.testing.assert_allclose(m.joins, [[2.0, 1.0, 0.0, math.pi / 2]], atol=1e-12)
    by = m.sample_by_length(0.25)  # the join twice: arriving heading east, leaving heading north
    at_join = np.flatnonzero(np.isclose(by.s, 1.0))
    assert at_join.size == 2 and by.yaw[at_join[0]] == pytest.approx(0.0) and by.yaw[at_join[1]] == pytest.approx(math.pi / 2)
    assert m.knots.shape == (5, 2)
    np.testing.assert_allclose(m.length_at_param(m.param_at_length(np.array([0.3, 1.7]))), [0.3, 1.7], atol=1e-12)
    rev = Stretches(m.curves, (1, -1))  # driven backwards, the robot faces away from its travel
    assert float(rev.yaw(rev.duration)) == pytest.approx(-math.pi / 2)
    with pytest.raises(ValueError, match="starts"):
        Stretches((m.curves[0], PathSpline(np.array([[2.5, 1.0], [3.0, 1.0]]))))
    with pytest.raises(ValueError, match="directions"):
        Stretches(m.curves, (1, 0))


def test_the_turn_between_two_drives_is_certified_too() -> None:
    """An obstacle only the rotation sweeps (0.5 m from the join at 45 degrees: outside the body
    heading east and heading north) fails the motion, turning; each drive alone is clear."""
    m = two_drives()
    p = np.array([2.0, 1.0]) + 0.5 * np.array([math.cos(math.pi / 4), math.sin(math.pi / 4)])
    sc = sp.Scenario((0, 0, 4, 4), (1.0, 1.0), (2.0, 2.0), [sp.Circle((float(p[0]), float(p[1])), 0.01)])
    checker = CollisionChecker(sc)
    assert all(certify_footprint(c, checker, RECT).collision_free for c in m.curves)
    cert = certify_stretches(m, checker, RECT)
    assert cert.status is CertificateStatus.COLLISION
    assert cert.witness is not None and cert.witness.turning
    assert math.hypot(cert.witness.x - 2.0, cert.witness.y - 1.0) < 1e-9  # at the join
    assert certify_stretches(m, CollisionChecker(sp.Scenario((0, 0, 4, 4), (1.0, 1.0), (2.0, 2.0), [])),
                             RECT).collision_free
    poses = stretches_poses(m, start_yaw=None, goal_yaw=None, step=0.05, turn_step=0.05)
    turn = np.flatnonzero(np.hypot(*(poses[:, :2] - [2.0, 1.0]).T) < 1e-12)
    assert poses[turn, 2].min() == pytest.approx(0.0) and poses[turn, 2].max() == pytest.approx(math.pi / 2)


def test_the_search_turns_in_place_mid_path_only_when_allowed() -> None:
    sc = room()
    checker = CollisionChecker(sc)
    ends = pose_search(checker, RECT, sc.start, sc.goal, **YAWS)
    assert ends.status is PlannerStatus.NO_PATH_AT_RESOLUTION
    found = pose_search(checker, RECT, sc.start, sc.goal, turn_in_place="anywhere", **YAWS)
    assert found.found, found.reason
    drives = found.drives()
    assert len(drives) >= 2
    assert oracle_distance(sc, found.poses, Footprint(RECT)) > 0.0  # every pose of the motion clear, turns too
    for a, b in zip(drives[:-1], drives[1:]):
        np.testing.assert_array_equal(a[-1, :2], b[0, :2])  # a drive starts where the last one stopped
    with pytest.raises(ValueError, match="drives"):
        found.curve()
    with pytest.raises(ValueError, match="turn_in_place"):
        pose_search(checker, RECT, sc.start, sc.goal, turn_in_place="sometimes")


def test_plan_turns_in_place_mid_path_certified_and_checked() -> None:
    sc = room()
    with pytest.raises(NoPathFound, match="turn_in_place='anywhere'"):
        sp.plan(sc, footprint=RECT, **YAWS)
    res = sp.plan(sc, footprint=RECT, turn_in_place="anywhere", v_max=0.5, omega_max=1.0, **YAWS)
    assert res.certified and isinstance(res.spline, Stretches) and len(res.spline.curves) >= 2
    assert res.metrics.length == pytest.approx(res.spline.length())
    assert res.metrics.length >= res.footprint.inscribed_length
    data = result_to_dict(res)
    assert len(data["stretches"]) == len(res.spline.curves)
    assert sum(s["length"] for s in data["stretches"]) == pytest.approx(data["lengths"]["spline"])
    assert all(s["direction"] == 1 for s in data["stretches"])
    report = check_result(sc.to_dict(), data)
    assert report.ok, report.problems
    assert report.footprint is not None and report.footprint.min_clearance > 0
    # the motion in time: the robot stops at each join and turns there, on the spot
    traj = res.trajectory
    assert traj is not None and len(traj.mid_turns) == len(res.spline.curves) - 1
    at, turn = traj.mid_turns[0]
    first = traj.turn_durations[0]
    inside = traj.at(first + at + turn.duration * np.array([0.1, 0.5, 0.9]))
    np.testing.assert_allclose(inside.v, 0.0)
    np.testing.assert_allclose(inside.xy, np.repeat([turn.xy], 3, axis=0))
    assert abs(inside.omega).max() > 0 and np.ptp(np.unwrap(inside.yaw)) > 0
    assert [w["where"] for w in data["trajectory"]["turns_in_place"]].count("mid") == len(traj.mid_turns)
    smp = traj.stream(50.0)
    assert smp.v.max() <= 0.5 + 1e-9 and np.abs(smp.omega).max() <= 1.0 + 1e-9
    assert traj.duration == pytest.approx(smp.t[-1])


def test_a_broken_stretch_fails_the_check() -> None:
    res = sp.plan(room(), footprint=RECT, turn_in_place="anywhere", **YAWS)
    data = result_to_dict(res)
    data["stretches"][1]["knots"][0] = [data["stretches"][1]["knots"][0][0] + 0.05, data["stretches"][1]["knots"][0][1]]
    report = check_result(room().to_dict(), data)
    assert not report.ok and any("does not start where" in p for p in report.problems)


def test_turn_in_place_settings_are_checked() -> None:
    with pytest.raises(SettingsError, match="turn_in_place"):
        sp.plan(room(), footprint=RECT, turn_in_place="mid")
    with pytest.raises(SettingsError, match="rotation_penalty"):
        sp.plan(room(), footprint=RECT, turn_in_place="anywhere", rotation_penalty=-1.0)


def test_replan_follows_the_rest_of_a_motion_of_drives() -> None:
    sc = room()
    world = sp.prepare(sc)
    res = sp.plan(sc, footprint=RECT, turn_in_place="anywhere", world=world, **YAWS)
    assert isinstance(res.spline, Stretches)
    u = float(res.spline.offsets[1] + 0.5 * res.spline.curves[1].duration)  # half-way along the second drive
    here = res.spline(u)
    yaw = float(res.spline.yaw(u))
    out = sp.replan(res, here, world=world, yaw=yaw)
    assert out.kept, out.reason
    assert out.remaining == pytest.approx(res.spline.length() - float(res.spline.length_at_param(u)), rel=1e-9)


def test_a_reverse_drive_is_certified_with_the_body_facing_back() -> None:
    """Forward east, then back west-north-west at a cusp (the same tangent line, the heading going
    on): the reverse drive's swept area is the robot's, heading away from its travel. A body
    longer in front than behind tells the two apart; the certificate brackets a dense shapely oracle."""
    body = [[0.7, 0.25], [-0.2, 0.25], [-0.2, -0.25], [0.7, -0.25]]
    fwd = PathSpline(np.array([[1.0, 2.0], [2.0, 2.0]]), end_tangent=np.array([1.0, 0.0]))
    back = PathSpline(np.array([[2.0, 2.0], [1.4, 2.3]]), start_tangent=np.array([-0.8, 0.0]))
    m = Stretches((fwd, back), (1, -1))
    np.testing.assert_allclose(m.joins[0, 2:], [0.0, 0.0], atol=1e-12)  # no turn at the cusp
    sc = sp.Scenario((0, 0, 4, 4), (1.0, 2.0), (1.4, 2.3), [sp.Circle((2.35, 2.55), 0.05)])
    checker = CollisionChecker(sc)
    cert = certify_stretches(m, checker, body)
    poses = stretches_poses(m, start_yaw=None, goal_yaw=None, step=0.002, turn_step=0.002)
    travel = back(back.duration, 1)
    assert math.cos(poses[-1, 2] - math.atan2(travel[1], travel[0])) < -0.99  # it faces away from where it goes
    oracle = oracle_distance(sc, poses, Footprint(body))
    assert cert.collision_free
    assert cert.min_clearance_lower <= oracle + 1e-9
    assert oracle <= cert.min_clearance + 1e-3
    turned = certify_stretches(Stretches((fwd, back), (1, 1)), checker, body)  # as if driven forward: turns 180
    assert turned.min_clearance != pytest.approx(cert.min_clearance, abs=1e-3)

"""Issue 25: the swept-area certificate of a polygon footprint, against a dense shapely oracle."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import splinepath as sp
from splinepath.curves.piecewise import PiecewiseCubic
from splinepath.errors import ScenarioError
from splinepath.verify.certificate import CertificateStatus
from splinepath.verify.footprint import certify_footprint, curve_heading
from splinepath.world.collision import CollisionChecker
from splinepath.world.shapes.footprint import Footprint

RECT = [[0.45, 0.25], [-0.45, 0.25], [-0.45, -0.25], [0.45, -0.25]]
#: a concave footprint: a U open to the front (a tug's fork)
FORK = [[0.5, 0.3], [-0.3, 0.3], [-0.3, -0.3], [0.5, -0.3], [0.5, -0.15], [0.0, -0.15], [0.0, 0.15], [0.5, 0.15]]


def line(a: tuple[float, float], b: tuple[float, float]) -> PiecewiseCubic:
    p, q = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return PiecewiseCubic.from_bezier(np.array([[p, p + (q - p) / 3, p + 2 * (q - p) / 3, q]]),
                                      np.array([0.0, float(np.hypot(*(q - p)))]))


def corridor(width: float) -> sp.Scenario:
    return sp.Scenario((0, 0, 6, 2), (0.6, 1.0), (5.4, 1.0),
                       [sp.Rectangle(1.5, 0, 4.5, 1 - width / 2), sp.Rectangle(1.5, 1 + width / 2, 4.5, 2)])


def oracle(sc: sp.Scenario, curve: PiecewiseCubic, fp: Footprint, n: int = 3000,
           start_yaw: float | None = None, goal_yaw: float | None = None) -> tuple[float, list[tuple[float, float, float]]]:
    """The smallest distance (shapely) from the footprint, posed densely along the motion, to the
    obstacles and outside the domain; and the poses."""
    s = np.linspace(curve.breakpoints[0], curve.breakpoints[-1], n)
    xy = curve(s)
    yaw = curve_heading(curve, s)
    poses = list(zip(xy[:, 0], xy[:, 1], yaw))
    for where, fr, to in ((0, start_yaw, yaw[0]), (-1, yaw[-1], goal_yaw)):
        if fr is None or to is None:
            continue
        d = math.remainder(to - fr, 2 * math.pi)
        poses += [(xy[where, 0], xy[where, 1], fr + d * u) for u in np.linspace(0, 1, 200)]
    obstacles = shapely.union_all([shapely.box(*o.bounds) if isinstance(o, sp.Rectangle)
                                   else shapely.Point(o.center).buffer(o.radius, quad_segs=256)
                                   for o in sc.obstacles] + [shapely.box(-1e3, -1e3, 1e3, 1e3).difference(shapely.box(*sc.domain))])
    polys = shapely.polygons(fp.posed(*np.array(poses).T))
    return float(shapely.distance(polys, obstacles).min()), poses


@pytest.mark.parametrize("width,expected", [(0.6, "certified"), (0.52, "certified"), (0.5, "collision"),
                                            (0.45, "collision")])
def test_a_rectangle_through_a_corridor(width: float, expected: str) -> None:
    sc = corridor(width)
    cert = certify_footprint(line(sc.start, sc.goal), CollisionChecker(sc), RECT)
    assert cert.status.value == expected
    if expected == "certified":
        assert cert.min_clearance_lower == pytest.approx((width - 0.5) / 2, abs=1e-9)
    else:
        w = cert.witness
        assert w is not None and w.clearance == 0.0 and w.obstacle in (0, 1) and not w.turning
        assert abs(abs(w.body_point[1]) - 0.25) < 1e-9  # a side of the body touches the wall


def test_an_obstacle_wholly_inside_the_footprint_is_caught() -> None:
    sc = sp.Scenario((0, 0, 6, 2), (0.6, 1.0), (5.4, 1.0), [sp.Circle((3.0, 1.05), 0.01)])
    checker = CollisionChecker(sc)
    cert = certify_footprint(line(sc.start, sc.goal), checker, RECT)
    assert cert.status is CertificateStatus.COLLISION and cert.witness is not None
    assert cert.witness.obstacle == 0 and cert.witness.clearance == 0.0
    assert math.dist(cert.witness.point, (3.0, 1.04)) < 1e-6  # the obstacle's point nearest the robot
    # the disc certificate of the path itself passes it: the point robot misses it
    assert sp.certify(line(sc.start, sc.goal), checker).collision_free
    # a fork whose gap the obstacle passes through is clear of it
    slot = sp.Scenario((0, 0, 6, 2), (0.6, 1.0), (5.4, 1.0), [sp.Circle((3.0, 1.0), 0.05)])
    assert certify_footprint(line((0.6, 1.0), (2.8, 1.0)), CollisionChecker(slot), FORK).collision_free
    assert not certify_footprint(line((0.6, 1.0), (3.4, 1.0)), CollisionChecker(slot), FORK).collision_free


def test_turns_in_place_are_certified_too() -> None:
    sc = sp.Scenario((0, 0, 6, 2), (0.6, 1.0), (5.4, 1.0), [sp.Rectangle(0.0, 1.3, 1.2, 2)])
    path, checker = line(sc.start, sc.goal), CollisionChecker(sc)
    assert certify_footprint(path, checker, RECT, start_yaw=0.0).collision_free
    cert = certify_footprint(path, checker, RECT, start_yaw=math.pi / 2)  # the body swings into the wall
    assert cert.status is CertificateStatus.COLLISION and cert.witness is not None and cert.witness.turning
    assert certify_footprint(path, checker, RECT, goal_yaw=math.pi / 2).collision_free  # room at the goal


def test_a_wrong_footprint_certifies_what_the_true_one_does_not() -> None:
    sc = corridor(0.55)
    path, checker = line(sc.start, sc.goal), CollisionChecker(sc)
    small = [[0.45, 0.2], [-0.45, 0.2], [-0.45, -0.2], [0.45, -0.2]]
    wide = [[0.45, 0.3], [-0.45, 0.3], [-0.45, -0.3], [0.45, -0.3]]
    assert certify_footprint(path, checker, small).collision_free
    assert certify_footprint(path, checker, wide).status is CertificateStatus.COLLISION
    # with a clearance the rectangle that fits (0.025 m to spare) does not keep 0.03
    assert certify_footprint(path, checker, RECT).collision_free
    assert not certify_footprint(path, checker.with_clearance(0.03), RECT).collision_free


def test_a_near_pure_rotation_is_bounded() -> None:
    """A tight hairpin (radius 0.05 m): the heading swings by pi within 0.16 m of path."""
    theta = np.linspace(-math.pi / 2, math.pi / 2, 9)
    pts = np.column_stack([2.0 + 0.05 * np.cos(theta), 1.0 + 0.05 * np.sin(theta)])
    pts = np.vstack([[1.0, 0.95], pts, [1.0, 1.05]])
    from splinepath.curves.spline import PathSpline

    curve = PathSpline(pts)
    sc = sp.Scenario((0, 0, 4, 2), tuple(pts[0]), tuple(pts[-1]), [sp.Rectangle(2.0, 1.55, 2.2, 1.7)])
    checker = CollisionChecker(sc)
    cert = certify_footprint(curve, checker, RECT)
    best, _ = oracle(sc, curve, Footprint(RECT), n=8000)  # type: ignore[arg-type]
    assert cert.status is not CertificateStatus.UNDECIDED
    assert cert.collision_free == (best > 0.0)
    if cert.collision_free:
        assert cert.min_clearance_lower <= best + 1e-9


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 100_000), concave=st.booleans(), clearance=st.sampled_from([0.0, 0.02]),
       turns=st.booleans())
def test_the_certificate_agrees_with_a_dense_oracle(seed: int, concave: bool, clearance: float, turns: bool) -> None:
    rng = np.random.default_rng(seed)
    obstacles: list[sp.Rectangle | sp.Circle] = []
    for _ in range(int(rng.integers(3, 9))):
        x, y = rng.uniform(0.5, 5.5), rng.uniform(0.3, 3.7)
        if rng.random() < 0.5:
            w, h = rng.uniform(0.01, 0.4, 2)  # some small enough to sit inside the footprint
            obstacles.append(sp.Rectangle(float(x), float(y), float(x + w), float(y + h)))
        else:
            obstacles.append(sp.Circle((float(x), float(y)), float(rng.uniform(0.01, 0.2))))
    ctrl = np.column_stack([np.linspace(0.8, 5.2, 7), 2.0 + rng.uniform(-1.0, 1.0, 7)])
    cps = np.array([[ctrl[k], ctrl[k] + (ctrl[k + 1] - ctrl[k]) * f1 + n1, ctrl[k + 1] - (ctrl[k + 1] - ctrl[k]) * f1 + n2,
                     ctrl[k + 1]] for k in range(3) for f1, n1, n2 in [(0.33, rng.normal(0, 0.1, 2), rng.normal(0, 0.1, 2))]])
    cps[1, 0], cps[2, 0] = cps[0, 3], cps[1, 3]  # join the pieces
    cps = cps[:3]
    curve = PiecewiseCubic.from_bezier(cps, np.array([0.0, 1.0, 2.0, 3.0]))
    ends = np.array([cps[0, 0], cps[-1, 3]])
    obstacles = [o for o in obstacles if not any(  # the ends outside every obstacle (a Scenario's rule)
        o.bounds[0] - 1e-3 <= x <= o.bounds[2] + 1e-3 and o.bounds[1] - 1e-3 <= y <= o.bounds[3] + 1e-3
        for x, y in ends)]
    sc = sp.Scenario((0, 0, 6, 4), tuple(cps[0, 0]), tuple(cps[-1, 3]), obstacles)
    fp = Footprint(FORK if concave else RECT)
    yaw0, yaw1 = (float(rng.uniform(-math.pi, math.pi)), float(rng.uniform(-math.pi, math.pi))) if turns else (None, None)
    checker = CollisionChecker(sc, clearance=clearance)
    cert = certify_footprint(curve, checker, fp, start_yaw=yaw0, goal_yaw=yaw1)
    best, _ = oracle(sc, curve, fp, start_yaw=yaw0, goal_yaw=yaw1)
    slack = 2e-3  # the oracle samples: it can miss a graze by this much
    if cert.status is CertificateStatus.CERTIFIED:
        assert best > clearance - 1e-9
        assert cert.min_clearance_lower <= best + 1e-9
    elif cert.status is CertificateStatus.COLLISION:
        w = cert.witness
        assert w is not None
        posed = shapely.Polygon(fp.posed(w.x, w.y, w.yaw)[0])
        assert w.clearance <= clearance
        assert checker.polygons_clearance(fp.posed(w.x, w.y, w.yaw))[0] == pytest.approx(
            w.clearance, abs=1e-12) and posed.is_valid
    if best < clearance - slack:
        assert cert.status is CertificateStatus.COLLISION
    if best > clearance + slack:
        assert cert.status is CertificateStatus.CERTIFIED


@pytest.mark.parametrize("value,match", [
    ([[0, 0], [1, 0]], "at least 3 points"),
    ([[0, 0], [1, 1], [1, 0], [0, 1]], "self-intersecting"),
    ([[0, 0], [1, 0], [2, 0]], "zero area"),
    ([[0, 0], [1, 0], [float("nan"), 1]], "non-finite"),
    ("[[0, 0], [1, 0]", "list of \\[x, y\\] points"),
])
def test_a_bad_footprint_is_one_sentence(value: object, match: str) -> None:
    with pytest.raises(ScenarioError, match=match):
        Footprint.parse(value)


def test_nav2s_string_form_and_orientation() -> None:
    fp = Footprint.parse("[[0.45, 0.25], [0.45, -0.25], [-0.45, -0.25], [-0.45, 0.25]]")  # clockwise
    assert fp.area == pytest.approx(0.45) and fp.radius == pytest.approx(math.hypot(0.45, 0.25))
    posed = fp.posed(1.0, 2.0, math.pi / 2)[0]
    assert shapely.Polygon(posed).equals(shapely.box(0.75, 1.55, 1.25, 2.45))


def test_check_sweeps_the_footprint_of_a_plan_and_agrees_with_the_certificate() -> None:
    """A plan along a 0.6 m corridor: the 0.5 m wide body passes, a 0.62 m one does not; the
    independent check (shapely) and the certificate say the same, and so does ``--footprint``."""
    import json

    from splinepath.io.files import result_to_dict
    from splinepath.verify.check import check_result

    sc = sp.Scenario((0, 0, 6, 2), (0.6, 1.0), (5.4, 1.0),
                     [sp.Rectangle(1.5, 0, 4.5, 0.7), sp.Rectangle(1.5, 1.3, 4.5, 2)])
    res = sp.plan(sc, seed=0, clearance=0.26)
    assert res.collision_free
    as_json = json.loads(json.dumps(result_to_dict(res)))
    world = json.loads(json.dumps(sc.to_dict()))
    checker = CollisionChecker(sc)
    wide = [[0.45, 0.31], [-0.45, 0.31], [-0.45, -0.31], [0.45, -0.31]]
    for fp, fits in ((RECT, True), (wide, False)):
        report = check_result(world, as_json, clearance=0.0, shape="disc", footprint=json.dumps(fp))
        assert report.footprint is not None and report.footprint.ok is fits and report.ok is fits
        assert certify_footprint(res.spline, checker, fp).collision_free is fits
        if fits:
            assert report.footprint.min_clearance == pytest.approx(0.05, abs=2e-3)
        else:
            assert "the footprint enters an obstacle" in report.summary()
    # turning in place at the start to face the wall behind: the body's corner swings into nothing
    # here (the corridor starts 0.45 m ahead), both say clear
    report = check_result(world, as_json, clearance=0.0, shape="disc", footprint=RECT, start_yaw=math.pi)
    assert report.footprint is not None and report.footprint.ok
    assert certify_footprint(res.spline, checker, RECT, start_yaw=math.pi).collision_free


def test_the_motion_poses_and_its_figure() -> None:
    from splinepath.io.footprint_plots import plot_footprint_motion, swept_area
    from splinepath.io.plotting import new_figure
    from splinepath.verify.footprint import motion_poses

    sc = corridor(0.6)
    path = line(sc.start, sc.goal)
    poses = motion_poses(path, start_yaw=math.pi / 2, goal_yaw=-math.pi / 2, step=0.01)
    assert np.allclose(poses[0], [0.6, 1.0, math.pi / 2]) and np.allclose(poses[-1], [5.4, 1.0, -math.pi / 2])
    assert (np.abs(np.diff(poses[:, 2])) <= 0.01 + 1e-12).all()  # the turns as dense as the drive
    area = swept_area(RECT, poses)
    assert area.bounds[0] < 0.6 - 0.25 + 1e-9 and area.bounds[2] > 5.4 + 0.25 - 1e-9  # the turns swept too
    fig, (ax,) = new_figure(1, 1)
    plot_footprint_motion(sc, RECT, poses, ax, every=1.0)
    assert len(ax.patches) >= 3 and len(ax.lines) >= 6  # obstacles, border, swept area; footprints, path


@pytest.mark.parametrize("start_yaw,goal_yaw", [(3.0, None), (None, 3.0), (-3.0, 3.0), (3.0, -3.0), (0.0, math.pi)])
def test_turns_across_the_heading_wrap_are_checked_as_turns(start_yaw: float | None, goal_yaw: float | None) -> None:
    """A curve heading about -3.1 rad (leftward) and an end yaw of +-3.0 across the wrap: the
    independent check's turn once ended 2 pi away from the drive's heading and counted that jump as
    a half turn's bulge (a clear motion reported as entering an obstacle, seen by
    benchmarks/footprint_fuzz.py); motion_poses had the same 2 pi jump."""
    import json

    from splinepath.io.files import result_to_dict
    from splinepath.verify.check import check_result
    from splinepath.verify.footprint import motion_poses

    sc = sp.Scenario((0, 0, 6, 2), (5.4, 1.1), (0.6, 0.9), [sp.Rectangle(2.8, 1.7, 3.2, 2.0)])
    res = sp.plan(sc, seed=0)
    world, as_json = json.loads(json.dumps(sc.to_dict())), json.loads(json.dumps(result_to_dict(res)))
    report = check_result(world, as_json, clearance=0.0, shape="disc", footprint=RECT, start_yaw=start_yaw,
                          goal_yaw=goal_yaw)
    assert report.footprint is not None and report.footprint.ok, report.summary()
    cert = certify_footprint(res.spline, CollisionChecker(sc), RECT, start_yaw=start_yaw, goal_yaw=goal_yaw)
    assert cert.collision_free
    # the check's clearance (the box's, 0.08-0.12 m) brackets with the certificate's
    assert cert.min_clearance_lower - 1e-3 <= report.footprint.min_clearance <= cert.min_clearance + 1e-3
    poses = motion_poses(res.spline, start_yaw=start_yaw, goal_yaw=goal_yaw, step=0.01)
    assert (np.abs(np.diff(poses[:, 2])) <= 0.01 + 1e-9).all()
    if start_yaw is not None:
        assert poses[0, 2] == start_yaw
    if goal_yaw is not None:
        assert math.remainder(poses[-1, 2] - goal_yaw, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)

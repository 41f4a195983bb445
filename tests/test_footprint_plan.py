"""Issue 25: ``plan`` for a robot with a polygon footprint (``robot: footprint``, ``--footprint``, ``footprint=``)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
import yaml
from typer.testing import CliRunner

import splinepath as sp
from splinepath.cli import app
from splinepath.errors import MotionError, NoPathExists, NoPathFound, SettingsError, StartInCollision
from splinepath.io.files import result_to_dict
from splinepath.verify.check import check_result
from .test_pose_search import RECT, oracle_distance, polygons, slot, two_routes

from shapely.geometry import box

ROOT = Path(__file__).resolve().parent.parent


def scenario_mapping(sc: sp.Scenario) -> dict[str, object]:
    """The scenario as a file's mapping."""
    return json.loads(json.dumps(sc.to_dict()))


def test_a_slot_the_body_passes_heading_through_it_turning_in_place() -> None:
    sc = slot(0.62)
    res = sp.plan(sc, footprint=RECT, start_yaw=0.0, goal_yaw=math.pi, seed=3)
    assert res.certified and res.footprint is not None
    assert res.footprint.route == "pose_search"  # the covering disc (1.03 m) cannot pass 0.62 m
    assert res.footprint.certificate.collision_free and res.certificate.collision_free
    assert res.footprint.inscribed_length <= res.metrics.length
    out = result_to_dict(res)
    json.dumps(out)
    poses = np.asarray(out["poses"])
    assert poses[0, 2] == 0.0 and math.isclose(math.remainder(poses[-1, 2] - math.pi, 2 * math.pi), 0.0, abs_tol=1e-9)
    steps = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    assert (steps[:3] == 0).all() and (steps[-3:] == 0).all()  # the turns in place: runs of poses at one point
    fp = sp.Footprint(RECT)
    assert oracle_distance(sc, poses, fp) > 0.0
    # dense: no footprint point moves more than 1 cm between two samples of the curve
    dense = np.asarray(out["dense_path"])
    yaw = np.unwrap(res.spline.yaw(sp_params(res.spline, dense)))
    posed = fp.posed(dense[:, 0], dense[:, 1], yaw)
    assert np.hypot(*np.diff(posed, axis=0).transpose(2, 0, 1)).max() <= 0.01 + 1e-9
    assert out["footprint"]["certificate"]["status"] == "certified"
    assert out["request"]["robot"]["footprint"] == [list(v) for v in fp.vertices]
    report = check_result(scenario_mapping(sc), out)  # the footprint and headings read from the request
    assert report.ok and report.footprint is not None, report.problems


def sp_params(spline: sp.PathSpline, pts: np.ndarray) -> np.ndarray:
    """The parameters of points on the curve (nearest of a fine sampling, refined by the chord)."""
    t = np.linspace(0, spline.duration, 200_001)
    xy = spline(t)
    from scipy.spatial import cKDTree

    return t[cKDTree(xy).query(pts)[1]]


def test_the_body_takes_the_long_route_and_the_same_seed_gives_the_same_path() -> None:
    sc = two_routes()
    a = sp.plan(sc, footprint=RECT, seed=1)
    assert a.certified and a.footprint is not None and a.footprint.route == "pose_search"
    assert a.dense_path[:, 1].max() < 3.7  # not the short route the inscribed disc takes
    assert a.metrics.length < a.footprint.covering_length  # shorter than the covering disc's plan
    b = sp.plan(sc, footprint=RECT, seed=1)
    assert np.array_equal(a.spline.knots, b.spline.knots)


def test_where_the_covering_disc_passes_near_the_shortest_its_plan_is_certified_for_the_body() -> None:
    sc = slot(1.2)  # the covering disc, 1.03 m across, passes
    res = sp.plan(sc, footprint=RECT, start_yaw=1.0, seed=2)
    assert res.certified and res.footprint is not None and res.footprint.route == "covering_disc"
    assert res.footprint.certificate.min_clearance_lower > 0 and not res.footprint.search  # no search ran
    forced = sp.plan(sc, footprint=RECT, start_yaw=1.0, seed=2, footprint_search="poses")
    assert forced.footprint is not None and forced.footprint.search["status"] == "found"
    assert forced.certified and forced.footprint.route == "pose_search"
    assert forced.metrics.length >= forced.footprint.inscribed_length - 1e-9


def test_no_path_is_proven_or_stated_at_the_resolution() -> None:
    with pytest.raises(NoPathExists, match="inscribed"):
        sp.plan(slot(0.45), footprint=RECT, seed=1)
    free = shapely.union_all([box(0, 0, 1.3, 1.3), box(1.3, 0.35, 2.3, 0.95), box(1.7, 0.95, 2.3, 2.7),
                              box(1.2, 2.7, 4, 4)])
    sc = sp.Scenario((0, 0, 4, 4), (0.65, 0.65), (2.6, 3.35), polygons(box(0, 0, 4, 4).difference(free)))
    with pytest.raises(NoPathFound, match=r"resolution \(0.1 m, 10 deg\)"):
        sp.plan(sc, footprint=RECT, seed=1, pose_resolution=0.1, heading_bins=36)
    with pytest.raises(StartInCollision, match="inscribed disc"):
        sp.plan(sp.Scenario((0, 0, 4, 4), (0.15, 0.8), (2.0, 3.2), slot(0.7).obstacles), footprint=RECT, seed=1)


@pytest.mark.parametrize("value,match", [
    ([[0, 0], [1, 0]], "at least 3 points"),
    ([[0, 0], [1, 1], [1, 0], [0, 1]], "self-intersecting"),
    ([[0, 0], [1, 0], [2, 0]], "zero area"),
    ([[0, 0], [1, float("inf")], [0, 1]], "non-finite"),
    ("[[0, 0], [1, 0]", "list of \\[x, y\\] points"),
])
def test_a_bad_footprint_is_refused_in_one_sentence(value: object, match: str) -> None:
    with pytest.raises(SettingsError, match=match):
        sp.plan(slot(0.7), footprint=value, seed=1)


def test_a_footprint_with_a_radius_or_the_paper_method_is_refused_saying_why() -> None:
    with pytest.raises(SettingsError, match="disc \\(radius\\) or a polygon \\(footprint\\), not both"):
        sp.plan(slot(0.7), footprint=RECT, radius=0.3, seed=1)
    with pytest.raises(SettingsError, match="'certified' method"):
        sp.plan(slot(0.7), footprint=RECT, method="paper", seed=1)
    with pytest.raises(SettingsError, match="not planned for a footprint"):
        sp.plan(slot(0.7), footprint=RECT, planner="rrt_star", seed=1)
    with pytest.raises(SettingsError, match="footprint_search"):
        sp.plan(slot(0.7), footprint=RECT, footprint_search="grid", seed=1)


def test_the_scenario_files_robot_footprint_and_the_command_line(tmp_path: Path) -> None:
    data = scenario_mapping(slot(0.62))
    data["robot"] = {"footprint": RECT, "start_yaw": 0.0}
    path = tmp_path / "slot.yaml"
    path.write_text(yaml.safe_dump(data))
    sc = sp.load_scenario(path)
    res = sp.plan(sc, seed=1)
    assert res.footprint is not None and res.certified and res.request is not None
    assert res.request.sources["footprint"] == "file"
    out = tmp_path / "r.json"
    runner = CliRunner()
    nav2 = "[[0.45, 0.25], [-0.45, 0.25], [-0.45, -0.25], [0.45, -0.25]]"  # Nav2's string form
    png = tmp_path / "r.png"
    done = runner.invoke(app, ["plan", str(path), "--seed", "1", "--footprint", nav2, "--goal-yaw", "3.14159",
                               "--output", str(out), "--plot", str(png)])
    assert done.exit_code == 0, done.output
    assert png.stat().st_size > 10_000  # the swept area and the footprint along the curve
    assert "inscribed disc" in done.output and "swept area certified" in done.output
    checked = runner.invoke(app, ["check", str(path), str(out)])
    assert checked.exit_code == 0 and "footprint swept" in checked.output, checked.output
    shut = tmp_path / "shut.yaml"
    shut.write_text(yaml.safe_dump(scenario_mapping(slot(0.45))))
    refused = runner.invoke(app, ["plan", str(shut), "--seed", "1", "--footprint", nav2])
    assert refused.exit_code == 4 and "no path exists" in refused.output
    both = runner.invoke(app, ["plan", str(shut), "--footprint", nav2, "--radius", "0.2"])
    assert both.exit_code == 1 and "not both" in both.output


def test_a_footprint_on_nav2s_depot_map() -> None:
    m = sp.load_map(ROOT / "tests/data/maps/nav2-depot/depot.yaml") if hasattr(sp, "load_map") else None
    from splinepath.world.maps import load_map, scenario_from_map

    m = load_map(ROOT / "tests/data/maps/nav2-depot/depot.yaml")
    sc = scenario_from_map(m, (4.0, 8.0), (9.0, 8.0))
    res = sp.plan(sc, footprint=[[0.45, 0.3], [-0.45, 0.3], [-0.45, -0.3], [0.45, -0.3]], seed=1)
    assert res.certified and res.footprint is not None


def test_a_replan_keeps_a_footprint_path_only_while_the_body_still_clears_it() -> None:
    sc = slot(0.8)
    world = sp.prepare(sc)
    current = sp.plan(sc, world=world, footprint=RECT, seed=1)
    assert current.certified and current.footprint is not None
    kept = sp.replan(current, sc.start, world=world)
    assert kept.kept, kept.reason
    x = float(current.spline(np.array([current.spline.duration * 0.8]))[0, 0])
    world.update(add=[sp.Rectangle(x + 0.12, 2.7, x + 0.16, 2.74)])  # off the curve, inside the body's sweep
    again = sp.replan(current, sc.start, world=world)
    assert not again.kept and "not collision-free" in again.reason


@pytest.mark.parametrize("seed", range(6))
def test_what_plan_certifies_for_a_random_body_in_a_random_world_the_independent_check_passes(seed: int) -> None:
    """Random rectangles, a random convex or concave body: whatever ``plan`` certifies, shapely's
    swept hulls (``splinepath check``) find clear; what it refuses, it refuses with a plan error."""
    rng = np.random.default_rng(seed)
    obstacles = []
    for _ in range(rng.integers(3, 8)):
        x, y = rng.uniform(0.5, 4.5, 2)
        w, h = rng.uniform(0.05, 0.8, 2)
        obstacles.append(sp.Rectangle(x, y, min(x + w, 5.0), min(y + h, 5.0)))
    length, width = rng.uniform(0.3, 0.7), rng.uniform(0.2, 0.4)
    body = [[length / 2, width / 2], [-length / 2, width / 2], [-length / 2, -width / 2], [length / 2, -width / 2]]
    if seed % 2:  # a notch in the front: concave
        body = [[length / 2, width / 2], [-length / 2, width / 2], [-length / 2, -width / 2], [length / 2, -width / 2],
                [length / 2, -width / 6], [length / 6, -width / 6], [length / 6, width / 6], [length / 2, width / 6]]
    sc = sp.Scenario((0, 0, 5, 5), (0.5, 0.5), (4.5, 4.5), obstacles)
    try:
        res = sp.plan(sc, footprint=body, seed=seed, start_yaw=float(rng.uniform(-3, 3)))
    except (NoPathFound, StartInCollision, sp.GoalInCollision):
        return
    if not res.certified:
        return
    report = check_result(scenario_mapping(sc), json.loads(json.dumps(result_to_dict(res))))
    assert report.ok and report.footprint is not None, report.problems
    assert report.footprint.min_clearance >= -1e-9


def test_the_turns_in_place_are_timed_within_the_yaw_limits() -> None:
    res = sp.plan(slot(0.62), footprint=RECT, start_yaw=0.0, goal_yaw=math.pi, v_max=0.5, a_max=0.5, omega_max=1.0,
                  alpha_max=2.0, seed=0)
    traj = res.trajectory
    assert traj is not None and traj.start_turn is not None and traj.goal_turn is not None
    first, last = traj.turn_durations
    assert first > 0 and last > 0 and traj.duration == pytest.approx(first + traj.profile.duration + last)
    smp = traj.stream(200.0)
    yaw = np.unwrap(smp.yaw)
    assert yaw[0] == 0.0 and math.isclose(math.remainder(yaw[-1] - math.pi, 2 * math.pi), 0, abs_tol=1e-9)
    rate = np.diff(yaw) / np.diff(smp.t)
    assert np.abs(rate).max() <= 1.0 + 1e-6  # omega_max
    turning = smp.t < first
    assert (smp.v[turning] == 0).all() and np.ptp(smp.xy[turning], axis=0).max() == 0.0  # on the spot, at rest
    assert np.abs(np.diff(smp.omega[turning])).max() <= 2.0 / 200 + 1e-9  # alpha_max
    out = result_to_dict(res)
    assert [t["where"] for t in out["trajectory"]["turns_in_place"]] == ["start", "goal"]
    with pytest.raises(MotionError, match="starts at rest"):
        sp.plan(slot(0.62), footprint=RECT, start_yaw=0.0, v_max=0.5, start_speed=0.2, seed=0)

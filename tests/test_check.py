"""check.py: the independent checker passes what the planner certifies and fails what collides."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.interpolate import CubicSpline
from typer.testing import CliRunner

import splinepath as sp
from splinepath.verify.check import CheckInputError, check_files, check_result
from splinepath.cli import app
from splinepath.errors import EXIT_NOT_PROVEN
from splinepath.io import result_to_dict

runner = CliRunner()


def as_json(data: Any) -> Any:
    return json.loads(json.dumps(data))


def handmade(knots: list[list[float]], *, clearance: float = 0.0, shape: str = "square", n: int = 2000) -> dict[str, Any]:
    """A result as the planner writes it, for the natural spline through ``knots`` (chord-length parameters)."""
    k = np.asarray(knots, dtype=float)
    t = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(k, axis=0).T))])
    dense = CubicSpline(t, k, bc_type="natural")(np.linspace(0, t[-1], n))
    dense[0], dense[-1] = k[0], k[-1]
    return {
        "knots": k.tolist(), "knot_params": t.tolist(), "dense_path": dense.tolist(),
        "clearance": clearance, "clearance_shape": shape,
    }


WORLD = {
    "domain": [0, 0, 1, 1],
    "start": [0.1, 0.5],
    "goal": [0.9, 0.5],
    "obstacles": [
        {"type": "rectangle", "bounds": [0.45, 0.0, 0.55, 0.3]},
        {"type": "circle", "center": [0.3, 0.8], "radius": 0.05},
        {"type": "polygon", "vertices": [[0.6, 0.6], [0.9, 0.6], [0.9, 0.9], [0.6, 0.9]],
         "holes": [[[0.7, 0.7], [0.8, 0.7], [0.8, 0.8], [0.7, 0.8]]]},
    ],
}


@pytest.mark.parametrize(
    ("clearance", "shape"), [(0.0, "square"), (0.02, "square"), (0.02, "disc")]
)
def test_planner_results_pass(clearance: float, shape: str) -> None:
    for key in ("1", "4"):
        sc = sp.bundled(key)
        result = sp.plan(sc, seed=1, clearance=clearance, clearance_shape=shape)
        assert result.collision_free
        report = check_result(as_json(sc.to_dict()), as_json(result_to_dict(result)))
        assert report.ok, report.summary()
        assert report.clearance == clearance and report.shape == shape
        assert report.min_clearance_lower >= clearance - 1e-9


def test_the_paper_method_s_cut_corner_fails() -> None:
    sc = sp.bundled(1)
    result = sp.plan(sc, method="paper", seed=1, rrt_iterations=600)
    assert not result.collision_free
    report = check_result(as_json(sc.to_dict()), as_json(result_to_dict(result)))
    assert not report.ok and report.violation is not None
    assert report.min_clearance < 0  # a point of the curve inside an obstacle
    assert "enters an obstacle" in report.summary()


def test_a_straight_line_through_each_obstacle_kind_fails() -> None:
    through_rect = handmade([[0.1, 0.2], [0.9, 0.2]])
    through_circle = handmade([[0.1, 0.8], [0.5, 0.8]])
    through_polygon = handmade([[0.5, 0.65], [0.95, 0.65]])
    for res in (through_rect, through_circle, through_polygon):
        w = dict(WORLD, start=res["knots"][0], goal=res["knots"][-1])
        report = check_result(w, res)
        assert not report.ok, report.summary()
        assert report.violation is not None


def test_a_clear_curve_passes_and_the_hole_is_free() -> None:
    res = handmade([[0.1, 0.5], [0.5, 0.45], [0.9, 0.5]])
    report = check_result(WORLD, res)
    assert report.ok, report.summary()
    inside_hole = handmade([[0.72, 0.75], [0.78, 0.75]])
    assert check_result(dict(WORLD, start=[0.72, 0.75], goal=[0.78, 0.75]), inside_hole).ok
    # with a clearance larger than the gap to the rectangle (0.45 - 0.3 = 0.15), it fails
    assert not check_result(WORLD, res, clearance=0.2).ok


def test_square_and_disc_differ_at_a_corner() -> None:
    # a line past the corner (0.55, 0.3) of the rectangle, 0.025 m away diagonally:
    # Euclidean 0.025 > 0.02 passes; the grown square (corner at 0.57, 0.32) is entered
    d = 0.025 / np.sqrt(2)
    p, q = [0.55 + d - 0.2, 0.3 + d + 0.2], [0.55 + d + 0.2, 0.3 + d - 0.2]
    res = handmade([p, q])
    w = dict(WORLD, start=p, goal=q, obstacles=WORLD["obstacles"][:1])
    assert check_result(w, res, clearance=0.02, shape="disc").ok
    assert not check_result(w, res, clearance=0.02, shape="square").ok
    res["clearance"] = 0.02
    assert not check_result(w, res).ok  # the result's own model: square


def test_ends_and_dense_path_are_checked() -> None:
    res = handmade([[0.1, 0.5], [0.5, 0.45], [0.9, 0.5]])
    assert not check_result(dict(WORLD, goal=[0.9, 0.45]), res).ok
    # a dense path that cuts through the rectangle while the curve does not
    bad = dict(res, dense_path=[[0.1, 0.5], [0.5, 0.1], [0.9, 0.5]])
    report = check_result(WORLD, bad)
    assert not report.ok and any("dense path" in p for p in report.problems)


def test_malformed_input() -> None:
    res = handmade([[0.1, 0.5], [0.9, 0.5]])
    with pytest.raises(CheckInputError, match="knot_params"):
        check_result(WORLD, {k: v for k, v in res.items() if k != "knot_params"})
    with pytest.raises(CheckInputError, match="unknown type"):
        check_result(dict(WORLD, obstacles=[{"type": "blob"}]), res)
    with pytest.raises(CheckInputError, match="domain"):
        check_result(dict(WORLD, domain=[0, 0, 1]), res)


def test_cli_check(tmp_path: Path) -> None:
    out = tmp_path / "out.json"
    ok = runner.invoke(app, ["plan", "4", "--seed", "1", "-o", str(out)])
    assert ok.exit_code == 0, ok.output
    good = runner.invoke(app, ["check", "4", str(out)])
    assert good.exit_code == 0 and good.stdout.startswith("ok |"), good.output
    assert runner.invoke(app, ["check", "4", str(out), "--clearance", "0.05"]).exit_code == EXIT_NOT_PROVEN
    scen = tmp_path / "w.json"
    scen.write_text(json.dumps(WORLD))
    res = tmp_path / "bad.json"
    res.write_text(json.dumps(handmade([[0.1, 0.5], [0.5, 0.2], [0.9, 0.5]])))
    bad = runner.invoke(app, ["check", str(scen), str(res)])
    assert bad.exit_code == EXIT_NOT_PROVEN and bad.stdout.startswith("FAIL:"), bad.output
    missing = runner.invoke(app, ["check", str(scen), str(tmp_path / "none.json")])
    assert missing.exit_code == 1 and missing.stderr.startswith("splinepath: error: no result file")
    assert check_files(str(scen), str(res)).violation is not None


def test_check_rebuilds_the_planned_curve_with_its_clamped_ends() -> None:
    """A plan that fixes its end headings clamps its spline's end tangents: the check rebuilds that
    curve (knot_end_tangents), not the natural spline through the same knots (about 1 cm off here)."""
    import json as _json

    import splinepath as _sp
    from splinepath.io.files import result_to_dict as _to_dict
    from splinepath.verify.check import _curve

    res = _sp.plan(_sp.load_scenario("1"), start_yaw=1.2, goal_yaw=0.3, seed=0)
    data = _json.loads(_json.dumps(_to_dict(res)))
    assert all(t is not None for t in data["knot_end_tangents"])
    rebuilt, params = _curve(data)
    s = np.linspace(0.0, params[-1], 2001)
    assert np.abs(rebuilt(s) - res.spline(s)).max() < 1e-9
    natural = {k: v for k, v in data.items() if k != "knot_end_tangents"}
    assert np.abs(_curve(natural)[0](s) - res.spline(s)).max() > 1e-3

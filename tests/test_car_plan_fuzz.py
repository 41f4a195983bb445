"""benchmarks/car_plan_fuzz.py on a handful of its worlds: every certified car plan, judged from its
JSON alone (scipy's rebuild, shapely's posed body and sweeps, |kappa| against 1/R, the headings at
cusps and ends, the JSON's bookkeeping, splinepath check), neither collides nor turns tighter than R; the judge
can fail (a plan moved into an obstacle, a radius it does not keep, a heading turned at a cusp)."""

from __future__ import annotations

import copy
import importlib.util
import math
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest

import splinepath as sp

#: seed-0 worlds: the big car and the small one, forward only and with reverse, cusps among them
WORLDS = (1, 5, 15, 16, 20, 38)


@pytest.fixture(scope="module")
def fuzz() -> ModuleType:
    path = Path(__file__).resolve().parents[1] / "benchmarks" / "car_plan_fuzz.py"
    spec = importlib.util.spec_from_file_location("car_plan_fuzz", path)
    assert spec and spec.loader
    mod = importlib.util.module_from_spec(spec)
    sys.modules["car_plan_fuzz"] = mod
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def rows(fuzz: ModuleType) -> list[dict[str, Any]]:
    return [fuzz.run_world(0, k, 3000, check=True) for k in WORLDS]


def test_the_same_seed_gives_the_same_worlds(fuzz: ModuleType) -> None:
    a, b, c = fuzz.car_world(0, 4), fuzz.car_world(0, 4), fuzz.car_world(0, 5)
    assert a["scenario"] == b["scenario"] and a["start_yaw"] == b["start_yaw"]
    assert a["scenario"] != c["scenario"] and a["robot"] != c["robot"]


def test_no_certified_car_plan_collides_or_turns_tighter_than_r(rows: list[dict[str, Any]]) -> None:
    assert all(r["outcome"] == "certified" for r in rows), [(r["index"], r["outcome"]) for r in rows]
    assert {r["robot"] for r in rows} == {"car", "small"} and {r["reverse"] for r in rows} == {True, False}
    assert any(r["cusps"] for r in rows)  # the joins are exercised
    for r in rows:
        assert not r["colliding"] and not r["over_curvature"] and not r["other"], (r["index"], r["problems"])
        assert r["check_ok"], (r["index"], r["check_problems"])  # splinepath check agrees
        assert r["length"] >= r["bound"] * (1 - 1e-9)  # no car path beats the free-space Reeds-Shepp/Dubins bound


def _plan(fuzz: ModuleType, k: int) -> tuple[dict[str, Any], dict[str, Any]]:
    w = fuzz.car_world(0, k)
    res = sp.plan(w["scenario"], model="car", footprint=w["footprint"].tolist(), min_turn_radius=w["radius"],
                  start_yaw=w["start_yaw"], goal_yaw=w["goal_yaw"], reverse=w["reverse"], seed=0, pose_budget=3000)
    assert res.certified
    return sp.result_to_dict(res), w


def test_the_judge_catches_a_body_in_an_obstacle(fuzz: ModuleType) -> None:
    out, w = _plan(fuzz, 1)
    assert not fuzz.judge(out, w)["colliding"]
    moved = copy.deepcopy(out)
    inside = w["geoms"][0].representative_point()
    centre = np.array([inside.x, inside.y])
    d0 = moved["stretches"][0]
    d0["knots"] = (np.asarray(d0["knots"]) + (centre - np.asarray(d0["knots"])[len(d0["knots"]) // 2])).tolist()
    assert fuzz.judge(moved, w)["colliding"]


def test_the_judge_catches_a_tighter_turn_and_a_heading_jump(fuzz: ModuleType) -> None:
    out, w = _plan(fuzz, 5)
    assert len(out["cusps"]) >= 1
    tighter = dict(w, radius=1.05 * w["radius"])  # the plan keeps R, not a 5 % larger radius
    assert fuzz.judge(out, tighter)["over_curvature"]
    turned = copy.deepcopy(out)
    t = np.asarray(turned["stretches"][1]["knot_end_tangents"][0], dtype=float)
    c, s = math.cos(0.05), math.sin(0.05)
    turned["stretches"][1]["knot_end_tangents"][0] = [c * t[0] - s * t[1], s * t[0] + c * t[1]]
    assert any("heading jumps" in p for p in fuzz.judge(turned, w)["problems"])


def test_check_reports_a_reverse_drive_s_violation_with_the_car_s_heading(fuzz: ModuleType) -> None:
    """A car backing 1 m into a box placed behind it after planning: ``splinepath check`` finds the
    collision and reports the pose with the car's heading (0: it reverses facing +x), at which the body
    does reach the box (it reported the tangent's heading, pi)."""
    import json

    import shapely

    from splinepath.verify.check import check_result

    sc = sp.Scenario((-4, -4, 4, 4), (0.0, 0.0), (-1.0, 0.0), [])
    res = sp.plan(sc, model="car", footprint=fuzz.SMALL, min_turn_radius=fuzz.SMALL_RADIUS, start_yaw=0.0,
                  goal_yaw=0.0, seed=0)
    assert res.spline.directions == (-1,)
    scd = fuzz.scenario_mapping(sc)
    box = (-1.12, -0.05, -1.10, 0.05)  # behind the rear bumper at the goal (x = -1.15)
    scd["obstacles"] = [{"type": "rectangle", "bounds": list(box)}]
    rep = check_result(scd, json.loads(json.dumps(sp.result_to_dict(res))))
    assert not rep.ok and rep.footprint.violation is not None
    x, y, yaw = rep.footprint.violation
    assert abs(math.remainder(yaw, 2 * math.pi)) < 1e-6
    fp = np.asarray(fuzz.SMALL)
    c, s = math.cos(yaw), math.sin(yaw)
    body = shapely.Polygon(np.column_stack([x + c * fp[:, 0] - s * fp[:, 1], y + s * fp[:, 0] + c * fp[:, 1]]))
    assert body.buffer(0.05).intersects(shapely.box(*box))

"""One request: every robot field means the same from the file, a flag and a keyword; layers and conflicts."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

import splinepath as sp
from splinepath.cli import app
from splinepath.errors import SettingsError
from splinepath.motion.robot import ROBOT_FIELDS
from splinepath.pipeline import check_options, make_request

#: a small world: a wall with room to turn round it
WORLD = {"name": "lab", "domain": [0.0, 0.0, 2.0, 1.2], "start": [0.2, 0.3], "goal": [1.8, 0.3],
         "obstacles": [{"type": "rectangle", "bounds": [0.9, 0.0, 1.1, 0.7]}]}

#: a valid value of every robot field, and the fields it needs beside it
VALUES: dict[str, Any] = {
    "v_max": 0.5, "a_max": 1.0, "a_lat_max": 1.0, "omega_max": 2.0, "alpha_max": 8.0, "radius": 0.02,
    "min_turn_radius": 0.05, "track_width": 0.2, "wheel_v_max": 0.6, "wheel_a_max": 3.0, "start_speed": 0.1,
    "end_speed": 0.1, "padding": 0.01, "clearance_shape": "square", "start_yaw": 0.3, "goal_yaw": -0.2, "mass": 2.0,
    "rolling_resistance": 0.02, "efficiency": 0.7, "regeneration": True,
    "footprint": [[0.05, 0.03], [-0.05, 0.03], [-0.05, -0.03], [0.05, -0.03]],
    "model": "car", "reverse": False, "reverse_penalty": 2.0, "cusp_penalty": 0.5, "max_curvature_rate": 1000.0,
}
#: a car: what its plan needs (a turn radius, a footprint, both yaws)
CAR = {"min_turn_radius": 0.3, "footprint": VALUES["footprint"], "start_yaw": 0.0, "goal_yaw": 0.0}
NEEDS: dict[str, dict[str, Any]] = {"wheel_v_max": {"track_width": 0.2}, "wheel_a_max": {"track_width": 0.2},
                                    "model": CAR, **{k: {**CAR, "model": "car"} for k in ("reverse", "reverse_penalty",
                                                                                          "cusp_penalty",
                                                                                          "max_curvature_rate")}}


def test_every_robot_field_has_a_value_here() -> None:
    assert set(VALUES) == set(ROBOT_FIELDS)


def _flags(fields: dict[str, Any]) -> list[str]:
    out = []
    for name, value in fields.items():
        flag = "--" + name.replace("_", "-")
        if isinstance(value, bool):
            out.append(flag if value else f"--no-{name.replace('_', '-')}")
        else:
            out += [flag, str(value)]
    return out


def _comparable(data: dict[str, Any]) -> dict[str, Any]:
    keep = ("knots", "knot_params", "lengths", "status", "clearance", "clearance_shape", "poses", "energy")
    out = {k: data.get(k) for k in keep}
    out["request"] = {k: v for k, v in data["request"].items() if k not in ("sources", "notes")}
    if "trajectory" in data:
        out["trajectory"] = {k: v for k, v in data["trajectory"].items() if k != "samples"}
    return out


@pytest.mark.parametrize("field", sorted(VALUES))
def test_a_robot_field_is_the_same_from_the_file_a_flag_and_a_keyword(field: str, tmp_path: Path) -> None:
    fields = {**({} if field == "v_max" else {"v_max": 0.5}), **NEEDS.get(field, {}), field: VALUES[field]}
    bare = tmp_path / "world.json"
    bare.write_text(json.dumps(WORLD))
    with_robot = tmp_path / "robot.json"
    with_robot.write_text(json.dumps({**WORLD, "robot": fields}))
    runner = CliRunner()
    out_file, out_flag = tmp_path / "file.json", tmp_path / "flag.json"
    res = runner.invoke(app, ["plan", str(with_robot), "--seed", "1", "-o", str(out_file)])
    assert res.exit_code in (0, 3), res.output
    res2 = runner.invoke(app, ["plan", str(bare), "--seed", "1", "-o", str(out_flag), *_flags(fields)])
    assert res2.exit_code == res.exit_code, res2.output
    keyword = sp.plan(sp.Scenario.from_dict(WORLD), seed=1, **fields)
    from splinepath.io import result_to_dict

    by_file, by_flag = json.loads(out_file.read_text()), json.loads(out_flag.read_text())
    by_keyword = json.loads(json.dumps(result_to_dict(keyword)))
    assert by_file["request"]["sources"] == {k: "file" for k in fields}
    assert by_flag["request"]["sources"] == {k: "flag" for k in fields}
    assert by_keyword["request"]["sources"] == {k: "keyword" for k in fields}
    spec = ROBOT_FIELDS[field]
    assert by_file["request"][spec.group][field] == VALUES[field]
    assert _comparable(by_file) == _comparable(by_flag) == _comparable(by_keyword)
    if "trajectory" in by_file:  # the robot that drives is the one that planned
        assert by_file["trajectory"]["robot"][field] == VALUES[field]


def test_a_flag_over_the_file_wins_everywhere_and_says_so(tmp_path: Path) -> None:
    """The surprises of issue 22, gone: one robot for the fit, the certificate, the drive and the JSON."""
    path = tmp_path / "robot.yaml"
    robot = {"v_max": 0.5, "omega_max": 2.0, "a_lat_max": 1.0, "min_turn_radius": 0.3, "radius": 0.05,
             "start_yaw": 0.0}
    path.write_text(json.dumps({**WORLD, "robot": robot}))
    out = tmp_path / "r.json"
    res = CliRunner().invoke(app, ["plan", str(path), "--seed", "1", "--objective", "time", "--v-max", "0.4",
                                   "--min-turn-radius", "0.1", "--radius", "0.04", "--clearance-shape", "square",
                                   "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert "note: min_turn_radius: the flag's 0.1 over the file's 0.3" in res.stderr
    data = json.loads(out.read_text())
    req = data["request"]
    assert req["robot"]["min_turn_radius"] == 0.1 and req["robot"]["radius"] == 0.04
    assert req["robot"]["clearance_shape"] == "square" and data["clearance_shape"] == "square"
    assert req["drive"]["omega_max"] == 2.0 and req["drive"]["a_lat_max"] == 1.0 and req["drive"]["v_max"] == 0.4
    assert data["trajectory"]["robot"]["radius"] == 0.04 and data["trajectory"]["robot"]["min_turn_radius"] == 0.1
    assert data["curvature"]["min_turn_radius"] == 0.1
    same = sp.plan(sp.Scenario.from_dict(WORLD), seed=1, objective="time", **{**robot, "v_max": 0.4,
                   "min_turn_radius": 0.1, "radius": 0.04, "clearance_shape": "square"})
    assert np.array_equal(np.asarray(data["knots"]), same.knots)
    assert data["trajectory"]["duration_s"] == pytest.approx(same.trajectory.duration, rel=1e-12)


def test_the_objective_reads_the_files_speed_limit(tmp_path: Path) -> None:
    path = tmp_path / "robot.json"
    path.write_text(json.dumps({**WORLD, "robot": {"v_max": 0.3, "omega_max": 2.0}}))
    res = CliRunner().invoke(app, ["plan", str(path), "--seed", "1", "--objective", "time"])
    assert res.exit_code == 0, res.output
    assert "drive" in res.stdout


def test_headings_inside_the_robot_section_and_at_the_top_are_one_field() -> None:
    a = sp.Scenario.from_dict({**WORLD, "robot": {"start_yaw": 0.5}})
    b = sp.Scenario.from_dict({**WORLD, "start_yaw": 0.5})
    assert a.robot == b.robot == {"start_yaw": 0.5}
    with pytest.raises(sp.ScenarioError, match="start_yaw is given twice"):
        sp.Scenario.from_dict({**WORLD, "start_yaw": 0.5, "robot": {"start_yaw": 0.4}})


def test_an_unknown_name_lists_the_valid_ones_by_group() -> None:
    with pytest.raises(SettingsError, match=r"unknown setting\(s\) top_speed .*robot: .*radius.*drive: .*v_max.*fit: "):
        check_options(top_speed=1.0)
    with pytest.raises(SettingsError, match="n_iter is a setting of the 'paper' method"):
        check_options("certified", n_iter=5)


def test_two_names_of_one_field_in_one_layer_are_refused() -> None:
    with pytest.raises(SettingsError, match="radius and clearance are one field"):
        check_options(radius=0.1, clearance=0.2)


def test_earlier_names_still_mean_their_fields() -> None:
    req = check_options(clearance=0.1, turn_radius=0.2, drive_mass=3.0, v_max=1.0)
    assert (req.robot.radius, req.robot.min_turn_radius, req.robot.mass) == (0.1, 0.2, 3.0)
    assert req.sources == {"radius": "keyword", "min_turn_radius": "keyword", "mass": "keyword", "v_max": "keyword"}


def test_the_request_is_recorded_whole() -> None:
    req = make_request(sp.bundled(3), seed=7, layers=[("keyword", {"radius": 0.01})])
    d = req.to_dict()
    assert d["method"] == "certified" and d["seed"] == 7 and d["robot"]["radius"] == 0.01
    assert set(d) >= {"robot", "drive", "front_end", "fit", "objective", "sources", "notes"}
    assert d["fit"]["fit_turn_radius"] == 0.003 and d["front_end"]["planner"] == "visibility"
    text = sp.show_options()
    for name in ("radius", "v_max", "planner", "fit_turn_radius", "objective"):
        assert name in text


def test_an_experiment_keeps_the_clearance_of_the_worlds_robot() -> None:
    from splinepath.experiments.grid import PlannerSpec

    world = sp.Scenario.from_dict({**WORLD, "robot": {"radius": 0.05, "padding": 0.01}})
    assert PlannerSpec.splinepath("certified").clearance_in(world) == (pytest.approx(0.06), "disc")
    assert PlannerSpec.splinepath("certified", clearance=0.02).clearance_in(world) == (pytest.approx(0.03), "disc")


def test_a_setting_in_scientific_notation_is_a_number() -> None:
    from splinepath.request import parse_settings

    assert parse_settings(["margin=1e-3", "planner=astar", "n=7"]) == {"margin": 1e-3, "planner": "astar", "n": 7}


def test_a_field_given_by_set_and_by_its_flag_is_refused(tmp_path: Path) -> None:
    res = CliRunner().invoke(app, ["plan", "3", "--seed", "1", "--set", "radius=0.01", "--clearance", "0.02"])
    assert res.exit_code == 1 and "given by --set and by its own flag" in res.stderr


def test_a_huge_number_in_a_robot_section_is_one_sentence() -> None:
    with pytest.raises(sp.ScenarioError, match="v_max must be a finite number"):
        sp.Scenario.from_dict({**WORLD, "robot": {"v_max": 10**400}})


def test_the_total_time_holds_every_stage_and_the_exact_front_end_reports_its_run() -> None:
    r = sp.plan(sp.Scenario.from_dict(WORLD), seed=1, v_max=0.3)
    assert r.timings_s["total"] >= r.timings_s["drive"] + r.timings_s["front_end"]
    assert r.front_end.info["status"] == "found" and r.front_end.info["iterations"] >= 1

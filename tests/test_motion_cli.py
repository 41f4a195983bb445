"""The plan command's motion options and a scenario's robot: section (issue 11)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner, Result

from splinepath.cli import app

runner = CliRunner()

TINY: dict[str, Any] = {
    "name": "tiny",
    "domain": [0, 0, 1, 1],
    "start": [0.1, 0.1],
    "goal": [0.9, 0.9],
    "obstacles": [{"type": "rectangle", "bounds": [0.4, 0.4, 0.6, 0.6]}],
}
FAST = ["--rrt-iterations", "300", "--seed", "1"]


def scenario_file(tmp_path: Path, **extra: Any) -> str:
    path = tmp_path / "tiny.json"
    path.write_text(json.dumps({**TINY, **extra}))
    return str(path)


def run(*args: str) -> Result:
    return runner.invoke(app, ["plan", *args])


def one_line_error(res: Result, needle: str) -> None:
    assert res.exit_code == 1, (res.exit_code, res.output)
    assert isinstance(res.exception, SystemExit) and "Traceback" not in res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("splinepath: error:") and needle in lines[0], res.stderr


def test_plan_with_a_robot_writes_every_motion_output(tmp_path: Path) -> None:
    out, csv, nav, gif = (tmp_path / n for n in ("r.json", "t.csv", "nav.json", "drive.gif"))
    res = run(scenario_file(tmp_path), *FAST, "--v-max", "2", "--a-max", "4", "--omega-max", "30",
              "--rate", "20", "-o", str(out), "--trajectory-csv", str(csv), "--nav-path", str(nav),
              "--animate", str(gif))
    assert res.exit_code == 0, res.output
    assert "drive" in res.stdout
    data = json.loads(out.read_text())
    assert len(data["poses"][0]) == 3 and data["trajectory"]["rate_hz"] == 20
    duration = data["trajectory"]["duration_s"]
    assert duration > data["lengths"]["spline"] / 2.0
    rows = csv.read_text().splitlines()
    assert rows[0] == "t,x,y,yaw,v,omega,a" and float(rows[-1].split(",")[0]) == pytest.approx(duration)
    assert json.loads(nav.read_text())["header"]["frame_id"] == "map"
    assert gif.read_bytes()[:3] == b"GIF"


def test_the_robot_section_of_a_scenario(tmp_path: Path) -> None:
    res = run(scenario_file(tmp_path, robot={"v_max": 0.5, "a_max": 1.0, "radius": 0.02}), *FAST)
    assert res.exit_code == 0, res.output
    assert "drive" in res.stdout
    # flags override the section
    res2 = run(scenario_file(tmp_path, robot={"v_max": 0.5, "radius": 0.02}), *FAST, "--v-max", "0.25")
    assert "<= 0.25 m/s" in res2.stdout


@pytest.mark.parametrize(
    ("extra", "args", "needle"),
    [
        ({}, ["--v-max", "0"], "v_max must be a finite number > 0"),
        ({}, ["--v-max", "1", "--a-max", "-1"], "a_max"),
        ({}, ["--omega-max", "1"], "needs --v-max"),
        ({}, ["--trajectory-csv", "x.csv"], "need a robot"),
        ({"robot": {"v_max": 0.5, "start_speed": 0.7}}, [], "start_speed 0.7 m/s is above v_max"),
        ({"robot": {"v_max": 0.5, "radius": 0.15}}, [], "start"),
        ({"robot": {"v_max": 0.5, "top_speed": 1}}, [], "unknown key"),
        ({"robot": "fast"}, [], "robot must be a mapping"),
        ({"start_yaw": "north"}, [], "start_yaw must be a finite angle"),
    ],
)
def test_bad_motion_input_is_one_line(tmp_path: Path, extra: dict[str, Any], args: list[str], needle: str) -> None:
    one_line_error(run(scenario_file(tmp_path, **extra), *FAST, *args), needle)

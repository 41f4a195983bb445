"""Maps in scenario files and on the command line: a bare map YAML, a scenario naming a map."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from splinepath import CollisionChecker
from splinepath.cli import app
from splinepath.io import load_scenario


def write_map(folder: Path) -> Path:
    """A 40 x 20 map at 5 cm (2 m x 1 m, origin (0, 0)) with a wall in the middle, open at the top."""
    img = np.full((20, 40), 254, dtype=np.uint8)  # free
    img[6:, 19:21] = 0  # rows 6.. from the top: the wall stands on the bottom border, 0.3 m gap above
    header = b"P5\n40 20\n255\n"
    (folder / "room.pgm").write_bytes(header + img.tobytes())
    yaml_path = folder / "room.yaml"
    yaml_path.write_text("image: room.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return yaml_path


def test_a_bare_map_needs_start_and_goal_and_plans_on_the_command_line(tmp_path: Path) -> None:
    yaml_path = write_map(tmp_path)
    runner = CliRunner()
    res = runner.invoke(app, ["plan", str(yaml_path)])
    assert res.exit_code == 1 and "needs a start and a goal" in res.stderr
    out = tmp_path / "r.json"
    res = runner.invoke(app, ["plan", str(yaml_path), "--start", "0.3", "0.3", "--goal", "1.7", "0.3",
                              "--radius", "0.05", "--padding", "0.01", "--seed", "1", "-o", str(out)])
    assert res.exit_code == 0, res.output
    d = json.loads(out.read_text())
    assert d["clearance"] == 0.05 + 0.01 and d["clearance_model"]["shape"] == "disc"
    sc = load_scenario(yaml_path, start=(0.3, 0.3), goal=(1.7, 0.3))
    assert sc.domain == (0.0, 0.0, 2.0, 1.0)
    dense = np.array(d["dense_path"])
    ck = CollisionChecker(sc, clearance=0.06)
    assert ck.points_valid(dense).all() and ck.segments_valid(dense[:-1], dense[1:]).all()
    assert dense[:, 1].max() > 0.7  # over the wall, through the gap at the top


def test_a_scenario_names_a_map_and_adds_obstacles(tmp_path: Path) -> None:
    write_map(tmp_path)
    scen = tmp_path / "task.yaml"
    scen.write_text("map: room.yaml\nstart: [0.3, 0.3]\ngoal: [1.7, 0.3]\n"
                    "obstacles:\n  - {type: circle, center: [1.0, 0.85], radius: 0.2}\n")
    sc = load_scenario(scen)
    assert sc.obstacles[-1].kind == "circle" and sc.domain == (0.0, 0.0, 2.0, 1.0)
    res = CliRunner().invoke(app, ["plan", str(scen), "--seed", "1"])
    assert res.exit_code == 4 and "no path exists" in res.stderr  # the circle plugs the gap
    moved = load_scenario(scen, start=(1.2, 0.3))
    assert moved.start == (1.2, 0.3) and moved.goal == (1.7, 0.3)


def test_splinepath_check_reads_maps(tmp_path: Path) -> None:
    """`splinepath check` on a bare map (with --start/--goal) and on a scenario naming one; a
    path through the wall is refused; unknown cells are obstacles unless allowed."""
    yaml_path = write_map(tmp_path)
    runner = CliRunner()
    out = tmp_path / "r.json"
    ends = ["--start", "0.3", "0.3", "--goal", "1.7", "0.3"]
    res = runner.invoke(app, ["plan", str(yaml_path), *ends, "--radius", "0.05", "--seed", "1", "-o", str(out)])
    assert res.exit_code == 0, res.output
    res = runner.invoke(app, ["check", str(yaml_path), str(out), *ends])
    assert res.exit_code == 0 and res.stdout.startswith("ok"), res.output
    res = runner.invoke(app, ["check", str(yaml_path), str(out)])
    assert res.exit_code == 1 and "needs a start and a goal" in res.stderr
    scen = tmp_path / "task.json"
    scen.write_text(json.dumps({"map": "room.yaml", "start": [0.3, 0.3], "goal": [1.7, 0.3]}))
    res = runner.invoke(app, ["check", str(scen), str(out)])
    assert res.exit_code == 0, res.output
    # the same result through the wall: a straight curve from start to goal
    d = json.loads(out.read_text())
    line = np.linspace([0.3, 0.3], [1.7, 0.3], 9)
    d.update(knots=line.tolist(), knot_params=np.linspace(0.0, 1.0, 9).tolist(), dense_path=line.tolist(), path=line.tolist())
    bad = tmp_path / "through.json"
    bad.write_text(json.dumps(d))
    res = runner.invoke(app, ["check", str(scen), str(bad)])
    assert res.exit_code == 3, res.output
    # an unknown strip across the gap: an obstacle by default
    img = np.full((20, 40), 254, dtype=np.uint8)
    img[6:, 19:21] = 0
    img[:6, 19:21] = 205  # unknown
    (tmp_path / "room.pgm").write_bytes(b"P5\n40 20\n255\n" + img.tobytes())
    res = runner.invoke(app, ["check", str(scen), str(out)])
    assert res.exit_code == 3, res.output
    res = runner.invoke(app, ["check", str(scen), str(out), "--allow-unknown"])
    assert res.exit_code == 0, res.output


def test_the_check_verifies_the_merged_cells() -> None:
    from splinepath.verify.check import CheckInputError, _verify_cover
    from splinepath.world.maps import OccupancyMap

    rng = np.random.default_rng(0)
    cells = rng.random((30, 50)) < 0.3
    m = OccupancyMap(cells, np.zeros_like(cells), 0.05, (1.0, -2.0))
    rects = m.rectangles()
    _verify_cover(m.occupied, rects, m.resolution, m.origin)  # exact: no error
    with pytest.raises(CheckInputError, match="exactly once"):
        _verify_cover(m.occupied, rects[1:], m.resolution, m.origin)
    with pytest.raises(CheckInputError, match="exactly once"):
        _verify_cover(m.occupied, np.vstack([rects, rects[:1]]), m.resolution, m.origin)
    shifted = rects.copy()
    shifted[0] += 0.01
    with pytest.raises(CheckInputError, match="grid"):
        _verify_cover(m.occupied, shifted, m.resolution, m.origin)

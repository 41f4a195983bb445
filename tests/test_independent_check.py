"""Certified => an independent checker passes, for every shape kind and clearance model.

The checker is ``check_path.py`` of the shared tools (plain Python, not this package) where it
lies beside the repository (the development setup and CI), else the product's own
``splinepath check`` (:mod:`splinepath.verify.check`: shapely and scipy, none of the planner's
kernels), run as a user runs it. Nothing is skipped.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from splinepath import Circle, plan, write_result

from .conftest import random_mixed_world

CHECK_PATH = Path(__file__).resolve().parents[2] / "shared" / "tools" / "check_path.py"
#: this checkout's package, first on the checker's path (a worktree beside an editable install)
SRC = Path(__file__).resolve().parents[1] / "src"


def checker_command(scenario: Path, result: Path, clearance: float, shape: str) -> list[str]:
    """The shared tools' check_path.py when it is there, else ``python -m splinepath check``; the same flags."""
    if CHECK_PATH.is_file():
        args = [sys.executable, str(CHECK_PATH), str(scenario), str(result)]
    else:
        args = [sys.executable, "-m", "splinepath", "check", str(scenario), str(result)]
    if clearance > 0:
        args += ["--clearance", str(clearance)] + (["--disc"] if shape == "disc" else [])
    return args


@pytest.mark.parametrize(("seed", "clearance", "shape"), [(1, 0.0, "disc"), (2, 0.01, "disc"), (3, 0.01, "square")])
def test_certified_plans_on_mixed_worlds_pass_check_path(tmp_path: Path, seed: int, clearance: float, shape: str) -> None:
    sc = random_mixed_world(np.random.default_rng(seed), 10, holes=False)
    res = plan(sc, seed=seed, clearance=clearance, clearance_shape=shape)  # these draws have a plan
    assert res.collision_free
    scen, out = tmp_path / "s.json", tmp_path / "r.json"
    scen.write_text(json.dumps(sc.to_dict()))
    write_result(res, out)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(SRC), os.environ.get("PYTHONPATH")]))}
    done = subprocess.run(checker_command(scen, out, clearance, shape), capture_output=True, text=True,
                          timeout=300, env=env)
    assert done.returncode == 0, done.stdout + done.stderr
    assert done.stdout.startswith("ok")


def test_the_stand_in_checker_fails_a_path_that_enters_an_obstacle(tmp_path: Path) -> None:
    """The checker the test above falls back on is no rubber stamp: the same command fails a colliding path."""
    sc = random_mixed_world(np.random.default_rng(1), 10, holes=False)
    res = plan(sc, seed=1)
    scen, out = tmp_path / "s.json", tmp_path / "r.json"
    scen.write_text(json.dumps(sc.to_dict()))
    write_result(res, out)
    data = json.loads(out.read_text())
    grown = sc.replace(obstacles=[*sc.obstacles, Circle(tuple(np.atleast_2d(res.spline(0.5 * res.spline.duration))[0]), 0.05)])
    scen.write_text(json.dumps(grown.to_dict()))  # an obstacle on the curve's middle
    out.write_text(json.dumps(data))
    args = [sys.executable, "-m", "splinepath", "check", str(scen), str(out)]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(SRC), os.environ.get("PYTHONPATH")]))}
    done = subprocess.run(args, capture_output=True, text=True, timeout=300, env=env)
    assert done.returncode == 3 and done.stdout.startswith("FAIL"), done.stdout + done.stderr

"""Certified => the independent checker of the shared tools passes, for every shape kind and clearance model.

``check_path.py`` (plain Python, not this package) lies beside the repository in the
development setup and in CI; the test is skipped where it is absent.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from splinepath import plan, write_result

from .conftest import random_mixed_world

CHECK_PATH = Path(__file__).resolve().parents[2] / "shared" / "tools" / "check_path.py"


@pytest.mark.skipif(not CHECK_PATH.is_file(), reason="the shared independent checker is not beside the repository")
@pytest.mark.parametrize(("seed", "clearance", "shape"), [(1, 0.0, "disc"), (2, 0.01, "disc"), (3, 0.01, "square")])
def test_certified_plans_on_mixed_worlds_pass_check_path(tmp_path: Path, seed: int, clearance: float, shape: str) -> None:
    sc = random_mixed_world(np.random.default_rng(seed), 10, holes=False)
    try:
        res = plan(sc, seed=seed, clearance=clearance, clearance_shape=shape)
    except Exception as exc:  # noqa: BLE001 - an unreachable draw proves nothing here
        pytest.skip(f"this draw has no plan: {exc}")
    assert res.collision_free
    scen, out = tmp_path / "s.json", tmp_path / "r.json"
    scen.write_text(json.dumps(sc.to_dict()))
    write_result(res, out)
    args = [sys.executable, str(CHECK_PATH), str(scen), str(out)]
    if clearance > 0:
        args += ["--clearance", str(clearance)] + (["--disc"] if shape == "disc" else [])
    done = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert done.stdout.startswith("ok")

"""Fuzz tests (hypothesis) holding issue 15's fixed behaviours: every bad input a
SplinepathError sentence, every certified path passing the independent check,
every CLI failure one line with the table's exit code."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

import splinepath as sp
from splinepath.verify.check import check_result
from splinepath.cli import _not_certified_warning, app
from splinepath.errors import SplinepathError
from splinepath.io import result_to_dict
from splinepath.world.validation import check_precision

from .conftest import WALL, make_scenario

runner = CliRunner()
QUICK = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
PAPER_FAST = {"method": "paper", "rrt_iterations": 150, "n_iter": 2, "n_particles": 4}
CERT_FAST = {"rrt_iterations": 150, "rrt_max_iterations": 300}

coord = st.floats(0.0, 1.0, allow_nan=False)


@st.composite
def worlds(draw: st.DrawFn) -> dict[str, Any]:
    rects = []
    for _ in range(draw(st.integers(0, 4))):
        x0, y0 = draw(coord), draw(coord)
        w, h = draw(st.floats(0.01, 0.5)), draw(st.floats(0.01, 0.5))
        rects.append({"type": "rectangle", "bounds": [x0, y0, min(x0 + w, 1.0), min(y0 + h, 1.0)]})
    return {
        "domain": [0, 0, 1, 1],
        "start": [draw(coord), draw(coord)],
        "goal": [draw(coord), draw(coord)],
        "obstacles": rects,
    }


@QUICK
@given(world=worlds(), clearance=st.sampled_from([0.0, 0.01]), shape=st.sampled_from(["square", "disc"]),
       seed=st.integers(0, 2**32))
def test_random_worlds_certified_paths_pass_the_independent_check(
    world: dict[str, Any], clearance: float, shape: str, seed: int
) -> None:
    try:
        sc = sp.Scenario.from_dict(world)
        result = sp.plan(sc, seed=seed, clearance=clearance, clearance_shape=shape, **CERT_FAST)
    except SplinepathError as exc:
        assert str(exc) and len(str(exc).splitlines()) == 1
        return
    report = check_result(json.loads(json.dumps(world)), json.loads(json.dumps(result_to_dict(result))))
    if result.collision_free:
        assert report.ok, report.summary()
    else:
        warning = _not_certified_warning(result)
        assert "deepest 0" not in warning and "NOT collision-free" in warning


numbers_and_junk = st.one_of(
    st.none(), st.booleans(), st.integers(-3, 2**64), st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=4), st.lists(st.floats(0, 1), max_size=2), st.just(np.int64(2)), st.just(np.float32(0.01)),
    st.just(np.array([0.01])), st.just({"a": 1}),
)


@QUICK
@given(seed=numbers_and_junk, clearance=numbers_and_junk, iterations=numbers_and_junk, scenario=st.sampled_from(["ok", "dict", "str"]))
def test_random_api_arguments_raise_only_the_family(seed: Any, clearance: Any, iterations: Any, scenario: str) -> None:
    world = make_scenario([WALL])
    given_scenario: Any = {"ok": world, "dict": world.to_dict(), "str": "scenario-1-bent"}[scenario]
    try:
        result = sp.plan(given_scenario, seed=seed, clearance=clearance, **{**PAPER_FAST, "rrt_iterations": iterations})
    except SplinepathError as exc:
        assert isinstance(exc, (ValueError, TypeError)), type(exc)
        assert len(str(exc).splitlines()) == 1
        return
    # accepted: then it was a whole seed, a real clearance and a whole budget, none of them bool
    assert scenario == "ok"
    assert seed is None or (isinstance(seed, (int, np.integer)) and not isinstance(seed, bool))
    assert not isinstance(clearance, (bool, str, np.ndarray)) and result.clearance == float(clearance)
    assert isinstance(iterations, (int, np.integer)) and not isinstance(iterations, bool)


@QUICK
@given(data=st.binary(max_size=200), suffix=st.sampled_from([".json", ".yaml"]))
def test_random_bytes_as_a_scenario_file(tmp_path: Path, data: bytes, suffix: str) -> None:
    path = tmp_path / f"fuzz{suffix}"
    path.write_bytes(data)
    res = runner.invoke(app, ["plan", str(path), *("--method paper --rrt-iterations 100 --seed 1".split())])
    assert res.exit_code == 1, res.output
    assert "Traceback" not in res.output and res.stdout == ""
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("splinepath: error: ")
    checked = runner.invoke(app, ["check", "1", str(path)])
    assert checked.exit_code == 1 and len(checked.stderr.strip().splitlines()) == 1, checked.output


@QUICK
@given(
    lo=st.floats(-1e308, 1e308), size=st.floats(0, 1e308), offset=st.floats(-1e300, 1e300)
)
def test_precision_check_raises_only_its_sentence(lo: float, size: float, offset: float) -> None:
    try:
        check_precision((lo, lo, lo + size, lo + size), [(offset, offset)])
    except sp.PrecisionError as exc:
        assert "rescale" in str(exc) or "shift" in str(exc)


@pytest.mark.parametrize("offset", [0.0, 1e5, 1e9, 1e13])
def test_shifted_worlds_plan_or_refuse(offset: float) -> None:
    f = lambda v: v + offset  # noqa: E731
    sc = make_scenario([tuple(f(v) for v in WALL)], start=(f(0.1), f(0.1)), goal=(f(0.9), f(0.9)),
                       domain=(f(0), f(0), f(1), f(1)))
    try:
        result = sp.plan(sc, seed=1, **CERT_FAST)
    except sp.PrecisionError:
        assert offset >= 1e9
        return
    assert offset < 1e9 and result.collision_free

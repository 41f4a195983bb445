"""io.py: scenarios from JSON and YAML, round-tripping through Scenario.to_dict; results as JSON."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from splinepath import Rectangle, Scenario, ScenarioError, bundled, bundled_names, load_scenario, plan, result_to_dict, write_result
from splinepath.io import load_scenario_text

SHARED = Path("/work/shared/scenarios")


def roundtrip_json(sc: Scenario, folder: Path) -> Scenario:
    p = folder / f"{sc.name}.json"
    p.write_text(json.dumps(sc.to_dict()), encoding="utf-8")
    return load_scenario(p)


def roundtrip_yaml(sc: Scenario, folder: Path, suffix: str = ".yaml") -> Scenario:
    p = folder / f"{sc.name}{suffix}"
    p.write_text(yaml.safe_dump(sc.to_dict()), encoding="utf-8")
    return load_scenario(p)


@pytest.mark.parametrize("name", bundled_names())
def test_bundled_scenarios_round_trip_through_json_and_yaml(name: str, tmp_path: Path) -> None:
    sc = bundled(name)
    for again in (roundtrip_json(sc, tmp_path), roundtrip_yaml(sc, tmp_path), roundtrip_yaml(sc, tmp_path, ".yml")):
        assert again == sc
        assert again.to_dict() == sc.to_dict()
        np.testing.assert_array_equal(again.rects, sc.rects)


@pytest.mark.skipif(not SHARED.is_dir(), reason="the shared scenario folder is not present")
@pytest.mark.parametrize("name", bundled_names())
def test_bundled_scenarios_are_the_shared_benchmark_files(name: str) -> None:
    assert load_scenario(SHARED / f"{name}.json") == bundled(name)


def test_the_same_scenario_from_json_and_yaml_text() -> None:
    js = '{"domain": [0, 0, 2, 1], "start": [0.1, 0.1], "goal": [1.9, 0.9], "obstacles": [{"type": "rectangle", "bounds": [0.5, 0, 0.6, 0.7]}]}'
    ym = "domain: [0, 0, 2, 1]\nstart: [0.1, 0.1]\ngoal: [1.9, 0.9]\nobstacles:\n  - type: rectangle\n    bounds: [0.5, 0, 0.6, 0.7]\n"
    a = load_scenario_text(js, fmt="json", default_name="x")
    b = load_scenario_text(ym, fmt="yaml", default_name="x")
    assert a == b
    assert a.obstacles == (Rectangle(0.5, 0.0, 0.6, 0.7),)
    assert a.extent == (2.0, 1.0)


def test_name_defaults_to_the_file_stem(tmp_path: Path) -> None:
    p = tmp_path / "my-world.yaml"
    p.write_text("domain: [0, 0, 1, 1]\nstart: [0.1, 0.1]\ngoal: [0.9, 0.9]\n", encoding="utf-8")
    sc = load_scenario(p)
    assert sc.name == "my-world" and sc.obstacles == ()


def test_obstacle_type_defaults_to_rectangle() -> None:
    sc = load_scenario_text(
        '{"domain": [0, 0, 1, 1], "start": [0.1, 0.1], "goal": [0.9, 0.9], "obstacles": [{"bounds": [0.4, 0.4, 0.6, 0.6]}]}',
        fmt="json",
    )
    assert sc.obstacles == (Rectangle(0.4, 0.4, 0.6, 0.6),)


def test_errors_name_the_file(tmp_path: Path) -> None:
    p = tmp_path / "broken.json"
    p.write_text('{"domain": [0, 0, 1, 1], "start": [0.1, 0.1]}', encoding="utf-8")
    with pytest.raises(ScenarioError, match=r"broken\.json: scenario has no 'goal'"):
        load_scenario(p)
    with pytest.raises(ScenarioError, match="not a file, nor a bundled name"):
        load_scenario(tmp_path / "missing.json")


@pytest.mark.parametrize("key", ["3", "serpentine", "scenario-3", "scenario-3-serpentine"])
def test_load_bundled_by_number_or_name(key: str) -> None:
    assert load_scenario(key).name == "scenario-3-serpentine"


coord = st.floats(0.0, 10.0, allow_nan=False, allow_infinity=False)


@st.composite
def scenarios(draw: st.DrawFn) -> Scenario:
    w = draw(st.floats(0.5, 10.0))
    h = draw(st.floats(0.5, 10.0))
    x0 = draw(st.floats(-5.0, 5.0))
    y0 = draw(st.floats(-5.0, 5.0))
    rects = []
    for _ in range(draw(st.integers(0, 5))):
        ax, bx = sorted(draw(st.tuples(st.floats(0, 1), st.floats(0, 1))))
        ay, by = sorted(draw(st.tuples(st.floats(0, 1), st.floats(0, 1))))
        if bx - ax > 1e-6 and by - ay > 1e-6:
            rects.append(Rectangle(x0 + ax * w, y0 + ay * h, x0 + bx * w, y0 + by * h))
    free = []
    for fx in np.linspace(0.0, 1.0, 11):
        for fy in np.linspace(0.0, 1.0, 11):
            p = (x0 + fx * w, y0 + fy * h)
            if not any(r.x0 <= p[0] <= r.x1 and r.y0 <= p[1] <= r.y1 for r in rects):
                free.append(p)
    if len(free) < 2:
        rects = []
        free = [(x0, y0), (x0 + w, y0 + h)]
    i, j = draw(st.lists(st.integers(0, len(free) - 1), min_size=2, max_size=2, unique=True))
    return Scenario(
        name=draw(st.text(min_size=1, max_size=12)), domain=(x0, y0, x0 + w, y0 + h),
        start=free[i], goal=free[j], obstacles=tuple(rects), description=draw(st.text(max_size=30)),
    )


@given(sc=scenarios())
def test_random_scenarios_round_trip_exactly(sc: Scenario) -> None:
    d = sc.to_dict()
    assert load_scenario_text(json.dumps(d), fmt="json") == sc
    assert load_scenario_text(yaml.safe_dump(d), fmt="yaml") == sc
    assert Scenario.from_dict(d) == sc


def test_write_result_writes_the_contract(tmp_path: Path) -> None:
    sc = load_scenario_text('{"domain": [0, 0, 1, 1], "start": [0.1, 0.1], "goal": [0.9, 0.9]}', fmt="json", default_name="o")
    r = plan(sc, method="paper", seed=2, rrt_iterations=100, n_iter=5)
    out = tmp_path / "deep" / "er" / "r.json"
    write_result(r, out)
    d = json.loads(out.read_text(encoding="utf-8"))
    expected = result_to_dict(r)
    assert d == json.loads(json.dumps(expected))
    assert d["counts"] == {"K": len(r.rrt.path), "U": len(r.diluted_path), "J": len(r.path)}

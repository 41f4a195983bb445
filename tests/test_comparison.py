"""experiments/comparison.py: issue 14's comparison grid gives honest, reproducible, resumable rows."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from splinepath.experiments import Grid, Store, execute, run_grid
from splinepath.experiments.comparison import (
    KIND,
    available_planners,
    comparison_markdown,
    family_of,
    peer_versions,
    planner_spec,
    summarize_comparison,
)

from .conftest import GOAL_BOX, WALL, make_scenario

PLANNERS = ("rrt", "prm_star")
#: small budgets: quick, and enough for the open world
BUDGET = 400
SEALED = make_scenario(GOAL_BOX, start=(0.1, 0.1), goal=(0.8, 0.8), name="sealed-0")
OPEN = make_scenario([WALL], start=(0.1, 0.5), goal=(0.9, 0.5), name="wall-0")


def grid(*worlds: object) -> Grid:
    return Grid(tuple(worlds), tuple(planner_spec(p, budget=BUDGET) for p in PLANNERS), (0, 1))  # type: ignore[arg-type]


@pytest.fixture(scope="module")
def store(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("comparison") / "c.sqlite"
    with Store(path) as db:
        run = run_grid(grid(SEALED, OPEN), db, jobs=1)
        assert run.ran == 8 and not run.lost
    return path


def test_a_sealed_goal_is_never_found_nor_certified(store: Path) -> None:
    with Store(store) as db:
        sealed = [r for r in db.runs() if r.world == "sealed-0"]
    assert len(sealed) == 4
    for r in sealed:
        assert r.kind == KIND and r.optimum is None
        assert r.status == "budget_exhausted", r.details["raw_reason"]
        assert r.details["raw_certified"] is False and r.details["raw_status_honest"] is True
        assert r.details["smoothed_status"] == "no_seed"
        assert r.certified is None and r.length is None and r.ratio is None


def test_open_world_rows_are_checked_raw_and_smoothed(store: Path) -> None:
    with Store(store) as db:
        rows = [r for r in db.runs() if r.world == "wall-0"]
        arrays = db.arrays(rows[0].id)
    assert {r.planner for r in rows} == set(PLANNERS) and len(rows) == 4
    for r in rows:
        d = r.details
        assert r.status == "found" and d["raw_certified"] and d["raw_status_honest"]
        assert d["raw_length"] / r.optimum >= 1.0 - 1e-9  # no polyline beats the exact optimum
        assert d["raw_clearance"] >= 0.0
        assert d["smoothed_status"] == "collision_free" and r.certified is True
        assert d["smoothed_same_seed"] is True  # plan() ran the planner on the same seed: the same polyline
        assert r.ratio is not None and 1.0 - 1e-9 <= r.ratio <= d["raw_length"] / r.optimum + 1e-9
        assert r.budget == {"budget": BUDGET}
        for key, version in peer_versions().items():
            assert d[key] == version
        assert set(r.times) == {"raw", "smoothed", "total"}
    assert {"raw", "knots"} <= set(arrays)


def test_the_same_seed_gives_the_same_row(store: Path) -> None:
    task = next(t for t in grid(OPEN).tasks() if t.planner.name == "rrt" and t.seed == 1)
    again = execute(task)
    with Store(store) as db:
        (stored,) = db.runs([task.key])
    assert again.status == stored.status and dict(again.details) == dict(stored.details)
    assert (again.length, again.certified, again.clearance, again.max_curvature) == (
        stored.length, stored.certified, stored.clearance, stored.max_curvature)


def test_resume_skips_the_finished_rows(store: Path) -> None:
    with Store(store) as db:
        before = len(db)
        run = run_grid(grid(SEALED, OPEN), db, jobs=1)
        assert (run.ran, run.skipped, len(db)) == (0, 8, before)
        more = Grid((SEALED,), grid(SEALED).planners, (0, 1, 2))  # one more seed: only its rows run
        run = run_grid(more, db, jobs=1)
        assert (run.ran, run.skipped, len(db)) == (2, 4, before + 2)


def test_summary_counts_what_the_rows_say(store: Path) -> None:
    with Store(store) as db:
        runs = [r for r in db.runs() if r.seed < 2]
    rows = summarize_comparison(runs, families=["sealed", "wall"], planners=list(PLANNERS))
    assert [(r.family, r.planner) for r in rows] == [("sealed", "rrt"), ("sealed", "prm_star"),
                                                      ("wall", "rrt"), ("wall", "prm_star")]
    sealed, wall = rows[0], rows[2]
    assert (sealed.runs, sealed.found, sealed.smoothed, sealed.raw_ratio) == (2, 0, 0, None)
    assert (wall.runs, wall.found, wall.claimed_found, wall.smoothed) == (2, 2, 2, 2)
    table = comparison_markdown(rows)
    assert "| sealed | rrt | 2 | 0 % |" in table and "| wall | rrt | 2 | 100 % |" in table
    assert family_of("scenario-3-serpentine") == "paper's six" and family_of("maze-12") == "maze"


def test_a_planner_whose_extra_is_missing_is_left_out_with_the_reason(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "ompl", None)  # as if OMPL were not installed
    keep, skipped = available_planners(["rrt", "ompl_bit_star"])
    assert keep == ["rrt"]
    assert "needs OMPL" in skipped["ompl_bit_star"]

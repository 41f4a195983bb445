"""The experiment engine: grid, seeds, store, resume, where it runs, the report.

Small budgets keep it quick: 2 worlds x 2 planners x 2 seeds at 600 RRT* samples.
"""

from __future__ import annotations

import importlib.util
import sqlite3
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from splinepath import bundled
from splinepath.cli import app
from splinepath.experiments import SCHEMA_VERSION, Grid, PlannerSpec, Store, StoreError, derive_seed, run_grid
from splinepath.experiments import store as store_module
from splinepath.experiments.grid import RunOutcome, Task, world_family, world_sha256
from splinepath.experiments.store import VOLATILE_COLUMNS

PAPER = PlannerSpec.splinepath("paper", budget={"rrt_iterations": 600, "n_iter": 10, "n_particles": 12})
CERTIFIED = PlannerSpec.splinepath("certified", budget={"rrt_iterations": 600})


def small_grid() -> Grid:
    return Grid((bundled(6), bundled(4)), (PAPER, CERTIFIED), (0, 1))


def comparable(store: Store) -> list[tuple[Any, ...]]:
    """Every run without the columns allowed to differ (host, date, times, id), with its arrays."""
    out = []
    for r in store.runs():
        row = {k: v for k, v in r.__dict__.items() if k not in VOLATILE_COLUMNS}
        details = dict(row.pop("details"))
        arrays = store.arrays(r.id)
        out.append((tuple(sorted(row.items(), key=lambda kv: kv[0])), tuple(sorted(details.items())),
                    tuple((k, arrays[k].tobytes()) for k in sorted(arrays))))
    return sorted(out, key=repr)


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("engine") / "whole.sqlite"
    with Store(path) as db:
        run = run_grid(small_grid(), db, jobs=1)
    assert (run.ran, run.skipped, run.lost) == (8, 0, ())
    return path


def test_a_resumed_run_equals_an_uninterrupted_one(uninterrupted: Path, tmp_path: Path) -> None:
    path = tmp_path / "resumed.sqlite"
    seen: list[str] = []

    def interrupt(task: Task, outcome: RunOutcome) -> None:
        seen.append(task.key)
        if len(seen) == 3:
            raise KeyboardInterrupt  # as Ctrl-C in the client, after the third row was written

    with Store(path) as db, pytest.raises(KeyboardInterrupt):
        run_grid(small_grid(), db, jobs=1, callback=interrupt)
    with Store(path) as db:
        assert len(db) == 3 and db.finished_keys() == set(seen)
        again = run_grid(small_grid(), db, jobs=1)
        assert (again.ran, again.skipped) == (5, 3)
        assert run_grid(small_grid(), db, jobs=1).ran == 0  # nothing left to do
        resumed = comparable(db)
    with Store(uninterrupted) as db:
        assert resumed == comparable(db)


def test_a_row_is_written_whole_or_not_at_all(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    grid = Grid((bundled(6),), (PAPER,), (0,))
    real = store_module._blob
    calls = {"n": 0}

    def fail_on_second_array(a: Any) -> Any:
        calls["n"] += 1
        if calls["n"] == 2:
            raise RuntimeError("disk gone")
        return real(a)

    monkeypatch.setattr(store_module, "_blob", fail_on_second_array)
    with Store(tmp_path / "s.sqlite") as db:
        with pytest.raises(RuntimeError, match="disk gone"):
            run_grid(grid, db, jobs=1)
        assert len(db) == 0
        monkeypatch.setattr(store_module, "_blob", real)
        assert run_grid(grid, db, jobs=1).ran == 1
    db2 = sqlite3.connect(tmp_path / "s.sqlite")
    assert db2.execute("SELECT COUNT(*) FROM arrays").fetchone()[0] >= 5
    db2.close()


def test_the_store_holds_what_the_issue_lists(uninterrupted: Path) -> None:
    with Store(uninterrupted) as db:
        runs = db.runs()
        assert len(runs) == 8
        r = next(r for r in runs if r.planner == "certified" and r.world == "scenario-6-gap")
        assert r.status == "collision_free" and r.certified is True and r.error == ""
        assert r.world_sha256 == world_sha256(bundled(6)) and r.family == "scenario-6-gap"
        assert r.budget == {"rrt_iterations": 600} and r.settings == {"method": "certified"}
        assert r.optimum == pytest.approx(1.3416, abs=1e-4) and r.ratio == pytest.approx(r.length / r.optimum)
        assert r.clearance is not None and r.clearance > 0 and r.max_curvature is not None
        assert set(r.times) >= {"optimize", "verify", "total"} and r.time_total == r.times["total"]
        assert "rrt" in r.times or "front_end" in r.times
        assert r.version and r.host and r.date.endswith("+00:00")
        arrays = db.arrays(r.id)
        assert arrays["path"].shape[1] == 2 and arrays["path"].shape[0] >= 100
        assert np.allclose(arrays["path"][0], bundled(6).start) and arrays["history"].ndim == 1
        assert db.world(r.world_sha256) == bundled(6)
        known, length, path = db.optimum(r.world_sha256, 0.0, "disc")
        assert known and length == r.optimum and path is not None and path.shape[1] == 2
        paper = [x for x in runs if x.planner == "paper"]
        assert any(not x.certified for x in paper)
        assert all(("witness" in db.arrays(x.id)) == (x.status == "in_collision") for x in paper)
    raw = sqlite3.connect(uninterrupted)
    assert raw.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION
    assert raw.execute("SELECT value FROM meta WHERE key='schema_version'").fetchone()[0] == str(SCHEMA_VERSION)
    raw.close()


def test_seeds_derive_from_world_planner_and_seed() -> None:
    tasks = small_grid().tasks()
    assert len(tasks) == 8 == len(small_grid()) and len({t.key for t in tasks}) == 8
    assert len({t.plan_seed for t in tasks}) == 8  # every cell its own stream
    again = Grid((bundled(4), bundled(6)), (CERTIFIED, PAPER), (1, 0)).tasks()
    assert {t.key: t.plan_seed for t in again} == {t.key: t.plan_seed for t in tasks}  # order does not matter
    t = tasks[0]
    assert t.plan_seed == derive_seed(t.world_sha256, t.planner.name, t.seed)
    assert 0 <= t.plan_seed < 2**32
    given = Grid((bundled(6),), (PAPER,), (3, 7), seed_policy="as_given").tasks()
    assert [g.plan_seed for g in given] == [3, 7]


def test_bad_grids_get_one_sentence() -> None:
    with pytest.raises(ValueError, match="unknown setting"):
        Grid((bundled(6),), (PlannerSpec.splinepath("paper", bogus=1),), (0,))
    with pytest.raises(ValueError, match="unknown planner kind"):
        Grid((bundled(6),), (PlannerSpec("x", kind="nope"),), (0,))
    with pytest.raises(ValueError, match="planner names must be unique"):
        Grid((bundled(6),), (PAPER, PAPER), (0,))
    with pytest.raises(ValueError, match="seed"):
        Grid((bundled(6),), (PAPER,), (-1,))
    assert world_family("forest-40-7") == "forest-40" and world_family("scenario-3-serpentine") == "scenario-3-serpentine"


def test_a_file_that_is_not_a_store_is_refused(tmp_path: Path) -> None:
    junk = tmp_path / "junk.sqlite"
    junk.write_bytes(b"not sqlite at all" * 100)
    with pytest.raises(StoreError, match="not a splinepath store"):
        Store(junk)
    other = tmp_path / "other.sqlite"
    db = sqlite3.connect(other)
    db.execute("CREATE TABLE t (x)")
    db.close()
    with pytest.raises(StoreError, match="not a splinepath store"):
        Store(other)


@pytest.mark.skipif(importlib.util.find_spec("distributed") is None, reason="distributed is not installed")
def test_a_dask_local_cluster_gives_the_same_rows(uninterrupted: Path, tmp_path: Path) -> None:
    grid = Grid((bundled(6),), (PAPER, CERTIFIED), (0, 1))
    with Store(tmp_path / "dask.sqlite") as db:
        run = run_grid(grid, db, jobs=1, dask="local")
        assert run.where == "a Dask LocalCluster" and run.ran == 4
        on_dask = comparable(db)
    with Store(uninterrupted) as db:
        assert on_dask == [row for row in comparable(db) if ("world", "scenario-6-gap") in row[0]]


def test_cli_report_redraws_from_the_store(uninterrupted: Path, tmp_path: Path) -> None:
    res = CliRunner().invoke(app, ["report", str(uninterrupted), "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    text = (tmp_path / "report.md").read_text()
    assert "| scenario-6-gap | certified | 2 | 0 | 2/2 |" in text and "](box_ratio.png)" in text
    for name in ("box_ratio.png", "box_time.png"):
        assert (tmp_path / name).stat().st_size > 10_000
    res = CliRunner().invoke(app, ["report", str(tmp_path / "missing.sqlite")])
    assert res.exit_code == 1 and "no store at" in res.output


def straight_line(scenario: Any, *, seed: int, settings: Any, budget: Any) -> RunOutcome:
    """A stand-in for a comparison planner: the straight segment, never certified."""
    path = np.linspace(scenario.start, scenario.goal, 3)
    return RunOutcome(status="uncertified", times={"total": 0.0}, length=float(np.hypot(*(path[-1] - path[0]))),
                      certified=False, details={"note": settings.get("note", "")}, arrays={"path": path})


def test_a_planner_from_elsewhere_fills_the_same_store(tmp_path: Path) -> None:
    line = PlannerSpec("line", kind="tests.test_engine:straight_line", settings={"note": "peer"})
    grid = Grid((bundled(6),), (line, PAPER), (0,))
    with Store(tmp_path / "mixed.sqlite") as db:
        assert run_grid(grid, db, jobs=1).ran == 2
        r = next(r for r in db.runs() if r.planner == "line")
        assert (r.status, r.kind, r.details, r.certified) == ("uncertified", line.kind, {"note": "peer"}, False)
        assert r.ratio is not None and r.ratio < 1  # the straight line cuts through: shorter than the optimum
        assert db.arrays(r.id)["path"].shape == (3, 2)
    with pytest.raises(ValueError, match="cannot load planner"):
        Grid((bundled(6),), (PlannerSpec("x", kind="tests.test_engine:nope"),), (0,))


def test_cli_benchmark_runs_through_the_engine(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """It writes its two tables and its store into --out, nothing else anywhere, says so, and keeps the store."""
    from splinepath.cli import BENCHMARK_FILES, BENCHMARK_OUT

    out = tmp_path / "bench"
    work = tmp_path / "work"  # the working folder: nothing may appear in it
    work.mkdir()
    monkeypatch.chdir(work)
    res = CliRunner().invoke(app, ["benchmark", "--seeds", "1", "--scenarios", "6", "--methods", "certified",
                                   "--peers", "", "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "splinepath certified" in res.output and "1/1" in res.output
    assert sorted(p.name for p in out.iterdir()) == sorted(BENCHMARK_FILES)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bench", "work"] and list(work.iterdir()) == []
    rows = (out / "compare_runs.csv").read_text().splitlines()
    assert len(rows) == 2 and ",splinepath,certified,0,collision_free," in rows[1]
    wrote = res.output.strip().splitlines()[-1]
    for name in BENCHMARK_FILES:  # what it says it wrote is there
        assert str(out / name) in wrote
    with Store(out / "compare.sqlite") as db:
        assert len(db.runs()) == 1
    # its default folder is one of its own in the working folder, not the repository's benchmarks/results
    assert BENCHMARK_OUT == Path("splinepath-benchmark")
    res = CliRunner().invoke(app, ["benchmark", "--out", str(out / "compare_runs.csv")])
    assert res.exit_code == 1 and "not a folder" in res.output and list(work.iterdir()) == []

@pytest.mark.parametrize(("args", "needle"), [
    (["--seeds", "0"], "--seeds"), (["--ompl-cap", "nan"], "--ompl-cap"), (["--ompl-cap", "-1"], "--ompl-cap"),
    (["--jobs", "0"], "--jobs"), (["--scenarios", "9"], "--scenarios"), (["--scenarios", ""], "--scenarios"),
])
def test_cli_benchmark_refuses_bad_numbers_in_one_line_before_running(
    tmp_path: Path, args: list[str], needle: str
) -> None:
    res = CliRunner().invoke(app, ["benchmark", "--peers", "", "--out", str(tmp_path / "b"), *args])
    assert res.exit_code == 1 and isinstance(res.exception, SystemExit), res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("splinepath: error: ") and needle in lines[0], res.stderr
    assert not (tmp_path / "b").exists()

"""The reproduction: table builder, failed runs, claims, determinism, figures, CLI.

Small budgets keep it quick: 2 scenarios x 2 seeds, 600 RRT* samples, 20 PSO iterations.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from splinepath import Rectangle, Scenario, bundled, plan
from splinepath.cli import app
from splinepath.planners.exact.optimum import shortest_path
from splinepath.experiments.reproduce import (
    PAPER_TABLE2,
    Reproduction,
    RunRecord,
    RunStatus,
    Verdict,
    assess_claims,
    parse_settings,
    run_reproduction,
    runs_csv,
    summarize,
    table2_csv,
    table2_markdown,
    write_reproduction,
)

SMALL = {"rrt_iterations": 600, "n_iter": 20, "n_particles": 20}


def boxed_goal() -> Scenario:
    """The goal sits in a closed box of four overlapping walls: every run must fail."""
    walls = ((0.7, 0.7, 0.9, 0.72), (0.7, 0.88, 0.9, 0.9), (0.7, 0.7, 0.72, 0.9), (0.88, 0.7, 0.9, 0.9))
    return Scenario((0, 0, 1, 1), (0.1, 0.1), (0.8, 0.8), tuple(Rectangle(*w) for w in walls), name="boxed-goal")


@pytest.fixture(scope="module")
def small() -> Reproduction:
    return run_reproduction([bundled(1), bundled(6)], seeds=2, method="paper", jobs=1, **SMALL)


@pytest.fixture(scope="module")
def with_failure() -> Reproduction:
    return run_reproduction([bundled(6), boxed_goal()], seeds=[3], method="paper", jobs=1, **SMALL)


def without_times(text: str) -> list[dict[str, str]]:
    """CSV rows without the wall-clock columns (the only values allowed to change)."""
    return [{k: v for k, v in row.items() if not k.startswith("time_")} for row in csv.DictReader(io.StringIO(text))]


def test_records_one_per_scenario_and_seed_in_order(small: Reproduction) -> None:
    assert [(r.scenario, r.seed) for r in small.records] == [
        ("scenario-1-bent", 1), ("scenario-1-bent", 2), ("scenario-6-gap", 1), ("scenario-6-gap", 2)
    ]
    for r in small.records:
        assert r.ok and r.status is not RunStatus.FAILED
        result = plan(bundled(r.scenario), method="paper", seed=r.seed, **SMALL)
        assert r.K == len(result.rrt.path) and r.U == len(result.diluted_path) and r.J == 100
        assert r.length_spline == pytest.approx(result.metrics.length)
        assert r.n_iter == SMALL["n_iter"]
        assert r.cr == pytest.approx(result.optimization.history[-1])
        assert r.cr_at_80pct == pytest.approx(result.optimization.history[15])
        assert set(r.times) == {"rrt", "dilution", "optimize", "verify", "total"}


def test_table_builder_aggregates_the_runs(small: Reproduction) -> None:
    one, six = small.summaries
    assert (one.scenario, one.runs, one.failed) == ("scenario-1-bent", 2, 0)
    rows = [r for r in small.records if r.scenario == "scenario-1-bent"]
    lengths = [r.length_spline for r in rows if r.length_spline is not None]
    assert one.length_spline.median == pytest.approx(np.median(lengths))
    assert one.length_spline.low == min(lengths) and one.length_spline.high == max(lengths)
    assert one.optimum == pytest.approx(shortest_path(bundled(1)).length)
    assert one.ratio_spline.median == pytest.approx(np.median([x / one.optimum for x in lengths]))
    assert one.diluted_violations == sum(bool(r.diluted_violates) for r in rows)
    assert one.certified == sum(bool(r.certified) for r in rows)
    assert one.paper == PAPER_TABLE2["scenario-1-bent"] and six.paper is not None
    assert six.paper.length_spline == 1.375


def test_tables_hold_ours_and_the_papers(small: Reproduction) -> None:
    agg = list(csv.DictReader(io.StringIO(table2_csv(small.summaries))))
    assert [a["scenario"] for a in agg] == ["scenario-1-bent", "scenario-6-gap"]
    assert agg[0]["paper_length_spline"] == "2.33" and agg[1]["paper_K"] == "12"
    assert float(agg[0]["optimum"]) == pytest.approx(2.2885, abs=1e-4)
    per_seed = list(csv.DictReader(io.StringIO(runs_csv(small.records))))
    assert len(per_seed) == 4 and {r["status"] for r in per_seed} <= {s.value for s in RunStatus}
    md = table2_markdown(small.summaries, small.claims)
    assert "*2.330*" in md and "*paper*" in md and "The paper's claims" in md


def test_a_failed_run_is_reported_not_dropped(with_failure: Reproduction) -> None:
    gap, boxed = with_failure.records
    assert gap.ok
    assert boxed.status is RunStatus.FAILED and boxed.error.startswith("NoPathFound")
    assert boxed.length_spline is None and boxed.optimum is None
    summary = with_failure.summaries[1]
    assert (summary.runs, summary.failed, summary.succeeded) == (1, 1, 0)
    assert summary.length_spline.median is None and summary.length_spline.format() == "—"
    rows = list(csv.DictReader(io.StringIO(runs_csv(with_failure.records))))
    assert rows[1]["status"] == "failed" and "NoPathFound" in rows[1]["error"]
    agg = list(csv.DictReader(io.StringIO(table2_csv(with_failure.summaries))))
    assert agg[1]["failed"] == "1" and agg[1]["length_spline_median"] == ""
    assert "0/1 (1 failed)" in table2_markdown(with_failure.summaries)


DATA = Path(__file__).parent / "data"


def strip_times(text: str) -> str:
    rows = list(csv.reader(io.StringIO(text)))
    keep = [i for i, h in enumerate(rows[0]) if not h.startswith("time_")]
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows([[r[i] for i in keep] for r in rows])
    return buf.getvalue()


def test_table2_from_the_engine_equals_the_table_before_it(small: Reproduction) -> None:
    # Written by reproduce.run_reproduction before the engine existed (same scenarios, seeds, settings);
    # min_clearance and max_penetration since rewritten, measured on the continuous curve (issue 23):
    # signed (it was 0 inside an obstacle) and the deepest point (it was the deepest of 4000 samples).
    assert strip_times(table2_csv(small.summaries)) == (DATA / "table2_paper_s1s6_seeds12.csv").read_text()
    assert strip_times(runs_csv(small.records)) == (DATA / "runs_paper_s1s6_seeds12.csv").read_text()


def test_same_seeds_give_the_same_tables_also_on_a_process_pool(small: Reproduction) -> None:
    again = run_reproduction([bundled(1), bundled(6)], seeds=2, method="paper", jobs=2, **SMALL)
    assert again.jobs == 2
    assert without_times(runs_csv(again.records)) == without_times(runs_csv(small.records))
    assert without_times(table2_csv(again.summaries)) == without_times(table2_csv(small.summaries))
    assert again.claims == small.claims


def test_figures_and_report_are_written(small: Reproduction, tmp_path: Path) -> None:
    written = write_reproduction(small, tmp_path)
    for name in ("table2.csv", "runs.csv", "table2.md", "report.md", "fig1_scenarios.png",
                 "fig2_convergence.png", "fig3_paths.png", "paths/scenario-1.png", "paths/scenario-6.png"):
        path = tmp_path / name
        assert path.is_file() and path.stat().st_size > 0, name
        if name.endswith(".png"):
            assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
            assert path.stat().st_size > 10_000, name  # a drawn figure, not a blank canvas
    assert written["report"] == tmp_path / "report.md"
    report = (tmp_path / "report.md").read_text()
    assert "](fig3_paths.png)" in report and "](fig2_convergence.png)" in report
    assert "](paths/scenario-6.png)" in report


def test_a_certified_reproduction_draws_its_own_front_end_and_optimum_and_no_cr(tmp_path: Path) -> None:
    from splinepath.io.plotting import plan_title

    rep = run_reproduction([bundled(6)], seeds=[1], method="certified", jobs=1)
    d = rep.representative("scenario-6-gap")
    assert d is not None and d.front_end == "visibility"  # its path is the shortest one, not p_RRT*
    assert d.optimum is not None and d.optimum == pytest.approx(rep.optima["scenario-6-gap"])
    assert "Cr" not in plan_title(d) and "× optimum" in plan_title(d)
    written = write_reproduction(rep, tmp_path)
    assert "fig2" not in written and not (tmp_path / "fig2_convergence.png").exists()  # VCT-PSO did not run
    assert "Fig. 2" not in (tmp_path / "report.md").read_text()


def record(scenario: str, seed: int, rrt: float, spline: float, **kw: object) -> RunRecord:
    fields: dict[str, object] = {
        "K": 10, "U": 5, "J": 100, "length_diluted": rrt, "diluted_violates": False, "cr": spline / rrt,
        "cr_at_80pct": spline / rrt, "n_iter": 100, "certified": True, "optimum": 1.0,
    }
    fields.update(kw)
    return RunRecord(scenario, seed, "paper", RunStatus.COLLISION_FREE, length_rrt=rrt,
                     length_spline=spline, **fields)  # type: ignore[arg-type]


def test_claims_are_computed_from_the_data() -> None:
    good = [record("scenario-4-slit", s, 1.0, 0.98) for s in (1, 2, 3)]
    claims = assess_claims(good, summarize(good, ["scenario-4-slit"], {}))
    verdicts = {c.key: c.verdict for c in claims}
    assert verdicts == {
        "shortening": Verdict.CONFIRMED, "violation": Verdict.NOT_CONFIRMED, "convergence": Verdict.CONFIRMED
    }
    assert "3 of 3 runs" in claims[0].sentence

    bad = [
        record("scenario-4-slit", s, 1.0, 1.01, diluted_violates=True, diluted_depth=0.002, cr_at_80pct=1.1)
        for s in (1, 2)
    ]
    claims = assess_claims(bad, summarize(bad, ["scenario-4-slit"], {}))
    verdicts = {c.key: c.verdict for c in claims}
    assert verdicts == {
        "shortening": Verdict.NOT_CONFIRMED, "violation": Verdict.CONFIRMED, "convergence": Verdict.NOT_CONFIRMED
    }
    assert "2.0 mm" in claims[1].sentence

    failed = [RunRecord("scenario-4-slit", 1, "paper", RunStatus.FAILED, error="NoPathFound: x")]
    assert {c.verdict for c in assess_claims(failed, summarize(failed, ["scenario-4-slit"], {}))} == {
        Verdict.NO_DATA
    }


def test_inputs_are_checked_before_any_run() -> None:
    with pytest.raises(ValueError, match="unknown setting"):
        run_reproduction([bundled(6)], seeds=1, method="paper", no_such_setting=1)
    with pytest.raises(ValueError, match="unique"):
        run_reproduction([bundled(6), bundled(6)], seeds=1)
    with pytest.raises(ValueError, match="seed"):
        run_reproduction([bundled(6)], seeds=0)


def test_parse_settings() -> None:
    assert parse_settings(["rrt_iterations=600", "rrt_time_limit=null", "w=0.5"]) == {
        "rrt_iterations": 600, "rrt_time_limit": None, "w": 0.5
    }
    with pytest.raises(ValueError, match="NAME=VALUE"):
        parse_settings(["600"])


def test_cli_reproduce(tmp_path: Path) -> None:
    runner = CliRunner()
    args = ["reproduce", "--seeds", "1", "-s", "6", "--jobs", "1", "--no-progress", "--out", str(tmp_path)]
    args += ["--set", "rrt_iterations=600", "--set", "n_iter=5", "--set", "n_particles=10"]
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    table2_csv_before = (tmp_path / "table2.csv").read_text()
    assert "1 runs" in res.output and (tmp_path / "table2.md").is_file() and (tmp_path / "runs.sqlite").is_file()
    assert "](box_ratio.png)" in (tmp_path / "store_report.md").read_text()
    again = runner.invoke(app, args)
    assert again.exit_code == 0 and "1 resumed from" in again.output  # the store is resumed
    fresh = runner.invoke(app, [*args, "--fresh"])
    assert fresh.exit_code == 0 and "resumed" not in fresh.output
    assert strip_times((tmp_path / "table2.csv").read_text()) == strip_times(table2_csv_before)
    res = runner.invoke(app, ["reproduce", "--out", str(tmp_path), "--set", "bogus=1"])
    assert res.exit_code == 1 and "unknown setting" in res.output

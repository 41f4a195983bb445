"""Text and files out: ``runs.csv``, Table 2 (CSV, Markdown), ``report.md`` and the figures.

:func:`write_reproduction` writes a :class:`~.reproduction.Reproduction` into a
folder; :func:`store_report` writes the engine's report of any store (a table
per planner and world family, box plots of length ratio and time, like
Planner Arena's).
"""

from __future__ import annotations

import csv
import dataclasses
import io
import os
import platform
import statistics
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .claims import Claim
from .records import STAGES, RunRecord
from .records import shortening_pct
from .summaries import PAPER_SHORTENING_PCT, PaperRow, ScenarioSummary, Spread
from .summaries import short_name as _short
from .._types import FloatArray

if TYPE_CHECKING:
    from .reproduction import Reproduction
    from .store import Store, StoredRun



def _num(x: float | int | bool | None, fmt: str) -> str:
    if x is None:
        return ""
    if isinstance(x, bool):
        return "yes" if x else "no"
    return format(x, fmt)


def _csv_text(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    return buf.getvalue()


_RUN_COLUMNS: tuple[tuple[str, str], ...] = (
    ("K", "d"),
    ("U", "d"),
    ("J", "d"),
    ("length_rrt", ".6f"),
    ("length_diluted", ".6f"),
    ("length_spline", ".6f"),
    ("length_samples", ".6f"),
    ("diluted_violates", ""),
    ("diluted_depth", ".6f"),
    ("cr", ".6g"),
    ("cr_at_80pct", ".6g"),
    ("cr_below_1_at", "d"),
    ("penalty_iterations", "d"),
    ("n_iter", "d"),
    ("certified", ""),
    ("samples_free", ""),
    ("min_clearance", ".6g"),
    ("max_penetration", ".6g"),
    ("optimum", ".6f"),
)


def runs_csv(records: Sequence[RunRecord]) -> str:
    """The per-seed rows as CSV text (times in the last columns)."""
    header = ["scenario", "seed", "method", "status", *(n for n, _ in _RUN_COLUMNS)]
    header += ["ratio_rrt", "ratio_diluted", "ratio_spline", "shortening_pct"]
    header += [f"time_{k}_s" for k in STAGES] + ["error"]
    rows = []
    for r in records:
        row = [r.scenario, str(r.seed), r.method, r.status.value]
        row += [_num(getattr(r, n), f) for n, f in _RUN_COLUMNS]
        row += [_num(r.ratio(x), ".6f") for x in (r.length_rrt, r.length_diluted, r.length_spline)]
        row += [_num(r.shortening_pct, ".4f")]
        row += [_num(r.times.get(k), ".4f") for k in STAGES] + [r.error]
        rows.append(row)
    return _csv_text(header, rows)


def _spread_cells(s: Spread, fmt: str) -> list[str]:
    return [_num(s.median, fmt), _num(s.low, fmt), _num(s.high, fmt)]


def table2_csv(summaries: Sequence[ScenarioSummary]) -> str:
    """Table 2 (medians, min, max per scenario) with the paper's values, as CSV text."""
    spreads: tuple[tuple[str, str], ...] = (
        ("K", "g"),
        ("U", "g"),
        ("J", "g"),
        ("length_rrt", ".6f"),
        ("length_diluted", ".6f"),
        ("length_spline", ".6f"),
        ("cr", ".6g"),
        ("ratio_rrt", ".6f"),
        ("ratio_diluted", ".6f"),
        ("ratio_spline", ".6f"),
        ("min_clearance", ".6g"),
        ("max_penetration", ".6f"),
        ("diluted_depth", ".6f"),
        ("shortening_pct", ".4f"),
    )
    header = ["scenario", "runs", "failed"]
    for name, _ in spreads:
        header += [f"{name}_median", f"{name}_min", f"{name}_max"]
    header += ["diluted_violations", "certified", "samples_free", "optimum"]
    header += [f"paper_{f.name}" for f in dataclasses.fields(PaperRow)]
    for k in STAGES:
        header += [f"time_{k}_median_s", f"time_{k}_min_s", f"time_{k}_max_s"]
    rows = []
    for s in summaries:
        row = [s.scenario, str(s.runs), str(s.failed)]
        for name, fmt in spreads:
            row += _spread_cells(getattr(s, name), fmt)
        row += [str(s.diluted_violations), str(s.certified), str(s.samples_free), _num(s.optimum, ".6f")]
        p = s.paper
        row += ["" for _ in dataclasses.fields(PaperRow)] if p is None else [
            _num(getattr(p, f.name), "g") for f in dataclasses.fields(PaperRow)
        ]
        for k in STAGES:
            row += _spread_cells(s.times[k], ".4f")
        rows.append(row)
    return _csv_text(header, rows)


def _mm(s: Spread) -> str:
    """A spread of metres shown in millimetres."""
    if s.median is None or s.low is None or s.high is None:
        return "—"
    return Spread(1000 * s.median, 1000 * s.low, 1000 * s.high).format(".2f")


def _md_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def table2_markdown(summaries: Sequence[ScenarioSummary], claims: Sequence[Claim] = ()) -> str:
    """Table 2 as Markdown: ours beside the paper's, what the paper leaves out, times, claims."""
    out = [
        "## Table 2, ours beside the paper's\n",
        "Ours: median [min–max] over the seeds; *paper*: its single run. Lengths in metres; "
        "s_j is the length of the continuous spline.\n",
    ]
    rows = []
    for s in summaries:
        runs = f"{s.succeeded}/{s.runs}" + (f" ({s.failed} failed)" if s.failed else "")
        rows.append(
            [
                _short(s.scenario),
                "ours",
                runs,
                s.K.format("g"),
                s.U.format("g"),
                s.J.format("g"),
                s.length_rrt.format(),
                s.length_diluted.format(),
                s.length_spline.format(),
                f"{s.diluted_violations}/{s.succeeded} runs",
            ]
        )
        p = s.paper
        if p is not None:
            rows.append(
                [
                    "",
                    "*paper*",
                    "*1*",
                    f"*{p.K}*",
                    f"*{p.U}*",
                    f"*{p.J}*",
                    f"*{p.length_rrt:.3f}*",
                    f"*{p.length_diluted:.3f}*",
                    f"*{p.length_spline:.3f}*",
                    f"*{'Yes' if p.diluted_violates else 'No'}*",
                ]
            )
    out.append(
        _md_table(
            ["scenario", "", "runs", "K", "U", "J", "p_RRT*", "diluted", "s_j", "diluted violates"],
            rows,
        )
    )
    out.append("\n## What the paper leaves out\n")
    out.append(
        "Exact optimum: the shortest collision-free length for a point robot (visibility graph); "
        "ratios are each length over it (below 1: the path cuts through an obstacle). "
        "Certified: runs whose continuous spline is proven collision-free; J samples all free: "
        "runs whose J samples s_j, all the paper checks, are outside the obstacles; depth: the "
        "spline's deepest point inside an obstacle (0: none), and the same for the diluted path.\n"
    )
    rows = []
    for s in summaries:
        rows.append(
            [
                _short(s.scenario),
                s.cr.format(".4f"),
                _num(s.optimum, ".4f") or "—",
                s.ratio_rrt.format(".4f"),
                s.ratio_diluted.format(".4f"),
                s.ratio_spline.format(".4f"),
                s.shortening_pct.format(".2f"),
                f"{s.certified}/{s.succeeded}",
                f"{s.samples_free}/{s.succeeded}",
                _mm(s.max_penetration),
                _mm(s.diluted_depth),
            ]
        )
    out.append(
        _md_table(
            [
                "scenario",
                "Cr",
                "optimum",
                "p_RRT*/opt",
                "diluted/opt",
                "s_j/opt",
                "s_j shorter than p_RRT*, %",
                "spline certified",
                "J samples all free",
                "spline depth, mm",
                "diluted depth, mm",
            ],
            rows,
        )
    )
    out.append("\n## Time per stage, s (wall-clock, varies between runs)\n")
    rows = [[_short(s.scenario), *(s.times[k].format(".2f") for k in STAGES)] for s in summaries]
    out.append(_md_table(["scenario", *STAGES], rows))
    if claims:
        out.append("\n## The paper's claims\n")
        for c in claims:
            out.append(f"- **{c.paper}** {c.sentence}\n")
    return "\n".join(out)


def report_markdown(rep: Reproduction, figures: Mapping[str, str] | None = None) -> str:
    """``report.md``: settings, Table 2, the claims, failures and the figures inline.

    ``figures`` maps a caption to a path relative to the report.
    """
    figs = dict(figures or {})
    settings = ", ".join(f"{k}={v!r}" for k, v in sorted(rep.settings.items())) or "the paper's defaults"
    seeds = rep.seeds
    seed_text = f"{seeds[0]}–{seeds[-1]}" if seeds == tuple(range(seeds[0], seeds[0] + len(seeds))) else ", ".join(map(str, seeds))
    lines = [
        "# Reproduction of the paper's Table 2 and Figs. 1–3\n",
        f"Method `{rep.method}`, clearance {rep.clearance:g} m, settings: {settings}; "
        f"{len(rep.scenarios)} scenarios × {len(seeds)} seeds ({seed_text}) = {len(rep.records)} runs, "
        f"{rep.n_failed} failed; "
        + (
            "every run read back from the store"
            if rep.resumed >= len(rep.records)
            else f"ran on {rep.where}" + (f" ({rep.resumed} runs resumed from the store)" if rep.resumed else "")
            + f", {rep.wall_time_s:.1f} s wall time"
        )
        + f" ({os.cpu_count()} cores, Python {platform.python_version()}).\n",
        "Per-seed rows: `runs.csv`; the aggregate: `table2.csv`; every run with its paths: "
        f"`{rep.store.name if rep.store is not None else 'runs.sqlite'}` (`splinepath report` redraws "
        "this report from it; `store_report.md` has box plots of length and time per scenario). Every value but the times repeats exactly for the same seeds; the "
        "times are measured after each worker planned a warm-up world, so no numba compile is in them.\n",
    ]
    if "fig1" in figs:
        lines.append(f"![Fig. 1: the six scenarios]({figs.pop('fig1')})\n")
    lines.append(table2_markdown(rep.summaries, rep.claims))
    lo, hi = PAPER_SHORTENING_PCT
    own = [(p.length_rrt, p.length_spline) for p in (s.paper for s in rep.summaries) if p is not None]
    if own:
        by_spline = [shortening_pct(a, b) for a, b in own]
        by_rrt = [100 * (a - b) / a for a, b in own]
        lines.append(
            f"*On claim (a):* the paper's own Table 2 rows give {min(by_spline):.2f}–{max(by_spline):.2f} % "
            f"when the difference is taken relative to s_j and {min(by_rrt):.2f}–{max(by_rrt):.2f} % "
            f"relative to p_RRT*; its stated {lo:.2f}–{hi:.2f} % matches the first, so our "
            "shortening is measured the same way.\n"
        )
    failed = [r for r in rep.records if not r.ok]
    if failed:
        lines.append("\n## Failed runs\n")
        lines += [f"- {r.scenario} seed {r.seed}: {r.error}" for r in failed]
        lines.append("")
    if "fig2" in figs:
        lines.append("\n## Convergence (Fig. 2)\n")
        lines.append(f"![Fig. 2: best Cr per iteration]({figs.pop('fig2')})\n")
    if "fig3" in figs:
        lines.append("\n## Paths (Fig. 3)\n")
        drawn = ("p_RRT* green (wide, beneath), diluted path red (dashed, above the spline), spline blue "
                 "with its knots" if rep.method == "paper" else
                 "the front-end's path green (wide, beneath), the seed polyline red (dashed, above the "
                 "spline), spline blue with its knots as small rings")
        lines.append(
            f"One representative seed per scenario (spline length nearest the median); {drawn}; "
            "where the spline is proven in collision, a red cross marks the witness and an inset "
            "zooms on it, so the millimetre-deep cut shows.\n"
        )
        lines.append(f"![Fig. 3: paths]({figs.pop('fig3')})\n")
    if figs:
        lines.append("\n## Each scenario, closer\n")
        lines += [f"![{caption}]({path})\n" for caption, path in figs.items()]
    return "\n".join(lines)


def write_reproduction(rep: Reproduction, out: str | Path, *, figures: bool = True) -> dict[str, Path]:
    """Write ``table2.csv``, ``runs.csv``, ``table2.md``, the figures and ``report.md`` into ``out``.

    Returns
    -------
    dict of str to Path
        What was written, by role.
    """
    from ..io import figures as figs
    from ..io.plotting import save_figure

    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    written: dict[str, Path] = {}

    def text(role: str, name: str, content: str) -> None:
        path = folder / name
        path.write_text(content, encoding="utf-8")
        written[role] = path

    text("table2_csv", "table2.csv", table2_csv(rep.summaries))
    text("runs_csv", "runs.csv", runs_csv(rep.records))
    text("table2_md", "table2.md", table2_markdown(rep.summaries, rep.claims))
    inline: dict[str, str] = {}
    if figures:
        made = {"fig1": ("fig1_scenarios.png", figs.figure_scenarios(rep.scenarios))}
        if rep.method == "paper":  # Fig. 2 is VCT-PSO's convergence in Cr: no other method minimizes Cr
            made["fig2"] = ("fig2_convergence.png", figs.figure_convergence(_convergence_inputs(rep)))
        reps = [r for r in (rep.representative(sc.name) for sc in rep.scenarios) if r is not None]
        if reps:
            made["fig3"] = ("fig3_paths.png", figs.figure_paths(reps))
        for sc in rep.scenarios:
            result = rep.representative(sc.name)
            if result is not None:
                made[f"{sc.name}"] = (
                    f"paths/{_path_file(sc.name)}",
                    figs.figure_path(result, optimum=rep.optimum_paths.get(sc.name)),
                )
        for role, (name, fig) in made.items():
            save_figure(fig, folder / name)
            written[role] = folder / name
            inline[role] = name
    text("report", "report.md", report_markdown(rep, inline))
    return written


def _path_file(name: str) -> str:
    """``scenario-3-serpentine`` -> ``scenario-3.png``; other names keep their own."""
    parts = name.split("-")
    if len(parts) >= 2 and parts[0] == "scenario" and parts[1].isdigit():
        return f"scenario-{parts[1]}.png"
    return f"{name}.png"


def _convergence_inputs(rep: Reproduction) -> dict[str, list[FloatArray]]:
    """Histories of scenarios 1 and 6 (as in the paper), else of the first and last scenario."""
    names = [sc.name for sc in rep.scenarios]
    wanted = [n for n in names if n in ("scenario-1-bent", "scenario-6-gap")]
    if len(wanted) < 2:
        wanted = list(dict.fromkeys([names[0], names[-1]]))
    return {n: rep.histories(n) for n in wanted}


# -- the engine's report of any store -------------------------------------------------
def _median_range(values: Sequence[float], fmt: str) -> str:
    v = [x for x in values if x is not None and np.isfinite(x)]
    if not v:
        return "—"
    return Spread(float(statistics.median(v)), min(v), max(v)).format(fmt)


def store_summary_markdown(runs: Sequence[StoredRun]) -> str:
    """One row per (world family, planner): runs, failed, certified, length / optimum, time."""
    cells: dict[tuple[str, str], list[StoredRun]] = {}
    for r in runs:
        cells.setdefault((r.family, r.planner), []).append(r)
    rows = []
    for (family, planner), rs in cells.items():
        ok = [r for r in rs if r.ok]
        rows.append([
            family, planner, str(len(rs)), str(len(rs) - len(ok)),
            f"{sum(bool(r.certified) for r in ok)}/{len(ok)}",
            _median_range([r.ratio for r in ok if r.ratio is not None], ".4f"),
            _median_range([r.time_total for r in ok if r.time_total is not None], ".3f"),
        ])
    return _md_table(
        ["world family", "planner", "runs", "failed", "certified", "length / optimum", "time, s"], rows
    )


def store_report(store: Store, out: str | Path, *, name: str = "report.md") -> dict[str, Path]:
    """The report of any store, with box plots of length ratio and time per planner per world family.

    Writes ``name``, ``box_ratio.png`` and ``box_time.png`` into ``out``
    (the runs are not run again: everything comes from the store).
    """
    from ..io import figures as figs
    from ..io.plotting import save_figure

    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    runs = store.runs()
    ratio: dict[str, dict[str, list[float]]] = {}
    times: dict[str, dict[str, list[float]]] = {}
    for r in runs:
        if not r.ok:
            continue
        if r.ratio is not None:
            ratio.setdefault(r.family, {}).setdefault(r.planner, []).append(r.ratio)
        if r.time_total is not None:
            times.setdefault(r.family, {}).setdefault(r.planner, []).append(r.time_total)
    written: dict[str, Path] = {}
    if ratio:
        save_figure(figs.figure_boxplots(ratio, ylabel="length / exact optimum", reference=1.0,
                                         title="Length over the exact optimum"), folder / "box_ratio.png")
        written["box_ratio"] = folder / "box_ratio.png"
    if times:
        save_figure(figs.figure_boxplots(times, ylabel="time per run, s (log)", log=True,
                                         title="Planning time (workers warmed, no compile)"), folder / "box_time.png")
        written["box_time"] = folder / "box_time.png"
    hosts = sorted({r.host for r in runs})
    versions = sorted({r.version for r in runs})
    lines = [
        "# Experiment report\n",
        f"Store `{store.path.name}` (schema version {store.meta('schema_version')}): {len(runs)} runs of "
        f"{len({r.world for r in runs})} world(s) × {len({r.planner for r in runs})} planner(s), "
        f"{sum(not r.ok for r in runs)} failed; splinepath {', '.join(versions) or '—'} on "
        f"{', '.join(hosts) or '—'}.\n",
        "Medians [min–max] over the successful runs; length / optimum is the returned path's length over "
        "the exact shortest path (visibility graph, same clearance); certified: proven collision-free on "
        "the continuous curve.\n",
        store_summary_markdown(runs),
    ]
    if "box_ratio" in written:
        lines.append("![Length over the exact optimum per planner and world family](box_ratio.png)\n")
    if "box_time" in written:
        lines.append("![Time per run per planner and world family](box_time.png)\n")
    failed = [r for r in runs if not r.ok]
    if failed:
        lines.append("## Failed runs\n")
        lines += [f"- {r.world} {r.planner} seed {r.seed}: {r.error}" for r in failed[:50]]
        if len(failed) > 50:
            lines.append(f"- … and {len(failed) - 50} more (see the store)")
        lines.append("")
    path = folder / name
    path.write_text("\n".join(lines), encoding="utf-8")
    written["store_report"] = path
    return written

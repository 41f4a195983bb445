"""Reproduce the paper's Table 2 and Figs. 1-3 as distributions over seeds (a facade).

The work is done by the experiment engine, :mod:`splinepath.experiments`;
this module keeps the names that scripts and tests import from here.
"""

from __future__ import annotations

from .claims import CONVERGENCE_QUORUM, CONVERGENCE_TOLERANCE, Claim, Verdict, assess_claims
from .grid import parse_settings
from .progress import progress_bar
from .records import (
    DEPTH_SAMPLES,
    PENALTY_CR,
    STAGES,
    RunRecord,
    RunStatus,
    diluted_path_depth,
    diluted_path_violates,
    failed_record,
    record_run,
    shortening_pct,
)
from .report import report_markdown, runs_csv, table2_csv, table2_markdown, write_reproduction
from .reproduction import (
    STORE_NAME,
    Reproduction,
    reproduce_to_folder,
    reproduction_from_store,
    run_reproduction,
)
from .runner import default_jobs
from .summaries import PAPER_SHORTENING_PCT, PAPER_TABLE2, PaperRow, ScenarioSummary, Spread, summarize

__all__ = [
    "CONVERGENCE_QUORUM",
    "CONVERGENCE_TOLERANCE",
    "DEPTH_SAMPLES",
    "PAPER_SHORTENING_PCT",
    "PAPER_TABLE2",
    "PENALTY_CR",
    "STAGES",
    "STORE_NAME",
    "Claim",
    "PaperRow",
    "Reproduction",
    "RunRecord",
    "RunStatus",
    "ScenarioSummary",
    "Spread",
    "Verdict",
    "assess_claims",
    "default_jobs",
    "diluted_path_depth",
    "diluted_path_violates",
    "failed_record",
    "parse_settings",
    "progress_bar",
    "record_run",
    "report_markdown",
    "reproduce_to_folder",
    "reproduction_from_store",
    "run_reproduction",
    "runs_csv",
    "shortening_pct",
    "summarize",
    "table2_csv",
    "table2_markdown",
    "write_reproduction",
]

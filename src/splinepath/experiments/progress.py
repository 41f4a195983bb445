"""A rich progress bar for a grid's runs (on stderr)."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

from .grid import RunOutcome, Task
from .runner import Callback


@contextmanager
def progress_bar(total: int, *, enabled: bool = True, label: str = "running") -> Iterator[Callback]:
    """A rich progress bar on stderr; yields the ``callback`` for :func:`~.runner.run_grid`.

    ``total`` is the number of runs still to do (the store's finished ones excluded).
    """
    if not enabled:
        yield lambda task, outcome: None
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=Console(stderr=True),
    ) as bar:
        job = bar.add_task(label, total=total)
        failed = 0

        def tick(task: Task, outcome: RunOutcome) -> None:
            nonlocal failed
            failed += outcome.status == "failed"
            note = f", {failed} failed" if failed else ""
            bar.update(job, advance=1, description=f"{task.world.name} {task.planner.name} seed {task.seed}{note}")

        yield tick

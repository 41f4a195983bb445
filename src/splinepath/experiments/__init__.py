"""The experiment engine: grids of worlds x planners x seeds, run into a resumable SQLite store.

One module a role:

* :mod:`.grid`: :class:`PlannerSpec`, :class:`Grid`, :class:`Task`, the
  planner registry and how one task runs (:func:`execute`);
* :mod:`.runner`: :func:`run_grid` here, on local processes or on Dask;
* :mod:`.store`: the SQLite :class:`Store` (schema in its doc and the README);
* :mod:`.records`: the paper's per-run record;
* :mod:`.summaries`: Table 2; :mod:`.claims`: the paper's claims;
* :mod:`.reproduction`: the paper's reproduction on the engine;
* :mod:`.report`: CSV, Markdown, figures, the store's report;
* :mod:`.progress`: the progress bar.
"""

from .grid import PLANNERS, Grid, PlannerSpec, RunOutcome, Task, derive_seed, execute, world_sha256
from .runner import GridRun, run_grid
from .store import SCHEMA_VERSION, Store, StoredRun, StoreError

__all__ = [
    "PLANNERS",
    "SCHEMA_VERSION",
    "Grid",
    "GridRun",
    "PlannerSpec",
    "RunOutcome",
    "Store",
    "StoreError",
    "StoredRun",
    "Task",
    "derive_seed",
    "execute",
    "run_grid",
    "world_sha256",
]

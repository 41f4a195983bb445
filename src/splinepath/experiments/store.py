"""The experiment store: one SQLite file, one row per run (stdlib ``sqlite3``).

Schema (version :data:`SCHEMA_VERSION`, kept in ``PRAGMA user_version`` and
in the ``meta`` table):

``runs``
    One row per finished run: ``key`` (sha256 of world, planner, settings,
    budget, seed and seed policy; unique), ``version``, ``host``, ``date``,
    ``world``, ``world_sha256``, ``family``, ``planner``, ``kind``,
    ``settings`` (JSON), ``budget`` (JSON), ``seed``, ``plan_seed``,
    ``status``, ``error``, ``times`` (JSON, seconds per stage),
    ``time_total``, ``length``, ``optimum``, ``ratio`` (length over
    optimum), ``certified``, ``clearance``, ``max_curvature``, ``details``
    (JSON, the planner's own fields).
``arrays``
    ``(run_id, role)``: float64 arrays of a run as raw little-endian bytes
    with their shape (``path``: the returned curve; splinepath also keeps
    ``rrt``, ``diluted``, ``knots``, ``history``, ``witness``).
``worlds``
    ``sha256`` -> ``name`` and the world's canonical JSON.
``optima``
    ``(world_sha256, clearance, shape)`` -> the exact optimum's ``length``
    (NULL: no path) and ``path``; computed once per world and kept.
``meta``
    ``key`` -> ``value`` (``schema_version``, and what wrote the store).

Only the client writes, each run (its row and its arrays) in one
transaction: an interrupt leaves every finished run and no half of one.
"""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import SplinepathError
from ..world.scenario import Scenario
from .grid import RunOutcome, Task, canonical, world_family, world_json
from .._types import FloatArray


#: bump when a table or column changes meaning; README documents each version
SCHEMA_VERSION = 1

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS worlds (sha256 TEXT PRIMARY KEY, name TEXT NOT NULL, json TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS optima (
    world_sha256 TEXT NOT NULL, clearance REAL NOT NULL, shape TEXT NOT NULL,
    length REAL, path BLOB, rows INTEGER,
    PRIMARY KEY (world_sha256, clearance, shape)
);
CREATE TABLE IF NOT EXISTS runs (
    id INTEGER PRIMARY KEY,
    key TEXT NOT NULL UNIQUE,
    version TEXT NOT NULL, host TEXT NOT NULL, date TEXT NOT NULL,
    world TEXT NOT NULL, world_sha256 TEXT NOT NULL, family TEXT NOT NULL,
    planner TEXT NOT NULL, kind TEXT NOT NULL, settings TEXT NOT NULL, budget TEXT NOT NULL,
    seed INTEGER NOT NULL, plan_seed INTEGER NOT NULL,
    status TEXT NOT NULL, error TEXT NOT NULL,
    times TEXT NOT NULL, time_total REAL,
    length REAL, optimum REAL, ratio REAL, certified INTEGER, clearance REAL, max_curvature REAL,
    details TEXT NOT NULL
);
CREATE INDEX IF NOT EXISTS runs_by_cell ON runs (world, planner, seed);
CREATE TABLE IF NOT EXISTS arrays (
    run_id INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
    role TEXT NOT NULL, rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB NOT NULL,
    PRIMARY KEY (run_id, role)
);
"""

#: columns of ``runs`` that vary between two executions of the same task
VOLATILE_COLUMNS = ("id", "host", "date", "times", "time_total")


class StoreError(SplinepathError, ValueError):
    """The file is not a splinepath store, or one of another schema version."""


def _blob(a: FloatArray) -> tuple[int, int, bytes]:
    a = np.ascontiguousarray(a, dtype="<f8")
    two = a.reshape(a.shape[0], -1) if a.ndim >= 1 else a.reshape(1, 1)
    return int(two.shape[0]), int(two.shape[1]), two.tobytes()


def _unblob(rows: int, cols: int, data: bytes) -> FloatArray:
    a = np.frombuffer(data, dtype="<f8").astype(np.float64).reshape(rows, cols)
    return a[:, 0].copy() if cols == 1 else a


@dataclass(frozen=True)
class StoredRun:
    """One row of ``runs``, read back (``times``, ``settings``, ``budget``, ``details`` decoded)."""

    id: int
    key: str
    version: str
    host: str
    date: str
    world: str
    world_sha256: str
    family: str
    planner: str
    kind: str
    settings: Mapping[str, Any]
    budget: Mapping[str, Any]
    seed: int
    plan_seed: int
    status: str
    error: str
    times: Mapping[str, float]
    time_total: float | None
    length: float | None
    optimum: float | None
    ratio: float | None
    certified: bool | None
    clearance: float | None
    max_curvature: float | None
    details: Mapping[str, Any]

    @property
    def ok(self) -> bool:
        return self.status != "failed"


_JSON_COLUMNS = ("settings", "budget", "times", "details")


class Store:
    """An open store. Use as a context manager, or call :meth:`close`.

    Parameters
    ----------
    path : str or Path
        Created (with its folder) when missing.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if self.path.exists() and not self.path.is_file():
            raise StoreError(f"{self.path} is not a file")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self._db = sqlite3.connect(self.path, isolation_level=None)
            version = self._db.execute("PRAGMA user_version").fetchone()[0]
            tables = {r[0] for r in self._db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"{self.path} is not a splinepath store (SQLite says: {exc})") from None
        if tables and "runs" not in tables:
            self._db.close()
            raise StoreError(f"{self.path} is an SQLite file but not a splinepath store")
        if tables and version != SCHEMA_VERSION:
            self._db.close()
            raise StoreError(
                f"{self.path} has store schema version {version}; this splinepath reads version {SCHEMA_VERSION}"
            )
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=NORMAL")  # durable against a crash of the program
        self._db.execute("PRAGMA foreign_keys=ON")
        if not tables:
            self._db.executescript(_SCHEMA)
        with self._transaction():
            self._db.execute(f"PRAGMA user_version={SCHEMA_VERSION}")
            self._db.execute("INSERT OR IGNORE INTO meta VALUES ('schema_version', ?)", (str(SCHEMA_VERSION),))

    # -- plumbing ------------------------------------------------------------------
    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    class _Tx:
        def __init__(self, db: sqlite3.Connection) -> None:
            self.db = db

        def __enter__(self) -> None:
            self.db.execute("BEGIN IMMEDIATE")

        def __exit__(self, kind: object, *rest: object) -> None:
            self.db.execute("COMMIT" if kind is None else "ROLLBACK")

    def _transaction(self) -> Store._Tx:
        return Store._Tx(self._db)

    # -- meta ----------------------------------------------------------------------
    def set_meta(self, key: str, value: str) -> None:
        with self._transaction():
            self._db.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, value))

    def meta(self, key: str) -> str | None:
        row = self._db.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        return None if row is None else str(row[0])

    # -- worlds and optima ------------------------------------------------------------
    def add_world(self, scenario: Scenario, sha: str) -> None:
        with self._transaction():
            self._db.execute("INSERT OR IGNORE INTO worlds VALUES (?, ?, ?)", (sha, scenario.name, world_json(scenario)))

    def world(self, sha: str) -> Scenario:
        row = self._db.execute("SELECT json FROM worlds WHERE sha256 = ?", (sha,)).fetchone()
        if row is None:
            raise StoreError(f"{self.path} has no world {sha[:12]}")
        return Scenario.from_dict(json.loads(row[0]))

    def optimum(self, sha: str, clearance: float, shape: str) -> tuple[bool, float | None, FloatArray | None]:
        """``(known, length, path)`` of the cached exact optimum; ``known`` False when not computed yet."""
        row = self._db.execute(
            "SELECT length, path, rows FROM optima WHERE world_sha256 = ? AND clearance = ? AND shape = ?",
            (sha, float(clearance), shape),
        ).fetchone()
        if row is None:
            return False, None, None
        length, data, rows = row
        path = None if data is None else _unblob(int(rows), 2, data)
        return True, None if length is None else float(length), path

    def add_optimum(self, sha: str, clearance: float, shape: str, length: float | None, path: FloatArray | None) -> None:
        blob = None if path is None else _blob(path)
        with self._transaction():
            self._db.execute(
                "INSERT OR REPLACE INTO optima VALUES (?, ?, ?, ?, ?, ?)",
                (sha, float(clearance), shape, length, None if blob is None else blob[2],
                 None if blob is None else blob[0]),
            )

    # -- runs ----------------------------------------------------------------------
    def finished_keys(self) -> set[str]:
        return {r[0] for r in self._db.execute("SELECT key FROM runs")}

    def add_run(self, task: Task, outcome: RunOutcome, optimum: float | None) -> int:
        """Write one run and its arrays in one transaction; returns its id (an existing key is kept)."""
        ratio = None if outcome.length is None or optimum is None or optimum <= 0 else outcome.length / optimum
        p = task.planner
        values = (
            task.key, outcome.version, outcome.host, outcome.date,
            task.world.name, task.world_sha256, world_family(task.world.name),
            p.name, p.kind, canonical(p.settings), canonical(p.budget),
            task.seed, task.plan_seed, outcome.status, outcome.error,
            json.dumps(dict(outcome.times), sort_keys=True), outcome.times.get("total"),
            outcome.length, optimum, ratio, None if outcome.certified is None else int(outcome.certified),
            outcome.clearance, outcome.max_curvature, json.dumps(dict(outcome.details), sort_keys=True),
        )
        with self._transaction():
            old = self._db.execute("SELECT id FROM runs WHERE key = ?", (task.key,)).fetchone()
            if old is not None:
                return int(old[0])
            cur = self._db.execute(
                "INSERT INTO runs (key, version, host, date, world, world_sha256, family, planner, kind, "
                "settings, budget, seed, plan_seed, status, error, times, time_total, length, optimum, "
                "ratio, certified, clearance, max_curvature, details) "
                "VALUES (" + ", ".join("?" * len(values)) + ")",
                values,
            )
            run_id = int(cur.lastrowid or 0)
            self._db.executemany(
                "INSERT INTO arrays VALUES (?, ?, ?, ?, ?)",
                [(run_id, role, *_blob(a)) for role, a in sorted(outcome.arrays.items())],
            )
        return run_id

    def _decode(self, cursor: sqlite3.Cursor) -> Iterator[StoredRun]:
        names = [d[0] for d in cursor.description]
        for row in cursor:
            data = dict(zip(names, row))
            for k in _JSON_COLUMNS:
                data[k] = json.loads(data[k])
            data["certified"] = None if data["certified"] is None else bool(data["certified"])
            yield StoredRun(**data)

    def runs(self, keys: Sequence[str] | None = None) -> list[StoredRun]:
        """Every run (id order), or those of ``keys`` in that order (missing keys skipped)."""
        cur = self._db.execute("SELECT * FROM runs ORDER BY id")
        rows = list(self._decode(cur))
        if keys is None:
            return rows
        by_key = {r.key: r for r in rows}
        return [by_key[k] for k in keys if k in by_key]

    def arrays(self, run_id: int, roles: Sequence[str] | None = None) -> dict[str, FloatArray]:
        """The arrays of one run, by role (only ``roles`` when given)."""
        query = "SELECT role, rows, cols, data FROM arrays WHERE run_id = ?"
        args: list[Any] = [run_id]
        if roles is not None:
            query += " AND role IN (" + ", ".join("?" * len(roles)) + ")"
            args += list(roles)
        cur = self._db.execute(query, args)
        return {role: _unblob(int(r), int(c), data) for role, r, c, data in cur}

    def __len__(self) -> int:
        return int(self._db.execute("SELECT COUNT(*) FROM runs").fetchone()[0])

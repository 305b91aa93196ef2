"""The SQLite index of a batch (``<output>/index.sqlite``, docs/databases.md): one row per
object in ``objects`` and one per written file in ``outputs`` (paths relative to the index's folder, so a shared folder
may be mounted anywhere). Rows are written only by the
process that runs the batch (the Dask client, not the workers), each in its own transaction,
after every output file of the object is in place."""
from __future__ import annotations

import json
import os
import sqlite3
import time

FILENAME = "index.sqlite"
SCHEMA_VERSION = 1
SCHEMA = """
CREATE TABLE IF NOT EXISTS objects (
    name         TEXT PRIMARY KEY,
    path         TEXT NOT NULL,
    input_hash   TEXT NOT NULL,
    params_hash  TEXT NOT NULL,
    params       TEXT NOT NULL,
    status       TEXT NOT NULL CHECK (status IN ('done', 'failed')),
    error        TEXT,
    vertices     INTEGER,
    best_S_G     REAL,
    load_s       REAL,
    model_s      REAL,
    map_s        REAL,
    grasps_s     REAL,
    total_s      REAL,
    host         TEXT,
    finished_at  TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS outputs (
    name  TEXT NOT NULL REFERENCES objects(name) ON DELETE CASCADE,
    kind  TEXT NOT NULL,
    path  TEXT NOT NULL,
    bytes INTEGER NOT NULL,
    PRIMARY KEY (name, kind)
);
"""
COLUMNS = ("name", "path", "input_hash", "params_hash", "params", "status", "error", "vertices",
           "best_S_G", "load_s", "model_s", "map_s", "grasps_s", "total_s", "host", "finished_at")


class Index:
    """An open batch index (created with its schema when missing)."""

    def __init__(self, path):
        self.path = os.fspath(path)
        self._db = sqlite3.connect(self.path, timeout=60)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA foreign_keys=ON")
        version = self._db.execute("PRAGMA user_version").fetchone()[0]
        if version not in (0, SCHEMA_VERSION):
            raise ValueError(f"{self.path}: index schema version {version} is not {SCHEMA_VERSION}")
        with self._db:
            self._db.executescript(SCHEMA)
            self._db.execute(f"PRAGMA user_version={SCHEMA_VERSION}")

    def close(self) -> None:
        """Close the connection."""
        self._db.close()

    def row(self, name) -> dict | None:
        """The object's row with ``outputs`` ({kind: path}) and ``params`` decoded, or None."""
        cursor = self._db.execute(f"SELECT {', '.join(COLUMNS)} FROM objects WHERE name = ?", (name,))
        values = cursor.fetchone()
        if values is None:
            return None
        row = dict(zip(COLUMNS, values))
        row["params"] = json.loads(row["params"])
        row["outputs"] = dict(self._db.execute(
            "SELECT kind, path FROM outputs WHERE name = ? ORDER BY kind", (name,)).fetchall())
        return row

    def _absolute(self, path) -> str:
        """An output path of the index (relative to its folder) as an absolute path."""
        return os.path.join(os.path.dirname(os.path.abspath(self.path)), path)

    def up_to_date(self, task: dict, retry_failed=False) -> bool:
        """Whether a finished row has the task's input hash and parameters (and, when done,
        every output file still exists with its recorded size)."""
        row = self.row(task["name"])
        if row is None or (row["input_hash"], row["params_hash"]) != (task["input_hash"], task["params_hash"]):
            return False
        if row["status"] == "failed":
            return not retry_failed
        sizes = dict(self._db.execute("SELECT path, bytes FROM outputs WHERE name = ?", (task["name"],)))
        return all(os.path.isfile(self._absolute(p)) and os.path.getsize(self._absolute(p)) == n
                   for p, n in sizes.items())

    def commit(self, result: dict) -> None:
        """Replace the object's row and its outputs by a task result, in one transaction."""
        timings = result.get("timings") or {}
        folder = os.path.dirname(os.path.abspath(self.path))
        values = dict(result, params=json.dumps(result["params"], sort_keys=True),
                      load_s=timings.get("load"), model_s=timings.get("model"),
                      map_s=timings.get("map"), grasps_s=timings.get("grasps"),
                      total_s=timings.get("total"),
                      finished_at=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()))
        with self._db:
            self._db.execute("DELETE FROM objects WHERE name = ?", (result["name"],))
            self._db.execute(f"INSERT INTO objects ({', '.join(COLUMNS)}) VALUES "
                             f"({', '.join('?' * len(COLUMNS))})", [values[c] for c in COLUMNS])
            self._db.executemany("INSERT INTO outputs (name, kind, path, bytes) VALUES (?, ?, ?, ?)",
                                 [(result["name"], kind, os.path.relpath(path, folder), os.path.getsize(path))
                                  for kind, path in sorted((result.get("outputs") or {}).items())
                                  if os.path.isfile(path)])

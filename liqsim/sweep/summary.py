"""`summary.csv`: one row per case (id, overrides, status, error, the analysis summary),
appended as cases finish and rewritten in case order at the end."""

from __future__ import annotations

import csv
import json
import math
import os
from pathlib import Path
from typing import Any

from liqsim.sweep.columns import ID_COLUMN, SUMMARY_FIELDS
from liqsim.sweep.spec import Case, Sweep


def _cell(value: Any) -> str:
    if hasattr(value, "item") and callable(value.item):  # numpy scalars
        value = value.item()
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    if isinstance(value, int | str):
        return str(value)
    return json.dumps(value, separators=(",", ":"))


def summary_row(sweep: Sweep, case: Case, outcome: dict[str, Any]) -> dict[str, str]:
    """The `summary.csv` row of a case from its outcome (`run_case` output).

    Parameters
    ----------
    sweep : Sweep
    case : Case
    outcome : dict
        ``status``, ``error``, ``wall_seconds``, ``summary``.

    Returns
    -------
    dict
        Column -> text (empty for missing values).
    """
    summary = outcome.get("summary") or {}
    row: dict[str, Any] = {ID_COLUMN: case.id}
    row.update({k: case.overrides.get(k) for k in sweep.override_keys})
    row["status"] = outcome.get("status", "failed")
    row["error"] = " ".join(str(outcome.get("error") or "").split())
    row["result"] = case.result.name if case.result.is_file() else ""
    row["wall_seconds"] = outcome.get("wall_seconds")
    row["threads"] = outcome.get("threads")
    row.update({k: summary.get(k) for k in SUMMARY_FIELDS})
    return {k: _cell(v) for k, v in row.items()}


def read_summary(path: Path, *, ok_only: bool = False) -> dict[str, dict[str, str]]:
    """The rows of a `summary.csv` (or a committed copy of one), case id -> row as text.

    Parameters
    ----------
    path : Path
        The CSV; a missing file gives no rows.
    ok_only : bool
        Keep only the cases whose ``status`` is ``ok`` (finished and analysed).

    Returns
    -------
    dict
        Id -> column -> text, in file order (empty cells are "").
    """
    if not path.is_file():
        return {}
    with path.open(newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    return {r[ID_COLUMN]: r for r in rows if not ok_only or r.get("status") == "ok"}


class SummaryWriter:
    """`summary.csv`, appended and flushed row by row, rewritten in case order at the end."""

    def __init__(self, path: Path, columns: list[str]):
        self.path = path
        self.columns = columns
        path.parent.mkdir(parents=True, exist_ok=True)
        self._fh = path.open("w", newline="")
        self._csv = csv.DictWriter(self._fh, fieldnames=columns)
        self._csv.writeheader()
        self._flush()

    def _flush(self) -> None:
        self._fh.flush()
        os.fsync(self._fh.fileno())

    def append(self, row: dict[str, str]) -> None:
        self._csv.writerow(row)
        self._flush()

    def finish(self, rows: list[dict[str, str]]) -> None:
        """Replace the file with `rows` (atomic rename), in the order given."""
        self._fh.close()
        tmp = self.path.with_name(f".{self.path.name}.{os.getpid()}.tmp")
        with tmp.open("w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=self.columns)
            writer.writeheader()
            writer.writerows(rows)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, self.path)

    def close(self) -> None:
        if not self._fh.closed:
            self._fh.close()

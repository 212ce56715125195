"""Result files of a sweep's cases, read only: completed or not, stored spec and summary."""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import yaml

from liqsim.config.loading import with_defaults
from liqsim.config.schema import RunSpec

_STATE_ATTRS = ("completed", "config", "wall_seconds", "threads")


def result_state(path: Path) -> dict[str, Any] | None:
    """Global attributes `completed`, `config`, `wall_seconds`, `threads` (read only).

    Parameters
    ----------
    path : Path

    Returns
    -------
    dict or None
        None when the file is missing or unreadable.
    """
    if not path.is_file():
        return None
    import netCDF4

    try:
        with netCDF4.Dataset(path, "r") as nc:
            attrs = {k: nc.getncattr(k) for k in _STATE_ATTRS if k in nc.ncattrs()}
    except OSError:
        return None
    return attrs


def is_complete(path: Path) -> bool:
    """True when `path` is a result file with ``completed = 1``."""
    state = result_state(path)
    try:
        return state is not None and int(state.get("completed", 0)) == 1
    except (TypeError, ValueError):
        return False


def stored_summary(path: Path) -> dict[str, Any] | None:
    """The summary `liqsim analyze` stored in the file's `analysis` group, read only."""
    import netCDF4

    try:
        with netCDF4.Dataset(path, "r") as nc:
            group = nc.groups.get("analysis")
            if group is None or "summary_json" not in group.ncattrs():
                return None
            return json.loads(group.getncattr("summary_json"))
    except (OSError, ValueError):
        return None


def config_differences(stored: str | None, spec: RunSpec) -> list[str]:
    """Dotted keys where a result's stored spec differs from the case spec (paths ignored)."""
    if not stored:
        return []
    try:
        old = yaml.safe_load(stored)
    except yaml.YAMLError:
        return ["config"]
    old = with_defaults(old)
    new = spec.model_dump(mode="json")
    for d in (old, new):
        if isinstance(d, dict):
            d.get("output", {}).pop("path", None)
            d.pop("name", None)
    return list(_diff(old, new, ""))


def _diff(a: Any, b: Any, prefix: str) -> Iterable[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        for k in dict.fromkeys([*a, *b]):
            yield from _diff(a.get(k), b.get(k), f"{prefix}{k}.")
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            yield from _diff(x, y, f"{prefix}{k}.")
    elif a != b:
        yield prefix.rstrip(".")

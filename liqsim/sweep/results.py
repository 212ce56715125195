"""Result files of a sweep's cases, read only: completed or not, stored spec and summary."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import yaml

from liqsim.checkpointing import spec_differences
from liqsim.config.loading import spec_to_yaml
from liqsim.config.schema import RunSpec

_STATE_ATTRS = ("completed", "config", "wall_seconds", "threads")
# a case's result may sit at another path and carry another name than its spec says
_NOT_COMPARED = ("output.path", "name")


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
    """Dotted keys where a result's stored spec differs from the case spec (paths ignored).

    The comparison a resume makes (`liqsim.checkpointing.spec_differences`, keys added since
    at their defaults), less the output path and the run name.
    """
    if not stored:
        return []
    try:
        return spec_differences(stored, spec_to_yaml(spec), ignore=_NOT_COMPARED)
    except yaml.YAMLError:
        return ["config"]

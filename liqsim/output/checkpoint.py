"""Checkpoint files (HDF5, h5py): nested dicts of arrays and scalars, written atomically.

A checkpoint sits beside its result file (``out.nc`` -> ``out.ckpt.h5``) and is replaced
as a whole: the new one is written to a temporary file in the same folder, flushed to disk
and renamed over the old one (`os.replace`), so a kill at any moment leaves either the old
or the new checkpoint, never a mixture. What goes into one is the simulation's business
(`liqsim.simulation`); this module only stores trees of values exactly (dtype and shape of
every array, Python type of every scalar) and does the atomic file handling.
See docs/reliability.md.
"""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from liqsim.errors import LiqsimError

FORMAT = "liqsim-checkpoint"
FORMAT_VERSION = 1
# names of None-valued entries of a group, kept as a JSON list in this group attribute
_NONE_ATTR = "__none__"
# JSON-encoded entries (small lists and dicts of plain values), as a JSON object attribute
_JSON_ATTR = "__json__"


def checkpoint_path(result_path: str | Path) -> Path:
    """The checkpoint beside a result file: ``out.nc`` -> ``out.ckpt.h5``."""
    p = Path(result_path)
    return p.with_name(p.stem + ".ckpt.h5")


def temporary_sibling(path: str | Path, tag: str = "tmp") -> Path:
    """A hidden temporary name in the same folder (so `os.replace` onto `path` is atomic)."""
    p = Path(path)
    return p.with_name(f".{p.name}.{os.getpid()}.{tag}")


def stale_temporaries(path: str | Path) -> list[Path]:
    """Temporary siblings of `path` left behind by killed processes (any pid)."""
    p = Path(path)
    if not p.parent.is_dir():
        return []
    return sorted(p.parent.glob(f".{p.name}.*.tmp"))


def fsync_dir(folder: str | Path) -> None:
    """Make a rename in `folder` durable (POSIX); a no-op where directories cannot be opened."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def fsync_file(path: str | Path) -> None:
    """Flush a closed file's data to disk."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextlib.contextmanager
def atomic_output(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path to write; on success fsync it and rename it onto `path`.

    On any exception (a KeyboardInterrupt included) the temporary file is removed and
    `path` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temporary_sibling(path)
    try:
        yield tmp
        fsync_file(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
    fsync_dir(path.parent)


# --- trees of values <-> HDF5 groups ---------------------------------------------------
def _is_json_plain(value: Any) -> bool:
    if value is None or isinstance(value, bool | int | float | str):
        return True
    if isinstance(value, list | tuple):
        return all(_is_json_plain(v) for v in value)
    return False


def write_tree(group: h5py.Group, tree: dict[str, Any]) -> None:
    """Store a nested dict in `group`: dicts as sub-groups, arrays as datasets, scalars as
    attributes, None and small lists as marked attributes (read back by `read_tree`).

    Raises
    ------
    TypeError
        For a value of another type (so that nothing is silently dropped).
    """
    nones: list[str] = []
    jsons: dict[str, Any] = {}
    for key, value in tree.items():
        if not isinstance(key, str) or key in (_NONE_ATTR, _JSON_ATTR):
            raise TypeError(f"checkpoint keys must be plain strings, got {key!r}")
        if isinstance(value, dict):
            write_tree(group.create_group(key), value)
        elif isinstance(value, np.ndarray):
            if value.dtype.kind not in "biuf":
                raise TypeError(f"checkpoint array `{key}` has unsupported dtype {value.dtype}")
            group.create_dataset(key, data=value)
        elif value is None:
            nones.append(key)
        elif isinstance(value, bool | np.bool_):
            group.attrs[key] = np.bool_(value)
        elif isinstance(value, int | float | str | np.integer | np.floating):
            group.attrs[key] = value
        elif isinstance(value, list | tuple) and _is_json_plain(value):
            jsons[key] = list(value)
        else:
            raise TypeError(f"checkpoint value `{key}` has unsupported type {type(value)}")
    if nones:
        group.attrs[_NONE_ATTR] = json.dumps(nones)
    if jsons:
        group.attrs[_JSON_ATTR] = json.dumps(jsons)


def _plain(value: Any) -> Any:
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, bytes):
        return value.decode()
    return value


def read_tree(group: h5py.Group) -> dict[str, Any]:
    """Read a group written by `write_tree` back into a nested dict (exact values)."""
    out: dict[str, Any] = {}
    for key, item in group.items():
        if isinstance(item, h5py.Group):
            out[key] = read_tree(item)
        else:
            out[key] = np.array(item[()])  # a 0-d dataset comes back as a 0-d array
    for key, value in group.attrs.items():
        if key == _NONE_ATTR:
            out.update(dict.fromkeys(json.loads(value)))
        elif key == _JSON_ATTR:
            out.update(json.loads(value))
        else:
            out[key] = _plain(value)
    return out


# --- whole checkpoint files ------------------------------------------------------------
def write_checkpoint(path: str | Path, tree: dict[str, Any], attrs: dict[str, Any]) -> None:
    """Write a checkpoint atomically: `attrs` on the root (with the format tag), `tree` below.

    Parameters
    ----------
    path : path
        The checkpoint file (replaced as a whole).
    tree : dict
        Nested groups of arrays and scalars (`write_tree`).
    attrs : dict
        Plain root attributes (strings, numbers, booleans).
    """
    with atomic_output(path) as tmp, h5py.File(tmp, "w") as f:
        f.attrs["format"] = FORMAT
        f.attrs["format_version"] = FORMAT_VERSION
        write_tree(f, {**attrs, **tree})


def peek_checkpoint(path: str | Path) -> dict[str, Any] | None:
    """The root attributes of a checkpoint (cheap: no arrays read), or None if unreadable."""
    try:
        with h5py.File(path, "r") as f:
            if _plain(f.attrs.get("format")) != FORMAT:
                return None
            return {k: _plain(v) for k, v in f.attrs.items()}
    except (OSError, KeyError, ValueError):
        return None


def read_checkpoint(path: str | Path) -> dict[str, Any]:
    """Read a checkpoint written by `write_checkpoint`.

    Raises
    ------
    LiqsimError
        If the file is missing, unreadable or not a liqsim checkpoint.
    """
    p = Path(path)
    if not p.is_file():
        raise LiqsimError(
            f"No checkpoint to resume from: `{p}` does not exist (run without --resume to "
            "start the run)."
        )
    try:
        with h5py.File(p, "r") as f:
            fmt = _plain(f.attrs.get("format"))
            version = _plain(f.attrs.get("format_version"))
            if fmt != FORMAT:
                raise LiqsimError(f"`{p}` is not a liqsim checkpoint.")
            if version != FORMAT_VERSION:
                raise LiqsimError(
                    f"Checkpoint `{p}` has format version {version}; this liqsim reads "
                    f"version {FORMAT_VERSION}. Finish it with the liqsim that wrote it."
                )
            tree = read_tree(f)
    except (OSError, KeyError, ValueError) as exc:
        raise LiqsimError(f"Checkpoint `{p}` cannot be read: {exc}") from None
    tree.pop("format", None)
    tree.pop("format_version", None)
    return tree

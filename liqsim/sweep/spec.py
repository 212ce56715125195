"""Sweep specs: read a sweep file, expand `cases` or `grid` into cases, build their run specs.

A sweep spec (docs/interfaces.md "Sweep spec", docs/sweeps.md) names a base run spec and either
explicit `cases` (id -> dotted-path overrides) or a `grid` (cartesian product of value
lists). Every case writes `out_dir/<id>.nc`.
"""

from __future__ import annotations

import copy
import itertools
import json
import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError

from liqsim.config.loading import (
    apply_override,
    build_spec,
    check_input_files,
    read_yaml,
    resolve_paths,
)
from liqsim.config.schema import RunSpec
from liqsim.errors import LiqsimError
from liqsim.sweep.columns import ID_COLUMN, RUN_COLUMNS, SUMMARY_FIELDS, SUMMARY_NAME

_ID_PATTERN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")
_ID_MAX = 120
_RESERVED_IDS = {Path(SUMMARY_NAME).stem}
_UNSAFE = re.compile(r"[^A-Za-z0-9_.+-]+")


class SweepSpec(BaseModel):
    """The sweep file's keys; unknown keys are rejected (a typo is an error)."""

    model_config = ConfigDict(extra="forbid")

    base: str
    cases: dict[Any, dict[str, Any] | None] | None = None
    grid: dict[str, list[Any]] | None = None
    out_dir: str | None = None


@dataclass
class Case:
    """One case of a sweep: its id, its overrides and the spec they give (or why not).

    Attributes
    ----------
    id : str
        Case id; the result file is ``<out_dir>/<id>.nc``.
    overrides : dict
        Dotted-path overrides (``shaking.0.frequency``) and their values.
    result : Path
        The case's result file.
    spec : RunSpec or None
        The resolved run spec, None when the overrides do not give a valid spec.
    error : str or None
        Why the spec is invalid (a user error naming the key).
    """

    id: str
    overrides: dict[str, Any]
    result: Path
    spec: RunSpec | None = None
    error: str | None = None


@dataclass
class Sweep:
    """An expanded sweep spec.

    Attributes
    ----------
    path : Path
        The sweep file.
    base : Path
        The base run spec.
    out_dir : Path
        Folder of the result files and `summary.csv`.
    cases : list of Case
        In file order (`cases`) or cartesian order, last grid key fastest (`grid`).
    override_keys : list of str
        Every key any case overrides, in first-seen order (the override columns).
    """

    path: Path
    base: Path
    out_dir: Path
    cases: list[Case]
    override_keys: list[str]

    @property
    def summary_path(self) -> Path:
        return self.out_dir / SUMMARY_NAME

    @property
    def columns(self) -> list[str]:
        """Columns of `summary.csv`."""
        return [ID_COLUMN, *self.override_keys, *RUN_COLUMNS, *SUMMARY_FIELDS]


@dataclass
class SweepResult:
    """What `run_sweep` did.

    Attributes
    ----------
    summary_path : Path
    rows : list of dict
        One row per case (the `summary.csv` columns), in case order.
    ran, skipped, failed : list of str
        Ids of the cases that were run, skipped by `resume`, and that failed.
    """

    summary_path: Path
    rows: list[dict[str, Any]]
    ran: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)


# --- loading and expanding --------------------------------------------------------------------


def load_sweep(path: str | Path) -> Sweep:
    """Read a sweep spec and build every case's run spec.

    Parameters
    ----------
    path : str or Path
        The sweep YAML file (keys `base`, `cases` or `grid`, `out_dir`).

    Returns
    -------
    Sweep
        The cases; a case whose overrides give an invalid spec carries the error instead of
        a spec (it is reported as failed, the others still run).

    Raises
    ------
    LiqsimError
        Unknown or malformed sweep keys, a missing or invalid base spec, bad case ids.
    """
    path = Path(path)
    data = read_yaml(path)
    spec = _validate_sweep(data, path)
    folder = path.resolve().parent
    base = Path(spec.base)
    base = (base if base.is_absolute() else folder / base).resolve()
    if not base.is_file():
        raise LiqsimError(
            f"Invalid value for `base` in sweep `{path}`: {spec.base!r}; no run spec there "
            f"(looked for {base}). `base` is a run-spec path relative to the sweep file."
        )
    base_data = read_yaml(base)
    try:
        build_spec(copy.deepcopy(base_data))
    except LiqsimError as exc:
        raise LiqsimError(f"The base spec `{base}` of sweep `{path}` is invalid: {exc}") from None
    out = Path(spec.out_dir) if spec.out_dir is not None else Path("runs") / path.stem
    out_dir = (out if out.is_absolute() else folder / out).resolve()
    raw = _expand(spec, path)
    keys: list[str] = []
    for _, overrides in raw:
        keys.extend(k for k in overrides if k not in keys)
    clash = [k for k in keys if k in {ID_COLUMN, *RUN_COLUMNS, *SUMMARY_FIELDS}]
    if clash:
        raise LiqsimError(
            f"Invalid override key `{clash[0]}` in sweep `{path}`: it is not a spec key (it "
            "names a summary.csv column); keys are dotted spec paths such as `seed` or "
            "`shaking.0.frequency`."
        )
    cases = []
    for case_id, overrides in raw:
        case = Case(case_id, overrides, out_dir / f"{case_id}.nc")
        try:
            case.spec = case_spec(base_data, base.parent, case)
        except LiqsimError as exc:
            case.error = str(exc)
        cases.append(case)
    return Sweep(path, base, out_dir, cases, keys)


def _validate_sweep(data: dict[str, Any], path: Path) -> SweepSpec:
    allowed = ", ".join(SweepSpec.model_fields)
    try:
        spec = SweepSpec.model_validate(data)
    except ValidationError as exc:
        lines = []
        for err in exc.errors():
            key = ".".join(str(p) for p in err["loc"]) or "(sweep)"
            if err["type"] == "extra_forbidden":
                lines.append(
                    f"Unknown key `{key}` in sweep `{path}` (value {err.get('input')!r}). "
                    f"Allowed keys: {allowed}."
                )
            elif err["type"] == "missing":
                lines.append(f"Sweep `{path}` needs `{key}` (a run-spec path).")
            else:
                value = err.get("input")
                if len(repr(value)) > 120:
                    value = "{...}"
                lines.append(
                    f"Invalid value for `{key}` in sweep `{path}`: {value!r}. {err['msg']}."
                )
        raise LiqsimError(" ".join(dict.fromkeys(lines))) from None
    if (spec.cases is None) == (spec.grid is None):
        raise LiqsimError(
            f"Sweep `{path}` needs exactly one of `cases` (id -> overrides) or `grid` "
            "(key -> list of values)."
        )
    return spec


def _expand(spec: SweepSpec, path: Path) -> list[tuple[str, dict[str, Any]]]:
    if spec.cases is not None:
        if not spec.cases:
            raise LiqsimError(f"Invalid value for `cases` in sweep `{path}`: it is empty.")
        out = []
        for raw_id, overrides in spec.cases.items():
            case_id = str(raw_id)
            _check_id(case_id, path)
            overrides = dict(overrides or {})
            for key in overrides:
                _check_key(key, f"cases.{case_id}", path)
            out.append((case_id, overrides))
        _check_unique([c for c, _ in out], path)
        return out
    grid = spec.grid or {}
    if not grid:
        raise LiqsimError(f"Invalid value for `grid` in sweep `{path}`: it is empty.")
    for key, values in grid.items():
        _check_key(key, "grid", path)
        if not values:
            raise LiqsimError(
                f"Invalid value for `grid.{key}` in sweep `{path}`: an empty list; give the "
                "values to sweep."
            )
    keys = list(grid)
    names = grid_names(keys)
    out = []
    for values in itertools.product(*(grid[k] for k in keys)):
        out.append((grid_case_id(names, values), dict(zip(keys, values, strict=True))))
    ids = [c for c, _ in out]
    if len({c.lower() for c in ids}) < len(ids):  # values that only differ in unsafe characters
        ids = [f"{k:03d}_{c}"[:_ID_MAX] for k, c in enumerate(ids)]
        out = [(c, o) for c, (_, o) in zip(ids, out, strict=True)]
    return out


def _check_id(case_id: str, path: Path) -> None:
    if (
        not _ID_PATTERN.match(case_id)
        or len(case_id) > _ID_MAX
        or ".." in case_id
        or case_id.lower() in _RESERVED_IDS
    ):
        raise LiqsimError(
            f"Invalid case id `{case_id}` in sweep `{path}`: ids name the result files, so they "
            f"must start with a letter or digit, use only letters, digits, `_`, `-`, `.` and "
            f"`+`, have at most {_ID_MAX} characters, no `..`, and not be `summary`."
        )


def _check_key(key: Any, where: str, path: Path) -> None:
    if not isinstance(key, str) or not key or any(not p for p in key.split(".")):
        raise LiqsimError(
            f"Invalid override key {key!r} in `{where}` of sweep `{path}`: keys are dotted "
            "spec paths such as `shaking.0.frequency` or `fluid.permeability`."
        )


def _check_unique(ids: list[str], path: Path) -> None:
    seen: dict[str, str] = {}
    for case_id in ids:
        low = case_id.lower()
        if low in seen:
            raise LiqsimError(
                f"Case ids `{seen[low]}` and `{case_id}` in sweep `{path}` differ only in "
                "case; their result files would collide on case-insensitive file systems."
            )
        seen[low] = case_id


def grid_names(keys: list[str]) -> list[str]:
    """Short names of grid keys for case ids: the shortest dotted suffix that is unique.

    Parameters
    ----------
    keys : list of str
        Dotted override keys (``fluid.permeability``, ``shaking.0.frequency``).

    Returns
    -------
    list of str
        ``permeability``, ``frequency``; keys whose last parts collide keep more parts,
        joined by ``-`` (``0-frequency``, ``2-frequency``).
    """
    parts = [k.split(".") for k in keys]
    depth = [1] * len(keys)
    while True:
        names = ["-".join(p[-d:]) for p, d in zip(parts, depth, strict=True)]
        clash = {n for n in names if names.count(n) > 1}
        grow = [i for i, n in enumerate(names) if n in clash and depth[i] < len(parts[i])]
        if not grow:
            return [_UNSAFE.sub("-", n) for n in names]
        for i in grow:
            depth[i] += 1


def format_value(value: Any) -> str:
    """A value as it appears in a grid case id (shortest exact float form, safe characters).

    Parameters
    ----------
    value : Any
        A YAML value (number, string, bool, null, list, mapping).

    Returns
    -------
    str
        ``6.1e-11``, ``5`` (for 5.0), ``true``, ``null``; other characters than letters,
        digits, ``_ . + -`` become ``-``.
    """
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif value is None:
        text = "null"
    elif isinstance(value, float):
        text = repr(value)
        return text[:-2] if text.endswith(".0") else text
    elif isinstance(value, int):
        return str(value)
    elif isinstance(value, str):
        text = value
    else:
        text = json.dumps(value, separators=(",", ":"))
    return _UNSAFE.sub("-", text).strip("-.") or "x"


def grid_case_id(names: list[str], values: Iterable[Any]) -> str:
    """Case id of one grid point: ``name-value`` pairs joined by ``__``.

    Parameters
    ----------
    names : list of str
        From `grid_names`.
    values : iterable
        One value per grid key.

    Returns
    -------
    str
        E.g. ``permeability-6.1e-11__frequency-5``.
    """
    case_id = "__".join(f"{n}-{format_value(v)}" for n, v in zip(names, values, strict=True))
    return case_id[:_ID_MAX]


def case_spec(base_data: dict[str, Any], base_dir: Path, case: Case) -> RunSpec:
    """The run spec of a case: base spec, then the case's overrides, then its output path.

    Parameters
    ----------
    base_data : dict
        The base run spec as read from YAML.
    base_dir : Path
        Folder of the base spec; relative input files (packing, records) resolve against it.
    case : Case

    Returns
    -------
    RunSpec

    Raises
    ------
    LiqsimError
        The overrides do not give a valid spec (the message names the key).
    """
    data = copy.deepcopy(base_data)
    try:
        for key, value in case.overrides.items():
            data = apply_override(data, key, value)
        data = apply_override(data, "output.path", str(case.result))
        if "name" not in case.overrides:
            data["name"] = f"{data.get('name', RunSpec().name)}-{case.id}"
        spec = resolve_paths(build_spec(data), base_dir)
        check_input_files(spec)  # missing packing or record files fail the case up front
    except LiqsimError as exc:
        raise LiqsimError(f"case `{case.id}`: {exc}") from None
    return spec

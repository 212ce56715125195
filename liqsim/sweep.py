"""Parameter sweeps: expand a sweep spec into cases, run them locally or on Dask, summarise.

A sweep spec (docs/interfaces.md "Sweep spec", docs/sweeps.md) names a base run spec and either
explicit `cases` (id -> dotted-path overrides) or a `grid` (cartesian product of value
lists). Every case writes `out_dir/<id>.nc`; `out_dir/summary.csv` gets one row per case
(id, overrides, status, error, the analysis summary), appended as cases finish and
rewritten in case order at the end.
"""

from __future__ import annotations

import copy
import csv
import itertools
import json
import math
import os
import re
import sys
import time as wallclock
import uuid
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from liqsim.config.loading import apply_override, build_spec, read_yaml, resolve_paths
from liqsim.config.schema import RunSpec
from liqsim.errors import LiqsimError

SUMMARY_NAME = "summary.csv"
# columns before the overrides and after them, then the analysis summary fields
ID_COLUMN = "id"
RUN_COLUMNS = ("status", "error", "result", "wall_seconds", "threads")
# analysis summary keys copied into summary.csv: the docs/interfaces.md keys, then a few more
SUMMARY_FIELDS = (
    "liquefied",
    "front_velocity",
    "front_velocity_theory",
    "t_i",
    "t_f",
    "t_e",
    "phi0",
    "phi_c",
    "delta_phi",
    "settlement",
    "u_terminal",
    "settling_velocity",
    "max_pressure_ratio",
    "deborah",
    "energy_density",
    "seismic_power",
    "pgv",
    "pga",
    "classification",
    "n_fronts",
    "gamma",
    "amplitude",
    "frequency",
)
# case ids: file names that are safe on every common file system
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
        spec = build_spec(data)
    except LiqsimError as exc:
        raise LiqsimError(f"case `{case.id}`: {exc}") from None
    return resolve_paths(spec, base_dir)


# --- one case (runs in a worker process) ------------------------------------------------------


@dataclass
class CaseJob:
    """What a worker needs to run one case (picklable: plain data only)."""

    id: str
    spec_data: dict[str, Any]
    result: str
    threads: int | None = None
    threads_by_worker: dict[str, int] | None = None
    cache_root: str | None = None
    resume: bool = False


def available_cores() -> int:
    """Cores this process may run on (CPU affinity where the OS reports it)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def limit_threads(threads: int) -> int:
    """Cap numba's threads for work started from the calling thread; returns the cap.

    Before numba is imported the cap goes into ``NUMBA_NUM_THREADS`` (the pool size);
    afterwards `numba.set_num_threads`, which is per calling thread, masks the pool.

    Parameters
    ----------
    threads : int
        Wanted number of threads (at least 1).

    Returns
    -------
    int
        The number of threads numba will use.
    """
    threads = max(1, int(threads))
    if "numba" not in sys.modules:
        os.environ["NUMBA_NUM_THREADS"] = str(threads)
    import numba

    threads = min(threads, numba.config.NUMBA_NUM_THREADS)
    numba.set_num_threads(threads)
    return threads


def _init_worker(threads: int, cache_root: str | None) -> None:
    """ProcessPoolExecutor initializer: thread cap before numba loads, shared packing cache."""
    limit_threads(threads)
    if cache_root:
        os.environ["LIQSIM_CACHE"] = cache_root


def _worker_threads(job: CaseJob) -> int:
    if job.threads is not None:
        return job.threads
    if job.threads_by_worker:
        try:
            from distributed import get_worker

            return job.threads_by_worker.get(get_worker().address, 1)
        except (ImportError, ValueError):
            pass
    return 1


def run_case(job: CaseJob) -> dict[str, Any]:
    """Run one case and analyse its result; never raises for a failing case.

    Parameters
    ----------
    job : CaseJob

    Returns
    -------
    dict
        ``status`` (``ok``/``failed``), ``error``, ``wall_seconds`` (the result file's
        time-loop wall time), ``case_seconds`` (the whole case here), ``threads`` and
        ``summary`` (the analysis summary, or None).
    """
    t0 = wallclock.perf_counter()
    out: dict[str, Any] = {"id": job.id, "status": "failed", "error": "", "summary": None}
    threads = None
    try:
        threads = limit_threads(_worker_threads(job))
        if job.cache_root and Path(job.cache_root).is_dir():
            os.environ["LIQSIM_CACHE"] = job.cache_root
        spec = RunSpec.model_validate(job.spec_data)
        if spec.model == "front":
            from liqsim.front import run_front

            path = run_front(spec, job.result)
        else:
            path = _run_dem(spec, Path(job.result), job.resume)
    except LiqsimError as exc:
        out["error"] = str(exc)
    except KeyboardInterrupt:  # SIGINT/SIGTERM reached the worker: the run checkpointed
        out["error"] = "interrupted"
    except Exception as exc:  # a crash in one case must not stop the sweep
        out["error"] = f"{type(exc).__name__}: {exc}"
    else:
        out.update(_analyse(path, write=True))
    if out.get("threads") is None:
        out["threads"] = threads
    out["case_seconds"] = wallclock.perf_counter() - t0
    return out


def _run_dem(spec: RunSpec, result: Path, resume: bool) -> Path:
    """A DEM case; with `resume`, continue from a checkpoint of this spec if there is one."""
    from liqsim import simulation

    finder = getattr(simulation, "resumable_checkpoint", None)
    if resume and finder is not None and finder(spec, result) is not None:
        return simulation.run(spec, result, quiet=True, resume=True)
    return simulation.run(spec, result, quiet=True)


def _analyse(path: Path, write: bool) -> dict[str, Any]:
    """Summary of a finished result: `analyze_file` (stores it) or read-only (resume)."""
    from liqsim.analysis import analyze_dataset, analyze_file
    from liqsim.analysis.record import open_result

    try:
        if write:
            summary = analyze_file(path)
        else:
            summary = stored_summary(path)
            if summary is None:
                summary = analyze_dataset(open_result(path))
    except LiqsimError as exc:
        out = {"status": "failed", "error": f"analysis failed: {exc}", "summary": None}
    except Exception as exc:
        out = {
            "status": "failed",
            "error": f"analysis failed: {type(exc).__name__}: {exc}",
            "summary": None,
        }
    else:
        out = {"status": "ok", "error": "", "summary": summary}
    state = result_state(path) or {}
    out["wall_seconds"] = state.get("wall_seconds")
    out["threads"] = state.get("threads")
    return out


# --- result files, read only ------------------------------------------------------------------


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


def _config_differences(stored: str | None, spec: RunSpec) -> list[str]:
    """Dotted keys where a result's stored spec differs from the case spec (paths ignored)."""
    if not stored:
        return []
    try:
        old = yaml.safe_load(stored)
    except yaml.YAMLError:
        return ["config"]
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


# --- summary.csv ------------------------------------------------------------------------------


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


# --- back ends --------------------------------------------------------------------------------


class _LocalBackend:
    """Cases on local processes (spawn), each capped at `threads` numba threads."""

    def __init__(self, workers: int, threads: int, cache_root: str):
        self.capacity = workers
        self.threads = threads
        self.cache_root = cache_root
        self.pool = self._new_pool()
        self.description = f"{workers} local worker(s) x {threads} thread(s)"

    def job(self, job: CaseJob) -> CaseJob:
        job.threads = self.threads
        return job

    def _new_pool(self):
        from concurrent.futures import ProcessPoolExecutor
        from multiprocessing import get_context

        return ProcessPoolExecutor(
            max_workers=self.capacity,
            mp_context=get_context("spawn"),
            initializer=_init_worker,
            initargs=(self.threads, self.cache_root),
        )

    def submit(self, job: CaseJob):
        from concurrent.futures.process import BrokenProcessPool

        try:
            return self.pool.submit(run_case, job)
        except BrokenProcessPool:  # a worker died; its cases are failed rows, carry on
            self.pool.shutdown(wait=False, cancel_futures=True)
            self.pool = self._new_pool()
            return self.pool.submit(run_case, job)

    def wait(self, futures: list) -> set:
        from concurrent.futures import FIRST_COMPLETED, wait

        done, _ = wait(futures, return_when=FIRST_COMPLETED)
        return done

    def close(self, running: list) -> None:
        """Stop: cases not started are cancelled, running ones finish (or checkpoint)."""
        self.pool.shutdown(wait=True, cancel_futures=True)


class _DaskBackend:
    """Cases on a Dask distributed cluster; numba threads = worker cores / task slots."""

    def __init__(self, address: str, cache_root: str):
        try:
            from distributed import Client
        except ImportError:
            raise LiqsimError(
                "`--scheduler` needs Dask distributed; install it with "
                "`pip install 'liqsim[cluster]'`."
            ) from None
        try:
            self.client = Client(address, timeout="30s")
        except Exception as exc:
            raise LiqsimError(
                f"Invalid value for `--scheduler`: could not connect to {address!r} "
                f"({type(exc).__name__}: {exc}). Give a Dask scheduler address such as "
                "tcp://host:8786."
            ) from None
        self.cache_root = cache_root
        self.threads_by_worker = self._threads_by_worker()
        self.capacity = max(1, sum(self.client.nthreads().values()))
        self.description = f"Dask scheduler {address} ({self.capacity} task slot(s))"

    def _threads_by_worker(self) -> dict[str, int]:
        """numba threads per task on each worker: the host's cores over its task slots."""
        workers = self.client.scheduler_info().get("workers", {})
        cores = self.client.run(available_cores)
        slots: dict[str, int] = {}
        for info in workers.values():
            host = info.get("host", "")
            slots[host] = slots.get(host, 0) + int(info.get("nthreads", 1))
        out = {}
        for addr, info in workers.items():
            n = int(cores.get(addr, 1))
            out[addr] = max(1, n // max(1, slots.get(info.get("host", ""), 1)))
        return out

    def job(self, job: CaseJob) -> CaseJob:
        job.threads_by_worker = self.threads_by_worker
        job.cache_root = self.cache_root
        return job

    def submit(self, job: CaseJob):
        key = f"liqsim-case-{job.id}-{uuid.uuid4().hex[:8]}"
        return self.client.submit(run_case, job, key=key, pure=False)

    def wait(self, futures: list) -> set:
        from distributed import wait

        return set(wait(futures, return_when="FIRST_COMPLETED").done)

    def close(self, running: list) -> None:
        """Stop: cases still queued or running on the cluster are cancelled."""
        if running:
            self.client.cancel(running)
        self.client.close()


# --- the sweep --------------------------------------------------------------------------------


def _packing_gate(spec: RunSpec) -> str | None:
    """The packing cache key a case waits on, None when it needs no prepared packing."""
    if spec.model != "dem" or spec.layer.packing:
        return None
    from liqsim.grains.packing import packing_key

    return packing_key(spec)


def _is_cached(key: str) -> bool:
    """Whether the packing cache holds this key (`load_or_prepare`'s file naming)."""
    from liqsim.grains.packing import cache_dir

    return (cache_dir() / f"packing-{key}.h5").is_file()


def _prepare_shared_packing(
    cases: list[Case], say: Callable[[str], None], failed: dict[str, str]
) -> str | None:
    """Prepare (or load) the first valid case's packing here, once, before any worker starts.

    A packing that cannot be prepared fails every case with the same packing key (same
    inputs, same outcome) and the next case with another key is tried. Returns the key
    now in the cache, or None.
    """
    from liqsim.grains.packing import load_or_prepare

    for case in cases:
        key = _packing_gate(case.spec) if case.spec is not None else None
        if key is None or case.id in failed:
            continue
        say(f"shared packing (key {key}) from case `{case.id}`")
        try:
            _, info, packing = load_or_prepare(case.spec, say)
        except LiqsimError as exc:
            for other in cases:
                if other.spec is not None and _packing_gate(other.spec) == key:
                    failed[other.id] = f"packing preparation failed: {exc}"
            continue
        say(f"packing {packing}: {info.get('n_grains')} grains")
        return key
    return None


def plan_workers(workers: int | None, n_cases: int, cores: int | None = None) -> tuple[int, int]:
    """(processes, numba threads per process) with processes x threads <= cores.

    Parameters
    ----------
    workers : int or None
        Requested processes (None: 1).
    n_cases : int
        Cases to run (no more processes than cases).
    cores : int, optional
        Available cores (default `available_cores()`).

    Returns
    -------
    tuple of int
    """
    cores = cores or available_cores()
    n = max(1, min(workers or 1, cores, max(1, n_cases)))
    return n, max(1, cores // n)


def run_sweep(
    path: str | Path,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    progress: Callable[[str], None] | None = None,
) -> SweepResult:
    """Run every case of a sweep and write `summary.csv`.

    Parameters
    ----------
    path : str or Path
        The sweep spec (docs/sweeps.md).
    workers : int, optional
        Local worker processes (default 1), capped at the available cores; each runs numba
        with ``cores // workers`` threads. Ignored with `scheduler`.
    scheduler : str, optional
        Address of a Dask distributed scheduler to send the cases to instead.
    resume : bool
        Skip cases whose result file has ``completed = 1``; those files are not touched and
        their rows come from the summary stored in them (or a read-only re-analysis).
        Other cases continue from a checkpoint of their spec where the engine offers one.
    progress : callable, optional
        Receives one line per event (packing, case finished).

    Returns
    -------
    SweepResult

    Raises
    ------
    LiqsimError
        A bad sweep spec, an unreachable scheduler. Failing cases are not raised: they are
        rows with ``status = failed`` and their error.
    """
    say = progress or (lambda msg: None)
    sweep = load_sweep(path)
    sweep.out_dir.mkdir(parents=True, exist_ok=True)
    by_id = {c.id: c for c in sweep.cases}
    outcomes: dict[str, dict[str, Any]] = {}
    result = SweepResult(sweep.summary_path, [])
    for case in sweep.cases:
        if case.error is not None:
            outcomes[case.id] = {"status": "failed", "error": case.error}
            say(f"{case.id}: failed: {case.error}")
    if resume:
        for case in sweep.cases:
            if case.id in outcomes or not is_complete(case.result):
                continue
            state = result_state(case.result) or {}
            assert case.spec is not None
            diff = _config_differences(state.get("config"), case.spec)
            if diff:
                shown = ", ".join(diff[:5]) + (", ..." if len(diff) > 5 else "")
                say(
                    f"warning: {case.result.name} was made with a different spec ({shown}); "
                    "kept as it is. Delete it to run the case again."
                )
            outcome = _analyse(case.result, write=False)
            outcomes[case.id] = outcome
            result.skipped.append(case.id)
            say(f"{case.id}: {case.result.name} is complete, skipped")
    todo = [c for c in sweep.cases if c.id not in outcomes]
    ready: set[str] = set()
    rows: list[dict[str, str]] = []
    writer = SummaryWriter(sweep.summary_path, sweep.columns)
    try:
        for case in sweep.cases:
            if case.id in outcomes:
                writer.append(summary_row(sweep, case, outcomes[case.id]))
        if todo:
            failed_early: dict[str, str] = {}
            shared = _prepare_shared_packing(todo, say, failed_early)
            ready = {shared} if shared else set()
            for case_id, msg in failed_early.items():
                outcomes[case_id] = {"status": "failed", "error": msg}
                say(f"{case_id}: failed: {msg}")
                writer.append(summary_row(sweep, by_id[case_id], outcomes[case_id]))
            todo = [c for c in todo if c.id not in outcomes]
        if todo:
            _dispatch(sweep, todo, ready, workers, scheduler, say, outcomes, writer, result, resume)
        rows = [summary_row(sweep, c, outcomes[c.id]) for c in sweep.cases if c.id in outcomes]
        writer.finish(rows)
    finally:
        writer.close()
    result.rows = rows
    result.failed = [c.id for c in sweep.cases if outcomes[c.id].get("status") != "ok"]
    return result


def _dispatch(
    sweep: Sweep,
    todo: list[Case],
    ready: set[str],
    workers: int | None,
    scheduler: str | None,
    say: Callable[[str], None],
    outcomes: dict[str, dict[str, Any]],
    writer: SummaryWriter,
    result: SweepResult,
    resume: bool,
) -> None:
    """Run `todo` on a back end; a case whose packing is not cached yet runs alone until it
    has prepared that packing (the others with the same packing then reuse it)."""
    from liqsim.grains.packing import cache_dir

    cache_root = str(cache_dir().parent)
    if scheduler:
        backend: Any = _DaskBackend(scheduler, cache_root)
    else:
        n, threads = plan_workers(workers, len(todo))
        if workers and workers > n:
            say(f"using {n} worker(s): {available_cores()} core(s), {len(todo)} case(s) to run")
        backend = _LocalBackend(n, threads, cache_root)
    say(f"running {len(todo)} case(s) on {backend.description}")
    pending = list(todo)
    preparing: set[str] = set()
    running: dict[Any, Case] = {}
    total, finished = len(todo), 0
    try:
        while pending or running:
            for case in list(pending):
                if len(running) >= backend.capacity:
                    break
                assert case.spec is not None
                key = _packing_gate(case.spec)
                if key is not None and key not in ready:
                    if key in preparing:
                        continue  # another case is preparing this packing
                    if _is_cached(key):
                        ready.add(key)
                    else:
                        preparing.add(key)
                job = backend.job(
                    CaseJob(
                        case.id, case.spec.model_dump(mode="json"), str(case.result), resume=resume
                    )
                )
                running[backend.submit(job)] = case
                pending.remove(case)
            for fut in backend.wait(list(running)):
                case = running.pop(fut)
                try:
                    outcome = fut.result()
                except Exception as exc:  # the worker died (killed, out of memory, ...)
                    outcome = {"status": "failed", "error": f"worker lost: {exc!r}"}
                key = _packing_gate(case.spec) if case.spec is not None else None
                if key is not None:
                    ready.add(key)
                    preparing.discard(key)
                outcomes[case.id] = outcome
                writer.append(summary_row(sweep, case, outcome))
                result.ran.append(case.id)
                finished += 1
                msg = outcome.get("error") or ""
                wall = outcome.get("case_seconds")
                took = f" in {wall:.1f} s" if isinstance(wall, float) else ""
                say(
                    f"[{finished}/{total}] {case.id}: {outcome.get('status')}{took}"
                    + (f": {msg}" if msg else "")
                )
    finally:
        backend.close(list(running))

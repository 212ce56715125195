"""Parameter sweeps: expand a sweep spec into cases, run them locally or on Dask, summarise.

One module per job (docs/architecture.md): `spec` (sweep file -> cases), `case` (one case
in a worker), `results` (reading cases' result files), `columns` and `summary`
(`summary.csv`), `backend` (the interface) with `local_backend` and `dask_backend`,
`shared_packing`, and `run` (the dispatch loop, `run_sweep`).
"""

from liqsim.sweep.case import CaseJob, available_cores, limit_threads, run_case
from liqsim.sweep.columns import ID_COLUMN, RUN_COLUMNS, SUMMARY_FIELDS, SUMMARY_NAME
from liqsim.sweep.local_backend import plan_workers
from liqsim.sweep.results import is_complete, result_state, stored_summary
from liqsim.sweep.run import run_sweep
from liqsim.sweep.spec import (
    Case,
    Sweep,
    SweepResult,
    SweepSpec,
    case_spec,
    format_value,
    grid_case_id,
    grid_names,
    load_sweep,
)
from liqsim.sweep.summary import SummaryWriter, summary_row

__all__ = [
    "ID_COLUMN",
    "RUN_COLUMNS",
    "SUMMARY_FIELDS",
    "SUMMARY_NAME",
    "Case",
    "CaseJob",
    "Sweep",
    "SweepResult",
    "SweepSpec",
    "SummaryWriter",
    "available_cores",
    "case_spec",
    "format_value",
    "grid_case_id",
    "grid_names",
    "is_complete",
    "limit_threads",
    "load_sweep",
    "plan_workers",
    "result_state",
    "run_case",
    "run_sweep",
    "stored_summary",
    "summary_row",
]

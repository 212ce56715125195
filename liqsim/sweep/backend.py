"""What the dispatch loop needs of an execution back end.

A back end runs `liqsim.sweep.case.run_case` on `CaseJob`s somewhere. To add one (Slurm via
dask-jobqueue needs none: give its scheduler address; Ray, a batch queue, ...), write a
module beside `local_backend.py` with a class that subclasses `Backend`, and choose it in
`liqsim.sweep.run.make_backend`.
"""

from __future__ import annotations

from typing import Any

from liqsim.sweep.case import CaseJob


class Backend:
    """The interface: `capacity`, `description`, `submit`, `wait`, `close`.

    Attributes
    ----------
    capacity : int
        Cases that may run at once; the dispatch loop never has more submitted.
    description : str
        One line for the progress output ("2 local worker(s) x 1 thread(s)").
    """

    capacity: int = 1
    description: str = ""

    def submit(self, job: CaseJob) -> Any:
        """Start `run_case(job)`; return a future (`.result()` gives its outcome dict)."""
        raise NotImplementedError

    def wait(self, futures: list) -> set:
        """Block until at least one of `futures` is done; return the done ones."""
        raise NotImplementedError

    def close(self, running: list) -> None:
        """Stop: release the workers; `running` are the futures not yet collected."""
        raise NotImplementedError

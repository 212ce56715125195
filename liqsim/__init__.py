"""liqsim: grain-scale simulation of drained, earthquake-induced soil liquefaction."""

import os
from importlib.metadata import PackageNotFoundError, version

# The pressure solve makes small BLAS calls between DEM kernel calls; idle OpenBLAS worker
# threads then spin-wait and steal the cores numba's threads need (scene A dpp ran 5x
# slower, docs/performance.md). One BLAS thread costs the small solves nothing.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
# numba's OpenMP threads wait at two barriers per DEM step. GNU OpenMP's default spins for
# a long while before sleeping: on a shared machine a spinning thread holds the core its
# partner needs, and 2 threads ran 10x slower than 1 at a load of 5 on 2 cores. A short
# spin still catches the next step's work on an idle machine (docs/performance.md).
os.environ.setdefault("GOMP_SPINCOUNT", "3000")

# compiled kernels are cached per version of the source (liqsim/_kernel_cache.py)
from liqsim import _kernel_cache  # noqa: E402

_kernel_cache.configure()

try:
    __version__ = version("liqsim")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.1.0"

__all__ = ["__version__"]

"""Registry of linear solvers for the symmetric positive-definite pressure system.

The pressure matrix is symmetric positive definite for every implicit scheme (see
`liqsim.fluid.pressure`), so the solvers may rely on it. Entries are keyed by the name that
``fluid.linear_solver`` takes; tests parametrize over `solver_names()`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit
from scipy.sparse.csgraph import reverse_cuthill_mckee

from liqsim.errors import SpecError


class UnknownNameError(SpecError, ValueError):
    """A registry was asked for a name it does not hold (also a `ValueError`)."""


class LinearSolver:
    """Solve ``A x = b`` for a CSR matrix whose sparsity pattern stays fixed between calls.

    Attributes
    ----------
    n_factorizations : int
        How many times a factorization (or preconditioner) was rebuilt.
    n_solves : int
        How many right-hand sides were solved.
    """

    name = "base"

    def __init__(self) -> None:
        self.n_factorizations = 0
        self.n_solves = 0

    def solve(
        self, matrix: sp.csr_matrix, rhs: np.ndarray, x0: np.ndarray | None = None
    ) -> np.ndarray:
        """Return x with ``matrix @ x = rhs``; ``x0`` is a starting guess (iterative solvers)."""
        raise NotImplementedError


_SOLVERS: dict[str, type[LinearSolver]] = {}


def register(name: str) -> Callable[[type[LinearSolver]], type[LinearSolver]]:
    """Class decorator: register a `LinearSolver` subclass under ``name``."""

    def decorate(cls: type[LinearSolver]) -> type[LinearSolver]:
        if name in _SOLVERS:
            raise ValueError(f"linear solver {name!r} registered twice")
        cls.name = name
        _SOLVERS[name] = cls
        return cls

    return decorate


def solver_names() -> tuple[str, ...]:
    """Names of the registered linear solvers, sorted."""
    return tuple(sorted(_SOLVERS))


def make_solver(name: str) -> LinearSolver:
    """Instantiate the linear solver registered as ``name``.

    Raises
    ------
    UnknownNameError
        (a `ValueError`) if ``name`` is not registered; the message lists the allowed names.
    """
    try:
        cls = _SOLVERS[name]
    except (KeyError, TypeError):
        raise UnknownNameError(
            "fluid.linear_solver", name, "Allowed: " + ", ".join(solver_names()) + "."
        ) from None
    return cls()


class _CachedFactorization(LinearSolver):
    """Refactorize only when the matrix values changed since the last factorization."""

    def __init__(self) -> None:
        super().__init__()
        self._data: np.ndarray | None = None
        self._indices: np.ndarray | None = None

    def _stale(self, matrix: sp.csr_matrix) -> bool:
        return (
            self._data is None
            or self._data.shape != matrix.data.shape
            or self._indices.shape != matrix.indices.shape
            or not _equal(self._indices, matrix.indices)
            or not _equal(self._data, matrix.data)
        )

    def _remember(self, matrix: sp.csr_matrix) -> None:
        self._data = matrix.data.copy()
        self._indices = matrix.indices.copy()
        self.n_factorizations += 1


@njit(cache=True)
def _equal(a, b):
    """Element-wise equality of two 1-D arrays of one length (`np.array_equal` without its
    Python overhead, which cost more than a band solve at every fluid update)."""
    for i in range(a.shape[0]):
        if a[i] != b[i]:
            return False
    return True


def _symmetric_lu(matrix: sp.csr_matrix) -> spla.SuperLU:
    """SuperLU factorization of an SPD matrix: minimum-degree ordering on A + Aᵀ and no
    pivoting (an SPD matrix needs none), i.e. effectively L D Lᵀ; ~1.3× faster than the
    default COLAMD with partial pivoting on these matrices."""
    return spla.splu(
        matrix.tocsc(),
        permc_spec="MMD_AT_PLUS_A",
        diag_pivot_thresh=0.0,
        options={"SymmetricMode": True},
    )


@register("splu")
class SuperLU(_CachedFactorization):
    """Sparse direct LU (SuperLU via `scipy.sparse.linalg.splu`) in symmetric mode.

    The factorization is rebuilt whenever the matrix values change (in the coupled model
    that is every fluid update) and reused for identical matrices (constant-coefficient
    verification runs).
    """

    def __init__(self) -> None:
        super().__init__()
        self._lu: spla.SuperLU | None = None

    def solve(
        self, matrix: sp.csr_matrix, rhs: np.ndarray, x0: np.ndarray | None = None
    ) -> np.ndarray:
        if self._stale(matrix):
            self._lu = _symmetric_lu(matrix)
            self._remember(matrix)
        self.n_solves += 1
        return self._lu.solve(rhs)


@register("cg_lagged_lu")
class LaggedLUCG(LinearSolver):
    """Conjugate gradients preconditioned by the LU factorization of an earlier matrix.

    In the coupled model the matrix changes a little at every fluid update (grains move a
    small fraction of a cell per interval), so the factorization of a recent matrix is an
    almost exact inverse: CG converges to ``rtol`` in a few iterations, each costing a
    sparse product and two triangular solves instead of a new factorization. The
    factorization is rebuilt when a solve needed more than ``refactor_iterations``
    iterations (for the next solve), or at once, solving directly, when CG has not
    converged in ``maxiter``. Converges to a relative residual ``rtol`` (1e-12).
    """

    rtol = 1.0e-12
    maxiter = 30
    refactor_iterations = 6

    def __init__(self) -> None:
        super().__init__()
        self._lu: spla.SuperLU | None = None
        self._indices: np.ndarray | None = None
        self._refactor = True
        self.last_iterations = 0

    def _factor(self, matrix: sp.csr_matrix) -> spla.SuperLU:
        self._lu = _symmetric_lu(matrix)
        self._indices = matrix.indices.copy()
        self._refactor = False
        self.n_factorizations += 1
        return self._lu

    def solve(
        self, matrix: sp.csr_matrix, rhs: np.ndarray, x0: np.ndarray | None = None
    ) -> np.ndarray:
        self.n_solves += 1
        lu = self._lu
        if (
            lu is None
            or self._refactor
            or self._indices is None
            or not np.array_equal(self._indices, matrix.indices)
        ):
            lu = self._factor(matrix)
        b_norm = float(np.linalg.norm(rhs))
        self.last_iterations = 0
        if b_norm == 0.0:
            return np.zeros_like(rhs)
        x = np.zeros_like(rhs) if x0 is None else np.array(x0, dtype=np.float64)
        res = rhs - matrix @ x
        target = self.rtol * b_norm
        if np.linalg.norm(res) <= target:
            return x
        z = lu.solve(res)
        p = z.copy()
        rz = float(res @ z)
        for it in range(1, self.maxiter + 1):
            ap = matrix @ p
            alpha = rz / float(p @ ap)
            x += alpha * p
            res -= alpha * ap
            if np.linalg.norm(res) <= target:
                self.last_iterations = it
                self._refactor = it > self.refactor_iterations
                return x
            z = lu.solve(res)
            rz_new = float(res @ z)
            p = z + (rz_new / rz) * p
            rz = rz_new
        self.last_iterations = self.maxiter
        return self._factor(matrix).solve(rhs)  # not converging: factorize this matrix


@njit(cache=True)
def band_cholesky(band):
    """In-place Cholesky A = L Lᵀ of an SPD band matrix, column by column (right-looking).

    ``band[j, d] = A[j + d, j]`` for d = 0 … u on entry (entries with j + d ≥ n unused),
    ``L[j + d, j]`` on exit: row j of the array is column j of the band, so both the
    scaling of a column and the rank-one update of the trailing triangle,
    A[j+a, j+b] −= L[j+a, j] L[j+b, j], run over contiguous memory (1.7 × faster than
    the row-wise Crout form it replaced, docs/performance.md). Cost n u²/2
    multiply–adds. Returns False if A is not positive definite.
    """
    n, w = band.shape
    u = w - 1
    for j in range(n):
        pivot = band[j, 0]
        if not pivot > 0.0:
            return False
        ljj = np.sqrt(pivot)
        band[j, 0] = ljj
        m = min(u, n - 1 - j)
        inv = 1.0 / ljj
        for d in range(1, m + 1):
            band[j, d] *= inv
        for b in range(1, m + 1):
            lb = band[j, b]
            col = j + b
            for a in range(b, m + 1):
                band[col, a - b] -= band[j, a] * lb
    return True


@njit(cache=True)
def band_cholesky_solve_permuted(band, perm, rhs):
    """Solve A x = rhs with the band factor of Pᵀ A P: unknown k of the factor is
    x[perm[k]] (`BandedCholesky` numbers them to narrow the band)."""
    n = rhs.shape[0]
    rp = np.empty(n)
    for k in range(n):
        rp[k] = rhs[perm[k]]
    y = band_cholesky_solve(band, rp)
    x = np.empty(n)
    for k in range(n):
        x[perm[k]] = y[k]
    return x


@njit(cache=True)
def band_cholesky_solve(band, rhs):
    """Solve L Lᵀ x = rhs with the factor from `band_cholesky`."""
    n, w = band.shape
    u = w - 1
    y = rhs.copy()
    for j in range(n):  # L y = b, column by column: y[j+d] −= L[j+d, j] y[j]
        yj = y[j] / band[j, 0]
        y[j] = yj
        m = min(u, n - 1 - j)
        for d in range(1, m + 1):
            y[j + d] -= band[j, d] * yj
    for j in range(n - 1, -1, -1):  # Lᵀ x = y: x[j] = (y[j] − Σ_d L[j+d, j] x[j+d]) / L[j, j]
        m = min(u, n - 1 - j)
        s = y[j]
        for d in range(1, m + 1):
            s -= band[j, d] * y[j + d]
        y[j] = s / band[j, 0]
    return y


@njit(cache=True)
def _band_of(data, sel, band_col, band_off, n, u):
    """The (n, u + 1) band array of `band_cholesky` holding CSR values ``data[sel]``."""
    band = np.zeros((n, u + 1))
    for k in range(sel.shape[0]):
        band[band_col[k], band_off[k]] = data[sel[k]]
    return band


@register("cholesky_banded")
class BandedCholesky(_CachedFactorization):
    """Band Cholesky (a numba kernel; no BLAS threads, whose spin-waiting made LAPACK's
    ``pbtrf`` up to 100× slower on a loaded machine for these small bands).

    With unknowns numbered row by row (x fastest) the periodic five-point matrix has
    half-bandwidth ``u = nx`` (the z-neighbour; the periodic wrap at nx − 1 lies inside it).
    A wide, shallow grid has a narrower band in another numbering: the unknowns are
    renumbered by reverse Cuthill–McKee (`scipy.sparse.csgraph.reverse_cuthill_mckee`)
    when that narrows the band (scene A's 40 × 14 cells: u = 29 instead of 40), so a
    factorization costs n u²/2 multiply–adds and a solve 2 n u with the smaller u.
    """

    def __init__(self) -> None:
        super().__init__()
        self._factor: np.ndarray | None = None
        self._perm: np.ndarray | None = None  # the factor's numbering, set with it
        self._map: tuple[np.ndarray, np.ndarray, np.ndarray, int, np.ndarray] | None = None
        self._map_pattern: tuple[np.ndarray, np.ndarray] | None = None

    @staticmethod
    def _band_map(
        matrix: sp.csr_matrix,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, np.ndarray]:
        """(selected entries, band column, band offset, half-bandwidth, numbering): factor
        unknown k is matrix unknown perm[k]; the numbering is the identity unless reverse
        Cuthill–McKee gives a narrower band."""
        n = matrix.shape[0]
        rows = np.repeat(np.arange(n), np.diff(matrix.indptr))
        cols = matrix.indices
        identity = np.arange(n)
        rcm = reverse_cuthill_mckee(matrix, symmetric_mode=True).astype(np.int64)
        rank = np.empty(n, dtype=np.int64)  # rank[unknown] = its place in the RCM numbering
        rank[rcm] = identity
        if np.max(np.abs(rank[rows] - rank[cols])) < np.max(np.abs(rows - cols)):
            perm = rcm
        else:
            perm = rank = identity
        pr, pc = rank[rows], rank[cols]
        lower = pc <= pr
        u = int(np.max(pr[lower] - pc[lower]))
        return np.flatnonzero(lower), pc[lower], pr[lower] - pc[lower], u, perm

    def current_factor(self, matrix: sp.csr_matrix) -> tuple[np.ndarray, np.ndarray] | None:
        """The band factor of `matrix` and its numbering if the last factorization was of
        these values, else None (for a caller that solves with
        `band_cholesky_solve_permuted` itself; counts a solve)."""
        if self._factor is None or self._stale(matrix):
            return None
        self.n_solves += 1
        return self._factor, self._perm

    def factorize(self, matrix: sp.csr_matrix) -> None:
        """Factorize `matrix` (its band map is rebuilt only for a new sparsity pattern); the
        factor and numbering change together, only once the factorization succeeded."""
        pattern = self._map_pattern
        if (
            self._map is None
            or pattern is None
            or pattern[0].shape != matrix.indptr.shape
            or pattern[1].shape != matrix.indices.shape
            or not _equal(pattern[0], matrix.indptr)
            or not _equal(pattern[1], matrix.indices)
        ):
            self._map = self._band_map(matrix)
            self._map_pattern = (matrix.indptr.copy(), matrix.indices.copy())
        sel, band_col, band_off, u, perm = self._map
        band = _band_of(matrix.data, sel, band_col, band_off, matrix.shape[0], u)
        if not band_cholesky(band):
            raise np.linalg.LinAlgError("cholesky_banded: matrix is not positive definite")
        self._factor, self._perm = band, perm
        self._remember(matrix)

    def solve(
        self, matrix: sp.csr_matrix, rhs: np.ndarray, x0: np.ndarray | None = None
    ) -> np.ndarray:
        if self._stale(matrix):
            self.factorize(matrix)
        self.n_solves += 1
        return band_cholesky_solve_permuted(
            self._factor, self._perm, np.ascontiguousarray(rhs, dtype=np.float64)
        )


@register("cg")
class JacobiCG(LinearSolver):
    """Conjugate gradients with a Jacobi (diagonal) preconditioner, warm-started from x0.

    Converges to a relative residual of ``rtol`` (default 1e-12); raises `RuntimeError`
    if it does not within ``maxiter`` iterations.
    """

    rtol = 1.0e-12
    maxiter = 20_000

    def __init__(self) -> None:
        super().__init__()
        self.last_iterations = 0

    def solve(
        self, matrix: sp.csr_matrix, rhs: np.ndarray, x0: np.ndarray | None = None
    ) -> np.ndarray:
        inv_diag = 1.0 / matrix.diagonal()
        precond = spla.LinearOperator(matrix.shape, matvec=lambda v: inv_diag * v, dtype=float)
        count = [0]

        def _count(_xk: np.ndarray) -> None:
            count[0] += 1

        self.n_factorizations += 1
        x, info = spla.cg(
            matrix,
            rhs,
            x0=x0,
            rtol=self.rtol,
            atol=0.0,
            maxiter=self.maxiter,
            M=precond,
            callback=_count,
        )
        self.last_iterations = count[0]
        if info != 0:
            raise RuntimeError(f"cg did not converge (info={info}, {count[0]} iterations)")
        self.n_solves += 1
        return x

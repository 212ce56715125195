"""Pore-pressure equation on the fluid grid: finite volumes, time schemes (docs/physics.md §3).

The equation ∂P'/∂t = (1/(βηφ)) ∇·(κ∇P') − (1/(βφ)) ∇·u_s is multiplied by βφ and
integrated over each node's control area A_n (`FluidGrid.node_area`):

    β φ_n A_n dP'_n/dt = Σ_faces T_f (P'_nb − P'_n) − S_n,

    T_f = (κ_f/η) · (face length) / (node distance),   S_n = ∮ u_s·n dl  (= ∫ ∇·u_s dA).

Written as ``M dP/dt = −K P + b(g) − S`` with M = diag(βφA) and K symmetric (every face
couples its two nodes with the same T_f), so every implicit matrix ``M/Δt + θK`` and the
quasi-static ``K`` are symmetric positive definite (the Dirichlet top row makes K
nonsingular). The face permeability κ_f is the harmonic mean of its two nodes' κ: the flux
between two nodes crosses half of each node's control area in series, and the harmonic
mean is the exact series conductance; an arithmetic mean would let an empty (clamped,
very permeable) node short-circuit a dense neighbour.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sp

from liqsim.errors import LiqsimError
from liqsim.fluid.grid import FluidGrid
from liqsim.fluid.pressure_kernels import (
    _backward_euler_step,
    _face_transmissibilities,
    _matrix_values,
    _net_inflow,
    _pressure_gradient,
    _solid_flux_source,
)
from liqsim.fluid.solvers import BandedCholesky, LinearSolver, UnknownNameError, make_solver


class UnstableTimeStepError(LiqsimError):
    """The explicit pressure scheme was asked for a step above its stability bound."""

    def __init__(self, dt: float, bound: float):
        self.dt = dt
        self.bound = bound
        super().__init__(
            f"explicit pressure scheme: dt = {dt:.6g} s exceeds the forward-Euler stability "
            f"bound {bound:.6g} s (dt ≤ min over nodes of βφA/ΣT_f; on a uniform square grid "
            f"that is Δx²/(4D), D = κ/(βηφ)). Use an implicit scheme (backward_euler, "
            f"crank_nicolson, quasi_static), a shorter fluid update interval, or "
            f"allow_unstable=True."
        )


# ---------------------------------------------------------------------------------------
# discrete operators (NumPy, vectorised over nodes)


def face_transmissibilities(
    grid: FluidGrid, permeability: np.ndarray, viscosity: float
) -> tuple[np.ndarray, np.ndarray]:
    """Face transmissibilities T_f = (κ_f/η) · length / distance, κ_f the harmonic mean.

    Parameters
    ----------
    grid : FluidGrid
    permeability : numpy.ndarray
        Nodal permeability κ (m²), shape ``grid.shape``.
    viscosity : float
        Fluid viscosity η (Pa s).

    Returns
    -------
    tx : numpy.ndarray
        Shape ``(nz_nodes, nx)``: face between nodes (j, i) and (j, i+1 mod nx); length is
        the row height (dz, or dz/2 in the bottom and top rows), distance dx.
    tz : numpy.ndarray
        Shape ``(nz_cells, nx)``: face between nodes (j, i) and (j+1, i); length dx,
        distance dz. Row ``nz_cells-1`` is the face to the Dirichlet top row.
    """
    k = np.ascontiguousarray(permeability, dtype=np.float64)
    tx = np.empty_like(k)
    tz = np.empty((k.shape[0] - 1, k.shape[1]))
    _face_transmissibilities(k, float(viscosity), grid.row_height, grid.dx, grid.dz, tx, tz)
    return tx, tz


def net_inflow(pressure: np.ndarray, tx: np.ndarray, tz: np.ndarray) -> np.ndarray:
    """Σ_faces T_f (P'_nb − P'_n) for every node (m² s⁻¹ per unit thickness).

    ``pressure`` is the full nodal field including the top (Dirichlet) row. The bottom
    row has no face below it (no-flow wall). For the top row the result is the inflow
    from its x-neighbours and from the row below; what leaves through the water level is
    not included (see `PressureSolver.outflow`).
    """
    p = np.ascontiguousarray(pressure, dtype=np.float64)
    q = np.empty_like(p)
    _net_inflow(p, np.ascontiguousarray(tx), np.ascontiguousarray(tz), q)
    return q


def solid_flux_source(grid: FluidGrid, ux: np.ndarray, uz: np.ndarray) -> np.ndarray:
    """S_n = ∮ u_s·n dl over each control area (∫ ∇·u_s dA; m² s⁻¹ per unit thickness).

    Face velocities are the mean of the two nodal velocities; the bottom face of the bottom
    row is the wall (u_s·n = 0); the top face of the top row is the water level itself,
    where the nodal velocity of the top row is used. The sum over all nodes telescopes to
    the net solid flux through the water level, so the fluid volume balance is exact.

    Parameters
    ----------
    grid : FluidGrid
    ux, uz : numpy.ndarray
        Nodal solid velocity (m/s), shape ``grid.shape``.

    Returns
    -------
    numpy.ndarray
        Shape ``grid.shape``.
    """
    ux = np.ascontiguousarray(ux, dtype=np.float64)
    uz = np.ascontiguousarray(uz, dtype=np.float64)
    out = np.empty_like(ux)
    _solid_flux_source(ux, uz, grid.row_height, grid.dx, out)
    return out


def pressure_gradient(grid: FluidGrid, pressure: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Nodal ∇P' by second-order differences, shape ``grid.shape`` each.

    x: central, periodic. z: central in the interior; zero on the bottom row (the no-flow
    condition ∂P'/∂z = 0, the same mirror condition the flux discretisation imposes);
    one-sided second order ``(3P_N − 4P_{N−1} + P_{N−2})/(2dz)`` on the top row.
    """
    p = np.ascontiguousarray(pressure, dtype=np.float64)
    gx = np.empty_like(p)
    gz = np.empty_like(p)
    _pressure_gradient(p, grid.dx, grid.dz, gx, gz)
    return gx, gz


class MatrixPattern:
    """Fixed CSR sparsity pattern of the five-point periodic operator on the unknown rows.

    Unknown ``j * nx + i`` for rows ``j < nz_cells``. Built once per grid; `matrix` only
    writes new values into the same CSR arrays.
    """

    def __init__(self, grid: FluidGrid):
        if grid.nx < 3 or grid.nz_cells < 2:
            raise ValueError("the pressure grid needs nx >= 3 and nz_cells >= 2")
        nx, nzc = grid.nx, grid.nz_cells
        n = nzc * nx
        idx = np.arange(n).reshape(nzc, nx)
        right = np.roll(idx, -1, axis=1)
        rows = np.concatenate(
            [idx.ravel(), idx.ravel(), right.ravel(), idx[:-1].ravel(), idx[1:].ravel()]
        )
        cols = np.concatenate(
            [idx.ravel(), right.ravel(), idx.ravel(), idx[1:].ravel(), idx[:-1].ravel()]
        )
        tag = sp.csr_matrix((np.arange(rows.size) + 1.0, (rows, cols)), shape=(n, n))
        tag.sort_indices()
        if tag.nnz != rows.size:
            raise AssertionError("duplicate entries in the pressure matrix pattern")
        self.grid = grid
        self.n = n
        self._perm = tag.data.astype(np.int64) - 1
        self._csr = sp.csr_matrix(
            (tag.data.copy(), tag.indices.copy(), tag.indptr.copy()), shape=(n, n)
        )

    def matrix(
        self, diagonal: np.ndarray, theta: float, tx: np.ndarray, tz: np.ndarray
    ) -> sp.csr_matrix:
        """``diag(diagonal) + θ K`` as CSR (the same object every call, values rewritten)."""
        nzc = self.grid.nz_cells
        _matrix_values(np.ascontiguousarray(diagonal, dtype=np.float64), float(theta),
                       np.ascontiguousarray(tx[:nzc]), np.ascontiguousarray(tz), self._perm,
                       self._csr.data)  # fmt: skip
        return self._csr


# ---------------------------------------------------------------------------------------
# time schemes (registry keyed by `fluid.scheme`)


class Scheme:
    """One way of advancing M dP/dt = −K P + b(g) − S over a step.

    ``theta`` weights the new time level in the θ-method (1 backward Euler, ½
    Crank–Nicolson, 0 forward Euler); ``None`` marks the quasi-static scheme (M dropped).
    """

    name = "base"
    theta: float | None = 1.0

    def __init__(self) -> None:
        self.startup_remaining = 0

    def reset(self) -> None:
        """Forget the step history (restart any start-up procedure)."""


_SCHEMES: dict[str, type[Scheme]] = {}


def register_scheme(name: str) -> Callable[[type[Scheme]], type[Scheme]]:
    """Class decorator: register a `Scheme` under ``name``."""

    def decorate(cls: type[Scheme]) -> type[Scheme]:
        if name in _SCHEMES:
            raise ValueError(f"scheme {name!r} registered twice")
        cls.name = name
        _SCHEMES[name] = cls
        return cls

    return decorate


def scheme_names() -> tuple[str, ...]:
    """Names of the registered time schemes, sorted."""
    return tuple(sorted(_SCHEMES))


def make_scheme(name: str) -> Scheme:
    """Instantiate the scheme registered as ``name`` (`ValueError` listing names otherwise)."""
    try:
        cls = _SCHEMES[name]
    except (KeyError, TypeError):
        raise UnknownNameError(
            "fluid.scheme", name, "Allowed: " + ", ".join(scheme_names()) + "."
        ) from None
    return cls()


@register_scheme("backward_euler")
class BackwardEuler(Scheme):
    """θ = 1: first order, L-stable (damps grid-scale noise at any Δt); the default."""

    theta = 1.0


@register_scheme("crank_nicolson")
class CrankNicolson(Scheme):
    """θ = ½: second order, A-stable but not L-stable.

    Its amplification factor tends to −1 for modes with Δt·λ ≫ 1, so grid-scale noise
    (a discontinuous initial condition, noisy grain sources) is damped only slowly at large
    Δt D/Δx². As a remedy (Rannacher time-stepping) the first ``STARTUP_STEPS`` steps after
    construction or `reset` are each taken as two backward-Euler half steps; this keeps
    second order for smooth solutions and damps the start-up discontinuity.
    """

    theta = 0.5
    STARTUP_STEPS = 2

    def __init__(self) -> None:
        super().__init__()
        self.startup_remaining = self.STARTUP_STEPS

    def reset(self) -> None:
        self.startup_remaining = self.STARTUP_STEPS


@register_scheme("explicit")
class ForwardEuler(Scheme):
    """θ = 0: first order, stable only for Δt ≤ min βφA/ΣT_f (refuses larger steps)."""

    theta = 0.0


@register_scheme("quasi_static")
class QuasiStatic(Scheme):
    """∂P'/∂t dropped: ∇·(κ/η ∇P') = ∇·u_s each step (valid when De ≪ 1)."""

    theta = None


# ---------------------------------------------------------------------------------------


class PressureSolver:
    """Advance P' on a `FluidGrid` with a registered scheme and linear solver.

    Parameters
    ----------
    grid : FluidGrid
    compressibility : float
        Fluid compressibility β (Pa⁻¹).
    viscosity : float
        Fluid viscosity η (Pa s).
    scheme : str
        A name from `scheme_names()`.
    linear_solver : str
        A name from `liqsim.fluid.solvers.solver_names()`.
    allow_unstable : bool
        Let the explicit scheme take steps above its stability bound.

    Notes
    -----
    Call `set_coefficients` with nodal porosity and permeability, then `step`. After a step
    the attributes ``last_outflow`` (fluid volume per unit time and unit thickness that left
    through the water level, m² s⁻¹, per column) and ``last_source`` hold the step's
    balance terms.
    """

    def __init__(
        self,
        grid: FluidGrid,
        *,
        compressibility: float,
        viscosity: float,
        scheme: str = "backward_euler",
        linear_solver: str = "splu",
        allow_unstable: bool = False,
    ):
        self.grid = grid
        self.compressibility = float(compressibility)
        self.viscosity = float(viscosity)
        self.scheme = make_scheme(scheme)
        self.linear_solver: LinearSolver = make_solver(linear_solver)
        self.allow_unstable = bool(allow_unstable)
        self.pattern = MatrixPattern(grid)
        self._node_area = grid.node_area
        self._storage: np.ndarray | None = None
        self._tx: np.ndarray | None = None
        self._tz: np.ndarray | None = None
        self._matrix_key: tuple[float, float] | None = None
        self._matrix: sp.csr_matrix | None = None
        self.last_outflow = np.zeros(grid.nx)
        self.last_source = np.zeros(grid.shape)
        self.last_storage_change = np.zeros(grid.shape)

    # coefficients ------------------------------------------------------------------------
    def set_coefficients(self, porosity: np.ndarray, permeability: np.ndarray) -> None:
        """Set nodal φ and κ (shape ``grid.shape``); storage M = βφA and face T_f follow."""
        phi = np.asarray(porosity, dtype=np.float64).reshape(self.grid.shape)
        kappa = np.asarray(permeability, dtype=np.float64).reshape(self.grid.shape)
        if not (np.all(phi > 0) and np.all(kappa > 0)):
            raise ValueError("porosity and permeability must be positive at every node")
        self._storage = self.compressibility * phi * self._node_area
        self._tx, self._tz = face_transmissibilities(self.grid, kappa, self.viscosity)
        self._matrix_key = None

    def _require(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if self._storage is None or self._tx is None or self._tz is None:
            raise RuntimeError("PressureSolver: call set_coefficients before step")
        return self._storage, self._tx, self._tz

    def stable_dt_explicit(self) -> float:
        """Forward-Euler stability bound min_n M_n / Σ_f T_f over the unknown nodes (s).

        From Gershgorin's bound on the largest eigenvalue of M⁻¹K, so the true limit is never
        smaller (on a uniform square grid this is Δx²/(4D), the 2D five-point value; the true
        limit exceeds it by < 0.1 % for even nx and ≥ 20 rows). 0.5 Δx²/D is the 1D value.
        """
        storage, tx, tz = self._require()
        nzc = self.grid.nz_cells
        txu = tx[:nzc]
        tsum = txu + np.roll(txu, 1, axis=1) + tz
        tsum[1:] += tz[:-1]
        return float(np.min(storage[:nzc] / tsum))

    # stepping ----------------------------------------------------------------------------
    def _implicit_matrix(self, dt: float, theta: float) -> sp.csr_matrix:
        storage, tx, tz = self._require()
        key = (dt, theta)
        if self._matrix_key != key:
            nzc = self.grid.nz_cells
            diagonal = (storage[:nzc] / dt).ravel() if dt > 0 else np.zeros(self.pattern.n)
            self._matrix = self.pattern.matrix(diagonal, theta, tx, tz)
            self._matrix_key = key
        return self._matrix

    def step(
        self,
        pressure: np.ndarray,
        dt: float,
        source: np.ndarray | None = None,
        top_pressure: float | np.ndarray = 0.0,
    ) -> np.ndarray:
        """Advance the nodal pressure by ``dt`` and return the new field.

        Parameters
        ----------
        pressure : numpy.ndarray
            P' at the start of the step, shape ``grid.shape``; its top row is the old
            Dirichlet value.
        dt : float
            Step length (s).
        source : numpy.ndarray, optional
            S_n = ∫ ∇·u_s dA per node (`solid_flux_source`), constant over the step.
        top_pressure : float or numpy.ndarray
            Dirichlet value of P' on the water level at the end of the step (scalar or
            shape (nx,)).

        Returns
        -------
        numpy.ndarray
            P' at the end of the step, shape ``grid.shape``.
        """
        if not dt > 0:
            raise ValueError(f"pressure step needs dt > 0, got {dt!r}")
        storage, tx, tz = self._require()
        g = self.grid
        nzc = g.nz_cells
        p_old = np.asarray(pressure, dtype=np.float64).reshape(g.shape)
        s = np.zeros(g.shape) if source is None else np.asarray(source, dtype=np.float64)
        fast = self._backward_euler_banded(p_old, dt, s, top_pressure)
        if fast is not None:
            return fast
        p_new = np.empty_like(p_old)
        p_new[-1] = top_pressure
        scheme = self.scheme
        theta = scheme.theta
        if theta is None:  # quasi-static: K P = b(g) − S
            rhs = -s[:nzc].copy()
            rhs[-1] += tz[-1] * p_new[-1]
            a = self._implicit_matrix(0.0, 1.0)
            p_new[:nzc] = self.linear_solver.solve(a, rhs.ravel(), p_old[:nzc].ravel()).reshape(
                nzc, -1
            )
            inflow_new = net_inflow(p_new, tx, tz)
            self._record(inflow_new, s, storage, p_old, p_new, dt, steady=True)
            return p_new
        if theta == 0.0:
            bound = self.stable_dt_explicit()
            if dt > bound and not self.allow_unstable:
                raise UnstableTimeStepError(dt, bound)
            inflow_old = net_inflow(p_old, tx, tz)
            p_new[:nzc] = p_old[:nzc] + dt * (inflow_old[:nzc] - s[:nzc]) / storage[:nzc]
            self._record(inflow_old, s, storage, p_old, p_new, dt)
            return p_new
        if scheme.startup_remaining > 0:  # Rannacher start-up: two backward-Euler half steps
            scheme.startup_remaining -= 1
            half = 0.5 * dt
            g_old = p_old[-1]
            p_mid = p_old.copy()
            p_mid[-1] = 0.5 * (g_old + p_new[-1])
            inflow_sum = np.zeros(g.shape)
            for stage in range(2):
                start = p_old if stage == 0 else p_mid.copy()
                target = p_mid if stage == 0 else p_new
                target[:nzc] = self._theta_solve(start, target[-1], half, 1.0, s)
                inflow_sum += 0.5 * net_inflow(target, tx, tz)
            self._record(inflow_sum, s, storage, p_old, p_new, dt)
            return p_new
        p_new[:nzc] = self._theta_solve(p_old, p_new[-1], dt, theta, s)
        inflow = theta * net_inflow(p_new, tx, tz)
        if theta < 1.0:
            inflow += (1.0 - theta) * net_inflow(p_old, tx, tz)
        self._record(inflow, s, storage, p_old, p_new, dt)
        return p_new

    def _backward_euler_banded(
        self, p_old: np.ndarray, dt: float, s: np.ndarray, top: float | np.ndarray
    ) -> np.ndarray | None:
        """The backward-Euler step in one kernel with the band factor of its matrix (made
        first if the coefficients or the interval changed); None where it does not apply
        (another scheme or solver, the start-up steps, a top pressure varying along the
        row). The arithmetic is that of the general path, bit for bit."""
        if (
            self.scheme.theta != 1.0
            or self.scheme.startup_remaining > 0
            or not isinstance(self.linear_solver, BandedCholesky)
            or not np.isscalar(top)
        ):
            return None
        matrix = self._implicit_matrix(dt, 1.0)
        current = self.linear_solver.current_factor(matrix)
        if current is None:  # new coefficients or interval: factorize, then the same kernel
            self.linear_solver.factorize(matrix)
            current = self.linear_solver.current_factor(matrix)
        factor, perm = current
        storage, tx, tz = self._require()
        p_old = np.ascontiguousarray(p_old)
        s = np.ascontiguousarray(s)
        p_new = np.empty_like(p_old)
        change = np.empty_like(p_old)
        outflow = np.empty(self.grid.nx)
        _backward_euler_step(p_old, s, storage, tx, tz, dt, float(top), factor, perm, p_new,
                             change, outflow)  # fmt: skip
        self.last_storage_change = change
        self.last_source = s
        self.last_outflow = outflow
        return p_new

    def _theta_solve(
        self, p_old: np.ndarray, g_new: np.ndarray, dt: float, theta: float, s: np.ndarray
    ) -> np.ndarray:
        """Solve (M/dt + θK) P^{n+1} = M/dt P^n + (1−θ)(inflow(P^n)) + θ b(g^{n+1}) − S."""
        storage, tx, tz = self._require()
        nzc = self.grid.nz_cells
        rhs = storage[:nzc] / dt * p_old[:nzc] - s[:nzc]
        if theta < 1.0:
            rhs += (1.0 - theta) * net_inflow(p_old, tx, tz)[:nzc]
        rhs[-1] += theta * tz[-1] * g_new
        a = self._implicit_matrix(dt, theta)
        x = self.linear_solver.solve(a, rhs.ravel(), p_old[:nzc].ravel())
        return x.reshape(nzc, -1)

    def _record(
        self,
        inflow: np.ndarray,
        s: np.ndarray,
        storage: np.ndarray,
        p_old: np.ndarray,
        p_new: np.ndarray,
        dt: float,
        steady: bool = False,
    ) -> None:
        """Keep the step's fluid balance: outflow through the water level per column.

        The top row's half control area obeys M dg/dt = inflow − outflow − S (time-weighted
        like the scheme), which defines the outflow; summed over all nodes,
        outflow = −ΣS − Σ M ΔP/Δt exactly.
        """
        change = np.zeros_like(p_new) if steady else storage * (p_new - p_old) / dt
        self.last_storage_change = change
        self.last_source = s
        self.last_outflow = inflow[-1] - s[-1] - change[-1]

    def outflow(self) -> float:
        """Fluid volume rate out through the water level in the last step (m² s⁻¹ per m)."""
        return float(np.sum(self.last_outflow))

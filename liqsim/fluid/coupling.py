"""Two-way grain–fluid coupling: the interface the DEM model calls (docs/physics.md §2–§3, dpp)."""

from __future__ import annotations

import time

import numpy as np
from numba import njit

from liqsim.fluid import transfer
from liqsim.fluid.grid import FluidGrid
from liqsim.fluid.permeability import kozeny_carman_field
from liqsim.fluid.pressure import PressureSolver, pressure_gradient, solid_flux_source

# the pressure matrix (storage βφA and face transmissibilities from κ) is rebuilt and
# refactorized only when some node's φ or κ has moved by more than this fraction from the
# values it was built with; between refreshes every matrix entry is within this fraction
# of the exact one (docs/performance.md, "Coefficient reuse")
COEFFICIENT_TOLERANCE = 2.0e-3

_STATE_FIELDS = (
    "pressure",
    "porosity",
    "coefficient_porosity",
    "permeability",
    "mean_square_radius",
    "solid_velocity_x",
    "solid_velocity_z",
    "source",
)


class FluidCoupling:
    """Pore pressure on a grid, fed by the grains and feeding seepage forces back.

    Parameters
    ----------
    grid : FluidGrid
        From `liqsim.fluid.grid.make_grid`.
    compressibility : float
        Fluid compressibility β (Pa⁻¹).
    viscosity : float
        Fluid viscosity η (Pa s).
    alpha : float
        Kozeny–Carman prefactor α (docs/physics.md §3).
    scheme : str
        Time scheme (`liqsim.fluid.pressure.scheme_names()`); default ``backward_euler``.
    linear_solver : str
        Linear solver (`liqsim.fluid.solvers.solver_names()`); default ``splu``.
    allow_unstable : bool
        Let the explicit scheme exceed its stability bound.
    r2_default : float, optional
        r̄² (m²) for nodes without grains; by default the volume-weighted mean R² of all
        grains in the water at each update.
    porosity_min, porosity_max : float
        Porosity clamps for full and empty nodes.
    coefficient_tolerance : float
        Reuse the pressure matrix and its factorization while every node's φ and κ stay
        within this relative distance of the values the matrix was built with (0: rebuild
        at every update).

    Attributes
    ----------
    pressure : numpy.ndarray
        P' (Pa) at the nodes, shape ``grid.shape`` = (nz_nodes, nx); row 0 on the wall
        line, the last row on the water level (always 0).
    porosity, mean_square_radius, solid_velocity_x, solid_velocity_z, source
        Nodal fields of the last update (``source`` is S_n = ∫∇·u_s dA, m² s⁻¹).
    permeability, coefficient_porosity
        κ and φ the pressure matrix was last built with (within ``coefficient_tolerance``
        of the last update's).
    time : float
        Simulated time advanced by `update` calls (s).
    timings : dict
        Accumulated wall seconds per phase (``transfer``, ``coefficients``, ``solve``,
        ``gradient``, ``seepage``) and ``n_updates``, ``n_seepage``.
    wall_velocity_in_average : bool
        Class attribute, False. True restores the transfer before the wall-row fix: the
        wall half-grains averaged into u_s with each node's own wall share (and empty nodes
        at rest), which turns a slip between wall and grains into a compaction source in
        the bottom rows. Kept only so that scripts/wall_row_source.py can measure what the
        fix changed; see `liqsim.fluid.transfer` and docs/coupling.md.
    """

    wall_velocity_in_average = False

    def __init__(
        self,
        grid: FluidGrid,
        *,
        compressibility: float,
        viscosity: float,
        alpha: float,
        scheme: str = "backward_euler",
        linear_solver: str = "splu",
        allow_unstable: bool = False,
        r2_default: float | None = None,
        porosity_min: float = transfer.POROSITY_MIN,
        porosity_max: float = transfer.POROSITY_MAX,
        coefficient_tolerance: float = COEFFICIENT_TOLERANCE,
    ):
        if not 0.0 < porosity_min < porosity_max < 1.0:
            raise ValueError("need 0 < porosity_min < porosity_max < 1")
        if not alpha > 0:
            raise ValueError(f"alpha must be positive, got {alpha!r}")
        self.grid = grid
        self.alpha = float(alpha)
        self.viscosity = float(viscosity)
        self.r2_default = None if r2_default is None else float(r2_default)
        self.porosity_min = float(porosity_min)
        self.porosity_max = float(porosity_max)
        self.coefficient_tolerance = float(coefficient_tolerance)
        self._coefficient_alpha: float | None = None
        self.solver = PressureSolver(
            grid,
            compressibility=compressibility,
            viscosity=viscosity,
            scheme=scheme,
            linear_solver=linear_solver,
            allow_unstable=allow_unstable,
        )
        shape = grid.shape
        n_nodes = grid.nz_nodes * grid.nx
        self._cv = grid.control_volume.ravel().copy()
        self._sums = np.zeros((5, n_nodes))  # solid, mom_x, mom_z, r2, mobile solid
        self.pressure = np.zeros(shape)
        self.porosity = np.full(shape, self.porosity_max)
        self.coefficient_porosity = np.full(shape, self.porosity_max)
        self.permeability = np.zeros(shape)
        self.mean_square_radius = np.zeros(shape)
        self.solid_velocity_x = np.zeros(shape)
        self.solid_velocity_z = np.zeros(shape)
        self.source = np.zeros(shape)
        self.grad_x = np.zeros(shape)
        self.grad_z = np.zeros(shape)
        self.time = 0.0
        self.timings: dict[str, float] = {
            "transfer": 0.0,
            "coefficients": 0.0,
            "solve": 0.0,
            "gradient": 0.0,
            "seepage": 0.0,
            "n_updates": 0,
            "n_seepage": 0,
            "n_coefficient_updates": 0,
        }

    # grain -> grid -> pressure ---------------------------------------------------------
    def update(
        self,
        interval: float,
        x: np.ndarray,
        z: np.ndarray,
        r: np.ndarray,
        disp_x: np.ndarray | None,
        disp_z: np.ndarray | None,
        vx: np.ndarray | None,
        vz: np.ndarray | None,
        n_mobile: int,
    ) -> None:
        """Transfer the grains to the grid and advance P' by ``interval``.

        Parameters
        ----------
        interval : float
            Time since the previous update (s), the fluid step.
        x, z, r : numpy.ndarray
            Grain centres and radii (m), length n_total; ``[n_mobile, n_total)`` are the
            wall half-grains (centres on z = 0).
        disp_x, disp_z : numpy.ndarray or None
            Each grain's periodic-unwrapped displacement since the previous update (m); the
            solid velocity is ``disp / interval``, the mean over the interval, so the
            compaction source follows the grain motion over the coupling interval rather
            than the instantaneous vibration. Wall grains: the wall's displacement, 0
            (the same for every wall grain; the first wall grain's is taken as the wall's).
        vx, vz : numpy.ndarray or None
            Instantaneous grain velocities (m/s); used only where ``disp_x``/``disp_z`` is
            None (e.g. the very first update).
        n_mobile : int
            Number of mobile grains.
        """
        g = self.grid
        t0 = time.perf_counter()
        move_x, move_z, divisor = _movement(disp_x, disp_z, vx, vz, interval)
        n_mobile = int(n_mobile)
        sums = self._sums
        # porosity, u_x, u_z, r̄²: a fresh array each update, the fields below are views into it
        nodal = np.empty((4, sums.shape[1]))
        r2_default = -1.0 if self.r2_default is None else self.r2_default
        found = transfer.grid_fields(
            np.ascontiguousarray(x, dtype=np.float64),
            np.ascontiguousarray(z, dtype=np.float64),
            np.ascontiguousarray(r, dtype=np.float64),
            move_x,
            move_z,
            divisor,
            n_mobile,
            g.water_level,
            g.dx,
            g.dz,
            g.nx,
            g.nz_cells,
            self._cv,
            r2_default,
            self.porosity_min,
            self.porosity_max,
            transfer.EMPTY_SOLID_FRACTION,
            sums,
            nodal,
        )
        if not found:
            raise ValueError("FluidCoupling.update: no grain lies below the water level")
        if self.wall_velocity_in_average:
            wall_ux = float(move_x[n_mobile] / divisor) if move_x.shape[0] > n_mobile else 0.0
            nodal[1], nodal[2] = _wall_in_average(sums, wall_ux, self._cv)
        shape = g.shape
        self.porosity = nodal[0].reshape(shape)
        self.solid_velocity_x = nodal[1].reshape(shape)
        self.solid_velocity_z = nodal[2].reshape(shape)
        self.mean_square_radius = nodal[3].reshape(shape)
        t1 = time.perf_counter()
        kappa = kozeny_carman_field(self.porosity, self.mean_square_radius, self.alpha)
        if self._coefficients_moved(kappa):
            self.permeability = kappa
            self.coefficient_porosity = self.porosity.copy()
            self._coefficient_alpha = self.alpha
            self.solver.set_coefficients(self.porosity, kappa)
            self.timings["n_coefficient_updates"] += 1
        self.source = solid_flux_source(g, self.solid_velocity_x, self.solid_velocity_z)
        t2 = time.perf_counter()
        self.pressure = self.solver.step(self.pressure, interval, self.source, 0.0)
        t3 = time.perf_counter()
        self.grad_x, self.grad_z = pressure_gradient(g, self.pressure)
        t4 = time.perf_counter()
        self.time += interval
        tm = self.timings
        tm["transfer"] += t1 - t0
        tm["coefficients"] += t2 - t1
        tm["solve"] += t3 - t2
        tm["gradient"] += t4 - t3
        tm["n_updates"] += 1

    def _coefficients_moved(self, kappa: np.ndarray) -> bool:
        """Whether φ or κ of some node left the tolerance band of the matrix in use."""
        if self._coefficient_alpha != self.alpha or self.coefficient_tolerance <= 0.0:
            return True
        tol = self.coefficient_tolerance
        return _outside_band(kappa, self.permeability, tol) or _outside_band(
            self.porosity, self.coefficient_porosity, tol
        )

    # grid -> grain ---------------------------------------------------------------------
    def seepage_forces(
        self,
        x: np.ndarray,
        z: np.ndarray,
        r: np.ndarray,
        n_mobile: int,
        fx_out: np.ndarray,
        fz_out: np.ndarray,
    ) -> None:
        """Fill ``fx_out``, ``fz_out`` with F = −V ∇P'/(1 − φ) per grain (N).

        ∇P' and φ are those of the last update, interpolated bilinearly to the grain
        centre. Entries of wall grains (index ≥ n_mobile) and of grains whose centre is
        above the water level are set to zero. The arrays are overwritten, not added to.
        """
        g = self.grid
        t0 = time.perf_counter()
        transfer.seepage_force(
            np.ascontiguousarray(x, dtype=np.float64),
            np.ascontiguousarray(z, dtype=np.float64),
            np.ascontiguousarray(r, dtype=np.float64),
            int(n_mobile),
            g.water_level,
            g.dx,
            g.dz,
            g.nx,
            g.nz_cells,
            self.grad_x.ravel(),
            self.grad_z.ravel(),
            self.porosity.ravel(),
            fx_out,
            fz_out,
        )
        self.timings["seepage"] += time.perf_counter() - t0
        self.timings["n_seepage"] += 1

    # diagnostics -----------------------------------------------------------------------
    def profiles(self, z_centres: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Horizontally averaged P' (Pa) and ∂P'/∂z (Pa/m) at the heights ``z_centres``.

        Linear interpolation between node rows; zero above the water level (P' = 0 there).
        """
        zc = np.asarray(z_centres, dtype=np.float64)
        zn = self.grid.z_nodes
        p = np.interp(zc, zn, self.pressure.mean(axis=1))
        dp = np.interp(zc, zn, self.grad_z.mean(axis=1))
        above = zc > self.grid.water_level
        p[above] = 0.0
        dp[above] = 0.0
        return p, dp

    def drained_velocity(self, z_centres: np.ndarray) -> np.ndarray:
        """Horizontally averaged ⟨κ ∂P'/∂z⟩/η (m/s) at the heights ``z_centres``.

        Evaluated on the vertical grid faces with the solver's harmonic-mean face
        permeability, then interpolated linearly. With no net volume flux through a
        horizontal plane (impermeable base), Darcy's law φ(u_f − u_s) = −(κ/η)∇P' gives
        u_sz = ⟨κ ∂P'/∂z⟩/η: the solid velocity the drained relation predicts (docs/physics.md §4).
        """
        k = self.permeability
        kf = 2.0 * k[1:] * k[:-1] / (k[1:] + k[:-1])
        grad = np.diff(self.pressure, axis=0) / self.grid.dz
        flux = (kf * grad).mean(axis=1) / self.viscosity
        zn = self.grid.z_nodes
        zf = 0.5 * (zn[1:] + zn[:-1])
        zc = np.asarray(z_centres, dtype=np.float64)
        out = np.interp(zc, zf, flux)
        out[zc > self.grid.water_level] = 0.0
        return out

    def stable_dt_explicit(self) -> float:
        """Forward-Euler stability bound for the current coefficients (s)."""
        return self.solver.stable_dt_explicit()

    def balance(self) -> dict[str, float]:
        """Fluid volume balance of the last update, m³/s over the slab thickness.

        ``outflow`` (through the water level) = ``solid_source`` (∫∇·u_s dV, the rate at
        which the skeleton loses volume, sign flipped) − ``storage_rate`` (∫βφ ∂P'/∂t dV),
        exactly up to round-off.
        """
        t = self.grid.thickness
        return {
            "outflow": self.solver.outflow() * t,
            "solid_source": -float(np.sum(self.solver.last_source)) * t,
            "storage_rate": float(np.sum(self.solver.last_storage_change)) * t,
        }

    # checkpoints -----------------------------------------------------------------------
    def state(self) -> dict[str, np.ndarray]:
        """Arrays that restore this coupling exactly (for checkpoints)."""
        out = {name: np.array(getattr(self, name), copy=True) for name in _STATE_FIELDS}
        out["time"] = np.array(self.time)
        out["startup_remaining"] = np.array(self.solver.scheme.startup_remaining)
        return out

    def load_state(self, state: dict[str, np.ndarray]) -> None:
        """Restore from `state`; shapes must match this grid."""
        shape = self.grid.shape
        state = {"coefficient_porosity": state["porosity"], **state}  # older checkpoints
        for name in _STATE_FIELDS:
            value = np.array(state[name], dtype=np.float64, copy=True)
            if value.shape != shape:
                raise ValueError(f"load_state: `{name}` has shape {value.shape}, grid is {shape}")
            setattr(self, name, value)
        self.time = float(state["time"])
        self.solver.scheme.startup_remaining = int(state["startup_remaining"])
        if np.all(self.permeability > 0):
            self.solver.set_coefficients(self.coefficient_porosity, self.permeability)
            self._coefficient_alpha = self.alpha
        self.grad_x, self.grad_z = pressure_gradient(self.grid, self.pressure)


def _wall_in_average(
    sums: np.ndarray, wall_ux: float, cv: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Nodal (u_sx, u_sz) as before the wall-row fix: every grain in one volume-weighted mean
    with the node's own wall share, empty nodes at rest."""
    solid, mom_x, mom_z, solid_mobile = sums[0], sums[1], sums[2], sums[4]
    has = solid > transfer.EMPTY_SOLID_FRACTION * cv
    ux = np.zeros_like(solid)
    uz = np.zeros_like(solid)
    ux[has] = (mom_x[has] + wall_ux * (solid[has] - solid_mobile[has])) / solid[has]
    uz[has] = mom_z[has] / solid[has]
    return ux, uz


@njit(cache=True)
def _outside_band(new, used, tol):
    """Whether some |new − used| > tol · used (2-D arrays of one shape)."""
    a = new.ravel()
    b = used.ravel()
    for i in range(a.shape[0]):
        if abs(a[i] - b[i]) > tol * b[i]:
            return True
    return False


def _movement(
    disp_x: np.ndarray | None,
    disp_z: np.ndarray | None,
    vx: np.ndarray | None,
    vz: np.ndarray | None,
    interval: float,
) -> tuple[np.ndarray, np.ndarray, float]:
    """(move_x, move_z, divisor) with velocity = move / divisor: the displacements over the
    interval where given, else the instantaneous velocities (divisor 1, exact)."""
    if not interval > 0:
        raise ValueError(f"FluidCoupling.update: interval must be > 0, got {interval!r}")
    if disp_x is not None and disp_z is not None:
        return (
            np.ascontiguousarray(disp_x, dtype=np.float64),
            np.ascontiguousarray(disp_z, dtype=np.float64),
            float(interval),
        )
    for name, value in (("x", vx), ("z", vz)):
        if value is None:
            raise ValueError(f"FluidCoupling.update: give disp_{name} or v{name}")
    return (
        np.ascontiguousarray(vx, dtype=np.float64),
        np.ascontiguousarray(vz, dtype=np.float64),
        1.0,
    )

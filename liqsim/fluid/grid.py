"""The pore-fluid grid: node layout, spacings and control volumes (docs/physics.md §1, §3)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FluidGrid:
    """Node-centred grid, periodic in x, from the bottom wall line up to the water level.

    Nodes sit at ``x_i = i dx`` (``i = 0 … nx-1``, node ``nx`` is node ``0``) and
    ``z_j = j dz`` (``j = 0 … nz_cells``). Row ``j = 0`` lies on the bottom wall line
    (no flow, ∂P'/∂z = 0); row ``j = nz_cells`` lies on the water level (P' prescribed,
    Dirichlet). The unknowns are rows ``0 … nz_cells-1``.

    Each node owns the control area ``dx × dz`` centred on it, halved in z for the bottom
    and top rows (they sit on the domain's edges). The control *volume* multiplies that
    area by ``thickness``, the monolayer thickness (one mean grain diameter), so porosity
    is a 3D porosity.

    Attributes
    ----------
    width : float
        Periodic width L (m).
    water_level : float
        Height of the water level above the bottom wall line (m).
    thickness : float
        Monolayer thickness (m).
    nx, nz_cells : int
        Number of nodes per row (= cells in x) and number of cells in z.
    dx, dz : float
        Node spacings (m); ``dx = width / nx`` and ``dz = water_level / nz_cells`` exactly.
    """

    width: float
    water_level: float
    thickness: float
    nx: int
    nz_cells: int
    dx: float
    dz: float

    @property
    def nz_nodes(self) -> int:
        """Number of node rows including the bottom (wall) and top (water level) rows."""
        return self.nz_cells + 1

    @property
    def shape(self) -> tuple[int, int]:
        """Shape ``(nz_nodes, nx)`` of every nodal field."""
        return (self.nz_nodes, self.nx)

    @property
    def n_unknowns(self) -> int:
        """Number of pressure unknowns (all rows but the Dirichlet top row)."""
        return self.nz_cells * self.nx

    @property
    def x_nodes(self) -> np.ndarray:
        """Node x coordinates, shape (nx,)."""
        return np.arange(self.nx) * self.dx

    @property
    def z_nodes(self) -> np.ndarray:
        """Node z coordinates, shape (nz_nodes,)."""
        return np.arange(self.nz_nodes) * self.dz

    @property
    def row_height(self) -> np.ndarray:
        """Height of each row's control area, shape (nz_nodes,): dz, dz/2 at bottom and top."""
        h = np.full(self.nz_nodes, self.dz)
        h[0] = h[-1] = 0.5 * self.dz
        return h

    @property
    def node_area(self) -> np.ndarray:
        """Control area of each node in the x–z plane (m²), shape (nz_nodes, nx)."""
        return np.repeat((self.row_height * self.dx)[:, None], self.nx, axis=1)

    @property
    def control_volume(self) -> np.ndarray:
        """Control volume of each node (m³), ``node_area × thickness``."""
        return self.node_area * self.thickness


def make_grid(width: float, water_level: float, spacing: float, thickness: float) -> FluidGrid:
    """Build the fluid grid for a periodic layer.

    Parameters
    ----------
    width : float
        Periodic width L (m).
    water_level : float
        Water level above the bottom wall line (m); the top node row lies on it.
    spacing : float
        Requested node spacing (m), e.g. 2 mean grain diameters. The actual spacings are
        ``dx = width / nx`` with ``nx = max(3, round(width / spacing))`` and
        ``dz = water_level / nz_cells`` with ``nz_cells = max(2, round(water_level / spacing))``,
        so the grid is only nearly square (``dx ≠ dz`` in general).
    thickness : float
        Monolayer thickness (m), one mean grain diameter.

    Returns
    -------
    FluidGrid
    """
    for name, value in (
        ("width", width),
        ("water_level", water_level),
        ("spacing", spacing),
        ("thickness", thickness),
    ):
        if not (np.isfinite(value) and value > 0):
            raise ValueError(f"make_grid: `{name}` must be positive and finite, got {value!r}")
    nx = max(3, round(width / spacing))
    nz_cells = max(2, round(water_level / spacing))
    return FluidGrid(
        width=float(width),
        water_level=float(water_level),
        thickness=float(thickness),
        nx=int(nx),
        nz_cells=int(nz_cells),
        dx=float(width) / nx,
        dz=float(water_level) / nz_cells,
    )

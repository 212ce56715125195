"""Depth-time fields of the result-file contract from a closed-form front trajectory."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from liqsim.config.schema import RunSpec
from liqsim.front.theory import Trajectory


@dataclass(frozen=True)
class Grid:
    """Sub-layers of height `dz` from the wall: edges j dz (j = 0..n), centres (j + ½) dz.

    `rule` says which of the two choices in `output_grid` was taken.
    """

    dz: float
    n: int
    rule: str

    @property
    def edges(self) -> np.ndarray:
        """Sub-layer boundaries (m), shape (n + 1,)."""
        return np.arange(self.n + 1) * self.dz

    @property
    def centres(self) -> np.ndarray:
        """Sub-layer centre heights (m), the `z` coordinate, shape (n,)."""
        return (np.arange(self.n) + 0.5) * self.dz


def output_grid(spec: RunSpec) -> Grid:
    """The z grid of a front-model result.

    As in a DEM run, sub-layers are `output.bin_height` mean diameters thick and there are
    ceil(H / dz) + 1 of them (one above the initial surface). When that would exceed
    `front.grid_points` (a field-scale layer of real sand: 5 m of 0.4 mm bins would be 12,500
    sub-layers), the layer is cut instead into `front.grid_points` sub-layers of height
    H / (grid_points − 1), again with the top one above the initial surface.
    """
    height = spec.layer.height
    dz = spec.output.bin_height * spec.grains.diameter.mean
    n = int(math.ceil(height / dz * (1.0 - 1e-12))) + 1
    if n <= spec.front.grid_points:
        return Grid(dz, n, "bins of output.bin_height mean diameters")
    n = spec.front.grid_points
    return Grid(height / (n - 1), n, "front.grid_points sub-layers (bins would be too many)")


@dataclass(frozen=True)
class Material:
    """Densities, settling velocity and the nominal monolayer used for counts and energies.

    `slab` is the horizontal area the extensive outputs (grain counts, kinetic energy) refer
    to: a monolayer of the periodic width L and one mean diameter thick, L · d_mean (m²), as
    in a DEM run; `grain_volume` is the mean grain volume (m³).
    """

    rho_s: float
    rho_f: float
    gravity: float
    u_settle: float
    slab: float
    grain_volume: float


def sample_fields(
    traj: Trajectory,
    grid: Grid,
    material: Material,
    tau_raw: np.ndarray,
    tau_stop: float,
    wall_x: np.ndarray,
    wall_u: np.ndarray,
) -> dict[str, np.ndarray]:
    """All (time, z) and (time,) result variables at the given sample times of one event.

    Parameters
    ----------
    traj : Trajectory
        The event's front history.
    grid : Grid
    material : Material
    tau_raw : ndarray, shape (nt,)
        Time since the front's start (t − event start − t_i); negative before it.
    tau_stop : float
        When compaction stops within the event (shaking end, `until`, front at surface or
        water level, water at surface); 0 for a rest or an event without compaction.
    wall_x, wall_u : ndarray, shape (nt,)
        Wall displacement and velocity.

    Returns
    -------
    dict
        Arrays keyed by result-variable name (`settlement` is relative to `traj`'s start
        surface and must be shifted by the caller).

    Notes
    -----
    Values are left limits at each instant: a sample at the moment compaction stops still
    shows the settling just before it. Sub-layer porosity, settling velocity, horizontal
    velocity and grain counts are exact sub-layer averages (solid-volume weighted, from the
    cumulative solid content C(z)); P' and the effective stress are evaluated at sub-layer
    centres, the P' gradient is the sub-layer mean (P'(top) − P'(bottom))/dz.
    """
    tau_raw = np.asarray(tau_raw, dtype=float)
    nt = tau_raw.size
    active = (tau_raw > 0.0) & (tau_raw <= tau_stop) & (tau_stop > 0.0)
    tau = np.clip(tau_raw, 0.0, max(tau_stop, 0.0))
    edges, centres = grid.edges, grid.centres
    n = grid.n
    front = traj.front(tau)
    water = traj.water(tau)
    surface = traj.surface(tau)
    points = np.concatenate(
        [
            np.broadcast_to(edges, (nt, n + 1)),
            np.broadcast_to(centres, (nt, n)),
            front[:, None],
            water[:, None],
        ],
        axis=1,
    )
    c = traj.cumulative(points, tau)
    c_edges, c_centres = c[:, : n + 1], c[:, n + 1 : 2 * n + 1]
    c_front, c_water = c[:, -2:-1], c[:, -1:]
    total = traj.profile.total_solid
    solid = np.diff(c_edges, axis=1)  # solid volume per area in each sub-layer (m)
    porosity = 1.0 - solid / grid.dz

    # settling part of each sub-layer: the solid above the front (docs/physics.md §4)
    c_set = np.where(edges[None, :] > front[:, None], c_edges - c_front, 0.0)
    settling = np.where(active[:, None], np.diff(c_set, axis=1), 0.0)
    filled = solid > 1e-12 * grid.dz
    safe = np.where(filled, solid, 1.0)
    # rounding leaves ~1e-16 of a fully settling sub-layer "at rest": snap it
    frac = np.where(filled, settling / safe, 0.0)
    frac = np.where(frac > 1.0 - 1e-12, 1.0, np.where(frac < 1e-12, 0.0, frac))
    u = material.u_settle
    u_sz = -u * frac
    # shear waves are not transmitted through the liquefied column: grains above the front
    # do not follow the wall (attenuated to zero); the rest moves with it
    u_sx = np.where(filled, wall_u[:, None] * (1.0 - frac), 0.0)

    g = material.gravity
    buoyant = (material.rho_s - material.rho_f) * g
    dry = material.rho_s * g

    def weight(cz: np.ndarray) -> np.ndarray:
        # effective overburden: buoyant weight of saturated grains, full weight of dry ones
        return buoyant * np.maximum(c_water - cz, 0.0) + dry * (total - np.maximum(cz, c_water))

    def pore_pressure(cz: np.ndarray, z: np.ndarray) -> np.ndarray:
        # liquefied: P' carries the buoyant weight above max(z, front) up to the water level,
        # where P' = 0; uniform below the front; zero when nothing settles (drained)
        c_eff = np.where(z[None, :] < front[:, None], c_front, cz)
        p = buoyant * np.maximum(c_water - c_eff, 0.0)
        return np.where(active[:, None], p, 0.0)

    p_centres = pore_pressure(c_centres, centres)
    p_edges = pore_pressure(c_edges, edges)
    sigma_eff = weight(c_centres) - p_centres
    count = np.rint(solid * material.slab / material.grain_volume).astype(np.int32)

    set_total = np.where(active, total - c_front[:, 0], 0.0)
    kinetic = (
        0.5 * material.rho_s * material.slab * (u * u * set_total + wall_u**2 * (total - set_total))
    )
    return {
        "u_sx": u_sx,
        "u_sz": u_sz,
        "porosity": porosity,
        "pressure": p_centres,
        "pressure_gradient": np.diff(p_edges, axis=1) / grid.dz,
        # the theory obeys the drained relation u_sz = (κ0/η) ∂P'/∂z by construction
        "drained_velocity": u_sz,
        "shear_stress": np.zeros((nt, n)),
        "normal_stress": sigma_eff,
        "grain_count": count,
        "wall_x": np.asarray(wall_x, dtype=float),
        "wall_u": np.asarray(wall_u, dtype=float),
        "mean_porosity": 1.0 - total / surface,
        "surface_height": surface,
        "kinetic_energy": kinetic,
        "max_overlap": np.zeros(nt),
        "front_height": front,
        "water_level": water,
        "active": active,
    }


def initial_sigma0(traj: Trajectory, grid: Grid, material: Material) -> np.ndarray:
    """Initial effective static stress at the sub-layer centres (Pa).

    (1 − φ0)(ρs − ρf) g (H − z) with the water at the top; with a water table below the
    surface the dry grains above it weigh ρs g per unit solid volume.
    """
    fields = sample_fields(traj, grid, material, np.zeros(1), 0.0, np.zeros(1), np.zeros(1))
    return fields["normal_stress"][0]

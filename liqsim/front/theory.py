"""Drained compaction-front kinematics (physics §4): porosity profiles, front, surface, water.

The layer is a piecewise-constant porosity profile. During a shaking event the front rises
from `z_start`; everything above it (the liquefied column, and any dry grains resting on it)
settles as one at the terminal velocity u_szC, so material interfaces above the front move
down rigidly and the front eats into them. Mass conservation across the front, for material
of porosity φ_a compacted to φc, gives the lab-frame front speed

    u_front = (1 − φ_a)/(φ_a − φc) · u_szC                     (docs/physics.md §4)

and, in the frame of the settling material (material height ζ = z + u_szC τ), the speed
u_szC (1 − φc)/(φ_a − φc). Material already at or below φc is not compacted and the front
crosses it at once. Everything here is piecewise linear in time, so front, surface and water
level are exact at any instant; there is no time stepping.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# heights closer than this fraction of the layer height are the same edge
EDGE_TOL = 1e-12


@dataclass(frozen=True)
class Profile:
    """Piecewise-constant porosity of the layer from the wall (z = 0) to the surface.

    Parameters
    ----------
    edges : ndarray, shape (n + 1,)
        Increasing heights (m); ``edges[0] = 0`` and ``edges[-1]`` is the surface.
    porosity : ndarray, shape (n,)
        Porosity of each segment.
    """

    edges: np.ndarray
    porosity: np.ndarray

    @classmethod
    def uniform(cls, height: float, porosity: float) -> Profile:
        """A layer of one porosity from 0 to `height`."""
        return cls(np.array([0.0, float(height)]), np.array([float(porosity)]))

    @property
    def surface(self) -> float:
        """Height of the free surface (m)."""
        return float(self.edges[-1])

    @property
    def solid_at_edges(self) -> np.ndarray:
        """Cumulative solid content C(z) = ∫_0^z (1 − φ) dz' at the edges (m)."""
        return np.concatenate([[0.0], np.cumsum((1.0 - self.porosity) * np.diff(self.edges))])

    @property
    def total_solid(self) -> float:
        """Solid volume per unit area (m)."""
        return float(self.solid_at_edges[-1])

    def cumulative(self, z: np.ndarray) -> np.ndarray:
        """C(z), clamped to 0 below the wall and to the total above the surface."""
        return np.interp(z, self.edges, self.solid_at_edges)

    def porosity_at(self, z: float) -> float:
        """Porosity of the segment holding height `z` (the upper one at an edge)."""
        k = int(np.searchsorted(self.edges, z, side="right")) - 1
        return float(self.porosity[min(max(k, 0), self.porosity.size - 1)])

    def split(self, z: float) -> Profile:
        """The same profile with an edge at `z` (no-op outside it or at an existing edge)."""
        tol = EDGE_TOL * max(self.surface, 1.0)
        if not (self.edges[0] + tol < z < self.edges[-1] - tol):
            return self
        if np.min(np.abs(self.edges - z)) <= tol:
            return self
        k = int(np.searchsorted(self.edges, z)) - 1
        edges = np.insert(self.edges, k + 1, z)
        porosity = np.insert(self.porosity, k, self.porosity[k])
        return Profile(edges, porosity)

    def merged(self) -> Profile:
        """Drop zero-thickness segments and merge neighbours of equal porosity."""
        tol = EDGE_TOL * max(self.surface, 1.0)
        keep = np.diff(self.edges) > tol
        if not keep.any():
            return Profile(self.edges[[0, -1]].copy(), self.porosity[:1].copy())
        lo = self.edges[:-1][keep]
        por = self.porosity[keep]
        lo[0] = self.edges[0]
        new = np.concatenate([[True], np.abs(np.diff(por)) > 1e-15])
        return Profile(np.concatenate([lo[new], [self.edges[-1]]]), por[new])


def _piecewise(t: np.ndarray, nodes_t: np.ndarray, nodes_y: np.ndarray) -> np.ndarray:
    """Piecewise-linear y(t) through the nodes, right-continuous where nodes repeat (jumps).

    Clamped to the first and last node values outside the node range.
    """
    t = np.asarray(t, dtype=float)
    k = np.searchsorted(nodes_t, t, side="right") - 1
    k = np.clip(k, 0, nodes_t.size - 2)
    t0, t1 = nodes_t[k], nodes_t[k + 1]
    span = t1 - t0
    with np.errstate(invalid="ignore", divide="ignore"):
        frac = np.where(span > 0, (t - t0) / np.where(span > 0, span, 1.0), 1.0)
    frac = np.clip(frac, 0.0, 1.0)
    return nodes_y[k] + frac * (nodes_y[k + 1] - nodes_y[k])


def _piecewise_left(t: float, nodes_t: np.ndarray, nodes_y: np.ndarray) -> float:
    """Left limit of the piecewise-linear y at `t` (before any jump at `t`)."""
    k = int(np.searchsorted(nodes_t, t, side="left"))
    if k <= 0:
        return float(nodes_y[0])
    if k >= nodes_t.size:
        return float(nodes_y[-1])
    t0, t1 = nodes_t[k - 1], nodes_t[k]
    frac = 1.0 if t1 <= t0 else (t - t0) / (t1 - t0)
    return float(nodes_y[k - 1] + frac * (nodes_y[k] - nodes_y[k - 1]))


@dataclass(frozen=True)
class Trajectory:
    """One shaking event's front history in closed form (times τ from the front's start).

    Build it with `trajectory`. Material nodes are the profile edges from `z_start` up to the
    surface at the event start; `zeta` are their material heights, `tau` the times the front
    reaches them and `height` their lab heights once the front has passed (compacted).
    """

    profile: Profile
    z_start: float
    phi_c: float
    u_settle: float
    zeta: np.ndarray
    tau: np.ndarray
    height: np.ndarray
    solid_nodes: np.ndarray
    water_start: float | None
    water_tau: np.ndarray
    water_zeta: np.ndarray
    tau_full: float
    tau_front_meets_water: float
    tau_water_at_surface: float
    start_index: int

    @property
    def tau_compaction_end(self) -> float:
        """When compaction ends by itself while shaking lasts (front at surface or water)."""
        return min(self.tau_full, self.tau_front_meets_water, self.tau_water_at_surface)

    def front_material(self, tau: np.ndarray) -> np.ndarray:
        """Material height ζ_f(τ) of the front."""
        return _piecewise(np.maximum(tau, 0.0), self.tau, self.zeta)

    def front(self, tau: np.ndarray) -> np.ndarray:
        """Lab height z_front(τ) of the front (m)."""
        return _piecewise(np.maximum(tau, 0.0), self.tau, self.height)

    def surface(self, tau: np.ndarray) -> np.ndarray:
        """Surface height S(τ) = S_0 − u_szC τ, valid until the front meets it."""
        return self.profile.surface - self.u_settle * np.maximum(np.asarray(tau, float), 0.0)

    def water(self, tau: np.ndarray) -> np.ndarray:
        """Lab height of the water level; the surface when the water is at the top."""
        tau = np.maximum(np.asarray(tau, dtype=float), 0.0)
        if self.water_start is None:
            return self.surface(tau)
        level = _piecewise(tau, self.water_tau, self.water_zeta) - self.u_settle * tau
        return np.minimum(level, self.surface(tau))

    def cumulative(self, z: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Cumulative solid content C(z, τ) (m) at heights `z` (nt, k) and times `tau` (nt,).

        Below `z_start` the layer is untouched; between `z_start` and the front it is the
        compacted image of the material nodes; above the front it is the initial material
        translated down by u_szC τ.
        """
        z = np.asarray(z, dtype=float)
        tau = np.maximum(np.asarray(tau, dtype=float), 0.0)
        zf = self.front(tau)[:, None]
        shift = (self.u_settle * tau)[:, None]
        edges, solid = self.profile.edges, self.profile.solid_at_edges
        below = np.interp(z, edges, solid)
        compacted = np.interp(z, self.height, self.solid_nodes)
        above = np.interp(z + shift, edges, solid)
        return np.where(z < self.z_start, below, np.where(z < zf, compacted, above))

    def profile_at(self, tau: float) -> Profile:
        """The porosity profile at time τ (the state a stop at τ leaves behind)."""
        tau = max(float(tau), 0.0)
        prof = self.profile
        zeta_f = float(self.front_material(np.array([tau]))[0])
        z_f = float(self.front(np.array([tau]))[0])
        shift = self.u_settle * tau
        k0 = self.start_index
        seg_por = prof.porosity[k0:]  # one per zeta interval
        m = seg_por.size
        crossed = min(int(np.searchsorted(self.zeta, zeta_f, side="right")) - 1, m)
        compacted_por = np.minimum(seg_por, self.phi_c)
        tops = [prof.edges[1 : k0 + 1], self.height[1 : crossed + 1]]
        por = [prof.porosity[:k0], compacted_por[:crossed]]
        if crossed < m:
            tops.append([z_f, self.zeta[crossed + 1] - shift])
            por.append([compacted_por[crossed], seg_por[crossed]])
            tops.append(self.zeta[crossed + 2 :] - shift)
            por.append(seg_por[crossed + 1 :])
        tops_a, por_a = np.concatenate(tops), np.concatenate(por)
        edges = np.concatenate([[0.0], tops_a])
        tol = EDGE_TOL * max(prof.surface, 1.0)
        thick = np.diff(edges) > tol
        if not thick.any():
            return Profile(np.array([0.0, tops_a[-1]]), por_a[-1:])
        out = Profile(np.concatenate([[0.0], tops_a[thick]]), por_a[thick])
        return out.merged()


def trajectory(
    profile: Profile,
    z_start: float,
    phi_c: float,
    u_settle: float,
    water_level: float | None,
) -> Trajectory:
    """The closed-form front history of one shaking event.

    Parameters
    ----------
    profile : Profile
        The layer at the event start.
    z_start : float
        Height where the front starts (m): z0 for a fresh or re-compacting event, the last
        front height for a continuing one.
    phi_c : float
        Porosity behind the front (φ0 − Δφ of the event).
    u_settle : float
        Terminal settling velocity u_szC (m/s) of the liquefied column.
    water_level : float or None
        Water level (m) if below the surface, None when the water is at (or above) the top.

    Returns
    -------
    Trajectory
    """
    if not u_settle > 0:
        raise ValueError("u_settle must be positive")
    top = profile.surface
    z_start = min(max(float(z_start), 0.0), top)
    prof = profile.split(z_start)
    if water_level is not None:
        prof = prof.split(water_level)
    k0 = int(np.argmin(np.abs(prof.edges - z_start)))
    zeta = prof.edges[k0:].astype(float).copy()
    zeta[0] = z_start
    seg = prof.porosity[k0:]
    solid_nodes = prof.cumulative(zeta)
    dz = np.diff(zeta)
    denser = seg > phi_c
    # time to cross each segment, in the frame of the settling material
    dtau = np.where(denser, dz * (seg - phi_c) / ((1.0 - phi_c) * u_settle), 0.0)
    compacted = np.where(denser, dz * (1.0 - seg) / (1.0 - phi_c), dz)
    tau = np.concatenate([[0.0], np.cumsum(dtau)])
    height = z_start + np.concatenate([[0.0], np.cumsum(compacted)])
    if zeta.size < 2:  # nothing above the start: a degenerate, instantly finished front
        zeta = np.array([z_start, z_start])
        tau = np.zeros(2)
        height = zeta.copy()
        solid_nodes = prof.cumulative(zeta)
    tau_full = float(tau[-1])

    water_tau = np.zeros(2)
    water_zeta = np.array([top, top])
    tau_meet = math.inf
    tau_ws = math.inf
    water_start = None
    if water_level is not None and water_level < top * (1.0 - EDGE_TOL):
        water_start = float(water_level)
        if water_start <= z_start + EDGE_TOL * max(top, 1.0):
            tau_meet = 0.0
            water_zeta = np.array([water_start, water_start])
        else:
            kw = int(np.argmin(np.abs(prof.edges - water_start)))
            w_edges = prof.edges[kw:].astype(float).copy()
            w_edges[0] = water_start
            w_por = prof.porosity[kw:]
            # water rises through the settling material at u_szC/φ (volume conservation)
            w_dt = np.diff(w_edges) * w_por / u_settle
            water_tau = np.concatenate([[0.0], np.cumsum(w_dt)])
            water_zeta = w_edges
            tau_ws = float(water_tau[-1])
            tau_meet = _first_meeting(tau, zeta, water_tau, water_zeta)
    return Trajectory(
        profile=prof,
        z_start=z_start,
        phi_c=float(phi_c),
        u_settle=float(u_settle),
        zeta=zeta,
        tau=tau,
        height=height,
        solid_nodes=solid_nodes,
        water_start=water_start,
        water_tau=water_tau,
        water_zeta=water_zeta,
        tau_full=tau_full,
        tau_front_meets_water=tau_meet,
        tau_water_at_surface=tau_ws,
        start_index=k0,
    )


def _first_meeting(
    f_tau: np.ndarray, f_zeta: np.ndarray, w_tau: np.ndarray, w_zeta: np.ndarray
) -> float:
    """First τ where the front's material height reaches the water's (inf if never).

    Both are piecewise linear; the front may jump (repeated τ nodes). The crossing is found
    on the merged nodes, with left limits where the front jumps.
    """
    t_end = min(float(f_tau[-1]), float(w_tau[-1]))
    nodes = np.unique(np.concatenate([f_tau, w_tau]))
    nodes = nodes[nodes <= t_end]
    if nodes.size == 0:
        return math.inf
    prev_t, prev_d = None, None
    for t in nodes:
        w = float(_piecewise(np.array([t]), w_tau, w_zeta)[0])
        d_left = _piecewise_left(t, f_tau, f_zeta) - w
        d_right = float(_piecewise(np.array([t]), f_tau, f_zeta)[0]) - w
        if prev_d is not None and d_left >= 0.0:
            return prev_t + (t - prev_t) * (-prev_d) / (d_left - prev_d)
        if d_left >= 0.0 or d_right >= 0.0:
            return float(t)
        prev_t, prev_d = float(t), d_right
    return math.inf

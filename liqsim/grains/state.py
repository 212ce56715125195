"""Grain state as a struct of arrays: mobile grains first, then the glued wall half-grains."""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field, fields

import numpy as np

from liqsim.grains.neighbors import empty_list


@dataclass
class GrainState:
    """Positions, velocities, accelerations and radii of all grains (SI units).

    Indices [0, n_mobile) are mobile; [n_mobile, n_total) are wall half-grains whose centres
    sit on z = 0 at x = wall_x0 + X(t) (mod width).
    """

    x: np.ndarray
    z: np.ndarray
    vx: np.ndarray
    vz: np.ndarray
    w: np.ndarray
    ax: np.ndarray
    az: np.ndarray
    aw: np.ndarray
    r: np.ndarray
    n_mobile: int
    width: float
    wall_x0: np.ndarray
    density: float
    disp_x: np.ndarray = field(default=None)  # type: ignore[assignment]
    disp_z: np.ndarray = field(default=None)  # type: ignore[assignment]
    x_ref: np.ndarray = field(default=None)  # type: ignore[assignment]
    z_ref: np.ndarray = field(default=None)  # type: ignore[assignment]
    start: np.ndarray = field(default=None)  # type: ignore[assignment]
    nbr: np.ndarray = field(default=None)  # type: ignore[assignment]
    xi: np.ndarray = field(default=None)  # type: ignore[assignment]
    wall_ref: float = 0.0

    def __post_init__(self):
        n = self.x.shape[0]
        for name in ("disp_x", "disp_z"):
            if getattr(self, name) is None:
                setattr(self, name, np.zeros(n))
        if self.x_ref is None:
            self.x_ref = self.x.copy()
        if self.z_ref is None:
            self.z_ref = self.z.copy()
        if self.start is None:
            self.start, self.nbr, self.xi = empty_list(self.n_mobile)
        # derived, per grain: mass, volume, inverse mass and inertia (zero for the wall)
        self.volume = 4.0 / 3.0 * math.pi * self.r**3
        self.mass = self.density * self.volume
        self.inv_m = np.zeros(n)
        self.inv_m[: self.n_mobile] = 1.0 / self.mass[: self.n_mobile]
        self.inv_inertia = np.zeros(n)
        self.inv_inertia[: self.n_mobile] = 1.0 / (
            0.4 * self.mass[: self.n_mobile] * self.r[: self.n_mobile] ** 2
        )

    def fingerprint(self) -> str:
        """A short hash of the grains' radii and positions and the layer's width.

        Two states with one fingerprint are one packing, bit for bit. A seed does not name
        its packing: another CPU's round-off (numba compiles for the host) or other code
        prepares another realisation under the same seed and packing cache key, so runs are
        paired as "the same packing" by this, not by their seed.
        """
        h = hashlib.sha256()
        h.update(np.asarray([self.n_mobile, self.width], dtype=np.float64).tobytes())
        for a in (self.r, self.x, self.z):
            h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
        return h.hexdigest()[:16]

    @property
    def n_total(self) -> int:
        return self.x.shape[0]

    @property
    def n_wall(self) -> int:
        return self.n_total - self.n_mobile

    @classmethod
    def new(cls, x, z, r, wall_x, wall_r, width, density) -> GrainState:
        """Grains at rest at (x, z) with radii r, on a wall of half-grains at wall_x."""
        xs = np.concatenate([np.mod(x, width), np.mod(wall_x, width)])
        zs = np.concatenate([z, np.zeros_like(wall_x)])
        rs = np.concatenate([r, wall_r])
        n = xs.shape[0]
        zeros = [np.zeros(n) for _ in range(6)]
        return cls(
            xs, zs, *zeros, rs, n_mobile=len(x), width=float(width),
            wall_x0=np.asarray(wall_x, dtype=float).copy(), density=float(density),
        )  # fmt: skip

    def to_dict(self) -> dict:
        """All state needed to continue exactly (for packings and checkpoints)."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        return out

    @classmethod
    def from_dict(cls, d: dict) -> GrainState:
        kw = {f.name: d[f.name] for f in fields(cls) if f.name in d}
        for k in ("n_mobile",):
            kw[k] = int(kw[k])
        for k in ("width", "density", "wall_ref"):
            if k in kw:
                kw[k] = float(kw[k])
        return cls(**kw)

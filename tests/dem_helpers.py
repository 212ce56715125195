"""Drive the DEM kernels directly (no spec, adjustable gravity) for verification tests."""

from __future__ import annotations

import numba
import numpy as np

from liqsim.grains.kernels import advance, forces_once
from liqsim.grains.neighbors import build_neighbor_list
from liqsim.grains.state import GrainState


class KernelRun:
    """A grain state plus contact parameters, stepped by liqsim.grains.kernels.advance."""

    def __init__(
        self,
        state: GrainState,
        dt,
        kn,
        kt=0.0,
        gamma=0.0,
        mu=0.0,
        gravity=0.0,
        mu_r=0.0,
        skin=1e-3,
        rho_f=0.0,
        water_level=0.0,
    ):
        self.s = state
        self.dt, self.kn, self.kt, self.gamma, self.mu = dt, kn, kt, gamma, mu
        self.mu_r = mu_r  # rolling friction (0: off)
        self.gravity, self.skin, self.rho_f, self.water_level = gravity, skin, rho_f, water_level
        self.t = 0.0
        n = state.n_total
        self.ext_fx = np.zeros(n)
        self.ext_fz = np.zeros(n)
        s = state
        s.start, s.nbr, s.xi = build_neighbor_list(
            s.x, s.z, s.r, s.n_mobile, s.width, skin, s.start, s.nbr, s.xi
        )
        self.fn = np.zeros(s.nbr.shape[0])
        self.ft = np.zeros(s.nbr.shape[0])
        fx, fz, tq = np.zeros(n), np.zeros(n), np.zeros(n)  # wall entries stay 0
        forces_once(
            s.x,
            s.z,
            s.vx,
            s.vz,
            s.w,
            s.r,
            s.inv_m,
            s.mass,
            s.volume,
            self.ext_fx,
            self.ext_fz,
            s.start,
            s.nbr,
            s.xi.copy(),
            self.fn,
            self.ft,
            s.n_mobile,
            s.width,
            kn,
            kt,
            gamma,
            0.0,  # no tangential dashpot
            mu,
            mu_r,
            0.0,
            gravity,
            rho_f,
            water_level,
            fx,
            fz,
            tq,
            numba.get_num_threads(),
        )
        s.ax[:] = fx * s.inv_m
        s.az[:] = fz * s.inv_m
        s.aw[:] = tq * s.inv_inertia
        self.max_overlap = 0.0

    def step(self, n, code=0, amplitude=0.0, omega=0.0):
        s = self.s
        out = advance(
            n,
            self.t,
            self.dt,
            s.x,
            s.z,
            s.vx,
            s.vz,
            s.w,
            s.ax,
            s.az,
            s.aw,
            s.r,
            s.inv_m,
            s.inv_inertia,
            s.mass,
            s.volume,
            self.ext_fx,
            self.ext_fz,
            s.wall_x0,
            s.start,
            s.nbr,
            s.xi,
            self.fn,
            self.ft,
            s.x_ref,
            s.z_ref,
            s.wall_ref,
            s.disp_x,
            s.disp_z,
            s.n_mobile,
            s.width,
            self.skin,
            self.kn,
            self.kt,
            self.gamma,
            0.0,  # no tangential dashpot
            self.mu,
            self.mu_r,
            self.gravity,
            self.rho_f,
            self.water_level,
            code,
            amplitude,
            omega,
            0.0,
            0.0,
            np.zeros(2),
            np.zeros(2),
            numba.get_num_threads(),
            np.inf,
        )
        _, self.t, s.start, s.nbr, s.xi, self.fn, self.ft, s.wall_ref, ov = out[:9]
        self.max_overlap = max(self.max_overlap, ov)
        return out


def pair(r1, r2, gap, v_approach, width=1.0, density=2640.0, z=0.5):
    """Two free grains on a horizontal line, closing at speed v_approach."""
    x = np.array([0.3, 0.3 + r1 + r2 + gap])
    st = GrainState.new(
        x, np.array([z, z]), np.array([r1, r2]), np.zeros(0), np.zeros(0), width, density
    )
    st.vx[0] = 0.5 * v_approach
    st.vx[1] = -0.5 * v_approach
    return st


def shaken_tiny_model(name: str, **contact):
    """The tests' tiny layer as a dry Model, its wall set to shake (sine, 1 mm, 10 Hz).

    `contact` overrides the tiny spec's contact keys; giving `damping` drops its
    `restitution` (the spec takes one or the other).
    """
    from conftest import tiny_spec_dict

    from liqsim.config.loading import build_spec
    from liqsim.model import Model
    from liqsim.preparation import load_or_prepare

    d = tiny_spec_dict(name=name)
    d["contact"] = {**d["contact"], **contact}
    if "damping" in contact:
        d["contact"].pop("restitution", None)
    spec = build_spec(d)
    state, _, _ = load_or_prepare(spec)
    model = Model(spec, state, mode="dry", water_level=0.0)
    ev = spec.shaking[0].model_copy(update={"waveform": "sine", "amplitude": 1e-3,
                                            "frequency": 10.0})  # fmt: skip
    model.set_event(ev)
    return model

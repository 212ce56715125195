"""P'/σ0 at the start of a dpp run: what the fluid fill leaves (docs/fidelity.md, known defect).

Builds the bench layer of a scene (its cached packing, prepared at the papers' stiffness),
softens the run's contacts, fills the fluid in as `liqsim run` does (`fill_fluid`), and
prints the row-mean P'/σ0 near the bottom, at mid-depth and near the top, and the grains'
mean vertical displacement during the fill; then the same after `--rest` seconds at rest.

    python scripts/fill_transient.py [--scene scene_b] [--softening 1e-2] [--rest 0.1]
"""

from __future__ import annotations

import argparse

import numpy as np

from liqsim.bench import prepared_state, scene_spec
from liqsim.config.schema import RestEvent
from liqsim.model import Model
from liqsim.preparation import fill_fluid
from liqsim.scales import GRAVITY


def pressure_ratios(model: Model, phi0: float, rho_s: float, rho_f: float) -> np.ndarray:
    """Row-mean P'/σ0 at the third node row, mid-depth and four rows below the top."""
    fl = model.fluid
    g = fl.grid
    p = fl.pressure.reshape(g.nz_nodes, g.nx).mean(axis=1)
    z = np.arange(p.size) * g.dz
    sigma0 = (1 - phi0) * (rho_s - rho_f) * GRAVITY * np.clip(model.water_level - z, 1e-9, None)
    r = p / sigma0
    return r[[2, p.size // 2, p.size - 4]]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="scene_b")
    ap.add_argument("--softening", type=float, default=1e-2)
    ap.add_argument("--rest", type=float, default=0.1)
    args = ap.parse_args(argv)
    spec = scene_spec(args.scene, "dpp", softening=args.softening)
    state = prepared_state(scene_spec(args.scene, "dpp"))
    model = Model(spec, state)
    n = state.n_mobile
    z0 = state.z[:n].copy()
    relax = fill_fluid(model, spec)
    phi0, rho_s, rho_f = model.phi0_fluid, spec.grains.density, spec.fluid.density
    r = pressure_ratios(model, phi0, rho_s, rho_f)
    dz = 1e6 * float(np.mean(state.z[:n] - z0))
    print(
        f"{args.scene}, softening {args.softening:g}: fill relaxation {relax:.3f} s, grains "
        f"moved {dz:+.2f} um; P'/sigma0 bottom {r[0]:.3f}, mid {r[1]:.3f}, top {r[2]:.3f}"
    )
    model.set_event(RestEvent(rest=args.rest))
    model.advance(int(round(args.rest / model.dt)))
    r = pressure_ratios(model, phi0, rho_s, rho_f)
    print(
        f"  after {args.rest:g} s at rest: P'/sigma0 bottom {r[0]:.3f}, mid {r[1]:.3f}, "
        f"top {r[2]:.3f}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

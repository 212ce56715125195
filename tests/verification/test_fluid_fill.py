"""The fluid fill leaves a softened dpp layer at rest: P' ≈ 0 at t = 0 (docs/fidelity.md).

A packing prepared at one stiffness (here k_n = 1e7 N/m) and run at softening 1e-2 must
compress its contacts about 100× more to carry its weight. Done coupled, that compression
is undrained and raises P' towards σ0 before any shaking (the defect found 2026-12-15:
P'/σ0 ≈ 1 on scene B). `fill_fluid` relaxes the layer drained and quenched first, then
couples the fluid. In the drained limit a column that creeps at u has P'/σ0 ≈ u/u_szC
(docs/physics.md §4), so the fill's stopping rule (rms u_z < 1% of u_szC) bounds P'/σ0 at
about 0.01; the tolerance here is twice that.

The 10 × 10 cm layer has about 90 grains; the module takes about 15 s.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import tiny_spec_dict

from liqsim.config import build_spec
from liqsim.config.schema import RestEvent
from liqsim.grains.state import GrainState
from liqsim.model import Model
from liqsim.preparation import (
    FILL_RELAX_TIME,
    creep_limit,
    fill_fluid,
    kinetic_energy_tolerance,
    load_or_prepare,
    quench_drained,
    settle,
)
from liqsim.scales import GRAVITY

TOLERANCE = 0.02  # |P'/σ0| at rest after the fill: twice the stopping rule's bound


def _spec(mode: str, softening: float):
    return build_spec(
        tiny_spec_dict(
            layer={"width": 0.1, "height": 0.1, "preparation": {"softening": 1.0}},
            contact={
                "kn": 1.0e7,
                "kt": 2.64e7,
                "restitution": 0.5,
                "friction": 0.5,
                "softening": softening,
            },
            fluid={"mode": mode, "permeability": 6.1e-11},
        )  # fmt: skip
    )


def _model(mode: str = "dpp", softening: float = 1e-2) -> Model:
    spec = _spec(mode, softening)
    state, _, _ = load_or_prepare(spec)  # one packing for every softening (cached)
    return Model(spec, state)


def _pressure_ratio(model: Model) -> np.ndarray:
    """Row-mean P'/σ0 at the grid's interior node rows (σ0 from the buoyant weight above)."""
    fl, spec = model.fluid, model.spec
    g = fl.grid
    p = fl.pressure.reshape(g.nz_nodes, g.nx).mean(axis=1)
    z = np.arange(p.size) * g.dz
    buoyant = (1 - model.phi0_fluid) * (spec.grains.density - spec.fluid.density) * GRAVITY
    sigma0 = buoyant * (model.water_level - z)
    rows = slice(1, -2)  # not the wall row, nor the top rows where σ0 → 0
    return p[rows] / sigma0[rows]


def test_fill_starts_softened_layer_at_rest():
    model = _model()
    fill_fluid(model, model.spec)
    ratio = _pressure_ratio(model)
    assert ratio.size >= 2
    assert np.abs(ratio).max() < TOLERANCE, ratio  # measured ≈ 5e-4 (2026-12-18)
    assert model.t == 0.0 and model.steps_done == 0  # the fill is not part of the run


def test_drained_stage_damps_the_column_to_rest():
    """The quench runs past its minimum and ends below the creep limit, not at max_time."""
    model = _model()
    model.set_event(RestEvent(rest=1.0))
    elapsed = quench_drained(model, model.spec, 5.0)
    n = model.state.n_mobile
    assert 2 * FILL_RELAX_TIME < elapsed < 1.0  # measured 0.17 s
    assert np.sqrt(np.mean(model.state.vz[:n] ** 2)) < creep_limit(model, model.spec)


def test_restarted_fluid_is_a_fresh_start_on_the_relaxed_packing():
    """`restart_fluid` leaves what a new Model built on the relaxed grains would have."""
    model = _model()
    model.set_event(RestEvent(rest=1.0))
    quench_drained(model, model.spec, 5.0)
    model.restart_fluid()
    state = GrainState.from_dict({k: np.copy(v) for k, v in model.state.to_dict().items()})
    fresh = Model(model.spec, state)
    for name in ("water_level", "phi0_fluid", "kappa0", "alpha", "update_interval"):
        assert getattr(model, name) == pytest.approx(getattr(fresh, name), rel=1e-12), name
    for name in ("permeability", "porosity", "pressure"):
        np.testing.assert_allclose(
            getattr(model.fluid, name), getattr(fresh.fluid, name), rtol=1e-12, atol=0
        )
    assert not model.fluid.pressure.any() and not model.ext_fz.any()
    assert not model.state.disp_z.any() and model._since_update == 0
    np.testing.assert_allclose(model.state.az, fresh.state.az, rtol=1e-9, atol=1e-9)


@pytest.fixture(scope="module")
def filled():
    model = _model()
    fill_fluid(model, model.spec)
    return model


def test_fill_stays_at_rest(filled):
    """No ringing left: the layer stays at P' ≈ 0 through 0.1 s at rest."""
    model = filled
    model.set_event(RestEvent(rest=1.0))
    steps = int(round(0.01 / model.dt))
    worst = 0.0
    for _ in range(10):
        model.advance(steps)
        worst = max(worst, float(np.abs(_pressure_ratio(model)).max()))
    assert worst < TOLERANCE
    n = model.state.n_mobile
    assert np.sqrt(np.mean(model.state.vz[:n] ** 2)) < creep_limit(model, model.spec)


def test_coupled_fill_alone_leaves_the_transient():
    """The defect the drained stage removes: relaxing coupled only, P' rises towards σ0."""
    model = _model()
    model.set_event(RestEvent(rest=1.0))
    tol = kinetic_energy_tolerance(model.spec, model.state.n_mobile)
    settle(model, tol, FILL_RELAX_TIME, 5.0)
    assert _pressure_ratio(model).max() > 0.3  # measured 0.45-0.66 (2026-12-18)


def test_fill_at_the_packings_own_stiffness():
    """At the stiffness the packing was made at, the fill leaves P' ≈ 0 as well."""
    model = _model(softening=1.0)
    fill_fluid(model, model.spec)
    assert np.abs(_pressure_ratio(model)).max() < TOLERANCE


def test_fill_in_hpp_reaches_rest():
    model = _model(mode="hpp")
    fill_fluid(model, model.spec)
    assert model.fluid is None
    assert model.kinetic_energy() < kinetic_energy_tolerance(model.spec, model.state.n_mobile)

"""Packing statistics against independent counts; preparation is deterministic for a seed."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import tiny_spec_dict

from liqsim.config import build_spec
from liqsim.grains.deposition import (
    PROTOCOL_VERSION,
    contacts_per_grain,
    interior_porosity,
    packing_statistics,
)
from liqsim.model import Model
from liqsim.preparation import deposition_spec, packing_key, preparation_spec, prepare_packing


def slab_volume_numpy(zc, r, z1, z2):
    """Sphere volume between two planes by numerical quadrature of π ρ(z)² (independent)."""
    zs = np.linspace(max(z1, zc - r), min(z2, zc + r), 2001)
    if zs[-1] <= zs[0]:
        return 0.0
    return float(np.trapezoid(math.pi * np.clip(r * r - (zs - zc) ** 2, 0, None), zs))


def pair_contacts(x, z, r, n_mobile, width):
    """Contacts per mobile grain from geometric overlap of every pair (O(N²), independent)."""
    dx = x[:, None] - x[None, :]
    dx -= width * np.round(dx / width)
    d = np.hypot(dx, z[:, None] - z[None, :])
    touch = d < r[:, None] + r[None, :]
    np.fill_diagonal(touch, False)
    touch[n_mobile:, n_mobile:] = False  # wall grains do not count among themselves
    return touch[:n_mobile].sum(axis=1)


_TINY_CONTACT = tiny_spec_dict()["contact"]
# the shipped deposition friction (the tiny specs default to the run's, 0.5)
LAYER = {"width": 0.1, "height": 0.12, "preparation": {"deposition_friction": 0.1}}


@pytest.fixture(scope="module")
def prepared():
    """A 0.1 m × 0.12 m soft layer (interior of two sub-layers), prepared twice."""
    spec = build_spec(tiny_spec_dict(layer=LAYER, fluid={"mode": "dry"}))
    return spec, prepare_packing(spec), prepare_packing(spec)


def test_preparation_is_deterministic_for_a_seed(prepared):
    _, (s1, info1), (s2, info2) = prepared
    for name in ("x", "z", "vx", "vz", "w", "r", "wall_x0"):
        np.testing.assert_array_equal(getattr(s1, name), getattr(s2, name))
    assert info1["phi0_sublayers"] == info2["phi0_sublayers"]
    other = build_spec(tiny_spec_dict(layer=LAYER, fluid={"mode": "dry"}, seed=2))
    s3, _ = prepare_packing(other)
    assert s3.x.shape != s1.x.shape or not np.array_equal(s3.x, s1.x)
    # the fingerprint names the packing: equal for the two preparations, not for the seed
    assert s1.fingerprint() == s2.fingerprint() != s3.fingerprint()


def test_the_fingerprint_changes_with_one_grain_and_survives_a_round_trip(prepared, tmp_path):
    """One ulp on one grain's height is another packing; a written and read packing is not."""
    from liqsim.grains.state import GrainState
    from liqsim.output.packing_io import read_packing, write_packing

    _, (state, info), _ = prepared
    write_packing(tmp_path / "p.h5", state, info)
    again, _ = read_packing(tmp_path / "p.h5")
    assert again.fingerprint() == state.fingerprint()
    moved = GrainState.from_dict(state.to_dict())
    moved.z = moved.z.copy()
    moved.z[7] = np.nextafter(moved.z[7], np.inf)
    assert moved.fingerprint() != state.fingerprint()
    assert len(state.fingerprint()) == 16 and int(state.fingerprint(), 16) >= 0


def test_reported_statistics_match_independent_counts(prepared):
    spec, (state, info), _ = prepared
    n, d = state.n_mobile, spec.grains.diameter.mean
    # coordination: geometric overlaps of all pairs at rest versus the F_n > 0 contacts
    count = pair_contacts(state.x, state.z, state.r, n, state.width)
    assert info["coordination"] == pytest.approx(count.mean(), abs=0.5 / n)
    assert info["rattler_fraction"] == pytest.approx(np.mean(count < 2), abs=1.01 / n)
    assert info["coordination"] > 2.5  # a packing at rest carries its weight
    # interior porosity: sub-layers 2 d thick, without two at the wall and two at the surface
    bh = 2.0 * d
    top = int(info["surface_height"] // bh)
    phis = []
    for b in range(2, top - 1):
        solid = sum(
            slab_volume_numpy(state.z[i], state.r[i], b * bh, (b + 1) * bh)
            for i in range(state.n_total)
        )
        phis.append(1.0 - solid / (state.width * d * bh))
    assert len(phis) == len(info["phi0_sublayers"]) >= 2
    np.testing.assert_allclose(info["phi0_sublayers"], phis, atol=1e-6)
    assert info["phi0_interior_mean"] == pytest.approx(np.mean(phis), abs=1e-6)
    assert info["phi0_interior_min"] == pytest.approx(min(phis), abs=1e-6)
    assert info["phi0_interior_max"] == pytest.approx(max(phis), abs=1e-6)
    # the preparation shakes at Γ = Aω²/g = 0.042 and nothing stronger
    assert info["prep_gamma_max"] == pytest.approx(spec.layer.preparation.gamma, rel=1e-12)
    assert info["protocol_version"] == PROTOCOL_VERSION


def test_a_softened_run_can_start_from_the_stiffer_packing(prepared):
    """`layer.preparation.softening` prepares at that softening, whatever the run's."""
    spec, (state, info), _ = prepared
    layer = {**LAYER, "preparation": {**LAYER["preparation"], "softening": 1.0}}
    soft = build_spec(
        tiny_spec_dict(
            layer=layer, fluid={"mode": "dry"}, contact={**_TINY_CONTACT, "softening": 0.2}
        )
    )
    assert packing_key(soft) == packing_key(spec)  # one cached packing for both
    plain_soft = build_spec(
        tiny_spec_dict(
            layer=LAYER, fluid={"mode": "dry"}, contact={**_TINY_CONTACT, "softening": 0.2}
        )
    )
    assert packing_key(plain_soft) != packing_key(spec)  # without it: its own packing
    again, again_info = prepare_packing(soft)
    for name in ("x", "z", "vx", "vz", "w", "r", "wall_x0"):
        np.testing.assert_array_equal(getattr(again, name), getattr(state, name))
    assert again_info["phi0_sublayers"] == info["phi0_sublayers"]
    # an explicit time step chosen for the soft run gives way to dt_factor for the preparation
    timed = build_spec(
        tiny_spec_dict(
            layer=layer,
            fluid={"mode": "dry"},
            contact={**_TINY_CONTACT, "softening": 0.2},
            time={"dt": 2e-5},
        )
    )
    prep = preparation_spec(timed)
    assert prep.time.dt is None and prep.contact.softening == 1.0
    assert prep.layer.preparation.softening is None
    assert packing_key(timed) == packing_key(spec)
    # the time-step factor likewise: a run at dt_factor 0.2 shares the packing made at 0.1
    layer_dt = {**LAYER, "preparation": {**LAYER["preparation"], "dt_factor": 0.1}}
    coarse = build_spec(
        tiny_spec_dict(layer=layer_dt, fluid={"mode": "dry"}, time={"dt_factor": 0.2})
    )
    assert preparation_spec(coarse).time.dt_factor == 0.1
    assert packing_key(coarse) == packing_key(spec)
    assert packing_key(build_spec(tiny_spec_dict(layer=LAYER, time={"dt_factor": 0.2}))) != (
        packing_key(spec)
    )


def test_initial_lattice_row_pitch():
    """Rows sit `row_pitch` largest diameters apart; columns never overlap."""
    from liqsim.config.derived import grain_sizes
    from liqsim.grains.placement import initial_placement

    spec = build_spec(tiny_spec_dict())
    sizes = grain_sizes(spec.grains.diameter)
    dmax = spec.grains.diameter.max
    for pitch in (1.05, 3.0):
        x, z, r, n_row = initial_placement(0.1, sizes, 60, np.random.default_rng(1), pitch)
        rows = np.unique(np.round(z, 12))
        assert len(rows) == n_row
        np.testing.assert_allclose(np.diff(rows), pitch * dmax, rtol=1e-12)
        assert np.all(r <= 0.5 * dmax)


def test_no_shaking_means_no_gamma():
    spec = build_spec(
        tiny_spec_dict(
            layer={"width": 0.1, "height": 0.06, "preparation": {"shake_time": 0.0}},
            fluid={"mode": "dry"},
        )
    )
    _, info = prepare_packing(spec)
    assert info["prep_gamma_max"] == 0.0
    assert info["phi0_sublayers"] == []  # three sub-layers: no interior
    assert math.isnan(info["phi0_interior_mean"])


def test_contacts_per_grain_counts_both_ends_and_the_wall():
    # half list: 0-1, 0-2 (wall grain), 1-2 (wall grain, open), 1-3 (mobile), F_n of each
    start = np.array([0, 2, 4, 4])
    nbr = np.array([1, 4, 4, 2])
    fn = np.array([1.0, 2.0, 0.0, 3.0])
    count = contacts_per_grain(start, nbr, fn, 3)
    np.testing.assert_array_equal(count, [2, 2, 1])


def test_interior_leaves_out_wall_and_surface_sublayers():
    # a column of touching grains of d = 0.01 stacked up to z = 0.125 (surface in bin 6)
    d = 0.01
    z = np.concatenate([0.005 + d * np.arange(12), [0.0]])
    x = np.full(13, 0.005)
    r = np.full(13, 0.5 * d)
    phi = interior_porosity(x, z, r, 12, 0.01, d, 0.121, 2 * d)
    assert phi.shape == (3,)  # bins 2, 3, 4 of 0..6: two at the wall, 5 and 6 at the surface
    np.testing.assert_allclose(phi, 1.0 - 2.0 * (math.pi * d**3 / 6) / (0.01 * d * 2 * d))


def test_packing_key_names_the_protocol(monkeypatch):
    import liqsim.preparation as packing

    spec = build_spec(tiny_spec_dict())
    key = packing_key(spec)
    layer = {"width": 0.1, "height": 0.06, "preparation": {"deposition_friction": 0.2}}
    assert packing_key(build_spec(tiny_spec_dict(layer=layer))) != key
    # the initial lattice's row pitch: the default keeps the keys of older packings
    pitch = {"width": 0.1, "height": 0.06, "preparation": {"row_pitch": 1.05}}
    assert packing_key(build_spec(tiny_spec_dict(layer=pitch))) == key
    pitch["preparation"]["row_pitch"] = 2.0
    assert packing_key(build_spec(tiny_spec_dict(layer=pitch))) != key
    monkeypatch.setattr(packing, "PROTOCOL_VERSION", PROTOCOL_VERSION + 1)
    assert packing_key(spec) != key  # a new protocol never reuses an old packing


def test_deposition_contact_law():
    spec = build_spec({"name": "a", "contact": {"kn": 1e8, "friction": 0.5}})
    dep = deposition_spec(spec)
    m = Model(dep, *_one_grain(spec), mode="dry", water_level=0.0)
    assert m.kn == pytest.approx(spec.layer.preparation.deposition_kn)
    assert m.mu == spec.layer.preparation.deposition_friction
    soft = build_spec({"name": "b", "contact": {"kn": 1e5}})  # already softer: kept
    assert Model(deposition_spec(soft), *_one_grain(soft), mode="dry", water_level=0.0).kn == 1e5


def _one_grain(spec):
    from liqsim.grains.state import GrainState

    state = GrainState.new(
        np.array([0.05]), np.array([0.02]), np.array([0.005]),
        np.array([0.005 + 0.01 * k for k in range(10)]), np.full(10, 0.005), 0.1,
        spec.grains.density,
    )  # fmt: skip
    return (state,)


def test_statistics_of_an_empty_interior_are_nan():
    out = packing_statistics(np.zeros(0), np.array([2, 3, 1]), 0.0)
    assert math.isnan(out["phi0_interior_mean"]) and out["phi0_sublayers"] == []
    assert out["coordination"] == pytest.approx(2.0)
    assert out["rattler_fraction"] == pytest.approx(1 / 3)

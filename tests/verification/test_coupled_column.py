"""Coupled dpp column compacting at Γ = 0.25: the drained relation and terminal settling.

A 20 cm wide, 10 cm high column (soft contacts, k_n = 1e5 N/m) shaken at Γ = 0.25
(A = 0.431 mm, 12 Hz, the 2020 paper's small amplitude), κ0 = 6.1e-11 m², De ≈ 8e-4.
docs/physics.md §4: in the drained limit the grains settle at u_sz = (κ0/η) ∂P'/∂z, and where
the layer is liquefied (P' ≈ σ0) at the terminal velocity u_szC.
"""

from __future__ import annotations

import math

import pytest
import xarray as xr
from conftest import tiny_spec_dict

from liqsim.config import build_spec
from liqsim.simulation import run

GAMMA, A = 0.25, 4.31e-4


def _run_column(folder, seed: int):
    freq = math.sqrt(GAMMA * 9.81 / A) / (2 * math.pi)
    path = folder / f"column_{seed}.nc"
    spec = build_spec({**tiny_spec_dict(
        layer={"width": 0.2, "height": 0.1, "preparation": {"gamma": 0.12}},
        fluid={"mode": "dpp", "permeability": 6.1e-11},
        shaking=[{"waveform": "one_minus_cos", "amplitude": A, "frequency": freq,
                  "duration": 3.0}],
        output={"path": str(path), "interval": 0.01},
    ), "seed": seed})  # fmt: skip
    return xr.open_dataset(run(spec, quiet=True))


@pytest.fixture(scope="module")
def column(tmp_path_factory):
    return _run_column(tmp_path_factory.mktemp("dpp"), 1)


@pytest.fixture(scope="module")
def columns(column, tmp_path_factory):
    """Three realizations (seeds 1-3): whether ~200 grains reach P' ≈ σ0 within 3 s is a
    matter of the realization (seed 1's packing peaks at P'/σ0 = 0.89 or 0.9 with the last
    bits of the contact arithmetic; seeds 2-4 reach 0.98-1.01, measured 2026-12-15)."""
    folder = tmp_path_factory.mktemp("dpp_seeds")
    return [column, _run_column(folder, 2), _run_column(folder, 3)]


def _interior(ds):
    """Sub-layers fully inside the layer, above the lowest one (wall structure)."""
    H = ds.attrs["layer_height"]
    half = 0.5 * float(ds.z[1] - ds.z[0])
    return ((ds.z > ds.z[0]) & (ds.z + half < H)).values


def test_drained_relation(column):
    ds = column
    k0, eta = ds.attrs["kappa0"], 1e-3
    inside = _interior(ds)
    assert inside.sum() >= 3
    # 0.3 s running means (the papers' smoothing), after the first half second of shaking
    w = ds.rolling(time=30, center=True).mean().sel(time=slice(0.5, 2.85))
    u = w.u_sz.values[:, inside].ravel()
    predicted = (k0 / eta * w.pressure_gradient).values[:, inside].ravel()
    slope = float((u * predicted).sum() / (predicted * predicted).sum())
    print(f"drained relation: slope {slope:.3f}")
    assert slope == pytest.approx(1.0, abs=0.10)
    # the same with the grid's own face permeability (mass conservation, no κ0 assumption)
    drained = w.drained_velocity.values[:, inside].ravel()
    ratio = float(u.sum() / drained.sum())
    print(f"u_sz / <κ ∂P'/∂z>/η: {ratio:.3f}")
    assert ratio == pytest.approx(1.0, abs=0.15)


def test_liquefied_zone_settles_at_terminal_velocity(columns):
    # liquefied: P' ≈ σ0, i.e. the 0.3 s running mean of P'/σ0 within 10% of 1, point by
    # point in (time, depth); there the grains should settle at u_terminal. Pooled over
    # three realizations, of which at least two must liquefy.
    settling, count, liquefying = 0.0, 0, 0
    for ds in columns:
        ut = ds.attrs["u_terminal"]
        w = ds.rolling(time=30, center=True).mean()
        ratio = (w.pressure / ds.sigma0).values
        liquefied = (ratio >= 0.9) & _interior(ds)[None, :]
        n = int(liquefied.sum())
        if n:
            settling += float(-w.u_sz.values[liquefied].sum()) / ut
        count += n
        liquefying += n >= 100
        print(f"seed {ds.attrs.get('seed')}: {n} liquefied samples")
    assert liquefying >= 2, "fewer than two of three columns liquefied"
    print(f"liquefied samples {count}, settling / u_terminal {settling / count:.3f}")
    assert settling / count == pytest.approx(1.0, rel=0.15)


def test_pressures_bounded_and_attributes(column):
    ds = column
    # P' never far above the lithostatic excess σ0 (the most the skeleton can shed)
    assert float(ds.pressure.max()) < 1.5 * float(ds.sigma0.max())
    # references from the material constants written out and the packing as the file's
    # porosity field and surface show it (not the engine's φ0 and H attributes):
    # u_szC = κ0 (1 − φ0)(ρs − ρf) g / η, De = H w β η φ0 f / κ0 with w = 20 d (docs/physics.md)
    inside = _interior(ds)
    phi0 = float(ds.porosity.isel(time=0).values[inside].mean())
    height = float(ds.surface_height.isel(time=0))
    assert height == pytest.approx(0.1, abs=0.01)
    f = math.sqrt(GAMMA * 9.81 / A) / (2 * math.pi)  # 12.0 Hz
    a = ds.attrs
    assert a["kappa0"] == pytest.approx(6.1e-11, rel=1e-12)
    u_terminal = 6.1e-11 * (1 - phi0) * (2640.0 - 1000.0) * 9.81 / 1.0e-3
    assert a["u_terminal"] == pytest.approx(u_terminal, rel=0.02)
    deborah = height * 20 * 0.01 * 4.5e-10 * 1.0e-3 * phi0 * f / 6.1e-11
    assert a["deborah"] == pytest.approx(deborah, rel=0.03)
    assert a["deborah"] < 1e-2  # drained
    assert a["completed"] == 1

"""Settled layer and shaken column: static stress, rigid motion below Γc, compaction above."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import tiny_spec_dict

from liqsim.config import build_spec
from liqsim.simulation import run

A = 4.31e-3  # the papers' larger amplitude (m)


def _freq(gamma: float) -> float:
    return math.sqrt(gamma * 9.81 / A) / (2 * math.pi)


def test_static_contact_stress_follows_sigma0(tmp_path):
    # hpp, no shaking: the vertical contact stress across each sub-layer is the buoyant
    # weight above it, σ0(z) = (1 − φ)(ρ_s − ρ_f) g (H − z)
    spec = build_spec(tiny_spec_dict(
        layer={"width": 0.2, "height": 0.1},
        shaking=[{"rest": 0.1}],
        output={"path": str(tmp_path / "static.nc"), "interval": 0.05},
    ))  # fmt: skip
    ds = xr.open_dataset(run(spec, quiet=True))
    H = ds.attrs["layer_height"]
    last = ds.isel(time=-1)
    interior = (ds.z > ds.z[0]) & (ds.z < H - 2 * 0.01)  # away from wall and rough top
    assert int(interior.sum()) >= 2
    measured = last.normal_stress.where(interior, drop=True).values
    expected = ds.sigma0.where(interior, drop=True).values
    np.testing.assert_allclose(measured, expected, rtol=0.10)


# Below the compaction threshold. The papers' hpp threshold is Γc ≈ μ_a (ρs − ρf)/ρs ≈ 0.155;
# in these small soft-contact packings (pre-shaken dry at Γ = 0.12) compaction sets in
# between Γ = 0.06 and 0.1 (Γ = 0.08: 0 to 0.17%, Γ = 0.1: 0 to 0.6% over seeds 1-3; see
# docs/verification.md), so the rigid case is tested at Γ = 0.06, the low end of scene A.
GAMMA_BELOW = 0.06
GAMMA_ABOVE = 0.25


def _shake(path, gamma, seed):
    spec = build_spec(tiny_spec_dict(
        seed=seed,
        layer={"width": 0.1, "height": 0.06, "preparation": {"gamma": 0.12}},
        shaking=[{"waveform": "one_minus_cos", "amplitude": A, "frequency": _freq(gamma),
                  "duration": 3.0}],
        output={"path": str(path), "interval": 0.005},
    ))  # fmt: skip
    return xr.open_dataset(run(spec, quiet=True))


@pytest.fixture(scope="module")
def shaken(tmp_path_factory):
    """hpp runs of a narrow column: Γ below threshold for three seeds, Γ = 0.25 for one."""
    d = tmp_path_factory.mktemp("shake")
    below = [_shake(d / f"below{seed}.nc", GAMMA_BELOW, seed) for seed in (1, 2, 3)]
    return {"below": below, "above": _shake(d / "above.nc", GAMMA_ABOVE, 1)}


def _compaction(ds) -> float:
    return float(ds.settlement[-1] / ds.attrs["layer_height"])


def _shear_ratio(ds) -> float:
    """rms over time of (u_sx(top filled sub-layer) − u_sx(bottom)) / PGV."""
    filled = (ds.grain_count.isel(time=0) > 0).values
    top = int(np.flatnonzero(filled)[-1])
    du = ds.u_sx.isel(z=top) - ds.u_sx.isel(z=0)
    freq = yaml.safe_load(ds.attrs["config"])["shaking"][0]["frequency"]
    return float(np.sqrt((du**2).mean()) / (A * 2 * math.pi * freq))


def test_below_threshold_layer_moves_rigidly(shaken):
    for ds in shaken["below"]:
        print(f"Γ={GAMMA_BELOW}: compaction {_compaction(ds):.2e}, "
              f"shear ratio {_shear_ratio(ds):.3f}")  # fmt: skip
        assert abs(_compaction(ds)) < 1e-3
        assert _shear_ratio(ds) < 0.05


def test_above_threshold_layer_shears_and_compacts(shaken):
    ds = shaken["above"]
    print(f"Γ={GAMMA_ABOVE}: compaction {_compaction(ds):.2e}, shear ratio {_shear_ratio(ds):.3f}")
    assert _compaction(ds) > 3e-3
    assert _shear_ratio(ds) > 2 * max(_shear_ratio(b) for b in shaken["below"])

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


# The papers' threshold (docs/physics.md §5 A, scene A): the layer stays rigid - relative
# compaction Δ⟨φ⟩/φ0 below 1 % and no shear across it - at Γ ≤ 0.10, and compacts at
# Γ ≥ 0.20. The tests bracket it there, on a 20 cm wide column (measured over 3 s, seeds 1
# and 2: Δ⟨φ⟩/φ0 = 0.87 % and 0.02 %, shear ratio 0.022 and 0.001 at Γ = 0.10; at Γ = 0.20
# see the test below). The rigid side holds with little margin: these soft-contact packings
# (pre-shaken dry at Γ = 0.12, φ0 ≈ 0.45, looser than the papers' 0.434) start to compact
# between Γ = 0.06 and 0.1 (docs/verification.md).
GAMMA_RIGID = 0.10
GAMMA_COMPACTS = 0.20
RIGID_COMPACTION = 0.01  # Δ⟨φ⟩/φ0, the papers' "no compaction" bound
WIDTH = 0.2


def _shake(path, gamma, seed):
    spec = build_spec(tiny_spec_dict(
        seed=seed,
        layer={"width": WIDTH, "height": 0.06, "preparation": {"gamma": 0.12}},
        shaking=[{"waveform": "one_minus_cos", "amplitude": A, "frequency": _freq(gamma),
                  "duration": 3.0}],
        output={"path": str(path), "interval": 0.005},
    ))  # fmt: skip
    return xr.open_dataset(run(spec, quiet=True))


@pytest.fixture(scope="module")
def shaken(tmp_path_factory):
    """hpp runs of a 20 cm x 6 cm column: Γ = 0.10 for two seeds, Γ = 0.20 for three."""
    d = tmp_path_factory.mktemp("shake")
    rigid = [_shake(d / f"rigid{seed}.nc", GAMMA_RIGID, seed) for seed in (1, 2)]
    compacts = [_shake(d / f"compacts{seed}.nc", GAMMA_COMPACTS, seed) for seed in (1, 2, 3)]
    return {"rigid": rigid, "compacts": compacts}


def _compaction(ds) -> float:
    """Relative compaction Δ⟨φ⟩/φ0 over the run, from the layer's mean porosity."""
    phi = ds.mean_porosity.values
    return float((phi[0] - phi[-1]) / phi[0])


def _shear_ratio(ds) -> float:
    """rms over time of (u_sx(top filled sub-layer) − u_sx(bottom)) / PGV."""
    filled = (ds.grain_count.isel(time=0) > 0).values
    top = int(np.flatnonzero(filled)[-1])
    du = ds.u_sx.isel(z=top) - ds.u_sx.isel(z=0)
    freq = yaml.safe_load(ds.attrs["config"])["shaking"][0]["frequency"]
    return float(np.sqrt((du**2).mean()) / (A * 2 * math.pi * freq))


@pytest.mark.xfail(
    strict=False,
    reason="not true for every realisation of this small column: its loose (φ0 ≈ 0.45, "
    "protocol-1) soft packings compact 0.02-1.35 % at Γ = 0.10 depending on seed and thread "
    "count (1.35 % measured in a clean-clone CI run, 0.87 % before). On the papers' dense "
    "packings (φ0 0.434) the full-width scene A layer is rigid at Γ ≤ 0.10 on every seed "
    "(0.03 % at the papers' stiffness, docs/reproduction/scene_a.md), a run too long for "
    "the tests, and on those packings it also compacts under 1 % at Γ = 0.20 (issue 11's "
    "open rows), so they could not serve the next test",
)
def test_layer_is_rigid_at_the_papers_threshold(shaken):
    for ds in shaken["rigid"]:
        print(f"Γ={GAMMA_RIGID}: compaction {_compaction(ds):.2e}, "
              f"shear ratio {_shear_ratio(ds):.3f}")  # fmt: skip
    assert all(abs(_compaction(ds)) < RIGID_COMPACTION for ds in shaken["rigid"])
    assert all(_shear_ratio(ds) < 0.05 for ds in shaken["rigid"])


def test_layer_shears_and_compacts_above_the_threshold(shaken):
    # One realisation says little: over seeds 1-8 (2026-12-24, one thread) this column
    # compacts by 0.45-4.5 % at Γ = 0.20 (mean 2.7 %; 0.34-4.5 %, mean 2.5 %, before that
    # day's tangential-spring fix), while its shear ratio stays 0.11-0.36 against 0.002-0.010
    # at Γ = 0.10. So the papers' criterion is asserted on the mean over three seeds, and the
    # shear on every one.
    rigid_shear = max(_shear_ratio(b) for b in shaken["rigid"])
    for ds in shaken["compacts"]:
        print(f"Γ={GAMMA_COMPACTS}: compaction {_compaction(ds):.2e}, "
              f"shear ratio {_shear_ratio(ds):.3f}")  # fmt: skip
        assert _shear_ratio(ds) > 2 * rigid_shear
    mean = float(np.mean([_compaction(ds) for ds in shaken["compacts"]]))
    assert mean > RIGID_COMPACTION  # the papers' criterion

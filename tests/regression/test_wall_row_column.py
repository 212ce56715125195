"""A dpp column shaken at the large amplitude liquefies like the small-amplitude one (slow).

docs/physics.md §5 A: at fixed Γ the dpp response does not depend on A and f. A 0.1 m wide,
0.3 m high column (soft contacts k_n = 1e5 N/m as configs/front_demo_dpp.yaml,
κ0 = 6.1e-11 m²) at Γ = 0.25 with A = 4.31 mm, f ≈ 3.8 Hz: within 2 s of shaking the
0.3 s running mean of P'/σ0 at mid-depth reaches 0.9, and where it is ≥ 0.9 the grains
settle at u_terminal (docs/coupling.md, "The bottom fluid row"; scripts/wall_row_column.py
runs both amplitudes for 6 s). About 40 s on two idle cores.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from conftest import tiny_spec_dict

from liqsim.config import build_spec
from liqsim.simulation import run

GAMMA, A = 0.25, 4.31e-3


@pytest.mark.slow
def test_large_amplitude_column_liquefies(tmp_path):
    freq = math.sqrt(GAMMA * 9.81 / A) / (2 * math.pi)
    spec = build_spec(tiny_spec_dict(
        layer={"width": 0.1, "height": 0.3, "preparation": {"gamma": 0.12}},
        fluid={"mode": "dpp", "permeability": 6.1e-11},
        shaking=[{"waveform": "one_minus_cos", "amplitude": A, "frequency": freq,
                  "duration": 2.0}],
        output={"path": str(tmp_path / "column.nc"), "interval": 0.01},
    ))  # fmt: skip
    ds = xr.open_dataset(run(spec, quiet=True))
    height = ds.attrs["layer_height"]
    assert height > 0.28  # tall enough for a front
    w = ds.rolling(time=30, center=True).mean()
    ratio = (w.pressure / ds.sigma0).values
    mid = int(np.argmin(np.abs(ds.z.values - 0.5 * height)))
    print(f"max mid-depth P'/σ0 {np.nanmax(ratio[:, mid]):.3f}")
    assert np.nanmax(ratio[:, mid]) >= 0.9
    inside = ((ds.z > ds.z[0]) & (ds.z + 0.5 * float(ds.z[1] - ds.z[0]) < height)).values
    liquefied = (ratio >= 0.9) & inside[None, :]
    assert liquefied.sum() >= 100
    settling = float(-w.u_sz.values[liquefied].mean())
    print(f"settling / u_terminal {settling / ds.attrs['u_terminal']:.3f}")
    assert settling == pytest.approx(ds.attrs["u_terminal"], rel=0.15)

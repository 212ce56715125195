"""A softened layer's shear resonance is no lower than liqsim's estimate (docs/fidelity.md).

Softer contacts slow the shear waves (c_s ∝ sqrt(k_n)), so the layer's fundamental
f0 = c_s/(4H) falls with the softening, and a layer shaken near it moves more at the top
than at the wall. `liqsim.scales.shear_resonance` estimates f0 (G = 0.108 k_n/d̄, inferred
from scene A's rigid runs); `fidelity: fast` and `liqsim validate` rely on it to keep
f0 ≥ 5 f. A guard may only err towards stiff: the real layer must resonate at or above
the estimate. A lossless uniform shear beam fixed at its base moves 1/cos(π f z/(2 f0 H))
times the base at height z; the column here (k_n = 1e5 N/m, 10 × 30 cm, ~300 grains,
shaken gently at Γ = 0.02 so that nothing slides) must therefore amplify no more than that
at f = f0/2, and still amplify measurably (the resonance is real), and move with the wall
at f = 0.15 f0. Measured when written: top sub-layer 1.11 times the wall at f0/2 (the beam
gives 1.32 at that height: the real f0 is ~1.5 times the estimate here, ~1.16 times on scene
B's column at 1e-2, equal on scene A by construction), 1.01 at 0.15 f0. About 20 s.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import tiny_spec_dict

from liqsim.analysis.record import open_result, record_from_dataset
from liqsim.config import build_spec
from liqsim.config.derived import layer_resonance
from liqsim.simulation import run

HEIGHT = 0.3
GAMMA = 0.02  # gentle: the column stays rigid, no contact slides
FIT_WINDOW = 0.5  # s, the last part of the 1 s of shaking (the start-up transient decays)


def _spec(path, frequency=None):
    layer = {"width": 0.1, "height": HEIGHT, "preparation": {"deposition_friction": 0.1}}
    data = tiny_spec_dict(layer=layer, output={"path": str(path), "interval": 0.002})
    if frequency is not None:
        amplitude = GAMMA * 9.81 / (2 * math.pi * frequency) ** 2
        data["shaking"] = [{"waveform": "sine", "amplitude": amplitude,
                            "frequency": frequency, "duration": 1.0}]  # fmt: skip
    return build_spec(data)


def _amplitude(t, y, omega):
    """Least-squares amplitude of y at angular frequency omega (with an offset)."""
    basis = np.column_stack([np.sin(omega * t), np.cos(omega * t), np.ones_like(t)])
    c, *_ = np.linalg.lstsq(basis, y, rcond=None)
    return float(np.hypot(c[0], c[1]))


def _profile(path, frequency):
    """(z, amplitude of the sub-layer mean u_sx over the wall's) below the top sub-layer."""
    rec = record_from_dataset(open_result(path))
    t, omega = rec.time, 2 * math.pi * frequency
    window = t >= t[-1] - FIT_WINDOW
    wall = _amplitude(t[window], np.gradient(rec.wall_x, t)[window], omega)
    top = np.nanmin(rec.surface_height[window])
    out = []
    for j, z in enumerate(rec.z):
        y = rec.u_sx[window, j]
        if z + rec.dz <= top and np.all(np.isfinite(y)):
            out.append((float(z), _amplitude(t[window], y, omega) / wall))
    return np.array(out)


@pytest.fixture(scope="module")
def shaken(tmp_path_factory):
    d = tmp_path_factory.mktemp("resonance")
    f0 = layer_resonance(_spec(d / "none.nc"))
    out = {"f0": f0}
    for ratio in (0.5, 0.15):
        path = d / f"f{ratio}.nc"
        out[ratio] = _profile(run(_spec(path, ratio * f0), quiet=True), ratio * f0)
    return out


def test_the_estimate_is_scene_a_s_shear_speed():
    # c_s = 850 m/s at the papers' k_n = 1e8 N/m; the tiny column's k_n is 1e-3 of it
    f0 = layer_resonance(_spec("unused.nc"))
    assert f0 == pytest.approx(850.0 * math.sqrt(1e-3) / (4 * HEIGHT), rel=0.01)


def test_the_column_amplifies_at_half_the_estimate_but_no_more_than_the_beam(shaken):
    prof = shaken[0.5]
    z_top, a_top = prof[-1]
    beam = 1.0 / math.cos(0.5 * math.pi * 0.5 * z_top / HEIGHT)
    assert abs(prof[0, 1] - 1.0) < 0.03  # the lowest sub-layer moves with the wall
    assert a_top > 1.05  # a resonance below the shaking's tenfold: it shows
    assert a_top <= beam + 0.02  # the real f0 is at or above the estimate
    assert np.all(np.diff(prof[:, 1]) > -0.02)  # amplification grows upwards


def test_the_column_moves_with_the_wall_far_below_resonance(shaken):
    assert np.all(np.abs(shaken[0.15][:, 1] - 1.0) < 0.03)

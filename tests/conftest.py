"""Shared fixtures: an isolated packing cache and small specs for fast physics runs."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))


@pytest.fixture(autouse=True, scope="session")
def _packing_cache(tmp_path_factory):
    """Packings prepared by tests go to a temporary cache, not the user's home."""
    mp = pytest.MonkeyPatch()
    mp.setenv("LIQSIM_CACHE", str(tmp_path_factory.mktemp("liqsim-cache")))
    yield
    mp.undo()


def tiny_spec_dict(**overrides) -> dict:
    """The issue's tiny scene: 10 cm wide, 6 cm high, soft contacts (k_n = 1e5 N/m).

    Unless an override says otherwise, the grains sediment at the run's friction
    (`deposition_friction: 0.5`): the loose packing the physics tests were written for,
    which compacts within their few seconds of shaking (docs/packing.md).
    """
    spec = {
        "name": "tiny",
        "layer": {"width": 0.1, "height": 0.06},
        "contact": {"kn": 1.0e5, "kt": 2.64e5, "restitution": 0.5, "friction": 0.5},
        "fluid": {"mode": "hpp", "permeability": 6.1e-11},
        "shaking": [
            {"waveform": "one_minus_cos", "amplitude": 4.31e-3, "frequency": 3.8, "duration": 0.5}
        ],
        "output": {"interval": 0.01},
    }
    for key, value in overrides.items():
        spec[key] = value
    prep = {"deposition_friction": 0.5, **spec["layer"].get("preparation", {})}
    spec["layer"] = {**spec["layer"], "preparation": prep}
    return spec

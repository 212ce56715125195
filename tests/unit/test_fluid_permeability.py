"""Kozeny–Carman permeability."""

from __future__ import annotations

import numpy as np
import pytest

from liqsim.fluid import kozeny_carman


def test_formula_against_hand_values() -> None:
    """κ = α r̄² φ³/(1 − φ)²: φ = 0.5, r̄² = 1e-4 m², α = 1/45 → 1/45 · 1e-4 · 0.125/0.25."""
    assert kozeny_carman(0.5, 1e-4, 1 / 45) == pytest.approx(1e-4 / 90, rel=1e-14)
    phi = np.array([0.2, 0.434, 0.9])
    r2 = np.array([2.5e-5, 2.5e-5, 3.6e-5])
    expected = 1e-5 * r2 * phi**3 / (1 - phi) ** 2
    np.testing.assert_allclose(kozeny_carman(phi, r2, 1e-5), expected, rtol=1e-14)


def test_scene_a_kappa0() -> None:
    """docs/physics.md §3: κ0 = α ⟨r⟩² φ0³/(1 − φ0)²; α = 1e-5, ⟨r⟩ = 5 mm, φ0 = 0.434."""
    k0 = kozeny_carman(0.434, 0.005**2, 1e-5)
    assert k0 == pytest.approx(1e-5 * 2.5e-5 * 0.434**3 / 0.566**2, rel=1e-14)
    assert 6e-11 < k0 < 7e-11


@pytest.mark.parametrize("phi", [0.0, 1.0, -0.1, 1.2])
def test_rejects_porosity_outside_zero_one(phi: float) -> None:
    with pytest.raises(ValueError, match="porosity"):
        kozeny_carman(phi, 1e-4, 1e-5)

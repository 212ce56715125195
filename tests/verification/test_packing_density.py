"""The preparation reaches the papers' packing: interior φ0 = 0.434 ± 0.003 (docs/packing.md).

The papers (Ben-Zeev et al. 2020, 2022) start from φ0 = 0.434. The band is the issue's
±0.003; docs/packing.md has the measured seed spread, which at 0.2 m width is as wide as
the band, so the quick check holds the mean of four narrow layers to it.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from liqsim.config import load_spec
from liqsim.preparation import prepare_packing

PHI0_PAPERS = 0.434
BAND = 0.003
SCENE_A = Path(__file__).resolve().parents[2] / "configs" / "scene_a_hpp_g010.yaml"


def narrow_scene_a(*extra: str):
    """Scene A's grains, contact law and preparation on a 0.2 m wide layer."""
    return load_spec(SCENE_A, ["layer.width=0.2", *extra])


def test_narrow_scene_a_soft_reaches_the_papers_porosity():
    # the whole protocol at the deposition stiffness (k_n = 1e6 N/m; `layer.preparation`'s
    # softening, which scene A's spec pins at 1.0: `contact.softening` does not reach the
    # preparation): ~20 s a seed here. One 0.2 m layer's interior mean scatters from seed to
    # seed by as much as the band (docs/packing.md: s.d. 0.005), so a single realisation
    # passing or failing says little about the protocol; four of them hold the grains of one
    # full-width scene A layer, the papers' 0.8 m, and their mean is held to the band.
    means = []
    for seed in (1, 2, 3, 4):
        spec = narrow_scene_a("layer.preparation.softening=0.01", f"seed={seed}")
        _, info = prepare_packing(spec)
        assert len(info["phi0_sublayers"]) == 10  # 0.28 m: 14 sub-layers less two and two
        # the papers: ~2,400 grains in 0.8 m × 0.28 m, i.e. ~600 in 0.2 m
        assert 540 <= info["n_grains"] <= 660  # within 10%
        assert info["prep_gamma_max"] == pytest.approx(0.042)
        means.append(info["phi0_interior_mean"])
    assert abs(sum(means) / len(means) - PHI0_PAPERS) <= BAND, means


@pytest.mark.slow
def test_narrow_scene_a_full_stiffness_reaches_the_papers_porosity():
    # the shipped protocol: shaking and relaxation at k_n = 1e8 N/m (about 1.5 min a seed
    # here). As above, one narrow realisation scatters by as much as the band (seed 1 alone
    # reads 0.4380 on this host), so the mean of four, one full-width layer's grains, is held
    # to it; each seed within 3 of the narrow layers' seed s.d. (0.005, docs/packing.md)
    means = []
    for seed in (1, 2, 3, 4):
        _, info = prepare_packing(narrow_scene_a(f"seed={seed}"))
        assert abs(info["phi0_interior_mean"] - PHI0_PAPERS) <= 0.015, info["phi0_sublayers"]
        means.append(info["phi0_interior_mean"])
    assert abs(sum(means) / len(means) - PHI0_PAPERS) <= BAND, means

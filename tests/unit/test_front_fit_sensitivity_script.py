"""scripts/front_fit_sensitivity.py: a clean front keeps its fit whatever the RMS cap."""

from __future__ import annotations

import sys
from pathlib import Path

from synthetic import Scenario, make_dataset

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
import front_fit_sensitivity  # noqa: E402


def test_a_clean_fronts_fit_does_not_move_with_the_cap(tmp_path, capsys):
    path = tmp_path / "clean.nc"
    make_dataset(Scenario(noise=0.2, seed=3)).to_netcdf(path)
    cells = front_fit_sensitivity.row(path, [0.5, 1.0, 2.0])
    assert cells[0] == "clean" and len(cells) == 4
    # its tolerance is 3 x its own (small) noise, below every cap: the same window each time
    assert "mm/s" in cells[1] and cells[1] == cells[2] == cells[3]
    assert front_fit_sensitivity.main([str(path), "--caps", "0.5,2"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].count("cap") == 2 and len(out) == 3
    assert front_fit_sensitivity.main([str(path), "--caps", "a,b"]) == 2

"""scripts/front_fit_sensitivity.py: a clean front has the same fit under the old and the
default tolerance rule (noisy ones: tests/unit/test_analysis_front.py)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from synthetic import Scenario, make_dataset

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
import front_fit_sensitivity  # noqa: E402


def test_a_clean_fronts_fit_is_the_same_under_both_rules(tmp_path, capsys):
    path = tmp_path / "clean.nc"
    make_dataset(Scenario(noise=0.2, seed=3)).to_netcdf(path)
    cells = front_fit_sensitivity.row(path, [5.0, 2.0])
    assert cells[0] == "clean" and len(cells) == 5
    # its tolerance, 3 x its small noise, is below the old clip: the same window each time
    assert float(cells[1]) < 1 / 6
    assert "mm/s" in cells[2] and cells[2] == cells[3] == cells[4]
    assert front_fit_sensitivity.main([str(path), "--caps", "5,2"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].count("fit_tolerance") == 2 and len(out) == 3
    with pytest.raises(SystemExit) as exit_info:
        front_fit_sensitivity.main([str(path), "--caps", "a,b"])
    assert exit_info.value.code == 2
    assert "comma-separated positive numbers" in capsys.readouterr().err

"""scripts/packing_check.py builds its table from the sweep's summary and result files."""

from __future__ import annotations

import csv
import sys
from pathlib import Path

from synthetic import Scenario, make_dataset

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
import packing_check  # noqa: E402


def test_table_measures_the_column_rate_of_the_file_it_names(tmp_path):
    out = tmp_path / "scene_a_packing_check"
    out.mkdir()
    # the drained theory without noise: the surface settles at u_terminal from t_i = 0.5 s,
    # so over [0.1, 3.0] s (the file has no event attributes: its first sample to 3 s) the
    # mean rate is (3.0 - 0.5)/2.9 u_terminal
    sc = Scenario(noise=0.0, t_i=0.5)
    make_dataset(sc).to_netcdf(out / "f01_small.nc")
    # the same with the shaking said to start at 0.5 s: the window is [0.6, 3.5] s
    late = make_dataset(sc)
    late.attrs.update(event_start=0.5, event_end=10.0)
    late.to_netcdf(out / "f02_small.nc")
    with (out / "summary.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, ["id", "status", "settlement", "max_pressure_ratio",
                                "classification", "front_velocity", "delta_phi",
                                "wall_seconds"])  # fmt: skip
        w.writeheader()
        for case in ("f01_small", "f02_small"):
            w.writerow({"id": case, "status": "ok", "settlement": "0.001",
                        "max_pressure_ratio": "0.8", "classification": "not",
                        "front_velocity": "", "delta_phi": "", "wall_seconds": "58"})  # fmt: skip
    lines = packing_check.table(out)
    header = lines[0].split("|")
    rows = {line.split("|")[1].strip(): line.split("|") for line in lines[2:]}
    assert len(rows) == len(packing_check.load_sweep(packing_check.SWEEP).cases)
    row = rows["f01_small"]
    assert len(row) == len(header)
    assert len(lines[1].split("|")) == len(header)  # the separator row too
    col = [h.strip() for h in header].index("column rate / u_szC")
    assert float(row[col]) == round(2.5 / 2.9, 2)
    assert float(rows["f02_small"][col]) == 1.0  # settling at u_terminal all through
    assert "not run" in "|".join(rows["f01_large"]) and len(rows["f01_large"]) == len(header)

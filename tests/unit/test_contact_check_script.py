"""scripts/contact_check.py: its cases change only the contact law, on pinned packings."""

from __future__ import annotations

import sys
from pathlib import Path

import yaml

from liqsim.config import load_spec
from liqsim.sweep import load_sweep

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
import contact_check  # noqa: E402


def test_sweep_pins_one_packing_per_seed_and_changes_only_the_contact(tmp_path):
    packings = tmp_path / "packings"
    packings.mkdir()
    sweep_file = contact_check.write_sweep(tmp_path / "out", packings)
    data = yaml.safe_load(sweep_file.read_text())
    cases = data["cases"]
    n = len(contact_check.SEEDS) * len(contact_check.LAWS) + len(contact_check.STIFF)
    assert len(cases) == n
    for cid, keys in cases.items():
        assert keys["layer.packing"] == str((packings / f"s{keys['seed']}.h5").resolve())
        assert f"_s{keys['seed']}" in cid and cid.startswith(keys["fluid.mode"])
        assert keys["contact.softening"] == (1.0 if cid.endswith("_kn1") else 0.01)
        varied = set(keys) - {"fluid.mode", "seed", "layer.packing", *contact_check.COMMON}
        assert varied <= {"contact.friction", "contact.rolling_friction"} and len(varied) == 1
    # each case's contact law, as the base spec resolves it (the packing files are missing
    # here, so the sweep's own cases carry that error instead of a spec)
    assert all("layer.packing" in c.error for c in load_sweep(sweep_file).cases)

    def contact(cid):
        sets = [f"{k}={v}" for k, v in cases[cid].items() if k != "layer.packing"]
        return load_spec(contact_check.BASE, sets).contact

    assert contact("hpp_mur010_s2").rolling_friction == 0.1
    assert contact("hpp_mur010_s2").friction == 0.5
    assert contact("dpp_mu01_s3").friction == 0.1
    assert contact("dpp_mu01_s3").rolling_friction == 0.0


def test_table_says_not_run_without_results(tmp_path):
    lines = contact_check.table(tmp_path)
    rows = [line for line in lines if line.startswith("| hpp") or line.startswith("| dpp")]
    assert len(rows) == len(contact_check.LAWS) + len(contact_check.STIFF)
    assert all("not run" in row for row in rows)

"""scripts/front_calibration.py on a summary whose cases follow the front theory exactly.

Rows built from Δφ = c Sp^n, z0 = a + b f and one t_i with the closed-form front velocity
(1 − φ0)/Δφ u_szC and end of compaction t_i + (H − z0)/(u_front + u_szC) (the front meets
the settling surface; docs/front_model.md): the calibrated front model must give them back.
"""

from __future__ import annotations

import csv
import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
import front_calibration as fc  # noqa: E402

from liqsim.config import load_spec  # noqa: E402

C, N = 0.003, 0.3  # Δφ = C Sp^N
A0, B0 = 0.2, 0.03  # z0 = A0 + B0 f
T_I, PHI0 = 1.0, 0.43
CASES = {
    "s1": (4.31e-4, 5.38),
    "s3": (4.31e-4, 9.32),
    "s6": (4.31e-4, 13.19),
    "s16": (8.62e-4, 5.38),
}


def _summary(path: Path) -> None:
    base = load_spec(fc.BASE)
    fl, rho_s = base.fluid, base.grains.density
    u_t = fl.permeability / fl.viscosity * (1 - PHI0) * (rho_s - fl.density) * 9.81
    height = base.layer.height
    cols = ["id", "status", "amplitude", "frequency", "seismic_power", "phi0", "delta_phi",
            "delta_phi_status", "front_velocity", "t_i", "z0", "t_e"]  # fmt: skip
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for cid, (amp, f) in CASES.items():
            sp = rho_s * (amp * 2 * math.pi * f) ** 2 / 4 * f
            dphi = C * sp**N
            u_f = (1 - PHI0) / dphi * u_t
            z0 = A0 + B0 * f
            t_e = T_I + (height - z0) / (u_f + u_t)
            w.writerow([cid, "ok", amp, f, sp, PHI0, dphi, "ok", u_f, T_I, z0, t_e])


def test_the_fitted_front_model_gives_the_cases_back(tmp_path):
    summary = tmp_path / "summary.csv"
    _summary(summary)
    cases = fc.read_cases(summary, 20.0)
    a, b, rms = fc.fit_start(cases)
    assert a == pytest.approx(A0, rel=1e-9) and b == pytest.approx(B0, rel=1e-9) and rms < 1e-9
    lines, counts = fc.compare(summary, tmp_path)
    assert counts == {"velocity_ok": 4, "t_e_ok": 4, "cases": 4, "t_e_cases": 4}, lines
    for cid in CASES:
        row = next(line for line in lines if line.startswith(f"| {cid} |"))
        ratios = [float(x) for x in row.strip("|").split("|")[6:10:3]]
        assert all(abs(r - 1) < 0.05 for r in ratios), row


def test_too_few_cases_say_so(tmp_path):
    summary = tmp_path / "summary.csv"
    _summary(summary)
    rows = summary.read_text().splitlines()
    summary.write_text("\n".join(rows[:3]) + "\n")  # two cases
    lines, counts = fc.compare(summary, tmp_path)
    assert counts == {} and "needs at least 3" in lines[0]


def test_the_doc_block_is_replaced_not_repeated(tmp_path):
    doc = tmp_path / "front_model.md"
    doc.write_text("# Front model\n\ntext\n")
    fc.write_doc(doc, ["first"])
    fc.write_doc(doc, ["second"])
    text = doc.read_text()
    assert text.count(fc.START) == 1 and "second" in text and "first" not in text
    assert text.startswith("# Front model\n\ntext\n")

"""The restructure's acceptance check: the FMU by Newmark's rule (the scheme of the baseline),
the paper cases through the physics, the semi-theoretical reference and the Fryba runs give the
results of the pre-restructure code (commit 6d2e968, tests/golden/README.md): per channel,
max |new - old| <= 1e-9 * max |old|.

Both checks run the project's own comparison scripts in scripts/golden/ (the same rule the
baseline was checked with), as subprocesses: the FMU runs re-simulated with the session's FMU,
and the Rust runs recomputed by the `golden_dump` binary of crates/validation (the port of the
program that made the baseline).
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden"


def test_fmu_outputs_match_the_pre_restructure_baseline(fmu_path):
    """By Newmark's rule, the baseline's scheme (the default "auto" steps the paper's bridges in
    their modes: docs/validation.md gives how far each channel moved from this baseline)."""
    run = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "golden" / "fmu_runs.py"),
         "--fmu", str(fmu_path), "--check", str(GOLDEN),
         "--set", "solver.modalIntegration=newmark"],
        cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout[-4000:] + run.stderr[-2000:]
    assert "12 of 12 runs pass" in run.stdout, run.stdout[-2000:]


def test_physics_and_fryba_runs_match_the_pre_restructure_baseline(tmp_path):
    subprocess.run(["cargo", "run", "--quiet", "--release", "-p", "vbi-validation",
                    "--bin", "golden_dump", "--", str(tmp_path)], cwd=ROOT, check=True)
    run = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "golden" / "compare_csv.py"),
         str(GOLDEN), str(tmp_path)],
        cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout[-4000:] + run.stderr[-2000:]
    # 5 Fryba runs + their summary + 5 FE cases + 5 semi-theoretical cases
    assert len(list(tmp_path.glob("*.csv"))) == 16

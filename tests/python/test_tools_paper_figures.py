"""scripts/paper_figures.py: the FE scheme (FMU) against the semi-theoretical CSVs of the Rust
binary validation_study, which the fixture builds and runs (`--quick`: the semi-theoretical
reference and the paper's FE setting only, about 8 s)."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import paper_figures  # noqa: E402


@pytest.fixture(scope="module")
def semi_dir(tmp_path_factory):
    subprocess.run(["cargo", "build", "--release", "--bin", "validation_study"], cwd=ROOT,
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    if not target.is_absolute():
        target = ROOT / target
    out = tmp_path_factory.mktemp("validation")
    subprocess.run([str(target / "release" / "validation_study"), "--quick", "--out-dir", str(out)],
                   check=True, stdout=subprocess.DEVNULL)
    return out


def test_paper_figures_fe_within_two_percent_of_semi(fmu_path, semi_dir, tmp_path, capsys):
    rc = paper_figures.main(["--fmu", str(fmu_path), "--semi-dir", str(semi_dir),
                             "--figures", str(tmp_path), "--doc", str(tmp_path / "pf.md")])
    assert rc == 0
    out = capsys.readouterr().out
    diffs = [float(line.split()[-2]) for line in out.splitlines() if "max diff / peak" in line]
    assert len(diffs) == 2 * 5 + 3 * 9
    assert max(diffs) < 2.0  # percent
    assert (tmp_path / "fig5_ex1.png").stat().st_size > 50_000
    assert "| ex2 | ex2_case3 | `vehicle.v3` |" in (tmp_path / "pf.md").read_text()

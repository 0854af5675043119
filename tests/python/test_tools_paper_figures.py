"""vbi.figures (`vbi figures`): the FE scheme (FMU) against the semi-theoretical CSVs of the Rust
binary validation_study, which the fixture builds and runs (`--quick`: the semi-theoretical
reference and the paper's FE setting only, about 8 s)."""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT
from vbi import figures


@pytest.fixture(scope="module")
def semi_dir(tmp_path_factory):
    subprocess.run(["cargo", "build", "--release", "-p", "vbi-validation", "--bin", "validation_study"], cwd=ROOT,
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    if not target.is_absolute():
        target = ROOT / target
    out = tmp_path_factory.mktemp("validation")
    # the reference's time step given explicitly: the figures' legend states this value
    subprocess.run([str(target / "release" / "validation_study"), "--quick", "--semi-dt",
                    f"{figures.SEMI_DT:g}", "--out-dir", str(out)],
                   check=True, stdout=subprocess.DEVNULL)
    return out


def test_paper_figures_fe_within_two_percent_of_semi(model, semi_dir, tmp_path):
    rows, paths = figures.paper_figures(model, semi_dir, tmp_path)
    assert len(rows) == 2 * 5 + 3 * 9
    assert max(d for _, _, _, d, _ in rows) < 0.02
    assert [p.name for p in paths] == ["fig5_ex1.png", "fig7_ex2.png"]
    assert paths[0].stat().st_size > 50_000
    assert "dt = 2e-5 s" in figures.semi_label(figures.SEMI_DT)  # not the paper's 1e-6 s


def test_doc_links_the_figures_and_states_the_reference_dt(tmp_path):
    rows = [("ex2", "ex2_case3", "vehicle.v3", 0.01, 0.02)]
    paths = [tmp_path / "f" / "fig5_ex1.png", tmp_path / "f" / "fig7_ex2.png"]
    figures.write_doc(tmp_path / "f" / "pf.md", rows, paths, tmp_path, figures.SEMI_DT)
    doc = (tmp_path / "f" / "pf.md").read_text()
    assert "| ex2 | ex2_case3 | `vehicle.v3` | 2.0000e-02 | 1.000 % |" in doc
    assert "![ex1](fig5_ex1.png)" in doc and "dt = 2e-5 s" in doc


def test_figures_default_outputs_are_under_out(monkeypatch, tmp_path):
    """`vbi figures` without options writes into ./out/figures, never into docs/."""
    from vbi.cli import build_parser
    from vbi.paths import out_dir
    args = build_parser().parse_args(["figures"])
    assert out_dir(args.figures, "figures") == Path("out") / "figures" and args.doc is None
    for argv in (["controller", "stop"], ["cosim"], ["sweep"], ["simulate", "x.toml"]):
        assert build_parser().parse_args(argv).out is None  # -> out/<command>

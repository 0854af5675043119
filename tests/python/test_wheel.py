"""The wheel that carries the FMU and the paper's scenarios (scripts/build_wheel.py, item 24 of
issue 17): installed into a fresh venv, its `vbi` runs `vbi cases ex2_case3` from a temporary
folder, with no checkout, no VBI_FMU and no --fmu.

The suite runs offline, so the fresh venv takes the dependencies (fmpy, numpy, ...) from this
environment's site-packages through a .pth line; a path added that way is not scanned for .pth
files itself, so this environment's editable vbi stays out and the wheel's vbi is imported."""
from __future__ import annotations

import subprocess
import sys
import sysconfig
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT
from vbi import cases as vbi_cases


@pytest.fixture(scope="module")
def fresh_vbi(fmu_path, tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, str(ROOT / "scripts" / "build_wheel.py"), "--fmu",
                    str(fmu_path), "--out", str(d / "dist")], check=True, capture_output=True)
    (wheel,) = (d / "dist").glob("vehicle_bridge-*.whl")
    venv = d / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    site = next((venv / "lib").glob("python3*/site-packages"))
    (site / "dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    subprocess.run([str(venv / "bin" / "python"), "-m", "pip", "install", "--quiet", "--no-deps",
                    "--no-index", "--disable-pip-version-check", str(wheel)], check=True)
    return venv / "bin"


def test_the_wheels_vbi_runs_a_paper_case_from_any_folder(fresh_vbi, tmp_path):
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}
    where = subprocess.run([str(fresh_vbi / "python"), "-c", "import vbi; print(vbi.__file__)"],
                           capture_output=True, text=True, env=env, cwd=tmp_path, check=True)
    assert where.stdout.startswith(str(fresh_vbi.parent))  # the wheel's package, not ours
    listing = subprocess.run([str(fresh_vbi / "vbi"), "cases"], capture_output=True, text=True,
                             env=env, cwd=tmp_path)
    assert listing.returncode == 0 and "ex2_case3" in listing.stdout, listing.stderr
    out = subprocess.run([str(fresh_vbi / "vbi"), "cases", "ex2_case3", "--no-plots"],
                         capture_output=True, text=True, env=env, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    data = np.genfromtxt(tmp_path / "out" / "cases" / "ex2_case3.csv", delimiter=",",
                         names=True, deletechars="")
    case = vbi_cases.CASES["ex2_case3"]
    assert data["time"][-1] == pytest.approx(case.t_end, abs=1e-6)
    assert data["vehicle.v"][-1] == pytest.approx(30.0, abs=1e-9)  # 40 m/s at -5 m/s2 for 2 s

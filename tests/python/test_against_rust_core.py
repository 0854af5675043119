"""The FMU against the Rust core run directly (`vbi_run`, no FMI in between): the FMI layer must
pass parameters, inputs and outputs through without changing the physics.

Both run the same solver on the same 1 ms grid; they differ only in how the communication times
reach the solver (fmpy hands over h = t_{n+1} - t_n of its own time stamps, vbi_run a fixed h)
and in the last step (fmpy shortens it to land on t_end), so they agree to round-off on the
common grid: 1e-9 of each channel's peak, contact forces included.
"""
from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

from conftest import ROOT

CASES = {"ex2_case3": "ex2-3", "ex2_case1": "ex2-1"}
TOL = 1e-9


@pytest.fixture(scope="module")
def vbi_run() -> str:
    subprocess.run(["cargo", "build", "--release", "-p", "vbi-validation", "--bin", "vbi_run"], cwd=ROOT, check=True)
    meta = json.loads(subprocess.run(["cargo", "metadata", "--format-version", "1", "--no-deps"],
                                     cwd=ROOT, check=True, stdout=subprocess.PIPE).stdout)
    return str(ROOT / meta["target_directory"] / "release" / "vbi_run")


@pytest.mark.parametrize("name", sorted(CASES))
def test_fmu_matches_rust_core(run_case, vbi_run, tmp_path, name):
    csv = tmp_path / f"{name}.csv"
    subprocess.run([vbi_run, "--case", CASES[name], "--out", str(csv)], check=True)
    core = np.genfromtxt(csv, delimiter=",", names=True, deletechars="", dtype=np.float64)
    fmu = run_case(name)
    n = min(len(core), len(fmu)) - 1  # drop the last row: fmpy's last step is shortened
    assert n > 1000
    np.testing.assert_allclose(core["time"][:n], fmu["time"][:n], rtol=0, atol=1e-9)
    channels = [c for c in core.dtype.names if c != "time"]
    missing = [c for c in channels if c not in fmu.dtype.names]
    assert not missing, f"vbi_run channels that the FMU does not output: {missing}"
    bad = []
    for c in channels:
        peak = max(np.max(np.abs(core[c][:n])), 1e-300)
        err = np.max(np.abs(core[c][:n] - fmu[c][:n]))
        if err > TOL * peak:
            bad.append(f"{c}: max |diff| {err:.3e}, peak {peak:.3e}")
    assert not bad, "\n".join(bad)

"""The FMU against the Rust core run directly (`vbi_run`, no FMI in between): the FMI layer must
pass parameters, inputs and outputs through without changing the physics.

Both run the same solver on the same 1 ms grid, and vbi_run steps between the communication
points k * 1 ms exactly as fmpy computes them (h = t_{k+1} - t_k), with a0 held over each step
as fmpy's input table gives it. The requirement is therefore identity to the bit, on every
channel of the five paper cases: any difference is the FMI layer changing a value (a parameter
rounded, an input or an output read from the wrong place or the wrong time). Only fmpy's last
step differs (shortened to land on t_end), so the last row is left out.
"""
from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

from conftest import ROOT

CASES = {"ex1_case1": "ex1-1", "ex1_case2": "ex1-2", "ex2_case1": "ex2-1", "ex2_case2": "ex2-2",
         "ex2_case3": "ex2-3"}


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
    np.testing.assert_array_equal(core["time"][:n], fmu["time"][:n])
    channels = [c for c in core.dtype.names if c != "time"]
    missing = [c for c in channels if c not in fmu.dtype.names]
    assert not missing, f"vbi_run channels that the FMU does not output: {missing}"
    bad = []
    for c in channels:
        diff = np.abs(core[c][:n] - fmu[c][:n])
        if np.any(diff != 0):
            k = int(np.argmax(diff))
            bad.append(f"{c}: {np.count_nonzero(diff)} values differ, max |diff| {diff[k]:.3e} "
                       f"at t = {core['time'][k]:.4f} s (peak {np.max(np.abs(core[c][:n])):.3e})")
    assert not bad, "\n".join(bad)

"""The FMU against reference_fe.py, an independent dense NumPy implementation of the contract's
FE scheme written from the contract alone (same mesh, Newmark constants and dt): the FMU with
solver.modalIntegration = "newmark", the paper's scheme (the default steps the bridge's modes
exactly; test_exact_default.py checks it against the converged solution).

The two implementations may legitimately differ in details the contract leaves open (how the
initial acceleration is formed, at which instant of a step a wheel's continuity offset is taken
at a deck end), which shows as a small error of order dt in the deck and body response and as
differently phased 1 kHz wheel ringing. So: smooth channels (deck at the sensors, body) are
compared sample by sample to a fraction of their peak; contact forces through 20 ms averages, to
a fraction of the static axle load.
"""
from __future__ import annotations

import numpy as np
import pytest

from vbi import cases as vbi_cases
from reference_fe import Params, Reference

SMOOTH_TOL = 0.005  # of the channel's peak |value| (deck: of the peak over all deck sensors)
FORCE_TOL = 0.02    # of the static axle load, 20 ms averages
WINDOW = 20         # samples of 1 ms


def _reference(name):
    case = vbi_cases.CASES[name]
    ref = Reference(Params.from_start_values(case.start_values()))
    ta = case.t_accel_end
    return ref.run(lambda t: case.a0 if t < ta - 1e-9 else 0.0, case.t_end)


def _moving_average(y):
    return np.convolve(y, np.ones(WINDOW) / WINDOW, "valid")


@pytest.mark.parametrize("name", ["ex1_case1", "ex2_case3"])
def test_fmu_matches_independent_reference(run_case, name):
    case = vbi_cases.CASES[name]
    fmu = run_case(name, "newmark")  # the scheme the reference implements
    ref = _reference(name)
    n = min(len(fmu), len(ref["time"]))
    # the FMU's last step is shortened to t_end; compare the common 1 ms grid
    np.testing.assert_allclose(fmu["time"][:n - 1], ref["time"][:n - 1], rtol=0, atol=1e-9)
    sl = slice(0, n - 1)
    report = []
    smooth = ["vehicle.v3", "vehicle.phi", "vehicle.u3"]
    for k in range(1, 5):
        x_k = case.start_values().get(f"sensor[{k}].x", (20.0, 60.0, 100.0, 120.0)[k - 1])
        if 0.0 <= x_k <= case.deck_length:
            smooth += [f"sensor[{k}].w", f"sensor[{k}].u"]
    # A sensor over a pier (ex1: x = 40 m) barely moves vertically (pier shortening, 1e-5 m):
    # deck channels are measured against the largest deck response of the same component.
    deck_peak = {c: max(np.max(np.abs(ref[ch][sl])) for ch in smooth if ch.endswith("." + c))
                 for c in ("w", "u")}
    failures = []
    for ch in smooth:
        a, b = fmu[ch][sl], ref[ch][sl]
        peak = deck_peak[ch[-1]] if ch.startswith("sensor[") else np.max(np.abs(b))
        err = np.max(np.abs(a - b))
        report.append(f"{ch}: max |diff| {err:.3e}, peak {peak:.3e} ({err / peak:.2%})")
        if err > SMOOTH_TOL * peak:
            failures.append(report[-1])
    r_static = max(case.static_axle_loads())
    for ch in ("contact.R1", "contact.R2", "contact.R1x", "contact.R2x"):
        a, b = _moving_average(fmu[ch][sl]), _moving_average(ref[ch][sl])
        err = np.max(np.abs(a - b))
        report.append(f"{ch} (20 ms avg): max |diff| {err:.3e} ({err / r_static:.2%} of R_static)")
        if err > FORCE_TOL * r_static:
            failures.append(report[-1])
    print("\n".join(report))
    assert not failures, "\n".join(failures)

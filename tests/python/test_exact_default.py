"""The default FMU (solver.modalIntegration = "auto": the paper's bridges in all their modes,
each resolved mode stepped exactly) at the default dt = 1 ms against the converged solution:
the same FMU by Newmark's rule at dt = 1.25e-5 s, whose own error against 6.25e-6 s is below
0.0022 % on the body and 0.01 % on the deck (docs/validation.md, section 5a).

The targets are the accuracy requirement of docs/validation.md: body v3, u3 and pitch within
0.2 % of their peaks sample by sample; deck w and u within 0.5 % sample by sample and 0.1 %
through the 20 ms centred moving average (the deck's pointwise error is its fast modes, which
no 1 ms sample resolves). Newmark's rule at 1 ms misses the pitch target on ex1_case1 (a known
limit, checked too)."""
from __future__ import annotations

import numpy as np
import pytest

from vbi import cases as vbi_cases

WINDOW = 20  # samples of 1 ms


def _avg(y):
    return np.convolve(y, np.ones(WINDOW) / WINDOW, "valid")


def _errors(case, run, ref):
    """Per channel: (pointwise, averaged) max |difference| relative to the reference's peak;
    deck channels against the largest deck response of the same component (a sensor over a
    pier barely moves vertically)."""
    n = min(len(run), len(ref)) - 1
    body = ["vehicle.v3", "vehicle.phi", "vehicle.u3"]
    deck = []
    for k in range(1, 5):
        x_k = case.start_values().get(f"sensor[{k}].x", (20.0, 60.0, 100.0, 120.0)[k - 1])
        if 0.0 <= x_k <= case.deck_length:
            deck += [f"sensor[{k}].w", f"sensor[{k}].u"]
    peak = {c: max(np.max(np.abs(ref[ch][:n])) for ch in deck if ch.endswith("." + c))
            for c in ("w", "u")}
    peak_avg = {c: max(np.max(np.abs(_avg(ref[ch][:n]))) for ch in deck if ch.endswith("." + c))
                for c in ("w", "u")}
    out = {}
    for ch in body + deck:
        a, b = run[ch][:n], ref[ch][:n]
        p, pa = (peak[ch[-1]], peak_avg[ch[-1]]) if ch in deck else (np.max(np.abs(b)),) * 2
        out[ch] = (np.max(np.abs(a - b)) / p, np.max(np.abs(_avg(a) - _avg(b))) / pa)
    return out


@pytest.fixture(scope="module")
def converged(unzipdir, model_description):
    from fmpy import simulate_fmu

    def run(name):
        case = vbi_cases.CASES[name]
        return simulate_fmu(unzipdir, model_description=model_description,
                            fmi_type="CoSimulation", start_time=0.0, stop_time=case.t_end,
                            input=case.input_table(), output_interval=1e-3,
                            start_values={**case.start_values(), "solver.dt": 1.25e-5,
                                          "solver.modalIntegration": "newmark"})
    return run


@pytest.mark.parametrize("name", ["ex1_case1", "ex2_case3"])
def test_default_meets_the_accuracy_targets_at_one_millisecond(run_case, converged, name):
    case = vbi_cases.CASES[name]
    errors = _errors(case, run_case(name), converged(name))
    failures = []
    for ch, (point, averaged) in errors.items():
        limit = 2e-3 if ch.startswith("vehicle.") else 5e-3
        if point > limit or (ch.startswith("sensor[") and averaged > 1e-3):
            failures.append(f"{ch}: {point:.3%} pointwise, {averaged:.3%} averaged")
    assert not failures, failures


def test_known_limit_newmark_misses_the_pitch_target_at_one_millisecond(run_case, converged):
    """Newmark's rule lengthens the undamped piers' 71 Hz ringing by 1.7 % at 1 ms; the deck-end
    crossing keeps the phase error as the rear wheel's offset (docs/validation.md, 5a)."""
    case = vbi_cases.CASES["ex1_case1"]
    point, _ = _errors(case, run_case("ex1_case1", "newmark"), converged("ex1_case1"))["vehicle.phi"]
    assert point > 2e-3, f"{point:.3%}"

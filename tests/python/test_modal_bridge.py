"""The modal bridge (`solver.bridge = "modal"`) through fmpy and the `vbi` command: every mode
kept gives the finite-element FMU's outputs; fewer modes give a deck deflection close to it."""
from __future__ import annotations

import numpy as np
from fmpy import simulate_fmu

from conftest import ROOT
from vbi.cli import main as vbi

# Example 2's bridge has 93 free DOFs.
ALL_MODES = 93
OUTPUTS = ["sensor[1].w", "sensor[2].w", "sensor[3].w", "vehicle.v3", "vehicle.phi",
           "contact.R1", "pier[2].V", "pier[2].M"]


def run(fmu_path, unzipdir, **start):
    signals = np.array([(0.0, -3.0), (5.0, -3.0)], dtype=[("time", float), ("a0", float)])
    return simulate_fmu(unzipdir, start_time=0.0, stop_time=3.0,
                        output_interval=1e-3, input=signals, start_values=start,
                        output=OUTPUTS)


def relative(a, b, name):
    return np.max(np.abs(a[name] - b[name])) / np.max(np.abs(a[name]))


def test_every_mode_kept_gives_the_finite_element_outputs(fmu_path, unzipdir):
    fe = run(fmu_path, unzipdir)
    modal = run(fmu_path, unzipdir, **{"solver.bridge": "modal", "solver.modes": ALL_MODES})
    for name in OUTPUTS:
        # A change of coordinates: round-off only, within the bound of the exact solve paths
        # against each other (crates/physics/tests/solve_paths.rs): 1e-10 of the peak.
        assert relative(fe, modal, name) < 1e-10, name


def test_a_few_modes_hold_the_deck_deflection(fmu_path, unzipdir):
    fe = run(fmu_path, unzipdir)
    modal = run(fmu_path, unzipdir, **{"solver.bridge": "modal", "solver.fMax": 50.0})
    # docs/model.md: the modes up to 50 Hz (30 of them) hold example 2's deck w within
    # 0.3 % of its peak; the pier forces, which carry the high modes, converge more slowly.
    for name in ("sensor[1].w", "sensor[2].w", "sensor[3].w"):
        assert relative(fe, modal, name) < 3e-3, name


def test_a_scenario_takes_the_bridge_model(fmu_path, tmp_path, capsys):
    scenario = (ROOT / "scenarios" / "ex2_case1.toml").read_text()
    modal = scenario.replace('[parameters]\n', '[parameters]\n"solver.bridge" = "modal"\n'
                             '"solver.modes" = 24\n')
    (tmp_path / "modal.toml").write_text(modal)
    assert vbi(["simulate", str(tmp_path / "modal.toml"), "--fmu", str(fmu_path),
                "--out", str(tmp_path / "out"), "--no-plots"]) == 0
    fe_out = tmp_path / "fe"
    assert vbi(["simulate", "ex2_case1", "--fmu", str(fmu_path), "--out", str(fe_out),
                "--no-plots"]) == 0
    fe = np.genfromtxt(fe_out / "ex2_case1.csv", delimiter=",", names=True)
    md = np.genfromtxt(tmp_path / "out" / "ex2_case1.csv", delimiter=",", names=True)
    assert relative(fe, md, "sensor1w") < 3e-3
    (tmp_path / "bad.toml").write_text(modal.replace('"solver.modes" = 24\n', ""))
    assert vbi(["simulate", str(tmp_path / "bad.toml"), "--fmu", str(fmu_path),
                "--out", str(tmp_path / "bad"), "--no-plots"]) != 0
    assert "solver.modes = 0" in capsys.readouterr().err


def test_exact_modal_steps_through_fmpy(fmu_path, unzipdir):
    """solver.modalIntegration = "exact" as a user sets it: at dt = 1 ms the pitch and the deck
    deflection are within the accuracy targets (0.2 % and 0.5 % of their peaks,
    docs/validation.md section 5a) of the finite-element FMU at 80 steps per millisecond."""
    converged = run(fmu_path, unzipdir, **{"solver.dt": 1.25e-5})
    exact = run(fmu_path, unzipdir, **{"solver.bridge": "modal", "solver.modes": ALL_MODES,
                                      "solver.modalIntegration": "exact"})
    assert relative(converged, exact, "vehicle.phi") < 2e-3
    for name in ("sensor[1].w", "sensor[2].w", "sensor[3].w"):
        assert relative(converged, exact, name) < 5e-3, name

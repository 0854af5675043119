"""`vbi simulate` and its runner (vbi.scenario)."""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT
from vbi import cases as vbi_cases
from vbi import scenario as scn_mod
from vbi.cli import main as vbi


def test_paper_scenario_matches_fmpy_simulate_fmu_and_closed_form(model, run_case):
    """scenarios/ex2_case3.toml stepped by the runner equals fmpy.simulate_fmu on the case's
    input table (same steps, up to the rear-axle event, where the runner cuts a step off the
    grid) and switches a0 exactly at t = 2 s and ends at the contract's t_end."""
    case = vbi_cases.CASES["ex2_case3"]
    scn = scn_mod.load(ROOT / "scenarios" / "ex2_case3.toml")
    res = scn_mod.run(scn, model, progress=False)
    assert res["time"][-1] == pytest.approx(case.t_end, abs=1e-9)
    ev = dict((round(t, 9), m) for t, m in res.events)
    assert any(abs(t - case.t_accel_end) < 1e-12 for t in ev)
    assert any(abs(t - case.t_rear_leaves) < 1e-9 for t in ev)
    ref = run_case("ex2_case3")
    t = res["time"]
    on_grid = np.isclose(t / 1e-3, np.round(t / 1e-3), atol=1e-6, rtol=0)
    np.testing.assert_allclose(res["vehicle.x"][on_grid], case.x(t[on_grid]), atol=1e-9)
    on_grid &= t < case.t_rear_leaves
    tr = ref["time"]
    common = np.intersect1d(np.round(t[on_grid], 9), np.round(tr, 9))
    assert len(common) > 4100
    ia = np.searchsorted(np.round(t, 9), common)
    ib = np.searchsorted(np.round(tr, 9), common)
    for name in ("vehicle.x", "vehicle.v", "sensor[1].w", "sensor[2].u", "vehicle.v3",
                 "vehicle.phi", "contact.R1", "pier[1].V"):
        a, b = res[name][ia], ref[name][ib]
        scale = np.max(np.abs(b))
        assert np.max(np.abs(a - b)) <= 1e-9 * scale, name


def test_position_segment_switches_exactly_at_the_position(model):
    """a0 = -4 until x = 50 m (off the output grid), then 0: the switch happens at the closed-
    form time and the speed afterwards is sqrt(v0^2 - 2 * 4 * 50)."""
    v0 = 30.0
    scn = scn_mod.Scenario(name="pos", parameters={"vehicle.v0": v0},
                           schedule=scn_mod.SegmentSchedule([scn_mod.Segment(-4.0, until_position=50.0),
                                                             scn_mod.Segment(0.0)]),
                           interval=1e-2, stop_time=2.5, rear_off_deck=False)
    res = scn_mod.run(scn, model, progress=False)
    t_sw = (v0 - math.sqrt(v0 * v0 - 400.0)) / 4.0
    (t_ev, _), = res.events
    assert t_ev == pytest.approx(t_sw, abs=1e-12)
    i = int(np.argmin(np.abs(res["time"] - t_sw)))
    assert res["vehicle.x"][i] == pytest.approx(50.0, abs=1e-9)
    assert res["vehicle.v"][-1] == pytest.approx(math.sqrt(v0 * v0 - 400.0), abs=1e-9)
    assert np.all(res["a0"][res["time"] > t_sw + 1e-9] == 0.0)


def test_a_loaded_scenario_runs_the_same_every_time(model, tmp_path):
    """A schedule keeps where it is (the segment, the controller's sample); run() starts it
    again at t = 0, so running one Scenario object twice (a sweep does) gives the same run.
    Before the reset the second run stayed in the last segment and never braked."""
    segments = scn_mod.Scenario(name="twice", parameters={"vehicle.v0": 30.0},
                                schedule=scn_mod.SegmentSchedule(
                                    [scn_mod.Segment(0.0, until_time=0.5),
                                     scn_mod.Segment(-4.0, until_speed=20.0),
                                     scn_mod.Segment(0.0)]),
                                interval=1e-2, stop_time=4.0, rear_off_deck=False)
    (tmp_path / "v.csv").write_text("time,v\n0,30\n1,30\n2,25\n")
    (tmp_path / "v.toml").write_text(
        '[parameters]\n"vehicle.v0" = 30.0\n[drive_cycle]\nfile = "v.csv"\nkind = "speed"\n'
        '[output]\ninterval = 0.01\n[stop]\ntime = 2.0\n')
    for scn in (segments, scn_mod.load(tmp_path / "v.toml")):
        first = scn_mod.run(scn, model, progress=False)
        second = scn_mod.run(scn, model, progress=False)
        assert first.events == second.events
        np.testing.assert_array_equal(first.data, second.data)
    assert len(scn_mod.run(segments, model, progress=False).events) == 2


def test_drive_cycles(model, tmp_path):
    """a0(t) table: v(t) = v0 + integral of the polyline (ramped exactly); speed table: the P
    controller follows it within 0.1 m/s after the transients."""
    (tmp_path / "a0.csv").write_text("time,a0\n0,0\n1,-4\n2,-4\n3,0\n")
    (tmp_path / "a0.toml").write_text(
        'name = "a0cycle"\n[parameters]\n"vehicle.v0" = 30.0\n'
        '[drive_cycle]\nfile = "a0.csv"\nkind = "a0"\n[output]\ninterval = 0.01\n'
        '[stop]\ntime = 3.5\n')
    res = scn_mod.run(scn_mod.load(tmp_path / "a0.toml"), model, progress=False)
    t = res["time"]
    dv = np.interp(t, [0, 1, 2, 3, 3.5], [0, -2, -6, -8, -8])  # integral of the polyline
    dv = np.where(t <= 1, -2 * t * t, dv)
    dv = np.where((t > 2) & (t <= 3), -6 - 4 * (t - 2) + 2 * (t - 2) ** 2, dv)
    np.testing.assert_allclose(res["vehicle.v"], 30.0 + dv, atol=1e-9)

    (tmp_path / "v.csv").write_text("time,v\n0,30\n1,30\n4,20\n6,20\n")
    (tmp_path / "v.toml").write_text(
        'name = "vcycle"\n[parameters]\n"vehicle.v0" = 30.0\n'
        '[drive_cycle]\nfile = "v.csv"\nkind = "speed"\nkp = 2.0\na_min = -6.0\na_max = 3.0\n'
        'controller_dt = 0.01\n[output]\ninterval = 0.01\n[stop]\ntime = 6.0\n')
    res = scn_mod.run(scn_mod.load(tmp_path / "v.toml"), model, progress=False)
    t = res["time"]
    err = res["vehicle.v"] - np.interp(t, [0, 1, 4, 6], [30, 30, 20, 20])
    # a P controller on a ramp lags by slope / kp = (10/3) / 2 m/s; it settles after the ramp
    assert np.max(np.abs(err[(t > 5.5)])) < 0.1
    assert np.max(np.abs(err)) < 2.0
    assert res["a0"].min() >= -6.0 and res["a0"].max() <= 3.0


def test_speed_cycle_result_carries_the_target_speed(model, tmp_path):
    (tmp_path / "v.csv").write_text("time,v\n0,30\n1,30\n2,25\n")
    (tmp_path / "v.toml").write_text(
        '[parameters]\n"vehicle.v0" = 30.0\n[drive_cycle]\nfile = "v.csv"\nkind = "speed"\n'
        '[output]\ninterval = 0.01\n[stop]\ntime = 2.0\n')
    res = scn_mod.run(scn_mod.load(tmp_path / "v.toml"), model, progress=False)
    np.testing.assert_allclose(res["v_ref"], np.interp(res["time"], [0, 1, 2], [30, 30, 25]))
    assert res.units["v_ref"] == "m/s" and res.units["vehicle.v"] == "m/s"


def test_cli_writes_csv_sidecar_and_plots(fmu_path, tmp_path, monkeypatch, capsys):
    """Run from another folder: the outputs go under ./out/scenarios, with a sidecar JSON of
    units and settings; nothing is written into the checkout."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.toml").write_text(
        'name = "cli"\n[parameters]\n"vehicle.v0" = 25.0\n[[segment]]\na0 = -3.0\n'
        'until_time = 0.5\n[[segment]]\na0 = 0.0\n[output]\ninterval = 0.005\n[stop]\ntime = 1.0\n')
    assert vbi(["simulate", "s.toml", "--fmu", str(fmu_path), "--quiet"]) == 0
    out = tmp_path / "out" / "scenarios"
    data = np.genfromtxt(out / "cli.csv", delimiter=",", names=True, deletechars="")
    assert len(data) == 201 and data["time"][-1] == pytest.approx(1.0)
    assert data["vehicle.v"][-1] == pytest.approx(25.0 - 1.5, abs=1e-12)
    meta = json.loads((out / "cli.json").read_text())
    units = {c["name"]: c["unit"] for c in meta["columns"]}
    assert [c["name"] for c in meta["columns"]] == list(data.dtype.names)
    assert units["time"] == "s" and units["sensor[1].w"] == "m" and units["pier[1].V"] == "N"
    assert meta["settings"]["parameters"] == {"vehicle.v0": 25.0}
    assert meta["settings"]["events"][0]["time"] == pytest.approx(0.5, abs=1e-12)
    for p in ("cli_deck.png", "cli_vehicle.png"):
        assert (out / p).stat().st_size > 10_000


def test_console_script_runs_a_paper_case_by_name(fmu_path, tmp_path):
    """The installed `vbi` command (pip install -e .), a paper case by name, the FMU from
    the environment variable."""
    exe = Path(sys.executable).with_name("vbi")
    env = {"VBI_FMU": str(fmu_path), "PATH": "/usr/bin:/bin"}
    out = subprocess.run([str(exe), "simulate", "ex1_case2", "--out", str(tmp_path), "--quiet",
                          "--no-plots"], capture_output=True, text=True, env=env, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    case = vbi_cases.CASES["ex1_case2"]
    data = np.genfromtxt(tmp_path / "ex1_case2.csv", delimiter=",", names=True, deletechars="")
    assert data["time"][-1] == pytest.approx(case.t_end, abs=1e-9)
    # ex1 case 2 leaves the 40 m deck (t = 1.70 s) before its a0 switch (t = 5 s)
    assert f"event t = {case.t_rear_leaves:.6f} s: rear axle leaves the deck" in out.stdout


@pytest.mark.parametrize("text, cycle", [
    # segments and the stop rules
    ('name = "seg"\n[parameters]\n"vehicle.v0" = 20.0\n[[segment]]\na0 = -4.0\n'
     'until_speed = 0.0\n[[segment]]\na0 = 0.0\n', None),
    # a drive cycle from a file, which the rerun does not need
    ('name = "dc"\n[drive_cycle]\nfile = "a0.csv"\n[output]\ninterval = 0.002\n'
     '[stop]\ntime = 3.5\n', "time,a0\n0,0\n1,-4\n2,-4\n3,0\n"),
])
def test_a_run_is_repeated_from_its_json_alone(tmp_path, fmu_path, model, capsys, text,
                                               cycle):
    """14: the JSON beside the CSV records the whole run (schedule, stop rule, every start
    value, the FMU and its GUID): `vbi simulate --from` repeats it, to the bit, with the
    scenario file and the drive-cycle CSV gone."""
    work = tmp_path / "work"
    work.mkdir()
    (work / "s.toml").write_text(text)
    if cycle:
        (work / "a0.csv").write_text(cycle)
    assert vbi(["simulate", str(work / "s.toml"), "--fmu", str(fmu_path), "--quiet",
                "--no-plots", "--out", str(tmp_path / "first")]) == 0
    name = text.split('"')[1]
    meta = json.loads((tmp_path / "first" / f"{name}.json").read_text())["settings"]
    assert meta["fmu_guid"].startswith("{") and meta["fmu"] == str(fmu_path.resolve())
    assert set(meta["run"]["parameters"]) == set(model.parameters)  # every start value
    for p in work.iterdir():
        p.unlink()
    assert vbi(["simulate", "--from", str(tmp_path / "first" / f"{name}.json"), "--quiet",
                "--no-plots", "--out", str(tmp_path / "again")]) == 0
    first = (tmp_path / "first" / f"{name}.csv").read_bytes()
    assert (tmp_path / "again" / f"{name}.csv").read_bytes() == first

"""`vbi sweep` of a traffic scenario: convoys braking together (vbi.convoy) on a slot FMU.

Checked against what does not share the sweep's code: linear superposition (a convoy of moving
forces is the sum of its vehicles run one at a time), the closed form of the convoy's averaged
motion (every vehicle brakes at the same instant, so the gaps stay), and the refusals."""
from __future__ import annotations

import json

import numpy as np
import pytest

import figure_checks
from vbi import convoy, sweep
from vbi.cli import main as vbi
from vbi.scenario import traffic

FORCES = """kind = "moving_force"
mass = 20000.0
[[axle]]
P = 100e3
d = 0.0
[[axle]]
P = 96.2e3
d = 4.5
"""
TRUCKS = """name = "trucks"
[parameters]
"sensor[1].x" = 20.0
"sensor[2].x" = 60.0
"sensor[3].x" = 100.0
[[vehicle]]
kind = "three_axle"
"""
V0, DECEL, X_BRAKE = 20.0, 4.0, 50.0


def point(count, gap, **kw):
    return {"count": count, "gap": gap, "v0": V0, "decel": DECEL, "x_brake": X_BRAKE,
            "seed": 1, "Gd": 0.0, "params": {}, **kw}


@pytest.fixture(scope="module")
def forces(tmp_path_factory, slot_fmu_path):
    """(model, vehicle definitions, lengths) of a two-axle moving-force vehicle file."""
    d = tmp_path_factory.mktemp("convoy")
    (d / "force.toml").write_text(FORCES)
    (d / "forces.toml").write_text('name = "forces"\n[[vehicle]]\nfile = "force.toml"\n')
    model = sweep.model_from_bytes(slot_fmu_path.read_bytes())
    defs, base, notes = convoy.vehicles_of_scenario(d / "forces.toml")
    assert base == {} and notes == []
    return model, defs, convoy.lengths(model, defs, base)


def on_grid(res):
    t = res["time"]
    return np.abs(t / 1e-3 - np.round(t / 1e-3)) < 1e-6


def test_convoy_of_moving_forces_is_the_sum_of_its_vehicles(forces):
    """Moving forces load a linear bridge at prescribed positions, so three of them together
    give the sum of the three run one at a time (each alone, with its own x0 and the same
    schedule, to the convoy's end time). Every event of this point is on the 1 ms grid (the
    braking at 2.5 s, the stops at 7.5 s, all on the deck), so the runs take the same steps and
    differ by rounding only: 1e-9 of each channel's peak over 8,000 steps (measured 4e-11)."""
    model, defs, length_of = forces
    assert length_of == [4.5]
    scn = convoy.scenario_of(point(3, 12.0), defs, length_of, {})
    assert [v.x0 for v in scn.vehicles] == [0.0, -16.5, -33.0]
    together = traffic.run(scn, model)
    g = on_grid(together)
    t_end = together["time"][g][-1]
    channels = [n for n in together.names if n.startswith(("pier[", "sensor["))
                and n.endswith((".V", ".M", ".w", ".u"))]
    total = dict.fromkeys(channels, 0.0)
    for v in scn.vehicles:
        alone = convoy._scenario(defs, [v.x0], V0, DECEL, X_BRAKE / V0, {})
        alone.stop_time = t_end
        r = traffic.run(alone, model)
        assert np.array_equal(r["time"][on_grid(r)], together["time"][g])
        for n in channels:
            total[n] = total[n] + r[n][on_grid(r)]
    worst = max(np.max(np.abs(together[n][g] - total[n])) / np.max(np.abs(together[n]))
                for n in channels)
    assert worst < 1e-9, worst


def test_the_convoy_brakes_together_and_keeps_its_gaps(forces, slot_fmu_path):
    """Vehicle k starts `gap` behind the last axle of vehicle k-1 and all brake when vehicle 1
    reaches x_brake: x_k(t) = x0_k + v0 t - decel (t - t_b)²/2 until v = 0 (closed form, to
    rounding, 1e-9 m), so the gaps stay as they were; the peaks the sweep reports are those of
    this run."""
    model, defs, length_of = forces
    p = point(3, 7.0)
    res = traffic.run(convoy.scenario_of(p, defs, length_of, {}), model)
    t = res["time"]
    t_b, t_s = X_BRAKE / V0, X_BRAKE / V0 + V0 / DECEL
    for k in range(3):
        x0 = -k * (4.5 + 7.0)
        tb = np.clip(t - t_b, 0.0, t_s - t_b)
        want = x0 + V0 * np.minimum(t, t_b) + V0 * tb - DECEL * tb ** 2 / 2
        assert np.max(np.abs(res[f"vehicle[{k + 1}].x"] - want)) < 1e-9, k
    gap = res["vehicle[1].x"] - 4.5 - res["vehicle[2].x"]
    assert np.max(np.abs(gap - 7.0)) < 1e-9
    got = convoy.run_point(slot_fmu_path.read_bytes(), p, {}, defs, length_of)
    shear = sum(res[f"pier[{k}].V"] for k in range(1, 5))
    assert got["V_sum"] == pytest.approx(np.max(np.abs(convoy.centred_average(t, shear))),
                                         rel=1e-12)
    assert got["w"] == max(np.max(np.abs(res[f"sensor[{k}].w"])) for k in range(1, 6))


def test_sweep_writes_the_convoy_factors(tmp_path, capsys, slot_fmu_path):
    """The CLI end to end on three-axle trucks: one and three of them, the factor of the
    one-vehicle rows is 1, and dask gives what the serial run gives, to the bit."""
    scenario = tmp_path / "trucks.toml"
    scenario.write_text(TRUCKS)
    tables = {}
    for how in (["--serial"], ["--workers", "2"]):
        out = tmp_path / how[0].strip("-")
        rc = vbi(["sweep", str(scenario), "--fmu", str(slot_fmu_path), "--vehicles", "1,3",
                  "--gap", "10,30", "--v0", "20", "--decel", "4", "--x-brake", "40",
                  "--out", str(out), *how])
        text = capsys.readouterr().out
        assert rc == 0, text
        assert "3 points" in text and "factor up to" in text, text
        tables[how[0]] = np.genfromtxt(out / "convoy.csv", delimiter=",", names=True)
        assert (out / "convoy.png").is_file()
    serial, dask = tables["--serial"], tables["--workers"]
    assert np.array_equal(serial, dask)
    assert list(serial["count"]) == [1, 3, 3] and list(serial["gap"]) == [0, 10, 30]
    assert np.all(serial["factor_V_sum"][serial["count"] == 1] == 1.0)
    assert np.all(serial["factor_V_sum"][serial["count"] == 3] > 1.0)
    settings = json.loads((tmp_path / "serial" / "convoy.json").read_text())
    assert settings["settings"]["lengths_m"][0] > 0


@pytest.mark.parametrize("args, expected", [
    (["--vary", "vehicle.x0=0,5"], "the sweep sets it"),
    (["--vary", "vehicle[2].m3=1e4"], "varies every vehicle alike"),
    (["--vehicles", "9"], "python3 scripts/build_fmu.py --vehicles 9"),
    (["--gap", "-1"], "must be >= 0 m"),
    (["--x-brake", "500"], "on the deck"),
])
def test_refused_with_the_reason(tmp_path, capsys, slot_fmu_path, args, expected):
    scenario = tmp_path / "trucks.toml"
    scenario.write_text(TRUCKS)
    rc = vbi(["sweep", str(scenario), "--fmu", str(slot_fmu_path), "--serial", "--out",
              str(tmp_path / "out"), "--v0", "20", "--decel", "4", *args])
    err = capsys.readouterr().err
    assert rc != 0 and expected in err, err


def test_default_fmu_and_single_vehicle_scenario_are_refused(tmp_path, capsys, fmu_path):
    scenario = tmp_path / "trucks.toml"
    scenario.write_text(TRUCKS)
    rc = vbi(["sweep", str(scenario), "--fmu", str(fmu_path), "--serial"])
    err = capsys.readouterr().err
    assert rc != 0 and "it is the default FMU" in err and "--vehicles" in err, err
    single = tmp_path / "single.toml"
    single.write_text('[parameters]\n"vehicle.m3" = 2e4\n')
    rc = vbi(["sweep", str(single), "--fmu", str(fmu_path), "--serial", "--gap", "5"])
    err = capsys.readouterr().err
    assert rc != 0 and "--vehicles and --gap are for a convoy sweep" in err, err


def test_schedules_of_the_scenario_are_said_to_be_replaced(tmp_path, capsys, slot_fmu_path):
    scenario = tmp_path / "trucks.toml"
    scenario.write_text(TRUCKS + "v0 = 25.0\n[[vehicle.segment]]\na0 = -3.0\n")
    rc = vbi(["sweep", str(scenario), "--fmu", str(slot_fmu_path), "--serial",
              "--vehicles", "1", "--v0", "20", "--decel", "4", "--x-brake", "40",
              "--out", str(tmp_path / "out")])
    captured = capsys.readouterr()
    assert rc == 0, captured.err
    assert "segment, v0 are not used: the sweep sets" in captured.err, captured.err


def test_figure_reads():
    """The figure (synthetic rows) as figure_checks reads it: nothing cut off or overlapping."""
    rows = []
    for n, gaps in ((1, [0.0]), (3, [5.0, 20.0, 50.0]), (5, [5.0, 20.0, 50.0])):
        for g in gaps:
            rows.append({"count": n, "gap": g, "V_sum": 1e5 * n * (1 + 1 / (1 + g)),
                         "V": 6e4 * n ** 0.5, "w": 0.02 * (1 + 0.1 * n)})
    fig = convoy.figure(rows)
    assert figure_checks.problems(fig) == []

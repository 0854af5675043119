"""Traffic scenarios ([[vehicle]] tables) through `vbi simulate` on an FMU with vehicle slots
(vbi.scenario.traffic): the refusal that names the build command, each vehicle's own schedule
against the closed form of its averaged motion, and one vehicle in slot 1 against the
single-vehicle runner on the default FMU (the same equations: agreement to rounding)."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT
from vbi import scenario as scn_mod
from vbi.cli import main as vbi
from vbi.fmu import Model

TWO = """name = "two"
[[vehicle]]
kind = "two_axle"
x0 = 0.0
v0 = 20.0
[[vehicle.segment]]
a0 = -5.0
until_speed = 0.0
[[vehicle.segment]]
a0 = 0.0
[[vehicle]]
kind = "two_axle"
x0 = -30.0
v0 = 25.0
parameters = { m3 = 30000.0 }
[[vehicle.segment]]
a0 = 0.0
[output]
interval = 1e-3
[stop]
tail = 0.2
"""


def write(tmp_path, text: str, name: str = "scenario.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_default_fmu_is_refused_with_the_build_command(tmp_path, capsys, fmu_path):
    rc = vbi(["simulate", str(write(tmp_path, TWO)), "--fmu", str(fmu_path), "--out",
              str(tmp_path / "out"), "--no-plots"])
    err = capsys.readouterr().err
    assert rc != 0
    assert "2 vehicles" in err and "python3 scripts/build_fmu.py --vehicles 2" in err, err


def test_each_vehicle_follows_its_own_schedule(tmp_path, capsys, slot_fmu_path):
    """Vehicle 1 brakes at 5 m/s2 from 20 m/s to rest on the deck, x = 40 m (closed form
    v0²/2a); vehicle 2 cruises at 25 m/s and leaves the deck; the run stops 0.2 s after the
    last of them is done. Positions are the averaged motion integrated in closed form by the
    FMU: they agree to rounding (1e-9 m)."""
    out = tmp_path / "out"
    rc = vbi(["simulate", str(write(tmp_path, TWO)), "--fmu", str(slot_fmu_path), "--out",
              str(out)])
    text = capsys.readouterr().out
    assert rc == 0, text
    assert "vehicle 1: at rest for good at x = 40 m" in text, text
    assert "vehicle 2: its last axle leaves the deck" in text, text
    assert (out / "two_traffic.png").is_file()
    res = np.genfromtxt(out / "two.csv", delimiter=",", names=True, deletechars="")
    t = res["time"]
    x1 = np.where(t < 4.0, 20.0 * t - 2.5 * t * t, 40.0)
    np.testing.assert_allclose(res["vehicle[1].x"], x1, atol=1e-9)
    np.testing.assert_allclose(res["vehicle[2].x"], -30.0 + 25.0 * t, atol=1e-9)
    assert np.all(res["vehicle[3].x"] == 0.0), "the empty slot"
    m = Model(slot_fmu_path)
    deck = m.start("bridge.nSpans") * m.start("bridge.spanLength")
    m.close()
    length = res["vehicle[2].length"][0]
    t_off = (deck + length + 30.0) / 25.0
    assert t[-1] == pytest.approx(max(t_off, 4.0) + 0.2, abs=1e-9)


def test_one_vehicle_in_slot_1_equals_the_default_runner(tmp_path, slot_fmu_path, model):
    """ex2 case 3 as a traffic scenario with one vehicle equals scenarios/ex2_case3.toml on the
    default FMU, output by output, to 1e-9 of each channel's peak (the same equations and
    steps; the traffic run stops on the last axle's exit plus the tail, as the single run)."""
    single = scn_mod.load(ROOT / "scenarios" / "ex2_case3.toml")
    ref = scn_mod.run(single, model, progress=False)
    text = """name = "one"
[[vehicle]]
kind = "two_axle"
v0 = 40.0
[[vehicle.segment]]
a0 = -5.0
until_speed = 30.0
[[vehicle.segment]]
a0 = 0.0
[stop]
tail = 0.5
"""
    scn = scn_mod.load(write(tmp_path, text))
    slot_model = Model(slot_fmu_path)
    try:
        res = scn_mod.traffic.run(scn, slot_model)
    finally:
        slot_model.close()
    assert len(res["time"]) == len(ref["time"])
    np.testing.assert_allclose(res["time"], ref["time"], atol=1e-12)
    for a, b in [("vehicle[1].x", "vehicle.x"), ("vehicle[1].v", "vehicle.v"),
                 ("vehicle[1].body.w", "vehicle.v3"), ("vehicle[1].axle[1].R", "contact.R1"),
                 ("sensor[1].w", "sensor[1].w"), ("sensor[3].M", "sensor[3].M"),
                 ("pier[2].V", "pier[2].V")]:
        peak = np.max(np.abs(ref[b]))
        assert np.max(np.abs(res[a] - ref[b])) <= 1e-9 * peak, (a, b)


def test_vehicle_file_relative_to_the_scenario(tmp_path, capsys, slot_fmu_path):
    """A moving-force vehicle from a file beside the scenario: its axle reads its load P."""
    write(tmp_path, 'kind = "moving_force"\n[[axle]]\nP = 120e3\nd = 0\n', "forces.toml")
    text = ('name = "mf"\n[[vehicle]]\nfile = "forces.toml"\nv0 = 10.0\n[[vehicle.segment]]\n'
            'a0 = 0.0\n[stop]\ntime = 0.5\n')
    out = tmp_path / "out"
    rc = vbi(["simulate", str(write(tmp_path, text)), "--fmu", str(slot_fmu_path), "--out",
              str(out), "--no-plots"])
    assert rc == 0, capsys.readouterr()
    res = np.genfromtxt(out / "mf.csv", delimiter=",", names=True, deletechars="")
    np.testing.assert_allclose(res["vehicle[1].axle[1].R"], 120e3, rtol=1e-6)
    assert res["vehicle[1].length"][0] == 0.0


@pytest.mark.parametrize("text, said", [
    ('[[vehicle]]\nkind = "two_axle"\nfile = "x.toml"\n', "give kind"),
    ('[[vehicle]]\nkind = "two_axle"\n', "needs at least one [[vehicle.segment]]"),
    ('[[vehicle]]\nfile = "nowhere.toml"\n[[vehicle.segment]]\na0 = 0\n', "not found"),
    ('[[vehicle]]\nkind = "two_axle"\nspeed = 3\n[[vehicle.segment]]\na0 = 0\n', "speed"),
])
def test_traffic_scenario_mistakes_are_named(tmp_path, text, said):
    with pytest.raises(Exception) as e:
        scn_mod.load(write(tmp_path, text))
    assert said in str(e.value), str(e.value)

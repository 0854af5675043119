"""Inputs that used to run silently wrong (issue 17, items 1-9): each is refused with a message
naming the input and why, or runs with a one-line warning saying what happens instead."""
from __future__ import annotations

import numpy as np
import pytest

from vbi.cli import main as vbi

END = "[[segment]]\na0 = 0.0\n"


def simulate(tmp_path, capsys, text: str, fmu_path, *extra):
    (tmp_path / "s.toml").write_text(text)
    rc = vbi(["simulate", str(tmp_path / "s.toml"), "--fmu", str(fmu_path), "--quiet",
              "--no-plots", "--out", str(tmp_path / "o"), *extra])
    out = capsys.readouterr()
    return rc, out.out, out.err


@pytest.mark.parametrize("item, text, message", [
    # 1: braking written as a positive a0 moves the speed away from until_speed
    (1, '[parameters]\n"vehicle.v0" = 30.0\n[[segment]]\na0 = 5.0\nuntil_speed = 10.0\n' + END,
     "[[segment]] 1 (a0 = 5 until speed = 10) ends at t = 0 s, as soon as it starts: "
     "until_speed = 10 m/s: the speed is 30 m/s"),
    # 1: a position already behind the front axle
    (1, '[parameters]\n"vehicle.x0" = 50.0\n[[segment]]\na0 = -2.0\nuntil_position = 20.0\n'
     + END, "until_position = 20 m is behind the front axle, at x = 50 m"),
    # 2: until_time is absolute: a second segment "for 1 s" after one that ends at 2 s
    (2, '[[segment]]\na0 = -2.0\nuntil_time = 2.0\n[[segment]]\na0 = -1.0\nuntil_time = 1.0\n'
     + END, "[[segment]] 2 (a0 = -1 until time = 1) ends at t = 2 s, as soon as it starts: "
     "until_time = 1 s is an absolute time (from t = 0) and this segment starts at t = 2 s; "
     "for 1 s more write until_time = 3"),
    # 3: a0 is the input the schedule sets
    (3, '[parameters]\n"a0" = -3.0\n' + END, "'a0' is the FMU's input, set every step by the a0 "
     "schedule"),
    # 7: a fixed stop time together with a stop rule
    (7, '[stop]\ntime = 3.0\nrear_off_deck = true\n' + END,
     "[stop] time = 3 and rear_off_deck exclude each other"),
    (7, '[stop]\ntime = 3.0\nstopped = true\n' + END, "[stop] time = 3 and stopped exclude"),
    # 9: case-insensitive first, and only parameters are offered
    (9, '[parameters]\n"Vehicle.V0" = 20.0\n' + END, "(did you mean 'vehicle.v0'?)"),
    (9, '[parameters]\n"vehicle.mass" = 2e4\n' + END, "'vehicle.mass' is not a variable"),
])
def test_refused_with_the_reason(tmp_path, capsys, fmu_path, item, text, message):
    rc, _, err = simulate(tmp_path, capsys, text, fmu_path)
    assert rc == 2 and message in err, (item, err)
    assert "s.toml" in err and err.count("\n") <= 2, err
    assert not (tmp_path / "o").exists()


def test_suggestions_are_parameters_only(model):
    """vehicle.mass: no output (vehicle.a, vehicle.x) is offered for a parameter."""
    from vbi.errors import UserError
    with pytest.raises(UserError) as e:
        model.check_start_values({"vehicle.mass": 2e4}, "here")
    said = str(e.value)
    for n in model.outputs:
        assert f"'{n}'" not in said


@pytest.mark.parametrize("argv, message", [
    (["sweep", "--vo", "20"], "unrecognized arguments: --vo (did you mean '--v0'?) "
     "(see vbi sweep --help)"),
    (["controller", "stop", "--xtarget", "3"], "(did you mean '--x-target'?)"),
])
def test_unknown_option_suggests_the_commands_own(argv, message, capsys):
    with pytest.raises(SystemExit) as e:
        vbi(argv)
    err = capsys.readouterr().err
    assert e.value.code == 2 and message in err, err


@pytest.mark.parametrize("item, text, warning", [
    # 4: solver.dt longer than the output interval is not the substep used
    (4, '[parameters]\n"solver.dt" = 0.05\n' + END + '[stop]\ntime = 0.1\n',
     "solver.dt = 0.05 s has no effect: a communication step is at most the output interval, "
     "0.001 s"),
    # 4: a fine solver.dt under a coarse output interval: the outputs alias the wheel modes
    (4, '[parameters]\n"solver.dt" = 1e-4\n' + END + '[stop]\ntime = 0.1\n',
     "output interval 0.001 s is longer than solver.dt = 0.0001 s: the outputs sample the ~1 "
     "kHz wheel modes without resolving them"),
    # 8: values outside the plausible range of their quantity
    (8, '[parameters]\n"vehicle.x0" = 500.0\n' + END + '[stop]\ntime = 0.1\n',
     "vehicle.x0 = 500 m is past the deck's end (deck length 120 m)"),
    (8, '[parameters]\n"vehicle.m3" = 18.0\n' + END + '[stop]\ntime = 0.1\n',
     "vehicle.m3 = 18 kg is outside the plausible range 300 .. 100000 kg"),
    (8, '[parameters]\n"vehicle.v0" = 25.0\n[drive_cycle]\nfile = "kmh.csv"\nkind = "speed"\n'
     '[stop]\ntime = 0.1\n', "[drive_cycle]: the target speed starts at 90 m/s but "
     "vehicle.v0 = 25 m/s (the table looks like km/h; it needs m/s)"),
    (8, '[[segment]]\na0 = -15.0\nuntil_speed = 20.0\n' + END + '[stop]\ntime = 0.1\n',
     "[[segment]] 1: a0 = -15 m/s2 is beyond +-10 m/s2"),
])
def test_runs_with_a_warning(tmp_path, capsys, fmu_path, item, text, warning):
    (tmp_path / "kmh.csv").write_text("time,v\n0,90\n10,50\n")
    rc, _, err = simulate(tmp_path, capsys, text, fmu_path)
    assert rc == 0, err
    assert f"vbi simulate: warning: {warning}" in err.replace(str(tmp_path / "s.toml") + ": ", "")


def test_plausible_values_give_no_warning(tmp_path, capsys, fmu_path):
    rc, _, err = simulate(tmp_path, capsys, '[parameters]\n"vehicle.v0" = 20.0\n' + END
                          + '[stop]\ntime = 0.1\n', fmu_path)
    assert rc == 0 and err == ""


def test_vehicle_at_rest_on_the_deck_stops_after_the_tail(tmp_path, capsys, fmu_path):
    """6: braked to rest on the deck (20 m/s at -4 m/s2: 5 s, 50 m) under the default stop
    rule: the run ends 0.5 s (the tail) after the stop, not at max_time = 120 s."""
    text = ('name = "rest"\n[parameters]\n"vehicle.v0" = 20.0\n[[segment]]\na0 = -4.0\n'
            'until_speed = 0.0\n' + END)
    rc, out, err = simulate(tmp_path, capsys, text, fmu_path)
    assert rc == 0, err
    assert "event t = 5.000000 s: vehicle at rest for good at x = 50 m" in out, out
    data = np.genfromtxt(tmp_path / "o" / "rest.csv", delimiter=",", names=True, deletechars="")
    assert data["time"][-1] == pytest.approx(5.5, abs=1e-9)
    assert np.all(data["vehicle.v"][data["time"] >= 5.0] == 0.0)


def test_stopped_rule_off_runs_to_max_time(tmp_path, capsys, fmu_path):
    """6: `stopped = false` keeps the rear-axle rule alone, up to max_time (here 6 s)."""
    text = ('name = "rest"\n[parameters]\n"vehicle.v0" = 20.0\n[[segment]]\na0 = -4.0\n'
            'until_speed = 0.0\n' + END + '[stop]\nstopped = false\nmax_time = 6.0\n')
    rc, out, err = simulate(tmp_path, capsys, text, fmu_path)
    assert rc == 0 and "max_time = 6 s reached before the rear axle left the deck" in out, out


def test_a_later_switch_is_not_a_final_rest(tmp_path, capsys, fmu_path):
    """6: at rest with a segment that ends by time (then accelerates): not at rest for good."""
    text = ('name = "go"\n[parameters]\n"vehicle.v0" = 4.0\n[[segment]]\na0 = -4.0\n'
            'until_time = 2.0\n[[segment]]\na0 = 3.0\n[stop]\nmax_time = 30.0\n')
    rc, out, err = simulate(tmp_path, capsys, text, fmu_path)
    assert rc == 0, err
    assert "at rest for good" not in out and "rear axle leaves the deck" in out, out


def test_coarse_output_interval_is_warned_and_not_labelled_filtered(tmp_path, capsys, fmu_path):
    """5: every 0.5 s there is no 20 ms average to take: a warning, and the plots say 'raw'."""
    from vbi import signals
    rc, out, err = simulate(tmp_path, capsys, END + '[output]\ninterval = 0.5\n', fmu_path)
    assert rc == 0
    assert ("warning: output interval 0.5 s: the contact forces and pier shears carry ~1 kHz "
            "wheel modes and the 20 ms average") in err, err
    t = np.arange(0.0, 5.0, 0.5)
    y, label = signals.filtered(t, np.sin(t))
    assert np.array_equal(y, np.sin(t)) and label.startswith("raw samples every 0.5 s")
    t = np.arange(0.0, 1.0, 1e-3)
    y, label = signals.filtered(t, np.sin(2 * np.pi * 1e3 * t / 2.0))  # 500 Hz, 10 per window
    assert label == "20 ms centred moving average" and np.max(np.abs(y[20:-20])) < 0.01


@pytest.mark.parametrize("gd, averaged, raw", [(0.0, False, False), (1e-6, True, True),
                                               (64e-6, True, True)])
def test_impossible_contact_forces_are_warned(tmp_path, capsys, fmu_path, gd, averaged, raw):
    """10: on a rough road the penalty springs pull the wheels down (a tyre cannot pull) with
    forces far beyond the static 98.1 kN: warned, per axle, with the time and the value. On the
    docs' very smooth road (Gd = 1e-6 m3) the raw samples ring by about 17 MN and the 20 ms
    average leaves 0 .. 3 x static too (by -515 kN at worst, docs/model.md); on an ISO 8608
    class B road (Gd = 64e-6 m3) by MN. On the smooth road: no warning."""
    text = (f'name = "road"\n[parameters]\n"road.Gd" = {gd!r}\n"vehicle.v0" = 30.0\n'
            + END + '[stop]\ntime = 1.0\n')
    rc, _, err = simulate(tmp_path, capsys, text, fmu_path)
    assert rc == 0
    for axle in ("contact.R1", "contact.R2"):
        said = f"warning: {axle} (20 ms centred moving average) is "
        assert (said in err) == averaged, err
        assert (f"warning: {axle} (raw samples) is " in err) == raw, err
    if averaged:
        assert "out of 0 .. 3 x static (98.1 kN)" in err and "not physical" in err
    if raw:
        assert "more than 3 x its static 98.1 kN away from it" in err, err

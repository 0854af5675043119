"""Braking controllers in the loop: the Python controllers (vbi.controllers, `vbi controller`)
and the pythonfmu controller FMU coupled by vbi.cosim (`vbi cosim`) with step rejection."""
from __future__ import annotations

import json

import numpy as np
import pytest

from vbi import controllers
from vbi import cosim as cosim_master
from vbi.braking_law import stopping_distance
from vbi.cli import main as vbi


@pytest.fixture(scope="module")
def controller_fmu(tmp_path_factory):
    return cosim_master.build_controller(tmp_path_factory.mktemp("ctl") / "BrakeController.fmu",
                                         force=True)


@pytest.mark.parametrize("v0, x_target, dt", [(20.0, 100.0, 0.01), (30.0, 200.0, 0.02),
                                              (20.0, 100.0, 0.001)])
def test_stop_at_target_within_limits(model, v0, x_target, dt):
    a_max, j_max = 6.0, 5.0
    ctl, res = controllers.stop_at_target(model, x_target, v0, 3.0, a_max, j_max, dt)
    err = res["vehicle.x"][-1] - x_target
    print(f"stop v0 = {v0}, target {x_target}, dt {dt}: error {err:+.3e} m")
    assert abs(err) < 0.1
    assert res["vehicle.v"][-1] == 0.0
    assert res["a0"].min() >= -a_max - 1e-12
    # a0 is continuous and piecewise linear: its change per step is at most j_max dt
    assert np.max(np.abs(np.diff(res["a0"][:-1]))) <= j_max * dt * (1 + 1e-12)
    # braking started where the planned (jerk-limited) stopping distance says
    x_ev = res["vehicle.x"][int(round(ctl.t_event / dt))]
    assert x_target - x_ev == pytest.approx(stopping_distance(v0, 3.0, j_max), abs=v0 * dt)


def test_stop_that_needs_more_than_a_max_overshoots(model):
    """A target too close for a_max: the controller saturates and the vehicle overshoots (so
    the accuracy test above can fail)."""
    ctl, res = controllers.stop_at_target(model, 30.0, 30.0, 3.0, 4.0, 5.0, 0.01)
    assert res["a0"].min() == pytest.approx(-4.0)
    assert res["vehicle.x"][-1] - 30.0 > 50.0


def test_speed_tracking(model):
    ctl, res = controllers.track_speed(model, controllers.speed_profile, v0=30.0)
    e = res["vehicle.v"] - res["v_ref"]
    assert np.sqrt(np.mean(e * e)) < 0.3
    assert abs(e[-1]) < 0.01
    assert controllers.check_track(controllers.speed_profile, 30.0, 4.0, 10.0, 2.0, 0.01,
                                   14.0) == []


def test_tracking_honours_tight_limits_and_says_it_lags(model):
    """--a-max 1 --j-max 2: the profile needs 3 m/s2, so a warning; a0 stays within +-1 and
    moves at most 2 m/s3 (the limits given, not the defaults); the speed lags behind the ramp
    by about (3 - 1) m/s2 x 5 s = 10 m/s at its end."""
    warnings = controllers.check_track(controllers.speed_profile, 30.0, 1.0, 2.0, 2.0, 0.01, 14.0)
    assert len(warnings) == 1 and "3 m/s2 > --a-max 1" in warnings[0]
    ctl, res = controllers.track_speed(model, controllers.speed_profile, v0=30.0, a_max=1.0,
                                       j_max=2.0)
    assert np.max(np.abs(res["a0"])) <= 1.0 + 1e-12
    assert np.max(np.abs(res["slope"])) <= 2.0 + 1e-12
    assert np.max(np.abs(np.diff(res["a0"][:-1]))) <= 2.0 * 0.01 * (1 + 1e-12)
    e = res["vehicle.v"] - res["v_ref"]
    assert 8.0 < np.max(e) < 10.5


def test_unreachable_stop_is_warned_and_overshoots_as_predicted(model):
    """--x-target 10 --v0 30: stopping at a_max 6 with j_max 5 takes 84.6 m; the warning says
    so, and the vehicle stops within a control step's travel of that prediction."""
    need = stopping_distance(30.0, 6.0, 5.0)
    (w,) = controllers.check_stop(10.0, 30.0, 3.0, 6.0, 5.0, 0.01)
    assert f"takes {need:.2f} m" in w and "overshoot" in w
    ctl, res = controllers.stop_at_target(model, 10.0, 30.0, 3.0, 6.0, 5.0, 0.01)
    assert res["vehicle.x"][-1] == pytest.approx(need, abs=30.0 * 0.01 * 2)
    assert controllers.check_stop(100.0, 20.0, 3.0, 6.0, 5.0, 0.01) == []


@pytest.mark.parametrize("argv, message", [
    (["stop", "--v0", "0"], "--v0 0: must be > 0 m/s"),
    (["stop", "--a-max", "2", "--a-brake", "3"], "--a-max 2 < --a-brake 3"),
    (["stop", "--x-target", "-5"], "--x-target -5: must be ahead of the front axle"),
    (["stop", "--dt", "0"], "--dt 0: must be > 0 s"),
    (["track", "--j-max", "0"], "--j-max 0: must be > 0 m/s3"),
])
def test_controller_option_errors(argv, message, capsys):
    assert vbi(["controller", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") <= 2, err


def test_controller_cli_writes_under_out(fmu_path, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert vbi(["controller", "stop", "--fmu", str(fmu_path), "--x-target", "10",
                "--v0", "30"]) == 0
    cap = capsys.readouterr()
    assert "warning: the target x = 10 m cannot be reached" in cap.err
    for f in ("controller_stop.csv", "controller_stop.json", "controller_stop.png"):
        assert (tmp_path / "out" / "controller" / f).is_file()


def test_cosim_rollback_locates_the_event_and_replays_bit_identically(model, controller_fmu):
    """The braking event inside a 10 ms macro step is rejected, both FMUs are rolled back and
    the step is retaken to the event time; a run that takes the same (short) steps from the
    start, without rollback, gives bit-identical outputs at every point (both FMUs restore
    their state exactly)."""
    v0, x_target, H = 20.0, 100.0, 0.01
    a = cosim_master.run(model, controller_fmu, v0=v0, x_target=x_target, H=H, rollback=True)
    assert len(a["rejected"]) >= 1
    t_event = (x_target - stopping_distance(v0, 3.0, 5.0)) / v0
    # the a0 ramp (slope < 0, from a0 = 0) starts at the event time
    i = int(np.argmax(a["slope"] < 0))
    assert a["time"][i] == pytest.approx(t_event, abs=1e-9)
    assert abs(a["vehicle.x"][-1] - x_target) < 0.1
    b = cosim_master.run(model, controller_fmu, v0=v0, x_target=x_target, H=H, rollback=False,
                         steps=a["steps"])
    assert len(b["time"]) == len(a["time"])
    assert np.array_equal(a["time"], b["time"])
    for name in model.outputs + ["a0", "slope"]:
        assert np.array_equal(a[name], b[name]), name
    # and without the retake the event is late (on the grid): the runs differ
    c = cosim_master.run(model, controller_fmu, v0=v0, x_target=x_target, H=H, rollback=False)
    j = int(np.argmax(c["slope"] < 0))
    assert c["time"][j] - t_event > 1e-4


@pytest.mark.parametrize("argv", [
    ["controller", "stop", "--x-target", "80", "--set", "vehicle.m3=2.5e4"],
    ["controller", "track", "--t-end", "2", "--scenario", "{scn}"],
    ["cosim", "--x-target", "80", "--set", "vehicle.m3=2.5e4"],
])
def test_start_values_for_controller_and_cosim(argv, tmp_path, fmu_path):
    """21: --set NAME=VALUE and --scenario FILE reach the bridge FMU: a 25 t body puts
    (m1 + m3 D2 / D) g = (1000 + 12 500) 9.81 N on each axle at t = 0."""
    (tmp_path / "s.toml").write_text('[parameters]\n"vehicle.m3" = 25000.0\n')
    argv = [a.format(scn=tmp_path / "s.toml") for a in argv]
    assert vbi([*argv, "--fmu", str(fmu_path), "--out", str(tmp_path / "o")]) == 0
    csv = next((tmp_path / "o").glob("*.csv"))
    data = np.genfromtxt(csv, delimiter=",", names=True, deletechars="")
    assert data["contact.R1"][0] == pytest.approx((1000 + 12500) * 9.81, rel=1e-9)
    meta = json.loads(csv.with_suffix(".json").read_text())["settings"]
    assert meta["start_values"] == {"vehicle.m3": 25000.0}


def test_track_a_speed_profile_from_a_csv(tmp_path, fmu_path):
    """21: controller track --profile: v_ref is the table (linear between rows) and the speed
    follows it: after the ramp (-2.5 m/s2, within the 4 m/s2 limit) it settles on 15 m/s."""
    (tmp_path / "p.csv").write_text("time,v\n0,25\n2,25\n6,15\n10,15\n")
    assert vbi(["controller", "track", "--profile", str(tmp_path / "p.csv"), "--v0", "25",
                "--t-end", "10", "--fmu", str(fmu_path), "--out", str(tmp_path / "o")]) == 0
    d = np.genfromtxt(tmp_path / "o" / "controller_track.csv", delimiter=",", names=True,
                      deletechars="")
    np.testing.assert_allclose(d["v_ref"], np.interp(d["time"], [0, 2, 6, 10], [25, 25, 15, 15]))
    assert np.max(np.abs(d["vehicle.v"] - 15.0)[d["time"] > 8.0]) < 0.01


def test_set_refuses_what_the_command_sets(capsys, fmu_path):
    rc = vbi(["controller", "stop", "--set", "vehicle.v0=3", "--fmu", str(fmu_path)])
    assert rc == 2 and "--set vehicle.v0: this command sets it from its own option (--v0)" \
        in capsys.readouterr().err

"""Braking controllers in the loop: the Python controllers (scripts/controllers.py) and the
pythonfmu controller FMU coupled by scripts/cosim_master.py with step rejection."""
from __future__ import annotations

import sys

import numpy as np
import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import controllers  # noqa: E402
import cosim_master  # noqa: E402
from vbi.braking_law import TrackSpeed, stopping_distance  # noqa: E402
from vbi.fmu import Model  # noqa: E402


@pytest.fixture(scope="module")
def model(fmu_path, unzipdir):
    return Model(fmu_path, unzipdir=unzipdir)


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
    ctl = TrackSpeed(controllers.speed_profile)
    res = controllers.run_closed_loop(model, ctl, {"vehicle.v0": 30.0}, 0.01, t_max=14.0)
    e = res["vehicle.v"] - controllers.speed_profile(res["time"])
    assert np.sqrt(np.mean(e * e)) < 0.3
    assert abs(e[-1]) < 0.01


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

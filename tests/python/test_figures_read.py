"""Issue 17 item 13: the figures the tools write, as an engineer reads them, checked on the
matplotlib objects at the size written (figure_checks): no text cut off, no legend or text over
the curves, events marked and named once, units that read, titles that say what was done.

The data are synthetic (no FMU): curves that reach the top right of every panel, where a
legend in the corner would cover them, and events at one instant and near the end."""
from __future__ import annotations

import numpy as np
import pytest

import figure_checks
from vbi import controllers, plots, sweep
from vbi.braking_law import StopAtTarget
from vbi.cli.options import stop_error
from vbi.scenario.running import Result

OUTPUTS = (["vehicle.x", "vehicle.v", "vehicle.a", "vehicle.v3", "vehicle.phi", "vehicle.u3",
            "contact.R1", "contact.R2", "contact.R1x", "contact.R2x"]
           + [f"sensor[{k}].{q}" for k in range(1, 5) for q in "wuaM"]
           + [f"pier[{k}].{q}" for k in range(1, 5) for q in "VM"])
SENSORS = {"sensor[1]": 20.0, "sensor[2]": 60.0, "sensor[3]": 100.0, "sensor[4]": 120.0}


def synthetic(t_end=7.0, dt=1e-3, events=(), v_ref=False):
    """A Result whose every channel rises to its maximum at the end of the run, with wheel-mode
    noise, braking from 20 m/s at 4 m/s2 after 1.5 s to a stop at x = 80 m."""
    t = np.arange(0.0, t_end + dt / 2, dt)
    ramp = t / t_end
    cols = {"time": t}
    v = np.clip(20.0 - 4.0 * np.clip(t - 1.5, 0.0, None), 0.0, None)
    cols["vehicle.v"] = v
    cols["vehicle.x"] = np.concatenate(([0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * dt)))
    cols["a0"] = np.where((t >= 1.5) & (v > 0), -4.0, 0.0)
    cols["vehicle.a"] = cols["a0"]
    for k, n in enumerate(OUTPUTS):
        if n not in cols:
            scale = {"contact": 1e5, "pier[": 1e5, "sensor": 1e-2}.get(n[:7], 1e-2)
            if ".M" in n:
                scale = 1e6
            cols[n] = scale * (ramp ** 2 + 0.05 * np.sin(2 * np.pi * (1.3 + k) * t)
                               + 0.01 * np.sin(2 * np.pi * 480.0 * t))
    if v_ref:
        cols["v_ref"] = np.clip(20.0 - 4.0 * np.clip(t - 1.0, 0.0, None), 0.0, None)
    names = ["time", "a0"] + OUTPUTS + (["v_ref"] if v_ref else [])
    return Result(names, np.column_stack([cols[n] for n in names]), list(events), {})


STOP_EVENTS = [
    (1.5, "segment 1 (a0 = 0 until position = 30) ends; now a0 = -4 until speed = 0"),
    (6.5, "segment 2 (a0 = -4 until speed = 0) ends; now a0 = 0 until the stop"),
    (6.5, "vehicle at rest for good at x = 80 m (v = 0, a0 = 0 <= 0, no switch left); stop "
          "after the 0.5 s tail"),
]


def annotations(ax) -> list[str]:
    return [t.get_text() for t in ax.texts]


def test_event_names_are_short_and_events_at_one_instant_share_a_label():
    assert plots.event_label(STOP_EVENTS[0][1]) == "a0 → -4 m/s²"
    assert plots.event_label(STOP_EVENTS[2][1]) == "at rest, x = 80 m"
    assert plots.event_label("rear axle leaves the deck (x = 134 m)") == "rear axle leaves deck"
    assert plots.event_label("max_time = 120 s reached before the rear axle left the deck") \
        == "max_time = 120 s reached"
    assert plots.event_groups(STOP_EVENTS, 7.0) == [
        (1.5, "a0 → -4 m/s²"), (6.5, "a0 → 0 m/s²; at rest, x = 80 m")]
    # 0.5 s apart on a 7 s axis: two labels
    assert len(plots.event_groups([(1.0, "a"), (1.5, "b")], 7.0)) == 2


def test_scenario_figures_keep_every_text_clear(tmp_path):
    """A braking to a stop at the end of the run: both figures pass every check, the events
    are named once each above the top panels, piers and sensors with their x, the piers the
    FMU does not output named with theirs."""
    res = synthetic(events=STOP_EVENTS)
    pier_x = {f"pier[{k}].V": 30.0 * (k - 1) for k in range(1, 7)}
    deck, vehicle = plots.scenario_figures(res, SENSORS, "stop", 30.0, pier_x, 150.0)
    for fig in (deck, vehicle):
        assert figure_checks.problems(fig) == []
    assert annotations(deck.axes[0]) == ["a0 → -4 m/s²", "a0 → 0 m/s²; at rest, x = 80 m"]
    assert annotations(vehicle.axes[0]) == annotations(vehicle.axes[1]) == annotations(
        deck.axes[0])
    assert all(not annotations(a) for a in deck.axes[1:] + vehicle.axes[2:])
    piers = deck.axes[4]
    assert [t.get_text() for t in piers.get_legend().get_texts()] == [
        f"pier[{k}].V (x = {30 * (k - 1)} m)" for k in range(1, 5)]
    assert "piers 5, 6 (x = 120, 150 m) not shown" in piers.get_title()
    assert [t.get_text() for t in deck.axes[0].get_legend().get_texts()] == [
        f"{k}.w (x = {x:g} m)" for k, x in SENSORS.items()]
    position = vehicle.axes[6]
    assert [t.get_text() for t in position.get_legend().get_texts()] == [
        "front axle x", "deck end, x = 150 m"]
    for fig in (deck, vehicle):
        for a in fig.axes:
            assert a.get_ylabel(), a.get_title()
    plots.plt.close("all")


def test_a_speed_cycle_draws_its_target_and_a_one_time_stop_its_exit():
    res = synthetic(events=[(4.88, "rear axle leaves the deck (x = 134 m)")], v_ref=True)
    deck, vehicle = plots.scenario_figures(res, SENSORS, "cycle", 30.0, None, 120.0)
    assert figure_checks.problems(vehicle) == [] and figure_checks.problems(deck) == []
    assert [t.get_text() for t in vehicle.axes[5].get_legend().get_texts()] == [
        "v (vehicle)", "v_ref (target speed)"]
    assert annotations(deck.axes[0]) == ["rear axle leaves deck"]
    plots.plt.close("all")


def test_the_u_panel_says_when_the_sensors_coincide():
    res = synthetic()
    for k in range(2, 5):  # every sensor moves as sensor 1 along X
        res.data[:, res.names.index(f"sensor[{k}].u")] = res["sensor[1].u"]
    deck, _ = plots.scenario_figures(res, SENSORS, "u", 30.0)
    assert "the 4 curves lie within 0 mm of each other" in deck.axes[1].get_title()
    res.data[:, res.names.index("sensor[2].u")] *= 0.5
    deck2, _ = plots.scenario_figures(res, SENSORS, "u", 30.0)
    assert "lie within" not in deck2.axes[1].get_title()
    plots.plt.close("all")


def test_a_case_figure_says_when_its_target_speed_is_not_reached():
    """ex1_case2 accelerates towards 40 m/s, but the run ends (rear axle off + 0.5 s) first."""
    from vbi.cases import CASES
    case = CASES["ex1_case2"]
    res = synthetic(t_end=case.t_end)
    names = ["time"] + OUTPUTS
    result = np.rec.fromarrays([res[n] for n in names], names=names)
    fig = plots.case_figure(result, case, {k: float(case.start_values().get(f"{k}.x", x))
                                           for k, x in SENSORS.items()})
    title = fig._suptitle.get_text()
    assert "until v = 40 m/s (not reached: " in title and "m/s at the end)" in title
    assert figure_checks.problems(fig) == []
    assert annotations(fig.axes[0]) == ["rear axle leaves deck"]
    plots.plt.close("all")


def controller_result(overshoot=False):
    """A closed-loop result as vbi.controllers.run_closed_loop returns it: braking at 1.37 s
    to a stop at x = 100 m (or, overshooting, at x = 150 m, off the 120 m deck)."""
    res = synthetic(t_end=9.3, dt=0.01)
    out = {n: res[n] for n in res.names}
    out["slope"] = np.gradient(out["a0"], out["time"])
    if overshoot:
        out["vehicle.x"] = out["vehicle.x"] * 1.8
    return out


def test_controller_figure_marks_braking_the_stop_and_the_exit():
    where = {"sensors": SENSORS, "deck_length": 120.0, "wheelbase": 14.0}
    res = controller_result()
    fig = controllers.figure(res, "Stop at x = 100 m", x_target=100.0, t_event=1.37,
                             a_limits=(-6.0,), **where)
    assert figure_checks.problems(fig) == []
    i = int(np.argmax(res["vehicle.v"] == 0.0))
    assert annotations(fig.axes[0]) == ["braking starts, t = 1.370 s",
                                        f"at rest, x = {res['vehicle.x'][i]:.3f} m"]
    assert [t.get_text() for t in fig.axes[3].get_legend().get_texts()] == [
        "sensor[1].w (x = 20 m)", "sensor[2].w (x = 60 m)", "sensor[3].w (x = 100 m)",
        "sensor[2].u (x = 60 m)"]
    assert [a.get_title() for a in fig.axes] == [
        "Speed", "Front-axle position", "a0: the command, and the vehicle's averaged "
        "acceleration", "Deck displacements at the sensors (w up +, u +X)"]
    over = controller_result(overshoot=True)
    fig = controllers.figure(over, "Stop at x = 10 m", x_target=10.0, t_event=0.0,
                             a_limits=(-6.0,), **where)
    assert figure_checks.problems(fig) == []
    t_off = controllers.crossing(over["time"], over["vehicle.x"], 134.0)
    assert t_off is not None and np.interp(t_off, over["time"], over["vehicle.x"]) \
        == pytest.approx(134.0)
    assert "rear axle leaves deck" in annotations(fig.axes[0])
    plots.plt.close("all")


@pytest.mark.parametrize("err, text", [(0.01234, "+12.340 mm"), (82.64, "+82.640 m"),
                                       (-82.64, "-82.640 m"), (-2e-13, "0.000 mm"),
                                       (0.0, "0.000 mm")])
def test_stop_error_reads_in_m_or_mm_and_zero_has_no_sign(err, text):
    assert stop_error(err) == text


def test_the_stop_law_stays_stopped_after_the_vehicle_is_at_rest():
    """At rest at the target, the ramp of a0 back to 0 ends 1e-18 m/s2 above 0 in the bridge
    FMU's arithmetic, which sets the vehicle creeping at 1e-33 m/s: the law does not brake
    again (it asked for a_max there, and a0 chattered between 0 and -j_max h)."""
    law = StopAtTarget(100.0, a_brake=3.0, a_max=6.0, j_max=5.0)
    law.braking, law.a, law.slope = True, -0.05, 5.0
    a, slope = law.update(8.94, 100.0, 0.0, 0.01, 0.01)  # at rest: back to 0
    assert law.stopped and a == pytest.approx(0.0, abs=1e-15) and slope <= 0.0 + 1e-9
    for k in range(10):  # creeping at round-off speed
        a, slope = law.update(8.95 + 0.01 * k, 100.0, 1e-33, 0.01, 0.01)
        assert abs(a) < 1e-12 and abs(slope) < 1e-9


def rows_of_a_sweep(seeds=(1,), gd=0.0):
    rows = []
    for v0 in (20.0, 30.0):
        for d in (4.0, 6.0):
            for xb in (0.0, 40.0):
                for s in seeds:
                    rows.append({"v0": v0, "decel": d, "x_brake": xb, "seed": s, "Gd": gd,
                                 "DAF_w": 1.0 + 0.01 * v0 / d + 0.001 * s, "span_w": 2,
                                 "DAF_u": 1.5, "DAF_V": 1.2 + 0.01 * d + 0.001 * s,
                                 "pier_V": 3})
    return rows


def test_sweep_heat_maps_name_the_road_and_the_governing_span_or_pier():
    smooth = sweep.heatmap_figure(rows_of_a_sweep(), "V")
    title = smooth._suptitle.get_text().replace("\n", " ")
    assert "smooth road" in title and "seed" not in title and "governing pier" in title
    cells = [t.get_text() for t in smooth.axes[0].texts]
    assert cells and all(c.endswith("\npier 3") for c in cells)
    assert figure_checks.clipped_texts(smooth) == []
    rough = sweep.heatmap_figure(rows_of_a_sweep((1, 2), 1e-6), "w")
    title = rough._suptitle.get_text().replace("\n", " ")
    assert "road Gd = 1e-06 m³" in title and "max over road seeds 1, 2" in title
    assert all(t.get_text().endswith("\nspan 2") for t in rough.axes[0].texts)
    one = sweep.heatmap_figure(rows_of_a_sweep((7,), 1e-6), "u")
    assert "road Gd = 1e-06 m³, seed 7" in one._suptitle.get_text().replace("\n", " ")
    plots.plt.close("all")


def test_paper_figure_differences_are_above_the_panels_not_on_the_curves():
    from vbi import figures
    runs = []
    for _ in figures.CASES["ex1"]:
        res = synthetic(t_end=2.2)
        semi = {n: res[n] * (1.0 + 1e-3) for n in res.names}
        semi["time"] = res["time"]
        runs.append((res, semi))
    fig, rows = figures.example_figure("ex1", runs)
    assert figure_checks.problems(fig) == []
    assert all(r[3] == pytest.approx(1e-3 / 1.001, rel=1e-6) for r in rows)
    right = [a._right_title.get_text() for a in fig.axes]
    assert right == ["max diff 0.10% of peak"] * len(fig.axes)
    assert [annotations(fig.axes[j]) for j in range(2)] == [[c[2]] for c in figures.CASES["ex1"]]
    plots.plt.close("all")

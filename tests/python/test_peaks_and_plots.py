"""Peaks and plots that mean something (issue 17, items 11-13): deck accelerations read through
the EN 1990 Annex A2 low-pass with the first mode computed, forces through the stated 20 ms
average, raw values beside; every pier the bridge has; figures whose labels and legends do not
cover the data."""
from __future__ import annotations

import json
import math

import matplotlib.pyplot as plt
import numpy as np
import pytest

from vbi import frame, signals
from vbi import scenario as scn_mod
from vbi.cli import main as vbi


def defaults(model, **over):
    values = {n: model.start(n) for n in model.parameters}
    values.update(over)
    return values


@pytest.mark.parametrize("spans, height", [(3, 15.0), (1, 10.0), (5, 15.0)])
def test_first_vertical_mode_between_the_span_bounds(model, spans, height):
    """A span on piers joined rigidly to the deck lies between the simply supported and the
    fixed-fixed beam: pi / (2 L^2) sqrt(EI / m) <= f0 <= 22.373 / (2 pi L^2) sqrt(EI / m)."""
    f0 = frame.first_vertical_frequency(defaults(model, **{"bridge.nSpans": spans,
                                                            "bridge.pierHeight": height}))
    c = math.sqrt(2e11 * 0.03 / 4e3) / 40.0 ** 2
    assert math.pi / 2 * c <= f0 <= 22.373 / (2 * math.pi) * c


def test_low_pass_keeps_what_is_below_the_cut_and_removes_the_rest():
    t = np.arange(0.0, 4.0, 1e-3)
    slow, fast = np.sin(2 * np.pi * 5.0 * t), 3.0 * np.sin(2 * np.pi * 200.0 * t)
    y = signals.low_pass(t, slow + fast, signals.en1990_cutoff(1.94))
    assert signals.en1990_cutoff(1.94) == 30.0 and signals.en1990_cutoff(25.0) == 37.5
    inner = slice(200, -200)
    assert np.max(np.abs(y[inner] - slow[inner])) < 1e-2


def test_peaks_are_read_as_an_engineer_reads_them(tmp_path, capsys, fmu_path):
    """11: the printed table and the JSON: f0 and the cut, deck accelerations low-passed,
    forces and moments averaged, each with its raw range; the deck plot draws a and M."""
    assert vbi(["simulate", "ex2_case3", "--fmu", str(fmu_path), "--quiet", "--out",
                str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert ("bridge: first vertical mode f0 = 1.942 Hz; deck accelerations low-passed at 30 Hz "
            "(EN 1990 A2: the greater of 30 Hz and 1.5 f0)") in out
    meta = json.loads((tmp_path / "ex2_case3.json").read_text())["settings"]
    assert meta["first_vertical_mode_Hz"] == pytest.approx(1.942, abs=1e-3)
    rows = {r["name"]: r for r in meta["peaks"]}
    for k in range(1, 5):
        assert rows[f"sensor[{k}].a"]["read_as"] == "low-pass 30 Hz (EN 1990 A2)"
        for n in (f"sensor[{k}].M", f"pier[{k}].V", f"pier[{k}].M"):
            assert rows[n]["read_as"] == "20 ms centred moving average"
        assert rows[f"sensor[{k}].w"]["read_as"] == "samples"
        assert f"  sensor[{k}].a  max" in out and "raw" in out
    # the 20 ms mean of a signal lies within its own range
    for r in rows.values():
        assert r["raw_min"] - 1e-9 <= r["min"] and r["max"] <= r["raw_max"] + 1e-9 \
            or r["read_as"].startswith("low-pass")


@pytest.mark.parametrize("spans, piers, warned", [(2, 3, False), (3, 4, False), (5, 6, True)])
def test_every_pier_of_the_bridge_and_a_word_on_the_others(tmp_path, capsys, fmu_path, spans,
                                                           piers, warned):
    """12: the table lists every pier the bridge has (up to the FMU's four outputs) and says
    when the bridge has more piers than the FMU reports."""
    sensors = "".join(f'"sensor[{k}].x" = {min(x, 40.0 * spans)}\n'
                      for k, x in zip(range(1, 5), (20.0, 60.0, 100.0, 120.0)))
    (tmp_path / "s.toml").write_text(f'[parameters]\n"bridge.nSpans" = {spans}\n{sensors}'
                                     '[[segment]]\na0 = 0.0\n[stop]\ntime = 0.2\n')
    assert vbi(["simulate", str(tmp_path / "s.toml"), "--fmu", str(fmu_path), "--no-plots",
                "--quiet", "--out", str(tmp_path / "o")]) == 0
    cap = capsys.readouterr()
    listed = [k for k in range(1, 5) if f"  pier[{k}].V " in cap.out]
    assert listed == list(range(1, min(piers, 4) + 1))
    said = (f"warning: the bridge has {piers} piers; the FMU outputs the base forces of the "
            "first 4 only")
    assert (said in cap.err) == warned, cap.err


def test_figures_keep_labels_and_legends_off_the_data(model, tmp_path, monkeypatch):
    """13: legends right of the axes, event names above the plot area, piers named with
    their x, one quantity per vehicle panel (no twin axes)."""
    from vbi import plots
    figures = []
    monkeypatch.setattr(plots.plt, "close", lambda fig: figures.append(fig))
    scn = scn_mod.load(__import__("conftest").ROOT / "scenarios" / "ex2_case3.toml")
    res = scn_mod.run(scn, model, progress=False)
    plots.scenario_plots(res, {f"sensor[{k}]": x for k, x in
                               zip(range(1, 5), (20.0, 60.0, 100.0, 120.0))}, "p", tmp_path,
                         30.0, {f"pier[{k}].V": 40.0 * (k - 1) for k in range(1, 5)})
    deck, vehicle = figures
    for fig in figures:
        fig.canvas.draw()
        for ax in fig.axes:
            leg = ax.get_legend()
            if leg is not None and fig is deck:
                assert leg.get_window_extent().x0 >= ax.get_window_extent().x1
            for text in ax.texts:  # the event names, at the top of the axes and above it
                assert text.xy[1] == 1.0 and text.xyann[1] > 0
    labels = [t.get_text() for t in deck.axes[-1].get_legend().get_texts()]
    assert labels == [f"pier[{k}].V (x = {40 * (k - 1)} m)" for k in range(1, 5)]
    assert len(vehicle.axes) == 8  # speed, position and a0 each on its own axes
    plt.close("all")


def test_sweep_title_names_seeds_only_when_there_are_several(tmp_path, monkeypatch):
    """13: a smooth-road sweep (one seed) is not titled 'max over road seeds'."""
    from vbi import sweep
    titles = []
    monkeypatch.setattr(plt.Figure, "suptitle", lambda self, t, **kw: titles.append(t))
    row = {"v0": 20.0, "decel": 4.0, "x_brake": 0.0, "DAF_w": 1.0, "DAF_u": 1.5, "DAF_V": 1.2,
           "span_w": 1, "pier_V": 2}
    sweep.heatmaps([{**row, "seed": 1}], tmp_path)
    sweep.heatmaps([{**row, "seed": 1}, {**row, "seed": 2}], tmp_path)
    assert not any("seeds" in t for t in titles[:3])
    assert all("max over road seeds 1, 2" in t.replace("\n", " ") for t in titles[3:])


@pytest.mark.parametrize("err, text", [(0.01234, "+12.340 mm"), (82.64, "+82.640 m")])
def test_stop_error_in_a_unit_that_reads(err, text):
    from vbi.cli.options import stop_error
    assert stop_error(err) == text


def test_the_exit_from_the_deck_is_an_event_under_a_time_stop(model):
    """13: with [stop] time the rear axle's exit (x - 14 m = 120 m at 30 m/s: t = 4.4667 s) is
    still an event, so the plots mark it."""
    scn = scn_mod.Scenario(name="t", parameters={}, schedule=scn_mod.SegmentSchedule(
        [scn_mod.Segment(0.0)]), interval=1e-3, stop_time=5.0)
    res = scn_mod.run(scn, model, progress=False)
    (t_ev, what), = res.events
    assert t_ev == pytest.approx(134.0 / 30.0, abs=1e-12) and what.startswith("rear axle leaves")
    assert res["time"][-1] == pytest.approx(5.0)


def test_sweep_says_when_piers_are_not_reported(tmp_path, capsys, fmu_path):
    """12: a swept bridge of five spans has six piers; the FMU reports four."""
    assert vbi(["sweep", "--serial", "--quiet", "--fmu",
                str(fmu_path), "--v0", "20", "--decel", "6", "--x-brake", "40", "--vary",
                "bridge.nSpans=5", "--out", str(tmp_path)]) == 0
    assert ("vbi sweep: warning: the bridge has 6 piers; the FMU outputs the base forces of the "
            "first 4 only") in capsys.readouterr().err

"""vbi.sweep: the static references against an independent static frame solution, the DAF of
the braking phase against what a step load on a linear structure can do, and dask = serial."""
from __future__ import annotations

import numpy as np
import pytest

from reference_fe import Params, Reference
from vbi import sweep

MASS = 20e3  # kg: m1 + m2 + m3 of the default vehicle


@pytest.fixture(scope="module")
def fmu_bytes(fmu_path):
    return fmu_path.read_bytes()


@pytest.fixture(scope="module")
def reference(fmu_bytes):
    return sweep.static_reference(fmu_bytes, {})


@pytest.fixture(scope="module")
def frame():
    """The default bridge's stiffness (reference_fe, written from the contract alone)."""
    ref = Reference(Params())
    return ref, np.linalg.inv(ref.Kb[:ref.nb, :ref.nb])


def static_frame(frame, loads):
    """Static deck displacements (w, u) at the sensors for point loads [(x, Fz, Fx)]."""
    ref, flex = frame
    f = np.zeros(ref.nb)
    for x, fz, fx in loads:
        nw, nu = ref.shape(x)
        f += fz * nw[:ref.nb] + fx * nu[:ref.nb]
    d = flex @ f
    return [(ref.shape(xs)[0][:ref.nb] @ d, ref.shape(xs)[1][:ref.nb] @ d) for xs in ref.p.sensors]


def test_crawl_is_the_static_weight_response(reference, frame):
    """The 0.5 m/s crawl's deck deflections at the sensors equal the static frame solution for
    the two axle loads at the same positions (within 1 % of the peak: it is quasi-static)."""
    ref, _ = frame
    idx = {n: i for i, n in enumerate(reference["names"])}
    crawl = reference["crawl"]
    r1, r2 = ref.R_static
    rows = range(0, len(crawl), 40)  # every 1 m
    for k in (1, 2, 3):
        got = crawl[list(rows), idx[f"sensor[{k}].w"]]
        want = [static_frame(frame, [(x, -r1, 0.0), (x - 14.0, -r2, 0.0)])[k - 1][0]
                for x in crawl[list(rows), idx["vehicle.x"]]]
        scale = np.max(np.abs(want))
        assert np.max(np.abs(got - np.array(want))) < 0.01 * scale, k


def test_unit_braking_response_is_the_braking_force(reference, frame):
    """Per m/s2 of braking: the pier base shears together carry the horizontal force
    (m1 + m2 + m3) * 1 m/s2, and the deck moves +X as the static frame solution says for the
    forces the wheels put on it (the braking force and the pitch's vertical load transfer
    +-Hc m3 / D, a couple)."""
    idx = {n: i for i, n in enumerate(reference["names"])}
    unit = reference["brake_per_decel"]
    total = sum(unit[idx[f"pier[{k}].V"]] for k in sweep.PIERS)
    assert abs(total) == pytest.approx(MASS, rel=0.005)
    s1, s2 = reference["wheel_share"]
    assert s1 + s2 == pytest.approx(1.0, abs=1e-12) and 0.3 < s1 < 0.7
    # the unit run holds a0 = +0.01 m/s2 from rest: by 10-12 s the vehicle has crept 0.6 m
    x1 = reference["deck"] / 2 + reference["wheel_base"] / 2 + 0.5 * 0.01 * 121.3
    r1, r2 = unit[idx["contact.R1"]], unit[idx["contact.R2"]]
    assert r1 == pytest.approx(-r2, rel=1e-5) and abs(r1) == pytest.approx(2.0 * 18e3 / 14.0,
                                                                          rel=0.01)
    want = static_frame(frame, [(x1, -r1, unit[idx["contact.R1x"]]),
                                (x1 - 14.0, -r2, unit[idx["contact.R2x"]])])[1][1]
    assert want > 0
    assert unit[idx["sensor[2].u"]] == pytest.approx(want, rel=0.01)


@pytest.fixture(scope="module")
def braking_rows(fmu_bytes, reference):
    """Smooth road, v0 = 20 m/s, decel 4 and 6 m/s2, braking from x = 0, 40 and 80 m."""
    points = sweep.grid([20.0], [4.0, 6.0], [0.0, 40.0, 80.0], [1], 0.0)
    return sweep.daf_rows(sweep.run_serial(fmu_bytes, points, {}, progress=False), reference)


def test_daf_is_that_of_the_braking_phase(braking_rows, reference):
    """The braking phase starts where asked and ends at the stop (v0^2 / 2 decel later); the
    static value is the envelope over those positions, so x_brake = 40 and 80 m differ (the
    old definition, an envelope over the whole crossing, gave them identical values)."""
    by = {(r["decel"], r["x_brake"]): r for r in braking_rows}
    for (d, xb), r in by.items():
        assert r["x_phase_start"] == pytest.approx(xb, abs=1e-6)
        assert r["x_phase_end"] == pytest.approx(xb + 20.0 ** 2 / (2 * d), abs=0.05)
        assert r["t_brake"] == pytest.approx(xb / 20.0, abs=1e-9)
        for k in sweep.PIERS:
            assert r[f"static_V{k}"] == pytest.approx(
                sweep.static_values(reference, d, xb, r["x_phase_end"])[f"V{k}"], rel=1e-12)
    for d in (4.0, 6.0):
        a, b = by[(d, 40.0)], by[(d, 80.0)]
        assert a["DAF_V"] != b["DAF_V"] and a["static_V3"] != b["static_V3"]
        # the governing span is the one the vehicle brakes on: span 1 (0 .. 50 m or less),
        # span 2 (40 .. 90 m), span 3 (80 .. 130 m)
        assert [by[(d, x)]["span_w"] for x in (0.0, 40.0, 80.0)] == [1, 2, 3]
    # more braking, more longitudinal response, dynamic and static
    for xb in (0.0, 40.0, 80.0):
        assert by[(6.0, xb)]["u"] > by[(4.0, xb)]["u"]
        assert by[(6.0, xb)]["static_u"] > by[(4.0, xb)]["static_u"]


def test_daf_within_physical_bounds(braking_rows):
    """w: a load crossing a span at speed v amplifies its deflection by about 1 + alpha at
    most for alpha = v / (2 f1 L) < 0.5 (moving-force solution of the simply supported beam);
    f1 >= the simply supported span's pi / (2 L^2) sqrt(EI / m) = 1.20 Hz (continuity and the
    piers' restraint only stiffen), so DAF_w <= 1 + 0.21 at 20 m/s.
    u, V: the braking force is applied within the vehicle's longitudinal suspension period
    (0.2 s), fast against the deck's sway: a step load, which on an undamped structure
    overshoots its static response (DAF > 1) and, from rest, at most doubles it (DAF <= 2):
    braking from x = 0 the deck has not been set swaying by the crossing yet. Braking later,
    the sway the crossing started adds to it: by superposition on the linear structure, at
    most its amplitude so far (u_before, the peak of sensor[2].u before braking) on top of the
    doubled step, so DAF_u <= 2 + u_before / static_u."""
    alpha = 20.0 / (2 * (np.pi / (2 * 40.0 ** 2) * np.sqrt(2e11 * 0.03 / 4e3)) * 40.0)
    assert alpha == pytest.approx(0.208, abs=0.001)
    for r in braking_rows:
        assert 0.95 <= r["DAF_w"] <= 1 + alpha, r
        assert 1.0 < r["DAF_V"] < 2.0, r
        if r["x_brake"] == 0.0:
            # At rest: zero, to the rounding of the bridge's modal coordinates.
            assert r["u_before"] <= 1e-12 * r["static_u"], r
        assert 1.0 < r["DAF_u"] <= 2.0 + r["u_before"] / r["static_u"], r


def test_dask_equals_serial(fmu_bytes):
    from dask.distributed import Client, LocalCluster

    points = sweep.grid([20.0, 30.0], [4.0], [40.0], [1, 2], 1e-6)
    serial = sweep.run_serial(fmu_bytes, points, {}, progress=False)
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        dist = sweep.run_dask(fmu_bytes, points, {}, client, progress=False)
        # sweeps one after another on one client (a notebook's way): each scatters the FMU
        # under a key of its own, so none waits on the one the sweep before releases
        again = [sweep.run_dask(fmu_bytes, points[:2], {}, client, progress=False)
                 for _ in range(3)]
    assert serial == dist
    assert all(run == serial[:2] for run in again)
    # the road seeds differ (a rough road): different peaks
    assert serial[0]["w1"] != serial[1]["w1"]


def test_threads_that_load_the_fmu_leave_the_working_directory_alone(model):
    """fmpy loads the library from inside the FMU's binaries folder, changing the process's
    working directory and back; two threads at once (a dask worker's) could leave it there,
    and the next sweep's first run failed in os.getcwd() once close_models removed the
    folder (seen in CI). vbi.fmu serializes the loading."""
    import os
    import sys
    import threading

    from vbi.fmu import LOADING, Slave

    cwd = os.getcwd()
    left_in = []

    def load_and_free():
        for _ in range(25):
            with Slave(model, "thread"):
                pass
        # while another thread loads, the directory is its binaries folder for a moment; a
        # thread that has finished must not have left it anywhere but where it found it
        with LOADING:
            left_in.append(os.getcwd())

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)  # switch threads often, as a busy worker does
    try:
        threads = [threading.Thread(target=load_and_free) for _ in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    finally:
        sys.setswitchinterval(interval)
    assert left_in == [cwd] * 4 and os.getcwd() == cwd


@pytest.mark.parametrize("point, message", [
    ({"v0": 0.0, "decel": 4.0, "x_brake": 0.0}, "--v0 0: the speed must be > 0"),
    ({"v0": 20.0, "decel": 0.0, "x_brake": 0.0}, "--decel 0: the deceleration must be > 0"),
    ({"v0": 20.0, "decel": -2.0, "x_brake": 0.0}, "--decel -2: the deceleration must be > 0"),
    ({"v0": 20.0, "decel": 2.0, "x_brake": 120.0}, "--x-brake 120: must be in [0, 120) m"),
])
def test_points_without_a_braking_phase_are_errors(point, message):
    with pytest.raises(sweep.UserError, match=message.replace("[", r"\[").replace("(", r"\(")
                       .replace(")", r"\)")):
        sweep.check_point(point, 120.0)


def test_sweep_over_any_parameter_and_a_scenario(tmp_path, fmu_path, capsys):
    """20: --vary adds FMU parameters as grid dimensions, on the start values of a scenario
    file; each combination gets its own static reference. The structure is linear, so the
    static deflection scales with the vehicle's mass ((m1 + m2 + m3): 32 t against 12 t) up to
    the crawl's residual dynamics (1 %, as the crawl check above)."""
    import csv

    from vbi.cli import main as vbi
    (tmp_path / "s.toml").write_text('[parameters]\n"vehicle.m1" = 1000.0\n'
                                     '[[segment]]\na0 = 0.0\n')
    assert vbi(["sweep", str(tmp_path / "s.toml"), "--serial", "--quiet", "--fmu",
                str(fmu_path), "--v0", "20", "--decel", "6", "--x-brake", "40",
                "--vary", "vehicle.m3=10e3:30e3:2", "--vary", "bridge.nSpans=3,5",
                "--out", str(tmp_path / "o")]) == 0
    rows = list(csv.DictReader(open(tmp_path / "o" / "sweep.csv")))
    got = {(float(r["vehicle.m3"]), int(float(r["bridge.nSpans"]))): r for r in rows}
    assert set(got) == {(m, n) for m in (1e4, 3e4) for n in (3, 5)}
    for n in (3, 5):
        ratio = float(got[(3e4, n)]["static_w2"]) / float(got[(1e4, n)]["static_w2"])
        assert ratio == pytest.approx(32.0 / 12.0, rel=0.01)
    # a longer bridge on the same piers sways less under the same braking force
    assert float(got[(3e4, 5)]["static_u"]) < float(got[(3e4, 3)]["static_u"])
    meta = __import__("json").loads((tmp_path / "o" / "sweep.json").read_text())["settings"]
    assert meta["vary"] == {"vehicle.m3": [1e4, 3e4], "bridge.nSpans": [3, 5]}
    assert meta["start_values"] == {"vehicle.m1": 1000.0}


@pytest.mark.parametrize("vary, message", [
    ("vehicle.v0=10,20", "--vary vehicle.v0: the sweep sets it from --v0"),
    ("bridge.nSpans=2.5", '--vary bridge.nSpans: "bridge.nSpans" = 2.5: needs an integer'),
    ("vehicle.mass=1,2", "'vehicle.mass' is not a variable of the FMU"),
    ("vehicle.m3=1:2", "'1:2': give first:last:count or a,b,c"),
])
def test_vary_mistakes(vary, message, fmu_path, capsys):
    from vbi.cli import main as vbi
    try:
        rc = vbi(["sweep", "--serial", "--fmu", str(fmu_path), "--vary", vary])
    except SystemExit as e:
        rc = e.code
    err = capsys.readouterr().err
    assert rc == 2 and message in err, err

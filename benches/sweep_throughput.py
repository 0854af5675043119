#!/usr/bin/env python3
"""Sweep throughput: runs per second of `vbi sweep` on dask (one worker process per core)
and serially, against the single-run figure, in alternated rounds.

Each round, in this order:
  single   the paper's example 2 (scenarios/ex2_case1.toml, the FMU's default bridge and
           vehicle), --runs times one after another in this process, through the sweep's
           own serial path (vbi.sweep.run_serial, the model from vbi.sweep.model_from_bytes);
  serial   a sweep of --runs braking points (spread over the `vbi sweep` default grid
           v0 20,30,40 x decel 2,4,6 x x_brake 0,40,80) with vbi.sweep.run_serial/run_point;
  dask     the same points with vbi.sweep.run_dask on a new dask LocalCluster made as `vbi
           sweep` makes it (vbi.cli.sweep.dask_client: 2 workers, 1 thread each); the wall
           time is from the submission to the last result (run_dask as a whole, as `vbi sweep`
           times it), the cluster start-up is timed separately; then once more on the same,
           now warm, workers (their imports done).
Every measurement extracts the FMU once per process (run_dask closes the workers' models at
its end; the serial ones start from close_models()), as a `vbi sweep` does. The static
references of a sweep (two more runs, serial) are not counted. The best of the rounds is
reported; "sim s/run" is the mean simulated time of a run (the runs are not equally long, so
the last column, simulated seconds per wall-clock second, compares the modes' throughput).

    .venv/bin/python benches/sweep_throughput.py --fmu /tmp/final2/VehicleBridge.fmu
    .venv/bin/python benches/sweep_throughput.py --runs 16 --rounds 5
    .venv/bin/python benches/sweep_throughput.py --quick        # 4 runs, 1 round

The FMU: --fmu, else VBI_TEST_FMU (as the tests), else vbi.paths.fmu_path() (VBI_FMU, then
dist/VehicleBridge.fmu of the checkout: python3 scripts/build_fmu.py).
"""
import argparse
import os
import subprocess
import time

from vbi import scenario as scn_mod
from vbi import sweep
from vbi.cases import case_file
from vbi.cli.sweep import dask_client
from vbi.paths import fmu_path

WORKERS = 2


def ex2_run(fmu_bytes, point, base):
    """A run_point stand-in for run_serial: example 2, the way run_point runs its scenario."""
    res = scn_mod.run(scn_mod.load(case_file("ex2_case1")), sweep.model_from_bytes(fmu_bytes),
                      progress=False)  # loaded per run, as run_point builds its scenario
    return {"t_end": float(res["time"][-1])}


def timed(f, *a, **kw):
    t0 = time.perf_counter()
    out = f(*a, **kw)
    return time.perf_counter() - t0, out


def serial(fmu_bytes, points, task=None):
    sweep.close_models()  # this run extracts the FMU once, as each dask worker does
    return timed(sweep.run_serial, fmu_bytes, points, {}, progress=False, task=task)


def dask_round(fmu_bytes, points):
    """(cluster start-up s, (sweep s, results) on the new cluster, (s, results) warm)."""
    t_start, (client, cluster, _) = timed(
        dask_client, argparse.Namespace(scheduler=None, workers=WORKERS, timeout=5.0))
    try:
        cold = timed(sweep.run_dask, fmu_bytes, points, {}, client, progress=False)
        warm = timed(sweep.run_dask, fmu_bytes, points, {}, client, progress=False)
    finally:
        client.close()
        cluster.close()
    return t_start, cold, warm


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default=os.environ.get("VBI_TEST_FMU"))
    ap.add_argument("--runs", type=int, default=24, help="runs per measurement")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="4 runs, 1 round (a smoke check)")
    args = ap.parse_args()
    n, rounds = (4, 1) if args.quick else (args.runs, args.rounds)
    fmu = fmu_path(args.fmu)
    fmu_bytes = fmu.read_bytes()
    grid = sweep.grid([20.0, 30.0, 40.0], [2.0, 4.0, 6.0], [0.0, 40.0, 80.0], [1], 0.0)
    points = [grid[i * len(grid) // n] for i in range(n)]
    cpu = next((l.split(":", 1)[1].strip() for l in subprocess.run(
        ["lscpu"], capture_output=True, text=True).stdout.splitlines()
        if l.startswith("Model name")), "?")
    print(f"# sweep_throughput: {cpu}, {os.cpu_count()} cores; FMU {fmu}")
    print(f"load before {os.getloadavg()}")
    sweep.close_models()
    t_extract, _ = timed(sweep.model_from_bytes, fmu_bytes)
    best = {}
    for _ in range(rounds):
        got = {"single": serial(fmu_bytes, [{}] * n, ex2_run),
               "serial sweep": serial(fmu_bytes, points)}
        t_start, got["dask sweep, new cluster"], got["dask sweep, warm workers"] = \
            dask_round(fmu_bytes, points)
        got["dask: cluster start-up + sweep"] = (t_start + got["dask sweep, new cluster"][0],
                                                 got["dask sweep, new cluster"][1])
        got["cluster start-up"] = (t_start, None)
        for k, v in got.items():
            if k not in best or v[0] < best[k][0]:
                best[k] = v
    sweep.close_models()
    single, ser = n / best["single"][0], n / best["serial sweep"][0]
    print(f"\n{n} runs per measurement, best of {rounds} rounds; FMU extraction "
          f"{t_extract * 1e3:.0f} ms; dask LocalCluster start-up {best['cluster start-up'][0]:.2f} s"
          "\n")
    print("| mode | workers | runs | wall s | runs/s | speed-up vs single | vs serial sweep "
          "| sim s/run | simulated s per wall s |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for k, (wall, res) in best.items():
        if res is None:
            continue
        workers = 1 if k in ("single", "serial sweep") else WORKERS
        sim = sum(r["t_end"] for r in res) / len(res)
        print(f"| {k} | {workers} | {n} | {wall:.2f} | {n / wall:.2f} | "
              f"{n / wall / single:.2f}× | {n / wall / ser:.2f}× | {sim:.2f} | "
              f"{n * sim / wall:.1f} |")
    print(f"\nload after {os.getloadavg()}")


if __name__ == "__main__":
    main()

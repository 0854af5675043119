#!/usr/bin/env python3
"""Parameter sweeps of braking on the bridge (speed x deceleration x braking start position x
road seed), on dask.distributed, reporting dynamic amplification factors (DAF).

    .venv/bin/python scripts/sweep.py [--v0 20,30,40] [--decel 2,4,6] [--x-brake 0,40,80]
        [--seeds 1] [--Gd 0] [--serial | --scheduler tcp://HOST:PORT | --workers 2]
        [--out out/sweep] [--fmu dist/VehicleBridge.fmu]

Each point: the default three-span bridge, vehicle.v0, a0 = 0 until the front axle reaches
x_brake, then -decel until v = 0, then 0; until the rear axle has left the deck + 0.5 s (or 1 s
after the stop). DAF of a channel = peak |dynamic| / static value for the same load, where the
static value is the envelope over vehicle positions of the static response to the vehicle's
weight plus its steady braking force (m1 + m2 + m3) decel (vbi/sweep_task.static_reference:
a 0.5 m/s crawl for the weight, a settled unit-force run with g = 0 for the braking force;
docs/tools.md). Channels: w = max over the three midspan sensors of DAF of the deck deflection
(each span its own static value), u = deck longitudinal displacement (sensor[2].u), V = pier base
shear (max over piers of each pier's DAF).

Writes <out>/sweep.csv (one row per point: inputs, dynamic peaks, static values, DAFs) and
<out>/daf_<channel>.png heat maps (v0 x decel, one panel per x_brake; the max over seeds).
Default: a LocalCluster of --workers processes on this machine; --scheduler to use a running
cluster (workers: `dask worker tcp://HOST:PORT` on machines with the requirements installed;
the FMU and the vbi package are sent to them); --serial to run in this process.
"""
from __future__ import annotations

import argparse
import csv
import itertools
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from vbi import sweep_task  # noqa: E402
from vbi.fmu import ROOT  # noqa: E402

CHANNELS = ("w", "u", "V")


def floats(s):
    return [float(x) for x in s.split(",") if x.strip()]


def grid(v0s, decels, xbs, seeds, gd):
    return [{"v0": v, "decel": d, "x_brake": x, "seed": int(s), "Gd": gd}
            for v, d, x, s in itertools.product(v0s, decels, xbs, seeds)]


def daf_rows(results, ref):
    rows = []
    for r in results:
        st = sweep_task.static_values(ref, r["decel"])
        row = dict(r)
        for k, v in st.items():
            row[f"static_{k}"] = v
        row["DAF_w"] = max(r[f"w{k}"] / st[f"w{k}"] for k in sweep_task.MIDSPANS)
        row["DAF_u"] = r["u"] / st["u"]
        row["DAF_V"] = max(r[f"V{k}"] / st[f"V{k}"] for k in sweep_task.PIERS if st[f"V{k}"] > 0)
        rows.append(row)
    return rows


def run_serial(fmu_bytes, points, base, progress=True):
    from tqdm import tqdm
    return [sweep_task.run_point(fmu_bytes, p, base)
            for p in tqdm(points, desc="sweep (serial)", disable=not progress)]


def run_dask(fmu_bytes, points, base, client, progress=True):
    from dask.distributed import as_completed
    from tqdm import tqdm

    # ship the vbi package to the workers (a remote worker has only the requirements)
    tmp = Path(tempfile.mkdtemp(prefix="vbi_pkg_"))
    try:
        archive = shutil.make_archive(str(tmp / "vbi"), "zip", root_dir=ROOT / "scripts",
                                      base_dir="vbi")
        client.upload_file(archive)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    fmu_future = client.scatter(fmu_bytes, broadcast=True)
    futures = [client.submit(sweep_task.run_point, fmu_future, p, base, pure=False)
               for p in points]
    index = {f.key: i for i, f in enumerate(futures)}
    results = [None] * len(points)
    for fut in tqdm(as_completed(futures), total=len(futures), desc="sweep (dask)",
                    disable=not progress):
        results[index[fut.key]] = fut.result()
    return results


def write_csv(rows, path):
    keys = list(rows[0].keys())
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()})


def heatmaps(rows, out: Path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    v0s = sorted({r["v0"] for r in rows})
    ds = sorted({r["decel"] for r in rows})
    xbs = sorted({r["x_brake"] for r in rows})
    paths = []
    titles = {"w": "deck midspan deflection", "u": "deck longitudinal displacement",
              "V": "pier base shear"}
    for ch in CHANNELS:
        fig, axes = plt.subplots(1, len(xbs), figsize=(4.2 * len(xbs), 3.8), squeeze=False)
        vals = np.array([r[f"DAF_{ch}"] for r in rows])
        vmin, vmax = float(vals.min()), float(vals.max())
        for j, xb in enumerate(xbs):
            m = np.full((len(ds), len(v0s)), np.nan)
            for r in rows:
                if r["x_brake"] == xb:
                    a, b = ds.index(r["decel"]), v0s.index(r["v0"])
                    m[a, b] = np.nanmax([m[a, b], r[f"DAF_{ch}"]])
            ax = axes[0, j]
            im = ax.imshow(m, origin="lower", aspect="auto", vmin=vmin, vmax=vmax, cmap="viridis")
            for a in range(len(ds)):
                for b in range(len(v0s)):
                    ax.text(b, a, f"{m[a, b]:.2f}", ha="center", va="center", fontsize=8,
                            color="w" if m[a, b] < (vmin + vmax) / 2 else "k")
            ax.set_xticks(range(len(v0s)), [f"{v:g}" for v in v0s])
            ax.set_yticks(range(len(ds)), [f"{d:g}" for d in ds])
            ax.set_xlabel("v0 (m/s)")
            ax.set_ylabel("deceleration (m/s²)")
            ax.set_title(f"braking from x = {xb:g} m", fontsize=9)
        fig.colorbar(im, ax=axes.ravel().tolist(), shrink=0.9)
        fig.suptitle(f"DAF of the {titles[ch]} (max over road seeds)")
        p = out / f"daf_{ch}.png"
        fig.savefig(p, dpi=90, bbox_inches="tight")
        plt.close(fig)
        paths.append(p)
    return paths


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fmu", type=Path, default=ROOT / "dist" / "VehicleBridge.fmu")
    ap.add_argument("--v0", type=floats, default=[20.0, 30.0, 40.0])
    ap.add_argument("--decel", type=floats, default=[2.0, 4.0, 6.0])
    ap.add_argument("--x-brake", type=floats, default=[0.0, 40.0, 80.0])
    ap.add_argument("--seeds", type=lambda s: [int(x) for x in s.split(",")], default=[1])
    ap.add_argument("--Gd", type=float, default=0.0, help="road.Gd (m3); 0 = smooth road")
    ap.add_argument("--serial", action="store_true")
    ap.add_argument("--scheduler", default=None, help="tcp://HOST:PORT of a running scheduler")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "sweep")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)

    fmu_bytes = args.fmu.read_bytes()
    base: dict = {}
    points = grid(args.v0, args.decel, args.x_brake, args.seeds, args.Gd)
    t0 = time.perf_counter()
    ref = sweep_task.static_reference(fmu_bytes, base)
    t_ref = time.perf_counter() - t0
    t0 = time.perf_counter()
    if args.serial:
        results, how = run_serial(fmu_bytes, points, base, not args.quiet), "serial"
    else:
        from dask.distributed import Client, LocalCluster

        if args.scheduler:
            client, cluster, how = Client(args.scheduler), None, f"dask at {args.scheduler}"
        else:
            cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1,
                                   host="127.0.0.1", dashboard_address=None)
            client, how = Client(cluster), f"dask LocalCluster, {args.workers} workers"
        try:
            results = run_dask(fmu_bytes, points, base, client, not args.quiet)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    wall = time.perf_counter() - t0
    rows = daf_rows(results, ref)
    args.out.mkdir(parents=True, exist_ok=True)
    write_csv(rows, args.out / "sweep.csv")
    pngs = heatmaps(rows, args.out)
    print(f"sweep: {len(points)} points ({how}) in {wall:.1f} s, static references {t_ref:.1f} s")
    for ch in CHANNELS:
        v = np.array([r[f"DAF_{ch}"] for r in rows])
        i = int(np.argmax(v))
        r = rows[i]
        print(f"  DAF_{ch}: {v.min():.3f} .. {v.max():.3f} (max at v0 = {r['v0']:g}, "
              f"decel = {r['decel']:g}, x_brake = {r['x_brake']:g}, seed = {r['seed']})")
    print(f"sweep: wrote {args.out / 'sweep.csv'}, " + ", ".join(str(p) for p in pngs))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

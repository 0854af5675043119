#!/usr/bin/env python3
"""Scenario runner: drives dist/VehicleBridge.fmu step by step (fmpy FMU2Slave) through a
scenario file (TOML: FMU start values, an a0 schedule or a drive cycle, output interval, stop
condition) and writes a CSV of every output and PNG plots.

    .venv/bin/python scripts/simulate.py scenarios/ex2_case3.toml [--out out/scenarios]
                                         [--fmu dist/VehicleBridge.fmu] [--no-plots] [--quiet]

Writes <out>/<name>.csv (time, a0, every output of the FMU, at every output interval and at
every event time), <out>/<name>_deck.png (deck sensors, pier base shears),
<out>/<name>_vehicle.png (body response, contact forces, speed and position) and prints the
events (segment switches, rear axle leaving the deck) and the peak values. The scenario format
is documented in scripts/vbi/scenario.py and docs/tools.md.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from vbi import scenario as scn_mod  # noqa: E402
from vbi.fmu import ROOT, Model  # noqa: E402


def moving_average(t, y, window=0.02):
    """Average of y over the trailing `window` seconds (contact channels alias at 1 ms)."""
    c = np.concatenate(([0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))))
    lo = np.interp(t - window, t, c)
    span = np.minimum(t - t[0], window)
    out = np.where(span > 0, (c - lo) / np.where(span > 0, span, 1.0), y)
    return out


def plot(res: scn_mod.Result, sensors: dict, name: str, out: Path) -> list[Path]:
    t = res["time"]
    ev = [te for te, _ in res.events]

    def deco(a):
        for te in ev:
            a.axvline(te, color="0.5", ls="--", lw=0.7)
        a.grid(True, lw=0.3)

    paths = []
    fig, ax = plt.subplots(3, 1, figsize=(11, 10), sharex=True)
    for k, x in sensors.items():
        ax[0].plot(t, res[f"{k}.w"] * 1e3, lw=0.8, label=f"{k}.w (x = {x:g} m)")
        ax[1].plot(t, res[f"{k}.u"] * 1e3, lw=0.8, label=f"{k}.u (x = {x:g} m)")
    ax[0].set_ylabel("w (mm, up +)")
    ax[0].set_title("Deck vertical displacement at the sensors")
    ax[1].set_ylabel("u (mm, +X)")
    ax[1].set_title("Deck longitudinal displacement at the sensors")
    for k in range(1, 5):
        n = f"pier[{k}].V"
        if n in res.names and np.any(res[n] != 0.0):
            ax[2].plot(t, res[n] / 1e3, lw=0.8, label=n)
    ax[2].set_ylabel("V (kN, +X)")
    ax[2].set_title("Pier base shear")
    ax[2].set_xlabel("t (s)")
    for a in ax:
        deco(a)
        a.legend(fontsize=7, ncol=2)
    fig.suptitle(f"{name}: bridge (dashed: events)")
    fig.tight_layout()
    paths.append(out / f"{name}_deck.png")
    fig.savefig(paths[-1], dpi=100)
    plt.close(fig)

    fig, axes = plt.subplots(3, 2, figsize=(12, 10), sharex=True)
    a = axes.ravel()
    a[0].plot(t, res["vehicle.v3"] * 1e3, lw=0.8, color="C3")
    a[0].set_title("Body vertical displacement v3 (up +)")
    a[0].set_ylabel("mm")
    a[1].plot(t, res["vehicle.phi"] * 1e3, lw=0.8, color="C4")
    a[1].set_title("Body pitch phi (nose-up +)")
    a[1].set_ylabel("mrad")
    a[2].plot(t, res["vehicle.u3"] * 1e3, lw=0.8, color="C5")
    a[2].set_title("Body surge u3, relative to the averaged motion (+X)")
    a[2].set_ylabel("mm")
    for n in ("contact.R1", "contact.R2"):
        a[3].plot(t, moving_average(t, res[n]) / 1e3, lw=0.8, label=n)
    a[3].set_title("Vertical contact forces, 20 ms average (compression +)")
    a[3].set_ylabel("kN")
    a[3].legend(fontsize=7)
    for n in ("contact.R1x", "contact.R2x"):
        a[4].plot(t, moving_average(t, res[n]) / 1e3, lw=0.8, label=n)
    a[4].set_title("Longitudinal wheel forces on the road, 20 ms average (+X)")
    a[4].set_ylabel("kN")
    a[4].legend(fontsize=7)
    a[5].plot(t, res["vehicle.v"], lw=0.9, color="C0", label="v")
    a[5].set_ylabel("v (m/s)", color="C0")
    a[5].set_title("Speed, position (front axle) and a0")
    tw = a[5].twinx()
    tw.plot(t, res["vehicle.x"], lw=0.9, color="C1")
    tw.set_ylabel("x (m)", color="C1")
    tw2 = a[5].twinx()
    tw2.spines["right"].set_position(("axes", 1.12))
    tw2.plot(t, res["a0"], lw=0.8, color="C2", ls="-.")
    tw2.set_ylabel("a0 (m/s²)", color="C2")
    for ax_ in a:
        deco(ax_)
    for ax_ in axes[-1]:
        ax_.set_xlabel("t (s)")
    fig.suptitle(f"{name}: vehicle (dashed: events)")
    fig.tight_layout()
    paths.append(out / f"{name}_vehicle.png")
    fig.savefig(paths[-1], dpi=100)
    plt.close(fig)
    return paths


PEAKS = ["sensor[1].w", "sensor[2].w", "sensor[1].u", "vehicle.v3", "vehicle.phi",
         "vehicle.u3", "pier[1].V", "vehicle.v", "vehicle.x"]


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scenario", type=Path)
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "scenarios")
    ap.add_argument("--fmu", type=Path, default=None, help="overrides the scenario's fmu")
    ap.add_argument("--no-plots", action="store_true")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)

    scn = scn_mod.load(args.scenario)
    if args.fmu is not None:
        scn.fmu = args.fmu.resolve()
    if not scn.fmu.is_file():
        print(f"simulate: {scn.fmu} not found; build it with python3 scripts/build_fmu.py",
              file=sys.stderr)
        return 1
    model = Model(scn.fmu)
    try:
        t0 = time.perf_counter()
        res = scn_mod.run(scn, model, progress=not args.quiet)
        wall = time.perf_counter() - t0
        sensors = {f"sensor[{k}]": float(scn.parameters.get(f"sensor[{k}].x",
                                                            model.start(f"sensor[{k}].x")))
                   for k in range(1, 5)}
    finally:
        model.close()
    args.out.mkdir(parents=True, exist_ok=True)
    csv_path = args.out / f"{scn.name}.csv"
    res.write_csv(csv_path)
    print(f"simulate: {scn.name}: {len(res.data)} rows, t = 0 .. {res['time'][-1]:.6f} s "
          f"in {wall:.2f} s wall")
    for te, msg in res.events:
        print(f"  event t = {te:.6f} s: {msg}")
    t = res["time"]
    for n in PEAKS:
        y = res[n]
        i, j = int(np.argmax(y)), int(np.argmin(y))
        print(f"  {n:<12} max {y[i]: .6e} at t = {t[i]:.3f} s   min {y[j]: .6e} at t = {t[j]:.3f} s")
    written = [csv_path]
    if not args.no_plots:
        written += plot(res, sensors, scn.name, args.out)
    print("simulate: wrote " + ", ".join(str(p) for p in written))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

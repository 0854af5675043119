#!/usr/bin/env python3
"""Simulates one of the paper's validation cases through the FMU with FMPy (default: example 2,
case 3: braking from 40 to 30 m/s over the three-span bridge).

    .venv/bin/python scripts/run_example.py [--case ex2_case3] [--fmu dist/VehicleBridge.fmu]
                                            [--out out]

Writes <out>/<case>.csv (every output of the FMU, every 1 ms) and <out>/<case>.png (deck
displacements at the sensors, the vehicle body's response and the speed), and prints the peak
values. Example 2 case 3: the defaults except vehicle.v0 = 40 m/s; a0 = -5 m/s^2 until v = 30 m/s
(t = 2 s), then 0; from t = 0 (front wheel at x = 0) until the rear axle has left the 120 m deck
(x - 14 m > 120 m at t = 2 + 64/30 s) plus 0.5 s: t_end = 4.6333 s.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.util import write_csv  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import vbi_cases  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
OUTPUT_INTERVAL = 1e-3  # s


def simulate(case: vbi_cases.Case, fmu: Path):
    """Runs `case` through the FMU; returns fmpy's structured result (every output)."""
    return simulate_fmu(
        str(fmu),
        fmi_type="CoSimulation",
        start_time=0.0,
        stop_time=case.t_end,
        input=case.input_table(),
        output_interval=OUTPUT_INTERVAL,
        start_values=case.start_values(),
    )


def sensor_positions(case: vbi_cases.Case, fmu: Path) -> dict[str, float]:
    """sensor[k] -> its x (m): the case's start value, else the modelDescription's."""
    md = read_model_description(str(fmu))
    out = {}
    for v in md.modelVariables:
        if v.name.startswith("sensor[") and v.name.endswith("].x"):
            key = v.name[: -len(".x")]
            out[key] = float(case.start_values().get(v.name, v.start))
    return out


# Channels whose peaks are printed: the deck at the sensors, the body, the speed.
PEAK_CHANNELS = ["sensor[1].w", "sensor[2].w", "sensor[2].u",
                 "vehicle.v3", "vehicle.phi", "vehicle.u3", "vehicle.v"]


def peaks(result, names) -> list[str]:
    t = result["time"]
    lines = []
    for name in names:
        y = result[name]
        i_max, i_min = int(np.argmax(y)), int(np.argmin(y))
        lines.append(f"  {name:<14} max {y[i_max]: .6e} at t = {t[i_max]:.3f} s   "
                     f"min {y[i_min]: .6e} at t = {t[i_min]:.3f} s")
    return lines


def plot(result, case: vbi_cases.Case, sensors: dict[str, float], path: Path) -> None:
    t = result["time"]
    fig, axes = plt.subplots(4, 2, figsize=(12, 12), sharex=True)
    ax = axes.ravel()

    def events(a):
        if case.t_accel_end < case.t_end:
            a.axvline(case.t_accel_end, color="0.5", ls="--", lw=0.8)
        a.axvline(case.t_rear_leaves, color="0.5", ls=":", lw=0.8)
        a.grid(True, lw=0.3)

    for name in ("sensor[1].w", "sensor[2].w"):
        key = name[: -len(".w")]
        ax[0].plot(t, result[name] * 1e3, lw=0.9, label=f"{key}.w, x = {sensors.get(key, float('nan')):g} m")
    ax[0].set_title("Deck vertical displacement (up +)")
    ax[0].set_ylabel("w (mm)")
    ax[0].legend(fontsize=8)

    key = "sensor[2]"
    ax[1].plot(t, result["sensor[2].u"] * 1e3, lw=0.9, color="C2")
    ax[1].set_title(f"Deck longitudinal displacement at x = {sensors.get(key, float('nan')):g} m (+X)")
    ax[1].set_ylabel("u (mm)")

    ax[2].plot(t, result["vehicle.v3"] * 1e3, lw=0.9, color="C3")
    ax[2].set_title("Body vertical displacement v3 (up +)")
    ax[2].set_ylabel("v3 (mm)")

    ax[3].plot(t, result["vehicle.phi"] * 1e3, lw=0.9, color="C4")
    ax[3].set_title("Body pitch phi (nose-up +)")
    ax[3].set_ylabel("phi (mrad)")

    ax[4].plot(t, result["vehicle.u3"] * 1e3, lw=0.9, color="C5")
    ax[4].set_title("Body longitudinal displacement u3, relative to the averaged motion (+X)")
    ax[4].set_ylabel("u3 (mm)")

    ax[5].plot(t, result["vehicle.v"], lw=0.9, color="C6")
    ax[5].set_title("Speed v")
    ax[5].set_ylabel("v (m/s)")

    # Contact forces alias at 1 ms sampling (about 1 kHz wheel modes): show 20 ms averages.
    n = max(1, int(round(0.02 / OUTPUT_INTERVAL)))
    kernel = np.ones(n) / n
    for name in ("contact.R1", "contact.R2"):
        ax[6].plot(t[n - 1:], np.convolve(result[name], kernel, "valid") / 1e3, lw=0.9, label=name)
    ax[6].set_title("Vertical contact forces, 20 ms moving average (compr. +)")
    ax[6].set_ylabel("R (kN)")
    ax[6].legend(fontsize=8)
    for name in ("contact.R1x", "contact.R2x"):
        ax[7].plot(t[n - 1:], np.convolve(result[name], kernel, "valid") / 1e3, lw=0.9, label=name)
    ax[7].set_title("Longitudinal wheel forces on the road, 20 ms moving average (+X)")
    ax[7].set_ylabel("Rx (kN)")
    ax[7].legend(fontsize=8)

    for a in ax:
        events(a)
    for a in axes[-1]:
        a.set_xlabel("t (s)")
    fig.suptitle(
        f"{case.name}: v0 = {case.v0:g} m/s, a0 = {case.a0:g} m/s² until v = {case.v_target:g} m/s "
        f"(dashed: a0 -> 0; dotted: rear axle leaves the {case.deck_length:g} m deck)"
    )
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", default="ex2_case3", choices=sorted(vbi_cases.CASES))
    ap.add_argument("--fmu", type=Path, default=ROOT / "dist" / "VehicleBridge.fmu")
    ap.add_argument("--out", type=Path, default=ROOT / "out")
    args = ap.parse_args(argv)

    case = vbi_cases.CASES[args.case]
    if not args.fmu.is_file():
        print(f"run_example: {args.fmu} not found; build it with python3 scripts/build_fmu.py",
              file=sys.stderr)
        return 1
    print(f"run_example: {case.name}, start values {case.start_values()}, "
          f"a0 = {case.a0:g} m/s² until t = {case.t_accel_end:g} s, t_end = {case.t_end:.6f} s")
    result = simulate(case, args.fmu)

    args.out.mkdir(parents=True, exist_ok=True)
    csv_path = args.out / f"{case.name}.csv"
    png_path = args.out / f"{case.name}.png"
    write_csv(str(csv_path), result)
    plot(result, case, sensor_positions(case, args.fmu), png_path)

    print(f"run_example: {len(result)} samples, t = {result['time'][0]:g} .. {result['time'][-1]:.6f} s")
    print("peak values:")
    for line in peaks(result, PEAK_CHANNELS):
        print(line)
    print(f"run_example: wrote {csv_path} and {png_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

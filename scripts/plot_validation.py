"""Plots of the validation study (docs/validation.md) from the CSVs that
`target/release/validation_study --out-dir out/validation` writes.

    .venv/bin/python scripts/plot_validation.py [--in out/validation] [--out out/figures]

Writes validation_convergence.png (the FE scheme's largest difference from the
semi-theoretical scheme against dt, on the reference's mesh, per channel group and case) and
validation_ex2-3.png (ex2 case 3: FE at the paper's setting over the semi-theoretical scheme).
"""
import argparse
import csv
import pathlib
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CASES = ["ex1-1", "ex1-2", "ex2-1", "ex2-2", "ex2-3"]
WINDOWED = ("vehicle.v1", "vehicle.v2", "vehicle.u1", "vehicle.u2", "contact.")


def load_summary(path):
    table = defaultdict(dict)
    with open(path) as f:
        for row in csv.DictReader(f):
            table[(row["case"], row["run"])][row["channel"]] = float(row["relative_difference"])
    return table


def load_series(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def moving_average(v, half=10):
    kernel = np.ones(2 * half + 1)
    num = np.convolve(v, kernel, mode="same")
    den = np.convolve(np.ones_like(v), kernel, mode="same")
    return num / den


def convergence_plot(table, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for case in CASES:
        runs = sorted(
            (float(r.split("_")[2]), r) for (c, r) in table if c == case and r.startswith("fe_20_")
        )
        dts = [dt for dt, _ in runs]
        smooth = [max(v for k, v in table[(case, r)].items()
                      if not k.startswith(WINDOWED) and not k.endswith("[4].w")) for _, r in runs]
        forces = [max(v for k, v in table[(case, r)].items() if k.startswith("contact.")) for _, r in runs]
        axes[0].loglog(dts, smooth, "o-", label=case)
        axes[1].loglog(dts, forces, "o-", label=case)
    for ax, title in zip(axes, ["deck and body channels", "contact forces (20 ms averages)"]):
        dt = np.array([1.25e-4, 1e-3])
        ax.loglog(dt, 3e-3 * (dt / 1e-3), "k--", lw=0.8, label="order 1")
        ax.loglog(dt, 3e-3 * (dt / 1e-3) ** 2, "k:", lw=0.8, label="order 2")
        ax.set_xlabel("FE time step dt (s), 20 elements per span")
        ax.set_ylabel("largest difference / channel peak")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("FE scheme vs semi-theoretical scheme (20 el/span, dt = 2e-5 s)")
    fig.tight_layout()
    fig.savefig(out / "validation_convergence.png", dpi=110)
    plt.close(fig)


def overlay_plot(src, out, case="ex2-3"):
    fe = load_series(src / f"{case}_fe_6_1e-3.csv")
    semi = load_series(src / f"{case}_semi.csv")
    channels = [("sensor[2].w", "deck w at x = 60 m (m)", False),
                ("sensor[2].u", "deck u at x = 60 m (m)", False),
                ("vehicle.v3", "body v3 (m)", False),
                ("vehicle.phi", "body pitch (rad)", False),
                ("vehicle.u3", "body u3 (m)", False),
                ("contact.R1x", "R1x, 20 ms average (N)", True)]
    fig, axes = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    for ax, (name, label, windowed) in zip(axes.flat, channels):
        a, b = fe[name], semi[name]
        if windowed:
            a, b = moving_average(a), moving_average(b)
        ax.plot(semi["time"], b, "k-", lw=1.6, label="semi-theoretical (20 el, dt 2e-5)")
        ax.plot(fe["time"], a, "r--", lw=1.0, label="FE (6 el, dt 1e-3)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(f"{case}: braking 40 -> 30 m/s at 5 m/s2")
    fig.tight_layout()
    fig.savefig(out / f"validation_{case}.png", dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--in", dest="src", default="out/validation")
    parser.add_argument("--out", default="out/figures")
    args = parser.parse_args()
    src, out = pathlib.Path(args.src), pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    convergence_plot(load_summary(src / "summary.csv"), out)
    overlay_plot(src, out)
    print(f"wrote {out / 'validation_convergence.png'} and {out / 'validation_ex2-3.png'}")


if __name__ == "__main__":
    main()

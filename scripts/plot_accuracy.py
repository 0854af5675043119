"""Plot of the accuracy study (docs/validation.md, "Accuracy per step") from the summaries
that `target/release/accuracy_study --variant <v> --out <dir>/<v>.csv` writes.

    .venv/bin/python scripts/plot_accuracy.py [--in out/accuracy] [--out out/figures]

Writes accuracy_per_step.png: per channel group, the largest error over the five paper cases
against dt, for each variant found in the input folder (stiff piers on the body only: they
hardly sway, so their deck u's relative error has a tiny peak behind it).
"""
import argparse
import csv
import pathlib
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

GROUPS = [
    ("body v3, phi, u3 (pointwise)", ["v3", "phi", "u3"], 2e-3),
    ("deck w and u (pointwise)", ["w", "u"], 5e-3),
    ("deck w and u (20 ms average)", ["w_avg", "u_avg"], 1e-3),
]
VARIANTS = ["paper", "damped", "stiff-piers", "steady", "soft", "fine", "modal-exact"]


def worst(path):
    """dt -> group -> largest error over the cases."""
    table = defaultdict(lambda: defaultdict(float))
    with open(path) as f:
        for row in csv.DictReader(f):
            for title, names, _ in GROUPS:
                value = max(float(row[n]) for n in names)
                table[float(row["dt"])][title] = max(table[float(row["dt"])][title], value)
    return table


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--in", dest="src", default="out/accuracy")
    parser.add_argument("--out", default="out/figures")
    args = parser.parse_args()
    src, out = pathlib.Path(args.src), pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, len(GROUPS), figsize=(13, 4.6), sharey=True)
    for variant in VARIANTS:
        path = src / f"{variant}.csv"
        if not path.exists():
            continue
        table = worst(path)
        dts = sorted(table)
        for i, (ax, (title, _, _)) in enumerate(zip(axes, GROUPS)):
            # Stiff piers hardly sway: their deck u has a tiny peak, its relative error says
            # nothing; they are there for the body.
            if variant == "stiff-piers" and i > 0:
                continue
            ax.loglog(dts, [100 * table[dt][title] for dt in dts], "o-", label=variant,
                      color=f"C{VARIANTS.index(variant)}")
    for ax, (title, _, target) in zip(axes, GROUPS):
        dts = [1.25e-4, 1e-3]
        ax.loglog(dts, [100 * target * (dt / 1e-3) ** 2 for dt in dts], "k:", lw=1,
                  label="second order")
        ax.axhline(100 * target, color="r", lw=0.8, ls="--", label="target at 1 ms")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("dt (ms)")
        ticks = [1.25e-4, 2.5e-4, 5e-4, 1e-3]
        ax.set_xticks(ticks, [f"{1e3 * t:g}" for t in ticks])
        ax.minorticks_off()
        ax.grid(True, which="both", lw=0.3)
    axes[0].set_ylabel("largest error over the five cases (% of peak)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="lower center", ncol=len(labels))
    fig.suptitle("Error against dt = 1.25e-5 s, per variant of the paper cases", fontsize=11)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.savefig(out / "accuracy_per_step.png", dpi=110)
    print(out / "accuracy_per_step.png")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Reproduces Figs. 5 and 7 of Ju & Lin (2007): displacements at the beam centre(s) (deck
midspan, vertical and longitudinal) and at the body mass centre (v3, u3, phi) for example 1
cases 1-2 and example 2 cases 1-3. The FE scheme run through the FMU (scenario files
scenarios/ex*_case*.toml, 6 elements per span, dt = 1 ms) is overlaid on the semi-theoretical
scheme run by the Rust core (20 elements per span, dt = 1e-6 s, fixed-point iteration), read
from the CSVs of `target/release/validation_study --out-dir out/validation`.

    .venv/bin/python scripts/paper_figures.py [--semi-dir out/validation] [--fmu dist/VehicleBridge.fmu]
                                              [--figures docs/figures] [--doc docs/paper-figures.md]

For every curve it prints and writes max_t |FE(t) - semi(t)| / max_t |semi(t)| (both sampled
at the same 1 ms instants, over the FE run's time span).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from vbi import scenario as scn_mod  # noqa: E402
from vbi.fmu import ROOT, Model  # noqa: E402

CASES = {
    "ex1": [("ex1_case1", "ex1-1", "case 1: a0 = +5 m/s², 30 → 40 m/s"),
            ("ex1_case2", "ex1-2", "case 2: a0 = +2 m/s², 30 → 40 m/s")],
    "ex2": [("ex2_case1", "ex2-1", "case 1: a0 = +5 m/s², 30 → 45 m/s"),
            ("ex2_case2", "ex2-2", "case 2: a0 = +2 m/s², 30 → 45 m/s"),
            ("ex2_case3", "ex2-3", "case 3: a0 = −5 m/s², 40 → 30 m/s")],
}
# (channel, label, scale, unit); the midspan sensors: ex1 sensor[1] at 20 m; ex2 sensors 1-3 at
# 20, 60 and 100 m (the centres of the three spans).
CHANNELS = {
    "ex1": [("sensor[1].w", "deck midspan w, x = 20 m", 1e3, "mm"),
            ("sensor[1].u", "deck midspan u, x = 20 m", 1e3, "mm"),
            ("vehicle.v3", "body v3", 1e3, "mm"),
            ("vehicle.u3", "body u3", 1e3, "mm"),
            ("vehicle.phi", "body phi", 1e3, "mrad")],
    "ex2": [("sensor[1].w", "midspan 1 w, x = 20 m", 1e3, "mm"),
            ("sensor[2].w", "midspan 2 w, x = 60 m", 1e3, "mm"),
            ("sensor[3].w", "midspan 3 w, x = 100 m", 1e3, "mm"),
            ("sensor[1].u", "midspan 1 u, x = 20 m", 1e3, "mm"),
            ("sensor[2].u", "midspan 2 u, x = 60 m", 1e3, "mm"),
            ("sensor[3].u", "midspan 3 u, x = 100 m", 1e3, "mm"),
            ("vehicle.v3", "body v3", 1e3, "mm"),
            ("vehicle.u3", "body u3", 1e3, "mm"),
            ("vehicle.phi", "body phi", 1e3, "mrad")],
}
FIGURES = {"ex1": "fig5_ex1.png", "ex2": "fig7_ex2.png"}


def read_semi(path: Path) -> dict:
    data = np.genfromtxt(path, delimiter=",", names=True, deletechars="")
    return {n: np.asarray(data[n], float) for n in data.dtype.names}


def relative_difference(t_fe, y_fe, t_semi, y_semi) -> float:
    """max |FE - semi| / max |semi| at the FE instants inside the semi run's span."""
    m = (t_fe >= t_semi[0] - 1e-9) & (t_fe <= t_semi[-1] + 1e-9)
    ys = np.interp(t_fe[m], t_semi, y_semi)
    peak = np.max(np.abs(y_semi))
    return float(np.max(np.abs(y_fe[m] - ys)) / peak) if peak > 0 else float("nan")


def run_example(ex: str, model: Model, semi_dir: Path, fig_path: Path) -> list[tuple]:
    cases, channels = CASES[ex], CHANNELS[ex]
    fig, axes = plt.subplots(len(channels), len(cases), figsize=(4.6 * len(cases), 1.9 * len(channels)),
                             sharex="col", squeeze=False)
    rows = []
    for j, (scn_name, semi_name, title) in enumerate(cases):
        scn = scn_mod.load(ROOT / "scenarios" / f"{scn_name}.toml")
        res = scn_mod.run(scn, model, progress=False)
        semi = read_semi(semi_dir / f"{semi_name}_semi.csv")
        t = res["time"]
        for i, (ch, label, scale, unit) in enumerate(channels):
            ax = axes[i, j]
            ax.plot(semi["time"], semi[ch] * scale, color="k", lw=1.6, alpha=0.45,
                    label="semi-theoretical (Rust core, 20 el./span, dt = 1e-6 s)")
            ax.plot(t, res[ch] * scale, color="C3", lw=0.8, ls="--",
                    label="FE scheme (FMU, 6 el./span, dt = 1 ms)")
            d = relative_difference(t, res[ch], semi["time"], semi[ch])
            rows.append((ex, scn_name, ch, d, float(np.max(np.abs(semi[ch])))))
            ax.text(0.99, 0.04, f"max diff {100 * d:.2f}% of peak", transform=ax.transAxes,
                    ha="right", va="bottom", fontsize=7)
            ax.grid(True, lw=0.3)
            if j == 0:
                ax.set_ylabel(f"{label}\n({unit})", fontsize=8)
            if i == 0:
                ax.set_title(title, fontsize=9)
            if i == len(channels) - 1:
                ax.set_xlabel("t (s)")
    axes[0, 0].legend(fontsize=6, loc="upper left")
    name = "Fig. 5, example 1 (one 40 m span, 10 m piers)" if ex == "ex1" else \
        "Fig. 7, example 2 (three 40 m spans, 15 m piers)"
    fig.suptitle(f"{name}: FE scheme through the FMU vs the semi-theoretical scheme", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    fig_path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(fig_path, dpi=90)
    plt.close(fig)
    return rows


def write_doc(path: Path, rows: list[tuple], figures: dict, semi_dir: Path) -> None:
    lines = [
        "# Paper figures: FE scheme (FMU) vs semi-theoretical scheme (Rust core)",
        "",
        "Generated by `.venv/bin/python scripts/paper_figures.py` (do not edit by hand). Figs. 5 and",
        "7 of Ju & Lin (2007): the FE scheme of section 4 through `dist/VehicleBridge.fmu` (the",
        "scenario files `scenarios/ex*_case*.toml`, 6 elements per span, dt = 1 ms), dashed, over",
        "the semi-theoretical scheme of sections 2-3 run by the Rust core (20 elements per span,",
        f"dt = 1e-6 s, fixed-point iteration of the contact forces; `{semi_dir.relative_to(ROOT) if semi_dir.is_relative_to(ROOT) else semi_dir}/<case>_semi.csv`",
        "from `target/release/validation_study`), solid grey.",
        "",
        "Difference of a curve: max over t of |FE(t) - semi(t)| divided by max over t of |semi(t)|,",
        "at the FE output instants (every 1 ms) over the FE run (t = 0 until the rear axle has left",
        "the deck + 0.5 s).",
        "",
    ]
    for ex, fig in figures.items():
        lines += [f"![{ex}](figures/{fig})", ""]
    lines += ["| example | case | channel | peak abs (semi) | max diff / peak |",
              "|---|---|---|---|---|"]
    for ex, case, ch, d, peak in rows:
        lines.append(f"| {ex} | {case} | `{ch}` | {peak:.4e} | {100 * d:.3f} % |")
    worst = max(rows, key=lambda r: r[3])
    lines += ["", f"Largest difference: {100 * worst[3]:.3f} % ({worst[1]}, `{worst[2]}`).", ""]
    path.write_text("\n".join(lines))


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--semi-dir", type=Path, default=ROOT / "out" / "validation")
    ap.add_argument("--fmu", type=Path, default=ROOT / "dist" / "VehicleBridge.fmu")
    ap.add_argument("--figures", type=Path, default=ROOT / "docs" / "figures")
    ap.add_argument("--doc", type=Path, default=ROOT / "docs" / "paper-figures.md")
    args = ap.parse_args(argv)
    missing = [c for ex in CASES.values() for _, c, _ in ex
               if not (args.semi_dir / f"{c}_semi.csv").is_file()]
    if missing:
        print(f"paper_figures: {missing} missing in {args.semi_dir}; run cargo build --release "
              "--bin validation_study && target/release/validation_study --out-dir out/validation",
              file=sys.stderr)
        return 1
    model = Model(args.fmu)
    rows = []
    try:
        for ex in CASES:
            rows += run_example(ex, model, args.semi_dir, args.figures / FIGURES[ex])
    finally:
        model.close()
    for ex, case, ch, d, peak in rows:
        print(f"  {case:<10} {ch:<12} peak {peak:.4e}   max diff / peak {100 * d:7.3f} %")
    write_doc(args.doc, rows, FIGURES, args.semi_dir.resolve())
    print(f"paper_figures: wrote {', '.join(str(args.figures / f) for f in FIGURES.values())}, {args.doc}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

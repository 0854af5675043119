"""Figs. 5 and 7 of Ju & Lin (2007): displacements at the beam centre(s) (deck midspan,
vertical and longitudinal) and at the body mass centre (v3, u3, phi) for example 1 cases 1-2 and
example 2 cases 1-3. The FE scheme run through the FMU (the scenario files of the paper's cases,
6 elements per span, dt = 1 ms) is overlaid on the semi-theoretical scheme run by the Rust core
(20 elements per span, fixed-point iteration; its time step is `validation_study --semi-dt`,
2e-5 s by default), read from the CSVs of `target/release/validation_study --out-dir DIR`.

For every curve: max_t |FE(t) - semi(t)| / max_t |semi(t)| (both sampled at the same 1 ms
instants, over the FE run's time span).
"""
from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import scenario as scn_mod  # noqa: E402
from .cases import case_file  # noqa: E402
from .errors import UserError  # noqa: E402
from .fmu import Model  # noqa: E402

SEMI_DT = 2e-5  # s: validation_study's default --semi-dt (src/bin/validation_study.rs)


def seconds(dt: float) -> str:
    """2e-05 -> '2e-5', 0.001 -> '0.001' (as the docs write time steps)."""
    m, e = f"{dt:e}".split("e")
    return f"{dt:g}" if dt >= 1e-3 else f"{float(m):g}e{int(e)}"


def semi_label(semi_dt: float) -> str:
    return f"semi-theoretical (Rust core, 20 el./span, dt = {seconds(semi_dt)} s)"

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


def run_example(ex: str, model: Model, semi_dir: Path, fig_path: Path,
                semi_dt: float = SEMI_DT) -> list[tuple]:
    """The cases of example `ex` through the FMU, against their semi-theoretical CSVs; writes
    the figure (example_figure) to fig_path and returns the rows (example, case, channel,
    max diff / peak, peak)."""
    runs = []
    for scn_name, semi_name, _ in CASES[ex]:
        res = scn_mod.run(scn_mod.load(case_file(scn_name)), model, progress=False)
        runs.append((res, read_semi(semi_dir / f"{semi_name}_semi.csv")))
    fig, rows = example_figure(ex, runs, semi_dt)
    fig_path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(fig_path, dpi=90)
    plt.close(fig)
    return rows


def example_figure(ex: str, runs, semi_dt: float = SEMI_DT):
    """(the figure, the rows) of example `ex`: `runs` holds per case of CASES[ex] the FE
    result and the semi-theoretical one (name -> array, "time" included). Each panel's
    difference is written above it, right-aligned (inside, it covered the curves)."""
    cases, channels = CASES[ex], CHANNELS[ex]
    fig, axes = plt.subplots(len(channels), len(cases),
                             figsize=(5.0 * len(cases), 2.2 * len(channels) + 1.0),
                             sharex="col", squeeze=False)
    rows = []
    for j, ((scn_name, _, title), (res, semi)) in enumerate(zip(cases, runs)):
        t = res["time"]
        for i, (ch, label, scale, unit) in enumerate(channels):
            ax = axes[i, j]
            ax.plot(semi["time"], semi[ch] * scale, color="k", lw=1.6, alpha=0.45,
                    label=semi_label(semi_dt))
            ax.plot(t, res[ch] * scale, color="C3", lw=0.8, ls="--",
                    label="FE scheme (FMU, 6 el./span, dt = 1 ms)")
            d = relative_difference(t, res[ch], semi["time"], semi[ch])
            rows.append((ex, scn_name, ch, d, float(np.max(np.abs(semi[ch])))))
            ax.set_title(f"max diff {100 * d:.2f}% of peak", loc="right", fontsize=9)
            ax.tick_params(labelsize=9)
            ax.grid(True, lw=0.3)
            if j == 0:
                ax.set_ylabel(f"{label}\n({unit})", fontsize=10)
            if i == 0:  # the case's name above the line of the difference
                ax.annotate(title, (0.5, 1.0), xycoords="axes fraction", xytext=(0, 20),
                            textcoords="offset points", ha="center", va="bottom",
                            fontsize=11)
            if i == len(channels) - 1:
                ax.set_xlabel("t (s)", fontsize=10)
    # one legend for the figure, above the panels (inside one it hid the curves)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=2, fontsize=10,
               bbox_to_anchor=(0.5, 0.965))
    name = "Fig. 5, example 1 (one 40 m span, 10 m piers)" if ex == "ex1" else \
        "Fig. 7, example 2 (three 40 m spans, 15 m piers)"
    fig.suptitle(f"{name}: FE scheme through the FMU vs the semi-theoretical scheme", fontsize=13,
                 y=0.995)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    return fig, rows


def write_doc(path: Path, rows: list[tuple], figure_paths: list[Path], semi_dir: Path,
              semi_dt: float = SEMI_DT) -> None:
    lines = [
        "# Paper figures: FE scheme (FMU) vs semi-theoretical scheme (Rust core)",
        "",
        "Generated by `vbi figures` (do not edit by hand). Figs. 5 and",
        "7 of Ju & Lin (2007): the FE scheme of section 4 through `dist/VehicleBridge.fmu` (the",
        "scenario files `scenarios/ex*_case*.toml`, 6 elements per span, dt = 1 ms), dashed, over",
        "the semi-theoretical scheme of sections 2-3 run by the Rust core (20 elements per span,",
        f"dt = {seconds(semi_dt)} s, fixed-point iteration of the contact forces; `{semi_dir}/<case>_semi.csv`",
        "from `target/release/validation_study`), solid grey.",
        "",
        "Difference of a curve: max over t of |FE(t) - semi(t)| divided by max over t of |semi(t)|,",
        "at the FE output instants (every 1 ms) over the FE run (t = 0 until the rear axle has left",
        "the deck + 0.5 s).",
        "",
    ]
    for ex, fig in zip(CASES, figure_paths):
        lines += [f"![{ex}]({os.path.relpath(fig, path.parent)})", ""]
    lines += ["| example | case | channel | peak abs (semi) | max diff / peak |",
              "|---|---|---|---|---|"]
    for ex, case, ch, d, peak in rows:
        lines.append(f"| {ex} | {case} | `{ch}` | {peak:.4e} | {100 * d:.3f} % |")
    worst = max(rows, key=lambda r: r[3])
    lines += ["", f"Largest difference: {100 * worst[3]:.3f} % ({worst[1]}, `{worst[2]}`).", ""]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines))


def semi_files_missing(semi_dir: Path) -> list[str]:
    return [c for ex in CASES.values() for _, c, _ in ex
            if not (semi_dir / f"{c}_semi.csv").is_file()]


def paper_figures(model: Model, semi_dir: Path, figures: Path, semi_dt: float = SEMI_DT):
    """Runs the five cases, writes Figs. 5 and 7 into `figures`; returns the rows
    (example, case, channel, max diff / peak, peak) and the figure paths."""
    missing = semi_files_missing(semi_dir)
    if missing:
        raise UserError(f"--semi-dir {semi_dir}: {', '.join(m + '_semi.csv' for m in missing)} "
                        "missing; make them with cargo build --release -p vbi-validation --bin validation_study "
                        f"&& target/release/validation_study --out-dir {semi_dir}")
    rows, paths = [], []
    for ex in CASES:
        paths.append(figures / FIGURES[ex])
        rows += run_example(ex, model, semi_dir, paths[-1], semi_dt)
    return rows, paths

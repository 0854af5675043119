"""Plots of a scenario run (vbi simulate) and of a paper case (vbi cases NAME): every axis with
quantity and unit, events drawn and named, contact forces and pier base shears shown through the
moving average (the raw signals carry the ~1 kHz wheel modes, docs/model.md)."""
from __future__ import annotations

import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .signals import filtered, interval_of, low_pass, resolves  # noqa: E402

plt.rcParams.update({"font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10,
                     "legend.fontsize": 9})


def event_label(message: str) -> str:
    """A short name of a runner event for the plot ('a0 -> 0', 'rear axle off deck', ...)."""
    m = re.search(r"now a0 = (\S+)", message)
    if m:
        return f"a0 → {m.group(1)} m/s²"
    if message.startswith("rear axle"):
        return "rear axle leaves deck"
    return message.split(";")[0][:30]


def vehicle_panels(body, contact, t, series, lw) -> None:
    """The body's v3, phi, u3 on the three axes `body`, and the filtered vertical and
    longitudinal contact forces on the two axes `contact`; `series(name)` gives an output."""
    for a, (name, title, label, color) in zip(body, (
            ("vehicle.v3", "Body vertical displacement v3 (up +)", "v3 (mm)", "C3"),
            ("vehicle.phi", "Body pitch phi (nose-up +)", "phi (mrad)", "C4"),
            ("vehicle.u3", "Body surge u3, relative to the averaged motion (+X)", "u3 (mm)",
             "C5"))):
        a.plot(t, series(name) * 1e3, lw=lw, color=color)
        a.set_title(title)
        a.set_ylabel(label)
    for a, names, title, sign, label in (
            (contact[0], ("contact.R1", "contact.R2"), "Vertical contact forces",
             "compression +", "R (kN)"),
            (contact[1], ("contact.R1x", "contact.R2x"), "Longitudinal wheel forces on the road",
             "+X", "Rx (kN)")):
        for n in names:
            y, how = filtered(t, series(n))
            a.plot(t, y / 1e3, lw=lw, label=n)
        a.set_title(f"{title}, {how} ({sign})")
        a.set_ylabel(label)
        a.legend()


def mark_events(axes, events, label_axes=None) -> None:
    """Dashed lines at the event times on every axis; named above the plot area of
    `label_axes` (default the first), so that no label covers a curve."""
    for a in axes:
        for te, _ in events:
            a.axvline(te, color="0.45", ls="--", lw=0.8)
        a.grid(True, lw=0.3)
    for a in (label_axes or axes[:1]):
        if events:  # room for the labels between the axes and the title
            a.set_title(a.get_title(), pad=34)
        for te, msg in events:
            a.annotate(event_label(msg), (te, 1.0), xycoords=("data", "axes fraction"),
                       rotation=30, ha="left", va="bottom", fontsize=8, color="0.3")


def legend_outside(a, **kw) -> None:
    """The legend right of the axes, off the data."""
    a.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, **kw)


def scenario_plots(res, sensors: dict, name: str, out: Path, f_cut: float = 30.0,
                   pier_x: dict | None = None) -> list[Path]:
    """<out>/<name>_deck.png and <out>/<name>_vehicle.png. `f_cut`: the low-pass frequency of
    the deck accelerations (EN 1990 A2, vbi.peaks); `pier_x`: pier name -> its x."""
    t = res["time"]
    paths = []
    fig, ax = plt.subplots(5, 1, figsize=(12, 15), sharex=True)
    acc = "raw samples"
    if resolves(interval_of(t), f_cut):
        acc = f"low-pass {f_cut:g} Hz (EN 1990 A2)"
    for k, x in sensors.items():
        ax[0].plot(t, res[f"{k}.w"] * 1e3, lw=0.8, label=f"{k}.w (x = {x:g} m)")
        ax[1].plot(t, res[f"{k}.u"] * 1e3, lw=0.8, label=f"{k}.u (x = {x:g} m)")
        a_k = res[f"{k}.a"]
        ax[2].plot(t, low_pass(t, a_k, f_cut) if acc != "raw samples" else a_k, lw=0.8,
                   label=f"{k}.a (x = {x:g} m)")
        m_k, how_m = filtered(t, res[f"{k}.M"])
        ax[3].plot(t, m_k / 1e3, lw=0.8, label=f"{k}.M (x = {x:g} m)")
    ax[0].set_ylabel("w (mm, up +)")
    ax[0].set_title("Deck vertical displacement at the sensors")
    ax[1].set_ylabel("u (mm, +X)")
    ax[1].set_title("Deck longitudinal displacement at the sensors")
    ax[2].set_ylabel("a (m/s², up +)")
    ax[2].set_title(f"Deck vertical acceleration at the sensors, {acc}")
    ax[3].set_ylabel("M (kN m, sagging +)")
    ax[3].set_title(f"Deck bending moment at the sensors, {how_m}")
    how = "no pier"
    for k in range(1, 10):
        n = f"pier[{k}].V"
        if n in res.names and np.any(res[n] != 0.0):
            y, how = filtered(t, res[n])
            where = f" (x = {pier_x[n]:g} m)" if pier_x and n in pier_x else ""
            ax[4].plot(t, y / 1e3, lw=0.9, label=n + where)
    ax[4].set_ylabel("V (kN, +X)")
    ax[4].set_title(f"Pier base shear, {how} (the raw signal carries the ~1 kHz wheel modes)")
    ax[4].set_xlabel("t (s)")
    mark_events(ax, res.events)
    for a in ax:
        legend_outside(a)
    fig.suptitle(f"{name}: bridge (dashed: events)", fontsize=13)
    fig.tight_layout()
    paths.append(out / f"{name}_deck.png")
    fig.savefig(paths[-1], dpi=100)
    plt.close(fig)

    fig, axes = plt.subplots(4, 2, figsize=(13, 13), sharex=True)
    a = axes.ravel()
    vehicle_panels(a[0:3], a[3:5], t, lambda n: res[n], lw=0.8)
    a[5].plot(t, res["vehicle.v"], lw=1.0, color="C0", label="v (vehicle)")
    if "v_ref" in res.names:
        a[5].plot(t, res["v_ref"], lw=1.0, color="k", ls="--", label="v_ref (target speed)")
        a[5].legend()
    a[5].set_ylabel("v (m/s)")
    a[5].set_title("Speed")
    a[6].plot(t, res["vehicle.x"], lw=0.9, color="C1")
    a[6].set_ylabel("x (m)")
    a[6].set_title("Front-axle position")
    a[7].plot(t, res["a0"], lw=0.9, color="C2")
    a[7].set_ylabel("a0 (m/s²)")
    a[7].set_title("a0, the averaged acceleration (braking −)")
    mark_events(a, res.events, label_axes=[a[0], a[1]])
    for ax_ in axes[-1]:
        ax_.set_xlabel("t (s)")
    fig.suptitle(f"{name}: vehicle (dashed: events)", fontsize=13)
    fig.tight_layout()
    paths.append(out / f"{name}_vehicle.png")
    fig.savefig(paths[-1], dpi=100)
    plt.close(fig)
    return paths


def case_plot(result, case, sensors: dict[str, float], path: Path) -> None:
    """One figure of a paper case run with fmpy.simulate_fmu (structured array `result`)."""
    t = result["time"]
    fig, axes = plt.subplots(4, 2, figsize=(13, 13), sharex=True)
    ax = axes.ravel()
    for name in ("sensor[1].w", "sensor[2].w"):
        key = name[: -len(".w")]
        ax[0].plot(t, result[name] * 1e3, lw=0.9, label=f"{key}.w, x = {sensors[key]:g} m")
    ax[0].set_title("Deck vertical displacement (up +)")
    ax[0].set_ylabel("w (mm)")
    ax[0].legend()
    ax[1].plot(t, result["sensor[2].u"] * 1e3, lw=0.9, color="C2")
    ax[1].set_title(f"Deck longitudinal displacement at x = {sensors['sensor[2]']:g} m (+X)")
    ax[1].set_ylabel("u (mm)")
    ax[5].plot(t, result["vehicle.v"], lw=0.9, color="C6")
    ax[5].set_title("Speed v")
    ax[5].set_ylabel("v (m/s)")
    vehicle_panels(ax[2:5], ax[6:8], t, lambda n: result[n], lw=0.9)
    events = []
    if case.t_accel_end < case.t_end:
        events.append((case.t_accel_end, "now a0 = 0"))
    events.append((case.t_rear_leaves, "rear axle leaves the deck"))
    mark_events(ax, events, label_axes=[ax[0], ax[1]])
    for a in axes[-1]:
        a.set_xlabel("t (s)")
    fig.suptitle(f"{case.name}: v0 = {case.v0:g} m/s, a0 = {case.a0:g} m/s² until "
                 f"v = {case.v_target:g} m/s, {case.deck_length:g} m deck", fontsize=13)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)

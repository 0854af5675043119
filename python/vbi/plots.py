"""Plots of a scenario run (vbi simulate) and of a paper case (vbi cases NAME): every axis with
quantity and unit, events drawn and named (above the top panels, one label for events at one
instant), legends beside the panels or above their curves, contact forces and pier base shears
shown through the moving average (the raw signals carry the ~1 kHz wheel modes,
docs/model.md). The helpers here (mark_events, legend_clear, finish) serve the controller
plots too."""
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


EVENT_GAP = 0.04  # events closer than this fraction of the time axis share one label
CLEAR = "vbi-legend-clear"  # gid of a legend that finish() keeps off the curves


def event_label(message: str) -> str:
    """A short name of a runner event for the plot ('a0 → 0 m/s²', 'rear axle leaves deck',
    'at rest, x = 80 m', ...); a message without a known form is cut at a word."""
    m = re.match(r"vehicle (\d+): (.*)", message)
    if m:  # an event of one vehicle of a traffic run
        return f"{m.group(1)}: {event_label(m.group(2))}"
    m = re.search(r"now a0 = (\S+)", message)
    if m:
        return f"a0 → {m.group(1)} m/s²"
    if message.startswith("rear axle"):
        return "rear axle leaves deck"
    m = re.match(r"vehicle at rest for good at x = (\S+) m", message)
    if m:
        return f"at rest, x = {m.group(1)} m"
    if message.startswith("every vehicle has left"):
        return "all done"
    if message.startswith("its last axle leaves"):
        return "off deck"
    m = re.match(r"at rest for good at x = (\S+) m", message)
    if m:
        return f"at rest, x = {m.group(1)} m"
    m = re.match(r"(max_time = \S+ s) reached", message)
    if m:
        return f"{m.group(1)} reached"
    short = message.split(";")[0]
    return short if len(short) <= 30 else short[:short.rfind(" ", 0, 30)] + " …"


def event_groups(events, span: float) -> list[tuple[float, str]]:
    """(time, label) per group of events closer than EVENT_GAP of the time axis `span`: one
    label, the names joined, at the first one's time (two labels at one time would print over
    each other)."""
    groups: list[tuple[float, list[str]]] = []
    for te, msg in sorted(events, key=lambda e: e[0]):
        name = event_label(msg)
        if groups and te - groups[-1][0] <= EVENT_GAP * span:
            if name not in groups[-1][1]:
                groups[-1][1].append(name)
        else:
            groups.append((te, [name]))
    return [(te, "; ".join(names)) for te, names in groups]


def mark_events(axes, events, label_axes=None) -> None:
    """Dashed lines at the event times on every axis; named above the plot area of
    `label_axes` (default the first), below their titles, so that no label covers a curve."""
    for a in axes:
        for te, _ in events:
            a.axvline(te, color="0.45", ls="--", lw=0.8)
        a.grid(True, lw=0.3)
    if not events:
        return
    lo, hi = axes[0].get_xlim()
    groups = event_groups(events, hi - lo)
    r = axes[0].figure.canvas.get_renderer()
    for a in (label_axes or axes[:1]):
        width = a.get_window_extent(r).width
        texts = []
        for te, label in groups:
            t = a.annotate(label, (te, 1.0), xycoords=("data", "axes fraction"),
                           xytext=(0, 2), textcoords="offset points", rotation=30, ha="left",
                           va="bottom", rotation_mode="anchor", fontsize=8, color="0.3")
            if (hi - te) / (hi - lo) * width < t.get_window_extent(r).width:
                # it would run past the axes' right end (into the next column, or off the
                # figure): it rises to the left instead, ending at its line
                t.set(rotation=-30, ha="right")
            texts.append(t)
        tall = max(t.get_window_extent(r).height for t in texts) * 72.0 / a.figure.dpi
        a.set_title(a.get_title(), pad=tall + 6)  # the title above the tallest label


def legend_outside(a, **kw) -> None:
    """The legend right of the axes, off the data."""
    a.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, **kw)


def legend_clear(a, ncols=None, **kw) -> None:
    """The legend at the top right of the axes, in one row (fewer columns when that is too
    wide, finish()); finish() raises the top of the y range so that no curve runs under it."""
    handles, labels = a.get_legend_handles_labels()
    leg = a.legend(handles, labels, loc="upper right", ncols=ncols or len(handles), **kw)
    leg.set_gid(CLEAR)
    leg.vbi_ncols = ncols or len(handles)  # the columns asked for: Legend has no getter


def _fit_legends(fig, r) -> bool:
    """Every legend_clear legend wider than 90 % of its axes redrawn with half the columns;
    whether one was."""
    changed = False
    for a in fig.axes:
        leg = a.get_legend()
        if leg is None or leg.get_gid() != CLEAR or leg.vbi_ncols < 2:
            continue
        if leg.get_window_extent(r).width > 0.9 * a.get_window_extent(r).width:
            legend_clear(a, ncols=(leg.vbi_ncols + 1) // 2,
                         fontsize=leg.get_texts()[0].get_fontsize())
            changed = True
    return changed


def finish(fig, **layout) -> None:
    """tight_layout below the suptitle, with every legend_clear legend narrower than its axes;
    then each of those legends kept off the curves: the y range raised until the highest value
    (a curve or a horizontal line) lies below the legend."""
    r = fig.canvas.get_renderer()
    sup = fig._suptitle
    if sup is not None and sup.get_text():  # the panels, their titles and labels below it
        rect = layout.get("rect", (0.0, 0.0, 1.0, 1.0))
        below = sup.get_window_extent(r).y0 / fig.bbox.height - 0.005
        layout["rect"] = (*rect[:3], min(rect[3], below))
    while _fit_legends(fig, r):
        pass
    fig.tight_layout(**layout)
    while _fit_legends(fig, r):
        fig.tight_layout(**layout)
    for a in fig.axes:
        leg = a.get_legend()
        if leg is None or leg.get_gid() != CLEAR:
            continue
        box = a.get_window_extent(r)
        free = (leg.get_window_extent(r).y0 - box.y0) / box.height - 0.04
        lo, hi = a.get_ylim()
        top = a.dataLim.y1
        if free > 0.2 and top > lo and lo + (top - lo) / free > hi:
            a.set_ylim(lo, lo + (top - lo) / free)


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
        legend_clear(a)


def scenario_plots(res, sensors: dict, name: str, out: Path, f_cut: float = 30.0,
                   pier_x: dict | None = None, deck_length: float | None = None) -> list[Path]:
    """<out>/<name>_deck.png and <out>/<name>_vehicle.png (scenario_figures)."""
    paths = []
    for suffix, fig in zip(("deck", "vehicle"),
                           scenario_figures(res, sensors, name, f_cut, pier_x, deck_length)):
        paths.append(out / f"{name}_{suffix}.png")
        fig.savefig(paths[-1], dpi=100)
        plt.close(fig)
    return paths


def coincide_note(curves: dict, scale: float, unit: str) -> str:
    """' (the N curves lie within D unit of each other: ...)' when they are within 2 % of their
    peak of each other (one line is seen where N are listed), else ''."""
    ys = np.array(list(curves.values()), float)
    peak = float(np.max(np.abs(ys))) if ys.size else 0.0
    if len(curves) < 2 or peak == 0.0:
        return ""
    spread = float(np.max(ys.max(axis=0) - ys.min(axis=0)))
    if spread > 0.02 * peak:
        return ""
    return (f" (the {len(curves)} curves lie within {spread * scale:.2g} {unit} of each other: "
            "the deck moves as one along X)")


def scenario_figures(res, sensors: dict, name: str, f_cut: float = 30.0,
                     pier_x: dict | None = None, deck_length: float | None = None):
    """(deck, vehicle): the figures of a scenario run. `f_cut`: the low-pass frequency of the
    deck accelerations (EN 1990 A2, vbi.peaks); `pier_x`: name -> x of every pier the bridge
    has (those the FMU does not output are named in the pier panel's title); `deck_length`:
    drawn on the position panel."""
    t = res["time"]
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
    ax[1].set_title("Deck longitudinal displacement at the sensors" + coincide_note(
        {k: res[f"{k}.u"] for k in sensors}, 1e3, "mm"))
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
    title = f"Pier base shear, {how} (the raw signal carries the ~1 kHz wheel modes)"
    unreported = [n for n in (pier_x or {}) if n not in res.names]
    if unreported:
        ks = ", ".join(n[len("pier["):-len("].V")] for n in unreported)
        xs = ", ".join(f"{pier_x[n]:g}" for n in unreported)
        title += (f"\npier{'s' if len(unreported) > 1 else ''} {ks} (x = {xs} m) not shown: "
                  "the FMU outputs the base forces of the first four")
    ax[4].set_title(title)
    ax[4].set_xlabel("t (s)")
    mark_events(ax, res.events)
    for a in ax:
        legend_outside(a)
    fig.suptitle(f"{name}: bridge (dashed: events)", fontsize=13)
    finish(fig)
    deck = fig

    fig, axes = plt.subplots(4, 2, figsize=(13, 13), sharex=True)
    a = axes.ravel()
    vehicle_panels(a[0:3], a[3:5], t, lambda n: res[n], lw=0.8)
    a[5].plot(t, res["vehicle.v"], lw=1.0, color="C0", label="v (vehicle)")
    if "v_ref" in res.names:
        a[5].plot(t, res["v_ref"], lw=1.0, color="k", ls="--", label="v_ref (target speed)")
        legend_clear(a[5])
    a[5].set_ylabel("v (m/s)")
    a[5].set_title("Speed")
    a[6].plot(t, res["vehicle.x"], lw=0.9, color="C1", label="front axle x")
    if deck_length is not None:
        a[6].axhline(deck_length, color="0.3", ls=":", lw=0.9,
                     label=f"deck end, x = {deck_length:g} m")
        legend_clear(a[6])
    a[6].set_ylabel("x (m)")
    a[6].set_title("Front-axle position")
    a[7].plot(t, res["a0"], lw=0.9, color="C2")
    a[7].set_ylabel("a0 (m/s²)")
    a[7].set_title("a0, the averaged acceleration (braking −)")
    mark_events(a, res.events, label_axes=[a[0], a[1]])
    for ax_ in axes[-1]:
        ax_.set_xlabel("t (s)")
    fig.suptitle(f"{name}: vehicle (dashed: events)", fontsize=13)
    finish(fig)
    return deck, fig


def case_plot(result, case, sensors: dict[str, float], path: Path) -> None:
    """<path>: the figure of case_figure."""
    fig = case_figure(result, case, sensors)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def case_figure(result, case, sensors: dict[str, float]):
    """The figure of a paper case run with fmpy.simulate_fmu (structured array `result`)."""
    t = result["time"]
    fig, axes = plt.subplots(4, 2, figsize=(13, 13), sharex=True)
    ax = axes.ravel()
    for name in ("sensor[1].w", "sensor[2].w"):
        key = name[: -len(".w")]
        ax[0].plot(t, result[name] * 1e3, lw=0.9, label=f"{key}.w, x = {sensors[key]:g} m")
    ax[0].set_title("Deck vertical displacement (up +)")
    ax[0].set_ylabel("w (mm)")
    legend_clear(ax[0])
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
    until = f"until v = {case.v_target:g} m/s"
    if case.t_accel_end >= case.t_end:  # the run ends before the target speed
        until += f" (not reached: {float(result['vehicle.v'][-1]):.4g} m/s at the end)"
    fig.suptitle(f"{case.name}: v0 = {case.v0:g} m/s, a0 = {case.a0:g} m/s² {until}, "
                 f"{case.deck_length:g} m deck", fontsize=13)
    finish(fig, rect=(0, 0, 1, 0.97))
    return fig


def traffic_figure(res, name: str, deck: float, span: float | None = None):
    """A traffic run (vbi.scenario.traffic): each vehicle's speed and a0, its position with the
    deck's ends, and every pier's base shear (20 ms average) with their sum and its envelope."""
    t = res["time"]
    n = sum(1 for c in res.names if re.fullmatch(r"vehicle\[\d+\]\.a0", c))
    piers = sorted((c for c in res.names if re.fullmatch(r"pier\[\d+\]\.V", c)),
                   key=lambda c: int(c[5:c.index("]")]))
    fig, (av, ax, ap) = plt.subplots(3, 1, figsize=(11, 9), sharex=True)
    for k in range(1, n + 1):
        line, = av.plot(t, res[f"vehicle[{k}].v"], lw=1.2, label=f"vehicle {k}")
        av.plot(t, res[f"vehicle[{k}].a0"], lw=0.8, ls=":", color=line.get_color())
        ax.plot(t, res[f"vehicle[{k}].x"], lw=1.2, color=line.get_color(),
                label=f"vehicle {k} first axle")
        ax.plot(t, res[f"vehicle[{k}].x"] - res[f"vehicle[{k}].length"], lw=0.8, ls="--",
                color=line.get_color(), label=f"vehicle {k} last axle")
    av.set(title="Speeds (solid, m/s) and a0 (dotted, m/s²)", ylabel="v (m/s), a0 (m/s²)")
    ax.axhline(0.0, color="0.3", lw=0.8)
    ax.axhline(deck, color="0.3", lw=0.8)
    ax.set(title=f"Positions (deck from x = 0 to {deck:g} m)", ylabel="x (m)")
    total = np.zeros_like(t)
    for c in piers:
        y, how = filtered(t, res[c])
        total = total + y
        k = int(c[5:c.index("]")])
        ap.plot(t, y / 1e3, lw=0.9,
                label=c if span is None else f"{c} (x = {(k - 1) * span:g} m)")
    if piers:
        ap.plot(t, total / 1e3, lw=1.6, color="k", label="sum")
        ap.set_title(f"Pier base shears ({how}); sum {total.min() / 1e3:.4g} .. "
                     f"{total.max() / 1e3:.4g} kN")
    ap.set(xlabel="t (s)", ylabel="V (kN)")
    for a in (av, ax, ap):
        legend_outside(a, fontsize=8)
    mark_events([av, ax, ap], res.events)
    fig.suptitle(f"{name}: {n} vehicles")
    finish(fig)
    return fig


def traffic_plot(res, name: str, out: Path, deck: float, span: float | None = None) -> Path:
    """traffic_figure written to <out>/<name>_traffic.png."""
    fig = traffic_figure(res, name, deck, span)
    path = out / f"{name}_traffic.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path

"""Parameter sweeps of braking on the bridge (speed x deceleration x braking start position x
road seed) and their dynamic amplification factors (DAF), serially or on dask.distributed.

Each point: the base start values (a scenario's [parameters], defaults otherwise) and the
point's own "params" (vbi sweep --vary), vehicle.v0, a0 = 0 until the front axle reaches x_brake, then
-decel until v = 0, then 0; until the rear axle has left the deck + 0.5 s (or 1 s after the
stop). The *braking phase* is from the braking start (front axle at x_brake) to the stop or to
the rear axle leaving the deck, whichever comes first.

DAF of a channel y (docs/tools.md):

    DAF = max_{t in braking phase} |y_dyn(t)| / max_{t in braking phase} |y_stat(x(t))|
    y_stat(x) = y_weight(x) + decel * y_unit * s(x)

y_weight(x): the static response to the vehicle's weight with the front axle at x (a 0.5 m/s
crawl); y_unit: the static response per m/s2 of steady braking deceleration, i.e. to the
horizontal force (m1 + m2 + m3) * 1 m/s2 in +X (g = 0, the vehicle at rest on the deck, a small
a0 held until settled); s(x): the share of that force carried by the axles on the deck at x
(each wheel's share from the settled R1x, R2x). So numerator and denominator are the same loads
at the same positions; the dynamic part is all the ratio measures.
Pier base shear V is dominated by the fast (wheel-mode) content of the contact forces; its
dynamic value is a 20 ms centred moving average (SHEAR_FILTER), the same filter as the plots.
Channels: w (deck midspan deflection), u (deck longitudinal displacement at sensor[2]),
V (pier base shear). For w and V the reported DAF is that of the span / pier with the largest
static value during the braking phase (the governing one); every span's and pier's own DAF is
in the CSV too.
"""
from __future__ import annotations

import atexit
import hashlib
import importlib.util
import itertools
import os
import shutil
import tempfile
import textwrap
import threading
from pathlib import Path

import numpy as np

from . import scenario as scn_mod
from .errors import UserError
from .fmu import Model, Slave
from .signals import FILTER, centred_average

_MODELS: dict = {}
_MODELS_LOCK = threading.Lock()
MIDSPANS = (1, 2, 3)     # sensors at the midspans of the three spans (defaults: 20, 60, 100 m)
PIERS = (1, 2, 3, 4)
CHANNELS = ("w", "u", "V")
SHEAR_FILTER = FILTER    # s: centred moving-average window of the pier base shear
OUTPUT_INTERVAL = 1e-3   # s: every Newmark step (solver.dt) so the shear filter sees no aliasing


def model_from_bytes(fmu_bytes: bytes) -> Model:
    """One extracted Model per process and FMU content (cached until close_models()). The
    FMU's bytes go to a private temporary folder only for the extraction."""
    key = hashlib.sha256(fmu_bytes).hexdigest()[:16]
    with _MODELS_LOCK:  # a dask worker's threads ask at once: one extraction, none leaked
        if key not in _MODELS:
            folder = tempfile.mkdtemp(prefix="vbi_sweep_")
            try:
                path = os.path.join(folder, "VehicleBridge.fmu")
                with open(path, "wb") as f:
                    f.write(fmu_bytes)
                _MODELS[key] = Model(path)
            finally:
                shutil.rmtree(folder, ignore_errors=True)
            if len(_MODELS) == 1:
                atexit.register(close_models)
        return _MODELS[key]


def close_models() -> int:
    """Removes this process's extracted FMUs (on every exit path of a sweep; on dask workers
    through client.run). Returns how many there were."""
    with _MODELS_LOCK:
        n = len(_MODELS)
        while _MODELS:
            _MODELS.popitem()[1].close()
    return n


def _geometry(model: Model, base: dict):
    p = {n: base.get(n, model.start(n)) for n in ("bridge.nSpans", "bridge.spanLength",
                                                   "vehicle.D1", "vehicle.D2")}
    return p["bridge.nSpans"] * p["bridge.spanLength"], p["vehicle.D1"] + p["vehicle.D2"]


def check_point(point: dict, deck: float) -> None:
    """UserError for a point whose braking phase is not defined."""
    if not point["v0"] > 0:
        raise UserError(f"--v0 {point['v0']:g}: the speed must be > 0 m/s (a vehicle at rest "
                        "never reaches its braking point)")
    if not point["decel"] > 0:
        raise UserError(f"--decel {point['decel']:g}: the deceleration must be > 0 m/s2 "
                        "(braking; a0 = -decel)")
    if not 0 <= point["x_brake"] < deck:
        raise UserError(f"--x-brake {point['x_brake']:g}: must be in [0, {deck:g}) m, on the "
                        "deck (front axle), so that the braking happens on the bridge")


def run_point(fmu_bytes: bytes, point: dict, base: dict) -> dict:
    """One braking run. Returns the point plus, over its braking phase: the dynamic peaks
    (absolute values) per channel, and the front-axle positions at its start and end."""
    model = model_from_bytes(fmu_bytes)
    base = {**base, **point.get("params", {})}  # the point's own values of --vary
    deck, wb = _geometry(model, base)
    check_point(point, deck)
    v0, d, xb = float(point["v0"]), float(point["decel"]), float(point["x_brake"])
    params = dict(base)
    params.update({"vehicle.v0": v0, "road.Gd": float(point["Gd"]),
                   "road.seed": int(point["seed"])})
    t_stop = xb / v0 + v0 / d
    cruise = [scn_mod.Segment(0.0, until_position=xb)] if xb > 0 else []  # x0 = 0
    scn = scn_mod.Scenario(
        name="sweep", parameters=params,
        schedule=scn_mod.SegmentSchedule(cruise + [scn_mod.Segment(-d, until_speed=0.0),
                                                   scn_mod.Segment(0.0)]),
        interval=point.get("interval", OUTPUT_INTERVAL), rear_off_deck=True, tail=0.5,
        max_time=t_stop + 1.0, source="sweep point")
    res = scn_mod.run(scn, model, progress=False)
    t, x, a0 = res["time"], res["vehicle.x"], res["a0"]
    # rows are the outputs after a step with that row's a0; the phase starts at the row where
    # the front axle is at x_brake (the cut is exact) and ends with the last braking step
    i0 = int(np.argmin(np.abs(x - xb))) if xb > 0 else 0
    braking = np.zeros(t.size, bool)
    braking[i0] = True
    braking[i0 + 1:] = a0[i0 + 1:] == -d
    braking &= x - wb <= deck  # until the rear axle has left the deck
    idx = np.flatnonzero(braking)
    phase = slice(idx[0], idx[-1] + 1)
    out = dict(point)
    for k in MIDSPANS:
        out[f"w{k}"] = float(np.max(np.abs(res[f"sensor[{k}].w"][phase])))
    out["u"] = float(np.max(np.abs(res["sensor[2].u"][phase])))
    # the longitudinal sway the crossing set going before the braking started
    out["u_before"] = float(np.max(np.abs(res["sensor[2].u"][:idx[0] + 1])))
    for k in PIERS:
        v = centred_average(t, res[f"pier[{k}].V"], SHEAR_FILTER)
        out[f"V{k}"] = float(np.max(np.abs(v[phase])))
    out["t_brake"], out["t_phase_end"] = float(t[idx[0]]), float(t[idx[-1]])
    out["x_phase_start"], out["x_phase_end"] = float(x[idx[0]]), float(x[idx[-1]])
    out["x_end"], out["t_end"] = float(x[-1]), float(t[-1])
    return out


def static_reference(fmu_bytes: bytes, base: dict, accel: float = 0.01,
                     crawl_speed: float = 0.5, damping: float = 0.3) -> dict:
    """Quasi-static references (see the module doc):
    crawl: the vehicle crosses at crawl_speed, a0 = 0 (weight only), every output per position;
    unit braking: g = 0 (no weight), vehicle at rest centred on the deck, a0 = +accel held for
      12 s; the settled deck/pier response (mean over 10-12 s) divided by -accel is the static
      response per m/s2 of braking deceleration (linear structure), and the settled R1x, R2x
      give each wheel's share of the braking force.
    The bridge gets Rayleigh damping `damping` in both (a static solution does not depend on
    damping; it only removes the free vibration)."""
    model = model_from_bytes(fmu_bytes)
    names = model.outputs
    deck, wb = _geometry(model, base)
    sv = dict(base)
    sv.update({"bridge.dampingRatio": damping, "vehicle.v0": crawl_speed, "road.Gd": 0.0})
    t_end, h = (deck + wb) / crawl_speed + 2.0, 0.05
    rows = []
    with Slave(model, "crawl") as sl:
        sl.initialize(sv)
        for k in range(1, int(t_end / h) + 1):
            sl.step_to(k * h, 0.0)
            rows.append(sl.outputs())
    crawl = np.array(rows)
    sv = dict(base)
    sv.update({"bridge.dampingRatio": damping, "vehicle.v0": 0.0, "g": 0.0, "road.Gd": 0.0,
               "vehicle.x0": deck / 2 + wb / 2})
    rows = []
    with Slave(model, "unit_braking") as sl:
        sl.initialize(sv)
        h = 0.01
        for k in range(1, 1201):
            sl.step_to(k * h, accel)
            if k > 1000:
                rows.append(sl.outputs())
    settled = np.mean(np.array(rows), axis=0)
    i1, i2 = names.index("contact.R1x"), names.index("contact.R2x")
    share = (float(settled[i1] / (settled[i1] + settled[i2])),
             float(settled[i2] / (settled[i1] + settled[i2])))
    return {"names": names, "crawl": crawl, "brake_per_decel": settled / (-accel),
            "wheel_share": share, "deck": deck, "wheel_base": wb}


def static_values(ref: dict, decel: float, x_from: float = -np.inf,
                  x_to: float = np.inf) -> dict:
    """Static envelope for braking at `decel` with the front axle in [x_from, x_to]: max over
    the crawl positions there of |weight response + decel x unit response x deck share|."""
    idx = {n: i for i, n in enumerate(ref["names"])}
    crawl, unit = ref["crawl"], ref["brake_per_decel"]
    x = crawl[:, idx["vehicle.x"]]
    deck, wb = ref["deck"], ref["wheel_base"]
    s1, s2 = ref["wheel_share"]
    on_deck = s1 * ((x >= 0) & (x <= deck)) + s2 * ((x - wb >= 0) & (x - wb <= deck))
    sel = (x >= x_from - 0.05) & (x <= x_to + 0.05)  # the crawl table is every 2.5 cm
    if not np.any(sel):
        sel = np.argmin(np.abs(x - x_from)) == np.arange(x.size)

    def env(name):
        i = idx[name]
        return float(np.max(np.abs(crawl[sel, i] + decel * unit[i] * on_deck[sel])))

    out = {f"w{k}": env(f"sensor[{k}].w") for k in MIDSPANS}
    out["u"] = env("sensor[2].u")
    out.update({f"V{k}": env(f"pier[{k}].V") for k in PIERS})
    return out


def grid(v0s, decels, xbs, seeds, gd, varied: dict | None = None):
    """The points: v0 x decel x x_brake x seed, times every combination of the values of
    `varied` (FMU parameter -> values), which each point carries as its "params"."""
    names = list(varied or {})
    combos = [dict(zip(names, c)) for c in itertools.product(*(varied or {}).values())]
    return [{"v0": float(v), "decel": float(d), "x_brake": float(x), "seed": int(s),
             "Gd": float(gd), "params": p}
            for p, v, d, x, s in itertools.product(combos, v0s, decels, xbs, seeds)]


def params_key(params: dict) -> tuple:
    return tuple(sorted(params.items()))


def static_references(fmu_bytes: bytes, base: dict, points) -> dict:
    """The static references of every distinct "params" of the points (params_key -> ref)."""
    refs = {}
    for p in points:
        key = params_key(p.get("params", {}))
        if key not in refs:
            refs[key] = static_reference(fmu_bytes, {**base, **p.get("params", {})})
    return refs


def daf_rows(results, ref):
    """Each result with its static values and DAFs (see the module doc). `ref`: a static
    reference, or params_key -> reference (static_references) for points with "params"; the
    params become columns of their own."""
    rows = []
    for r in results:
        params = r.get("params", {})
        own = ref if "names" in ref else ref[params_key(params)]
        st = static_values(own, r["decel"], r["x_phase_start"], r["x_phase_end"])
        row = {k: v for k, v in r.items() if k != "params"}
        row.update(params)
        for k, v in st.items():
            row[f"static_{k}"] = v
        for k in MIDSPANS:
            row[f"DAF_w{k}"] = r[f"w{k}"] / st[f"w{k}"]
        for k in PIERS:
            row[f"DAF_V{k}"] = r[f"V{k}"] / st[f"V{k}"] if st[f"V{k}"] > 0 else float("nan")
        span = max(MIDSPANS, key=lambda k: st[f"w{k}"])
        pier = max(PIERS, key=lambda k: st[f"V{k}"])
        row["DAF_w"], row["span_w"] = row[f"DAF_w{span}"], span
        row["DAF_u"] = r["u"] / st["u"]
        row["DAF_V"], row["pier_V"] = row[f"DAF_V{pier}"], pier
        rows.append(row)
    return rows


def run_serial(fmu_bytes, points, base, progress=True, task=None, extra=()):
    """task(fmu_bytes, point, base, *extra) of every point (default: run_point), in order."""
    from tqdm import tqdm
    task = task or run_point
    return [task(fmu_bytes, p, base, *extra)
            for p in tqdm(points, desc="sweep (serial)", disable=not progress)]


def run_dask(fmu_bytes, points, base, client, progress=True, task=None, extra=()):
    """run_serial's results, each point a dask task (the FMU's bytes scattered once)."""
    from dask.distributed import as_completed
    from tqdm import tqdm

    # ship the vbi package to workers that lack it (a remote worker has only the
    # requirements); not otherwise: the upload also reaches the scheduler, which for a
    # LocalCluster runs in this process and would import vbi anew from the archive
    has_vbi = client.run(lambda: importlib.util.find_spec("vbi") is not None)
    if not all(has_vbi.values()):
        tmp = Path(tempfile.mkdtemp(prefix="vbi_pkg_"))
        try:
            archive = shutil.make_archive(str(tmp / "vbi"), "zip",
                                          root_dir=Path(__file__).resolve().parent.parent,
                                          base_dir="vbi")
            client.upload_file(archive)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    # hash=False: a key of its own. The default key is the bytes' hash, the same in every
    # call, so a second sweep on this client could find that key being released by the
    # first one's end ("lost dependencies", seen in benches/sweep_throughput.py).
    fmu_future = client.scatter(fmu_bytes, broadcast=True, hash=False)
    futures = [client.submit(task or run_point, fmu_future, p, base, *extra, pure=False)
               for p in points]
    index = {f.key: i for i, f in enumerate(futures)}
    results = [None] * len(points)
    try:
        for fut in tqdm(as_completed(futures), total=len(futures), desc="sweep (dask)",
                        disable=not progress):
            results[index[fut.key]] = fut.result()
    finally:
        client.run(close_models)  # each worker's extracted FMU
        fmu_future.release()
    return results


UNITS = {"v0": "m/s", "decel": "m/s2", "x_brake": "m", "seed": "", "Gd": "m3",
         "t_brake": "s", "t_phase_end": "s", "x_phase_start": "m", "x_phase_end": "m",
         "x_end": "m", "t_end": "s", "span_w": "", "pier_V": "", "u": "m", "static_u": "m",
         "u_before": "m"}
for _k in MIDSPANS:
    UNITS.update({f"w{_k}": "m", f"static_w{_k}": "m"})
for _k in PIERS:
    UNITS.update({f"V{_k}": "N", f"static_V{_k}": "N"})


TITLES = {"w": "deck midspan deflection (governing span)",
          "u": "deck longitudinal displacement (sensor[2].u)",
          "V": f"pier base shear ({SHEAR_FILTER * 1e3:g} ms moving average, governing pier)"}
GOVERNING = {"w": ("span_w", "span"), "V": ("pier_V", "pier")}  # cell notes: which one governs


def road_of(rows) -> str:
    """'smooth road', or the ISO 8608 road of the rows (and its seed when there is one)."""
    gds = sorted({float(r.get("Gd", 0.0)) for r in rows})
    if gds == [0.0]:
        return "smooth road"
    seeds = sorted({r["seed"] for r in rows})  # several: the title says "max over" them
    return (f"road Gd = {', '.join(f'{g:g}' for g in gds)} m³"
            + (f", seed {seeds[0]}" if len(seeds) == 1 else ""))


def heatmaps(rows, out: Path, varied=()):
    """<out>/daf_<channel>.png of heatmap_figure, one per channel."""
    import matplotlib.pyplot as plt

    paths = []
    for ch in CHANNELS:
        fig = heatmap_figure(rows, ch, varied)
        p = out / f"daf_{ch}.png"
        fig.savefig(p, dpi=90, bbox_inches="tight")
        plt.close(fig)
        paths.append(p)
    return paths


def heatmap_figure(rows, ch: str, varied=()):
    """DAF_<ch> over v0 x deceleration, one panel per braking position; a cell over several
    seeds or varied values shows their maximum (said in the title), with the span or pier that
    governs it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    v0s = sorted({r["v0"] for r in rows})
    ds = sorted({r["decel"] for r in rows})
    xbs = sorted({r["x_brake"] for r in rows})
    width = max(4.4 * len(xbs), 7.0)
    fig, axes = plt.subplots(1, len(xbs), figsize=(width, 4.6), squeeze=False,
                             layout="constrained")
    vals = np.array([r[f"DAF_{ch}"] for r in rows])
    vmin, vmax = float(np.nanmin(vals)), float(np.nanmax(vals))
    for j, xb in enumerate(xbs):
        m = np.full((len(ds), len(v0s)), np.nan)
        which = np.zeros((len(ds), len(v0s)), dtype=object)
        for r in rows:
            if r["x_brake"] == xb:
                a, b = ds.index(r["decel"]), v0s.index(r["v0"])
                if not r[f"DAF_{ch}"] <= m[a, b]:  # the max (NaN cells taken over)
                    m[a, b], which[a, b] = r[f"DAF_{ch}"], r.get(GOVERNING.get(ch, ("",))[0])
        ax = axes[0, j]
        im = ax.imshow(m, origin="lower", aspect="auto", vmin=vmin, vmax=vmax, cmap="viridis")
        for a in range(len(ds)):
            for b in range(len(v0s)):
                note = f"\n{GOVERNING[ch][1]} {which[a, b]}" if ch in GOVERNING else ""
                ax.text(b, a, f"{m[a, b]:.2f}{note}", ha="center", va="center", fontsize=10,
                        color="w" if m[a, b] < (vmin + vmax) / 2 else "k")
        ax.set_xticks(range(len(v0s)), [f"{v:g}" for v in v0s])
        ax.set_yticks(range(len(ds)), [f"{d:g}" for d in ds])
        ax.set_xlabel("v0 (m/s)", fontsize=11)
        ax.set_ylabel("deceleration (m/s²)", fontsize=11)
        ax.set_title(f"braking from x = {xb:g} m", fontsize=11)
    cb = fig.colorbar(im, ax=axes.ravel().tolist(), shrink=0.9)
    cb.set_label(f"DAF_{ch} = dynamic / static peak during braking (–)", fontsize=10)
    over = [f"{'road seeds' if n == 'seed' else n} {', '.join(f'{v:g}' for v in vals)}"
            for n in ("seed", *varied) if len(vals := sorted({r[n] for r in rows})) > 1]
    over = f", max over {'; '.join(over)}" if over else ""
    title = f"DAF of the {TITLES[ch]}, braking phase only; {road_of(rows)}{over}"
    fig.suptitle("\n".join(textwrap.wrap(title, width=int(14 * width))), fontsize=12)
    return fig

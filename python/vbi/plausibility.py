"""Plausible ranges of the quantities a user sets, for warnings (never refusals: the FMU's own
limits refuse what is impossible). A value outside its range is most often a unit slip (tonnes
for kilograms, km/h for m/s). The ranges and where they come from are in docs/model.md
("Plausible values").
"""
from __future__ import annotations

from .signals import coarse_interval_warning, filtered

# name -> (low, high, unit, what the bounds are)
RANGES = {
    "vehicle.m1": (20.0, 1e4, "kg", "a car wheel's share of its axle (about 20 kg) to a "
                   "railway bogie (under 10 t)"),
    "vehicle.m2": (20.0, 1e4, "kg", "a car wheel's share of its axle (about 20 kg) to a "
                   "railway bogie (under 10 t)"),
    "vehicle.m3": (300.0, 1e5, "kg", "a small car's body (about 0.8 t) to a loaded four-axle "
                   "freight wagon (4 x 22.5 t axle load)"),
    "vehicle.v0": (0.0, 100.0, "m/s", "at rest to 360 km/h (above the fastest scheduled "
                   "trains)"),
}
A0_MAX = 10.0  # m/s2: about 1 g, what a tyre-road friction coefficient of at most 1 allows


def out_of_range(name: str, value: float) -> str | None:
    lo, hi, unit, why = RANGES[name]
    if lo <= value <= hi:
        return None
    return (f"{name} = {value:g} {unit} is outside the plausible range {lo:g} .. {hi:g} {unit} "
            f"({why}); a unit slip?")


def check(values: dict, deck_length: float, interval: float) -> list[str]:
    """Warnings for the start values `values` (every parameter, defaults included)."""
    out = [w for n in RANGES if (w := out_of_range(n, float(values[n]))) is not None]
    x0 = float(values["vehicle.x0"])
    if x0 >= deck_length:
        out.append(f"vehicle.x0 = {x0:g} m is past the deck's end (deck length "
                   f"{deck_length:g} m): the front axle never crosses the bridge")
    coarse = coarse_interval_warning(interval)
    if coarse is not None:
        out.append(coarse)
    dt = float(values["solver.dt"])
    if coarse is None and dt < interval * (1 - 1e-9):  # (a coarse interval is said already)
        out.append(f"output interval {interval:g} s is longer than solver.dt = {dt:g} s: the "
                   "outputs sample the ~1 kHz wheel modes without resolving them, so the low-"
                   "passed deck accelerations and averaged forces carry their aliases; set "
                   f"[output] interval = {dt:g}")
    if dt > interval:
        out.append(f"solver.dt = {dt:g} s has no effect: a communication step is at most the "
                   f"output interval, {interval:g} s, and is one Newmark substep when shorter "
                   f"than solver.dt, so the substep used is {interval:g} s; set [output] "
                   f"interval = {dt:g} for {dt:g} s steps")
    return out


def check_a0(where: str, a0: float) -> str | None:
    if abs(a0) <= A0_MAX:
        return None
    return (f"{where}: a0 = {a0:g} m/s2 is beyond +-{A0_MAX:g} m/s2 (about 1 g, the most that "
            "tyre-road friction allows)")


def check_speed_table(where: str, v_start: float, v_max: float, v0: float) -> list[str]:
    out = []
    if abs(v_start - v0) > 1.0:
        kmh = abs(v_start / 3.6 - v0) <= 1.0
        out.append(f"{where}: the target speed starts at {v_start:g} m/s but vehicle.v0 = "
                   f"{v0:g} m/s" + (" (the table looks like km/h; it needs m/s)" if kmh else ""))
    if v_max > RANGES["vehicle.v0"][1]:
        out.append(f"{where}: a target speed of {v_max:g} m/s is beyond "
                   f"{RANGES['vehicle.v0'][1]:g} m/s (360 km/h); a table in km/h?")
    return out


CONTACT_MULTIPLE = 3.0  # a tyre's dynamic load stays well below 3 times its static load


def contact_warnings(t, forces: dict, static: dict) -> list[str]:
    """Warnings for contact forces the penalty contact cannot stand for (docs/model.md,
    "What the penalty contact can and cannot represent"), by the FMU's own two rules:
    - the 20 ms centred average tensile (the wheel would have left the road) or beyond
      CONTACT_MULTIPLE times the static axle load, judged where the window is whole (the
      first and last 10 ms of a run are not: an average cut short there is a raw sample);
    - a raw sample farther than CONTACT_MULTIPLE times the static load from it (the wheels'
      ~1 kHz ringing on a rough road: a pull or a load no tyre or wheel exerts). The ringing
      after the deck-end crossings of the paper's cases stays within 1.5 times.
    `forces`: name -> samples, `static`: name -> N."""
    import numpy as np

    from .signals import FILTER

    t = np.asarray(t, float)
    whole = (t - t[0] >= FILTER / 2 * (1 - 1e-9)) & (t[-1] - t >= FILTER / 2 * (1 - 1e-9))
    out = []
    for name, raw in forces.items():
        raw = np.asarray(raw, float)
        r0 = static[name]
        y, how = filtered(t, raw)
        judged = whole if how.startswith(f"{FILTER * 1e3:g} ms") else np.ones_like(whole)
        bad = judged & ((y < 0) | (y > CONTACT_MULTIPLE * r0))
        if np.any(bad):
            first = int(np.argmax(bad))
            worst = int(np.argmax(np.where(judged, np.abs(y - r0), -np.inf)))
            out.append(f"{name} ({how}) is {y[first] / 1e3:.4g} kN at t = {t[first]:.4f} s, "
                       f"out of 0 .. {CONTACT_MULTIPLE:g} x static ({r0 / 1e3:.4g} kN) in "
                       f"{int(bad.sum())} of {int(judged.sum())} samples, extreme "
                       f"{y[worst] / 1e3:.4g} kN at t = {t[worst]:.4f} s (raw samples "
                       f"{raw.min() / 1e3:.4g} .. {raw.max() / 1e3:.4g} kN): the penalty "
                       "contact cannot represent this (the wheel would leave the road), such "
                       "results are not physical")
        away = np.abs(raw - r0) > CONTACT_MULTIPLE * r0
        if r0 > 0 and np.any(away):
            first = int(np.argmax(away))
            out.append(f"{name} (raw samples) is {raw[first] / 1e3:.4g} kN at t = "
                       f"{t[first]:.4f} s, more than {CONTACT_MULTIPLE:g} x its static "
                       f"{r0 / 1e3:.4g} kN away from it, in {int(away.sum())} of {away.size} "
                       f"samples (range {raw.min() / 1e3:.4g} .. {raw.max() / 1e3:.4g} kN, "
                       f"{100 * np.mean(raw < 0):.0f} % tensile): the wheel rings on the stiff "
                       "penalty contact (about 1 kHz) with forces no tyre or wheel carries or "
                       "pulls; such results are not physical")
    return out


def static_axle_loads(values: dict) -> dict:
    """contact.R1, contact.R2 of the vehicle at rest (N): (m1 + m3 D2 / D) g, (m2 + m3 D1 / D) g."""
    g, m1, m2, m3 = (float(values[n]) for n in ("g", "vehicle.m1", "vehicle.m2", "vehicle.m3"))
    d1, d2 = float(values["vehicle.D1"]), float(values["vehicle.D2"])
    return {"contact.R1": (m1 + m3 * d2 / (d1 + d2)) * g,
            "contact.R2": (m2 + m3 * d1 / (d1 + d2)) * g}

"""The peak values the tools print and record (`vbi simulate`, `vbi cases`), read as an
engineer uses them (docs/tools.md, "Peak values"):

- deck accelerations `sensor[k].a`: low-passed at the EN 1990 Annex A2 frequency, the greater
  of 30 Hz and 1.5 times the bridge's first vertical mode f0 (computed from the parameters);
- forces and moments (contact forces, pier base shears and moments, deck moments): the 20 ms
  centred moving average (vbi.signals), which removes the aliased ~1 kHz wheel modes;
- displacements, speed, position: the samples.
The raw samples' extremes are given beside every filtered value.
"""
from __future__ import annotations

import numpy as np

from . import frame, signals

PIERS_IN_FMU = 4  # pier[1..4] are the FMU's outputs


def channels(names, n_piers: int) -> list[str]:
    """The table's channels among `names`: every sensor, every pier the bridge has."""
    out = []
    for kind in ("w", "u", "a", "M"):
        out += [n for n in names if n.startswith("sensor[") and n.endswith(f".{kind}")]
    out += [f"pier[{k}].{q}" for q in ("V", "M") for k in range(1, n_piers + 1)
            if f"pier[{k}].{q}" in names]
    out += [n for n in ("contact.R1", "contact.R2", "vehicle.v3", "vehicle.phi", "vehicle.u3",
                        "vehicle.v", "vehicle.x") if n in names]
    return out


def reading(name: str) -> str:
    if name.startswith("sensor[") and name.endswith(".a"):
        return "acceleration"
    if name.startswith(("pier[", "contact.R")) or (name.startswith("sensor[")
                                                   and name.endswith(".M")):
        return "force"
    return "sample"


def bridge_facts(values: dict) -> dict:
    """f0, the EN 1990 cutoff and the pier count of the bridge of `values` (every parameter)."""
    f0 = frame.first_vertical_frequency(values)
    return {"first_vertical_mode_Hz": f0, "deck_acceleration_cutoff_Hz": signals.en1990_cutoff(f0),
            "piers": int(values["bridge.nSpans"]) + 1}


def peaks(t, series, names, facts: dict) -> list[dict]:
    """Per channel: the max and min as read (see the module doc) with their times, how it was
    read, and the raw extremes."""
    t = np.asarray(t, float)
    interval = signals.interval_of(t)
    f_cut = facts["deck_acceleration_cutoff_Hz"]
    out = []
    for n in names:
        raw = np.asarray(series(n), float)
        kind = reading(n)
        if kind == "acceleration" and signals.resolves(interval, f_cut):
            y, how = signals.low_pass(t, raw, f_cut), f"low-pass {f_cut:g} Hz (EN 1990 A2)"
        elif kind == "acceleration":
            y, how = raw, f"raw: samples every {interval:g} s cannot carry {f_cut:g} Hz"
        elif kind == "force":
            y, how = signals.filtered(t, raw)
        else:
            y, how = raw, "samples"
        i, j = int(np.argmax(y)), int(np.argmin(y))
        out.append({"name": n, "max": float(y[i]), "t_max": float(t[i]), "min": float(y[j]),
                    "t_min": float(t[j]), "read_as": how,
                    "raw_max": float(raw.max()), "raw_min": float(raw.min())})
    return out


def table(rows: list[dict], units: dict, facts: dict) -> list[str]:
    """The printed lines: the bridge facts, then one line per channel."""
    lines = [f"  bridge: first vertical mode f0 = {facts['first_vertical_mode_Hz']:.3f} Hz; deck "
             f"accelerations low-passed at {facts['deck_acceleration_cutoff_Hz']:g} Hz (EN 1990 "
             "A2: the greater of 30 Hz and 1.5 f0), forces through the 20 ms average"]
    for r in rows:
        raw = ("" if r["read_as"] == "samples" else
               f"   [{r['read_as']}; raw {r['raw_min']: .4e} .. {r['raw_max']: .4e}]")
        lines.append(f"  {r['name']:<12} max {r['max']: .6e} at t = {r['t_max']:.3f} s   min "
                     f"{r['min']: .6e} at t = {r['t_min']:.3f} s   ({units.get(r['name'], '')})"
                     + raw)
    return lines


def missing_piers(facts: dict) -> str | None:
    """A warning when the bridge has more piers than the FMU outputs."""
    n = facts["piers"]
    if n <= PIERS_IN_FMU:
        return None
    return (f"the bridge has {n} piers; the FMU outputs the base forces of the first "
            f"{PIERS_IN_FMU} only (pier[1..{PIERS_IN_FMU}]), piers {PIERS_IN_FMU + 1} .. {n} "
            "are not reported")

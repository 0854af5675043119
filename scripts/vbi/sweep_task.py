"""One point of a parameter sweep and the quasi-static reference runs (used by scripts/sweep.py;
shipped to dask workers with client.upload_file). Pure functions of their arguments, so a
serial run and a distributed one give identical numbers."""
from __future__ import annotations

import hashlib
import os
import tempfile

import numpy as np

from . import scenario as scn_mod
from .fmu import Model, Slave

_MODELS: dict = {}
MIDSPANS = (1, 2, 3)     # sensors at the midspans of the three spans (defaults: 20, 60, 100 m)
PIERS = (1, 2, 3, 4)


def model_from_bytes(fmu_bytes: bytes) -> Model:
    """One extracted Model per process and FMU content (cached)."""
    key = hashlib.sha256(fmu_bytes).hexdigest()[:16]
    if key not in _MODELS:
        path = os.path.join(tempfile.gettempdir(), f"vbi_sweep_{key}.fmu")
        if not os.path.isfile(path):
            tmp = path + f".{os.getpid()}"
            with open(tmp, "wb") as f:
                f.write(fmu_bytes)
            os.replace(tmp, path)
        _MODELS[key] = Model(path)
    return _MODELS[key]


def peaks(res) -> dict:
    out = {f"w{k}": float(np.max(np.abs(res[f"sensor[{k}].w"]))) for k in MIDSPANS}
    out["u"] = float(np.max(np.abs(res["sensor[2].u"])))
    out.update({f"V{k}": float(np.max(np.abs(res[f"pier[{k}].V"]))) for k in PIERS})
    return out


def run_point(fmu_bytes: bytes, point: dict, base: dict) -> dict:
    """Braking run: v0, cruise to x_brake (front axle), brake at `decel` to a stop (or until
    the rear axle leaves the deck + 0.5 s). Returns the peaks (absolute values)."""
    model = model_from_bytes(fmu_bytes)
    v0, d, xb = point["v0"], point["decel"], point["x_brake"]
    params = dict(base)
    params.update({"vehicle.v0": v0, "road.Gd": point["Gd"], "road.seed": int(point["seed"])})
    t_stop = xb / v0 + v0 / d
    scn = scn_mod.Scenario(
        name="sweep", parameters=params,
        schedule=scn_mod.SegmentSchedule([scn_mod.Segment(0.0, until_position=xb),
                                          scn_mod.Segment(-d, until_speed=0.0),
                                          scn_mod.Segment(0.0)]),
        interval=point.get("interval", 2e-3), rear_off_deck=True, tail=0.5,
        max_time=t_stop + 1.0, fmu=model.fmu)
    res = scn_mod.run(scn, model, progress=False)
    out = dict(point)
    out.update(peaks(res))
    out["x_end"] = float(res["vehicle.x"][-1])
    out["t_end"] = float(res["time"][-1])
    return out


def static_reference(fmu_bytes: bytes, base: dict, accel: float = 0.01,
                     crawl_speed: float = 0.5, damping: float = 0.3) -> dict:
    """Quasi-static references (see docs/tools.md):
    crawl: the vehicle crosses at crawl_speed, a0 = 0 (weight only), every output per position;
    unit braking: g = 0 (no weight), vehicle at rest on the deck centre, a0 = +accel held for
      12 s; the settled deck/pier response (mean over 10-12 s) is the static response to the
      horizontal force (m1 + m2 + m3) accel, -X on the deck (traction); braking at decel d is
      -d / accel times it (linear structure).
    The bridge gets Rayleigh damping `damping` in both (a static solution does not depend on
    damping; it only removes the free vibration)."""
    model = model_from_bytes(fmu_bytes)
    names = model.outputs
    deck = float(base.get("bridge.nSpans", model.start("bridge.nSpans"))) * \
        float(base.get("bridge.spanLength", model.start("bridge.spanLength")))
    wb = float(base.get("vehicle.D1", model.start("vehicle.D1"))) + \
        float(base.get("vehicle.D2", model.start("vehicle.D2")))
    sv = dict(base)
    sv.update({"bridge.dampingRatio": damping, "vehicle.v0": crawl_speed, "road.Gd": 0.0})
    t_end, h = (deck + wb) / crawl_speed + 2.0, 0.05
    rows = []
    with Slave(model, "crawl") as sl:
        sl.initialize(sv)
        for k in range(1, int(t_end / h) + 1):
            sl.step(h, 0.0)
            sl.t = k * h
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
            sl.step(h, accel)
            sl.t = k * h
            if k > 1000:
                rows.append(sl.outputs())
    unit = np.mean(np.array(rows), axis=0) / (-accel)  # response per m/s2 of braking decel
    return {"names": names, "crawl": crawl, "brake_per_decel": unit}


def static_values(ref: dict, decel: float) -> dict:
    """Static envelope for braking at `decel`: max over the crawl positions of |weight response
    + decel x unit braking response|, per channel of peaks()."""
    idx = {n: i for i, n in enumerate(ref["names"])}
    crawl, unit = ref["crawl"], ref["brake_per_decel"]

    def env(name):
        i = idx[name]
        return float(np.max(np.abs(crawl[:, i] + decel * unit[i])))

    out = {f"w{k}": env(f"sensor[{k}].w") for k in MIDSPANS}
    out["u"] = env("sensor[2].u")
    out.update({f"V{k}": env(f"pier[{k}].V") for k in PIERS})
    return out

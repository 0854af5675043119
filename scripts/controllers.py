#!/usr/bin/env python3
"""Braking controllers in the loop, in Python: each control step the controller reads vehicle.x
and vehicle.v of the bridge FMU (fmpy FMU2Slave) and sets a0 and its slope over the step
(fmi2SetRealInputDerivatives), so a0 is continuous and piecewise linear with |da0/dt| <= j_max.

    .venv/bin/python scripts/controllers.py stop  [--x-target 100] [--v0 20] [--a-brake 3]
                                                  [--a-max 6] [--j-max 5] [--dt 0.01]
    .venv/bin/python scripts/controllers.py track [--v0 30] [--dt 0.01]
    options: --fmu dist/VehicleBridge.fmu --out docs/figures

stop:  brakes so that the front axle stops at --x-target (laws in scripts/vbi/braking_law.py);
       prints the stop position error and writes <out>/controller_stop.png.
track: follows a target speed profile (30 m/s, down to 15 m/s at -3 m/s2, hold, back up to
       25 m/s at +2 m/s2); prints the RMS and max tracking error, writes <out>/controller_track.png.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from vbi.braking_law import StopAtTarget, TrackSpeed  # noqa: E402,F401
from vbi.fmu import ROOT, Model, Slave  # noqa: E402


def run_closed_loop(model: Model, controller, start_values: dict, dt: float, t_max: float,
                    until_stopped: float | None = None):
    """Steps the bridge FMU with `controller` every dt until t_max (or `until_stopped` s after
    the vehicle has come to rest). Returns dict of arrays: time, a0, slope, every output."""
    rows, cmds = [], []
    with Slave(model, "closed_loop") as sl:
        sl.initialize(start_values)
        ix, iv = sl.out_names.index("vehicle.x"), sl.out_names.index("vehicle.v")
        y = sl.outputs()
        t, k, t_stop = 0.0, 0, None
        rows.append(y)
        h_prev = 0.0
        while t < t_max - 1e-12:
            a0, slope = controller.update(t, y[ix], y[iv], h_prev, dt)
            cmds.append((a0, slope))
            sl.step(dt, a0, slope)
            k += 1
            t = sl.t = k * dt
            h_prev = dt
            y = sl.outputs()
            rows.append(y)
            if until_stopped is not None and y[iv] == 0.0:
                t_stop = t if t_stop is None else t_stop
                if t - t_stop >= until_stopped:
                    break
    cmds.append(cmds[-1] if cmds else (0.0, 0.0))
    data = np.array(rows)
    out = {n: data[:, i] for i, n in enumerate(model.outputs)}
    out["time"] = np.arange(len(rows)) * dt
    out["a0"] = np.array([c[0] for c in cmds])
    out["slope"] = np.array([c[1] for c in cmds])
    return out


def stop_at_target(model, x_target=100.0, v0=20.0, a_brake=3.0, a_max=6.0, j_max=5.0,
                   dt=0.01, extra: dict | None = None):
    ctl = StopAtTarget(x_target, a_brake=a_brake, a_max=a_max, j_max=j_max)
    sv = {"vehicle.v0": v0, **(extra or {})}
    res = run_closed_loop(model, ctl, sv, dt, t_max=60.0, until_stopped=1.0)
    return ctl, res


def speed_profile(t):
    """30 m/s; from t = 1 s down to 15 m/s at -3 m/s2 (t = 6 s); hold to 7 s; up to 25 m/s
    at +2 m/s2 (t = 12 s); hold."""
    return np.interp(t, [0.0, 1.0, 6.0, 7.0, 12.0, 100.0], [30.0, 30.0, 15.0, 15.0, 25.0, 25.0])


def plot(res, title, path, x_target=None, v_ref=None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = res["time"]
    fig, ax = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
    ax = ax.ravel()
    ax[0].plot(t, res["vehicle.v"], label="v")
    if v_ref is not None:
        ax[0].plot(t, v_ref(t), "--", label="v_ref")
    ax[0].set_ylabel("v (m/s)")
    ax[0].legend()
    ax[1].plot(t, res["vehicle.x"])
    if x_target is not None:
        ax[1].axhline(x_target, color="r", ls="--", lw=0.8, label=f"target {x_target:g} m")
        ax[1].legend()
    ax[1].set_ylabel("front axle x (m)")
    ax[2].plot(t, res["a0"], label="a0 command")
    ax[2].plot(t, res["vehicle.a"], lw=0.8, label="vehicle.a (effective)")
    ax[2].set_ylabel("a0 (m/s²)")
    ax[2].legend()
    for k, c in ((1, "C0"), (2, "C1"), (3, "C2")):
        ax[3].plot(t, res[f"sensor[{k}].w"] * 1e3, lw=0.8, color=c, label=f"sensor[{k}].w")
    ax[3].plot(t, res["sensor[2].u"] * 1e3, lw=0.8, color="C3", label="sensor[2].u")
    ax[3].set_ylabel("deck (mm)")
    ax[3].legend(fontsize=7)
    for a in ax:
        a.grid(True, lw=0.3)
    ax[2].set_xlabel("t (s)")
    ax[3].set_xlabel("t (s)")
    fig.suptitle(title)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mode", choices=["stop", "track"])
    ap.add_argument("--fmu", type=Path, default=ROOT / "dist" / "VehicleBridge.fmu")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "figures")
    ap.add_argument("--x-target", type=float, default=100.0)
    ap.add_argument("--v0", type=float, default=None)
    ap.add_argument("--a-brake", type=float, default=3.0)
    ap.add_argument("--a-max", type=float, default=6.0)
    ap.add_argument("--j-max", type=float, default=5.0)
    ap.add_argument("--dt", type=float, default=0.01, help="control step (s)")
    args = ap.parse_args(argv)
    model = Model(args.fmu)
    try:
        if args.mode == "stop":
            v0 = 20.0 if args.v0 is None else args.v0
            ctl, res = stop_at_target(model, args.x_target, v0, args.a_brake, args.a_max,
                                      args.j_max, args.dt)
            err = res["vehicle.x"][-1] - args.x_target
            jerk = np.max(np.abs(res["slope"]))
            print(f"controllers: stop at x = {args.x_target:g} m from v0 = {v0:g} m/s: braking "
                  f"starts at t = {ctl.t_event:.3f} s, stopped at x = {res['vehicle.x'][-1]:.6f} m"
                  f" (error {err * 1e3:+.3f} mm), min a0 = {res['a0'].min():.3f} m/s2 "
                  f"(limit {-args.a_max:g}), max |jerk| = {jerk:.3f} m/s3 (limit {args.j_max:g})")
            plot(res, f"Stop at x = {args.x_target:g} m from {v0:g} m/s "
                      f"(error {err * 1e3:+.2f} mm; a_max {args.a_max:g}, j_max {args.j_max:g}, "
                      f"control step {args.dt:g} s)",
                 args.out / "controller_stop.png", x_target=args.x_target)
        else:
            v0 = 30.0 if args.v0 is None else args.v0
            ctl = TrackSpeed(speed_profile)
            res = run_closed_loop(model, ctl, {"vehicle.v0": v0}, args.dt, t_max=14.0)
            e = res["vehicle.v"] - speed_profile(res["time"])
            print(f"controllers: speed tracking: RMS error {np.sqrt(np.mean(e * e)):.4f} m/s, "
                  f"max |error| {np.max(np.abs(e)):.4f} m/s, max |jerk| "
                  f"{np.max(np.abs(res['slope'])):.3f} m/s3")
            plot(res, "Speed profile tracking (feed-forward + P, jerk-limited)",
                 args.out / "controller_track.png", v_ref=speed_profile)
    finally:
        model.close()
    print(f"controllers: wrote {args.out / ('controller_' + args.mode + '.png')}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

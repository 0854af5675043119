"""Braking controllers in the loop, in Python: each control step the controller reads vehicle.x
and vehicle.v of the bridge FMU and sets a0 and its slope over the step
(fmi2SetRealInputDerivatives), so a0 is continuous and piecewise linear with |da0/dt| <= j_max.

stop:  brakes so that the front axle stops at x_target (laws in vbi.braking_law);
track: follows a target speed profile (feed-forward + P, clipped to +-a_max, jerk-limited).
Both check beforehand whether the target can be reached within the limits and say why not
(`warnings`); the run is done anyway, so the consequence is visible.
"""
from __future__ import annotations

import numpy as np

from .braking_law import StopAtTarget, TrackSpeed, stopping_distance
from .errors import UserError
from .fmu import Model, Slave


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
            k += 1
            sl.step_to(k * dt, a0, slope)
            t = sl.t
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


def _positive(option: str, value: float, unit: str) -> None:
    if not value > 0:
        raise UserError(f"{option} {value:g}: must be > 0 {unit}")


def check_stop(x_target, v0, a_brake, a_max, j_max, dt, x0=0.0) -> list[str]:
    """UserError for settings that make no sense; warnings (strings) when the target cannot be
    reached within the limits."""
    _positive("--v0", v0, "m/s (a vehicle at rest has nothing to stop)")
    _positive("--a-brake", a_brake, "m/s2")
    _positive("--j-max", j_max, "m/s3")
    _positive("--dt", dt, "s")
    if a_max < a_brake:
        raise UserError(f"--a-max {a_max:g} < --a-brake {a_brake:g}: the planned deceleration "
                        "must be within the limit")
    if x_target <= x0:
        raise UserError(f"--x-target {x_target:g}: must be ahead of the front axle "
                        f"(> {x0:g} m)")
    need = stopping_distance(v0, a_max, j_max)
    if x_target - x0 < need:
        return [f"the target x = {x_target:g} m cannot be reached: stopping from {v0:g} m/s "
                f"at --a-max {a_max:g} m/s2 with --j-max {j_max:g} m/s3 takes {need:.2f} m, "
                f"the vehicle will overshoot by about {need - (x_target - x0):.2f} m"]
    return []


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


def check_track(v_ref, v0, a_max, j_max, kp, dt, t_end) -> list[str]:
    """UserError for settings that make no sense; warnings when the profile asks for more than
    the limits allow (the speed then lags behind it)."""
    if not v0 >= 0:
        raise UserError(f"--v0 {v0:g}: must be >= 0 m/s")
    _positive("--a-max", a_max, "m/s2")
    _positive("--j-max", j_max, "m/s3")
    _positive("--kp", kp, "1/s")
    _positive("--dt", dt, "s")
    _positive("--t-end", t_end, "s")
    t = np.arange(0.0, t_end, 1e-3)
    need = float(np.max(np.abs(np.diff(v_ref(t)) / 1e-3)))
    out = []
    if need > a_max * (1 + 1e-9):
        out.append(f"the target profile needs |dv/dt| up to {need:g} m/s2 > --a-max {a_max:g}: "
                   "the speed will lag behind it where it does")
    if abs(v0 - float(v_ref(0.0))) > 1e-9:
        out.append(f"--v0 {v0:g} differs from the profile's start {float(v_ref(0.0)):g} m/s")
    return out


def track_speed(model, v_ref=speed_profile, v0=30.0, kp=2.0, a_max=4.0, j_max=10.0, dt=0.01,
                t_end=14.0, extra: dict | None = None):
    ctl = TrackSpeed(v_ref, kp=kp, a_max=a_max, j_max=j_max)
    res = run_closed_loop(model, ctl, {"vehicle.v0": v0, **(extra or {})}, dt, t_max=t_end)
    res["v_ref"] = v_ref(res["time"])
    return ctl, res


def geometry(model: Model, start_values: dict) -> dict:
    """The keywords of `figure` that come from the start values: the sensors' x, the deck
    length and the wheelbase (D1 + D2)."""
    value = lambda n: float(start_values.get(n, model.start(n)))  # noqa: E731
    return {"sensors": {f"sensor[{k}]": value(f"sensor[{k}].x") for k in range(1, 5)},
            "deck_length": value("bridge.nSpans") * value("bridge.spanLength"),
            "wheelbase": value("vehicle.D1") + value("vehicle.D2")}


def plot(res, title, path, **kw):
    """<path>: the figure of `figure` (same keywords)."""
    import matplotlib.pyplot as plt

    fig = figure(res, title, **kw)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)


def crossing(t, x, level: float) -> float | None:
    """The first time x(t) reaches `level` (linear between samples), None if it does not."""
    i = int(np.argmax(x >= level))
    if x[i] < level:
        return None
    if i == 0:
        return float(t[0])
    return float(t[i - 1] + (level - x[i - 1]) / (x[i] - x[i - 1]) * (t[i] - t[i - 1]))


def events(res, t_event=None, deck_length=None, wheelbase=None) -> list[tuple[float, str]]:
    """The moments the plots mark: braking starts, the vehicle stops (v = 0 after braking),
    the rear axle leaves the deck."""
    t, v, x = res["time"], res["vehicle.v"], res["vehicle.x"]
    out = []
    if t_event is not None:
        out.append((t_event, f"braking starts, t = {t_event:.3f} s"))
        at_rest = np.nonzero((v == 0.0) & (t >= t_event))[0]
        if at_rest.size:
            i = int(at_rest[0])
            out.append((float(t[i]), f"at rest, x = {x[i]:.3f} m"))
    if deck_length is not None and wheelbase is not None:
        t_off = crossing(t, x, deck_length + wheelbase)
        if t_off is not None:
            out.append((t_off, "rear axle leaves deck"))
    return sorted(out)


def figure(res, title, x_target=None, v_ref=None, t_event=None, a_limits=None,
           sensors=None, deck_length=None, wheelbase=None):
    """Speed (and target), position (and target, deck end), a0 command with its limits, deck
    response at the sensors (`sensors`: name -> x); the braking start (t_event), the stop and
    the rear axle leaving the deck (with `deck_length` and `wheelbase`) marked and named."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plots import finish, legend_clear, mark_events

    t = res["time"]
    fig, ax = plt.subplots(2, 2, figsize=(12, 7.5), sharex=True)
    ax = ax.ravel()
    ax[0].plot(t, res["vehicle.v"], label="v (vehicle)")
    if v_ref is not None:
        ax[0].plot(t, v_ref(t), "--", color="k", lw=1.0, label="v_ref (target speed)")
    ax[0].set_ylabel("v (m/s)")
    ax[0].set_title("Speed")
    legend_clear(ax[0], fontsize=9)
    ax[1].plot(t, res["vehicle.x"], label="front axle x")
    if x_target is not None:
        ax[1].axhline(x_target, color="r", ls="--", lw=0.8, label=f"target {x_target:g} m")
    if deck_length is not None:
        ax[1].axhline(deck_length, color="0.3", ls=":", lw=0.9,
                      label=f"deck end, x = {deck_length:g} m")
    legend_clear(ax[1], fontsize=9)
    ax[1].set_ylabel("front axle x (m)")
    ax[1].set_title("Front-axle position")
    ax[2].plot(t, res["a0"], label="a0 command")
    ax[2].plot(t, res["vehicle.a"], lw=0.8, label="vehicle.a (effective)")
    if a_limits is not None:
        for a in a_limits:
            ax[2].axhline(a, color="0.4", ls=":", lw=0.8)
        ax[2].plot([], [], color="0.4", ls=":", lw=0.8,
                   label="±a_max" if len(a_limits) == 2 else "-a_max (limit)")
    ax[2].set_ylabel("a0 (m/s²)")
    ax[2].set_title("a0: the command, and the vehicle's averaged acceleration")
    legend_clear(ax[2], fontsize=9)
    where = sensors or {}
    for k, c in ((1, "C0"), (2, "C1"), (3, "C2")):
        x = f" (x = {where[f'sensor[{k}]']:g} m)" if f"sensor[{k}]" in where else ""
        ax[3].plot(t, res[f"sensor[{k}].w"] * 1e3, lw=0.8, color=c, label=f"sensor[{k}].w{x}")
    x = f" (x = {where['sensor[2]']:g} m)" if "sensor[2]" in where else ""
    ax[3].plot(t, res["sensor[2].u"] * 1e3, lw=0.8, color="C3", label=f"sensor[2].u{x}")
    ax[3].set_ylabel("w, u (mm)")
    ax[3].set_title("Deck displacements at the sensors (w up +, u +X)")
    legend_clear(ax[3], fontsize=8)
    mark_events(ax, events(res, t_event, deck_length, wheelbase), label_axes=[ax[0], ax[1]])
    ax[2].set_xlabel("t (s)")
    ax[3].set_xlabel("t (s)")
    fig.suptitle(title, fontsize=12)
    finish(fig)
    return fig

"""vbi controller: a Python braking controller steps the bridge FMU (stop at a target, or track
a speed profile)."""
from __future__ import annotations

from pathlib import Path

from ..errors import UserError

from .options import (Formatter, Parser, add_start_value_options, finite, model_of,
                      plots_wanted, start_values, stop_error, warn)


def add(sub, parents) -> None:
    p = sub.add_parser(
        "controller", formatter_class=Formatter,
        help="braking controllers in the loop (Python, FMU2Slave)",
        description="A Python controller steps the bridge FMU: stop at a target position, or "
                    "track a speed profile. a0 is ramped over each control step "
                    "(fmi2SetRealInputDerivatives), so |da0/dt| <= --j-max and |a0| <= --a-max. "
                    "A target that cannot be reached within the limits is warned about.")
    csub = p.add_subparsers(dest="mode", metavar="MODE", required=True)
    ctl_common = Parser(add_help=False)
    ctl_common.add_argument("--dt", type=finite, default=0.01, help="control step (s)")
    ctl_common.add_argument("--out", default=None, help="output folder (default: out/controller)")
    add_start_value_options(ctl_common)
    q = csub.add_parser(
        "stop", parents=[parents["common"], ctl_common], formatter_class=Formatter,
        help="stop the front axle at --x-target",
        description="Cruises, then brakes when the planned stopping distance (a0 ramped to "
                    "-a_brake at the jerk limit) equals the distance to the target; while "
                    "braking, the constant deceleration that stops exactly there, clipped to "
                    "a_max, rate-limited to j_max (vbi.braking_law). Writes "
                    "<out>/controller_stop.csv, .json and .png.")
    q.add_argument("--x-target", type=finite, default=100.0,
                   help="stop position of the front axle (m)")
    q.add_argument("--v0", type=finite, default=None, help="initial speed (m/s, > 0; default 20)")
    q.add_argument("--a-brake", type=finite, default=3.0, help="planned deceleration (m/s2)")
    q.add_argument("--a-max", type=finite, default=None,
                   help="deceleration limit (m/s2, >= --a-brake; default 6)")
    q.add_argument("--j-max", type=finite, default=None, help="jerk limit (m/s3; default 5)")
    q.set_defaults(func=run)
    q = csub.add_parser(
        "track", parents=[parents["common"], ctl_common], formatter_class=Formatter,
        help="follow a target speed profile",
        description="Follows v_ref(t): 30 m/s; from t = 1 s down to 15 m/s at -3 m/s2; hold to "
                    "7 s; up to 25 m/s at +2 m/s2; hold. a0 = feed-forward dv_ref/dt + kp (v_ref "
                    "- v), clipped to +-a_max, moved at most j_max per second. Writes "
                    "<out>/controller_track.csv, .json and .png (with the target speed).")
    q.add_argument("--v0", type=finite, default=None, help="initial speed (m/s; default 30)")
    q.add_argument("--kp", type=finite, default=2.0, help="proportional gain (1/s)")
    q.add_argument("--a-max", type=finite, default=None,
                   help="acceleration limit, both signs (m/s2; default 4)")
    q.add_argument("--j-max", type=finite, default=None, help="jerk limit (m/s3; default 10)")
    q.add_argument("--t-end", type=finite, default=14.0, help="simulated time (s)")
    q.add_argument("--profile", metavar="CSV", default=None,
                   help="the target speed profile instead of the built-in one: a CSV with a "
                        "header time,v (s, m/s), linear between its rows")
    q.set_defaults(func=run)


def speed_table(given: str):
    """v_ref(t) of a CSV with the header time,v (linear between rows, held after the last)."""
    import numpy as np

    from ..scenario.loading import _read_cycle
    path = Path(given)
    header, data = _read_cycle(path, f"--profile {path}")
    if header != ["time", "v"]:
        raise UserError(f"--profile {path}: header {','.join(header)!r}; needs time,v")
    if np.any(np.diff(data[:, 0]) <= 0) or np.any(data[:, 1] < 0):
        raise UserError(f"--profile {path}: time must increase and speeds be >= 0 m/s")
    t, v = data[:, 0].copy(), data[:, 1].copy()
    return lambda x: np.interp(x, t, v)


def closed_loop_table(res, model, path: Path, settings: dict) -> Path:
    """The CSV (time, a0, slope, every output, v_ref when tracked) and its JSON sidecar."""
    import numpy as np

    from ..output import write_table
    names = ["time", "a0", "slope"] + list(model.outputs)
    units = {"time": "s", "a0": "m/s2", "slope": "m/s3",
             **{n: model.unit(n) for n in model.outputs}}
    if "v_ref" in res:
        names.append("v_ref")
        units["v_ref"] = "m/s"
    n = len(res["time"])
    data = np.column_stack([np.asarray(res[k])[:n] for k in names])
    return write_table(path, names, data, units, settings)


def run(args) -> int:
    import numpy as np

    from .. import controllers as C
    from ..paths import out_dir

    out = out_dir(args.out, "controller")
    draw = plots_wanted(args, "controller")
    if args.mode == "stop":
        v0 = 20.0 if args.v0 is None else args.v0
        a_max = 6.0 if args.a_max is None else args.a_max
        j_max = 5.0 if args.j_max is None else args.j_max
        unreachable = C.check_stop(args.x_target, v0, args.a_brake, a_max, j_max, args.dt)
        for w in unreachable:
            warn("controller", w)
        model = model_of(args)
        try:
            extra = start_values(args, model, ("vehicle.v0",))
            ctl, res = C.stop_at_target(model, args.x_target, v0, args.a_brake, a_max, j_max,
                                        args.dt, extra)
            err = res["vehicle.x"][-1] - args.x_target
            where = C.geometry(model, extra)
            js = closed_loop_table(res, model, out / "controller_stop.csv",
                                   {"mode": "stop", "fmu": model.fmu, "x_target_m": args.x_target,
                                    "v0": v0, "a_brake": args.a_brake, "a_max": a_max,
                                    "j_max": j_max, "dt_s": args.dt, "start_values": extra})
        finally:
            model.close()
        jerk = float(np.max(np.abs(res["slope"])))
        t_ev = "never" if ctl.t_event is None else f"at t = {ctl.t_event:.3f} s"
        print(f"vbi controller: stop at x = {args.x_target:g} m from v0 = {v0:g} m/s: braking "
              f"starts {t_ev}, stopped at x = {res['vehicle.x'][-1]:.6f} m (error "
              f"{stop_error(err)}), min a0 = {res['a0'].min():.3f} m/s2 (limit {-a_max:g}), "
              f"max |jerk| = {jerk:.3f} m/s3 (limit {j_max:g})")
        if abs(err) > 0.1:
            warn("controller", f"the stop missed the target by {err:+.3f} m")
        png = out / "controller_stop.png"
        if draw:
            C.plot(res, f"Stop at x = {args.x_target:g} m from {v0:g} m/s (error "
                        f"{stop_error(err, 2)}"
                        f"{'; unreachable within the limits' if unreachable else ''}; a_max "
                        f"{a_max:g} m/s², j_max {j_max:g} m/s³, control step {args.dt:g} s)",
                   png, x_target=args.x_target, t_event=ctl.t_event, a_limits=(-a_max,),
                   **where)
    else:
        v0 = 30.0 if args.v0 is None else args.v0
        a_max = 4.0 if args.a_max is None else args.a_max
        j_max = 10.0 if args.j_max is None else args.j_max
        profile, about = C.speed_profile, C.speed_profile.__doc__
        if args.profile is not None:
            profile, about = speed_table(args.profile), f"the table {args.profile}"
        for w in C.check_track(profile, v0, a_max, j_max, args.kp, args.dt, args.t_end):
            warn("controller", w)
        model = model_of(args)
        try:
            extra = start_values(args, model, ("vehicle.v0",))
            ctl, res = C.track_speed(model, profile, v0, args.kp, a_max, j_max, args.dt,
                                     args.t_end, extra)
            where = C.geometry(model, extra)
            js = closed_loop_table(res, model, out / "controller_track.csv",
                                   {"mode": "track", "fmu": model.fmu, "v0": v0, "kp": args.kp,
                                    "a_max": a_max, "j_max": j_max, "dt_s": args.dt,
                                    "t_end_s": args.t_end, "profile": about,
                                    "start_values": extra})
        finally:
            model.close()
        e = res["vehicle.v"] - res["v_ref"]
        print(f"vbi controller: speed tracking: RMS error {np.sqrt(np.mean(e * e)):.4f} m/s, "
              f"max |error| {np.max(np.abs(e)):.4f} m/s, max |a0| {np.max(np.abs(res['a0'])):.3f}"
              f" m/s2 (limit {a_max:g}), max |jerk| {np.max(np.abs(res['slope'])):.3f} m/s3 "
              f"(limit {j_max:g})")
        png = out / "controller_track.png"
        if draw:
            C.plot(res, f"Speed profile tracking (feed-forward + P, kp {args.kp:g} 1/s; a_max "
                        f"{a_max:g} m/s², j_max {j_max:g} m/s³)", png, v_ref=profile,
                   a_limits=(-a_max, a_max), **where)
    print(f"vbi controller: wrote {js.with_suffix('.csv')}, {js}" + (f", {png}" if draw else ""))
    return 0


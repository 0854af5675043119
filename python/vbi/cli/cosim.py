"""vbi cosim: a small co-simulation master, the bridge FMU with a braking controller FMU and
step rejection."""
from __future__ import annotations

from pathlib import Path

from ..errors import UserError
from .controller import closed_loop_table
from .options import (Formatter, add_start_value_options, finite, model_of, plots_wanted,
                      start_values, stop_error, warn)


def add(sub, parents) -> None:
    p = sub.add_parser(
        "cosim", parents=[parents["common"]], formatter_class=Formatter,
        help="co-simulation master: bridge FMU + controller FMU with step rejection",
        description="Couples the bridge FMU with a braking controller FMU (pythonfmu, built "
                    "offline from vbi/brake_controller_fmu.py) per macro step, Gauss-Seidel. "
                    "When braking starts inside a macro step, both FMUs are rolled back "
                    "(fmi2GetFMUstate / fmi2SetFMUstate) and the step is retaken to the event "
                    "time. Writes <out>/cosim_master.csv, .json and .png.")
    p.add_argument("--x-target", type=finite, default=100.0,
                   help="stop position of the front axle (m)")
    p.add_argument("--v0", type=finite, default=20.0, help="initial speed (m/s, > 0)")
    p.add_argument("--a-brake", type=finite, default=3.0, help="planned deceleration (m/s2)")
    p.add_argument("--a-max", type=finite, default=6.0, help="deceleration limit (m/s2)")
    p.add_argument("--j-max", type=finite, default=5.0, help="jerk limit (m/s3)")
    p.add_argument("--step", type=finite, default=0.01, help="macro step H (s)")
    p.add_argument("--no-rollback", action="store_true",
                   help="no step rejection: the braking event falls on the macro-step grid")
    p.add_argument("--controller", default=None,
                   help="the controller FMU (default: <out>/BrakeController.fmu, built when "
                        "missing or older than its sources)")
    p.add_argument("--out", default=None, help="output folder (default: out/cosim)")
    add_start_value_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    import numpy as np

    from .. import controllers as C
    from .. import cosim
    from ..paths import out_dir

    if not args.step > 0:
        raise UserError(f"--step {args.step:g}: the macro step must be > 0 s")
    for w in C.check_stop(args.x_target, args.v0, args.a_brake, args.a_max, args.j_max,
                          args.step):
        warn("cosim", w)
    out = out_dir(args.out, "cosim")
    model = model_of(args)  # the bridge FMU and the controller's checked before building
    try:
        extra = start_values(args, model, ("vehicle.v0",))
        if args.controller is not None:
            ctl_fmu = Path(args.controller)
            if not ctl_fmu.is_file():
                raise UserError(f"--controller {ctl_fmu}: no such FMU (leave --controller out "
                                "to build <out>/BrakeController.fmu)")
        else:
            ctl_fmu = cosim.build_controller(out / "BrakeController.fmu")
        res = cosim.run(model, ctl_fmu, v0=args.v0, x_target=args.x_target,
                        a_brake=args.a_brake, a_max=args.a_max, j_max=args.j_max, H=args.step,
                        rollback=not args.no_rollback, extra=extra)
        js = closed_loop_table(res, model, out / "cosim_master.csv",
                               {"fmu": model.fmu, "controller_fmu": str(ctl_fmu),
                                "v0": args.v0, "x_target_m": args.x_target,
                                "a_brake": args.a_brake, "a_max": args.a_max,
                                "j_max": args.j_max, "macro_step_s": args.step,
                                "rollback": not args.no_rollback,
                                "rejected_steps": res["rejected"], "start_values": extra})
        where = C.geometry(model, extra)
    finally:
        model.close()
    err = res["vehicle.x"][-1] - args.x_target
    i_ev = int(np.argmax(res["slope"] < 0)) if np.any(res["slope"] < 0) else None
    t_ev = float(res["time"][i_ev]) if i_ev is not None else None
    print(f"vbi cosim: controller FMU {ctl_fmu} (pythonfmu), macro step {args.step:g} s, "
          f"rollback {'off' if args.no_rollback else 'on'}")
    for t, h, g in res["rejected"]:
        print(f"  rejected step at t = {t:.6f} s, h = {h:.6g} s (indicator after {g:+.3e} m); "
              "retaken")
    print(f"  braking starts at t = {'never' if t_ev is None else f'{t_ev:.9f} s'}; stopped at "
          f"x = {res['vehicle.x'][-1]:.9f} m (error {stop_error(err, 6)})")
    written = [js.with_suffix(".csv"), js]
    if plots_wanted(args, "cosim"):
        written.append(out / "cosim_master.png")
        retaken = "; ".join(f"step {t:g} → {t + h:g} s rejected, retaken to the braking event"
                            for t, h, _ in res["rejected"])
        C.plot(res, f"Co-simulation: bridge FMU + pythonfmu controller FMU, macro step "
                    f"{args.step:g} s, rollback {'off' if args.no_rollback else 'on'} (stop "
                    f"error {stop_error(err)})" + (f"\n{retaken}" if retaken else ""),
               written[-1], x_target=args.x_target, t_event=t_ev, a_limits=(-args.a_max,),
               **where)
    print("vbi cosim: wrote " + ", ".join(map(str, written)))
    return 0

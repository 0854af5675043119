"""The `vbi` command: studies with the VehicleBridge FMU (vehicle-bridge interaction with braking
and acceleration, Ju & Lin 2007), in the style of FMPy's own command line.

Each subcommand's --help lists every option with its default. Mistakes in the input (a file, a
key, an option, a value) are reported in one or two lines with exit status 2; when the FMU
refuses a value, its own message is shown as the cause. --debug shows the traceback instead.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time
import warnings
from pathlib import Path

from . import __version__
from .errors import UserError, did_you_mean

FMU_HELP = ("the FMU (default: $VBI_FMU, else dist/VehicleBridge.fmu of the checkout, which "
            "`python3 scripts/build_fmu.py` builds)")


# --- option types: argparse turns their ArgumentTypeError into a one-line usage error ---------
def finite(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return x


def finite_list(text: str) -> list[float]:
    items = [s for s in text.split(",") if s.strip()]
    if not items:
        raise argparse.ArgumentTypeError(f"{text!r}: give comma-separated numbers, e.g. 20,30,40")
    return [finite(s) for s in items]


def int_list(text: str) -> list[int]:
    out = []
    for s in (s.strip() for s in text.split(",") if s.strip()):
        try:
            out.append(int(s))
        except ValueError:
            raise argparse.ArgumentTypeError(f"{s!r} is not an integer") from None
    if not out:
        raise argparse.ArgumentTypeError(f"{text!r}: give comma-separated integers, e.g. 1,2,3")
    return out


def positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"{n} must be >= 1")
    return n


def warn(command: str, message: str) -> None:
    print(f"vbi {command}: warning: {message}", file=sys.stderr)


# --- subcommands ----------------------------------------------------------------------------
def _model(args):
    from .fmu import Model
    from .paths import fmu_path
    return Model(fmu_path(args.fmu))


def cmd_simulate(args) -> int:
    import numpy as np

    from . import scenario as scn_mod
    from .cases import case_file, paper_cases
    from .fmu import FMUError, Model
    from .paths import fmu_path, out_dir
    from .plots import scenario_plots

    path = Path(args.scenario)
    if not path.suffix and not path.exists():  # a paper case by name
        names = paper_cases()
        if args.scenario not in names:
            raise UserError(f"scenario {args.scenario!r}: no such file, nor a paper case"
                            f"{did_you_mean(args.scenario, names)} (vbi cases lists them)")
        path = case_file(args.scenario)
    scn = scn_mod.load(path)
    fmu = fmu_path(args.fmu) if (args.fmu is not None or scn.fmu is None) else scn.fmu
    if not Path(fmu).is_file():
        raise UserError(f"{path}: fmu = {str(fmu)!r} not found")
    model = Model(fmu)
    try:
        t0 = time.perf_counter()
        try:
            res = scn_mod.run(scn, model, progress=not args.quiet)
        except FMUError as e:
            e.context = str(path)
            raise
        wall = time.perf_counter() - t0
        sensors = {f"sensor[{k}]": float(res.parameters.get(f"sensor[{k}].x",
                                                            model.start(f"sensor[{k}].x")))
                   for k in range(1, 5)}
    finally:
        model.close()
    out = out_dir(args.out, "scenarios")
    csv_path = out / f"{scn.name}.csv"
    settings = {"scenario": str(path.resolve()), "fmu": str(fmu), "parameters": res.parameters,
                "output_interval_s": scn.interval}
    js = res.write_csv(csv_path, settings)
    print(f"vbi simulate: {scn.name}: {len(res.data)} rows, t = 0 .. {res['time'][-1]:.6f} s "
          f"in {wall:.2f} s wall")
    for te, msg in res.events:
        print(f"  event t = {te:.6f} s: {msg}")
    t = res["time"]
    for n in PEAKS:
        y = res[n]
        i, j = int(np.argmax(y)), int(np.argmin(y))
        print(f"  {n:<12} max {y[i]: .6e} at t = {t[i]:.3f} s   min {y[j]: .6e} at "
              f"t = {t[j]:.3f} s   ({res.units.get(n, '')})")
    written = [csv_path, js]
    if not args.no_plots:
        written += scenario_plots(res, sensors, scn.name, out)
    print("vbi simulate: wrote " + ", ".join(str(p) for p in written))
    return 0


PEAKS = ["sensor[1].w", "sensor[2].w", "sensor[1].u", "vehicle.v3", "vehicle.phi",
         "vehicle.u3", "pier[1].V", "vehicle.v", "vehicle.x"]


def cmd_cases(args) -> int:
    import numpy as np
    from fmpy import simulate_fmu

    from .cases import case_file, paper_cases
    from .fmu import Model
    from .output import write_table
    from .paths import fmu_path, out_dir
    from .plots import case_plot

    cases = paper_cases()
    if args.name is None:
        print(f"{'case':<10} {'v0 (m/s)':>8} {'a0 (m/s2)':>9} {'v_target':>8} {'t_a (s)':>8} "
              f"{'t_end (s)':>9} {'deck (m)':>8}  file")
        for c in cases.values():
            print(f"{c.name:<10} {c.v0:8g} {c.a0:9g} {c.v_target:8g} {c.t_accel_end:8.4f} "
                  f"{c.t_end:9.4f} {c.deck_length:8g}  {case_file(c.name)}")
        return 0
    if args.name not in cases:
        raise UserError(f"case {args.name!r} unknown{did_you_mean(args.name, cases)}; "
                        f"allowed: {', '.join(cases)}")
    case = cases[args.name]
    fmu = fmu_path(args.fmu)
    model = Model(fmu)
    try:  # the case file's start values checked as vbi simulate checks them
        model.check_start_values(case.start_values(), f"{case_file(case.name)}: [parameters]")
    finally:
        model.close()
    print(f"vbi cases: {case.name}, start values {case.start_values()}, a0 = {case.a0:g} m/s² "
          f"until t = {case.t_accel_end:g} s, t_end = {case.t_end:.6f} s")
    result = simulate_fmu(str(fmu), fmi_type="CoSimulation", start_time=0.0,
                          stop_time=case.t_end, input=case.input_table(),
                          output_interval=args.interval, start_values=case.start_values())
    model = Model(fmu)
    try:
        units = {"time": "s", **{n: model.unit(n) for n in model.outputs}, "a0": "m/s2"}
        sensors = {f"sensor[{k}]": float(case.start_values().get(f"sensor[{k}].x",
                                                                 model.start(f"sensor[{k}].x")))
                   for k in range(1, 5)}
    finally:
        model.close()
    out = out_dir(args.out, "cases")
    csv_path, png_path = out / f"{case.name}.csv", out / f"{case.name}.png"
    names = list(result.dtype.names)
    data = np.column_stack([result[n] for n in names])
    js = write_table(csv_path, names, data, units,
                     {"case": case.name, "scenario": str(case_file(case.name)), "fmu": str(fmu),
                      "start_values": case.start_values(), "output_interval_s": args.interval,
                      "a0_table": case.input_table().tolist(), "runner": "fmpy.simulate_fmu"})
    written = [csv_path, js]
    if not args.no_plots:
        case_plot(result, case, sensors, png_path)
        written.append(png_path)
    t = result["time"]
    print(f"vbi cases: {len(result)} samples, t = {t[0]:g} .. {t[-1]:.6f} s; peak values:")
    for n in ("sensor[1].w", "sensor[2].w", "sensor[2].u", "vehicle.v3", "vehicle.phi",
              "vehicle.u3", "vehicle.v"):
        y = result[n]
        i, j = int(np.argmax(y)), int(np.argmin(y))
        print(f"  {n:<14} max {y[i]: .6e} at t = {t[i]:.3f} s   min {y[j]: .6e} at "
              f"t = {t[j]:.3f} s   ({units.get(n, '')})")
    print("vbi cases: wrote " + ", ".join(str(p) for p in written))
    return 0


def _dask_client(args):
    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        try:
            client = Client(args.scheduler, timeout=args.timeout)
        except (OSError, TimeoutError, ValueError) as e:
            raise UserError(f"--scheduler {args.scheduler}: no dask scheduler answered within "
                            f"{args.timeout:g} s ({type(e).__name__}: {str(e).splitlines()[0]}); "
                            "start one with `dask scheduler`, or use --serial") from None
        return client, None, f"dask at {args.scheduler}"
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, host="127.0.0.1",
                           dashboard_address=None)
    return Client(cluster), cluster, f"dask LocalCluster, {args.workers} workers"


def cmd_sweep(args) -> int:
    import numpy as np

    from . import sweep
    from .output import write_table
    from .paths import fmu_path, out_dir

    fmu = fmu_path(args.fmu)
    for s in args.seeds:
        if s < 0:
            raise UserError(f"--seeds {s}: road seeds must be >= 0")
    if args.Gd < 0:
        raise UserError(f"--Gd {args.Gd:g}: the road PSD must be >= 0 m3 (0 = smooth road)")
    if args.scheduler and args.serial:
        raise UserError("--serial and --scheduler exclude each other")
    fmu_bytes = fmu.read_bytes()
    base: dict = {}
    points = sweep.grid(args.v0, args.decel, args.x_brake, args.seeds, args.Gd)
    model = sweep.model_from_bytes(fmu_bytes)
    deck, _ = sweep._geometry(model, base)
    for p in points:  # every point checked before anything runs
        sweep.check_point(p, deck)
    # the cluster first: a wrong --scheduler is reported before minutes of work
    client, cluster, how = (None, None, "serial") if args.serial else _dask_client(args)
    try:
        t0 = time.perf_counter()
        ref = sweep.static_reference(fmu_bytes, base)
        t_ref = time.perf_counter() - t0
        t0 = time.perf_counter()
        if client is None:
            results = sweep.run_serial(fmu_bytes, points, base, not args.quiet)
        else:
            results = sweep.run_dask(fmu_bytes, points, base, client, not args.quiet)
        wall = time.perf_counter() - t0
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    rows = sweep.daf_rows(results, ref)
    out = out_dir(args.out, "sweep")
    names = list(rows[0].keys())
    units = {n: sweep.UNITS.get(n, "") for n in names}
    js = write_table(out / "sweep.csv", names, [[r[n] for n in names] for r in rows], units,
                     {"fmu": str(fmu), "v0": args.v0, "decel": args.decel,
                      "x_brake": args.x_brake, "seeds": args.seeds, "Gd": args.Gd,
                      "shear_filter_s": sweep.SHEAR_FILTER,
                      "output_interval_s": sweep.OUTPUT_INTERVAL,
                      "daf": "max over the braking phase of |dynamic| / max over the same "
                             "phase of |static response to the same loads| (vbi.sweep)"})
    pngs = sweep.heatmaps(rows, out)
    print(f"vbi sweep: {len(points)} points ({how}) in {wall:.1f} s, static references "
          f"{t_ref:.1f} s")
    for ch in sweep.CHANNELS:
        v = np.array([r[f"DAF_{ch}"] for r in rows])
        i = int(np.nanargmax(v))
        r = rows[i]
        print(f"  DAF_{ch}: {np.nanmin(v):.3f} .. {np.nanmax(v):.3f} (max at v0 = {r['v0']:g}, "
              f"decel = {r['decel']:g}, x_brake = {r['x_brake']:g}, seed = {r['seed']})")
    print(f"vbi sweep: wrote {out / 'sweep.csv'}, {js}, " + ", ".join(str(p) for p in pngs))
    return 0


def cmd_figures(args) -> int:
    from .figures import paper_figures, write_doc
    from .paths import out_dir

    figures = out_dir(args.figures, "figures")
    doc = Path(args.doc) if args.doc is not None else figures / "paper-figures.md"
    semi = Path(args.semi_dir)
    model = _model(args)
    try:
        rows, paths = paper_figures(model, semi, figures, args.semi_dt)
    finally:
        model.close()
    for ex, case, ch, d, peak in rows:
        print(f"  {case:<10} {ch:<12} peak {peak:.4e}   max diff / peak {100 * d:7.3f} %")
    write_doc(doc, rows, paths, semi, args.semi_dt)
    print(f"vbi figures: wrote {', '.join(str(p) for p in paths)}, {doc}")
    return 0


def _closed_loop_table(res, model, path: Path, settings: dict) -> Path:
    import numpy as np

    from .output import write_table
    names = ["time", "a0", "slope"] + list(model.outputs)
    units = {"time": "s", "a0": "m/s2", "slope": "m/s3",
             **{n: model.unit(n) for n in model.outputs}}
    if "v_ref" in res:
        names.append("v_ref")
        units["v_ref"] = "m/s"
    n = len(res["time"])
    data = np.column_stack([np.asarray(res[k])[:n] for k in names])
    return write_table(path, names, data, units, settings)


def cmd_controller(args) -> int:
    import numpy as np

    from . import controllers as C
    from .paths import fmu_path, out_dir

    out = out_dir(args.out, "controller")
    if args.mode == "stop":
        v0 = 20.0 if args.v0 is None else args.v0
        a_max = 6.0 if args.a_max is None else args.a_max
        j_max = 5.0 if args.j_max is None else args.j_max
        unreachable = C.check_stop(args.x_target, v0, args.a_brake, a_max, j_max, args.dt)
        for w in unreachable:
            warn("controller", w)
        model = _model(args)
        try:
            ctl, res = C.stop_at_target(model, args.x_target, v0, args.a_brake, a_max, j_max,
                                        args.dt)
            err = res["vehicle.x"][-1] - args.x_target
            js = _closed_loop_table(res, model, out / "controller_stop.csv",
                                    {"mode": "stop", "fmu": model.fmu, "x_target_m": args.x_target,
                                     "v0": v0, "a_brake": args.a_brake, "a_max": a_max,
                                     "j_max": j_max, "dt_s": args.dt})
        finally:
            model.close()
        jerk = float(np.max(np.abs(res["slope"])))
        t_ev = "never" if ctl.t_event is None else f"at t = {ctl.t_event:.3f} s"
        print(f"vbi controller: stop at x = {args.x_target:g} m from v0 = {v0:g} m/s: braking "
              f"starts {t_ev}, stopped at x = {res['vehicle.x'][-1]:.6f} m (error "
              f"{err * 1e3:+.3f} mm), min a0 = {res['a0'].min():.3f} m/s2 (limit {-a_max:g}), "
              f"max |jerk| = {jerk:.3f} m/s3 (limit {j_max:g})")
        if abs(err) > 0.1:
            warn("controller", f"the stop missed the target by {err:+.3f} m")
        png = out / "controller_stop.png"
        C.plot(res, f"Stop at x = {args.x_target:g} m from {v0:g} m/s (error {err * 1e3:+.2f} "
                    f"mm{'; unreachable within the limits' if unreachable else ''}; a_max "
                    f"{a_max:g} m/s², j_max {j_max:g} m/s³, control step {args.dt:g} s)",
               png, x_target=args.x_target, t_event=ctl.t_event, a_limits=(-a_max,))
    else:
        v0 = 30.0 if args.v0 is None else args.v0
        a_max = 4.0 if args.a_max is None else args.a_max
        j_max = 10.0 if args.j_max is None else args.j_max
        for w in C.check_track(C.speed_profile, v0, a_max, j_max, args.kp, args.dt, args.t_end):
            warn("controller", w)
        model = _model(args)
        try:
            ctl, res = C.track_speed(model, C.speed_profile, v0, args.kp, a_max, j_max, args.dt,
                                     args.t_end)
            js = _closed_loop_table(res, model, out / "controller_track.csv",
                                    {"mode": "track", "fmu": model.fmu, "v0": v0, "kp": args.kp,
                                     "a_max": a_max, "j_max": j_max, "dt_s": args.dt,
                                     "t_end_s": args.t_end, "profile": C.speed_profile.__doc__})
        finally:
            model.close()
        e = res["vehicle.v"] - res["v_ref"]
        print(f"vbi controller: speed tracking: RMS error {np.sqrt(np.mean(e * e)):.4f} m/s, "
              f"max |error| {np.max(np.abs(e)):.4f} m/s, max |a0| {np.max(np.abs(res['a0'])):.3f}"
              f" m/s2 (limit {a_max:g}), max |jerk| {np.max(np.abs(res['slope'])):.3f} m/s3 "
              f"(limit {j_max:g})")
        png = out / "controller_track.png"
        C.plot(res, f"Speed profile tracking (feed-forward + P, kp {args.kp:g} 1/s; a_max "
                    f"{a_max:g} m/s², j_max {j_max:g} m/s³)", png, v_ref=C.speed_profile,
               a_limits=(-a_max, a_max))
    print(f"vbi controller: wrote {js.with_suffix('.csv')}, {js}, {png}")
    return 0


def cmd_cosim(args) -> int:
    from . import controllers as C
    from . import cosim
    from .paths import out_dir

    if not args.step > 0:
        raise UserError(f"--step {args.step:g}: the macro step must be > 0 s")
    for w in C.check_stop(args.x_target, args.v0, args.a_brake, args.a_max, args.j_max,
                          args.step):
        warn("cosim", w)
    out = out_dir(args.out, "cosim")
    ctl_fmu = cosim.build_controller(Path(args.controller) if args.controller
                                     else out / "BrakeController.fmu")
    model = _model(args)
    try:
        res = cosim.run(model, ctl_fmu, v0=args.v0, x_target=args.x_target,
                        a_brake=args.a_brake, a_max=args.a_max, j_max=args.j_max, H=args.step,
                        rollback=not args.no_rollback)
        js = _closed_loop_table(res, model, out / "cosim_master.csv",
                                {"fmu": model.fmu, "controller_fmu": str(ctl_fmu),
                                 "v0": args.v0, "x_target_m": args.x_target,
                                 "a_brake": args.a_brake, "a_max": args.a_max,
                                 "j_max": args.j_max, "macro_step_s": args.step,
                                 "rollback": not args.no_rollback,
                                 "rejected_steps": res["rejected"]})
    finally:
        model.close()
    err = res["vehicle.x"][-1] - args.x_target
    import numpy as np
    i_ev = int(np.argmax(res["slope"] < 0)) if np.any(res["slope"] < 0) else None
    t_ev = float(res["time"][i_ev]) if i_ev is not None else None
    print(f"vbi cosim: controller FMU {ctl_fmu} (pythonfmu), macro step {args.step:g} s, "
          f"rollback {'off' if args.no_rollback else 'on'}")
    for t, h, g in res["rejected"]:
        print(f"  rejected step at t = {t:.6f} s, h = {h:.6g} s (indicator after {g:+.3e} m); "
              "retaken")
    print(f"  braking starts at t = {'never' if t_ev is None else f'{t_ev:.9f} s'}; stopped at "
          f"x = {res['vehicle.x'][-1]:.9f} m (error {err * 1e3:+.6f} mm)")
    png = out / "cosim_master.png"
    C.plot(res, f"Co-simulation: bridge FMU + pythonfmu controller FMU, macro step "
                f"{args.step:g} s (stop error {err * 1e3:+.3f} mm)", png, x_target=args.x_target,
           t_event=t_ev, a_limits=(-args.a_max,))
    print(f"vbi cosim: wrote {js.with_suffix('.csv')}, {js}, {png}")
    return 0


# --- the parser ----------------------------------------------------------------------------
class Formatter(argparse.HelpFormatter):
    """Wrapped texts; an option's default appended when it has one worth showing."""

    def _get_help_string(self, action):
        h = action.help or ""
        if ("default" not in h and action.default not in (None, False, argparse.SUPPRESS)
                and action.option_strings):
            d = action.default
            d = ",".join(f"{x:g}" if isinstance(x, float) else str(x) for x in d) \
                if isinstance(d, list) else (f"{d:g}" if isinstance(d, float) else d)
            h += f" (default: {d})"
        return h


class TopFormatter(Formatter, argparse.RawDescriptionHelpFormatter):
    """The top level keeps its example lines as written."""


class Parser(argparse.ArgumentParser):
    """A usage error in one line (the full usage is one --help away), exit status 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    common = Parser(add_help=False)
    common.add_argument("--fmu", metavar="FMU", default=None, help=FMU_HELP)
    common.add_argument("--debug", action="store_true",
                        help="show the traceback of an error instead of the short message")
    quiet = Parser(add_help=False)
    quiet.add_argument("--quiet", action="store_true", help="no progress bar")

    ap = Parser(
        prog="vbi", formatter_class=TopFormatter,
        description="Studies with the VehicleBridge FMU (FMI 2.0 Co-Simulation): scenarios,\n"
                    "the paper's cases and figures, parameter sweeps, braking controllers.\n"
                    "vbi COMMAND --help lists the options of each command.",
        epilog="examples:\n"
               "  vbi cases                                  list the paper's cases\n"
               "  vbi cases ex2_case3                        simulate one (fmpy.simulate_fmu)\n"
               "  vbi simulate scenarios/ex2_case3.toml      run a scenario file\n"
               "  vbi sweep --serial --v0 20,30 --decel 4    DAF table and heat maps\n"
               "  vbi controller stop --x-target 100 --v0 20\n"
               "  vbi cosim --step 0.01\n"
               "Outputs go under ./out/ unless --out says otherwise; every CSV has a sidecar\n"
               ".json with its units and settings. Exit status 2: a mistake in the input.")
    ap.add_argument("--version", action="version", version=f"vbi {__version__}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND", required=True)

    p = sub.add_parser(
        "simulate", parents=[common, quiet], formatter_class=Formatter,
        help="run a scenario file (TOML) step by step",
        description="Runs a scenario file: FMU start values, an a0 schedule (segments: a0 until "
                    "a speed, a position or a time, switched exactly between steps) or a drive "
                    "cycle (a0(t), or a target speed followed by a P controller), the output "
                    "interval and the stop condition. Writes <out>/<name>.csv (time, a0, every "
                    "output, at every output interval and every event), <name>.json (units, "
                    "settings, events), <name>_deck.png and <name>_vehicle.png; prints the "
                    "events and the peak values. File format: docs/tools.md.")
    p.add_argument("scenario", metavar="SCENARIO",
                   help="a scenario file (.toml), or the name of a paper case (see vbi cases)")
    p.add_argument("--out", default=None, help="output folder (default: out/scenarios)")
    p.add_argument("--no-plots", action="store_true", help="write the CSV and JSON only")
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser(
        "cases", parents=[common], formatter_class=Formatter,
        help="list the paper's cases, or simulate one with fmpy.simulate_fmu",
        description="Without NAME: lists the paper's validation cases (Ju & Lin 2007, section "
                    "5), read from their scenario files (scenarios/ex*_case*.toml, or "
                    "$VBI_SCENARIOS), with their closed-form switch and end times. With NAME: "
                    "simulates it with fmpy.simulate_fmu (a0 as an input table) and writes "
                    "<out>/<NAME>.csv, <NAME>.json and <NAME>.png, and prints the peak values.")
    p.add_argument("name", metavar="NAME", nargs="?", default=None,
                   help="case to simulate (ex1_case1, ex1_case2, ex2_case1, ex2_case2, ex2_case3)")
    p.add_argument("--out", default=None, help="output folder (default: out/cases)")
    p.add_argument("--interval", type=finite, default=1e-3, help="output interval (s)")
    p.add_argument("--no-plots", action="store_true", help="write the CSV and JSON only")
    p.set_defaults(func=cmd_cases)

    p = sub.add_parser(
        "sweep", parents=[common, quiet], formatter_class=Formatter,
        help="braking parameter sweep: dynamic amplification factors (DAF)",
        description="Grid v0 x decel x x_brake x seed on the default three-span bridge: a0 = 0 "
                    "until the front axle reaches x_brake, then -decel until v = 0. DAF of a "
                    "channel = max over the braking phase of |dynamic response| / max over the "
                    "same phase of |static response to the same loads| (weight at the same "
                    "positions + the braking force of the axles on the deck); channels w (deck "
                    "midspan deflection, governing span), u (sensor[2].u), V (pier base shear, "
                    "20 ms moving average, governing pier). Definition: docs/tools.md. Writes "
                    "<out>/sweep.csv, sweep.json and daf_w.png, daf_u.png, daf_V.png. Runs on a "
                    "dask LocalCluster, a running scheduler (--scheduler) or serially.")
    p.add_argument("--v0", type=finite_list, default=[20.0, 30.0, 40.0],
                   help="initial speeds (m/s, > 0), comma-separated")
    p.add_argument("--decel", type=finite_list, default=[2.0, 4.0, 6.0],
                   help="braking decelerations (m/s2, > 0; a0 = -decel), comma-separated")
    p.add_argument("--x-brake", type=finite_list, default=[0.0, 40.0, 80.0],
                   help="front-axle positions where braking starts (m, on the deck: 0 <= x < "
                        "deck length), comma-separated")
    p.add_argument("--seeds", type=int_list, default=[1],
                   help="road.seed values (integers >= 0), comma-separated")
    p.add_argument("--Gd", type=finite, default=0.0,
                   help="road.Gd, the ISO 8608 road PSD (m3); 0 = smooth road (seeds then "
                        "have no effect)")
    p.add_argument("--serial", action="store_true", help="run in this process, no dask")
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help="address of a running dask scheduler (default: a LocalCluster)")
    p.add_argument("--timeout", type=finite, default=5.0,
                   help="seconds to wait for --scheduler to answer")
    p.add_argument("--workers", type=positive_int, default=2,
                   help="LocalCluster worker processes")
    p.add_argument("--out", default=None, help="output folder (default: out/sweep)")
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser(
        "figures", parents=[common], formatter_class=Formatter,
        help="the paper's Figs. 5 and 7: FE scheme (FMU) vs semi-theoretical (Rust core)",
        description="Runs the five paper cases through the FMU and overlays them on the "
                    "semi-theoretical scheme's CSVs that `cargo build --release -p "
                    "vbi-validation --bin validation_study && "
                    "target/release/validation_study --out-dir "
                    "out/validation` writes. Prints, and writes into --doc, max_t |FE - semi| / "
                    "max_t |semi| per curve.")
    p.add_argument("--semi-dir", default="out/validation",
                   help="folder of the <case>_semi.csv files of validation_study")
    p.add_argument("--semi-dt", type=finite, default=2e-5,
                   help="the semi-theoretical run's time step (s; validation_study --semi-dt), "
                        "for the legend")
    p.add_argument("--figures", default=None,
                   help="folder of fig5_ex1.png and fig7_ex2.png (default: out/figures)")
    p.add_argument("--doc", default=None,
                   help="Markdown table to write (default: <figures>/paper-figures.md)")
    p.set_defaults(func=cmd_figures)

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
    q = csub.add_parser(
        "stop", parents=[common, ctl_common], formatter_class=Formatter,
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
    q.set_defaults(func=cmd_controller)
    q = csub.add_parser(
        "track", parents=[common, ctl_common], formatter_class=Formatter,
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
    q.set_defaults(func=cmd_controller)

    p = sub.add_parser(
        "cosim", parents=[common], formatter_class=Formatter,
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
    p.set_defaults(func=cmd_cosim)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from fmpy.fmi1 import FMICallException

    from .fmu import FMUError

    name = args.command + (f" {args.mode}" if getattr(args, "mode", None) else "")
    try:
        with warnings.catch_warnings():
            return args.func(args)
    except UserError as e:
        if args.debug:
            raise
        print(f"vbi {name}: error: {e}", file=sys.stderr)
    except FMUError as e:
        if args.debug:
            raise
        cause = "; ".join(e.messages) or "(the FMU logged no message)"
        of = f" of {e.context}" if getattr(e, "context", "") else ""
        print(f"vbi {name}: error: the FMU refused the settings{of} ({e.function} failed)\n"
              f"  cause: {cause}", file=sys.stderr)
    except BrokenPipeError:  # output piped into head & co.: not an error of the input
        sys.stderr = open(os.devnull, "w")
        return 0
    except FMICallException as e:  # a call inside fmpy.simulate_fmu (no log captured there)
        if args.debug:
            raise
        print(f"vbi {name}: error: the FMU refused a call ({e}); --debug shows where",
              file=sys.stderr)
    except OSError as e:  # a file or folder that cannot be read or written
        if args.debug:
            raise
        print(f"vbi {name}: error: {e.strerror or e}: {e.filename or ''}", file=sys.stderr)
    except KeyboardInterrupt:
        print(f"vbi {name}: interrupted", file=sys.stderr)
        return 130
    return 2


if __name__ == "__main__":
    sys.exit(main())

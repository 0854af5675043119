"""vbi cases: the paper's validation cases, listed or simulated with fmpy.simulate_fmu."""
from __future__ import annotations

from ..errors import UserError, did_you_mean
from ..plausibility import contact_warnings
from ..signals import coarse_interval_warning
from .options import Formatter, finite, plots_wanted, warn


def add(sub, parents) -> None:
    p = sub.add_parser(
        "cases", parents=[parents["common"]], formatter_class=Formatter,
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
    p.set_defaults(func=run)


def list_cases(cases) -> None:
    from ..cases import case_file

    print(f"{'case':<10} {'v0 (m/s)':>8} {'a0 (m/s2)':>9} {'v_target':>8} {'t_a (s)':>8} "
          f"{'t_end (s)':>9} {'deck (m)':>8}  file")
    for c in cases.values():
        print(f"{c.name:<10} {c.v0:8g} {c.a0:9g} {c.v_target:8g} {c.t_accel_end:8.4f} "
              f"{c.t_end:9.4f} {c.deck_length:8g}  {case_file(c.name)}")


def run(args) -> int:
    import numpy as np
    from fmpy import simulate_fmu

    from .. import peaks
    from ..cases import case_file, paper_cases
    from ..fmu import Model
    from ..output import write_table
    from ..paths import fmu_path, out_dir

    cases = paper_cases()
    if args.name is None:
        list_cases(cases)
        return 0
    if args.name not in cases:
        raise UserError(f"case {args.name!r} unknown{did_you_mean(args.name, cases)}; "
                        f"allowed: {', '.join(cases)}")
    case = cases[args.name]
    if not 0 < args.interval <= case.t_end:
        raise UserError(f"--interval {args.interval:g}: the output interval must be > 0 s and at "
                        f"most the case's duration, {case.t_end:.6g} s")
    coarse = coarse_interval_warning(args.interval)
    if coarse is not None:
        warn("cases", coarse)
    fmu = fmu_path(args.fmu)
    out = out_dir(args.out, "cases")
    model = Model(fmu)
    try:  # the case file's start values checked as vbi simulate checks them
        model.check_start_values(case.start_values(), f"{case_file(case.name)}: [parameters]")
        units = {"time": "s", **{n: model.unit(n) for n in model.outputs}, "a0": "m/s2"}
        values = {n: case.start_values().get(n, model.start(n)) for n in model.parameters}
        guid = model.md.guid
    finally:
        model.close()
    sensors = {f"sensor[{k}]": float(values[f"sensor[{k}].x"]) for k in range(1, 5)}
    facts = peaks.bridge_facts(values)
    print(f"vbi cases: {case.name}, start values {case.start_values()}, a0 = {case.a0:g} m/s² "
          f"until t = {case.t_accel_end:g} s, t_end = {case.t_end:.6f} s")
    result = simulate_fmu(str(fmu), fmi_type="CoSimulation", start_time=0.0,
                          stop_time=case.t_end, input=case.input_table(),
                          output_interval=args.interval, start_values=case.start_values())
    static = dict(zip(("contact.R1", "contact.R2"), case.static_axle_loads()))
    for w in contact_warnings(result["time"], {n: result[n] for n in static}, static):
        warn("cases", w)
    csv_path, png_path = out / f"{case.name}.csv", out / f"{case.name}.png"
    names = list(result.dtype.names)
    data = np.column_stack([result[n] for n in names])
    rows = peaks.peaks(result["time"], lambda n: result[n], peaks.channels(names, facts["piers"]),
                       facts)
    js = write_table(csv_path, names, data, units,
                     {"case": case.name, "scenario": str(case_file(case.name)), "fmu": str(fmu),
                      "start_values": case.start_values(), "output_interval_s": args.interval,
                      "fmu_guid": guid, "every_start_value": values,
                      "a0_table": case.input_table().tolist(), "runner": "fmpy.simulate_fmu",
                      **facts, "peaks": rows})
    written = [csv_path, js]
    if plots_wanted(args, "cases"):
        from ..plots import case_plot
        case_plot(result, case, sensors, png_path)
        written.append(png_path)
    t = result["time"]
    print(f"vbi cases: {len(result)} samples, t = {t[0]:g} .. {t[-1]:.6f} s; peak values:")
    for line in peaks.table(rows, units, facts):
        print(line)
    print("vbi cases: wrote " + ", ".join(str(p) for p in written))
    return 0

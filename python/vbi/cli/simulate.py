"""vbi simulate: a scenario file (TOML) stepped through the FMU."""
from __future__ import annotations

import sys
import time
from pathlib import Path

from ..errors import UserError, did_you_mean
from .options import Formatter, plots_wanted, warn


def add(sub, parents) -> None:
    p = sub.add_parser(
        "simulate", parents=[parents["common"], parents["quiet"]], formatter_class=Formatter,
        help="run a scenario file (TOML) step by step",
        description="Runs a scenario file: FMU start values, an a0 schedule (segments: a0 until "
                    "a speed, a position or a time, switched exactly between steps) or a drive "
                    "cycle (a0(t), or a target speed followed by a P controller), the output "
                    "interval and the stop condition. Writes <out>/<name>.csv (time, a0, every "
                    "output, at every output interval and every event), <name>.json (units, "
                    "settings, events), <name>_deck.png and <name>_vehicle.png; prints the "
                    "events and the peak values. File format: docs/tools.md.")
    p.add_argument("scenario", metavar="SCENARIO", nargs="?", default=None,
                   help="a scenario file (.toml), or the name of a paper case (see vbi cases)")
    p.add_argument("--from", dest="from_run", metavar="RUN.json", default=None,
                   help="repeat a run from the JSON that vbi simulate wrote beside its CSV "
                        "(instead of SCENARIO; its FMU unless --fmu)")
    p.add_argument("--out", default=None, help="output folder (default: out/scenarios)")
    p.add_argument("--no-plots", action="store_true", help="write the CSV and JSON only")
    p.set_defaults(func=run)


def scenario_file(given: str) -> Path:
    """The scenario file of SCENARIO: a path, or a paper case by name."""
    from ..cases import case_file, paper_cases

    path = Path(given)
    if not path.suffix and not path.exists():  # a paper case by name
        names = paper_cases()
        if given not in names:
            raise UserError(f"scenario {given!r}: no such file, nor a paper case"
                            f"{did_you_mean(given, names)} (vbi cases lists them)")
        path = case_file(given)
    return path


def recorded_run(given: str):
    """(the scenario, the FMU path, its GUID) of a run's JSON sidecar (`--from`)."""
    import json

    from .. import scenario as scn_mod

    path = Path(given)
    try:
        settings = json.loads(path.read_text())["settings"]
        record, fmu, guid = settings["run"], settings["fmu"], settings["fmu_guid"]
    except FileNotFoundError:
        raise UserError(f"--from {path}: not found") from None
    except (ValueError, KeyError, TypeError):
        raise UserError(f"--from {path}: not the JSON of a vbi simulate run (settings.run, "
                        "settings.fmu and settings.fmu_guid)") from None
    return scn_mod.from_dict(record, path), Path(fmu), guid


def run(args) -> int:
    from .. import peaks
    from .. import scenario as scn_mod
    from ..paths import fmu_path, out_dir

    if (args.scenario is None) == (args.from_run is None):
        raise UserError("give a SCENARIO or --from RUN.json (one of them)")
    out = out_dir(args.out, "scenarios")
    guid = None
    if args.from_run is not None:
        path = Path(args.from_run)
        scn, recorded_fmu, guid = recorded_run(args.from_run)
        fmu = fmu_path(args.fmu) if args.fmu is not None else recorded_fmu
    else:
        path = scenario_file(args.scenario)
        scn = scn_mod.load(path)
        fmu = fmu_path(args.fmu) if (args.fmu is not None or scn.fmu is None) else scn.fmu
    if not Path(fmu).is_file():
        raise UserError(f"{path}: fmu = {str(fmu)!r} not found")
    if isinstance(scn, scn_mod.traffic.TrafficScenario):
        return run_traffic(args, path, scn, fmu, out)
    res, wall, values, guid_of = run_on_fmu(args, path, fmu, scn_mod.run, scn, guid)
    sensors = {f"sensor[{k}]": float(values[f"sensor[{k}].x"]) for k in range(1, 5)}
    facts = peaks.bridge_facts(values)
    rows = peaks.peaks(res["time"], res.__getitem__, peaks.channels(res.names, facts["piers"]),
                       facts)
    csv_path = out / f"{scn.name}.csv"
    settings = {"scenario": str(path.resolve()), "fmu": str(Path(fmu).resolve()),
                "fmu_guid": guid_of, "parameters": res.parameters,
                "output_interval_s": scn.interval, "run": scn.record(values), **facts,
                "peaks": rows, "warnings": res.warnings}
    js = res.write_csv(csv_path, settings)
    print(f"vbi simulate: {scn.name}: {len(res.data)} rows, t = 0 .. {res['time'][-1]:.6f} s "
          f"in {wall:.2f} s wall")
    for te, msg in res.events:
        print(f"  event t = {te:.6f} s: {msg}")
    for line in peaks.table(rows, res.units, facts):
        print(line)
    if (w := peaks.missing_piers(facts)) is not None:
        warn("simulate", w)
    written = [csv_path, js]
    if plots_wanted(args, "simulate"):
        from ..plots import scenario_plots
        span = float(values["bridge.spanLength"])
        pier_x = {f"pier[{k}].V": (k - 1) * span for k in range(1, facts["piers"] + 1)}
        written += scenario_plots(res, sensors, scn.name, out,
                                  facts["deck_acceleration_cutoff_Hz"], pier_x,
                                  span * int(values["bridge.nSpans"]))
    print("vbi simulate: wrote " + ", ".join(str(p) for p in written))
    return 0


def run_on_fmu(args, path: Path, fmu: Path, runner, scn, guid: str | None = None):
    """(result, wall time, every parameter's value, the FMU's GUID) of runner(scn, model) on
    the FMU, extracted for the run and removed after it; an FMU error names the scenario. A
    recorded run's GUID that is not the FMU's is said."""
    from ..fmu import FMUError, Model

    model = Model(fmu)
    if guid is not None and model.md.guid != guid:
        warn("simulate", f"{fmu} is not the FMU of the recorded run (GUID {model.md.guid}, "
                         f"recorded {guid}): the results may differ")
    try:
        t0 = time.perf_counter()
        try:
            res = runner(scn, model, progress=not args.quiet and sys.stderr.isatty())
        except FMUError as e:
            e.context = str(path)
            raise
        wall = time.perf_counter() - t0
        values = {n: res.parameters.get(n, model.start(n)) for n in model.parameters}
        return res, wall, values, model.md.guid
    finally:
        model.close()


def run_traffic(args, path: Path, scn, fmu: Path, out: Path) -> int:
    """vbi simulate of a traffic scenario ([[vehicle]] tables): the run, its events, each
    vehicle's end state, the pier base force envelopes, the CSV, JSON and figure."""
    from ..scenario import traffic

    res, wall, values, guid = run_on_fmu(args, path, fmu, traffic.run, scn)
    n = len(scn.vehicles)
    envelope = {q: traffic.pier_envelope(res, q) for q in ("V", "M", "N")}
    csv_path = out / f"{scn.name}.csv"
    settings = {"scenario": str(path.resolve()), "fmu": str(Path(fmu).resolve()),
                "fmu_guid": guid, "parameters": res.parameters,
                "output_interval_s": scn.interval, "vehicles": n,
                "pier_envelopes": {q: [{"name": e[0], "min": e[1], "max": e[2]} for e in rows]
                                   for q, rows in envelope.items()},
                "warnings": res.warnings}
    js = res.write_csv(csv_path, settings)
    print(f"vbi simulate: {scn.name}: {n} vehicles, {len(res.data)} rows, t = 0 .. "
          f"{res['time'][-1]:.6f} s in {wall:.2f} s wall")
    for te, msg in res.events:
        print(f"  event t = {te:.6f} s: {msg}")
    for k in range(1, n + 1):
        print(f"  vehicle {k} ({values.get(f'vehicle[{k}].kind')}"
              + (f", {values[f'vehicle[{k}].file']}" if values.get(f"vehicle[{k}].file") else "")
              + f"): x = {res[f'vehicle[{k}].x'][-1]:.6g} m, v = "
                f"{res[f'vehicle[{k}].v'][-1]:.6g} m/s at the end")
    unit = {"V": "kN", "M": "kN·m", "N": "kN"}
    for q, rows in envelope.items():
        for name, lo, hi in rows:
            print(f"  {name:>14}: {lo / 1e3:12.5g} .. {hi / 1e3:12.5g} {unit[q]} (raw samples)")
    written = [csv_path, js]
    if plots_wanted(args, "simulate"):
        from ..plots import traffic_plot
        deck = float(values["bridge.nSpans"]) * float(values["bridge.spanLength"])
        written.append(traffic_plot(res, scn.name, out, deck, float(values["bridge.spanLength"])))
    print("vbi simulate: wrote " + ", ".join(str(p) for p in written))
    return 0

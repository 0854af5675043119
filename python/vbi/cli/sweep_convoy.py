"""vbi sweep of a traffic scenario: convoys braking together (vbi.convoy), on dask or serially."""
from __future__ import annotations

import sys
import time
import tomllib
from pathlib import Path

from ..errors import UserError
from .options import plots_wanted, warn
from .sweep import check_options, run_points, workers

# what the sweep sets itself, vehicle by vehicle (a scenario's [parameters] may not)
SET_BY_THE_SWEEP = ("kind", "file", "x0", "v0")
GAPS = (10.0, 25.0, 50.0)  # m: the default --gap


def is_convoy(args) -> bool:
    """Whether SCENARIO is a traffic scenario ([[vehicle]] tables): a convoy sweep."""
    if not args.scenario or not Path(args.scenario).is_file():
        return False
    try:
        return "vehicle" in tomllib.loads(Path(args.scenario).read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError):
        return False


def fmu_of(args, path: Path) -> Path:
    """--fmu, else the scenario's fmu = "...", else the default FMU."""
    from ..paths import fmu_path

    if args.fmu is None:
        given = tomllib.loads(path.read_text()).get("fmu")
        if isinstance(given, str):
            p = Path(given) if Path(given).is_absolute() else path.parent / given
            if not p.is_file():
                raise UserError(f"{path}: fmu = {given!r} not found")
            return p.resolve()
    return fmu_path(args.fmu)


def varied_values(args, model) -> dict:
    """--vary as name -> values: an FMU parameter, or vehicle.<name> for that parameter of
    every vehicle of the convoy (checked as vehicle[1].<name>)."""
    from .. import convoy

    out = {}
    for name, values in args.vary:
        if name in out:
            raise UserError(f"--vary {name}: given twice")
        if name.startswith("vehicle["):
            raise UserError(f"--vary {name}: a convoy sweep varies every vehicle alike: "
                            f"--vary vehicle.{name.split('.', 1)[-1]}=...")
        m = convoy.VEHICLE_PARAM.fullmatch(name)
        fmu_name = f"vehicle[1].{m.group(1)}" if m else name
        if m and m.group(1) in SET_BY_THE_SWEEP:
            raise UserError(f"--vary {name}: the sweep sets it (the scenario's [[vehicle]] "
                            "tables, --gap, --v0)")
        if name in ("road.Gd", "road.seed"):
            raise UserError(f"--vary {name}: the sweep sets it from --{name[5:].lower()}"
                            f"{'s' if name == 'road.seed' else ''}")
        checked = [model.check_start_values({fmu_name: v}, f"--vary {name}")[fmu_name]
                   for v in values]
        out[name] = checked
    return out


def run(args) -> int:
    import numpy as np

    from .. import convoy, peaks, sweep
    from ..output import write_table
    from ..paths import out_dir
    from ..scenario import traffic

    path = Path(args.scenario)
    defs, base, notes = convoy.vehicles_of_scenario(path)
    for note in notes:
        warn("sweep", note)
    fmu = fmu_of(args, path)
    out = out_dir(args.out, "sweep")
    check_options(args)
    fmu_bytes = fmu.read_bytes()
    model = sweep.model_from_bytes(fmu_bytes)
    slots = traffic.slots_of(model)
    counts = args.vehicles if args.vehicles is not None else [1, max(slots, 1)]
    if min(counts) < 1:
        raise UserError(f"--vehicles {min(counts)}: a convoy has at least one vehicle")
    for name in base:
        if name.startswith("vehicle["):
            raise UserError(f"{path}: [parameters] {name}: the sweep sets the vehicles from "
                            "the [[vehicle]] tables (their parameters = {...})")
    traffic.check_slots(max(counts), model, str(path))  # else: the build_fmu.py options
    base = model.check_start_values(base, f"{path}: [parameters]")
    varied = varied_values(args, model)
    gaps = args.gap if args.gap is not None else list(GAPS)
    if any(g < 0 for g in gaps):
        raise UserError(f"--gap {min(gaps):g}: the gap between vehicles must be >= 0 m")
    seeds = list(dict.fromkeys(args.seeds))
    if args.Gd == 0 and len(seeds) > 1:
        warn("sweep", f"--seeds {','.join(map(str, seeds))}: a smooth road (--Gd 0) is the "
                      f"same for every seed; running seed {seeds[0]} only")
        seeds = seeds[:1]
    points = convoy.grid(counts, gaps, args.v0, args.decel, args.x_brake, seeds, args.Gd,
                         varied)
    full = {n: base.get(n, model.start(n)) for n in ("bridge.nSpans", "bridge.spanLength")}
    for p in points:  # every point checked before anything runs
        own = {**full, **convoy.split_params(p["params"])[0]}
        deck = float(own["bridge.nSpans"]) * float(own["bridge.spanLength"])
        sweep.check_point(p, deck)
    spans = max(int({**full, **convoy.split_params(p["params"])[0]}["bridge.nSpans"])
                for p in points)
    if (w := peaks.missing_piers({"piers": spans + 1})) is not None:
        warn("sweep", w)
    length_of = convoy.lengths(model, defs, base)
    progress = not args.quiet and sys.stderr.isatty()
    with workers(args) as (client, how):
        t0 = time.perf_counter()
        results = run_points(client, fmu_bytes, points, base, progress, convoy.run_point,
                             (defs, length_of))
        wall = time.perf_counter() - t0
    rows = convoy.factor_rows(results)
    names = list(dict.fromkeys(n for r in rows for n in r))
    units = {n: convoy.UNITS.get(n, model.unit(n) if n in model.var else "") for n in names}
    for n in names:
        if n[0] in "Vwu" and n[1:].isdigit():
            units[n] = "N" if n[0] == "V" else "m"
    js = write_table(out / "convoy.csv", names, [[r.get(n, np.nan) for n in names]
                                                 for r in rows], units,
                     {"fmu": str(fmu), "scenario": str(path), "vehicles": defs,
                      "lengths_m": length_of, "start_values": base, "vary": varied,
                      "counts": sorted(set(counts) | {1}), "gap": gaps, "v0": args.v0,
                      "decel": args.decel, "x_brake": args.x_brake, "seeds": seeds,
                      "Gd": args.Gd, "shear_filter_s": convoy.FILTER,
                      "convoy": "vbi.convoy: every vehicle brakes at -decel when vehicle 1 "
                                "reaches x_brake; factor = peak / peak of vehicle 1 alone"})
    pngs = [convoy.plot(rows, out, list(varied))] if plots_wanted(args, "sweep") else []
    print(f"vbi sweep: convoy of {path.name}: {len(points)} points ({how}) in {wall:.1f} s; "
          f"vehicle lengths {', '.join(f'{x:g}' for x in length_of)} m")
    unit = {"V_sum": (1e-3, "kN"), "V": (1e-3, "kN"), "w": (1e3, "mm"), "u": (1e3, "mm")}
    for ch in convoy.CHANNELS:
        f, u = unit[ch]
        for n in sorted({r["count"] for r in rows}):
            mine = [r for r in rows if r["count"] == n]
            top = max(mine, key=lambda r: r[ch])
            at = "".join(f", {k} = {top[k]:g}" for k in varied)
            factor = (f", factor up to {max(r['factor_' + ch] for r in mine):.3f}"
                      if n > 1 and ch in convoy.FACTORS else "")
            print(f"  {ch:>5}, {n} vehicle{'s' if n > 1 else ' '}: peak {top[ch] * f:.4g} {u} "
                  f"(gap = {top['gap']:g}, v0 = {top['v0']:g}, decel = {top['decel']:g}, "
                  f"x_brake = {top['x_brake']:g}{at}){factor}")
    print("vbi sweep: wrote " + ", ".join(str(p) for p in [out / "convoy.csv", js, *pngs]))
    return 0

"""vbi sweep: braking parameter sweeps and their dynamic amplification factors, on dask or
serially."""
from __future__ import annotations

import argparse
import contextlib
import sys
import time

from ..errors import UserError
from .options import (Formatter, finite, finite_list, int_list, plots_wanted, positive_int,
                      start_values, warn)


def add(sub, parents) -> None:
    p = sub.add_parser(
        "sweep", parents=[parents["common"], parents["quiet"]], formatter_class=Formatter,
        help="braking parameter sweep: dynamic amplification factors (DAF)",
        description="Grid v0 x decel x x_brake x seed (x the values of every --vary) on the "
                    "bridge and vehicle of SCENARIO's [parameters] (default: the FMU's "
                    "defaults, three 40 m spans): a0 = 0 "
                    "until the front axle reaches x_brake, then -decel until v = 0. DAF of a "
                    "channel = max over the braking phase of |dynamic response| / max over the "
                    "same phase of |static response to the same loads| (weight at the same "
                    "positions + the braking force of the axles on the deck); channels w (deck "
                    "midspan deflection, governing span), u (sensor[2].u), V (pier base shear, "
                    "20 ms moving average, governing pier). Definition: docs/tools.md. Writes "
                    "<out>/sweep.csv, sweep.json and daf_w.png, daf_u.png, daf_V.png. Runs on a "
                    "dask LocalCluster, a running scheduler (--scheduler) or serially. A "
                    "traffic scenario ([[vehicle]] tables) as SCENARIO makes it a convoy sweep "
                    "on a slot FMU: --vehicles x --gap x v0 x decel x x_brake x seed, every "
                    "vehicle braking when vehicle 1 reaches x_brake; peaks of the summed and "
                    "largest pier base shear and of the deck, and their convoy factors over "
                    "one vehicle; writes <out>/convoy.csv, convoy.json, convoy.png.")
    p.add_argument("scenario", metavar="SCENARIO", nargs="?", default=None,
                   help="a scenario file whose [parameters] are the start values of every "
                        "point (default: the FMU's defaults); a traffic scenario: a convoy "
                        "sweep of its [[vehicle]] tables")
    p.add_argument("--vary", metavar="NAME=SPEC", type=variation, action="append", default=[],
                   help="one more grid dimension: an FMU parameter and its values, as "
                        "first:last:count (evenly spaced) or a comma-separated list, e.g. "
                        "--vary vehicle.m3=10e3:30e3:5 --vary bridge.nSpans=3,5,10 "
                        "(repeatable)")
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
    p.add_argument("--vehicles", type=int_list, default=None, metavar="N[,N...]",
                   help="convoy sweep (SCENARIO a traffic scenario): vehicle counts, "
                        "comma-separated (default: 1 and the FMU's vehicle slots; 1, the "
                        "reference of the convoy factors, is always run)")
    p.add_argument("--gap", type=finite_list, default=None, metavar="G[,G...]",
                   help="convoy sweep: clear distances from a vehicle's last axle to the first "
                        "axle of the one behind (m, >= 0), comma-separated (default: 10,25,50)")
    p.add_argument("--serial", action="store_true", help="run in this process, no dask")
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help="address of a running dask scheduler (default: a LocalCluster)")
    p.add_argument("--timeout", type=finite, default=5.0,
                   help="seconds to wait for --scheduler to answer")
    p.add_argument("--workers", type=positive_int, default=2,
                   help="LocalCluster worker processes")
    p.add_argument("--out", default=None, help="output folder (default: out/sweep)")
    p.set_defaults(func=run)


def variation(text: str) -> tuple[str, list[float]]:
    """--vary NAME=first:last:count or NAME=a,b,c."""
    import numpy as np

    name, eq, spec = text.partition("=")
    if not eq or not name.strip() or not spec.strip():
        raise argparse.ArgumentTypeError(f"{text!r}: give NAME=first:last:count or NAME=a,b,c")
    parts = spec.split(":")
    if len(parts) == 3:
        first, last = finite(parts[0]), finite(parts[1])
        count = positive_int(parts[2])
        values = [float(x) for x in np.linspace(first, last, count)]
    elif len(parts) == 1:
        values = finite_list(spec)
    else:
        raise argparse.ArgumentTypeError(f"{spec!r}: give first:last:count or a,b,c")
    return name.strip(), values


SET_BY_THE_SWEEP = {"vehicle.v0": "--v0", "road.Gd": "--Gd", "road.seed": "--seeds"}


def varied_values(args, model) -> dict:
    """--vary as name -> values, each checked against the FMU (an Integer parameter needs
    integers)."""
    out = {}
    for name, values in args.vary:
        if name in SET_BY_THE_SWEEP:
            raise UserError(f"--vary {name}: the sweep sets it from {SET_BY_THE_SWEEP[name]}")
        if name in out:
            raise UserError(f"--vary {name}: given twice")
        integer = model.var.get(name) is not None and model.var[name].type == "Integer"
        values = [int(v) if integer and float(v).is_integer() else v for v in values]
        out[name] = [model.check_start_values({name: v}, f"--vary {name}")[name] for v in values]
    return out


def dask_client(args):
    """(client, cluster or None, description) for --scheduler or a LocalCluster."""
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


def check_options(args) -> None:
    """UserError for the seeds, Gd and where-to-run options that no sweep can take."""
    from ..extras import require

    for s in args.seeds:
        if s < 0:
            raise UserError(f"--seeds {s}: road seeds must be >= 0")
    if args.Gd < 0:
        raise UserError(f"--Gd {args.Gd:g}: the road PSD must be >= 0 m3 (0 = smooth road)")
    if args.scheduler and args.serial:
        raise UserError("--serial and --scheduler exclude each other")
    if not args.serial:
        require("distributed", "a sweep on dask", " (or use --serial)")


@contextlib.contextmanager
def workers(args):
    """(dask client or None for --serial, its description), closed on every exit path."""
    client, cluster, how = (None, None, "serial") if args.serial else dask_client(args)
    try:
        yield client, how
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


def run_points(client, fmu_bytes, points, base, progress, task=None, extra=()):
    """vbi.sweep.run_serial (client None) or run_dask of task (default: one braking run)."""
    from .. import sweep

    if client is None:
        return sweep.run_serial(fmu_bytes, points, base, progress, task, extra)
    return sweep.run_dask(fmu_bytes, points, base, client, progress, task, extra)


def run(args) -> int:
    from .. import sweep

    try:
        return _run(args)
    finally:
        sweep.close_models()  # the extracted FMU, on every exit path


def _run(args) -> int:
    import numpy as np

    from . import sweep_convoy

    if sweep_convoy.is_convoy(args):
        return sweep_convoy.run(args)
    if args.vehicles is not None or args.gap is not None:
        raise UserError("--vehicles and --gap are for a convoy sweep: give a traffic scenario "
                        "([[vehicle]] tables) as SCENARIO")

    from .. import peaks, sweep
    from ..output import write_table
    from ..paths import fmu_path, out_dir

    fmu = fmu_path(args.fmu)
    out = out_dir(args.out, "sweep")
    check_options(args)
    model = sweep.model_from_bytes(fmu.read_bytes())
    base = start_values(args, model, tuple(SET_BY_THE_SWEEP))  # the scenario's [parameters]
    varied = varied_values(args, model)
    seeds = list(dict.fromkeys(args.seeds))
    if args.Gd == 0 and len(seeds) > 1:
        warn("sweep", f"--seeds {','.join(map(str, seeds))}: a smooth road (--Gd 0) is the "
                      f"same for every seed; running seed {seeds[0]} only")
        seeds = seeds[:1]
    fmu_bytes = fmu.read_bytes()
    points = sweep.grid(args.v0, args.decel, args.x_brake, seeds, args.Gd, varied)
    spans = max(int({**base, **p["params"]}.get("bridge.nSpans", model.start("bridge.nSpans")))
                for p in points)
    if (w := peaks.missing_piers({"piers": spans + 1})) is not None:
        warn("sweep", w)
    for p in points:  # every point checked before anything runs
        deck, _ = sweep._geometry(model, {**base, **p["params"]})
        sweep.check_point(p, deck)
    progress = not args.quiet and sys.stderr.isatty()
    # the cluster first: a wrong --scheduler is reported before minutes of work
    with workers(args) as (client, how):
        t0 = time.perf_counter()
        ref = sweep.static_references(fmu_bytes, base, points)
        t_ref = time.perf_counter() - t0
        t0 = time.perf_counter()
        results = run_points(client, fmu_bytes, points, base, progress)
        wall = time.perf_counter() - t0
    rows = sweep.daf_rows(results, ref)
    names = list(rows[0].keys())
    units = {n: sweep.UNITS.get(n, model.unit(n) if n in model.var else "") for n in names}
    js = write_table(out / "sweep.csv", names, [[r[n] for n in names] for r in rows], units,
                     {"fmu": str(fmu), "scenario": args.scenario, "start_values": base,
                      "vary": varied, "v0": args.v0, "decel": args.decel,
                      "x_brake": args.x_brake, "seeds": seeds, "Gd": args.Gd,
                      "shear_filter_s": sweep.SHEAR_FILTER,
                      "output_interval_s": sweep.OUTPUT_INTERVAL,
                      "daf": "max over the braking phase of |dynamic| / max over the same "
                             "phase of |static response to the same loads| (vbi.sweep)"})
    pngs = sweep.heatmaps(rows, out, list(varied)) if plots_wanted(args, "sweep") else []
    print(f"vbi sweep: {len(points)} points ({how}) in {wall:.1f} s, static references "
          f"{t_ref:.1f} s")
    for ch in sweep.CHANNELS:
        v = np.array([r[f"DAF_{ch}"] for r in rows])
        i = int(np.nanargmax(v))
        r = rows[i]
        at = "".join(f", {n} = {r[n]:g}" for n in varied)
        print(f"  DAF_{ch}: {np.nanmin(v):.3f} .. {np.nanmax(v):.3f} (max at v0 = {r['v0']:g}, "
              f"decel = {r['decel']:g}, x_brake = {r['x_brake']:g}, seed = {r['seed']}{at})")
    print("vbi sweep: wrote " + ", ".join(str(p) for p in [out / "sweep.csv", js, *pngs]))
    return 0

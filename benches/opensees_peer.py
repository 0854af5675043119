#!/usr/bin/env python3
"""OpenSeesPy peer of benches/step_time.rs: time per Newmark step of the same 2-D frame
bridges under moving axle loads.

Pinned: openseespy==3.7.1.2 (openseespylinux 3.7.1.2; the last release for Python 3.11 --
3.8.0.0 requires Python >= 3.12). Needs Debian's libblas3 (and liblapack3).

    python benches/opensees_peer.py            # full run
    python benches/opensees_peer.py --quick    # smoke run
    python benches/opensees_peer.py --cases ex2,30 --systems BandSPD

Model (the contract's): E = 2e11 Pa, A = 0.2 m^2, I = 0.03 m^4, 4e3 kg/m consistent mass
(elasticBeamColumn ... -mass 4e3 -cMass), deck on the X axis, piers fixed at their base and
sharing their top node with the deck (rigid joints); 40 m spans, 15 m piers, 4 elements per
pier; ex2 = 3 spans x 6 elements, viaducts 20 elements per span. No damping.

Loads: the vehicle is a pair of moving forces (two axles 14 m apart, 98,100 N each, downward),
front axle at x(t) = x0 + 30 t - t^2 (30 m/s braking at 2 m/s^2, the Rust bench's averaged
motion). At every step time t_k each axle load is distributed to the end nodes of the deck
element under it with the Hermite shape functions (forces on w, moments on theta). These
nodal histories are precomputed and given to OpenSees as one `Path` timeSeries (-dt 1e-3,
-values) per loaded (node, DOF), each in its own Plain pattern, so a whole run is one
`analyze(N, dt)` call executed in C++ with no Python in the loop (the fastest setup; updating
loads from Python every step would add interpreter overhead). Only the nodes that the axles
reach during the simulated window get a pattern.

Analysis: constraints Plain, numberer RCM, system <each tried>, algorithm Linear (refactors
the tangent every step, like the monolithic path) and Linear -factorOnce (factor once, like
the low-rank path), integrator Newmark 0.5 0.25, analysis Transient, dt = 1e-3.

Timing: warm-up steps, then several runs of N steps each, median of the per-step times
(time.perf_counter around analyze). ex2 is timed as the whole 5 s case (5,000 steps from
the front wheel entering the deck) on a fresh model per run, as in the Rust bench.
"""
import argparse
import statistics
import sys
import time

import openseespy.opensees as ops

E, A, I, RHO = 2e11, 0.2, 0.03, 4e3
SPAN, PIER_H, EL_PIER = 40.0, 15.0, 4
AXLE_LOAD, WHEEL_BASE = 98_100.0, 14.0
DT = 1e-3
V0, A0 = 30.0, -2.0


def hermite(s, l):
    xi = s / l
    xi2, xi3 = xi * xi, xi * xi * xi
    return (1 - 3 * xi2 + 2 * xi3, l * (xi - 2 * xi2 + xi3), 3 * xi2 - 2 * xi3, l * (xi3 - xi2))


def build(n_spans, el_span):
    """The mesh of vehicle_bridge's Mesh::viaduct. Returns (deck node x list, n free DOFs)."""
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    n_deck = n_spans * el_span
    dx = SPAN / el_span
    deck_x = [i * dx for i in range(n_deck + 1)]
    for i, x in enumerate(deck_x):
        ops.node(i + 1, x, 0.0)
    ops.geomTransf("Linear", 1)
    tag = 1
    for i in range(n_deck):
        ops.element("elasticBeamColumn", tag, i + 1, i + 2, A, E, I, 1, "-mass", RHO, "-cMass")
        tag += 1
    next_node = n_deck + 2
    dz = PIER_H / EL_PIER
    for k in range(n_spans + 1):
        top = k * el_span + 1
        chain = []
        for j in range(EL_PIER):
            ops.node(next_node, deck_x[k * el_span], -PIER_H + j * dz)
            chain.append(next_node)
            next_node += 1
        ops.fix(chain[0], 1, 1, 1)
        chain.append(top)
        for a, b in zip(chain, chain[1:]):
            ops.element("elasticBeamColumn", tag, a, b, A, E, I, 1, "-mass", RHO, "-cMass")
            tag += 1
    n_free = 3 * (len(deck_x) + (n_spans + 1) * (EL_PIER - 1))
    return deck_x, n_free


def add_moving_loads(deck_x, x0s, n_steps):
    """Path time series of the Hermite nodal loads of all axles over steps 1..n_steps."""
    n_deck = len(deck_x) - 1
    dx = deck_x[1] - deck_x[0]
    hist = {}  # (node tag, dof) -> list of values at t_k, k = 0..n_steps
    for k in range(n_steps + 1):
        t = k * DT
        for x0 in x0s:
            front = x0 + V0 * t + 0.5 * A0 * t * t
            for x in (front, front - WHEEL_BASE):
                if not (0.0 <= x <= deck_x[-1]):
                    continue
                e = min(int(x / dx), n_deck - 1)
                n = hermite(x - deck_x[e], dx)
                for (node, dof), w in zip(((e + 1, 2), (e + 1, 3), (e + 2, 2), (e + 2, 3)), n):
                    hist.setdefault((node, dof), [0.0] * (n_steps + 1))[k] += -AXLE_LOAD * w
    tag = 1
    for (node, dof), values in sorted(hist.items()):
        ops.timeSeries("Path", tag, "-dt", DT, "-values", *values)
        ops.pattern("Plain", tag, tag)
        ops.load(node, 0.0, 1.0 if dof == 2 else 0.0, 1.0 if dof == 3 else 0.0)
        tag += 1
    return len(hist)


def setup_analysis(system, factor_once):
    ops.constraints("Plain")
    ops.numberer("RCM")
    ops.system(system)
    if factor_once:
        ops.algorithm("Linear", "-factorOnce")
    else:
        ops.algorithm("Linear")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")


def timed_analyze(n):
    t = time.perf_counter()
    rc = ops.analyze(n, DT)
    el = time.perf_counter() - t
    if rc != 0:
        raise RuntimeError(f"analyze failed ({rc})")
    return el


def bench_ex2(system, factor_once, runs):
    steps = 5000
    times = []
    for r in range(runs + 1):
        deck_x, n_free = build(3, 6)
        add_moving_loads(deck_x, [0.0], steps)
        setup_analysis(system, factor_once)
        el = timed_analyze(steps)
        if r > 0:
            times.append(el)
    total = statistics.median(times)
    return n_free, total / steps * 1e6, total * 1e3, min(times) / steps * 1e6, max(times) / steps * 1e6


def bench_viaduct(n_spans, n_veh, system, factor_once, steps, runs, warmup):
    deck_x, n_free = build(n_spans, 20)
    total = warmup + runs * steps
    add_moving_loads(deck_x, [50.0 + 100.0 * k for k in range(n_veh)], total)
    setup_analysis(system, factor_once)
    timed_analyze(warmup)
    times = [timed_analyze(steps) / steps * 1e6 for _ in range(runs)]
    # Check the deck really deflected under the load (the run did something).
    w = min(ops.nodeDisp(i + 1, 2) for i in range(len(deck_x)))
    assert w < 0.0, "deck did not deflect"
    return n_free, statistics.median(times), min(times), max(times)


def fmt(us):
    if us >= 1e4:
        return f"{us / 1e3:.1f} ms"
    if us >= 1e3:
        return f"{us / 1e3:.3f} ms"
    if us >= 10:
        return f"{us:.1f} µs"
    return f"{us:.2f} µs"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="smoke run: few steps and runs")
    ap.add_argument("--cases", default="ex2,30,300", help="comma list of ex2, 30, 300 and <spans>x<vehicles> (30x10, 300x20)")
    ap.add_argument("--systems", default="BandSPD,ProfileSPD,SparseSYM,SparseSPD,UmfPack")
    ap.add_argument("--modes", default="refactor,factorOnce")
    args = ap.parse_args()
    cases = args.cases.split(",")
    systems = args.systems.split(",")
    modes = args.modes.split(",")
    q = args.quick
    print(f"# opensees_peer: openseespy {ops.version() if hasattr(ops, 'version') else '?'}, "
          f"{'quick' if q else 'full'} mode, dt = 1 ms, Newmark 0.5/0.25, numberer RCM, Linear")
    print("| case              | system     | algorithm          |   DOFs | per step     | min – max of runs     | runs x steps |")
    print("|-------------------|------------|--------------------|--------|--------------|-----------------------|--------------|")
    sys.stdout.flush()
    for case in cases:
        for mode in modes:
            fo = mode == "factorOnce"
            for system in systems:
                try:
                    if case == "ex2":
                        runs = 3 if q else 5
                        n, us, total_ms, lo, hi = bench_ex2(system, fo, runs)
                        label, rs = "ex2 (5 s case)", f"{runs}x5000"
                        extra = f"  (5000 steps: {total_ms:.1f} ms)"
                    else:
                        spans, _, veh = case.partition("x")
                        spans, veh = int(spans), int(veh or 1)
                        big = spans >= 100
                        steps = (20 if big else 100) if q else (100 if big else 500)
                        runs = 3 if q else 5
                        warm = 5 if q else 20
                        n, us, lo, hi = bench_viaduct(spans, veh, system, fo, steps, runs, warm)
                        label, rs, extra = f"{spans}-span, {veh} veh", f"{runs}x{steps}", ""
                except Exception as exc:  # a system missing from this build
                    print(f"| {case:<17} | {system:<10} | {'Linear -factorOnce' if fo else 'Linear':<18} | failed: {exc}")
                    continue
                alg = "Linear -factorOnce" if fo else "Linear"
                print(f"| {label:<17} | {system:<10} | {alg:<18} | {n:>6} | {fmt(us):>12} | "
                      f"{fmt(lo) + ' – ' + fmt(hi):>21} | {rs:>12} |{extra}")
                sys.stdout.flush()
    ops.wipe()


if __name__ == "__main__":
    main()
